# stable-baselines3 SAC keyword arguments for SAC over the PD interface, keyed by task id; `default` applies to every task.
default: {}
noisy-cartpole-v0:
  policy_kwargs: {net_arch: [64, 64]}   # 003 III-A: two 64-unit hidden layers for V, Q and pi
