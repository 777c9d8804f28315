"""test_tls: HTTPS with --tls-cert/--tls-key and the refusal of plain HTTP
on a non-loopback address (docs/daemon.md, "TLS").

* a self-signed certificate (openssl): Python's client, curl --cacert and
  creepctl ($CREEPD_CACERT) talk to the daemon over HTTPS; curl without
  the certificate refuses the server, plain HTTP to the port gets no answer;
* --listen 0.0.0.0 without TLS: the daemon refuses to start, naming
  --insecure-http; with --insecure-http it starts and warns;
* --tls-cert without --tls-key: refused.

Usage: test_tls.py CREEPD_SELFTEST_BINARY CREEPCTL_BINARY
"""
import http.client
import os
import shutil
import ssl
import subprocess
import tempfile

from harness import check, main, with_daemon


def make_cert(tmp):
    cert, key = os.path.join(tmp, "cert.pem"), os.path.join(tmp, "key.pem")
    out = subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout", key,
                          "-out", cert, "-days", "2", "-subj", "/CN=localhost",
                          "-addext", "subjectAltName=IP:127.0.0.1,DNS:localhost"],
                         capture_output=True, text=True, timeout=60)
    check(out.returncode == 0, "openssl: " + out.stderr)
    return cert, key


def over_https(d, cert, ctl):
    job = d.submit({"duration_s": 0.01})
    d.wait_state(job["id"], "succeeded")
    url = "https://127.0.0.1:%d/v1/jobs/%d" % (d.port, job["id"])
    auth = "Authorization: Bearer " + d.token
    out = subprocess.run(["curl", "-sS", "--cacert", cert, "-H", auth, "-o", "/dev/null",
                          "-w", "%{http_code}", url], capture_output=True, text=True, timeout=30)
    check(out.stdout == "200", "curl --cacert -> %r %s" % (out.stdout, out.stderr))
    out = subprocess.run(["curl", "-sS", "-H", auth, url], capture_output=True, text=True, timeout=30)
    check(out.returncode == 60, "curl without the certificate -> %d %s" % (out.returncode, out.stderr))
    plain = http.client.HTTPConnection("127.0.0.1", d.port, timeout=10)
    try:
        plain.request("GET", "/v1/health")
        status = plain.getresponse().status
    except (OSError, http.client.HTTPException):
        status = None
    finally:
        plain.close()
    check(status is None, "plain HTTP on the TLS port answered %r" % status)
    env = dict(os.environ, CREEPD_URL="https://127.0.0.1:%d" % d.port, CREEPD_TOKEN=d.token,
               CREEPD_CACERT=cert)
    out = subprocess.run([ctl, "status", str(job["id"])], capture_output=True, text=True, env=env,
                         timeout=30)
    check(out.returncode == 0 and "succeeded" in out.stdout, "creepctl over https: %s %s"
          % (out.stdout, out.stderr))
    del env["CREEPD_CACERT"]
    out = subprocess.run([ctl, "status", str(job["id"])], capture_output=True, text=True, env=env,
                         timeout=30)
    check(out.returncode != 0, "creepctl trusted a self-signed server")
    check("listening on https://" in d.log_text(), "the log says https")


def refused(binary, *flags):
    tmp = tempfile.mkdtemp(prefix="creepd-tls-")
    try:
        out = subprocess.run([binary, "serve", "--port", "0", "--data-dir", tmp] + list(flags),
                             capture_output=True, text=True, timeout=30)
        return out.returncode, out.stderr
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def test(binary, ctl=None, *_unused):
    tmp = tempfile.mkdtemp(prefix="creepd-cert-")
    try:
        cert, key = make_cert(tmp)
        context = ssl.create_default_context(cafile=cert)
        with_daemon(binary, lambda d: over_https(d, cert, ctl), workers=1,
                    extra=["--tls-cert", cert, "--tls-key", key], ssl_context=context)
        rc, err = refused(binary, "--listen", "0.0.0.0")
        check(rc != 0 and "--insecure-http" in err, "plain HTTP on 0.0.0.0 -> %d %s" % (rc, err))
        rc, err = refused(binary, "--tls-cert", cert)
        check(rc != 0 and "go together" in err, "a cert without a key -> %d %s" % (rc, err))
        with_daemon(binary, lambda d: check("--insecure-http" in d.log_text(), "no warning"),
                    workers=1, extra=["--listen", "0.0.0.0", "--insecure-http"])
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main(test)
