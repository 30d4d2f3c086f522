"""Rapid Motor Adaptation (Kumar et al., RSS 2021) and 000's RMA-like information-gathering agent.

Three rows, one training loop (`benchsuite_rma.agent`), chosen by the `variant` hyper-parameter:

* ``rma`` — ``state-representation``: the adaptation module's estimate of the context embedding
  is the policy's input (000's best design, ~2000 at 2.5M samples).
* ``rma-intrinsic-reward`` — the adaptation module's information gain is added to the reward.
* ``rma-policy-change`` — an exploration policy acts while the information gain is high, the task
  policy otherwise.

All train on the ``privileged-training`` regime: the context is in the training envs' ``info``
only; at evaluation the policy sees plain observations and adapts from its own history.
"""

from benchsuite import AlgorithmSpec, hookimpl

VARIANTS = {"rma": "state-representation", "rma-intrinsic-reward": "intrinsic-reward",
            "rma-policy-change": "policy-change"}
SUMMARIES = {
    "state-representation": "RMA: PPO teacher on an encoded context, a student adapting from 50 steps of history",
    "intrinsic-reward": "RMA-like, the adaptation module's information gain as an intrinsic reward (000)",
    "policy-change": "RMA-like, switching to an exploration policy while the information gain is high (000)",
}


@hookimpl
def benchsuite_register_algorithms(register):
    for algorithm_id, variant in VARIANTS.items():
        register(AlgorithmSpec(id=algorithm_id, train="benchsuite_rma.agent:train",
                               load_policy="benchsuite_rma.agent:load_policy", regime="privileged-training",
                               hyperparameters="benchsuite_rma:rma.yml",
                               overrides={"variant": variant}, summary=SUMMARIES[variant]))
