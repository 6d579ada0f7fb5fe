# Stabilizer runaway: from t = 5 s the stabilizer trim drive runs away nose-down (trailing edge
# down, positive) at 0.2 deg/s whatever it is commanded, until it reaches its +3 deg travel
# limit (about 11 s later, from a trim near +0.7 deg). Realistic actuators, nominal aircraft,
# attitude and airspeed held. Shows the elevators taking over a growing out-of-trim moment
# (about 5 deg of nose-up elevator at the limit by the model's derivatives).
name: stabilizer_runaway
description: Stabilizer runs away nose-down at 0.2 deg/s from t = 5 s; attitude and speed held.
duration_s: 40
rate_hz: 100
plant: reduced
controllers: [scfnn, fixed_smc, indi, pid]
seed: 0

initial: {altitude_m: 7000, airspeed_mps: 230}

actuators: realistic

faults:
  - {actuator: stabilizer, type: runaway, onset_s: 5.0, rate_degps: 0.2}
