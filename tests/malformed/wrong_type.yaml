# duration_s given as words.
name: broken
duration_s: thirty seconds
controller: fixed_smc
initial: {altitude_m: 7000, airspeed_mps: 230}
