"""The sweep's loop, which both executors share: start cells up to a limit, poll them, record each result.

`Executor.run` owns the order of things: a cell starts when a slot is free; a result is recorded the
moment its cell is over, after the executor has released what the cell held (its processes, its
folder, its Ray task); Ctrl-C stops every running cell, says how many were recorded, and re-raises.
The local pool (`runner.LocalPool`) and Ray (`ray_executor.RayPool`) say only how a cell starts, how
they wait for news of the running ones, and how a cell is released.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from .errors import BenchsuiteError

if TYPE_CHECKING:
    from .planning import Cell

POLL_S = 0.2  # the longest an executor waits for news before it refreshes the progress display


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


class NullReporter:
    def started(self, run): ...
    def progress(self, run): ...
    def warning(self, run, text): ...
    def finished(self, run, result): ...
    def refresh(self): ...
    def interrupted(self, recorded, left): ...


def check_limits(workers: int | None, memory_mb: float | None) -> None:
    """The executors' shared checks (None: the executor's or the budget's default)."""
    if workers is not None and workers < 1:
        raise BenchsuiteError(f"--workers must be at least 1 (got {workers})")
    if memory_mb is not None and memory_mb <= 0:
        raise BenchsuiteError(f"the memory limit must be positive MB (got {memory_mb:g})")


class Executor:
    """Runs cells, at most ``limit`` at once; ``record`` gets each result as it arrives. A running cell is
    any object with ``.cell`` (and what the reporter reads: ``.steps``, ``.bar``, ``.t0``)."""

    def __init__(self, record: Callable[[dict], None], reporter=None):
        self.record, self.reporter = record, reporter or NullReporter()
        self.running: dict[str, Any] = {}  # by cell key
        self.summary = Summary()

    def run(self, cells: Sequence[Cell], limit: int) -> Summary:
        pending = deque(cells)
        try:
            while pending or self.running:
                while pending and len(self.running) < limit:
                    run = self.start(pending.popleft())
                    self.running[run.cell.key] = run
                self.poll()
                self.reporter.refresh()
        except KeyboardInterrupt:
            for run in self.running.values():
                self.stop(run)
            self.reporter.interrupted(self.summary.ok, len(self.running) + len(pending))
            raise
        finally:
            self.close()
        return self.summary

    def finish(self, run, result: dict) -> None:
        """``run``'s cell is over: release what it holds, then record its result."""
        self.release(run, result)
        del self.running[run.cell.key]
        self.record(result)
        self.summary.add(result)
        self.reporter.finished(run, result)

    def start(self, cell: Cell):
        """Start ``cell``; its running object."""
        raise NotImplementedError

    def poll(self) -> None:
        """Wait up to `POLL_S` for news of the running cells, pass it on, and `finish` the cells that are over."""
        raise NotImplementedError

    def release(self, run, result: dict) -> None:
        """Free what a finished cell held (its result may still be amended: the cell's output, a cause)."""

    def stop(self, run) -> None:
        """Stop a running cell (Ctrl-C: the sweep is interrupted)."""

    def close(self) -> None:
        """The sweep is over (or interrupted): free what the executor itself holds."""
