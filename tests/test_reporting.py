"""The sweep display without a terminal (nohup, CI, SLURM logs): plain lines instead of bars."""

import io
import re
from types import SimpleNamespace

from rich.console import Console

from benchsuite import planning
from benchsuite.reporting import RichReporter


def test_without_a_terminal_a_cell_logs_its_start_and_each_tenth_of_its_steps():
    out = io.StringIO()
    reporter = RichReporter(1, Console(file=out, width=200))  # a file: not a terminal
    cell = planning.Cell("noisy-cartpole-v0", "noisy", "sac", "smoke", 0)
    total = planning.train_steps(cell)
    run = SimpleNamespace(cell=cell, steps=0, bar=None)
    reporter.started(run)
    for steps in [*range(0, total, max(total // 40, 1)), total]:
        run.steps = steps
        reporter.progress(run)
    lines = out.getvalue().splitlines()
    assert lines[0] == f"started {cell.key}"
    progress = lines[1:]
    assert len(progress) == 10, lines  # 10%, 20%, ..., 100%, each once
    assert all(line.startswith(f"  {cell.key}: ") for line in progress)
    percents = [int(re.search(r"steps \((\d+)%\)", line).group(1)) for line in progress]
    assert [p // 10 for p in percents] == list(range(1, 11)), percents
    assert f"{total:,}/{total:,} steps (100%)" in progress[-1] and "left" not in progress[-1]


def test_a_resumed_cell_logs_from_where_it_resumed_and_estimates_from_its_own_rate():
    out = io.StringIO()
    reporter = RichReporter(1, Console(file=out, width=200))
    cell = planning.Cell("noisy-cartpole-v0", "noisy", "sac", "smoke", 0)
    run = SimpleNamespace(cell=cell, steps=0, bar=None)
    reporter.started(run)
    for steps in (150, 200, 250):  # resumed at half of its 300 steps
        run.steps = steps
        reporter.progress(run)
    progress = out.getvalue().splitlines()[1:]
    assert [line.split(": ")[1].split(" steps")[0] for line in progress] == ["150/300", "200/300", "250/300"]
    assert "left" not in progress[0] and all("left" in line for line in progress[1:])  # no rate from one point
