# stable-baselines3 SAC keyword arguments, keyed by task family (every version) or task id; `default` applies to every task.
default: {}
noisy-cartpole:  # every version of the task
  policy_kwargs: {net_arch: [64, 64]}   # 003 III-A: two 64-unit hidden layers for V, Q and pi
obstacle-course-humanoid: &obstacle-course {}  # SB3's defaults; 001 trains only PPO
obstacle-course-walker: *obstacle-course
maze-course:  # SB3's defaults, with a random warm-up over several layouts first
  learning_starts: 5000
