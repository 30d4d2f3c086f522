"""Private evaluation splits (issue 20): a secret draws other evaluation contexts and episode seeds, records name
the split by a hash, the leaderboard shows the split's rows apart, and the secret never reaches a plugin's process."""

import json
import os
import subprocess
from pathlib import Path

import pytest

from benchsuite import planning, plugins, sandbox, splits
from benchsuite.cell import run_cell
from benchsuite.contexts import context_sets
from benchsuite.errors import BenchsuiteError
from benchsuite.leaderboard.markdown import render_markdown
from benchsuite.leaderboard.rows import build_rows
from benchsuite.store import Store
from helpers import BIN

SECRET = "a-test-secret-that-is-long-enough-0042"
HOSTILE = Path(__file__).parent / "data" / "hostile_plugins"


def _held(secret: str = SECRET) -> str:
    return splits.hold(splits.from_secret(secret)).name


def test_a_private_split_draws_other_evaluation_contexts_from_the_same_ranges_and_the_same_training_contexts():
    task = plugins.get_task("cheetah-v0")
    protocol = task.protocol("train-to-test")
    public, private = context_sets(task, protocol), context_sets(task, protocol, _held())
    assert private.train == public.train and private.train_hash == public.train_hash
    assert private.eval != public.eval and private.eval_hash != public.eval_hash
    for context in private.eval:
        for p in task.context_space.parameters:
            assert p.test[0] <= context[p.name] <= p.test[1]
    assert context_sets(task, protocol, _held(SECRET + "!")).eval != private.eval
    assert splits.from_secret(SECRET) == splits.from_secret(f"  {SECRET}\n")  # as read from a file


def test_a_private_cell_is_recorded_under_its_split_with_other_episodes_and_never_with_the_secret():
    name = _held()
    public = run_cell(planning.Cell("noisy-cartpole-v1", "noisy", "lqr", "smoke", 0))
    private = run_cell(planning.Cell("noisy-cartpole-v1", "noisy", "lqr", "smoke", 0, split=name))
    assert public["status"] == private["status"] == "ok"
    assert private["eval_split"] == name and private["key"] == f"{public['key']}@{name}" and "eval_split" not in public
    assert private["train_contexts_hash"] == public["train_contexts_hash"]
    assert [e["ret"] for e in private["episodes"]] != [e["ret"] for e in public["episodes"]]  # other noise seeds
    assert SECRET not in json.dumps(private)


def test_a_process_without_the_secret_cannot_score_a_private_split_and_short_secrets_are_refused():
    with pytest.raises(BenchsuiteError, match="does not hold the secret of evaluation split 'private-0123456789ab'"):
        splits.words("private-0123456789ab")
    with pytest.raises(BenchsuiteError, match="needs at least 16"):
        splits.from_secret("short")


def test_the_leaderboard_shows_a_private_splits_rows_apart():
    name = _held()
    records = [run_cell(planning.Cell("noisy-cartpole-v1", "noisy", a, "smoke", 0, split=s))
               for a in ("lqr", "random") for s in ("", name)]
    rows = build_rows(records)
    assert [(r.name, r.split) for r in rows if r.protocol == "noisy" and not r.published] == [
        ("lqr", ""), ("random", ""), (f"lqr [{name}]", name), (f"random [{name}]", name)]
    text = render_markdown(rows, len(records))
    assert f"### protocol `noisy`, private evaluation split `{name}`" in text and "private evaluation split (" in text
    assert "private" not in render_markdown(build_rows(records[::2]), 2)


CONTROL = """
import importlib.util, sys
from benchsuite import splits
spec = importlib.util.spec_from_file_location("seeker", sys.argv[1])
seeker = importlib.util.module_from_spec(spec)
spec.loader.exec_module(seeker)
secret = sys.stdin.read()  # not on the command line or in the environment: only in memory
wire = splits.to_wire(splits.hold(splits.from_secret(secret)).name)
seeker.dump(sys.argv[2])
"""


def _dump_contains(path: Path, needles: dict[str, bytes]) -> list[str]:
    data = path.read_bytes()
    return [what for what, needle in needles.items() if needle in data]


def test_the_secret_reaches_no_plugin_process_memory_environment_or_command_line(tmp_path):
    """tests/data/hostile_plugins' secret-seeker dumps its environment, command line, its parent's, and every
    writable page of its memory; neither the secret nor the key the evaluator holds is in there. The control: the
    same dump, in a fork of a process that holds them, finds both."""
    name = _held()
    needles = {"secret": SECRET.encode(), "key": splits.to_wire(name)}
    control = tmp_path / "control.dump"
    subprocess.run([str(BIN / "python"), "-c", CONTROL, str(HOSTILE / "hostile_plugins" / "secret_seeker.py"),
                    str(control)], input=SECRET, text=True, check=True, timeout=120)
    assert _dump_contains(control, needles) == ["secret", "key"]

    marker, store = tmp_path / "seeker", tmp_path / "store.sqlite"
    env = {**os.environ, splits.VARIABLE: SECRET, "HOSTILE_MARKER": str(marker), sandbox.WRITABLE: str(tmp_path),  # the marker's folder
           "PYTHONPATH": os.pathsep.join(filter(None, [str(HOSTILE), os.environ.get("PYTHONPATH")]))}
    sweep = subprocess.run([str(BIN / "benchsuite"), "evaluate", "--plugin", "lqr,secret-seeker", "--task",
                            "noisy-cartpole-v1", "--protocol", "noisy", "--budget", "smoke", "--store", str(store)],
                           env=env, capture_output=True, text=True, timeout=600)
    assert sweep.returncode == 0, sweep.stderr[-2000:]
    records = {r["algorithm"]: r for r in Store(store).runs()}
    assert {r["status"] for r in records.values()} == {"ok"} and {r["eval_split"] for r in records.values()} == {name}
    dumps = sorted(tmp_path.glob("seeker.*.dump"))
    assert len(dumps) == 1 and dumps[0].stat().st_size > 10**6
    assert _dump_contains(dumps[0], needles) == []


def test_an_oracle_that_mirrors_the_evaluation_envs_is_not_run_on_a_private_split():
    """It would be sent the private split's contexts and seeds (`RemotePolicy.mirror`)."""
    name = _held()
    private = planning.plan(["expert", "random"], ["drone-mapping-v0"], budget="smoke", seeds=[0], split=name)
    assert [a for a, _, _ in private.incompatible] == ["expert"] and "run it on the public split" in private.incompatible[0][2]
    assert {c.algorithm for c in private.cells} == {"random"} and all(c.split == name for c in private.cells)
    assert {c.algorithm for c in planning.plan(["expert"], ["drone-mapping-v0"], budget="smoke", seeds=[0]).cells} == {"expert"}
