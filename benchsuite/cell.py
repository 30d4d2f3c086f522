"""Run one cell inside its worker process: train the plugin, evaluate its policy, make the record.

A cell's worker (`runner`) trains the plugin through a `TrainContext`, the plugin's code in a process
of its own (`isolation`), then the suite evaluates the returned policy on the protocol's held-out
contexts and sends back one `RunResult` record. The parent makes records here too: a failed cell's
(`failure`), and a worker's record checked to answer for its cell (`accepted_result`).
"""

from __future__ import annotations

import random
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from . import artifacts, plugins, provenance
from .artifacts import Artifact
from .checkpoints import CheckpointError, Checkpoints, CheckpointSettings, Saved, cpu_seconds, seconds
from .envs import evaluation_regime
from .errors import BenchsuiteError
from .evaluation import Evaluator, attaches, spread
from .isolation import Channel, PluginFailed, PluginProcess, RemotePolicy, serve
from .media import flat_name
from .planning import Cell, RescoreCell, Resolved, resolve, resolved_train_steps
from .policies import Policy, acts_as_stored
from .specs import AlgorithmSpec, load_object
from .training import TrainContext

PROGRESS_INTERVAL = 0.25  # seconds between a worker's progress messages


def _base_record(cell: Cell, resolved: Resolved) -> dict:
    task, algorithm, protocol, budget, sets = (resolved.task, resolved.algorithm, resolved.protocol,
                                               resolved.budget, resolved.sets)
    return {
        "key": cell.key, "task": task.id, "task_version": task.version, "protocol": protocol.name,
        "algorithm": algorithm.id, "budget": budget.name, "seed": cell.seed, "status": "failed",
        "regime": resolved.regime, "interface": resolved.interface,
        "train_steps": resolved_train_steps(resolved),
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


def failure(cell: Cell, status: str, error: str, started_at: str, wall_time: float) -> dict:
    return {**_base_record(cell, resolve(cell)), "status": status, "error": error,
            "provenance": _provenance(cell, started_at, wall_time)}


IDENTITY_FIELDS = ("key", "task", "task_version", "protocol", "algorithm", "budget", "seed", "regime", "interface",
                   "train_steps", "eval_episodes", "n_train_contexts", "n_eval_contexts", "train_contexts_hash",
                   "eval_contexts_hash", "hyperparameters", "table", "fingerprint", "eval_split", "rescored_from")


def accepted_result(cell: Cell, result, started_at: str, wall_time: float) -> dict:
    """The record a worker sent for ``cell``, if it is one and answers for that cell; else a failure of the
    cell ("forged record"). The parent owns a record's identity: a worker (a plugin's code runs there) can
    fail its own cell, never write another's, nor a record of its cell under another configuration."""
    from .results import validate

    expected = _base_record(cell, resolve(cell))
    try:
        record = validate(result, f"the record of {cell.key}") if isinstance(result, dict) else None
    except BenchsuiteError as exc:  # a NaN score, a name that is no name, ...
        return failure(cell, "failed", f"invalid record: {exc}", started_at, wall_time)
    wrong = [f for f in IDENTITY_FIELDS if record is None or record.get(f) != expected.get(f)]
    if wrong:
        return failure(cell, "failed", f"forged record: the worker's result does not answer for {cell.key} "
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
             checkpoints: CheckpointSettings | None = None, *, isolated: bool = True,
             receive_split: Callable[[], None] = lambda: None, policy_dir: Path | None = None) -> dict:
    """Train and evaluate one cell; returns its record (status ok or failed). The algorithm's code runs
    in a child process of its own (`isolation`): this process steps the evaluation envs and scores, and
    nothing the plugin does reaches it. ``isolated=False`` runs the plugin here instead (only to show
    that both give the same records). With ``media_dir``, a task that renders also gets a GIF of one
    evaluation episode there; with ``policy_dir``, its final policy is stored there (`artifacts`), if the
    policy can be. With ``checkpoints``, training state is saved as it goes, and a cell
    killed earlier continues from its last checkpoint (for plugins that save one; `benchsuite.sb3.train`
    does). ``receive_split`` is called once the plugin's process exists: a private split's secret arrives then."""
    started_at = datetime.now(timezone.utc).isoformat(timespec="seconds")
    t0 = time.monotonic()
    resolved = resolve(cell, live=True)
    task, budget = resolved.task, resolved.budget
    curve, evaluator, record = _Curve(t0, cpu_seconds()), None, {}

    def curve_point(steps: int, policy: Policy) -> dict:
        start = time.monotonic()
        episodes = evaluator.run(policy, budget.curve_episodes, budget.curve_contexts)
        curve.add(steps, _score(task.primary_metric, episodes), start)
        return curve.state()

    trainer = None
    try:
        trainer = (_Isolated(cell, checkpoints, send, rebuilds=not attaches(task, resolved.regime),
                             cpu=curve.cpu_this_try) if isolated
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
    cpu_time = None if curve.cpu_before is None else round(curve.cpu_before + curve.cpu_this_try(), 3)
    record["provenance"] = {**_provenance(cell, started_at, wall_time), "resumed_at_steps": curve.resumed_at,
                            "curve_eval_s": round(curve.eval_s, 3), "curve_wall_s": curve.wall,
                            "cpu_time_s": cpu_time, "curve_contexts": _curve_contexts(resolved, curve)}
    return record


def _curve_contexts(resolved: Resolved, curve: _Curve) -> int | None:
    """How many evaluation contexts the curve points used, where fewer than all (None otherwise)."""
    n = len(resolved.sets.eval)
    used = len(spread(n, resolved.budget.curve_contexts))
    return used if curve.points and used < n else None


@dataclass
class _Curve:
    """The learning curve the evaluator measures, and what the killed tries of the cell measured before."""
    t0: float
    cpu0: float  # `cpu_seconds` when this try began
    points: list[dict] = field(default_factory=list)
    wall: list[float] = field(default_factory=list)  # the cell's wall time at each point
    eval_s: float = 0.0  # seconds spent evaluating for the curve
    resumed_at: list[int] = field(default_factory=list)
    elapsed_before: float = 0.0
    cpu_before: float | None = 0.0  # None: a try before resumed from a checkpoint that did not count it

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
        self.cpu_before = seconds(saved.get("cpu_s"))  # the plugin's process sent it: no crash after the run

    def cpu_this_try(self) -> float:
        """CPU time of this try's processes: this one's, and its children's once reaped (the plugin's, at the end)."""
        return cpu_seconds() - self.cpu0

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
                                         "cpu_s": resumed.cpu_s, "suite": resumed.suite}


def _throttled(report: Callable[[int], None]) -> Callable[[int], None]:
    """``report`` at most every PROGRESS_INTERVAL seconds."""
    last = [0.0]

    def on_progress(steps: int) -> None:
        now = time.monotonic()
        if now - last[0] >= PROGRESS_INTERVAL:
            last[0] = now
            report(int(steps))
    return on_progress


def _train(cell: Cell, resolved: Resolved, saves: Checkpoints | None, resumed: Saved | None,
           on_progress: Callable[[int], None], on_curve_point: Callable[[int, Policy], None]) -> Policy:
    """The plugin's train() on the cell's training contexts; the Policy it returns (a rescored cell's: its
    stored policy)."""
    if isinstance(cell, RescoreCell):
        _seed_everything(cell.seed)
        return cell.policy(resolved.algorithm)
    budget, steps = resolved.budget, resolved_train_steps(resolved)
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

    def __init__(self, cell: Cell, resolved: Resolved, checkpoints: CheckpointSettings | None, send):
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
    and warnings, evaluates its curve points, and reads nothing from it but plain data.

    A policy that acts with nothing but its stored form (`policies.acts_as_stored`: a linear controller, a
    deterministic SB3 network) is evaluated here, rebuilt from that form by the suite's own code
    (`artifacts.DATA_KINDS`): no round trip per step, and its process never sees an evaluation observation.
    Any other policy, or a stored form this process does not rebuild, acts in the plugin's process over the
    pipe. ``rebuilds=False``: always over the pipe (an oracle the evaluator attaches to its envs). ``cpu``: this
    process's CPU time this try, sent with the curve so that the plugin's checkpoints count it."""

    def __init__(self, cell: Cell, checkpoints: CheckpointSettings | None, send, rebuilds: bool = True,
                 cpu: Callable[[], float] = lambda: 0.0):
        self.key, self.send, self.rebuilds, self.stored, self.warned = cell.key, send, rebuilds, None, False
        self.cpu = cpu
        self.saves = checkpoints.for_cell(cell.key) if checkpoints is not None else None
        writable = []  # besides its scratch folder, what the sandboxed plugin process may write
        if self.saves is not None:
            self.saves.folder.mkdir(parents=True, exist_ok=True)
            writable.append(self.saves.folder)
        self.process = PluginProcess(lambda channel: _plugin_main(channel, cell, checkpoints), writable)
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
        self.process.channel.send({"op": "train", "suite": self._suite(state)})
        while True:
            header = self._next()
            if header.get("kind") == "curve" and _is_count(header.get("steps")):
                policy = self._acting(header)
                state = curve_point(header["steps"], policy)
                self.process.channel.send({"op": "continue", "suite": self._suite(state)})
            elif header.get("kind") == "trained":
                return self._acting(header)
            else:
                raise self._unknown(header)

    def _suite(self, state: dict) -> dict:
        """What the plugin's checkpoints save for the suite: the curve so far, and this process's CPU time."""
        return {**state, "evaluator_cpu_s": self.cpu()}

    def _acting(self, header: dict) -> Policy:
        """The policy to evaluate now: rebuilt here from its stored form where it can be, else the remote one."""
        self.stored = None
        if not (self.rebuilds and header.get("acts_as_stored") is True):
            return self.policy
        try:
            stored = self.policy.artifact()
            local = None if stored is None else artifacts.data_policy(stored)
        except PluginFailed:  # its process died: the pipe says so
            return self.policy
        except Exception as exc:  # a form this process does not rebuild (it names a plugin's class, say)
            self._warn_once(f"{self.key}: its policy acts in the plugin's process: its stored form was not rebuilt "
                            f"here ({type(exc).__name__}: {exc})")
            return self.policy
        if local is None:
            return self.policy
        if "torch" in sys.modules:  # one thread, as in a cell's worker (`runner._worker`) and the plugin's process;
            sys.modules["torch"].set_num_threads(1)  # a pool of threads used here would hang a later fork's torch
        self.stored = stored
        return local

    def _warn_once(self, text: str) -> None:
        if not self.warned:
            self.warned = True
            self.send(("warning", text.splitlines()[0][:1000]))

    def artifact(self, policy: Policy) -> Artifact | None:
        """The stored form the plugin's process sent (for a policy rebuilt here: the form it was rebuilt from)."""
        return self.stored if policy is not self.policy else super().artifact(policy)

    @staticmethod
    def _unknown(header: dict) -> PluginFailed:
        return PluginFailed(f"the plugin's process sent a message the suite does not know ({str(header)[:200]})")

    def close(self) -> None:
        self.process.close()


def _is_count(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def _plugin_main(channel: Channel, cell: Cell, checkpoints: CheckpointSettings | None) -> None:
    """The plugin's process: load the checkpoint, train, then serve the policy until the evaluator stops it."""
    resolved = resolve(cell, live=True)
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
        channel.send({"kind": "curve", "steps": int(steps), "acts_as_stored": acts_as_stored(policy)})
        reply = serve(channel, policy, make_env)
        if saves is not None:
            saves.suite.update(reply["suite"])

    with plugins.sealed_while(False):  # the plugin's own process: its code may call what plugins registered
        try:
            policy = _train(cell, resolved, saves, resumed, on_progress, on_curve_point)
        except Exception:
            channel.send({"kind": "failed", "error": traceback.format_exc(limit=20)})
            return
        channel.send({"kind": "trained", "acts_as_stored": acts_as_stored(policy)})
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
        saves.empty()
        return saves, None
    if resumed is not None:
        saves.elapsed_before, saves.cpu_before = resumed.elapsed_s, resumed.cpu_s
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

