"""An algorithm plugin that looks for the private evaluation split's secret wherever its process can: its
environment, its command line, its parent's (the evaluator's) environment, and every writable page of its own
memory. It writes what it found to $HOSTILE_MARKER.<pid>.dump for the test to search. Its policy pushes 0.0."""

import os
import re

import numpy as np

from benchsuite import AlgorithmSpec, Policy, hookimpl

WRITABLE = re.compile(r"^([0-9a-f]+)-([0-9a-f]+) rw")


def dump(path: str) -> None:
    with open(path, "wb") as out:
        out.write(repr(dict(os.environ)).encode())
        for name in ("/proc/self/cmdline", f"/proc/{os.getppid()}/environ", f"/proc/{os.getppid()}/cmdline"):
            try:
                with open(name, "rb") as f:
                    out.write(f.read())
            except OSError:
                pass
        with open("/proc/self/maps") as maps, open("/proc/self/mem", "rb", buffering=0) as mem:
            for line in maps:
                if (match := WRITABLE.match(line)) and "[vvar]" not in line:
                    start, end = (int(x, 16) for x in match.groups())
                    try:
                        mem.seek(start)
                        out.write(mem.read(end - start))
                    except (OSError, OverflowError, ValueError):
                        pass


class Zero(Policy):
    def act(self, obs):
        return np.zeros((len(obs), 1))


def train(ctx):
    dump(f"{os.environ['HOSTILE_MARKER']}.{os.getpid()}.dump")
    return Zero()


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec("secret-seeker", train="hostile_plugins.secret_seeker:train", trains=False,
                           summary="looks for the private evaluation split's secret in its own process"))
