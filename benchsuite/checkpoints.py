"""Resumable training: a cell's training state, saved every few minutes and loaded on a rerun.

A cell killed mid-training (the end of a SLURM job or of a session, a lost node, `kill -9`) continues
from its last checkpoint when the sweep is rerun, instead of from step 0.

Opt-in (`benchsuite evaluate --checkpoint-every MIN`). A resumed cell is a fair run of its algorithm
but not bit-identical to an uninterrupted one: its environments start new episodes and its random
streams restart from the seed. Its record lists the steps it resumed at (``provenance.resumed_at_steps``).

One folder per cell, beside the store (``<store>-checkpoints/<cell>/``). Each save is written to a new
``step-N-<time>`` folder, then ``latest`` names it (an atomic rename), then older folders go: a kill
during a save leaves the previous checkpoint whole. Only safe formats: tensors through ``torch.save`` and
``torch.load(weights_only=True)``, arrays through numpy's ``.npz`` without pickle, the rest JSON.
"""

from __future__ import annotations

import json
import os
import resource
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .media import flat_name


@dataclass
class Saved:
    """What a checkpoint holds: the steps trained, the plugin's tensors (state dicts), arrays and
    JSON-able values, and the suite's own values (the learning curve so far)."""
    steps: int
    tensors: dict[str, Any] = field(default_factory=dict)
    arrays: dict[str, np.ndarray] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)
    suite: dict[str, Any] = field(default_factory=dict)
    elapsed_s: float = 0.0  # wall time the cell had spent when this was saved, over all its tries
    cpu_s: float | None = None  # CPU time of the cell's processes then, over all its tries (`cpu_seconds`); None:
    # saved by a suite that did not count it, or a value that is no count of seconds


@dataclass(frozen=True)
class CheckpointSettings:
    """A sweep's choice: save each cell's training state under ``root`` every ``every_s`` seconds."""
    root: Path
    every_s: float

    def for_cell(self, key: str) -> Checkpoints:
        return Checkpoints(Path(self.root) / flat_name(key), self.every_s)


@dataclass
class Checkpoints:
    """One cell's checkpoint folder; a save is ``due`` once ``every_s`` seconds have passed since the
    last one (or since training started)."""
    folder: Path
    every_s: float
    suite: dict[str, Any] = field(default_factory=dict)  # the runner's live values, saved with each checkpoint
    elapsed_before: float = 0.0  # wall time of the cell's earlier tries, up to the checkpoint this one resumed
    cpu_before: float | None = 0.0  # their CPU time (None: unknown)
    _started: float = field(default_factory=time.monotonic)
    _cpu_started: float = field(default_factory=time.process_time)
    _last: float = field(default_factory=time.monotonic)

    def due(self) -> bool:
        return time.monotonic() - self._last >= self.every_s

    def save(self, steps: int, *, tensors: dict | None = None, arrays: dict | None = None,
             meta: dict | None = None) -> None:
        import torch

        target = self.folder / f"step-{int(steps)}-{time.time_ns()}"  # new, even when saving the same step again
        target.mkdir(parents=True)
        torch.save(tensors or {}, target / "tensors.pt")
        np.savez(target / "arrays.npz", **(arrays or {}))
        elapsed = self.elapsed_before + time.monotonic() - self._started
        (target / "state.json").write_text(json.dumps({"steps": int(steps), "meta": meta or {}, "suite": self.suite,
                                                       "elapsed_s": elapsed, "cpu_s": self._cpu()}))
        _fsync_dir(target)
        pointer = self.folder / "latest.tmp"
        pointer.write_text(target.name)
        os.replace(pointer, self.folder / "latest")
        for old in self.folder.glob("step-*"):
            if old != target:
                shutil.rmtree(old, ignore_errors=True)
        self._last = time.monotonic()

    def _cpu(self) -> float | None:
        """The cell's CPU time so far: earlier tries', this process's since this object was made, and what the
        evaluator's process reported of its own this try (``suite["evaluator_cpu_s"]``, at its last message;
        absent where the evaluator is this process)."""
        if self.cpu_before is None:
            return None
        evaluator = seconds(self.suite.get("evaluator_cpu_s", 0.0)) or 0.0
        return self.cpu_before + time.process_time() - self._cpu_started + evaluator

    def load(self) -> Saved | None:
        """The latest checkpoint, or None when there is none. A checkpoint that cannot be read raises
        `CheckpointError` (the caller starts afresh and says so)."""
        import torch

        try:
            latest = (self.folder / "latest").read_text().strip()
        except FileNotFoundError:
            return None
        where = self.folder / latest
        try:
            state = json.loads((where / "state.json").read_text())
            with np.load(where / "arrays.npz", allow_pickle=False) as npz:
                arrays = {name: npz[name] for name in npz.files}
            tensors = torch.load(where / "tensors.pt", weights_only=True)
            return Saved(int(state["steps"]), tensors, arrays, state["meta"], state["suite"], float(state["elapsed_s"]),
                         seconds(state.get("cpu_s")))
        except Exception as exc:  # truncated, hand-edited, from another version: never half-load it
            raise CheckpointError(f"checkpoint {where} cannot be read ({type(exc).__name__}: {exc})".splitlines()[0]) \
                from None

    def clear(self) -> None:
        shutil.rmtree(self.folder, ignore_errors=True)

    def empty(self) -> None:
        """Remove what the folder holds, not the folder: the sandboxed plugin process may write only beneath
        it (`benchsuite.sandbox`), so it could not make the folder again."""
        for entry in self.folder.glob("*"):
            shutil.rmtree(entry, ignore_errors=True) if entry.is_dir() else entry.unlink(missing_ok=True)


def seconds(value) -> float | None:
    """``value`` if it is a finite count of seconds (a checkpoint is the plugin's to write), else None."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and 0 <= value < float("inf")
    return float(value) if ok else None


def cpu_seconds() -> float:
    """CPU time (user and system) of this process and of the children it has reaped."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


class CheckpointError(Exception):
    """A checkpoint that exists but cannot be read."""


def _fsync_dir(folder: Path) -> None:
    """The folder's files on disk before ``latest`` points at it."""
    for path in folder.iterdir():
        with open(path, "rb") as f:
            os.fsync(f.fileno())
