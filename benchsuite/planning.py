"""Turn a sweep request into cells: those to run, those the store holds, and the pairs that cannot run.

A cell is one (task, protocol, algorithm, budget, seed), plus the action interface and the
observation regime when they are not the algorithm's own; `resolve` gives its specs.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

from . import artifacts, hyperparams, plugins
from .contexts import ContextSets, context_sets
from .envs import evaluation_regime
from .errors import UnknownIdError
from .hyperparams import hyperparameters, plain
from .policies import Policy
from .results import fingerprint, run_key
from .specs import ALL, AlgorithmSpec, Budget, Protocol, TaskSpec, load_object


@dataclass(frozen=True, order=True)
class Cell:
    task: str
    protocol: str
    algorithm: str
    budget: str
    seed: int
    interface: str = ""  # "": the algorithm's default interface on the task
    regime: str = ""  # "": the algorithm's own; else one of the task's observation regimes
    table: str = ""  # "": the algorithm's default hyper-parameter table on the task; else a named one
    split: str = ""  # "": the public evaluation split; else a private one's name (`splits`)

    def hyperparameters(self) -> dict:
        """The cell's resolved hyper-parameters, as its record holds them (a fresh copy)."""
        return plain(hyperparameters(plugins.get_algorithm(self.algorithm), self.task, self.table))

    @cached_property
    def fingerprint(self) -> str:
        """Of the cell's resolved hyper-parameters, training steps and algorithm plugin major version."""
        return fingerprint(self.hyperparameters(), resolved_train_steps(resolve(self)),
                           "==".join(plugins.plugin_version("algorithms", self.algorithm)))

    @property
    def key(self) -> str:
        algorithm = self.algorithm + (f"@{self.interface}" if self.interface else "") + (
            f"+{self.regime}" if self.regime else "")
        return run_key(self.task, self.protocol, algorithm, self.budget, self.fingerprint, self.seed, self.split)


TRAINING_FIELDS = ("task_version", "train_steps", "n_train_contexts", "train_contexts_hash", "hyperparameters", "table",
                   "fingerprint", "policy")


@dataclass(frozen=True, order=True)
class RescoreCell(Cell):
    """A run's stored policy evaluated on ``protocol`` of its task, without training (`benchsuite rescore`). Its
    record keeps the source run's training fields and names the source; its key is the source's configuration on
    ``protocol``, then ``/from-<the protocol it trained on>``."""
    source: str = ""  # the source record's training fields, key and provenance, as JSON (`rescore_source`)
    policies: str = ""  # the folder that holds the source's stored policy

    @cached_property
    def trained(self) -> dict:
        return json.loads(self.source)

    def hyperparameters(self) -> dict:
        return json.loads(json.dumps(self.trained["fields"]["hyperparameters"]))

    @cached_property
    def fingerprint(self) -> str:
        return self.trained["fields"]["fingerprint"]

    @property
    def key(self) -> str:
        return f"{super().key}/from-{self.trained['from']['protocol']}"

    def policy(self, algorithm: AlgorithmSpec) -> Policy:
        """The stored policy, rebuilt (`artifacts.policy_from`; through the algorithm's ``load_policy`` for a
        policy of kind ``plugin``)."""
        stored = artifacts.read(Path(self.policies), self.trained["fields"]["policy"])
        loader = load_object(algorithm.load_policy) if algorithm.load_policy else None
        return artifacts.policy_from(stored, loader)


def rescore_source(record: dict, protocol: str, policies: Path) -> RescoreCell:
    """The cell that evaluates ``record``'s stored policy on ``protocol`` (of the record's task)."""
    algorithm = record["key"].split("/")[2]
    fields = {f: record.get(f) for f in TRAINING_FIELDS}
    source = {"fields": fields, "from": {"key": record["key"], "protocol": record["protocol"],
                                         "git_sha": record["provenance"]["git_sha"],
                                         "started_at": record["provenance"]["started_at"],
                                         "wall_time_s": record["provenance"]["wall_time_s"]}}
    return RescoreCell(record["task"], protocol, record["algorithm"], record["budget"], record["seed"],
                       record["interface"] if "@" in algorithm else "", record["regime"] if "+" in algorithm else "",
                       record.get("table") or "", "", json.dumps(source, sort_keys=True), str(Path(policies).resolve()))


def plan_rescore(sources: Iterable[tuple[dict, Path]], protocols: Sequence[str], done: Iterable[str] = ()) -> Plan:
    """A `RescoreCell` per source record with a stored policy and per protocol its task has; a protocol none of
    the sources' tasks has raises (did you mean), a record of another task version is refused."""
    done, result, sources = set(done), Plan(), list(sources)
    tasks = [plugins.get_task(t) for t in sorted({record["task"] for record, _ in sources})]
    offered = {p.name for task in tasks for p in task.protocols}
    for name in protocols:
        if name not in offered:
            raise UnknownIdError("protocol", name, offered, ", ".join(t.id for t in tasks) or "the recorded runs")
    for record, folder in sources:
        if record.get("status") != "ok" or not record.get("policy") or record.get("rescored_from"):
            continue
        task = plugins.get_task(record["task"])
        if record["task_version"] != task.version:
            result.incompatible.append((record["algorithm"], record["task"], f"{record['key']} trained on version "
                                        f"{record['task_version']} of the task; this installation has {task.version}"))
            continue
        if (absent := artifacts.missing(folder, record["policy"])) is not None:
            result.incompatible.append((record["algorithm"], record["task"], f"{record['key']}'s stored policy is not "
                                        f"in {folder} ({absent.name} is missing: exported with --no-policies?)"))
            continue
        for name in (p for p in protocols if p in {q.name for q in task.protocols}):
            cell = rescore_source(record, name, folder)
            (result.recorded if cell.key in done else result.cells).append(cell)
    return result


@dataclass
class Plan:
    cells: list[Cell] = field(default_factory=list)  # still to run
    recorded: list[Cell] = field(default_factory=list)  # already in the store: skipped
    incompatible: list[tuple[str, str, str]] = field(default_factory=list)  # (algorithm, task, reason)


def plan(algorithms: Sequence[str], tasks: Sequence[str], *, protocols: Sequence[str] | None = None,
         budget: str | None = None, seeds: Sequence[int] | None = None, interfaces: Sequence[str] | None = None,
         regimes: Sequence[str] | None = None, table: str = "", split: str = "", done: Iterable[str] = ()) -> Plan:
    """Every compatible algorithm x task x interface x regime x protocol x seed at one budget
    (interfaces and regimes: default each algorithm's own; ``table``: a named hyper-parameter table
    instead of each algorithm's default; ``split``: a private evaluation split); raises on unknown ids.
    ``done`` holds the `results.identity` of recorded runs: a cell is skipped only if its fingerprint
    matches too."""
    done, result = set(done), Plan()
    specs = [plugins.get_algorithm(a) for a in algorithms]
    offered = {i for t in tasks for i in plugins.get_task(t).interfaces}
    every_interface = list(interfaces or ()) == [ALL]  # each task's own list: a smoke survey of every pairing
    for interface in () if every_interface else interfaces or ():
        if interface not in offered:
            raise UnknownIdError("interface", interface, offered, ", ".join(tasks))
    offered = {r for t in tasks for r in plugins.get_task(t).regimes}
    for regime in regimes or ():
        if regime not in offered:
            raise UnknownIdError("regime", regime, offered, ", ".join(tasks))
    for task_id in tasks:
        task = plugins.get_task(task_id)
        chosen = task.budget(budget or task.default_budget)
        chosen_protocols = ([task.protocol(p) for p in protocols] if protocols
                            else [p for p in task.protocols if not p.grid])  # grids: named, or rescored onto
        for protocol in chosen_protocols:
            context_sets(task, protocol, split)  # raises if the protocol breaks its disjointness claim
        for metric in task.metrics:
            plugins.suite().metrics.get(metric)  # a task naming an unregistered metric fails before any cell
        for spec in specs:
            for interface in task.interfaces if every_interface else interfaces or [None]:
                for regime in regimes or [None]:
                    reason = spec.compatible(task, interface, regime) or _mirrors_evaluation(spec, task, regime, split)
                    if reason:
                        result.incompatible.append((spec.id, task.id, reason))
                        continue
                    hyperparams.check(spec, task.id, table)  # a broken hyper-parameter file fails here, not in every cell
                    explicit = "" if interface in (None, spec.default_interface(task)) else interface
                    own = "" if regime in (None, spec.regime) else regime
                    for protocol in chosen_protocols:
                        for seed in seeds if seeds is not None else range(chosen.seeds):
                            cell = Cell(task.id, protocol.name, spec.id, chosen.name, seed, explicit, own, table, split)
                            (result.recorded if cell.key in done else result.cells).append(cell)
    return result


def _mirrors_evaluation(spec: AlgorithmSpec, task: TaskSpec, regime: str | None, split: str) -> str:
    """Why a private split does not run an oracle that reads its evaluation envs ("" if it can run)."""
    if split and evaluation_regime(regime or spec.regime) == "privileged" and task.privileged == "env":
        return ("an oracle reading the evaluation envs is sent their contexts and seeds, and a private split's are "
                "secret: run it on the public split")
    return ""


@dataclass(frozen=True)
class Resolved:
    task: TaskSpec
    algorithm: AlgorithmSpec
    protocol: Protocol
    budget: Budget
    interface: str
    regime: str
    split: str

    @cached_property
    def sets(self) -> ContextSets:
        """Drawn when first asked for (~0.1 s for thousands of contexts): a key or a step count needs none.
        A private split's evaluation contexts need its secret: the plugin's process reads `train_contexts`."""
        return context_sets(self.task, self.protocol, self.split)

    @property
    def train_contexts(self):
        return context_sets(self.task, self.protocol).train  # every split's: the public ones


def resolve(cell: Cell, live: bool = False) -> Resolved:
    """The cell's specs; ``live``: its task's with its code (`plugins.live`), where its envs are stepped."""
    task = plugins.live("tasks", cell.task) if live else plugins.get_task(cell.task)
    protocol, algorithm = task.protocol(cell.protocol), plugins.get_algorithm(cell.algorithm)
    return Resolved(task, algorithm, protocol, task.budget(cell.budget),
                    cell.interface or algorithm.default_interface(task), cell.regime or algorithm.regime, cell.split)


def resolved_train_steps(resolved: Resolved) -> int:
    if not resolved.algorithm.trains:
        return 0
    return resolved.budget.steps_for(resolved.protocol.name, resolved.algorithm.id)


def train_steps(cell: Cell) -> int:
    """Environment steps the cell's algorithm trains for (0 for fixed controllers)."""
    return resolved_train_steps(resolve(cell))

