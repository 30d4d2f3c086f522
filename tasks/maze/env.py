"""maze-course-v0: gymnasium-robotics' PointMaze (optionally AntMaze) in a randomized layout per context.

A context is ``{"layout": seed}`` (floats floored to integers); the layout — interior wall blocks,
reset cell and goal cell of a 7 x 7 grid with border walls — is a function of the seed alone
(`layout`). ``reset(seed=...)`` seeds the rest: gymnasium-robotics' uniform noise of +-0.25 cell
on the start and goal positions.

Fast path: the maze env is built once with a wall block in *every* cell; a layout switches the
interior blocks on or off in the compiled model (``geom_contype``/``geom_conaffinity`` and the
alpha of ``geom_rgba``) and points the maze's bookkeeping (its map and its goal/reset cells) at
the layout, so changing layouts never re-writes or re-compiles the XML.
"""

from __future__ import annotations

import contextlib
import io
import os
from collections import deque
from dataclasses import dataclass

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium.wrappers import TimeLimit

with contextlib.redirect_stderr(io.StringIO()):  # gymnasium-robotics prints a notice about its Adroit envs on import
    from gymnasium_robotics.envs.maze.ant_maze_v5 import AntMazeEnv
    from gymnasium_robotics.envs.maze.point_maze import PointMazeEnv

SIZE = 7  # cells per side, border walls included: a 5 x 5 interior
WALLS = (5, 10)  # interior wall blocks per layout (of 25), drawn uniformly from this inclusive range
MIN_PATH = 4  # the shortest reset -> goal path must take at least this many cell moves
EPISODE_STEPS = {"point": 300, "ant": 1000}  # PointMaze_UMaze's and AntMaze_Medium's limits
BODIES = {"point": PointMazeEnv, "ant": AntMazeEnv}
MAX_SPEED = 5.0  # PointEnv clips each velocity component to +-5 before every step


@dataclass(frozen=True)
class Layout:
    walls: np.ndarray  # (SIZE, SIZE) bool, True = wall block; the border is always walls
    reset: tuple[int, int]  # (row, column) cells, as gymnasium-robotics indexes its maze map
    goal: tuple[int, int]
    path: int  # the shortest 4-connected reset -> goal path, in cell moves

    def maze_map(self) -> list[list]:
        """gymnasium-robotics' encoding: 1 wall, 0 free, "r" the reset cell, "g" the goal cell."""
        rows = [[int(w) for w in row] for row in self.walls]
        rows[self.reset[0]][self.reset[1]], rows[self.goal[0]][self.goal[1]] = "r", "g"
        return rows


def path_lengths(walls: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """Breadth-first search over free cells (4-connected): moves from ``start``, -1 where unreachable.
    4-connectivity is exact for a body narrower than a cell: two blocks meeting at a corner close the gap."""
    free, dist = (~np.asarray(walls)).tolist(), np.full(np.shape(walls), -1).tolist()  # lists: a hot loop
    dist[start[0]][start[1]] = 0
    queue = deque([start])
    while queue:
        i, j = queue.popleft()
        for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1)):
            if free[a][b] and dist[a][b] < 0:  # the border is walls, so (a, b) never leaves the grid
                dist[a][b] = dist[i][j] + 1
                queue.append((a, b))
    return np.array(dist)


def layout(seed: int) -> Layout:
    """The layout of ``seed``: draw a wall count, scatter that many blocks over the interior, put the
    reset and goal on two other interior cells; redraw (same generator) until the goal is reachable,
    at least MIN_PATH moves away, and only by a detour (the shortest path is longer than the
    Manhattan distance: walls stand between reset and goal, so heading straight for it fails)."""
    rng = np.random.default_rng(int(seed))
    interior = [(i, j) for i in range(1, SIZE - 1) for j in range(1, SIZE - 1)]
    while True:
        walls = np.ones((SIZE, SIZE), dtype=bool)
        walls[1:-1, 1:-1] = False
        n = int(rng.integers(WALLS[0], WALLS[1] + 1))
        order = rng.permutation(len(interior))
        for k in order[:n]:
            walls[interior[k]] = True
        reset, goal = interior[order[n]], interior[order[n + 1]]
        path = int(path_lengths(walls, reset)[goal])
        if path >= MIN_PATH and path > abs(reset[0] - goal[0]) + abs(reset[1] - goal[1]):
            walls.flags.writeable = False
            return Layout(walls, reset, goal, path)


class MazeCourseEnv(gym.Env):
    """Reach the goal through a layout's walls. Observation (float32, flat):

    * position of the body, divided by half the maze's width (in [-1, 1]);
    * goal minus position, on the same scale;
    * point: its velocity / 5 (clipped to [-1, 1]); ant: AntMaze-v5's 105-float observation (torso
      height and orientation, joint angles, velocities, contact forces; unbounded);
    * the view x view cells around the body's cell, 1 = wall (cells off the map count as walls).

    Reward (``reward_type``): ``progress`` (default) the step's progress along the shortest path
    (``info["path_distance"]`` before minus after, in cells) plus 1 on reaching the goal — potential-based
    shaping (Ng et al. 1999): it telescopes, so no loop pays and the return is
    path_distance_0 - path_distance_T (+1 on success); ``dense`` gymnasium-robotics' exp(-distance) minus 1 (each
    step before the goal costs, so ending the episode there beats lingering near it); ``sparse``
    gymnasium-robotics' 1 on reaching the goal, else 0. The episode terminates when the goal is
    reached (distance <= 0.45, info["success"]); `make` truncates it at EPISODE_STEPS.

    ``path_distance`` follows a shortest cell path: from the body to the middle of the face its cell
    is left by (toward a cell one move closer; the goal itself in the goal cell), then face to face.
    """

    metadata = {"render_modes": ["human", "rgb_array", "depth_array"], "render_fps": 100}

    def __init__(self, context: dict | None = None, *, body: str = "point", view: int = 5,
                 reward_type: str = "progress", render_mode: str | None = None, width: int = 480,
                 height: int = 480):
        if body not in BODIES:
            raise ValueError(f"body {body!r}: use one of {sorted(BODIES)}")
        if reward_type not in ("progress", "dense", "sparse") or view < 1 or view % 2 == 0:
            raise ValueError(f"reward_type {reward_type!r}: use 'progress', 'dense' or 'sparse'; "
                             f"view {view}: a positive odd number")
        self.body, self.view, self.reward_type, self.render_mode = body, view, reward_type, render_mode
        everywhere = [[1] * SIZE for _ in range(SIZE)]  # a block in every cell; layouts switch them off
        self.maze_env = BODIES[body](maze_map=everywhere, reward_type="dense" if reward_type == "dense" else "sparse",
                                     continuing_task=False, render_mode=render_mode, width=width, height=height)
        os.remove(self.maze_env.tmp_xml_file_path)  # compiled already; gymnasium-robotics leaves it in /tmp
        self.maze = self.maze_env.maze
        model = self.maze_env.model
        self._blocks = np.array([[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"block_{i}_{j}")
                                  for j in range(SIZE)] for i in range(SIZE)]).ravel()
        self._half = SIZE / 2 * self.maze.maze_size_scaling

        proprio = self.maze_env.observation_space["observation"].shape[0] - (2 if body == "point" else 0)
        bound = 1.0 if body == "point" else np.inf
        low = np.concatenate([np.full(2, -1.0), np.full(2, -2.0), np.full(proprio, -bound), np.zeros(view * view)])
        high = np.concatenate([np.full(2, 1.0), np.full(2, 2.0), np.full(proprio, bound), np.ones(view * view)])
        self.observation_space = gym.spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)
        self.action_space = self.maze_env.action_space
        self._seed = None
        self.set_context(context or {"layout": 0})

    def set_context(self, context: dict) -> None:
        """Switch to the context's layout: the walls at once, start, goal and path at the next reset
        (a new layout starts a new episode)."""
        seed = int(context["layout"])
        self.context = {"layout": float(seed)}
        if seed == self._seed:
            return
        self._seed, self.layout = seed, layout(seed)
        on = self.layout.walls.ravel().astype(np.int32)
        model = self.maze_env.model
        model.geom_contype[self._blocks] = on  # no contact with anything when 0
        model.geom_conaffinity[self._blocks] = on
        model.geom_rgba[self._blocks, 3] = on  # invisible when off
        # The maze's bookkeeping (it has no setters): reset draws the goal and start from these cells.
        maze, xy = self.maze, self.maze.cell_rowcol_to_xy
        maze._maze_map = self.layout.maze_map()
        maze._unique_goal_locations = [xy(np.array(self.layout.goal))]
        maze._unique_reset_locations = [xy(np.array(self.layout.reset))]
        maze._combined_locations = []
        # The local view of every cell, flattened: observing is then one lookup.
        padded = np.pad(self.layout.walls, self.view // 2, constant_values=True)  # off the map: walls
        windows = np.lib.stride_tricks.sliding_window_view(padded, (self.view, self.view))
        self._views = windows.reshape(SIZE, SIZE, -1).astype(np.float32)
        # The shortest cell path from every cell: the face it is left by, toward a cell one move closer.
        moves = path_lengths(self.layout.walls, self.layout.goal).tolist()
        self._route, self._exit = [], np.zeros((SIZE, SIZE, 2))
        cells = [(i, j) for i in range(SIZE) for j in range(SIZE) if moves[i][j] > 0]
        for i, j in sorted(cells, key=lambda c: moves[c[0]][c[1]]):  # nearest the goal first
            a, b = next((a, b) for a, b in ((i - 1, j), (i + 1, j), (i, j - 1), (i, j + 1))
                        if moves[a][b] == moves[i][j] - 1)
            self._route.append(((i, j), (a, b)))
            self._exit[i, j] = self.maze.cell_rowcol_to_xy(np.array(((i + a) / 2, (j + b) / 2)))  # the face's middle

    def _plan(self, goal: np.ndarray) -> None:
        """The path length (cells) from each cell's exit to this episode's goal, face middle to face middle."""
        scale = self.maze.maze_size_scaling
        self._exit[self.layout.goal] = goal  # in the goal's cell, the path heads for the goal itself
        self._rest = np.zeros((SIZE, SIZE))
        for c, n in self._route:
            self._rest[c] = float(np.hypot(*(self._exit[c] - self._exit[n]))) / scale + self._rest[n]

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        obs, info = self.maze_env.reset(seed=seed, options=options)
        self._plan(obs["desired_goal"])
        obs, info = self._observe(obs, info)
        self._path_distance = info["path_distance"]
        return obs, info

    def step(self, action):
        obs, reward, terminated, _, info = self.maze_env.step(action)
        obs, info = self._observe(obs, info)
        if self.reward_type == "progress":
            reward = self._path_distance - info["path_distance"] + info["success"]
        elif self.reward_type == "dense":
            reward -= 1.0
        self._path_distance = info["path_distance"]
        return obs, float(reward), bool(terminated), False, info

    def _observe(self, obs: dict, info: dict) -> tuple[np.ndarray, dict]:
        """The flat observation and the info the suite traces."""
        pos, goal, own = obs["achieved_goal"], obs["desired_goal"], obs["observation"]
        if self.body == "point":
            own = np.minimum(np.maximum(own[2:] / MAX_SPEED, -1.0), 1.0)
        scale, (x, y), (dx, dy) = self.maze.maze_size_scaling, pos, goal - pos
        i = min(max(int((self._half - y) // scale), 0), SIZE - 1)  # the body's cell (Maze.cell_xy_to_rowcol)
        j = min(max(int((x + self._half) // scale), 0), SIZE - 1)
        flat = np.concatenate([pos / self._half, (dx / self._half, dy / self._half), own, self._views[i, j]])
        (ex, ey), rest = self._exit[i, j], self._rest[i, j]
        path = float(np.hypot(ex - x, ey - y) / scale + rest)
        return flat.astype(np.float32), {"success": float(info["success"]), "distance": float(np.hypot(dx, dy)),
                                         "path_distance": path}

    def render(self):
        return self.maze_env.render()

    def close(self):
        self.maze_env.close()


def make(context: dict | None = None, *, interface: str = "direct", body: str = "point",
         max_episode_steps: int | None = None, **kwargs) -> gym.Env:
    if interface != "direct":
        raise ValueError(f"maze-course-v0 offers only the 'direct' interface, not {interface!r}")
    return TimeLimit(MazeCourseEnv(context, body=body, **kwargs), max_episode_steps or EPISODE_STEPS[body])
