"""Co-simulation: plants behind one contract, actuator faults, sensors, the fixed-rate loop,
YAML scenarios, metrics, results, plots, campaigns and the ``ftac`` command line."""
