"""cheetah-v0: the context setter really changes the physics; protocols and regimes as 000 states."""

import gymnasium
import mujoco
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from benchsuite import plugins
from benchsuite.contexts import context_sets
from benchsuite_tasks.cheetah.env import RandomizedHalfCheetah


@pytest.fixture(scope="module")
def task():
    plugins.reset()
    return plugins.get_task("cheetah-v0")


def test_gravity_changes_free_fall():
    for gravity in (-25.0, -2.0):
        env = RandomizedHalfCheetah({"gravity": gravity})
        env.reset(seed=0)
        env.data.qpos[:], env.data.qvel[:] = 0.0, 0.0
        env.data.qpos[1] = 5.0  # 5 m up, joints at rest: gravity is the only force
        mujoco.mj_forward(env.model, env.data)
        assert env.model.opt.gravity.tolist() == [0.0, 0.0, gravity]
        assert env.data.qacc[1] == pytest.approx(gravity, rel=1e-6)


def _slide(friction: float) -> float:
    env = RandomizedHalfCheetah({"friction": friction}, reset_noise_scale=0.0)
    env.reset(seed=0)
    for _ in range(40):  # settle on the floor
        env.step(np.zeros(6))
    env.data.qvel[0] = 4.0  # shove it forward, then let it slide
    x0 = env.data.qpos[0]
    for _ in range(40):
        env.step(np.zeros(6))
    return env.data.qpos[0] - x0


def test_friction_is_set_on_every_geom_and_changes_sliding():
    env = RandomizedHalfCheetah({"friction": 0.15})
    assert np.all(env.model.geom_friction[:, 0] == 0.15)  # the floor too
    assert np.all(env.model.geom_friction[:, 1:] == env._nominal[1][:, 1:])
    assert _slide(0.1) > 1.2 * _slide(0.9)


def test_stiffness_sets_the_restoring_torque_of_the_actuated_joints_only():
    env = RandomizedHalfCheetah({"stiffness": 12.0})
    env.reset(seed=0)
    joint = env.model.joint("bthigh")
    env.data.qpos[:] = 0
    env.data.qpos[joint.qposadr[0]] = 0.3
    mujoco.mj_forward(env.model, env.data)
    torque = env.data.qfrc_spring if hasattr(env.data, "qfrc_spring") else env.data.qfrc_passive
    assert torque[joint.dofadr[0]] == pytest.approx(-12.0 * 0.3, rel=1e-6)
    assert env.model.jnt_stiffness[:3].tolist() == [0.0, 0.0, 0.0]
    assert env.model.jnt_stiffness[3:].tolist() == [12.0] * 6


def test_contexts_change_fields_in_place_and_missing_parameters_are_nominal():
    env = RandomizedHalfCheetah()
    model = env.model
    assert env.context == {"gravity": -9.81, "friction": 0.4, "stiffness": 150.0}
    env.set_context({"gravity": -3.0, "friction": 0.2, "stiffness": 4.0})
    assert env.model is model and env.context == {"gravity": -3.0, "friction": 0.2, "stiffness": 4.0}
    env.set_context({"friction": 0.5})
    assert env.context == {"gravity": -9.81, "friction": 0.5, "stiffness": 150.0}
    with pytest.raises(ValueError, match="cheetah contexts take"):
        env.set_context({"mass": 1.0})


def test_protocols_are_disjoint_fixed_and_in_range(task):
    ranges = {p.name: p for p in task.context_space.parameters}
    for protocol in (p for p in task.protocols if not p.grid):  # grids: test_maps
        sets, again = context_sets(task, protocol), context_sets(task, protocol)
        assert sets == again
        if protocol.name == "normal":
            assert len(sets.train) == len(sets.eval) == 1 and sets.train[0] == {"gravity": -9.81, "friction": 0.4}
            continue
        assert (len(sets.train), len(sets.eval)) == (15, 5)
        assert not [c for c in sets.eval if c in sets.train]
        for contexts, split in ((sets.train, protocol.train), (sets.eval, protocol.eval)):
            for c in contexts:
                for name, value in c.items():
                    lo, hi = getattr(ranges[name], split)
                    assert lo <= value <= hi
    by_name = {p.name: context_sets(task, p) for p in task.protocols}
    assert by_name["train-to-test"].train_hash == by_name["train-to-train"].train_hash  # the gap compares one policy
    assert by_name["train-to-test"].eval_hash != by_name["train-to-train"].eval_hash
    assert by_name["train-to-test"].train_hash != by_name["train-to-test-nonstationary"].train_hash  # options differ


def test_regimes_change_only_the_observation_width(task):
    context = context_sets(task, task.protocol("train-to-test")).train[0]
    plain = task.make_env(context, regime="proprioceptive")
    oracle = task.make_env(context, regime="privileged")
    obs, _ = plain.reset(seed=0)
    privileged, _ = oracle.reset(seed=0)
    assert obs.shape == (17,) and privileged.shape == (20,)
    np.testing.assert_allclose(privileged[:17], obs)
    assert np.all((privileged[17:] >= 0) & (privileged[17:] <= 1))
    trained = task.make_env(context, regime="privileged-training", split="train")
    assert trained.reset(seed=0)[1]["privileged"].shape == (3,)


def test_nonstationary_protocol_redraws_every_200_steps(task):
    protocol = task.protocol("train-to-test-nonstationary")
    env = task.make_env(context_sets(task, protocol).eval[0], protocol=protocol, split="eval")
    env.reset(seed=0)
    gravity = []
    for _ in range(401):
        env.step(env.action_space.sample())
        gravity.append(env.unwrapped.context["gravity"])
    assert gravity[0] == gravity[198] != gravity[199] == gravity[398] != gravity[399]
    assert all(-7 <= g <= -1 for g in gravity)


def test_plain_gymnasium_id_keeps_halfcheetah_episodes_and_passes_check_env(task):
    import benchsuite.gym  # noqa: F401

    env = gymnasium.make("benchsuite/cheetah-v0", protocol="train-to-test")
    check_env(env.unwrapped, skip_render_check=True)  # rendering needs a GL context; not part of the task
    env.reset(seed=0)
    steps, done = 0, False
    while not done:
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        steps, done = steps + 1, terminated or truncated
    assert steps == 1000


def test_random_policy_records_a_smoke_run_on_every_protocol(task):
    from benchsuite import planning
    from benchsuite.cell import run_cell

    for protocol in (p for p in task.protocols if not p.grid):  # grids: test_maps
        record = run_cell(planning.Cell("cheetah-v0", protocol.name, "random", "smoke", 0))
        assert record["status"] == "ok", record["error"]
        assert record["n_eval_contexts"] == (1 if protocol.name == "normal" else 5)
        assert len(record["episodes"]) == record["n_eval_contexts"]
