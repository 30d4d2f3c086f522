"""Generalization maps (issue 22): where in the context space a trained policy holds up and where it breaks.

Made only of rescored records (`benchsuite rescore`): the stored policies of one row (task, budget, algorithm,
regime, interface, the protocol they trained on, fingerprint), evaluated on the task's evaluation grids. A row
gets one figure: a panel per 1-D grid (the seeds' mean score at each value, their range as a band) and a
heatmap per 2-D grid (the seeds' mean at each point), the training range shaded blue and the testing range
orange (outlined, on a heatmap); where the policies trained at one value of a swept parameter (cart-pole's noise
level), a line marks it instead. Its SVG is ``plots/<task>-<budget>-<algorithm>-from-<protocol>-map.svg``.
"""

from __future__ import annotations

import statistics
from collections import defaultdict
from collections.abc import Sequence

from . import snapshot

TRAIN, TEST = ("C0", "training range"), ("C1", "testing range")


def map_path(task_id: str, budget: str, name: str, trained_on: str) -> str:
    return f"plots/{task_id}-{budget}-{name}-from-{trained_on}-map.svg"


def source_of(row) -> tuple:
    """What identifies a leaderboard row's runs as the source of rescored records (`_rows`)."""
    return (row.task, row.budget, row.algorithm, row.regime, row.interface, row.protocol, row.fingerprint)


def _rows(records: Sequence[dict]) -> dict[tuple, dict[str, list[dict]]]:
    """Source row (`source_of`) -> grid protocol -> its rescored records (sorted by seed)."""
    rows: dict[tuple, dict[str, list[dict]]] = defaultdict(lambda: defaultdict(list))
    for r in sorted(records, key=lambda r: (r["key"], r["seed"])):
        task = snapshot.task(r["task"])
        protocol = next((p for p in task.protocols if p.name == r["protocol"]), None) if task else None
        if r.get("rescored_from") and protocol is not None and protocol.grid and r["episodes"]:
            source = (r["task"], r["budget"], r["algorithm"], r["regime"], r["interface"],
                      r["rescored_from"]["protocol"], r["fingerprint"])
            rows[source][r["protocol"]].append(r)
    return rows


def _per_point(record: dict, n: int, pooled: int) -> list[float]:
    """The record's mean score at each of its grid's ``n`` points (``pooled`` contexts each, in a row)."""
    scores = snapshot.episode_scores(record) or [e["ret"] for e in record["episodes"]]
    by_context: list[list[float]] = [[] for _ in range(n)]
    for episode, score in zip(record["episodes"], scores):
        if 0 <= episode["context"] < n * pooled:  # a record of another grid's size draws nothing there
            by_context[episode["context"] // pooled].append(score)
    return [statistics.fmean(s) if s else float("nan") for s in by_context]


def render_maps(records: Sequence[dict]) -> tuple[dict[str, str], dict[tuple, str]]:
    """Every source row's map figure, by path; and each source row's path."""
    from .plots import _figure, _svg

    out, paths = {}, {}
    rows = _rows(records)
    names = _names(rows)
    for source, grids in sorted(rows.items()):
        task_id, budget, algorithm, regime, interface, trained_on, _ = source
        task = snapshot.task(task_id)
        protocols = [p for p in task.protocols if p.name in grids]
        protocols.sort(key=lambda p: (len(p.grid) > 1, task.protocols.index(p)))  # sweeps first, then heatmaps
        seeds = {r["seed"] for runs in grids.values() for r in runs}
        title = (f"{task_id} · {names[source]} trained on {trained_on} · budget {budget} · "
                 f"{len(seeds)} seed(s): mean" + (", range" if len(seeds) > 1 else ""))
        figure, axes = _figure(1, len(protocols), 4.2, 3.4, title)
        metric = task.primary_metric
        trained_at = next((p.fixed for p in task.protocols if p.name == trained_on), {})
        for ax, protocol in zip(axes[0], protocols):
            n = 1
            for axis in protocol.grid:
                n *= len(axis.values)
            per_seed = [_per_point(r, n, protocol.pooled) for r in grids[protocol.name]]
            if len(protocol.grid) == 1:
                _sweep(ax, protocol.grid[0], per_seed, metric, task.higher_is_better(metric), trained_at)
            else:
                _heatmap(ax, figure, protocol.grid, per_seed, metric, task.higher_is_better(metric))
            notes = [f"{k} {v:g}" for k, v in protocol.fixed.items()] + (
                [f"each point pools {protocol.pooled} contexts"] if protocol.pooled > 1 else [])
            if notes:
                ax.set_title(ax.get_title() + " · " + ", ".join(notes), fontsize="small")
        paths[source] = map_path(task_id, budget, names[source], trained_on)
        out[paths[source]] = _svg(figure)
    return out, paths


def _names(rows) -> dict[tuple, str]:
    """A file-safe name per source row: its algorithm, with its regime or interface or fingerprint where two
    rows of one task, budget and training protocol would share one."""
    names = {}
    for source in rows:
        task_id, budget, algorithm, regime, interface, trained_on, fingerprint = source
        alike = [s for s in rows if (s[0], s[1], s[2], s[5]) == (task_id, budget, algorithm, trained_on)]
        names[source] = algorithm if len(alike) == 1 else f"{algorithm}-{regime}-{interface}-{fingerprint}"
    return names


def _label(axis) -> str:
    return axis.parameter + (f" ({axis.unit})" if axis.unit else "")


def _sweep(ax, axis, per_seed: list[list[float]], metric: str, higher: bool, trained_at: dict) -> None:
    xs = list(axis.values)
    columns = list(zip(*per_seed))
    ax.plot(xs, [statistics.fmean(c) for c in columns], "o-", color="k", markersize=3)
    if len(per_seed) > 1:
        ax.fill_between(xs, [min(c) for c in columns], [max(c) for c in columns], color="k", alpha=0.15, lw=0)
    if axis.parameter in trained_at:
        value = trained_at[axis.parameter]
        ax.axvline(value, color=TRAIN[0], lw=2, alpha=0.6, label=f"trained at {value:g}")
    else:
        for (colour, label), (lo, hi) in ((TRAIN, axis.train), (TEST, axis.test)):
            ax.axvspan(lo, hi, color=colour, alpha=0.12, label=label)
    ax.set(xlabel=_label(axis), ylabel=f"{metric} {'↑' if higher else '↓'}", title=f"{axis.parameter} sweep")
    ax.legend(fontsize="x-small", loc="best")


def _heatmap(ax, figure, grid, per_seed: list[list[float]], metric: str, higher: bool) -> None:
    """The first axis across, the second up; cells in grid order (the first axis varies slowest)."""
    import numpy as np
    from matplotlib.patches import Rectangle

    first, second = grid[0], grid[1]
    mean = np.mean(np.asarray(per_seed, dtype=float), axis=0).reshape(len(first.values), len(second.values)).T
    image = ax.imshow(mean, origin="lower", aspect="auto", cmap="viridis" if higher else "viridis_r")
    figure.colorbar(image, ax=ax, label=f"{metric} (mean over seeds)")
    ax.set_xticks(range(len(first.values)), [f"{v:g}" for v in first.values], fontsize="x-small")
    ax.set_yticks(range(len(second.values)), [f"{v:g}" for v in second.values], fontsize="x-small")
    for (colour, label), style, key in ((TRAIN, "-", "train"), (TEST, "--", "test")):
        xs, ys = (_inside(getattr(a, key), a.values) for a in (first, second))
        if xs and ys:
            ax.add_patch(Rectangle((xs[0] - 0.5, ys[0] - 0.5), xs[-1] - xs[0] + 1, ys[-1] - ys[0] + 1, fill=False,
                                   edgecolor=colour, lw=2, ls=style, label=label))
    ax.set(xlabel=_label(first), ylabel=_label(second), title=f"{first.parameter} x {second.parameter}")
    ax.legend(fontsize="x-small", loc="upper left")


def _inside(bounds: tuple[float, float], values: Sequence[float]) -> list[int]:
    """The indices of ``values`` inside the closed range ``bounds``."""
    return [i for i, v in enumerate(values) if bounds[0] <= v <= bounds[1]]
