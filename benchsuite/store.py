"""The results store: an embedded SQLite file, one row per cell, each written in its own transaction.

A sweep killed at any point (Ctrl-C, kill -9) loses nothing already committed; a rerun of the
same command asks `done_keys` and runs only what is missing. The sweep's parent process is the
only writer.
"""

from __future__ import annotations

import json
import os
import sqlite3
from pathlib import Path

from .errors import StoreError
from .results import dumps, validate

DEFAULT_STORE = Path(".benchsuite") / "results.sqlite"
STORE_VARIABLE = "BENCHSUITE_STORE"
SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (name TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runs (
    key TEXT PRIMARY KEY, task TEXT NOT NULL, protocol TEXT NOT NULL, algorithm TEXT NOT NULL,
    budget TEXT NOT NULL, seed INTEGER NOT NULL, status TEXT NOT NULL, started_at TEXT NOT NULL,
    record TEXT NOT NULL);
"""
SCHEMA_VERSION = "1"
FILTERABLE = {"task", "protocol", "algorithm", "budget", "status"}


def default_path() -> Path:
    return Path(os.environ.get(STORE_VARIABLE) or DEFAULT_STORE)


class Store:
    def __init__(self, path: str | os.PathLike | None = None):
        """The SQLite file at ``path``; rollout pictures go to ``media_dir``, ``<stem>-media/`` beside it."""
        self.path = Path(path) if path else default_path()
        self.media_dir = self.path.with_name(f"{self.path.stem}-media")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.conn = sqlite3.connect(self.path, timeout=30)
            self.conn.execute("PRAGMA journal_mode=WAL")
            with self.conn:
                self.conn.executescript(SCHEMA)
                self.conn.execute("INSERT OR IGNORE INTO meta VALUES ('schema_version', ?)", (SCHEMA_VERSION,))
            found = self.conn.execute("SELECT value FROM meta WHERE name='schema_version'").fetchone()[0]
        except (OSError, sqlite3.Error) as exc:
            raise StoreError(f"cannot open results store {self.path}: {exc}; pass --store PATH to use another") from None
        if found != SCHEMA_VERSION:
            raise StoreError(f"store {self.path} has schema {found}, this benchsuite writes {SCHEMA_VERSION}; "
                             "use a new --store")

    def put(self, record: dict) -> None:
        record = validate(record, f"run {record.get('key')!r}")
        row = (record["key"], record["task"], record["protocol"], record["algorithm"], record["budget"],
               record["seed"], record["status"], record["provenance"]["started_at"], dumps(record))
        try:
            with self.conn:
                self.conn.execute("INSERT OR REPLACE INTO runs VALUES (?,?,?,?,?,?,?,?,?)", row)
        except sqlite3.Error as exc:
            raise StoreError(f"cannot write to results store {self.path}: {exc}") from None

    def done_keys(self) -> set[str]:
        return {k for (k,) in self.conn.execute("SELECT key FROM runs WHERE status='ok'")}

    def runs(self, **filters: str | None) -> list[dict]:
        """Records in key order, filtered by equality on task, protocol, algorithm, budget or status."""
        unknown = set(filters) - FILTERABLE
        if unknown:
            raise StoreError(f"cannot filter runs by {sorted(unknown)}; filter by {sorted(FILTERABLE)}")
        where = [(f"{col} = ?", val) for col, val in filters.items() if val is not None]
        sql = "SELECT record FROM runs" + (" WHERE " + " AND ".join(w for w, _ in where) if where else "")
        rows = self.conn.execute(sql + " ORDER BY key", [v for _, v in where])
        return [json.loads(r) for (r,) in rows]

    def get(self, key: str) -> dict | None:
        row = self.conn.execute("SELECT record FROM runs WHERE key = ?", (key,)).fetchone()
        return json.loads(row[0]) if row else None

    def close(self) -> None:
        self.conn.close()
