"""Suite-wide hooks. With BENCHSUITE_NO_SKIP=1 (`.ci/run` sets it) a skipped test or module fails
instead, so CI cannot pass without the PostgreSQL server and Ray that some tests need."""

import os

import pytest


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
