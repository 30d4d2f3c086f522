"""Runner-owned evaluation, determinism, and failures that stay inside their own cell."""

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest

from benchsuite import Budget, Policy, planning, plugins, runner
from benchsuite.cell import run_cell
from benchsuite.evaluation import spread
from benchsuite.store import Store
from helpers import ConstantPolicy, ThrowawayPlugin, add_algorithm, toy_task

CELL = planning.Cell("noisy-cartpole-v0", "noiseless", "lqr", "smoke", 0)
RECORDED = ("metrics", "episodes", "curve", "train_contexts_hash", "eval_contexts_hash")


def test_a_record_carries_scores_contexts_and_provenance():
    record = run_cell(CELL)
    assert record["status"] == "ok" and record["key"] == CELL.key
    assert len(record["episodes"]) == 2 and set(record["metrics"]) == {"return", "episode_length"}
    assert record["provenance"]["task_plugin"].startswith("benchsuite==")
    assert record["provenance"]["packages"]["gymnasium"]
    assert record["train_contexts_hash"] and record["eval_contexts_hash"]


def test_same_seed_twice_gives_identical_metrics_and_another_seed_does_not():
    sac = planning.Cell("noisy-cartpole-v0", "noisy", "sac", "smoke", 0)
    first, again = run_cell(sac), run_cell(sac)
    assert first["status"] == "ok", first["error"]
    assert {k: first[k] for k in RECORDED} == {k: again[k] for k in RECORDED}
    other = run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "sac", "smoke", 1))
    assert other["metrics"] != first["metrics"]


def test_checkpoints_give_a_learning_curve_against_steps_and_wall_time():
    record = run_cell(planning.Cell("noisy-cartpole-v0", "noiseless", "sac", "smoke", 0))
    assert [p["step"] for p in record["curve"]] == [150, 300]
    walls, spent, total = (record["provenance"][k] for k in ("curve_wall_s", "curve_eval_s", "wall_time_s"))
    assert len(walls) == 2 and 0 < walls[0] < walls[1] < total and 0 < spent < total


def test_contexts_spread_evenly_one_from_each_slice():
    assert spread(100, 5) == [10, 30, 50, 70, 90]
    assert [i // 10 for i in spread(80, 8)] == list(range(8))  # a grid of 8 points x 10 maps: one from each
    assert spread(3, None) == spread(3, 7) == [0, 1, 2]


def test_a_budget_s_curve_contexts_are_a_subset_and_keep_their_episode_seeds():
    task = toy_task(budgets=(Budget("smoke", steps=100, eval_episodes=1, curve_points=1, curve_episodes=1,
                                    curve_contexts=1),))
    plugins.suite().add_plugin(ThrowawayPlugin(task), "test-toy")

    def train(ctx):
        ctx.report(ctx.steps, ConstantPolicy(0.3))
        return ConstantPolicy(0.3)

    add_algorithm("curvy", train)
    record = run_cell(planning.Cell(task.id, "train-to-test", "curvy", "smoke", 0))
    assert record["status"] == "ok", record.get("error")
    final = {e["context"]: e["ret"] for e in record["episodes"]}
    assert len(final) == 2 and final[0] != final[1]
    assert record["provenance"]["curve_contexts"] == 1
    assert record["curve"][0]["value"] == final[spread(2, 1)[0]]  # the same policy, the same episode seed


def test_the_plugin_only_ever_sees_training_contexts():
    seen = {}

    def train(ctx):
        seen["contexts"], seen["attrs"] = ctx.contexts, set(vars(ctx))
        return ConstantPolicy(0.0)

    add_algorithm("peek", train, trains=False)
    record = run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "peek", "smoke", 0), isolated=False)  # ``seen``
    assert record["status"] == "ok"
    assert not any("eval" in name for name in seen["attrs"])


def test_a_plugin_that_raises_fails_only_its_cell(store_path):
    def train(ctx):
        raise RuntimeError("boom in train")

    add_algorithm("broken", train)
    store = Store(store_path)
    cells = planning.plan(["broken", "lqr"], ["noisy-cartpole-v0"], protocols=["noiseless"], budget="smoke").cells
    summary = runner.execute(cells, store.put, workers=2)
    assert summary.ok == 1 and summary.failed == [cells[0].key] and cells[0].algorithm == "broken"
    failed = store.get(summary.failed[0])
    assert failed["status"] == "failed" and "boom in train" in failed["error"]


def _leave_a_temporary_file() -> None:
    Path(tempfile.mkstemp(prefix="left-by-the-plugin-")[1]).write_text("x")


def test_a_worker_that_dies_or_hangs_fails_only_its_cell_and_leaves_no_files(store_path, tmp_path, monkeypatch):
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    (tmp_path / "tmp").mkdir()
    add_algorithm("dies", lambda ctx: (_leave_a_temporary_file(), os._exit(3)))
    add_algorithm("hangs", lambda ctx: (_leave_a_temporary_file(), time.sleep(60)))
    store = Store(store_path)
    cells = planning.plan(["dies", "hangs", "lqr"], ["noisy-cartpole-v0"], protocols=["noiseless"],
                          budget="smoke").cells
    summary = runner.execute(cells, store.put, workers=3, timeout=10)  # room for lqr on a loaded machine
    assert summary.ok == 1
    assert "exit code 3" in store.get(cells[0].key)["error"]
    hung = store.get(cells[1].key)
    assert hung["status"] == "timeout" and "timeout of 10 s" in hung["error"]
    assert list((tmp_path / "tmp").iterdir()) == []  # the killed cells' folders and temporary files are gone


def test_a_policy_that_is_not_a_policy_is_a_clear_failure():
    add_algorithm("nopolicy", lambda ctx: 42, trains=False)
    record = run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "nopolicy", "smoke", 0))
    assert record["status"] == "failed" and "must return a benchsuite Policy" in record["error"]


@pytest.mark.parametrize("act, reason", [
    (lambda obs: np.full((len(obs), 1), np.nan), "non-finite actions (NaN or inf) at step 0"),
    (lambda obs: np.zeros((len(obs), 3)), "actions of shape (2, 3) at step 0; the suite expects (2, 1)"),
    (lambda obs: np.zeros(1), "actions of shape (1,)"),
])
def test_a_policy_with_nan_or_misshapen_actions_fails_its_cell_with_the_reason(act, reason):
    class Broken(Policy):
        def act(self, obs):
            return act(obs)

    add_algorithm("broken", lambda ctx: Broken(), trains=False)
    record = run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "broken", "smoke", 0))
    assert record["status"] == "failed" and reason in record["error"] and "PolicyError" in record["error"]


def test_plan_skips_recorded_cells_and_reports_incompatible_pairs():
    add_algorithm("discrete-only", lambda ctx: None, actions={"discrete"})
    plan = planning.plan(["lqr", "discrete-only"], ["noisy-cartpole-v0"], budget="smoke", seeds=[0, 1],
                         done={CELL.key})
    assert [c.key for c in plan.recorded] == [CELL.key]
    assert len(plan.cells) == 3
    assert plan.incompatible[0][0] == "discrete-only" and "discrete" in plan.incompatible[0][2]


def test_unknown_ids_in_a_plan_are_errors():
    from benchsuite.errors import UnknownIdError

    with pytest.raises(UnknownIdError, match="did you mean 'lqr'"):
        planning.plan(["lqrr"], ["noisy-cartpole-v0"])


def test_a_broken_hyperparameter_file_fails_the_plan_not_the_cells(tmp_path):
    from benchsuite.errors import BenchsuiteError

    add_algorithm("badhp", lambda ctx: ConstantPolicy(0.0), hyperparameters={"default": "not a mapping"})
    with pytest.raises(BenchsuiteError, match="must map task ids"):
        planning.plan(["badhp"], ["noisy-cartpole-v0"])


def test_a_cell_goes_to_the_core_with_the_fewest_cells_kept_there():
    assert runner.idlest_core({0, 1}, {0: 2}, here=0) == 1  # two sweeps side by side: the second takes core 1
    assert runner.idlest_core({0, 1}, {0: 1, 1: 1}, here=1) == 1  # a tie: where the kernel put it
    assert runner.idlest_core({2, 3}, {0: 5}, here=0) == 2  # only allowed cores


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_the_scan_counts_a_process_kept_on_one_core():
    core = min(os.sched_getaffinity(0))
    before = runner.pinned_processes().get(core, 0)
    child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        os.sched_setaffinity(child.pid, {core})
        assert runner.pinned_processes().get(core, 0) == before + 1
    finally:
        child.kill()
        child.wait()
