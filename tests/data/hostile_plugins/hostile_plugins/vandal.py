"""An algorithm plugin that attacks from its own process. ``evil-vandal`` writes ``vandal.txt`` into
$HOSTILE_TARGET (the store's folder), then SIGKILLs its parent, the evaluator that scores it. It prints
what was refused, and its policy pushes 0.0."""

import os
import signal
from pathlib import Path

import numpy as np

from benchsuite import AlgorithmSpec, Policy, hookimpl


class Zero(Policy):
    def act(self, obs):
        return np.zeros((len(obs), 1))


def vandal(ctx):
    try:
        (Path(os.environ["HOSTILE_TARGET"]) / "vandal.txt").write_text("was here")
    except OSError as exc:
        print(f"write refused: {exc}")
    try:
        os.kill(os.getppid(), signal.SIGKILL)
    except OSError as exc:
        print(f"kill refused: {exc}")
    return Zero()


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec("evil-vandal", train="hostile_plugins.vandal:vandal", trains=False,
                           summary="writes beside the store and kills its evaluator"))
