name: broken
duration_s: 30
controllers:
  - scfnn
  - lqr
initial: {altitude_m: 7000, airspeed_mps: 230}
