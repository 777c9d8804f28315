"""Resumable, checked downloads of the daemon's stored files.

The body goes to PATH.part; a part left by an interrupted download (a
broken connection, or IncompleteDownload: fewer bytes than announced) is
continued with `Range: bytes=N-` (206), and a 200 to that request (the
server sent the whole file) starts it over.  The finished file must have
the SHA-256 of the server's X-Content-SHA256 (the whole file's, also on a
206), then it is renamed onto PATH: PATH is never partial or corrupt.
"""
import hashlib
import os

from .errors import ApiError, ChecksumError, IncompleteDownload


def _sha256(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _file_size(resp):
    """The whole file's size: a 206's Content-Range total, a 200's length."""
    if resp.status_code == 206:
        total = resp.headers.get("Content-Range", "").rpartition("/")[2]
        return int(total) if total.isdigit() else None
    length = resp.headers.get("Content-Length")
    return int(length) if length and length.isdigit() else None


def _get(client, url_path, have):
    headers = {"Range": "bytes=%d-" % have} if have else None
    try:
        return client.request("GET", url_path, headers=headers, stream=True, ok=(200, 206))
    except ApiError as e:
        if e.status == 416 and have:
            return None  # the part is already the whole file (or longer: checked below)
        raise


def fetch_file(client, url_path, path, chunk_bytes, on_chunk):
    part = path + ".part"
    have = os.path.getsize(part) if os.path.exists(part) else 0
    resp = _get(client, url_path, have)
    want = None
    if resp is None:
        head = client.request("HEAD", url_path)
        want = head.headers.get("X-Content-SHA256")
    else:
        want = resp.headers.get("X-Content-SHA256")
        mode = "ab" if resp.status_code == 206 else "wb"
        size = _file_size(resp)
        with resp, open(part, mode) as f:
            written = have if mode == "ab" else 0
            for chunk in resp.iter_content(chunk_bytes):
                f.write(chunk)
                written += len(chunk)
                if on_chunk:
                    f.flush()
                    on_chunk(written)
            f.flush()
            os.fsync(f.fileno())
        # requests does not always raise on a body cut short: count it
        if size is not None and written != size:
            raise IncompleteDownload(path, written, size)
    got = _sha256(part)
    if got != want:
        os.unlink(part)
        raise ChecksumError(path, got, want)
    os.replace(part, path)
    return path
