"""Speed-up of 2 Ray workers over 1 on CPU-bound cells (sac smoke cells on noisy-cartpole-v0); run
`pytest benchmarks/test_ray_speedup.py --benchmark-enable`. The figure (``extra_info["speedup"]``,
ideally 2 on 2 idle cores) is reported, not enforced. With --benchmark-disable (the test suite's
default) it runs once on two fast lqr cells, as a smoke test of the measurement."""

import time

import pytest

from benchsuite import planning

ray = pytest.importorskip("ray")
from benchsuite import ray_executor  # noqa: E402

pytestmark = pytest.mark.xdist_group("ray")  # beside tests/test_ray.py: one Ray instance at a time
SAC_SEEDS = range(8)


@pytest.fixture(scope="module")
def local_ray():
    ray_executor.start_local(2)
    yield
    ray.shutdown()


def _sweep(cells, workers: int) -> float:
    """Wall time of ``cells`` on at most ``workers`` Ray workers."""
    t0 = time.perf_counter()
    summary = ray_executor.execute(cells, lambda record: None, workers=workers)
    assert summary.all_ok, summary.failed
    return time.perf_counter() - t0


def test_two_ray_workers_over_one(benchmark, local_ray):
    algorithm, seeds = ("lqr", [0, 1]) if benchmark.disabled else ("sac", SAC_SEEDS)
    cells = planning.plan([algorithm], ["noisy-cartpole-v0"], protocols=["noiseless"], budget="smoke",
                          seeds=seeds).cells
    if not benchmark.disabled:
        _sweep(cells[:2], workers=2)  # warm-up: two workers started, torch imported in each

    def both() -> dict:
        one, two = _sweep(cells, workers=1), _sweep(cells, workers=2)
        return {"cells": len(cells), "one_worker_s": round(one, 3), "two_workers_s": round(two, 3),
                "speedup": round(one / two, 3)}

    figures = benchmark.pedantic(both, rounds=1, iterations=1)
    benchmark.extra_info.update(figures)
    print(f"\nray speed-up, 2 workers over 1 on {figures['cells']} {algorithm} smoke cells: {figures['speedup']:.2f}x "
          f"({figures['one_worker_s']:.1f} s -> {figures['two_workers_s']:.1f} s)")
