# LQR cost weights per task. Cart-pole: the quadratic expansion of 003's reward
# (cos th ~ 1 - th^2/2, so x^2 + th^2/2 + 1e-4 u^2) over the state [x, x_dot, theta, theta_dot].
noisy-cartpole:  # every version of the task
  Q: [1.0, 0.0, 0.5, 0.0]
  R: 1.0e-4
