"""ppo-shared: each drone is an SB3 environment with its own reward; one policy acts for the whole team."""

import numpy as np
from benchsuite_ppo_shared.shared import SharedPolicy, agents_as_envs
from benchsuite_tasks.drone.multi import make_team

from benchsuite import plugins
from benchsuite.testing import run_smoke


def test_each_agent_is_an_environment_and_the_rewards_are_the_agents_own():
    teams = [make_team({"map": m}) for m in (1, 2)]
    env = agents_as_envs(teams)
    obs = env.reset()
    assert env.num_envs == 6 and obs.shape == (6, 3, 7, 7)
    for step in range(20):
        env.step_async(np.zeros(6, dtype=np.int64))  # every drone to cell 0: only the first one measures
        obs, rewards, dones, infos = env.step_wait()
        assert rewards[1] == rewards[2] == 0 and (step > 0 or rewards[0] > 0)
    assert dones.all() and "terminal_observation" in infos[0] and infos[0]["TimeLimit.truncated"]
    assert (obs[:, 1] == 1.0).all()  # reset after the episode: every cell unknown again


def test_the_shared_policy_acts_for_every_drone_of_every_team():
    class Echo:
        def predict(self, obs, deterministic):
            return obs[:, 2, 0, 0].round().astype(int) + 1, None  # the identity plane, -1..1 -> 0..2

    actions = SharedPolicy(Echo()).act(np.stack([make_team({"map": 0}).reset()[0]] * 4))
    assert actions.shape == (4, 3) and (actions == [0, 1, 2]).all()


def test_ppo_shared_trains_on_the_team_task_and_only_there():
    for interface in ("discrete", "continuous"):
        (record,) = run_smoke("ppo-shared", task="drone-mapping-multi-v0", interface=interface)
        assert record["interface"] == interface
    assert "needs team" in plugins.get_algorithm("ppo-shared").compatible(plugins.get_task("drone-mapping-v0"))
