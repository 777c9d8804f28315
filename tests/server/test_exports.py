"""exports: the daemon's file conveniences and exports (docs/daemon.md,
"Downloads and exports"):
  - HEAD and single-range GET on result.h5 and a packing's .h5: first,
    middle and last bytes, open-ended and suffix ranges, 206 with
    Content-Range and Accept-Ranges, the whole file's X-Content-SHA256;
    past the end, reversed, multiple or non-bytes ranges are 416 with
    Content-Range: bytes */SIZE and the error naming Range;
  - GET /v1/openapi.yaml is the schemas/openapi.yaml the daemon was built
    with, and needs a token like every other route;
  - GET /v1/jobs/{id}/result.csv?table=...: a landscape's summaries, a
    sweep's summaries, angles and profiles equal to the SQL rows; an
    unknown table is 404 naming it, a table the kind lacks 409 with the
    reason, no table or another parameter 422; another user's job 404.

Usage: test_exports.py CREEPD_BINARY OPENAPI_YAML EXAMPLES_DIR
"""
import csv
import hashlib
import io
import json
import os

from harness import check, main, with_daemon
from sweep_util import sweep_spec


def ranges(d, path, body, sha):
    size = len(body)
    status, headers, data = d.request("HEAD", path)
    check(status == 200 and data == b"", "HEAD %s -> %d, %d bytes" % (path, status, len(data)))
    check(headers.get("content-length") == str(size), "HEAD Content-Length %r" % headers)
    check(headers.get("accept-ranges") == "bytes", "HEAD Accept-Ranges %r" % headers)
    check(headers.get("x-content-sha256") == sha, "HEAD X-Content-SHA256")
    cases = [("bytes=0-0", 0, 0), ("bytes=0-99", 0, 99),
             ("bytes=%d-%d" % (size // 2, size // 2 + 10), size // 2, size // 2 + 10),
             ("bytes=%d-%d" % (size - 1, size - 1), size - 1, size - 1),
             ("bytes=%d-" % (size - 7), size - 7, size - 1),
             ("bytes=-5", size - 5, size - 1),
             ("bytes=10-%d" % (size * 4), 10, size - 1),
             ("bytes=-%d" % (size * 2), 0, size - 1)]
    for rng, first, last in cases:
        status, headers, data = d.request("GET", path, headers={"Range": rng})
        check(status == 206, "%s %s -> %d" % (path, rng, status))
        check(data == body[first:last + 1], "%s %s: bytes differ" % (path, rng))
        check(headers.get("content-range") == "bytes %d-%d/%d" % (first, last, size),
              "%s %s: Content-Range %r" % (path, rng, headers.get("content-range")))
        check(headers.get("x-content-sha256") == sha, "%s %s: whole file's hash" % (path, rng))
    status, headers, _ = d.request("HEAD", path, headers={"Range": "bytes=0-9"})
    check(status == 206 and headers.get("content-length") == "10", "HEAD with Range -> %d %r" % (status, headers))
    for bad in ("bytes=%d-" % size, "bytes=%d-%d" % (size + 5, size + 9), "bytes=9-3",
                "bytes=0-1,4-5", "items=0-1", "bytes=abc", "bytes=-0", "bytes=-"):
        status, headers, data = d.request("GET", path, headers={"Range": bad})
        check(status == 416, "%s %s -> %d, want 416" % (path, bad, status))
        check(headers.get("content-range") == "bytes */%d" % size, "%s 416 Content-Range %r" % (bad, headers))
        err = json.loads(data)["error"]
        check(err["code"] == "range_not_satisfiable" and err["field"] == "Range", "416 body %r" % err)


def csv_rows(text):
    return list(csv.reader(io.StringIO(text.decode())))


def same_as_sql(d, job_id, table, sql_table):
    status, body, headers = d.get("/v1/jobs/%d/result.csv?table=%s" % (job_id, table))
    check(status == 200, "csv %s -> %d %r" % (table, status, body))
    check(headers["content-type"].startswith("text/csv"), "csv content type %r" % headers)
    rows = csv_rows(body)
    cols = [r[1] for r in d.sql("PRAGMA table_info(%s)" % sql_table)]
    check(rows[0] == cols, "%s header %r, want %r" % (table, rows[0], cols))
    pk = [r[1] for r in sorted(d.sql("PRAGMA table_info(%s)" % sql_table), key=lambda r: r[5]) if r[5] > 0]
    order = ", ".join(pk) if pk else "rowid"
    sql = d.sql("SELECT * FROM %s WHERE job_id = ? ORDER BY %s" % (sql_table, order), (job_id,))
    check(len(rows) - 1 == len(sql) and sql, "%s: %d rows, SQL has %d" % (table, len(rows) - 1, len(sql)))
    for got, want in zip(rows[1:], sql):
        for g, w in zip(got, want):
            if w is None:
                check(g == "", "%s: NULL as %r" % (table, g))
            elif isinstance(w, float):
                check(float(g) == w, "%s: %r vs %r" % (table, g, w))
            else:
                check(g == str(w), "%s: %r vs %r" % (table, g, w))
    return rows


def exports(d, openapi, examples):
    status, body, headers = d.get("/v1/openapi.yaml")
    with open(openapi, "rb") as f:
        check(status == 200 and body == f.read(), "GET /v1/openapi.yaml is the built document")
    check(headers["content-type"] == "application/yaml", "openapi content type %r" % headers)
    check(d.get("/v1/openapi.yaml", token=None)[0] == 401, "openapi needs a token")

    land = d.submit(**json.load(open(os.path.join(examples, "landscape-ocr-fig5.json"))))
    sweep = d.submit(**sweep_spec("exports"))
    for job in (land, sweep):
        done = d.wait_state(job["id"], ("succeeded", "failed"), timeout=120)
        check(done["state"] == "succeeded", "job %r" % done)

    path = "/v1/jobs/%d/result.h5" % land["id"]
    status, body, headers = d.get(path)
    sha = headers["x-content-sha256"]
    check(hashlib.sha256(body).hexdigest() == sha, "result.h5 hash")
    check(headers.get("accept-ranges") == "bytes", "GET Accept-Ranges")
    ranges(d, path, body, sha)
    status, res, _ = d.get("/v1/jobs/%d/result" % sweep["id"])
    pk = res["packing_id"]
    status, body, headers = d.get("/v1/packings/%s.h5" % pk)
    check(status == 200, "packing h5 -> %d" % status)
    ranges(d, "/v1/packings/%s.h5" % pk, body, headers["x-content-sha256"])
    status, headers, _ = d.request("POST", path, b"")
    check(status == 405 and headers.get("allow") == "GET, HEAD", "POST result.h5 Allow %r" % headers)

    same_as_sql(d, land["id"], "summaries", "landscape_summaries")
    same_as_sql(d, sweep["id"], "summaries", "dem_sweep_summaries")
    angles = same_as_sql(d, sweep["id"], "angles", "dem_sweep_angles")
    check(len(angles) - 1 == len(res["angles"]), "one angles row per angle")
    bins = same_as_sql(d, sweep["id"], "profiles", "dem_sweep_bins")
    check(len(bins) - 1 == sum(len(a["profile"]["z_m"]) for a in res["angles"]), "one row per bin")
    status, headers, data = d.request("HEAD", "/v1/jobs/%d/result.csv?table=angles" % sweep["id"])
    check(status == 200 and data == b"", "HEAD result.csv -> %d" % status)

    def error(query, want_status, want_field, words):
        status, body, _ = d.get("/v1/jobs/%d/result.csv%s" % (land["id"], query))
        check(status == want_status, "%s -> %d, want %d" % (query, status, want_status))
        err = body["error"]
        check(err.get("field") == want_field, "%s field %r" % (query, err))
        for w in words:
            check(w in err["message"], "%s: %r lacks %r" % (query, err["message"], w))
    error("?table=nosuch", 404, "table", ["nosuch", "summaries, angles, profiles"])
    error("?table=angles", 409, "table", ["landscape", "angles", "dem_sweep"])
    error("?table=profiles", 409, "table", ["profiles"])
    error("", 422, "table", ["required"])
    error("?table=angles&x=1", 422, "x", ["unknown query parameter"])
    error("?table=dem_sweep_angles;--", 404, "table", ["dem_sweep_angles;--"])

    other = d.add_user("other")
    for p in ("/v1/jobs/%d/result.csv?table=summaries" % land["id"], path):
        check(d.get(p, token=other)[0] == 404, "another user's %s is 404" % p)
    status, _, _ = d.request("GET", path, headers={"Range": "bytes=0-1"}, token=other)
    check(status == 404, "another user's range request is 404, not 206")


def test(binary, openapi, examples):
    with_daemon(binary, lambda d: exports(d, openapi, examples))


if __name__ == "__main__":
    main(test)
