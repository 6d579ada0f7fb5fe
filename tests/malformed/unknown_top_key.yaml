# 'duraton_s' is a typo of 'duration_s'.
name: broken
duraton_s: 30
controller: fixed_smc
initial: {altitude_m: 7000, airspeed_mps: 230}
