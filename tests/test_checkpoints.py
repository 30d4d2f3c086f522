"""Resumable training (`evaluate --checkpoint-every`): a cell killed mid-training continues from its
last checkpoint, with its learning curve and its record saying where it resumed; the state of an SB3
model survives the round trip through the safe formats; a checkpoint that cannot be read is set
aside and the cell starts afresh."""

import json
import os
import signal

import numpy as np
import pytest
import torch

from benchsuite import planning, plugins, runner, sb3
from benchsuite.cell import run_cell
from benchsuite.sb3 import state as sb3_state
from benchsuite.checkpoints import Checkpoints, CheckpointSettings
from benchsuite.contexts import context_sets
from benchsuite.hyperparams import hyperparameters
from benchsuite.results import validate
from benchsuite.training import TrainContext

CELL = planning.Cell("noisy-cartpole-v0", "noisy", "sac", "smoke", 0)


class Killed(Exception):
    """Stands for the SIGKILL that ends a cell mid-training."""


def _killed_at(steps: int):
    def send(message):
        if message[0] == "progress" and message[1] >= steps:
            raise Killed(f"killed at {message[1]} steps")
    return send


@pytest.fixture
def settings(tmp_path, monkeypatch):
    monkeypatch.setattr("benchsuite.cell.PROGRESS_INTERVAL", 0.0)  # a progress message every step
    return CheckpointSettings(tmp_path / "checkpoints", every_s=0.0)  # a checkpoint at every chance


def test_a_killed_cell_resumes_from_its_checkpoint_and_says_so(settings):
    first = run_cell(CELL, _killed_at(200), checkpoints=settings)
    assert first["status"] == "failed" and "Killed" in first["error"]
    saved = settings.for_cell(CELL.key).load()
    assert 150 <= saved.steps <= 200 and [p["step"] for p in saved.suite["curve"]] == [150]

    progress = []
    again = run_cell(CELL, lambda m: progress.append(m[1]) if m[0] == "progress" else None, checkpoints=settings)
    assert again["status"] == "ok", again["error"]
    assert again["provenance"]["resumed_at_steps"] == [saved.steps]
    assert min(progress) > saved.steps and max(progress) == 300  # training went on from there, not from 0
    assert [p["step"] for p in again["curve"]] == [150, 300]  # the point from before the kill is kept, once
    assert again["provenance"]["wall_time_s"] >= saved.elapsed_s
    assert 0 < saved.cpu_s <= again["provenance"]["cpu_time_s"]  # the earlier try's CPU time counts too
    assert not settings.for_cell(CELL.key).folder.exists()  # done: nothing left to resume


def test_a_sweep_whose_worker_is_sigkilled_mid_training_resumes_the_cell(settings, monkeypatch):
    save = Checkpoints.save

    def save_then_die(self, steps, **parts):
        save(self, steps, **parts)
        if steps >= 150:
            os.kill(os.getpid(), signal.SIGKILL)

    monkeypatch.setattr(Checkpoints, "save", save_then_die)  # the forked worker inherits it
    records = []
    runner.execute([CELL], records.append, checkpoints=settings)
    assert records[0]["status"] == "failed" and "killed by signal 9" in records[0]["error"]
    saved = settings.for_cell(CELL.key).load()
    monkeypatch.setattr(Checkpoints, "save", save)
    runner.execute([CELL], records.append, checkpoints=settings)
    assert records[1]["status"] == "ok" and records[1]["provenance"]["resumed_at_steps"] == [saved.steps] == [150]


def test_a_paused_cell_counts_its_cpu_time_not_the_pause(monkeypatch):
    """A chain stopped while tests run (SIGSTOP) or a crowded core makes a cell's wall time long; its CPU time,
    which `--dry-run` estimates from (`estimates.cell_time`), leaves the pause out."""
    import time

    from benchsuite.estimates import cell_time

    def send(message):
        if message[0] == "progress" and not paused:  # both processes wait: the evaluator here, the plugin for it
            paused.append(time.sleep(1.5))
    paused = []
    record = run_cell(CELL, send)
    wall, cpu = record["provenance"]["wall_time_s"], record["provenance"]["cpu_time_s"]
    assert record["status"] == "ok" and paused and 0 < cpu < wall - 1.0 and cell_time(record["provenance"]) == cpu


def test_a_checkpoint_whose_cpu_time_is_no_count_leaves_the_record_without_one(settings):
    """The plugin's process writes the checkpoint: a CPU time there that is no count of seconds (or none, from
    before the suite counted it) is unknown for the whole cell, never a crash or a bad record."""
    run_cell(CELL, _killed_at(200), checkpoints=settings)
    saves = settings.for_cell(CELL.key)
    state_file = saves.folder / (saves.folder / "latest").read_text().strip() / "state.json"
    state = json.loads(state_file.read_text())
    for forged in (float("nan"), float("inf"), -1.0, "12", True, [], None):
        state_file.write_text(json.dumps({**state, "cpu_s": forged}))
        assert saves.load().cpu_s is None, forged
    again = run_cell(CELL, checkpoints=settings)
    assert again["status"] == "ok" and again["provenance"]["resumed_at_steps"]
    assert again["provenance"]["cpu_time_s"] is None
    assert "cpu_time_s" not in validate(again)["provenance"]


def test_a_resumed_summary_whose_cpu_time_is_no_count_is_unknown():
    """The plugin's process sends the summary of the checkpoint it resumed: a CPU time there that is no count
    of seconds leaves the cell's CPU time unknown, not a crash when its record is made."""
    from benchsuite.cell import _Curve

    for forged in ("x", float("nan"), -3, [1]):
        curve = _Curve(0.0, 0.0)
        curve.resume({"steps": 5, "elapsed_s": 1.0, "cpu_s": forged, "suite": {}})
        assert curve.cpu_before is None, forged


def test_without_checkpoints_nothing_is_resumed():
    record = run_cell(CELL)
    assert record["status"] == "ok" and record["provenance"]["resumed_at_steps"] == []


def test_a_checkpoint_that_cannot_be_read_is_set_aside_with_a_warning(settings):
    run_cell(CELL, _killed_at(200), checkpoints=settings)
    folder = settings.for_cell(CELL.key).folder
    (folder / (folder / "latest").read_text() / "tensors.pt").write_bytes(b"truncated")
    warnings = []
    record = run_cell(CELL, lambda m: warnings.append(m[1]) if m[0] == "warning" else None, checkpoints=settings)
    assert record["status"] == "ok" and record["provenance"]["resumed_at_steps"] == []
    assert len(warnings) == 1 and "cannot be read" in warnings[0] and "starting afresh" in warnings[0]


def test_a_kill_during_a_save_leaves_the_previous_checkpoint(tmp_path):
    saves = Checkpoints(tmp_path / "cell", every_s=0.0)
    saves.save(10, tensors={"w": torch.ones(3)}, arrays={"a": np.arange(4)}, meta={"n": 1})
    (tmp_path / "cell" / "step-20").mkdir()  # a later save that died before `latest` pointed at it
    (tmp_path / "cell" / "step-20" / "tensors.pt").write_bytes(b"half")
    saved = saves.load()
    assert saved.steps == 10 and saved.tensors["w"].tolist() == [1.0, 1.0, 1.0] and saved.meta == {"n": 1}
    assert saved.arrays["a"].tolist() == [0, 1, 2, 3]


def _context(algorithm: str, steps: int, **hp) -> TrainContext:
    task, spec = plugins.get_task("noisy-cartpole-v0"), plugins.get_algorithm(algorithm)
    protocol = task.protocol("noisy")
    return TrainContext(task=task, protocol=protocol, algorithm=spec, budget=task.budget("smoke"), seed=0,
                        steps=steps, contexts=context_sets(task, protocol).train,
                        hyperparameters={**hyperparameters(spec, task.id), **hp})


@pytest.mark.parametrize("algorithm, hp", [("ppo", {"n_steps": 64, "batch_size": 32, "normalize": True}),
                                           ("sac", {"learning_starts": 50})])
def test_an_sb3_model_round_trips_through_a_checkpoint(tmp_path, algorithm, hp):
    from stable_baselines3 import PPO, SAC

    cls = {"ppo": PPO, "sac": SAC}[algorithm]

    def model(ctx):
        hp = sb3.hyperparameters(ctx)
        env = sb3.vec_env(ctx, hp.pop("n_envs", 1), normalize=hp.pop("normalize", False))
        return cls("MlpPolicy", env, seed=0, device="cpu", **hp)

    trained = model(_context(algorithm, 128, **hp))
    trained.learn(128)
    saves = Checkpoints(tmp_path / algorithm, every_s=0.0)
    saves.save(trained.num_timesteps, **sb3_state.state(trained))
    fresh = model(_context(algorithm, 128, **hp))
    assert sb3_state.restore(fresh, saves.load()) == trained.num_timesteps == 128
    for name in fresh._get_torch_save_params()[0]:
        assert json.dumps(_plain(fresh, name)) == json.dumps(_plain(trained, name)), name
    if hp.get("normalize"):
        assert np.array_equal(fresh.get_env().obs_rms.mean, trained.get_env().obs_rms.mean)
        assert fresh.get_env().obs_rms.count == trained.get_env().obs_rms.count
    if algorithm == "sac":
        assert fresh.replay_buffer.pos == trained.replay_buffer.pos == 128
        assert np.array_equal(fresh.replay_buffer.observations[:128], trained.replay_buffer.observations[:128])
        assert torch.equal(fresh.log_ent_coef, trained.log_ent_coef) and fresh._n_updates == trained._n_updates


def _plain(model, name: str):
    """A state dict as nested lists, to compare two of them whole."""
    from operator import attrgetter

    def plain(value):
        if isinstance(value, torch.Tensor):
            return value.tolist()
        if isinstance(value, dict):
            return {str(k): plain(v) for k, v in value.items()}
        if isinstance(value, (list, tuple)):
            return [plain(v) for v in value]
        return value

    return plain(attrgetter(name)(model).state_dict())
