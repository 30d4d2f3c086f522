# stable-baselines3 SAC keyword arguments for SAC over the PD interface, keyed by task family (every version) or task id; `default` applies to every task.
default: {}
noisy-cartpole:  # every version of the task
  policy_kwargs: {net_arch: [64, 64]}   # 003 III-A: two 64-unit hidden layers for V, Q and pi
