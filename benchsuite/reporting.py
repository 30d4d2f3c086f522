"""The sweep's live display: a rich progress bar for the sweep and one per running cell."""

from __future__ import annotations

from rich.console import Console
from rich.markup import escape
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn


class RichReporter:
    def __init__(self, total: int, console: Console | None = None):
        self.console = console or Console(stderr=True)
        self.bars = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                                 TimeElapsedColumn(), TimeRemainingColumn(), console=self.console,
                                 auto_refresh=False, disable=not self.console.is_terminal)
        self.sweep = self.bars.add_task("sweep", total=total)
        self.bars.start()

    def started(self, run) -> None:
        from .runner import train_steps

        run.bar = self.bars.add_task(f"  {run.cell.key}", total=max(train_steps(run.cell), 1))

    def progress(self, run) -> None:
        self.bars.update(run.bar, completed=run.steps)

    def warning(self, run, text: str) -> None:
        self.console.print(f"[yellow]warning[/] {escape(text)}")

    def finished(self, run, result: dict) -> None:
        self.bars.remove_task(run.bar)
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

