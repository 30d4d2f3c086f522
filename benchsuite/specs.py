"""The typed records the suite is made of: what a task is, how it is evaluated, what an algorithm needs.

Plugins build these and hand them to `register`; the core validates them. Everything here is
cheap to import: no gymnasium, torch or mujoco (listing tasks must stay instant).
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, get_args

from .errors import BenchsuiteError, ProtocolError, UnknownIdError
from .references import load_object, why_unresolved  # noqa: F401 (load_object: part of the plugin API here)

ID_PATTERN = re.compile(r"^[a-z0-9][a-z0-9-]*-v(\d+)$")
Distribution = Literal["train", "test", "default"]
DISTRIBUTIONS = get_args(Distribution)  # a protocol's train and eval split names
REGIMES = ("proprioceptive", "privileged", "privileged-training")
NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.-]*$"  # every name that ends up in a record, a path or a page (<= 100)
NAME = re.compile(NAME_PATTERN)
ALL = "all"  # `evaluate --plugin all`, `--interface all`: every one, so no algorithm or interface may take the name


def check_names(owner: str, kind: str, names) -> None:
    """Names must be plain: letters, digits, '_', '.', '-', no leading dot or dash, at most 100 characters."""
    for name in names:
        if not (isinstance(name, str) and len(name) <= 100 and NAME.fullmatch(name)):
            raise BenchsuiteError(f"{owner}: {kind} name {name!r} is not a plain name (letters, digits, '_', '.', '-'; "
                                  "no leading dot or dash; at most 100 characters): rename it")


@dataclass(frozen=True)
class Parameter:
    """One context parameter with its training and testing ranges (closed intervals)."""

    name: str
    default: float | None  # None: the env keeps its own nominal value
    train: tuple[float, float]
    test: tuple[float, float]
    unit: str = ""
    doc: str = ""
    randomized: bool = True  # False: never drawn, nor shown to oracles; only an evaluation grid sets it (its
    # default must then be None: the other protocols' contexts leave it to the env)

    def __post_init__(self):
        if not self.randomized and self.default is not None:
            raise BenchsuiteError(f"parameter {self.name!r}: a parameter only grids set has no default (None)")
        for label, (lo, hi) in (("train", self.train), ("test", self.test)):
            if lo > hi:
                raise BenchsuiteError(f"parameter {self.name!r}: {label} range [{lo}, {hi}] is empty")


@dataclass(frozen=True)
class ContextSpace:
    """The named parameters a task randomizes. An empty space has one context: the nominal one."""

    parameters: tuple[Parameter, ...] = ()

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)

    @property
    def randomized(self) -> tuple[Parameter, ...]:
        """The parameters protocols draw (and oracles see); the others only evaluation grids set."""
        return tuple(p for p in self.parameters if p.randomized)

    def default(self) -> dict[str, float]:
        return {p.name: float(p.default) for p in self.parameters if p.default is not None}

    def ranges_overlap(self) -> bool:
        """Whether a context can lie in both the training and the testing ranges: every parameter's two ranges
        share more than an end point (with no parameters, both hold only the nominal context)."""
        return all(max(p.train[0], p.test[0]) < min(p.train[1], p.test[1]) or p.train == p.test
                   for p in self.randomized)


@dataclass(frozen=True)
class Protocol:
    """Which contexts train and which evaluate.

    Contexts are drawn from ``context_seed`` (fixed and versioned with the task): the first
    ``n_train`` draws train and the next ``n_eval`` evaluate, so when both come from the same
    distribution the evaluation contexts are *additional* ones. ``disjoint`` claims no evaluation
    context equals a training one; the suite checks the claim.

    ``grid`` makes it an evaluation grid (a generalization map): its evaluation contexts are every
    combination of the listed parameter values, the other parameters at ``fixed`` values or else their
    defaults, and ``n_eval`` follows. Its policies are those of other protocols, evaluated again (`benchsuite rescore`); a sweep
    runs it only when it is named.
    """

    name: str
    summary: str
    train: Distribution = "default"
    eval: Distribution = "default"
    n_train: int = 1
    n_eval: int = 1
    context_seed: int = 0
    disjoint: bool = False
    env_kwargs: Mapping[str, Any] = field(default_factory=dict)
    nonstationary_period: int | None = None  # re-sample the context every K steps within an episode
    grid: Mapping[str, Sequence[float]] = field(default_factory=dict)  # parameter -> values: an evaluation grid
    fixed: Mapping[str, float] = field(default_factory=dict)  # a grid's other parameters, where not their defaults
    pool: Mapping[str, Sequence[float]] = field(default_factory=dict)  # parameter -> values every grid point is
    # evaluated at, and its score pooled over (the drone's maps of one family)

    def __post_init__(self):
        for split in ("train", "eval"):
            if getattr(self, split) not in DISTRIBUTIONS:
                raise UnknownIdError(f"{split} distribution", getattr(self, split), DISTRIBUTIONS,
                                     f"protocol {self.name!r}")
        grid, pool = ({name: tuple(float(v) for v in values) for name, values in axes.items()}
                      for axes in (self.grid, self.pool))
        if any(not values or not all(map(math.isfinite, values)) for values in (*grid.values(), *pool.values())):
            raise ProtocolError(f"protocol {self.name!r}: each grid parameter needs at least one finite value")
        object.__setattr__(self, "grid", grid)
        object.__setattr__(self, "pool", pool)
        object.__setattr__(self, "fixed", {name: float(v) for name, v in self.fixed.items()})
        if (self.fixed or pool) and not grid:
            raise ProtocolError(f"protocol {self.name!r}: `fixed` and `pool` set the other parameters of a grid; "
                                "give a grid")
        if grid:
            object.__setattr__(self, "n_eval", math.prod(len(v) for v in (*grid.values(), *pool.values())))

    @property
    def pooled(self) -> int:
        """Evaluation contexts per grid point (`pool`)."""
        return math.prod(len(v) for v in self.pool.values())

    def crosses_ranges(self) -> bool:
        """Whether it trains in one range and evaluates in the other."""
        return {self.train, self.eval} == {"train", "test"}


@dataclass(frozen=True)
class Budget:
    """How much training a cell gets and how thoroughly the suite evaluates it."""

    name: str
    steps: int | Mapping[str, int]  # one number, or one per protocol name
    algorithm_steps: Mapping[str, int] = field(default_factory=dict)  # per algorithm id, where a source
    # gives each agent its own budget (002: DQN 100k, PPO 300k, ...); wins over ``steps``
    seeds: int = 1
    eval_episodes: int = 10  # per evaluation context, for the final score
    curve_points: int = 5  # evaluations during training, for learning curves (saved training state is a
    # checkpoint: `evaluate --checkpoint-every`)
    curve_episodes: int = 3  # per evaluation context, at each curve point
    curve_contexts: int | None = None  # evaluation contexts each curve point uses: an evenly spread subset of
    # the protocol's (`spread`), where acting is costly; None: all of them. The final score always uses all
    timeout: float = 3600.0  # seconds per cell before its worker is killed
    memory_mb: float | None = None  # address-space limit per cell (RLIMIT_AS); None: none. Opt-in: CUDA and
    # JAX reserve far more virtual memory than they use, so no one default suits every plugin
    summary: str = ""

    def __post_init__(self):
        steps = self.steps.values() if isinstance(self.steps, Mapping) else [self.steps]
        for what, values in (("steps", [*steps, *self.algorithm_steps.values()]), ("seeds", [self.seeds]),
                             ("eval_episodes", [self.eval_episodes]), ("curve_episodes", [self.curve_episodes]),
                             ("curve_contexts", [] if self.curve_contexts is None else [self.curve_contexts]),
                             ("timeout", [self.timeout]),
                             ("memory_mb", [] if self.memory_mb is None else [self.memory_mb])):
            bad = [v for v in values if not (isinstance(v, (int, float)) and 0 < v < math.inf)]
            if bad:
                raise BenchsuiteError(f"budget {self.name!r}: {what} must be positive (got {bad[0]!r}), and finite")
        if self.curve_points < 0:
            raise BenchsuiteError(f"budget {self.name!r}: curve_points must be 0 or more (got {self.curve_points})")

    def steps_for(self, protocol: str, algorithm: str | None = None) -> int:
        if algorithm in self.algorithm_steps:
            return int(self.algorithm_steps[algorithm])
        if isinstance(self.steps, Mapping):
            if protocol not in self.steps:
                raise BenchsuiteError(f"budget {self.name!r} names no steps for protocol {protocol!r}; it is for "
                                      f"{', '.join(map(repr, self.steps))}: pick one of those, or another budget")
            return int(self.steps[protocol])
        return int(self.steps)


@dataclass(frozen=True)
class Published:
    """A number a source document reports, quoted beside ours on the leaderboard."""

    protocol: str
    algorithm: str
    mean: float
    sd: float | None
    seeds: int | None
    source: str
    metric: str = "return"
    episodes: int | None = None
    note: str = ""
    interface: str = ""  # the action interface the number is for, where the task has several
    why: str = ""  # a heading of the task's card that explains why ours differs, where it does (`reproduce`)


@dataclass(frozen=True)
class Side:
    """One of the two rows a `Claim` compares: an algorithm on a protocol ("" interface: the algorithm's
    default; "" regime: its own, not one of the task's observation ablations; "" budget: the claim's; ""
    table: the algorithm's default hyper-parameters, else a named table of its, `--table`)."""

    algorithm: str
    protocol: str
    interface: str = ""
    regime: str = ""
    budget: str = ""  # where a source gives the two sides different samples (001: 5M with, 13M without)
    table: str = ""  # where a source compares hyper-parameters (001 Fig. 4.14: three learning rates)


def paper_budget(names: Sequence[str]) -> str:
    """Of a task's budgets, the one the reproduction report reads the source's numbers at: ``paper``, else the last."""
    return "paper" if "paper" in names else names[-1]


Measure = Literal["score", "steps", "roughness", "spread"]  # what a claim compares of each seed (`Claim`)
MEASURES = get_args(Measure)


@dataclass(frozen=True)
class Claim:
    """A source's ordering or ratio claim, declared beside its published numbers; `benchsuite reproduce`
    computes its verdict from the records.

    ``kind``: ``better``, ``a`` beats ``b``; ``tie``, the two do not differ; ``ratio``, ``a`` over ``b`` is
    ``value`` (000's "2.0x higher final score"). ``measure``: ``score``, each seed's final score; ``steps``,
    each seed's training steps to the task's threshold (fewer is better; a seed that never reaches it counts
    its whole budget, a bound the report marks); ``roughness``, each seed's mean absolute change between
    consecutive points of its learning curve (lower is smoother: 000's "it smoothes the training curve");
    ``spread``, the standard deviation of each seed's per-episode scores (lower is narrower: 002's "a wider
    distribution" of map errors over its 100 maps).
    """

    text: str  # the source's own words
    source: str  # where it says so
    kind: Literal["better", "tie", "ratio"]
    a: Side
    b: Side
    value: float | None = None  # the claimed ratio (``kind="ratio"``)
    measure: Measure = "score"
    budget: str = "paper"  # the budget whose rows test it
    why: str = ""  # a heading of the task's card that explains a non-reproduction

    def __post_init__(self):
        if self.kind not in ("better", "tie", "ratio") or self.measure not in MEASURES:
            raise BenchsuiteError(f"claim {self.text[:40]!r}: kind must be better, tie or ratio, measure one of "
                                  f"{', '.join(MEASURES)}")
        if (self.kind == "ratio") != (self.value is not None):
            raise BenchsuiteError(f"claim {self.text[:40]!r}: a ratio claim states its value, other kinds none")


@dataclass(frozen=True)
class Reference:
    """A fixed score the leaderboard normalizes to: 0 at the ``low`` reference, 1 at the ``high`` one.

    A documented number with its source (a published score, or a named run of random, an expert or an
    LQR), never the mean of whatever runs happen to be recorded: rows stay comparable as runs arrive.
    ``protocol`` and ``interface`` narrow where it applies ("" = every one); the most specific wins.
    """

    role: Literal["low", "high"]
    score: float
    source: str  # where the number comes from, e.g. "000 Table 2" or "random: 5 seeds at `paper`, 2026-12-14"
    label: str  # what scored it, as the plots name its line: "random", "published RMA-like"
    protocol: str = ""
    interface: str = ""

    @classmethod
    def per_protocol(cls, role: str, label: str, source: str, scores: Mapping[str, float]) -> tuple[Reference, ...]:
        return tuple(cls(role, score, source, label, protocol=protocol) for protocol, score in scores.items())

    def __post_init__(self):
        if self.role not in ("low", "high"):
            raise BenchsuiteError(f"reference role {self.role!r} must be 'low' or 'high'")
        if not (isinstance(self.score, (int, float)) and math.isfinite(self.score)):
            raise BenchsuiteError(f"reference {self.label!r}: score must be a finite number (got {self.score!r})")


def card_headings(card: str) -> list[str]:
    """The Markdown headings of a task card, without their #s."""
    return [line.lstrip("#").strip() for line in card.splitlines() if re.match(r"^#{1,6} ", line)]


def heading_anchor(heading: str) -> str:
    """GitHub's anchor for a Markdown heading: lower case, punctuation dropped, spaces to dashes."""
    return re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-")


def pick_reference(references: Iterable, role: str, protocol: str, interface: str):
    """The reference of ``role`` that applies to (protocol, interface), the most specific first; or None.
    Takes `Reference` or its snapshot twin (anything with those fields)."""
    fits = [r for r in references if r.role == role and r.protocol in ("", protocol) and r.interface in ("", interface)]
    return max(fits, key=lambda r: (bool(r.protocol), bool(r.interface)), default=None)


ActionKind = Literal["continuous", "discrete", "multi-discrete"]  # Box, Discrete, MultiDiscrete: a team's joint
# discrete move is "multi-discrete", which an algorithm made for one Discrete choice (DQN) cannot take


@dataclass(frozen=True)
class TaskSpec:
    """A versioned task: environment factory, contexts, protocols, budgets, metrics and references.

    ``entry_point`` is a lazy ``"module:attr"`` callable ``make(context, *, interface, **env_kwargs)``
    returning a gymnasium env whose ``unwrapped`` has ``set_context(dict)``. ``actions`` is the
    action kind of every interface, or a mapping interface -> kind when they differ. ``traces``
    names what evaluation records at every step: ``reward``, or a key of the env's ``info``.
    """

    id: str
    entry_point: str | Callable
    summary: str
    protocols: tuple[Protocol, ...]
    budgets: tuple[Budget, ...]
    context_space: ContextSpace = ContextSpace()
    metrics: tuple[str, ...] = ("return",)  # the first is the primary score
    shown: tuple[str, ...] = ()  # metrics the leaderboard's tables show beside the primary (success_rate)
    threshold: float | None = None  # a primary-metric level whose first curve point the leaderboard reports
    main_protocol: str | None = None  # the protocol the suite-level aggregate takes (default: the first)
    actions: ActionKind | Mapping[str, ActionKind] = "continuous"
    interfaces: tuple[str, ...] = ("direct",)
    traces: tuple[str, ...] = ()
    renders: bool = False  # its env takes render_mode="rgb_array", width, height: rollout GIFs (--render)
    privileged: Literal["observation", "env"] = "observation"  # what an oracle gets: the normalized context
    # appended to its observation, or (``env``) the evaluation envs themselves, to read the ground truth
    regimes: tuple[str, ...] = ("proprioceptive",)
    observations: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)  # the task's own observation
    # regimes (listed in ``regimes`` too): name -> env options, in training and evaluation. An ablation of
    # what the policy sees (``no-obstacle-obs``); any proprioceptive algorithm can run under one
    capabilities: Mapping[str, str] = field(default_factory=dict)  # e.g. linear_model -> "module:attr"
    capability_interfaces: Mapping[str, tuple[str, ...]] = field(default_factory=dict)  # a capability that serves
    # only some interfaces (cart-pole's expert gives the direct force): an algorithm needing it runs only there
    references: tuple[Reference, ...] = ()  # fixed normalization levels (low = 0, high = 1), with sources
    published: tuple[Published, ...] = ()
    claims: tuple[Claim, ...] = ()  # the source's ordering and ratio claims (`benchsuite reproduce`)
    planned: tuple[Side, ...] = ()  # rows the source runs that no number or claim reads ("" budget: the
    # task's paper one); `reproduce --missing` plans their seeds with the rest
    reported: bool = True  # False: a variant whose source's published numbers another task reports
    source: str = ""
    card: str = ""  # Markdown: every choice made where the source is silent
    default_budget: str = "default"

    def __post_init__(self):
        if not ID_PATTERN.fullmatch(self.id):
            raise BenchsuiteError(f"task id {self.id!r} must look like 'name-v0' (lower case, a version)")
        for kind, names in (("protocol", [p.name for p in self.protocols]), ("budget", [b.name for b in self.budgets]),
                            ("interface", self.interfaces), ("regime", [*self.regimes, *self.observations]),
                            ("metric", self.metrics)):
            check_names(f"task {self.id!r}", kind, names)
        if ALL in self.interfaces:
            raise BenchsuiteError(f"task {self.id!r}: interface name {ALL!r} is reserved (`--interface all`)")
        for kind, items in (("protocol", self.protocols), ("budget", self.budgets)):
            names = [i.name for i in items]
            if len(set(names)) != len(names):
                raise BenchsuiteError(f"task {self.id!r} declares a {kind} twice: {names}")
        bad = set(self.regimes) - set(REGIMES) - set(self.observations)
        if bad:
            raise BenchsuiteError(f"task {self.id!r}: unknown regimes {sorted(bad)}; known: {REGIMES}, "
                                  "or declare a task regime in `observations`")
        if not set(self.shown) <= set(self.metrics):
            raise BenchsuiteError(f"task {self.id!r}: shown metrics {sorted(set(self.shown) - set(self.metrics))} "
                                  "must be among its metrics")
        unlisted = set(self.observations) - set(self.regimes)
        if unlisted:
            raise BenchsuiteError(f"task {self.id!r}: observation regimes {sorted(unlisted)} must be in `regimes` too")
        if self.default_budget not in {b.name for b in self.budgets}:
            raise UnknownIdError("budget", self.default_budget, [b.name for b in self.budgets],
                                 f"task {self.id!r} (its default_budget)")
        for name, interfaces in self.capability_interfaces.items():
            if name not in self.capabilities or not set(interfaces) <= set(self.interfaces):
                raise BenchsuiteError(f"task {self.id!r}: capability_interfaces names {name!r} with {list(interfaces)}; "
                                      f"it must be one of its capabilities {sorted(self.capabilities)}, served on "
                                      f"some of its interfaces {list(self.interfaces)}")
        self._check_disjoint_ranges()
        for protocol in self.protocols:
            for name in (*protocol.grid, *protocol.fixed, *protocol.pool):
                if name not in self.context_space.names:
                    raise UnknownIdError("context parameter", name, self.context_space.names,
                                         f"task {self.id!r} (the grid of protocol {protocol.name!r})")
        self._check_references()
        self._check_claims()

    def _check_references(self) -> None:
        protocols = {p.name for p in self.protocols}
        seen = set()
        for r in self.references:
            if not isinstance(r, Reference):
                raise BenchsuiteError(f"task {self.id!r}: references must be Reference objects (got {r!r}); "
                                      "e.g. Reference('low', -195.9, 'random: 5 seeds at paper', 'random')")
            if r.protocol and r.protocol not in protocols:
                raise UnknownIdError("protocol", r.protocol, sorted(protocols), f"task {self.id!r} (reference {r.label!r})")
            if r.interface and r.interface not in self.interfaces:
                raise UnknownIdError("interface", r.interface, list(self.interfaces),
                                     f"task {self.id!r} (reference {r.label!r})")
            where = (r.role, r.protocol, r.interface)
            if where in seen:
                raise BenchsuiteError(f"task {self.id!r} declares two {r.role} references for protocol "
                                      f"{r.protocol or '*'!r}, interface {r.interface or '*'!r}: keep one")
            seen.add(where)

    def _check_claims(self) -> None:
        """Claims and planned rows name this task's protocols, interfaces, regimes and budgets; every ``why``
        names a heading of its card, where the explanation is."""
        headings = card_headings(self.card)
        for side in self.planned:
            self._check_side(side, side.budget or self.paper_budget, "a planned row")
        for claim in self.claims:
            for side in (claim.a, claim.b):
                self._check_side(side, side.budget or claim.budget, "a claim")
            if claim.measure == "steps" and self.threshold is None:
                raise BenchsuiteError(f"task {self.id!r}: a claim on steps needs the task's threshold")
        for why in [c.why for c in self.claims] + [p.why for p in self.published]:
            if why and why not in headings:
                raise UnknownIdError("card heading", why, headings, f"task {self.id!r} (a claim's why)")

    def _check_side(self, side: Side, budget: str, what: str) -> None:
        where = f"task {self.id!r} ({what})"
        protocols, budgets = [p.name for p in self.protocols], [b.name for b in self.budgets]
        if side.protocol not in protocols:
            raise UnknownIdError("protocol", side.protocol, protocols, where)
        if side.interface and side.interface not in self.interfaces:
            raise UnknownIdError("interface", side.interface, self.interfaces, where)
        if side.regime and side.regime not in self.regimes:
            raise UnknownIdError("regime", side.regime, self.regimes, where)
        if budget not in budgets:
            raise UnknownIdError("budget", budget, budgets, where)

    @property
    def paper_budget(self) -> str:
        return paper_budget([b.name for b in self.budgets])

    def reference(self, role: str, protocol: str, interface: str) -> Reference | None:
        return pick_reference(self.references, role, protocol, interface)

    def _check_disjoint_ranges(self) -> None:
        """A protocol from one range to the other that claims disjoint contexts needs ranges that do not overlap."""
        for protocol in self.protocols:
            if protocol.disjoint and protocol.crosses_ranges() and self.context_space.ranges_overlap():
                ranges = "; ".join(f"{p.name} train {list(p.train)}, test {list(p.test)}"
                                   for p in self.context_space.parameters) or "no context parameters"
                raise ProtocolError(f"task {self.id!r}: protocol {protocol.name!r} claims disjoint contexts, but its "
                                    f"train and test ranges overlap ({ranges}): put some parameter's test range "
                                    "outside its train range, or set disjoint=False")

    def unresolved_code(self) -> str | None:
        """Why its entry point or a capability would not load (`why_unresolved`), or None. Only where the plugin's
        code may run (the registration process): it imports the references' packages."""
        references = [("entry_point", self.entry_point), *((f"capability {k!r}", v) for k, v in self.capabilities.items())]
        for what, target in references:
            reason = why_unresolved(target)
            if reason:
                return f"task {self.id!r}: {what} {reason}"
        return None

    @property
    def version(self) -> int:
        return int(ID_PATTERN.match(self.id).group(1))

    @property
    def primary_metric(self) -> str:
        return self.metrics[0]

    def action_kind(self, interface: str) -> str:
        return self.actions if isinstance(self.actions, str) else self.actions[interface]

    def protocol(self, name: str) -> Protocol:
        return _pick("protocol", name, {p.name: p for p in self.protocols}, self.id)

    def budget(self, name: str) -> Budget:
        return _pick("budget", name, {b.name: b for b in self.budgets}, self.id)

    def capability(self, name: str) -> Any:
        if name not in self.capabilities:
            raise BenchsuiteError(f"task {self.id!r} offers no {name!r}; it offers {sorted(self.capabilities)}")
        return load_object(self.capabilities[name])

    def make_env(self, context: Mapping[str, float] | None = None, *, protocol: Protocol | None = None,
                 interface: str = "direct", regime: str = "proprioceptive", split: Literal["train", "eval"] = "train",
                 **kwargs):
        """One environment in ``context`` with the protocol's options, observation regime and, for a
        non-stationary protocol, the context re-drawn from the ``split``'s distribution every K steps
        (the training one unless the evaluator asks for ``split="eval"``): `envs.make`."""
        from . import envs  # gymnasium: not imported by listing tasks

        return envs.make(self, context, protocol=protocol, interface=interface, regime=regime, split=split, **kwargs)


def _pick(kind: str, name: str, items: Mapping[str, Any], owner: str):
    if name not in items:
        raise UnknownIdError(kind, name, items, owner)
    return items[name]


@dataclass(frozen=True)
class AlgorithmSpec:
    """An algorithm as a plugin registers it. ``train(ctx: TrainContext) -> Policy``.

    ``requires`` names task capabilities the algorithm cannot run without (``linear_model``,
    ``expert``, ...); ``interface`` is the action interface it drives by default, or None for
    the task's first interface whose action kind it handles (a cell may pick another).
    """

    id: str
    train: Callable | str
    summary: str = ""
    actions: frozenset[str] = frozenset({"continuous"})
    interface: str | None = "direct"
    regime: str = "proprioceptive"
    requires: frozenset[str] = frozenset()
    hyperparameters: Mapping[str, Any] | str = field(default_factory=dict)  # by task id, or "pkg:file.yml"
    overrides: Mapping[str, Any] = field(default_factory=dict)  # laid over every task's hyper-parameters: one
    # plugin can register variants (rma, rma-intrinsic-reward) that differ in one hyper-parameter, a row each
    accepts: str | Iterable[str] | None = None  # the hyper-parameter names it takes, or a "module:Class" whose
    # keyword arguments they are (SB3's); checked before any cell runs. None: unchecked
    deterministic_eval: bool = True
    trains: bool = True  # False for fixed controllers (random, LQR): budgets' steps do not apply
    load_policy: Callable | str | None = None  # rebuilds a stored policy of kind "plugin" (`artifacts`) from its
    # Artifact; None: the algorithm's policies are stored as sb3 or linear ones, or not at all
    cpus: float = 1.0  # what one cell asks a cluster scheduler for (`--executor ray`)
    gpus: float = 0.0

    def __post_init__(self):
        if not re.fullmatch(r"[a-z0-9][a-z0-9_-]*", self.id):
            raise BenchsuiteError(f"algorithm id {self.id!r}: use lower-case letters, digits, '-' or '_'")
        if self.id == ALL:
            raise BenchsuiteError(f"algorithm id {ALL!r} is reserved (`evaluate --plugin all` runs every algorithm)")
        object.__setattr__(self, "actions", frozenset(self.actions))
        object.__setattr__(self, "requires", frozenset(self.requires))
        if self.accepts is not None and not isinstance(self.accepts, str):
            object.__setattr__(self, "accepts", tuple(self.accepts))
        if self.regime not in REGIMES:
            raise BenchsuiteError(f"algorithm {self.id!r}: unknown regime {self.regime!r}; known: {REGIMES}")

    def default_interface(self, task: TaskSpec) -> str:
        """The interface this algorithm drives on ``task`` unless a cell names another."""
        if self.interface is not None:
            return self.interface
        handled = [i for i in task.interfaces if task.action_kind(i) in self.actions]
        return handled[0] if handled else task.interfaces[0]

    def compatible(self, task: TaskSpec, interface: str | None = None, regime: str | None = None) -> str | None:
        """None when this algorithm can run on ``task`` (through ``interface``, default its own, and in
        ``regime``, default its own; another only if it is one of the task's observation regimes and
        this algorithm is proprioceptive), else the reason it cannot."""
        interface = interface or self.default_interface(task)
        regime = regime or self.regime
        if interface not in task.interfaces:
            return f"{self.id} drives the {interface!r} interface; {task.id} offers {list(task.interfaces)}"
        if self.interface is not None and interface != self.interface:
            return f"{self.id} drives only the {self.interface!r} interface, not {interface!r}"
        kind = task.action_kind(interface)
        if kind not in self.actions:
            return (f"{self.id} handles {'/'.join(sorted(self.actions))} actions; {task.id}'s {interface!r} "
                    f"interface has {kind} actions")
        if regime != self.regime and (self.regime != "proprioceptive" or regime not in task.observations):
            return (f"{self.id} runs in the {self.regime!r} regime; it can take only {task.id}'s own observation "
                    f"regimes {sorted(task.observations)}, and only if it is proprioceptive")
        if regime not in task.regimes:
            return f"{self.id} needs the {regime!r} regime; {task.id} offers {list(task.regimes)}"
        missing = sorted(self.requires - set(task.capabilities))
        if missing:
            return f"{self.id} needs {', '.join(missing)}, which {task.id} does not offer"
        for name in sorted(self.requires):
            served = task.capability_interfaces.get(name, task.interfaces)
            if interface not in served:
                return (f"{self.id} needs {task.id}'s {name}, which serves only the {'/'.join(served)} interface, "
                        f"not {interface!r}")
        return None


@dataclass(frozen=True)
class MetricSpec:
    """A score computed from the evaluation episodes of one run: ``fn(episodes) -> float``."""

    id: str
    fn: Callable[[Sequence[Any]], float]
    higher_is_better: bool = True
    summary: str = ""

    def __post_init__(self):
        check_names("a metric plugin", "metric", [self.id])
