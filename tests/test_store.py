"""The results store on both backends (an SQLite file, a PostgreSQL server these tests start and
stop), its schema migrations, concurrent writers, and the SQLite file's failure modes: corrupt,
truncated, full disk, locked by another process. Each fails with a clear message and loses
nothing already committed."""

import resource
import signal
import sqlite3
import subprocess
import sys
import time

import pytest
import sqlalchemy as sa
from helpers import BIN, run_cli
from postgres import INSTALL, Server, binaries

from benchsuite import planning, results
from benchsuite.cell import run_cell
from benchsuite.errors import RecordError, StoreError
from benchsuite.store import Store

pytestmark = pytest.mark.xdist_group("store")  # one worker, one server


@pytest.fixture(scope="module")
def record():
    from benchsuite import plugins

    plugins.reset()
    return run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0))


@pytest.fixture(scope="module")
def server():
    if binaries() is None:
        pytest.skip(INSTALL)
    server = Server()
    yield server
    server.stop()


@pytest.fixture(params=["sqlite", "postgresql"])
def location(request, tmp_path):
    if request.param == "sqlite":
        return str(tmp_path / "store.sqlite")
    return request.getfixturevalue("server").new_database()


def _variant(record: dict, key: str, **changes) -> dict:
    return {**record, "key": key, **changes}


def _seeded(record: dict, seed: int) -> dict:
    """``record`` as a run of another seed, keyed as its fields give it (`import` checks that)."""
    return _variant(record, record["key"].replace("/seed0", f"/seed{seed}"), seed=seed)


def _jsonl(path, records) -> str:
    results.write_jsonl(path, records)
    return str(path)


# -- both backends ----------------------------------------------------------------------------
def test_put_get_and_done_keys(location, record):
    store = Store(location)
    failed = _variant(record, record["key"] + "x", status="failed", error="boom")
    assert store.put(record) and store.put(failed)
    assert store.get(record["key"]) == results.validate(record)
    assert store.get("nothing/here") is None
    assert store.done_keys() == {record["key"]}
    assert [r["key"] for r in store.runs(status="failed")] == [failed["key"]]


def test_a_key_typed_without_its_fingerprint_finds_its_run(location, record):
    store = Store(location)
    store.put(record)
    short = results.unfingerprinted(record["key"])
    assert short != record["key"] and store.get(short) == results.validate(record)
    assert store.get(short.replace("/seed0", "/seed1")) is None and store.get(short.replace("lqr", "lq_")) is None


def test_reopening_keeps_what_was_committed(location, record):
    Store(location).put(record)
    assert Store(location).done_keys() == {record["key"]}


def test_a_record_that_violates_the_schema_is_rejected_and_not_written(location, record):
    store = Store(location)
    with pytest.raises(RecordError, match="seed"):
        store.put({**record, "seed": -1})
    assert store.runs() == []


def test_a_cell_recorded_ok_is_final_and_a_failed_one_is_replaced(location, record):
    store = Store(location)
    key = record["key"]
    assert store.put(_variant(record, key, status="failed", error="first try"))
    assert store.put(record)  # the resumed sweep's ok replaces the failure
    assert not store.put(_variant(record, key, metrics={"return": -1.0, "episode_length": 1.0}))
    assert not store.put(_variant(record, key, status="failed", error="a second sweep"))
    assert store.get(key) == results.validate(record)


def test_runs_filter_on_every_column_in_the_database(location, record):
    store = Store(location)
    store.put(record)
    store.put(_variant(record, record["key"] + "+privileged", regime="privileged"))
    assert [r["key"] for r in store.runs(regime="privileged")] == [record["key"] + "+privileged"]
    assert len(store.runs(interface=record["interface"], task=record["task"])) == 2
    with pytest.raises(StoreError, match="cannot filter runs by"):
        store.runs(colour="red")


@pytest.mark.slow
def test_two_sweeps_writing_at_once_never_duplicate_a_cell_and_readers_see_whole_records(location, record, tmp_path):
    records = [_seeded(record, i) for i in range(150)]
    batch = _jsonl(tmp_path / "batch.jsonl", records)
    Store(location)  # create the schema once, before the race
    writers = [subprocess.Popen([str(BIN / "benchsuite"), "import", batch, "--store", location],
                                stderr=subprocess.PIPE, text=True) for _ in range(2)]
    seen = 0
    while any(w.poll() is None for w in writers):
        for r in Store(location).runs():
            results.validate(r)  # never a half-written record
            seen += 1
    outputs = [w.communicate()[1] for w in writers]
    assert [w.returncode for w in writers] == [0, 0], outputs
    written = [int(out.split(" run(s)")[0].split()[-1]) for out in outputs]
    assert sum(written) == len(records), outputs  # each cell written by exactly one of the two
    assert sorted(r["key"] for r in Store(location).runs()) == sorted(r["key"] for r in records)
    assert seen > 0


def _open(location: str, answers) -> None:
    try:
        Store(location).done_keys()
        answers.put("ok")
    except Exception as exc:
        answers.put(repr(exc))


def test_processes_opening_one_new_store_at_once_all_succeed(location):
    import multiprocessing

    mp = multiprocessing.get_context("fork")
    answers = mp.Queue()
    openers = [mp.Process(target=_open, args=(location, answers)) for _ in range(4)]
    for p in openers:
        p.start()
    for p in openers:
        p.join(timeout=120)
    assert [answers.get(timeout=5) for _ in openers] == ["ok"] * 4


def test_a_database_written_by_a_newer_benchsuite_is_a_clear_error(location, record):
    store = Store(location)
    store.put(record)
    with store.engine.begin() as conn:
        conn.execute(sa.text("UPDATE alembic_version SET version_num = '0999'"))
    with pytest.raises(StoreError, match="has schema revision 0999, this benchsuite needs 0002: it was written by a "
                                         "newer"):
        Store(location)


def test_a_database_of_other_tables_is_refused_untouched(location):
    engine = sa.create_engine(Store(location, check_schema=False).engine.url)
    with engine.begin() as conn:
        conn.execute(sa.text("CREATE TABLE invoices (id INTEGER PRIMARY KEY)"))
    with pytest.raises(StoreError, match="not a benchsuite results store"):
        Store(location)
    assert sa.inspect(engine).get_table_names() == ["invoices"]
    engine.dispose()


def test_a_server_that_is_not_there_is_a_clear_error():
    with pytest.raises(StoreError, match=r"cannot open results store postgresql://nobody:\*\*\*@127.0.0.1:1/runs: .*"
                                         "check the path or the server"):
        Store("postgresql://nobody:secret@127.0.0.1:1/runs")  # the password is not shown


def test_unknown_and_malformed_urls_say_which_ones_work():
    with pytest.raises(StoreError, match="unknown store URL scheme 'mysql'.*postgresql://USER@HOST/DB"):
        Store("mysql://root@localhost/runs")


# -- SQLite: migrations and the file's failure modes --------------------------------------------
LEGACY_SCHEMA = """
CREATE TABLE meta (name TEXT PRIMARY KEY, value TEXT NOT NULL);
INSERT INTO meta VALUES ('schema_version', '1');
CREATE TABLE runs (key TEXT PRIMARY KEY, task TEXT NOT NULL, protocol TEXT NOT NULL, algorithm TEXT NOT NULL,
    budget TEXT NOT NULL, seed INTEGER NOT NULL, status TEXT NOT NULL, started_at TEXT NOT NULL, record TEXT NOT NULL);
"""


def test_the_schema_revision_the_code_writes_is_the_migrations_head():
    from benchsuite import store

    assert store.HEAD == store._known()[0]  # a new migration must move HEAD too


def test_a_store_from_before_migrations_asks_for_an_upgrade_and_keeps_its_records(store_path, record):
    conn = sqlite3.connect(store_path)
    conn.executescript(LEGACY_SCHEMA)
    conn.execute("INSERT INTO runs VALUES (?,?,?,?,?,?,?,?,?)",
                 (record["key"], record["task"], record["protocol"], record["algorithm"], record["budget"],
                  record["seed"], record["status"], "2026-01-01", results.dumps(record)))
    conn.commit()
    conn.close()
    listing = run_cli("runs", "--store", str(store_path))
    assert listing.returncode == 2
    fix = f"run `benchsuite store upgrade --store {store_path}`"
    assert f"has schema revision 0001, this benchsuite needs 0002: {fix}" in listing.stderr
    upgrade = run_cli("store", "upgrade", "--store", str(store_path))
    assert upgrade.returncode == 0 and "schema revision 0001 -> 0002" in upgrade.stderr
    store = Store(store_path)
    assert store.done_keys() == {record["key"]}
    assert [r["key"] for r in store.runs(regime=record["regime"])] == [record["key"]]  # the new column, filled


def test_an_unopenable_store_is_a_clear_error(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(StoreError, match="cannot open results store"):
        Store(tmp_path / "file" / "store.sqlite")


def test_a_file_that_is_not_a_database_is_a_clear_error_and_stays_as_it_was(store_path):
    store_path.write_text("seeds: [1, 2]\n" * 100)
    before = store_path.read_bytes()
    with pytest.raises(StoreError, match="file is not a database; the file is corrupt or truncated; restore"):
        Store(store_path)
    assert store_path.read_bytes() == before


def test_a_truncated_store_is_a_clear_error(store_path, record):
    store = Store(store_path)
    for i in range(40):
        store.put(_variant(record, f"{record['key']}/{i}"))
    with sqlite3.connect(store_path) as conn:
        conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")  # every page in the main file
    data = store_path.read_bytes()
    store_path.write_bytes(data[: len(data) // 2])
    with pytest.raises(StoreError, match="malformed; the file is corrupt or truncated"):
        Store(store_path).runs()


def _limit_file_size(limit: int):
    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # a write past the limit fails with EFBIG instead
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


def test_a_full_disk_fails_the_write_clearly_and_keeps_what_was_committed(store_path, record, tmp_path):
    store = Store(store_path)
    store.put(record)
    batch = _jsonl(tmp_path / "many.jsonl", [_seeded(record, i) for i in range(1, 301)])
    full = subprocess.run([str(BIN / "benchsuite"), "import", batch, "--store", str(store_path)], text=True,
                          capture_output=True, preexec_fn=_limit_file_size(256 * 1024), timeout=300)
    assert full.returncode == 2, full.stderr[-2000:]
    assert "free disk space and rerun the same command" in full.stderr and "Traceback" not in full.stderr
    kept = Store(store_path)
    assert record["key"] in kept.done_keys()
    for r in kept.runs():
        results.validate(r)  # whatever got in is whole


def test_a_store_locked_by_another_process_is_a_clear_error_and_loses_nothing(store_path, record, monkeypatch):
    Store(store_path).put(record)
    holder = subprocess.Popen([sys.executable, "-c", f"""
import sqlite3, sys, time
conn = sqlite3.connect({str(store_path)!r}, isolation_level=None)
conn.execute("BEGIN EXCLUSIVE")
print("locked", flush=True)
time.sleep(60)
"""], stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout.readline().strip() == "locked"
        monkeypatch.setenv("BENCHSUITE_STORE_TIMEOUT", "0.5")
        t0 = time.monotonic()
        with pytest.raises(StoreError, match="database is locked; another process holds it"):
            Store(store_path).put(_variant(record, record["key"] + "/2"))
        assert time.monotonic() - t0 < 30
    finally:
        holder.kill()
        holder.wait()
    assert Store(store_path).done_keys() == {record["key"]}
