"""How long a planned cell will take, read from recorded runs (`evaluate --dry-run`, `reproduce --missing`).

A cell's estimate is the median time (`cell_time`) of recorded runs of its configuration (algorithm, task,
protocol, budget, fingerprint; any seed) where there are 3 of them, else of any protocol (the same env,
at about the same rate; a busy machine's run weighs less among more), else the rate of runs of the same
hyper-parameters at other steps, else that of runs whose table differs only in values that cost nothing
per step (`COST_FREE`), times the cell's steps.

What a run took is its time on a core of its own: its CPU time where its record counts it, since its wall
time also counts the time it was paused (a checkpointed chain stopped while tests ran) or others ran on its
core; capped by its wall time, for a plugin whose processes ran side by side.
"""

from __future__ import annotations

import json
import statistics
from collections import defaultdict
from dataclasses import dataclass

from .results import identity, record_fingerprint

COST_FREE = frozenset({"learning_rate", "gamma", "gae_lambda", "clip_range", "ent_coef", "vf_coef", "max_grad_norm",
                       "target_kl", "tau", "intrinsic_scale", "adaptation_lr", "switch_threshold"})
# hyper-parameters whose values change what a step learns, not what it costs


@dataclass(frozen=True)
class Estimate:
    seconds: float
    runs: int  # recorded runs it reads
    basis: str  # which: "this protocol", "any protocol", "their rate, at other steps", ...


class Estimator:
    """Estimates from ``records`` (successful runs; rescores left out: their time says nothing of training)."""

    def __init__(self, records: list[dict]):
        self.walls, self.rates, self.alike = defaultdict(list), defaultdict(list), defaultdict(list)
        for r in records:
            wall = cell_time(r["provenance"])
            for group in (identity(r).rsplit("/", 1)[0], (r["task"], r["algorithm"], r["budget"], record_fingerprint(r))):
                self.walls[group].append(wall)
            if r["train_steps"]:
                rate, table = wall / r["train_steps"], r["hyperparameters"]
                self.rates[r["task"], r["algorithm"], json.dumps(table, sort_keys=True)].append(rate)
                self.alike[r["task"], r["algorithm"], _costly(table)].append((rate, table))

    def estimate(self, cell, steps: int) -> Estimate | None:
        """``cell``'s time (a `planning.Cell` of ``steps`` training steps), or None if no recorded run is alike."""
        same = self.walls.get(cell.key.rsplit("/", 1)[0])
        similar = self.walls.get((cell.task, cell.algorithm, cell.budget, cell.fingerprint))
        if same and (len(same) >= 3 or len(same) == len(similar)):
            return Estimate(statistics.median(same), len(same), "this protocol")
        if similar:
            return Estimate(statistics.median(similar), len(similar), "any protocol")
        if not steps:
            return None
        table = cell.hyperparameters()
        scaled = self.rates.get((cell.task, cell.algorithm, json.dumps(table, sort_keys=True)))
        if scaled:
            return Estimate(statistics.median(scaled) * steps, len(scaled), "their rate, at other steps")
        other = self.alike.get((cell.task, cell.algorithm, _costly(table)))
        if other:
            differing = sorted({k for _, t in other for k in COST_FREE & (set(t) | set(table)) if t.get(k) != table.get(k)})
            return Estimate(statistics.median(rate for rate, _ in other) * steps, len(other),
                            f"the rate of a table that differs only in {', '.join(differing)}")
        return None


def cell_time(provenance: dict) -> float:
    """A recorded run's time on a core of its own, in seconds (see above)."""
    wall, cpu = provenance["wall_time_s"], provenance.get("cpu_time_s")
    return wall if cpu is None else min(wall, cpu)


def _costly(table: dict) -> str:
    """A table without its `COST_FREE` values, as a key."""
    return json.dumps({k: v for k, v in table.items() if k not in COST_FREE}, sort_keys=True)
