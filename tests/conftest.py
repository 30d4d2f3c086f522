"""Shared fixtures: every test gets a fresh registry and a temporary store; nothing touches
`leaderboard/` or the default store."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: tests render headless, as the evaluator does

from benchsuite import plugins


@pytest.fixture(autouse=True)
def fresh_suite(tmp_path, monkeypatch):
    """A fresh plugin suite per test, and a store path that is the test's own."""
    monkeypatch.setenv("BENCHSUITE_STORE", str(tmp_path / "store.sqlite"))
    plugins.reset()
    yield
    plugins.reset()


@pytest.fixture
def store_path(tmp_path) -> Path:
    return tmp_path / "store.sqlite"
