"""The rma plugin: its pieces behave as RMA/000 specify, and all three variants run end to end."""

import numpy as np
import pytest
import torch as th
from benchsuite_rma.agent import (AdaptationModule, History, PrivilegedHistory, Settings, Student, Switching, fit,
                                  load_policy, train)

from benchsuite import artifacts, plugins, sb3
from benchsuite.store import Store
from benchsuite.contexts import context_sets
from benchsuite.hyperparams import hyperparameters
from benchsuite.testing import run_cli, run_smoke
from benchsuite.training import TrainContext


def cheetah_ctx(algorithm="rma", steps=1024, table=""):
    task, spec = plugins.get_task("cheetah-v0"), plugins.get_algorithm(algorithm)
    protocol = task.protocol("train-to-test")
    return TrainContext(task=task, protocol=protocol, algorithm=spec, budget=task.budget("smoke"), seed=0,
                        steps=steps, contexts=context_sets(task, protocol).train,
                        hyperparameters=hyperparameters(spec, task.id, table))


def test_history_keeps_the_last_k_entries_newest_last_and_clears_per_episode():
    history = History(n=2, k=3, n_entry=2)
    for t in range(1, 5):
        history.push(np.full((2, 1), t), np.full((2, 1), -t))
    assert history.buffer[0, :, 0].tolist() == [2, 3, 4] and history.buffer[0, -1].tolist() == [4, -4]
    history.clear([1])
    history.push(np.array([[9.0]]), np.array([[0.0]]), rows=[1])
    assert history.buffer[1].tolist() == [[0, 0], [0, 0], [9, 0]] and history.buffer[0, -1].tolist() == [4, -4]


def test_adaptation_module_has_rmas_shape_and_learns_a_regression():
    th.manual_seed(0)
    phi = AdaptationModule(n_entry=4, k=50, z_dim=8, embedding=32)
    assert [m.kernel_size[0] for m in phi.convs if isinstance(m, th.nn.Conv1d)] == [8, 5, 5]
    history = th.zeros(1, 50, 4)
    newest = history.clone()
    newest[0, -1] = 1.0
    assert not th.equal(phi(history)[0], phi(newest)[0])  # the strided windows reach the newest entry
    rng = np.random.default_rng(0)
    contexts = rng.uniform(size=(512, 3)).astype(np.float32)
    histories = np.repeat(contexts[:, None, :], 50, axis=1) @ rng.normal(size=(3, 4)).astype(np.float32)
    mu = th.nn.Linear(3, 8)
    settings = Settings(adaptation_epochs=1)
    optimizer = th.optim.Adam(phi.parameters(), lr=1e-3)
    first = fit(phi, optimizer, mu, histories, contexts, settings)
    for _ in range(30):
        last = fit(phi, optimizer, mu, histories, contexts, settings)
    assert last < first / 5


def test_bad_settings_fail_with_the_fix():
    with pytest.raises(ValueError, match="use one of"):
        Settings.split({"variant": "dreamer"})
    with pytest.raises(ValueError, match="at least 40"):
        Settings.split({"history": 10})
    settings, rest = Settings.split({"history": 50, "n_steps": 512})
    assert settings.history == 50 and rest == {"n_steps": 512}


def test_training_observation_carries_previous_action_and_context_from_info():
    ctx = cheetah_ctx()
    settings = Settings()
    venv = sb3.vec_env(ctx, 2)
    phi = AdaptationModule(17 + 6, settings.history, settings.z_dim, settings.embedding)
    env = PrivilegedHistory(venv, 3, settings, phi)
    obs = env.reset()
    assert obs.shape == (2, 17 + 6 + 3) and not obs[:, 17:23].any()
    actions = np.full((2, 6), 0.5, dtype=np.float32)
    obs, rewards, dones, infos = env.step(actions)
    np.testing.assert_allclose(obs[:, 17:23], actions)
    np.testing.assert_allclose(obs[:, 23:], np.stack([info["privileged"] for info in infos]))
    np.testing.assert_allclose(env.history.buffer[:, -1], np.concatenate([obs[:, :17], actions], axis=1))
    assert len(env.histories) == 1 and env.contexts[0].shape == (2, 3)


def test_intrinsic_reward_is_the_scaled_entropy_drop_of_phis_estimate():
    th.manual_seed(0)  # phi's initial weights: with some, one entry moves its estimate by less than 1e-4
    ctx = cheetah_ctx()
    settings = Settings(intrinsic_scale=2.0)
    phi = AdaptationModule(17 + 6, settings.history, settings.z_dim, settings.embedding)
    plain, bonus = (PrivilegedHistory(sb3.vec_env(ctx, 1), 3, settings, phi) for _ in range(2))
    bonus.intrinsic_scale = settings.intrinsic_scale
    for env in plain, bonus:
        env.seed(0)
        env.reset()
    before = bonus.entropy.copy()
    action = np.zeros((1, 6), dtype=np.float32)
    _, reward, *_ = plain.step(action)
    _, reward_with_bonus, *_ = bonus.step(action)
    after = phi.estimate(bonus.history.buffer)[1]
    assert abs(before - after) > 1e-4  # the newest entry moves phi's estimate
    np.testing.assert_allclose(reward_with_bonus - reward, 2.0 * (before - after), rtol=1e-4)


def test_student_adapts_from_its_own_history_and_reset_clears_it():
    ctx = cheetah_ctx()
    steps = []
    ctx.on_progress = steps.append
    policy = train(ctx)
    assert isinstance(policy, Student) and steps[-1] >= 800
    policy.reset(3)
    obs = np.random.default_rng(0).normal(size=(3, 17))
    actions = policy.act(obs)
    assert actions.shape == (3, 6) and policy.history.buffer[:, -1].any()
    np.testing.assert_allclose(policy.a_prev, actions)
    policy.reset(3)
    assert not policy.history.buffer.any() and not policy.a_prev.any()


def test_switching_explores_while_the_information_gain_is_high():
    class Fixed:
        def __init__(self, value, gain):
            self.value, self.gain, self.committed = value, np.array(gain), None

        def reset(self, n): ...
        def propose(self, obs): return np.full((len(obs), 1), self.value)
        def commit(self, actions): self.committed = actions

    task, explore = Fixed(1.0, [0, 0]), Fixed(-1.0, [0.5, 0.01])
    actions = Switching(task, explore, threshold=0.05).act(np.zeros((2, 3)))
    assert actions[:, 0].tolist() == [-1.0, 1.0]
    assert task.committed is actions and explore.committed is actions


@pytest.mark.parametrize("variant", ["rma", "rma-intrinsic-reward", "rma-policy-change"])
def test_every_variant_trains_and_is_evaluated_on_plain_observations(variant):
    (record,) = run_smoke(variant, task="cheetah-v0", protocols=["train-to-test"])
    assert record["regime"] == "privileged-training" and record["curve"]
    assert record["hyperparameters"]["variant"] == plugins.get_algorithm(variant).overrides["variant"]


def test_rma_needs_privileged_training_information():
    reason = plugins.get_algorithm("rma").compatible(plugins.get_task("noisy-cartpole-v0"))
    assert "'privileged-training' regime" in reason


@pytest.mark.parametrize("algorithm", ["rma", "rma-policy-change"])
def test_the_same_seed_trains_the_same_weights_whatever_state_torch_was_in(algorithm):
    """phi is built before PPO seeds torch: its first weights come from the agent's seed, not from the
    global generator (which a fresh process seeds at random), so a rerun of a cell gives the same bits."""
    def weights(global_seed: int) -> list:
        th.manual_seed(global_seed)
        policy = train(cheetah_ctx(algorithm, steps=1024, table="zoo"))
        students = [policy] if isinstance(policy, Student) else [policy.task, policy.explore]
        return [t for s in students for t in [*s.phi.state_dict().values(), *s.policy.state_dict().values()]]

    first, again = weights(1), weights(2)
    assert len(first) == len(again) and all(th.equal(a, b) for a, b in zip(first, again))


def test_cli_records_an_rma_run(tmp_path):
    db = tmp_path / "runs.sqlite"
    result = run_cli("evaluate", "--plugin", "rma", "--task", "cheetah-v0", "--protocol", "train-to-test",
                     "--budget", "smoke", "--store", str(db))
    assert result.returncode == 0, result.stderr
    (row,) = Store(db).runs()
    assert row["algorithm"] == "rma" and row["status"] == "ok" and row["regime"] == "privileged-training"


def test_a_killed_rma_cell_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    """rma saves between phase-1 rollouts (512 steps on cheetah with the zoo table); a rerun continues from there."""
    from benchsuite import planning
    from benchsuite.cell import run_cell
    from benchsuite.checkpoints import CheckpointSettings

    class Killed(Exception):
        pass

    def kill_at(message):
        if message[0] == "progress" and message[1] >= killed_at:
            raise Killed

    monkeypatch.setattr("benchsuite.cell.PROGRESS_INTERVAL", 0.0)
    killed_at, saved_at = 600, 512
    settings, cell = CheckpointSettings(tmp_path, every_s=0.0), planning.Cell("cheetah-v0", "train-to-test", "rma", "smoke", 0,
                                                                            table="zoo")
    assert run_cell(cell, kill_at, checkpoints=settings)["status"] == "failed"
    assert settings.for_cell(cell.key).load().steps == saved_at
    progress = []
    record = run_cell(cell, lambda m: progress.append(m[1]) if m[0] == "progress" else None, checkpoints=settings)
    assert record["status"] == "ok", record["error"]
    assert record["provenance"]["resumed_at_steps"] == [saved_at] and min(progress) > saved_at


def test_policy_change_resumes_with_its_finished_task_agent_as_it_was(tmp_path):
    """2560 steps with the zoo table: each agent 1280, 1024 of them phase 1 (two rollouts), 256 phase 2. Killed in the
    exploration agent's second rollout, the rerun restores the task agent whole (no step of it is
    trained or reported again) and the exploration agent from its checkpoint at 1280 + 512."""
    from benchsuite.checkpoints import Checkpoints

    class Killed(Exception):
        pass

    def context(on_progress, resumed=None):
        ctx = cheetah_ctx("rma-policy-change", steps=2560, table="zoo")
        ctx.checkpoints, ctx.resumed, ctx.on_progress = Checkpoints(tmp_path / "cell", every_s=0.0), resumed, on_progress
        return ctx

    def kill_at(steps):
        if steps >= 1280 + 600:
            raise Killed

    with pytest.raises(Killed):
        train(context(kill_at))
    saved = Checkpoints(tmp_path / "cell", every_s=0.0).load()
    assert saved.steps == 1280 + 512 and saved.meta["finished"] == ["task"]
    progress = []
    policy = train(context(progress.append, resumed=saved))
    assert min(progress) > saved.steps and max(progress) == 2560
    policy.reset(1)
    assert policy.act(np.zeros((1, 17), dtype=np.float32)).shape == (1, 6)


@pytest.mark.parametrize("algorithm", ["rma", "rma-policy-change"])
def test_a_stored_rma_policy_is_rebuilt_through_the_plugin_and_acts_alike(tmp_path, algorithm):
    policy = train(cheetah_ctx(algorithm, steps=512))
    ref = artifacts.write(policy.artifact(), tmp_path, "run")
    stored = artifacts.read(tmp_path, ref)
    assert stored.meta["kind"] == "plugin"
    rebuilt = artifacts.policy_from(stored, load_policy)
    assert type(rebuilt) is type(policy)
    obs = np.random.default_rng(1).normal(size=(40, 2, 17))
    policy.reset(2), rebuilt.reset(2)
    for step in obs:  # the history fills alike, step by step
        np.testing.assert_array_equal(policy.act(step), rebuilt.act(step))
