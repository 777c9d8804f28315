"""test_http_strict_chunked: chunked request bodies, read by creepd's gate
(server/http_relay.c, server/http_chunked.c) before libmicrohttpd sees them
(docs/daemon.md, "Limits of the HTTP layer").  Beside test_http_strict's
heads:

* each broken chunk syntax is answered 400 with the JSON error object
  naming the rule, and the connection is closed (a request pipelined
  behind it is never served), and no job is made;
* a chunked body over max_body_bytes (max_upload_bytes for a packing
  upload) is answered 413 as soon as a chunk's size passes the limit,
  while the client still holds the rest of the body;
* good chunked bodies (several chunks, extensions, trailers, "Expect:
  100-continue") submit a job that runs and upload a packing, answered as
  the same body with a Content-Length is; libmicrohttpd's early answers
  (403 for a foreign Origin) come back through the relay;
* a body whose chunk framing trickles is answered 408 at body_timeout_s;
* relayed requests count toward per_ip_connection_limit;
* on the Unix socket (--socket) a chunked request's caller is the Unix
  user of the client, never the daemon's own: run as root, the client is
  `nobody`."""
import json
import os
import subprocess
import tempfile
import time

from harness import check, main
from rawhttp import connect, error_of, exchange, parse, read_all, trickle, with_daemon
from sweep_util import lattice_lammps_data

HEALTH = b"GET /v1/health HTTP/1.1\r\nHost: x\r\n\r\n"
SPEC = b'{"kind": "selftest", "params": {"duration_s": 0}}'


def chunked_head(auth, path=b"/v1/jobs", ctype=b"application/json", extra=b""):
    return (b"POST " + path + b" HTTP/1.1\r\nHost: x\r\n" + auth + b"Content-Type: " + ctype +
            b"\r\nTransfer-Encoding: chunked\r\n" + extra + b"\r\n")


def chunks_of(body, size):
    return b"".join(b"%x\r\n%s\r\n" % (len(body[i:i + size]), body[i:i + size])
                    for i in range(0, len(body), size)) + b"0\r\n\r\n"


def answers(data):
    return data.count(b"HTTP/1.1 2") + data.count(b"HTTP/1.1 4") + data.count(b"HTTP/1.1 5")


# (what, body, words of the rule)
BROKEN = [
    ("a chunk size that is not hexadecimal", b"zz\r\n" + SPEC + b"\r\n0\r\n\r\n", "hexadecimal"),
    ("a chunk size with a sign", b"+31\r\n" + SPEC + b"\r\n0\r\n\r\n", "hexadecimal"),
    ("no CRLF after a chunk's data", b"%x\r\n%s}\r\n0\r\n\r\n" % (len(SPEC), SPEC), "followed by CRLF"),
    ("a chunk size beyond 64 bits", b"10000000000000000\r\n" + SPEC, "64 bits"),
    ("a bare LF after a chunk size", b"%x\n%s\r\n0\r\n\r\n" % (len(SPEC), SPEC), "bare LF"),
    ("a chunk extension without a name", b"%x;=1\r\n%s\r\n0\r\n\r\n" % (len(SPEC), SPEC), "token"),
    ("junk after the last chunk", chunks_of(SPEC, 64)[:-2] + b"\x01junk\r\n\r\n", "only trailer fields"),
    ("a trailer without a colon", chunks_of(SPEC, 64)[:-2] + b"X-Sum 1\r\n\r\n", "directly followed by ':'"),
    ("a trailer with a control character", chunks_of(SPEC, 64)[:-2] + b"X-Sum: 1\x7f\r\n\r\n",
     "control characters"),
    ("a folded trailer", chunks_of(SPEC, 64)[:-2] + b"X-Sum: 1\r\n 2\r\n\r\n", "folding"),
    ("no final CRLF", chunks_of(SPEC, 64)[:-2] + b"\rX", "end in CRLF"),
]


def broken(d, auth):
    for what, body, words in BROKEN:
        got, headers, answer, data = exchange(d.port, chunked_head(auth) + body + HEALTH)
        err = error_of(got, headers, answer)
        check(got == 400 and err and err["code"] == "malformed_request" and
              "chunked body" in err["message"] and words in err["message"],
              "%s -> %d %r, want 400 naming %r" % (what, got, data[:300], words))
        check(headers.get("connection") == "close", "%s: Connection %r" % (what, headers.get("connection")))
        check(answers(data) == 1, "%s: the pipelined request was served: %r" % (what, data[:600]))
    check(d.sql("SELECT count(*) FROM jobs")[0][0] == 0, "no job from a broken chunked body")


def early_413(d, head, sent, limit_words):
    """Sends head and sent, holds the rest back: the answer must come now."""
    s = connect(d.port, timeout=15)
    try:
        s.sendall(head + sent)
        data = read_all(s)
    finally:
        s.close()
    got, headers, answer = parse(data)
    err = error_of(got, headers, answer)
    check(got == 413 and err and err["code"] == "payload_too_large" and limit_words in err["message"],
          "over the limit, the rest held back -> %d %r" % (got, data[:300]))


def oversized(d, auth):
    limit = 4 << 20  # max_body_bytes's default
    # One chunk announcing more than the limit: refused before its data.
    early_413(d, chunked_head(auth), b"%x\r\n" % (limit + 1) + b"x" * 1000, "%d bytes" % limit)
    # Chunks that pass the limit one after another.
    piece = b"x" * 65536
    body = b"".join(b"10000\r\n" + piece + b"\r\n" for _ in range(limit // 65536 + 1))
    early_413(d, chunked_head(auth), body, "%d bytes" % limit)
    # A packing upload: max_upload_bytes.
    early_413(d, chunked_head(auth, b"/v1/packings", b"text/plain"), b"4000001\r\nLAMMPS",
              "max_upload_bytes")
    d.wait_until("the refused upload's file to go", lambda: not d.tmp_files())
    check(d.sql("SELECT count(*) FROM packings")[0][0] == 0, "no packing from a refused upload")


def good(d, auth):
    # Several chunks, an extension, a trailer; then with "Expect: 100-continue".
    body = b"7;part=1\r\n" + SPEC[:7] + b"\r\n" + chunks_of(SPEC[7:], 5)[:-2] + b"X-Sum: 1\r\n\r\n"
    got, _, answer, data = exchange(d.port, chunked_head(auth) + body + HEALTH)
    check(got == 201 and answers(data) == 1, "a good chunked submission (and a pipelined health check) -> %r" % data[:600])
    job = json.loads(answer)
    check(d.wait_state(job["id"], ("succeeded", "failed"))["state"] == "succeeded", "the chunked job ran")
    s = connect(d.port, timeout=15)
    try:
        s.sendall(chunked_head(auth, extra=b"Expect: 100-continue\r\n"))
        interim = s.recv(64)
        check(interim == b"HTTP/1.1 100 Continue\r\n\r\n", "100 Continue first: %r" % interim)
        s.sendall(chunks_of(SPEC, 8))
        data = read_all(s)
    finally:
        s.close()
    check(parse(data)[0] == 201, "after 100 Continue -> %r" % data[:300])
    # libmicrohttpd's own early answer (a foreign Origin) comes back whole.
    got, headers, answer, data = exchange(d.port, chunked_head(auth, extra=b"Origin: http://evil.example\r\n") +
                                          chunks_of(SPEC, 8))
    err = error_of(got, headers, answer)
    check(got == 403 and err and err["code"] == "forbidden_origin", "chunked from a foreign origin -> %r" % data[:300])
    # A body of 3 MiB, chunked and with a Content-Length: the same answer.
    big = b'{"kind": "selftest", "params": {"duration_s": 0}, "name": "' + b"n" * (3 << 20) + b'"}'
    plain = exchange(d.port, b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\n" + auth +
                     b"Content-Type: application/json\r\nContent-Length: %d\r\n\r\n" % len(big) + big,
                     timeout=60)
    chunked = exchange(d.port, chunked_head(auth), [chunks_of(big, 50000)], timeout=60)
    check(plain[0] == chunked[0] and error_of(*plain[:3]) == error_of(*chunked[:3]) and chunked[0] != 413,
          "3 MiB chunked -> %d %r, with Content-Length %d %r" % (chunked[0], chunked[2][:200], plain[0], plain[2][:200]))
    # A packing upload.
    text, grains = lattice_lammps_data()
    got, _, answer, data = exchange(d.port, chunked_head(auth, b"/v1/packings", b"text/plain") +
                                    chunks_of(text.encode(), 1000), timeout=60)
    check(got == 201 and json.loads(answer)["grains"] == len(grains),
          "a chunked packing upload -> %d %r" % (got, data[:400]))


def counted(d, auth):
    """Relayed requests count as the address's connections: with
    per_ip_connection_limit = 4 and four chunked bodies under way from one
    address (none can be shed: they are in their requests), a fifth
    connection from it is refused 503; another address is still served."""
    src = "127.0.0.7"
    held = [connect(d.port, src) for _ in range(4)]
    try:
        for s in held:  # libmicrohttpd has it once it says "100 Continue"
            s.sendall(chunked_head(auth, extra=b"Expect: 100-continue\r\n"))
            check(s.recv(64).startswith(b"HTTP/1.1 100 "), "a relayed request under way")

        def fifth():
            got, headers, answer, _ = exchange(d.port, b"", source=src)
            err = error_of(got, headers, answer)
            return got == 503 and err and "per_ip_connection_limit 4" in err["message"]
        d.wait_until("a fifth connection from %s to be refused" % src, fifth)
        check(exchange(d.port, HEALTH)[0] == 200, "health from another address while %s is full" % src)
    finally:
        for s in held:
            s.close()


def late(d, auth):
    """body_timeout_s = 2: chunk framing (an extension) trickled a byte every
    0.3 s is answered 408, however long it goes on."""
    s = connect(d.port, timeout=15)
    try:
        s.sendall(chunked_head(auth) + b"1;")
        t0 = time.monotonic()
        sent = trickle(s, b"a" * 100, 0.3, t0 + 8)
        data = read_all(s)
    finally:
        s.close()
    got, headers, answer = parse(data)
    err = error_of(got, headers, answer)
    check(got == 408 and err and err["code"] == "request_timeout" and "body_timeout_s" in err["message"],
          "a trickled chunked body -> %d %r" % (got, data[:300]))
    check(sent < 30, "the trickle went on for %d bytes" % sent)


CLIENT = r"""
import socket, sys
s = socket.socket(socket.AF_UNIX)
s.settimeout(15)
s.connect(sys.argv[1])
s.sendall(sys.stdin.buffer.read())
data = b""
while True:
    part = s.recv(65536)
    if not part:
        break
    data += part
sys.stdout.buffer.write(data)
"""


def on_socket(d, sock):
    """A chunked request on the Unix socket, sent as the Unix user nobody
    when this runs as root (the daemon's user is root: a relay that let
    libmicrohttpd read its socketpair's credentials would make it root's)."""
    as_nobody = os.getuid() == 0
    name = "nobody" if as_nobody else __import__("pwd").getpwuid(os.getuid()).pw_name

    def send(raw):
        out = subprocess.run(["/usr/bin/python3", "-c", CLIENT, sock], input=raw, capture_output=True,
                             timeout=30, user=65534 if as_nobody else None)
        check(out.returncode == 0, "the socket client: %s" % out.stderr.decode())
        return parse(out.stdout)
    head = chunked_head(b"")
    got, headers, answer = send(head + chunks_of(SPEC, 10))
    job = json.loads(answer) if got == 201 else {}
    check(got == 201 and job.get("owner") == name,
          "a chunked submission on the socket as %s -> %d %r" % (name, got, answer[:300]))
    got, headers, answer = send(head + b"zz\r\n")
    err = error_of(got, headers, answer)
    check(got == 400 and err and "hexadecimal" in err["message"], "broken chunks on the socket -> %d %r" % (got, answer))
    if not as_nobody:
        print("not root: the socket client ran as %s, the daemon's own user" % name)


def test(binary, *_unused):
    def body(d):
        auth = ("Authorization: Bearer %s\r\n" % d.token).encode()
        broken(d, auth)
        oversized(d, auth)
        good(d, auth)
        counted(d, auth)
    with_daemon(binary, {"per_ip_connection_limit": 4}, body)

    tmp = tempfile.mkdtemp(prefix="creepd-chunked-")
    os.chmod(tmp, 0o755)  # nobody reaches the socket
    sock = os.path.join(tmp, "creepd.sock")

    def short_deadline(d):
        late(d, ("Authorization: Bearer %s\r\n" % d.token).encode())
        on_socket(d, sock)
    try:
        with_daemon(binary, {"body_timeout_s": 2, "socket_path": sock, "socket_auto_users": 1},
                    short_deadline)
    finally:
        if os.path.exists(sock):
            os.unlink(sock)
        os.rmdir(tmp)


if __name__ == "__main__":
    main(test)
