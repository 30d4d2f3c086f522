"""What the planner accepts runs: every algorithm on every action interface of every task it calls
compatible, at `smoke`, on the task's first protocol (`evaluate -p all --interface all -b smoke` on one
protocol). A survey of that kind found three pairings that were planned and then failed: DQN on a team's
joint discrete move, BC and DAgger on the team's (3, 2) continuous one, and both on cart-pole's PD interface
whose expert gives a force."""

import dataclasses

import pytest

from benchsuite import planning, plugins
from benchsuite.cell import run_cell
from benchsuite.specs import ALL


def _cells() -> list[planning.Cell]:
    algorithms = plugins.suite().algorithms.ids()
    cells = []
    for task_id in plugins.suite().tasks.ids():
        first = next(p.name for p in plugins.get_task(task_id).protocols if not p.grid)
        cells += planning.plan(algorithms, [task_id], protocols=[first], budget="smoke", seeds=[0],
                               interfaces=[ALL]).cells
    return cells


CELLS = _cells()


def test_the_survey_covers_every_task_and_algorithm():
    assert {c.task for c in CELLS} == set(plugins.suite().tasks.ids())
    assert {c.algorithm for c in CELLS} == set(plugins.suite().algorithms.ids())


LIGHTER = {"model-based": {"continuous_candidates": 200}}  # 5000 candidates x 100 maps a step: ~8 min of smoke


@pytest.mark.parametrize("cell", CELLS, ids=[c.key for c in CELLS])
def test_every_pairing_the_planner_accepts_runs_at_smoke(cell, monkeypatch):
    if cell.algorithm in LIGHTER:
        spec, get = plugins.get_algorithm(cell.algorithm), plugins.get_algorithm
        lighter = dataclasses.replace(spec, overrides={**spec.overrides, **LIGHTER[cell.algorithm]})
        monkeypatch.setattr(plugins, "get_algorithm", lambda name: lighter if name == cell.algorithm else get(name))
    record = run_cell(cell)
    assert record["status"] == "ok", record.get("error")
