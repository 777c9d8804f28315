"""test_http_slow_clients: slow clients and connection floods cannot take
the server (docs/daemon.md, "Limits of the HTTP layer").  A head trickled
one byte at a time (each byte well inside the idle timeout) is cut at
headers_timeout_s with 408; a trickled body at body_timeout_s.  A flood of
connections that never finish their heads, from four loopback addresses
and beyond both connection limits, is shed (503, newest first) so that
/v1/health keeps answering, also when the flood uses up the daemon's open
files.  Bounded: a few hundred sockets, about 20 s."""
import resource
import time

from harness import check, main
from rawhttp import connect, error_of, parse, read_all, trickle, with_daemon

HEADERS_S, BODY_S, LIMIT, PER_IP = 2, 3, 120, 40
FLOODERS = ["127.0.0.%d" % i for i in (2, 3, 4, 5)]
PER_FLOODER = 60


def answer_of(s):
    status, headers, body = parse(read_all(s))
    return status, error_of(status, headers, body)


def trickled_head(d):
    s = connect(d.port, timeout=15)
    head = b"GET /v1/health HTTP/1.1\r\nHost: x\r\nX-Pad: " + b"a" * 60 + b"\r\n\r\n"
    t0 = time.monotonic()
    sent = trickle(s, head, 0.2, t0 + 12)
    status, err = answer_of(s)
    s.close()
    check(sent < len(head), "the whole trickled head was taken (%d bytes in %.1f s)" % (sent, time.monotonic() - t0))
    check(status == 408 and err["code"] == "request_timeout" and "headers_timeout_s" in err["message"],
          "trickled head -> %d %r" % (status, err))


def trickled_body(d):
    s = connect(d.port, timeout=15)
    s.sendall(b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + d.token.encode() +
              b"\r\nContent-Type: application/json\r\nContent-Length: 200\r\n\r\n{")
    t0 = time.monotonic()
    sent = trickle(s, b" " * 150, 0.2, t0 + 12)
    status, err = answer_of(s)
    s.close()
    check(sent < 150, "the whole trickled body was taken")
    check(status == 408 and err["code"] == "request_timeout" and "body_timeout_s" in err["message"],
          "trickled body -> %d %r" % (status, err))


def flood(d):
    socks = []
    for addr in FLOODERS:
        for _ in range(PER_FLOODER):
            s = connect(d.port, source=addr, timeout=15)
            s.sendall(b"GET /v1/health HTTP/1.1\r\nHo")  # and never the rest
            socks.append((addr, s))
    # Health from an address of its own, while the flood holds its connections.
    for i in range(10):
        status, health, _ = d.get("/v1/health", token=None)
        check(status == 200 and health["status"] == "ok", "health %d during the flood -> %d" % (i, status))
    shed = {a: 0 for a in FLOODERS}
    for addr, s in socks:
        status, err = answer_of(s)
        s.close()
        check(status in (503, 408) and err, "a flood connection got %d %r" % (status, err))
        if status == 503:
            check(err["code"] == "unavailable" and "connection_limit" in err["message"], "503 %r" % err)
            shed[addr] += 1
    total_shed = sum(shed.values())
    print("flood: %d connections from %d addresses; shed %r; %d timed out"
          % (len(socks), len(FLOODERS), shed, len(socks) - total_shed))
    check(all(n >= PER_FLOODER - PER_IP for n in shed.values()), "per-address shedding: %r" % shed)
    check(total_shed >= len(socks) - LIMIT, "global shedding: %d shed of %d" % (total_shed, len(socks)))


def out_of_descriptors(d):
    """The daemon's open files lowered to 256 while it runs (prlimit): it
    admits as many connections as that leaves room for (32 here) and sheds
    the rest of a flood of 160 silent ones, so health is still answered
    (without the cap the flood would take the descriptors the store needs:
    500)."""
    resource.prlimit(d.proc.pid, resource.RLIMIT_NOFILE, (256, 256))
    socks = []
    for i in range(160):
        s = connect(d.port, source=FLOODERS[i % 2], timeout=15)
        s.sendall(b"GET /v1/health HTTP/1.1\r\nHo")
        socks.append(s)
    for i in range(5):
        status, _, _ = d.request("GET", "/v1/health", timeout=10, token=None)
        check(status == 200, "health %d with the descriptors used up -> %d" % (i, status))
    for s in socks:
        s.close()


def test(binary, *_unused):
    def body(d):
        trickled_head(d)
        trickled_body(d)
        flood(d)
        check(d.sql("SELECT count(*) FROM jobs")[0][0] == 0, "no job from a cut request")
    with_daemon(binary, {"headers_timeout_s": HEADERS_S, "body_timeout_s": BODY_S,
                         "connection_limit": LIMIT, "per_ip_connection_limit": PER_IP}, body)
    with_daemon(binary, {"per_ip_connection_limit": 1000}, out_of_descriptors)


if __name__ == "__main__":
    main(test)
