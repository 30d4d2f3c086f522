"""The SQLite store and the JSON-lines results it exports."""

import json

import jsonschema
import pytest

from benchsuite import results, runner
from benchsuite.errors import RecordError, StoreError
from benchsuite.store import Store
from helpers import ROOT


@pytest.fixture(scope="module")
def record():
    from benchsuite import plugins

    plugins.reset()
    return runner.run_cell(runner.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0))


def test_put_get_and_done_keys(store_path, record):
    store = Store(store_path)
    store.put(record)
    failed = {**record, "key": record["key"] + "x", "status": "failed", "error": "boom"}
    store.put(failed)
    assert store.get(record["key"]) == results.validate(record)
    assert store.done_keys() == {record["key"]}
    assert [r["key"] for r in store.runs(status="failed")] == [failed["key"]]


def test_reopening_keeps_what_was_committed(store_path, record):
    Store(store_path).put(record)
    assert Store(store_path).done_keys() == {record["key"]}


def test_a_record_that_violates_the_schema_is_rejected_and_not_written(store_path, record):
    store = Store(store_path)
    with pytest.raises(RecordError, match="seed"):
        store.put({**record, "seed": -1})
    assert store.runs() == []


def test_an_unopenable_store_is_a_clear_error(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(StoreError, match="cannot open results store"):
        Store(tmp_path / "file" / "store.sqlite")


def test_jsonl_round_trip_and_line_numbers_on_bad_records(tmp_path, record):
    path = tmp_path / "r.jsonl"
    results.write_jsonl(path, [record])
    assert results.read_jsonl(path) == [results.validate(record)]
    path.write_text(path.read_text() + '{"key": "half"}\n')
    with pytest.raises(RecordError, match=r"r.jsonl:2: invalid run record"):
        results.read_jsonl(path)
    path.write_text("not json\n")
    with pytest.raises(RecordError, match=r"r.jsonl:1: not JSON"):
        results.read_jsonl(path)


def test_committed_schema_is_current_and_validates_committed_results():
    schema = json.loads((ROOT / "leaderboard" / "schema.json").read_text())
    assert schema == results.schema(), "run `benchsuite leaderboard` to regenerate leaderboard/schema.json"
    for path in (ROOT / "leaderboard" / "results").glob("*.jsonl"):
        for line in path.read_text().splitlines():
            jsonschema.validate(json.loads(line), schema)
