# DAgger (benchsuite_imitation): the budget's steps are expert-labelled steps, in rounds.
default:
  beta_rampdown_rounds: 15  # the expert acts with probability 1, 14/15, ... in rounds 1, 2, ...: imitation's
                            # DAggerTrainer default (LinearBetaSchedule(15)); 002 used the library's DAgger
  round_steps: 2000       # 002 Sec. V-A: rollouts of 2000 steps per round
  updates_per_round: 100  # 002 Sec. V-A
  batch_size: 256         # 002 Sec. V-A
  learning_rate: 1.0e-3
  entropy_weight: 1.0e-3  # as the imitation library's BC
  net_arch: [64, 64]      # SB3's default MlpPolicy
