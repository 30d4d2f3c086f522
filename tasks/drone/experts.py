"""002's Perfect agent: with the ground truth, fly to the point whose visit reduces the map error most."""

from __future__ import annotations

import numpy as np

from .world import WORLD


def perfect_action(env):
    """The expert's action in one env (drone mapping's ``expert`` capability). Discrete: the best of
    the N x N cells. Continuous: the best cell centre of the same grid, as a point in [-1, 1]^2 (the
    oracle does not search inside cells)."""
    drones, interface = env.unwrapped.drones, env.unwrapped.interface
    centres = interface.centres if interface.kind == "discrete" else env.unwrapped.expert_centres
    best = int(np.argmax(drones.gains(centres)[0]))
    if interface.kind == "discrete":
        return best
    return (centres[best] / WORLD * 2.0 - 1.0).astype(np.float32)
