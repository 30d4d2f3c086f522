"""Reading an SQLite results store with the standard library: what a dry run needs, without importing SQLAlchemy.

`store.Store` is the store (SQLAlchemy, SQLite or PostgreSQL, migrations, writes); this module holds what
both read: where the default store is, the schema revision this code writes, and how a stored record is
checked. `peek` reads an SQLite store's successful runs and writes nothing.
"""

from __future__ import annotations

import math
import os
import sqlite3
from contextlib import closing
from pathlib import Path

from .errors import RecordError, StoreError
from .results import parse_line, validate

DEFAULT_STORE = Path(".benchsuite") / "results.sqlite"
STORE_VARIABLE = "BENCHSUITE_STORE"
LOCK_TIMEOUT_VARIABLE = "BENCHSUITE_STORE_TIMEOUT"  # seconds a write waits for another writer's lock
HEAD = "0002"  # the schema revision this code writes: migrations/'s head (tests/test_store.py checks they agree)


def default_location() -> str:
    return os.environ.get(STORE_VARIABLE) or str(DEFAULT_STORE)


def lock_timeout() -> float:
    text = os.environ.get(LOCK_TIMEOUT_VARIABLE, "30")
    try:
        timeout = float(text)
    except ValueError:
        timeout = math.nan
    if not (math.isfinite(timeout) and timeout >= 0):
        raise StoreError(f"{LOCK_TIMEOUT_VARIABLE}={text!r} must be seconds, a finite number >= 0 (e.g. 30)")
    return timeout


def loaded(location: str, key: str, text: str) -> dict:
    """A stored record, checked as an imported one is: a store may be a file someone handed over, or a
    shared database others write to."""
    where = f"results store {location}: run {key!r}"
    fix = "the store holds a record benchsuite did not write: restore it from a backup, or pass --store to use another"
    try:
        return validate(parse_line(text.encode("utf-8", "surrogatepass"), where, fix), where)
    except RecordError as exc:
        raise StoreError(str(exc) if str(exc).endswith(fix) else f"{exc}; {fix}") from None


def peek(location: str | os.PathLike | None = None) -> tuple[str, list[dict]] | None:
    """(how to show the store, its runs recorded ok) for an SQLite store, read with the standard library and
    nothing written: a dry run plans in under a second without importing SQLAlchemy, and a store it
    names that does not exist yet stays uncreated. None where `Store` must open it: a server, or a file
    it cannot read as this code's schema (`Store` then says what is wrong and what to do)."""
    location = str(location) if location is not None else default_location()
    database = location.removeprefix("sqlite:///") if location.startswith("sqlite:///") else location
    if not database.strip() or database == ":memory:" or "://" in database or "?" in database:
        return None
    path, timeout = Path(database), lock_timeout()
    if not path.exists():
        return str(path), []
    try:
        with closing(sqlite3.connect(f"{path.resolve().as_uri()}?mode=ro", uri=True, timeout=timeout)) as conn:
            if conn.execute("SELECT version_num FROM alembic_version").fetchall() != [(HEAD,)]:
                return None
            rows = conn.execute("SELECT key, record FROM runs WHERE status = 'ok' ORDER BY key").fetchall()
    except sqlite3.Error:
        return None
    return str(path), [loaded(str(path), key, text) for key, text in rows]
