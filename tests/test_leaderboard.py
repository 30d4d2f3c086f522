"""The leaderboard: statistics from records only, deterministic bytes, published numbers beside ours.

Its records and task descriptions are frozen files (tests/data/leaderboard/, its README says how they were
made): no plugin is loaded while these tests run.
"""

import copy
import csv
import io
import json
import statistics
from pathlib import Path

import pytest

from benchsuite import leaderboard, plugins, results
from benchsuite.leaderboard import snapshot

DATA = Path(__file__).parent / "data" / "leaderboard"
FROZEN = snapshot.committed(DATA)  # task id -> its frozen snapshot


@pytest.fixture(autouse=True)
def no_plugins(monkeypatch):
    """No plugin loaded (the core metrics only); the frozen snapshots describe the tasks outside `render` too."""
    monkeypatch.setenv(plugins.PIN_VARIABLE, "")
    plugins.reset()
    assert not plugins.suite().tasks.ids() and not plugins.suite().algorithms.ids()
    with snapshot.using(FROZEN):
        yield
    plugins.reset()


def _render(records):
    return leaderboard.render(records, snapshots=FROZEN)


def _frozen(task_id: str) -> list[dict]:
    """The frozen records of ``task_id``, each validated (as `results.validate` returned them when made)."""
    return [results.validate(json.loads(line)) for line in (DATA / f"{task_id}.jsonl").read_text().splitlines()]


def _records(scores=(190.0, 196.0, 199.0)):
    (base,) = _frozen("noisy-cartpole-v0")  # noisy-cartpole-v0's lqr at the smoke budget, seed 0
    records = []
    for seed, score in enumerate(scores):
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
    assert not ours.published and ours.source == ""
    published = {(r.protocol, r.algorithm): r for r in rows if r.published}  # the source's numbers: rows of their own
    assert (published[("noisy", "lqr")].mean, published[("noisy", "lqr")].sd) == (199.2, 0.05)
    assert "Table II" in published[("noisy", "lqr")].source and published[("noisy", "sac")].seeds == 3
    assert {("noisy", "sac"), ("noisy", "pd-sac")} <= set(published)
    noisy = [r for r in rows if r.protocol == "noisy"]
    assert [r.published for r in noisy] == sorted(r.published for r in noisy)  # ours first, then the published


def test_a_row_says_which_seeds_resumed_from_a_checkpoint():
    records = _records()
    plain = next(r for r in leaderboard.build_rows(records) if r.algorithm == "lqr" and not r.published)
    assert "resumed from a checkpoint" not in plain.provenance
    records[1]["provenance"]["resumed_at_steps"] = [150, 400]
    row = next(r for r in leaderboard.build_rows(records) if r.algorithm == "lqr" and not r.published)
    assert row.provenance["resumed from a checkpoint"] == "seed 1 at 150, 400"


def test_a_row_says_what_share_of_its_wall_time_the_curve_took():
    records = _records()
    lqr = [r for r in records if r["algorithm"] == "lqr" and r["budget"] == "smoke"]
    for r, (spent, wall) in zip(lqr, [(1.0, 10.0), (3.0, 10.0), (None, 50.0)]):
        r["provenance"] |= {"curve_eval_s": spent, "wall_time_s": wall}
    row = next(r for r in leaderboard.build_rows(records) if r.algorithm == "lqr" and r.budget == "smoke")
    assert row.provenance["curve evaluation"] == "20.0% of the wall time (the 2 seeds that timed it)"
    for r in lqr:
        r["provenance"]["curve_eval_s"] = 0.0  # no curve evaluated: nothing to say
    row = next(r for r in leaderboard.build_rows(records) if r.algorithm == "lqr" and r.budget == "smoke")
    assert "curve evaluation" not in row.provenance


def test_output_is_deterministic_and_independent_of_record_order():
    records = _records()
    first = _render(records)
    assert first == _render(list(reversed(records)))
    assert ("| 196.00 | 195.00 ± 4.58 | 0.99 range [0.99, 1.00] |  |  | 3: 190.00, 196.00, 199.00 | 1 | 2 | 0 |  |"
            in first["README.md"])  # median, mean ± SD, normalized to the declared references, ...
    assert "| lqr | **published** | — |  | 199.20 |  | 199.20 ± 0.05 |" in first["README.md"]
    assert first["leaderboard.csv"].splitlines()[0].startswith("task,protocol,regime,budget,algorithm")


def test_failed_runs_never_reach_the_leaderboard(tmp_path):
    records = _records()
    records[0]["status"] = "failed"
    kept = leaderboard.load_records(tmp_path, records)
    assert len(kept) == 2


def test_stale_detects_a_hand_edit(tmp_path):
    files = _render(_records())
    leaderboard.write(files, tmp_path)
    assert leaderboard.stale(files, tmp_path) == []
    (tmp_path / "README.md").write_text("edited")
    assert leaderboard.stale(files, tmp_path) == ["README.md"]


def test_the_committed_leaderboard_is_what_the_committed_results_produce():
    from helpers import ROOT

    board = ROOT / "leaderboard"
    records = leaderboard.load_records(board / "results")
    files = leaderboard.render(records, snapshots=snapshot.committed(board / "results"))  # no plugin: theirs only
    assert leaderboard.stale(files, board) == [], "run `benchsuite leaderboard` and commit leaderboard/"


def test_privileged_rows_are_marked_as_oracles():
    records = _records()
    for r in records:
        r.update(regime="privileged", algorithm="oracle", key=r["key"].replace("/lqr/", "/oracle/"))
    assert "| oracle | smoke | privileged (oracle) |" in _render(records)["README.md"]


def test_numbers_the_readme_quotes_are_the_leaderboards():
    import re

    from helpers import ROOT

    board = (ROOT / "leaderboard" / "README.md").read_text()
    results = (ROOT / "README.md").read_text().split("## Results so far")[1].split("\n## ")[0]
    ours = [line for line in results.splitlines() if not line.startswith("|") or "(ours)" in line]  # not a paper's
    quoted = re.findall(r"-?\d+\.\d+ ± \d+\.\d+", " ".join(" ".join(ours).split()))  # tables and prose
    assert len(quoted) > 20
    for number in quoted:
        assert number in board, f"README quotes {number}, which the leaderboard does not show"


def _traced_records(task_id="drone-mapping-v0"):
    """Smoke records whose episodes' traces fall linearly from 44 to a final value in 3 steps (map error-like
    traces have 4 values, one at reset; reward 3, the drops; the return is 44 - final): random ends worst (40),
    dqn (2 seeds) best (30, 34), expert in between (35); ppo on the other interface."""
    return _frozen(task_id)


DISTRIBUTION, TRACES = "plots/drone-mapping-v0-smoke-distribution.svg", "plots/drone-mapping-v0-smoke-traces.svg"


def test_a_task_with_traces_gets_a_distribution_and_a_traces_plot_in_its_section():
    records = _traced_records()
    files = _render(records)
    assert files == _render(list(reversed(records)))  # same records, same bytes
    for path in (DISTRIBUTION, TRACES):
        assert files[path].startswith("<?xml") and "</svg>" in files[path]
    section = files["README.md"].split("## drone-mapping-v0")[1]
    assert f"![per-episode distribution of the primary metric]({DISTRIBUTION})" in section
    assert f"![per-step traces]({TRACES})" in section
    assert "discrete" in files[TRACES] and "continuous" in files[TRACES] and "map_error" in files[TRACES]


def test_a_task_without_traces_gets_neither_plot():
    files = _render(_records())  # noisy-cartpole-v0 declares no traces (and lqr records no curve)
    assert [p for p in files if p.startswith("plots/noisy")] == ["plots/noisy-cartpole-v0-smoke-intervals.svg"]  # 3 seeds
    assert "distribution" not in files["README.md"] and "traces" not in files["README.md"]


def test_interval_improvement_and_profile_plots_come_from_the_rows():
    records = _records()
    for algorithm, offset in (("random", -150.0), ("sac", -20.0)):
        for r in _records():
            r.update(algorithm=algorithm, key=r["key"].replace("/lqr/", f"/{algorithm}/"))
            r["metrics"]["return"] += offset
            records.append(r)
    files = _render(records)
    assert {"plots/noisy-cartpole-v0-smoke-intervals.svg", "plots/noisy-cartpole-v0-improvement.svg",
            "plots/suite-profiles.svg"} <= set(files)
    svg = files["plots/noisy-cartpole-v0-improvement.svg"]
    assert "P(row better than column)" in svg and ">1.00<" in svg  # lqr beats random in every pair of seeds
    assert "![performance profiles](plots/suite-profiles.svg)" in files["README.md"]


@pytest.mark.parametrize("toy", [False, True], ids=["lower-is-better", "higher-is-better"])
def test_boxes_are_ordered_best_median_first_in_the_metrics_direction(toy):
    # drone: final map error ↓, the final value; toy: return ↑, 44 minus it. The same order either way
    task_id, panel = ("toy-traced-v0", ("p", "direct")) if toy else ("drone-mapping-v0", ("held-out-maps", "discrete"))
    assert FROZEN[task_id].higher_is_better(FROZEN[task_id].primary_metric) == toy
    records = _traced_records(task_id)
    boxes = leaderboard.distributions(FROZEN[task_id], records)[panel]
    assert [(a, n, len(v)) for a, n, v in boxes] == [("dqn", 2, 4), ("expert", 1, 2), ("random", 1, 2)]
    svg = _render(records)[f"plots/{task_id}-smoke-distribution.svg"]
    ticks = [svg.index(f"{a} ({n} seeds)") for a, n, _ in boxes]
    assert ticks == sorted(ticks)


def test_step_means_put_reset_values_at_step_zero_and_rewards_from_step_one():
    dqn = [r for r in _traced_records() if r["algorithm"] == "dqn"]
    steps, errors = leaderboard.step_means(dqn, "map_error")  # 4 episodes, mean final error 32
    assert steps == [0, 1, 2, 3] and errors == pytest.approx([44.0, 40.0, 36.0, 32.0])
    steps, rewards = leaderboard.step_means(dqn, "reward")
    assert steps == [1, 2, 3] and rewards == pytest.approx([4.0, 4.0, 4.0])


def test_generalization_gap_is_the_in_distribution_score_minus_the_out_of_distribution_one():
    from benchsuite.leaderboard import Row, build_rows, generalization_pairs, render_markdown

    assert generalization_pairs(FROZEN["cheetah-v0"]) == [("train-to-train", "train-to-test")]
    rows = [Row("cheetah-v0", protocol, "proprioceptive", "cpu", "ppo", "direct", "return", True, 3, mean, 1.0, 10,
                1000, scores=(mean - 1, mean, mean + 1))
            for protocol, mean in (("train-to-train", 900.0), ("train-to-test", 650.5))]
    text = render_markdown(rows, 6)
    assert "### generalization gap: `train-to-train` − `train-to-test`" in text
    assert "| ppo | cpu | proprioceptive | 900.00 | 650.50 | 249.50 [" in text
    assert "generalization gap" not in render_markdown(build_rows([]), 0)


def test_a_tasks_shown_metrics_sit_beside_the_primary_in_its_table():
    (base,) = _frozen("obstacle-course-walker-v0")  # its random at the smoke budget, seed 0
    assert base["status"] == "ok", base["error"]
    records = []
    for seed, success in enumerate([0.0, 1.0]):
        r = copy.deepcopy(base)
        r.update(seed=seed, key=base["key"][:-1] + str(seed))
        r["metrics"]["success_rate"] = success
        records.append(r)
    row = next(r for r in leaderboard.build_rows(records) if r.mean is not None)
    assert row.shown[0] == ("success_rate", 0.5, statistics.stdev([0.0, 1.0]))
    table = leaderboard.render_markdown(leaderboard.build_rows(records), len(records))
    assert "| curve AUC | success_rate ↑ | obstacles_cleared ↑ | seeds |" in table
    assert "| 0.50 ± 0.71 |" in table
    assert "success_rate=0.5000±0.7071" in leaderboard.render_csv(leaderboard.build_rows(records))


def test_rows_carry_iqm_and_mean_with_bootstrap_intervals_and_the_median():
    rows = leaderboard.build_rows(_records((190.0, 196.0, 199.0, 193.0, 197.0)))
    ours = next(r for r in rows if r.algorithm == "lqr" and r.budget == "smoke")
    assert ours.interval == "95% CI" and ours.median == 196.0
    assert ours.iqm.point == pytest.approx(statistics.fmean([193, 196, 197]))  # 5 seeds: one trimmed off each end
    assert 190 <= ours.iqm.low < ours.iqm.point < ours.iqm.high <= 199
    table = leaderboard.render_markdown(rows, 5)
    assert f"| lqr | smoke | proprioceptive | 195.33 [{ours.iqm.low:.2f}, {ours.iqm.high:.2f}] |" in table


def test_a_row_of_fewer_than_5_seeds_shows_their_range_and_scores_not_a_ci():
    rows = leaderboard.build_rows(_records())
    ours = next(r for r in rows if r.algorithm == "lqr" and r.budget == "smoke")
    # With 3 seeds the IQM trims nothing (a quarter of 3 rounds down to 0): it is the mean.
    assert ours.iqm.point == ours.mean_ci.point == pytest.approx(statistics.fmean([190, 196, 199]))
    assert ours.interval == "range" and (ours.iqm.low, ours.iqm.high) == (ours.mean_ci.low, ours.mean_ci.high) == (190, 199)
    table = leaderboard.render_markdown(rows, 3)
    assert "| lqr | smoke | proprioceptive | 195.00 range [190.00, 199.00] | 195.00 range [190.00, 199.00] |" in table
    assert "| 3: 190.00, 196.00, 199.00 |" in table
    single = leaderboard.build_rows(_records()[:1])
    one = next(r for r in single if r.budget == "smoke")
    assert one.iqm is None and one.interval == "one seed"  # one seed: no interval to show
    normalized = f"{one.normalized.point:.2f}"
    assert f"| 190.00 | 190.00 | 190.00 | {normalized} |" in leaderboard.render_markdown(single, 1)  # not [x, x]


def test_hostile_plugin_text_is_escaped_in_markdown_and_csv():
    hostile = "<script>alert(1)</script>x|y\n=cmd()"
    records = _records()
    for r in records:
        r.update(algorithm=hostile, key=r["key"].replace("/lqr/", "/hostile/"))
    files = _render(records)
    readme = files["README.md"]
    assert "<script>" not in readme and "&lt;script&gt;alert(1)&lt;/script&gt;x\\|y =cmd()" in readme
    line = next(x for x in readme.splitlines() if x.startswith("| &lt;script") and "| smoke |" in x)  # its task table
    header = next(x for x in readme.splitlines() if x.startswith("| algorithm | budget"))
    assert line.replace("\\|", "").count("|") == header.count("|")  # still one cell: the table keeps its shape
    svgs = [text for name, text in files.items() if name.endswith(".svg")]
    assert svgs and not any("<script" in text for text in svgs)  # names in plots are SVG text, escaped
    rows = list(csv.reader(io.StringIO(files["leaderboard.csv"])))
    cells = [row[4] for row in rows[1:] if "script" in row[4]]
    assert cells and all(c == hostile for c in cells)  # the CSV keeps the text (quoted), it starts with "<"
    evil = [r for r in records]
    for r in evil:
        r.update(algorithm="=HYPERLINK(1)", key=r["key"].replace("/hostile/", "/evil/"))
    rows = list(csv.reader(io.StringIO(_render(evil)["leaderboard.csv"])))
    assert {row[4] for row in rows[1:] if "HYPERLINK" in row[4]} == {"'=HYPERLINK(1)"}


def test_normalized_scores_run_from_the_fixed_low_to_the_fixed_high_reference_and_aggregate_across_tasks():
    records = []
    for algorithm, scores in (("random", [10.0, 12.0]), ("lqr", [110.0, 110.0]), ("sac", [60.0, 70.0])):
        for seed, score in enumerate(scores):
            r = copy.deepcopy(_records()[0]) if not records else copy.deepcopy(records[0])
            r.update(seed=seed, algorithm=algorithm, key=f"noisy-cartpole-v0/noisy/{algorithm}/smoke/seed{seed}")
            r["metrics"]["return"] = score
            r["curve"] = [{"step": 0, "value": -524.76}, {"step": 10, "value": score}]
            records.append(r)
    low, high = -524.76, 199.2  # the task's declared references: random's documented mean, 003's LQR
    rows = {r.algorithm: r for r in leaderboard.build_rows(records) if not r.published}
    assert rows["sac"].references == (low, high)  # not the recorded random's and lqr's means (11, 110)
    assert rows["sac"].normalized.point == pytest.approx((65.0 - low) / (high - low))
    assert rows["sac"].auc == pytest.approx((0.0 + (65.0 - low) / (high - low)) / 2)  # the curve from 0 to its final
    (sac,) = [a for a in leaderboard.aggregate(list(rows.values())) if a.algorithm == "sac"]
    assert sac.tasks == ("noisy-cartpole-v0 (smoke)",) and sac.iqm.low <= sac.iqm.point <= sac.iqm.high
    readme = _render(records)["README.md"]
    assert "## Across tasks" in readme and "high 199.2 (003 Table II" in readme  # the sources under the table
    more = [*records, *(dict(copy.deepcopy(records[0]), seed=s, key=f"noisy-cartpole-v0/noisy/random/smoke/seed{s}",
                             metrics={"return": 500.0}) for s in (2, 3))]
    moved = {r.algorithm: r for r in leaderboard.build_rows(more) if not r.published}
    assert moved["sac"].normalized == rows["sac"].normalized  # other runs arriving move no row's normalized score


def test_the_across_tasks_row_takes_a_larger_budget_only_once_it_has_five_seeds_and_names_what_its_interval_is():
    def at(budget: str, scores) -> list[dict]:
        return [dict(r, budget=budget, key=r["key"].replace("/smoke/", f"/{budget}/")) for r in _records(scores)]

    def across(records) -> leaderboard.Aggregate:
        (lqr,) = leaderboard.aggregate(leaderboard.build_rows(records))
        return lqr

    five = at("default", (150.0, 170.0, 180.0, 190.0, 199.0))
    chosen = across([*five, *at("paper", (20.0,))])  # paper's first seed does not stand in for default's five
    assert chosen.tasks == ("noisy-cartpole-v0 (default)",) and chosen.interval == "95% CI" and chosen.seeds == 5
    one = across([*five[:3], *at("paper", (20.0,))])  # neither has five: the larger budget, its one seed
    assert one.tasks == ("noisy-cartpole-v0 (paper)",) and one.interval == "one seed"
    three = across(five[:3])
    normalized = sorted((x + 524.76) / (199.2 + 524.76) for x in (150.0, 170.0, 180.0))
    assert three.interval == "range" and (three.iqm.low, three.iqm.high) == pytest.approx((normalized[0], normalized[-1]))
    readme = _render([*five[:3], *at("paper", (20.0,))])["README.md"]
    line = next(x for x in readme.splitlines() if x.startswith("| lqr | proprioceptive | 1 | 1 |"))
    assert "[" not in line  # one seed: its score alone, no interval
    line = next(x for x in _render(five[:3])["README.md"].splitlines() if x.startswith("| lqr | proprioceptive | 1 | 3 |"))
    assert line.count(" range [") == 2


def _reconfigured(record: dict, table: str | None, **changes) -> dict:
    """``record`` as a run of another configuration: new fields, the fingerprint and key they give."""
    r = {**copy.deepcopy(record), **changes, "table": table}
    r["fingerprint"] = results.fingerprint(r["hyperparameters"], r["train_steps"], r["provenance"]["algorithm_plugin"])
    head, _, seed = record["key"].rsplit("/", 2)
    r["key"] = f"{head}/{r['fingerprint']}/{seed}"
    return r


def test_runs_with_different_fingerprints_land_in_rows_of_their_own_named_by_their_table():
    default = _records()
    tuned = [_reconfigured(r, "tuned", hyperparameters={"gain": 2.0}) for r in default[:2]]
    longer = [_reconfigured(r, "", train_steps=r["train_steps"] + 1000) for r in default[:2]]  # a budget's steps changed
    rows = [r for r in leaderboard.build_rows(default + tuned + longer) if not r.published]
    by_name = {r.name: r for r in rows}
    fingerprints = {r["fingerprint"] for r in (default[0], longer[0])}
    assert len(rows) == 3 and {r.seeds for r in rows} == {3, 2}
    assert by_name["lqr (tuned)"].scores == (190.0, 196.0)
    # two unnamed tables of one cell: told apart by their fingerprints
    assert {n for n in by_name if n.startswith("lqr [")} == {f"lqr [{f}]" for f in fingerprints}
    table = _render(default + tuned + longer)["README.md"]
    assert "| lqr (tuned) | smoke |" in table


def test_an_outdated_configuration_is_told_apart_by_its_fingerprint_and_todays_keeps_its_name():
    default = _records()
    outdated = [_reconfigured(r, None, hyperparameters={"gain": 3.0}) for r in default[:2]]  # no table of today's
    names = {r.name for r in leaderboard.build_rows(default + outdated) if not r.published and r.algorithm == "lqr"}
    assert names == {"lqr", f"lqr [{outdated[0]['fingerprint']}]"}


def test_a_record_whose_configuration_was_edited_under_its_fingerprint_is_rejected():
    from benchsuite.errors import RecordError

    record = _records()[0]
    assert results.validate(record)["fingerprint"] == record["fingerprint"]
    with pytest.raises(RecordError, match="carries fingerprint .* the record was edited"):
        results.validate({**record, "hyperparameters": {"gain": 2.0}})
    older = {k: v for k, v in record.items() if k not in ("fingerprint", "table")}  # made before fingerprints:
    older["key"] = results.unfingerprinted(record["key"])  # keys without them
    assert results.identity(older).endswith(f"/{record['fingerprint']}/seed0")
    assert not {"fingerprint", "table"} & set(results.validate(older))  # read as it was written


def test_pairwise_comparisons_say_how_many_seeds_a_claim_needs():
    from benchsuite.leaderboard.rows import pairs, seeds_claim

    base = _records()[0]
    main = FROZEN["noisy-cartpole-v0"].main_protocol or "noiseless"
    records = []
    for algorithm, level in (("lqr", 190.0), ("sac", 180.0), ("random", 20.0)):
        for seed, spread in enumerate((-30.0, 10.0, 25.0, -5.0, 0.0)):
            r = copy.deepcopy(base)
            r.update(algorithm=algorithm, protocol=main, seed=seed,
                     key=f"noisy-cartpole-v0/{main}/{algorithm}/smoke/{base['fingerprint']}/seed{seed}")
            r["metrics"]["return"] = level + spread
            records.append(r)
    compared = pairs(leaderboard.build_rows(records))["noisy-cartpole-v0"]
    assert [(p.a.name, p.b.name) for p in compared] == [("lqr", "sac"), ("lqr", "random"), ("sac", "random")]
    lqr_sac, lqr_random = compared[0], compared[1]
    assert lqr_random.needs() == "5 (excludes 0 now)"
    assert lqr_sac.difference.low < 0 < lqr_sac.difference.high and lqr_sac.needed > 5
    assert lqr_sac.needs() == f"about {lqr_sac.needed}"
    assert seeds_claim(3, 3) == "about 5" and seeds_claim(None, 5) == "— (no difference)"
    readme = _render(records)["README.md"]
    assert f"### pairwise comparisons on `{main}`" in readme and f"| about {lqr_sac.needed} |" in readme


def test_profile_lines_of_a_kind_never_share_a_style_and_oracles_are_dashed():
    from benchsuite.leaderboard.plots import profile_style

    styles = [tuple(profile_style(n, oracle=False).values()) for n in range(30)]
    assert len(set(styles)) == 30 and all(ls != "--" for _, ls in styles)
    assert {profile_style(n, oracle=True)["linestyle"] for n in range(10)} == {"--"}
