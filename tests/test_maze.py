"""maze-course-v0 (001 Sec. 6.2): the layout generator, the walls a context switches, success and
distance in info, held-out layouts, and a smoke run through the suite (the task registered here)."""

import numpy as np
import pytest
from benchsuite_tasks.maze import SPEC
from benchsuite_tasks.maze.env import MazeCourseEnv, layout, make, path_lengths
from gymnasium.utils.env_checker import check_env

from benchsuite import plugins
from benchsuite.contexts import context_sets
from benchsuite.testing import run_smoke


def _key(lay):
    return lay.walls.tobytes(), lay.reset, lay.goal


def test_layouts_are_a_function_of_the_seed_and_always_solvable_by_a_detour():
    for seed in range(300):
        lay = layout(seed)
        assert _key(lay) == _key(layout(seed))
        w = lay.walls
        assert w[0].all() and w[-1].all() and w[:, 0].all() and w[:, -1].all()  # the border
        assert 5 <= w[1:-1, 1:-1].sum() <= 10 and not w[lay.reset] and not w[lay.goal]
        manhattan = abs(lay.reset[0] - lay.goal[0]) + abs(lay.reset[1] - lay.goal[1])
        assert path_lengths(w, lay.reset)[lay.goal] == lay.path >= 4 and lay.path > manhattan
        assert path_lengths(w, lay.goal)[lay.reset] == lay.path
    assert len({_key(layout(s)) for s in range(300)}) == 300


def test_breadth_first_search_does_not_cut_corners():
    walls = np.ones((4, 4), dtype=bool)
    walls[1, 1] = walls[2, 2] = False  # free cells touching only at a corner
    assert path_lengths(walls, (1, 1))[2, 2] == -1
    walls[1, 2] = False
    assert path_lengths(walls, (1, 1))[2, 2] == 2


def test_randomized_held_out_layouts_are_disjoint_from_the_training_layouts():
    protocol = SPEC.protocol("randomized")
    sets = context_sets(SPEC, protocol)  # also checks the disjoint claim on the contexts
    assert len(sets.train) == 20_000 and len(sets.eval) == 20
    assert all(c["layout"] < 1e9 for c in sets.train) and all(c["layout"] >= 1e9 for c in sets.eval)
    train = {_key(layout(c["layout"])) for c in sets.train}  # the layouts, not just the seeds
    held_out = [_key(layout(c["layout"])) for c in sets.eval]
    assert len(set(held_out)) == 20 and not train & set(held_out)
    static = context_sets(SPEC, SPEC.protocol("static"))
    assert set(map(str, static.train + static.eval)) == {str({"layout": 2.0})}


def test_env_checker_passes_and_spaces_are_flat():
    env = make({"layout": 5})
    check_env(env.unwrapped, skip_render_check=True)
    assert env.observation_space.shape == (2 + 2 + 2 + 25,) and env.action_space.shape == (2,)
    obs, _ = env.reset(seed=1)
    assert env.observation_space.contains(obs)


def _push(env: MazeCourseEnv, cell, action, steps=40) -> np.ndarray:
    """Put the ball, at rest, in the centre of ``cell`` and push it with a constant action."""
    env.reset(seed=0)
    env.maze_env.point_env.set_state(env.maze.cell_rowcol_to_xy(np.array(cell)), np.zeros(2))
    for _ in range(steps):
        env.step(np.asarray(action, dtype=np.float32))
    return env.maze_env.data.qpos[:2].copy()


def _seed_where(wall: bool) -> int:
    """A layout whose cell (3, 3) is a wall (or not), with (3, 2) free: the ball starts in (3, 2)."""
    return next(s for s in range(1000) if layout(s).walls[3, 3] == wall and not layout(s).walls[3, 2]
                and (3, 2) != layout(s).goal and (3, 3) != layout(s).goal)


def test_set_context_switches_the_walls_in_the_same_env():
    blocked, open_ = _seed_where(True), _seed_where(False)
    env = MazeCourseEnv({"layout": blocked})
    boundary = env.maze.cell_rowcol_to_xy(np.array((3, 3)))[0] - 0.5  # x of the face between (3, 2) and (3, 3)
    for seed, wall in ((blocked, True), (open_, False), (blocked, True)):
        env.set_context({"layout": seed})
        assert env.context == {"layout": float(seed)}
        x = _push(env, (3, 2), (1.0, 0.0))[0]
        if wall:
            assert x < boundary - 0.09  # stopped by the block (ball radius 0.1)
        else:
            assert x > boundary + 0.2  # through the cell the block used to fill
    # the observation's view shows the wall to the right of the ball's cell
    env.set_context({"layout": blocked})
    env.reset(seed=0)
    env.maze_env.point_env.set_state(env.maze.cell_rowcol_to_xy(np.array((3, 2))), np.zeros(2))
    obs, *_ = env.step(np.zeros(2, dtype=np.float32))
    view = obs[6:].reshape(5, 5)
    np.testing.assert_array_equal(view, layout(blocked).walls[1:6, 0:5])
    assert view[2, 3] == 1


def test_the_rollout_picture_shows_the_layouts_walls():
    blocked, open_ = _seed_where(True), _seed_where(False)
    env = MazeCourseEnv({"layout": blocked}, render_mode="rgb_array", width=64, height=48)
    env.reset(seed=0)
    walled = env.render()
    env.set_context({"layout": open_})  # the walls switch at once; ball and goal stay until the next reset
    assert walled.shape == (48, 64, 3) and not np.array_equal(env.render(), walled)  # a block switched off is gone
    env.set_context({"layout": blocked})
    np.testing.assert_array_equal(env.render(), walled)
    env.close()


def test_reset_uses_the_layouts_cells_and_info_carries_success_and_distance():
    env = make({"layout": 7})
    lay = layout(7)
    for seed in range(5):
        obs, info = env.reset(seed=seed)
        assert set(info) == {"success", "distance", "path_distance"} and info["success"] == 0.0
        inner = env.unwrapped.maze_env
        start, goal = inner.data.qpos[:2], inner.goal
        assert np.abs(start - inner.maze.cell_rowcol_to_xy(np.array(lay.reset))).max() <= 0.25
        assert np.abs(goal - inner.maze.cell_rowcol_to_xy(np.array(lay.goal))).max() <= 0.25
        assert info["distance"] == pytest.approx(np.linalg.norm(goal - start))
        np.testing.assert_allclose(obs[2:4], (goal - start) / 3.5, rtol=1e-5)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert set(info) == {"success", "distance", "path_distance"} and not (terminated or truncated)


def test_the_progress_reward_telescopes_along_a_path_no_shorter_than_the_straight_line():
    env = make({"layout": 2})
    _, info = env.reset(seed=3)
    assert info["path_distance"] > info["distance"] + 1  # seed 2: walls between start and goal
    first, total = info["path_distance"], 0.0
    env.action_space.seed(0)
    for _ in range(300):
        _, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += reward
        assert info["path_distance"] >= info["distance"] - 1e-9
        if terminated or truncated:
            break
    assert total == pytest.approx(first - info["path_distance"] + info["success"])
    dense = make({"layout": 2}, reward_type="dense")
    dense.reset(seed=3)
    reward, info = dense.step(np.zeros(2, dtype=np.float32))[1::3]
    assert reward == pytest.approx(np.exp(-info["distance"]) - 1.0)


def test_success_is_reported_and_terminates_when_the_ball_is_at_the_goal():
    env = make({"layout": 3})
    env.reset(seed=0)
    inner = env.unwrapped.maze_env
    inner.point_env.set_state(inner.goal.copy(), np.zeros(2))
    obs, reward, terminated, truncated, info = env.step(np.zeros(2, dtype=np.float32))
    assert info["success"] == 1.0 and info["distance"] < 0.05 and terminated and not truncated
    assert info["path_distance"] == pytest.approx(info["distance"]) and reward > 1.0  # progress + the goal's 1
    sparse = make({"layout": 3}, reward_type="sparse")
    sparse.reset(seed=0)
    sparse.unwrapped.maze_env.point_env.set_state(sparse.unwrapped.maze_env.goal.copy(), np.zeros(2))
    assert sparse.step(np.zeros(2, dtype=np.float32))[1] == 1.0


def test_episodes_truncate_at_300_steps():
    env = make({"layout": 4})
    env.reset(seed=0)
    for t in range(300):
        _, _, terminated, truncated, _ = env.step(np.zeros(2, dtype=np.float32))  # at rest: never at the goal
        assert not terminated and truncated == (t == 299)


def test_the_ant_body_runs_in_the_same_layouts():
    env = make({"layout": 3}, body="ant")
    obs, info = env.reset(seed=0)
    assert env.unwrapped.maze.maze_size_scaling == 4 and env.action_space.shape == (8,)
    assert obs.shape == env.observation_space.shape and info["success"] == 0.0
    env.step(env.action_space.sample())
    walls = layout(3).walls.ravel()
    model = env.unwrapped.maze_env.model
    assert (model.geom_contype[env.unwrapped._blocks] == walls).all()


def test_smoke_through_the_suite():
    assert SPEC.id in plugins.suite().tasks  # registered by tasks/__init__.py, like every built-in task
    for record in run_smoke("random", task=SPEC.id):
        assert record["metrics"]["success_rate"] <= 0.2 and record["metrics"]["return"] < 2  # random: seldom


def test_stable_baselines3_mlp_policy_trains_on_the_flat_observation():
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = make({"layout": 2})
    sb3_check_env(env)
    PPO("MlpPolicy", env, n_steps=64, batch_size=32, n_epochs=1, device="cpu", seed=0).learn(64)
