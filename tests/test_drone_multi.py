"""Multi-drone mapping: K drones, one shared belief (PettingZoo), its greedy oracle and the team view."""

import copy

import numpy as np
import pytest
from benchsuite_tasks.drone.env import DroneMappingEnv
from benchsuite_tasks.drone.multi import MultiDroneMappingEnv, TeamEnv, greedy_actions, make_team
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test


@pytest.mark.parametrize("options", [{}, {"interface": "continuous", "measurement_noise": 0.05}])
def test_multi_env_passes_pettingzoos_parallel_api_test(options):
    parallel_api_test(MultiDroneMappingEnv({"map": 3}, **options), num_cycles=25)


def test_observations_share_the_belief_and_identify_each_drone():
    env = MultiDroneMappingEnv({"map": 3}, n_drones=3)
    obs, infos = env.reset(seed=0)
    obs, *_ = env.step({"drone_0": 0, "drone_1": 24, "drone_2": 48})
    assert all(o.shape == (3, 7, 7) and o.dtype == np.float32 for o in obs.values())
    np.testing.assert_array_equal(obs["drone_0"][:2], obs["drone_2"][:2])
    assert [float(obs[a][2, 0, 0]) for a in env.possible_agents] == [-1.0, 0.0, 1.0]
    assert (obs["drone_1"][1] == -1.0).sum() == 3  # three cells measured: variance 0


@pytest.mark.parametrize("interface", ["discrete", "continuous"])
def test_the_drones_rewards_sum_to_the_teams_error_reduction(interface):
    env = MultiDroneMappingEnv({"map": 11}, interface=interface, measurement_noise=0.05)
    _, infos = env.reset(seed=0)
    first, total = infos["drone_0"]["map_error"], 0.0
    for i, agent in enumerate(env.possible_agents):
        env.action_space(agent).seed(i)
    while env.agents:
        actions = {a: env.action_space(a).sample() for a in env.agents}
        if env.t % 2:
            actions["drone_1"] = actions["drone_0"]  # collisions (noisy ones, too) must still telescope
        _, rewards, terminations, truncations, infos = env.step(actions)
        total += sum(rewards.values())
        assert not any(terminations.values())
    assert env.t == 20 and all(truncations.values()) and env.agents == []
    assert total == pytest.approx(first - infos["drone_0"]["map_error"])


@pytest.mark.parametrize("interface, first, second", [("discrete", 10, 10),
                                                     ("continuous", [0.05, 0.05], [0.1, 0.08])])  # 2 points, cell (3, 3)
def test_a_drone_measuring_a_cell_another_measured_this_step_gets_nothing(interface, first, second):
    env = MultiDroneMappingEnv({"map": 5}, n_drones=2, interface=interface)
    env.reset(seed=0)
    _, rewards, *_ = env.step({"drone_0": np.asarray(first), "drone_1": np.asarray(second)})
    assert rewards["drone_0"] > 0 and rewards["drone_1"] == 0.0


@pytest.mark.parametrize("options", [{}, {"interface": "continuous", "measurement_noise": 0.1}])
def test_one_drone_retraces_the_single_env(options):
    multi = MultiDroneMappingEnv({"map": 7}, n_drones=1, **options)
    single = DroneMappingEnv({"map": 7}, **options)
    _, infos = multi.reset(seed=3)
    _, info = single.reset(seed=3)
    errors = [(infos["drone_0"]["map_error"], info["map_error"])]
    single.action_space.seed(1)
    for _ in range(20):
        action = single.action_space.sample()
        obs, _, _, _, infos = multi.step({"drone_0": action})
        single_obs, *_, info = single.step(action)
        np.testing.assert_array_equal(obs["drone_0"][:2], single_obs)
        errors.append((infos["drone_0"]["map_error"], info["map_error"]))
    np.testing.assert_allclose(*zip(*errors), rtol=0, atol=1e-12)


@pytest.mark.parametrize("options", [{}, {"interface": "continuous"}, {"action_grid": 14}])
def test_the_greedy_oracle_never_doubles_up_and_beats_a_random_team(options):
    for seed in range(20):
        finals = []
        for oracle in (True, False):
            env = MultiDroneMappingEnv({"map": 1000 + seed}, **options)
            env.reset(seed=0)
            for i, agent in enumerate(env.possible_agents):
                env.action_space(agent).seed(100 * seed + i)
            while env.agents:
                if oracle:
                    actions = greedy_actions(env)
                    points = env.interface.points(list(actions.values()))
                    assert len({tuple(c) for c in env.options.geometry.cell_of(points)}) == len(actions)
                else:
                    actions = {a: env.action_space(a).sample() for a in env.agents}
                _, rewards, _, _, infos = env.step(actions)
                if oracle and env.t <= 16:  # 16 steps x 3 drones = 48 of the 49 cells: each visit is new
                    assert all(r > 0 for r in rewards.values())
            finals.append(infos["drone_0"]["map_error"])
        assert finals[0] <= finals[1] + 1e-9


def test_the_greedy_oracle_equals_the_one_that_simulates_earlier_drones_visits():
    env = MultiDroneMappingEnv({"map": 4}, n_drones=4)
    env.reset(seed=0)
    for _ in range(5):
        sim, picks = copy.deepcopy(env.drones), []
        for _ in env.agents:  # each drone's best cell after the earlier drones' (simulated) visits
            gains = sim.gains(env.interface.centres)[0]
            gains[picks] = -np.inf
            picks.append(int(np.argmax(gains)))
            sim.visit(env.interface.centres[picks[-1:]])
        assert list(greedy_actions(env).values()) == picks
        env.step(dict(zip(env.agents, picks)))


@pytest.mark.parametrize("interface", ["discrete", "continuous"])
def test_team_env_passes_gymnasiums_checker_and_exposes_the_parallel_env(interface):
    env = make_team({"map": 3}, interface=interface)
    check_env(env, skip_render_check=True)
    assert isinstance(env, TeamEnv) and env.observation_space.shape == (3, 3, 7, 7)
    env.unwrapped.set_context({"map": 9})
    _, info = env.reset(seed=0)
    assert env.unwrapped.parallel.context == {"map": 9.0}
    ret, first = 0.0, info["map_error"]
    for t in range(20):
        actions = greedy_actions(env.unwrapped.parallel)
        _, reward, terminated, truncated, info = env.step(np.stack(list(actions.values())))
        ret += reward
        assert not terminated and truncated == (t == 19)
    assert ret == pytest.approx(first - info["map_error"])
