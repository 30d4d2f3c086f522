"""Task snapshots (issue 21): the leaderboard reads records and the snapshots `export` writes beside them, so
the committed leaderboard needs no plugin, and a snapshot that no longer matches its installed task is caught."""

import csv
import io
import json
import shutil

from benchsuite import plugins
from benchsuite.leaderboard import render, snapshot
from benchsuite.results import read_jsonl
from helpers import ROOT, run_cli

RESULTS = ROOT / "leaderboard" / "results"
NO_PLUGINS = {plugins.PIN_VARIABLE: ""}


def test_the_committed_leaderboard_regenerates_byte_for_byte_with_no_plugin_loaded():
    listed = run_cli("plugins", env=NO_PLUGINS)
    assert "cheetah-v0" not in listed.stdout and "ppo" not in listed.stdout  # nothing but the core metrics
    check = run_cli("leaderboard", "--check", env=NO_PLUGINS, cwd=ROOT)  # leaderboard/results -> leaderboard/
    assert check.returncode == 0, check.stderr[-3000:]
    assert "is up to date" in check.stderr


def test_a_committed_snapshot_is_what_export_makes_of_the_installed_task():
    for file in sorted(RESULTS.glob("*.jsonl")):
        task_id = file.name[:-len(".jsonl")]
        made = snapshot.of(plugins.get_task(task_id), read_jsonl(file))
        assert snapshot.read(snapshot.path(RESULTS, task_id)) == made, f"run `benchsuite export` for {task_id}"


def test_a_snapshot_that_differs_from_its_installed_task_is_stale_and_export_refreshes_it(tmp_path):
    shutil.copy(RESULTS / "noisy-cartpole-v1.jsonl", tmp_path)
    file = snapshot.path(tmp_path, "noisy-cartpole-v1")
    shutil.copy(snapshot.path(RESULTS, "noisy-cartpole-v1"), file)
    edited = json.loads(file.read_text())
    edited["metrics"][0]["higher_is_better"] = False
    file.write_text(json.dumps(edited))
    check = run_cli("leaderboard", "--check", "--results", str(tmp_path), "--out", str(tmp_path / "out"))
    assert check.returncode == 1 and "stale task snapshot(s)" in check.stderr and "noisy-cartpole-v1" in check.stderr
    assert snapshot.refresh(tmp_path) == ["noisy-cartpole-v1"] and snapshot.stale(tmp_path) == []


def test_the_snapshot_decides_a_metrics_direction_and_the_published_rows_not_the_registry():
    records = read_jsonl(RESULTS / "noisy-cartpole-v1.jsonl")
    mine = snapshot.read(snapshot.path(RESULTS, "noisy-cartpole-v1"))
    flipped = mine.model_copy(update={"metrics": tuple(m.model_copy(update={"higher_is_better": False})
                                                       for m in mine.metrics), "published": ()})
    honest, lowered = (render(records, snapshots={"noisy-cartpole-v1": s})["leaderboard.csv"] for s in (mine, flipped))
    assert ",—,published," in honest and ",—,published," not in lowered  # the source documents' rows
    for text, lowest_first in ((honest, False), (lowered, True)):
        rows = [r for r in csv.DictReader(io.StringIO(text)) if r["published"] == "False" and r["regime"] != "privileged"]
        first = [r for r in rows if (r["protocol"], r["budget"]) == (rows[0]["protocol"], rows[0]["budget"])]
        means = [float(r["mean"]) for r in first]
        assert len(means) > 1 and means == sorted(means, reverse=not lowest_first)  # as the snapshot's direction says


def test_a_file_that_is_not_a_snapshot_is_one_line_with_the_fix(tmp_path):
    shutil.copy(RESULTS / "noisy-cartpole-v1.jsonl", tmp_path)
    snapshot.path(tmp_path, "noisy-cartpole-v1").write_text('{"id": "noisy-cartpole-v1"}')
    made = run_cli("leaderboard", "--results", str(tmp_path), "--out", str(tmp_path / "out"))
    assert made.returncode == 2 and len(made.stderr.strip().splitlines()) == 1
    assert "not a task snapshot" in made.stderr and "benchsuite export" in made.stderr


def test_installing_another_algorithm_plugin_leaves_the_committed_snapshots_current():
    from helpers import ConstantPolicy, add_algorithm

    add_algorithm("newcomer", lambda ctx: ConstantPolicy(0.0), trains=False)
    assert "newcomer" in plugins.suite().algorithms and snapshot.stale(RESULTS) == []
