"""The sweep's live display: a rich progress bar for the sweep and one per running cell.

When stderr is not a terminal (nohup, CI, SLURM logs) the bars are replaced by plain lines: a cell's
start, then one line each time it passes another tenth of its training steps."""

from __future__ import annotations

import re
import time

from rich.console import Console
from rich.markup import escape as _markup_escape
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn


CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f-\x9f]")  # C0 but tab and newline, DEL, C1: ESC[2J, OSC titles, ...


def printable(text: str) -> str:
    """``text`` with its terminal control characters shown as ``\\xNN`` instead of acted on."""
    return CONTROL.sub(lambda m: f"\\x{ord(m.group()):02x}", str(text))


def escape(text: str) -> str:
    """Text from a plugin, a record or the user, for a rich console: no markup, no control characters."""
    return _markup_escape(printable(text))


LOG_PARTS = 10  # without a terminal, a progress line each time a cell passes another 1/LOG_PARTS of its steps


class RichReporter:
    def __init__(self, total: int, console: Console | None = None):
        self.console = console or Console(stderr=True)
        self.live = self.console.is_terminal
        self.bars = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                                 TimeElapsedColumn(), TimeRemainingColumn(), console=self.console,
                                 auto_refresh=False, disable=not self.live)
        self.sweep = self.bars.add_task("sweep", total=total)
        self.logged: dict[int, list] = {}  # bar -> [parts logged, start time, total steps, first steps reported]
        self.bars.start()

    def started(self, run) -> None:
        from .planning import train_steps

        total = max(train_steps(run.cell), 1)
        run.bar = self.bars.add_task(f"  {run.cell.key}", total=total)
        if not self.live:
            self.logged[run.bar] = [0, time.monotonic(), total, None]
            self.console.print(f"started {escape(run.cell.key)}")

    def progress(self, run) -> None:
        self.bars.update(run.bar, completed=run.steps)
        if not self.live:
            self._log_progress(run)

    def _log_progress(self, run) -> None:
        state = self.logged[run.bar]
        logged, t0, total, first = state
        done = min(run.steps, total)
        if first is None:  # a cell resumed from a checkpoint starts past 0: its rate counts from here
            state[3] = first = done
        parts = done * LOG_PARTS // total
        if parts <= logged:
            return
        state[0] = parts
        elapsed = time.monotonic() - t0
        rate = (done - first) / elapsed if done > first and elapsed > 0 else None
        left = f", about {duration((total - done) / rate)} left" if done < total and rate else ""
        self.console.print(f"  {escape(run.cell.key)}: {done:,}/{total:,} steps ({100 * done // total}%) "
                           f"in {duration(elapsed)}{left}")

    def warning(self, run, text: str) -> None:
        self.console.print(f"[yellow]warning[/] {escape(text)}")

    def finished(self, run, result: dict) -> None:
        self.bars.remove_task(run.bar)
        self.logged.pop(run.bar, None)
        self.bars.advance(self.sweep)
        wall = result["provenance"]["wall_time_s"]
        if result["status"] == "ok":
            scores = "  ".join(f"{k}={v:.2f}" for k, v in result["metrics"].items())
            self.console.print(f"[green]ok[/]      {escape(run.cell.key)}  {escape(scores)}  ({wall:.1f} s)")
        else:
            last = (result.get("error") or "").strip().splitlines()[-1:] or [""]
            self.console.print(f"[red]{result['status']}[/]  {escape(run.cell.key)}  {escape(last[0])}  ({wall:.1f} s)")
        self.refresh()

    def refresh(self) -> None:
        self.bars.refresh()

    def interrupted(self, recorded: int, left: int) -> None:
        self.close()
        self.console.print(f"interrupted: {recorded} cell(s) recorded this time, {left} not; "
                           "rerun the same command to run only the missing ones")

    def close(self) -> None:
        self.bars.stop()



def duration(seconds: float) -> str:
    """``3h05m``, ``8m45s`` or ``12s``: wall times in progress lines and estimates."""
    minutes, secs = divmod(round(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}h{minutes:02d}m" if hours else f"{minutes}m{secs:02d}s" if minutes else f"{secs}s"
