"""The leaderboard's plots, deterministic SVG: learning curves, per-episode distributions, per-step traces."""

from __future__ import annotations

import io
import statistics
import textwrap
from collections import defaultdict
from collections.abc import Sequence

from .. import stats
from ..results import identity
from . import snapshot
from .rows import (PAIR_REPS, Aggregate, Row, arrow, compared, counted, higher_is_better, main_rows, names,
                   registered_task)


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

    matplotlib.rcParams.update({"svg.hashsalt": "benchsuite", "svg.fonttype": "none",
                                "text.parse_math": False})  # names from records are text, never mathtext
    figure = Figure(figsize=(width * cols, height * rows), layout="constrained")
    if title:  # wrapped to the figure's width (about 11 characters an inch at the default size)
        figure.suptitle("\n".join(textwrap.fill(line, max(40, int(11 * width * cols))) for line in title.splitlines()))
    return figure, figure.subplots(rows, cols, squeeze=False)


def _svg(figure) -> str:
    buffer = io.StringIO()
    figure.savefig(buffer, format="svg", metadata={"Date": None, "Creator": None})
    return buffer.getvalue()


def render_curves(task_id: str, budget: str, records: Sequence[dict]) -> str:
    """Learning curves (the mean across seeds, its bootstrap 95% interval as a band), one column per
    protocol: against environment steps (top) and against the cell's wall time (bottom), as
    deterministic SVG. Records made before curves kept their wall time place their points at the
    run's mean rate (marked "wall time interpolated").

    The task's fixed references (e.g. random's, a published LQR's) appear as dashed lines, and frame
    the y axis when the protocol has both.
    """
    task = registered_task(task_id)
    protocols = list(dict.fromkeys(r["protocol"] for r in records if r["curve"]))
    figure, axes = _figure(2, len(protocols), 5, 3.6)
    named = names(records)
    for column, protocol in enumerate(protocols):
        runs = [r for r in records if r["protocol"] == protocol]
        for ax, against in zip((axes[0][column], axes[1][column]), ("steps", "wall")):
            for name in sorted({named[identity(r)] for r in runs if r["curve"]}):
                _draw_curve(ax, name, [r for r in runs if named[identity(r)] == name and r["curve"]], against)
            interfaces = {r["interface"] for r in runs}
            _references(ax, task, protocol, interfaces.pop() if len(interfaces) == 1 else "")
            ax.set(title=f"{task_id} · {protocol} · budget {budget}", ylabel=task.primary_metric if task else "score",
                   xlabel="environment steps" if against == "steps" else "wall time (minutes)")
            ax.legend(fontsize="x-small", loc="best")
    return _svg(figure)


def _draw_curve(ax, name: str, runs: Sequence[dict], against: str) -> None:
    """One row's curve: the seeds' mean at each curve point (as far as every seed's goes) and its band."""
    curves = [r["curve"] for r in runs]
    length = min(len(c) for c in curves)
    if against == "steps":
        xs, note = [p["step"] for p in curves[0][:length]], ""
    else:
        walls = [_wall_times(r)[:length] for r in runs]
        xs = [statistics.fmean(w[i] for w in walls) / 60 for i in range(length)]
        note = "" if all(r["provenance"].get("curve_wall_s") for r in runs) else ", wall time interpolated"
    values = [[c[i]["value"] for c in curves] for i in range(length)]
    bands = [stats.interval([sorted(v)], stats.mean, reps=500) for v in values]  # a picture: fewer resamples
    ax.plot(xs, [b.point for b in bands], label=f"{name} ({len(curves)} seeds{note})")
    ax.fill_between(xs, [b.low for b in bands], [b.high for b in bands], alpha=0.2)


def _wall_times(record: dict) -> list[float]:
    """Seconds into the cell of each curve point: recorded, or at the run's mean rate for older records."""
    recorded = record["provenance"].get("curve_wall_s")
    if recorded and len(recorded) == len(record["curve"]):
        return recorded
    rate = record["provenance"]["wall_time_s"] / max(record["train_steps"], 1)
    return [p["step"] * rate for p in record["curve"]]


def _references(ax, task, protocol: str, interface: str) -> None:
    """The task's fixed references for the panel, as dashed lines framing the y axis."""
    levels = {}
    for role in ("high", "low"):
        reference = task.reference(role, protocol, interface) if task else None
        if reference:
            levels[role] = reference.score
            ax.axhline(reference.score, linestyle="--" if role == "high" else ":", color="gray",
                       label=f"{reference.label} ({role} reference)")
    if len(levels) == 2:  # frame the references; early curve points far below them are cut off
        span = levels["high"] - levels["low"]
        ax.set_ylim(min(levels.values()) - 0.1 * abs(span), max(levels.values()) + 0.1 * abs(span))


def _panels(task, records: Sequence[dict]) -> dict[tuple[str, str], dict[str, list[dict]]]:
    """(protocol, interface) -> algorithm -> records with episodes; in the task's order of protocols
    and interfaces, algorithms by name."""
    panels: dict[tuple[str, str], dict[str, list[dict]]] = defaultdict(lambda: defaultdict(list))
    named = names(records)
    for r in records:
        if r["episodes"]:
            panels[(r["protocol"], r["interface"])][named[identity(r)]].append(r)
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
    sign = -1.0 if higher_is_better(task, task.primary_metric) else 1.0
    out = {}
    for panel, algorithms in _panels(task, records).items():
        scored = {algorithm: [(r, s) for r in runs if (s := snapshot.episode_scores(r)) is not None]
                  for algorithm, runs in algorithms.items()}
        boxes = [(algorithm, len(runs), [x for _, s in runs for x in s]) for algorithm, runs in scored.items() if runs]
        out[panel] = sorted(boxes, key=lambda box: (sign * statistics.median(box[2]), box[0]))
    return out


def render_distribution(task_id: str, budget: str, records: Sequence[dict]) -> str:
    """Box plots of the primary metric per evaluation episode, as deterministic SVG."""
    task = registered_task(task_id)
    panels = distributions(task, records)
    widest = max(len(boxes) for boxes in panels.values())
    figure, axes = _figure(1, len(panels), max(5.0, 0.6 * widest), 3.8, f"{task_id} · budget {budget}")
    direction = arrow(higher_is_better(task, task.primary_metric))
    for ax, ((protocol, interface), boxes) in zip(axes[0], panels.items()):
        ax.boxplot([values for _, _, values in boxes])
        ax.set_xticks(range(1, len(boxes) + 1), [f"{a} ({n} seeds)" for a, n, _ in boxes],
                      rotation=30, ha="right", fontsize="small")
        ax.set(title=f"{protocol} · {interface} actions", ylabel=f"{task.primary_metric} per episode {direction}")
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
    task = registered_task(task_id)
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
    task = registered_task(task_id)
    return bool(task and task.traces) and any(r["episodes"] for r in runs)


PLOTS = {"curves": (_has_curves, render_curves), "distribution": (_has_traces, render_distribution),
         "traces": (_has_traces, render_traces)}  # kind -> (whether a (task, budget) gets it, how to draw it)




# -- plots over rows: the statistics the tables show, as pictures ----------------------------------
def interval_plots(rows: Sequence[Row]) -> dict[str, str]:
    """Per (task, budget): each protocol's IQM and its 95% interval per algorithm (the seeds' range under 5
    seeds, marked; ours only; oracles marked), the best on top in the metric's direction."""
    groups: dict[tuple[str, str], list[Row]] = defaultdict(list)
    for r in rows:
        if not r.published and r.iqm is not None:
            groups[(r.task, r.budget)].append(r)
    out = {}
    for (task_id, budget), of in sorted(groups.items()):
        panels = list(dict.fromkeys((r.protocol, r.interface) for r in of))
        height = max(len([r for r in of if (r.protocol, r.interface) == p]) for p in panels)
        figure, axes = _figure(1, len(panels), 4.5, 0.9 + 0.35 * height, f"{task_id} · budget {budget}")
        for ax, (protocol, interface) in zip(axes[0], panels):
            panel = [r for r in of if (r.protocol, r.interface) == (protocol, interface)][::-1]
            ys = range(len(panel))
            ax.errorbar([r.iqm.point for r in panel], ys, fmt="o", capsize=3,  # identical seeds: IQM and bounds
                        xerr=[[max(0.0, r.iqm.point - r.iqm.low) for r in panel],  # differ by rounding only
                              [max(0.0, r.iqm.high - r.iqm.point) for r in panel]])
            ax.set_yticks(ys, [r.name + (" (oracle)" if r.regime == "privileged" else "")
                               + (f" [{r.regime}]" if r.regime not in ("privileged", "proprioceptive") else "")
                               + (f" ({r.seeds} seeds: range)" if r.interval == "range" else "")
                               for r in panel], fontsize="small")
            ax.set(title=f"{protocol} · {interface}",
                   xlabel=f"{panel[0].metric} {arrow(panel[0].higher_is_better)}: IQM, 95% CI (5+ seeds)")
        out[plot_path(task_id, budget, "intervals")] = _svg(figure)
    return out


def improvement_plots(rows: Sequence[Row]) -> dict[str, str]:
    """Per task: the matrix P(row algorithm > column algorithm) on its main protocol (rliable's
    probability of improvement over seeds; the rows the suite-level score takes, oracles left out)."""
    out = {}
    for task_id, of in compared(rows).items():
        sign = 1.0 if of[0].higher_is_better else -1.0
        matrix = [[stats.probability_of_improvement([[sign * x for x in a.scores]], [[sign * x for x in b.scores]],
                                                    reps=PAIR_REPS).point for b in of] for a in of]
        figure, axes = _figure(1, 1, 1.2 + 0.55 * len(of), 0.9 + 0.5 * len(of),
                               f"{task_id} · {of[0].protocol}\nP(row better than column)")
        ax = axes[0][0]
        image = ax.imshow(matrix, vmin=0, vmax=1, cmap="RdBu")
        names = [r.name for r in of]
        ax.set_xticks(range(len(of)), names, rotation=45, ha="right", fontsize="small")
        ax.set_yticks(range(len(of)), names, fontsize="small")
        for i, line in enumerate(matrix):
            for j, p in enumerate(line):
                ax.text(j, i, f"{p:.2f}", ha="center", va="center", fontsize="x-small")
        figure.colorbar(image, ax=ax, shrink=0.8)
        out[f"plots/{task_id}-improvement.svg"] = _svg(figure)
    return out


def profile_style(n: int, oracle: bool) -> dict[str, str]:
    """The n-th profile line's colour and dashes: oracle lines dashed, the others solid, then -. and :, so
    that no two lines of a kind look alike up to 30 (matplotlib's cycle has 10 colours)."""
    return {"color": f"C{n % 10}", "linestyle": "--" if oracle else ("-", "-.", ":")[n // 10 % 3]}


def profile_plot(aggregates: Sequence[Aggregate], rows: Sequence[Row]) -> dict[str, str]:
    """rliable's performance profile: per algorithm, the fraction of its runs (normalized, pooled
    over the tasks of the suite-level table) scoring above each threshold tau."""
    if not aggregates:
        return {}
    runs = defaultdict(list)
    for r in main_rows(rows):
        runs[(r.name, r.regime)] += [float(stats.normalize(x, *r.references)) for x in r.scores]
    taus = [i / 50 for i in range(-25, 76)]  # -0.5 .. 1.5
    figure, axes = _figure(1, 1, 8, 4, "performance profiles: normalized scores, all tasks")
    ax = axes[0][0]
    drawn = defaultdict(int)  # lines so far, oracle and not
    for a in aggregates:
        scores = runs[(a.algorithm, a.regime)]
        oracle = a.regime == "privileged"
        label = f"{a.algorithm}{' (oracle)' if oracle else ''} ({counted(len(a.tasks), 'task')})"
        ax.plot(taus, [sum(s > t for s in scores) / len(scores) for t in taus], label=label,
                **profile_style(drawn[oracle], oracle))
        drawn[oracle] += 1
    ax.set(xlabel="normalized score τ", ylabel="fraction of runs with score > τ", ylim=(0, 1.02))
    ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return {"plots/suite-profiles.svg": _svg(figure)}
