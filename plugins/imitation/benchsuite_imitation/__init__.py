"""Behaviour cloning and DAgger (Ross et al., 2011) from a task's expert, on stable-baselines3 policies.

The `imitation` library cannot be installed beside gymnasium 1.x, so these are our own small loops.
Both need the task's ``expert`` capability, ``expert(env) -> action`` on one env's true state
(the drone task's Perfect agent, the cart-pole's LQR), and fit an SB3 ``ActorCriticPolicy`` by
maximum likelihood of the expert's actions (plus a small entropy bonus, as `imitation` does).

* ``bc``: the expert acts for the budget's steps; then ``epochs`` passes over its (obs, action) pairs.
* ``dagger``: rounds of ``round_steps`` steps; the expert labels every state visited, and acts there with
  probability beta (the DAgger mixture), else the learner acts. beta follows the `imitation` library's
  default schedule, which 002 used: 1 in the first round (the expert collects the first rollouts), then
  down linearly to 0 over ``beta_rampdown_rounds`` rounds (0: the learner acts from the first round).
  After each round, ``updates_per_round`` minibatch updates on all labels so far.
"""

from benchsuite import AlgorithmSpec, hookimpl

HYPERPARAMS = "benchsuite_imitation:{}.yml"


@hookimpl
def benchsuite_register_algorithms(register):
    for algorithm_id, summary in (
            ("bc", "behaviour cloning of the task's expert"),
            ("dagger", "DAgger: the learner acts, the task's expert labels, rounds of aggregation")):
        register(AlgorithmSpec(id=algorithm_id, train=f"benchsuite_imitation.loops:train_{algorithm_id}", actions={"continuous", "discrete", "multi-discrete"}, interface=None,
                               requires={"expert"}, hyperparameters=HYPERPARAMS.format(algorithm_id),
                               summary=summary))
