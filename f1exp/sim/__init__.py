"""Simulation backends (mujoco, single_track) on one shared wall / ray / contact scene, and the
top-down renderer. sim=ros lives in f1exp/ros/sim_backend.py."""
