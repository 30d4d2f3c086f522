"""Outputs are whole: the leaderboard is the old one or the new one after a kill, whatever moment it
strikes; a full disk is one line and exit 2, and leaves neither half-written files nor temp files."""

import errno
import os
from pathlib import Path

import pytest

from benchsuite import cli, leaderboard
from benchsuite.leaderboard import JOURNAL, STAGING

OLD = {"README.md": "old readme\n", "plots/a.svg": "<svg>old a</svg>\n", "plots/b.svg": "<svg>old b</svg>\n"}
NEW = {"README.md": "new readme\n", "plots/a.svg": "<svg>new a</svg>\n", "plots/b.svg": "<svg>new b</svg>\n"}


class Killed(BaseException):
    """Stands for the SIGKILL: nothing after it runs (not even an except Exception)."""


def _contents(out: Path) -> dict[str, str]:
    return {str(p.relative_to(out)): p.read_text() for p in sorted(out.rglob("*")) if p.is_file()}


def _kill_after(monkeypatch, target, calls: int):
    real, count = getattr(*target), [0]

    def dying(*args, **kwargs):
        count[0] += 1
        if count[0] > calls:
            raise Killed
        return real(*args, **kwargs)

    monkeypatch.setattr(*target, dying)


@pytest.mark.parametrize("where, calls", [((Path, "write_text"), 1), ((Path, "write_text"), 2), ((os, "replace"), 0),
                                          ((os, "replace"), 1), ((os, "replace"), 2), ((os, "replace"), 3)])
def test_a_kill_at_any_moment_leaves_the_old_leaderboard_or_the_new_one(tmp_path, monkeypatch, where, calls):
    leaderboard.write(OLD, tmp_path)
    _kill_after(monkeypatch, where, calls)
    with pytest.raises(Killed):
        leaderboard.write(NEW, tmp_path)
    monkeypatch.undo()
    leaderboard.recover(tmp_path)  # what the next `benchsuite leaderboard` does first
    assert _contents(tmp_path) in (OLD, NEW)


def test_a_full_disk_while_writing_the_leaderboard_is_one_line_and_keeps_the_old_output(tmp_path, monkeypatch, capsys):
    out, results = tmp_path / "board", tmp_path / "results"
    results.mkdir()
    command = ["leaderboard", "--results", str(results), "--out", str(out)]
    assert cli.main(command) == 0
    before = _contents(out)

    def full(self, *args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Path, "write_text", full)
    capsys.readouterr()
    assert cli.main(command) == 2
    error = capsys.readouterr().err.strip()
    assert len(error.splitlines()) == 1 and "no space left on device" in error
    monkeypatch.undo()
    assert _contents(out) == before and not (out / STAGING).exists() and not (out / JOURNAL).exists()


def test_a_full_disk_during_export_leaves_no_temp_file(tmp_path, monkeypatch, capsys):
    from benchsuite import planning
    from benchsuite.cell import run_cell
    from benchsuite.store import Store

    store = Store(tmp_path / "s.sqlite")
    store.put(run_cell(planning.Cell("noisy-cartpole-v0", "noisy", "lqr", "smoke", 0)))
    real = Path.write_text

    def full(self, text, *args, **kwargs):
        real(self, text[: len(text) // 2])  # half of it reached the disk
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(Path, "write_text", full)
    out = tmp_path / "results"
    assert cli.main(["export", "--store", str(store.location), "--out", str(out)]) == 2
    monkeypatch.undo()
    assert list(out.iterdir()) == []  # neither a half file nor its temp
