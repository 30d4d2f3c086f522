"""PPO with parameter sharing: each agent of a team env as an SB3 env, and the team's shared policy."""

from __future__ import annotations

import numpy as np

from benchsuite import Policy


def agents_as_envs(team_envs):
    """SB3 VecEnv with one environment per (team env, agent)."""
    from stable_baselines3.common.vec_env import VecEnv

    class AgentsAsEnvs(VecEnv):
        render_mode = None

        def __init__(self):
            self.teams = team_envs
            parallel = team_envs[0].unwrapped.parallel
            self.k, agent = len(parallel.possible_agents), parallel.possible_agents[0]  # PettingZoo's generic API
            super().__init__(len(team_envs) * self.k, parallel.observation_space(agent), parallel.action_space(agent))

        def reset(self):
            return np.concatenate([team.reset()[0] for team in self.teams])

        def step_async(self, actions):
            self.actions = np.asarray(actions).reshape((len(self.teams), self.k) + self.action_space.shape)

        def step_wait(self):
            obs, rewards, dones, infos = [], [], [], []
            for team, joint in zip(self.teams, self.actions):
                team_obs, _, terminated, truncated, info = team.step(joint)
                done = terminated or truncated
                agent_infos = [{} for _ in range(self.k)]
                if done:
                    for i, agent_info in enumerate(agent_infos):
                        agent_info.update(terminal_observation=team_obs[i], **{"TimeLimit.truncated": truncated})
                    team_obs = team.reset()[0]
                obs.append(team_obs)
                rewards += info["agent_rewards"]
                dones += [done] * self.k
                infos += agent_infos
            return np.concatenate(obs), np.asarray(rewards, np.float32), np.asarray(dones), infos

        def close(self):
            for team in self.teams:
                team.close()

        def get_attr(self, name, indices=None):
            return [getattr(self, name)] * self.num_envs

        def set_attr(self, name, value, indices=None):
            setattr(self, name, value)

        def env_method(self, name, *args, indices=None, **kwargs):
            return [None] * self.num_envs

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False] * self.num_envs

    return AgentsAsEnvs()


class SharedPolicy(Policy):
    """The shared policy applied to each agent's row of a team observation."""

    def __init__(self, model, deterministic: bool = True):
        self.model, self.deterministic = model, deterministic

    def act(self, obs: np.ndarray) -> np.ndarray:
        n, k = obs.shape[:2]
        actions = self.model.predict(obs.reshape((n * k,) + obs.shape[2:]), deterministic=self.deterministic)[0]
        return actions.reshape((n, k) + actions.shape[1:])


def train(ctx):
    from stable_baselines3 import PPO
    from stable_baselines3.common.callbacks import BaseCallback

    from benchsuite import sb3

    hp = sb3.hyperparameters(ctx)
    env = agents_as_envs([ctx.make_env(i) for i in range(hp.pop("n_envs", 1))])
    model = sb3.quiet(PPO("MlpPolicy", env, seed=ctx.seed, device="cpu", verbose=0, **hp))
    policy = SharedPolicy(model, ctx.algorithm.deterministic_eval)

    class Report(BaseCallback):
        def _on_step(self) -> bool:
            ctx.report(self.num_timesteps // env.k, policy)
            return True

    model.learn(ctx.steps * env.k, callback=Report())
    return policy
