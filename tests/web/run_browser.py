"""run_browser: the browser test's driver.  Starts the production creepd on
a free loopback port (harness.Daemon) and runs Playwright (e2e.spec.js) in
Debian's headless Chromium against it; screenshots land in ARTIFACTS.

usage: run_browser.py CREEPD NODE_BIN ARTIFACTS
"""
import os
import shutil
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "server"))
from harness import Daemon, check, check_clean_stop, main  # noqa: E402


def run(binary, node_bin, artifacts):
    shutil.rmtree(artifacts, ignore_errors=True)
    os.makedirs(artifacts)
    # Keep-alive comments every second, so that the streams of pages the
    # test leaves are noticed closed quickly (the test counts them).
    conf = os.path.join(artifacts, "creepd.conf")
    with open(conf, "w") as f:
        f.write("event_keepalive_s = 1\n")
    d = Daemon(binary, workers=2, extra=["--config", conf])
    try:
        d.start()
        env = dict(os.environ,
                   CREEPD_URL="http://127.0.0.1:%d" % d.port,
                   CREEPD_TOKEN=d.token,
                   CREEPD_ARTIFACTS=artifacts,
                   CREEPD_EXAMPLES=os.path.join(here, "..", "..", "schemas", "examples"),
                   # The spec's require('@playwright/test') finds the CLI's own copy.
                   NODE_PATH=os.path.dirname(os.path.abspath(node_bin)),
                   PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD="1")
        out = subprocess.run([os.path.join(node_bin, "playwright"), "test",
                              "--config", os.path.join(here, "playwright.config.js")],
                             env=env, timeout=600)
        check(out.returncode == 0, "playwright test exited %d\n%s" % (out.returncode, d.log_text()[-5000:]))
        check_clean_stop(d)
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(run)
