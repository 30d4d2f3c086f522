"""002's drone mapping as a gymnasium env (one drone) and a gymnasium VectorEnv (many at once).

Both drive the same batched `world.Drones` state. A context is ``{"map": seed}``: the map is a
function of its seed; ``reset(seed=...)`` seeds the rest (the start cell, measurement noise).

Actions (the task's two interfaces): ``discrete`` — a cell of an N x N grid over the world, the
drone flies to its centre; ``continuous`` — a point in [-1, 1]^2 mapped to world coordinates.
Rewards R_t = L_{t-1} - L_t; ``info["map_error"]`` is L after the step (after reset: L_0).
"""

from __future__ import annotations

from collections.abc import Sequence

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .world import WORLD, Drones, Geometry, map_context

EPISODE_STEPS = 20


class _Interface:
    """What an action means: the action space and the world point each action flies to."""

    def __init__(self, kind: str, grid: int, drones: Drones):
        if kind not in ("discrete", "continuous"):
            raise ValueError(f"drone mapping offers the 'discrete' and 'continuous' interfaces, not {kind!r}")
        self.kind = kind
        if kind == "discrete":
            self.space = gym.spaces.Discrete(grid * grid)
            self.centres = drones.cell_centres(grid)
        else:
            self.space = gym.spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)

    def points(self, actions) -> np.ndarray:
        """(B,) or (B, 2) actions -> (B, 2) world (x, y)."""
        if self.kind == "discrete":
            return self.centres[np.asarray(actions, dtype=np.int64).reshape(-1)]
        a = np.clip(np.asarray(actions, dtype=np.float64).reshape(-1, 2), -1.0, 1.0)
        return np.minimum((a + 1.0) / 2.0 * WORLD, np.nextafter(WORLD, 0))


class _Options:
    def __init__(self, interface="discrete", action_grid=7, cells=7, points_per_cell=10, view="global",
                 measurement_noise=0.0, episode_steps=EPISODE_STEPS):
        if view not in ("global", "centered"):
            raise ValueError(f"view {view!r}: use 'global' (the grid covers the world) or 'centered' (on the drone)")
        self.interface, self.action_grid, self.view = interface, action_grid, view
        self.geometry = Geometry(cells, points_per_cell)
        self.noise, self.episode_steps = float(measurement_noise), int(episode_steps)

    def observation_space(self) -> gym.spaces.Box:
        m = self.geometry.cells
        return gym.spaces.Box(-1.0, 1.0, (2, m, m), dtype=np.float32)


class DroneMappingEnv(gym.Env):
    metadata = {"render_modes": []}

    def __init__(self, context: dict | None = None, **options):
        self.options = _Options(**options)
        self.drones = Drones(1, self.options.geometry, self.options.noise)
        self.interface = _Interface(self.options.interface, self.options.action_grid, self.drones)
        self.action_space, self.observation_space = self.interface.space, self.options.observation_space()
        self.expert_centres = self.drones.cell_centres(self.options.action_grid)  # the expert's candidates
        self.set_context(context or {"map": 0})
        self.t = 0

    def set_context(self, context: dict) -> None:
        """Takes effect at the next reset (a new map starts a new episode)."""
        self.context = map_context(context)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.drones.load_maps(np.array([0]), [int(self.context["map"])], self.context.get("peak_variance"))
        if self.options.view == "centered":  # where the drone starts matters to this view only
            self.drones.position[0] = self.np_random.integers(self.options.geometry.cells, size=2)
        self.t = 0
        return self._obs(), {"map_error": float(self.drones.map_error()[0])}

    def step(self, action):
        noise = self.np_random.normal(0.0, self.options.noise, 1) if self.options.noise else None
        reward = float(self.drones.visit(self.interface.points([action] if self.interface.kind == "discrete"
                                                               else action), noise)[0])
        self.t += 1
        info = {"map_error": float(self.drones.map_error()[0])}
        return self._obs(), reward, False, self.t >= self.options.episode_steps, info

    def _obs(self) -> np.ndarray:
        return self.drones.observe(self.options.view == "centered")[0]


class DroneMappingVectorEnv(VectorEnv):
    """``num_envs`` drones stepped at once in numpy; each episode draws its map from ``maps``.
    Autoreset is gymnasium's default (next step): the step after an episode ends resets it."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(self, num_envs: int, maps: Sequence[int] = (0,), **options):
        self.num_envs, self.maps = num_envs, np.asarray(maps, dtype=np.int64)
        self.options = _Options(**options)
        self.drones = Drones(num_envs, self.options.geometry, self.options.noise)
        self.interface = _Interface(self.options.interface, self.options.action_grid, self.drones)
        self.single_action_space, self.single_observation_space = self.interface.space, self.options.observation_space()
        self.action_space = batch_space(self.single_action_space, num_envs)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.t = np.zeros(num_envs, dtype=np.int64)
        self.rngs = [np.random.default_rng() for _ in range(num_envs)]
        self._pool = np.random.default_rng()
        self._ended = np.zeros(num_envs, dtype=bool)

    def reset(self, *, seed=None, options=None):
        """``seed``: an int (env i gets seed + i) or one per env; ``options={"maps": [...]}`` pins each env's map."""
        if seed is not None:
            seeds = [seed + i for i in range(self.num_envs)] if isinstance(seed, int) else list(seed)
            self.rngs = [np.random.default_rng(s) for s in seeds]
            self._pool = np.random.default_rng([seeds[0], self.num_envs])
        maps = (options or {}).get("maps")
        self._reset_rows(np.arange(self.num_envs), maps)
        return self._obs(), {"map_error": self.drones.map_error()}

    def _reset_rows(self, rows: np.ndarray, maps=None) -> None:
        maps = self.maps[self._pool.integers(len(self.maps), size=len(rows))] if maps is None else maps
        self.drones.load_maps(rows, maps)
        if self.options.view == "centered":  # where the drone starts matters to this view only
            m = self.options.geometry.cells
            self.drones.position[rows] = np.stack([self.rngs[i].integers(m, size=2) for i in rows])
        self.t[rows] = 0
        self._ended[rows] = False

    def step(self, actions):
        ended = self._ended.copy()
        if ended.any():  # next-step autoreset: these rows start a new episode instead of stepping
            self._reset_rows(np.flatnonzero(ended))
        live = np.flatnonzero(~ended)
        noise = np.array([self.rngs[i].normal(0.0, self.options.noise) for i in live]) if self.options.noise else None
        rewards = np.zeros(self.num_envs)
        rewards[live] = self.drones.visit(self.interface.points(actions)[live], noise, rows=live)
        self.t[live] += 1
        truncated = self.t >= self.options.episode_steps
        self._ended = truncated.copy()
        terminated = np.zeros(self.num_envs, dtype=bool)
        return self._obs(), rewards, terminated, truncated, {"map_error": self.drones.map_error()}

    def _obs(self) -> np.ndarray:
        return self.drones.observe(self.options.view == "centered")


def pseudo_reward(obs: np.ndarray) -> np.ndarray:
    """002 eq. 5, the model-based agent's objective: the grid mean of mu - sigma^2 of (predicted)
    observations (..., 2, M, M), read back from the observation's [-1, 1] scale to the belief's."""
    mean, var = (obs[..., 0, :, :] + 1.0) / 2.0, (obs[..., 1, :, :] + 1.0) / 2.0
    return (mean - var).mean(axis=(-2, -1))


def make(context: dict | None = None, *, interface: str = "discrete", **options) -> DroneMappingEnv:
    return DroneMappingEnv(context, interface=interface, **options)
