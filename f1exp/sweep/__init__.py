"""Sweeps: the launchers' requeue hook, the sweep record Hydra's callbacks keep, the report."""
