# A typo inside a fault: gian.
name: broken
duration_s: 30
rate_hz: 100
controller: fixed_smc
initial: {altitude_m: 7000, airspeed_mps: 230}
faults:
  - actuator: elevator_inner
    type: gain_bias
    onset_s: 7
    gian: 0.5
