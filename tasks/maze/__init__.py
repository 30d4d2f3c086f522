"""The `maze-course-v0` task spec (001's future work). Importing this module imports no simulation code."""

from __future__ import annotations

from benchsuite.specs import Budget, ContextSpace, Parameter, Protocol, Reference, TaskSpec

LAYOUTS_PER_SPLIT = 1e9  # training layouts have seeds in [0, 1e9), held-out layouts in [1e9, 2e9)
STATIC_LAYOUT = 2.0  # the `static` protocol's layout: an 8-move path around two walls
CARD = """\
Source: `shared/seeds/001_0ced9115f97385f7.txt` (*Reinforcement Learning for Obstacle Overcoming
using a Three-Dimensional Humanoid Model*), Sec. 6.2 Future Work: "add different kinds of obstacles,
so that our agent has the ability to learn how to navigate around them". 001 gives no environment
for this, so every choice below is ours; the simulation is gymnasium-robotics' PointMaze, used as is.

| what | value | from |
|---|---|---|
| base env | gymnasium-robotics 1.4 `PointMazeEnv` (a force-actuated ball, 2 actions in [-1, 1], 100 Hz), episodic (`continuing_task=False`) | ours; 001 Sec. 6.2 asks for obstacles to navigate around |
| grid | 7 x 7 cells of 1 m, border walls included: a 5 x 5 interior | ours |
| layout | a function of its seed alone; a context is `{"layout": seed}` (floats floored to integers) | ours, as `drone-mapping-v0`'s maps |
| generator | from `numpy.random.default_rng(seed)`: a wall count uniform in 5..10, that many interior cells become wall blocks (a random permutation), the next two cells of the permutation are the reset and goal cells; redrawn from the same generator until breadth-first search (4-connected, exact for a ball narrower than a cell) finds the goal at least 4 moves away **and** the shortest path is longer than the Manhattan distance (a detour: walls stand between start and goal) | ours |
| layouts | shortest paths 4-15 moves (mean 6.5) over seeds 0-2999; the `static` layout (seed 2) takes 8 | measured |
| start and goal | the reset and goal cells' centres plus gymnasium-robotics' uniform noise of +-0.25 m per axis, drawn at each reset from the episode seed | gymnasium-robotics |
| observation | 31 floats: position / 3.5 (half the maze), (goal - position) / 3.5, velocity / 5 (clipped to [-1, 1]), the 5 x 5 cells around the ball's cell, 1 = wall (off the map = wall) | ours: the local view lets a policy carry over to held-out layouts; env option `view` (odd) sizes it |
| reward | `progress` (default): the step's progress along the shortest path, i.e. `path_distance` before minus after (in cells), plus 1 on reaching the goal. Potential-based (Ng et al. 1999, with the potential -`path_distance`): it telescopes, so no loop pays and the return is `path_distance` at reset minus at the end, plus 1 on success. Options: `reward_type="dense"`, gymnasium-robotics' exp(-distance) minus 1 (shifted so that ending the episode at the goal beats lingering near it); `"sparse"`, gymnasium-robotics' 1 at the goal, else 0 | ours: in an unrecorded check (PPO, 8 envs, 300k steps, `static`), `dense` never reached the goal, as exp(-d) is flat beyond a few metres and points through walls; `progress` succeeded in every evaluation episode from 60k steps on |
| `path_distance` | the length of a path along the shortest cell path: from the ball straight to the middle of the face its cell is left by (toward a cell one move closer to the goal's; in the goal's cell, the goal itself), then face middle to face middle; never shorter than the straight-line distance | ours |
| termination | the goal reached: distance <= 0.45 m, `info["success"]` | gymnasium-robotics |
| episode | truncated after 300 steps (3 s; the ball's speed is clipped to 5 m/s per axis) | gymnasium-robotics' `PointMaze_UMaze` limit |
| info | `success` (0/1), `distance` (m, straight line) and `path_distance` (cells) at reset and every step; `success` and `distance` traced | ours |
| metrics | `success_rate` (primary: the last step's `success`), `return` | ours |
| `static` | one layout (seed 2) for training and evaluation; 20 evaluation contexts (copies), so as many episodes as `randomized` | ours |
| `randomized` | 20 000 training layouts drawn once from seeds [0, 1e9), one per episode; 20 held-out layouts from seeds [1e9, 2e9) | ours, as `drone-mapping-v0` |
| evaluation | 5 episodes per evaluation context at `cpu` (100 per run), 10 at `paper`; deterministic actions | ours |
| `cpu` budget | 1M steps (SAC 200k), 3 seeds | ours: on one core PPO trains at about 3k steps/s (1M in minutes), SAC at about 35-60 (a 200k-step cell took 58-96 min in the recorded runs, beside one or two other trainings) |
| `paper` budget | 5M steps (SAC 1M), 3 seeds | ours: 001 gives no budget for this task |
| references | low: `random`'s recorded success rate (0.0 static, 0.01 randomized); no high one, so rows are not normalized | ours |
| ant | env option `body="ant"`: gymnasium-robotics' `AntMazeEnv` (v5; 4 m cells, 8 actions, its 105-float observation in place of the velocity, 1000 steps) in the same layouts; no protocol or budget uses it, nothing is recorded for it | ours |

Fast path: the maze env is built once with a wall block in every cell; a layout switches the
interior blocks on or off in the compiled model (`geom_contype`, `geom_conaffinity`, the alpha of
`geom_rgba`) and points the maze's map and goal/reset cells (private attributes of
gymnasium-robotics' `Maze`, which has no setters) at the layout. A new layout costs about
0.3 ms (mostly the generator's redraws), against about 65 ms to rebuild the env from its XML; it
takes effect at once for the walls and at the next reset for the start, goal and path. Stepping
runs at about 0.7 x the rate of a plain `PointMazeEnv` in the same layout (25k against 36k steps/s
on our 2-core machine: the observation and the path distance).

Privileged information is not offered: a layout's seed says nothing a policy could use.
"""

SPEC = TaskSpec(
    id="maze-course-v0",
    entry_point="benchsuite_tasks.maze.env:make",
    summary="A ball steers around randomized wall blocks to a goal in gymnasium-robotics' PointMaze; held-out layouts (001 Sec. 6.2)",
    context_space=ContextSpace((Parameter("layout", STATIC_LAYOUT, train=(0.0, LAYOUTS_PER_SPLIT - 1),
                                          test=(LAYOUTS_PER_SPLIT, 2 * LAYOUTS_PER_SPLIT - 1),
                                          doc="the layout's seed"),)),
    protocols=(
        Protocol("static", "one fixed layout (seed 2) for training and evaluation", n_eval=20, context_seed=4000),
        Protocol("randomized", "train on 20 000 layouts from the training seeds; evaluate on 20 held-out layouts",
                 train="train", eval="test", n_train=20_000, n_eval=20, context_seed=4001, disjoint=True),
    ),
    budgets=(
        Budget("smoke", steps=200, seeds=1, eval_episodes=1, curve_points=1, curve_episodes=1, timeout=600,
               summary="seconds; exercises every code path"),
        Budget("cpu", steps=1_000_000, seeds=3, algorithm_steps={"sac": 200_000}, eval_episodes=5, curve_points=10,
               curve_episodes=1, timeout=4 * 3600, summary="CPU scale: 1M steps (SAC 200k)"),
        Budget("paper", steps=5_000_000, seeds=3, algorithm_steps={"sac": 1_000_000}, eval_episodes=10,
               curve_points=20, curve_episodes=1, timeout=24 * 3600, summary="ours: 5M steps (SAC 1M); 001 gives none"),
    ),
    default_budget="cpu",
    metrics=("success_rate", "return"),
    traces=("success", "distance"),
    references=Reference.per_protocol("low", "random", "random: mean success rate of 3 seeds at `cpu` "
                                      "(leaderboard/results)", {"static": 0.0, "randomized": 0.01}),
    threshold=0.5,  # steps to a 50% success rate: ours
    main_protocol="randomized",
    source="001_0ced9115f97385f7.txt",
    renders=True,  # invisible blocks are off: the picture shows the layout's walls
    card=CARD,
)
