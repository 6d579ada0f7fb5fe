# Fault-free baseline: the nominal aircraft (no uncertainty, no faults, no noise) with a
# prefiltered +2 deg pitch step at 1 s and a +10 m/s airspeed ramp from 15 s to 25 s.
# Shows how each controller tracks when nothing is wrong: the reference every faulty scenario is
# judged against. Try it on the 6-DOF plant with `ftac run nominal_pitch_step.yaml --plant jsbsim`.
name: nominal_pitch_step
description: Fault-free nominal aircraft, +2 deg pitch step at 1 s, +10 m/s airspeed ramp 15-25 s.
duration_s: 40
rate_hz: 100
plant: reduced
controllers: [scfnn, self_learning, fls, fixed_smc, indi, pid]
seed: 0

initial: {altitude_m: 7000, airspeed_mps: 230, flight_path_deg: 0}

reference:
  theta:
    - {type: step, start_s: 1.0, amplitude_deg: 2.0}
  airspeed:
    - {type: ramp, start_s: 15.0, duration_s: 10.0, amplitude_mps: 10.0}
  prefilter: {natural_frequency_radps: 1.5, damping: 1.0}

actuators: realistic
