"""Reference controllers (random, LQR, LQG, the task's expert), registered as algorithms that do not train.

Their hyper-parameter tables live beside this file, in ``hyperparams/``; each algorithm plugin owns its own.
"""

from benchsuite import AlgorithmSpec, hookimpl

HYPERPARAMS = "benchsuite_baselines:hyperparams/{}.yml"


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec(
        id="random", train="benchsuite_baselines.controllers:random_policy", trains=False,
        actions={"continuous", "discrete", "multi-discrete"}, interface=None, deterministic_eval=False,
        summary="uniform random actions (the low reference)"))
    register(AlgorithmSpec(
        id="lqr", train="benchsuite_baselines.controllers:lqr", trains=False, requires={"linear_model"},
        hyperparameters=HYPERPARAMS.format("lqr"),
        summary="infinite-horizon discrete LQR on the task's true linear model, fed the observation"))
    register(AlgorithmSpec(
        id="lqg", train="benchsuite_baselines.controllers:lqg", trains=False, requires={"linear_model"},
        hyperparameters=HYPERPARAMS.format("lqg"), load_policy="benchsuite_baselines.controllers:load_kalman_lqr",
        summary="the LQR gain behind a steady-state Kalman filter of the observation"))
    register(AlgorithmSpec(
        id="expert", train="benchsuite_baselines.controllers:expert", trains=False, requires={"expert"},
        regime="privileged", actions={"continuous", "discrete", "multi-discrete"}, interface=None,
        summary="the task's expert on the ground truth (drone mapping: 002's Perfect agent); an oracle"))
