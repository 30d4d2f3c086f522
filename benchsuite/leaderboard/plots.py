"""The leaderboard's plots, deterministic SVG: learning curves, per-episode distributions, per-step traces."""

from __future__ import annotations

import io
import statistics
import types
from collections import defaultdict
from collections.abc import Sequence

from .. import plugins
from .rows import _higher, _task


def plot_path(task_id: str, budget: str, kind: str) -> str:
    return f"plots/{task_id}-{budget}-{kind}.svg"


def curve_path(task_id: str, budget: str) -> str:
    return plot_path(task_id, budget, "curves")


def _by_task_budget(records: Sequence[dict]) -> dict[tuple[str, str], list[dict]]:
    """(task, budget) -> its records by key, both sorted (the plots do not depend on record order)."""
    groups: dict[tuple[str, str], list[dict]] = defaultdict(list)
    for r in records:
        groups[(r["task"], r["budget"])].append(r)
    return {k: sorted(v, key=lambda r: r["key"]) for k, v in sorted(groups.items())}


def _figure(rows: int, cols: int, width: float, height: float, title: str | None = None):
    """A figure of rows x cols panels (each ``width`` x ``height`` inches) set up for deterministic SVG."""
    import matplotlib
    from matplotlib.figure import Figure

    matplotlib.rcParams.update({"svg.hashsalt": "benchsuite", "svg.fonttype": "none"})
    figure = Figure(figsize=(width * cols, height * rows), layout="constrained")
    if title:
        figure.suptitle(title)
    return figure, figure.subplots(rows, cols, squeeze=False)


def _svg(figure) -> str:
    buffer = io.StringIO()
    figure.savefig(buffer, format="svg", metadata={"Date": None, "Creator": None})
    return buffer.getvalue()


def render_curves(task_id: str, budget: str, records: Sequence[dict]) -> str:
    """Learning curves (mean ± SD across seeds), one panel per protocol, as deterministic SVG.

    The task's references (e.g. random, LQR) appear as dashed lines at their final mean score, and
    frame the y axis when both are recorded.
    """
    task = _task(task_id)
    protocols = list(dict.fromkeys(r["protocol"] for r in records if r["curve"]))
    figure, axes = _figure(1, len(protocols), 5, 3.6)
    for ax, protocol in zip(axes[0], protocols):
        runs = [r for r in records if r["protocol"] == protocol]
        for algorithm in sorted({r["algorithm"] for r in runs if r["curve"]}):
            curves = [r["curve"] for r in runs if r["algorithm"] == algorithm and r["curve"]]
            length = min(len(c) for c in curves)
            steps = [p["step"] for p in curves[0][:length]]
            values = [[c[i]["value"] for c in curves] for i in range(length)]
            mean = [statistics.fmean(v) for v in values]
            sd = [statistics.stdev(v) if len(v) > 1 else 0.0 for v in values]
            ax.plot(steps, mean, label=f"{algorithm} ({len(curves)} seeds)")
            ax.fill_between(steps, [m - d for m, d in zip(mean, sd)], [m + d for m, d in zip(mean, sd)], alpha=0.2)
        levels = {}
        for role, algorithm in sorted((task.references if task else {}).items()):
            finals = [r["metrics"][task.primary_metric] for r in runs if r["algorithm"] == algorithm]
            if finals:
                levels[role] = statistics.fmean(finals)
                ax.axhline(levels[role], linestyle="--" if role == "high" else ":", color="gray",
                           label=f"{algorithm} ({role} reference)")
        if len(levels) == 2:  # frame the references; early curve points far below them are cut off
            span = levels["high"] - levels["low"]
            ax.set_ylim(min(levels.values()) - 0.1 * abs(span), max(levels.values()) + 0.1 * abs(span))
        ax.set(title=f"{task_id} · {protocol} · budget {budget}", xlabel="environment steps",
               ylabel=task.primary_metric if task else "score")
        ax.legend(fontsize="small", loc="lower right")
    return _svg(figure)


def _panels(task, records: Sequence[dict]) -> dict[tuple[str, str], dict[str, list[dict]]]:
    """(protocol, interface) -> algorithm -> records with episodes; in the task's order of protocols
    and interfaces, algorithms by name."""
    panels: dict[tuple[str, str], dict[str, list[dict]]] = defaultdict(lambda: defaultdict(list))
    for r in records:
        if r["episodes"]:
            panels[(r["protocol"], r["interface"])][r["algorithm"]].append(r)
    protocols, interfaces = [p.name for p in task.protocols], list(task.interfaces)

    def rank(key):
        protocol, interface = key
        return _index(protocols, protocol), protocol, _index(interfaces, interface), interface

    return {k: dict(sorted(panels[k].items())) for k in sorted(panels, key=rank)}


def _index(names: Sequence[str], name: str) -> int:
    return names.index(name) if name in names else len(names)


def distributions(task, records: Sequence[dict]) -> dict[tuple[str, str], list[tuple[str, int, list[float]]]]:
    """(protocol, interface) -> [(algorithm, seeds, the primary metric of each single episode)], the
    best median first (in the metric's direction; ties by name)."""
    metric = plugins.suite().metrics.get(task.primary_metric)
    sign = -1.0 if metric.higher_is_better else 1.0
    out = {}
    for panel, algorithms in _panels(task, records).items():
        boxes = [(algorithm, len(runs), [float(metric.fn([types.SimpleNamespace(**e)]))
                                         for r in runs for e in r["episodes"]])
                 for algorithm, runs in algorithms.items()]
        out[panel] = sorted(boxes, key=lambda box: (sign * statistics.median(box[2]), box[0]))
    return out


def render_distribution(task_id: str, budget: str, records: Sequence[dict]) -> str:
    """Box plots of the primary metric per evaluation episode, as deterministic SVG."""
    task = _task(task_id)
    panels = distributions(task, records)
    widest = max(len(boxes) for boxes in panels.values())
    figure, axes = _figure(1, len(panels), max(5.0, 0.6 * widest), 3.8, f"{task_id} · budget {budget}")
    arrow = "↑" if _higher(task.primary_metric) else "↓"
    for ax, ((protocol, interface), boxes) in zip(axes[0], panels.items()):
        ax.boxplot([values for _, _, values in boxes])
        ax.set_xticks(range(1, len(boxes) + 1), [f"{a} ({n} seeds)" for a, n, _ in boxes],
                      rotation=30, ha="right", fontsize="small")
        ax.set(title=f"{protocol} · {interface} actions", ylabel=f"{task.primary_metric} per episode {arrow}")
    return _svg(figure)


def step_means(runs: Sequence[dict], name: str) -> tuple[list[int], list[float]]:
    """(steps, mean of trace ``name`` over the episodes of ``runs`` that reach each step). A trace with
    a value at reset (T + 1 values, e.g. an info key) starts at step 0, one without (T values, e.g.
    reward) at step 1."""
    at: dict[int, list[float]] = defaultdict(list)
    for r in runs:
        for e in r["episodes"]:
            values = e["trace"].get(name, [])
            first = 1 if len(values) == e["length"] else 0
            for i, v in enumerate(values):
                at[first + i].append(v)
    steps = sorted(at)
    return steps, [statistics.fmean(at[s]) for s in steps]


def render_traces(task_id: str, budget: str, records: Sequence[dict]) -> str:
    """The per-step mean of each trace, a row per trace and a column per (protocol, interface), a line
    per algorithm (all episodes of all its seeds), as deterministic SVG."""
    task = _task(task_id)
    panels = _panels(task, records)
    figure, axes = _figure(len(task.traces), len(panels), 5, 3, f"{task_id} · budget {budget}")
    for row, name in zip(axes, task.traces):
        for ax, ((protocol, interface), algorithms) in zip(row, panels.items()):
            for algorithm, runs in algorithms.items():
                ax.plot(*step_means(runs, name), label=f"{algorithm} ({len(runs)} seeds)")
            ax.set(title=f"{protocol} · {interface} actions", xlabel="step", ylabel=f"{name} (mean over episodes)")
            ax.xaxis.get_major_locator().set_params(integer=True)
            ax.legend(fontsize="small")
    return _svg(figure)


def _has_curves(task_id: str, runs: Sequence[dict]) -> bool:
    return any(r["curve"] for r in runs)


def _has_traces(task_id: str, runs: Sequence[dict]) -> bool:
    task = _task(task_id)
    return bool(task and task.traces) and any(r["episodes"] for r in runs)


PLOTS = {"curves": (_has_curves, render_curves), "distribution": (_has_traces, render_distribution),
         "traces": (_has_traces, render_traces)}  # kind -> (whether a (task, budget) gets it, how to draw it)


