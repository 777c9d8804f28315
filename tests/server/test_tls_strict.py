"""test_tls_strict: the strict HTTP layer over TLS, which creepd's gate
terminates itself (server/http_tls.c; docs/daemon.md, "TLS" and "Limits
of the HTTP layer").  Requests written by hand on a raw TLS socket:

* every malformed or ambiguous head of test_http_strict (Content-Length
  with Transfer-Encoding, duplicate Content-Lengths, a space before the
  colon, a bare LF, ...) is answered with its status and the JSON error
  object over TLS, and a request pipelined behind it is never served;
* each broken chunk syntax of test_http_strict_chunked is answered 400
  naming the rule; an oversized body 413, declared or chunked;
* a body of a declared length and a chunked one submit jobs; a packing
  upload (Content-Length and chunked) is stored; the page's own https
  origin may submit, its http twin may not;
* a stored result of about 12 MB comes back over TLS with the SHA-256 of
  the stored bytes, job_id spliced in (the throughput of that download is
  printed, not asserted);
* an event stream over TLS (relayed like every TLS request) stays open
  between keepalives that come less often than connection_timeout_s, as
  on plain HTTP: the relay's idle limit applies only while it waits for
  the client.

Usage: test_tls_strict.py CREEPD_SELFTEST_BINARY
"""
import hashlib
import json
import os
import socket
import ssl
import time

from harness import check, main
from rawhttp import error_of, parse, tls_connect, tls_read_all, with_tls_daemon
from sweep_util import lattice_lammps_data
from test_http_result_stream import big_result, store_result
from test_http_strict import HEALTH, answers, heads
from test_http_strict_chunked import BROKEN, SPEC, chunked_head, chunks_of

IDLE_S, KEEPALIVE_S = 2, 3.0


def tls_exchange(d, context, raw, timeout=20.0):
    """raw written on a new TLS connection; (status, headers, body, all
    received) once the server ends it."""
    s = tls_connect(d.port, context, timeout=timeout)
    try:
        try:
            s.sendall(raw)
        except (OSError, ssl.SSLError):
            pass  # refused before all was sent: the answer is still there to read
        data = tls_read_all(s, timeout)
    finally:
        s.close()
    status, headers, body = parse(data)
    return status, headers, body, data


def framing(d, context, auth):
    for what, head, status, code in heads(auth):
        got, headers, body, data = tls_exchange(d, context, head + HEALTH)
        err = error_of(got, headers, body)
        check(got == status and err and err["code"] == code,
              "over TLS, %s -> %d %r, want %d %s" % (what, got, data[:300], status, code))
        check(answers(data) == 1, "over TLS, %s: the pipelined request was served: %r" % (what, data[:600]))
    got, headers, _, data = tls_exchange(d, context, HEALTH + HEALTH)
    check(got == 200 and headers.get("connection") == "close" and answers(data) == 1,
          "health twice on one TLS connection -> %r" % data[:400])


def chunks_and_limits(d, context, auth):
    for what, body, words in BROKEN:
        got, headers, answer, data = tls_exchange(d, context, chunked_head(auth) + body + HEALTH)
        err = error_of(got, headers, answer)
        check(got == 400 and err and err["code"] == "malformed_request" and words in err["message"],
              "over TLS, %s -> %d %r, want 400 naming %r" % (what, got, data[:300], words))
        check(answers(data) == 1, "over TLS, %s: the pipelined request was served" % what)
    limit = 4 << 20  # max_body_bytes's default
    declared = (b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\n" + auth + b"Content-Type: application/json\r\n"
                b"Content-Length: %d\r\n\r\n" % (limit + 1))
    chunked = chunked_head(auth) + b"%x\r\n" % (limit + 1) + b"x" * 1000
    for what, raw in (("a declared", declared), ("a chunked", chunked)):
        got, headers, answer, data = tls_exchange(d, context, raw)
        err = error_of(got, headers, answer)
        check(got == 413 and err and err["code"] == "payload_too_large" and "%d bytes" % limit in err["message"],
              "over TLS, %s body over the limit -> %d %r" % (what, got, data[:300]))
    check(d.sql("SELECT count(*) FROM jobs")[0][0] == 0, "no job from a refused request over TLS")


def post(auth, path, ctype, body, extra=b""):
    return (b"POST " + path + b" HTTP/1.1\r\nHost: 127.0.0.1\r\n" + auth + b"Content-Type: " + ctype +
            b"\r\nContent-Length: %d\r\n" % len(body) + extra + b"\r\n" + body)


def good(d, context, auth):
    for what, raw in (("with a Content-Length", post(auth, b"/v1/jobs", b"application/json", SPEC)),
                      ("chunked", chunked_head(auth) + chunks_of(SPEC, 9))):
        got, _, answer, data = tls_exchange(d, context, raw)
        check(got == 201, "over TLS, a submission %s -> %d %r" % (what, got, data[:300]))
        job = json.loads(answer)
        check(d.wait_state(job["id"], ("succeeded", "failed"))["state"] == "succeeded",
              "the job submitted over TLS %s ran" % what)
    text, grains = lattice_lammps_data()
    for what, raw in (("with a Content-Length", post(auth, b"/v1/packings", b"text/plain", text.encode())),
                      ("chunked", chunked_head(auth, b"/v1/packings", b"text/plain") +
                       chunks_of(text.encode(), 1000))):
        got, _, answer, data = tls_exchange(d, context, raw, timeout=60)
        check(got == 201 and json.loads(answer)["grains"] == len(grains),
              "over TLS, a packing upload %s -> %d %r" % (what, got, data[:300]))
    own = b"https://127.0.0.1:%d" % d.port
    host = b"127.0.0.1:%d" % d.port
    for origin, want in ((own, 201), (b"http://" + host, 403)):
        raw = post(auth, b"/v1/jobs", b"application/json", SPEC, b"Origin: " + origin + b"\r\n")
        raw = raw.replace(b"Host: 127.0.0.1\r\n", b"Host: " + host + b"\r\n")
        got, _, _, data = tls_exchange(d, context, raw)
        check(got == want, "over TLS, Origin %s -> %d %r, want %d" % (origin.decode(), got, data[:300], want))


def download(d, context, auth):
    job = d.submit({"duration_s": 0})
    d.wait_state(job["id"], ("succeeded",))
    stored = os.path.join(d.data_dir, d.sql("SELECT result_dir FROM jobs WHERE id = ?", (job["id"],))[0][0],
                          "result.json")
    _, text = big_result()
    store_result(stored, text)
    want = text[:-2] + b',"job_id":%d}\n' % job["id"]
    raw = b"GET /v1/jobs/%d/result HTTP/1.1\r\nHost: x\r\n%s\r\n" % (job["id"], auth)
    t0 = time.monotonic()
    got, _, body, _ = tls_exchange(d, context, raw, timeout=120)
    took = time.monotonic() - t0
    check(got == 200 and hashlib.sha256(body).hexdigest() == hashlib.sha256(want).hexdigest(),
          "a %d-byte result over TLS -> %d, %d bytes, SHA-256 %s" % (len(want), got, len(body),
                                                                      hashlib.sha256(body).hexdigest()))
    print("a %.1f MB result over TLS in %.2f s: %.0f MB/s" % (len(want) / 1e6, took, len(want) / 1e6 / took))


def event_stream(d, context):
    s = tls_connect(d.port, context, timeout=10)
    try:
        s.sendall(b"GET /v1/events HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer %s\r\n\r\n" % d.token.encode())
        got = bytearray()
        until = time.monotonic() + 3 * KEEPALIVE_S
        s.settimeout(1.0)
        while time.monotonic() < until:
            try:
                part = s.recv(4096)
            except socket.timeout:
                continue
            except (OSError, ssl.SSLError):
                break
            if not part:
                break
            got += part
        open_still = time.monotonic() >= until
    finally:
        s.close()
    status, headers, _ = parse(bytes(got))
    keepalives = got.count(b"\n:")
    check(status == 200 and open_still and keepalives >= 2,
          "an event stream over TLS with keepalives every %.0f s, connection_timeout_s %d: open %s "
          "after %.0f s, %d keepalives, %r"
          % (KEEPALIVE_S, IDLE_S, open_still, 3 * KEEPALIVE_S, keepalives, bytes(got[-200:])))


def test(binary, *_unused):
    def body(d, context):
        auth = ("Authorization: Bearer %s\r\n" % d.token).encode()
        framing(d, context, auth)
        chunks_and_limits(d, context, auth)
        good(d, context, auth)
        download(d, context, auth)
        event_stream(d, context)
    with_tls_daemon(binary, {"connection_timeout_s": IDLE_S, "event_keepalive_s": KEEPALIVE_S}, body)


if __name__ == "__main__":
    main(test)
