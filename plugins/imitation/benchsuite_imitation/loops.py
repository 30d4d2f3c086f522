"""Behaviour cloning and DAgger's loops, on an SB3 policy (the package's docstring describes both)."""

from __future__ import annotations

import numpy as np


class Learner:
    """An SB3 ActorCriticPolicy fitted to labelled (observation, action) pairs."""

    def __init__(self, ctx):
        import torch as th
        from stable_baselines3.common.policies import ActorCriticPolicy

        hp = ctx.hyperparameters
        th.manual_seed(ctx.seed)
        self.policy = ActorCriticPolicy(ctx.observation_space, ctx.action_space, lambda _: hp["learning_rate"],
                                        net_arch=list(hp["net_arch"]))
        self.batch_size, self.entropy_weight = hp["batch_size"], hp["entropy_weight"]
        self.rng = np.random.default_rng(ctx.seed)
        self.obs, self.actions = [], []

    def add(self, obs, action) -> None:
        self.obs.append(np.asarray(obs, dtype=np.float32))
        self.actions.append(np.asarray(action))

    def update(self, n_updates: int) -> float:
        """``n_updates`` minibatch steps on everything added so far; returns the last loss."""
        import torch as th
        from gymnasium import spaces

        obs, actions = th.as_tensor(np.stack(self.obs)), np.stack(self.actions)
        if isinstance(self.policy.action_space, spaces.Box):  # SB3's Gaussian takes flat action vectors (a
            actions = actions.reshape(len(actions), -1)      # team's joint (3, 2) move: 6 numbers)
        actions = th.as_tensor(actions)
        self.policy.set_training_mode(True)
        loss = float("nan")
        for _ in range(n_updates):
            rows = th.as_tensor(self.rng.integers(len(obs), size=min(self.batch_size, len(obs))))
            _, log_prob, entropy = self.policy.evaluate_actions(obs[rows], actions[rows])
            batch_loss = -log_prob.mean() - self.entropy_weight * entropy.mean()
            self.policy.optimizer.zero_grad()
            batch_loss.backward()
            self.policy.optimizer.step()
            loss = batch_loss.item()
        self.policy.set_training_mode(False)
        return loss

    def epochs(self, n: int) -> int:
        """Updates making ``n`` passes over the data."""
        return n * -(-len(self.obs) // self.batch_size)

    def act(self, obs, deterministic: bool) -> np.ndarray:
        return self.policy.predict(np.asarray(obs, dtype=np.float32), deterministic=deterministic)[0]

    def as_policy(self, ctx):
        from benchsuite.sb3 import SB3Policy

        return SB3Policy(self.policy, deterministic=ctx.algorithm.deterministic_eval)


def _run(ctx, steps: int, choose, on_step) -> None:
    """``steps`` steps in one training env: ``choose(env, obs)`` acts, ``on_step(obs, env)`` sees each
    state before the action (the expert labels it there)."""
    env = ctx.make_env()
    obs, _ = env.reset(seed=ctx.seed)
    for _ in range(steps):
        on_step(obs, env)
        obs, _, terminated, truncated, _ = env.step(choose(env, obs))
        if terminated or truncated:
            obs, _ = env.reset()
    env.close()


def train_bc(ctx):
    expert, learner = ctx.capability("expert"), Learner(ctx)
    labelled = []
    _run(ctx, ctx.steps, lambda env, obs: labelled[-1],
         lambda obs, env: (labelled.append(expert(env)), learner.add(obs, labelled[-1])))
    ctx.report(ctx.steps)
    learner.update(learner.epochs(ctx.hyperparameters["epochs"]))
    policy = learner.as_policy(ctx)
    ctx.report(ctx.steps, policy)
    return policy


def train_dagger(ctx):
    expert, learner, hp = ctx.capability("expert"), Learner(ctx), ctx.hyperparameters
    mixing, label, done, round_number = np.random.default_rng([ctx.seed, 1]), [None], 0, 0

    def label_state(obs, env) -> None:
        label[0] = expert(env)
        learner.add(obs, label[0])

    while done < ctx.steps:
        steps, expert_acts = min(hp["round_steps"], ctx.steps - done), beta(hp["beta_rampdown_rounds"], round_number)
        _run(ctx, steps, lambda env, obs: label[0] if mixing.random() < expert_acts
             else learner.act(obs, deterministic=False), label_state)
        done, round_number = done + steps, round_number + 1
        learner.update(hp["updates_per_round"])
        ctx.report(done, learner.as_policy(ctx))
    return learner.as_policy(ctx)


def beta(rampdown_rounds: int, round_number: int) -> float:
    """The probability that the expert acts in round ``round_number`` (from 0): `imitation`'s
    LinearBetaSchedule, 1 at first, then down to 0 over ``rampdown_rounds`` rounds; 0 rounds: 0 throughout."""
    if rampdown_rounds <= 0:
        return 0.0
    return min(1.0, max(0.0, (rampdown_rounds - round_number) / rampdown_rounds))
