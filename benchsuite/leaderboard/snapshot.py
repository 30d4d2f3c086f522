"""Task snapshots: what the leaderboard needs to know of a task, as validated plain data beside its results.

`benchsuite export` writes ``<task>.snapshot.json`` beside ``<task>.jsonl``: the task's protocols in order
with their context hashes, its metrics with their directions, shown metrics, threshold, main protocol,
references, published rows (their interfaces resolved), interfaces and action kinds, traces, budgets, the
default interface of each algorithm its runs and published rows name, the table names of records made before records named their
table, and the primary metric of each episode where it is not the episode's return. The leaderboard reads
records and snapshots only: the committed one regenerates byte for byte with no plugin installed. A task
without a snapshot file (runs from a store only) gets one made from its installed registration; a task
with neither renders with defaults (the metric "return", higher is better).
"""

from __future__ import annotations

import dataclasses
import json
import types
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, ValidationError

from ..errors import RecordError
from ..results import Name, identity
from ..specs import ActionKind, Distribution, Measure, pick_reference

SUFFIX = ".snapshot.json"


class _Data(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)


class GridAxis(_Data):
    """One parameter of an evaluation grid: its values, and its training and testing ranges (to shade)."""
    parameter: Name
    values: tuple[float, ...]
    train: tuple[float, float]
    test: tuple[float, float]
    unit: str


class ProtocolInfo(_Data):
    name: Name
    summary: str
    train: Distribution
    eval: Distribution
    n_train: int
    context_seed: int
    nonstationary_period: int | None
    train_hash: str
    eval_hash: str
    grid: tuple[GridAxis, ...] = ()  # an evaluation grid's axes, the first varying slowest (`contexts.grid`)
    fixed: dict[Name, float] = {}  # parameters held at one value: a grid's others (where not at their defaults), or
    # set by the protocol's env options (cart-pole's noise level)
    pooled: int = 1  # a grid's evaluation contexts per point, its score pooled over them (`Protocol.pool`)


class MetricInfo(_Data):
    id: Name
    higher_is_better: bool


class PublishedInfo(_Data):
    protocol: Name
    algorithm: Name
    metric: Name
    mean: int | float  # as the source states it (1000 stays 1000 in the tables)
    sd: int | float | None
    seeds: int | None
    episodes: int | None
    source: str
    note: str
    interface: Name  # resolved: the number's own, else the algorithm's default, else the task's first
    why: str  # the card heading that explains a difference ("": none)


class SideInfo(_Data):
    algorithm: Name
    protocol: Name
    interface: Name  # resolved, as a published row's
    regime: Name | Literal[""]
    budget: Name | Literal[""] = ""  # resolved: its own, else its claim's ("" in snapshots made before sides had one)
    table: Name | Literal[""] = ""  # "": the algorithm's default table


class ClaimInfo(_Data):
    text: str
    source: str
    kind: Literal["better", "tie", "ratio"]
    a: SideInfo
    b: SideInfo
    value: float | None
    measure: Measure
    budget: Name
    why: str


class ReferenceInfo(_Data):
    role: Literal["low", "high"]
    score: float
    source: str
    label: str
    protocol: Name | Literal[""]
    interface: Name | Literal[""]


class TaskSnapshot(_Data):
    schema_version: Literal[2] = 2  # 2: references are fixed scores with sources (1: algorithm ids)
    id: Name
    version: int
    summary: str
    protocols: tuple[ProtocolInfo, ...]
    budgets: tuple[Name, ...]  # in the task's order: the last is the largest
    metrics: tuple[MetricInfo, ...]  # the task's metrics (the first is its score) and every one it shows
    shown: tuple[Name, ...]
    threshold: float | None
    main_protocol: Name | None
    references: tuple[ReferenceInfo, ...]
    published: tuple[PublishedInfo, ...]
    claims: tuple[ClaimInfo, ...]
    planned: tuple[SideInfo, ...] = ()  # rows the source runs that no number or claim reads (budgets resolved)
    reported: bool  # whether `reproduce` reports its published numbers and claims
    source: str  # the source document's file name, e.g. 000_d4cf2b0ceeeba502.txt
    interfaces: tuple[Name, ...]
    actions: ActionKind | dict[Name, ActionKind]  # every interface's
    # kind, or each one's
    traces: tuple[str, ...]
    default_interfaces: dict[Name, Name]  # algorithm -> the interface it drives here unless a cell names another
    tables: dict[str, str | None]  # record identity -> its table's name, for records made before records named
    # it (None: none of the tables of the snapshot's plugins resolves to its hyper-parameters)
    episode_scores: dict[str, tuple[float, ...]]  # record identity -> the primary metric of each episode

    @property
    def primary_metric(self) -> str:
        return self.metrics[0].id

    def higher_is_better(self, metric: str) -> bool:
        return next((m.higher_is_better for m in self.metrics if m.id == metric), True)

    def reference(self, role: str, protocol: str, interface: str) -> ReferenceInfo | None:
        return pick_reference(self.references, role, protocol, interface)


# -- the snapshots in use while a leaderboard renders ---------------------------------------------
_in_use: ContextVar[Mapping[str, TaskSnapshot] | None] = ContextVar("snapshots", default=None)
_made: dict[int, tuple[object, TaskSnapshot]] = {}  # outside a render: per installed spec object, made once


@contextmanager
def using(snapshots: Mapping[str, TaskSnapshot]) -> Iterator[None]:
    token = _in_use.set(dict(snapshots))
    try:
        yield
    finally:
        _in_use.reset(token)


def described() -> list[str]:
    """The tasks the snapshots in use describe (outside `using`: none)."""
    return sorted(_in_use.get() or {})


def task(task_id: str) -> TaskSnapshot | None:
    """The snapshot of ``task_id`` in use (None: a task nothing describes); outside `using` (the rows and plots
    called one by one, in a notebook or a test), the installed task's."""
    snapshots = _in_use.get()
    return snapshots.get(task_id) if snapshots is not None else _installed(task_id)


def _installed(task_id: str) -> TaskSnapshot | None:
    from .. import plugins
    from ..errors import UnknownIdError

    try:
        spec = plugins.get_task(task_id)
    except UnknownIdError:
        return None
    hit = _made.get(id(spec))
    if hit is None or hit[0] is not spec:
        hit = _made[id(spec)] = (spec, of(spec, [], every_algorithm=True))
    return hit[1]


def episode_scores(record: dict) -> list[float] | None:
    """The primary metric of each of the record's episodes (None: not known for this record)."""
    snapshot = task(record["task"])
    if snapshot is None or snapshot.primary_metric == "return":
        return [float(e["ret"]) for e in record["episodes"]]
    scores = snapshot.episode_scores.get(identity(record))
    if scores is None:  # a run from a store, not exported: its task's installed metric, if there is one
        return _live_scores(snapshot.primary_metric, record)
    return list(scores)


def _live_scores(metric_id: str, record: dict) -> list[float] | None:
    from .. import plugins
    from ..errors import UnknownIdError

    try:
        metric = plugins.live("metrics", metric_id)
    except UnknownIdError:
        return None
    return [float(metric.fn([types.SimpleNamespace(**e)])) for e in record["episodes"]]


# -- reading, writing, making ---------------------------------------------------------------------
def path(results_dir: Path, task_id: str) -> Path:
    return Path(results_dir) / f"{task_id}{SUFFIX}"


def dumps(snapshot: TaskSnapshot) -> str:
    return json.dumps(snapshot.model_dump(mode="json"), indent=1, sort_keys=True) + "\n"


def read(file: Path) -> TaskSnapshot:
    try:
        snapshot = TaskSnapshot.model_validate_json(file.read_bytes())
    except (OSError, ValidationError, UnicodeDecodeError) as exc:
        first = exc.errors()[0]["msg"] if isinstance(exc, ValidationError) else str(exc)
        raise RecordError(f"{file}: not a task snapshot ({first}); regenerate it with `benchsuite export`") from None
    if file.name != f"{snapshot.id}{SUFFIX}":
        raise RecordError(f"{file}: holds the snapshot of {snapshot.id!r}; regenerate it with `benchsuite export`")
    return snapshot


def committed(results_dir: Path | None) -> dict[str, TaskSnapshot]:
    """Every snapshot in ``results_dir``, by task id."""
    if results_dir is None or not Path(results_dir).is_dir():
        return {}
    return {s.id: s for s in map(read, sorted(Path(results_dir).glob(f"*{SUFFIX}")))}


def of(task_spec, records: Sequence[dict], every_algorithm: bool = False) -> TaskSnapshot:
    """The snapshot of an installed task, for ``records`` (its runs): from the registry, and for a primary
    metric other than the return, the metric plugin's function on each episode (`plugins.live`). Default
    interfaces of the algorithms the records or the published rows name (``every_algorithm``: of all), so
    that installing another plugin leaves the snapshot as it is."""
    from .. import plugins
    from ..contexts import context_sets

    metrics = plugins.suite().metrics
    algorithms = plugins.suite().algorithms
    named = ({r["algorithm"] for r in records} | {p.algorithm for p in task_spec.published}
             | {s.algorithm for c in task_spec.claims for s in (c.a, c.b)} | {s.algorithm for s in task_spec.planned})
    defaults = {a: algorithms.get(a).default_interface(task_spec) for a in algorithms.ids()
                if every_algorithm or a in named}
    protocols = []
    for p in task_spec.protocols:
        sets = context_sets(task_spec, p)
        protocols.append(ProtocolInfo(name=p.name, summary=p.summary, train=p.train, eval=p.eval, n_train=p.n_train,
                                      context_seed=p.context_seed, nonstationary_period=p.nonstationary_period,
                                      train_hash=sets.train_hash, eval_hash=sets.eval_hash,
                                      grid=_grid(task_spec, p), fixed=_fixed(task_spec, p), pooled=p.pooled))
    named = dict.fromkeys([*task_spec.metrics, *task_spec.shown, *(p.metric for p in task_spec.published)])
    return TaskSnapshot(
        id=task_spec.id, version=task_spec.version, summary=task_spec.summary, protocols=tuple(protocols),
        budgets=tuple(b.name for b in task_spec.budgets),
        metrics=tuple(MetricInfo(id=m, higher_is_better=metrics.get(m).higher_is_better if m in metrics else True)
                      for m in named),
        shown=tuple(task_spec.shown), threshold=task_spec.threshold, main_protocol=task_spec.main_protocol,
        references=tuple(ReferenceInfo(**dataclasses.asdict(r)) for r in task_spec.references), interfaces=tuple(task_spec.interfaces),
        published=tuple(_published(task_spec, p, defaults) for p in task_spec.published),
        claims=tuple(_claim(task_spec, c, defaults) for c in task_spec.claims), reported=task_spec.reported,
        planned=tuple(_side(task_spec, s, s.budget or task_spec.paper_budget, defaults) for s in task_spec.planned),
        source=task_spec.source,
        actions=task_spec.actions if isinstance(task_spec.actions, str) else dict(task_spec.actions),
        traces=tuple(task_spec.traces),
        default_interfaces=defaults, tables=_tables(records, algorithms),
        episode_scores=_episode_scores(task_spec, records))


def _fixed(task_spec, protocol) -> dict[str, float]:
    options = {k: float(v) for k, v in protocol.env_kwargs.items() if k in task_spec.context_space.names}
    return {**options, **protocol.fixed}


def _grid(task_spec, protocol) -> tuple[GridAxis, ...]:
    parameters = {p.name: p for p in task_spec.context_space.parameters}
    return tuple(GridAxis(parameter=name, values=values, train=parameters[name].train, test=parameters[name].test,
                          unit=parameters[name].unit) for name, values in protocol.grid.items())


def _published(task_spec, p, defaults: Mapping[str, str]) -> PublishedInfo:
    return PublishedInfo(protocol=p.protocol, algorithm=p.algorithm, metric=p.metric, mean=p.mean, sd=p.sd,
                         seeds=p.seeds, episodes=p.episodes, source=p.source, note=p.note, why=p.why,
                         interface=_interface(task_spec, p.algorithm, p.interface, defaults))


def _claim(task_spec, c, defaults: Mapping[str, str]) -> ClaimInfo:
    return ClaimInfo(text=c.text, source=c.source, kind=c.kind, value=c.value, measure=c.measure, budget=c.budget,
                     why=c.why, a=_side(task_spec, c.a, c.a.budget or c.budget, defaults),
                     b=_side(task_spec, c.b, c.b.budget or c.budget, defaults))


def _side(task_spec, s, budget: str, defaults: Mapping[str, str]) -> SideInfo:
    return SideInfo(algorithm=s.algorithm, protocol=s.protocol, regime=s.regime, budget=budget, table=s.table,
                    interface=_interface(task_spec, s.algorithm, s.interface, defaults))


def _interface(task_spec, algorithm: str, interface: str, defaults: Mapping[str, str]) -> str:
    """An interface a number or claim names: its own, else the algorithm's default, else the task's first."""
    return interface or defaults.get(algorithm, task_spec.interfaces[0])


def _tables(records: Sequence[dict], algorithms) -> dict[str, str]:
    from ..hyperparams import table_of

    return {identity(r): table_of(algorithms.get(r["algorithm"]), r["task"], r["hyperparameters"])
            for r in records if r.get("table") is None and r["algorithm"] in algorithms}


def _episode_scores(task_spec, records: Sequence[dict]) -> dict[str, tuple[float, ...]]:
    if task_spec.primary_metric == "return" or not task_spec.traces:  # only tasks with traces plot episodes
        return {}
    return {identity(r): tuple(_live_scores(task_spec.primary_metric, r)) for r in records if r["episodes"]}


def reporting_relatives(task_ids) -> set[str]:
    """The installed tasks of the same families (ids but for their version) as ``task_ids`` that report a
    source's numbers or claims: the reproduction report has their lines before they have runs."""
    from .. import plugins

    def family(task_id: str) -> str:
        return task_id.rsplit("-v", 1)[0]

    tasks, families = plugins.suite().tasks, {family(t) for t in task_ids}
    return {t for t in tasks.ids() if family(t) in families
            and (spec := tasks.get(t)).reported and (spec.published or spec.claims)}


def _fresh(results_dir: Path, task_ids: Sequence[str] | None = None,
           files: dict[Path, list[dict]] | None = None) -> Iterator[tuple[str, str]]:
    """(task, its snapshot's text made for the runs in ``results_dir``) for each installed task with results
    there, and each new version of one of those that reports a source's numbers (so that the reproduction
    report has its lines before it has runs); ``task_ids``: only those; ``files``: the results files as
    `results.read_folder` read them already."""
    from .. import plugins
    from ..results import read_jsonl

    tasks = plugins.suite().tasks
    with_results = {p.name[:-len(".jsonl")] for p in Path(results_dir).glob("*.jsonl")}
    reporting = reporting_relatives(with_results)
    for task_id in task_ids or sorted(with_results | reporting):
        results = Path(results_dir) / f"{task_id}.jsonl"
        if task_id in tasks and (results.exists() or task_id in reporting):
            runs = files[results] if files is not None and results in files else \
                read_jsonl(results) if results.exists() else []
            yield task_id, dumps(of(plugins.get_task(task_id), runs))


def refresh(results_dir: Path, task_ids: Sequence[str] | None = None) -> list[str]:
    """Write the snapshot of each installed task with results in ``results_dir`` (``task_ids``: only those),
    made for the runs there; returns the tasks written."""
    from ..results import write_whole

    written = []
    for task_id, text in _fresh(results_dir, task_ids):
        write_whole(path(results_dir, task_id), text)
        written.append(task_id)
    return written


def stale(results_dir: Path, files: dict[Path, list[dict]] | None = None) -> list[str]:
    """The installed tasks whose snapshot in ``results_dir`` is missing or differs from what `refresh` writes
    (``files``: as `_fresh`)."""
    return [task_id for task_id, text in _fresh(results_dir, files=files)
            if not (file := path(results_dir, task_id)).exists() or file.read_text() != text]


def for_records(records: Sequence[dict], results_dir: Path | None) -> dict[str, TaskSnapshot]:
    """The snapshot of each task among ``records`` (and of each reporting relative, `reporting_relatives`): the
    committed one in ``results_dir``, else one made from the installed task (a task neither describes gets none)."""
    from .. import plugins
    from ..errors import UnknownIdError

    snapshots = committed(results_dir)
    tasks = {r["task"] for r in records}
    for task_id in sorted((tasks | reporting_relatives(tasks)) - set(snapshots)):
        try:
            spec = plugins.get_task(task_id)
        except UnknownIdError:
            continue
        snapshots[task_id] = of(spec, [r for r in records if r["task"] == task_id])
    return snapshots
