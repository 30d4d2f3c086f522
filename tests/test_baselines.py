"""The reference controllers: LQR from the true linear model reaches 003's ~199 without noise."""

import numpy as np

from benchsuite import planning
from benchsuite.cell import run_cell


def test_lqr_noiseless_return_is_about_199():
    record = run_cell(planning.Cell("noisy-cartpole-v0", "noiseless", "lqr", "default", 0))
    assert record["status"] == "ok", record["error"]
    assert len(record["episodes"]) == 10
    assert 198.5 < record["metrics"]["return"] <= 200


def test_kalman_filter_beats_plain_lqr_under_noise_and_random_is_far_below():
    scores = {a: run_cell(planning.Cell("noisy-cartpole-v0", "noisy", a, "default", 0))["metrics"]["return"]
              for a in ("lqr", "lqg", "random")}
    assert 196 < scores["lqr"] < scores["lqg"] <= 200
    assert scores["random"] < 0


def test_lqr_gain_stabilizes_the_linear_model():
    from benchsuite_baselines.controllers import lqr_gain
    from benchsuite_tasks.cartpole.env import linear_model

    model = linear_model()
    gain = lqr_gain(model, [1, 0, 0.5, 0], 1e-4)
    closed = model["A"] - model["B"] @ gain
    assert np.max(np.abs(np.linalg.eigvals(closed))) < 1
