/*
** api_files: the answer of a route that serves a stored file (result.h5, a
** packing's .h5, a job's exports): the whole file (200), one byte range of
** it (206, Range: bytes=FIRST-LAST, FIRST- or -SUFFIX) or 416 when the
** range is malformed, not a single range or past the end, always with
** Accept-Ranges: bytes and the whole file's X-Content-SHA256 (a client
** resuming a download checks the file it has assembled).  HEAD gets the
** same headers without the body (libmicrohttpd drops it).
*/
#ifndef CREEPD_API_FILES_H
#define CREEPD_API_FILES_H

#include "api.h"

/* Opens path and fills rs with its answer, content_type, disposition
** (a filename) and sha256 (may be ""); what names the file in a 500. */
void api_file_answer(const api_request *rq, const char *path, const char *content_type,
                     const char *filename, const char *sha256, const char *what,
                     api_response *rs);

/* Parses a Range header against a file of size bytes: 1 with [*first,
** *last] (inclusive), 0 when there is none (answer the whole file), -1 when
** it cannot be served (416).  (tests/server/test_api.c checks it.) */
int api_range_parse(const char *header, uint64_t size, uint64_t *first, uint64_t *last);

#endif
