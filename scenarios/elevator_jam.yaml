# One elevator jammed: the outer elevator jams at +5 deg (trailing edge down, a nose-down moment)
# at t = 7 s, just after a +2 deg pitch step, on the nominal aircraft with realistic actuators
# (position and rate limits, lag). Shows whether a controller re-allocates pitch control to the
# healthy inner elevator and the stabilizer (SPEC section 5: scenarios other than the paper's
# fault one surface).
name: elevator_jam
description: Outer elevator jammed at +5 deg from t = 7 s; +2 deg pitch step at 1 s.
duration_s: 30
rate_hz: 100
plant: reduced
controllers: [scfnn, fixed_smc, indi, pid]
seed: 0

initial: {altitude_m: 7000, airspeed_mps: 230}

reference:
  theta:
    - {type: step, start_s: 1.0, amplitude_deg: 2.0}

actuators: realistic

faults:
  # gain 0 ignores the command, the bias is where the surface stays
  - {actuator: elevator_outer, type: gain_bias, onset_s: 7.0, gain: 0.0, bias_deg: 5.0}
