# No domain randomisation: every episode runs the nominal car (conf/vehicle), LiDAR (env.lidar)
# and no control latency. See f1exp/sim/randomize.py for the parameters other options draw.
_target_: f1exp.sim.randomize.DomainRandomizer
ranges: {}
