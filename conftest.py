"""Suite-wide hooks. With BENCHSUITE_NO_SKIP=1 (`.ci/run` sets it) a skipped test or module fails
instead, so CI cannot pass without the PostgreSQL server and Ray that some tests need."""

import os

import pytest

for _variable in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
    os.environ.setdefault(_variable, "1")  # one thread, as in every cell: a process whose torch ran a thread pool
    # cannot fork safely (OpenMP's pool does not survive a fork), and tests fork plugin processes from theirs


def _fail_if_skipped(report) -> None:
    if os.environ.get("BENCHSUITE_NO_SKIP") == "1" and report.skipped and not hasattr(report, "wasxfail"):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else report.longrepr
        report.outcome, report.longrepr = "failed", f"skipped, which BENCHSUITE_NO_SKIP=1 forbids: {reason}"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    _fail_if_skipped((yield).get_result())


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    _fail_if_skipped((yield).get_result())
