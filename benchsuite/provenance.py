"""Where a run came from: versions, git, hardware. Gathered once per process (before workers fork)."""

from __future__ import annotations

import functools
import os
import platform
import subprocess
import sys
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

PACKAGES = ("benchsuite", "numpy", "gymnasium", "stable-baselines3", "torch", "scipy", "mujoco")


def _version(dist: str) -> str | None:
    try:
        return version(dist)
    except PackageNotFoundError:
        return None


@functools.lru_cache(maxsize=1)
def git_sha() -> str | None:
    """The commit of the checkout benchsuite runs from (with ``-dirty``), or None if not a checkout."""
    here = Path(__file__).resolve().parent
    try:
        sha = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True,
                             timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return sha + ("-dirty" if dirty else "")


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


@functools.lru_cache(maxsize=1)
def environment() -> dict:
    """Everything about this process that does not change between its runs."""
    return {
        "git_sha": git_sha(),
        "python": sys.version.split()[0],
        "packages": {p: v for p in PACKAGES if (v := _version(p))},
        "hardware": {"machine": platform.machine(), "cpu": _cpu_model(), "cpus": str(os.cpu_count()),
                     "system": platform.system()},
    }
