# sim=mujoco: the car as a MuJoCo rigid body on sphere wheels (f1exp/sim/mujoco_backend.py).
# The env calls this partial with track=, vehicle=, lidar=.
defaults:
  - walls: default   # the shared scene's walls: conf/sim/walls/default.yaml
  - _self_

_target_: f1exp.sim.mujoco_backend.MujocoBackend
_partial_: true
timestep: 0.005          # s per physics step: divides 20, 25 and 40 Hz; paths within cm of 2 ms
control_dt: 0.04         # s per env step (25 Hz); a whole multiple of timestep
integrator: implicitfast # MuJoCo integrator: joint damping and velocity servo implicit
gravity: 9.81            # m/s^2
lidar_height: 0.1        # m above the ground (below walls.height)
lidar_near_range: 5.0    # m: first mj_multiRay pass's cutoff, a second takes the rest (null: one pass)
# planar: exact 2-D casting on the shared wall faces (compiled, numba), >10x faster, within
# 1e-4 m of mujoco's scan; mujoco: mj_multiRay on the shared ray scene (f1exp/sim/lidar_casters.py)
lidar_caster: planar
car:
  _target_: f1exp.sim.mujoco_car.CarSpec
  track_width: 0.26      # m between wheel centres (Traxxas-based F1TENTH chassis, approx.)
  wheel_radius: 0.05     # m
  wheel_mass: 0.1        # kg each, part of vehicle.m
  knuckle_mass: 0.02     # kg each, part of vehicle.m
  body_height: 0.1       # m, collision box of the footprint (vehicle.length x vehicle.width)
  ground_clearance: 0.02 # m under that box
  steer_kp: 20.0         # N m/rad, steering servo stiffness
  steer_damping: 0.35    # N m s/rad on each steering hinge: just over critical, no overshoot
  steer_armature: 0.001  # kg m^2 on each steering hinge (servo and linkage inertia)
  speed_gain: 4.755      # 1/s: acceleration per m/s of speed error = 10 a_max / v_max (f1tenth_gym)
