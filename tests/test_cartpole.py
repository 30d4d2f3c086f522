"""The noisy cart-pole against its source (003) and against gymnasium's CartPole physics."""

import dataclasses

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from benchsuite import plugins
from benchsuite_tasks.cartpole import env as cartpole


@pytest.mark.filterwarnings("ignore:.*already returned terminated = True:UserWarning")
def test_physics_match_gymnasium_cartpole_at_full_force():
    ours = cartpole.NoisyCartPoleEnv()
    theirs = gymnasium.make("CartPole-v1").unwrapped
    ours.reset(seed=1)
    theirs.reset(seed=1)
    theirs.state = ours.state.copy()
    for t in range(30):
        push = t % 3 != 0
        ours.step(np.array([10.0 if push else -10.0], np.float32))
        theirs.step(1 if push else 0)
        np.testing.assert_allclose(ours.state, np.asarray(theirs.state), rtol=1e-9, atol=1e-12)


def test_reward_is_003_equation_8():
    assert cartpole.reward(np.array([0.5, 0, 0.3, 0]), 4.0) == pytest.approx(np.cos(0.3) - 0.25 - 1e-4 * 16)


def test_episode_is_200_steps_with_no_early_end_and_uniform_initial_state():
    env = cartpole.NoisyCartPoleEnv()
    obs, _ = env.reset(seed=0)
    assert np.all(np.abs(obs) <= 0.1)
    steps, ended = 0, False
    while not ended:
        _, _, terminated, truncated, _ = env.step(np.array([10.0], np.float32))  # drive it off the track
        assert not terminated
        steps, ended = steps + 1, truncated
    assert steps == 200 and abs(env.state[0]) > 2.4  # far past gymnasium's bound, still running


def test_optional_termination_uses_gymnasiums_thresholds():
    env = cartpole.NoisyCartPoleEnv(terminate_on_failure=True)
    env.reset(seed=0)
    for steps in range(1, 201):
        _, _, terminated, _, _ = env.step(np.array([10.0], np.float32))
        if terminated:
            break
    assert terminated and steps < 200
    assert abs(env.state[0]) > 2.4 or abs(env.state[2]) > 12 * np.pi / 180


def test_v1_is_v0_with_termination_in_both_protocols():
    v0, v1 = plugins.get_task("noisy-cartpole-v0"), plugins.get_task("noisy-cartpole-v1")
    for p0, p1 in zip(v0.protocols, v1.protocols):
        assert p1.env_kwargs == {**p0.env_kwargs, "terminate_on_failure": True}
        assert v1.make_env(protocol=p1).unwrapped.terminate_on_failure
        assert not v0.make_env(protocol=p0).unwrapped.terminate_on_failure
    assert (v1.budgets, v1.interfaces) == (v0.budgets, v0.interfaces)
    unexplained = [dataclasses.replace(p, why="") for p in v1.published]  # v1's card explains its noisy rows
    assert unexplained == list(v0.published) and v1.reported and not v0.reported


def test_force_is_clipped_to_ten():
    env = cartpole.NoisyCartPoleEnv()
    env.reset(seed=0)
    assert env.step(np.array([25.0]))[4]["force"] == 10.0


def test_observation_noise_has_the_protocols_sd_and_the_reward_ignores_it():
    env = plugins.get_task("noisy-cartpole-v0").make_env(protocol=plugins.get_task("noisy-cartpole-v0").protocol("noisy"))
    env.reset(seed=3)
    errors = []
    for _ in range(2000):
        obs, reward, *_ = env.step(np.zeros(1, np.float32))
        errors.append(obs - env.state)
        assert reward == pytest.approx(cartpole.reward(env.state, 0.0))
        if abs(env.state[0]) > 1:
            env.reset()
    assert np.std(errors, axis=0) == pytest.approx([0.05] * 4, rel=0.1)


def test_pd_interface_applies_the_gains_to_the_observation():
    env = cartpole.NoisyCartPoleEnv(interface="pd")
    obs, _ = env.reset(seed=0)
    assert env.action_space.shape == (4,) and env.action_space.high[0] == 300
    gains = np.array([1.0, 2.0, 3.0, 4.0], np.float32)
    expected = float(np.clip(gains @ obs, -10, 10))
    assert env.step(gains)[4]["force"] == pytest.approx(expected)
    assert abs(env.force(np.full(4, 1e6))) == 10.0  # gains clipped to +-300, force to +-10


@pytest.mark.parametrize("interface", ["direct", "pd"])
@pytest.mark.parametrize("protocol", ["noiseless", "noisy"])
def test_plain_gymnasium_id_passes_check_env(protocol, interface):
    import benchsuite.gym  # noqa: F401  (registers benchsuite/<task-id>)

    env = gymnasium.make("benchsuite/noisy-cartpole-v0", protocol=protocol, interface=interface)
    check_env(env.unwrapped)
    assert gymnasium.make("benchsuite.gym:benchsuite/noisy-cartpole-v0").unwrapped.interface == "direct"
    assert env.unwrapped.obs_noise_std == (0.05 if protocol == "noisy" else 0.0)


def test_linear_model_matches_finite_differences():
    model = cartpole.linear_model()
    eps = 1e-6
    a = np.stack([(cartpole.dynamics(eps * e, 0) - cartpole.dynamics(-eps * e, 0)) / (2 * eps) for e in np.eye(4)], 1)
    b = (cartpole.dynamics(np.zeros(4), eps) - cartpole.dynamics(np.zeros(4), -eps)) / (2 * eps)
    np.testing.assert_allclose(model["A"], a, atol=1e-8)
    np.testing.assert_allclose(model["B"][:, 0], b, atol=1e-8)
