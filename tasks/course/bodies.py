"""Obstacle courses' bodies and their track geometry (001, ch. 4): plain data, no numpy.

Registering the tasks needs only these, so it imports no numpy.

`course` draws a course's obstacles from a body's `Layout`; `env` builds the body's MuJoCo env.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np

LOW, HIGH = 0, 1
STATIC = -1  # the seed of the thesis's static course (001 Sec. 4.1.2), not a random draw


@dataclass(frozen=True)
class Layout:
    """A body's course geometry (metres, along the track's +x axis from the start at x = 0)."""

    low: tuple[float, float]  # the top of a low obstacle
    high: tuple[float, float]  # the clearance under a high bar
    final: tuple[int, float]  # the fixed final obstacle: (kind, height)
    width: float  # across the track (y)
    first_slot: float = 2.0
    slot_length: float = 1.5
    n_random: int = 10
    min_gap: float = 0.5  # between the facing edges of consecutive obstacles
    low_depth: float = 0.3  # along the track
    bar_depth: float = 0.1
    bar_thickness: float = 1.0  # vertical: a bar is a wall above the clearance, not to be jumped
    goal_after_final: float = 1.25

    @property
    def final_x(self) -> float:
        return self.first_slot + self.n_random * self.slot_length + self.slot_length / 2

    @property
    def goal_x(self) -> float:
        return self.final_x + self.goal_after_final

    def envelopes(self) -> tuple[np.ndarray, np.ndarray]:
        """(11, 3) centres and half-sizes of the box each obstacle can occupy on any course: its slot's
        length, the track's width, up to the highest top (the final obstacle: its one box)."""
        import numpy as np

        top = max(self.low[1], self.high[1] + self.bar_thickness)
        x = np.append(self.first_slot + self.slot_length * (np.arange(self.n_random) + 0.5), self.final_x)
        half_x = np.append(np.full(self.n_random, self.slot_length / 2), max(self.low_depth, self.bar_depth) / 2)
        centres = np.stack([x, np.zeros_like(x), np.full_like(x, top / 2)], axis=1)
        return centres, np.stack([half_x, np.full_like(x, self.width / 2), np.full_like(x, top / 2)], axis=1)

    @property
    def margin(self) -> float:
        """How far a centre stays from its slot's ends, so that consecutive edges keep ``min_gap``."""
        return (self.min_gap + max(self.low_depth, self.bar_depth)) / 2


@dataclass(frozen=True)
class Body:
    """A gymnasium MuJoCo body env and its course."""

    env_class: str  # "module:Class", imported when an env is built
    xml: str  # the body env's own asset file
    layout: Layout
    target_speed: float  # m/s, for match_speed
    planar: bool  # qpos starts (x, z, pitch) rather than (x, y, z, quaternion)
    kwargs: dict = field(default_factory=dict)  # for the body env: its fall test is its is_healthy
    episode_steps: int = 1000


BODIES = {
    # Humanoid-v5 ends an episode when the torso drops below 1.0 m, which forbids crouching under
    # a bar; ours falls below 0.7 m, still under a kneeling torso (about 0.85 m), so every bar
    # (clearance >= 1.2 m, above the kneeling head at about 1.15 m) can be passed by a body that
    # stays up.
    "humanoid": Body("gymnasium.envs.mujoco.humanoid_v5:HumanoidEnv", "humanoid.xml",
                     Layout(low=(0.1, 0.4), high=(1.2, 1.6), final=(HIGH, 1.2), width=6.0), target_speed=5.0,
                     planar=False, kwargs={"healthy_z_range": (0.7, 2.5)}),
    # Walker2d-v5's own fall test (torso z in (0.8, 2.0), pitch in (-1, 1) rad) lets the top of the
    # torso down to about 0.97 m (z 0.8, pitched 0.9 rad), so bars from 1.1 m can be passed;
    # standing, the walker is 1.5 m tall.
    "walker": Body("gymnasium.envs.mujoco.walker2d_v5:Walker2dEnv", "walker2d_v5.xml",
                   Layout(low=(0.05, 0.3), high=(1.1, 1.4), final=(HIGH, 1.1), width=1.0), target_speed=3.0,
                   planar=True),
}
