"""Building the leaderboard from 10 000 records (target: under 3 s on this machine; `make bench TASK=...`
does not apply, run `pytest benchmarks/test_leaderboard_build.py --benchmark-enable`)."""

import copy

import pytest

from benchsuite import leaderboard, planning
from benchsuite.cell import run_cell

ALGORITHMS, SEEDS = 20, 250  # x 2 protocols = 10 000 records, 40 leaderboard rows


@pytest.fixture(scope="module")
def records():
    base = run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0))
    out = []
    for protocol in ("noiseless", "noisy"):
        for a in range(ALGORITHMS):
            for seed in range(SEEDS):
                r = copy.deepcopy(base)
                r.update(protocol=protocol, algorithm=f"algo-{a}", seed=seed,
                         key=f"noisy-cartpole-v0/{protocol}/algo-{a}/smoke/seed{seed}")
                r["metrics"]["return"] = float(a + (seed % 7))
                r["curve"] = [{"step": s, "value": float(a * s / 10 + seed % 3)} for s in (0, 5, 10)]
                out.append(r)
    return out


def test_build_from_10k_records(benchmark, records):
    files = benchmark.pedantic(leaderboard.render, args=(records,), rounds=1, iterations=1)
    assert len(records) == 10_000 and "algo-19" in files["README.md"]
