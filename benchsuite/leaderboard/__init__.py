"""Render the leaderboard from recorded results and task snapshots only.

It writes `README.md`, `REPRODUCTION.md` (the sources' numbers and claims with verdicts),
`leaderboard.csv`, the records' JSON Schema, `schema.json`, and SVG plots under `plots/`, per (task,
budget):

- `<task>-<budget>-curves.svg`: learning curves, where some run recorded one;
- `<task>-<budget>-distribution.svg`: the primary metric of every single evaluation episode, one box
  per algorithm (seeds pooled), one panel per (protocol, interface);
- `<task>-<budget>-traces.svg`: the per-step mean of each of the task's traces, a row per trace.

The last two only for tasks that declare ``traces`` (their records carry per-step data; a task
without traces keeps its leaderboard as it was).

Generic over tasks: it reads each task's primary metric, the metric's direction, its traces and
its published numbers from the task's snapshot (`snapshot`: written beside its results by `export`, so no
plugin need be installed), never a task by name. Same records and snapshots in, same bytes out.
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
from collections.abc import Mapping, Sequence
from pathlib import Path

from ..results import schema
from .html import render_html
from .markdown import render_markdown
from .plots import (PLOTS, _by_task_budget, curve_path, distributions, improvement_plots, interval_plots, plot_path,
                    profile_plot, step_means)
from . import reproduction, snapshot
from .maps import render_maps, source_of
from .rows import Aggregate, Row, aggregate, build_rows, generalization_pairs, load_records, pairs, trained
from .snapshot import TaskSnapshot
from .tables import json_schema, render_csv, render_json

__all__ = ["Aggregate", "Row", "aggregate", "build_rows", "curve_path", "distributions", "generalization_pairs",
           "load_records", "plot_path", "render", "render_csv", "render_markdown", "stale", "step_means", "write"]


def render(records: Sequence[dict], sources: str = "`leaderboard/results`",
           snapshots: Mapping[str, TaskSnapshot] | None = None) -> dict[str, str]:
    """Every file of the leaderboard of ``records``, their tasks described by ``snapshots`` (default: made
    from the installed tasks, `snapshot.for_records`)."""
    with snapshot.using(snapshot.for_records(records, None) if snapshots is None else snapshots):
        maps, map_paths = render_maps(records)
        records = trained(records)  # rescored records (`benchsuite rescore`) are no rows: maps are made of them
        rows = [dataclasses.replace(r, map=map_paths.get(source_of(r), "")) for r in build_rows(records)]
        plots = {plot_path(task_id, budget, kind): draw(task_id, budget, runs)
                 for (task_id, budget), runs in _by_task_budget(records).items()
                 for kind, (wanted, draw) in PLOTS.items() if wanted(task_id, runs)}
        plots |= interval_plots(rows) | improvement_plots(rows) | profile_plot(aggregate(rows), rows) | maps
        plots = dict(sorted(plots.items()))
        compared = pairs(rows)
        report = reproduction.lines(rows, records)
        files = {"README.md": render_markdown(rows, len(records), list(plots), sources, compared),
                 "REPRODUCTION.md": reproduction.render_markdown(report),
                 "index.html": render_html(rows, list(plots), len(records), sources, compared, report),
                 "leaderboard.csv": render_csv(rows), "leaderboard.json": render_json(rows),
                 "leaderboard.schema.json": json_schema(),
                 "schema.json": json.dumps(schema(), indent=2, sort_keys=True) + "\n"}
    files.update(plots)
    return files


STAGING, JOURNAL = ".leaderboard-staging", ".leaderboard-swap.json"


def write(files: dict[str, str], out: Path) -> None:
    """All of ``files`` under ``out``, or none: each is written in full to a staging folder first; then a
    journal names them, and they are moved into place. A kill or a full disk while staging leaves the old
    output as it was; a kill while moving is finished by the next `write` (or `recover`), so the output
    is the old one or the new one, never a mix of truncated files."""
    out = Path(out)
    recover(out)
    staging = out / STAGING
    shutil.rmtree(staging, ignore_errors=True)
    try:
        for name, text in files.items():
            (staging / name).parent.mkdir(parents=True, exist_ok=True)
            (staging / name).write_text(text)
        _durable(out / JOURNAL, json.dumps(sorted(files)))
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    recover(out)


def recover(out: Path) -> None:
    """Finish a swap that a kill interrupted (the journal says what moves); drop an unfinished staging."""
    journal, staging = out / JOURNAL, out / STAGING
    if journal.exists():
        for name in json.loads(journal.read_text()):
            if (staging / name).exists():
                (out / name).parent.mkdir(parents=True, exist_ok=True)
                os.replace(staging / name, out / name)
        journal.unlink()
    shutil.rmtree(staging, ignore_errors=True)
    journal.with_name(journal.name + ".tmp").unlink(missing_ok=True)  # killed before the journal was whole


def _durable(path: Path, text: str) -> None:
    """``path`` holds ``text`` whole, on disk, or does not exist."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def diff_summary(files: dict[str, str], out: Path, names: Sequence[str], lines: int = 12) -> list[str]:
    """The first changed lines of each stale file, as a unified diff (committed -> regenerated)."""
    import difflib

    summary = []
    for name in names:
        committed = (out / name).read_text().splitlines() if (out / name).exists() else []
        diff = list(difflib.unified_diff(committed, files[name].splitlines(), f"committed/{name}",
                                         f"regenerated/{name}", n=0, lineterm=""))
        summary += [line[:200] for line in diff[:lines]] + ([f"... ({len(diff) - lines} more diff lines)"]
                                                             if len(diff) > lines else [])
    return summary


def stale(files: dict[str, str], out: Path) -> list[str]:
    """The generated files whose committed copy under ``out`` differs (or is missing)."""
    return [name for name, text in files.items()
            if not (out / name).exists() or (out / name).read_text() != text]
