# The rma plugin's hyper-parameters: RMA's own (benchsuite_rma.agent.Settings) and PPO's keyword arguments
# (plus n_envs and normalize), keyed by task family or id; `default` applies to every task.
default:
  z_dim: 8                   # RMA: an 8-d extrinsics vector
  encoder_hidden: [256, 128] # RMA: the environment-factor encoder mu
  history: 50                # RMA: k = 50 steps of (observation, action)
  embedding: 32              # RMA: each step embedded in 32 units before the three 1-D convolutions
  adaptation_fraction: 0.2   # ours: the share of the steps spent on phase 2 (student rollouts)
  adaptation_lr: 5.0e-4
  adaptation_batch: 256
  adaptation_epochs: 4
  adaptation_rollout: 2048   # phase-2 steps between two fits of the adaptation module
  intrinsic_scale: 0.1       # ours: the information gain's weight in the intrinsic-reward variant (000 tunes it, gives no value)
  switch_threshold: 0.05     # ours: nats of information gain above which policy-change explores
cheetah:  # PPO as ppo.yml's cheetah section (its default, large-batch table), so the rows differ only in the adaptation
  normalize: true
  n_envs: 16
  n_steps: 256
  batch_size: 1024
  n_epochs: 5
  learning_rate: 3.0e-4
  gamma: 0.99
  gae_lambda: 0.95
  clip_range: 0.2
  policy_kwargs: {log_std_init: -1, activation_fn: relu, net_arch: {pi: [256, 256], vf: [256, 256]}}
cheetah@zoo:  # `--table zoo`: PPO as ppo.yml's cheetah@zoo (rl-baselines3-zoo's), the table of the rows recorded before issue 18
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
