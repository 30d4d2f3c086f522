# stable-baselines3 TD3 keyword arguments, keyed by task family (every version) or task id; `default` applies to every task.
default: {}
drone-mapping:  # 002 Sec. V-A: SB3's defaults with these modifications, 300k steps (the budget)
  learning_rate: 5.0e-4
  buffer_size: 10000
  learning_starts: 10000
  batch_size: 128
  tau: 0.01
