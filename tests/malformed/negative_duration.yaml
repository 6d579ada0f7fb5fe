name: broken
duration_s: -5
controller: fixed_smc
initial: {altitude_m: 7000, airspeed_mps: 230}
