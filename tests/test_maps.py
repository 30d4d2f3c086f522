"""Evaluation grids and generalization maps (issue 22): a grid protocol's contexts are its grid, sweeps run it
only when named, and the leaderboard draws a map per row from rescored records."""

import pytest
from helpers import make_task

from benchsuite import leaderboard, planning, plugins
from benchsuite.cell import run_cell
from benchsuite.contexts import context_sets
from benchsuite.errors import BenchsuiteError, UnknownIdError
from benchsuite.leaderboard.maps import map_path
from benchsuite.specs import ContextSpace, Parameter, Protocol


def test_a_grid_protocols_evaluation_contexts_are_its_grid_the_rest_nominal():
    task = plugins.get_task("cheetah-v0")
    protocol = task.protocol("map-gravity-friction")
    contexts = context_sets(task, protocol).eval
    assert protocol.n_eval == len(contexts) == 9 * 7
    assert list(contexts[:2]) == [{"gravity": -30.0, "friction": 0.1, "stiffness": 6.0},  # off the grid: `fixed`
                                  {"gravity": -30.0, "friction": 0.2, "stiffness": 6.0}]
    sweep = context_sets(task, task.protocol("map-stiffness")).eval
    assert [c["stiffness"] for c in sweep] == [2, 3, 4, 6, 8, 11, 14, 17, 20]
    assert all(c["gravity"] == -9.81 and c["friction"] == 0.4 for c in sweep)
    assert context_sets(task, protocol).train == context_sets(task, task.protocol("train-to-test")).train


def test_a_sweep_runs_a_grid_protocol_only_when_named():
    default = planning.plan(["random"], ["cheetah-v0"], budget="smoke").cells
    assert default and not any(c.protocol.startswith("map-") for c in default)
    named = planning.plan(["random"], ["cheetah-v0"], protocols=["map-gravity"], budget="smoke").cells
    assert [c.protocol for c in named] == ["map-gravity"]


def test_a_grid_must_name_the_tasks_parameters_and_hold_values():
    space = ContextSpace((Parameter("g", 1.0, train=(0, 1), test=(1, 2)),))
    with pytest.raises(UnknownIdError, match="did you mean 'g'"):
        make_task(context_space=space, protocols=(Protocol("m", "m", grid={"gg": (1, 2)}),))
    with pytest.raises(UnknownIdError, match="did you mean 'g'"):
        make_task(context_space=space, protocols=(Protocol("m", "m", grid={"g": (1,)}, fixed={"h": 1}),))
    with pytest.raises(BenchsuiteError, match="at least one finite value"):
        Protocol("m", "m", grid={"g": ()})
    with pytest.raises(BenchsuiteError, match="give a grid"):
        Protocol("m", "m", fixed={"g": 1.0})
    with pytest.raises(BenchsuiteError, match="give a grid"):
        Protocol("m", "m", pool={"g": (1.0, 2.0)})
    with pytest.raises(UnknownIdError, match="did you mean 'g'"):
        make_task(context_space=space, protocols=(Protocol("m", "m", grid={"g": (1,)}, pool={"gx": (1, 2)}),))
    with pytest.raises(BenchsuiteError, match="only grids set has no default"):
        Parameter("h", 1.0, train=(0, 1), test=(0, 1), randomized=False)
    grid_only = ContextSpace((*space.parameters, Parameter("h", None, train=(0, 1), test=(0, 1), randomized=False)))
    task = make_task(context_space=grid_only, protocols=(Protocol("r", "r", train="train", eval="test", n_train=3),
                                                         Protocol("m", "m", grid={"h": (0.5,)})))
    assert all(set(c) == {"g"} for c in context_sets(task, task.protocol("r")).train)  # never drawn
    assert list(context_sets(task, task.protocol("m")).eval) == [{"g": 1.0, "h": 0.5}]


def test_the_leaderboard_draws_a_map_per_row_from_rescored_records(tmp_path):
    record = run_cell(planning.Cell("cheetah-v0", "train-to-test", "ppo", "smoke", 0), policy_dir=tmp_path)
    rescored = [run_cell(planning.rescore_source(record, p, tmp_path)) for p in ("map-gravity", "map-gravity-friction")]
    assert all(r["status"] == "ok" for r in rescored) and rescored[1]["n_eval_contexts"] == 63
    files = leaderboard.render([record, *rescored])
    path = map_path("cheetah-v0", "smoke", "ppo", "train-to-test")
    assert path in files and "gravity sweep" in files[path] and "gravity x friction" in files[path]
    assert f"![generalization map: the score across the evaluation grids]({path})" in files["README.md"]  # with the
    assert f"| [map]({path}) |" in files["README.md"]  # task's plots, and linked from its row
    assert len(leaderboard.build_rows([record, *rescored])) == len(leaderboard.build_rows([record]))


def test_cartpoles_noise_sweep_sets_the_level_per_context_and_marks_where_the_policy_trained(tmp_path):
    task = plugins.get_task("noisy-cartpole-v0")
    contexts = context_sets(task, task.protocol("map-noise")).eval
    assert [c["obs_noise_std"] for c in contexts] == [0, 0.01, 0.02, 0.035, 0.05, 0.075, 0.1, 0.15, 0.2]
    noisy = context_sets(task, task.protocol("noisy"))  # its level stays its env option: its contexts, and the
    assert list(noisy.eval) == [{}] and noisy.eval_hash == "dc319e55e9aae2ea"  # recorded runs' hash, unchanged
    env = task.make_env(contexts[-1], protocol=task.protocol("noisy"))
    assert env.unwrapped.obs_noise_std == 0.2
    env.unwrapped.set_context({})
    assert env.unwrapped.obs_noise_std == 0.05
    record = run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0), policy_dir=tmp_path)
    rescored = run_cell(planning.rescore_source(record, "map-noise", tmp_path))
    assert rescored["status"] == "ok" and len(rescored["episodes"]) == 9 * 2
    svg = leaderboard.render([record, rescored])[map_path("noisy-cartpole-v0", "smoke", "lqr", "noisy")]
    assert "obs_noise_std sweep" in svg and "trained at 0.05" in svg and "training range" not in svg


def test_a_drone_family_point_pools_its_maps_and_the_maps_variances_are_the_familys(tmp_path):
    task = plugins.get_task("drone-mapping-v0")
    protocol = task.protocol("map-families")
    contexts = context_sets(task, protocol).eval
    assert protocol.n_eval == len(contexts) == 8 * 10 and protocol.pooled == 10
    assert [c["peak_variance"] for c in contexts[9:11]] == [1.5, 3.0] and contexts[0]["map"] == contexts[10]["map"]
    env = task.make_env(contexts[10], interface="discrete")
    env.reset(seed=0)
    assert (env.unwrapped.drones.variances == 3.0).all()
    env.unwrapped.set_context({"map": contexts[10]["map"]})  # held-out-maps' contexts: the seed's own variances
    env.reset(seed=0)
    assert len(set(env.unwrapped.drones.variances.ravel())) > 1
    record = run_cell(planning.Cell("drone-mapping-v0", "held-out-maps", "ppo", "smoke", 0), policy_dir=tmp_path)
    rescored = run_cell(planning.rescore_source(record, "map-families", tmp_path))
    assert rescored["status"] == "ok" and len(rescored["episodes"]) == 80
    svg = leaderboard.render([record, rescored])[map_path("drone-mapping-v0", "smoke", "ppo", "held-out-maps")]
    assert "peak_variance sweep" in svg and "each point pools 10 contexts" in svg
