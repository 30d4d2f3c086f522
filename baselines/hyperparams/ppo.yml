# stable-baselines3 PPO keyword arguments (plus n_envs), keyed by task id; `default` applies to every task.
default: {}
noisy-cartpole-v0:
  n_steps: 1024
  batch_size: 64
  policy_kwargs: {net_arch: [64, 64]}
