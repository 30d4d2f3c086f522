"""Fault injection: a sweep killed with SIGKILL at random moments and resumed each time ends with every
cell exactly once, no partial record, and the same results as a sweep that was never interrupted.

`BENCHSUITE_FAULT_KILLS=20 pytest tests/test_fault_injection.py -s` prints the figure for more kills."""

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from benchsuite.results import validate
from benchsuite.store import Store

BIN = Path(sys.executable).parent / "benchsuite"
KILLS = int(os.environ.get("BENCHSUITE_FAULT_KILLS", "4"))
SEEDS = 6 * KILLS  # enough cells that every kill lands mid-sweep
SWEEP = ["evaluate", "--plugin", "lqr,random", "--task", "noisy-cartpole-v0", "--budget", "smoke", "--seeds", str(SEEDS),
         "--workers", "2"]
CELLS = 2 * 2 * SEEDS  # algorithms x protocols x seeds


def _start(store: Path) -> subprocess.Popen:
    # Its own session: SIGKILL to the group takes the sweep and its workers at once, as a lost node would.
    return subprocess.Popen([str(BIN), *SWEEP, "--store", str(store)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)


def _results(store: Path) -> dict[str, dict]:
    return {r["key"]: r["metrics"] for r in Store(store).runs()}


@pytest.mark.slow
def test_a_sweep_killed_again_and_again_loses_and_duplicates_nothing(tmp_path):
    reference = tmp_path / "reference.sqlite"
    assert _start(reference).wait(timeout=600) == 0
    expected = _results(reference)
    assert len(expected) == CELLS

    store, rng, survived = tmp_path / "killed.sqlite", random.Random(0), 0
    for _ in range(KILLS):
        sweep = _start(store)
        time.sleep(rng.uniform(1.5, 3.5))  # start-up takes about a second; then cells finish every ~0.2 s
        if sweep.poll() is None:
            os.killpg(sweep.pid, signal.SIGKILL)
            sweep.wait()
            survived += 1
        recorded = Store(store).runs()
        for r in recorded:
            validate(r)  # never a partial or corrupt record
        assert len({r["key"] for r in recorded}) == len(recorded) <= CELLS
    assert len(Store(store).runs()) < CELLS  # the kills did interrupt the sweep
    assert _start(store).wait(timeout=600) == 0  # the last resume runs what is missing
    got = _results(store)
    lost, duplicates = len(set(expected) - set(got)), len(Store(store).runs()) - len(got)
    print(f"\nfault injection: {survived} SIGKILLs survived, {lost} records lost, {duplicates} duplicates, "
          f"{sum(got[k] != expected[k] for k in expected if k in got)} results differing from the uninterrupted sweep")
    assert survived >= 1 and lost == 0 and duplicates == 0 and got == expected
