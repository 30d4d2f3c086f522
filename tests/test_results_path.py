"""The results path assumes hostile input: a results file or a plugin may carry markup, formulas or
paths. Records come back as validated JSON (nothing unpickled or evaluated), media names never
leave `media/`, and what a hostile record says is escaped on every page it reaches through import."""

import ast
import json
from pathlib import Path

import pytest
from helpers import ROOT, run_cli

from benchsuite import planning
from benchsuite.cell import run_cell

HOSTILE = "<script>alert(1)</script>|=cmd()"
FORMULA = "=HYPERLINK(\"http://evil\")"
SOURCES = [p for folder in ("benchsuite", "plugins", "tasks", "baselines") for p in (ROOT / folder).rglob("*.py")
           if "build" not in p.parts and ".egg-info" not in str(p)]


@pytest.fixture(scope="module")
def record():
    from benchsuite import plugins

    plugins.reset()
    return run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0))


def _write(path: Path, records) -> str:
    path.write_text("".join(json.dumps(r) + "\n" for r in records))
    return str(path)


@pytest.mark.parametrize("field", ["task", "protocol", "budget", "algorithm", "interface", "regime"])
@pytest.mark.parametrize("name", [HOSTILE, FORMULA, "../../x", "/etc/passwd", ".hidden", "a/b"])
def test_a_name_that_is_no_name_is_refused_at_import(record, tmp_path, store_path, field, name):
    """Output paths are built from these names (results/<task>.jsonl, plots/<task>-<budget>-...)."""
    result = run_cli("import", _write(tmp_path / "bad.jsonl", [{**record, field: name}]), "--store", str(store_path))
    assert result.returncode == 2 and f"at {field}: String should match pattern" in result.stderr
    assert not store_path.exists() or run_cli("runs", "--store", str(store_path)).stdout.count("seed0") == 0


def test_hostile_text_imported_into_a_store_is_escaped_on_every_page(record, tmp_path, store_path):
    """Free text of a record (its provenance) reaches the page: escaped there, and never into the tables."""
    hostile = [{**record, "key": record["key"].replace("/seed0", f"/seed{seed}"), "seed": seed,
                "provenance": {**record["provenance"], "task_plugin": HOSTILE, "hardware": {"cpu": FORMULA}}}
               for seed in range(3)]
    assert run_cli("import", _write(tmp_path / "hostile.jsonl", hostile), "--store", str(store_path)).returncode == 0
    (tmp_path / "none").mkdir()
    out = tmp_path / "board"
    built = run_cli("leaderboard", "--results", str(tmp_path / "none"), "--store", str(store_path), "--out", str(out))
    assert built.returncode == 0, built.stderr
    readme, page = (out / "README.md").read_text(), (out / "index.html").read_text()
    assert "<script>alert" not in readme and "<script>alert" not in page
    assert "\\u003cscript\\u003ealert(1)" in page  # the provenance, as JSON in the page, escaped
    assert not any("<script" in p.read_text() for p in (out / "plots").glob("*.svg"))


@pytest.mark.parametrize("name", ["../../escape.gif", "/etc/passwd", "sub/dir.gif", ".hidden.gif"])
def test_a_record_whose_media_name_is_a_path_is_refused_at_import(record, tmp_path, store_path, name):
    bad = _write(tmp_path / "bad.jsonl", [{**record, "media": {"rollout": name}}])
    result = run_cli("import", bad, "--store", str(store_path))
    assert result.returncode == 2 and "media" in result.stderr
    assert not store_path.exists() or run_cli("runs", "--store", str(store_path)).stdout.count("seed0") == 0


def _unsafe_calls(tree: ast.AST) -> list[str]:
    """Calls that would execute what they read: pickle, marshal, eval/exec, yaml.load, torch.load
    without weights_only=True, numpy loads with allow_pickle=True."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            names = [a.name for a in node.names] + [getattr(node, "module", None) or ""]
            found += [f"import {n}" for n in names if n.split(".")[0] in {"pickle", "cloudpickle", "dill", "marshal"}]
        if not isinstance(node, ast.Call):
            continue
        func = ast.unparse(node.func)
        keywords = {k.arg: ast.unparse(k.value) for k in node.keywords}
        if func in {"eval", "exec"} or func.endswith(("yaml.load", "yaml.unsafe_load")):
            found.append(func)
        elif func.endswith("torch.load") and keywords.get("weights_only") != "True":
            found.append(f"{func} without weights_only=True")
        elif func.endswith(("np.load", "numpy.load")) and keywords.get("allow_pickle") == "True":
            found.append(f"{func}(allow_pickle=True)")
    return found


def test_the_unsafe_call_finder_finds_what_it_looks_for():
    code = ("import pickle\neval(x)\ntorch.load(f)\nyaml.load(s)\nnp.load(f, allow_pickle=True)\n"
            "torch.load(f, weights_only=True)")
    assert _unsafe_calls(ast.parse(code)) == ["import pickle", "eval", "torch.load without weights_only=True",
                                              "yaml.load", "np.load(allow_pickle=True)"]


def test_no_source_file_unpickles_or_evaluates_what_it_reads():
    assert len(SOURCES) > 50
    unsafe = {str(p.relative_to(ROOT)): calls for p in SOURCES if (calls := _unsafe_calls(ast.parse(p.read_text())))}
    assert unsafe == {}
