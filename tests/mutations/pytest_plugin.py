"""pytest plugin of the mutation run (tests/mutations/run.py, `-p pytest_plugin`): applies the
run-time mutation $MORPHO_MUTATION to the morpho_core the tests import (hooks.py), and writes
every test's outcome to $MORPHO_MUTATION_REPORT (JSON {nodeid: passed|failed|error|skipped|
xfailed|xpassed})."""
import json
import os
import pathlib
import sys

import hooks

_outcomes = {}


def pytest_configure(config):
    if os.environ.get(hooks.ENVIRONMENT):
        build = pathlib.Path(os.environ.get("MORPHO_BUILD_DIR", pathlib.Path.cwd() / "build"))
        sys.path.insert(0, str(build / "python"))
        import morpho_core
        hooks.apply(morpho_core)


def pytest_runtest_logreport(report):
    if report.when == "call" or report.outcome != "passed":
        if hasattr(report, "wasxfail"):
            outcome = "xpassed" if report.outcome == "passed" else "xfailed"
        elif report.outcome == "failed":
            outcome = "failed" if report.when == "call" else "error"
        else:
            outcome = report.outcome
        if _outcomes.get(report.nodeid) not in ("failed", "error"):
            _outcomes[report.nodeid] = outcome


def pytest_sessionfinish(session, exitstatus):
    path = os.environ.get("MORPHO_MUTATION_REPORT")
    if path:
        pathlib.Path(path).write_text(json.dumps(_outcomes, indent=1, sort_keys=True))
