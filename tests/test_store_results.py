"""The JSON-lines results the store exports and the schema they follow (the store: test_store.py)."""

import json

import jsonschema
import pytest

from benchsuite import planning, results
from benchsuite.cell import run_cell
from benchsuite.errors import RecordError
from helpers import ROOT


@pytest.fixture(scope="module")
def record():
    from benchsuite import plugins

    plugins.reset()
    return run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0))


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
