"""The obstacle courses (001): course generation, the reward terms, the obstacle observation,
in-place resized geoms that collide, the protocols, and smoke runs through the CLI."""

import mujoco
import numpy as np
import pytest
from benchsuite_tasks.course.bodies import BODIES, HIGH, LOW, STATIC
from benchsuite_tasks.course.course import generate
from benchsuite_tasks.course.env import ObstacleCourseEnv, distance_traveled, look_at_target, match_speed
from gymnasium.utils.env_checker import check_env
from helpers import ROOT, run_cli

from benchsuite import planning, plugins
from benchsuite.cell import run_cell
from benchsuite.contexts import context_sets
from benchsuite.results import read_jsonl
from benchsuite.store import Store

TASKS = ("obstacle-course-walker-v0", "obstacle-course-humanoid-v0")


@pytest.mark.parametrize("body", sorted(BODIES))
def test_random_courses_are_deterministic_and_respect_ranges_and_gaps(body):
    layout = BODIES[body].layout
    for seed in range(300):
        course = generate(layout, seed)
        again = generate(layout, seed)
        assert all(np.array_equal(a, b) for a, b in zip((course.kind, course.x, course.height),
                                                        (again.kind, again.x, again.height)))
        kind, height = course.kind[:10], course.height[:10]
        assert ((layout.low[0] <= height) & (height <= layout.low[1]))[kind == LOW].all()
        assert ((layout.high[0] <= height) & (height <= layout.high[1]))[kind == HIGH].all()
        slots = layout.first_slot + layout.slot_length * np.arange(10)
        assert ((slots <= course.x[:10]) & (course.x[:10] <= slots + layout.slot_length)).all()
        near_edges = course.x - course.depth() / 2
        assert (near_edges[1:] - course.far_edge()[:-1] >= layout.min_gap - 1e-9).all()
        assert (course.kind[-1], course.x[-1], course.height[-1]) == (layout.final[0], layout.final_x, layout.final[1])
    kinds = np.array([generate(layout, s).kind[:10] for s in range(300)])
    assert 0.45 < kinds.mean() < 0.55  # even odds of low and high
    assert not np.array_equal(generate(layout, 1).x, generate(layout, 2).x)


def test_the_static_course_alternates_and_gets_harder():
    course = generate(BODIES["walker"].layout, STATIC)
    assert list(course.kind[:10]) == [LOW, HIGH] * 5
    lows, highs = course.height[:10][course.kind[:10] == LOW], course.height[:10][course.kind[:10] == HIGH]
    assert (np.diff(lows) > 0).all() and (np.diff(highs) < 0).all()


def test_reward_terms_on_hand_computed_values():
    assert look_at_target(np.array([-1.0, 0, 0]), np.array([1.0, 0, 0])) == pytest.approx(0.0)  # facing away
    assert look_at_target(np.array([1.0, 0, 0]), np.array([1.0, 0, 0])) == pytest.approx(1.0)
    assert look_at_target(np.array([0.0, 1, 0]), np.array([1.0, 0, 0])) == pytest.approx(0.5)
    assert match_speed(5.0, 5.0) == 1.0 and match_speed(0.0, 5.0) == 0.0 and match_speed(12.0, 5.0) == 0.0
    assert match_speed(2.5, 5.0) == pytest.approx(0.75)
    assert distance_traveled(0.0, 19.0) == pytest.approx(0.1) and distance_traveled(19.0, 19.0) == 1.0
    assert distance_traveled(-3.0, 19.0) == pytest.approx(0.1)
    assert distance_traveled(4.75, 19.0) == pytest.approx(np.sqrt(0.26))


def _state(env, x=0.0, z=None, vx=0.0, turn=False):
    """Put the body's torso at x (and height z) with forward velocity vx; ``turn``: face -x."""
    body = env.body
    qpos, qvel = body.init_qpos.copy(), body.init_qvel.copy()
    qpos[0], qvel[0] = x, vx
    if env.profile.planar:
        qpos[1] = z if z is not None else qpos[1]
        qpos[2] = np.pi if turn else 0.0
    else:
        qpos[2] = z if z is not None else qpos[2]
        qpos[3:7] = [0, 0, 0, 1] if turn else [1, 0, 0, 0]
    body.set_state(qpos, qvel)


def test_the_reward_in_the_env_follows_the_torso():
    env = ObstacleCourseEnv({"course": 1}, body="humanoid")
    env.reset(seed=0)
    _state(env, turn=True)
    _, reward, _, _, info = env.step(np.zeros(env.action_space.shape))
    assert info["look_at_target"] < 0.01 and reward < 0.01  # facing away from the goal
    walker = ObstacleCourseEnv({"course": 1}, body="walker")
    walker.reset(seed=0)
    _state(walker, x=1.0, z=5.0, vx=walker.target_speed)  # in the air: nothing slows it within one step
    _, reward, terminated, _, info = walker.step(np.zeros(walker.action_space.shape))
    assert info["match_speed"] == pytest.approx(1.0, abs=1e-6) and info["look_at_target"] == pytest.approx(1.0)
    assert reward == pytest.approx(distance_traveled(info["distance"], walker.layout.goal_x), abs=1e-5)
    assert terminated  # z = 5 m is outside Walker2d's healthy range: a "fall"


@pytest.mark.parametrize("body", sorted(BODIES))
def test_the_course_steps_its_body_bit_for_bit_as_gymnasiums_step_does(body):
    """The course skips the body's own reward and info (`ObstacleCourseEnv._advance`); what it keeps, the
    physics and the body's observation, must be exactly what gymnasium's ``step`` gives, falls included."""
    ours, theirs = (ObstacleCourseEnv({"course": 3}, body=body) for _ in range(2))
    for env in (ours, theirs):
        env.reset(seed=5)
    actions = np.random.default_rng(0).uniform(-1, 1, (300, *ours.action_space.shape))
    extra = ours.observation_space.shape[0] - theirs.body.observation_space.shape[0]
    fell = False
    for action in actions:
        obs, _, _, _, info = ours.step(action)
        body_obs, _, _, _, _ = theirs.body.step(action)
        assert np.array_equal(obs[:-extra], body_obs) and ours.body.is_healthy == theirs.body.is_healthy
        assert np.array_equal(ours.body.data.qpos, theirs.body.data.qpos)
        assert set(info) == {"look_at_target", "match_speed", "distance_traveled", "success", "cleared",
                             "cleared_fraction", "distance"}
        fell |= not ours.body.is_healthy
    assert fell  # random torques topple both bodies within 300 steps: the comparison covers a fall


def test_a_committed_humanoid_policy_rescored_replays_its_recorded_episodes():
    """End to end: the recorded static-course humanoid at 5M steps, rescored from its committed policy by
    today's env, gives its recorded episodes and metrics exactly."""
    key = "obstacle-course-humanoid-v1/static/ppo/paper/d46ddf23/seed1"
    record = next(r for r in read_jsonl(ROOT / "leaderboard/results/obstacle-course-humanoid-v1.jsonl")
                  if r["key"] == key)
    again = run_cell(planning.rescore_source(record, "static", ROOT / "leaderboard/policies"))
    assert again["status"] == "ok", again.get("error")
    assert again["episodes"] == record["episodes"] and again["metrics"] == record["metrics"]


def test_the_obstacle_observation_points_at_the_next_uncleared_obstacle():
    env = ObstacleCourseEnv({"course": 7}, body="walker")
    env.reset(seed=0)
    course = env.course
    x = course.far_edge()[1] + 0.05  # just past obstacle 1
    _state(env, x=x)
    obs, info = env._observation_and_info(env.body._get_obs(), {})
    assert env.cleared() == 2 and info["cleared"] == 2
    np.testing.assert_allclose(obs[-3:], [course.x[2] - x, 0.0, course.height[2]])
    assert obs[-4] == pytest.approx(env.layout.goal_x - x)
    _state(env, x=env.layout.goal_x + 0.1)
    obs, info = env._observation_and_info(env.body._get_obs(), {})
    assert env.cleared() == 11 and obs[-1] == 0.0 and info["success"] == 1.0
    blind = ObstacleCourseEnv({"course": 7}, body="walker", obstacle_obs=False)
    assert blind.observation_space.shape[0] == env.observation_space.shape[0] - 3 == 17 + 1


def test_the_v1_tasks_observe_the_next_obstacle_as_the_thesis_does():
    """001 Sec. 4.4.1: its coordinates on the vertical and forward axes and its height (Unity is y-up)."""
    env = ObstacleCourseEnv({"course": 7}, body="walker", obstacle_frame="thesis")
    env.reset(seed=0)
    centres, half = env.course.boxes()
    x = env.course.far_edge()[1] + 0.05
    _state(env, x=x)
    obs, _ = env._observation_and_info(env.body._get_obs(), {})
    np.testing.assert_allclose(obs[-3:], [env.course.x[2] - x, centres[2, 2], 2 * half[2, 2]])
    bar = int(np.flatnonzero(env.course.kind != env.course.kind[0])[0])  # a bar and a box differ in centre height
    assert centres[bar, 2] != centres[0, 2]
    spec = plugins.get_task("obstacle-course-humanoid-v1")
    assert {p.env_kwargs["obstacle_frame"] for p in spec.protocols} == {"thesis"}
    assert all("obstacle_frame" not in p.env_kwargs for p in plugins.get_task("obstacle-course-humanoid-v0").protocols)
    with pytest.raises(ValueError, match="obstacle_frame is 'track' or 'thesis'"):
        ObstacleCourseEnv({"course": 7}, body="walker", obstacle_frame="unity")


def test_resized_obstacles_collide_and_stale_bounds_would_miss():
    env = ObstacleCourseEnv({"course": STATIC}, body="walker")
    env.reset(seed=0)
    model, geom = env.body.model, env._geoms[0]

    def drop_walker_on_a_1m_box(bounds_too: bool) -> int:
        """Contacts with the box, summed over 0.3 s of a walker falling onto it."""
        model.geom_pos[geom], model.geom_size[geom] = [2.75, 0, 0.5], [0.5, 0.5, 0.5]
        if bounds_too:  # what set_context does
            model.geom_rbound[geom], model.geom_aabb[geom] = np.sqrt(0.75), [0, 0, 0, 0.5, 0.5, 0.5]
        _state(env, x=2.75, z=2.25)  # the feet 10 cm above the box
        data, touches = env.body.data, 0
        for _ in range(150):
            env.body.do_simulation(np.zeros(6), 1)
            touches += sum(geom in (data.contact[i].geom1, data.contact[i].geom2) for i in range(data.ncon))
        return touches

    env.set_context({"course": STATIC})  # the first obstacle: a 5 cm box, its bounds that small
    assert drop_walker_on_a_1m_box(bounds_too=True) > 0  # the env runs without MuJoCo's mid-phase
    model.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_MIDPHASE)  # MuJoCo's default: mid-phase on
    env.set_context({"course": STATIC})
    assert drop_walker_on_a_1m_box(bounds_too=False) == 0  # its leaf test reads the stale bounds: missed
    assert drop_walker_on_a_1m_box(bounds_too=True) > 0
    env.set_context({"course": 3})
    centres, half = env.course.boxes()
    g = env._geoms
    assert np.allclose(model.geom_pos[g], centres) and np.allclose(model.geom_size[g], half)
    assert np.allclose(model.geom_rbound[g], np.linalg.norm(half, axis=1))
    assert np.allclose(model.geom_aabb[g][:, 3:], half) and not model.geom_aabb[g][:, :3].any()


def test_set_context_moves_geoms_without_recompiling():
    env = ObstacleCourseEnv({"course": 1}, body="walker")
    model = env.body.model
    env.set_context({"course": 2})
    assert env.body.model is model
    np.testing.assert_allclose(model.geom_pos[env._geoms][:, 0], generate(env.layout, 2).x)
    with pytest.raises(ValueError, match="'course': seed"):
        env.set_context({"gravity": 1.0})


def test_the_heights_grid_sets_every_low_top_and_bar_clearance_but_the_final_bar():
    task = plugins.get_task("obstacle-course-walker-v0")
    contexts = context_sets(task, task.protocol("map-heights")).eval
    assert len(contexts) == 16 and contexts[-1] == {"course": STATIC, "low_height": 0.3, "bar_clearance": 1.4}
    env = task.make_env(contexts[1])
    course, static = env.unwrapped.course, generate(env.unwrapped.layout, STATIC)
    np.testing.assert_array_equal(course.x, static.x)
    assert set(course.height[:-1][course.kind[:-1] == LOW]) == {0.05}
    assert set(course.height[:-1][course.kind[:-1] == HIGH]) == {1.2} and course.height[-1] == static.height[-1]
    env.unwrapped.set_context({"course": STATIC})  # the other protocols' contexts: the course's own heights
    np.testing.assert_array_equal(env.unwrapped.course.height, static.height)
    with pytest.raises(ValueError, match="outside this body's range"):
        env.unwrapped.set_context({"course": STATIC, "low_height": 0.6})


@pytest.mark.parametrize("task", TASKS)
def test_each_variant_passes_gymnasiums_checker_and_is_a_gymnasium_id(task):
    import gymnasium

    import benchsuite.gym  # noqa: F401  (registers every suite task with gymnasium)

    spec = plugins.get_task(task)
    check_env(spec.make_env({"course": 5}).unwrapped, skip_render_check=True)
    env = gymnasium.make(f"benchsuite/{task}")
    assert env.reset(seed=0)[0].shape == env.observation_space.shape


@pytest.mark.parametrize("body", sorted(BODIES))
def test_the_rollout_camera_follows_the_body_along_the_track(body):
    env = ObstacleCourseEnv(body=body, render_mode="rgb_array", width=64, height=48)
    env.reset(seed=0)
    model, data = env.body.model, env.body.data
    camera = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "course")
    assert camera >= 0 and env.body.mujoco_renderer.camera_id == camera  # the picture's, not a free camera
    start = data.cam_xpos[camera].copy()
    data.qpos[0] += 5.0  # the body 5 m down the track
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.cam_xpos[camera] - start, [5.0, 0.0, 0.0], atol=0.05)
    env.close()


def test_randomized_protocol_evaluates_on_held_out_courses_and_static_on_one():
    task = plugins.get_task("obstacle-course-walker-v0")
    sets = context_sets(task, task.protocol("randomized"))
    train, held_out = {c["course"] for c in sets.train}, {c["course"] for c in sets.eval}
    assert len(held_out) == 20 and len(train) > 19_990 and not train & held_out
    assert min(held_out) >= 1e9 > max(train)
    static = context_sets(task, task.protocol("static"))
    assert static.train == static.eval == ({"course": STATIC},)
    assert context_sets(task, task.protocol("randomized")) == sets


@pytest.mark.slow
def test_ppo_sac_and_random_run_every_variant_and_regime_through_the_cli(tmp_path):
    store = tmp_path / "course.sqlite"
    result = run_cli("evaluate", "--plugin", "ppo,sac,random", "--task", ",".join((*TASKS, "maze-course-v0")),
                     "--protocol", "randomized",
                     "--budget", "smoke", "--regime", "proprioceptive,no-obstacle-obs", "--workers", "2",
                     "--store", str(store))
    assert result.returncode == 0, result.stderr
    runs = Store(store).runs()
    assert len(runs) == 15 and {r["status"] for r in runs} == {"ok"}
    assert {(r["task"], r["algorithm"], r["regime"]) for r in runs} == {
        (t, a, g) for t in TASKS for a in ("ppo", "sac", "random") for g in ("proprioceptive", "no-obstacle-obs")} | {
        ("maze-course-v0", a, "proprioceptive") for a in ("ppo", "sac", "random")}  # the maze has no obstacle regime
    for r in runs:
        assert 0.0 <= r["metrics"]["success_rate"] <= 1.0 and len(r["episodes"]) == 20  # one per held-out course
        assert r["task"] == "maze-course-v0" or r["metrics"]["obstacles_cleared"] >= 0
