"""test_http_strict: the request framing creepd accepts (docs/daemon.md,
"Limits of the HTTP layer").  Each malformed or ambiguous head is refused
with 400 (505, 431) and the JSON error object, and the connection is closed:
a request pipelined behind it is never served.  A 100 MB chunked body gets
413, not a reset.  State-changing requests from a foreign web Origin get 403
(the text/plain packing upload too), unless the origin is allowed.  Packing
uploads beyond max_concurrent_uploads get 503."""
import re

from harness import check, main
from rawhttp import connect, error_of, exchange, with_daemon

HEALTH = b"GET /v1/health HTTP/1.1\r\nHost: x\r\n\r\n"


def answers(data):
    """How many answers (status lines) data holds."""
    return len(re.findall(rb"(?:^|\n)HTTP/1\.[01] \d{3} ", data))

# (what, head, status, code); each head is followed by a pipelined health check.
def heads(auth):
    post = b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\n" + auth + b"Content-Type: application/json\r\n"
    return [
        ("Content-Length with Transfer-Encoding",
         post + b"Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n", 400, "malformed_request"),
        ("two different Content-Lengths",
         post + b"Content-Length: 2\r\nContent-Length: 40\r\n\r\n{}", 400, "malformed_request"),
        ("two equal Content-Lengths",
         post + b"Content-Length: 2\r\nContent-Length: 2\r\n\r\n{}", 400, "malformed_request"),
        ("a list as Content-Length", post + b"Content-Length: 2, 2\r\n\r\n{}", 400, "malformed_request"),
        ("a space before the colon", b"GET /v1/health HTTP/1.1\r\nHost : x\r\n\r\n", 400, "malformed_request"),
        ("a space in a header name", b"GET /v1/health HTTP/1.1\r\nHost: x\r\nX A: 1\r\n\r\n", 400, "malformed_request"),
        ("a folded header line", b"GET /v1/health HTTP/1.1\r\nHost: x\r\nX-A: 1\r\n 2\r\n\r\n", 400, "malformed_request"),
        ("a bare LF", b"GET /v1/health HTTP/1.1\nHost: x\r\n\r\n", 400, "malformed_request"),
        ("no Host in HTTP/1.1", b"GET /v1/health HTTP/1.1\r\n\r\n", 400, "malformed_request"),
        ("two Hosts", b"GET /v1/health HTTP/1.1\r\nHost: x\r\nHost: y\r\n\r\n", 400, "malformed_request"),
        ("a gzip Transfer-Encoding", post + b"Transfer-Encoding: gzip\r\n\r\n", 400, "malformed_request"),
        ("no request line", b"GARBAGE\r\n\r\n", 400, "malformed_request"),
        ("HTTP/2.0", b"GET /v1/health HTTP/2.0\r\nHost: x\r\n\r\n", 505, "http_version_not_supported"),
        ("a 64 KiB header", b"GET /v1/health HTTP/1.1\r\nHost: x\r\nX-A: " + b"a" * 65536 + b"\r\n\r\n",
         431, "headers_too_large"),
    ]


def framing(d, auth):
    for what, head, status, code in heads(auth):
        got, headers, body, data = exchange(d.port, head + HEALTH)
        err = error_of(got, headers, body)
        check(got == status and err and err["code"] == code,
              "%s -> %d %r, want %d %s" % (what, got, data[:300], status, code))
        check(headers.get("connection") == "close", "%s: Connection %r" % (what, headers.get("connection")))
        check(answers(data) == 1, "%s: the pipelined request was served: %r" % (what, data[:600]))
    # A good request is answered, then the connection closes: one request each.
    got, headers, body, data = exchange(d.port, HEALTH + HEALTH)
    check(got == 200 and headers.get("connection") == "close" and answers(data) == 1,
          "health twice on one connection -> %r" % data[:400])


def chunked_100mb(d, auth):
    head = (b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\n" + auth +
            b"Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n")
    mib = b"x" * (1 << 20)
    chunks = [b"100000\r\n" + mib + b"\r\n"] * 100 + [b"0\r\n\r\n"]
    got, headers, body, data = exchange(d.port, head, chunks, timeout=60)
    err = error_of(got, headers, body)
    check(got == 413 and err and err["code"] == "payload_too_large", "100 MB chunked -> %d %r" % (got, data[:300]))


def origins(d, auth, allowed):
    spec = b'{"kind": "selftest", "params": {"duration_s": 0}}'
    def post(origin, path=b"/v1/jobs", ctype=b"application/json", body=spec, host=b"x"):
        head = (b"POST " + path + b" HTTP/1.1\r\nHost: " + host + b"\r\n" + auth + b"Origin: " + origin + b"\r\n"
                b"Content-Type: " + ctype + b"\r\nContent-Length: %d\r\n\r\n" % len(body))
        got, headers, body_, _ = exchange(d.port, head + body)
        return got, error_of(got, headers, body_)
    for origin in (b"http://evil.example", b"null", b"http://127.0.0.1.evil.example"):
        got, err = post(origin)
        check(got == 403 and err["code"] == "forbidden_origin" and "allowed_origins" in err["message"],
              "POST from %r -> %d %r" % (origin, got, err))
    got, err = post(b"http://evil.example", b"/v1/packings", b"text/plain", b"LAMMPS data\n\n1 atoms\n")
    check(got == 403 and err["code"] == "forbidden_origin", "text/plain upload from a foreign origin -> %d" % got)
    got, err = post(allowed)
    check(got == 201, "POST from the allowed %r -> %d %r" % (allowed, got, err))
    # The daemon's own web page, loaded from its address: Origin is the
    # scheme and Host of the request.  The same agreement under a name is
    # refused (a DNS-rebinding page), and so is another port.
    own = b"127.0.0.1:%d" % d.port
    got, err = post(b"http://" + own, host=own)
    check(got == 201, "POST from the daemon's own page %r -> %d %r" % (own, got, err))
    for origin, host in ((b"http://evil.example:%d" % d.port, b"evil.example:%d" % d.port),
                         (b"http://127.0.0.1:1", own), (b"https://" + own, own)):
        got, err = post(origin, host=host)
        check(got == 403 and err["code"] == "forbidden_origin",
              "POST from %r with Host %r -> %d %r" % (origin, host, got, err))
    status, _, _ = d.request("GET", "/v1/jobs", headers={"Origin": "http://evil.example"})
    check(status == 200, "a read from a foreign origin -> %d" % status)


def upload_slots(d, auth):
    """max_concurrent_uploads = 1: a second upload while one is being
    received is read, dropped and answered 503; the slot frees when the
    first connection goes."""
    head = (b"POST /v1/packings HTTP/1.1\r\nHost: x\r\n" + auth +
            b"Content-Type: text/plain\r\nContent-Length: %d\r\n\r\n")
    body = b"LAMMPS data\n\n1 atoms\n"

    def second():
        got, headers, body_, _ = exchange(d.port, head % len(body) + body)
        return got, headers, error_of(got, headers, body_)
    # The two heads reach libmicrohttpd's threads in either order; when the
    # second's comes first it takes the slot (422) and the pair is retried.
    for _ in range(20):
        first = connect(d.port)
        first.sendall(head % 1000 + b"LAMMPS data")  # and the rest never
        got, headers, err = second()
        first.close()
        if got == 503:
            break
        check(got == 422, "an upload -> %d %r" % (got, err))
    check(got == 503 and err["code"] == "unavailable" and "max_concurrent_uploads" in err["message"]
          and headers.get("retry-after") == "5", "an upload beyond the slots -> %d %r" % (got, err))
    got = d.wait_until("the upload slot to free", lambda: (lambda st: st != 503 and st)(second()[0]))
    check(got == 422, "an upload once the slot is free -> %d" % got)


def test(binary, *_unused):
    allowed = b"http://localhost:9000"

    def body(d):
        auth = ("Authorization: Bearer %s\r\n" % d.token).encode()
        framing(d, auth)
        chunked_100mb(d, auth)
        check(d.sql("SELECT count(*) FROM jobs")[0][0] == 0, "no job from a refused request")
        origins(d, auth, allowed)
        check(d.sql("SELECT count(*) FROM jobs")[0][0] == 2, "two jobs, the allowed origin's and the own page's")
        d.wait_state(1, ("succeeded",))
        d.wait_state(2, ("succeeded",))
        upload_slots(d, auth)
    with_daemon(binary, {"allowed_origins": "https://other.example, " + allowed.decode(),
                         "max_concurrent_uploads": 1}, body)


if __name__ == "__main__":
    main(test)
