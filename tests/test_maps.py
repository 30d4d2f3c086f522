"""Evaluation grids and generalization maps (issue 22): a grid protocol's contexts are its grid, sweeps run it
only when named, and the leaderboard draws a map per row from rescored records."""

import pytest
from helpers import make_task

from benchsuite import leaderboard, plugins, runner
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
    default = runner.plan(["random"], ["cheetah-v0"], budget="smoke").cells
    assert default and not any(c.protocol.startswith("map-") for c in default)
    named = runner.plan(["random"], ["cheetah-v0"], protocols=["map-gravity"], budget="smoke").cells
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


def test_the_leaderboard_draws_a_map_per_row_from_rescored_records(tmp_path):
    record = runner.run_cell(runner.Cell("cheetah-v0", "train-to-test", "ppo", "smoke", 0), policy_dir=tmp_path)
    rescored = [runner.run_cell(runner.rescore_source(record, p, tmp_path)) for p in ("map-gravity", "map-gravity-friction")]
    assert all(r["status"] == "ok" for r in rescored) and rescored[1]["n_eval_contexts"] == 63
    files = leaderboard.render([record, *rescored])
    path = map_path("cheetah-v0", "smoke", "ppo", "train-to-test")
    assert path in files and "gravity sweep" in files[path] and "gravity x friction" in files[path]
    assert f"]({path})" in files["README.md"]  # shown with the task's plots
    assert len(leaderboard.build_rows([record, *rescored])) == len(leaderboard.build_rows([record]))
