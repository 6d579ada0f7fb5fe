name: broken
duration_s: 30
rate_hz: 100
controller: fixed_smc
initial: {altitude_m: 7000, airspeed_mps: 230}
plant: xplane
