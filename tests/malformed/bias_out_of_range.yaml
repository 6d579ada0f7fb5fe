# The stabilizer travels -12 .. +3 deg.
name: broken
duration_s: 30
rate_hz: 100
controller: fixed_smc
initial: {altitude_m: 7000, airspeed_mps: 230}
faults:
  - {actuator: stabilizer, type: gain_bias, onset_s: 5, gain: 1, bias_deg: 8}
