"""PPO from stable-baselines3 as a benchsuite plugin."""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="ppo", train=train, actions={"continuous", "discrete"},
                           hyperparameters="benchsuite_baselines:hyperparams/ppo.yml",
                           summary="Proximal Policy Optimization (stable-baselines3)"))


def train(ctx):
    from stable_baselines3 import PPO  # heavy imports inside: listing plugins stays instant

    hp = ctx.sb3_hyperparameters()
    env = ctx.make_vec_env(hp.pop("n_envs", 1), normalize=hp.pop("normalize", False), gamma=hp.get("gamma", 0.99))
    model = ctx.sb3_quiet(PPO("MlpPolicy", env, seed=ctx.seed, device="cpu", verbose=0, **hp))
    model.learn(ctx.steps, callback=ctx.sb3_callback())
    return ctx.policy_from_sb3(model)
