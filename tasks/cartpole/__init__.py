"""The noisy cart-pole task specs (003). Importing this module imports no simulation code.

`noisy-cartpole-v0` never ends an episode early; `noisy-cartpole-v1` is the same task with
gymnasium's failure termination, which 003's own numbers suggest (see the card).
"""

import dataclasses

from benchsuite.specs import Budget, Claim, ContextSpace, Parameter, Protocol, Published, Reference, Side, TaskSpec

SOURCE = "003 (Weng), Table II"
NOISY_WHY = "Why the noisy rows do not reproduce 003"  # a heading of v1's card, for its noisy learners' lines
LEARNERS_NOISY = {("noisy", "sac"), ("noisy", "pd-sac")}
NEAR_MAX_WHY = "Why the near-200 rows miss 003's numbers"  # another, for these published numbers
NEAR_MAX = {("noiseless", "sac"), ("noiseless", "lqr"), ("noisy", "lqr")}
CONVERGENCE_WHY = "Why SAC's faster convergence shows in the curves, not in the verdict"  # v1's steps claim
NOISE_LEVELS = (0.0, 0.01, 0.02, 0.035, 0.05, 0.075, 0.1, 0.15, 0.2)  # the map's sweep: 003's two levels and beyond
CARD = """\
Source: `shared/seeds/003_3c35c13747ffbf41.txt` (Weng, *Efficient learning in noisy environment
using policy modulated PD controller*).

| what | value | from |
|---|---|---|
| physics | gymnasium CartPole constants: g = 9.8, cart 1.0 kg, pole 0.1 kg, half-length 0.5 m, dt = 0.02 s, Euler | 003 uses "the classical cart-pole"; constants are gymnasium's (choice) |
| action (`direct`) | force u in [-10, 10] N | 003 III-B |
| action (`pd`) | four gains in [-300, 300]; u = clip(k_x x + k_xd xd + k_th th + k_thd thd, -10, 10) on the observed state | 003 III-B gives the +-300 bound; the law (P and D terms on x and theta, applied to the observation) is our choice |
| reward | cos(theta) - x^2 - 1e-4 u^2, on the state after the step | 003 eq. (8); "after the step" is our choice |
@EPISODE@
| initial state | all four states uniform in [-0.1, 0.1] | 003 III-B |
| observation | [x, x_dot, theta, theta_dot], theta wrapped to [-pi, pi) | wrapping is our choice |
| noise (`noisy`) | N(0, 0.05^2) added to all four observed states, every step; reward uses the true state | 003 III-B |
| evaluation grid | `map-noise`: the noise std at 0, 0.01, 0.02, 0.035, 0.05, 0.075, 0.1, 0.15 and 0.2, the only context parameter (`obs_noise_std`) | issue 22 (003 evaluates each policy at its training level only); the values are ours: 003's 0 and 0.05, between them, and up to 4x beyond. Its policies come from `noiseless` and `noisy` by `benchsuite rescore` |
| `paper` budget | 100k steps noiseless, 200k noisy, 5 seeds, 10 evaluation episodes | 003 III-B (its steps and episodes; it ran 3 seeds, we run 5) |
| SAC | stable-baselines3's SAC (two Q networks with Polyak-averaged targets, no V network, alpha tuned to a target entropy), two 64-unit hidden layers for the Qs and pi, otherwise SB3's defaults | 003 III-A: "four neural networks to approximate V, Q [two] and pi", "two 64-neuron fully connected hidden layers", alpha "some scaling constant"; it cites [6], whose SAC is SB3's (no V, tuned alpha); we run that |

Evaluation: each run's policy is scored by the suite on 10 episodes (initial states and noise
seeded from the protocol seed, run seed and episode index, so every algorithm with the same seed
meets the same episodes), deterministic actions. The dynamics have no context parameters. The
noise level is one, but only the `map-noise` grid sets it as a context: `noiseless` and `noisy`
set it through their env option (0 and 0.05), so their only context is the nominal (empty) one,
shared by training and evaluation, which differ in initial states.

On termination: 003 does not say what ends an episode. We read its "maximum available reward of
200" as no early end, which makes a failing policy score far below 0 (the pole swings, the cart
drifts: `random` scores about -500). 003's own numbers for poor agents (direct SAC under noise
30.0 +- 14.4, a stagnated PD agent 101.5 +- 15.6) lie between 0 and 200, which is what
gymnasium-style termination (|x| > 2.4 or |theta| > 12 degrees) would give; 003 may have used it.
`noisy-cartpole-v0` keeps it off (its scores for failing agents are not on 003's scale);
`noisy-cartpole-v1` turns it on in both protocols and is otherwise identical.

References: the low one is `random`'s (uniform actions) recorded mean on each protocol, the high
one 003's published LQR score, 199.2; both are fixed numbers in the spec. Our `lqr` row knows
the true parameters (as 003's does): discrete-time LQR on the exact Euler linearization about the
upright state, Q = diag(1, 0, 0.5, 0) and R = 1e-4, the quadratic expansion of the reward
(cos th ~ 1 - th^2/2); it acts on the observation every other agent sees. `lqg` puts a
steady-state Kalman filter in front of the same gain: a row of its own.
"""

EPISODE = {
    0: "| episode | 200 steps, no early termination (max return 200) | 003 reports a maximum of 200; no termination is our reading (see below) |",
    1: "| episode | 200 steps; ends early once abs(x) > 2.4 m or abs(theta) > 12 degrees (gymnasium's thresholds) | 003 is silent; its reported returns suggest it (see below) |",
}

SPEC = TaskSpec(
    id="noisy-cartpole-v0",
    entry_point="benchsuite_tasks.cartpole.env:make",
    summary="Continuous cart-pole with optional Gaussian observation noise; direct force or PD-gain actions (003)",
    context_space=ContextSpace((
        Parameter("obs_noise_std", None, train=(0.0, 0.05), test=(0.0, 0.05), randomized=False,
                  doc="std of the Gaussian noise on each observed state; the protocols' env option, a context on "
                      "the map-noise grid only"),
    )),
    protocols=(
        Protocol("noiseless", "no observation noise", context_seed=3000, env_kwargs={"obs_noise_std": 0.0}),
        Protocol("noisy", "N(0, 0.05^2) noise on all four observed states", context_seed=3001,
                 env_kwargs={"obs_noise_std": 0.05}),
        Protocol("map-noise", "evaluation grid: the noise std from 0 to 0.2 (9 levels)", context_seed=3002,
                 grid={"obs_noise_std": NOISE_LEVELS}),
    ),
    budgets=(
        Budget("smoke", steps=300, seeds=1, eval_episodes=2, curve_points=2, curve_episodes=1, timeout=300,
               summary="seconds; exercises every code path, learns nothing"),
        Budget("default", steps=15_000, seeds=1, eval_episodes=10, curve_points=5, curve_episodes=3, timeout=3600,
               summary="CPU scale: a couple of minutes per SAC cell"),
        Budget("paper", steps={"noiseless": 100_000, "noisy": 200_000}, seeds=5, eval_episodes=10,
               curve_points=20, curve_episodes=3, timeout=6 * 3600, summary="003 III-B"),
    ),
    metrics=("return", "episode_length"),
    interfaces=("direct", "pd"),
    capabilities={"linear_model": "benchsuite_tasks.cartpole.env:linear_model",
                  "expert": "benchsuite_tasks.cartpole.env:expert"},
    capability_interfaces={"linear_model": ("direct",), "expert": ("direct",)},  # both are of the force input
    references=(
        *Reference.per_protocol("low", "random", "random: mean of 3 seeds at `paper` (leaderboard/results)",
                                {"noiseless": -531.64, "noisy": -524.76}),
        *Reference.per_protocol("high", "published LQR", "003 Table II: LQR (MATLAB lqr), 199.2",
                                {"noiseless": 199.2, "noisy": 199.2}),
    ),
    threshold=195.0,  # steps to a return of 195 (003's learners end near 196 noiseless): ours
    main_protocol="noisy",  # the suite-level score's: 003 is about noisy observations
    published=tuple(
        Published(protocol, algorithm, mean, sd, seeds, SOURCE, episodes=10, note=note)
        for protocol, algorithm, mean, sd, seeds, note in (
            ("noiseless", "sac", 196.2, 3.0, 3, "Direct RL"),
            ("noiseless", "pd-sac", 196.1, 1.3, 3, "With PD"),
            ("noiseless", "lqr", 199.2, 0.08, None, "LQR (MATLAB lqr)"),
            ("noisy", "sac", 30.0, 14.4, 3, "Direct RL"),
            ("noisy", "pd-sac", 165.6, 46.9, 3, "With PD"),
            ("noisy", "lqr", 199.2, 0.05, None, "LQR (MATLAB lqr)"),
        )
    ),
    claims=(
        Claim("The direct RL with SAC showed more efficient convergence to the maximum available reward",
              "003 IV (Fig. 2)", "better", Side("sac", "noiseless"), Side("pd-sac", "noiseless"), measure="steps"),
        Claim("The direct RL with SAC performed poorly in the noisy environment ... the RL modulated PD controller "
              "showed relatively steady improvement", "003 IV, Table II", "better", Side("pd-sac", "noisy"),
              Side("sac", "noisy")),
        *(Claim("The optimal LQR controller showed better performance than all other learning based controllers in "
                "both the noiseless and the noisy environment", "003 IV, Table II", "better", Side("lqr", protocol),
                Side(learner, protocol)) for protocol in ("noiseless", "noisy") for learner in ("sac", "pd-sac")),
        Claim("After 70,000 steps, the performance of the two agents converged with similar final performances",
              "003 IV (Fig. 2), Table II", "tie", Side("sac", "noiseless"), Side("pd-sac", "noiseless")),
        Claim("the RL modulated PD controller having five times the performance of the agents with direct RL",
              "003 IV, Table II", "ratio", Side("pd-sac", "noisy"), Side("sac", "noisy"), value=5.0),
        Claim("[the RL modulated PD controller] showed significant improvement in learning efficiency in noisy "
              "environment", "003 V (conclusion)", "better", Side("pd-sac", "noisy"), Side("sac", "noisy"),
              measure="steps"),
    ),
    reported=False,  # v1 reports 003's numbers: v0 is the variant without early termination
    source="003_3c35c13747ffbf41.txt",
    card=CARD.replace("@EPISODE@", EPISODE[0]),
)

SPEC_V1 = dataclasses.replace(
    SPEC,
    id="noisy-cartpole-v1",
    summary="noisy-cartpole-v0 with gymnasium-style failure termination (abs(x) > 2.4, abs(theta) > 12 deg)",
    protocols=tuple(dataclasses.replace(p, env_kwargs={**p.env_kwargs, "terminate_on_failure": True})
                    for p in SPEC.protocols),
    references=(
        *Reference.per_protocol("low", "random", "random: mean of 5 seeds at `paper` (leaderboard/results)",
                                {"noiseless": 25.35, "noisy": 25.18}),
        *SPEC.references[2:],
    ),
    reported=True,
    published=tuple(dataclasses.replace(p, why=NOISY_WHY) if (p.protocol, p.algorithm) in LEARNERS_NOISY
                    else dataclasses.replace(p, why=NEAR_MAX_WHY) if (p.protocol, p.algorithm) in NEAR_MAX else p
                    for p in SPEC.published),
    claims=tuple(dataclasses.replace(c, why=NOISY_WHY) if (c.a.protocol, c.a.algorithm) in LEARNERS_NOISY
                 else dataclasses.replace(c, why=CONVERGENCE_WHY) if c.measure == "steps"
                 else dataclasses.replace(c, why=NEAR_MAX_WHY) if c.kind == "tie" else c
                 for c in SPEC.claims),
    card=CARD.replace("@EPISODE@", EPISODE[1]) + """
### Why the noisy rows do not reproduce 003

Under noise, at 003's 200k steps and with 5 seeds, neither learner reproduces 003: SAC scores 83.20
and PD-SAC 79.14, against 003's 30.0 and 165.6 (the README's table). PD-SAC is not ahead of SAC:
P(pd-sac better) is 0.36 [0.00, 0.76]. The records show how both fall short.
- **Early failures.** Both end nearly every noisy evaluation episode early, on failure (episode
  lengths 54 to 200). PD-SAC lasts all 200 steps in 4 of its 50 episodes, SAC in 1 of 50, and the
  LQR fails in 3 of 50.
- **Curves above their final scores.** Measured on 3 episodes at each of 20 points, the curves
  peaked at 158-187 (SAC) and 123-194 (PD-SAC) during training. They ended at 67-105 and 63-116.
  The maximum of 20 noisy 3-episode estimates overstates the policy at that point. Still, both
  learners came near 003's PD-SAC level at times and did not hold it.
- **What the suite scores.** It scores each run's final policy on 10 episodes. 003 does not say
  which policy its numbers are from.
- **003's "five times the performance" and "improvement in learning efficiency"** follow from the
  same rows. PD-SAC over SAC is 0.95 [0.83, 1.11], not 5. Neither learner's curve reaches 195 under
  noise, so every seed counts its whole 200k steps and neither is faster.

### Why the near-200 rows miss 003's numbers

Noiseless, every row and every 003 number lies within 2% of the maximum return, 200. At that scale
the verdict rule (003's mean inside our 95% interval of the mean) reads small gaps as misses.
- **SAC: 198.91 [198.59, 199.22] (seeds 198.38-199.37) against 003's 196.2 +- 3.0.** 003's mean is
  2.7 below ours: inside its own SD over 3 runs, outside our interval over 5 seeds. Ours is SB3's SAC,
  which tunes alpha; 003 describes a constant alpha (the SAC row above). We have not run that variant.
- **LQR: 199.70 [199.67, 199.73] against 003's 199.2 +- 0.08.** Both lose under 0.5% of the maximum, in
  the first steps, while the gain brings the initial offsets (uniform in [-0.1, 0.1]) back to zero. How
  much is lost depends on the gain: ours weighs the reward's own quadratic terms, and 003 does not give
  its MATLAB weights. The LQR still scores above both learners, as in 003: "ordering only".
- **LQR under noise: 193.01 against 003's 199.2 +- 0.05**, also "ordering only". 3 of its 50 noisy
  episodes fail early (one seed scores 181.07). The other 47 average 197.67. 003's LQR scores the same
  with and without noise, which suggests that it acted on the true state. Ours acts on the noisy
  observation, like every learner. `lqg`, the same gain behind a Kalman filter, fails 1 of 50 noisy
  episodes, and its other 49 average 199.16, 003's number.
- **SAC and PD-SAC, noiseless: 198.91 against 196.90.** 003 says the two "converged with similar
  final performances" (196.2 and 196.1). Ours differ by 2.00 [1.14, 3.49], 1% of the maximum. The
  tie's rule (the difference's 95% interval holds 0) calls that a difference: "not reproduced".

### Why SAC's faster convergence shows in the curves, not in the verdict

003 says direct SAC converges to the maximum more efficiently than PD-SAC, noiseless. The claim's
measure here is the steps at which a run's learning curve first reaches 195 (20 points, every 5k
steps, 3 episodes each): SAC's seeds take 30k, 35k, 30k, 25k and 50k steps (mean 34k), PD-SAC's 65k,
85k, 15k, 20k and 60k (mean 49k). P(SAC faster) is 0.60 [0.20, 1.00], short of 0.9, so the verdict
is "not reproduced". The first crossing is a noisy measure: PD-SAC's seeds 2 and 3 touched 195 at
15k and 20k on one 3-episode estimate, and their next points are 49 and 179. The whole curves agree
with 003: the mean of SAC's five curves lies above PD-SAC's at 18 of the 20 points, and over the
first 40k steps each SAC seed averages 149 to 187, each PD-SAC seed 107 to 161.
"""
)
