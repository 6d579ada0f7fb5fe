# No initial condition.
name: broken
duration_s: 30
controller: fixed_smc
