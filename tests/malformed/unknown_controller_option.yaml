# 'etta' is not an option of the scfnn controller (its constructor refuses it).
name: broken
duration_s: 30
controller: scfnn
initial: {altitude_m: 7000, airspeed_mps: 230}
controller_options:
  scfnn: {etta: 2.0}
