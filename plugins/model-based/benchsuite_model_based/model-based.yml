# Model-based agent (benchsuite_model_based): random-action data, a dynamics MLP, one-step planning on the pseudo-reward.
default:
  iterations: 40                  # 002 Sec. V-A 4: 40 iterations; each collects 1/40 of the budget's steps (10000 at 400k)
  updates_per_iteration: 1000     # 002 Sec. V-A 4; ours: capped at the steps the iteration collected (inactive at 10000)
  batch_size: 256                 # ours: 002 does not say (the batch size of its BC and DAgger, Sec. V-A 5-6)
  learning_rate: 1.0e-3           # ours: 002 does not say (Adam, MSE on the observation delta)
  net_arch: [256, 256, 256, 256]  # 002 Sec. V-A 4: a 5-layer MLP of hidden size 256 (4 hidden + linear output); ReLU ours
  continuous_candidates: 5000     # 002 Sec. V-A 4: 5000 random actions per step for the continuous interface
