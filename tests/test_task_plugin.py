"""A third party's task: `new-plugin --task` scaffolds the README's worked example (a randomized Pendulum), which
passes its own test, and the built-in ppo and random evaluate it through the CLI. The package is made importable
as an installed one would be, without pip: its folder on PYTHONPATH beside a dist-info of its entry points."""

import math
import os
import re
import subprocess
import sys
import tomllib

import pytest
from helpers import ROOT, plugin_distribution, run_cli

from benchsuite.store import Store

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def pendulum(tmp_path_factory):
    """(the scaffolded package's folder, the environment that finds it as an installed plugin)."""
    parent = tmp_path_factory.mktemp("scaffold")
    assert run_cli("new-plugin", "--task", "my-pendulum", "--dir", str(parent)).returncode == 0
    root = parent / "benchsuite-my-pendulum"
    project = tomllib.loads((root / "pyproject.toml").read_text())["project"]
    plugin_distribution(root, project["name"], project["entry-points"]["benchsuite"], {})
    return root, {"PYTHONPATH": os.pathsep.join(filter(None, [str(root), os.environ.get("PYTHONPATH")]))}


def test_the_scaffold_is_the_readmes_worked_example(pendulum):
    root, _ = pendulum
    scaffolded = "\n".join(path.read_text() for path in root.rglob("*.py"))
    (section,) = re.findall(r"## Writing a task plugin\n(.*?)\n## ", (ROOT / "README.md").read_text(), re.S)
    code = [line.strip() for block in re.findall(r"```python\n(.*?)```", section, re.S) for line in block.splitlines()]
    assert len(code) > 20
    for line in code:
        assert line.startswith("#") or line in scaffolded, line


def test_the_scaffolded_task_passes_its_own_test(pendulum):
    root, env = pendulum
    result = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:xdist", "-p", "no:cacheprovider",
                             str(root)], capture_output=True, text=True, cwd=root, env={**os.environ, **env})
    assert result.returncode == 0 and "2 passed" in result.stdout, result.stdout + result.stderr


def test_ppo_and_random_evaluate_it_through_the_cli(pendulum, tmp_path):
    _, env = pendulum
    listed = run_cli("plugins", env=env)
    assert re.search(r"my-pendulum .*tasks: my-pendulum-v0 .*loaded", listed.stdout), listed.stdout
    store = tmp_path / "store.sqlite"
    result = run_cli("evaluate", "--task", "my-pendulum-v0", "--plugin", "ppo,random", "--budget", "smoke",
                     "--store", str(store), env=env, cwd=tmp_path)
    assert result.returncode == 0, result.stderr[-2000:]
    records = {r["algorithm"]: r for r in Store(store).runs()}
    assert sorted(records) == ["ppo", "random"]
    for record in records.values():
        assert record["status"] == "ok" and record["protocol"] == "held-out", record.get("error")
        assert record["metrics"] and all(math.isfinite(v) for v in record["metrics"].values())
