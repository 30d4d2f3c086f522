"""Hostile plugins: whatever a plugin's code sends from its worker, the parent stores only a record that
answers for that worker's own cell (issue 20's trust boundary; evaluation out of the plugin's process
is still to come)."""

import gc
import subprocess
import time
from multiprocessing.connection import Connection
from pathlib import Path

import pytest

from benchsuite import runner
from benchsuite.store import Store
from helpers import ConstantPolicy, add_algorithm

LQR = runner.Cell("noisy-cartpole-v0", "noiseless", "lqr", "smoke", 0)


def _pipe() -> Connection:
    """The worker's end of its pipe to the parent, as a plugin's code can find it."""
    return next(o for o in gc.get_objects() if isinstance(o, Connection) and not o.closed and o.writable)


def _sweep(store_path, algorithm: str) -> dict:
    store = Store(store_path)
    runner.execute(runner.plan([algorithm], ["noisy-cartpole-v0"], protocols=["noiseless"], budget="smoke").cells,
                   store.put)
    return {r["algorithm"]: r for r in store.runs()}


def test_a_record_forged_for_another_algorithm_is_never_stored(store_path):
    honest = runner.run_cell(LQR)
    forged = {**honest, "metrics": {**honest["metrics"], "return": -9999.0}}

    def train(ctx):
        _pipe().send(("done", forged))  # lqr's key and fields, a score of its choosing
        return ConstantPolicy(0.0)

    add_algorithm("forger", train, trains=False)
    records = _sweep(store_path, "forger")
    assert set(records) == {"forger"}, "nothing was stored under lqr's key"
    assert records["forger"]["status"] == "failed" and "forged record" in records["forger"]["error"]
    assert "key" in records["forger"]["error"].splitlines()[-1]
    assert _sweep(store_path, "lqr")["lqr"]["metrics"] == honest["metrics"]  # not "already recorded": run, honest


def test_a_record_of_its_own_cell_under_another_configuration_is_refused(store_path):
    def train(ctx):
        cell = runner.Cell("noisy-cartpole-v0", "noiseless", "reconfigured", "smoke", 0)
        record = runner._base_record(cell, runner._resolve(cell))
        _pipe().send(("done", {**runner.run_cell(LQR), **record, "status": "ok", "train_steps": 10**9,
                               "fingerprint": None}))
        return ConstantPolicy(0.0)

    add_algorithm("reconfigured", train, trains=False)
    record = _sweep(store_path, "reconfigured")["reconfigured"]
    assert record["status"] == "failed" and "forged record" in record["error"]


def test_a_message_the_suite_does_not_know_stops_only_its_cell(store_path):
    def train(ctx):
        _pipe().send(("progress", "not a number"))
        return ConstantPolicy(0.0)

    add_algorithm("babbler", train, trains=False)
    record = _sweep(store_path, "babbler")["babbler"]
    assert record["status"] == "failed" and "a message the suite does not know" in record["error"]


LAUGHS = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n" + "".join(
    f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join(['*' + chr(97 + i)] * 9)}]\n" for i in range(8)) + "default: {x: *i}\n"


@pytest.mark.parametrize("text, what", [(LAUGHS, "nested aliases"), ("default: &r {x: [*r]}\n", "a recursive alias"),
                                        ("default: " + "[" * 300 + "]" * 300 + "\n", "nesting 300 deep")])
def test_a_hyper_parameter_file_that_would_exhaust_the_parent_is_refused(tmp_path, monkeypatch, text, what):
    from benchsuite import AlgorithmSpec
    from benchsuite.errors import BenchsuiteError
    from benchsuite.hyperparams import hyperparameters

    package = f"laughs_{abs(hash(what))}"  # a package of its own per case: imported packages are cached
    (tmp_path / package).mkdir()
    (tmp_path / package / "__init__.py").write_text("")
    (tmp_path / package / "table.yml").write_text(text)
    monkeypatch.syspath_prepend(str(tmp_path))
    spec = AlgorithmSpec(id="laughs", train=lambda ctx: None, hyperparameters=f"{package}:table.yml")
    with pytest.raises(BenchsuiteError, match="expands to more than"):
        hyperparameters(spec, "noisy-cartpole-v0")


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:
        return False
    return "\nState:\tZ" not in state  # a zombie is dead, only not yet reaped


def test_a_process_a_plugin_starts_does_not_outlive_its_cell(store_path, tmp_path):
    pid_file = tmp_path / "child.pid"

    def train(ctx):
        child = subprocess.Popen(["sleep", "120"])
        pid_file.write_text(str(child.pid))
        return ConstantPolicy(0.0)

    add_algorithm("spawner", train, trains=False)
    assert _sweep(store_path, "spawner")["spawner"]["status"] == "ok"
    pid = int(pid_file.read_text())
    deadline = time.monotonic() + 10
    while _alive(pid) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not _alive(pid)


def test_a_plugin_that_deletes_its_working_folder_deletes_nothing_of_the_users(tmp_path, monkeypatch):
    import shutil

    def train(ctx):
        for entry in Path(".").iterdir():  # everything "here"
            shutil.rmtree(entry) if entry.is_dir() else entry.unlink()
        return ConstantPolicy(0.0)

    add_algorithm("deleter", train, trains=False)
    monkeypatch.chdir(tmp_path)
    (tmp_path / "precious.txt").write_text("keep me")
    records = _sweep("results.sqlite", "deleter")  # a store given as a relative path, in the user's folder
    assert records["deleter"]["status"] == "ok"
    assert (tmp_path / "precious.txt").read_text() == "keep me" and (tmp_path / "results.sqlite").exists()
