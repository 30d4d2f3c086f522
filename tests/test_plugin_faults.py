"""Faulty plugins fail only their own cell, with the reason recorded: a module that crashes at import,
a cell over its memory limit, a worker the kernel kills, a flood of output to stdout/stderr.
(Crashes in train, hangs, NaN and misshapen actions: tests/test_runner.py.)"""

import os
import re
import signal
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from benchsuite import Budget, planning, plugins, runner
from benchsuite.store import Store
from helpers import ConstantPolicy, ThrowawayPlugin, add_algorithm, run_cli, toy_task, plugin_distribution


def _sweep(store_path, algorithms, **options):
    """Run ``algorithms`` and lqr, the good one, on the cartpole; returns {algorithm: record}."""
    store = Store(store_path)
    cells = planning.plan([*algorithms, "lqr"], ["noisy-cartpole-v0"], protocols=["noiseless"], budget="smoke").cells
    runner.execute(cells, store.put, workers=2, **options)
    return {r["algorithm"]: r for r in store.runs()}


def _beyond_inherited(mb: int) -> int:
    """An address-space limit ``mb`` MB above this process's: a forked worker starts with it, and a test process
    that imported torch or ran Ray (tests/test_ray.py) holds gigabytes of it reserved, which a sweep's parent,
    importing neither, never does."""
    status = Path("/proc/self/status").read_text()
    return mb + int(re.search(r"VmSize:\s+(\d+)", status).group(1)) // 1024


def _last_line(record) -> str:
    return record["error"].strip().splitlines()[-1]


def _module(tmp_path, monkeypatch, name: str, source: str) -> None:
    (tmp_path / f"{name}.py").write_text(textwrap.dedent(source))
    monkeypatch.syspath_prepend(str(tmp_path))  # forked workers inherit it


def test_a_train_module_that_crashes_at_import_fails_only_its_cell(tmp_path, monkeypatch, store_path):
    _module(tmp_path, monkeypatch, "crashes_at_import", """
        import os
        print("loading the plugin", flush=True)
        os.write(2, b"a C-level warning\\n")
        raise RuntimeError("plugin module broken at import")
    """)
    add_algorithm("import-crash", "crashes_at_import:train", trains=False)
    records = _sweep(store_path, ["import-crash"])
    assert records["lqr"]["status"] == "ok"
    crashed = records["import-crash"]
    assert crashed["status"] == "failed"
    assert _last_line(crashed) == ("ImportError: algorithm 'import-crash': importing its train function "
                                   "'crashes_at_import:train' failed: RuntimeError: plugin module broken at import")
    assert "loading the plugin\na C-level warning" in crashed["error"]  # the cell's output, before the reason


def _grow_python(ctx):
    hog = []
    while True:
        hog.append(bytearray(64 * 2**20))


def _grow_numpy(ctx):
    hog = []
    while True:
        hog.append(np.empty(8 * 2**20))  # 64 MB of address space, what the limit counts; untouched: light on RAM


def _huge_torch(ctx):
    import torch

    torch.empty(2**31, dtype=torch.float64)  # 16 GB at once: torch raises RuntimeError, not MemoryError


def _c_extension_exits(ctx):
    os.write(2, b"mj_makeData: could not allocate memory\n")  # as MuJoCo's default error handler does
    os._exit(1)


@pytest.mark.parametrize("hog", [_grow_python, _grow_numpy, _huge_torch, _c_extension_exits])
def test_a_cell_over_its_memory_limit_fails_with_the_reason(hog, store_path):
    add_algorithm("hog", hog, trains=False)
    limit = _beyond_inherited(2048)
    records = _sweep(store_path, ["hog"], memory_mb=limit)
    assert records["lqr"]["status"] == "ok"  # a normal cell runs within the same limit
    assert records["hog"]["status"] == "failed"
    assert f"cell exceeded its memory limit of {limit} MB" in _last_line(records["hog"])


def test_the_memory_limit_comes_from_the_budget(store_path):
    task = toy_task(budgets=(Budget("smoke", steps=100, eval_episodes=1, curve_points=1, curve_episodes=1,
                                           memory_mb=(limit := _beyond_inherited(1536))),))
    plugins.suite().add_plugin(ThrowawayPlugin(task), "test-toy")
    add_algorithm("hog", _grow_numpy, trains=False)
    add_algorithm("constant", lambda ctx: ConstantPolicy(0.0), trains=False)
    store = Store(store_path)
    cells = planning.plan(["hog", "constant"], [task.id], protocols=["train-to-test"]).cells
    summary = runner.execute(cells, store.put, workers=2)
    assert summary.ok == 1
    hog = store.get(summary.failed[0])
    assert hog["algorithm"] == "hog" and _last_line(hog) == f"cell exceeded its memory limit of {limit} MB"


def test_a_worker_killed_by_sigkill_is_reported_as_the_oom_killer_s_doing(store_path):
    add_algorithm("oom-killed", lambda ctx: os.kill(os.getpid(), signal.SIGKILL), trains=False)
    records = _sweep(store_path, ["oom-killed"])
    assert records["lqr"]["status"] == "ok"
    assert records["oom-killed"]["status"] == "failed"
    assert "killed by signal 9" in records["oom-killed"]["error"]
    assert "out-of-memory killer" in records["oom-killed"]["error"]


def _flood(ctx):
    line = "x" * 1000 + "\n"
    while True:
        sys.stdout.write(line)
        os.write(2, b"from C: " + line.encode())


def test_a_plugin_that_floods_stdout_and_stderr_is_killed_and_keeps_only_a_tail(store_path, capfd):
    add_algorithm("flood", _flood, trains=False)
    records = _sweep(store_path, ["flood"])
    assert records["lqr"]["status"] == "ok" and not records["lqr"]["error"]
    flood = records["flood"]
    assert flood["status"] == "failed"
    assert _last_line(flood) == "cell wrote more than 10 MB to stdout/stderr and was killed"
    assert "from C: xxx" in flood["error"] and len(flood["error"]) < 2 * runner.OUTPUT_TAIL
    captured = capfd.readouterr()
    assert len(captured.out) + len(captured.err) < 1000  # nothing reached the sweep's own stdout/stderr


def test_the_output_limit_is_configurable(store_path):
    add_algorithm("flood", _flood, trains=False)
    records = _sweep(store_path, ["flood"], output_limit_mb=0.5)
    assert _last_line(records["flood"]) == "cell wrote more than 0.5 MB to stdout/stderr and was killed"


def test_bad_limits_are_errors():
    from benchsuite.errors import BenchsuiteError

    with pytest.raises(BenchsuiteError, match="memory limit must be positive"):
        runner.execute([], print, memory_mb=0)
    with pytest.raises(BenchsuiteError, match="output limit must be positive"):
        runner.execute([], print, output_limit_mb=-1)


FAULTY_MODULES = {
    "broken_entry": "raise RuntimeError('entry point module broken at import')\n",
    "crashes_at_import": "raise RuntimeError('train module broken at import')\n",
    "faulty_plugins": """
        import os
        from benchsuite import AlgorithmSpec, hookimpl

        @hookimpl
        def benchsuite_register_algorithms(register):
            register(AlgorithmSpec("import-crash", train="crashes_at_import:train", trains=False))
            register(AlgorithmSpec("flood", train="faulty_plugins:flood", trains=False))

        def flood(ctx):
            while True:
                os.write(1, b"y" * 4096)
    """,
}


def test_the_cli_sweep_finishes_the_good_cells_shows_the_reasons_and_exits_1(tmp_path, store_path):
    plugin_distribution(tmp_path, "faulty-plugins", {"faulty": "faulty_plugins", "broken": "broken_entry"},
                        FAULTY_MODULES)
    result = run_cli("evaluate", "--plugin", "import-crash,flood,lqr", "--task", "noisy-cartpole-v0",
                     "--protocol", "noiseless", "--budget", "smoke", "--workers", "2", "--store", str(store_path),
                     env={"PYTHONPATH": str(tmp_path)}, timeout=300)
    shown = " ".join(result.stderr.split())
    assert result.returncode == 1, result.stderr
    assert ("plugin 'broken' (faulty-plugins) is disabled: failed to import 'broken_entry': "
            "RuntimeError: entry point module broken at import") in shown
    assert "importing its train function 'crashes_at_import:train' failed: RuntimeError: train module broken" in shown
    assert "cell wrote more than 10 MB to stdout/stderr and was killed" in shown
    assert "1 ok, 2 failed" in shown
    assert len(result.stdout) + len(result.stderr) < 10_000  # the flood never reached the terminal
    assert Store(store_path).get("noisy-cartpole-v0/noiseless/lqr/smoke/seed0")["status"] == "ok"
