"""Fixtures of the Python client's tests: a real creepd (tests/server's
harness: a free loopback port, a temporary data directory, the admin's
token) and one finished job of each kind, shared by the session.

ctest passes CREEPD_BINARY (the daemon) and CREEPD_REPO (the checkout, for
the harness, the example specs and the small sweep of tests/server).
"""
import json
import os
import sys

import pytest

REPO = os.environ["CREEPD_REPO"]
sys.path.insert(0, os.path.join(REPO, "tests", "server"))
sys.path.insert(0, os.path.join(REPO, "client", "python"))

from harness import Daemon  # noqa: E402
from sweep_util import sweep_spec  # noqa: E402

import creepd  # noqa: E402


def example(name):
    with open(os.path.join(REPO, "schemas", "examples", name)) as f:
        return json.load(f)


@pytest.fixture(scope="session")
def daemon():
    d = Daemon(os.environ["CREEPD_BINARY"])
    d.start()
    yield d
    d.cleanup()


@pytest.fixture()
def client(daemon):
    return creepd.Client("http://127.0.0.1:%d" % daemon.port, token=daemon.token)


@pytest.fixture(scope="session")
def jobs(daemon):
    """Finished jobs by kind: landscape (ocr-fig5), flux_fit, dem_sweep."""
    c = creepd.Client("http://127.0.0.1:%d" % daemon.port, token=daemon.token)
    specs = {"landscape": example("landscape-ocr-fig5.json"),
             "flux_fit": example("flux_fit-synthetic.json"),
             "dem_sweep": sweep_spec("python-client")}
    return {kind: c.submit(spec, wait=True, progress=False, timeout=120)
            for kind, spec in specs.items()}
