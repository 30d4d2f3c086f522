"""The reproduction report: each source's published numbers and claims beside our rows, with verdicts.

The verdicts are computed from the records (`benchsuite reproduce`, `REPRODUCTION.md` and a section of
the page).

A published number is *reproduced* when it lies inside our row's 95% interval (the seeds' range under
5 seeds: such a line says it is provisional), *ordering only* when it does not but our rows order it against the
source's other numbers on the same protocol as the source does, with P(improvement) >= 0.9; two published
numbers are ordered when they differ by more than the sum of their stated SDs (by any amount where the
source states none). A `Claim` is *reproduced* when its ordering holds with P(improvement) >= 0.9, its
tie when the 95% interval of the difference holds 0, its ratio when the claimed ratio lies inside our
interval (*ordering only*: the interval lies on the claimed side of 1). *not run*: a row it needs is
not recorded at the claim's budget. Every line that is not reproduced links to the card's paragraph
that explains it, where the card has one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .. import stats
from ..specs import REGIMES, heading_anchor, paper_budget
from . import snapshot
from .rows import CI_SEEDS, PAIR_REPS, Row, counted, group_of, number, registered_task
from .markdown import cell, interval_text

VERDICTS = ("reproduced", "ordering only", "not reproduced", "not run")
SURE = 0.9  # P(improvement) at which an ordering counts as holding


@dataclass(frozen=True)
class Line:
    source: str  # "000": the source document's number
    task: str
    claim: str  # what the source claims, in its own words or as "ppo on train-to-test: 1000"
    where: str  # where the source says so
    published: str  # the published value ("" for an ordering)
    ours: str  # budget, seeds, mean [95% CI] of each row it needs, and the statistic that decides
    verdict: str
    why: str = ""  # the card's explanation, from the repository's root: docs/tasks/<task>.md#<heading> ("": none)


def lines(rows: Sequence[Row], records: Sequence[dict]) -> list[Line]:
    """The report's lines for every task that reports its source's numbers and claims."""
    out = []
    for task_id in sorted({r.task for r in rows} | {r["task"] for r in records} | set(snapshot.described())):
        task = registered_task(task_id)
        if task is None or not reports(task):
            continue
        number_of = source_of(task)
        finder = _Finder(task, rows, records)
        out += [_figure_line(task, number_of, finder, p) for p in task.published]
        out += [_claim_line(task, number_of, finder, c) for c in task.claims]
    return out


def reports(task) -> bool:
    """Whether the task (its spec or snapshot) has lines in the report."""
    return bool(task.reported and (task.published or task.claims))


def source_of(task) -> str:
    """The number of the task's source document ("000"), its lines' source in the report."""
    return task.source.split("_")[0] or task.id


@dataclass(frozen=True, order=True)
class Need:
    """A row the report reads, or one its task plans: what `benchsuite reproduce --missing` plans the missing
    seeds of."""

    task: str
    algorithm: str
    protocol: str
    interface: str
    regime: str  # "": the algorithm's own
    budget: str
    table: str = ""  # "": the algorithm's default


def needs(task_ids: Sequence[str]) -> list[Need]:
    """Every row the report's lines of these tasks read, and every row they plan, once each."""
    out = set()
    for task in filter(None, map(registered_task, task_ids)):
        if reports(task):
            out |= {Need(task.id, p.algorithm, p.protocol, p.interface, "", _budget(task)) for p in task.published}
            out |= {Need(task.id, s.algorithm, s.protocol, s.interface, s.regime, s.budget or c.budget, s.table)
                    for c in task.claims for s in (c.a, c.b)}
            out |= {Need(task.id, s.algorithm, s.protocol, s.interface, s.regime, s.budget or _budget(task), s.table)
                    for s in task.planned}
    return sorted(out)


def counts(report: Sequence[Line]) -> dict[str, int]:
    return {v: sum(line.verdict == v for line in report) for v in VERDICTS}


class _Finder:
    """Our row for an (algorithm, protocol, interface, regime) at a budget, and its seeds' values."""

    def __init__(self, task, rows: Sequence[Row], records: Sequence[dict]):
        self.task, self.records = task, records
        self.rows = [r for r in rows if r.task == task.id and not r.published and not r.split]

    def row(self, algorithm: str, protocol: str, interface: str, regime: str, budget: str,
            table: str = "") -> Row | None:
        """The row of ``algorithm``'s default table there (else of its outdated configuration with the most
        seeds), or of its named ``table``; "" regime: the algorithm's own, not a task's observation ablation."""
        name = algorithm + (f" ({table})" if table else "")
        fits = [r for r in self.rows if (r.algorithm, r.protocol, r.interface, r.budget) == (algorithm, protocol,
                                                                                           interface, budget)
                and (r.regime == regime if regime else r.regime in REGIMES)
                and (r.name == name or r.name.startswith(f"{name} ["))]
        return max(fits, key=lambda r: (r.name == name, r.seeds), default=None)

    def values(self, row: Row, measure: str) -> tuple[list[float] | None, bool]:
        """Each seed's score, the SD of its episodes' scores, its curve's roughness, or its training steps to
        the task's threshold (and whether some seed never reached it: its whole budget counted, a bound);
        None: a seed lacks what it is read from (2 episodes' scores, 2 curve points, a curve)."""
        if measure == "score":
            return list(row.scores), False
        runs = [r for r in self.records if group_of(r) == row.group]
        if measure == "spread":
            scores = [snapshot.episode_scores(r) for r in runs]
            if not all(s is not None and len(s) >= 2 for s in scores):
                return None, False
            return [float(np.std(s, ddof=1)) for s in scores], False
        if not all(len(r["curve"]) >= (2 if measure == "roughness" else 1) for r in runs):
            return None, False
        curves = [[p["value"] for p in r["curve"]] for r in runs]
        if measure == "roughness":
            return [float(np.abs(np.diff(values)).mean()) for values in curves], False
        steps = [stats.steps_to_threshold([p["step"] for p in r["curve"]], values, self.task.threshold,
                                          row.higher_is_better) for r, values in zip(runs, curves)]
        return [float(s if s is not None else r["train_steps"]) for s, r in zip(steps, runs)], None in steps


def _figure_line(task, source: str, finder: _Finder, p) -> Line:
    claim = f"{p.algorithm} on {p.protocol}" + (f" ({p.interface})" if len(task.interfaces) > 1 else "") + (
        f", {p.note}" if p.note else "")
    published = number(p.mean) + (f" ± {number(p.sd)}" if p.sd is not None else "")
    budget = _budget(task)
    row = finder.row(p.algorithm, p.protocol, p.interface, "", budget)
    if row is None:
        return Line(source, task.id, claim, p.source, published, f"no {budget} row", "not run")
    interval = row.mean_ci or stats.Interval(row.mean, row.mean, row.mean)
    if interval.low <= p.mean <= interval.high:
        verdict = "reproduced"
    else:
        others = [(q, finder.row(q.algorithm, q.protocol, q.interface, "", budget)) for q in task.published
                  if q is not p and (q.protocol, q.metric) == (p.protocol, p.metric)
                  and _ordered(p, q)]
        holds = [o is not None and _holds(*((row, o) if (p.mean > q.mean) == row.higher_is_better else (o, row)))
                 for q, o in others]
        verdict = "ordering only" if holds and all(holds) else "not reproduced"
    return Line(source, task.id, claim, p.source, published, _describe(row) + _provisional(row), verdict,
                _why(task, p.why, verdict))


def _claim_line(task, source: str, finder: _Finder, c) -> Line:
    a, b = (finder.row(s.algorithm, s.protocol, s.interface, s.regime, s.budget or c.budget, s.table)
            for s in (c.a, c.b))
    published = "" if c.value is None else f"{c.value}x"
    if a is None or b is None:
        missing = ", ".join(f"{s.budget or c.budget} row of {s.algorithm}" + (f" ({s.table})" if s.table else "")
                            + f" on {s.protocol}" + (f" ({s.regime})" if s.regime else "")
                            for s, r in ((c.a, a), (c.b, b)) if r is None)
        return Line(source, task.id, c.text, c.source, published, f"no {missing}", "not run")
    (x, x_bound), (y, y_bound) = finder.values(a, c.measure), finder.values(b, c.measure)
    if x is None or y is None:
        lacks = "per-episode scores" if c.measure == "spread" else "learning curve"
        return Line(source, task.id, c.text, c.source, published, f"a row it needs has no {lacks}", "not run")
    if c.kind == "better":
        p = _p_better(x, y, a.higher_is_better if c.measure == "score" else False)  # fewer steps, smoother, narrower
        decides, verdict = f"P(a better) {_iv(p)}", "reproduced" if p.point >= SURE else "not reproduced"
    elif c.kind == "tie":
        d = stats.difference(x, y, reps=PAIR_REPS)
        decides, verdict = f"a − b {_iv(d)}", "reproduced" if d.low <= 0 <= d.high else "not reproduced"
    else:
        above, below = (x, y) if c.measure == "score" else (y, x)  # fewer steps, smoother, narrower: b over a
        if not sum(below):
            return Line(source, task.id, c.text, c.source, published, "no ratio: its denominator's mean is 0",
                        "not reproduced")
        r = stats.ratio(above, below, reps=PAIR_REPS)
        decides = f"{'a over b' if c.measure == 'score' else 'b over a'} {_iv(r)}"
        same_side = r.low > 1 if c.value > 1 else r.high < 1
        verdict = "reproduced" if r.low <= c.value <= r.high else "ordering only" if same_side else "not reproduced"
    bound = " (some seed never reached it: its budget counted)" if x_bound or y_bound else ""
    several = len(task.interfaces) > 1  # name each row's interface
    ours = (f"a = {_describe(a, c.measure, x, task.threshold, several, c.a.regime)}; "
            f"b = {_describe(b, c.measure, y, task.threshold, several, c.b.regime)}; "
            f"{decides}{bound}{_provisional(a, b)}")
    return Line(source, task.id, c.text, c.source, published, ours, verdict, _why(task, c.why, verdict))


def _describe(row: Row, measure: str = "score", values: Sequence[float] = (), threshold: float | None = None,
              interface: bool = False, ablation: str = "") -> str:
    """"ppo on normal (paper, 5 seeds): 1976.08 [1100.00, 2600.00]" (a range under 5 seeds; ``interface``:
    "ppo (discrete) on ..."; an observation ``ablation``: "... on static (no-obstacle-obs) ..."); on another
    measure, the mean of each seed's ``values``: "... mean 20000 steps to 195", "... mean curve roughness
    310.50"."""
    name = f"{row.name} ({row.interface})" if interface else row.name
    where = f"{row.protocol} ({ablation})" if ablation else row.protocol
    if measure != "score":
        mean = sum(values) / len(values)
        what = {"steps": f"{number(mean, '.0f')} steps to {threshold:g}",
                "roughness": f"curve roughness {number(mean)} (mean |change| between curve points)",
                "spread": f"SD of its{f' {row.episodes_per_seed}' if row.episodes_per_seed else ''} "
                          f"episodes' scores {number(mean)}"}[measure]
        return f"{name} on {where} ({row.budget}, {counted(len(values), 'seed')}): mean {what}"
    score = interval_text(row.mean_ci, row.mean, row.interval)
    return f"{name} on {where} ({row.budget}, {counted(row.seeds, 'seed')}): {score}"


def _provisional(*rows: Row) -> str:
    return f" (under {CI_SEEDS} seeds: provisional)" if min(r.seeds for r in rows) < CI_SEEDS else ""


def _iv(i: stats.Interval) -> str:
    return f"{number(i.point)} [{number(i.low)}, {number(i.high)}]"


def _holds(better: Row, worse: Row) -> bool:
    """Whether our rows say ``better`` beats ``worse`` with P(improvement) >= SURE."""
    return _p_better(better.scores, worse.scores, better.higher_is_better).point >= SURE


def _p_better(x: Sequence[float], y: Sequence[float], higher_is_better: bool) -> stats.Interval:
    """rliable's P(a run of x beats a run of y), in the direction of the measure."""
    sign = 1.0 if higher_is_better else -1.0
    return stats.probability_of_improvement([[sign * v for v in x]], [[sign * v for v in y]], reps=PAIR_REPS)


def _ordered(p, q) -> bool:
    """Whether the source orders two of its numbers: they differ by more than their stated SDs."""
    return abs(p.mean - q.mean) > (p.sd or 0.0) + (q.sd or 0.0)


def _budget(task) -> str:
    return paper_budget(task.budgets)


def _why(task, heading: str, verdict: str) -> str:
    return f"docs/tasks/{task.id}.md#{heading_anchor(heading)}" if heading and verdict != "reproduced" else ""


def render_markdown(report: Sequence[Line]) -> str:
    """`REPRODUCTION.md`: the counts, then a table per source."""
    tally = counts(report)
    out = ["# Reproduction", "",
           "Generated by `benchsuite leaderboard` (and printed by `benchsuite reproduce`) from the recorded runs and "
           "the tasks' published numbers and claims; do not edit by hand. " + " ".join(__doc__.split("\n\n")[1].split()),
           "", f"**{len(report)} lines:** " + ", ".join(f"{n} {v}" for v, n in tally.items()) + ".", ""]
    for source in dict.fromkeys(line.source for line in sorted(report, key=lambda x: x.source)):
        of = [line for line in report if line.source == source]
        out += [f"## {source} ({', '.join(dict.fromkeys(line.task for line in of))})", "",
                "| claim | where | published | ours | verdict |", "|---|---|---:|---|---|"]
        out += [f"| {cell(x.claim)} | {cell(x.where)} | {cell(x.published)} | {cell(x.ours)} | "
                f"{x.verdict}{f' ([why](../{x.why}))' if x.why else ''} |" for x in of] + [""]
    return "\n".join(out)
