"""The command line as a user types it."""

import json
import os
import re
import subprocess
import sys

import pytest

from helpers import ROOT, plugin_distribution, run_cli

from benchsuite import planning, sandbox
from benchsuite.results import unfingerprinted


def test_list_tasks_shows_the_cartpole():
    result = run_cli("list", "tasks")
    assert result.returncode == 0 and "noisy-cartpole-v0" in result.stdout


def test_list_imports_neither_torch_nor_mujoco_nor_gymnasium():
    code = ("import sys; from benchsuite.cli import main; main(['list']); "
            "print(sorted(m for m in ('torch', 'mujoco', 'gymnasium', 'stable_baselines3') if m in sys.modules))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip().endswith("[]")


def test_planning_a_sweep_imports_no_torch_before_it_forks_cells(tmp_path):
    """The keyword arguments of SB3's classes are read by a child process (and cached): the parent that
    forks cells never has torch's threads, and `--dry-run` answers without importing it, nor SQLAlchemy (it
    reads an SQLite store with the standard library), and creates no store."""
    code = ("import sys; from benchsuite.cli import main; main(['evaluate', '--plugin', 'ppo,sac,rma', '--task', "
            f"'cheetah-v0,noisy-cartpole-v1', '--dry-run', '--store', {str(tmp_path / 's.sqlite')!r}]); "
            "print(sorted(m for m in ('torch', 'mujoco', 'stable_baselines3', 'sqlalchemy') if m in sys.modules))")
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}  # a cold cache: the child answers
    for _ in range(2):  # then the cache does
        result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
        assert result.stdout.strip().endswith("[]") and "cell(s) to run" in result.stdout
    assert "stable_baselines3:PPO@" in (tmp_path / "cache" / "benchsuite" / "signatures.json").read_text()
    assert not (tmp_path / "s.sqlite").exists()


def test_unknown_plugin_exits_2_with_did_you_mean():
    result = run_cli("evaluate", "--plugin", "nope", "--task", "noisy-cartpole-v0")
    assert result.returncode == 2
    assert result.stderr.count("\n") == 1 and "unknown algorithm 'nope': did you mean '" in result.stderr
    result = run_cli("evaluate", "--plugin", "lqrr", "--task", "noisy-cartpole-v0")
    assert "did you mean 'lqr'?" in result.stderr and result.returncode == 2


def test_bad_numbers_exit_2():
    for args in (["--seeds", "0"], ["--seed", "-1"], ["--workers", "0"], ["--timeout", "-1"], ["--budget", "papr"]):
        result = run_cli("evaluate", "--plugin", "lqr", "--task", "noisy-cartpole-v0", *args)
        assert result.returncode == 2 and result.stderr.startswith("error:"), (args, result.stderr)


def test_evaluate_records_a_run_then_skips_it(store_path):
    args = ("evaluate", "--plugin", "lqr", "--task", "noisy-cartpole-v0", "--budget", "smoke", "--store", str(store_path))
    first = run_cli(*args)
    assert first.returncode == 0, first.stderr
    assert "2 ok, 0 failed" in first.stderr
    again = run_cli(*args)
    assert again.returncode == 0 and "2 cell(s) already recorded" in again.stderr and "nothing to run" in again.stderr
    listing = run_cli("runs", "--store", str(store_path))
    key = next(k for k in listing.stdout.split() if k.startswith("noisy-cartpole-v0/noisy/lqr/"))
    assert re.fullmatch(r"noisy-cartpole-v0/noisy/lqr/smoke/[0-9a-f]{8}/seed0", key)  # with its fingerprint
    for typed in (key, "noisy-cartpole-v0/noisy/lqr/smoke/seed0"):  # the fingerprint may be left out
        shown = run_cli("runs", "show", typed, "--store", str(store_path))
        assert json.loads(shown.stdout)["key"] == key
    missing = run_cli("runs", "show", "noisy-cartpole-v0/noisy/lqr/smoke/seed9", "--store", str(store_path))
    assert missing.returncode == 2 and "did you mean" in missing.stderr


def test_dry_run_lists_the_cells_with_estimates_from_recorded_runs_and_runs_nothing(tmp_path, store_path):
    common = ("--task", "noisy-cartpole-v0", "--protocol", "noisy", "--budget", "smoke", "--store", str(store_path))
    assert run_cli("evaluate", "--plugin", "lqr", "--seed", "0", *common).returncode == 0
    from benchsuite.reporting import duration
    from benchsuite.store import Store

    from benchsuite.estimates import cell_time

    wall = cell_time(Store(store_path).get("noisy-cartpole-v0/noisy/lqr/smoke/seed0")["provenance"])
    result = run_cli("evaluate", "--plugin", "lqr,random", "--seeds", "2", "--dry-run", "--workers", "2", *common,
                     cwd=tmp_path)  # outside a checkout: the store's runs only
    assert result.returncode == 0, result.stderr
    rows = {unfingerprinted(line.split()[0]): line for line in result.stdout.splitlines()
            if line.startswith("noisy-cartpole-v0/")}
    assert sorted(rows) == ["noisy-cartpole-v0/noisy/lqr/smoke/seed1", "noisy-cartpole-v0/noisy/random/smoke/seed0",
                            "noisy-cartpole-v0/noisy/random/smoke/seed1"]
    assert duration(wall) in rows["noisy-cartpole-v0/noisy/lqr/smoke/seed1"] and "1 run(s), this protocol" in \
        rows["noisy-cartpole-v0/noisy/lqr/smoke/seed1"]
    assert "no recorded run alike" in rows["noisy-cartpole-v0/noisy/random/smoke/seed0"]
    assert "3 cell(s) to run" in result.stdout and "plus 2 cell(s) with no estimate" in result.stdout
    assert "1 cell(s) already recorded" in result.stderr
    assert [unfingerprinted(r["key"]) for r in Store(store_path).runs()] == ["noisy-cartpole-v0/noisy/lqr/smoke/seed0"]


def test_all_plans_every_algorithm_on_every_interface_each_task_offers(store_path):
    """`-p all --interface all -b smoke`: a survey of every pairing that can run (one such survey found three
    pairings that were planned and then failed); what cannot run is skipped with its reason."""
    from benchsuite import AlgorithmSpec, plugins
    from benchsuite.errors import BenchsuiteError

    task = plugins.get_task("noisy-cartpole-v1")
    result = run_cli("evaluate", "-p", "all", "-t", task.id, "--interface", "all", "-b", "smoke", "--dry-run",
                     "--store", str(store_path))
    assert result.returncode == 0, result.stderr
    planned = {unfingerprinted(line.split()[0]).split("/")[2] for line in result.stdout.splitlines()
               if line.startswith(f"{task.id}/noisy/")}

    def label(algorithm, interface):
        return algorithm if interface == plugins.get_algorithm(algorithm).default_interface(task) else f"{algorithm}@{interface}"

    assert planned == {label(a, i) for a in plugins.suite().algorithms.ids() for i in task.interfaces
                       if plugins.get_algorithm(a).compatible(task, i) is None}
    assert {"ppo", "ppo@pd", "lqr", "bc"} <= planned and "bc@pd" not in planned
    assert f"skipped bc on {task.id}: bc needs {task.id}'s expert, which serves only the direct" in result.stderr
    with pytest.raises(BenchsuiteError, match="'all' is reserved"):
        AlgorithmSpec("all", train=print)


def test_dry_run_in_a_checkout_marks_the_cells_the_committed_leaderboard_holds(store_path):
    result = run_cli("evaluate", "--plugin", "lqr", "--task", "noisy-cartpole-v0", "--protocol", "noisy",
                     "--budget", "paper", "--seeds", "4", "--dry-run", "--store", str(store_path), cwd=ROOT)
    assert result.returncode == 0, result.stderr
    marked = {unfingerprinted(line.split()[0]): line.rstrip().endswith("yes") for line in result.stdout.splitlines()
              if line.startswith("noisy-cartpole-v0/")}
    assert marked == {f"noisy-cartpole-v0/noisy/lqr/paper/seed{i}": i < 3 for i in range(4)}
    assert "3 of these are in leaderboard/results already" in result.stdout


def test_dry_run_reads_a_table_that_differs_only_in_its_learning_rate_at_the_recorded_rate(store_path, tmp_path):
    import json

    results = tmp_path / "leaderboard" / "results"  # the committed runs of the default table on the static course
    results.mkdir(parents=True)
    committed = (ROOT / "leaderboard" / "results" / "obstacle-course-humanoid-v1.jsonl").read_text().splitlines()
    static = [line for line in committed if "/static/ppo/paper/" in json.loads(line)["key"]]
    (results / "obstacle-course-humanoid-v1.jsonl").write_text("\n".join(static) + "\n")

    def estimate(*table):
        result = run_cli("evaluate", "-p", "ppo", "-t", "obstacle-course-humanoid-v1", "--protocol", "randomized",
                         "-b", "5m", "--seed", "0", *table, "--dry-run", "--store", str(store_path), cwd=tmp_path)
        assert result.returncode == 0, result.stderr
        return next(line for line in result.stdout.splitlines() if line.startswith("obstacle-course-humanoid-v1/"))

    default, named = estimate(), estimate("--table", "lr-5e-5")
    assert static and "their rate, at other steps" in default  # the default table, recorded on the static course
    assert "the rate of a table that differs only in learning_rate" in named
    assert named.split()[2] == default.split()[2] != "?"  # the same steps at the same rate


def test_export_import_and_leaderboard_check(tmp_path, store_path):
    run_cli("evaluate", "-p", "lqr,random", "-t", "noisy-cartpole-v0", "-b", "smoke", "--store", str(store_path))
    results_dir, out = tmp_path / "results", tmp_path / "board"
    assert run_cli("export", "--store", str(store_path), "--out", str(results_dir)).returncode == 0
    exported = (results_dir / "noisy-cartpole-v0.jsonl").read_text().splitlines()
    assert len(exported) == 4
    other = tmp_path / "other.sqlite"
    assert run_cli("import", str(results_dir / "noisy-cartpole-v0.jsonl"), "--store", str(other)).returncode == 0
    assert run_cli("leaderboard", "--results", str(results_dir), "--out", str(out)).returncode == 0
    assert "| lqr | smoke |" in (out / "README.md").read_text()
    assert run_cli("leaderboard", "--results", str(results_dir), "--out", str(out), "--check").returncode == 0
    (out / "leaderboard.csv").write_text("hand edit\n")
    stale = run_cli("leaderboard", "--results", str(results_dir), "--out", str(out), "--check")
    assert stale.returncode == 1 and "leaderboard.csv" in stale.stderr


def test_import_rejects_a_bad_file_whole(tmp_path, store_path):
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"key": "x"}\n')
    result = run_cli("import", str(bad), "--store", str(store_path))
    assert result.returncode == 2 and "bad.jsonl:1: invalid run record" in result.stderr


def test_incompatible_pairs_are_reported_not_crashed(store_path):
    env = {"BENCHSUITE_LOAD_PLUGINS": "tasks,baselines"}
    result = run_cli("evaluate", "-p", "lqr", "-t", "noisy-cartpole-v0,cheetah-v0", "-b", "smoke",
                     "--protocol", "noisy", "--store", str(store_path), env=env)
    assert result.returncode == 2 and "protocol 'noisy' for cheetah-v0" in result.stderr
    result = run_cli("evaluate", "-p", "lqr", "-t", "cheetah-v0", "-b", "smoke", "--store", str(store_path), env=env)
    assert result.returncode == 2 and "skipped lqr on cheetah-v0: lqr needs linear_model" in result.stderr
    assert "error: nothing to run" in result.stderr
    result = run_cli("list", "algorithms", env=env)
    assert "sac" not in result.stdout and "lqr" in result.stdout


def test_show_prints_the_card_with_source_numbers():
    card = run_cli("show", "noisy-cartpole-v0").stdout
    assert "| `paper` | noiseless: 100000, noisy: 200000 | 5 | 10 |" in card
    assert "| noisy | pd-sac | 165.6 | 46.9 | 3 |" in card


def test_committed_task_cards_are_current():
    from benchsuite import plugins

    for task in plugins.suite().tasks.ids():
        card = run_cli("show", task).stdout
        assert (ROOT / "docs" / "tasks" / f"{task}.md").read_text() == card, \
            f"regenerate: benchsuite show {task} > docs/tasks/{task}.md"
        broken = [line for line in card.splitlines() if line.startswith("|") and not line.endswith("|")]
        assert not broken, f"{task}: a table row wrapped over lines, which ends the Markdown table: {broken[0]!r}"


SLEEPER = {  # with SLEEPER_STARTED set, its cells announce themselves there, then never end
    "sleeper": """
        import os, pathlib, time
        import numpy as np
        from benchsuite import AlgorithmSpec, Policy, hookimpl

        @hookimpl
        def benchsuite_register_algorithms(register):
            register(AlgorithmSpec("sleeper", train="sleeper:train", trains=False))

        class Still(Policy):
            def act(self, obs):
                return np.zeros((len(obs), 1))

        def train(ctx):
            if "SLEEPER_STARTED" in os.environ:
                pathlib.Path(os.environ["SLEEPER_STARTED"]).touch()
                time.sleep(600)
            return Still()
    """,
}


def _sweep_until_the_sleeper_starts(tmp_path, store_path, *options, **popen):
    """A sweep of lqr's cells, then the sleeper's, returned once the sleeper runs: whatever stops it
    then finds exactly lqr's cells recorded, and cannot come after the sweep's end."""
    import time

    started = tmp_path / "sleeper-started"
    args = [os.path.join(os.path.dirname(sys.executable), "benchsuite"), "evaluate", "-p", "lqr,sleeper",
            "-t", "noisy-cartpole-v0", "-b", "smoke", "--store", str(store_path), *options]
    env = {**os.environ, "PYTHONPATH": str(plugin_distribution(tmp_path / "dist", "sleeper", {"sleeper": "sleeper"}, SLEEPER)),
           "SLEEPER_STARTED": str(started), sandbox.WRITABLE: str(tmp_path)}  # where the sleeper announces itself
    sweep = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env, **popen)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and not started.exists() and sweep.poll() is None:
        time.sleep(0.1)
    resume_env = {k: v for k, v in env.items() if k != "SLEEPER_STARTED"}  # a resumed sleeper returns at once
    return sweep, args, resume_env


def test_sweep_killed_with_sigkill_resumes_with_only_the_missing_cells(tmp_path, store_path):
    import signal

    from benchsuite.store import Store

    sweep, args, env = _sweep_until_the_sleeper_starts(tmp_path, store_path, start_new_session=True)
    os.killpg(sweep.pid, signal.SIGKILL)
    sweep.wait()
    assert len(Store(store_path).done_keys()) == 2  # lqr on both protocols
    resumed = subprocess.run(args, capture_output=True, text=True, env=env, timeout=300)
    assert resumed.returncode == 0 and "2 cell(s) already recorded" in resumed.stderr, resumed.stderr
    assert len(Store(store_path).done_keys()) == 4


def test_ctrl_c_stops_the_sweep_with_130_and_keeps_what_was_recorded(tmp_path, store_path):
    import signal

    from benchsuite.store import Store

    # pytest-xdist workers ignore SIGINT, and an ignored signal is inherited: restore the default.
    sweep, _, _ = _sweep_until_the_sleeper_starts(tmp_path, store_path, "--seeds", "2",
                                                  preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    sweep.send_signal(signal.SIGINT)
    try:
        _, stderr = sweep.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        sweep.kill()
        raise AssertionError(f"the sweep did not stop within 60 s of SIGINT; its stderr:\n{sweep.communicate()[1][-3000:]}")
    assert sweep.returncode == 130 and "rerun the same command" in stderr, (sweep.returncode, stderr[-3000:])
    assert len(Store(store_path).done_keys()) == 4  # lqr's 2 protocols x 2 seeds; not the interrupted sleeper


def test_compare_prints_intervals_the_difference_and_the_probability_of_improvement():
    result = run_cli("compare", "model-based", "dqn", "--task", "drone-mapping-v0")
    assert result.returncode == 0, result.stderr
    assert "P(model-based better than dqn) = " in result.stdout and "difference of means" in result.stdout
    typo = run_cli("compare", "model-based", "dqm", "--task", "drone-mapping-v0")
    assert typo.returncode == 2 and "did you mean 'dqn'" in typo.stderr


def test_runs_filters_by_protocol_and_budget(tmp_path):
    store = str(tmp_path / "s.sqlite")
    assert run_cli("evaluate", "--plugin", "lqr", "--task", "noisy-cartpole-v0", "--budget", "smoke",
                   "--store", store).returncode == 0
    listed = run_cli("runs", "--store", store, "--protocol", "noisy", "--budget", "smoke")
    assert "noisy-cartpole-v0/noisy/lqr/smoke/" in listed.stdout and "/noiseless/" not in listed.stdout
    assert "/lqr/" not in run_cli("runs", "--store", store, "--budget", "paper").stdout


def test_dry_run_estimates_a_cell_from_cpu_time_capped_by_wall_time():
    """A recorded run's time on a core of its own (`estimates.cell_time`): its CPU time, since a paused or
    crowded run's wall time is long; its wall time where its processes ran side by side (CPU time above wall),
    and for records made before CPU time was counted."""
    from benchsuite.estimates import Estimator

    cell = planning.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 3)
    head = cell.key.rsplit("/", 1)[0]

    def run(seed, wall, cpu):
        return {"key": f"{head}/seed{seed}", "task": cell.task, "algorithm": cell.algorithm, "budget": cell.budget,
                "fingerprint": cell.fingerprint, "train_steps": 0, "hyperparameters": cell.hyperparameters(),
                "provenance": {"wall_time_s": wall, **({} if cpu is None else {"cpu_time_s": cpu})}}

    paused, side_by_side, older = run(0, 900.0, 300.0), run(1, 200.0, 350.0), run(2, 250.0, None)
    estimate = Estimator([paused, side_by_side, older]).estimate(cell, 0)
    assert (estimate.seconds, estimate.runs, estimate.basis) == (250.0, 3, "this protocol")  # median of 300, 200, 250
