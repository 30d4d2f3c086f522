"""The plugin's process: a cell's training and its policy run apart from the evaluator that scores it.

A cell's worker (the evaluator: it steps the evaluation envs, computes the metrics and writes the
record) forks one child for the algorithm's code. The child trains, then answers the evaluator's
batched requests, one message per vector step: ``reset(n)``, ``act(observations) -> actions``. So
nothing a plugin does at training or acting time (swap a metric, patch the evaluator, send a record)
reaches the process that scores it.

The two talk over a socket pair in a format of plain data that cannot run code when it is read: a
length-prefixed JSON header, then the raw bytes of at most one numeric array. Never pickle: the
evaluator reads what the plugin's process sends as hostile. Progress messages wait for an answer, so
the evaluator can stop training at any of them.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import signal
import sys
import tempfile
import time
import traceback
from collections.abc import Callable, Sequence
from functools import lru_cache
from multiprocessing import Pipe
from pathlib import Path

import numpy as np

from . import sandbox
from .artifacts import checked
from .policies import Policy

MESSAGE_LIMIT = 256 * 2**20  # bytes in one message (a batch of image observations fits)
HEADER_LIMIT = 2**20
ARRAY_KINDS = "biuf"  # booleans, integers, floats: never objects
PLUGIN_DIED = "the plugin's process died"


class WireError(Exception):
    """A message that is not one of ours (wrong framing, JSON, dtype or size)."""


class PluginFailed(Exception):
    """The plugin's code raised, in its own process; ``text`` is its traceback (the record's error)."""

    def __init__(self, text: str):
        super().__init__(last_line(text))
        self.text = text


def pack(header: dict, array: np.ndarray | None = None) -> bytes:
    if array is not None:
        array = np.ascontiguousarray(array)
        if array.dtype.kind not in ARRAY_KINDS:
            raise WireError(f"arrays of dtype {array.dtype} cannot be sent (numbers only)")
        header = {**header, "dtype": array.dtype.str, "shape": list(array.shape)}
    try:  # the hot path (act, reset: small headers of strings and numbers): encoded once
        head = _encoded(tuple((k, type(v), tuple(v) if isinstance(v, list) else v) for k, v in header.items()))
    except TypeError:  # unhashable values (the curve so far, contexts)
        head = json.dumps(header, allow_nan=False).encode()
    return len(head).to_bytes(4, "little") + head + (array.tobytes() if array is not None else b"")


@lru_cache(maxsize=1024)
def _encoded(items: tuple) -> bytes:  # keyed with each value's type: 1, 1.0 and True hash alike
    return json.dumps({k: list(v) if kind is list else v for k, kind, v in items}, allow_nan=False).encode()


def unpack(data: bytes) -> tuple[dict, np.ndarray | None]:
    """(header, array or None); raises WireError on anything else."""
    size = int.from_bytes(data[:4], "little")
    if len(data) < 4 + size or size > HEADER_LIMIT:
        raise WireError("a message without a whole header")
    head, body = data[4:4 + size], data[4 + size:]
    header, array = _parsed(head) if size <= 256 else _parse(head)  # short headers repeat: parsed once
    if array is None:
        if body:
            raise WireError("bytes after a header that announces no array")
        return dict(header), None
    dtype, shape, nbytes = array
    if nbytes != len(body):
        raise WireError("an array whose bytes do not match its shape")
    return dict(header), np.frombuffer(body, dtype).reshape(shape).copy()


def _parse(head: bytes) -> tuple[dict, tuple | None]:
    """The header without its array's description, and that description (dtype, shape, bytes) or None."""
    try:
        header = json.loads(head)
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:
        raise WireError(f"a header that is not JSON ({exc})") from None
    if not isinstance(header, dict):
        raise WireError("a header that is not a JSON object")
    if "dtype" not in header:
        return header, None
    dtype, shape = header.pop("dtype"), header.pop("shape", None)
    try:
        dtype = np.dtype(dtype) if isinstance(dtype, str) and len(dtype) <= 4 else None
    except TypeError:
        dtype = None
    if dtype is None or dtype.kind not in ARRAY_KINDS or dtype.fields is not None or dtype.subdtype is not None:
        raise WireError("an array that is not numeric")
    if not (isinstance(shape, list) and len(shape) <= 32
            and all(isinstance(n, int) and not isinstance(n, bool) and n >= 0 for n in shape)):
        raise WireError("an array without a valid shape")
    return header, (dtype, tuple(shape), math.prod(shape) * dtype.itemsize)


_parsed = lru_cache(maxsize=1024)(_parse)


class Channel:
    """One end of the socket pair, in our format."""

    def __init__(self, conn):
        self.conn = conn

    def send(self, header: dict, array: np.ndarray | None = None) -> None:
        self.conn.send_bytes(pack(header, array))

    def recv(self) -> tuple[dict, np.ndarray | None]:
        return unpack(self.conn.recv_bytes(MESSAGE_LIMIT))

    def close(self) -> None:
        self.conn.close()


# -- the evaluator's side ---------------------------------------------------------------------
class PluginProcess:
    """The forked child running ``main(channel)``, as the evaluator sees it. ``inherited`` are
    connections the child must not keep (the worker's pipe to the sweep): it closes its copies. The
    child confines itself (`sandbox`) before ``main`` runs: it may write only beneath its working
    folder, ``writable`` and a temporary folder of its own (its ``TMPDIR``, removed by `close`)."""

    def __init__(self, main: Callable[[Channel], None], inherited: Sequence = (), writable: Sequence[Path] = ()):
        ours, theirs = Pipe(duplex=True)
        self.temporary = Path(tempfile.mkdtemp(prefix="benchsuite-plugin-"))
        sys.stdout.flush(), sys.stderr.flush()
        pid = os.fork()
        if pid == 0:  # the plugin's process: never returns
            code = 1
            try:
                ours.close()
                for conn in inherited:
                    conn.close()
                die_with_parent()
                sandbox.confine(self.temporary, [Path.cwd(), *writable])
                main(Channel(theirs))
                code = 0
            except BaseException:
                traceback.print_exc()
            finally:
                sys.stdout.flush(), sys.stderr.flush()
                os._exit(code)
        theirs.close()
        self.pid, self.channel, self._status = pid, Channel(ours), None

    def recv(self) -> tuple[dict, np.ndarray | None]:
        """The child's next message; PluginFailed if it died or sent something that is not ours."""
        try:
            return self.channel.recv()
        except (EOFError, ConnectionError, OSError):
            raise PluginFailed(f"{PLUGIN_DIED} ({self.exit_status()}) before it answered") from None
        except WireError as exc:
            raise PluginFailed(f"the plugin's process sent a message the suite does not know ({exc})") from None

    def request(self, header: dict, array: np.ndarray | None = None) -> tuple[dict, np.ndarray | None]:
        try:
            self.channel.send(header, array)
        except (BrokenPipeError, ConnectionError, OSError):
            raise PluginFailed(f"{PLUGIN_DIED} ({self.exit_status()}) before it answered") from None
        reply, data = self.recv()
        if reply.get("kind") == "error":
            raise PluginFailed(_text(reply.get("error")))
        return reply, data

    def exit_status(self, grace: float = 5.0) -> str:
        """How the child ended; one that closed its end of the pipe but lives on is killed after ``grace`` s."""
        if self._status is None:
            deadline = time.monotonic() + grace
            while (ended := os.waitpid(self.pid, os.WNOHANG))[0] == 0 and time.monotonic() < deadline:
                time.sleep(0.01)
            if ended[0] == 0:
                os.kill(self.pid, signal.SIGKILL)
                os.waitpid(self.pid, 0)
                self._status = "it closed its pipe and was killed"
            else:
                code = os.waitstatus_to_exitcode(ended[1])
                self._status = f"killed by signal {-code}" if code < 0 else f"exit code {code}"
        return self._status

    def close(self) -> None:
        """Stop the child (it may be training or serving) and reap it."""
        if self._status is None:
            try:
                os.kill(self.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self.exit_status(grace=60.0)
        self.channel.close()
        shutil.rmtree(self.temporary, ignore_errors=True)


class RemotePolicy(Policy):
    """The policy in the plugin's process. Its actions arrive as plain numbers; a failure there is
    the cell's failure with the plugin's traceback."""

    def __init__(self, process: PluginProcess):
        self.process = process

    def reset(self, n: int) -> None:
        self.process.request({"op": "reset", "n": int(n)})

    def act(self, obs: np.ndarray) -> np.ndarray:
        _, actions = self.process.request({"op": "act"}, np.asarray(obs))
        if actions is None:
            raise PluginFailed("the plugin's process answered an act request without actions")
        return actions

    def mirror(self, contexts: Sequence[dict], seeds: Sequence[int]) -> None:
        """An oracle on a task whose ground truth is its env: the plugin's process builds envs of its own
        in these contexts, resets them with these seeds and steps them with its own actions, in lock-step
        with the evaluator's (the envs are deterministic). Its oracle reads those; the score comes from ours."""
        self.process.request({"op": "mirror", "contexts": [dict(c) for c in contexts], "seeds": [int(s) for s in seeds]})


# -- the plugin's side ------------------------------------------------------------------------
def serve(channel: Channel, policy: Policy, make_env: Callable[[dict], object] | None = None) -> dict:
    """Answer the evaluator's requests with ``policy`` until it says ``continue`` (returned: its header)."""
    mirrors: list = []
    stored = None  # the policy's artifact, while the evaluator reads its arrays
    while True:
        header, array = channel.recv()
        op = header.get("op")
        if op == "continue":
            return header
        try:
            if op == "reset":
                policy.reset(header["n"])
                channel.send({"kind": "ok"})
            elif op == "act":
                actions = np.asarray(policy.act(array))
                if actions.dtype.kind not in ARRAY_KINDS:
                    raise TypeError(f"the policy returned actions of dtype {actions.dtype}; actions are numbers "
                                    "(bool, int or float)")
                _step(mirrors, actions)
                channel.send({"kind": "actions"}, actions)
            elif op == "artifact":
                stored = policy.artifact()
                stored = None if stored is None else checked(stored)  # the plugin's error, in its own words
                channel.send({"kind": "artifact", "meta": None if stored is None else stored.meta,
                              "arrays": [] if stored is None else list(stored.arrays)})
            elif op == "array":
                channel.send({"kind": "array"}, np.asarray(stored.arrays[header["name"]]))
            elif op == "mirror":
                mirrors = _mirrors(make_env, header["contexts"], header["seeds"])
                policy.attach([env for env, _ in mirrors])
                channel.send({"kind": "ok"})
            else:
                raise WireError(f"unknown request {op!r}")
        except Exception:
            channel.send({"kind": "error", "error": traceback.format_exc(limit=20)})


def _mirrors(make_env, contexts: list[dict], seeds: list[int]) -> list[list]:
    """[env, running] per episode: the oracle's own copies of the evaluator's envs, reset alike."""
    if make_env is None:
        raise TypeError("this cell's policy cannot be attached to environments")
    mirrors = []
    for context, seed in zip(contexts, seeds):
        env = make_env(context)
        env.reset(seed=int(seed))
        mirrors.append([env, True])
    return mirrors


def _step(mirrors: list[list], actions: np.ndarray) -> None:
    for i, mirror in enumerate(mirrors):
        if mirror[1]:
            _, _, terminated, truncated, _ = mirror[0].step(actions[i])
            mirror[1] = not (terminated or truncated)


def die_with_parent() -> None:
    """Linux: the kernel kills this process when its parent dies (kill -9 included)."""
    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def _text(value) -> str:
    return value if isinstance(value, str) else "the plugin's process reported an error without a text"


def last_line(text: str) -> str:
    return (text.strip().splitlines() or [""])[-1]
