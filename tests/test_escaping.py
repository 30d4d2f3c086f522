"""Every string a plugin, a record or a user controls is escaped where it lands: spreadsheets, terminals,
matplotlib text (and names are plain from registration on: `specs.check_names`)."""

import pytest

from benchsuite.leaderboard.plots import _figure, _svg
from benchsuite.leaderboard.tables import csv_text
from benchsuite.reporting import escape, printable
from benchsuite.specs import check_names


@pytest.mark.parametrize("text", ["=1+1", " =1+1", "\n=cmd|' /C calc'!A0", "\t@SUM(A1)", "\uff1d1+1", "\uff20x",
                                  "+1", "-1+2", "\r=x"])
def test_a_spreadsheet_formula_in_any_disguise_is_quoted(text):
    assert csv_text(text) == "'" + text


@pytest.mark.parametrize("text", ["ppo", "ppo (zoo)", "cheetah-v0", "a=b"])
def test_plain_text_stays_as_it_is(text):
    assert csv_text(text) == text


def test_terminal_control_characters_are_shown_not_acted_on():
    hostile = "a\x1b[2Jb\x1b]0;owned\x07c\x9b31md\x00e"
    assert printable(hostile) == "a\\x1b[2Jb\\x1b]0;owned\\x07c\\x9b31md\\x00e"
    assert "\x1b" not in escape(hostile) and escape("[/x] [bold]") == "\\[/x] \\[bold]"
    assert printable("line one\n\tline two") == "line one\n\tline two"


def test_mathtext_in_a_name_is_drawn_as_text():
    figure, axes = _figure(1, 1, 3, 2, title=r"$\macro$ protocol")
    axes[0][0].set_xlabel(r"$\frac{a}{$")
    assert r"$\macro$ protocol" in _svg(figure)


@pytest.mark.parametrize("name", ["../x", ".hidden", "-flag", "a/b", "a b", "<script>", "x" * 101, "", "name\n"])
def test_names_that_are_not_plain_are_refused_at_registration(name):
    with pytest.raises(Exception, match="is not a plain name"):
        check_names("task 'toy-v0'", "protocol", [name])
