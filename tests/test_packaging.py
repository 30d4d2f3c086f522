"""The paths outside authors take: a package from the README, the scaffold, a non-editable install."""

import os
import re
import subprocess
import sys

import pytest

from helpers import ROOT, run_cli

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("pip")]
PIP = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q"]


def _install(path, *extra):
    subprocess.run([*PIP, "install", "--no-deps", "--no-build-isolation", *extra, str(path)], check=True)


def _uninstall(name):
    subprocess.run([*PIP, "uninstall", "-y", name], check=False)


def _readme_file(name: str) -> str:
    text = (ROOT / "README.md").read_text()
    return re.search(rf"```\w+\n# {re.escape(name)}\n(.*?)```", text, re.S).group(1)


def test_the_readme_plugin_installs_and_evaluates_through_the_cli(tmp_path, store_path):
    package = tmp_path / "benchsuite-constant"
    package.mkdir()
    (package / "pyproject.toml").write_text(_readme_file("pyproject.toml"))
    (package / "benchsuite_constant.py").write_text(_readme_file("benchsuite_constant.py"))
    assert len(_readme_file("benchsuite_constant.py").strip().splitlines()) <= 12
    _install(package)
    try:
        listed = run_cli("plugins")
        assert "benchsuite-constant" in listed.stdout and "algorithms: constant" in listed.stdout
        result = run_cli("evaluate", "--plugin", "constant", "--task", "noisy-cartpole-v0", "--budget", "smoke",
                         "--store", str(store_path), cwd=tmp_path)
        assert result.returncode == 0, result.stderr
        shown = run_cli("runs", "show", "noisy-cartpole-v0/noisy/constant/smoke/seed0", "--store", str(store_path))
        assert '"algorithm_plugin": "benchsuite-constant==0.1.0"' in shown.stdout
    finally:
        _uninstall("benchsuite-constant")


def test_new_plugin_scaffold_installs_and_passes_its_own_test(tmp_path):
    assert run_cli("new-plugin", "my-algo", "--dir", str(tmp_path)).returncode == 0
    package = tmp_path / "benchsuite-my-algo"
    assert run_cli("new-plugin", "my-algo", "--dir", str(tmp_path)).returncode == 2  # exists: refuses
    _install(package)
    try:
        result = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:xdist", "-p", "no:cacheprovider",
                                 str(package)], capture_output=True, text=True, cwd=tmp_path)
        assert result.returncode == 0 and "1 passed" in result.stdout, result.stdout + result.stderr
    finally:
        _uninstall("benchsuite-my-algo")


def test_non_editable_install_lists_from_any_directory(tmp_path):
    target = tmp_path / "site"
    for path in (ROOT, *sorted((ROOT / "plugins").glob("*/"))):
        _install(path, "--target", str(target))
    code = ("import benchsuite, sys; assert benchsuite.__file__.startswith(sys.argv[1]), benchsuite.__file__; "
            "from benchsuite.cli import main; main(['list']); main(['show', 'noisy-cartpole-v0']); "
            "from benchsuite import plugins; from benchsuite.hyperparams import hyperparameters; "
            "print(hyperparameters(plugins.get_algorithm('sac'), 'noisy-cartpole-v0'))")
    result = subprocess.run([sys.executable, "-c", code, str(target)], capture_output=True, text=True,
                            cwd=tmp_path, env={**os.environ, "PYTHONPATH": str(target)})
    assert result.returncode == 0, result.stderr
    for expected in ("noisy-cartpole-v0", "pd-sac", "lqr", "net_arch", "## Protocols"):
        assert expected in result.stdout
