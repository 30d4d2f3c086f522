"""The noisy continuous cart-pole of 003 (Weng, "Policy modulated PD controller").

Gymnasium's CartPole physics (same constants, Euler integration) driven by a continuous force,
with 003's reward and optional Gaussian observation noise. Two action interfaces:

* ``direct``: the action is the force u in [-10, 10] N.
* ``pd``: the action is four gains k in [-300, 300] and the force is the PD law
  u = clip(k_x x^ + k_xd xd^ + k_th th^ + k_thd thd^, -10, 10) on the *observed* state s^
  (noisy under the noisy protocol), i.e. proportional and derivative terms on x and theta.
"""

from __future__ import annotations

import functools
import math

import gymnasium as gym
import numpy as np

GRAVITY, MASS_CART, MASS_POLE, HALF_LENGTH = 9.8, 1.0, 0.1, 0.5  # gymnasium CartPole-v1
TAU = 0.02  # seconds per step
FORCE_MAX = 10.0
GAIN_MAX = 300.0
EPISODE_STEPS = 200
INIT_RANGE = 0.1  # every state uniform in [-0.1, 0.1] at reset
X_LIMIT, THETA_LIMIT = 2.4, 12 * 2 * math.pi / 360  # gymnasium CartPole's failure thresholds (optional here)
TOTAL_MASS = MASS_CART + MASS_POLE
POLE_MOMENT = MASS_POLE * HALF_LENGTH


def reward(state: np.ndarray, force: float) -> float:
    """003 eq. (8): R = cos(theta) - x^2 - 1e-4 u^2."""
    return math.cos(state[2]) - state[0] ** 2 - 1e-4 * force**2


def dynamics(state: np.ndarray, force: float) -> np.ndarray:
    """One Euler step of gymnasium's cart-pole equations (Florian 2007); theta wrapped to [-pi, pi)."""
    x, x_dot, theta, theta_dot = state
    cos, sin = math.cos(theta), math.sin(theta)
    temp = (force + POLE_MOMENT * theta_dot**2 * sin) / TOTAL_MASS
    theta_acc = (GRAVITY * sin - cos * temp) / (HALF_LENGTH * (4.0 / 3.0 - MASS_POLE * cos**2 / TOTAL_MASS))
    x_acc = temp - POLE_MOMENT * theta_acc * cos / TOTAL_MASS
    theta = (theta + TAU * theta_dot + math.pi) % (2 * math.pi) - math.pi
    return np.array([x + TAU * x_dot, x_dot + TAU * x_acc, theta, theta_dot + TAU * theta_acc])


def linear_model() -> dict:
    """The exact discrete-time linearization (Euler, small angles) about the upright equilibrium.

    Returns ``A``, ``B`` (x_{t+1} = A x_t + B u_t), ``dt`` and the force bounds; used by the LQR
    and LQG baselines, which know the true parameters as 003's LQR does.
    """
    d = HALF_LENGTH * (4.0 / 3.0 - MASS_POLE / TOTAL_MASS)
    a = np.zeros((4, 4))
    a[0, 1] = a[2, 3] = 1.0
    a[1, 2] = -POLE_MOMENT * GRAVITY / (TOTAL_MASS * d)
    a[3, 2] = GRAVITY / d
    b = np.array([0.0, (1 + POLE_MOMENT / (TOTAL_MASS * d)) / TOTAL_MASS, 0.0, -1.0 / (TOTAL_MASS * d)])
    return {"A": np.eye(4) + TAU * a, "B": (TAU * b)[:, None], "dt": TAU,
            "u_low": np.array([-FORCE_MAX]), "u_high": np.array([FORCE_MAX])}


@functools.cache
def _expert_gain() -> np.ndarray:
    """The LQR gain for the reward's own quadratic weights: x^2 (1), theta^2 (1/2, as cos theta is
    about 1 - theta^2 / 2) and u^2 (1e-4); velocities unweighted."""
    from scipy.linalg import solve_discrete_are

    model = linear_model()
    a, b, q, r = model["A"], model["B"], np.diag([1.0, 0.0, 0.5, 0.0]), np.array([[1e-4]])
    p = solve_discrete_are(a, b, q, r)
    return np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)


def expert(env) -> np.ndarray:
    """The cart-pole's expert (for imitation learning): LQR on the true state, not the noisy
    observation; the ``direct`` interface's force."""
    env = env.unwrapped
    if env.interface != "direct":
        raise ValueError(f"the cart-pole expert drives the 'direct' interface, not {env.interface!r}")
    return np.clip(-_expert_gain() @ env.state, -FORCE_MAX, FORCE_MAX).astype(np.float32)


class NoisyCartPoleEnv(gym.Env):
    """Observation [x, x_dot, theta, theta_dot] (+ N(0, obs_noise_std^2) noise); 200 steps.

    No early end by default; ``terminate_on_failure=True`` ends an episode, as gymnasium's CartPole
    does, once |x| > 2.4 or |theta| > 12 degrees.
    """

    metadata = {"render_modes": []}

    def __init__(self, context: dict | None = None, *, interface: str = "direct", obs_noise_std: float = 0.0,
                 max_steps: int = EPISODE_STEPS, terminate_on_failure: bool = False):
        if interface not in ("direct", "pd"):
            raise ValueError(f"interface must be 'direct' or 'pd', not {interface!r}")
        self.interface, self.max_steps = interface, max_steps
        self._option_noise_std = float(obs_noise_std)  # the protocol's level; a context may override it
        self.set_context(context or {})
        self.terminate_on_failure = terminate_on_failure
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (4,), np.float32)
        bound, dim = (FORCE_MAX, 1) if interface == "direct" else (GAIN_MAX, 4)
        self.action_space = gym.spaces.Box(-bound, bound, (dim,), np.float32)
        self.state = np.zeros(4)
        self._obs = np.zeros(4, np.float32)
        self._t = 0

    @property
    def context(self) -> dict:
        return {"obs_noise_std": self.obs_noise_std}

    def set_context(self, context: dict) -> None:
        """The only context parameter, the noise level, is set by the `map-noise` grid; the other protocols'
        contexts are empty and keep the level of their env option."""
        unknown = set(context) - {"obs_noise_std"}
        if unknown:
            raise ValueError(f"noisy-cartpole's only context parameter is obs_noise_std; got {sorted(unknown)}")
        self.obs_noise_std = float(context.get("obs_noise_std", self._option_noise_std))

    def _observe(self) -> np.ndarray:
        noise = self.np_random.normal(0.0, self.obs_noise_std, 4) if self.obs_noise_std else 0.0
        self._obs = (self.state + noise).astype(np.float32)
        return self._obs

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.state = self.np_random.uniform(-INIT_RANGE, INIT_RANGE, 4)
        self._t = 0
        return self._observe(), {}

    def force(self, action) -> float:
        action = np.asarray(action, dtype=np.float64)
        if self.interface == "direct":
            return float(np.clip(action[0], -FORCE_MAX, FORCE_MAX))
        gains = np.clip(action, -GAIN_MAX, GAIN_MAX)
        return float(np.clip(gains @ self._obs, -FORCE_MAX, FORCE_MAX))

    def step(self, action):
        u = self.force(action)
        self.state = dynamics(self.state, u)
        self._t += 1
        failed = abs(self.state[0]) > X_LIMIT or abs(self.state[2]) > THETA_LIMIT
        terminated = self.terminate_on_failure and failed
        return self._observe(), reward(self.state, u), terminated, self._t >= self.max_steps, {"force": u}


def make(context: dict | None = None, *, interface: str = "direct", **kwargs) -> NoisyCartPoleEnv:
    return NoisyCartPoleEnv(context, interface=interface, **kwargs)
