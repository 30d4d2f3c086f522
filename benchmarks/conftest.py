"""Print speed *ratios* (suite / bare, of the minimum time: the statistic least disturbed by a busy
machine) for benchmark pairs: machines differ, ratios travel.

A pair is two benchmarks of one group whose parameter ids include ``bare`` and ``suite``. The ratio of the
saved reference run of the task (``benchmarks/reference/<task>/``) is printed beside this run's.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

for _variable in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")  # one core, as every cell of the suite trains on (runner._worker)

REFERENCE = Path(__file__).parent / "reference"


def _ratios(benchmarks) -> dict[str, float]:
    by_group: dict[str, dict[str, float]] = {}
    for b in benchmarks:
        ids = b["name"].rsplit("[", 1)[-1].rstrip("]").split("-")
        for variant in {"bare", "suite"} & set(ids):
            by_group.setdefault(b["group"], {})[variant] = b["stats"]["min"]
    return {g: v["suite"] / v["bare"] for g, v in sorted(by_group.items()) if {"suite", "bare"} <= set(v)}


def _reference() -> dict[str, float]:
    """Ratios of the newest saved run of each task (reference/<task>/<machine>/NNNN_<task>.json)."""
    ratios = {}
    for task_dir in sorted(p for p in REFERENCE.glob("*") if p.is_dir()):
        files = sorted(task_dir.glob("*/*.json"))
        if files:
            ratios.update(_ratios(json.loads(files[-1].read_text())["benchmarks"]))
    return ratios


def pytest_terminal_summary(terminalreporter, config):
    session = getattr(config, "_benchmarksession", None)
    if not session or not session.benchmarks:
        return
    measured = [b for b in session.benchmarks if b.stats is not None]
    ours = _ratios([{"name": b.name, "group": b.group, "stats": {"min": b.stats.min}} for b in measured])
    reference = _reference()
    terminalreporter.section("benchsuite speed ratios (suite / bare, min time; lower is better)")
    for group, ratio in ours.items():
        ref = f"   reference run: {reference[group]:.3f}" if group in reference else ""
        terminalreporter.write_line(f"{group:<28} {ratio:.3f}{ref}")
    rates = _rates(measured)
    if rates:
        terminalreporter.section("env steps per second (min time); training as a fraction of the bare env's step rate")
        raw = {task: rate for (task, kind, _, variant), rate in sorted(rates.items(), reverse=True)
               if kind == "step" and variant == "bare"}  # per task, its first bare step group's rate
        for (task, kind, group, variant), rate in sorted(rates.items()):
            fraction = f"   {rate / raw[task]:.3f} of the raw step rate" if kind == "training" and task in raw else ""
            terminalreporter.write_line(f"{group:<44} {variant:<6} {rate:>10,.0f}{fraction}")


def _rates(benchmarks) -> dict[tuple[str, str, str, str], float]:
    """(task, kind, group, variant) -> env steps per second, for the benchmarks that note them (`speed.note`)."""
    rates = {}
    for b in benchmarks:
        info = b.extra_info
        variant = next((v for v in ("bare", "suite") if v in b.name.rsplit("[", 1)[-1].rstrip("]").split("-")), "")
        if info.get("env_steps") and b.stats.min > 0:
            rates[(info["task"], info["kind"], b.group, variant)] = info["env_steps"] / b.stats.min
    return rates
