# stable-baselines3 PPO keyword arguments (plus n_envs and normalize, which the plugin consumes), keyed by task family (every version) or task id; `default` applies to every task.
default: {}
drone-mapping: {}  # 002 Sec. V-A: SB3's defaults, its MlpPolicy on the flattened observation, 300k steps
noisy-cartpole:  # every version of the task
  n_steps: 1024
  batch_size: 64
  policy_kwargs: {net_arch: [64, 64]}
# cheetah, every version: a large-batch vectorized table, the default since issue 18's study (README, the
# cheetah card): 16 envs x 256 steps per rollout, minibatches of 1024, 5 epochs; ~6k env steps/s on one core,
# against ~520 for rl-baselines3-zoo's table below, which learns no better per step.
cheetah:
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
cheetah@zoo:  # `--table zoo`: rl-baselines3-zoo's tuned PPO for HalfCheetah (its ppo.yml), with observation/reward
  # normalization; the table of the cheetah rows recorded before issue 18, labelled "ppo (zoo)"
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
# 001 Fig. 4.13 (ML-Agents' trainer config) mapped onto SB3: batch_size 2048 -> batch_size; buffer_size
# 20480 -> n_steps x n_envs = 2048 x 10 (the thesis trains 10 agents that share experience); learning_rate
# 4.5e-4 with a linear schedule -> lin_4.5e-4; beta (entropy) 0.005 -> ent_coef; epsilon 0.2 -> clip_range;
# lambda 0.95 -> gae_lambda; num_epoch 3 -> n_epochs; gamma 0.995. 001 is silent on the network and
# normalization: ours are two 256-unit layers and VecNormalize (observations and rewards). It does not give
# ML-Agents' max_steps, over which the linear schedule falls: ours falls over 80M steps, the thesis's longest
# run (Sec. 4.3.2), whatever the budget, so a 1M and a 5M cell share their first 1M steps' schedule.
obstacle-course-humanoid: &obstacle-course
  n_envs: 10
  n_steps: 2048
  batch_size: 2048
  learning_rate: lin_4.5e-4
  schedule_horizon: 80000000
  ent_coef: 0.005
  clip_range: 0.2
  gae_lambda: 0.95
  n_epochs: 3
  gamma: 0.995
  normalize: true
  policy_kwargs: {net_arch: [256, 256]}
obstacle-course-walker: *obstacle-course
# 001 Fig. 4.14's other learning rates, as named tables (`--table lr-9.9e-4`, rows "ppo (lr-9.9e-4)"): its
# fastest, 0.00099, "rapidly ascend[s] to its peak before undergoing a swift decline", and its slowest,
# 0.00005, shows "minimal learning progress ... even after eight hours"; the rest is the table above.
obstacle-course-humanoid@lr-9.9e-4:
  <<: *obstacle-course
  learning_rate: lin_9.9e-4
obstacle-course-humanoid@lr-5e-5:
  <<: *obstacle-course
  learning_rate: lin_5e-5
maze-course:  # ours (001 gives none for its future-work maze): 8 envs, short rollouts; an unrecorded check solved `static` by 60k steps
  n_envs: 8
  n_steps: 256
  batch_size: 256
  gamma: 0.99
  gae_lambda: 0.95
  ent_coef: 0.0
  policy_kwargs: {net_arch: [256, 256]}
