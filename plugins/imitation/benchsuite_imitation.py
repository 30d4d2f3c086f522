"""Behaviour cloning and DAgger (Ross et al., 2011) from a task's expert, on stable-baselines3 policies.

The `imitation` library cannot be installed beside gymnasium 1.x, so these are our own small loops.
Both need the task's ``expert`` capability, ``expert(env) -> action`` on one env's true state
(the drone task's Perfect agent, the cart-pole's LQR), and fit an SB3 ``ActorCriticPolicy`` by
maximum likelihood of the expert's actions (plus a small entropy bonus, as `imitation` does).

* ``bc``: the expert acts for the budget's steps; then ``epochs`` passes over its (obs, action) pairs.
* ``dagger``: rounds of ``round_steps`` steps in which the *learner* acts and the expert labels every
  state it visits; after each round, ``updates_per_round`` minibatch updates on all labels so far.
"""

from __future__ import annotations

import numpy as np

from benchsuite import AlgorithmSpec, hookimpl

HYPERPARAMS = "benchsuite_baselines:hyperparams/{}.yml"


@hookimpl
def benchsuite_register_algorithms(register):
    for algorithm_id, train, summary in (
            ("bc", train_bc, "behaviour cloning of the task's expert"),
            ("dagger", train_dagger, "DAgger: the learner acts, the task's expert labels, rounds of aggregation")):
        register(AlgorithmSpec(id=algorithm_id, train=train, actions={"continuous", "discrete"}, interface=None,
                               requires={"expert"}, hyperparameters=HYPERPARAMS.format(algorithm_id),
                               summary=summary))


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

        obs, actions = th.as_tensor(np.stack(self.obs)), th.as_tensor(np.stack(self.actions))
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
        from benchsuite.policies import SB3Policy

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
    done = 0
    while done < ctx.steps:
        steps = min(hp["round_steps"], ctx.steps - done)
        _run(ctx, steps, lambda env, obs: learner.act(obs, deterministic=False),
             lambda obs, env: learner.add(obs, expert(env)))
        done += steps
        learner.update(hp["updates_per_round"])
        ctx.report(done, learner.as_policy(ctx))
    return learner.as_policy(ctx)
