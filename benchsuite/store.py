"""The results store: one row per cell in an SQL database, each written in its own transaction.

`--store` takes a file path or an SQLAlchemy URL: an embedded SQLite file (the default) or a
PostgreSQL database that a team shares (`postgresql://user@host/db`). A sweep killed at any point
loses nothing already committed; a rerun of the same command asks `done_keys` and runs only what
is missing. Two sweeps writing to one database never duplicate a cell: the key is unique, and a
cell recorded ok is final (a later write of it is skipped; a failed one may be replaced). Readers
see whole records only. The schema is versioned by Alembic (`benchsuite/migrations/`).
"""

from __future__ import annotations

import functools
import os
from contextlib import contextmanager
from pathlib import Path

import sqlalchemy as sa
from sqlalchemy.pool import NullPool

from .errors import StoreError
from .results import dumps, identity, unfingerprinted, validate
from .store_reader import HEAD, STORE_VARIABLE, default_location, loaded, lock_timeout

SCHEMA_LOCK = 0x62656E6368  # PostgreSQL advisory-lock key of schema changes ("bench")
MIGRATIONS = Path(__file__).with_name("migrations")
COLUMNS = ("task", "protocol", "algorithm", "budget", "seed", "status", "regime", "interface")
FILTERABLE = {"task", "protocol", "algorithm", "budget", "status", "regime", "interface"}
SCHEMES = {"sqlite": "sqlite", "postgresql": "postgresql+psycopg", "postgres": "postgresql+psycopg",
           "postgresql+psycopg": "postgresql+psycopg"}

runs_table = sa.Table(
    "runs", sa.MetaData(), sa.Column("key", sa.Text, primary_key=True),
    *(sa.Column(c, sa.Integer if c == "seed" else sa.Text, nullable=False) for c in COLUMNS),
    sa.Column("started_at", sa.Text, nullable=False), sa.Column("record", sa.Text, nullable=False))


def _url(location: str) -> tuple[sa.URL, str]:
    """(the URL to connect to, how to show it: without its password). A path is an SQLite file; a
    URL must name a scheme we support."""
    if not location.strip():
        raise StoreError("the store location is empty: pass --store PATH (an SQLite file) or a URL, or unset "
                         f"${STORE_VARIABLE}")
    if "://" not in location:
        if location == ":memory:":
            raise StoreError("an in-memory store (':memory:') keeps nothing: pass --store PATH (an SQLite file)")
        return sa.URL.create("sqlite", database=str(Path(location))), str(Path(location))
    scheme = location.split("://", 1)[0]
    if scheme not in SCHEMES:
        raise StoreError(f"unknown store URL scheme {scheme!r} in {location!r}: use a file path, "
                         "sqlite:///PATH or postgresql://USER@HOST/DB")
    try:
        url = sa.make_url(location)
    except (sa.exc.ArgumentError, ValueError) as exc:  # ValueError: a port that is not a number
        raise StoreError(f"malformed store URL {location!r} ({exc}): use sqlite:///PATH or "
                         "postgresql://USER@HOST/DB") from None
    if not (url.database or "").strip("/"):
        shown = url.render_as_string(hide_password=True)
        raise StoreError(f"store URL {shown!r} names no database" + (" file: use sqlite:///PATH or a file path"
                         if scheme == "sqlite" else ": use postgresql://USER@HOST/DB"))
    if scheme == "sqlite" and url.database == ":memory:":
        raise StoreError("an in-memory store (sqlite:///:memory:) keeps nothing: pass --store PATH (an SQLite file)")
    shown = url.database if scheme == "sqlite" else url.render_as_string(hide_password=True)
    return url.set(drivername=SCHEMES[scheme]), shown


def _first_line(exc: BaseException) -> str:
    inner = getattr(exc, "orig", None) or exc
    return (str(inner).strip().splitlines() or [type(inner).__name__])[0]


def _engine(url: sa.URL) -> sa.Engine:
    """No pooled connection: forked workers inherit none, and nothing is held open between writes."""
    if url.drivername != "sqlite":
        try:
            return sa.create_engine(url, poolclass=NullPool)
        except ModuleNotFoundError:
            raise StoreError("a PostgreSQL store needs psycopg: pip install 'benchsuite[postgres]'") from None
    path = Path(url.database)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise StoreError(f"cannot open results store {path}: {exc}; pass --store PATH to use another") from None
    timeout = lock_timeout()
    engine = sa.create_engine(url, poolclass=NullPool, connect_args={"timeout": timeout})
    sa.event.listen(engine, "connect", _sqlite_connected)
    # SQLAlchemy's recipe for pysqlite: emit BEGIN ourselves, so that DDL too is transactional (two
    # processes creating one new store: one wins whole, the other sees the finished schema)
    sa.event.listen(engine, "begin", lambda conn: conn.exec_driver_sql(conn.get_execution_options().get("begin",
                                                                                                       "BEGIN")))
    return engine


def _sqlite_connected(dbapi_connection, _record) -> None:
    dbapi_connection.isolation_level = None  # pysqlite's own transaction handling off: see "begin" above
    dbapi_connection.execute("PRAGMA journal_mode=WAL")


def _alembic(conn):
    from alembic.config import Config

    config = Config()
    config.set_main_option("script_location", str(MIGRATIONS))
    config.attributes["connection"] = conn
    return config


LEGACY = "0001"  # the revision of a store benchsuite 0.1.0 wrote, before migrations existed (a `meta` table)


@functools.cache
def _known() -> tuple[str, frozenset[str]]:
    """(migrations/'s head revision, every revision it knows), read from migrations/ once."""
    from alembic.script import ScriptDirectory

    script = ScriptDirectory(str(MIGRATIONS))
    return script.get_current_head(), frozenset(s.revision for s in script.walk_revisions())


def _revisions(conn) -> tuple[str | None, str]:
    """(the database's revision, the code's head), read without alembic: it takes longer to import than
    a dry run takes to plan."""
    tables = set(sa.inspect(conn).get_table_names())
    if "alembic_version" in tables:
        current = conn.execute(sa.text("SELECT version_num FROM alembic_version")).scalar()
    else:
        current = LEGACY if {"runs", "meta"} <= tables else None
    return current, HEAD


class Store:
    def __init__(self, location: str | os.PathLike | None = None, *, check_schema: bool = True, create: bool = True):
        """The database at ``location`` (a path or a URL; default $BENCHSUITE_STORE or
        .benchsuite/results.sqlite). Rollout pictures go to ``media_dir``: ``<stem>-media/``
        beside an SQLite file, ``.benchsuite/<database>-media/`` for a server; training checkpoints
        (`evaluate --checkpoint-every`) to ``checkpoint_dir``, ``<stem>-checkpoints/`` likewise, and the runs' final
        policies (`artifacts`) to ``policy_dir``, ``<stem>-policies/``.
        ``create=False``: an SQLite file that does not exist is an error (commands that only read)."""
        url, self.location = _url(str(location) if location is not None else default_location())
        if not create and url.drivername == "sqlite" and not Path(url.database).exists():
            raise StoreError(f"no results store at {self.location}: check the path (the --store a sweep wrote to)")
        beside = (Path(url.database).with_name(Path(url.database).stem) if url.drivername == "sqlite"
                  else Path(".benchsuite") / url.database)
        self.media_dir, self.checkpoint_dir, self.policy_dir = (beside.with_name(f"{beside.name}-{kind}")
                                                                for kind in ("media", "checkpoints", "policies"))
        self.engine = _engine(url)
        if check_schema:
            with self._guard("open"):
                self._check_schema()

    @contextmanager
    def _guard(self, doing: str):
        """Database errors as one-line `StoreError`s that say what to do; a failed write rolls back whole."""
        try:
            yield
        except sa.exc.SQLAlchemyError as exc:
            why = _first_line(exc)
            if "locked" in why:
                fix = "another process holds it; wait for it to finish, or pass --store to use another"
            elif "not a database" in why or "malformed" in why:
                fix = "the file is corrupt or truncated; restore it from a backup, or pass --store to use another"
            elif "full" in why or "I/O" in why:
                fix = "free disk space and rerun the same command: what was recorded before is kept"
            elif doing == "open":
                fix = "check the path or the server, or pass --store to use another"
            else:
                fix = "nothing was written"
            raise StoreError(f"cannot {doing} results store {self.location}: {why}; {fix}") from None

    def _check_schema(self) -> None:
        with self.engine.begin() as conn:
            if _revisions(conn)[0] == HEAD:
                return  # the usual case: read only
        with self._schema_lock() as conn:  # look again, alone: two processes may be creating one new store
            current, head = _revisions(conn)
            if current == head:
                return
            if current is None:
                if sa.inspect(conn).get_table_names():
                    raise StoreError(f"{self.location} holds tables but is not a benchsuite results store; "
                                     "pass --store to use another")
                from alembic import command

                return command.upgrade(_alembic(conn), "head")  # a new, empty database
            known = current in _known()[1]
            raise StoreError(
                f"results store {self.location} has schema revision {current}, this benchsuite needs {head}: "
                + (f"run `benchsuite store upgrade --store {self.location}`" if known else
                   "it was written by a newer benchsuite; upgrade benchsuite, or pass --store to use another"))

    @contextmanager
    def _schema_lock(self):
        """A transaction that no other process's schema check or migration runs beside."""
        if self.engine.dialect.name == "sqlite":
            with self.engine.connect().execution_options(begin="BEGIN IMMEDIATE") as conn, conn.begin():
                yield conn  # SQLite's write lock, taken at BEGIN
        else:
            with self.engine.begin() as conn:
                conn.execute(sa.text("SELECT pg_advisory_xact_lock(:key)"), {"key": SCHEMA_LOCK})
                yield conn

    def upgrade(self) -> tuple[str | None, str]:
        """Migrate the database to this code's schema (open it with ``check_schema=False``);
        returns the (old, new) revisions."""
        from alembic import command

        with self._guard("upgrade"), self._schema_lock() as conn:
            current, head = _revisions(conn)
            config = _alembic(conn)
            if current == LEGACY and not sa.inspect(conn).has_table("alembic_version"):
                command.stamp(config, LEGACY)
            command.upgrade(config, "head")
        return current, head

    # -- records ------------------------------------------------------------------------------
    def put(self, record: dict) -> bool:
        """Write ``record``; False if its cell was already recorded ok (then nothing changes)."""
        record = validate(record, f"run {record.get('key')!r}")
        row = {"key": record["key"], **{c: record.get(c, "") for c in COLUMNS},
               "started_at": record["provenance"]["started_at"], "record": dumps(record)}
        dialect = sa.dialects.postgresql if self.engine.dialect.name == "postgresql" else sa.dialects.sqlite
        insert = dialect.insert(runs_table).values(row)
        statement = insert.on_conflict_do_update(
            index_elements=["key"], set_={c: insert.excluded[c] for c in row if c != "key"},
            where=runs_table.c.status != "ok").returning(runs_table.c.key)
        with self._guard("write to"), self.engine.begin() as conn:
            return conn.execute(statement).first() is not None

    def done_keys(self) -> set[str]:
        """The `results.identity` (key with fingerprint) of every run recorded ok."""
        return {identity(r) for r in self.runs(status="ok")}

    def runs(self, **filters: str | None) -> list[dict]:
        """Records in key order, filtered by equality on the FILTERABLE columns."""
        unknown = set(filters) - FILTERABLE
        if unknown:
            raise StoreError(f"cannot filter runs by {sorted(unknown)}; filter by {sorted(FILTERABLE)}")
        query = sa.select(runs_table.c.key, runs_table.c.record).order_by(runs_table.c.key).where(
            *(runs_table.c[col] == val for col, val in filters.items() if val is not None))
        with self._guard("read"), self.engine.connect() as conn:
            rows = conn.execute(query).all()
        return [loaded(self.location, key, text) for key, text in rows]

    def get(self, key: str) -> dict | None:
        """The run of ``key``; a key typed without its fingerprint finds the one run it can mean."""
        query = sa.select(runs_table.c.record).where(runs_table.c.key == key)
        with self._guard("read"), self.engine.connect() as conn:
            text = conn.execute(query).scalar()
        if text:
            return loaded(self.location, key, text)
        head, _, seed = key.rpartition("/")  # the same key with any fingerprint: head/<8 hex digits>/seed
        pattern = f"{_literal(head)}/%/{_literal(seed)}"
        query = sa.select(runs_table.c.key, runs_table.c.record).where(runs_table.c.key.like(pattern, escape="\\"))
        with self._guard("read"), self.engine.connect() as conn:
            rows = conn.execute(query).all()
        matches = [loaded(self.location, k, text) for k, text in rows if unfingerprinted(k) == key]
        if len(matches) > 1:
            raise StoreError(f"{key!r} matches {len(matches)} runs of different configurations: "
                             f"{', '.join(r['key'] for r in matches)}; pass one of those keys")
        return matches[0] if matches else None

    def close(self) -> None:
        self.engine.dispose()


def _literal(text: str) -> str:
    """``text`` matched as itself in a LIKE pattern (names hold '_')."""
    return "".join("\\" + c if c in "%_\\" else c for c in text)
