# stable-baselines3 TD3 keyword arguments, keyed by task family (every version) or task id; `default` applies to every task.
default: {}
# Exploration noise in rl-baselines3-zoo's spelling: noise_type (normal | ornstein-uhlenbeck) and noise_std.
drone-mapping:  # 002 Sec. V-A: SB3's defaults with these modifications, 300k steps (the budget)
  # 002 cites SB3's TD3 page for the rest: its defaults have no action noise (kept here); the page's
  # example adds `noise_type: normal, noise_std: 0.1`. With either, the greedy policy collapses to one
  # saturated action (a corner) on this task: scripts/td3_drone_probe.py shows it.
  learning_rate: 5.0e-4
  buffer_size: 10000
  learning_starts: 10000
  batch_size: 128
  tau: 0.01
