# Engine loss: engine 1 fails (thrust to zero) at t = 5 s in level cruise, airspeed held at
# 230 m/s and a +2 deg pitch step at 12 s. Realistic actuators, so the remaining three engines
# spool up with their lag and rate limit (about 57 kN each instead of 43 kN in level flight,
# more in the climb after the step). Shows the thrust channel of the allocation and the speed
# loop. The reduced plant is longitudinal (it sees the
# mean thrust); on `--plant jsbsim` the asymmetric thrust also yaws the aircraft.
name: engine_out
description: Engine 1 lost at t = 5 s; airspeed held, +2 deg pitch step at 12 s.
duration_s: 40
rate_hz: 100
plant: reduced
controllers: [scfnn, fixed_smc, indi, pid]
seed: 0

initial: {altitude_m: 7000, airspeed_mps: 230}

reference:
  theta:
    - {type: step, start_s: 12.0, amplitude_deg: 2.0}

actuators: realistic

faults:
  - {actuator: engine_1, type: engine_loss, onset_s: 5.0}
