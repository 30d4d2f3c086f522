"""The Ray executor: the same records as the local pool, and a dying or hanging worker fails only its cell."""

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from benchsuite import executor, planning, runner, sandbox
from benchsuite.cell import run_cell
from benchsuite.errors import BenchsuiteError
from benchsuite.store import Store
from helpers import BIN, add_algorithm

ray = pytest.importorskip("ray")
from benchsuite import ray_executor  # noqa: E402

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("ray")]  # one worker, one Ray instance at a time
TIMINGS = ("started_at", "wall_time_s", "curve_eval_s", "curve_wall_s", "cpu_time_s")


@pytest.fixture(scope="module")
def local_ray():
    """One local Ray instance with 2 CPUs for the module; execute() uses it and leaves it running."""
    ray_executor.start_local(2)
    yield
    ray.shutdown()


class Recorder(executor.NullReporter):
    def __init__(self):
        self.calls = []

    def started(self, run):
        self.calls.append(("started", run.cell.key))

    def progress(self, run):
        self.calls.append(("progress", run.cell.key))

    def finished(self, run, result):
        self.calls.append(("finished", run.cell.key))


def _untimed(record: dict) -> dict:
    return {**record, "provenance": {k: v for k, v in record["provenance"].items() if k not in TIMINGS}}


def test_a_ray_sweep_gives_the_records_of_the_local_pool(local_ray, tmp_path):
    cells = planning.plan(["lqr", "random", "sac"], ["noisy-cartpole-v0"], budget="smoke", seeds=[0, 1]).cells
    on_ray, local, reporter = Store(tmp_path / "ray.sqlite"), Store(tmp_path / "local.sqlite"), Recorder()
    summary = ray_executor.execute(cells, on_ray.put, workers=2, reporter=reporter)
    runner.execute(cells, local.put, workers=2)
    failed = {r["key"]: r.get("error") for r in on_ray.runs(status="failed")}  # once seen in CI, not reproduced
    assert summary.all_ok and summary.ok == len(cells) == 12, failed
    assert [_untimed(r) for r in on_ray.runs()] == [_untimed(r) for r in local.runs()]
    assert {k for kind, k in reporter.calls if kind == "finished"} == {c.key for c in cells}
    assert {k for kind, k in reporter.calls if kind == "progress"} == {c.key for c in cells if c.algorithm == "sac"}


def test_a_dying_or_hanging_worker_fails_only_its_cell_and_a_retry_can_save_it(local_ray, tmp_path):
    cells = planning.plan(["lqr", "random"], ["noisy-cartpole-v0"], budget="smoke", seeds=[0]).cells
    dies, dies_once, hangs = (c.key for c in cells[:3])
    marker = tmp_path / "died-once"

    def run(cell, send, media_dir):  # a nested function: Ray ships it by value
        if cell.key == dies or (cell.key == dies_once and not marker.exists()):
            marker.touch()
            os._exit(1)
        if cell.key == hangs:
            time.sleep(600)
        return run_cell(cell, send, media_dir)

    store = Store(tmp_path / "ray.sqlite")
    summary = ray_executor.execute(cells, store.put, workers=2, timeout=30, retries=1, memory_mb=512, run=run)
    records = {r["key"]: r for r in store.runs()}
    assert len(records) == len(cells) == 4 and sorted(summary.failed) == sorted([dies, hangs])
    assert records[dies]["status"] == "failed"
    assert "WorkerCrashedError" in records[dies]["error"] and "2 attempts" in records[dies]["error"]
    assert records[hangs]["status"] == "timeout" and "timeout of 30 s" in records[hangs]["error"]
    assert records[dies_once]["status"] == records[cells[3].key]["status"] == "ok"


def test_an_algorithm_registered_only_in_this_process_is_refused_before_ray_starts():
    add_algorithm("in-process", lambda ctx: None, trains=False)
    cells = planning.plan(["in-process"], ["noisy-cartpole-v0"], budget="smoke").cells
    with pytest.raises(BenchsuiteError, match="'in-process' is registered in this process only"):
        ray_executor.execute(cells, lambda record: None)


def test_without_ray_the_executor_names_the_install_command(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray -> ImportError
    with pytest.raises(BenchsuiteError, match=r"pip install 'benchsuite\[ray\]'"):
        ray_executor.execute([], lambda record: None)


def _alive(pid: int) -> bool:
    try:
        return "\nState:\tZ" not in Path(f"/proc/{pid}/status").read_text()  # a zombie is dead, not yet reaped
    except FileNotFoundError:
        return False


def test_a_ray_cell_is_contained_as_a_local_one(tmp_path):
    """tests/data/hostile_plugins' evil-escape starts a process to outlive its cell and deletes its working
    folder; evil-hog allocates 8 GB. On Ray as in the local pool: the process dies with its cell, the user's
    folder keeps its files, and the hog fails with the memory limit as its reason."""
    hostile = Path(__file__).parent / "data" / "hostile_plugins"
    marker = tmp_path / "marker"
    env = {**os.environ, "HOSTILE_MARKER": str(marker), sandbox.WRITABLE: str(tmp_path),  # the marker's folder
           "PYTHONPATH": os.pathsep.join(filter(None, [str(hostile), os.environ.get("PYTHONPATH")]))}
    (tmp_path / "precious.txt").write_text("keep me")
    sweep = subprocess.run([str(BIN / "benchsuite"), "evaluate", "--executor", "ray", "--workers", "2",
                            "--plugin", "evil-escape,evil-hog", "--task", "noisy-cartpole-v0", "--protocol",
                            "noiseless", "--budget", "smoke", "--memory-limit", "3000", "--store", "results.sqlite"],
                           cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
    assert sweep.returncode == 1, sweep.stderr[-2000:]  # the hog's cell failed
    records = {r["algorithm"]: r for r in Store(tmp_path / "results.sqlite").runs()}
    assert records["evil-escape"]["status"] == "ok"
    assert records["evil-hog"]["status"] == "failed"
    assert "cell exceeded its memory limit of 3000 MB" in records["evil-hog"]["error"]
    assert (tmp_path / "precious.txt").read_text() == "keep me"
    pids = [int(p) for p in Path(f"{marker}.pids").read_text().split()]
    assert pids and not any(_alive(pid) for pid in pids)
