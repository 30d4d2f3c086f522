"""Stored policies (`artifacts`) and `benchsuite rescore`: a run keeps its final policy as safetensors and
JSON, the record holds their hashes, and a rescored run replays the original evaluation exactly."""

import json

import numpy as np
import pytest
from helpers import ConstantPolicy, add_algorithm, run_cli

from benchsuite import artifacts, planning
from benchsuite.artifacts import Artifact, ArtifactError
from benchsuite.cell import run_cell
from benchsuite.results import read_jsonl, validate
from benchsuite.store import Store

PPO_CELL = planning.Cell("cheetah-v0", "train-to-test", "ppo", "smoke", 0)


@pytest.fixture(scope="module")
def stored_ppo(tmp_path_factory):
    """A smoke PPO run on cheetah (VecNormalize statistics included), its policy stored."""
    folder = tmp_path_factory.mktemp("policies")
    return run_cell(PPO_CELL, policy_dir=folder), folder


def test_a_run_stores_its_policy_and_its_record_holds_the_files_hashes(stored_ppo):
    record, folder = stored_ppo
    assert record["status"] == "ok" and validate(record)["policy"] == record["policy"]
    name = record["policy"]["name"]
    meta = json.loads((folder / f"{name}.json").read_text())
    assert meta["kind"] == "sb3" and meta["normalizer"]["keys"] is None  # cheetah's PPO trains behind VecNormalize
    assert (folder / f"{name}.safetensors").read_bytes()[:8] != b"\x80\x04\x95"  # not a pickle
    stored = artifacts.read(folder, record["policy"])
    assert {"obs_rms.mean", "obs_rms.var"} <= set(stored.arrays)


def test_rescoring_a_stored_policy_on_its_own_protocol_replays_its_episodes(stored_ppo):
    record, folder = stored_ppo
    cell = planning.rescore_source(record, "train-to-test", folder)
    again = run_cell(cell)
    assert again["status"] == "ok", again.get("error")
    assert again["episodes"] == record["episodes"] and again["metrics"] == record["metrics"]
    assert again["key"] == record["key"] + "/from-train-to-test" and again["curve"] == []
    assert again["rescored_from"]["key"] == record["key"]
    for field in planning.TRAINING_FIELDS:
        assert again[field] == record[field], field
    validate(again)


def test_rescoring_on_another_protocol_evaluates_that_protocols_contexts(stored_ppo):
    record, folder = stored_ppo
    again = run_cell(planning.rescore_source(record, "train-to-train", folder))
    assert again["status"] == "ok" and again["protocol"] == "train-to-train"
    assert again["eval_contexts_hash"] != record["eval_contexts_hash"]
    assert again["train_contexts_hash"] == record["train_contexts_hash"]  # where the policy trained


def test_a_changed_policy_file_is_refused_and_fails_only_its_rescore(stored_ppo, tmp_path):
    record, folder = stored_ppo
    name = record["policy"]["name"]
    for suffix in (".safetensors", ".json"):
        (tmp_path / f"{name}{suffix}").write_bytes((folder / f"{name}{suffix}").read_bytes())
    meta = json.loads((tmp_path / f"{name}.json").read_text())
    meta["deterministic"] = False
    (tmp_path / f"{name}.json").write_text(json.dumps(meta))
    with pytest.raises(ArtifactError, match="changed since its run"):
        artifacts.read(tmp_path, record["policy"])
    again = run_cell(planning.rescore_source(record, "train-to-test", tmp_path))
    assert again["status"] == "failed" and "changed since its run" in again["error"]


def test_an_sb3_artifact_names_only_torch_and_sb3_classes(tmp_path):
    stored = Artifact({}, {"kind": "sb3", "prefix": "", "class": "os:system", "kwargs": {"dict": {}},
                           "deterministic": True, "normalizer": None})
    ref = artifacts.write(stored, tmp_path, "evil")
    with pytest.raises(ArtifactError, match="only classes of torch and stable-baselines3"):
        artifacts.policy_from(artifacts.read(tmp_path, ref))


@pytest.mark.parametrize("name", ["torch.utils.data:DataLoader", "torch.package:PackageImporter",
                                  "stable_baselines3.common.buffers:ReplayBuffer"])
def test_an_sb3_artifact_names_only_modules_and_optimizers(name):
    stored = Artifact({}, {"kind": "sb3", "prefix": "", "class": name, "kwargs": {"dict": {}}, "deterministic": True,
                           "normalizer": None})
    with pytest.raises(ArtifactError, match="which is not a torch module or optimizer"):
        artifacts.sb3_policy(stored)


@pytest.mark.parametrize("algorithm, env_id, critic", [
    ("PPO", "Pendulum-v1", "value_net."), ("SAC", "Pendulum-v1", "critic."), ("TD3", "Pendulum-v1", "actor_target."),
    ("DQN", "CartPole-v1", "q_net_target."),
])
def test_an_sb3_artifact_stores_what_acting_reads_and_acts_as_the_policy_did(tmp_path, algorithm, env_id, critic):
    """The critic (value, Q and target networks) and a second name of a shared module are not stored; the
    rebuilt policy's actions are the original's, bit for bit."""
    import gymnasium
    import stable_baselines3

    from benchsuite.sb3 import SB3Policy

    env = gymnasium.make(env_id)
    model = getattr(stable_baselines3, algorithm)("MlpPolicy", env, seed=0, device="cpu")
    original = SB3Policy(model)
    stored = artifacts.read(tmp_path, artifacts.write(original.artifact(), tmp_path, "p"))
    assert not any(k.startswith(f"policy.{critic}") for k in stored.arrays)
    weights = sum(v.nbytes for k, v in stored.arrays.items() if k.startswith("policy."))
    assert weights < sum(t.numel() * t.element_size() for t in model.policy.state_dict().values())
    rebuilt = artifacts.policy_from(stored)
    obs = np.stack([env.observation_space.sample() for _ in range(64)])
    assert np.array_equal(rebuilt.act(obs), original.act(obs))


def test_an_sb3_artifact_without_a_weight_its_class_acts_with_is_refused(tmp_path):
    import gymnasium
    from stable_baselines3 import PPO

    from benchsuite.sb3 import SB3Policy

    stored = SB3Policy(PPO("MlpPolicy", gymnasium.make("Pendulum-v1"), device="cpu")).artifact()
    del stored.arrays["policy.action_net.weight"]
    with pytest.raises(ArtifactError, match="lacks weights its class acts with: \\['action_net.weight'\\]"):
        artifacts.sb3_policy(stored)
    stored.meta["not_stored"] = "value_net."
    with pytest.raises(ArtifactError, match="not_stored must be a list"):
        artifacts.sb3_policy(stored)
    stored.arrays["policy.action_net.weight"] = np.zeros((3, 3), np.float32)
    with pytest.raises(ArtifactError, match="weights do not fit its class .*size mismatch for action_net.weight"):
        artifacts.sb3_policy(stored)


@pytest.mark.parametrize("bad, message", [
    ("not an artifact", "must return an Artifact"),
    (Artifact({"w": np.zeros(3, dtype=object)}, {"kind": "plugin"}), "not a numeric numpy array"),
    (Artifact({}, {}), "must name its kind"),
    (Artifact({"w": np.zeros(artifacts.MAX_BYTES // 8 + 1)}, {"kind": "plugin"}), "over the"),
])
def test_a_plugins_bad_artifact_is_a_warning_and_its_run_stays_ok(tmp_path, bad, message):
    class Stores(ConstantPolicy):
        def artifact(self):
            return bad

    add_algorithm("stores", lambda ctx: Stores(0.0), trains=False)
    messages = []
    record = run_cell(planning.Cell("noisy-cartpole-v0", "noiseless", "stores", "smoke", 0), messages.append,
                      policy_dir=tmp_path)
    assert record["status"] == "ok" and "policy" not in record
    assert [kind for kind, _ in messages] == ["warning"] and message in messages[0][1]


def test_fixed_controllers_store_theirs_and_a_policy_that_cannot_be_stored_has_none(tmp_path):
    add_algorithm("constant", lambda ctx: ConstantPolicy(0.0), trains=False)
    lqr = run_cell(planning.Cell("noisy-cartpole-v0", "noiseless", "lqr", "smoke", 0), policy_dir=tmp_path)
    constant = run_cell(planning.Cell("noisy-cartpole-v0", "noiseless", "constant", "smoke", 0),
                        policy_dir=tmp_path)
    assert json.loads((tmp_path / f"{lqr['policy']['name']}.json").read_text())["kind"] == "linear"
    assert constant["status"] == "ok" and "policy" not in constant


def test_cli_rescore_records_once_exports_policies_and_leaves_rows_alone(tmp_path):
    store = tmp_path / "s.sqlite"
    assert run_cli("evaluate", "-p", "lqr,sac", "-t", "noisy-cartpole-v0", "--protocol", "noisy", "-b", "smoke",
                   "--seeds", "1", "--store", str(store)).returncode == 0
    done = run_cli("rescore", "--protocol", "noiseless", "--store", str(store))
    assert done.returncode == 0, done.stderr
    records = {r["key"]: r for r in Store(store).runs()}
    rescored = [r for r in records.values() if r.get("rescored_from")]
    assert len(rescored) == 2 and all(r["key"].endswith("/from-noisy") and r["protocol"] == "noiseless"
                                      for r in rescored)
    again = run_cli("rescore", "--protocol", "noiseless", "--store", str(store))
    assert again.returncode == 0 and "already in" in again.stderr  # an interrupted rescore resumes
    out = tmp_path / "board" / "results"
    assert run_cli("export", "--store", str(store), "--out", str(out)).returncode == 0
    exported = read_jsonl(out / "noisy-cartpole-v0.jsonl")
    for r in exported:
        artifacts.read(tmp_path / "board" / "policies", r["policy"])  # copied whole
    bare = tmp_path / "bare" / "results"
    assert run_cli("export", "--no-policies", "--store", str(store), "--out", str(bare)).returncode == 0
    assert read_jsonl(bare / "noisy-cartpole-v0.jsonl") == exported and not (tmp_path / "bare" / "policies").exists()
    none = run_cli("rescore", "--protocol", "noiseless", "--results", str(bare), "--store", str(tmp_path / "t.sqlite"))
    assert none.returncode == 2 and "stored policy is not in" in none.stderr and "nothing to rescore" in none.stderr
    board = run_cli("leaderboard", "--results", str(out), "--out", str(tmp_path / "board"))
    assert board.returncode == 0, board.stderr
    table = json.loads((tmp_path / "board" / "leaderboard.json").read_text())
    ours = [r for r in table if not r["published"]]
    assert sorted((r["protocol"], r["seeds"]) for r in ours) == [("noisy", 1), ("noisy", 1)]  # no row of rescores


def test_cli_rescore_names_an_unknown_protocol_with_the_fix(tmp_path):
    store = tmp_path / "s.sqlite"
    assert run_cli("evaluate", "-p", "lqr", "-t", "noisy-cartpole-v0", "--protocol", "noisy", "-b", "smoke",
                   "--seeds", "1", "--store", str(store)).returncode == 0
    bad = run_cli("rescore", "--protocol", "noisless", "--store", str(store))
    assert bad.returncode == 2 and "did you mean 'noiseless'" in bad.stderr


def test_lqg_stores_its_filter_and_replays_its_noisy_episodes(tmp_path):
    record = run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "lqg", "smoke", 0), policy_dir=tmp_path)
    assert json.loads((tmp_path / f"{record['policy']['name']}.json").read_text())["kind"] == "plugin"
    again = run_cell(planning.rescore_source(record, "noisy", tmp_path))
    assert again["status"] == "ok" and again["episodes"] == record["episodes"]
