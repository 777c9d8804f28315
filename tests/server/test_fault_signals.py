"""test_fault_signals: SIGHUP reopens the log file instead of stopping the
daemon (docs/daemon.md, "Faults: disk, signals, permissions").  With
--log-file, a rotation (rename, SIGHUP) sends the next lines to a new file
at the same path, 0640, the old file keeping what came before; without a
log file SIGHUP is logged and changes nothing.  Either way the daemon goes
on answering and stops cleanly on SIGTERM."""
import os
import signal
import time

from harness import Daemon, check, main


def text_of(path):
    with open(path, "rb") as f:
        return f.read().decode("utf-8", "replace")


def hup_and_live(d):
    d.proc.send_signal(signal.SIGHUP)
    time.sleep(0.3)  # a daemon that SIGHUP stopped has exited by now
    check(d.proc.poll() is None, "creepd exited on SIGHUP (status %s)\n%s" % (d.proc.returncode, d.log_text()))
    check(d.get("/v1/health", token=None)[0] == 200, "health after SIGHUP")


def rotation(binary):
    d = Daemon(binary, workers=1)
    log = d.data_dir + ".file.log"
    d.extra = ["--log-file", log]
    try:
        d.start()
        check("listening on" in text_of(log), "the daemon logs to --log-file")
        check(os.stat(log).st_mode & 0o027 == 0, "log file mode %o" % (os.stat(log).st_mode & 0o777))
        os.rename(log, log + ".1")
        hup_and_live(d)
        d.wait_until("the new log file", lambda: os.path.exists(log) and "reopened the log file" in text_of(log), 10)
        job = d.submit({"duration_s": 0, "n": 4})["id"]
        d.wait_state(job, "succeeded")
        d.wait_until("the job's lines in the new file", lambda: "job=%d" % job in text_of(log), 10)
        check("job=%d " % job not in text_of(log + ".1"), "the old file keeps only what came before")
        check(os.stat(log).st_mode & 0o027 == 0, "reopened log file mode %o" % (os.stat(log).st_mode & 0o777))
        check(d.stop() == 0, "clean exit\n" + text_of(log))
    finally:
        d.cleanup()
        for p in (log, log + ".1"):
            if os.path.exists(p):
                os.unlink(p)


def no_log_file(binary):
    d = Daemon(binary, workers=1)
    try:
        d.start()
        hup_and_live(d)
        d.wait_until("the SIGHUP note", lambda: "no log file to reopen" in d.log_text(), 10)
        check(d.stop() == 0, "clean exit\n" + d.log_text())
    finally:
        d.cleanup()


def test(binary, *_unused):
    rotation(binary)
    no_log_file(binary)


if __name__ == "__main__":
    main(test)
