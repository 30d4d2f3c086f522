"""drone-mapping-v0 (002): the map generator, the belief and reward, the vector env, the expert."""

import gymnasium
import numpy as np
import pytest
from benchsuite_tasks.drone.env import DroneMappingEnv, DroneMappingVectorEnv
from benchsuite_tasks.drone.experts import perfect_action
from benchsuite_tasks.drone.world import Drones, mixture_parameters
from gymnasium.utils.env_checker import check_env
from helpers import run_cli

from benchsuite import plugins
from benchsuite.contexts import context_sets
from benchsuite.store import Store

TASK = "drone-mapping-v0"


def brute_force_error(drones: Drones, row: int = 0) -> float:
    g = drones.geometry
    belief = np.kron(drones.mean[row], np.ones((g.points_per_cell, g.points_per_cell)))
    return float(np.linalg.norm(belief - drones.truth(row)))


def test_maps_are_four_gaussians_with_variances_in_range_scaled_to_half_one():
    means, variances = mixture_parameters(range(2000))
    assert means.shape == variances.shape == (2000, 4, 2)
    assert ((0 <= means) & (means <= 20)).all() and ((3 <= variances) & (variances <= 15)).all()
    assert abs(means.mean() - 10) < 0.3 and abs(variances.mean() - 9) < 0.2  # uniform: the ranges' middles
    assert means.min() < 0.1 and variances.max() > 14.9
    drones = Drones(3)
    drones.load_maps(np.arange(3), [1, 2, 3])
    for row in range(3):
        truth = drones.truth(row)
        assert truth.min() == pytest.approx(0.5) and truth.max() == pytest.approx(1.0)
        np.testing.assert_allclose(drones.sum_y[row], truth.reshape(7, 10, 7, 10).sum(axis=(1, 3)))
    again = Drones(1)
    again.load_maps(np.array([0]), [2])
    np.testing.assert_array_equal(again.truth(0), drones.truth(1))  # a map is a function of its seed


def test_a_visit_sets_its_cell_and_only_its_cell_and_the_error_stays_exact():
    drones = Drones(1)
    drones.load_maps(np.array([0]), [7])
    assert not drones.mean.any() and drones.var.all()
    assert drones.map_error()[0] == pytest.approx(brute_force_error(drones))
    xy = np.array([[3.0, 15.0]])  # x = 3, y = 15: row 5, column 1 of the 7 x 7 grid
    drones.visit(xy)
    (r, c), = drones.position
    assert (r, c) == (5, 1) and drones.var[0, 5, 1] == 0 and drones.var.sum() == 48
    assert drones.mean[0, 5, 1] == pytest.approx(drones.value_at_many(xy)[0, 0])
    assert np.count_nonzero(drones.mean) == 1
    assert drones.map_error()[0] == pytest.approx(brute_force_error(drones))


def test_rewards_telescope_to_the_error_reduction():
    env = DroneMappingEnv({"map": 11})
    _, info = env.reset(seed=0)
    first, total = info["map_error"], 0.0
    env.action_space.seed(0)
    for _ in range(20):
        _, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += reward
        assert not terminated
    assert truncated and total == pytest.approx(first - info["map_error"])


@pytest.mark.parametrize("options", [{}, {"interface": "continuous"}, {"view": "centered"},
                                     {"measurement_noise": 0.1}])
def test_single_env_passes_gymnasiums_checker(options):
    check_env(DroneMappingEnv({"map": 3}, **options), skip_render_check=True)


def test_centered_view_puts_the_drone_in_the_middle_and_pads_outside_the_world():
    env = DroneMappingEnv({"map": 3}, view="centered")
    env.reset(seed=0)
    obs, *_ = env.step(0)  # the corner cell (0, 0)
    assert obs[1, 3, 3] == -1.0 and obs[0, 3, 3] > 0  # variance 0, mean measured, at the centre
    assert (obs[:, :3, :] == -1.0).all() and (obs[:, :, :3] == -1.0).all()  # off the world


def test_noise_perturbs_measurements_and_is_seeded():
    a, b = (DroneMappingEnv({"map": 5}, measurement_noise=0.2) for _ in range(2))
    a.reset(seed=1), b.reset(seed=1)
    plain = DroneMappingEnv({"map": 5})
    plain.reset(seed=1)
    assert a.step(24)[0][0, 3, 3] == b.step(24)[0][0, 3, 3] != plain.step(24)[0][0, 3, 3]


@pytest.mark.parametrize("options", [{}, {"interface": "continuous", "measurement_noise": 0.05},
                                     {"view": "centered"}])
def test_vector_env_matches_single_envs_step_for_step(options):
    n, maps, seeds = 4, [101, 102, 103, 104], [10, 11, 12, 13]
    vector = DroneMappingVectorEnv(n, maps=maps, **options)
    singles = [DroneMappingEnv({"map": m}, **options) for m in maps]
    obs, info = vector.reset(seed=seeds, options={"maps": maps})
    for i, env in enumerate(singles):
        single_obs, single_info = env.reset(seed=seeds[i])
        np.testing.assert_allclose(obs[i], single_obs)
        assert info["map_error"][i] == pytest.approx(single_info["map_error"])
    vector.action_space.seed(0)
    for _ in range(20):
        actions = vector.action_space.sample()
        obs, rewards, terminated, truncated, info = vector.step(actions)
        for i, env in enumerate(singles):
            single_obs, reward, _, single_truncated, single_info = env.step(actions[i])
            np.testing.assert_allclose(obs[i], single_obs)
            assert rewards[i] == pytest.approx(reward) and truncated[i] == single_truncated
    assert truncated.all()
    obs, rewards, *_ = vector.step(vector.action_space.sample())  # next-step autoreset: fresh episodes
    assert (vector.drones.var == 1.0).all() and not rewards.any() and not vector.t.any()


def test_the_expert_is_never_beaten_by_random_on_the_evaluation_maps():
    task = plugins.get_task(TASK)
    maps = context_sets(task, task.protocol("held-out-maps")).eval
    rng = np.random.default_rng(0)
    for context in maps:
        finals = []
        for act in (perfect_action, lambda env: int(rng.integers(49))):
            env = DroneMappingEnv(context)
            env.reset(seed=0)
            for _ in range(20):
                *_, info = env.step(act(env))
            finals.append(info["map_error"])
        assert finals[0] <= finals[1] + 1e-9


def test_evaluation_maps_are_100_fixed_and_disjoint_from_training():
    task = plugins.get_task(TASK)
    protocol = task.protocol("held-out-maps")
    sets = context_sets(task, protocol)
    assert len(sets.eval) == 100 and sets.eval_hash == context_sets(task, protocol).eval_hash
    train_maps = {int(c["map"]) for c in sets.train}
    assert not train_maps & {int(c["map"]) for c in sets.eval}


def test_gymnasium_registration_and_both_interfaces():
    import benchsuite.gym  # noqa: F401

    env = gymnasium.make(f"benchsuite/{TASK}", interface="continuous")
    assert env.action_space.shape == (2,)
    assert plugins.get_task(TASK).action_kind("discrete") == "discrete"


def test_cli_scores_random_and_the_expert_on_both_interfaces_as_rows_of_their_own(tmp_path):
    db = tmp_path / "runs.sqlite"
    result = run_cli("evaluate", "--plugin", "random,expert", "--task", TASK, "--interface",
                     "discrete,continuous", "--budget", "smoke", "--store", str(db))
    assert result.returncode == 0, result.stderr
    runs = {r["key"].split("/")[2]: r for r in Store(db).runs()}
    assert sorted(runs) == ["expert", "expert@continuous", "random", "random@continuous"]
    assert runs["expert"]["regime"] == "privileged" and runs["random@continuous"]["interface"] == "continuous"
    assert runs["expert"]["metrics"]["final_map_error"] < runs["random"]["metrics"]["final_map_error"]
    assert len(runs["random"]["episodes"][0]["trace"]["map_error"]) == 21


def test_an_unknown_interface_suggests_the_nearest():
    result = run_cli("evaluate", "--plugin", "random", "--task", TASK, "--interface", "discret", "--budget", "smoke")
    assert result.returncode == 2 and "did you mean 'discrete'" in result.stderr


def test_dqn_like_algorithms_are_told_which_interface_fits():
    from benchsuite import AlgorithmSpec

    task = plugins.get_task(TASK)
    dqn = AlgorithmSpec("dqn-like", train=print, actions={"discrete"}, interface=None)
    assert dqn.default_interface(task) == "discrete" and dqn.compatible(task) is None
    assert "continuous actions" in dqn.compatible(task, "continuous")
