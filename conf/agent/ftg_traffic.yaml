# Follow-the-gap in traffic (f1exp/agents/traffic.py): FTG (conf/agent/ftg.yaml, as `driver`)
# with its speed capped so as not to run into a slower car in its path; passes where FTG's gap
# leads beside it. Angles in rad, distances in m, times in s.
defaults:
  - /agent@driver: ftg   # agent.driver: the whole of conf/agent/ftg.yaml
  - _self_

name: ftg_traffic
policy:
  _target_: f1exp.agents.traffic.GiveWay
  _partial_: true
  driver: ${agent.driver.policy}
  sector: 0.35           # rad: beams within +-0.175 of the commanded wheel angle are the path
  time_gap: 0.6          # s of the driver's speed kept free ahead, beyond stop_distance
  stop_distance: 0.5     # m: the gap at which the speed cap reaches zero (then env.action.v_min)
