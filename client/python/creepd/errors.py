"""The client's exceptions: every failure the server reports keeps its
HTTP status, error code, message and offending field."""


class CreepdError(Exception):
    """Base of the client's errors."""


class ApiError(CreepdError):
    """The server refused a request: {"error": {"code", "message", "field"?}}."""

    def __init__(self, status, code, message, field=None, body=None):
        self.status = status
        self.code = code
        self.message = message
        self.field = field
        self.body = body
        where = " (field %s)" % field if field else ""
        super().__init__("%d %s: %s%s" % (status, code, message, where))

    @classmethod
    def from_response(cls, resp):
        try:
            err = resp.json()["error"]
            return cls(resp.status_code, err.get("code", "error"), err.get("message", ""),
                       err.get("field"), err)
        except (ValueError, KeyError, TypeError):
            return cls(resp.status_code, "http_error", resp.text[:500])


class JobFailed(CreepdError):
    """A job the client waited for ended failed or cancelled."""

    def __init__(self, job):
        self.job = job
        err = job.get("error") or {}
        self.code = err.get("code")
        self.message = err.get("message")
        self.field = err.get("field")
        super().__init__("job %s %s: %s" % (job.get("id"), job.get("state"),
                                            self.message or "no error recorded"))


class ChecksumError(CreepdError):
    """A download whose SHA-256 is not the server's X-Content-SHA256."""

    def __init__(self, path, got, want):
        self.path, self.got, self.want = path, got, want
        super().__init__("%s: sha256 %s, the server says %s" % (path, got, want))


class IncompleteDownload(CreepdError):
    """The connection ended before the whole file came (the daemon went
    away): the bytes that came are kept in PATH.part and the next fetch of
    the same path resumes from there."""

    def __init__(self, path, have, size):
        self.path, self.have, self.size = path, have, size
        super().__init__("%s: %d of %d bytes; fetch again to resume" % (path, have, size))
