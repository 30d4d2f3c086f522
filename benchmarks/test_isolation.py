"""The cost of evaluating apart from the plugin's process (`make bench TASK=isolation`): the same evaluation,
with the policy in this process (``bare``); as a cell evaluates it (``suite``: a policy that acts with nothing
but its stored form, rebuilt here from the form its process sends, once per evaluation; any other over the
pipe); and over the pipe whatever the policy (``pipe``: one round trip per vector step, what a plugin's own
policy class costs). Target: ratio <= 1.1. All run on one core, as a cell of the local pool does (its
evaluator and plugin process take turns on the core it is pinned to).

Three policies: cart-pole's LQR (a matrix product: the pipe's worst case, all overhead), an SB3 MLP on
cart-pole (a neural policy: the common case), and random moves on drone-mapping's 100 held-out maps (they
sample in the plugin's process, so ``suite`` is ``pipe`` there).

Measured on this 2-core VM (min of 30 rounds, both cores training, session 29): ``suite`` LQR 1.02, MLP 1.05
(rebuilding the SAC network each evaluation included), drone 1.04; ``pipe`` LQR 1.35, MLP 1.12, drone 1.03.
Earlier, pipe only: LQR 1.19-1.26, MLP 1.09-1.16, drone 1.00-1.06 (session 22, quiet), against 1.69-2.4,
1.25-1.29 and 0.93-1.0 over a unix socket pair; LQR 1.36-1.38, MLP 1.11, drone 1.05 (session 28).

Why the pipe cannot bring LQR to 1.1 in lock-step on one core (session 28): its evaluation is 200 vector
steps of 10 cart-poles, 165 us each in process, so 1.1 allows 16.5 us per round trip. A bare ping-pong of two
processes costs 8.8 us over pipes, 7.2 us over semaphores, 7.7 us over eventfds; our framing adds ~4.6 us
(pack 0.6 us, unpack 1.6 us, each way) and a trivial policy's round trip is 20-22 us. The larger cost is
the switch itself: each process finds its caches cold after the other ran. In a tight loop LQR's act
costs 5.2 us in either process; answered over the pipe between env steps, its round trip is 52 us, and
the evaluator's env step grows by 20 us. Hence the stored-form path: no switch at all.

Nor does a core of its own help (session 33, both trainings paused, min of 30 rounds; this file's cases
run by hand, the evaluator on core 0 and the plugin's process pinned to core 0 or to core 1): ``pipe``
LQR 1.38 on one core, 1.45 on two; MLP 1.10 and 1.16. On this VM a wake-up across cores costs more than
a switch on one; only a plugin process spinning on a core of its own would remove it, and a cell of the
local pool has one core.
"""

import os

import pytest

from benchsuite import artifacts, plugins
from benchsuite.contexts import context_sets
from benchsuite.evaluation import Evaluator
from benchsuite.isolation import PluginProcess, RemotePolicy, serve
from benchsuite.policies import LinearPolicy, Policy, RandomPolicy, acts_as_stored
from benchsuite.sb3 import SB3Policy


def _lqr(task):
    from benchsuite_baselines.controllers import lqr_gain

    model = task.capability("linear_model")()
    return LinearPolicy(lqr_gain(model, [1, 0, 0.5, 0], 1e-4), model["u_low"], model["u_high"])


def _mlp(task):
    from stable_baselines3 import SAC

    env = task.make_env(context_sets(task, task.protocol("noisy")).train[0], protocol=task.protocol("noisy"))
    return SB3Policy(SAC("MlpPolicy", env, seed=0, device="cpu"))


CASES = {  # name: (task, protocol, policy factory, episodes per context)
    "cartpole-lqr": ("noisy-cartpole-v0", "noisy", _lqr, 10),
    "cartpole-mlp": ("noisy-cartpole-v0", "noisy", _mlp, 10),
    "drone-random": ("drone-mapping-v0", "held-out-maps", lambda task: RandomPolicy(task.make_env(interface=task.interfaces[0]).action_space, 0), 1),
}


@pytest.fixture
def one_core():
    """One core and one torch thread, as a cell has (`runner._worker`): a forked plugin process runs torch
    on one thread whatever it is told, so two threads here would slow only the in-process variant."""
    import torch

    allowed, threads = os.sched_getaffinity(0), torch.get_num_threads()
    os.sched_setaffinity(0, {min(allowed)})
    torch.set_num_threads(1)
    yield
    os.sched_setaffinity(0, allowed)
    torch.set_num_threads(threads)


def _suite(process: PluginProcess, policy) -> Policy:
    """What a cell evaluates (`cell._Isolated`): the policy rebuilt from the stored form its process sends, for
    one that acts with nothing else; else the policy over the pipe."""
    remote = RemotePolicy(process)
    return artifacts.data_policy(remote.artifact()) if acts_as_stored(policy) else remote


VARIANTS = {  # name: what is evaluated, given the plugin's process and the policy
    "bare": lambda process, policy: policy,
    "suite": _suite,
    "pipe": lambda process, policy: RemotePolicy(process),
}


@pytest.mark.parametrize("variant", list(VARIANTS))
@pytest.mark.parametrize("case", list(CASES))
def test_evaluation(benchmark, one_core, case, variant):
    task_id, protocol_name, make_policy, episodes = CASES[case]
    task = plugins.get_task(task_id)
    protocol = task.protocol(protocol_name)
    evaluator = Evaluator(task, protocol, context_sets(task, protocol).eval, interface=task.interfaces[0],
                          regime="proprioceptive", seed=0)
    policy = make_policy(task)
    process = PluginProcess(lambda channel: serve(channel, policy))
    try:
        benchmark.group = f"isolation-{case}"
        benchmark.pedantic(lambda: evaluator.run(VARIANTS[variant](process, policy), episodes),
                           rounds=30, warmup_rounds=2)
    finally:
        evaluator.close()
        process.close()
