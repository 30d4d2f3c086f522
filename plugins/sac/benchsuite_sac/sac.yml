# stable-baselines3 SAC keyword arguments, keyed by task family (every version) or task id; `default` applies to every task.
default: {}
# noisy-cartpole, every version. 003 III-A cites [6] (Haarnoja et al., "SAC algorithms and applications") but
# describes the original SAC of [18]: four networks, V, two Q and pi, "two 64-neuron fully connected hidden
# layers" each, and alpha "some scaling constant". SB3's SAC is [6]'s: no V network (the Q target uses Polyak-
# averaged target Qs) and alpha tuned to a target entropy (ent_coef "auto"). We run SB3's, with 003's two
# 64-unit layers for the Qs and pi.
noisy-cartpole:
  policy_kwargs: {net_arch: [64, 64]}
obstacle-course-humanoid: &obstacle-course {}  # SB3's defaults; 001 trains only PPO
obstacle-course-walker: *obstacle-course
maze-course:  # SB3's defaults, with a random warm-up over several layouts first
  learning_starts: 5000
