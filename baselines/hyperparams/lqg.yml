# The LQR weights plus the noise covariances the Kalman filter assumes (diagonal, per state).
noisy-cartpole:  # every version of the task
  Q: [1.0, 0.0, 0.5, 0.0]
  R: 1.0e-4
  measurement_noise: 0.0025   # 0.05^2, the noisy protocol's observation noise
  process_noise: 1.0e-6       # the model is exact up to the small-angle approximation
