"""The `drone-mapping-v0` task spec (002) and its metrics. Importing this module imports no simulation code."""

from __future__ import annotations

import dataclasses

from benchsuite.metrics import final_trace, mean
from benchsuite.specs import Budget, ContextSpace, Claim, MetricSpec, Parameter, Protocol, Published, Reference, Side, TaskSpec

SOURCE = "002 (Online Informative Path Planning), Sec. V-C"
MAPS_PER_SPLIT = 1e9  # training maps have seeds in [0, 1e9), evaluation maps in [1e9, 2e9)
VARIANCE_RANGE = (3.0, 15.0)  # the Gaussians' axis variances, 002 Sec. II-A (`world` reads it from here)
PEAK_VARIANCES = (1.5, 3, 5, 8, 11, 15, 25, 40)  # the map-families grid: sharper and smoother than 002's maps
CARD = """\
Source: `shared/seeds/002_1bddc946b4d0b0ae.txt` (*Online Informative Path Planning for Drone Mapping*).

| what | value | from |
|---|---|---|
| world | 20 x 20 units | 002 Sec. V-B |
| ground truth | sum of 4 Gaussian PDFs, means uniform in the world, axis variances uniform in [3, 15]; min-max normalized over X, mapped to [0.5, 1] | 002 Sec. II-A |
| map | a function of its seed alone; a context is `{"map": seed}` (floats floored to integers) | ours |
| evaluation grid | `map-families`: 8 families of maps, every Gaussian's axis variance at 1.5, 3, 5, 8, 11, 15, 25 or 40 (002's maps mix variances in [3, 15]), each family on the same 10 held-out maps' means; a point's score pools its 10 maps | issue 22 (002 evaluates 100 held-out maps); the values are ours: inside 002's range and sharper and smoother beyond it. Its policies come from `held-out-maps` by `benchsuite rescore` |
| actions | `discrete`: the 7 x 7 grid of cells, the drone flies to the cell's centre; `continuous`: a point in [-1, 1]^2 scaled to the world | 002 Sec. II-B, IV-E, V-B |
| belief | 7 x 7 cells of (mean, variance), prior (0, 1); a visit sets its cell's mean to the measurement and its variance to 0; a revisit replaces the mean | 002 Sec. II-D |
| observation | the (mean, variance) grid as a 2 x 7 x 7 image, scaled by 2v - 1 and clipped to [-1, 1] | 002 Sec. II-D |
| observation view | `global` (default): the grid covers the whole world. Option `view="centered"`: the grid shifted so the drone's cell is in the middle, cells off the world shown as known zeros (mean 0, variance 0) | 002 says both (Sec. II-E); our choice of default |
| measurement | the ground truth at the drone's point, noise-free; option `measurement_noise` (Gaussian SD) | 002 Sec. II-B |
| start | no measurement; for the centered view, a uniformly random cell (seeded by the episode) | ours |
| X | a 70 x 70 grid of cell-centred points (10 x 10 per belief cell), option `points_per_cell` | ours: "denser than the grids" (002 Sec. III) |
| belief at X | piecewise constant: a point takes its cell's mean | ours |
| map error | L = \\|\\|B(theta, X) - y\\|\\|_2 over X (its scale grows with X's density: on the 100 evaluation maps the prior's L_0 is 43.7 on average, 40.4 to 48.4) | 002 eq. 1-2 |
| reward | R_t = L_{t-1} - L_t, so the return is L_0 - L_T | 002 eq. 3-4 |
| episode | 20 steps | 002 Sec. V-B |
| evaluation | 100 held-out maps, 1 episode each, deterministic actions | 002 "100 trials" |
| learning curve | `paper`: 10 points, each on 5 of the 100 evaluation maps (the middle one of each fifth of the list: its 11th, 31st, 51st, 71st and 91st), 1 episode each; the final score uses all 100. Records made before this (no `curve_contexts` in their provenance) evaluated every curve point on all 100 | ours: 002 shows no training curves. The model-based agent plans over 5000 candidates through its 4 x 256 dynamics network for every map and step, so 100-map curve points took 66% of its cells (the 2 records that measured it). On 5 maps, a rerun of its seed 0 (3 processes on the 2 cores) spent 93 s of its 1155 s on them (8.1%), and one of DAgger's 0.4 s of 31 s (1.4%, against 16.1%), with the same final score as its recorded seed 0. Both reruns stay out of `leaderboard/results`: their seeds are recorded |
| training maps | 20 000 maps drawn once from the training seeds; each episode draws one | ours |
| metrics | `final_map_error` (primary, lower is better), `reward_per_step`, `return`; per-step traces of reward and map error | 002 Figs. 2-9 |
| pseudo-reward | 002 eq. 5 for the model-based agent: the grid mean of mu - sigma^2 of a (predicted) observation, on the belief's scale ([0, 1]) | 002 Sec. IV-C |
| expert | 002's Perfect agent: the candidate cell centre whose visit lowers L most (ground truth, noise-free look-ahead) | 002 Sec. IV-D |
| budgets | 002's per agent: PPO 300k, DQN 100k, TD3 300k, model-based 400k (40 x 10k random steps), BC 50k expert steps, DAgger 10k; 5 seeds | 002 Sec. V-A; the seeds are ours |
| DAgger's mixture | 002: "rollouts of step size 2000 were collected by the expert", with the imitation library's DAgger. Ours: in round k (from 0) the expert acts with probability beta = max(0, 1 - k/15), the library's default LinearBetaSchedule(15), else the learner; the expert labels every state. So 002's 5 rounds of 2000 steps run at beta 1, 14/15, ..., 11/15. Rows recorded before this (the learner acting from round 0) keep their own fingerprint; `beta_rampdown_rounds: 0` runs that variant | 002 Sec. V-A; imitation's `DAggerTrainer` |

### Why 002's map errors compare only in order

002's scale: it reports final map errors of 36.7 (model-based, discrete) and 38.3 (continuous)
without saying how dense X is; with our X the prior's error L_0 is about 44 and a random agent
ends near 36, so the two are comparable only in order, not in value.

### Why DAgger and TD3 lose to random

The per-step rewards of the recorded evaluation episodes (100 maps a seed) show where their steps
go: a step whose reward is 0 measured a cell already measured. DAgger with the beta schedule (5
seeds) spends 47.4% of its steps so, random 17.7% (discrete), BC 10.3%, PPO 4.8%, DQN 0.4%, the
model-based agent 0.3%. With 002's 5 rounds of 2000 steps the learner is trained on 10k labelled
states; it learns to go where the expert goes, not to avoid where it has been. TD3 (3 seeds) spends
74.1% of its steps re-measuring: seeds 0 and 1 return 0.40 and 0.38 (random 8.1), staying on one
cell after their first move; seed 2 returns 3.89. `scripts/td3_drone_probe.py` reproduces that
collapse, onto a corner, in minutes.

### Why the model-based agent, not DQN, does best here

002 puts DQN first, and says "a lot more effort went in to tuning the DQN hyperparameters". We run
DQN with the modifications 002 lists (Sec. V-A) and PPO with SB3's defaults, as 002 does; the
model-based agent plans one step on the pseudo-reward after 002's 40 x 10k random steps. It ends at
31.31 [31.22, 31.39] (5 seeds) against DQN's 32.26 [32.15, 32.38] and PPO's 33.95 (5 seeds each), and
it re-measures a cell (a step of zero reward) in 0.2% of its steps, all of them in seed 0 (0.9%). What 002's tuning changed beyond the listed values it does not say. BC, which 002
finds no better than random, clones 50k expert steps here and ends at 33.42 ± 0.14 (5 seeds), below
random's 35.54 but far above the expert's 29.11: it re-measures 10.3% of its steps.

### Why 002's map-error distributions compare differently here

002 compares the spread of each agent's final map errors over its 100 maps (Figs. 8-9). Its lines
read the SD over our 100 held-out maps, one per seed, and compare the seeds.
- **Most of every spread is the maps'.** The expert's SD is 1.13 on every seed: some maps are harder
  to map than others, for every agent. The RL agents' per-map errors correlate with the expert's
  (0.67 for DQN, 0.72 PPO, 0.82 and 0.78 the discrete and continuous model-based agents, 0.86 TD3;
  DAgger 0.59, BC 0.37), so their SDs differ by tenths: PPO 1.65, DQN 1.65, the model-based agent
  1.84 (discrete) and 1.55 (continuous), random 1.81 and 1.85, TD3 1.96 (3 seeds).
- **DQN is not the wider one.** Its SD equals PPO's (1.65 each: P 0.48) and lies below the
  model-based agent's.
- **The imitation learners are wider.** DAgger's SD is 2.49 and BC's 3.22, against random's 1.81:
  they act well on some maps and repeat cells on others (DAgger re-measures in 47.4% of its steps;
  the paragraph on DAgger and TD3 says so). So DAgger's range is not the base methods', and BC's SD
  is not smaller than random's.
- **Discrete against continuous.** The discrete PPO, DQN and model-based agents are narrower than
  TD3, as 002 says. They are not narrower than the continuous model-based agent (1.55), the narrowest
  learner here. It is narrower than TD3, where 002 found it wider.
"""


METRICS = (
    MetricSpec("final_map_error", final_trace("map_error"), higher_is_better=False,
               summary="the map error L after the episode's last step, mean over evaluation episodes"),
    MetricSpec("reward_per_step", lambda eps: mean([e.ret / e.length for e in eps]),
               summary="episode return over episode length, mean over evaluation episodes"),
)

SCALE = "Why 002's map errors compare only in order"  # the card's headings
LOSERS = "Why DAgger and TD3 lose to random"
BEST = "Why the model-based agent, not DQN, does best here"
SPREAD = "Why 002's map-error distributions compare differently here"
HELD_OUT = "held-out-maps"


def _better(text: str, where: str, pairs, kind: str = "better", why: str = "", measure: str = "score") -> tuple[Claim, ...]:
    """One claim of 002's per (a, b) pair of "algorithm" or "algorithm@interface" on the held-out maps
    (``measure="spread"``: a's map errors over the 100 maps are the narrower)."""
    def side(name: str) -> Side:
        algorithm, _, interface = name.partition("@")
        return Side(algorithm, HELD_OUT, interface)
    return tuple(Claim(text, where, kind, side(a), side(b), measure=measure, why=why) for a, b in pairs)


DISCRETE_LEARNERS, CONTINUOUS_LEARNERS = ("ppo", "dqn", "model-based", "dagger"), ("model-based@continuous", "td3")
DISCRETE_MEAN = ("the discrete agents have smaller mean ... error distributions compared to the continuous agents "
                 "(apart from the behavioural cloning agent)")


CLAIMS = (
    *_better("All three of our learned agents outperform the random agent in terms of both average reward and "
             "average map error", "002 V-C1", [("ppo", "random"), ("dqn", "random"), ("model-based", "random")]),
    *_better("The DQN agent performs the best", "002 V-C1", [("dqn", "ppo"), ("dqn", "model-based")], why=BEST),
    *_better("our PPO and model-based agents perform quite similarly", "002 V-C1", [("ppo", "model-based")], "tie",
             BEST),
    *_better("the Behavioural Cloning is unable to effectively learn and performs as well as the random agent",
             "002 V-C2", [("bc", "random")], "tie", BEST),
    *_better("DAgger, on the other hand, is able to outperform the random agent", "002 V-C2", [("dagger", "random")],
             why=LOSERS),
    *_better("The DAgger agent does not perform as well as the agents in V-C1", "002 V-C2",
             [("ppo", "dagger"), ("dqn", "dagger"), ("model-based", "dagger")]),
    *_better("Our model-based agent and TD3 agent both outperform the random agent", "002 V-C3",
             [("model-based@continuous", "random@continuous")]),
    *_better("Our model-based agent and TD3 agent both outperform the random agent", "002 V-C3",
             [("td3", "random@continuous")], why=LOSERS),
    *_better("the model-based agent achieves a higher final map error with a continuous action space compared to a "
             "discretized one", "002 V-C3", [("model-based@discrete", "model-based@continuous")]),
    *_better("TD3 had higher final map errors compared to the PPO, DQN, and DAgger experiments", "002 V-C3",
             [("ppo", "td3"), ("dqn", "td3"), ("dagger", "td3")]),
    *_better("As expected, the perfect agent has the lowest mean ... final map error", "002 V-C2",
             [("expert", "dqn")]),
    # 002's distributions of final map errors over its 100 maps (Figs. 8-9), as each seed's SD over ours:
    *_better("DQN actually had a wider distribution, despite producing the best averaged results", "002 V-C1 (Fig. 8)",
             [("ppo", "dqn"), ("model-based", "dqn")], why=SPREAD, measure="spread"),
    *_better("DAgger has a similar distribution range to the base methods", "002 V-C2 (Fig. 8)",
             [("dagger", "ppo"), ("dagger", "dqn"), ("dagger", "model-based")], "tie", SPREAD, "spread"),
    *_better("Behavioural Cloning has a similar map error distribution to the random agent, with a smaller standard "
             "deviation", "002 V-C2 (Fig. 8)", [("bc", "random")], why=SPREAD, measure="spread"),
    *_better("As expected, the perfect agent has the ... narrowest final map error distribution", "002 V-C2 (Fig. 8)",
             [("expert", other) for other in ("ppo", "dqn", "model-based", "bc", "dagger", "random")],
             why=SPREAD, measure="spread"),
    *_better("the continuous model-based agent has a lower averaged final map error ... compared to TD3",
             "002 V-C3 (Fig. 9)", [("model-based@continuous", "td3")]),
    *_better("the continuous model-based agent has ... a wider distribution compared to TD3. The relationship is "
             "similar to that of the TD3 agent and the random agent", "002 V-C3 (Fig. 9)",
             [("td3", "model-based@continuous"), ("random@continuous", "td3")], why=SPREAD, measure="spread"),
    # the discrete agents' smaller mean: the pairs no line above reads (PPO, DQN, DAgger against TD3 and the
    # model-based agent's two interfaces are there)
    *_better(DISCRETE_MEAN, "002 V-C3 (Figs. 8-9)", [("dqn", "model-based@continuous"), ("model-based", "td3")]),
    *_better(DISCRETE_MEAN, "002 V-C3 (Figs. 8-9)", [("ppo", "model-based@continuous")], why=BEST),
    *_better(DISCRETE_MEAN, "002 V-C3 (Figs. 8-9)", [("dagger", "model-based@continuous")], why=LOSERS),
    *_better("the discrete agents have ... narrower error distributions compared to the continuous agents (apart "
             "from the behavioural cloning agent)", "002 V-C3 (Figs. 8-9)",
             [(d, c) for d in DISCRETE_LEARNERS for c in CONTINUOUS_LEARNERS], why=SPREAD, measure="spread"),
)

RECORDED = "{}: mean final map error of 3 seeds at `paper` (leaderboard/results)"
SPEC = TaskSpec(
    id="drone-mapping-v0",
    entry_point="benchsuite_tasks.drone.env:make",
    summary="A drone maps a 20 x 20 scalar field (4 Gaussians) in 20 measurements; discrete or continuous moves (002)",
    context_space=ContextSpace((
        Parameter("map", 0, train=(0.0, MAPS_PER_SPLIT - 1), test=(MAPS_PER_SPLIT, 2 * MAPS_PER_SPLIT - 1),
                  doc="the map's seed"),
        Parameter("peak_variance", None, train=VARIANCE_RANGE, test=VARIANCE_RANGE, unit="world units^2",
                  randomized=False, doc="every Gaussian's axis variance (the seed's own, in [3, 15], when unset)"),
    )),
    protocols=(Protocol("held-out-maps", "train on maps from the training seeds; evaluate on 100 held-out maps",
                        train="train", eval="test", n_train=20_000, n_eval=100, context_seed=2000, disjoint=True),
               Protocol("map-families", "evaluation grid: families of maps, every peak of variance 1.5 to 40 (8 "
                        "families), each on 10 held-out maps", context_seed=2001, grid={"peak_variance": PEAK_VARIANCES},
                        pool={"map": tuple(MAPS_PER_SPLIT + i for i in range(10))})),
    budgets=(
        Budget("smoke", steps=200, seeds=1, eval_episodes=1, curve_points=1, curve_episodes=1, timeout=600,
               summary="seconds; exercises every code path"),
        Budget("paper", steps=300_000, seeds=5, eval_episodes=1, curve_points=10, curve_episodes=1, curve_contexts=5,
               timeout=6 * 3600,
               algorithm_steps={"dqn": 100_000, "model-based": 400_000, "bc": 50_000, "dagger": 10_000},
               summary="002's budget per agent (PPO, TD3 300k; DQN 100k; ...)"),
    ),
    default_budget="paper",
    metrics=("final_map_error", "reward_per_step", "return"),
    actions={"discrete": "discrete", "continuous": "continuous"},
    interfaces=("discrete", "continuous"),
    regimes=("proprioceptive", "privileged"),
    privileged="env",
    traces=("reward", "map_error"),
    capabilities={"expert": "benchsuite_tasks.drone.experts:perfect_action",
                  "pseudo_reward": "benchsuite_tasks.drone.env:pseudo_reward"},
    references=(
        Reference("low", 35.48, RECORDED.format("random"), "random", interface="discrete"),
        Reference("low", 35.59, RECORDED.format("random"), "random", interface="continuous"),
        Reference("high", 29.11, RECORDED.format("expert") + "; 002's Perfect agent", "expert"),
    ),
    threshold=33.0,  # steps to a final map error of 33 (between random's ~35.5 and the expert's ~29.1): ours
    published=(
        Published("held-out-maps", "model-based", 36.7, None, None, SOURCE, metric="final_map_error",
                  episodes=100, interface="discrete", why=SCALE),
        Published("held-out-maps", "model-based", 38.3, None, None, SOURCE, metric="final_map_error",
                  episodes=100, interface="continuous", why=SCALE),
    ),
    claims=CLAIMS,
    source="002_1bddc946b4d0b0ae.txt",
    card=CARD,
)

MULTI_CARD = """\
The multi-drone variant of `drone-mapping-v0` (same maps, protocol, belief, reward and metrics; see
its card). K = 3 drones share one belief; each step they fly in agent order (drone_0 first) and
each drone's reward is its own error reduction given the visits before it, so the rewards sum to
the team's; a cell already measured this step is not measured again (the later drone gets 0).

| what | value | from |
|---|---|---|
| drones | 3 (`n_drones`) | ours (002 has one drone) |
| per-drone observation | the shared (mean, variance) planes plus a constant identity plane (2i/(K-1) - 1), 3 x 7 x 7 | ours: lets one shared policy tell the drones apart |
| suite view | `TeamEnv`: observations stacked (3, 3, 7, 7), joint action (MultiDiscrete 3 x 49, or 3 x 2 continuous), team reward; the PettingZoo `ParallelEnv` is `env.unwrapped.parallel` | ours |
| expert | greedy oracle: drones in order each take the best cell (ground truth), never one an earlier drone took | ours, extending 002's Perfect agent |
| `paper` budget | 300k team steps for PPO with parameter sharing (900k drone transitions) | ours: 002's single-drone PPO budget |
"""

MULTI_SPEC = dataclasses.replace(
    SPEC,
    id="drone-mapping-multi-v0",
    entry_point="benchsuite_tasks.drone.multi:make_team",
    summary="Three drones map one field with a shared belief (PettingZoo ParallelEnv inside); 002's task, multi-agent",
    budgets=(SPEC.budgets[0], dataclasses.replace(SPEC.budgets[1], algorithm_steps={})),
    actions={"discrete": "multi-discrete", "continuous": "continuous"},  # the joint move: MultiDiscrete 3 x 49
    capabilities={"expert": "benchsuite_tasks.drone.multi:team_expert",
                  "team": "benchsuite_tasks.drone.multi:MultiDroneMappingEnv"},  # a team task: ParallelEnv inside
    published=(),
    claims=(),
    references=(Reference("low", 23.54, RECORDED.format("random"), "random"),
                Reference("high", 2.84, RECORDED.format("expert"), "expert")),
    card=MULTI_CARD,
)
