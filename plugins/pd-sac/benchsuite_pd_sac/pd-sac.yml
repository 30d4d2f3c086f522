# stable-baselines3 SAC keyword arguments for SAC over the PD interface, keyed by task family (every version) or task id; `default` applies to every task.
default: {}
noisy-cartpole:  # every version of the task
  policy_kwargs: {net_arch: [64, 64]}   # 003 III-A's two 64-unit hidden layers, for SB3's Qs and pi (SB3's SAC has
  # no V network and tunes alpha to a target entropy: see sac.yml)
