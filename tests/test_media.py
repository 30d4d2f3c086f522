"""Rollout pictures: a GIF of one evaluation episode per run, its file in the record, exported and
linked beside the row on the leaderboard; a picture that fails never fails its run."""

import copy

from PIL import Image
from helpers import ThrowawayPlugin, run_cli, toy_task

from benchsuite import leaderboard, planning, plugins
from benchsuite.cell import run_cell
from benchsuite.media import file_name
from benchsuite.results import read_jsonl

CELL = planning.Cell("obstacle-course-walker-v0", "static", "random", "smoke", 0)


def test_a_run_of_a_rendering_task_records_a_gif_of_an_evaluation_episode(tmp_path):
    record = run_cell(CELL, media_dir=tmp_path)
    assert record["status"] == "ok" and record["media"] == {"rollout": file_name(CELL.key)}
    gif = Image.open(tmp_path / record["media"]["rollout"])
    assert gif.size == (240, 180) and 1 < gif.n_frames <= 60  # reset plus every k-th step
    assert run_cell(CELL)["media"] == {}  # no media folder: no picture


def test_a_failing_picture_is_a_warning_not_a_failed_run(tmp_path):
    plugins.suite().add_plugin(ThrowawayPlugin(toy_task(renders=True)), "toy-tasks")  # its env cannot render
    messages = []
    record = run_cell(planning.Cell("toy-context-v0", "train-to-test", "random", "smoke", 0), messages.append,
                      media_dir=tmp_path)
    assert record["status"] == "ok" and record["media"] == {}
    assert [kind for kind, _ in messages] == ["warning"] and "no rollout picture (NotImplementedError" in messages[0][1]  # gym.Env.render


def test_the_leaderboard_shows_the_lowest_seeds_rollout_beside_its_row():
    base = run_cell(CELL)
    records = []
    for seed in (1, 0):
        r = copy.deepcopy(base)
        r.update(seed=seed, key=base["key"][:-1] + str(seed), media={"rollout": f"seed{seed}.gif"})
        records.append(r)
    table = leaderboard.render_markdown(leaderboard.build_rows(records), 2)
    assert "| source | rollout |" in table and "![random rollout](media/seed0.gif) |" in table
    assert "rollout" not in leaderboard.render_markdown(leaderboard.build_rows([base]), 1)


def test_evaluate_render_then_export_puts_the_gif_beside_the_results(tmp_path):
    store, out = tmp_path / "runs.sqlite", tmp_path / "board" / "results"
    evaluated = run_cli("evaluate", "--plugin", "random", "--task", CELL.task, "--protocol", "static", "--budget",
                        "smoke", "--render", "--store", str(store))
    assert evaluated.returncode == 0, evaluated.stderr
    assert (tmp_path / "runs-media" / file_name(CELL.key)).is_file()
    exported = run_cli("export", "--store", str(store), "--out", str(out))
    assert exported.returncode == 0, exported.stderr
    (record,) = read_jsonl(out / f"{CELL.task}.jsonl")
    assert (tmp_path / "board" / "media" / record["media"]["rollout"]).is_file()


def test_a_record_cannot_name_a_media_file_outside_its_folder():
    import pytest

    from benchsuite.errors import RecordError
    from benchsuite.results import validate

    record = run_cell(CELL)
    for name in ("../../etc/passwd", "/abs.gif", "a/b.gif", ".hidden"):
        with pytest.raises(RecordError, match="media"):
            validate({**record, "media": {"rollout": name}})
    assert validate({**record, "media": {"rollout": file_name(CELL.key)}})["media"]["rollout"] == file_name(CELL.key)
