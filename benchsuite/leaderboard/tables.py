"""The leaderboard as data: `leaderboard.csv` and `leaderboard.json`, with the JSON's schema.

A row per leaderboard row with every statistic and its provenance; `leaderboard.schema.json` describes
the JSON."""

from __future__ import annotations

import csv
import dataclasses
import io
import json
from collections.abc import Sequence

from pydantic import TypeAdapter

from .rows import Row, number

FORMULA_START = ("=", "+", "-", "@", "\uff1d", "\uff0b", "\uff0d", "\uff20")  # and their full-width forms


def csv_text(text: str) -> str:
    """A text cell a spreadsheet will not run (OWASP's advice): one that starts with =, +, -, @ (or a full-width
    one), after any leading whitespace, or with a tab, CR or newline, gets a leading quote."""
    text = str(text)
    return "'" + text if text.lstrip().startswith(FORMULA_START) or text[:1] in ("\t", "\r", "\n") else text


def render_csv(rows: Sequence[Row]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["task", "protocol", "regime", "budget", "algorithm", "name", "fingerprint", "interface",
                     "metric", "higher_is_better", "seeds",
                     "mean", "sd", "episodes_per_seed", "train_steps", "published", "source", "shown",
                     "iqm", "iqm_low", "iqm_high", "mean_low", "mean_high", "median", "contexts"])
    for r in rows:
        text = [csv_text(x) for x in (r.task, r.protocol, r.regime, r.budget, r.algorithm, r.name, r.fingerprint,
                                        r.interface, r.metric)]
        writer.writerow([*text, r.higher_is_better, r.seeds, number(r.mean, ".4f"), number(r.sd, ".4f"),
                         r.episodes_per_seed or "", "" if r.train_steps is None else r.train_steps, r.published,
                         csv_text(r.source),
                         csv_text("; ".join(f"{m}={number(mean, '.4f')}" + (f"±{number(sd, '.4f')}" if sd is not None else "")
                                            for m, mean, sd in r.shown)),
                         *(number(getattr(r.iqm, f, None), ".4f") for f in ("point", "low", "high")),
                         *(number(getattr(r.mean_ci, f, None), ".4f") for f in ("low", "high")),
                         number(r.median, ".4f"), r.contexts or ""])
    return buffer.getvalue()


def row_dicts(rows: Sequence[Row]) -> list[dict]:
    return [dataclasses.asdict(r) for r in rows]


def render_json(rows: Sequence[Row]) -> str:
    return json.dumps(row_dicts(rows), indent=1, sort_keys=True, allow_nan=False) + "\n"


def json_schema() -> str:
    return json.dumps(TypeAdapter(list[Row]).json_schema(), indent=2, sort_keys=True) + "\n"
