"""Plan a sweep into cells and run each cell in its own worker process.

A cell is one (task, protocol, algorithm, budget, seed), plus the action interface and the
observation regime when they are not the algorithm's own. Its worker trains the plugin through a
`TrainContext`, then the suite evaluates the returned policy on the protocol's held-out contexts
and sends back one `RunResult` record. The parent is the only writer of the store: it records
each result as it arrives, so an interrupted sweep resumes with exactly the missing cells. A
worker that raises, dies, outlives the cell timeout, exceeds the cell memory limit (``RLIMIT_AS``)
or writes more than a cap to stdout/stderr fails only its own cell. A worker's file descriptors 1
and 2 go to a pipe the parent reads: nothing reaches the sweep's terminal, and a failed cell's
record keeps the tail of its output in its error. Each worker leads a process group of its own,
killed whole when its cell ends, and (on Linux) dies with the parent: no process a plugin starts
outlives its cell or the sweep, unless it leaves the group itself.
"""

from __future__ import annotations

import dataclasses
import json
import multiprocessing
import os
import random
import re
import shutil
import signal
import sys
import tempfile
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from datetime import datetime, timezone
from functools import cached_property
from multiprocessing.connection import wait
from pathlib import Path

import numpy as np

from . import artifacts, hyperparams, plugins, provenance, splits
from .artifacts import Artifact
from .checkpoints import CheckpointError, Checkpoints, CheckpointSettings, Saved
from .contexts import ContextSets, context_sets
from .errors import BenchsuiteError, UnknownIdError
from .envs import evaluation_regime
from .evaluation import Evaluator
from .hyperparams import hyperparameters, plain
from .media import flat_name
from .isolation import (MESSAGE_LIMIT, PLUGIN_DIED, Channel, PluginFailed, PluginProcess, RemotePolicy,
                        die_with_parent, last_line, serve)
from .policies import Policy
from .results import fingerprint, run_key
from .specs import AlgorithmSpec, Budget, Protocol, TaskSpec, load_object
from .training import TrainContext

START_METHOD_VARIABLE = "BENCHSUITE_START_METHOD"
PROGRESS_INTERVAL = 0.25  # seconds between a worker's progress messages
OUTPUT_LIMIT_MB = 10.0  # what one cell may write to stdout/stderr before it is killed
OUTPUT_TAIL = 4096  # bytes of a failed cell's output its record keeps
OUT_OF_MEMORY = re.compile(  # how Python, C++, torch, MuJoCo, ... report an allocation that failed
    r"MemoryError|bad_alloc|allocate memory|not enough memory|out of memory|can't start new thread", re.IGNORECASE)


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
        return fingerprint(self.hyperparameters(), _train_steps(_resolve(self)),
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
    for interface in interfaces or ():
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
            for interface in interfaces or [None]:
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


# -- one cell ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Resolved:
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


def _resolve(cell: Cell, live: bool = False) -> _Resolved:
    """The cell's specs; ``live``: its task's with its code (`plugins.live`), where its envs are stepped."""
    task = plugins.live("tasks", cell.task) if live else plugins.get_task(cell.task)
    protocol, algorithm = task.protocol(cell.protocol), plugins.get_algorithm(cell.algorithm)
    return _Resolved(task, algorithm, protocol, task.budget(cell.budget),
                     cell.interface or algorithm.default_interface(task), cell.regime or algorithm.regime, cell.split)


def _train_steps(resolved: _Resolved) -> int:
    if not resolved.algorithm.trains:
        return 0
    return resolved.budget.steps_for(resolved.protocol.name, resolved.algorithm.id)


def train_steps(cell: Cell) -> int:
    """Environment steps the cell's algorithm trains for (0 for fixed controllers)."""
    return _train_steps(_resolve(cell))


def _base_record(cell: Cell, resolved: _Resolved) -> dict:
    task, algorithm, protocol, budget, sets = (resolved.task, resolved.algorithm, resolved.protocol,
                                               resolved.budget, resolved.sets)
    return {
        "key": cell.key, "task": task.id, "task_version": task.version, "protocol": protocol.name,
        "algorithm": algorithm.id, "budget": budget.name, "seed": cell.seed, "status": "failed",
        "regime": resolved.regime, "interface": resolved.interface,
        "train_steps": _train_steps(resolved),
        "eval_episodes": budget.eval_episodes, "n_train_contexts": len(sets.train),
        "n_eval_contexts": len(sets.eval), "train_contexts_hash": sets.train_hash,
        "eval_contexts_hash": sets.eval_hash, "hyperparameters": cell.hyperparameters(),
        "table": cell.table, "fingerprint": cell.fingerprint, "media": {},
        **({"eval_split": cell.split} if cell.split else {}),
        **(_rescored(cell) if isinstance(cell, RescoreCell) else {}),
    }


def _rescored(cell: RescoreCell) -> dict:
    """A rescored record's training fields: its source's."""
    return {**{k: v for k, v in cell.trained["fields"].items() if v is not None}, "rescored_from": cell.trained["from"]}


def _provenance(cell: Cell, started_at: str, wall_time: float) -> dict:
    env = provenance.environment()
    return {
        "suite_version": env["packages"].get("benchsuite", "0+unknown"),
        "task_plugin": "==".join(plugins.plugin_version("tasks", cell.task)),
        "algorithm_plugin": "==".join(plugins.plugin_version("algorithms", cell.algorithm)),
        "git_sha": env["git_sha"], "python": env["python"], "packages": env["packages"],
        "hardware": env["hardware"], "started_at": started_at, "wall_time_s": round(wall_time, 3),
    }


def _failure(cell: Cell, status: str, error: str, started_at: str, wall_time: float) -> dict:
    return {**_base_record(cell, _resolve(cell)), "status": status, "error": error,
            "provenance": _provenance(cell, started_at, wall_time)}


IDENTITY_FIELDS = ("key", "task", "task_version", "protocol", "algorithm", "budget", "seed", "regime", "interface",
                   "train_steps", "eval_episodes", "n_train_contexts", "n_eval_contexts", "train_contexts_hash",
                   "eval_contexts_hash", "hyperparameters", "table", "fingerprint", "eval_split", "rescored_from")


def accepted_result(cell: Cell, result, started_at: str, wall_time: float) -> dict:
    """The record a worker sent for ``cell``, if it is one and answers for that cell; else a failure of the
    cell ("forged record"). The parent owns a record's identity: a worker (a plugin's code runs there) can
    fail its own cell, never write another's, nor a record of its cell under another configuration."""
    from .results import validate

    expected = _base_record(cell, _resolve(cell))
    try:
        record = validate(result, f"the record of {cell.key}") if isinstance(result, dict) else None
    except BenchsuiteError as exc:  # a NaN score, a name that is no name, ...
        return _failure(cell, "failed", f"invalid record: {exc}", started_at, wall_time)
    wrong = [f for f in IDENTITY_FIELDS if record is None or record.get(f) != expected.get(f)]
    if wrong:
        return _failure(cell, "failed", f"forged record: the worker's result does not answer for {cell.key} "
                                        f"({', '.join(wrong)} differ); nothing it sent was stored", started_at, wall_time)
    return record


def _seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed)
    if "torch" in sys.modules:
        sys.modules["torch"].manual_seed(seed)


def _score(metric: str, episodes) -> float:
    return float(plugins.live("metrics", metric).fn(episodes))


def run_cell(cell: Cell, send: Callable[[tuple], None] = lambda message: None, media_dir: Path | None = None,
             checkpoints: CheckpointSettings | None = None, *, isolated: bool = True, inherited: Sequence = (),
             receive_split: Callable[[], None] = lambda: None, policy_dir: Path | None = None) -> dict:
    """Train and evaluate one cell; returns its record (status ok or failed). The algorithm's code runs
    in a child process of its own (`isolation`): this process steps the evaluation envs and scores, and
    nothing the plugin does reaches it. ``isolated=False`` runs the plugin here instead (only to show
    that both give the same records). With ``media_dir``, a task that renders also gets a GIF of one
    evaluation episode there; with ``policy_dir``, its final policy is stored there (`artifacts`), if the
    policy can be. With ``checkpoints``, training state is saved as it goes, and a cell
    killed earlier continues from its last checkpoint (for plugins that save one; `TrainContext.train_sb3`
    does). ``inherited``: connections the plugin's process must not keep (the worker's pipes to the sweep).
    ``receive_split`` is called once the plugin's process exists: a private split's secret arrives then."""
    started_at = datetime.now(timezone.utc).isoformat(timespec="seconds")
    t0 = time.monotonic()
    resolved = _resolve(cell, live=True)
    task, budget = resolved.task, resolved.budget
    curve, evaluator, record = _Curve(t0), None, {}

    def curve_point(steps: int, policy: Policy) -> dict:
        start = time.monotonic()
        curve.add(steps, _score(task.primary_metric, evaluator.run(policy, budget.curve_episodes)), start)
        return curve.state()

    trainer = None
    try:
        trainer = (_Isolated(cell, checkpoints, send, inherited) if isolated
                   else _InProcess(cell, resolved, checkpoints, send))
        receive_split()
        record = _base_record(cell, resolved)
        evaluator = Evaluator(task, resolved.protocol, resolved.sets.eval, interface=resolved.interface,
                              regime=resolved.regime, seed=cell.seed, split=cell.split)
        curve.resume(trainer.start())
        policy = trainer.train(curve.state(), curve_point)
        episodes = evaluator.run(policy, budget.eval_episodes)
        record.update(status="ok", metrics={m: _score(m, episodes) for m in task.metrics},
                      episodes=[vars(e) for e in episodes], curve=curve.points)
        if media_dir is not None and task.renders:
            record["media"] = _rollout(cell, evaluator, policy, Path(media_dir), send)
        if policy_dir is not None and not isinstance(cell, RescoreCell):
            record |= _stored_policy(cell, trainer, policy, Path(policy_dir), send)
        trainer.finished()
    except PluginFailed as exc:  # the plugin's own traceback, from its process
        record = {**(record or _base_record(cell, resolved)), "status": "failed", "error": exc.text}
    except Exception:
        error = traceback.format_exc(limit=20)
        record = {**(record or _base_record(cell, resolved)), "status": "failed", "error": error}
    finally:
        if evaluator is not None:
            evaluator.close()
        if trainer is not None:
            trainer.close()
    wall_time = time.monotonic() - t0 + curve.elapsed_before  # with the earlier tries' training
    record["provenance"] = {**_provenance(cell, started_at, wall_time), "resumed_at_steps": curve.resumed_at,
                            "curve_eval_s": round(curve.eval_s, 3), "curve_wall_s": curve.wall}
    return record


@dataclass
class _Curve:
    """The learning curve the evaluator measures, and what the killed tries of the cell measured before."""
    t0: float
    points: list[dict] = field(default_factory=list)
    wall: list[float] = field(default_factory=list)  # the cell's wall time at each point
    eval_s: float = 0.0  # seconds spent evaluating for the curve
    resumed_at: list[int] = field(default_factory=list)
    elapsed_before: float = 0.0

    def resume(self, saved: dict | None) -> None:
        """From a checkpoint's summary (`_summary`); in an isolated cell the plugin's process read it."""
        if not saved:
            return
        earlier = saved["suite"]
        self.points = [{"step": int(p["step"]), "value": float(p["value"])} for p in earlier.get("curve", [])]
        self.wall = [float(w) for w in earlier.get("curve_wall_s", [])]
        self.eval_s = float(earlier.get("curve_eval_s", 0.0))
        self.resumed_at = [*(int(s) for s in earlier.get("resumed_at_steps", [])), int(saved["steps"])]
        self.elapsed_before = float(saved["elapsed_s"])

    def add(self, steps: int, value: float, start: float) -> None:
        self.points.append({"step": int(steps), "value": value})
        self.wall.append(round(start - self.t0 + self.elapsed_before, 3))
        self.eval_s += time.monotonic() - start

    def state(self) -> dict:
        """What each checkpoint saves beside the plugin's training state."""
        return {"curve": self.points, "curve_wall_s": self.wall, "resumed_at_steps": self.resumed_at,
                "curve_eval_s": self.eval_s}


def _summary(resumed: Saved | None) -> dict | None:
    return None if resumed is None else {"steps": resumed.steps, "elapsed_s": resumed.elapsed_s,
                                         "suite": resumed.suite}


def _throttled(report: Callable[[int], None]) -> Callable[[int], None]:
    """``report`` at most every PROGRESS_INTERVAL seconds."""
    last = [0.0]

    def on_progress(steps: int) -> None:
        now = time.monotonic()
        if now - last[0] >= PROGRESS_INTERVAL:
            last[0] = now
            report(int(steps))
    return on_progress


def _train(cell: Cell, resolved: _Resolved, saves: Checkpoints | None, resumed: Saved | None,
           on_progress: Callable[[int], None], on_curve_point: Callable[[int, Policy], None]) -> Policy:
    """The plugin's train() on the cell's training contexts; the Policy it returns (a rescored cell's: its
    stored policy)."""
    if isinstance(cell, RescoreCell):
        _seed_everything(cell.seed)
        return cell.policy(resolved.algorithm)
    budget, steps = resolved.budget, _train_steps(resolved)
    n_points = budget.curve_points if steps else 0
    ctx = TrainContext(task=resolved.task, protocol=resolved.protocol, algorithm=resolved.algorithm,
                       interface=resolved.interface, regime=resolved.regime, budget=budget, seed=cell.seed,
                       steps=steps, contexts=resolved.train_contexts, hyperparameters=cell.hyperparameters(),
                       on_progress=_throttled(on_progress), on_curve_point=on_curve_point,
                       curve_steps=tuple(steps * (k + 1) // n_points for k in range(n_points)),
                       checkpoints=saves, resumed=resumed)
    _seed_everything(cell.seed)
    policy = _train_function(resolved.algorithm)(ctx)
    if not callable(getattr(policy, "act", None)):
        raise TypeError(f"{resolved.algorithm.id}.train returned {type(policy).__name__}; it must return a benchsuite Policy")
    return policy


class _Trainer:
    """Where a cell's plugin trains: `start` (the checkpoint it resumes, summarized), `train` (the policy to
    evaluate), `finished` (the cell is recorded: its checkpoints go), `close`."""
    saves: Checkpoints | None = None

    def finished(self) -> None:
        if self.saves is not None:
            self.saves.clear()  # done: a rerun of this cell starts afresh

    def artifact(self, policy: Policy) -> Artifact | None:
        """The trained policy as it is stored (`Policy.artifact`)."""
        stored = policy.artifact()
        return None if stored is None else artifacts.checked(stored)

    def close(self) -> None:
        pass


class _InProcess(_Trainer):
    """The plugin trains in the evaluator's process (`run_cell(isolated=False)`)."""

    def __init__(self, cell: Cell, resolved: _Resolved, checkpoints: CheckpointSettings | None, send):
        self.cell, self.resolved, self.send = cell, resolved, send
        self.saves, self.resumed = _checkpoints(cell, checkpoints, send)

    def start(self) -> dict | None:
        return _summary(self.resumed)

    def train(self, state: dict, curve_point: Callable[[int, Policy], dict]) -> Policy:
        self._keep(state)
        return _train(self.cell, self.resolved, self.saves, self.resumed, lambda steps: self.send(("progress", steps)),
                      lambda steps, policy: self._keep(curve_point(steps, policy)))

    def _keep(self, state: dict) -> None:
        """The curve so far, saved with each checkpoint."""
        if self.saves is not None:
            self.saves.suite.update(state)


class _Isolated(_Trainer):
    """The plugin trains and acts in a process of its own (`isolation`); this side relays its progress
    and warnings, evaluates its curve points, and reads nothing from it but plain data."""

    def __init__(self, cell: Cell, checkpoints: CheckpointSettings | None, send, inherited: Sequence):
        self.send = send
        self.saves = checkpoints.for_cell(cell.key) if checkpoints is not None else None
        self.process = PluginProcess(lambda channel: _plugin_main(channel, cell, checkpoints), inherited)
        self.policy = RemotePolicy(self.process)

    def _next(self) -> dict:
        """The next message that is not progress or a warning (those are passed on)."""
        while True:
            header, _ = self.process.recv()
            kind = header.get("kind")
            if kind == "progress" and _is_count(header.get("steps")):
                self.send(("progress", header["steps"]))
                self.process.channel.send({"op": "continue"})
            elif kind == "warning" and isinstance(header.get("text"), str):
                self.send(("warning", header["text"][:1000]))
            elif kind == "failed":
                raise PluginFailed(header.get("error") if isinstance(header.get("error"), str) else "train failed")
            else:
                return header

    def start(self) -> dict | None:
        header = self._next()
        if header.get("kind") != "started":
            raise self._unknown(header)
        return header.get("resumed")

    def train(self, state: dict, curve_point: Callable[[int, Policy], dict]) -> Policy:
        self.process.channel.send({"op": "train", "suite": state})
        while True:
            header = self._next()
            if header.get("kind") == "curve" and _is_count(header.get("steps")):
                self.process.channel.send({"op": "continue", "suite": curve_point(header["steps"], self.policy)})
            elif header.get("kind") == "trained":
                return self.policy
            else:
                raise self._unknown(header)

    def artifact(self, policy: Policy) -> Artifact | None:
        """The policy's arrays and metadata, read from the plugin's process as plain data and checked."""
        header, _ = self.process.request({"op": "artifact"})
        names = header.get("arrays")
        if header.get("meta") is None:
            return None
        if not (isinstance(names, list) and len(names) <= 10_000 and all(isinstance(n, str) for n in names)):
            raise PluginFailed("the plugin's process described its stored policy without a list of array names")
        arrays = {name: self.process.request({"op": "array", "name": name})[1] for name in names}
        return artifacts.checked(Artifact(arrays, header["meta"]))

    @staticmethod
    def _unknown(header: dict) -> PluginFailed:
        return PluginFailed(f"the plugin's process sent a message the suite does not know ({str(header)[:200]})")

    def close(self) -> None:
        self.process.close()


def _is_count(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def _plugin_main(channel: Channel, cell: Cell, checkpoints: CheckpointSettings | None) -> None:
    """The plugin's process: load the checkpoint, train, then serve the policy until the evaluator stops it."""
    resolved = _resolve(cell, live=True)
    saves, resumed = _checkpoints(cell, checkpoints, lambda m: channel.send({"kind": "warning", "text": m[1]}))
    channel.send({"kind": "started", "resumed": _summary(resumed)})
    header, _ = channel.recv()  # {"op": "train", "suite": the curve so far}
    if saves is not None:
        saves.suite.update(header["suite"])

    def make_env(context: dict):  # an oracle's own copy of an evaluation env (`RemotePolicy.mirror`)
        return resolved.task.make_env(context, protocol=resolved.protocol, interface=resolved.interface,
                                      regime=evaluation_regime(resolved.regime), split="eval")

    def on_progress(steps: int) -> None:
        channel.send({"kind": "progress", "steps": steps})
        channel.recv()  # the evaluator's "continue": it may stop training at any progress message

    def on_curve_point(steps: int, policy: Policy) -> None:
        channel.send({"kind": "curve", "steps": int(steps)})
        reply = serve(channel, policy, make_env)
        if saves is not None:
            saves.suite.update(reply["suite"])

    with plugins.sealed_while(False):  # the plugin's own process: its code may call what plugins registered
        try:
            policy = _train(cell, resolved, saves, resumed, on_progress, on_curve_point)
        except Exception:
            channel.send({"kind": "failed", "error": traceback.format_exc(limit=20)})
            return
        channel.send({"kind": "trained"})
        serve(channel, policy, make_env)


def _checkpoints(cell: Cell, settings: CheckpointSettings | None, send) -> tuple[Checkpoints | None, Saved | None]:
    """The cell's checkpoint folder and what it holds (None, None without ``settings``). One that cannot
    be read is set aside with a warning, and the cell starts afresh."""
    if settings is None:
        return None, None
    saves = settings.for_cell(cell.key)
    try:
        resumed = saves.load()
    except CheckpointError as exc:
        send(("warning", f"{cell.key}: {exc}; starting afresh"))
        saves.clear()
        return saves, None
    if resumed is not None:
        saves.elapsed_before = resumed.elapsed_s
    return saves, resumed


def _train_function(algorithm: AlgorithmSpec) -> Callable:
    try:
        return load_object(plugins.live("algorithms", algorithm.id).train)
    except Exception as exc:  # the plugin's module crashed at import: say so in the error's last line
        raise ImportError(f"algorithm {algorithm.id!r}: importing its train function {algorithm.train!r} failed: "
                          f"{type(exc).__name__}: {exc}") from exc


def _rollout(cell: Cell, evaluator: Evaluator, policy: Policy, media_dir: Path, send) -> dict:
    """{"rollout": file name}, or {} and a warning: a picture that fails never fails its run."""
    from .media import file_name

    name = file_name(cell.key)
    try:
        evaluator.record_rollout(policy, media_dir / name)
    except Exception as exc:  # no GL on this machine, a policy that cannot act on one observation, ...
        send(("warning", f"{cell.key}: no rollout picture ({type(exc).__name__}: {exc})".splitlines()[0]))
        return {}
    return {"rollout": name}


def _stored_policy(cell: Cell, trainer: _Trainer, policy: Policy, folder: Path, send) -> dict:
    """{"policy": what the record keeps of the stored files}, or {} (and a warning if storing failed): a
    policy that cannot be stored never fails its run."""
    try:
        artifact = trainer.artifact(policy)
        return {} if artifact is None else {"policy": artifacts.write(artifact, folder, flat_name(cell.key))}
    except (PluginFailed, Exception) as exc:
        send(("warning", f"{cell.key}: its policy was not stored ({type(exc).__name__}: {exc})".splitlines()[0]))
        return {}


# -- many cells, one process each ------------------------------------------------------------
def _worker(cell: Cell, conn, output, media_dir: Path | None = None, memory_mb: float | None = None,
            checkpoints: CheckpointSettings | None = None, split_conn=None, policy_dir: Path | None = None) -> None:
    os.setsid()  # a process group of the cell's own: whatever the plugin starts is killed with the cell (_kill)
    die_with_parent()  # the sweep's process
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C for the sweep
    _stay_on_this_core()
    for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ[var] = "1"  # one core per cell; --workers sets the parallelism
    if "torch" in sys.modules:  # imported before the fork (the plan checks SB3's keyword arguments): too late for
        sys.modules["torch"].set_num_threads(1)  # OMP_NUM_THREADS, so tell torch itself
    for fd, name in ((1, "stdout"), (2, "stderr")):  # at the OS level: C extensions write there too
        os.dup2(output.fileno(), fd)
        setattr(sys, name, open(fd, "w", buffering=1, errors="backslashreplace", closefd=False))  # whatever the
        # parent's sys.stdout was (a notebook's, pytest's), print goes to the pipe; line by line, for the tail
    output.close()
    _limit_memory(memory_mb)
    started_at, t0 = datetime.now(timezone.utc).isoformat(timespec="seconds"), time.monotonic()
    send = lambda message: conn.send_bytes(encode(message))  # noqa: E731
    try:
        with _scratch_folder(cell):
            result = run_cell(cell, send, media_dir, checkpoints, inherited=tuple(c for c in (conn, split_conn) if c),
                              receive_split=_split_from(split_conn), policy_dir=policy_dir)
    except MemoryError:  # out of memory again while recording the first failure
        result = _failure(cell, "failed", "MemoryError", started_at, time.monotonic() - t0)
    if memory_mb is not None and result["status"] == "failed" and OUT_OF_MEMORY.search(last_line(result["error"])):
        result["error"] += "\n" + _memory_reason(memory_mb)
    send(("done", result))
    conn.close()


def _split_from(conn) -> Callable[[], None]:
    """A private cell's secret, read from the sweep once the plugin's process has been forked (it closed its
    copy of ``conn`` before any plugin code ran: the secret never reaches its memory)."""
    if conn is None:
        return lambda: None

    def receive() -> None:
        splits.hold_wire(conn.recv_bytes(splits.WIRE_LIMIT))
        conn.close()
    return receive


def encode(message: tuple) -> bytes:
    """A worker's message to the sweep, as JSON: the sweep reads it as data, never as a pickle."""
    return json.dumps(message, default=_number).encode()


def decode(data: bytes):
    """A worker's message, or None if it is not JSON (the cell is then stopped as unknown)."""
    try:
        return json.loads(data)
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError):
        return None


def _number(value):
    if isinstance(value, np.generic):  # a numpy scalar a task's metric or trace returned
        return value.item()
    raise TypeError(f"{type(value).__name__} is not JSON")


@contextmanager
def _scratch_folder(cell: Cell):
    """The cell runs in an empty folder of its own, removed after: a plugin's relative paths (its files, a
    careless delete) never touch the user's folder. Import paths relative to the old folder stay valid."""
    scratch = tempfile.mkdtemp(prefix="benchsuite-cell-")
    sys.path[:] = [os.path.abspath(p) for p in sys.path]  # "" and relative entries meant the old folder
    os.chdir(scratch)
    try:
        yield
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _stay_on_this_core() -> None:
    """Linux: keep the cell on one core, the one with the fewest processes already kept on a single core
    (other cells, of this sweep or of one beside it); on a tie, the core the kernel placed it on. Its
    evaluator and plugin process take turns there: a wake-up across cores costs this VM ~65 us a message,
    on one core ~10 (`benchmarks/test_isolation.py`)."""
    if sys.platform.startswith("linux"):
        import ctypes

        allowed = os.sched_getaffinity(0)
        here = ctypes.CDLL(None).sched_getcpu()
        os.sched_setaffinity(0, {idlest_core(allowed, pinned_processes(), here)})


def idlest_core(allowed: set[int], pinned: dict[int, int], here: int) -> int:
    """The allowed core with the fewest pinned processes; `here` wins a tie."""
    return min(sorted(allowed), key=lambda cpu: (pinned.get(cpu, 0), cpu != here))


def pinned_processes() -> dict[int, int]:
    """{core: how many user processes (not this one, not kernel threads) may run on that core only}."""
    counts: dict[int, int] = {}
    for status in Path("/proc").glob("[0-9]*/status"):
        if status.parent.name == str(os.getpid()):
            continue
        try:
            fields = dict(line.split(":", 1) for line in status.read_text().splitlines() if ":" in line)
        except OSError:  # the process ended while we looked
            continue
        cpus = fields.get("Cpus_allowed_list", "").strip()
        if "VmSize" in fields and cpus.isdigit():  # kernel threads have no memory of their own
            counts[int(cpus)] = counts.get(int(cpus), 0) + 1
    return counts


def _limit_memory(memory_mb: float | None) -> None:
    """Cap this process's address space: an allocation beyond it fails (MemoryError) instead of
    starving the machine. Virtual, not resident, memory: torch and MuJoCo reserve more than they use."""
    if memory_mb is None:
        return
    import resource

    limit = int(memory_mb * 2**20)
    _, hard = resource.getrlimit(resource.RLIMIT_AS)
    if hard != resource.RLIM_INFINITY:
        limit = min(limit, hard)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))


def _memory_reason(memory_mb: float) -> str:
    return f"cell exceeded its memory limit of {memory_mb:g} MB"


@dataclass
class _Running:
    cell: Cell
    process: multiprocessing.Process
    conn: object
    started_at: str
    t0: float
    timeout: float  # seconds before the worker is killed
    output: object  # read end of the pipe the worker's stdout/stderr go to
    output_limit: int  # bytes the worker may write there before it is killed
    memory_mb: float | None  # the worker's address-space limit, if any
    bar: int | None = None
    steps: int = 0
    written: int = 0  # bytes read from ``output`` so far
    tail: bytes = b""  # the last OUTPUT_TAIL of them
    output_open: bool = True  # False once the worker (and its children) closed the pipe

    def read_output(self) -> None:
        """Take what the worker wrote, without blocking; stop reading once past the limit."""
        while self.output_open and self.written <= self.output_limit:
            try:
                chunk = os.read(self.output.fileno(), 1 << 16)
            except BlockingIOError:
                return
            self.output_open = bool(chunk)
            self.written += len(chunk)
            self.tail = (self.tail + chunk)[-OUTPUT_TAIL:]

    def with_output(self, error: str) -> str:
        """``error`` after the tail of the cell's output, if it wrote any (the error stays the last line)."""
        if not self.tail:
            return error
        text = self.tail.decode(errors="replace")
        return (f"--- the last {len(self.tail)} bytes the cell wrote to stdout/stderr "
                f"({self.written} in all) ---\n{text.rstrip()}\n--- end of output ---\n{error}")


@dataclass
class Summary:
    ok: int = 0
    failed: list[str] = field(default_factory=list)

    @property
    def all_ok(self) -> bool:
        return not self.failed

    def add(self, result: dict) -> None:
        if result["status"] == "ok":
            self.ok += 1
        else:
            self.failed.append(result["key"])


def start_method() -> str:
    default = "fork" if sys.platform.startswith("linux") else "spawn"
    method = os.environ.get(START_METHOD_VARIABLE, default)
    if method not in multiprocessing.get_all_start_methods():
        raise UnknownIdError(f"start method (${START_METHOD_VARIABLE})", method, multiprocessing.get_all_start_methods())
    return method


def check_limits(workers: int | None, memory_mb: float | None) -> None:
    """The executors' shared checks (None: the executor's or the budget's default)."""
    if workers is not None and workers < 1:
        raise BenchsuiteError(f"--workers must be at least 1 (got {workers})")
    if memory_mb is not None and memory_mb <= 0:
        raise BenchsuiteError(f"the memory limit must be positive MB (got {memory_mb:g})")


def execute(cells: Sequence[Cell], record: Callable[[dict], None], *, workers: int = 1,
            timeout: float | None = None, reporter=None, media_dir: Path | None = None,
            memory_mb: float | None = None, output_limit_mb: float = OUTPUT_LIMIT_MB,
            checkpoints: CheckpointSettings | None = None, policy_dir: Path | None = None,
            fresh: bool = False) -> Summary:
    """Run ``cells`` in at most ``workers`` processes; ``record`` gets each result as it arrives
    (with ``media_dir``: rollout GIFs of the tasks that render go there; with ``policy_dir``: the final
    policies (`artifacts`); with ``checkpoints``: training
    state is saved as it goes, see `run_cell`). ``timeout`` and ``memory_mb`` override every cell's
    budget's; a cell writing more than ``output_limit_mb`` to stdout/stderr is killed. ``fresh``: workers
    start from a fresh interpreter (a fork server), not as forks of this process (a Ray worker: its threads
    and its address space, gigabytes of it reserved, are not a cell's)."""
    check_limits(workers, memory_mb)
    if output_limit_mb <= 0:
        raise BenchsuiteError(f"the output limit must be positive MB (got {output_limit_mb:g})")
    provenance.environment()  # gather once here, so forked workers inherit it
    media_dir, policy_dir = (Path(d).resolve() if d is not None else None  # cells run in scratch folders
                             for d in (media_dir, policy_dir))
    if checkpoints is not None:
        checkpoints = dataclasses.replace(checkpoints, root=Path(checkpoints.root).resolve())
    mp = _context(cells, fresh)
    pending, running, summary = deque(cells), {}, Summary()
    reporter = reporter or NullReporter()

    def finish(run: _Running, result: dict) -> None:
        run.process.join(timeout=5)
        _kill(run)  # the cell is over: no process it started outlives it
        run.read_output()
        run.output.close()
        if result["status"] != "ok":
            result["error"] = run.with_output(_explained(run, result.get("error") or ""))
        running.pop(run.cell.key)
        record(result)
        summary.add(result)
        reporter.finished(run, result)

    try:
        while pending or running:
            while pending and len(running) < workers:
                run = _start(mp, pending.popleft(), media_dir, timeout, memory_mb, output_limit_mb, checkpoints,
                             policy_dir)
                running[run.cell.key] = run
                reporter.started(run)
            wait([r.conn for r in running.values()] + [r.process.sentinel for r in running.values()]
                 + [r.output for r in running.values() if r.output_open], timeout=0.2)
            for run in list(running.values()):
                _poll(run, finish, reporter)
            reporter.refresh()
    except KeyboardInterrupt:
        for run in running.values():
            _kill(run)
        reporter.interrupted(summary.ok, len(running) + len(pending))
        raise
    return summary


def _context(cells: Sequence[Cell], fresh: bool = False):
    """How workers start: a private split's from a fork server, a fresh interpreter that never held its secret
    (a fork of this process would copy it into the plugin's process), and so do ``fresh`` ones; others as
    `start_method` says."""
    splits.take_from_environment()  # no child inherits a secret from the environment
    private = any(cell.split for cell in cells)
    return multiprocessing.get_context("forkserver" if private or fresh else start_method())


def _start(mp, cell: Cell, media_dir: Path | None, timeout: float | None, memory_mb: float | None,
           output_limit_mb: float, checkpoints: CheckpointSettings | None, policy_dir: Path | None = None) -> _Running:
    budget = plugins.get_task(cell.task).budget(cell.budget)
    memory_mb = memory_mb if memory_mb is not None else budget.memory_mb
    parent_end, child_end = mp.Pipe(duplex=False)
    output, worker_output = mp.Pipe(duplex=False)  # raw bytes, not messages
    os.set_blocking(output.fileno(), False)
    split_end, split_sender = mp.Pipe(duplex=False) if cell.split else (None, None)
    process = mp.Process(target=_worker, name=cell.key, daemon=True,
                         args=(cell, child_end, worker_output, media_dir, memory_mb, checkpoints, split_end, policy_dir))
    process.start()
    child_end.close()
    worker_output.close()
    if split_sender is not None:  # waits in the pipe until the worker has forked its plugin's process
        split_sender.send_bytes(splits.to_wire(cell.split))
        split_sender.close()
        split_end.close()
    return _Running(cell, process, parent_end, datetime.now(timezone.utc).isoformat(timespec="seconds"),
                    time.monotonic(), timeout or budget.timeout, output, int(output_limit_mb * 2**20), memory_mb)


def _poll(run: _Running, finish, reporter) -> None:
    run.read_output()
    if run.written > run.output_limit:
        _kill(run)
        limit = run.output_limit / 2**20
        return finish(run, _failure(run.cell, "failed", f"cell wrote more than {limit:g} MB to stdout/stderr and was "
                                    "killed", run.started_at, time.monotonic() - run.t0))
    try:
        while run.conn.poll():
            message = decode(run.conn.recv_bytes(MESSAGE_LIMIT))
            kind, payload = message if isinstance(message, list) and len(message) == 2 else (None, None)
            if kind == "done":
                return finish(run, accepted_result(run.cell, payload, run.started_at, time.monotonic() - run.t0))
            if kind == "warning" and isinstance(payload, str):
                reporter.warning(run, payload)
            elif kind == "progress" and isinstance(payload, int) and not isinstance(payload, bool):
                run.steps = payload
                reporter.progress(run)
            else:
                _kill(run)
                return finish(run, _failure(run.cell, "failed", f"the worker sent a message the suite does not know "
                                            f"({type(message).__name__}); its cell was stopped", run.started_at,
                                            time.monotonic() - run.t0))
    except (EOFError, OSError):
        pass
    elapsed = time.monotonic() - run.t0
    if not run.process.is_alive():
        finish(run, _failure(run.cell, "failed", _death_reason(run), run.started_at, elapsed))
    elif elapsed > run.timeout:
        _kill(run)
        finish(run, _failure(run.cell, "timeout", f"cell exceeded its timeout of {run.timeout:g} s and was killed",
                             run.started_at, elapsed))


def _kill(run: _Running) -> None:
    """Kill the cell's worker and every process in its group (a plugin's children, unless they left it)."""
    try:
        os.killpg(run.process.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):  # the group is gone already
        pass
    run.process.kill()


def _death_reason(run: _Running) -> str:
    code = run.process.exitcode
    why = f"killed by signal {-code}" if code and code < 0 else f"exit code {code}"
    return _with_cause(run, f"worker process died ({why}) before reporting a result", code == -signal.SIGKILL)


def _explained(run: _Running, error: str) -> str:
    """A failure whose last line says the plugin's process died, with the cause its output shows (the
    worker, which saw it die, does not see that output: the sweep does)."""
    last = last_line(error)
    if not last.startswith(PLUGIN_DIED):
        return error
    return error.rstrip()[:-len(last)] + _with_cause(run, last, "killed by signal 9" in last)


def _with_cause(run: _Running, reason: str, sigkilled: bool) -> str:
    run.read_output()
    if run.memory_mb is not None and OUT_OF_MEMORY.search(run.tail.decode(errors="replace")):
        return f"{reason}: {_memory_reason(run.memory_mb)}"  # a C extension that aborts when an allocation fails
    if sigkilled:  # not by us: we kill only on timeout or too much output
        return f"{reason}: most likely the kernel's out-of-memory killer (the machine ran out of memory)"
    return reason


class NullReporter:
    def started(self, run): ...
    def progress(self, run): ...
    def warning(self, run, text): ...
    def finished(self, run, result): ...
    def refresh(self): ...
    def interrupted(self, recorded, left): ...
