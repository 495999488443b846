"""Drivers: the common Policy interface and baselines."""
