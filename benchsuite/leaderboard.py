"""Render the leaderboard from recorded results only: `README.md`, `leaderboard.csv`, the
records' JSON Schema, `schema.json`, and SVG plots under `plots/`, per (task, budget):

- `<task>-<budget>-curves.svg`: learning curves, where some run recorded one;
- `<task>-<budget>-distribution.svg`: the primary metric of every single evaluation episode, one box
  per algorithm (seeds pooled), one panel per (protocol, interface);
- `<task>-<budget>-traces.svg`: the per-step mean of each of the task's traces, a row per trace.

The last two only for tasks that declare ``traces`` (their records carry per-step data; a task
without traces keeps its leaderboard as it was).

Generic over tasks: it reads each task's primary metric, the metric's direction, its traces and
its published numbers from the registry, never a task by name. Same records in, same bytes out.
"""

from __future__ import annotations

import csv
import io
import json
import math
import statistics
import types
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from . import plugins, stats
from .errors import BenchsuiteError, UnknownIdError
from .results import read_jsonl, schema

PLOT_ALT = {"curves": "learning curves", "distribution": "per-episode distribution of the primary metric",
            "traces": "per-step traces"}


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


def _num(x: float | None, fmt: str = ".2f") -> str:
    return "" if x is None else format(x, fmt)


def render_markdown(rows: Sequence[Row], n_records: int, plots: Sequence[str] = (), sources: str = "") -> str:
    out = ["# Leaderboard", "",
           f"Generated by `benchsuite leaderboard` from {n_records} recorded runs ({sources}); "
           "do not edit by hand. Scores are the suite's own evaluation on held-out contexts, each seed's mean over "
           "its evaluation episodes, then across seeds: the interquartile mean (IQM) and the mean, each with a "
           "stratified-bootstrap 95% interval (rliable's definitions; 2000 resamples, fixed seed; from 2 seeds "
           "on, and crude with 3), the median, and mean ± SD (sample SD) for comparison with papers. "
           "*Published* quotes the source document; it is not our measurement.", ""]
    for task_id in dict.fromkeys(r.task for r in rows):
        task = _task(task_id)
        out += [f"## {task_id}", "", (task.summary if task else ""), ""]
        out += [f"![{_plot_alt(p)}]({p})" for p in plots if p.startswith(f"plots/{task_id}-")] + [""]
        for protocol in dict.fromkeys(r.protocol for r in rows if r.task == task_id):
            group = [r for r in rows if r.task == task_id and r.protocol == protocol]
            metric = group[0].metric
            arrow = "↑" if group[0].higher_is_better else "↓"
            by_interface = task is not None and len(task.interfaces) > 1 and not isinstance(task.actions, str)
            for interface in dict.fromkeys(r.interface for r in group) if by_interface else [None]:
                title = f"### protocol `{protocol}`" + (f", `{interface}` actions" if interface else "")
                shown = "".join(f" {m} |" for m in task.shown) if task else ""
                rollouts = any(r.rollout for r in group)
                out += [title, "",
                        f"| algorithm | budget | regime | {metric} {arrow} IQM [95% CI] | mean [95% CI] | median | "
                        f"mean ± SD |{shown} seeds | contexts | episodes/seed | train steps | published |"
                        + (" rollout |" if rollouts else ""),
                        "|---|---|---|---:|---:|---:|---:|" + "---:|" * len(task.shown if task else ())
                        + "---:|---:|---:|---:|---|" + ("---|" if rollouts else "")]
                out += [_markdown_row(r, rollouts) for r in group if interface in (None, r.interface)] + [""]
        out += _gap_table(task, [r for r in rows if r.task == task_id])
    return "\n".join(out)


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


def _gap_table(task, rows: Sequence[Row]) -> list[str]:
    """Each algorithm's generalization gap: its in-distribution score minus its out-of-distribution one."""
    by = {(r.protocol, r.algorithm, r.budget, r.regime, r.interface): r for r in rows if r.mean is not None}
    out = []
    for inside, outside in generalization_pairs(task):
        lines = [f"| {algorithm} | {budget} | {regime} | {_num(r.mean)} | {_num(r_out.mean)} | {_num(r.mean - r_out.mean)} |"
                 for (protocol, algorithm, budget, regime, interface), r in sorted(by.items())
                 if protocol == inside and (r_out := by.get((outside, algorithm, budget, regime, interface)))]
        if lines:
            out += [f"### generalization gap: `{inside}` − `{outside}`", "",
                    "The in-distribution score minus the out-of-distribution one, same training contexts (seed means).",
                    "", f"| algorithm | budget | regime | `{inside}` | `{outside}` | gap |", "|---|---|---|---:|---:|---:|",
                    *lines, ""]
    return out


def _interval(interval: stats.Interval | None, mean: float | None) -> str:
    """"12.34 [10.00, 14.00]"; one seed: its score alone; no run: empty."""
    if interval is None:
        return "" if mean is None else _num(mean)
    return f"{_num(interval.point)} [{_num(interval.low)}, {_num(interval.high)}]"


def _mean_pm_sd(mean: float | None, sd: float | None) -> str:
    return "not run" if mean is None else _num(mean) + (f" ± {_num(sd)}" if sd is not None else "")


def _markdown_row(r: Row, rollouts: bool = False) -> str:
    published = f"{r.published} — {r.source}" if r.published else ""
    regime = "privileged (oracle)" if r.regime == "privileged" else r.regime
    task = _task(r.task)
    values = dict((m, (mean, sd)) for m, mean, sd in r.shown)
    shown = "".join(f" {_mean_pm_sd(*values[m]) if m in values else ''} |" for m in (task.shown if task else ()))
    return (f"| {r.algorithm} | {r.budget} | {regime} | {_interval(r.iqm, r.mean)} | {_interval(r.mean_ci, r.mean)} | "
            f"{_num(r.median)} | {_mean_pm_sd(r.mean, r.sd)} |{shown} {r.seeds} | {r.contexts or ''} | "
            f"{r.episodes_per_seed or ''} | {r.train_steps if r.train_steps is not None else ''} | {published} |"
            + (f" {f'![{r.algorithm} rollout](media/{r.rollout})' if r.rollout else ''} |" if rollouts else ""))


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


def _plot_alt(path: str) -> str:
    return PLOT_ALT.get(path.removesuffix(".svg").rsplit("-", 1)[-1], "plot")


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


def render(records: Sequence[dict], sources: str = "`leaderboard/results`") -> dict[str, str]:
    rows = build_rows(records)
    plots = {plot_path(task_id, budget, kind): draw(task_id, budget, runs)
             for (task_id, budget), runs in _by_task_budget(records).items()
             for kind, (wanted, draw) in PLOTS.items() if wanted(task_id, runs)}
    files = {"README.md": render_markdown(rows, len(records), list(plots), sources),
             "leaderboard.csv": render_csv(rows),
             "schema.json": json.dumps(schema(), indent=2, sort_keys=True) + "\n"}
    files.update(plots)
    return files


def write(files: dict[str, str], out: Path) -> None:
    for name, text in files.items():
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        (out / name).write_text(text)


def stale(files: dict[str, str], out: Path) -> list[str]:
    """The generated files whose committed copy under ``out`` differs (or is missing)."""
    return [name for name, text in files.items()
            if not (out / name).exists() or (out / name).read_text() != text]
