"""Obstacle courses (001, ch. 4): a course's obstacles and goal, drawn from its seed and layout.

10 randomized obstacles sit in slots along a straight track, then a fixed final obstacle, then the goal.
Pure numpy; a course is a function of its seed and layout.

Two kinds of obstacle: ``LOW`` boxes standing on the ground (to be jumped or stepped over; their
height is the box's top) and ``HIGH`` bars (to be passed under; their height is the clearance
under the bar). The two kinds' height ranges never overlap, so a height alone tells the kind.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bodies import HIGH, LOW, STATIC, Layout


@dataclass(frozen=True)
class Course:
    kind: np.ndarray  # (11,) LOW or HIGH, the final obstacle last
    x: np.ndarray  # (11,) centre along the track
    height: np.ndarray  # (11,) top (LOW) or clearance (HIGH)
    layout: Layout

    def depth(self) -> np.ndarray:
        return np.where(self.kind == LOW, self.layout.low_depth, self.layout.bar_depth)

    def far_edge(self) -> np.ndarray:
        """Where each obstacle ends along the track: a body past it has cleared it."""
        return self.x + self.depth() / 2

    def boxes(self) -> tuple[np.ndarray, np.ndarray]:
        """MuJoCo box geoms: (11, 3) centres and (11, 3) half-sizes."""
        layout, depth = self.layout, self.depth()
        low = self.kind == LOW
        bottom = np.where(low, 0.0, self.height)
        top = np.where(low, self.height, self.height + layout.bar_thickness)
        centres = np.stack([self.x, np.zeros_like(self.x), (bottom + top) / 2], axis=1)
        half = np.stack([depth / 2, np.full_like(self.x, layout.width / 2), (top - bottom) / 2], axis=1)
        return centres, half


def generate(layout: Layout, seed: int, low_height: float | None = None, bar_clearance: float | None = None) -> Course:
    """The course of ``seed``: per slot a kind (even odds), a height uniform in its kind's range and
    a centre uniform in the slot less ``margin`` at both ends. ``STATIC`` gives the thesis's
    static course instead: low and high alternating at the slot centres, the low ones rising and
    the high ones dropping from easiest to hardest. ``low_height`` and ``bar_clearance`` (evaluation
    grids) set every low box's top and every bar's clearance but the final obstacle's."""
    n = layout.n_random
    starts = layout.first_slot + layout.slot_length * np.arange(n)
    if seed == STATIC:
        kind = np.arange(n) % 2
        steps = np.linspace(0.0, 1.0, (n + 1) // 2)
        lows = layout.low[0] + steps * (layout.low[1] - layout.low[0])
        highs = layout.high[1] - steps * (layout.high[1] - layout.high[0])
        height = np.where(kind == LOW, np.repeat(lows, 2)[:n], np.repeat(highs, 2)[:n])
        x = starts + layout.slot_length / 2
    else:
        rng = np.random.default_rng([int(seed), 1])
        kind = rng.integers(0, 2, n)
        fraction = rng.random(n)
        height = np.where(kind == LOW, layout.low[0] + fraction * (layout.low[1] - layout.low[0]),
                          layout.high[0] + fraction * (layout.high[1] - layout.high[0]))
        x = starts + layout.margin + rng.random(n) * (layout.slot_length - 2 * layout.margin)
    final_kind, final_height = layout.final
    if low_height is not None:
        height = np.where(kind == LOW, _within(low_height, layout.low, "low_height"), height)
    if bar_clearance is not None:
        height = np.where(kind == HIGH, _within(bar_clearance, layout.high, "bar_clearance"), height)
    return Course(np.append(kind, final_kind).astype(np.int64), np.append(x, layout.final_x),
                  np.append(height, final_height), layout)


def _within(value: float, bounds: tuple[float, float], name: str) -> float:
    """``value`` if inside its kind's range (the boxes' compiled envelopes hold no more)."""
    if not bounds[0] <= value <= bounds[1]:
        raise ValueError(f"{name} {value:g} m lies outside this body's range [{bounds[0]:g}, {bounds[1]:g}] m")
    return float(value)
