"""The bad-input catalogue (`tests/data/bad_inputs.yml`): each case prints one error line naming the
problem (with the fix or the candidates), exits 2, and leaves the store as it was. A new case is one
entry in the data file; `docs/errors.md` lists them all."""

import json
import math
import shutil
import sqlite3
from pathlib import Path

import pytest
import yaml
from helpers import ROOT, run_cli

from benchsuite import planning, results
from benchsuite.cell import run_cell
from benchsuite.store import Store
from test_store import LEGACY_SCHEMA

CASES = yaml.safe_load((Path(__file__).parent / "data" / "bad_inputs.yml").read_text())
DOC = ROOT / "docs" / "errors.md"


def render_doc() -> str:
    lines = ["# Bad input and what benchsuite says", "",
             f"Generated from `tests/data/bad_inputs.yml` ({len(CASES)} cases; `tests/test_bad_inputs.py` runs "
             "each and checks that it prints one error line, exits 2 and leaves the store unchanged).", "",
             "| input | command | the error says |", "|---|---|---|"]
    for case in CASES:
        command = " ".join(a if " " not in a else f'"{a}"' for a in case["args"]).replace("|", "\\|")
        lines.append(f"| {case['why']} | `benchsuite {command}` | {case['error'].replace('|', chr(92) + '|')} |")
    return "\n".join(lines) + "\n"


def _reconfigured(record: dict, **changes) -> dict:
    """``record`` with ``changes``, and the fingerprint and key they give: wrong only in what was changed."""
    r = {**record, **changes}
    r["fingerprint"] = results.fingerprint(r["hyperparameters"], r["train_steps"], r["provenance"]["algorithm_plugin"])
    r["key"] = f"{r['task']}/{r['protocol']}/{r['algorithm']}/{r['budget']}/{r['fingerprint']}/seed{r['seed']}"
    return r


def hostile_files(record: dict) -> dict[str, bytes]:
    """{name: the one line of a hostile results file}: each wrong in one way, none of them a run benchsuite
    wrote. They answer for seed 7, which the store does not hold: accepted, one would change it."""
    r = _reconfigured(record, seed=7)
    text = json.dumps(r)
    nested = {"a": 1}
    for _ in range(100):
        nested = {"a": nested}
    lines = {
        "nan": {**r, "metrics": {**r["metrics"], "return": math.nan}},
        "infinity": {**r, "metrics": {**r["metrics"], "return": math.inf}},
        "no-primary": {**r, "metrics": {"episode_length": 200.0}},
        "key-seed": {**r, "seed": 8},
        "key-algorithm": {**r, "key": r["key"].replace("/lqr/", "/random/")},
        "duplicate-key": text[:-1] + ', "seed": 8}',
        "duplicate-metric": text.replace('"metrics": {"return": ', '"metrics": {"return": 1000000000.0, "return": '),
        "deep": "[" * 100_000 + "]" * 100_000,
        "deep-hyperparameters": _reconfigured(r, hyperparameters=nested),
        "oversized": {**r, "error": "x" * (33 * 2**20)},
        "path-task": {**r, "task": "../../x"},
        "path-budget": {**r, "budget": "../../x"},
        "path-media": {**r, "media": {"rollout": "../../../etc/passwd"}},
        "mathtext": {**r, "protocol": "$\\macro$"},
        "bom": "\ufeff" + text,
        "list": [r],
        "newer-schema": {**r, "schema_version": 2},
        "extra-field": {**r, "score_override": 1e9},
        "nan-episode": {**r, "episodes": [{**r["episodes"][0], "ret": math.nan}]},
        "digits": text.replace('"train_steps": 0', '"train_steps": ' + "9" * 5000),
    }
    out = {name: (line if isinstance(line, str) else json.dumps(line)).encode() for name, line in lines.items()}
    out["latin1"] = text.replace('"algorithm": "lqr"', '"algorithm": "lqr\xe9"').encode("latin-1")  # not UTF-8
    assert "metrics" in text and all(line != text.encode() for line in out.values())
    return out


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("bad")
    record = run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0))
    Store(tmp / "store.sqlite").put(record)
    (tmp / "bad.jsonl").write_text(json.dumps(record) + "\n{not json\n")
    (tmp / "record.jsonl").write_text(json.dumps({**record, "seed": -1}) + "\n")
    (tmp / "edited").mkdir()  # a run whose hyper-parameters were changed under its fingerprint
    (tmp / "edited" / "noisy-cartpole-v0.jsonl").write_text(json.dumps({**record, "hyperparameters": {"q": 1}}) + "\n")
    (tmp / "not-a-store.sqlite").write_text("seeds: [1, 2\n")
    with sqlite3.connect(tmp / "legacy.sqlite") as conn:
        conn.executescript(LEGACY_SCHEMA)
    hostile = tmp / "hostile"  # NAME.jsonl, and a results folder NAME/ holding it as noisy-cartpole-v0.jsonl
    for name, line in hostile_files(record).items():
        (hostile / name).mkdir(parents=True)
        (hostile / f"{name}.jsonl").write_bytes(line + b"\n")
        (hostile / name / "noisy-cartpole-v0.jsonl").write_bytes(line + b"\n")
    for name, text in (("nan", json.dumps({**record, "metrics": {"return": math.nan}})), ("not-json", "{not json"),
                       ("path-task", json.dumps({**record, "task": "../../x"}))):  # written past the store's checks
        shutil.copyfile(tmp / "store.sqlite", hostile / f"{name}.sqlite")
        with sqlite3.connect(hostile / f"{name}.sqlite") as conn:
            conn.execute("UPDATE runs SET record = ?", (text,))
    return {"store": str(tmp / "store.sqlite"), "tmp": str(tmp), "bad_json": str(tmp / "bad.jsonl"),
            "bad_record": str(tmp / "record.jsonl"), "bad_yaml": str(tmp / "not-a-store.sqlite"),
            "legacy": str(tmp / "legacy.sqlite"), "edited": str(tmp / "edited"),
            "bad_plugins": str(Path(__file__).parent / "data" / "bad_plugins"), "hostile": str(hostile)}


def _contents(path: str) -> list:
    return [(r["key"], r["status"], r["metrics"]) for r in Store(path).runs()]


def test_the_catalogue_has_at_least_30_cases_and_the_doc_is_current():
    assert len(CASES) >= 30
    assert DOC.read_text() == render_doc(), "regenerate: python tests/test_bad_inputs.py > docs/errors.md"


@pytest.mark.parametrize("case", CASES, ids=[c["why"] for c in CASES])
def test_bad_input_gives_one_error_line_exit_2_and_an_unchanged_store(case, files):
    before = _contents(files["store"])
    env = {k: v.format(**files) for k, v in case.get("env", {}).items()}
    result = run_cli(*[a.format(**files) for a in case["args"]], env=env, timeout=120)
    errors = [line for line in result.stderr.splitlines() if line.startswith("error:")]
    assert result.returncode == 2, (result.returncode, result.stderr[-2000:])
    assert len(errors) == 1 and case["error"] in errors[0], result.stderr[-2000:]
    if "skipped" in case:  # an incompatible pairing: the skipped line gives the reason, the error the consequence
        assert any(case["skipped"] in line for line in result.stderr.splitlines() if line.startswith("skipped")), \
            result.stderr[-2000:]
    if "warning" in case:  # a disabled plugin: the warning names the problem, the error the consequence
        assert any(case["warning"] in line for line in result.stderr.splitlines() if line.startswith("warning:"))
    assert "Traceback" not in result.stderr
    assert _contents(files["store"]) == before


if __name__ == "__main__":
    print(render_doc(), end="")
