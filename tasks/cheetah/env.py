"""gymnasium's HalfCheetah-v5 with gravity, friction and joint stiffness as context parameters (000).

Observation, action, reward and the 1000-step episode are HalfCheetah-v5's. `set_context` writes
the model's fields in place from a copy of the nominal values (no XML parse, no recompile):

* gravity: the z component of ``model.opt.gravity`` (m/s^2).
* friction: the sliding coefficient (``geom_friction[:, 0]``) of *every* geom, floor included —
  MuJoCo combines two geoms' coefficients by their maximum, so a floor left at 0.4 would win.
* stiffness: ``jnt_stiffness`` of the six actuated joints (bthigh ... ffoot), replacing the XML's
  per-joint values (240, 180, 120, 180, 120, 60); the root joints stay free.

A parameter missing from the context keeps its nominal value; ``context`` reports the values in
force (stiffness as the mean over the actuated joints, so the nominal model reports 150).
"""

from __future__ import annotations

import warnings
from contextlib import contextmanager

import mujoco
from gymnasium.envs.mujoco.half_cheetah_v5 import HalfCheetahEnv
from gymnasium.wrappers import TimeLimit

EPISODE_STEPS = 1000
PARAMETERS = ("gravity", "friction", "stiffness")


@contextmanager
def _without_settotalmass_warning():
    """MuJoCo 3.3+ warns, on every compile, that HalfCheetah-v5's XML uses the deprecated
    ``settotalmass``; drop that one message (the model is unchanged), pass any other to Python."""
    previous = mujoco.get_mju_user_warning()

    def handler(message: str) -> None:
        if "settotalmass" not in message:
            warnings.warn(f"MuJoCo: {message}", RuntimeWarning, stacklevel=2)

    mujoco.set_mju_user_warning(handler)
    try:
        yield
    finally:
        mujoco.set_mju_user_warning(previous)


class RandomizedHalfCheetah(HalfCheetahEnv):
    def __init__(self, context: dict | None = None, **kwargs):
        with _without_settotalmass_warning():
            super().__init__(**kwargs)
        model = self.model
        self.actuated_joints = model.actuator_trnid[:, 0].copy()
        self._nominal = (model.opt.gravity.copy(), model.geom_friction.copy(), model.jnt_stiffness.copy())
        self._nominal_context = {"gravity": float(model.opt.gravity[2]), "friction": float(model.geom_friction[0, 0]),
                                 "stiffness": float(model.jnt_stiffness[self.actuated_joints].mean())}
        self.set_context(context or {})

    def set_context(self, context: dict) -> None:
        """Reset the three fields to nominal, then write the context's values (a few microseconds)."""
        if not context.keys() <= self._nominal_context.keys():
            raise ValueError(f"cheetah contexts take {PARAMETERS}; got {sorted(context)}")
        model = self.model
        gravity, friction, stiffness = self._nominal
        model.opt.gravity[:] = gravity
        model.geom_friction[:] = friction
        model.jnt_stiffness[:] = stiffness
        if "gravity" in context:
            model.opt.gravity[2] = context["gravity"]
        if "friction" in context:
            model.geom_friction[:, 0] = context["friction"]
        if "stiffness" in context:
            model.jnt_stiffness[self.actuated_joints] = context["stiffness"]
        self.context = {**self._nominal_context, **context}


def make(context: dict | None = None, *, interface: str = "direct", **kwargs):
    if interface != "direct":
        raise ValueError(f"cheetah-v0 offers only the 'direct' interface, not {interface!r}")
    return TimeLimit(RandomizedHalfCheetah(context, **kwargs), EPISODE_STEPS)
