"""Statistics across seeds, with rliable's definitions (Agarwal et al. 2021), vectorized and seeded.

rliable defines the aggregates and the intervals; its bootstrap (through `arch`) takes about a
second per interval, too slow for a leaderboard of thousands of cells, so the resampling here is
numpy's, with the same definitions (the tests check the numbers against rliable's):

* IQM: the mean of the middle 50% of the scores (``scipy.stats.trim_mean(x, 0.25)``), pooled over
  runs and tasks; mean and median: of the per-task means (for one task, both are its runs' mean).
* Stratified bootstrap: each task's runs are resampled with replacement on their own (strata),
  the aggregate is taken over the pooled resample; the 95% interval is the percentile interval.
* Probability of improvement P(X > Y): per task the Mann-Whitney statistic, the probability that
  a run of X beats a run of Y with ties counting half, averaged over tasks.

Every interval uses a fixed seed, so the same scores give the same bytes.
"""

from __future__ import annotations

import math

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import stats as scipy_stats

REPS = 2000
SEED = 0
LEVEL = 0.95

Scores = Sequence[float] | np.ndarray


# An aggregate maps the strata (one (reps, runs) array per task) to (reps,) scores.
def iqm(strata: Sequence[np.ndarray]) -> np.ndarray:
    return scipy_stats.trim_mean(np.concatenate(strata, axis=1), 0.25, axis=1)


def mean(strata: Sequence[np.ndarray]) -> np.ndarray:
    return np.mean([s.mean(axis=1) for s in strata], axis=0)


def median(strata: Sequence[np.ndarray]) -> np.ndarray:
    return np.median([s.mean(axis=1) for s in strata], axis=0)


@dataclass(frozen=True)
class Interval:
    point: float
    low: float
    high: float


def _strata(groups: Sequence[Scores]) -> list[np.ndarray]:
    strata = [np.asarray(g, dtype=float).ravel() for g in groups]
    if not strata or any(s.size == 0 for s in strata):
        raise ValueError("every stratum (task) needs at least one score")
    return strata


def _resample(strata: list[np.ndarray], rng: np.random.Generator, reps: int) -> list[np.ndarray]:
    """Per stratum a (reps, runs) array: its runs drawn with replacement from that stratum alone."""
    return [s[rng.integers(0, s.size, (reps, s.size))] for s in strata]


def _percentile(point: float, stat: np.ndarray, level: float) -> Interval:
    """``point`` with the percentile interval of its bootstrap distribution ``stat``."""
    tail = (1 - level) / 2 * 100
    low, high = np.percentile(stat, [tail, 100 - tail])
    return Interval(point, float(low), float(high))


def interval(groups: Sequence[Scores], aggregate: Callable = iqm, *, reps: int = REPS, seed: int = SEED,
             level: float = LEVEL) -> Interval:
    """The aggregate of ``groups`` (one group of run scores per task) and its stratified-bootstrap
    percentile interval."""
    strata = _strata(groups)
    point = float(aggregate([s[None, :] for s in strata])[0])
    return _percentile(point, aggregate(_resample(strata, np.random.default_rng(seed), reps)), level)


def difference(x: Scores, y: Scores, *, reps: int = REPS, seed: int = SEED, level: float = LEVEL) -> Interval:
    """mean(x) - mean(y) of two independent samples (e.g. one algorithm's seeds on two protocols), with
    a bootstrap percentile interval (each sample resampled on its own)."""
    xs, ys = _strata([x, y])
    rng = np.random.default_rng(seed)
    x, y = _resample([xs, ys], rng, reps)
    return _percentile(float(xs.mean() - ys.mean()), x.mean(axis=1) - y.mean(axis=1), level)


def ratio(x: Scores, y: Scores, *, reps: int = REPS, seed: int = SEED, level: float = LEVEL) -> Interval:
    """mean(x) / mean(y) of two independent samples, with a bootstrap percentile interval (each resampled on
    its own; resamples whose mean(y) is 0 dropped)."""
    xs, ys = _strata([x, y])
    x, y = _resample([xs, ys], np.random.default_rng(seed), reps)
    below = y.mean(axis=1)
    keep = below != 0
    return _percentile(float(xs.mean() / ys.mean()), x.mean(axis=1)[keep] / below[keep], level)


def _improvement(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """P(X > Y) + P(X = Y) / 2 over the last axis of x and y (runs), batched over leading axes."""
    diff = x[..., :, None] - y[..., None, :]
    return ((diff > 0) + 0.5 * (diff == 0)).mean(axis=(-2, -1))


def probability_of_improvement(x_groups: Sequence[Scores], y_groups: Sequence[Scores], *, reps: int = REPS,
                               seed: int = SEED, level: float = LEVEL) -> Interval:
    """rliable's P(X > Y): the mean over tasks of each task's Mann-Whitney probability that a run of X
    scores higher than a run of Y (higher is better: negate lower-is-better scores first), with a
    stratified-bootstrap interval (X's and Y's runs resampled within each task)."""
    xs, ys = _strata(x_groups), _strata(y_groups)
    if len(xs) != len(ys):
        raise ValueError(f"X has {len(xs)} tasks, Y {len(ys)}: compare them on the same tasks")
    point = float(np.mean([_improvement(x, y) for x, y in zip(xs, ys)]))
    rng = np.random.default_rng(seed)
    per_task = [_improvement(*_resample([x, y], rng, reps)) for x, y in zip(xs, ys)]
    return _percentile(point, np.mean(per_task, axis=0), level)


def normalize(score, low: float, high: float):
    """0 at the low reference (random), 1 at the high one (oracle or published best); works in either
    metric direction, since (score - low) / (high - low) rises as the score moves from low to high."""
    if high == low:
        raise ValueError(f"normalizing needs two different references (both are {low})")
    return (np.asarray(score, dtype=float) - low) / (high - low) + 0.0  # + 0.0: no "-0.00" for the low reference


def area_under_curve(steps: Sequence[int], values: Sequence[float]) -> float:
    """The mean height of a (normalized) learning curve over its steps (trapezoids; one point: its value)."""
    steps, values = np.asarray(steps, dtype=float), np.asarray(values, dtype=float)
    if steps.size == 1:
        return float(values[0])
    return float(np.trapezoid(values, steps) / (steps[-1] - steps[0]))


def steps_to_threshold(steps: Sequence[int], values: Sequence[float], threshold: float,
                       higher_is_better: bool = True) -> int | None:
    """The first curve point at which the curve reaches ``threshold``; None: not reached."""
    for step, value in zip(steps, values):
        if (value >= threshold) if higher_is_better else (value <= threshold):
            return int(step)
    return None


def seeds_needed(difference: Interval, n: int) -> int | None:
    """Seeds per algorithm at which a difference of means whose 95% interval is ``difference``, measured on ``n``
    seeds each, would have an interval that excludes 0, if the seeds' spread stays as measured (the interval
    narrows as 1/sqrt(seeds)): ``n`` where it excludes 0 already; None where the difference is 0."""
    if difference.low > 0 or difference.high < 0:
        return n
    if difference.point == 0:
        return None
    half = (difference.high - difference.low) / 2
    return max(n + 1, math.ceil(n * (half / abs(difference.point)) ** 2))
