# Behaviour cloning (benchsuite_imitation): the budget's steps are expert steps collected, then `epochs` passes.
default:
  epochs: 100        # 002 Sec. V-A
  batch_size: 256    # 002 Sec. V-A
  learning_rate: 1.0e-3
  entropy_weight: 1.0e-3  # as the imitation library's BC
  net_arch: [64, 64]      # SB3's default MlpPolicy
