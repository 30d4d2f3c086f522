# stable-baselines3 DQN keyword arguments, keyed by task family (every version) or task id; `default` applies to every task.
default: {}
drone-mapping:  # 002 Sec. V-A: SB3's defaults with these modifications, 100k steps (the budget)
  learning_starts: 10000
  batch_size: 128
  target_update_interval: 250
  exploration_fraction: 0.2
  exploration_final_eps: 0.1
  tau: 0.01
