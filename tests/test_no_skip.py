"""The root conftest's CI guard: with BENCHSUITE_NO_SKIP=1 a skip (in a test or at import) fails."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SKIPPING = {"test_skip_in_test.py": "import pytest\ndef test_it():\n    pytest.skip('no server')\n",
            "test_skip_at_import.py": "import pytest\npytest.importorskip('no_such_module_here')\n"
                                      "def test_it():\n    pass\n"}


@pytest.mark.parametrize("name", sorted(SKIPPING))
@pytest.mark.parametrize("no_skip", ["", "1"])
def test_a_skip_fails_only_when_no_skip_is_set(tmp_path, name, no_skip):
    (tmp_path / "conftest.py").write_text((ROOT / "conftest.py").read_text())
    (tmp_path / name).write_text(SKIPPING[name])
    env = {**os.environ, "BENCHSUITE_NO_SKIP": no_skip}
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "no:xdist", name],
                          cwd=tmp_path, env=env, capture_output=True, text=True)
    if no_skip:
        assert done.returncode != 0 and "BENCHSUITE_NO_SKIP=1 forbids" in done.stdout, done.stdout
    else:
        assert done.returncode in (0, 5) and "1 skipped" in done.stdout, done.stdout  # 5: a module skipped whole
