"""The error hierarchy: every error a user can cause is a `BenchsuiteError`.

The CLI prints its one-line message (which names the problem and the fix) and exits with code 2."""

from __future__ import annotations

import difflib
from collections.abc import Iterable


class BenchsuiteError(Exception):
    """Bad input or an impossible request; the message says what to do instead."""


def nearest(wanted: str, available: Iterable[str], cutoff: float = 0.6) -> str | None:
    """The name in ``available`` closest to ``wanted`` (at least ``cutoff`` alike), for a did-you-mean."""
    close = difflib.get_close_matches(wanted, list(available), n=1, cutoff=cutoff)
    return close[0] if close else None


class UnknownIdError(BenchsuiteError, KeyError):
    """An id that no plugin registered."""

    def __init__(self, kind: str, wanted: str, available: Iterable[str], owner: str = ""):
        self.kind, self.wanted, self.available = kind, wanted, sorted(available)
        close = nearest(wanted, self.available, cutoff=0.0)  # always the nearest
        hint = f"did you mean {close!r}? " if close else ""
        listing = ", ".join(self.available) or "none registered"
        where = f" for {owner}" if owner else ""
        super().__init__(f"unknown {kind} {wanted!r}{where}: {hint}available: {listing}")

    def __str__(self) -> str:  # KeyError would repr() the message
        return self.args[0]


class DuplicateIdError(BenchsuiteError):
    """Two registrations under one id."""


class IncompatibleError(BenchsuiteError):
    """An algorithm that cannot run on a task, with the reason."""


class ProtocolError(BenchsuiteError):
    """A protocol whose context sets break its own promises (e.g. overlapping train/eval sets)."""


class StoreError(BenchsuiteError):
    """The results store cannot be opened or written."""


class RecordError(BenchsuiteError):
    """A results record that violates the schema."""


class PolicyError(BenchsuiteError):
    """A policy that acted out of bounds of its contract: wrong shape, NaN or infinite actions."""
