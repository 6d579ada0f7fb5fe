# A flow mapping that is never closed.
name: broken
duration_s: 30
controller: fixed_smc
initial: {altitude_m: 7000, airspeed_mps: 230
faults: []
