name: optuna
best_params:
  agent.policy.speed_max: 6.6133761239417135
  agent.policy.speed_min: 2.262192279281809
  agent.policy.steer_gain: 1.594632061446611
  agent.policy.corner_slowdown: 0.4895815770616291
  agent.policy.brake_distance: 4.876794691259803
best_value: 15.319331012729036
