"""run_browser: the browser tests' driver.  Starts the production creepd on
a free loopback port (harness.Daemon) and runs one browser test against it;
screenshots land in ARTIFACTS.

  chromium   journey.js in Debian's headless Chromium (Playwright, e2e.spec.js)
  firefox    journey.js in Debian's headless Firefox ESR (Puppeteer, firefox.js)
  long-open  a page left open, compressed in time (Playwright, long_open.spec.js)

usage: run_browser.py CREEPD NODE_BIN ARTIFACTS chromium|firefox|long-open
"""
import os
import shutil
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "server"))
from harness import Daemon, check, check_clean_stop, main  # noqa: E402

# Keep-alive comments every second, so that the streams of pages the tests
# leave are noticed closed quickly (they count them); the long-open test
# also ends each stream after a second, so that the page reconnects often.
CONF = {"chromium": "event_keepalive_s = 1\n",
        "firefox": "event_keepalive_s = 1\n",
        "long-open": "event_keepalive_s = 1\nevent_stream_lifetime_s = 1\n"}


def command(which, node_bin):
    playwright = [os.path.join(node_bin, "playwright"), "test",
                  "--config", os.path.join(here, "playwright.config.js")]
    if which == "chromium":
        return playwright + ["e2e.spec.js"]
    if which == "long-open":
        return playwright + ["long_open.spec.js"]
    return ["node", os.path.join(here, "firefox.js")]


def run(binary, node_bin, artifacts, which):
    check(which in CONF, "unknown browser test %r" % which)
    shutil.rmtree(artifacts, ignore_errors=True)
    os.makedirs(artifacts)
    conf = os.path.join(artifacts, "creepd.conf")
    with open(conf, "w") as f:
        f.write(CONF[which])
    d = Daemon(binary, workers=2, extra=["--config", conf])
    try:
        d.start()
        env = dict(os.environ,
                   CREEPD_URL="http://127.0.0.1:%d" % d.port,
                   CREEPD_TOKEN=d.token,
                   CREEPD_PID=str(d.proc.pid),
                   CREEPD_ARTIFACTS=artifacts,
                   CREEPD_EXAMPLES=os.path.join(here, "..", "..", "schemas", "examples"),
                   # require('@playwright/test') and require('puppeteer-core')
                   # find the installed copies.
                   NODE_PATH=os.path.dirname(os.path.abspath(node_bin)),
                   PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD="1",
                   PUPPETEER_SKIP_DOWNLOAD="1")
        out = subprocess.run(command(which, node_bin), env=env, timeout=600)
        check(out.returncode == 0, "%s browser test exited %d\n%s" % (which, out.returncode, d.log_text()[-5000:]))
        check_clean_stop(d)
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(run)
