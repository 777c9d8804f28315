/*
** fetch: `creepctl fetch ID [-o FILE] [--format h5|csv --table T|
** lammps-data|dump --theta DEG [--perturbation M]]`.
**
** The HDF5 result streams into FILE.part beside FILE, is checked against
** the server's Content-Length and X-Content-SHA256 (the whole file's),
** fsynced and renamed onto FILE: an interrupted, short or corrupt download
** never leaves a file under the name a user (or a script) will open.  An
** interrupted download keeps FILE.part, and the same command resumes it
** with a Range request; a flock on FILE.part keeps two fetches from
** writing it at once.  A sweep angle's LAMMPS data file or dump
** (server/api_final_state.c) is written the same each time and comes with
** its checksum: fetched the same way.  CSV exports (server/api_export.c)
** are small and carry no checksum: they are fetched whole, through the
** same temporary file.
*/
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "commands.h"
#include "exit_codes.h"
#include "format.h"
#include "sha256.h"

typedef struct part {
  char path[4096];
  FILE *f;
  long long have; /* bytes already there: where a resume starts */
} part;

/* FILE.part, opened for writing without truncating it and locked. */
static int open_part(const char *final, int resumable, part *p) {
  if (snprintf(p->path, sizeof p->path, "%s.part", final) >= (int)sizeof p->path) {
    errno = ENAMETOOLONG;
    return -1;
  }
  int fd = open(p->path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) return -1;
  struct stat st;
  if (flock(fd, LOCK_EX | LOCK_NB) != 0 || fstat(fd, &st) != 0 ||
      (!resumable && ftruncate(fd, 0) != 0)) {
    int e = errno == EWOULDBLOCK ? EBUSY : errno;
    close(fd);
    errno = e;
    return -1;
  }
  p->have = resumable ? (long long)st.st_size : 0;
  p->f = fdopen(fd, "r+b");
  if (!p->f || fseeko(p->f, (off_t)p->have, SEEK_SET) != 0) {
    if (p->f) fclose(p->f);
    else close(fd);
    return -1;
  }
  return 0;
}

/* Drops the partial file (a refused, corrupt or empty download). */
static void drop_part(part *p) {
  unlink(p->path);
  fclose(p->f);
}

static int commit(part *p, const char *final) {
  if (fflush(p->f) != 0 || fsync(fileno(p->f)) != 0) return -1;
  return rename(p->path, final);
}

/* The server's answer: CTL_EXIT_OK when the body is all there, else the
** exit status (the message printed). */
static int check_download(ctl_ctx *ctx, const ctl_response *resp, long long from) {
  if (resp->status < 200 || resp->status >= 300) {
    ctl_format_http_error(ctx->client.err, resp->status, resp->body, resp->len);
    return CTL_EXIT_HTTP;
  }
  if (resp->status == 206 && resp->range_first != from) {
    fprintf(ctx->client.err, "creepctl: asked for bytes from %lld, got a range from %lld\n",
            from, resp->range_first);
    return CTL_EXIT_LOCAL;
  }
  if (resp->content_length >= 0 && resp->content_length != resp->bytes_written) {
    fprintf(ctx->client.err, "creepctl: download short: %lld of %lld bytes\n",
            resp->bytes_written, resp->content_length);
    return CTL_EXIT_CONNECT;
  }
  return CTL_EXIT_OK;
}

/* The file against the server's digest; CTL_EXIT_OK or CTL_EXIT_LOCAL. */
static int check_sha256(ctl_ctx *ctx, part *p, const char *want) {
  char got[65];
  if (fflush(p->f) != 0 || sha256_file_hex(p->path, got) != 0) {
    fprintf(ctx->client.err, "creepctl: cannot read back %s: %s\n", p->path, strerror(errno));
    return CTL_EXIT_LOCAL;
  }
  if (!want[0]) {
    fprintf(ctx->client.err, "creepctl: the server sent no X-Content-SHA256 to check\n");
    return CTL_EXIT_LOCAL;
  }
  if (strcmp(got, want) != 0) {
    fprintf(ctx->client.err, "creepctl: checksum mismatch: the file has sha256 %s, the server "
            "says %s; the partial download was removed, fetch again\n", got, want);
    return CTL_EXIT_LOCAL;
  }
  return CTL_EXIT_OK;
}

/* One GET from p->have on; a 416 to a resume whose part is already the
** whole file counts as done, any other 416 starts over once. */
static int download(ctl_ctx *ctx, const char *path, part *p, ctl_response *resp) {
  char err[1024];
  for (int attempt = 0; attempt < 2; attempt++) {
    long long from = p->have;
    ctl_http_rc rc = ctl_http_download_from(ctx->client.http, path, from, p->f, resp, err,
                                            sizeof err);
    if (rc != CTL_HTTP_OK) {
      fprintf(ctx->client.err, "creepctl: %s\n", err);
      return rc == CTL_HTTP_ELOCAL ? CTL_EXIT_LOCAL : CTL_EXIT_CONNECT;
    }
    if (resp->status == 416 && from > 0 && resp->total_size == from) return CTL_EXIT_OK;
    if (resp->status != 416 || from == 0) return check_download(ctx, resp, from);
    ctl_response_free(resp);
    if (fflush(p->f) != 0 || ftruncate(fileno(p->f), 0) != 0 || fseeko(p->f, 0, SEEK_SET) != 0)
      return CTL_EXIT_LOCAL;
    p->have = 0;
  }
  return CTL_EXIT_LOCAL;
}

static int fetch_into(ctl_ctx *ctx, const char *path, const char *final, int checked) {
  part p;
  if (open_part(final, checked, &p) < 0) {
    fprintf(ctx->client.err, "creepctl: cannot write %s.part: %s\n", final,
            errno == EBUSY ? "another fetch is writing it" : strerror(errno));
    return CTL_EXIT_LOCAL;
  }
  long long resumed_at = p.have;
  ctl_response resp;
  int code = download(ctx, path, &p, &resp);
  long long size = (long long)ftello(p.f);
  if (code == CTL_EXIT_OK && checked) code = check_sha256(ctx, &p, resp.sha256);
  ctl_response_free(&resp);
  if (code == CTL_EXIT_CONNECT && checked && size > 0) {
    fprintf(ctx->client.err, "creepctl: %lld bytes kept in %s: the same command resumes "
            "the download\n", size, p.path);
    fclose(p.f);
    return code;
  }
  if (code != CTL_EXIT_OK) {
    drop_part(&p);
    return code;
  }
  if (commit(&p, final) != 0) {
    fprintf(ctx->client.err, "creepctl: cannot write %s: %s\n", final, strerror(errno));
    drop_part(&p);
    return CTL_EXIT_LOCAL;
  }
  fclose(p.f);
  if (!checked) fprintf(ctx->out, "wrote %s (%lld bytes)\n", final, size);
  else if (resumed_at > 0)
    fprintf(ctx->out, "wrote %s (%lld bytes, resumed at byte %lld, sha256 checked)\n", final,
            size, resumed_at);
  else fprintf(ctx->out, "wrote %s (%lld bytes, sha256 checked)\n", final, size);
  return CTL_EXIT_OK;
}

int ctl_cmd_fetch(ctl_ctx *ctx) {
  const ctl_args *a = ctx->args;
  char dflt[128], path[256];
  int csv = a->format && strcmp(a->format, "csv") == 0;
  int lammps = a->format && (!strcmp(a->format, "lammps-data") || !strcmp(a->format, "dump"));
  if (lammps) {
    const char *ext = strcmp(a->format, "dump") == 0 ? "dump" : "data";
    const char *amp = a->perturbation ? a->perturbation : "0";
    snprintf(path, sizeof path, "/v1/jobs/%lld/final.%s?theta_deg=%s&perturbation_m=%s", a->id,
             ext, a->theta, amp);
    snprintf(dflt, sizeof dflt, "job-%lld-theta%s-A%s.%s", a->id, a->theta, amp, ext);
  } else if (csv) {
    snprintf(path, sizeof path, "/v1/jobs/%lld/result.csv?table=%s", a->id, a->table);
    snprintf(dflt, sizeof dflt, "job-%lld-%s.csv", a->id, a->table);
  } else {
    snprintf(path, sizeof path, "/v1/jobs/%lld/result.h5", a->id);
    snprintf(dflt, sizeof dflt, "job-%lld.h5", a->id);
  }
  return fetch_into(ctx, path, a->output ? a->output : dflt, !csv);
}
