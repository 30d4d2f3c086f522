"""The obstacle-course task specs (001, ch. 4) and their metrics.

Importing this module imports no simulation code."""

from __future__ import annotations

import dataclasses

from benchsuite.metrics import final_trace
from benchsuite.specs import (Budget, Claim, ContextSpace, MetricSpec, Parameter, Protocol, Published, Reference, Side,
                              TaskSpec)

from .bodies import BODIES

SOURCE = "001 (Obstacle overcoming with a 3-D humanoid), Sec. 4.4.2"
HUMANOID_WHY = "Why the humanoid's 5M row is below 001's ~500 (three seeds)"
FAST_RATE_WHY = "Why Fig. 4.14's fast learning rate does not order below ppo's table"
OBSTACLE_OBS_WHY = "Why the obstacle observation speeds training up by less than 001's three times"
HUMANOID_NOTES = f"""
### {HUMANOID_WHY}

001 reports ~500 on its static course after 5M steps with obstacle observations. Ours, three seeds of
`obstacle-course-humanoid-v1` `static` at `paper` (5M steps), score **197.07**, **140.94** and **176.44**
(mean 171.48, range [140.94, 197.07]; 5 evaluation episodes each).
- **What they learned.** Seed 0 clears 9 of the 11 obstacles in every evaluation episode
  (`obstacles_cleared` 9.00) and falls after 609 to 683 of its 1000 steps, 15.6 m along the track,
  before the goal. Seed 1 clears 6, 6, 6, 8 and 11: its first episode reaches the goal (19.0 m in 698
  steps, return 182.5: `success_rate` 0.20) and the others fall after 410 to 552 steps. Seed 2 clears 9,
  7, 7, 11 and 7: its fourth episode reaches the goal (809 steps, return 251.6, the best episode of the
  three seeds) and the others fall after 497 to 653 steps. Each step the humanoid stays up adds at most
  1 to the return (the reward is a product of three terms in [0, 1]), and reaching the goal ends the
  episode: seed 1's one success (182.5) scores below each of seed 0's five falls (188.8 to 210.8). At 1M
  steps (`cpu`, v0) the humanoid fell before the first obstacle.
- **Where training stopped.** The curves (40 points, one episode each) rose unevenly. Seed 0: 9.5 at
  1.1M steps, 22 at 2.1M, 101 at 2.6M, 41 at 3.1M and at 3.6M, 143 at 4.1M, 198 at 4.6M and 147 at 5M.
  Seed 1: 8.6 at 1.1M, 27 at 2.1M, 95 at 2.6M, 70 at 3.1M, 79 at 3.6M, 58 at 4.1M, 92 at 4.6M, 202
  at 4.75M and 175 at 5M. Seed 2: 8 at 1.1M, 41 at 2.1M, 84 at 2.6M, 131 at 3.1M, 71 at 3.6M, 97 at
  4.1M, 145 at 4.6M and 184 at 5M. None had levelled off. Steps to a return of 100: 2,625,000,
  2,750,000 and 2,875,000.
- **Comparable in kind only.** 001's humanoid is Unity's (39 actions, 26 degrees of freedom) with its
  own episode length and course; ours is gymnasium's `Humanoid-v5` (17 actuators) on our rebuild of the
  course (the table above). The reward has 001's form, not its scale.
- Three seeds, not five: the issue allows 3 where 5 do not fit, and on this 2-core machine the
  randomized course's rows, Fig. 4.14's learning rates and the 13M ablation come first (`paper`
  declares 3 seeds). The `no-obstacle-obs` row has 1 of its 3 seeds (see "{OBSTACLE_OBS_WHY}").
- **001's "three times faster", as a ratio of steps.** 001 reaches its level after 5M steps with the
  obstacle observation and after ~13M without (Figs. 4.9-4.10). The claim's line reads the `paper` row
  (5M) against the `no-obstacle-obs` row at `paper-13m` (13M steps, 3 seeds, a curve point every 125k
  steps as `paper`'s), each seed's steps to the task's threshold, a return of 100 (ours: about half of
  what our 5M seed 0 reaches; 001's ~500 is on another body's scale). A seed that never reaches it
  counts its whole budget, and the line says so.
- **The randomized course** at 001's 80M steps would take ~35 h of one core per seed here. Its rows are
  at `5m`: 5M steps, the static course's budget, 3 seeds. Seeds 0, 1 and 2 score 138.24, 77.22 and 51.78
  (mean 89.08, range [51.78, 138.24]) on the 20 held-out courses (5 episodes each). Seed 0 reaches the goal
  in 34 of its 100 episodes, all five on 2 courses and none on 6 (there it clears 1 to 6 obstacles),
  7.02 of the 11 obstacles on average; its curve was still rising at the end (139 at 4.6M), and it took
  4,000,000 steps to a return of 100. Seed 1 reaches the goal in 5 episodes (once each on 5 courses),
  clears 4.04 obstacles on average, and its curve never reached 100 (its peak 88 at 4.25M, 84 at 5M),
  so the steps-to-100 lines count its whole 5M. Seed 2 never reaches the goal: it clears 2.96
  obstacles on average (1.8 to 4.2 per course) and falls after 123 to 452 steps; its curve rose steadily
  (8 at 1.1M, 19 at 2.1M, 33 at 3.1M, 46 at 4.1M, 63 at 4.6M, 49 at 5M) and never reached 100 either.
- **001's other claims, as lines of the report.**
  - "Our learning time has significantly increased" on the randomized course (Sec. 4.5, Fig. 4.12):
    `static` at `paper` against `randomized` at `5m`, each seed's steps to a return of 100. Both are 5M
    steps with a curve point every 125k.
  - Fig. 4.14's learning rates: 0.00099 "rapidly ascend[s] to its peak before undergoing a swift
    decline", and 0.00005 shows "minimal learning progress". 001 names neither the course nor the steps;
    we read them on `randomized` at `5m` (Sec. 4.6 tunes for "the evolving problem difficulty"). The lines
    compare the final scores of ppo's table (0.00045) with the named tables `lr-9.9e-4` and `lr-5e-5`,
    which change only the learning rate (both linear). The fast rate's early rise is in the curves, not
    in the verdict. For `lr-9.9e-4` see "{FAST_RATE_WHY}" below. `lr-5e-5` shows the "minimal learning progress" on all
    three seeds: 26.72, 19.37 and 24.02, no goal in any of their 100 episodes each, 1.29, 0.79 and 1.03
    obstacles cleared, their curves creeping from 7 or 8 at 1.1M steps to 27, 19 and 24 at 5M (never
    above 27), below all three of the table's seeds. Provisional: 3 seeds, as the table's row.
  - Not lines, because they state no comparison a record could test:
    - the drop at ~60M steps of the 80M run (Sec. 4.3.2);
    - the catastrophic forgetting of two of Fig. 4.12's four sessions;
    - the behaviours of Ch. 5 (kneeling, jumping before low obstacles).

### {OBSTACLE_OBS_WHY}

001 reaches its level after 5M steps with the obstacle observation and after ~13M without (Sec. 4.4.2).
Ours, seed 0 of `no-obstacle-obs` at `paper-13m`: its curve first reached a return of 100 at 3,125,000
steps, against 2,625,000, 2,750,000 and 2,875,000 for the three seeds with the observation: b over a
1.14 [1.09, 1.19], the same direction as 001's 2.6 but far smaller (ordering only, provisional: 1 seed).
- **Its curve** (104 points, one episode each): 9.5 at 1M steps, 24 at 2M, 45 at 3M, 135 at 4M and 152
  at 5M, where the three seeds with the observation read 147, 175 and 184; then 170 at 6M, 193 at 8M,
  184 at 10M, 224 at 12M, its peak 250 at 7.75M, and 176 at 13M. It had not levelled off by 5M.
- **What it learned by 13M steps: 219.23**, above every 5M seed with the observation (140.94 to
  197.07). It reaches the goal in 3 of its 5 evaluation episodes (`success_rate` 0.60) and clears 10
  of the 11 obstacles in the other two, 10.60 on average.
- **Why the gap is small here: the course can be learned by heart.** Both regimes observe the torso's
  distance to the goal, and the static course never moves, so that distance tells the humanoid where
  every obstacle stands; 001 says as much of its agent before Sec. 4.4.1 ("its learning is solely
  based on repetitive exposure to the same course"). What 001 added in Sec. 4.4.1 was more than the 3
  obstacle values (it lists the goal's position, velocities and rotations too, and does not say which
  were new); our regime drops only those 3. Where the obstacles move, on `randomized`, the observation
  is what tells them apart; we have no `no-obstacle-obs` row there.

### {FAST_RATE_WHY}

001 says its fastest rate, 0.00099, makes the curve "rapidly ascend to its peak before undergoing a swift
decline". The line tests what a final score can: that ppo's table (0.00045) ends above `lr-9.9e-4`.
Provisional: 3 seeds of each, as `5m` declares.
- **The final scores.** `lr-9.9e-4` seeds 0, 1 and 2 score 72.43 (goal in 6 of 100 episodes, 4.00
  obstacles cleared), 59.78 (no goal, 3.18 cleared; 1.2 to 6.2 per course) and 54.55 (no goal, 3.10
  cleared; 1.6 to 5.0 per course, falling after 110 to 589 steps): mean 62.26. The table's seeds score
  138.24 and 77.22 above all three and 51.78 (seed 2) below all three, so P(the table better) is 0.67,
  under the 0.9 the verdict needs. The table's own seeds span 51.78 to 138.24: their spread is wider
  than the gap between the two rates' means (89.08 against 62.26).
- **The curves (40 points, each one episode on each of the 20 held-out courses).** The fast rate rose
  sooner, then fell behind. The mean of its three curves led the mean of the table's three at 1.1M
  steps (13 against 8), 1.6M (21 against 17) and 2.1M (31 against 28), at every point from 1.1M to
  2.4M, and at 15 of the 32 points after 1M in all; from 2.5M on the table led at all but 4 points (39
  against 35 at 2.6M, 64 against 56 at 4.1M, 88 against 64 at 5M). Of those 32 points, seed 0 of the
  fast rate led the table's mean curve at 22 (97 against 76 at 4.9M), seed 2 at 18, seed 1 at 4.
- **No peak and decline that sets the fast rate apart, within 5M steps.** Its seed 0 peaks at 97 at
  4.875M steps and ends at 82 (15 below), seed 1 at its last point (56), seed 2 at 68 at 4.25M, ending
  at 53 (14 below). The table's seeds fall as far from their peaks: 16, 4 and 14 (149 at 4.375M to 132;
  88 to 84; 63 to 49). 001 names neither the steps of its figure nor the course. What 001 describes
  may lie beyond 5M steps, where our budget does not reach.
"""
HUMANOID_CLAIMS = (  # 001's, on the humanoid; the randomized course's rows are at `5m` (see the card)
    Claim("By providing information about obstacles, the training process became approximately three times faster "
          "... this level of proficiency can be achieved after only 5 million steps ..., whereas without these "
          "improvements, it required approximately 13 million steps", "001 Sec. 4.4.2", "ratio", Side("ppo", "static"),
          Side("ppo", "static", regime="no-obstacle-obs", budget="paper-13m"), value=2.6, measure="steps",
          why=OBSTACLE_OBS_WHY),
    Claim("It is immediately apparent that our learning time has significantly increased ... our agent's task has "
          "become notably more challenging with the obstacle course changing in every episode", "001 Sec. 4.5 "
          "(Fig. 4.12)", "better", Side("ppo", "static"), Side("ppo", "randomized", budget="5m"), measure="steps"),
    Claim("our fastest learning rate (0.00099), causing our plot to rapidly ascend to its peak before undergoing a "
          "swift decline", "001 Sec. 4.6 (Fig. 4.14)", "better", Side("ppo", "randomized"),
          Side("ppo", "randomized", table="lr-9.9e-4"), budget="5m", why=FAST_RATE_WHY),
    Claim("our slowest learning rate [0.00005], where minimal learning progress was evident, even after eight hours "
          "of training", "001 Sec. 4.6 (Fig. 4.14)", "better", Side("ppo", "randomized"),
          Side("ppo", "randomized", table="lr-5e-5"), budget="5m"),
)
COURSES_PER_SPLIT = 1e9  # training courses have seeds in [0, 1e9), evaluation courses in [1e9, 2e9)
CARD = """\
Source: `shared/seeds/001_0ced9115f97385f7.txt` (a thesis: a Unity ML-Agents humanoid learns an
obstacle course with PPO). We rebuild its course in MuJoCo around a gymnasium body.

| what | value | from |
|---|---|---|
| body | {body_line} | {body_source} |
| track | straight, along +x from x = 0: 10 slots of 1.5 m from x = 2 m, the final obstacle at {final_x} m, the goal at {goal_x} m | 001 Sec. 4.1.2, 4.5 (10 randomized obstacles, 1 static final one); lengths ours |
| low obstacles | boxes on the ground, 0.3 m deep, top {low[0]}-{low[1]} m | 001 Figs. 4.1, 4.7 (to be jumped); heights ours, within the body's reach |
| high obstacles | bars 0.1 m deep, 1 m thick above a clearance of {high[0]}-{high[1]} m (to be passed under, not jumped) | 001 Figs. 4.2, 4.8; heights ours |
| width | {width} m across the track | ours |
| final obstacle | a bar at clearance {final_height} m: the lowest a body passes without falling | 001 Sec. 4.5 ("the height that our agent is not able to surpass") |
| random course | per slot: kind low or high (even odds), height uniform in its kind's range, centre uniform in the slot less 0.4 m at both ends (so facing edges stay >= 0.5 m apart) | 001 Sec. 4.5 ("positions and heights randomized"); distributions ours |
| static course | the thesis's first course: low and high alternating at the slot centres, lows rising and bars dropping from easiest to hardest (context `{{"course": -1}}`) | 001 Sec. 4.1.2 |
| context | `{{"course": seed}}`: the course is a function of its seed (floored) | ours |
| reward | lookAtTarget x matchSpeed x distanceTraveled (see the env's docstring for the MuJoCo quantities) | 001 Sec. 4.3.1 |
| target speed | {target_speed} m/s (env option `target_speed`) | {speed_source} |
| observation | the body env's observation, distance to the goal (1), {obstacle_line} | {obstacle_source} |
| regime `no-obstacle-obs` | drops the 3 obstacle values (env option `obstacle_obs=False`) | 001 Sec. 4.4.2's ablation |
| evaluation grid | `map-heights`: the static course's 11 slots, every low box's top at 4 values across {low[0]}-{low[1]} m and every bar's clearance at 4 across {high[0]}-{high[1]} m (16 courses, the final bar unchanged) | issue 22 (001 evaluates one course at a time); the values are ours, within the ranges the boxes are compiled for. Its policies come from `static` or `randomized` by `benchsuite rescore` |
| termination | fall: {fall}; goal reached (torso x >= goal); {episode_steps} steps | ours, chosen with the bar heights |
| metrics | return (primary), success_rate (goal reached), obstacles_cleared (count of 11), cleared_fraction, distance (torso x at the end) | the issue |
| protocols | `static`: one fixed course; `randomized`: each training episode draws one of 20 000 courses (nearly every episode new at our budgets), evaluation on 20 held-out courses from disjoint seeds | 001 Sec. 4.4, 4.5 |
| evaluation | {eval_line}, deterministic actions | ours |
| `cpu` budget | 1M steps (SAC 200k: it trains at ~150 steps/s here), 3 seeds | ours |
| `paper` budget | 5M steps static, 80M randomized; 3 seeds | 001 Sec. 4.4.2 (5M to ~500 reward with obstacle observations, 13M without), Sec. 4.3.2 (80M, its longest run); 3 seeds, not 5: a 5M humanoid cell takes ~2.2 h of one core here (issue 19 allows 3 where 5 do not fit) |
| published | ~500 reward on the static course after 5M (obstacle observations) and 13M steps (without) | 001 Sec. 4.4.2, Figs. 4.9-4.10; Unity's humanoid, Unity's episode length: comparable only in kind |
"""


METRICS = (
    MetricSpec("obstacles_cleared", final_trace("cleared"),
               summary="obstacles whose far edge the torso passed, at the episode's end; mean over episodes"),
    MetricSpec("cleared_fraction", final_trace("cleared_fraction"),
               summary="obstacles cleared over the course's 11; mean over episodes"),
    MetricSpec("distance", final_trace("distance"), summary="the torso's distance along the track at the episode's end"),
)

PROTOCOLS = (
    Protocol("static", "one fixed course (001's first): the same for training and evaluation", context_seed=4000),
    Protocol("randomized", "a new course every training episode; evaluation on 20 held-out courses",
             train="train", eval="test", n_train=20_000, n_eval=20, context_seed=4001, disjoint=True),
)


def _budgets(eval_episodes: int, *extra: Budget) -> tuple[Budget, ...]:
    return (
        Budget("smoke", steps=300, seeds=1, eval_episodes=1, curve_points=1, curve_episodes=1, timeout=600,
               summary="seconds; exercises every code path"),
        Budget("cpu", steps=1_000_000, algorithm_steps={"sac": 200_000}, seeds=3, eval_episodes=eval_episodes,
               curve_points=10, curve_episodes=1, timeout=6 * 3600,
               summary="CPU scale: 1M steps (SAC 200k)"),
        Budget("paper", steps={"static": 5_000_000, "randomized": 80_000_000}, seeds=3, eval_episodes=eval_episodes,
               curve_points=40, curve_episodes=1, timeout=7 * 24 * 3600,
               summary="001: 5M steps on the static course (Sec. 4.4.2), 80M its longest run (Sec. 4.3.2)"),
        *extra,
    )


RANDOMIZED_5M = Budget("5m", steps={"randomized": 5_000_000}, seeds=3, eval_episodes=5, curve_points=40,
                       curve_episodes=1, timeout=7 * 24 * 3600,
                       summary="ours: the randomized course at the static course's 5M steps, the largest that fits "
                               "here (001's 80M would take ~35 h of one core per seed)")
PAPER_13M = Budget("paper-13m", steps={"static": 13_000_000}, seeds=3, eval_episodes=5, curve_points=104,
                   curve_episodes=1, timeout=7 * 24 * 3600,
                   summary="001 Sec. 4.4.2: 13M steps, what its humanoid needed without the obstacle observation "
                           "(static course; a curve point every 125k steps, as paper's)")


OBSTACLE_OBS = {  # per task version: the obstacle observation (env option obstacle_frame), as the card says it
    0: ("track", "next uncleared obstacle's position along and across the track relative to the torso and its "
                 "height, a low box's top or a bar's clearance (3; the goal and 0 once all are cleared)",
        "001 Sec. 4.4.1 in our frame (v0); `-v1` follows the thesis's"),
    1: ("thesis", "next uncleared obstacle's distance ahead of the torso, the height of its centre and its own "
                  "vertical extent (3; the goal, 0 and 0 once all are cleared)",
        "001 Sec. 4.4.1: \"its coordinates on the y and z axes, as well as its height\" (Unity: y up, z forward); "
        "the v0 tasks gave the forward and lateral offsets instead"),
}


def _heights_grid(layout) -> Protocol:
    """The obstacle-heights map: the static course's slots, every low box's top and every bar's clearance
    at 4 values across their ranges (16 courses; the final bar unchanged)."""
    values = {name: tuple(round(lo + i * (hi - lo) / 3, 3) for i in range(4))
              for name, (lo, hi) in (("low_height", layout.low), ("bar_clearance", layout.high))}
    return Protocol("map-heights", "evaluation grid: the static course with every low box's top and every bar's "
                    "clearance at 4 values each (16 courses)", context_seed=4002, grid=values)


def _spec(body: str, random: dict[str, float], version: int = 0, notes: str = "", budgets: tuple[Budget, ...] = (),
          threshold: float | None = None, planned: tuple[Side, ...] = (), **card) -> TaskSpec:
    """``card``: the card's table entries; ``notes``: Markdown after the table (the why-paragraphs of `reproduce`);
    ``budgets``: the body's own, after smoke, cpu and paper."""
    profile = BODIES[body]
    layout = profile.layout
    frame, obstacle_line, obstacle_source = OBSTACLE_OBS[version]
    protocols = tuple(dataclasses.replace(p, env_kwargs={**p.env_kwargs, "obstacle_frame": frame}) if version else p
                      for p in (*PROTOCOLS, _heights_grid(layout)))
    return TaskSpec(
        id=f"obstacle-course-{body}-v{version}",
        entry_point=f"benchsuite_tasks.course.env:make_{body}",
        summary=card.pop("summary"),
        context_space=ContextSpace((
            Parameter("course", -1, train=(0.0, COURSES_PER_SPLIT - 1), test=(COURSES_PER_SPLIT, 2 * COURSES_PER_SPLIT - 1),
                      doc="the course's seed; -1 is the thesis's static course"),
            Parameter("low_height", None, train=layout.low, test=layout.low, unit="m", randomized=False,
                      doc="every low box's top (the course's own heights when unset)"),
            Parameter("bar_clearance", None, train=layout.high, test=layout.high, unit="m", randomized=False,
                      doc="every bar's clearance but the final one's (the course's own when unset)"),
        )),
        protocols=protocols,
        budgets=_budgets(5, *budgets),
        threshold=threshold,
        default_budget="cpu",
        metrics=("return", "success_rate", "obstacles_cleared", "cleared_fraction", "distance"),
        shown=("success_rate", "obstacles_cleared"),
        renders=True,
        traces=("success", "cleared", "cleared_fraction", "distance"),
        regimes=("proprioceptive", "no-obstacle-obs"),
        observations={"no-obstacle-obs": {"obstacle_obs": False}},
        references=Reference.per_protocol("low", "random", f"random: mean return of 3 seeds at `cpu` on "
                                          f"obstacle-course-{body}-v0 (random ignores what it observes)", random),
        main_protocol="randomized",
        published=card.pop("published", ()),
        claims=card.pop("claims", ()),
        planned=planned,
        reported=card.pop("reported", True),
        source="001_0ced9115f97385f7.txt",
        card=CARD.format(obstacle_line=obstacle_line, obstacle_source=obstacle_source, final_x=layout.final_x, goal_x=layout.goal_x, low=layout.low, high=layout.high,
                         width=layout.width, final_height=layout.final[1], target_speed=profile.target_speed,
                         episode_steps=profile.episode_steps,
                         eval_line="5 episodes per evaluation course (5 static, 100 randomized per run)", **card) + notes,
    )


def _humanoid(version: int, reported: bool) -> TaskSpec:
    return _spec(
        "humanoid", random={"static": 0.17, "randomized": 0.09}, version=version,
        summary="Humanoid-v5 on a randomized obstacle course: jump the low ones, pass under the bars (001)"
                + (", the thesis's obstacle observation" if version else ""),
        body_line="gymnasium `Humanoid-v5` (17 actuators; the thesis's Unity humanoid has 39 actions and 26 DOFs)",
        body_source="001 Sec. 4.1.2",
        speed_source="001 Sec. 4.3.1 (5 m/s)",
        fall="torso z outside (0.7, 2.5) m (Humanoid-v5: below 1.0 m, which forbids crouching; the thesis's humanoid moved on its knees)",
        published=(Published("static", "ppo", 500, None, None, SOURCE,
                             note="~500 after 5M steps with obstacle observations (13M without); Unity's humanoid",
                             why=HUMANOID_WHY if reported else ""),),
        notes=HUMANOID_NOTES if reported else "",
        budgets=(RANDOMIZED_5M, PAPER_13M),
        threshold=100.0,  # steps to a return of 100: ours (about half our 5M humanoid's; see the card)
        claims=HUMANOID_CLAIMS if reported else tuple(dataclasses.replace(c, why="") for c in HUMANOID_CLAIMS),
        reported=reported,
    )


def _walker(version: int) -> TaskSpec:
    return _spec(
        "walker", random={"static": 0.01, "randomized": 0.01}, version=version,
        summary="Walker2d-v5 on the same obstacle course: CPU-trainable (ours, after 001)"
                + (", the thesis's obstacle observation" if version else ""),
        body_line="gymnasium `Walker2d-v5` (planar, 6 actuators): the course scaled to its reach",
        body_source="ours: a body this machine's CPUs can train",
        speed_source="ours (Walker2d's PPO gaits run at 2-4 m/s)",
        fall="Walker2d-v5's own: torso z outside (0.8, 2.0) m or pitch outside (-1, 1) rad",
    )


HUMANOID_SPEC, HUMANOID_SPEC_V1 = _humanoid(0, reported=False), _humanoid(1, reported=True)  # v1 reports 001
WALKER_SPEC, WALKER_SPEC_V1 = _walker(0), _walker(1)
