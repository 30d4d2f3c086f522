"""Diagnostic (not a benchmark run): a stored RMA policy of cheetah-v0 on its first test contexts, acting
as it is scored (z from phi's estimate over the history) and as its teacher (z = mu(e) of the true,
normalized context), two episodes (seeds 0 and 1) per context. Where the student fails and the teacher
does not, phi is what fails.

    .venv/bin/python scripts/rma_teacher_probe.py \
        cheetah-v0/train-to-test/rma/paper-8m/7b74b726/seed0 4
"""

import json
import sys
from pathlib import Path

import numpy as np
import torch as th
from benchsuite_rma.agent import load_policy

from benchsuite import artifacts, plugins
from benchsuite.contexts import context_sets, normalize

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "leaderboard" / "results" / "cheetah-v0.jsonl"


def episode(student, task, protocol, context, seed: int, teacher: bool) -> float:
    env = task.make_env(context, protocol=protocol, split="eval")
    obs, _ = env.reset(seed=seed)
    student.reset(1)
    z_true = student.policy.features_extractor.mu(th.as_tensor(normalize(task.context_space, context),
                                                                dtype=th.float32)[None])
    total, done = 0.0, False
    while not done:
        if teacher:
            x = np.asarray(student.normalizer.normalize_obs(obs[None]), dtype=np.float32)
            with th.no_grad():
                action = student.base_action(x, student.a_prev, z_true.numpy())
            student.commit(action)
        else:
            action = student.act(obs[None])
        obs, reward, terminated, truncated, _ = env.step(action[0])
        total, done = total + float(reward), terminated or truncated
    return total


def main(key: str, n_contexts: int) -> None:
    record = next(r for r in map(json.loads, RESULTS.read_text().splitlines()) if r["key"] == key)
    student = load_policy(artifacts.read(ROOT / "leaderboard" / "policies", record["policy"]))
    task = plugins.get_task("cheetah-v0")
    protocol = task.protocol(record["protocol"])
    means = {"student": [], "teacher": []}
    for context in context_sets(task, protocol).eval[:n_contexts]:
        scores = {kind: [episode(student, task, protocol, context, seed, kind == "teacher") for seed in (0, 1)]
                  for kind in means}
        for kind, values in scores.items():
            means[kind] += values
        print({k: round(v, 2) for k, v in dict(context).items()},
              *(f"{kind} {[round(v) for v in values]}" for kind, values in scores.items()))
    print(*(f"{kind} mean {np.mean(values):.2f}" for kind, values in means.items()), sep="  ")


if __name__ == "__main__":
    main(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 4)
