# Surfaces take bias_deg, engines bias_n.
name: broken
duration_s: 30
rate_hz: 100
controller: fixed_smc
initial: {altitude_m: 7000, airspeed_mps: 230}
faults:
  - {actuator: elevator_outer, type: gain_bias, onset_s: 5, gain: 0, bias_n: 5}
