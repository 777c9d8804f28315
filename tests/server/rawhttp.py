"""rawhttp: requests written byte by byte, for the tests of the HTTP layer
(test_http_strict, test_http_slow_clients, test_http_result_stream, and
over raw TLS test_tls_strict, test_tls_slow_clients): what
http.client will not send (broken framing, trickled heads, floods from
several loopback addresses) and the answer parsed by hand."""
import json
import os
import shutil
import socket
import ssl
import tempfile
import time

from harness import Daemon, check, check_clean_stop


def connect(port, source="127.0.0.1", timeout=10.0):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.settimeout(timeout)
    s.bind((source, 0))
    s.connect(("127.0.0.1", port))
    return s


def read_all(s):
    """Everything until the server closes (a reset ends it too)."""
    data = b""
    while True:
        try:
            part = s.recv(65536)
        except (ConnectionResetError, socket.timeout):
            return data
        if not part:
            return data
        data += part


def parse(data):
    """(status, headers (lower-case names), body bytes) of the first answer;
    status 0 when there is none."""
    head, sep, body = data.partition(b"\r\n\r\n")
    if not sep:
        return 0, {}, b""
    lines = head.decode("latin-1").split("\r\n")
    headers = {}
    for line in lines[1:]:
        name, _, value = line.partition(":")
        headers[name.strip().lower()] = value.strip()
    n = int(headers.get("content-length", len(body)))
    return int(lines[0].split(" ", 2)[1]), headers, body[:n]


def exchange(port, raw, chunks=(), source="127.0.0.1", timeout=10.0):
    """Sends raw and then chunks (stopping if the server closes), reads the
    answer: (status, headers, body, everything received)."""
    s = connect(port, source, timeout)
    try:
        s.sendall(raw)
        for c in chunks:
            try:
                s.sendall(c)
            except (BrokenPipeError, ConnectionResetError):
                break
        data = read_all(s)
    finally:
        s.close()
    status, headers, body = parse(data)
    return status, headers, body, data


def error_of(status, headers, body):
    """The error object of a JSON error answer, or None if it is not one."""
    if status < 400 or headers.get("content-type") != "application/json":
        return None
    try:
        return json.loads(body)["error"]
    except (ValueError, KeyError, TypeError):
        return None


def trickle(s, data, interval_s, until_s):
    """Sends data one byte every interval_s until it is sent, the server
    closes, or until_s (monotonic) passes; returns the bytes sent."""
    sent = 0
    while sent < len(data) and time.monotonic() < until_s:
        try:
            s.send(data[sent:sent + 1])
        except (BrokenPipeError, ConnectionResetError):
            break
        sent += 1
        time.sleep(interval_s)
    return sent


def with_daemon(binary, settings, body):
    """Runs body(d) on a daemon with these config settings (a dict), then
    checks that it still answers health and stops cleanly."""
    conf = tempfile.NamedTemporaryFile("w", suffix=".conf", delete=False)
    conf.write("".join("%s = %s\n" % kv for kv in settings.items()))
    conf.close()
    d = Daemon(binary, workers=1, extra=["--config", conf.name])
    try:
        d.start()
        body(d)
        status, _, _ = d.get("/v1/health")
        check(status == 200, "the daemon still answers health")
        check_clean_stop(d)
    finally:
        d.cleanup()
        os.unlink(conf.name)


def tls_connect(port, context, source="127.0.0.1", timeout=15.0):
    return context.wrap_socket(connect(port, source=source, timeout=timeout), server_hostname="127.0.0.1")


def tls_read_all(s, wait_s):
    """What the server sends over TLS until it ends the connection (EOF, a
    reset, a TLS error) or wait_s passes."""
    s.settimeout(wait_s)
    data = bytearray()
    try:
        while True:
            part = s.recv(65536)
            if not part:
                break
            data += part
    except (OSError, ssl.SSLError):
        pass
    return bytes(data)


def with_tls_daemon(binary, settings, body):
    """Runs body(d, context) on a daemon serving HTTPS with a fresh
    self-signed certificate and these config settings (a dict), then checks
    that it still answers health and stops cleanly."""
    from test_tls import make_cert
    tmp = tempfile.mkdtemp(prefix="creepd-tls-")
    try:
        cert, key = make_cert(tmp)
        context = ssl.create_default_context(cafile=cert)
        conf = os.path.join(tmp, "creepd.conf")
        with open(conf, "w") as f:
            f.write("".join("%s = %s\n" % kv for kv in settings.items()))
        d = Daemon(binary, workers=1, extra=["--config", conf, "--tls-cert", cert, "--tls-key", key],
                   ssl_context=context)
        try:
            d.start()
            body(d, context)
            status, _, _ = d.get("/v1/health")
            check(status == 200, "the daemon still answers health")
            check_clean_stop(d)
        finally:
            d.cleanup()
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
