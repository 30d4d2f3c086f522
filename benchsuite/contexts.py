"""Context sets: sampled from a protocol's fixed seed (and a private split's secret), hashed, checked."""

from __future__ import annotations

import hashlib
import itertools
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from . import splits
from .errors import ProtocolError

if TYPE_CHECKING:
    from .specs import ContextSpace, Protocol, TaskSpec

Context = dict[str, float]


@dataclass(frozen=True)
class ContextSets:
    train: tuple[Context, ...]
    eval: tuple[Context, ...]
    train_hash: str
    eval_hash: str


def draw(space: ContextSpace, distribution: str, n: int, rng: np.random.Generator) -> list[Context]:
    """``n`` contexts uniform in the ``train`` or ``test`` ranges, or ``n`` copies of the default."""
    if distribution == "default" or not space.randomized:
        return [space.default() for _ in range(n)]
    return [{p.name: float(rng.uniform(*getattr(p, distribution))) for p in space.randomized} for _ in range(n)]


def grid(space: ContextSpace, values: Mapping[str, Sequence[float]], fixed: Mapping[str, float] = {},
         pool: Mapping[str, Sequence[float]] = {}) -> list[Context]:
    """Every combination of ``values`` (the first parameter varies slowest), each at every combination of
    ``pool`` (fastest), the other parameters at ``fixed`` or else their defaults."""
    axes, base = {**values, **pool}, {**space.default(), **fixed}
    return [{**base, **dict(zip(axes, point))} for point in itertools.product(*axes.values())]


def context_hash(contexts: Sequence[Mapping[str, float]], options: Mapping) -> str:
    """A short, stable hash of a context set together with the env options it runs under."""
    blob = json.dumps({"contexts": list(contexts), "options": dict(options)}, sort_keys=True, default=repr)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


_drawn: dict[tuple[int, int, str], tuple[TaskSpec, Protocol, ContextSets]] = {}  # per spec object: drawn once


def context_sets(task: TaskSpec, protocol: Protocol, split: str = "") -> ContextSets:
    """The protocol's training and evaluation contexts, identical on every machine and run (drawn
    once per process: a randomized course's 20k contexts take a quarter of a second). ``split``: a
    private evaluation split's name (`splits`; its evaluation contexts are drawn from its secret,
    its training contexts are the public ones)."""
    hit = _drawn.get((id(task), id(protocol), split))
    if hit is None or hit[0] is not task or hit[1] is not protocol:
        hit = _drawn[id(task), id(protocol), split] = (task, protocol, _draw_sets(task, protocol, splits.words(split)))
    return hit[2]


def _draw_sets(task: TaskSpec, protocol: Protocol, secret: tuple[int, ...]) -> ContextSets:
    rng = np.random.Generator(np.random.PCG64([task.version, protocol.context_seed]))
    train = draw(task.context_space, protocol.train, protocol.n_train, rng)
    # Same distribution: the eval contexts are the *next* draws of one stream, i.e. additional ones; a
    # private split's come from a stream of its own.
    if secret:
        rng = np.random.Generator(np.random.PCG64([task.version, protocol.context_seed, *secret]))
    evaluation = (grid(task.context_space, protocol.grid, protocol.fixed, protocol.pool) if protocol.grid
                  else draw(task.context_space, protocol.eval, protocol.n_eval, rng))
    if protocol.disjoint:
        overlap = [c for c in evaluation if c in train]
        if overlap:
            raise ProtocolError(f"protocol {protocol.name!r} of {task.id} claims disjoint contexts, "
                                f"but {len(overlap)} evaluation context(s) are training contexts; "
                                "set disjoint=False or draw from other ranges")
    options = {**protocol.env_kwargs, **({"nonstationary_period": protocol.nonstationary_period}
                                         if protocol.nonstationary_period else {})}
    return ContextSets(tuple(train), tuple(evaluation), context_hash(train, options), context_hash(evaluation, options))


def normalize(space: ContextSpace, context: Context) -> np.ndarray:
    """Each parameter mapped to [0, 1] over the union of its training and testing ranges."""
    values = []
    for p in space.randomized:
        lo, hi = min(p.train[0], p.test[0]), max(p.train[1], p.test[1])
        values.append((context[p.name] - lo) / (hi - lo) if hi > lo else 0.0)
    return np.asarray(values, dtype=np.float32)


def episode_seed(*parts: int) -> int:
    """A 32-bit seed derived from integers (protocol seed, run seed, context, episode)."""
    return int(np.random.SeedSequence(list(parts)).generate_state(1)[0])
