# Loss of effectiveness: the inner elevator loses 70 % of its effectiveness (Eq. 19 gain 0.3,
# e.g. hydraulic leakage, paper Remark 3), blended in over 2 s from t = 5 s, while the aircraft
# flies a +-2 deg pitch doublet (8 s long) from t = 8 s. With 10 % model mismatch on mass and
# inertia. Shows adaptation to a gain fault with no bias, on a manoeuvre that needs authority.
name: elevator_loss_of_effectiveness
description: Inner elevator gain ramps to 0.3 over 5-7 s; 2 deg pitch doublet from 8 s.
duration_s: 30
rate_hz: 100
plant: reduced
controllers: [scfnn, self_learning, fls, fixed_smc]
seed: 0

initial: {altitude_m: 7000, airspeed_mps: 230}

reference:
  theta:
    - {type: doublet, start_s: 8.0, duration_s: 8.0, amplitude_deg: 2.0}

uncertainty: {mass_pct: 10, iyy_pct: 10}

actuators: realistic

faults:
  - {actuator: elevator_inner, type: gain_bias, onset_s: 5.0, gain: 0.3, shape: ramp, ramp_s: 2.0}
