"""test_http_bad_input: the bad-input table over real HTTP.  Each request gets
its status, error code, field and a readable message; the daemon stays up;
nothing is written to the store (row count and files unchanged); slow
clients do not block others."""
import json
import os
import socket
import subprocess

from harness import Daemon, check, main

JSON = {"Content-Type": "application/json"}

# (method, path, headers, body, status, code, field)
CASES = [
    ("POST", "/v1/jobs", JSON, b"{", 400, "malformed_json", None),
    ("POST", "/v1/jobs", JSON, b"", 400, "malformed_json", None),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest",}', 400, "malformed_json", None),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "params": {"n": NaN}}', 400, "malformed_json", None),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "params": {"duration_s": 1e999}}', 400, "malformed_json", None),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "params": {"n": -Infinity}}', 400, "malformed_json", None),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "kind": "selftest"}', 400, "malformed_json", None),
    ("POST", "/v1/jobs", JSON, b'\xff\xfe{}', 400, "malformed_json", None),
    ("POST", "/v1/jobs", JSON, b'"just a string"', 400, "malformed_json", None),
    ("POST", "/v1/jobs", JSON, b"[]", 422, "validation_failed", None),
    ("POST", "/v1/jobs", JSON, b"{}", 422, "validation_failed", "kind"),
    ("POST", "/v1/jobs", JSON, b'{"kind": 12}', 422, "validation_failed", "kind"),
    ("POST", "/v1/jobs", JSON, b'{"kind": "no_such_kind"}', 422, "validation_failed", "kind"),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest_cli", "params": {"input": "/etc/passwd"}}', 422, "validation_failed", "kind"),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "colour": "red"}', 422, "validation_failed", "colour"),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "priority": "high"}', 422, "validation_failed", "priority"),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "priority": 1000}', 422, "validation_failed", "priority"),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "reuse": 1}', 422, "validation_failed", "reuse"),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "params": {"n": "8"}}', 422, "validation_failed", "params.n"),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "params": {"n": 1e300}}', 422, "validation_failed", "params.n"),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "params": {"duration_s": -0.5}}', 422, "validation_failed", "params.duration_s"),
    ("POST", "/v1/jobs", JSON, b'{"kind": "selftest", "params": {"mode": 3}}', 422, "validation_failed", "params.mode"),
    ("POST", "/v1/jobs", {"Content-Type": "text/plain"}, b'{"kind": "selftest"}', 415, "unsupported_media_type", None),
    ("POST", "/v1/jobs", {}, b'{"kind": "selftest"}', 415, "unsupported_media_type", None),
    ("POST", "/v1/jobs", {"Content-Type": "multipart/form-data; boundary=x"}, b"--x--", 415, "unsupported_media_type", None),
    ("PUT", "/v1/jobs", JSON, b"{}", 405, "method_not_allowed", None),
    ("PATCH", "/v1/jobs/1", JSON, b"{}", 405, "method_not_allowed", None),
    ("POST", "/v1/jobs/1", JSON, b'{"kind": "selftest"}', 405, "method_not_allowed", None),
    ("DELETE", "/v1/health", {}, None, 405, "method_not_allowed", None),
    ("POST", "/metrics", JSON, b"{}", 405, "method_not_allowed", None),
    ("DELETE", "/v1/jobs/1/result.h5", {}, None, 405, "method_not_allowed", None),
    ("GET", "/v1/jobs/123456", {}, None, 404, "not_found", None),
    ("DELETE", "/v1/jobs/123456", {}, None, 404, "not_found", None),
    ("GET", "/v1/jobs/123456/result", {}, None, 404, "not_found", None),
    ("GET", "/v1/jobs/123456/result.h5", {}, None, 404, "not_found", None),
    ("GET", "/v1/jobs/../x", {}, None, 404, "not_found", None),
    ("DELETE", "/v1/jobs/..", {}, None, 404, "not_found", None),
    ("DELETE", "/v1/jobs/%2e%2e", {}, None, 404, "not_found", None),
    ("DELETE", "/v1/jobs/%2e%2e/1", {}, None, 404, "not_found", None),
    ("DELETE", "/v1/jobs/1;drop", {}, None, 404, "not_found", None),
    ("DELETE", "/v1/jobs/1%3bdrop%20table%20jobs", {}, None, 404, "not_found", None),
    ("DELETE", "/v1/jobs/1%00", {}, None, 404, "not_found", None),
    ("DELETE", "/v1/jobs/1%2f..%2f2", {}, None, 404, "not_found", None),
    ("GET", "/v1/jobs/1/../../../etc/passwd", {}, None, 404, "not_found", None),
    ("GET", "/v1/jobs/0", {}, None, 404, "not_found", None),
    ("GET", "/v1/jobs/-1", {}, None, 404, "not_found", None),
    ("GET", "/v1/jobs/0x1", {}, None, 404, "not_found", None),
    ("GET", "/v1/jobs/9999999999999999999", {}, None, 404, "not_found", None),
    ("GET", "/v1/jobs/1/", {}, None, 404, "not_found", None),
    ("GET", "/v1/nothing", {}, None, 404, "not_found", None),
    ("GET", "/v1/jobs?state=done", {}, None, 422, "validation_failed", "state"),
    ("GET", "/v1/jobs?limit=1000", {}, None, 422, "validation_failed", "limit"),
    ("GET", "/v1/jobs?limit=ten", {}, None, 422, "validation_failed", "limit"),
    ("GET", "/v1/jobs?cursor=../../etc", {}, None, 422, "validation_failed", "cursor"),
    ("GET", "/v1/jobs?kind=no_such_kind", {}, None, 422, "validation_failed", "kind"),
    ("GET", "/v1/jobs?sort=id", {}, None, 422, "validation_failed", "sort"),
]


def auth(d):
    """The admin's Authorization header line, for requests written by hand."""
    return ("Authorization: Bearer %s\r\n" % d.token).encode()


def raw_exchange(d, head, body_chunks):
    """Sends a request by hand (for oversized and chunked bodies) and returns
    (status, body json).  The server may close before the whole body is sent."""
    s = socket.create_connection(("127.0.0.1", d.port), timeout=30)
    try:
        s.sendall(head)
        for chunk in body_chunks:
            try:
                s.sendall(chunk)
            except (BrokenPipeError, ConnectionResetError):
                break
        try:
            s.shutdown(socket.SHUT_WR)
        except OSError:
            pass
        data = b""
        while True:
            try:
                part = s.recv(65536)
            except ConnectionResetError:
                break
            if not part:
                break
            data += part
    finally:
        s.close()
    head_text, _, body = data.partition(b"\r\n\r\n")
    status = int(head_text.split(b" ", 2)[1])
    return status, json.loads(body.split(b"\r\n")[-1] if b"chunked" in head_text.lower() else body)


def oversized(d):
    big = b'{"kind": "selftest", "pad": "' + b"x" * (5 << 20) + b'"}'
    head = (b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: application/json\r\n" + auth(d) +
            b"Content-Length: %d\r\n\r\n" % len(big))
    status, body = raw_exchange(d, head, [big[i:i + 65536] for i in range(0, len(big), 65536)])
    check(status == 413 and body["error"]["code"] == "payload_too_large", "Content-Length 5 MiB -> %d" % status)
    head = (b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nConnection: close\r\nContent-Type: application/json\r\n" + auth(d) +
            b"Transfer-Encoding: chunked\r\n\r\n")
    chunks = [b"%x\r\n%s\r\n" % (len(big[i:i + 65536]), big[i:i + 65536]) for i in range(0, len(big), 65536)]
    status, body = raw_exchange(d, head, chunks + [b"0\r\n\r\n"])
    check(status == 413 and body["error"]["code"] == "payload_too_large", "chunked 5 MiB -> %d" % status)
    # curl sends "Expect: 100-continue" for big bodies and is answered at once.
    path = os.path.join(os.path.dirname(d.data_dir), "big-%d.json" % os.getpid())
    with open(path, "wb") as f:
        f.write(big)
    try:
        out = subprocess.run(["curl", "-sS", "-o", "-", "-w", "\n%{http_code}", "-H", "Content-Type: application/json",
                              "-H", "Authorization: Bearer " + d.token,
                              "--data-binary", "@" + path, "http://127.0.0.1:%d/v1/jobs" % d.port],
                             capture_output=True, timeout=60)
    finally:
        os.unlink(path)
    text, _, code = out.stdout.rpartition(b"\n")
    check(code == b"413" and json.loads(text)["error"]["code"] == "payload_too_large",
          "curl 5 MiB -> %r %r" % (code, out.stderr))
    # Just under the limit: read in full, then refused for its unknown field.
    near = b'{"kind": "selftest", "pad": "' + b"x" * ((4 << 20) - 100) + b'"}'
    status, _, data = d.request("POST", "/v1/jobs", near, JSON)
    body = json.loads(data)
    check(status == 422 and body["error"]["field"] == "pad", "4 MiB - 70 bytes -> %d %r" % (status, body))


def slow_clients(d):
    """Connections that send half a request must not hold up anyone else."""
    socks = []
    for _ in range(8):
        s = socket.create_connection(("127.0.0.1", d.port), timeout=5)
        s.sendall(b"POST /v1/jobs HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n" + auth(d) +
                  b"Content-Length: 100\r\n\r\n{\"ki")
        socks.append(s)
    for _ in range(20):
        status, health, _ = d.get("/v1/health")
        check(status == 200 and health["status"] == "ok", "health while slow clients wait")
    for s in socks:
        s.close()


def test(binary, *_unused):
    d = Daemon(binary, workers=1).start()
    try:
        rows_before = d.sql("SELECT count(*) FROM jobs")[0][0]
        for method, path, headers, body, status, code, field in CASES:
            got, hdrs, data = d.request(method, path, body, headers)
            what = "%s %s %r" % (method, path, (body or b"")[:60])
            check(got == status, "%s -> %d, want %d: %s" % (what, got, status, data[:300]))
            check(hdrs.get("content-type") == "application/json", "%s: content type %r" % (what, hdrs.get("content-type")))
            err = json.loads(data)["error"]
            check(err["code"] == code, "%s: code %s, want %s" % (what, err["code"], code))
            check(err.get("field") == field, "%s: field %r, want %r" % (what, err.get("field"), field))
            check(len(err["message"]) > 8, "%s: message %r" % (what, err["message"]))
            if field:
                check(field in err["message"], "%s: message %r names %s" % (what, err["message"], field))
            if status == 405:
                check(hdrs.get("allow") in ("GET", "GET, HEAD", "GET, POST", "GET, DELETE"), "%s: Allow %r" % (what, hdrs.get("allow")))
        status, headers, data = d.request("HEAD", "/v1/health")
        check(status == 405 and headers.get("allow") == "GET", "HEAD -> %d" % status)
        oversized(d)
        slow_clients(d)
        status, health, _ = d.get("/v1/health")
        check(status == 200, "the daemon is still up")
        check(d.sql("SELECT count(*) FROM jobs")[0][0] == rows_before, "no rows written")
        check(not [p for p in d.tmp_files()], "no files written")
        rc = d.stop()
        check(rc == 0, "exit status %d\n%s" % (rc, d.log_text()))
    finally:
        d.cleanup()


if __name__ == "__main__":
    main(test)
