"""What the learning curve's evaluations cost a cell, per task and protocol: an upper bound.

For each task's default algorithm and budget, trains a smoke policy through the suite, times one
curve evaluation (every evaluation context, the budget's ``curve_episodes``) per environment step,
and scales it to full-length episodes (the worst case: no episode ends early) times the budget's
checkpoints. That cost is set against the mean wall time of the committed runs of the same cell
configuration. Records made since the suite kept it carry the
real figure: ``provenance.curve_eval_s``.

    python scripts/curve_eval_cost.py
"""

from __future__ import annotations

import statistics
import time

from benchsuite import planning, plugins
from benchsuite.contexts import context_sets
from benchsuite.evaluation import Evaluator
from benchsuite.hyperparams import hyperparameters
from benchsuite.results import load_records
from benchsuite.specs import load_object
from benchsuite.training import TrainContext

CELLS = [  # (task, protocol, algorithm, budget, full episode length)
    ("cheetah-v0", "train-to-test", "ppo", "cpu", 1000),
    ("noisy-cartpole-v1", "noisy", "sac", "paper", 200),
    ("drone-mapping-v0", "held-out-maps", "ppo", "paper", 20),
    ("drone-mapping-multi-v0", "held-out-maps", "ppo-shared", "paper", 20),
    ("obstacle-course-humanoid-v0", "randomized", "ppo", "cpu", 1000),
    ("obstacle-course-walker-v0", "randomized", "ppo", "cpu", 1000),
    ("maze-course-v0", "randomized", "ppo", "cpu", 300),
]


def main() -> None:
    records = load_records("leaderboard/results")
    print(f"{'cell':<58} {'eval/ckpt':>9} {'ckpts':>5} {'curve s':>8} {'cell s':>8} {'share':>6}")
    for task_id, protocol, algorithm, budget_name, length in CELLS:
        cell = planning.Cell(task_id, protocol, algorithm, budget_name, 0)
        task, budget = plugins.get_task(task_id), plugins.get_task(task_id).budget(budget_name)
        spec, chosen = plugins.get_algorithm(algorithm), task.protocol(protocol)
        sets = context_sets(task, chosen)
        ctx = TrainContext(task=task, protocol=chosen, algorithm=spec, budget=task.budget("smoke"), seed=0,
                           steps=task.budget("smoke").steps_for(protocol), contexts=sets.train,
                           hyperparameters=hyperparameters(spec, task_id))
        policy = load_object(spec.train)(ctx)
        evaluator = Evaluator(task, chosen, sets.eval, interface=ctx.interface, regime=ctx.regime, seed=0)
        evaluator.run(policy, budget.curve_episodes)  # builds the envs
        start = time.perf_counter()
        episodes = evaluator.run(policy, budget.curve_episodes)
        total = time.perf_counter() - start
        resets = _reset_time(evaluator, budget.curve_episodes)  # a course's reset writes a new course: apart
        per_env_step = (total - resets) / sum(e.length for e in episodes)
        per_point = resets + per_env_step * length * len(episodes)  # every episode at full length
        worst = per_point * budget.curve_points
        walls = [r["provenance"]["wall_time_s"] for r in records if (r["task"], r["protocol"], r["algorithm"],
                                                                     r["budget"]) == (task_id, protocol, algorithm,
                                                                                      budget_name)]
        wall = statistics.fmean(walls) if walls else float("nan")
        print(f"{cell.key:<58} {per_point:>8.2f}s {budget.curve_points:>5} {worst:>8.1f} {wall:>8.0f} "
              f"{worst / wall:>6.1%}")
        evaluator.close()


def _reset_time(evaluator: Evaluator, episodes: int) -> float:
    """Seconds the evaluation's resets take (each env into its context, as `Evaluator.run` does)."""
    start = time.perf_counter()
    for context, envs in enumerate(evaluator._envs):
        for env in envs[:episodes]:
            env.unwrapped.set_context(evaluator.contexts[context])
            env.reset(seed=0)
    return time.perf_counter() - start


if __name__ == "__main__":
    main()
