# Smoke campaign: the smallest campaign that exercises every part of `ftac batch` in seconds.
# Base: scenarios/elevator_jam.yaml (outer elevator jammed from t = 7 s, realistic actuators),
# shortened to 18 s. 2 jam positions x 2 random draws (plant mass and sensor seed) x 2
# controllers = 8 runs on the reduced plant.
name: campaign_smoke
description: Outer-elevator jam at two positions, two controllers, two Monte Carlo draws.
scenarios:
  - elevator_jam.yaml
set:
  duration_s: 18
  sensors: {noise_std: {theta_deg: 0.05, q_degps: 0.05}}
grid:
  controller: [fixed_smc, pid]
  faults.0.bias_deg: [2.0, 8.0]
samples:
  count: 2
  seed: 11
  axes:
    uncertainty.mass_pct: {uniform: [-10, 10]}
    seed: {integers: [0, 100000]}
success: {theta_band_deg: 0.5, within_s: 10}
