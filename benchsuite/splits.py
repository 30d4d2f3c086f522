"""Evaluation splits: the public one anyone can reproduce, and private ones that a secret makes.

A private split mixes a secret into every protocol's evaluation contexts and episode seeds; the
training contexts stay the public ones. Records name the split by a hash of the secret
(``private-<12 hex>``), never by the secret. An official leaderboard scores its submissions on a
private split, so no plugin can compute the held-out contexts from the public seeds.

Where the secret lives: in the sweep and in the evaluator of each private cell, never in a plugin's
process. The sweep takes it from a file or from ``$BENCHSUITE_EVAL_SECRET`` (which it removes from
its environment before any child starts); private cells' workers start from a fresh fork server,
not as forks of the sweep, and receive the secret over a pipe only after their plugin's process has
been forked (`runner`). Every process that holds it makes itself undumpable, so other processes of
the same user cannot read its memory or environment through /proc or ptrace (root still can: see
docs/security.md).
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import sys
from dataclasses import dataclass
from pathlib import Path

from .errors import BenchsuiteError

VARIABLE = "BENCHSUITE_EVAL_SECRET"
MIN_LENGTH = 16  # characters: a short secret could be guessed from its hash in the records
NAME = re.compile(r"^private-[0-9a-f]{12}$")
WIRE_LIMIT = 4096  # bytes of a split sent to a worker


@dataclass(frozen=True, repr=False)
class Split:
    name: str  # "private-<12 hex>": what records, keys and rows say
    words: tuple[int, ...]  # the secret's key, as 32-bit words mixed into the evaluation seeds

    def __repr__(self) -> str:  # never the key
        return f"Split({self.name})"


def from_secret(secret: str) -> Split:
    secret = secret.strip()
    if len(secret) < MIN_LENGTH:
        raise BenchsuiteError(f"the evaluation secret has {len(secret)} characters; it needs at least {MIN_LENGTH} "
                              "(make one: python -c 'import secrets; print(secrets.token_urlsafe(32))')")
    key = hashlib.sha256(b"benchsuite evaluation split\0" + secret.encode()).digest()
    name = "private-" + hashlib.sha256(b"benchsuite split name\0" + key).hexdigest()[:12]
    return Split(name, tuple(int.from_bytes(key[i:i + 4], "little") for i in range(0, len(key), 4)))


_taken: list[str] = []  # the environment's secret, once `take_from_environment` removed it from there
_held: dict[str, Split] = {}


def take_from_environment() -> None:
    """Move ``$BENCHSUITE_EVAL_SECRET`` out of this process's environment (before any child inherits it)."""
    value = os.environ.pop(VARIABLE, None)
    if value is not None:
        _taken[:] = [value]


def chosen(path: str | None) -> Split | None:
    """The split a sweep scores on: the secret in the file ``path``, or the environment's, or None (public).
    The split is held by this process from then on (`hold`)."""
    take_from_environment()
    if path is not None and _taken:
        raise BenchsuiteError(f"an evaluation secret came from both --eval-secret and ${VARIABLE}; give it once")
    if path is None:
        return hold(from_secret(_taken[0])) if _taken else None
    file = Path(path)
    if not file.is_file():
        raise BenchsuiteError(f"--eval-secret {path}: no such file; it takes a file holding the secret, not the "
                              f"secret itself (a command line is visible to every process), or set ${VARIABLE}")
    try:
        return hold(from_secret(file.read_text(encoding="utf-8")))
    except (OSError, UnicodeDecodeError) as exc:
        raise BenchsuiteError(f"--eval-secret {path}: cannot read the secret ({exc}); give a readable UTF-8 text "
                              "file") from None


def hold(split: Split) -> Split:
    """This process evaluates on ``split`` from now on; it becomes undumpable (Linux)."""
    _undumpable()
    _held[split.name] = split
    return split


def words(name: str) -> tuple[int, ...]:
    """What split ``name`` mixes into seeds: () for the public split ("")."""
    if not name:
        return ()
    if name not in _held:
        raise BenchsuiteError(f"this process does not hold the secret of evaluation split {name!r}; run with "
                              f"--eval-secret FILE or ${VARIABLE} holding the secret that made it")
    return _held[name].words


def to_wire(name: str) -> bytes:
    return json.dumps({"name": name, "words": list(words(name))}).encode()


def hold_wire(data: bytes) -> None:
    """The split the sweep sent a worker (`to_wire`)."""
    message = json.loads(data)
    name, key = message["name"], message["words"]
    if not (isinstance(name, str) and NAME.match(name) and isinstance(key, list) and len(key) == 8
            and all(isinstance(w, int) and 0 <= w < 2**32 for w in key)):
        raise ValueError("the sweep sent an evaluation split that is not one")
    hold(Split(name, tuple(key)))


def _undumpable() -> None:
    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(4, 0, 0, 0, 0)  # PR_SET_DUMPABLE, 0
