"""model-based: runs on both drone interfaces, plans on the pseudo-reward, and its model learns."""

import dataclasses

from benchsuite_model_based import agent as mb
import gymnasium as gym
import numpy as np
import pytest
import torch as th

from benchsuite import plugins
from benchsuite.contexts import context_sets
from benchsuite.hyperparams import hyperparameters
from benchsuite.testing import run_smoke
from benchsuite.training import TrainContext

TASK = "drone-mapping-v0"
OBS = gym.spaces.Box(-1.0, 1.0, (2, 7, 7), dtype=np.float32)
SPACES = {"discrete": gym.spaces.Discrete(49), "continuous": gym.spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)}


@pytest.fixture(autouse=True)
def one_thread():
    """One torch thread, as the suite's cell workers run (two threads on two busy cores crawl)."""
    threads = th.get_num_threads()
    th.set_num_threads(1)
    yield
    th.set_num_threads(threads)


def pseudo_reward(obs):
    return plugins.get_task(TASK).capability("pseudo_reward")(obs)


@pytest.mark.parametrize("interface", ["discrete", "continuous"])
def test_smoke_cell_runs_on_both_interfaces(interface, monkeypatch):
    spec, get = plugins.get_algorithm("model-based"), plugins.get_algorithm
    few = dataclasses.replace(spec, overrides={"continuous_candidates": 200})  # 5000 x 100 episodes: ~1 min a step
    monkeypatch.setattr(plugins, "get_algorithm", lambda name: few if name == "model-based" else get(name))
    (record,) = run_smoke("model-based", task=TASK, interface=interface)
    assert record["interface"] == interface and record["train_steps"] == 200
    assert record["hyperparameters"]["iterations"] == 40 and len(record["curve"]) == 1


def cell_of(features):
    """The hand-made dynamics' cell of each candidate: the one-hot's index, or the point's cell of a 7 x 7 grid."""
    if features.shape[1] == 49:
        return features.argmax(dim=1)
    ij = ((features + 1.0) / 2.0 * 7).long().clamp(0, 6)
    return ij[:, 1] * 7 + ij[:, 0]


def visit_dynamics(obs, features):
    """Visiting a cell makes its variance known (-1 on the observation's scale); nothing else changes."""
    delta = th.zeros(len(obs), len(features), obs.shape[1])
    variance = 49 + cell_of(features)  # channel 1 of the flattened (2, 7, 7)
    delta[:, th.arange(len(features)), variance] = -1.0 - obs[:, variance]
    return delta


@pytest.mark.parametrize("interface", ["discrete", "continuous"])
def test_planner_picks_the_action_whose_predicted_observation_scores_best(interface, monkeypatch):
    model = mb.DynamicsModel(OBS, SPACES[interface], [8], seed=0)
    monkeypatch.setattr(model, "predict_delta", visit_dynamics)
    monkeypatch.setattr(mb, "MAX_ROWS", 5000 if interface == "continuous" else 60)  # several chunks per batch
    planner = mb.Planner(model, SPACES[interface], pseudo_reward, candidates=2000, seed=0)
    obs = np.stack([OBS.sample() for _ in range(7)])
    planner.reset(7)
    actions = planner.act(obs)
    best = obs[:, 1].reshape(7, -1).argmax(axis=1)  # the most uncertain cell gains the most
    assert actions.shape == ((7,) if interface == "discrete" else (7, 2))
    chosen = cell_of(model.features(actions)).numpy()
    assert (chosen == best).all()
    planner.reset(1)
    assert np.array_equal(planner.act(obs[:1]), actions[:1])  # an episode's action ignores the rest of its batch


def test_planner_scores_the_clipped_prediction(monkeypatch):
    def dynamics(obs, features):
        delta = th.zeros(len(obs), len(features), obs.shape[1])
        delta[:, 3, 0] = 100.0  # one mean far past 1: clipped, worth 1/49 of a mean's range
        delta[:, 5, :49] = 0.1  # every mean a little: worth 0.1 / 2
        return delta

    model = mb.DynamicsModel(OBS, SPACES["discrete"], [8], seed=0)
    monkeypatch.setattr(model, "predict_delta", dynamics)
    planner = mb.Planner(model, SPACES["discrete"], pseudo_reward, candidates=0, seed=0)
    assert planner.act(np.zeros((2, 2, 7, 7), dtype=np.float32)).tolist() == [5, 5]


def held_out(ctx, n: int, seed: int):
    """``n`` random transitions in a fresh training env and action stream the model never saw."""
    env, rng = ctx.make_env(3), np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    rows, actions, deltas = [], [], []
    for _ in range(n):
        action = rng.integers(49) if ctx.interface == "discrete" else rng.uniform(-1, 1, 2).astype(np.float32)
        next_obs, _, _, truncated, _ = env.step(action)
        rows.append(obs.reshape(-1)), actions.append(action), deltas.append((next_obs - obs).reshape(-1))
        obs = env.reset()[0] if truncated else next_obs
    return th.as_tensor(np.stack(rows)), np.stack(actions), th.as_tensor(np.stack(deltas))


def test_training_lowers_the_prediction_error_on_held_out_transitions():
    """Discrete: a one-hot names the cell a visit changes. (From the raw 2-vector the model learns
    far slower: 2000 updates on the same data cut its error by under a tenth.)"""
    task, spec = plugins.get_task(TASK), plugins.get_algorithm("model-based")
    protocol = task.protocol("held-out-maps")
    hp = {**hyperparameters(spec, task.id), "iterations": 4, "updates_per_iteration": 150}
    points = []
    ctx = TrainContext(task=task, protocol=protocol, algorithm=spec, budget=task.budget("smoke"), seed=0,
                       steps=2000, contexts=context_sets(task, protocol).train, hyperparameters=hp,
                       interface="discrete", curve_steps=(500, 1000, 1500, 2000),
                       on_curve_point=lambda steps, policy: points.append((steps, policy)))
    untrained = mb.DynamicsModel(ctx.observation_space, ctx.action_space, hp["net_arch"], seed=0)
    planner = mb.train(ctx)
    assert [s for s, _ in points] == [500, 1000, 1500, 2000]
    assert all(p is planner for _, p in points)
    obs, actions, delta = held_out(ctx, 1000, seed=12345)
    with th.no_grad():
        errors = {name: float(((m(obs, m.features(actions)) - delta) ** 2).mean())
                  for name, m in (("untrained", untrained), ("trained", planner.model))}
    no_change = float((delta ** 2).mean())  # predicting that nothing changes
    assert errors["trained"] < 0.5 * min(errors["untrained"], no_change), (errors, no_change)  # seen: 0.007 vs 0.05


def test_model_based_needs_a_pseudo_reward():
    reason = plugins.get_algorithm("model-based").compatible(plugins.get_task("cheetah-v0"))
    assert "needs pseudo_reward" in reason


@pytest.mark.parametrize("interface", ["discrete", "continuous"])
def test_the_split_first_layer_equals_the_network_on_each_pair(interface):
    model = mb.DynamicsModel(OBS, SPACES[interface], [256] * 4, seed=0)
    obs = th.as_tensor(np.stack([OBS.sample() for _ in range(3)]).reshape(3, -1))
    features = model.features(np.stack([SPACES[interface].sample() for _ in range(5)]))
    with th.no_grad():
        pairs = model(obs.repeat_interleave(5, dim=0), features.repeat(3, 1)).reshape(3, 5, -1)
        assert th.allclose(model.predict_delta(obs, features), pairs, atol=1e-5)
