# Pure pursuit in traffic (f1exp/agents/traffic.py): pure pursuit (conf/agent/pure_pursuit.yaml,
# as `driver`) with its speed capped so as not to run into a slower car, or a stopped one, in its
# path. It keeps to its line: it passes only a car that is off that line. Angles in rad,
# distances in m, times in s; the same cap as ftg_traffic's.
defaults:
  - /agent@driver: pure_pursuit   # agent.driver: the whole of conf/agent/pure_pursuit.yaml
  - _self_

name: pure_pursuit_traffic
policy:
  _target_: f1exp.agents.traffic.GiveWay
  _partial_: true
  driver: ${agent.driver.policy}
  sector: 0.35           # rad: beams within +-0.175 of the commanded wheel angle are the path
  time_gap: 0.6          # s of the driver's speed kept free ahead, beyond stop_distance
  stop_distance: 0.5     # m: the gap at which the speed cap reaches zero (then env.action.v_min)
