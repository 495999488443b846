# sim=single_track: CommonRoad single-track dynamics (as f1tenth_gym) on the shared MuJoCo walls:
# the same LiDAR ray casting and wall contacts as sim=mujoco, a different car model.
# See f1exp/sim/single_track.py, dynamics.py, controllers.py.
defaults:
  - walls: default   # the shared scene's walls: conf/sim/walls/default.yaml
  - _self_

_target_: f1exp.sim.single_track.SingleTrackBackend
_partial_: true
dt: 0.01                 # s per RK4 physics step (f1tenth_gym); RK4 is stable up to ~0.012 s at 0.5 m/s
control_dt: 0.04         # s per env step (25 Hz), a whole multiple of dt
# m/s: kinematic single-track model below this speed (f1tenth_gym: 0.5). A preset tunes it as
# sim_tuning.single_track.kinematic_below: a key only this backend reads, so that the preset
# still composes with sim=mujoco (a sim.* key would reach MujocoBackend as an unknown argument)
kinematic_below: ${oc.select:sim_tuning.single_track.kinematic_below,0.5}
# linear: CommonRoad's and f1tenth_gym's tyres, lateral force proportional to slip without bound
# (the car corners at any lateral acceleration); saturating: each axle's force capped at
# mu x its load, lateral acceleration at most mu g as on a real car (f1exp/sim/dynamics.py)
tyres: linear
steer_delay_steps: 2     # physics steps the steering target is delayed (f1tenth_gym's buffer)
steering:
  controller: deadbeat   # deadbeat (full rate, lands on the target) | bang_bang (f1tenth_gym)
  tolerance: 1.0e-4      # rad: bang_bang dead band (f1tenth_gym)
speed_gain:              # P speed controller kp = factor * a_max / v_max (or / -v_min braking)
  forward: 10.0          # f1tenth_gym, while driving forward
  reverse: 2.0           # f1tenth_gym, while reversing
lidar_height: 0.1        # m above the ground where the beams start (as sim=mujoco)
lidar_near_range: 5.0    # m: first mj_multiRay pass's cutoff (f1exp.sim.raycast; null: one pass)
# planar: exact 2-D casting on the shared wall faces (compiled, numba), >10x faster, within
# 1e-4 m of mujoco's scan; mujoco: mj_multiRay on the shared ray scene (f1exp/sim/lidar_casters.py)
lidar_caster: planar
# m: MuJoCo's contact check runs only where a wall is nearer than this to the footprint (a 2-D
# test decides the rest: f1exp/sim/wall_proximity.py); far above MuJoCo's micrometre tolerances
contact_margin: 1.0e-3
