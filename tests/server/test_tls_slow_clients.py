"""test_tls_slow_clients: over TLS, which creepd's gate terminates itself
(server/http_tls.c), slow clients cannot hold the server (docs/daemon.md,
"Limits of the HTTP layer").  A head trickled one byte at a time after the
handshake is answered 408 with the JSON error object over TLS at
headers_timeout_s (each byte well inside the idle timeout, which alone
would keep it open); a connection that never starts its handshake is
closed then; a client at per_ip_connection_limit with silent TLS
connections still gets its next request served, the newest silent one
being shed with a JSON 503 over TLS.  Bounded: a dozen sockets, about 15 s.

Usage: test_tls_slow_clients.py CREEPD_SELFTEST_BINARY
"""
import select
import socket
import ssl
import time

import rawhttp
from harness import check, main
from rawhttp import connect, error_of, parse, tls_read_all, with_tls_daemon

HEADERS_S, PER_IP = 2, 4
FLOODER = "127.0.0.2"


def tls_connect(d, context, source="127.0.0.1"):
    return rawhttp.tls_connect(d.port, context, source)


def closed_by_server(s, wait_s):
    """True if the server ends s within wait_s (EOF, reset or a TLS error)."""
    s.settimeout(wait_s)
    try:
        return s.recv(1) == b""
    except socket.timeout:
        return False
    except (OSError, ssl.SSLError):
        return True


def trickle(s, data, interval_s, until_s):
    """rawhttp.trickle over TLS, stopping as soon as the server answers (a
    closed connection also shows as an SSL error)."""
    sent = 0
    while sent < len(data) and time.monotonic() < until_s:
        if s.pending() or select.select([s], [], [], 0)[0]:
            break
        try:
            s.send(data[sent:sent + 1])
        except (OSError, ssl.SSLError):
            break
        sent += 1
        time.sleep(interval_s)
    return sent


def trickled_head(d, context):
    s = tls_connect(d, context)
    head = b"GET /v1/health HTTP/1.1\r\nHost: x\r\nX-Pad: " + b"a" * 60 + b"\r\n\r\n"
    t0 = time.monotonic()
    sent = trickle(s, head, 0.2, t0 + 12)
    took = time.monotonic() - t0
    check(sent < len(head) and took < 8, "a trickled TLS head was not cut: %d of %d bytes in %.1f s"
          % (sent, len(head), took))
    status, headers, body = parse(tls_read_all(s, 10))
    err = error_of(status, headers, body)
    check(status == 408 and err and err["code"] == "request_timeout" and "headers_timeout_s" in err["message"],
          "a trickled TLS head -> %d %r" % (status, body[:200]))
    check(closed_by_server(s, 10), "the trickled TLS connection is still open")
    s.close()
    print("trickled TLS head cut after %d bytes, %.1f s" % (sent, took))


def silent_handshake(d):
    s = connect(d.port, timeout=15)
    t0 = time.monotonic()
    closed = closed_by_server(s, 10)
    took = time.monotonic() - t0
    check(closed and took < 8, "a connection without a handshake: closed %s after %.1f s" % (closed, took))
    s.close()


def shed_silent(d, context):
    silent = [tls_connect(d, context, FLOODER) for _ in range(PER_IP)]
    s = tls_connect(d, context, FLOODER)
    s.sendall(b"GET /v1/health HTTP/1.1\r\nHost: x\r\n\r\n")
    answer = tls_read_all(s, 10)
    s.close()
    check(answer.startswith(b"HTTP/1.1 200"), "a request at the address's limit -> %r" % answer[:80])
    shed = [parse(tls_read_all(x, 1)) for x in silent]
    errors = [error_of(*a) for a in shed if a[0] == 503]
    check(len(errors) == 1 and errors[0]["code"] == "unavailable" and
          "per_ip_connection_limit" in errors[0]["message"],
          "the newest silent TLS connection is shed with a JSON 503: %r" % shed)
    for x in silent:
        x.close()


def test(binary, *_unused):
    def body(d, context):
        trickled_head(d, context)
        silent_handshake(d)
        shed_silent(d, context)
    with_tls_daemon(binary, {"headers_timeout_s": HEADERS_S, "per_ip_connection_limit": PER_IP}, body)


if __name__ == "__main__":
    main(test)
