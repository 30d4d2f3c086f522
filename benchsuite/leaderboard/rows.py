"""Leaderboard rows: one per (task, protocol, regime, budget, algorithm, interface), from records only."""

from __future__ import annotations

import math
import statistics
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from .. import plugins, stats
from ..errors import BenchsuiteError, UnknownIdError
from ..results import read_jsonl


@dataclass(frozen=True)
class Row:
    task: str
    protocol: str
    regime: str
    budget: str
    algorithm: str
    interface: str
    metric: str
    higher_is_better: bool
    seeds: int
    mean: float | None
    sd: float | None
    episodes_per_seed: int | None
    train_steps: int | None
    published: str  # "196.2 ± 3.0 (3 seeds)" or ""
    source: str
    shown: tuple[tuple[str, float, float | None], ...] = ()  # (metric, mean, sd) of the task's shown metrics
    rollout: str = ""  # the GIF of the lowest seed that has one, in the media folder beside the results
    iqm: stats.Interval | None = None  # across seeds, with its stratified-bootstrap 95% interval (2+ seeds)
    mean_ci: stats.Interval | None = None
    median: float | None = None  # of the seeds' scores
    contexts: int | None = None  # evaluation contexts per seed


def load_records(results_dir: Path, extra: Iterable[dict] = ()) -> list[dict]:
    """Successful runs from every ``*.jsonl`` under ``results_dir``, then ``extra`` (which wins by key)."""
    if not Path(results_dir).is_dir():
        raise BenchsuiteError(f"results folder {results_dir} does not exist; pass --results DIR (the folder of *.jsonl)")
    by_key = {}
    for path in sorted(Path(results_dir).glob("*.jsonl")):
        by_key.update((r["key"], r) for r in read_jsonl(path))
    by_key.update((r["key"], r) for r in extra)
    return [by_key[k] for k in sorted(by_key) if by_key[k]["status"] == "ok"]


def _task(task_id: str):
    try:
        return plugins.get_task(task_id)
    except UnknownIdError:
        return None


def _published(task, protocol: str, algorithm: str, interface: str) -> tuple[str, str]:
    for p in task.published if task else ():
        if p.protocol == protocol and p.algorithm == algorithm and p.interface in ("", interface):
            sd = f" ± {p.sd}" if p.sd is not None else ""  # str(): the source's digits (3.0, not 3)
            seeds = f" ({p.seeds} seeds)" if p.seeds else ""
            return f"{p.mean}{sd}{seeds}", p.source
    return "", ""


def build_rows(records: Sequence[dict]) -> list[Row]:
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for r in records:
        groups[(r["task"], r["protocol"], r["regime"], r["budget"], r["algorithm"], r["interface"])].append(r)
    rows = []
    for (task_id, protocol, regime, budget, algorithm, interface), runs in groups.items():
        task = _task(task_id)
        metric = task.primary_metric if task else "return"
        scores = [r["metrics"][metric] for r in runs]
        published, source = _published(task, protocol, algorithm, interface)
        rows.append(Row(task_id, protocol, regime, budget, algorithm, interface, metric, _higher(metric), len(runs),
                        *_mean_sd(scores), runs[0]["eval_episodes"] * runs[0]["n_eval_contexts"],
                        runs[0]["train_steps"], published, source,
                        tuple((m, *_mean_sd([r["metrics"][m] for r in runs])) for m in (task.shown if task else ())),
                        next((r["media"]["rollout"] for r in sorted(runs, key=lambda r: r["seed"])
                              if r.get("media", {}).get("rollout")), ""),
                        *_intervals(scores), statistics.median(scores), runs[0]["n_eval_contexts"]))
    for task_id in sorted({r.task for r in rows}):  # published numbers we have no runs for
        task = _task(task_id)
        ran = {(r.protocol, r.algorithm, r.interface) for r in rows if r.task == task_id}
        for p in task.published if task else ():
            interface = p.interface or (task.interfaces[0] if p.algorithm not in plugins.suite().algorithms.ids()
                                        else plugins.get_algorithm(p.algorithm).default_interface(task))
            if (p.protocol, p.algorithm, interface) not in ran:
                published, source = _published(task, p.protocol, p.algorithm, interface)
                rows.append(Row(task_id, p.protocol, "proprioceptive", "—", p.algorithm, interface,
                                task.primary_metric, _higher(task.primary_metric), 0, None, None, None, None,
                                published, source))
    return sorted(rows, key=_order)


def _intervals(scores: Sequence[float]) -> tuple[stats.Interval | None, stats.Interval | None]:
    """IQM and mean with their bootstrap intervals over seeds (scores sorted: order-free bytes)."""
    if len(scores) < 2:
        return None, None
    ordered = [sorted(scores)]
    return stats.interval(ordered, stats.iqm), stats.interval(ordered, stats.mean)


def _mean_sd(scores: Sequence[float]) -> tuple[float, float | None]:
    return statistics.fmean(scores), statistics.stdev(scores) if len(scores) > 1 else None


def _higher(metric: str) -> bool:
    metrics = plugins.suite().metrics
    return metrics.get(metric).higher_is_better if metric in metrics else True


def _order(row: Row):
    task = _task(row.task)
    protocols = [p.name for p in task.protocols] if task else []
    rank = protocols.index(row.protocol) if row.protocol in protocols else len(protocols)
    score = -math.inf if row.mean is None else (row.mean if row.higher_is_better else -row.mean)
    return (row.task, rank, row.protocol, row.budget, -score, row.algorithm)


def generalization_pairs(task) -> list[tuple[str, str]]:
    """(in-distribution, out-of-distribution) protocol pairs: the same training contexts (same seed,
    distribution and count), one evaluated on its training distribution, the other on another."""
    pairs = []
    for inside in task.protocols if task else ():
        for outside in task.protocols:
            same_training = (inside.train, inside.context_seed, inside.n_train, inside.nonstationary_period) == (
                outside.train, outside.context_seed, outside.n_train, outside.nonstationary_period)
            if same_training and inside.eval == inside.train != outside.eval:
                pairs.append((inside.name, outside.name))
    return pairs


