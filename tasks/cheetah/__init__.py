"""The `cheetah-v0` task spec (000). Importing this module imports no simulation code."""

from benchsuite.specs import Budget, ContextSpace, Parameter, Protocol, Claim, Published, Reference, Side, TaskSpec

SOURCE = "000 (Active Information Gathering), Table 2"
MAIN = "000 Main Results (environmental variations)"
PRIVILEGED_WHY = "Why privileged PPO does not clearly beat PPO"
INTRINSIC_WHY = "Why the intrinsic-reward row is above 000's"
SMOOTH_WHY = "Why the intrinsic reward's curves are not smoother here"
SEED = 1000  # train-to-test, train-to-train and the non-stationary protocol share their 15 training contexts
GRIDS = (  # the generalization maps' evaluation grids (issue 22): train ranges and test ranges both covered
    {"gravity": (-30, -25, -20, -15, -10, -7, -5, -3, -1), "friction": (0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9)},
    {"gravity": (-30, -26, -22, -18, -14, -10, -7, -5, -3, -1)},
    {"friction": (0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.75, 0.9)},
    {"stiffness": (2, 3, 4, 6, 8, 11, 14, 17, 20)},
)
OFF_GRID = {"gravity": -9.81, "friction": 0.4, "stiffness": 6.0}  # a grid's other parameters: nominal, except the
# stiffness: 6 N m/rad, the boundary of 000's ranges (the XML's 60-240 lies far outside both)
CARD = """\
Source: `shared/seeds/000_d4cf2b0ceeeba502.txt` (*Active Information Gathering Agent*).

| what | value | from |
|---|---|---|
| base env | gymnasium `HalfCheetah-v5`: its observation (17), action (6), reward and 1000-step episodes | 000 uses MuJoCo Half-Cheetah |
| gravity | z component of `opt.gravity`: train [-30, -7], test [-7, -1] m/s^2 | 000 Table 1 |
| friction | sliding friction of every geom, floor included: train [0.3, 0.9], test [0.1, 0.3] | 000 Table 1; "every geom" because MuJoCo takes the max of the two geoms' coefficients |
| stiffness | joint stiffness of the six actuated joints: train [6, 20], test [2, 6] | 000 Table 1; which joints is our choice (the root joints stay free) |
| nominal model | gravity -9.81, friction 0.4, the XML's per-joint stiffness (240, 180, 120, 180, 120, 60) | the `normal` protocol uses it unchanged |
| contexts | 15 training and 5 evaluation contexts, uniform in the ranges, from a fixed seed | 000 "15 different environments ... 5 different testing environments" |
| non-stationary | the context re-drawn from the same range every 200 steps | 000 evaluates "randomized and non-stationary" parameters; K = 200 is our choice (`nonstationary_period`) |
| evaluation | 2 episodes per evaluation context (10 per run), deterministic actions | 000 is silent; our choice |
| `paper` budget | each system's own samples: 8M steps (PPO baseline, privileged PPO, policy change), 2.5M (RMA-like, state representation), 4M (intrinsic reward); 5 seeds | 000 Table 2's "Samples" column |
| `paper-8m` budget | 8M steps for every system, 5 seeds | ours: the RMA-like variants at the PPO baseline's samples, so that Table 2's "fewer samples" claim can be read at equal samples too |
| `cpu` budget | 2M steps, 3 seeds | ours: a quick look, ~6 min per PPO cell on a quiet core with the default table (5.8k env steps/s); `paper` itself takes ~23 min at that rate |
| PPO table | 16 envs x 256 steps, minibatches of 1024, 5 epochs, lr 3e-4, GAE 0.95, clip 0.2, log-std -1, 256x256 ReLU, VecNormalize; `--table zoo`: rl-baselines3-zoo's (1 env, minibatches of 64, 20 epochs), the table of the rows recorded before the default changed | ours (000 gives no PPO hyper-parameters): the default learns as well per step at ~10x the speed (the README's study); ppo, privileged-ppo and rma's PPO phase share it |
| published | PPO baseline ~1000 (8M samples), RMA-like state representation ~2000 (2.5M), intrinsic reward ~1500 (4M); policy change "–" (no number) | 000 Table 2, read as asymptotic returns on train-to-test |
| published ordering | Normal PPO > Privilege PPO > PPO baseline and PPO in train range; PPO in test range "remarkably high" | 000 Main Results (no numbers given) |
| evaluation grids | `map-gravity-friction`: gravity (-30, -25, -20, -15, -10, -7, -5, -3, -1) x friction (0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9); `map-gravity`, `map-friction`, `map-stiffness`: each parameter alone across the union of its two ranges. The parameters off the grid: gravity -9.81 and friction 0.4 (nominal, inside the training ranges) and stiffness 6 N m/rad, the boundary of 000's two ranges (`fixed`) | issue 22 (000 evaluates only its 5 test contexts); the values are ours: both ranges covered, the boundary (-7, 0.3, 6) on the grid. Not the XML's stiffness (60-240), which lies far outside both ranges: a map there would show every policy out of distribution in stiffness, whatever the gravity and friction. A grid's policies come from `train-to-test` by `benchsuite rescore` |
| references | low: `random`'s recorded mean on each protocol (5 seeds at `paper`); high, on train-to-test only: 2000, 000's best published number (the RMA-like agent); the other protocols have no published number, so their rows are not normalized | ours, fixed numbers: a row's normalized score does not move as oracle runs arrive |

Note on stiffness: HalfCheetah-v5 does not override the XML's stiffness; its joints are stiff
(60-240 N m/rad), so Table 1's [2, 20] makes every actuated joint much softer than nominal. We
use the numbers literally as 000 states them.

Privileged information (the `privileged` and `privileged-training` regimes) is the context
normalized to [0, 1] over the union of each parameter's training and testing ranges.

### Why the 8M PPO seeds spread

At the `paper` budget (8M steps), PPO's six train-to-test seeds score 2515.60, 2997.94, 312.82,
625.54, 1765.24 and 2904.80 (seeds 0 to 5): mean 1853.66, 95% interval [1026.26, 2660.86], just
above 000's ~1000 (the first five seeds' [728.39, 2558.46] held it), with a wide spread. The
records say where the spread comes from. The two low seeds are low
on every one of the five test contexts (seed 2: 242 to 383 per context; seed 3: 233 to 788), so no
single context explains them. Their learning curves, measured on those contexts, peaked and fell:
seed 2's at 971 at 4.6M steps, ending near 380; seed 3's at 1945 at 4M, falling to -128 at 7.2M and
ending at 481. Seed 4's curve swings between 1008 and 1996 over its last five points. The best
seeds' curves stay near 2500-3150. So the seeds differ in how stable late training is, not in which
contexts they meet. An evaluation at the curve's best point would score them higher; the suite scores the
final policy, as 000's "asymptotic" numbers suggest. Seed 0 run again on another CPU model (AMD
EPYC; its record is from an Intel Xeon) scored 2553.71: a run repeats bit for bit on one machine,
not across CPU models (floating-point rounding differs), and the first record stays.

### Why privileged PPO does not clearly beat PPO

At 8M steps privileged PPO's five train-to-test seeds score 2370.36, 2771.31, 1025.00, 1355.36 and
3489.29: 2202.26 [1426.22, 2978.31], ahead of PPO's 1853.66 [1026.26, 2660.86] (6 seeds) by 349 in
the mean, with P(privileged better) 0.57 [0.20, 0.87], short of the 0.9 the verdict asks. It stays
behind PPO trained and evaluated in the training range (`train-to-train`, 5 seeds: 2762.82
[1879.94, 3385.62], P(privileged better) 0.28; see the next section). What the records and the encoding show:
- **The privileged input is never one the policy learned from.** It is the context normalized to
  [0, 1] over the union of each parameter's two ranges. On that scale the training contexts cover
  gravity [0, 0.79], friction [0.25, 1] and stiffness [0.22, 1]; the test contexts lie in [0.79, 1],
  [0, 0.25] and [0, 0.22]. So every evaluation context is outside the training contexts in all three
  inputs at once: the policy extrapolates from them, it does not look up a value it trained on.
  000 does not say how it encodes its privileged information.
- **The same late instability as PPO.** The curves peaked at 3512, 3562, 1644, 3566 and 3752
  (seeds 0 to 4); seed 0's peak came at 1.4M steps and its last point is 2385, seed 3's at 2.2M,
  ending at 2262.
- **Evaluation noise as large as the gap.** Each of the 5 test contexts gets 2 episodes, which
  differ only in their initial state. In 8 of the 55 such pairs of the 11 train-to-test runs (both
  rows) the two episodes differ by more than 1000 (median 289): privileged seed 3 scores 102 and
  2751 in its first context, and its final score, 1355.36, lies far below its last curve point on
  the same contexts (2262, one episode each). With seeds spread this much (SD 1014 for privileged
  PPO, 1161 for PPO), a gap of 349 cannot reach P >= 0.9 at 5 and 6 seeds.

### Why the test range is not the easier one here

000 finds PPO "in test range" remarkably high, the testing domain "comparatively easier". Ours is
the other way round so far, at 8M steps: PPO trained and evaluated in the test range
(`test-to-test`, 5 seeds) scores 1559.15, 1971.37, 2817.17, 1651.96 and 2011.53 (2002.24 [1678.72, 2423.00]), in the training range
(`train-to-train`, 5 seeds) 3214.59, 2885.18, 1056.45, 3015.74 and 3642.17 (2762.82 [1879.94, 3385.62]), and on the nominal
model (`normal`, 5 seeds: 10378.17, 10021.33, 11111.07, 9863.93, 10073.40) 10289.58 [9968.78, 10715.06].
- `train-to-train` is steady within each seed: seeds 0, 1, 3 and 4 score 2259 to 4127 on their five
  contexts, the two episodes of each within 110 of each other, their curves flat over the last ten
  points (3155-3234, 2855-2923, 2951-3040; seed 4's 2836-3711). Seed 2 settled in a slower gait: 861 to 1280 on every
  context, its curve at 1027-1055 over its last ten points and never above 1055.
- `test-to-test` is uneven across its five contexts and unstable within them: seed 0 scores 811 to
  2866 per context, seed 1 1154 to 4050, seed 2 1413 to 6639, seed 3 649 to 2709, seed 4 917 to 4430; in one context each
  of seeds 0 and 1, one episode fails (seed 0: -75 and 1523; seed 1: 1870 and -29, at gravity -1.09).
  Their curves end at 1386, 2041, 2459, 1521 and 2005 (seed 3's last ten points 1460-1835, seed 4's 1873-2132).
- Not the low friction alone: the context with the least friction (0.16, gravity -4.65) scores
  highest in all five seeds (2858-2866, 4032-4050, 6601-6639, 2462-2709, 4324-4430), and the one closest to the
  training range (gravity -6.88, friction 0.26) lowest in four (811-960, 1154-1177, 1413-1433, 1010-1013;
  seed 3 scores 1431-1533 there and 649-699 at gravity -1.09).

### Why the intrinsic-reward row is above 000's

000 gives the RMA-like agent with the intrinsic reward ~1500 at 4M samples, below the state
representation's ~2000: the intrinsic reward "somewhat hampers the performance at convergence". Our
five seeds at 4M score 3357.58, 2611.18, 3730.22, 2423.47 and 3340.70: 3092.63 [2682.00, 3503.26],
above 000's number and above rma's five-seed 2415.33 [1731.04, 3099.61] (P(rma better) 0.32): both
lines are "not reproduced".
- **Where training stopped.** Seed 0's curve (40 points, one episode per context) peaked at 3824 at
  2.2M steps; at 3.5M to 4M it reads 210, 2382, 283, -50, 361 and 3303. Its final policy landed on a
  high point of that swing: 100k steps earlier it would have scored near 361. Seed 1's is steadier:
  its peak, 2946, came at 2.9M, and its last eight points lie between 2276 and 2846. Seed 2's last
  ten points lie between 1907 and 3768, its highest at the end; seed 3's between 1615 and 2786; seed
  4's between 1059 and 3444, its highest at the end (it dipped to 1023 at 3.0M and recovered by 3.3M).
- **Per context.** Seed 0 scores 2021 to 3828 per context, seed 1 687 to 3044; in both, one episode
  of the same context falls far below its pair (2021 and 3293; 687 and 2006). Seed 2 scores 2895 to
  4201, seed 3 1883 to 2873, seed 4 2250 to 3872; their two episodes of a context are never more than
  230 apart.
- **What ours adds.** Phase 1's PPO optimizes the normalized reward plus 0.1 times the adaptation
  module's information gain, I_t = H(q(z | h_{t-1})) - H(q(z | h_t)) in nats (the rma plugin's
  docstring; `intrinsic_scale` in its table). 000 gives the gain's form, I = H(s) - H(s | o), not
  its weight.

### Why the intrinsic reward's curves are not smoother here

000 says the intrinsic reward "smoothes the training curve" (Table 2's discussion). Its line reads each
seed's curve roughness: the mean absolute change between consecutive points of its learning curve,
40 points each (rma's over 2.5M steps, a point every 62.5k; the intrinsic reward's over 4M, every 100k).
- **The seeds.** rma: 324.3, 706.4, 566.5, 278.0 and 676.2 (mean 510.29). The intrinsic reward:
  723.7, 290.0, 573.4, 395.5 and 393.7 (mean 475.25). Lower in the mean, but the two sets overlap
  seed for seed: the line's P(smoother) is 0.48 [0.12, 0.88], far from 0.9, "not reproduced".
- **Over the second half** of each curve, where the intrinsic reward has trained longer than rma has
  at all, the intrinsic reward is the rougher one: 547 in the mean against rma's 510. Seeds 0 and 2
  swing by over 800 a point (seed 0's last points: 210, 2382, 283, -50, 361, 3303).
- **Not the same curve as 000's.** Ours evaluates the policy on the 5 held-out test contexts, one
  episode each, deterministic actions. 000's is presumably its training curve, of episodes in the
  training contexts with the stochastic policy, which averages over more episodes; it does not say.

### PPO when the parameters change within an episode

000 trains and evaluates with "randomized and non-stationary" parameters and gives no number for the
non-stationary case. `train-to-test-nonstationary` is our reading of it: the context is re-drawn every
200 steps, from the training range in training and from the test range in evaluation (each episode
starts in one of the 5 test contexts and meets 4 more draws). No report line reads this row. At 8M
steps its first two seeds (of 5; the other three are training) score 1728.62 and 1698.98 (mean
1713.80), inside the spread of PPO's six train-to-test seeds (1853.66 [1026.26, 2660.86]).
- **Per episode** it is uneven: seed 0 scores 1227 and 17 in the two episodes that start in test
  context 0, 2242 to 2708 in those of contexts 1 and 2, and 722 to 2677 in those of 3 and 4; seed 1
  scores -357 and -149 in both episodes of context 4 and 750 to 3442 in the others.
- **Its curves** (on the test contexts with their drift, one episode each): seed 0's last ten points lie
  between 1041 and 2375, its peak 2446 at 5.4M steps; seed 1's swing between 246 and 3157, its peak
  3348 at 1.4M.

000's "Possible Extensions" (wind on OmniDrones' drones: "Privilege PPO reaches a similar score as
Normal PPO, and they both outperform PPO baseline") is not a line: it is another simulator, which this
task does not build, and 000 gives no number.

### RMA's runs before rma 0.2.0

The rma plugin built its adaptation module phi before PPO seeded torch, so phi's first weights came
from torch's global generator, which a fresh process seeds at random. Each such run is a fair run of
its configuration (phi's initialization is PyTorch's default, whichever the draw), but rerunning its
cell gives another draw, not its bits. Every rma, rma-intrinsic-reward and rma-policy-change record
made with rma 0.1.0 (`provenance.algorithm_plugin`) is of that kind. From 0.2.0 phi's first weights
come from the agent's seed, and a rerun gives the same bits (the plugin's test
`test_the_same_seed_trains_the_same_weights_whatever_state_torch_was_in`). The two versions share
their rows: the algorithm and its distribution of outcomes are the same.
"""

SPEC = TaskSpec(
    id="cheetah-v0",
    entry_point="benchsuite_tasks.cheetah.env:make",
    summary="Half-Cheetah with randomized gravity, friction and joint stiffness; train and test ranges (000)",
    context_space=ContextSpace((
        Parameter("gravity", -9.81, train=(-30.0, -7.0), test=(-7.0, -1.0), unit="m/s^2"),
        Parameter("friction", 0.4, train=(0.3, 0.9), test=(0.1, 0.3)),
        Parameter("stiffness", None, train=(6.0, 20.0), test=(2.0, 6.0), unit="N m/rad",
                  doc="None: the XML's per-joint values"),
    )),
    protocols=(
        Protocol("train-to-test", "000's PPO baseline: 15 training-range contexts -> 5 testing-range ones",
                 train="train", eval="test", n_train=15, n_eval=5, context_seed=SEED, disjoint=True),
        Protocol("train-to-train", "000's PPO in train range: evaluated on 5 additional training-range contexts",
                 train="train", eval="train", n_train=15, n_eval=5, context_seed=SEED, disjoint=True),
        Protocol("test-to-test", "000's PPO in test range: 15 testing-range contexts -> 5 additional ones",
                 train="test", eval="test", n_train=15, n_eval=5, context_seed=SEED + 1, disjoint=True),
        Protocol("normal", "000's Normal PPO: the nominal model, no variation", context_seed=SEED + 2),
        Protocol("train-to-test-nonstationary", "train-to-test, the context re-drawn every 200 steps",
                 train="train", eval="test", n_train=15, n_eval=5, context_seed=SEED, disjoint=True,
                 nonstationary_period=200),
        *(Protocol(f"map-{'-'.join(grid)}", f"evaluation grid: {' x '.join(grid)}; off it: " + ", ".join(
            f"{k} {v:g}" for k, v in OFF_GRID.items() if k not in grid), train="train", n_train=15, context_seed=SEED,
                   grid=grid, fixed={"stiffness": 6.0} if "stiffness" not in grid else {}) for grid in GRIDS),
    ),
    budgets=(
        Budget("smoke", steps=1000, seeds=1, eval_episodes=1, curve_points=1, curve_episodes=1, timeout=600,
               summary="seconds; exercises every code path"),
        Budget("cpu", steps=2_000_000, seeds=3, eval_episodes=2, curve_points=20, curve_episodes=1,
               timeout=4 * 3600, summary="CPU scale: about 6 minutes per PPO cell on one core"),
        Budget("paper", steps=8_000_000, seeds=5, eval_episodes=2, curve_points=40, curve_episodes=1,
               algorithm_steps={"rma": 2_500_000, "rma-intrinsic-reward": 4_000_000},
               timeout=24 * 3600, summary="000 Table 2: each system's own samples (PPO 8M, RMA-like 2.5M and 4M)"),
        Budget("paper-8m", steps=8_000_000, seeds=5, eval_episodes=2, curve_points=40, curve_episodes=1,
               timeout=24 * 3600, summary="8M samples for every system: RMA-like variants at the PPO baseline's budget"),
    ),
    default_budget="cpu",
    regimes=("proprioceptive", "privileged", "privileged-training"),
    references=(
        *Reference.per_protocol("low", "random", "random: mean of 5 seeds at `paper` (leaderboard/results)", {
            "train-to-test": -195.88, "train-to-train": -227.46, "test-to-test": -209.13, "normal": -322.44,
            "train-to-test-nonstationary": -203.88}),
        Reference("high", 2000, "000 Table 2: RMA-like (state representation), ~2000 at 2.5M samples, its best",
                  "published RMA-like", protocol="train-to-test"),
    ),
    threshold=1000.0,  # the leaderboard's steps-to-threshold: 000's PPO baseline asymptote
    published=(
        Published("train-to-test", "ppo", 1000, None, None, SOURCE, note="asymptotic, 8M samples",
                  why="Why the 8M PPO seeds spread"),
        Published("train-to-test", "rma", 2000, None, None, SOURCE, note="RMA-like, state representation; 2.5M samples"),
        Published("train-to-test", "rma-intrinsic-reward", 1500, None, None, SOURCE,
                  note="RMA-like, intrinsic reward; 4M samples", why=INTRINSIC_WHY),
    ),
    claims=(
        Claim("Privilege PPO outperforms PPO baseline", MAIN, "better", Side("privileged-ppo", "train-to-test"),
              Side("ppo", "train-to-test"), why=PRIVILEGED_WHY),
        Claim("Privilege PPO outperforms ... PPO in train range", MAIN, "better",
              Side("privileged-ppo", "train-to-test"), Side("ppo", "train-to-train"), why=PRIVILEGED_WHY),
        Claim("[Privilege PPO] is beaten by Normal PPO", MAIN, "better", Side("ppo", "normal"),
              Side("privileged-ppo", "train-to-test")),
        Claim("PPO in test range achieves remarkably high performance, indicating that the testing domain might be "
              "comparatively easier than the training domain", MAIN, "better", Side("ppo", "test-to-test"),
              Side("ppo", "train-to-train"), why="Why the test range is not the easier one here"),
        Claim("a final score 2.0x higher than standard RL algorithms", "000 abstract, Table 2", "ratio",
              Side("rma", "train-to-test"), Side("ppo", "train-to-test"), value=2.0),
        Claim("a notable 3.2x improvement in sample efficiency", "000 Table 2 (2.5M against 8M samples)", "ratio",
              Side("rma", "train-to-test"), Side("ppo", "train-to-test"), value=3.2, measure="steps"),
        Claim("directly incorporating the intrinsic reward ... somewhat hampers the performance at convergence",
              "000 Table 2", "better", Side("rma", "train-to-test"), Side("rma-intrinsic-reward", "train-to-test"),
              why=INTRINSIC_WHY),
        Claim("directly incorporating the intrinsic reward, although it smoothes the training curve", "000 Table 2",
              "better", Side("rma-intrinsic-reward", "train-to-test"), Side("rma", "train-to-test"),
              measure="roughness", why=SMOOTH_WHY),
    ),
    planned=(Side("ppo", "train-to-test-nonstationary"), Side("rma-policy-change", "train-to-test"),
             Side("rma", "train-to-test", budget="paper-8m"),
             *(Side("random", p) for p in ("normal", "train-to-test", "train-to-train", "test-to-test",
                                            "train-to-test-nonstationary"))),  # 000's other systems and protocols
    source="000_d4cf2b0ceeeba502.txt",
    card=CARD,
)
