"""Helpers for plugin authors' tests: smoke cells and the CLI, run as a test would."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from . import plugins
from .cell import run_cell
from .planning import Cell


def run_cli(*args: str, cwd: Path | None = None, env: dict | None = None,
            timeout: float = 600) -> subprocess.CompletedProcess:
    """The installed `benchsuite` command in a subprocess (what a user types), its output captured as text."""
    return subprocess.run([str(Path(sys.executable).parent / "benchsuite"), *args], capture_output=True, text=True,
                          cwd=cwd, env={**os.environ, **(env or {})}, timeout=timeout)


def run_smoke(algorithm: str, task: str = "noisy-cartpole-v0", protocols: Sequence[str] | None = None,
              interface: str | None = None, regime: str = "") -> list[dict]:
    """Train and evaluate ``algorithm`` on every protocol of ``task`` (through ``interface``, default
    the algorithm's own, in the observation ``regime``, default its own) at the smoke budget, from this
    process; assert each cell succeeded and was scored by the suite, and return the records. As in every
    sweep, the plugin's code runs in a child process of its own: what it changes (a closure's dict, a
    class attribute) stays there. A test that inspects such state calls
    ``benchsuite.cell.run_cell(cell, isolated=False)`` instead."""
    spec = plugins.get_task(task)
    explicit = "" if interface in (None, plugins.get_algorithm(algorithm).default_interface(spec)) else interface
    records = []
    for protocol in protocols or [p.name for p in spec.protocols if not p.grid]:  # a sweep runs a grid when named
        record = run_cell(Cell(task, protocol, algorithm, "smoke", 0, explicit, regime))
        assert record["status"] == "ok", record["error"]
        assert record["episodes"] and spec.primary_metric in record["metrics"]
        records.append(record)
    return records
