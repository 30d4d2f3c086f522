"""The reproduction report: verdicts computed from records against the sources' numbers and claims."""

import copy
import re
from pathlib import Path

import pytest

from benchsuite import leaderboard, planning
from benchsuite.cell import run_cell
from benchsuite.cli import main
from benchsuite.leaderboard import reproduction

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def base():
    return run_cell(planning.Cell("noisy-cartpole-v1", "noisy", "lqr", "smoke", 0))


def _runs(base, task, protocol, algorithm, interface, scores, budget="paper", curve=None):
    """Records of ``algorithm`` with these seed scores (and curve points (step, value) for every seed)."""
    out = []
    for seed, score in enumerate(scores):
        r = copy.deepcopy(base)
        r.update(task=task, protocol=protocol, algorithm=algorithm, interface=interface, budget=budget, seed=seed,
                 key=f"{task}/{protocol}/{algorithm}/{budget}/{r['fingerprint']}/seed{seed}")
        r["metrics"] = {**r["metrics"], "return": score}
        r["curve"] = [{"step": s, "value": v} for s, v in (curve or [])]
        out.append(r)
    return out


def _report(records):
    return reproduction.lines(leaderboard.build_rows(records), records)


def _line(report, start: str):
    (line,) = [line for line in report if line.claim.startswith(start)]
    return line


def test_numbers_and_claims_get_verdicts_from_the_records(base):
    records = (_runs(base, "noisy-cartpole-v1", "noisy", "sac", "direct", [25, 30, 35, 28, 32])
               + _runs(base, "noisy-cartpole-v1", "noisy", "pd-sac", "pd", [160, 170, 150, 180, 165])
               + _runs(base, "noisy-cartpole-v1", "noiseless", "sac", "direct", [196, 197, 198, 196, 197],
                       curve=[(10, 100), (20, 196)])
               + _runs(base, "noisy-cartpole-v1", "noiseless", "pd-sac", "pd", [196, 197, 195, 196, 196],
                       curve=[(10, 100), (20, 120), (30, 196)]))
    report = _report(records)
    assert _line(report, "sac on noisy").verdict == "reproduced"  # 30.0 inside our interval
    assert _line(report, "pd-sac on noisy").verdict == "reproduced"
    assert _line(report, "lqr on noisy").verdict == "not run" and _line(report, "lqr on noisy").ours == "no paper row"
    steady = _line(report, "The direct RL with SAC performed poorly")
    assert steady.verdict == "reproduced" and "P(a better) 1.00" in steady.ours and not steady.why
    faster = _line(report, "The direct RL with SAC showed more efficient convergence")
    assert faster.verdict == "reproduced" and "mean 20 steps to 195" in faster.ours  # sac reaches 195 at 20, pd-sac 30
    lqr = [line for line in report if line.claim.startswith("The optimal LQR")]
    assert len(lqr) == 4 and {line.verdict for line in lqr} == {"not run"}
    assert reproduction.counts(report)["not run"] == len([line for line in report if line.verdict == "not run"])

    behind = [r for r in records if r["algorithm"] != "pd-sac" or r["protocol"] != "noisy"] + _runs(
        base, "noisy-cartpole-v1", "noisy", "pd-sac", "pd", [20, 22, 24, 21, 23])
    report = _report(behind)
    steady = _line(report, "The direct RL with SAC performed poorly")
    assert steady.verdict == "not reproduced"  # and the line links to the card's explanation
    assert steady.why == "docs/tasks/noisy-cartpole-v1.md#why-the-noisy-rows-do-not-reproduce-003"
    assert "### Why the noisy rows do not reproduce 003\n" in (ROOT / "docs/tasks/noisy-cartpole-v1.md").read_text()


def test_a_ratio_outside_our_interval_but_on_its_side_of_one_is_ordering_only(base):
    records = (_runs(base, "cheetah-v0", "train-to-test", "rma", "direct", [2900, 3000, 3100, 2950, 3050])
               + _runs(base, "cheetah-v0", "train-to-test", "ppo", "direct", [1000, 990, 1010, 1005, 995]))
    for r in records:
        r["regime"] = "privileged-training" if r["algorithm"] == "rma" else "proprioceptive"
    report = _report(records)
    ratio = _line(report, "a final score 2.0x higher")
    assert ratio.published == "2.0x" and ratio.verdict == "ordering only" and "a over b 3.00" in ratio.ours
    assert _line(report, "ppo on train-to-test").verdict == "reproduced"  # 1000 inside [995.., 1005..]
    assert _line(report, "rma on train-to-test").verdict == "not reproduced"  # 2000 outside, intrinsic not run
    files = leaderboard.render(records)
    assert "| a final score 2.0x higher than standard RL algorithms |" in files["REPRODUCTION.md"]
    assert '"verdict":"ordering only"' in files["index.html"] and '"reproduction":{' in files["index.html"]
    few = [r for r in records if r["seed"] < 3]
    assert "(under 5 seeds: provisional)" in _line(_report(few), "ppo on train-to-test").ours


def test_a_claim_on_roughness_reads_the_mean_change_between_curve_points(base):
    """000: the intrinsic reward "smoothes the training curve" (lower roughness is better)."""
    smooth = _runs(base, "cheetah-v0", "train-to-test", "rma-intrinsic-reward", "direct", [3000] * 5,
                   curve=[(1, 100), (2, 200), (3, 300)])  # |change| 100 a point
    rough = _runs(base, "cheetah-v0", "train-to-test", "rma", "direct", [3000] * 5,
                  curve=[(1, 100), (2, 900), (3, 100)])  # 800 a point
    for r in smooth + rough:
        r["regime"] = "privileged-training"
    claim = "directly incorporating the intrinsic reward, although it smoothes"
    line = _line(_report(smooth + rough), claim)
    assert "mean curve roughness 100.00" in line.ours and "mean curve roughness 800.00" in line.ours
    assert "P(a better) 1.00" in line.ours and line.verdict == "reproduced"
    line = _line(_report([{**r, "curve": r["curve"][:1]} for r in smooth] + rough), claim)
    assert line.verdict == "not run" and line.ours == "a row it needs has no learning curve"  # one point: no change


def test_a_claim_on_spread_reads_the_sd_of_each_seeds_episodes(base):
    """002: "DQN actually had a wider distribution" of final map errors over the maps than PPO."""
    def with_errors(records, errors):  # one episode per map, each ending at its map error
        for r in records:
            r["episodes"] = [{"context": i, "episode": 0, "ret": 1.0, "length": 1, "trace": {"map_error": [40.0, e]}}
                             for i, e in enumerate(errors)]
            r["metrics"] |= {"final_map_error": sum(errors) / len(errors), "reward_per_step": 1.0}
            r.update(n_eval_contexts=len(errors), eval_episodes=1)
        return records

    task = "drone-mapping-v0"
    narrow = with_errors(_runs(base, task, "held-out-maps", "ppo", "discrete", [0] * 5), [33.0, 34.0, 35.0])
    wide = with_errors(_runs(base, task, "held-out-maps", "dqn", "discrete", [0] * 5), [30.0, 32.0, 34.0])
    line = _line([l for l in _report(narrow + wide) if "ppo (discrete) on" in l.ours], "DQN actually had a wider")
    assert "a = ppo (discrete) on held-out-maps (paper, 5 seeds): mean SD of its 3 episodes' scores 1.00" in line.ours
    assert "dqn (discrete) on held-out-maps (paper, 5 seeds): mean SD of its 3 episodes' scores 2.00" in line.ours
    assert "P(a better) 1.00" in line.ours and line.verdict == "reproduced"
    for r in narrow:
        r["episodes"] = r["episodes"][:1]
    line = _line([l for l in _report(narrow + wide) if "row it needs" in l.ours], "DQN actually had a wider")
    assert line.verdict == "not run" and line.ours == "a row it needs has no per-episode scores"  # one episode


def test_a_claims_side_reads_its_own_budget(base):
    """001: the humanoid with the obstacle observation at 5M (paper) against without it at 13M (paper-13m)."""
    task = "obstacle-course-humanoid-v1"
    seen = _runs(base, task, "static", "ppo", "direct", [190, 200, 210], curve=[(2_000_000, 50), (3_000_000, 120)])
    blind = _runs(base, task, "static", "ppo", "direct", [150, 160, 170], budget="paper-13m",
                  curve=[(5_000_000, 40), (8_000_000, 110)])
    for r in seen + blind:
        r["metrics"] |= {"success_rate": 0.0, "obstacles_cleared": 9.0}  # the course's shown metrics
    for r in blind:
        r["regime"] = "no-obstacle-obs"
    faster = "By providing information about obstacles"
    line = _line(_report(seen + blind), faster)
    assert "b over a 2.67 [2.67, 2.67]" in line.ours  # 8M over 3M steps to a return of 100, in every seed
    assert line.verdict == "ordering only"  # faster, but 001's 2.6 lies outside
    assert "b = ppo on static (no-obstacle-obs) (paper-13m, 3 seeds): mean 8000000 steps to 100" in line.ours
    assert "a = ppo on static (paper, 3 seeds)" in line.ours  # the side without an ablation names none
    line = _line(_report(seen + blind[:1]), faster)
    assert "(no-obstacle-obs) (paper-13m, 1 seed): mean" in line.ours
    at_5m = [{**r, "budget": "paper", "key": r["key"].replace("paper-13m", "paper")} for r in blind]
    line = _line(_report(seen + at_5m), faster)  # the same seeds at paper's budget are not the row it reads
    assert line.verdict == "not run" and line.ours == "no paper-13m row of ppo on static (no-obstacle-obs)"


def test_a_claims_side_reads_a_named_hyper_parameter_table(base, capsys):
    """001 Fig. 4.14: ppo's table (lr 0.00045) against its named table at 0.00099, on the randomized course."""
    from benchsuite.cli import _plan_missing

    task, fast = "obstacle-course-humanoid-v1", "our fastest learning rate"
    ours = _runs(base, task, "randomized", "ppo", "direct", [120, 130, 140], budget="5m")
    tabled = _runs(base, task, "randomized", "ppo", "direct", [40, 50, 60], budget="5m")
    for r in ours + tabled:
        r["metrics"] |= {"success_rate": 0.0, "obstacles_cleared": 5.0}  # the course's shown metrics
    cells = planning.plan(["ppo"], [task], protocols=["randomized"], budget="5m").cells  # today's default table
    for r, cell in zip(ours, cells):
        r.update(fingerprint=cell.fingerprint, key=cell.key)
    for r in tabled:
        r.update(table="lr-9.9e-4", fingerprint="0123abcd", key=r["key"].replace(base["fingerprint"], "0123abcd"))
    line = _line(_report(ours + tabled), fast)
    assert "b = ppo (lr-9.9e-4) on randomized (5m, 3 seeds): 50.00" in line.ours and "P(a better) 1.00" in line.ours
    line = _line(_report(ours), fast)  # the default table's row alone is not the named one
    assert line.verdict == "not run" and line.ours == "no 5m row of ppo (lr-9.9e-4) on randomized"
    assert _plan_missing("001", ours) == 0
    printed = capsys.readouterr().out
    assert "--protocol randomized -b 5m --table lr-9.9e-4 --seed 0 --seed 1 --seed 2\n" in printed
    assert "--protocol randomized -b 5m --seed" not in printed  # the default table's seeds are recorded


def test_the_reproduce_command_filters_by_source_and_counts(tmp_path, capsys):
    assert main(["reproduce", "--source", "003"]) == 0
    printed = capsys.readouterr().out
    sources = {line.split()[0] for line in printed.splitlines()[1:-1] if re.match(r"^\d{3} ", line)}
    assert sources == {"003"} and re.search(r"\d+ reproduced, \d+ ordering only", printed)
    assert main(["reproduce", "--source", "004"]) == 2
    assert "did you mean" in capsys.readouterr().err


def test_reproduce_missing_plans_the_seeds_the_reports_rows_lack(base, tmp_path, capsys):
    from benchsuite.cli import _plan_missing

    command = "benchsuite evaluate -p lqr -t noisy-cartpole-v1 --protocol noisy -b paper"
    assert main(["reproduce", "--missing", "--source", "003", "--results", str(tmp_path)]) == 0  # nothing recorded
    printed = capsys.readouterr().out
    assert f"{command} --seed 0 --seed 1 --seed 2 --seed 3 --seed 4\n" in printed
    assert "-p pd-sac -t noisy-cartpole-v1 --protocol noisy -b paper --interface pd" not in printed  # pd: its own
    assert "-p pd-sac -t noisy-cartpole-v1 --protocol noisy -b paper --seed 0" in printed
    assert "-t cheetah-v0" not in printed  # another source's
    assert _plan_missing("003", _runs(base, "noisy-cartpole-v1", "noisy", "lqr", "direct", [199.0] * 4)) == 0
    printed = capsys.readouterr().out
    assert f"{command} --seed 4\n" in printed  # seeds 0 to 3 are recorded


def test_reproduce_missing_plans_the_rows_a_task_plans_beyond_its_lines(tmp_path, capsys):
    import dataclasses

    from benchsuite import plugins
    from benchsuite.errors import UnknownIdError
    from benchsuite.specs import Side

    assert main(["reproduce", "--missing", "--source", "000", "--results", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    seeds = " --seed 0 --seed 1 --seed 2 --seed 3 --seed 4\n"
    assert f"-p ppo -t cheetah-v0 --protocol train-to-test-nonstationary -b paper{seeds}" in printed  # no line reads it
    assert f"-p rma -t cheetah-v0 --protocol train-to-test -b paper-8m{seeds}" in printed  # its own budget
    cheetah = plugins.get_task("cheetah-v0")
    with pytest.raises(UnknownIdError, match="did you mean 'paper-8m'"):
        dataclasses.replace(cheetah, planned=(Side("rma", "train-to-test", budget="paper-8"),))


def test_the_readme_quotes_the_committed_reports_counts():
    report = (ROOT / "leaderboard/REPRODUCTION.md").read_text()
    counts = re.search(r"\*\*(\d+) lines:\*\* (.*)\.", report)
    assert counts, "REPRODUCTION.md states its counts"
    assert f"{counts.group(1)} lines: {counts.group(2)}" in (ROOT / "README.md").read_text()


def test_every_line_not_reproduced_links_to_its_explanation():
    report = (ROOT / "leaderboard/REPRODUCTION.md").read_text()
    missing = [line.split("|")[1].strip() for line in report.splitlines()
               if line.rstrip().endswith("| not reproduced |")]
    assert not missing, f"not reproduced and no card paragraph says why: {missing}"
