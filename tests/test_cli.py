"""The command line as a user types it."""

import json
import os
import subprocess
import sys
import textwrap

from helpers import ROOT, run_cli, write_files


def test_list_tasks_shows_the_cartpole():
    result = run_cli("list", "tasks")
    assert result.returncode == 0 and "noisy-cartpole-v0" in result.stdout


def test_list_imports_neither_torch_nor_mujoco_nor_gymnasium():
    code = ("import sys; from benchsuite.cli import main; main(['list']); "
            "print(sorted(m for m in ('torch', 'mujoco', 'gymnasium', 'stable_baselines3') if m in sys.modules))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip().endswith("[]")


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
    assert "noisy-cartpole-v0/noisy/lqr/smoke/seed0" in listing.stdout
    shown = run_cli("runs", "show", "noisy-cartpole-v0/noisy/lqr/smoke/seed0", "--store", str(store_path))
    assert json.loads(shown.stdout)["status"] == "ok"
    missing = run_cli("runs", "show", "noisy-cartpole-v0/noisy/lqr/smoke/seed9", "--store", str(store_path))
    assert missing.returncode == 2 and "did you mean" in missing.stderr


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
    assert "| `paper` | noiseless: 100000, noisy: 200000 | 3 | 10 |" in card
    assert "| noisy | pd-sac | 165.6 | 46.9 | 3 |" in card


def test_committed_task_cards_are_current():
    from benchsuite import plugins

    for task in plugins.suite().tasks.ids():
        card = run_cli("show", task).stdout
        assert (ROOT / "docs" / "tasks" / f"{task}.md").read_text() == card, \
            f"regenerate: benchsuite show {task} > docs/tasks/{task}.md"


def test_sweep_killed_with_sigkill_resumes_with_only_the_missing_cells(store_path):
    import signal
    import time

    from benchsuite.store import Store

    args = [os.path.join(os.path.dirname(sys.executable), "benchsuite"),
            "evaluate", "-p", "sac,lqr", "-t", "noisy-cartpole-v0", "-b", "smoke", "--store", str(store_path)]
    sweep = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (store_path.exists() and Store(store_path).done_keys()):
        time.sleep(0.2)
    os.killpg(sweep.pid, signal.SIGKILL)
    sweep.wait()
    before = Store(store_path).done_keys()
    assert 1 <= len(before) < 4
    resumed = run_cli(*args[1:])
    assert resumed.returncode == 0 and f"{len(before)} cell(s) already recorded" in resumed.stderr
    assert len(Store(store_path).done_keys()) == 4


SLEEPER_DISTRIBUTION = {  # an algorithm whose cell announces itself, then never ends
    "sleeper-0.1.dist-info/METADATA": "Metadata-Version: 2.1\nName: sleeper\nVersion: 0.1\n",
    "sleeper-0.1.dist-info/entry_points.txt": "[benchsuite]\nsleeper = sleeper\n",
    "sleeper.py": textwrap.dedent("""
        import os, pathlib, time
        from benchsuite import AlgorithmSpec, hookimpl

        @hookimpl
        def benchsuite_register_algorithms(register):
            register(AlgorithmSpec("sleeper", train="sleeper:train", trains=False))

        def train(ctx):
            pathlib.Path(os.environ["SLEEPER_STARTED"]).touch()
            time.sleep(600)
    """),
}


def test_ctrl_c_stops_the_sweep_with_130_and_keeps_what_was_recorded(tmp_path, store_path):
    import signal
    import time

    from benchsuite.store import Store

    started = tmp_path / "sleeper-started"
    args = [os.path.join(os.path.dirname(sys.executable), "benchsuite"), "evaluate", "-p", "lqr,sleeper",
            "-t", "noisy-cartpole-v0", "-b", "smoke", "--seeds", "2", "--store", str(store_path)]
    # 4 lqr cells (2 protocols x 2 seeds), then the sleeper's: the sweep cannot end before the Ctrl-C.
    # pytest-xdist workers ignore SIGINT, and an ignored signal is inherited: restore the default.
    env = {**os.environ, "PYTHONPATH": str(write_files(tmp_path / "dist", SLEEPER_DISTRIBUTION)),
           "SLEEPER_STARTED": str(started)}
    sweep = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env,
                             preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and not started.exists() and sweep.poll() is None:
        time.sleep(0.1)
    sweep.send_signal(signal.SIGINT)
    _, stderr = sweep.communicate(timeout=60)
    assert sweep.returncode == 130 and "rerun the same command" in stderr, (sweep.returncode, stderr[-3000:])
    assert len(Store(store_path).done_keys()) == 4  # every lqr cell; the interrupted sleeper's is not recorded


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
    assert "noisy-cartpole-v0/noisy/lqr/smoke/seed0" in listed.stdout and "/noiseless/" not in listed.stdout
    assert "/lqr/" not in run_cli("runs", "--store", store, "--budget", "paper").stdout
