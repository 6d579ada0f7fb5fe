name: broken
duration_s: 30
controller: fixed_smc
initial:
  altitude_m: 7000
  airspeed_mps: 80
