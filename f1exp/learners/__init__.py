"""Learners: what f1exp-train trains, each behind one protocol (protocol.py). DreamerV3 lives in
f1exp/dreamer (its adapter: dreamer/learner.py); the stable-baselines3 learners here (sb3_*.py).
`agent.learner` names a learner by `_target_`; `build_learner` is where it is instantiated."""
