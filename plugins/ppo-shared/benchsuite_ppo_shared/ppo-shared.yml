# stable-baselines3 PPO keyword arguments (plus n_envs, which the plugin consumes) for the one policy all agents share,
# keyed by task family (every version) or task id; `default` applies to every task.
default: {}
drone-mapping-multi: {}  # 002 trains single-drone PPO on SB3's defaults; the team shares them
