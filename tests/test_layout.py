"""The layout shows the architecture: each module of the core and of the built-in plugins names its one
job in the first line of its docstring."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("benchsuite", "tasks", "baselines", "plugins")
MAX_LINE = 115


def modules() -> list[Path]:
    found = []
    for folder in FOLDERS:
        found += [p for p in sorted((ROOT / folder).rglob("*.py"))
                  if not {"build", "tests", "versions"} & set(p.relative_to(ROOT).parts)]
    return found


def first_line(path: Path) -> str | None:
    doc = ast.get_docstring(ast.parse(path.read_text(encoding="utf-8")))
    return doc.splitlines()[0] if doc else None


@pytest.mark.parametrize("path", modules(), ids=lambda p: str(p.relative_to(ROOT)))
def test_a_module_names_its_job_in_one_line(path):
    line = first_line(path)
    assert line, f"{path.relative_to(ROOT)} has no module docstring"
    assert len(line) <= MAX_LINE and line.rstrip().endswith((".", ":")), (
        f"{path.relative_to(ROOT)}: the docstring's first line must be one whole sentence of at most "
        f"{MAX_LINE} characters (a summary, then a blank line); it is {line!r}")


def test_no_two_modules_say_the_same_job():
    lines = [first_line(p) for p in modules()]
    assert len(modules()) > 60 and len(set(lines)) == len(lines)
