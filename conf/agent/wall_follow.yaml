# The PID wall follower of the project's original guide (../shared/seed/, chapter 4; the F1TENTH
# course's wall-following lab): f1exp/agents/wall_follow.py. LiDAR only. Angles in rad, m, m/s.
name: wall_follow
policy:
  _target_: f1exp.agents.wall_follow.WallFollow
  _partial_: true
  side: right              # the wall followed: left | right
  distance: 1.1            # m from it: the middle of the real circuits' 2.2 m road
  beam_spread: 0.8727      # rad (50 deg) between beam b (90 deg to the side) and beam a ahead of it
  lookahead: 1.0           # m ahead at which the distance to the wall is predicted
  kp: 1.0                  # rad per m of error
  ki: 0.0                  # rad per m s
  kd: 0.1                  # rad per m/s
  integral_limit: 1.0      # rad: the guide clips the integral term to +-1
  dt: ${sim.control_dt}    # s between two commands
  steer_breaks: [0.1745, 0.3491]   # rad: 10 and 20 degrees, as the course's lab
  speeds: [3.0, 2.0, 1.0]  # m/s below 10 deg, below 20 deg, beyond (the lab's 1.5, 1.0, 0.5 doubled)
