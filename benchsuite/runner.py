"""Execute cells in contained worker processes, one process a cell, at most ``workers`` at once.

Cells come from `planning`; each worker runs its cell with `cell.run_cell`. The parent is the only
writer of the store: it records each result as it arrives, so an interrupted sweep resumes with
exactly the missing cells. A worker that raises, dies, outlives the cell timeout, exceeds the cell
memory limit (``RLIMIT_AS``) or writes more than a cap to stdout/stderr fails only its own cell. A
worker's file descriptors 1 and 2 go to a pipe the parent reads: nothing reaches the sweep's
terminal, and a failed cell's record keeps the tail of its output in its error. Each worker leads a
process group of its own, killed whole when its cell ends, and (on Linux) dies with the parent: no
process a plugin starts outlives its cell or the sweep, unless it leaves the group itself.
"""

from __future__ import annotations

import dataclasses
import json
import multiprocessing
import os
import re
import shutil
import signal
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime, timezone
from multiprocessing.connection import wait
from pathlib import Path

import numpy as np

from . import plugins, provenance, splits
from .cell import accepted_result, failure, run_cell
from .checkpoints import CheckpointSettings
from .errors import BenchsuiteError, UnknownIdError
from .executor import POLL_S, Executor, Summary, check_limits
from .isolation import MESSAGE_LIMIT, PLUGIN_DIED, die_with_parent, last_line
from .planning import Cell

START_METHOD_VARIABLE = "BENCHSUITE_START_METHOD"
OUTPUT_LIMIT_MB = 10.0  # what one cell may write to stdout/stderr before it is killed
OUTPUT_TAIL = 4096  # bytes of a failed cell's output its record keeps
OUT_OF_MEMORY = re.compile(  # how Python, C++, torch, MuJoCo, ... report an allocation that failed
    r"MemoryError|bad_alloc|allocate memory|not enough memory|out of memory|can't start new thread", re.IGNORECASE)


def _worker(cell: Cell, conn, output, scratch: str, media_dir: Path | None = None, memory_mb: float | None = None,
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
        with _scratch_folder(scratch):
            result = run_cell(cell, send, media_dir, checkpoints, receive_split=_split_from(split_conn),
                              policy_dir=policy_dir)
    except MemoryError:  # out of memory again while recording the first failure
        result = failure(cell, "failed", "MemoryError", started_at, time.monotonic() - t0)
    if memory_mb is not None and result["status"] == "failed" and OUT_OF_MEMORY.search(last_line(result["error"])):
        result["error"] += "\n" + _memory_reason(memory_mb)
    send(("done", result))
    conn.close()


def _split_from(conn) -> Callable[[], None]:
    """A private cell's secret, read from the sweep once the plugin's process has been forked (its copy of
    ``conn`` became /dev/null before any plugin code ran: the secret never reaches its memory)."""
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
def _scratch_folder(scratch: str):
    """The cell runs in ``scratch``, an empty folder of its own, which also holds its temporary files: a
    plugin's relative paths (its files, a careless delete) never touch the user's folder, and the sweep,
    which made the folder, removes everything in it even when the worker is killed. Import paths relative
    to the old folder stay valid."""
    sys.path[:] = [os.path.abspath(p) for p in sys.path]  # "" and relative entries meant the old folder
    os.chdir(scratch)
    tempfile.tempdir = os.environ["TMPDIR"] = scratch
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
    scratch: str  # the cell's working folder (`_scratch_folder`), removed by the sweep when the cell is over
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


def start_method() -> str:
    default = "fork" if sys.platform.startswith("linux") else "spawn"
    method = os.environ.get(START_METHOD_VARIABLE, default)
    if method not in multiprocessing.get_all_start_methods():
        raise UnknownIdError(f"start method (${START_METHOD_VARIABLE})", method, multiprocessing.get_all_start_methods())
    return method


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
    pool = LocalPool(record, reporter, _context(cells, fresh), timeout=timeout, memory_mb=memory_mb,
                     output_limit_mb=output_limit_mb, media_dir=media_dir, checkpoints=checkpoints,
                     policy_dir=policy_dir)
    return pool.run(cells, workers)


class LocalPool(Executor):
    """Each cell in a worker process of its own, on this machine (`_worker`), watched through its pipes."""

    def __init__(self, record, reporter, mp, **options):
        super().__init__(record, reporter)
        self.mp, self.options = mp, options

    def start(self, cell: Cell) -> _Running:
        run = _start(self.mp, cell, **self.options)
        self.reporter.started(run)
        return run

    def poll(self) -> None:
        running = self.running.values()
        wait([r.conn for r in running] + [r.process.sentinel for r in running]
             + [r.output for r in running if r.output_open], timeout=POLL_S)
        for run in list(running):
            _poll(run, self.finish, self.reporter)

    def release(self, run: _Running, result: dict) -> None:
        run.process.join(timeout=5)
        _kill(run)  # the cell is over: no process it started outlives it, nor any file in its folder
        shutil.rmtree(run.scratch, ignore_errors=True)
        run.read_output()
        run.output.close()
        if result["status"] != "ok":
            result["error"] = run.with_output(_explained(run, result.get("error") or ""))

    def stop(self, run: _Running) -> None:
        _kill(run)
        shutil.rmtree(run.scratch, ignore_errors=True)


def _context(cells: Sequence[Cell], fresh: bool = False):
    """How workers start: a private split's from a fork server, a fresh interpreter that never held its secret
    (a fork of this process would copy it into the plugin's process), and so do ``fresh`` ones; others as
    `start_method` says."""
    splits.take_from_environment()  # no child inherits a secret from the environment
    private = any(cell.split for cell in cells)
    return multiprocessing.get_context("forkserver" if private or fresh else start_method())


def _start(mp, cell: Cell, *, media_dir: Path | None, timeout: float | None, memory_mb: float | None,
           output_limit_mb: float, checkpoints: CheckpointSettings | None, policy_dir: Path | None) -> _Running:
    budget = plugins.get_task(cell.task).budget(cell.budget)
    memory_mb = memory_mb if memory_mb is not None else budget.memory_mb
    parent_end, child_end = mp.Pipe(duplex=False)
    output, worker_output = mp.Pipe(duplex=False)  # raw bytes, not messages
    os.set_blocking(output.fileno(), False)
    split_end, split_sender = mp.Pipe(duplex=False) if cell.split else (None, None)
    scratch = tempfile.mkdtemp(prefix="benchsuite-cell-")
    process = mp.Process(target=_worker, name=cell.key, daemon=True, args=(
        cell, child_end, worker_output, scratch, media_dir, memory_mb, checkpoints, split_end, policy_dir))
    process.start()
    child_end.close()
    worker_output.close()
    if split_sender is not None:  # waits in the pipe until the worker has forked its plugin's process
        split_sender.send_bytes(splits.to_wire(cell.split))
        split_sender.close()
        split_end.close()
    return _Running(cell, process, scratch, parent_end, datetime.now(timezone.utc).isoformat(timespec="seconds"),
                    time.monotonic(), timeout or budget.timeout, output, int(output_limit_mb * 2**20), memory_mb)


def _poll(run: _Running, finish, reporter) -> None:
    run.read_output()
    if run.written > run.output_limit:
        _kill(run)
        limit = run.output_limit / 2**20
        return finish(run, failure(run.cell, "failed", f"cell wrote more than {limit:g} MB to stdout/stderr and was "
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
                return finish(run, failure(run.cell, "failed", f"the worker sent a message the suite does not know "
                                           f"({type(message).__name__}); its cell was stopped", run.started_at,
                                           time.monotonic() - run.t0))
    except (EOFError, OSError):
        pass
    elapsed = time.monotonic() - run.t0
    if not run.process.is_alive():
        finish(run, failure(run.cell, "failed", _death_reason(run), run.started_at, elapsed))
    elif elapsed > run.timeout:
        _kill(run)
        finish(run, failure(run.cell, "timeout", f"cell exceeded its timeout of {run.timeout:g} s and was killed",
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
