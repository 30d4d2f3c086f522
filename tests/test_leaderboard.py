"""The leaderboard: statistics from records only, deterministic bytes, published numbers beside ours."""

import copy
import statistics

from benchsuite import leaderboard, runner


def _records():
    base = runner.run_cell(runner.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0))
    records = []
    for seed, score in enumerate([190.0, 196.0, 199.0]):
        r = copy.deepcopy(base)
        r.update(seed=seed, key=base["key"][:-1] + str(seed))
        r["metrics"]["return"] = score
        records.append(r)
    return records


def test_rows_have_mean_sd_seeds_and_the_published_number():
    rows = leaderboard.build_rows(_records())
    ours = next(r for r in rows if r.algorithm == "lqr" and r.budget == "smoke")
    assert ours.seeds == 3 and ours.mean == statistics.fmean([190, 196, 199])
    assert ours.sd == statistics.stdev([190, 196, 199])
    assert ours.published == "199.2 ± 0.05" and "Table II" in ours.source
    not_run = [r for r in rows if r.mean is None]
    assert {(r.protocol, r.algorithm) for r in not_run} >= {("noisy", "sac"), ("noisy", "pd-sac")}


def test_output_is_deterministic_and_independent_of_record_order():
    records = _records()
    first = leaderboard.render(records)
    assert first == leaderboard.render(list(reversed(records)))
    assert "| lqr | smoke | proprioceptive | 195.00 ± 4.58 | 3 | 2 | 0 | 199.2 ± 0.05 —" in first["README.md"]
    assert first["leaderboard.csv"].splitlines()[0].startswith("task,protocol,regime,budget,algorithm")


def test_failed_runs_never_reach_the_leaderboard(tmp_path):
    records = _records()
    records[0]["status"] = "failed"
    kept = leaderboard.load_records(tmp_path, records)
    assert len(kept) == 2


def test_stale_detects_a_hand_edit(tmp_path):
    files = leaderboard.render(_records())
    leaderboard.write(files, tmp_path)
    assert leaderboard.stale(files, tmp_path) == []
    (tmp_path / "README.md").write_text("edited")
    assert leaderboard.stale(files, tmp_path) == ["README.md"]


def test_the_committed_leaderboard_is_what_the_committed_results_produce():
    from helpers import ROOT

    board = ROOT / "leaderboard"
    files = leaderboard.render(leaderboard.load_records(board / "results"))
    assert leaderboard.stale(files, board) == [], "run `benchsuite leaderboard` and commit leaderboard/"


def test_privileged_rows_are_marked_as_oracles():
    records = _records()
    for r in records:
        r.update(regime="privileged", algorithm="oracle", key=r["key"].replace("/lqr/", "/oracle/"))
    assert "| oracle | smoke | privileged (oracle) |" in leaderboard.render(records)["README.md"]


def test_numbers_the_readme_quotes_are_the_leaderboards():
    import re

    from helpers import ROOT

    board = (ROOT / "leaderboard" / "README.md").read_text()
    quoted = [line for line in (ROOT / "README.md").read_text().splitlines() if "(ours)" in line]
    assert quoted
    for line in quoted:
        for number in re.findall(r"-?\d+\.\d+ ± \d+\.\d+", line):
            assert number in board, f"README quotes {number}, which the leaderboard does not show"
