"""Run a sweep's cells as Ray tasks: on a local Ray instance, or on a cluster at an address.

The contract of `runner.execute`: one cell is one task, and the driver is the only writer: it records
each result as it arrives, so resume works as with the local pool. In its Ray worker a task runs its
cell as the local pool does (`runner.execute`, `_contained`): in a process of its own, started fresh,
with its own process group (whatever the plugin starts dies with the cell), an empty working folder,
the memory limit, the output limit and the timeout. Workers send progress to a small actor that the
driver drains. A task whose Ray worker dies (a crash, a lost node, the OOM killer) is retried up to
``retries`` times, then recorded as failed with the reason; a cell past its timeout is killed and
recorded as a timeout.
"""

from __future__ import annotations

import functools
import logging
import os
import socket
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from datetime import datetime, timezone
from importlib.metadata import entry_points
from pathlib import Path

from . import plugins, runner
from .cell import accepted_result, failure
from .checkpoints import CheckpointSettings
from .errors import BenchsuiteError
from .executor import POLL_S, Executor, NullReporter, Summary, check_limits
from .planning import Cell

# one core per cell, as in the local pool (the plugin pin, if set, is passed on too)
WORKER_ENV = {"OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1"}


def _ray():
    try:
        import ray
    except ImportError:
        raise BenchsuiteError("--executor ray needs Ray: pip install 'benchsuite[ray]'") from None
    return ray


class _Inbox:
    """The workers' messages, (cell key, attempt, message), until the driver drains them."""

    def __init__(self):
        self.messages = []

    def put(self, key: str, attempt: int, message: tuple) -> None:
        self.messages.append((key, attempt, message))

    def drain(self) -> list:
        messages, self.messages = self.messages, []
        return messages


TIMEOUT_GRACE = 10.0  # seconds past a cell's timeout before the driver cancels its task: the contained
# cell kills its own process group at the timeout, and records that


class _Relay(NullReporter):
    """A contained cell's progress and warnings, passed on to the driver."""

    def __init__(self, send: Callable[[tuple], None]):
        self.send = send

    def progress(self, run) -> None:
        self.send(("progress", run.steps))

    def warning(self, run, text: str) -> None:
        self.send(("warning", text))


def _contained(cell: Cell, send: Callable[[tuple], None], media_dir: Path | None, *,
               timeout: float | None = None, memory_mb: float | None = None,
               checkpoints: CheckpointSettings | None = None, policy_dir: Path | None = None) -> dict:
    """One cell, run in this Ray worker as the local pool runs it; its record (ok, failed or timeout)."""
    results: list[dict] = []
    runner.execute([cell], results.append, timeout=timeout, memory_mb=memory_mb, reporter=_Relay(send),
                   media_dir=media_dir, checkpoints=checkpoints, policy_dir=policy_dir, fresh=True)
    return results[0]


def _task(cell: Cell, attempt: int, inbox, media_dir: Path | None, run: Callable) -> dict:
    """One cell in a Ray worker."""
    def send(message):
        inbox.put.remote(cell.key, attempt, message)

    send(("started", None))  # the cell's clock starts now, not while the task waits for a CPU
    return run(cell, send, media_dir)


@dataclass
class _Running:  # what the reporter sees: .cell, .steps, .bar, .t0, as runner._Running
    cell: Cell
    timeout: float
    ref: object = None
    attempt: int = 0
    started_at: str = ""  # of the first attempt, once its worker has started
    t0: float | None = None  # of this attempt; None until its worker has started
    submitted: float = 0.0  # of this attempt
    shown: bool = False  # reporter.started was called
    bar: int | None = None
    steps: int = 0


def execute(cells: Sequence[Cell], record: Callable[[dict], None], *, address: str | None = None,
            workers: int | None = None, timeout: float | None = None, retries: int = 1, reporter=None,
            media_dir: Path | None = None, memory_mb: float | None = None, run: Callable | None = None,
            checkpoints: CheckpointSettings | None = None, policy_dir: Path | None = None) -> Summary:
    """Run ``cells`` as Ray tasks, at most ``workers`` at once (None: as many as Ray's CPUs allow);
    ``record`` gets each result as it arrives. ``address``: None starts a local Ray instance with
    ``workers`` CPUs (unless this process is already connected to one), else the cluster to join
    ("auto", "HOST:6379", "ray://HOST:10001"). ``memory_mb`` (default: the budget's) is reserved for
    each cell when Ray schedules it, and is the contained cell's address-space limit, as in the local pool;
    Ray's memory monitor may still kill a task when its node runs short, and that is recorded as the cell's
    failure. ``run(cell, send, media_dir)`` is what a Ray worker calls (default: `_contained`; tests inject
    faults). ``checkpoints`` and ``policy_dir`` (see `cell.run_cell`) must be on a filesystem that every
    node shares."""
    ray = _ray()
    check_limits(workers, memory_mb)
    run = run or functools.partial(_contained, timeout=timeout, memory_mb=memory_mb)
    if checkpoints is not None:
        run = functools.partial(run, checkpoints=checkpoints)
    if policy_dir is not None:  # like checkpoints: on a filesystem every node shares
        run = functools.partial(run, policy_dir=Path(policy_dir).resolve())
    if retries < 0:
        raise BenchsuiteError(f"--retries must be at least 0 (got {retries})")
    _check_visible(cells)
    _check_reachable(address)
    ours = not ray.is_initialized()
    if ours:
        try:
            if address is None:
                start_local(workers)
            else:
                ray.init(address=address, include_dashboard=False, log_to_driver=False, logging_level=logging.WARNING)
        except (ConnectionError, ValueError) as exc:  # no cluster there; ray:// without ray[client]
            raise BenchsuiteError(f"cannot start or reach Ray at {address or 'a local instance'}: "
                                  f"{str(exc).splitlines()[0]}") from None
    pool = RayPool(record, reporter, ray, run, media_dir=media_dir, timeout=timeout, memory_mb=memory_mb,
                   retries=retries, ours=ours)
    return pool.run(cells, workers or len(cells))


class RayPool(Executor):
    """Each cell a Ray task (`_task`); the workers' messages come through an actor the driver drains. A task
    whose worker dies is retried; one past its timeout (plus `TIMEOUT_GRACE`) is cancelled."""

    def __init__(self, record, reporter, ray, run: Callable, *, media_dir: Path | None, timeout: float | None,
                 memory_mb: float | None, retries: int, ours: bool):
        super().__init__(record, reporter)
        self.ray, self.run_cell, self.media_dir = ray, run, media_dir
        self.timeout, self.memory_mb, self.retries, self.ours = timeout, memory_mb, retries, ours
        self.env = {**WORKER_ENV, **{v: os.environ[v] for v in (plugins.PIN_VARIABLE,) if v in os.environ}}
        self.task = ray.remote(max_retries=0)(_task)  # retried here, so that each try has its own clock
        self.inbox = ray.remote(num_cpus=0)(_Inbox).remote()

    def start(self, cell: Cell) -> _Running:
        run_ = _Running(cell, self.timeout or plugins.get_task(cell.task).budget(cell.budget).timeout)
        self._submit(run_)
        return run_

    def _submit(self, run_: _Running) -> None:
        spec = plugins.get_algorithm(run_.cell.algorithm)
        budget = plugins.get_task(run_.cell.task).budget(run_.cell.budget)
        memory = self.memory_mb if self.memory_mb is not None else budget.memory_mb
        run_.attempt, run_.t0, run_.submitted, run_.steps = run_.attempt + 1, None, time.monotonic(), 0
        run_.ref = self.task.options(num_cpus=spec.cpus, num_gpus=spec.gpus,
                                     memory=int(memory * 2**20) if memory else None,
                                     runtime_env={"env_vars": self.env},
                                     ).remote(run_.cell, run_.attempt, self.inbox, self.media_dir, self.run_cell)

    def _started(self, run_: _Running) -> None:
        run_.t0 = time.monotonic()
        if not run_.shown:
            run_.started_at, run_.shown = _now(), True
            self.reporter.started(run_)

    def poll(self) -> None:
        ready, _ = self.ray.wait([r.ref for r in self.running.values()], num_returns=len(self.running),
                                 timeout=POLL_S)
        self._read_inbox()
        by_ref = {r.ref: r for r in self.running.values()}
        for ref in ready:
            self._collect(by_ref[ref])
        for run_ in list(self.running.values()):
            if run_.t0 is not None and _elapsed(run_) > run_.timeout + TIMEOUT_GRACE:
                self.ray.cancel(run_.ref, force=True)
                self.finish(run_, failure(run_.cell, "timeout", f"cell exceeded its timeout of {run_.timeout:g} s "
                                          "and was cancelled", run_.started_at, _elapsed(run_)))

    def _read_inbox(self) -> None:
        for key, attempt, (kind, payload) in self.ray.get(self.inbox.drain.remote()):
            run_ = self.running.get(key)
            if run_ is None or run_.attempt != attempt:
                continue  # the last words of a finished cell or of a dead attempt
            if kind == "started":
                self._started(run_)
            elif kind == "warning":
                self.reporter.warning(run_, payload)
            else:
                run_.steps = payload
                self.reporter.progress(run_)

    def _collect(self, run_: _Running) -> None:
        """A task that returned: its cell's record, or a retry if its worker died and tries are left."""
        try:
            result = self.ray.get(run_.ref)
        except self.ray.exceptions.RayError as exc:  # the worker died, or `run` itself raised
            if run_.attempt <= self.retries:
                self.reporter.warning(run_, f"{run_.cell.key}: attempt {run_.attempt} failed "
                                            f"({type(exc).__name__}); retrying")
                return self._submit(run_)
            result = failure(run_.cell, "failed", _reason(self.ray, exc, run_.attempt), run_.started_at or _now(),
                             _elapsed(run_))
        else:
            result = accepted_result(run_.cell, result, run_.started_at or _now(), _elapsed(run_))
        self.finish(run_, result)

    def release(self, run_: _Running, result: dict) -> None:
        if not run_.shown:  # done before its "started" message arrived
            self._started(run_)

    def close(self) -> None:
        for run_ in self.running.values():  # Ctrl-C, or a store that failed: no task outlives the sweep
            self.ray.cancel(run_.ref, force=True)
        self.ray.kill(self.inbox)
        if self.ours:
            self.ray.shutdown()


def start_local(cpus: int | None) -> None:
    """A local Ray instance with ``cpus`` CPUs, whose workers run at normal priority: Ray's default
    (nice 15) starves cells beside any other work on the machine, which the local pool never does."""
    _ray().init(num_cpus=cpus, include_dashboard=False, log_to_driver=False, logging_level=logging.WARNING,
                _system_config={"worker_niceness": 0})


def _check_visible(cells: Sequence[Cell]) -> None:
    """Ray workers load plugins from entry points: one registered only in this process is not there."""
    suite, names = plugins.suite(), {ep.name for ep in entry_points(group=plugins.GROUP)}
    for kind, ids in (("task", {c.task for c in cells}), ("algorithm", {c.algorithm for c in cells})):
        for item in sorted(ids):
            if getattr(suite, f"{kind}s").plugin_of(item) not in names:
                raise BenchsuiteError(f"{kind} {item!r} is registered in this process only, which Ray workers "
                                      "cannot see; install its plugin as a package (an entry point) or use "
                                      "--executor local")


def _check_reachable(address: str | None) -> None:
    """Fail fast on a HOST:PORT nobody listens at (Ray itself retries for minutes)."""
    if address in (None, "auto", "local"):
        return
    host, _, port = address.removeprefix("ray://").rpartition(":")
    try:
        socket.create_connection((host or "127.0.0.1", int(port)), timeout=10).close()
    except (OSError, ValueError) as exc:
        raise BenchsuiteError(f"no Ray cluster at {address!r} ({exc}): start one with `ray start --head`, or pass "
                              "--address HOST:6379, ray://HOST:10001 or auto") from None


def _reason(ray, exc: Exception, attempts: int) -> str:
    """The failure's reason; its last line is what the progress display shows."""
    tries = f"{attempts} attempt{'s' if attempts > 1 else ''}"
    if isinstance(exc, ray.exceptions.RayTaskError):  # `run` raised: its remote traceback, the error last
        return f"the cell raised in its Ray worker ({tries}):\n{str(exc).strip()}"
    first = (str(exc).strip().splitlines() or [""])[0]
    return f"Ray worker died before reporting a result ({tries}): {type(exc).__name__}: {first}"


def _elapsed(run_: _Running) -> float:
    return time.monotonic() - (run_.t0 if run_.t0 is not None else run_.submitted)


def _now() -> str:
    return datetime.now(timezone.utc).isoformat(timespec="seconds")
