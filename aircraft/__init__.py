"""Boeing 747 longitudinal models: ISA atmosphere, the paper's reduced polynomial model, trim,
and the project's own JSBSim aircraft definition (under ``aircraft/jsbsim``)."""
