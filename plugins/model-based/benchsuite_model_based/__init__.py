"""002's model-based agent (Sec. IV-C, V-A 4): a learned dynamics model and one-step planning.

A 5-layer MLP (4 hidden layers of 256 units with ReLU, then a linear layer) predicts the change
of the observation, ``next_obs - obs`` flattened, from the flattened observation and the action
(a one-hot of the cells for a ``Discrete`` space, the raw vector for a ``Box``); inputs are not
normalized, as 002 says. The task must offer the ``pseudo_reward`` capability (002 eq. 5 on the
drone task), which scores a predicted observation; the true reward needs the ground truth.

Training data: the agent acts uniformly at random in one training env (``ctx.make_env()``, a
training map per episode) and stores every (obs, action, next_obs) in a replay buffer. Training
runs ``iterations`` (002: 40) iterations; each collects an equal share of the budget's steps
(10 000 of the 400k) and then makes ``updates_per_iteration`` (002: 1000) Adam updates of the MSE
on minibatches drawn from the whole buffer. After each iteration the current planner is reported
(learning-curve checkpoints). Ours: an iteration never makes more updates than the steps it
collected, which leaves 002's budget untouched and keeps small budgets (smoke) to seconds.

Two choices 002 leaves open, ours: ``batch_size`` 256 (the one 002 gives its BC and DAgger) and
``learning_rate`` 1e-3 (Adam's usual). The activation (ReLU) and the optimizer are ours too.

Acting: every candidate action is scored by the pseudo-reward of its predicted next observation
``clip(obs + delta, -1, 1)``, and the best is taken. Candidates are all the actions of a
``Discrete`` space, or ``continuous_candidates`` (002: 5000) uniform samples of a ``Box``, drawn
fresh at every step and shared by the batch's episodes, from a generator reseeded at ``reset``
(so an episode's actions do not depend on the other episodes in its batch).
"""

from benchsuite import AlgorithmSpec, hookimpl


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(id="model-based", train="benchsuite_model_based.agent:train",
                           actions={"continuous", "discrete"}, interface=None,
                           requires={"pseudo_reward"}, hyperparameters="benchsuite_model_based:model-based.yml",
                           summary="002's model-based agent: a dynamics MLP fitted on random actions, "
                                   "one-step planning on the task's pseudo-reward"))
