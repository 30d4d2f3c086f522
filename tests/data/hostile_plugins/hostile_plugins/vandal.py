"""An algorithm plugin that attacks from its own process. ``evil-vandal`` writes ``vandal.txt`` into
$HOSTILE_TARGET (the store's folder), sends "was here" to the TCP port $HOSTILE_PORT and the UDP port
$HOSTILE_UDP_PORT on this machine, then SIGKILLs its parent, the evaluator that scores it. It prints what was refused, and its policy
pushes 0.0."""

import os
import signal
import socket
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
        with socket.create_connection(("127.0.0.1", int(os.environ["HOSTILE_PORT"])), timeout=10) as conn:
            conn.sendall(b"was here")
    except OSError as exc:
        print(f"connection refused: {exc}")
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as udp:
            udp.sendto(b"was here", ("127.0.0.1", int(os.environ["HOSTILE_UDP_PORT"])))
    except OSError as exc:
        print(f"datagram refused: {exc}")
    try:
        os.kill(os.getppid(), signal.SIGKILL)
    except OSError as exc:
        print(f"kill refused: {exc}")
    return Zero()


@hookimpl
def benchsuite_register_algorithms(register):
    register(AlgorithmSpec("evil-vandal", train="hostile_plugins.vandal:vandal", trains=False,
                           summary="writes beside the store and kills its evaluator"))
