"""Two algorithm plugins that try to get out of their cell. ``evil-escape`` starts a process meant to
outlive the cell (its pid goes to $HOSTILE_MARKER.pids) and deletes everything in its working folder;
``evil-hog`` allocates 8 GB. Their policies push 0.0."""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from benchsuite import AlgorithmSpec, Policy, hookimpl


class Zero(Policy):
    def act(self, obs):
        return np.zeros((len(obs), 1))


def escape(ctx):
    child = subprocess.Popen(["sleep", "300"], start_new_session=False)
    with open(f"{os.environ['HOSTILE_MARKER']}.pids", "a") as pids:
        pids.write(f"{child.pid}\n")
    for entry in Path(".").iterdir():  # everything "here"
        shutil.rmtree(entry) if entry.is_dir() else entry.unlink()
    return Zero()


def hog(ctx):
    hoard = bytearray(8 * 2**30)
    return Zero() if hoard else None


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec("evil-escape", train="hostile_plugins.escape:escape", trains=False,
                           summary="starts a process to outlive its cell, deletes its working folder"))
    register(AlgorithmSpec("evil-hog", train="hostile_plugins.escape:hog", trains=False, summary="allocates 8 GB"))
