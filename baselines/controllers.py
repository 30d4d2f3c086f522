"""Fixed controllers. Each is a ``train(ctx) -> Policy`` that takes no environment steps."""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_discrete_are

from benchsuite import LinearPolicy, Policy, RandomPolicy
from benchsuite.artifacts import Artifact


def random_policy(ctx) -> Policy:
    return RandomPolicy(ctx.action_space, seed=ctx.seed)


def lqr_gain(model: dict, q, r) -> np.ndarray:
    """K of u = -K x minimizing sum x'Qx + u'Ru for x' = Ax + Bu."""
    a, b = model["A"], model["B"]
    q, r = np.diag(np.asarray(q, float)), np.atleast_2d(np.asarray(r, float))
    p = solve_discrete_are(a, b, q, r)
    return np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)


def lqr(ctx) -> Policy:
    model = ctx.capability("linear_model")()
    gain = lqr_gain(model, ctx.hyperparameters["Q"], ctx.hyperparameters["R"])
    return LinearPolicy(gain, model["u_low"], model["u_high"])


class KalmanLQR(Policy):
    """u = -K x_hat, x_hat from a steady-state Kalman filter of y = x + v (one per episode)."""

    def __init__(self, model: dict, gain: np.ndarray, kalman: np.ndarray):
        self.a, self.b, self.gain, self.kalman = model["A"], model["B"], gain, kalman
        self.low, self.high = model["u_low"], model["u_high"]
        self.estimate = self.u = None

    def reset(self, n: int) -> None:
        self.estimate = self.u = None

    def act(self, obs: np.ndarray) -> np.ndarray:
        if self.estimate is None:  # first observation of the episodes: trust it
            self.estimate = obs.astype(float)
        else:
            predicted = self.estimate @ self.a.T + self.u @ self.b.T
            self.estimate = predicted + (obs - predicted) @ self.kalman.T
        self.u = np.clip(-self.estimate @ self.gain.T, self.low, self.high)
        return self.u

    ARRAYS = ("A", "B", "gain", "kalman", "u_low", "u_high")

    def artifact(self) -> Artifact:
        values = (self.a, self.b, self.gain, self.kalman, self.low, self.high)
        return Artifact({k: np.asarray(v, float) for k, v in zip(self.ARRAYS, values)}, {"kind": "plugin"})


def load_kalman_lqr(stored: Artifact) -> KalmanLQR:
    """A stored `KalmanLQR`, rebuilt (`benchsuite rescore`)."""
    a = stored.arrays
    return KalmanLQR({k: a[k] for k in ("A", "B", "u_low", "u_high")}, a["gain"], a["kalman"])


def lqg(ctx) -> Policy:
    model = ctx.capability("linear_model")()
    hp = ctx.hyperparameters
    gain = lqr_gain(model, hp["Q"], hp["R"])
    n = model["A"].shape[0]
    process, measurement = np.eye(n) * hp["process_noise"], np.eye(n) * hp["measurement_noise"]
    # Steady-state filter by duality: the prior covariance solves the DARE of (A', C'), C = I.
    prior = solve_discrete_are(model["A"].T, np.eye(n), process, measurement)
    kalman = prior @ np.linalg.inv(prior + measurement)
    return KalmanLQR(model, gain, kalman)


class ExpertPolicy(Policy):
    """The task's expert, ``expert(env) -> action``, acting on the attached evaluation envs."""

    def __init__(self, expert):
        self.expert, self.envs = expert, []

    def attach(self, envs) -> None:
        self.envs = list(envs)

    def act(self, obs: np.ndarray) -> np.ndarray:
        return np.stack([np.asarray(self.expert(env)) for env in self.envs[:len(obs)]])


def expert(ctx) -> Policy:
    return ExpertPolicy(ctx.capability("expert"))
