# The walls of the shared scene (f1exp/sim/scene.py WallSpec): every backend casts its LiDAR at
# and collides with these, so one file keeps them equal (the parity of the backends rests on it).
_target_: f1exp.sim.scene.WallSpec
height: 0.3            # m
thickness: 0.05        # m, behind the road edge; > car travel per timestep (10 m/s at 5 ms)
ray_geoms: mesh        # mesh: ray-only triangle strips (faster, bench_sim); box: the contact pieces
segments_per_mesh: 10  # wall segments per ray mesh
friction: 0.5          # car body against wall (MuJoCo contacts; the single-track model has none)
