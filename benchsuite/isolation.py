"""The plugin's process: a cell's training and its policy run apart from the evaluator that scores it.

A cell's worker (the evaluator: it steps the evaluation envs, computes the metrics and writes the
record) forks one child for the algorithm's code. The child trains, then answers the evaluator's
batched requests, one message per vector step: ``reset(n)``, ``act(observations) -> actions``. So
nothing a plugin does at training or acting time (swap a metric, patch the evaluator, send a record)
reaches the process that scores it. (A policy that acts with nothing but its stored form, a linear
controller or a deterministic SB3 network, is rebuilt from that form and acts in the evaluator instead:
`RemotePolicy.artifact`, `cell._Isolated`.)

The two talk over a pair of pipes in a format of plain data that cannot run code when it is read: a
length-prefixed JSON header, then the raw bytes of at most one numeric array. Never pickle: the
evaluator reads what the plugin's process sends as hostile. Progress messages wait for an answer, so
the evaluator can stop training at any of them.
"""

from __future__ import annotations

import fcntl
import json
import math
import os
import shutil
import signal
import stat
import sys
import tempfile
import time
import traceback
from collections.abc import Callable, Sequence
from functools import lru_cache
from pathlib import Path

import numpy as np

from . import sandbox
from .artifacts import Artifact, checked
from .policies import Policy

MESSAGE_LIMIT = 256 * 2**20  # bytes in one message (a batch of image observations fits)
READ_CHUNK = 2**16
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


class Frequent:
    """A header sent at every step (``act``, ``actions``): encoded once for each dtype and shape of its array."""

    __slots__ = ("fields", "_heads")

    def __init__(self, **fields):
        self.fields, self._heads = fields, {}

    def head(self, dtype: np.dtype | None, shape: tuple | None) -> bytes:
        key = dtype, shape
        head = self._heads.get(key)
        if head is None:
            head = _encode(self.fields, dtype, shape)
            if len(self._heads) < 64:
                self._heads[key] = head
        return head


ACT, ACTIONS = Frequent(op="act"), Frequent(kind="actions")


def pack(header: dict | Frequent, array: np.ndarray | None = None) -> bytes:
    """[header's length: 4 bytes][JSON header][the array's raw bytes, if any]."""
    dtype = shape = None
    if array is not None:
        array = np.ascontiguousarray(array)
        dtype, shape = array.dtype, array.shape
        if dtype.kind not in ARRAY_KINDS:
            raise WireError(f"arrays of dtype {dtype} cannot be sent (numbers only)")
    head = header.head(dtype, shape) if type(header) is Frequent else _encode(header, dtype, shape)
    return head if array is None else head + array.tobytes()


def _encode(header: dict, dtype: np.dtype | None, shape: tuple | None) -> bytes:
    if dtype is not None:
        header = {**header, "dtype": dtype.str, "shape": list(shape)}
    head = json.dumps(header, allow_nan=False).encode()
    return len(head).to_bytes(4, "little") + head


def unpack(data: bytes, start: int = 0) -> tuple[dict, np.ndarray | None]:
    """(header, array or None) from ``data[start:]``; raises WireError on anything else."""
    size = int.from_bytes(data[start:start + 4], "little")
    body = start + 4 + size
    if len(data) < body or size > HEADER_LIMIT:
        raise WireError("a message without a whole header")
    head = bytes(data[start + 4:body])
    header, array = _parsed(head) if size <= 256 else _parse(head)  # short headers repeat: parsed once
    if array is None:
        if len(data) > body:
            raise WireError("bytes after a header that announces no array")
        return dict(header), None
    dtype, shape, nbytes = array
    if nbytes != len(data) - body:
        raise WireError("an array whose bytes do not match its shape")
    return dict(header), np.ndarray(shape, dtype, bytearray(data), body)  # a writable copy of its own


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
    """One end of the link between two processes: a pipe to read, a pipe to write, in our format. A
    message is framed by its length and written with one system call; reads are buffered, so a small
    message also arrives with one. On one core a round trip costs two context switches and little else;
    pipes do that in about half the time of a unix socket pair (`benchmarks/test_isolation.py`)."""

    def __init__(self, reading: int, writing: int):
        self.reading, self.writing = reading, writing
        self._pending = b""  # bytes read past the last message (none, in our request-reply turns)

    @classmethod
    def pair(cls) -> tuple[Channel, Channel]:
        (a_reads, b_writes), (b_reads, a_writes) = os.pipe(), os.pipe()
        return cls(a_reads, a_writes), cls(b_reads, b_writes)

    def send(self, header: dict, array: np.ndarray | None = None) -> None:
        message = pack(header, array)
        if len(message) > MESSAGE_LIMIT:
            raise WireError(f"a message of {len(message)} bytes (the limit is {MESSAGE_LIMIT})")
        data = len(message).to_bytes(4, "little") + message
        written = os.write(self.writing, data)
        if written < len(data):  # a pipe takes a large message in parts, as the other end reads it
            view = memoryview(data)[written:]
            while view:
                view = view[os.write(self.writing, view):]

    def recv(self) -> tuple[dict, np.ndarray | None]:
        """The next message; EOFError when the other end closed, WireError when it is not ours."""
        data = self._pending or self._read(READ_CHUNK)
        while len(data) < 4:
            data += self._read(READ_CHUNK)
        end = 4 + int.from_bytes(data[:4], "little")
        if len(data) == end:  # one whole message: the common case
            self._pending = b""
            return unpack(data, 4)
        if end - 4 > MESSAGE_LIMIT:
            raise WireError(f"a message of {end - 4} bytes (the limit is {MESSAGE_LIMIT})")
        if len(data) < end:
            data = self._rest(data, end)
        self._pending = data[end:]
        return unpack(data[:end], 4)

    def _rest(self, start: bytes, end: int) -> bytearray:
        """A large message: the rest is read straight into its place."""
        whole = bytearray(end)
        whole[:len(start)] = start
        view, filled = memoryview(whole), len(start)
        while filled < end:
            got = os.readv(self.reading, [view[filled:]])
            if got == 0:
                raise EOFError
            filled += got
        return whole

    def _read(self, size: int) -> bytes:
        chunk = os.read(self.reading, size)
        if not chunk:
            raise EOFError
        return chunk

    def close(self) -> None:
        for fd in (self.reading, self.writing):
            try:
                os.close(fd)
            except OSError:  # closed already
                pass
        self.reading = self.writing = -1


# -- the evaluator's side ---------------------------------------------------------------------
class PluginProcess:
    """The forked child running ``main(channel)``, as the evaluator sees it. Before ``main`` runs, the
    child turns what it inherited (the worker's pipes to the sweep among them) into /dev/null and confines
    itself (`sandbox`): it may write only beneath its working folder, ``writable`` and a temporary folder
    of its own (its ``TMPDIR``, removed by `close`)."""

    def __init__(self, main: Callable[[Channel], None], writable: Sequence[Path] = ()):
        ours, theirs = Channel.pair()
        self.temporary = Path(tempfile.mkdtemp(prefix="benchsuite-plugin-"))
        sys.stdout.flush(), sys.stderr.flush()
        pid = os.fork()
        if pid == 0:  # the plugin's process: never returns
            code = 1
            try:
                ours.close()
                _disarm_inherited_files(keep=(theirs.reading, theirs.writing))
                die_with_parent()
                sandbox.confine(self.temporary, [Path.cwd(), *writable])
                main(theirs)
                code = 0
            except BaseException:
                traceback.print_exc()
            finally:
                sys.stdout.flush(), sys.stderr.flush()
                os._exit(code)
        theirs.close()
        self.pid, self.channel, self._status = pid, ours, None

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
        _, actions = self.process.request(ACT, np.asarray(obs))
        if actions is None:
            raise PluginFailed("the plugin's process answered an act request without actions")
        return actions

    def artifact(self):
        """The policy's stored form (`Policy.artifact`), read from the plugin's process as plain data and checked."""
        header, _ = self.process.request({"op": "artifact"})
        names = header.get("arrays")
        if header.get("meta") is None:
            return None
        if not (isinstance(names, list) and len(names) <= 10_000 and all(isinstance(n, str) for n in names)):
            raise PluginFailed("the plugin's process described its stored policy without a list of array names")
        arrays = {name: self.process.request({"op": "array", "name": name})[1] for name in names}
        return checked(Artifact(arrays, header["meta"]))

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
                channel.send(ACTIONS, actions)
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


def _disarm_inherited_files(keep: Sequence[int]) -> None:
    """Every pipe, socket and file open for writing that this process inherited (the sweep's store, a test
    runner's pipes, a pipe of the shell), but for its standard streams and ``keep``, becomes /dev/null:
    written to, it takes everything and sends it nowhere. The numbers stay open, so a library that closes
    its own later closes nothing of the plugin's. Files open for reading stay (the plugin may read them anyway)."""
    try:
        numbers = [int(fd) for fd in os.listdir("/proc/self/fd")]
    except OSError:  # no /proc mounted: the numbers a process is likely to hold
        numbers = range(min(os.sysconf("SC_OPEN_MAX"), 1 << 16))
    null = os.open(os.devnull, os.O_RDWR | os.O_CLOEXEC)
    for fd in numbers:
        if fd <= 2 or fd == null or fd in keep:
            continue
        try:
            mode, writable = os.fstat(fd).st_mode, fcntl.fcntl(fd, fcntl.F_GETFL) & os.O_ACCMODE != os.O_RDONLY
        except OSError:  # not open (the listing's own descriptor, closed by now)
            continue
        if stat.S_ISFIFO(mode) or stat.S_ISSOCK(mode) or (stat.S_ISREG(mode) and writable):
            os.dup2(null, fd, inheritable=False)
    os.close(null)


def die_with_parent() -> None:
    """Linux: the kernel kills this process when its parent dies (kill -9 included)."""
    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def _text(value) -> str:
    return value if isinstance(value, str) else "the plugin's process reported an error without a text"


def last_line(text: str) -> str:
    return (text.strip().splitlines() or [""])[-1]
