"""What the suite does with a skipped test: it appends `python/<test>: <reason>` to the file
`$QUADGAIT_SKIP_LOG` (`./scripts/test` prints and counts that file's lines at the end), and under
`CI=true` it fails instead, since `.ci/run` installs everything these tests need (Pinocchio, Dask,
the quadgait binary's path)."""
import os

import pytest


def _on_ci():
    return os.environ.get("CI") in ("true", "1")


def _reason(report):
    longrepr = report.longrepr
    if isinstance(longrepr, tuple) and len(longrepr) == 3:
        return str(longrepr[2]).removeprefix("Skipped: ")
    return str(longrepr)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if not report.skipped:
        return
    reason = _reason(report)
    if _on_ci():
        report.outcome = "failed"
        report.longrepr = f"skipped on CI, where it must run (.ci/run installs its dependencies): {reason}"
        return
    log = os.environ.get("QUADGAIT_SKIP_LOG")
    if log:
        with open(log, "a", encoding="utf-8") as f:
            f.write(f"python/{item.nodeid}: {reason}\n")
