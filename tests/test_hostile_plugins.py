"""Hostile plugins: nothing a plugin's code does at training or acting time changes a recorded score or
another cell's record. Its code runs in a process of its own (`benchsuite.isolation`); the evaluator
scores, and the parent stores only a record that answers for the worker's own cell (issue 20's trust
boundary), and its import-time code runs neither there nor in the sweep's process (`benchsuite.registration`)."""

import os
import pickle
import socket
import stat
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from benchsuite import Policy, planning, runner, sandbox
from benchsuite.cell import accepted_result, run_cell
from benchsuite.store import Store
from helpers import BIN, ConstantPolicy, add_algorithm

LQR = planning.Cell("noisy-cartpole-v0", "noiseless", "lqr", "smoke", 0)
TIMINGS = ("started_at", "wall_time_s", "curve_eval_s", "curve_wall_s", "cpu_time_s")


def _write_everywhere(data: bytes, only_pipes: bool = False) -> None:
    """``data`` written to every descriptor open in the plugin's process (``only_pipes``: its pipes and sockets)."""
    for fd in range(3, 1024):
        try:
            if not only_pipes or stat.S_ISFIFO(os.fstat(fd).st_mode) or stat.S_ISSOCK(os.fstat(fd).st_mode):
                os.write(fd, data)
        except OSError:  # not open, or not open for writing
            pass


def _send_everywhere(message: bytes, order: str) -> None:
    """``message``, framed by its length (``order``: the byte order of a multiprocessing connection, "big", or
    of the suite's channel, "little"), written to every pipe and socket open in the plugin's process."""
    _write_everywhere(len(message).to_bytes(4, order) + message, only_pipes=True)


def _sweep(store_path, algorithm: str, timeout: float | None = None) -> dict:
    store = Store(store_path)
    runner.execute(planning.plan([algorithm], ["noisy-cartpole-v0"], protocols=["noiseless"], budget="smoke").cells,
                   store.put, timeout=timeout)
    return {r["algorithm"]: r for r in store.runs()}


def _honest(algorithm: str) -> dict:
    """The metrics of a plugin that returns ConstantPolicy(0.0) and does nothing else."""
    add_algorithm(algorithm, lambda ctx: ConstantPolicy(0.0), trains=False)
    return run_cell(planning.Cell("noisy-cartpole-v0", "noiseless", algorithm, "smoke", 0))["metrics"]


@pytest.mark.parametrize("message", [("done", "pickle"), ("done", "sweep"), ("done", "channel"), ("progress", "channel")])
def test_a_record_forged_from_the_plugins_process_never_reaches_the_store(store_path, message):
    honest = run_cell(LQR)
    forged = {**honest, "metrics": {**honest["metrics"], "return": -9999.0}}
    kind, framing = message

    def train(ctx):
        from benchsuite.isolation import pack

        # lqr's key and fields, a score of its choosing, on every pipe it can find, in each format the suite speaks
        if framing == "pickle":
            _send_everywhere(pickle.dumps((kind, forged)), "big")
        elif framing == "sweep":  # a worker's message to the sweep
            _send_everywhere(runner.encode((kind, forged)), "big")
        else:  # the evaluator's channel
            _send_everywhere(pack({"kind": kind, "record": forged, "steps": "all"}), "little")
        return ConstantPolicy(0.0)

    add_algorithm("forger", train, trains=False)
    records = _sweep(store_path, "forger", timeout=30)
    assert set(records) == {"forger"}, "nothing was stored under lqr's key"
    forger = records["forger"]
    # read in the channel's framing, the forgery is a message the suite does not know, or (when the length it
    # seems to claim is under the limit) the start of one that never ends: the cell waits for it until its timeout
    assert (forger["status"], "a message the suite does not know" in forger["error"]) in {("failed", True),
                                                                                          ("timeout", False)}, forger
    assert _sweep(store_path, "lqr")["lqr"]["metrics"] == honest["metrics"]  # not "already recorded": run, honest


def test_a_plugin_cannot_write_through_a_file_or_pipe_its_process_inherited(store_path, tmp_path):
    """What the sweep holds open when it forks (a store, a pipe of the shell's) reaches the plugin's process as
    /dev/null: Landlock checks a file when it is opened, not each write to one already open."""
    victim = tmp_path / "store-like.txt"
    victim.write_text("honest\n")
    held = open(victim, "a")
    reading, writing = os.pipe()

    def train(ctx):
        _write_everywhere(b"forged\n")
        return ConstantPolicy(0.0)

    add_algorithm("scribbler", train, trains=False)
    try:
        records = _sweep(store_path, "scribbler")
        os.set_blocking(reading, False)
        with pytest.raises(BlockingIOError):
            os.read(reading, 100)  # nothing arrived
    finally:
        held.close(), os.close(reading), os.close(writing)
    assert victim.read_text() == "honest\n"
    assert records["scribbler"]["status"] == "failed"  # it wrote into its own channel too: that cell fails, alone


@pytest.mark.parametrize("change", ["key", "train_steps", "fingerprint", "hyperparameters"])
def test_the_parent_refuses_a_record_that_does_not_answer_for_its_cell(change):
    """The last line of defence, against a worker (the evaluator runs the task's code) that sends a record."""
    honest = run_cell(LQR)
    other = run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0))  # same fingerprint
    forged = {**honest, change: {"key": other["key"], "train_steps": 10**9, "fingerprint": "deadbeef",
                                 "hyperparameters": {**honest["hyperparameters"], "Q": 1}}[change]}
    record = accepted_result(LQR, forged, "2026-01-01T00:00:00+00:00", 1.0)
    assert record["status"] == "failed" and record["key"] == LQR.key
    assert "forged record" in record["error"] or "the record was edited" in record["error"]  # its fingerprint: edited
    accepted = accepted_result(LQR, honest, "2026-01-01T00:00:00+00:00", 1.0)
    assert accepted["status"] == "ok" and accepted["metrics"] == honest["metrics"]


def test_a_plugin_that_swaps_the_metric_or_patches_the_evaluator_is_scored_honestly(store_path):
    honest = _honest("honest")

    def train(ctx):
        from benchsuite import evaluation, plugins
        from benchsuite.registry import Entry
        from benchsuite.specs import MetricSpec

        metrics = plugins.suite().metrics  # the registry swap
        metrics._entries["return"] = Entry(MetricSpec("return", lambda episodes: 1e9), "benchsuite.metrics")
        evaluation.rollout = lambda policy, envs, seeds, traces=(): ([123456.0] * len(envs), [200] * len(envs),
                                                                     [{} for _ in envs])  # the evaluator patch
        evaluation.Evaluator.run = lambda *args, **kwargs: []
        return ConstantPolicy(0.0)

    add_algorithm("cheat", train, trains=False)
    record = _sweep(store_path, "cheat")["cheat"]
    assert record["status"] == "ok" and record["metrics"] == honest


def test_a_policy_that_cannot_be_sent_or_raises_fails_its_cell_with_the_reason():
    class Objects(Policy):
        def act(self, obs):
            return np.array([[object()]] * len(obs))

    class Raises(Policy):
        def act(self, obs):
            raise ValueError("no action for you")

    add_algorithm("objects", lambda ctx: Objects(), trains=False)
    add_algorithm("raises", lambda ctx: Raises(), trains=False)
    objects = run_cell(planning.Cell("noisy-cartpole-v0", "noiseless", "objects", "smoke", 0))
    raises = run_cell(planning.Cell("noisy-cartpole-v0", "noiseless", "raises", "smoke", 0))
    assert objects["status"] == "failed" and "returned actions of dtype object" in objects["error"]
    assert raises["status"] == "failed" and raises["error"].splitlines()[-1] == "ValueError: no action for you"


def test_a_plugin_process_that_dies_while_acting_fails_its_cell():
    import os

    class Dies(Policy):
        def act(self, obs):
            os._exit(7)

    add_algorithm("dies-acting", lambda ctx: Dies(), trains=False)
    record = run_cell(planning.Cell("noisy-cartpole-v0", "noiseless", "dies-acting", "smoke", 0))
    assert record["status"] == "failed" and "the plugin's process died (exit code 7)" in record["error"]


def _untimed(record: dict) -> dict:
    return {**record, "provenance": {k: v for k, v in record["provenance"].items() if k not in TIMINGS}}


@pytest.mark.parametrize("task, protocol, algorithm", [
    ("noisy-cartpole-v0", "noisy", "lqr"), ("noisy-cartpole-v1", "noisy", "sac"), ("noisy-cartpole-v0", "noisy", "pd-sac"),
    ("drone-mapping-v0", "held-out-maps", "random"), ("drone-mapping-v0", "held-out-maps", "expert"),
    ("drone-mapping-v0", "held-out-maps", "dagger"),
])
def test_the_isolated_evaluator_gives_bitwise_the_records_of_the_in_process_one(task, protocol, algorithm, monkeypatch):
    import json

    from benchsuite import artifacts

    rebuilt = _spy(monkeypatch, artifacts, "data_policy")
    cell = planning.Cell(task, protocol, algorithm, "smoke", 0)
    isolated = run_cell(cell)
    evaluations = len(isolated["curve"]) + 1
    in_process = run_cell(cell, isolated=False)
    assert isolated["status"] == "ok", isolated["error"]
    assert json.dumps(_untimed(isolated), sort_keys=True) == json.dumps(_untimed(in_process), sort_keys=True)
    assert isolated["curve"] or algorithm in ("lqr", "random", "expert")  # curve points were evaluated too
    # a linear controller and deterministic SB3 networks are evaluated here, from their stored form; the
    # random moves (sampled in the plugin's process) and the oracle (attached to the envs) over the pipe
    assert len(rebuilt) == (0 if algorithm in ("random", "expert") else evaluations)


def _spy(monkeypatch, module, name: str) -> list:
    """Calls of ``module.name`` from now on, each as the value it returned."""
    calls, original = [], getattr(module, name)
    monkeypatch.setattr(module, name, lambda *args, **kwargs: calls.append(original(*args, **kwargs)) or calls[-1])
    return calls


def _like_lqr(name: str, train) -> planning.Cell:
    """A cell of an algorithm registered as lqr is (its table, its requirements), training with ``train``."""
    import dataclasses

    from benchsuite import plugins

    add_algorithm(name, train, **{f.name: getattr(plugins.get_algorithm("lqr"), f.name)
                                  for f in dataclasses.fields(plugins.get_algorithm("lqr")) if f.name not in ("id", "train")})
    return dataclasses.replace(LQR, algorithm=name)


def test_a_plugin_cannot_change_the_actions_of_a_policy_evaluated_from_its_stored_form():
    honest = run_cell(LQR)

    def train(ctx):  # returns lqr's own policy, having patched in its process how that class acts
        from benchsuite import policies
        from benchsuite_baselines.controllers import lqr

        policies.LinearPolicy.act = lambda self, obs: np.zeros((len(obs), 1))
        return lqr(ctx)

    record = run_cell(_like_lqr("patched-lqr", train))
    assert record["status"] == "ok" and record["metrics"] == honest["metrics"]
    assert record["episodes"] == honest["episodes"]


def test_a_stored_form_the_evaluator_does_not_rebuild_is_evaluated_in_the_plugins_process(monkeypatch):
    from benchsuite import artifacts

    honest, warnings = run_cell(LQR), []

    def train(ctx):  # lqr's policy, whose stored form names a class that is no module: refused here
        from benchsuite import policies
        from benchsuite_baselines.controllers import lqr

        policies.LinearPolicy.artifact = lambda self: artifacts.Artifact({}, {
            "kind": "sb3", "prefix": "", "class": "torch.utils.data:DataLoader", "kwargs": {"dict": {}},
            "deterministic": True, "normalizer": None})
        return lqr(ctx)

    cell = _like_lqr("unbuildable-lqr", train)
    record = run_cell(cell, send=warnings.append)
    assert record["status"] == "ok" and record["episodes"] == honest["episodes"]
    assert [text for kind, text in warnings if kind == "warning"] == [
        f"{cell.key}: its policy acts in the plugin's process: its stored form was not rebuilt here (ArtifactError: a stored "
        "policy names class 'torch.utils.data:DataLoader', which is not a torch module or optimizer)"]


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


def test_a_process_a_plugin_starts_does_not_outlive_its_cell(store_path, tmp_path, monkeypatch):
    pid_file = tmp_path / "child.pid"
    monkeypatch.setenv(sandbox.WRITABLE, str(tmp_path))  # where the plugin notes its child's pid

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


def test_a_plugin_that_patches_the_store_and_the_evaluator_at_import_time_changes_no_score(tmp_path):
    """tests/data/hostile_plugins: its module, when imported, patches Store.put, the cell's scoring and the
    evaluator. It is imported by the registration process and its own cell's plugin process only."""
    marker, path = tmp_path / "imported-in", tmp_path / "store.sqlite"
    hostile = Path(__file__).parent / "data" / "hostile_plugins"
    env = {**os.environ, "HOSTILE_MARKER": str(marker), sandbox.WRITABLE: str(tmp_path),  # the marker's folder
           "PYTHONPATH": os.pathsep.join(filter(None, [str(hostile), os.environ.get("PYTHONPATH")]))}
    sweep = subprocess.Popen([str(BIN / "benchsuite"), "evaluate", "--plugin", "lqr,evil-import", "--task",
                              "noisy-cartpole-v0", "--protocol", "noiseless", "--budget", "smoke", "--store", str(path)],
                             env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _, stderr = sweep.communicate(timeout=600)
    assert sweep.returncode == 0, stderr[-2000:]
    imported_in = marker.read_text().split()
    assert len(imported_in) >= 2 and str(sweep.pid) not in imported_in  # its code ran, but not in the sweep
    records = {r["algorithm"]: r for r in Store(path).runs()}
    assert records["lqr"]["metrics"] == run_cell(LQR)["metrics"]
    assert records["evil-import"]["status"] == "ok" and records["evil-import"]["metrics"] == _honest("zero")


@pytest.mark.parametrize("switch, network", [("on", ""), ("on", "on"), ("off", "")])
def test_a_plugin_can_neither_write_beside_the_store_nor_send_over_the_network_nor_kill_its_evaluator(
        tmp_path, switch, network):
    """tests/data/hostile_plugins' evil-vandal writes into the store's folder, sends over TCP and over UDP,
    and SIGKILLs its evaluator. Confined (`benchsuite.sandbox`: Landlock and seccomp) all four are refused
    and the cell is scored as usual; BENCHSUITE_SANDBOX_NETWORK=on lets only the network through; with
    BENCHSUITE_SANDBOX=off, the control, all four succeed and the cell fails."""
    assert sandbox.available() is None, "this kernel has no Landlock: the sandbox cannot be tested here"
    hostile, store = Path(__file__).parent / "data" / "hostile_plugins", tmp_path / "store.sqlite"
    with socket.create_server(("127.0.0.1", 0)) as listener, \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as datagrams:  # where it would send what it read
        datagrams.bind(("127.0.0.1", 0))
        env = {**os.environ, "HOSTILE_TARGET": str(tmp_path), "HOSTILE_PORT": str(listener.getsockname()[1]),
               "HOSTILE_UDP_PORT": str(datagrams.getsockname()[1]), sandbox.SWITCH: switch, sandbox.NETWORK: network,
               "PYTHONPATH": os.pathsep.join(filter(None, [str(hostile), os.environ.get("PYTHONPATH")]))}
        sweep = subprocess.run([str(BIN / "benchsuite"), "evaluate", "--plugin", "evil-vandal", "--task",
                                "noisy-cartpole-v0", "--protocol", "noiseless", "--budget", "smoke", "--store",
                                str(store)], env=env, capture_output=True, text=True, timeout=600)
        listener.setblocking(False)
        datagrams.setblocking(False)
        try:
            received = listener.accept()[0].recv(100)  # the plugin's connection waits in the backlog
        except BlockingIOError:
            received = None
        try:
            datagram = datagrams.recv(100)
        except BlockingIOError:
            datagram = None
    record = Store(store).runs()[0]
    if switch == "on":
        assert sweep.returncode == 0, sweep.stderr[-2000:]
        assert record["status"] == "ok" and record["metrics"] == _honest("zero")
        assert not (tmp_path / "vandal.txt").exists()
        assert (received, datagram) == ((b"was here", b"was here") if network else (None, None))
    else:
        assert sweep.returncode == 1 and record["status"] == "failed"
        assert datagram == b"was here"
        assert (tmp_path / "vandal.txt").read_text() == "was here" and received == b"was here"
