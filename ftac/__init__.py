"""Fault-tolerant aircraft controllers: SCFNN bound estimators, the multivariable sliding-mode
law of the paper, its comparison estimators, and practitioner baselines."""
