"""Leaderboard rows, from records only: the statistics of each row and the tables across rows.

A row is one (task, protocol, regime, budget, algorithm, interface, fingerprint, evaluation split).

A row pools only runs of one fingerprint (the same resolved hyper-parameters, training steps and
algorithm plugin major version) on one evaluation split, and is named by its algorithm and, for a
named hyper-parameter table, the table (`ppo (zoo)`); a private split's rows add the split's name
(`ppo [private-…]`) and come after the public ones; two rows that would still share a name add their
fingerprints.
"""

from __future__ import annotations

import dataclasses
import math
import statistics
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass, field

from .. import plugins, stats
from ..results import identity, load_records, record_fingerprint  # noqa: F401 (load_records: the package's API)
from . import snapshot
from .snapshot import TaskSnapshot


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
    published: bool = False  # a number a source document reports (its own row), not our measurement
    source: str = ""  # of a published row: the document and its note
    shown: tuple[tuple[str, float, float | None], ...] = ()  # (metric, mean, sd) of the task's shown metrics
    rollout: str = ""  # the GIF of the lowest seed that has one, in the media folder beside the results
    map: str = ""  # its stored policies' generalization map (`maps`), in the plots folder; "": none rescored
    iqm: stats.Interval | None = None  # across seeds, with its stratified-bootstrap 95% interval (CI_SEEDS+
    # seeds; from 2 seeds on, the seeds' range: `spread`, `interval`)
    mean_ci: stats.Interval | None = None
    median: float | None = None  # of the seeds' scores
    contexts: int | None = None  # evaluation contexts per seed
    provenance: dict[str, str] = field(default_factory=dict)  # what the runs were made with (distinct values)
    scores: tuple[float, ...] = ()  # each seed's score, by seed
    curve: tuple[tuple[int, float], ...] = ()  # the learning curve's mean across seeds, (step, value)
    # Against the task's references (low = 0, high = 1; see `normalize`):
    references: tuple[float, float] | None = None
    normalized: stats.Interval | None = None  # IQM of the seeds' normalized scores, with its interval
    auc: float | None = None  # mean height of the normalized learning curve
    steps_to_threshold: int | None = None  # first curve point at the task's threshold (None: not reached)
    fingerprint: str = ""  # of every run in the row (`results.fingerprint`)
    name: str = ""  # what the tables call the row: the algorithm, its table's name, its fingerprint if needed

    split: str = ""  # the private evaluation split its runs were scored on ("": the public one)
    interval: str = ""  # what its intervals are: "95% CI", "range" (the seeds' min and max) under CI_SEEDS seeds, "one seed"

    def __post_init__(self):
        if not self.name:
            object.__setattr__(self, "name", self.algorithm)
        if not self.interval and self.scores:
            kind = "95% CI" if len(self.scores) >= CI_SEEDS else "range" if len(self.scores) > 1 else "one seed"
            object.__setattr__(self, "interval", kind)

    @property
    def group(self) -> tuple:
        """`group_of` each of its records."""
        return (*(getattr(self, f) for f in ROW_FIELDS), self.fingerprint, self.split)


def registered_task(task_id: str) -> TaskSnapshot | None:
    """The task's snapshot (`snapshot`), or None for records of a task nothing describes."""
    return snapshot.task(task_id)


CI_SEEDS = 5  # fewer seeds: a row's intervals are its seeds' range, not a 95% CI
ROW_FIELDS = ("task", "protocol", "regime", "budget", "algorithm", "interface")


def table_name(record: dict) -> str | None:
    """The name of the hyper-parameter table the record ran ("" the default): as the record says, or for
    a record made before records named it, the installed algorithm's table that resolves to its
    hyper-parameters (None if none does: an outdated configuration, which `names` tells apart by its
    fingerprint)."""
    if record.get("table") is not None:
        return record["table"]
    task = registered_task(record["task"])
    if task is not None and identity(record) in task.tables:
        return task.tables[identity(record)]
    from ..hyperparams import table_of  # a run from a store, not exported

    algorithms = plugins.suite().algorithms
    if record["algorithm"] not in algorithms:
        return None
    return table_of(algorithms.get(record["algorithm"]), record["task"], record["hyperparameters"])


def names(records: Sequence[dict]) -> dict[str, str]:
    """Each record's row name by `identity`: its algorithm, with its table's name where that is not the
    default table (``ppo (zoo)``). Where rows of one cell would share a name, an outdated configuration's
    (no table of today's resolves to it) adds its fingerprint, and so do all of them if several are of
    today's tables (a budget's steps changed: ``lqr [1a2b3c4d]``)."""
    tables = {identity(r): table_name(r) for r in records}
    named = {identity(r): r["algorithm"] + (f" ({t})" if (t := tables[identity(r)]) else "")
             + (f" [{r['eval_split']}]" if r.get("eval_split") else "") for r in records}

    def place(r: dict) -> tuple:  # where two rows would meet: the same cell but for the algorithm, the same name
        return (*(r[f] for f in ROW_FIELDS if f != "algorithm"), named[identity(r)])

    fingerprints, current = defaultdict(set), defaultdict(set)
    for r in records:
        fingerprints[place(r)].add(record_fingerprint(r))
        if tables[identity(r)] is not None:
            current[place(r)].add(record_fingerprint(r))

    def marked(r: dict) -> bool:
        return len(fingerprints[place(r)]) > 1 and (tables[identity(r)] is None or len(current[place(r)]) > 1)

    return {identity(r): named[identity(r)] + (f" [{record_fingerprint(r)}]" if marked(r) else "") for r in records}


def group_of(record: dict) -> tuple:
    """What the record's row is: its ROW_FIELDS, fingerprint and evaluation split (`Row.group` is the same)."""
    return (*(record[f] for f in ROW_FIELDS), record_fingerprint(record), record.get("eval_split", ""))


def trained(records: Sequence[dict]) -> list[dict]:
    """The records of runs that trained: not those that rescored a stored policy on another protocol (their
    policies trained elsewhere; a row of them would pool unlike runs under one protocol)."""
    return [r for r in records if not r.get("rescored_from")]


def build_rows(records: Sequence[dict]) -> list[Row]:
    """The rows of ``records`` (rescored ones left out: `trained`), and the published ones of their tasks (as
    the snapshots in use say)."""
    groups: dict[tuple, list[dict]] = defaultdict(list)
    for r in trained(records):
        groups[group_of(r)].append(r)
    named = names(records)
    rows = [_row(sorted(runs, key=lambda r: r["seed"]), registered_task(runs[0]["task"]), named[identity(runs[0])])
            for runs in groups.values()]
    for task in filter(None, map(registered_task, sorted({r.task for r in rows}))):
        rows += [_published_row(task, p) for p in task.published]
    return sorted(normalize(rows), key=_order)


def normalize(rows: Sequence[Row]) -> list[Row]:
    """Our rows with scores normalized to the task's fixed references (`TaskSpec.references`: documented
    numbers with sources, never recorded means): 0 at the low one, 1 at the high one, either may be passed;
    rows of a protocol without both references (or with equal ones) stay unnormalized."""
    out = []
    for r in rows:
        task = registered_task(r.task)
        levels = tuple((ref := task.reference(role, r.protocol, r.interface)) and ref.score if task else None
                       for role in ("low", "high"))
        if r.published or None in levels or levels[0] == levels[1]:
            out.append(r)
            continue
        low, high = levels
        normalized = sorted(float(stats.normalize(x, low, high)) for x in r.scores)
        curve_steps, curve_values = zip(*r.curve) if r.curve else ((), ())
        out.append(dataclasses.replace(
            r, references=(low, high), normalized=spread(normalized, stats.iqm) if len(normalized) > 1
            else stats.Interval(normalized[0], normalized[0], normalized[0]),
            auc=stats.area_under_curve(curve_steps, stats.normalize(curve_values, low, high)) if r.curve else None))
    return out


def _published_row(task, p) -> Row:
    """A source document's number as its own row: the seeds it states, no intervals (we have no runs)."""
    return Row(task.id, p.protocol, "—", "published", p.algorithm, p.interface, p.metric,
               higher_is_better(task, p.metric),
               p.seeds or 0, p.mean, p.sd, p.episodes, None, published=True,
               source=p.source + (f" ({p.note})" if p.note else ""))


def _row(runs: list[dict], task, name: str) -> Row:
    """The row of one group's runs (sorted by seed; one fingerprint)."""
    first = runs[0]
    metric = task.primary_metric if task else "return"
    scores = [r["metrics"][metric] for r in runs]
    iqm, mean_ci = _intervals(scores)
    curve = _mean_curve(runs)
    return Row(first["task"], first["protocol"], first["regime"], first["budget"], first["algorithm"],
               first["interface"], metric, higher_is_better(task, metric), len(runs), *_mean_sd(scores),
               episodes_per_seed=first["eval_episodes"] * first["n_eval_contexts"], train_steps=first["train_steps"],
               shown=tuple((m, *_mean_sd([r["metrics"][m] for r in runs])) for m in (task.shown if task else ())),
               rollout=next((r["media"]["rollout"] for r in runs if r.get("media", {}).get("rollout")), ""),
               iqm=iqm, mean_ci=mean_ci, median=statistics.median(scores), contexts=first["n_eval_contexts"],
               provenance=_provenance(runs), scores=tuple(scores), curve=curve,
               steps_to_threshold=stats.steps_to_threshold(*zip(*curve), task.threshold, higher_is_better(task, metric))
               if curve and task and task.threshold is not None else None,
               fingerprint=record_fingerprint(first), name=name, split=first.get("eval_split", ""))


def _mean_curve(runs: list[dict]) -> tuple[tuple[int, float], ...]:
    """The seeds' learning curves averaged point by point (as far as every seed's goes)."""
    curves = [r["curve"] for r in runs if r["curve"]]
    if len(curves) < len(runs):
        return ()
    length = min(len(c) for c in curves)
    return tuple((curves[0][i]["step"], statistics.fmean(c[i]["value"] for c in curves)) for i in range(length))


def _provenance(runs: list[dict]) -> dict[str, str]:
    """What the runs were made with: each field's distinct values (joined, sorted), mean wall time."""
    def distinct(values) -> str:
        return ", ".join(sorted({str(v) for v in values}))

    p = [r["provenance"] for r in runs]
    return {"suite": distinct(x["suite_version"] for x in p), "task plugin": distinct(x["task_plugin"] for x in p),
            "algorithm plugin": distinct(x["algorithm_plugin"] for x in p),
            "git sha": distinct((x["git_sha"] or "unknown")[:12] for x in p),
            "train contexts": distinct(r["train_contexts_hash"] for r in runs),
            "eval contexts": distinct(r["eval_contexts_hash"] for r in runs),
            "hardware": distinct(", ".join(f"{k}={v}" for k, v in sorted(x["hardware"].items())) for x in p),
            "wall time per seed": f"{statistics.fmean(x['wall_time_s'] for x in p):.0f} s",
            "seeds": ", ".join(str(r["seed"]) for r in runs),
            **_curve_share(p), **_resumed(runs)}


def _curve_share(provenances: list[dict]) -> dict[str, str]:
    """The share of the wall time the learning curve's evaluations took (the suite aims at <= 10%), over the
    seeds that timed them (nothing if none did, or if they evaluated no curve)."""
    timed = [x for x in provenances if x.get("curve_eval_s") is not None and x["wall_time_s"] > 0]
    spent = sum(x["curve_eval_s"] for x in timed)
    if not spent:
        return {}
    some = f" (the {len(timed)} seeds that timed it)" if len(timed) < len(provenances) else ""
    return {"curve evaluation": f"{100 * spent / sum(x['wall_time_s'] for x in timed):.1f}% of the wall time{some}"}


def _resumed(runs: list[dict]) -> dict[str, str]:
    """Seeds that continued from a checkpoint after a kill, and at which steps (nothing if none did)."""
    resumed = [f"seed {r['seed']} at {', '.join(map(str, r['provenance']['resumed_at_steps']))}" for r in runs
               if r["provenance"].get("resumed_at_steps")]
    return {"resumed from a checkpoint": "; ".join(resumed)} if resumed else {}


def _intervals(scores: Sequence[float]) -> tuple[stats.Interval | None, stats.Interval | None]:
    """IQM and mean with their intervals over seeds (`spread`)."""
    return spread(scores, stats.iqm), spread(scores, stats.mean)


def spread(scores: Sequence[float], aggregate) -> stats.Interval | None:
    """The seeds' ``aggregate`` with its stratified-bootstrap 95% interval (scores sorted: order-free bytes);
    under CI_SEEDS seeds, with the seeds' range instead (a percentile bootstrap of 3 seeds gives [min, max]
    anyway: it is no confidence interval). None for one seed."""
    if len(scores) < 2:
        return None
    ordered = sorted(scores)
    interval = stats.interval([ordered], aggregate)
    return interval if len(ordered) >= CI_SEEDS else dataclasses.replace(interval, low=ordered[0], high=ordered[-1])


def _mean_sd(scores: Sequence[float]) -> tuple[float, float | None]:
    return statistics.fmean(scores), statistics.stdev(scores) if len(scores) > 1 else None


def higher_is_better(task: TaskSnapshot | None, metric: str) -> bool:
    """The metric's direction, as the task's snapshot says (a task nothing describes: higher)."""
    return task.higher_is_better(metric) if task is not None else True


def _order(row: Row):
    task = registered_task(row.task)
    protocols = [p.name for p in task.protocols] if task else []
    rank = protocols.index(row.protocol) if row.protocol in protocols else len(protocols)
    score = -math.inf if row.mean is None else (row.mean if row.higher_is_better else -row.mean)
    oracle = row.regime == "privileged"  # oracles and published rows are never ranked among ours
    return (row.task, rank, row.protocol, row.published, row.split, row.budget, oracle, -score, row.name)


@dataclass(frozen=True)
class Aggregate:
    """One algorithm (in one regime) across tasks: normalized scores pooled, tasks as strata."""

    algorithm: str
    regime: str
    tasks: tuple[str, ...]
    seeds: int
    iqm: stats.Interval
    mean: stats.Interval
    interval: str = "95% CI"  # "range": one task of 2-4 seeds (their range, as its row); "one seed"; "bootstrap":
    # several tasks, one of them under CI_SEEDS seeds (the stratified bootstrap's interval, no confidence interval)


def main_rows(rows: Sequence[Row]) -> list[Row]:
    """The normalized rows the suite-level score takes: per task and algorithm, the task's main protocol
    (its ``main_protocol``, else its first), the algorithm's own interface, and the largest budget
    (the task's last-declared) at which its row has CI_SEEDS seeds, else the largest it has a row at (so a
    larger budget's first seeds do not stand in for a smaller budget's full row)."""
    best: dict[tuple, tuple[tuple, Row]] = {}
    for r in rows:
        task = registered_task(r.task)
        if r.normalized is None or task is None:
            continue
        own = task.default_interfaces.get(r.algorithm, task.interfaces[0])
        if (r.protocol, r.interface) != (task.main_protocol or task.protocols[0].name, own):
            continue
        budgets = list(task.budgets)
        rank = (len(r.scores) >= CI_SEEDS, budgets.index(r.budget) if r.budget in budgets else -1)
        key = (r.task, r.name, r.regime)
        if key not in best or rank > best[key][0]:
            best[key] = (rank, r)
    return [r for _, r in sorted(best.values(), key=lambda x: (x[1].task, x[1].name, x[1].regime))]


def _pooled(strata: list[list[float]]) -> tuple[stats.Interval, stats.Interval, str]:
    """IQM and mean of the strata with their stratified-bootstrap 95% intervals, and what those intervals are
    (`Aggregate.interval`): one task's are its row's (`spread`)."""
    fewest = min(len(x) for x in strata)
    if len(strata) == 1 and 1 < fewest < CI_SEEDS:
        return spread(strata[0], stats.iqm), spread(strata[0], stats.mean), "range"
    kind = "95% CI" if fewest >= CI_SEEDS else "one seed" if len(strata) == 1 else "bootstrap"
    return stats.interval(strata, stats.iqm), stats.interval(strata, stats.mean), kind


PAIR_REPS = 200  # bootstrap resamples of a pairwise comparison (many per task: the improvement plot's too)


def compared(rows: Sequence[Row]) -> dict[str, list[Row]]:
    """Per task, the rows compared pairwise: the main rows (`main_rows`) of 2+ seeds, oracles left out, the best
    normalized score first; tasks with fewer than two such rows left out."""
    by_task: dict[str, list[Row]] = defaultdict(list)
    for r in main_rows(rows):
        if r.regime != "privileged" and len(r.scores) > 1:
            by_task[r.task].append(r)
    return {t: sorted(of, key=lambda r: -r.normalized.point) for t, of in sorted(by_task.items()) if len(of) > 1}


@dataclass(frozen=True)
class Pair:
    """Two rows of a task compared: the difference of their means (``a`` − ``b``, in the metric's units) with its
    bootstrap 95% interval, P(``a`` better than ``b``), and the seeds per algorithm that interval needs to
    exclude 0 (`stats.seeds_needed`)."""
    a: Row
    b: Row
    difference: stats.Interval
    better: stats.Interval
    needed: int | None

    def needs(self) -> str:
        return seeds_claim(self.needed, min(self.a.seeds, self.b.seeds))


def seeds_claim(needed: int | None, seeds: int) -> str:
    """What the seeds a difference needs (`stats.seeds_needed`, measured on ``seeds`` each) say. Under CI_SEEDS
    seeds a bootstrap interval is no confidence interval (as in the rows): the estimate is then at least
    CI_SEEDS, and never "excludes 0 now"."""
    if needed is None:
        return "— (no difference)"
    if seeds < CI_SEEDS:
        return f"about {max(needed, CI_SEEDS)}"
    return f"{needed} (excludes 0 now)" if needed <= seeds else f"about {needed}"


def pairs(rows: Sequence[Row]) -> dict[str, list[Pair]]:
    """Per task, every two rows it compares (`compared`), the better-ranked one as ``a``."""
    out = {}
    for task_id, of in compared(rows).items():
        sign = 1.0 if of[0].higher_is_better else -1.0
        out[task_id] = []
        for i, a in enumerate(of):
            for b in of[i + 1:]:
                x, y = sorted(a.scores), sorted(b.scores)
                difference = stats.difference(x, y, reps=PAIR_REPS)
                better = stats.probability_of_improvement([[sign * v for v in x]], [[sign * v for v in y]], reps=PAIR_REPS)
                out[task_id].append(Pair(a, b, difference, better, stats.seeds_needed(difference, min(len(x), len(y)))))
    return out


def aggregate(rows: Sequence[Row]) -> list[Aggregate]:
    """Per (algorithm, regime): the IQM and mean of its normalized seed scores over every task it ran
    (`main_rows`), with stratified-bootstrap intervals (rliable's suite-level aggregate), best first."""
    groups: dict[tuple[str, str], list[Row]] = defaultdict(list)
    for r in main_rows(rows):
        groups[(r.name, r.regime)].append(r)
    out = []
    for (algorithm, regime), of in groups.items():
        strata = [sorted(float(stats.normalize(x, *r.references)) for x in r.scores) for r in of]
        out.append(Aggregate(algorithm, regime, tuple(sorted(f"{r.task} ({r.budget})" for r in of)),
                             sum(len(x) for x in strata), *_pooled(strata)))
    return sorted(out, key=lambda a: (a.regime == "privileged", -a.iqm.point, a.algorithm))


def generalization_pairs(task) -> list[tuple[str, str]]:
    """(in-distribution, out-of-distribution) protocol pairs: the same training contexts (same seed,
    distribution and count), one evaluated on its training distribution, the other on another (evaluation
    grids are maps, not pairs)."""
    pairs = []
    protocols = [p for p in task.protocols if not p.grid] if task else []
    for inside in protocols:
        for outside in protocols:
            same_training = (inside.train, inside.context_seed, inside.n_train, inside.nonstationary_period) == (
                outside.train, outside.context_seed, outside.n_train, outside.nonstationary_period)
            if same_training and inside.eval == inside.train != outside.eval:
                pairs.append((inside.name, outside.name))
    return pairs




# -- shared by the renderers -------------------------------------------------------------------
def arrow(higher: bool) -> str:
    return "↑" if higher else "↓"


def number(x: float | None, fmt: str = ".2f") -> str:
    return "" if x is None else format(x, fmt)


def counted(n: int, noun: str) -> str:
    """``n`` of ``noun``, plural unless n is 1: "1 seed", "3 seeds"."""
    return f"{n} {noun}{'s' * (n != 1)}"
