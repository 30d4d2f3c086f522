# stable-baselines3 PPO keyword arguments (plus n_envs and normalize, which the plugin consumes), keyed by task family (every version) or task id; `default` applies to every task.
default: {}
drone-mapping: {}  # 002 Sec. V-A: SB3's defaults, its MlpPolicy on the flattened observation, 300k steps
drone-mapping-multi: {}  # ppo-shared: the same defaults, one policy for all drones
noisy-cartpole:  # every version of the task
  n_steps: 1024
  batch_size: 64
  policy_kwargs: {net_arch: [64, 64]}
cheetah:  # every version; rl-baselines3-zoo's tuned PPO for HalfCheetah (its ppo.yml), with observation/reward normalization
  normalize: true
  n_envs: 1
  batch_size: 64
  n_steps: 512
  gamma: 0.98
  learning_rate: 2.0633e-05
  ent_coef: 0.000401762
  clip_range: 0.1
  n_epochs: 20
  gae_lambda: 0.92
  max_grad_norm: 0.8
  vf_coef: 0.58096
  policy_kwargs: {log_std_init: -2, ortho_init: false, activation_fn: relu, net_arch: {pi: [256, 256], vf: [256, 256]}}
