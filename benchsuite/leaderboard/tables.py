"""The leaderboard as data: CSV, a row per leaderboard row."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence

from .markdown import _num
from .rows import Row


def render_csv(rows: Sequence[Row]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["task", "protocol", "regime", "budget", "algorithm", "interface", "metric", "higher_is_better", "seeds",
                     "mean", "sd", "episodes_per_seed", "train_steps", "published", "published_source", "shown",
                     "iqm", "iqm_low", "iqm_high", "mean_low", "mean_high", "median", "contexts"])
    for r in rows:
        writer.writerow([r.task, r.protocol, r.regime, r.budget, r.algorithm, r.interface, r.metric, r.higher_is_better,
                         r.seeds, _num(r.mean, ".4f"), _num(r.sd, ".4f"), r.episodes_per_seed or "",
                         "" if r.train_steps is None else r.train_steps, r.published, r.source,
                         "; ".join(f"{m}={_num(mean, '.4f')}" + (f"±{_num(sd, '.4f')}" if sd is not None else "")
                                   for m, mean, sd in r.shown),
                         *(_num(getattr(r.iqm, f, None), ".4f") for f in ("point", "low", "high")),
                         *(_num(getattr(r.mean_ci, f, None), ".4f") for f in ("low", "high")),
                         _num(r.median, ".4f"), r.contexts or ""])
    return buffer.getvalue()


