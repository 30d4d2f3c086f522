"""Multi-drone mapping: K drones map the same world into one shared belief (a PettingZoo ParallelEnv).

The shared belief is row 0 of one `world.Drones`, so the map, belief and error are the single env's.
Each step applies the drones' visits in agent order (drone_0 first); a drone's reward is its own
error reduction given the visits before it. A cell is measured at most once per step: a later drone
whose point falls in a cell an earlier drone measured this step measures nothing and gets 0 (across
steps a revisit replaces the mean, as in the single env). Rewards thus sum to the team's L_{t-1} - L_t.

`TeamEnv` views the K drones as one gymnasium agent (stacked observations, joint actions, summed
reward) for the suite's runner; `greedy_actions` is the ground-truth oracle.
"""

from __future__ import annotations

import copy

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from pettingzoo import ParallelEnv

from .env import _Interface, _Options
from .world import WORLD, Drones, map_context


class MultiDroneMappingEnv(ParallelEnv):
    metadata = {"name": "drone_mapping_multi_v0", "render_modes": []}

    def __init__(self, context: dict | None = None, n_drones: int = 3, **options):
        self.options = _Options(**options)
        if self.options.view != "global":
            raise ValueError("the multi-drone env offers the 'global' view only (one shared belief grid)")
        self.n_drones = int(n_drones)
        self.possible_agents = [f"drone_{i}" for i in range(self.n_drones)]
        self.agents: list[str] = []
        self.drones = Drones(1, self.options.geometry, self.options.noise)
        self.interface = _Interface(self.options.interface, self.options.action_grid, self.drones)
        self.expert_centres = self.drones.cell_centres(self.options.action_grid)  # the oracle's candidates
        m = self.options.geometry.cells
        obs_space = gym.spaces.Box(-1.0, 1.0, (3, m, m), dtype=np.float32)
        self._spaces = {a: (copy.deepcopy(obs_space), copy.deepcopy(self.interface.space))
                        for a in self.possible_agents}  # one pair per agent, so each seeds its own
        ids = np.linspace(-1.0, 1.0, self.n_drones) if self.n_drones > 1 else np.zeros(1)
        self._id_planes = np.broadcast_to(ids[:, None, None, None], (self.n_drones, 1, m, m)).astype(np.float32)
        self.np_random = None
        self.set_context(context or {"map": 0})
        self.t = 0

    def observation_space(self, agent: str) -> gym.spaces.Box:
        return self._spaces[agent][0]

    def action_space(self, agent: str) -> gym.spaces.Space:
        return self._spaces[agent][1]

    def set_context(self, context: dict) -> None:
        """Takes effect at the next reset (a new map starts a new episode)."""
        self.context = map_context(context)

    def reset(self, seed=None, options=None):
        if seed is not None or self.np_random is None:
            self.np_random, _ = seeding.np_random(seed)  # as gymnasium's Env.reset: seeds the noise
        self.drones.load_maps(np.array([0]), [int(self.context["map"])], self.context.get("peak_variance"))
        self.agents, self.t = list(self.possible_agents), 0
        return self._obs(), self._infos()

    def step(self, actions: dict):
        if not self.agents:
            raise RuntimeError("the episode is over: call reset()")
        points = self.interface.points([actions[a] for a in self.agents])  # (K, 2), agent order
        cells = self.options.geometry.cell_of(points) @ np.array([self.options.geometry.cells, 1])
        noise = self.np_random.normal(0.0, self.options.noise, self.n_drones) if self.options.noise else None
        rewards = np.zeros(self.n_drones)
        for i in range(self.n_drones):
            if cells[i] not in cells[:i]:  # a cell measured earlier this step is not measured again
                rewards[i] = self.drones.visit(points[i:i + 1], None if noise is None else noise[i:i + 1])[0]
        self.t += 1
        done = self.t >= self.options.episode_steps
        obs, infos = self._obs(), self._infos()
        agents = self.agents
        if done:
            self.agents = []
        return (obs, {a: float(r) for a, r in zip(agents, rewards)}, dict.fromkeys(agents, False),
                dict.fromkeys(agents, done), infos)

    def stacked_obs(self) -> np.ndarray:
        """(K, 3, M, M): the shared (mean, variance) planes and each drone's identity plane."""
        shared = np.broadcast_to(self.drones.observe()[0], (self.n_drones, 2) + self._id_planes.shape[2:])
        return np.concatenate([shared, self._id_planes], axis=1)

    def _obs(self) -> dict:
        return dict(zip(self.possible_agents, self.stacked_obs()))

    def _infos(self) -> dict:
        error = float(self.drones.map_error()[0])
        return {a: {"map_error": error} for a in self.possible_agents}


def greedy_actions(env: MultiDroneMappingEnv) -> dict:
    """The ground-truth oracle: drones in order each take the candidate cell centre whose visit lowers
    the error most, among belief cells no earlier drone took this step. A visit's gain
    sqrt(L^2) - sqrt(L^2 - d) rises with its own drop d of L^2, and visits to distinct cells do not
    change each other's d, so ranking the unconditioned gains equals conditioning on earlier picks."""
    env = env.unwrapped
    centres = env.interface.centres if env.interface.kind == "discrete" else env.expert_centres
    gains = env.drones.gains(centres)[0]
    cells = env.options.geometry.cell_of(centres) @ np.array([env.options.geometry.cells, 1])
    actions = {}
    for agent in env.agents:
        best = int(np.argmax(gains))
        gains[cells == cells[best]] = -np.inf  # exclude every candidate in the picked belief cell
        continuous = (centres[best] / WORLD * 2.0 - 1.0).astype(np.float32)
        actions[agent] = best if env.interface.kind == "discrete" else continuous
    return actions


class TeamEnv(gym.Env):
    """The K drones as one gymnasium agent: observations stacked in agent order, joint actions, the
    team's reward (the sum of the drones')."""

    metadata = {"render_modes": []}

    def __init__(self, context: dict | None = None, n_drones: int = 3, **options):
        self.parallel = MultiDroneMappingEnv(context, n_drones, **options)
        k, single = self.parallel.n_drones, self.parallel.interface.space
        m = self.parallel.options.geometry.cells
        self.observation_space = gym.spaces.Box(-1.0, 1.0, (k, 3, m, m), dtype=np.float32)
        self.action_space = (gym.spaces.MultiDiscrete([single.n] * k) if self.parallel.interface.kind == "discrete"
                             else gym.spaces.Box(-1.0, 1.0, (k, 2), dtype=np.float32))

    @property
    def context(self) -> dict:
        return self.parallel.context

    def set_context(self, context: dict) -> None:
        self.parallel.set_context(context)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        _, infos = self.parallel.reset(seed=seed, options=options)
        return self.parallel.stacked_obs(), infos[self.parallel.possible_agents[0]]

    def step(self, action):
        _, rewards, _, truncations, infos = self.parallel.step(dict(zip(self.parallel.possible_agents, action)))
        info = {**infos[self.parallel.possible_agents[0]], "agent_rewards": list(rewards.values())}
        return self.parallel.stacked_obs(), float(sum(rewards.values())), False, any(truncations.values()), info


def make_team(context: dict | None = None, *, interface: str = "discrete", **options) -> TeamEnv:
    return TeamEnv(context, interface=interface, **options)


def team_expert(env) -> np.ndarray:
    """The greedy oracle's joint action for a `TeamEnv` (the multi task's ``expert`` capability)."""
    parallel = env.unwrapped.parallel
    actions = greedy_actions(parallel)
    return np.stack([np.asarray(actions[a]) for a in parallel.possible_agents])
