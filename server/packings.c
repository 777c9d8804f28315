/*
** packings: validation, storage and lookup of DEM packings (see packings.h).
*/
#include "packings.h"

#include <ctype.h>
#include <stdarg.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "auth.h"
#include "dem.h"
#include "h5util.h"
#include "log.h"
#include "job_runner.h"
#include "packing_sandbox.h"
#include "sha256.h"
#include "text_number.h"
#include "timeutil.h"

#define FIELD "body"
/* A LAMMPS Atoms line ("id type diameter density x y z") is longer than
** this, so a header declaring more atoms than size / this is a lie. */
#define MIN_ATOM_LINE_BYTES 14
/* An HDF5 packing declaring more grains than its size allows
** (DEM_PACKING_H5_MIN_GRAIN_BYTES, dem.h) holds unwritten or fabricated
** datasets (a 5.5 KB file declaring millions once became a 640 MB stored
** packing); said here in the body's words before the reader says it. */
#define MIN_H5_GRAIN_BYTES DEM_PACKING_H5_MIN_GRAIN_BYTES

static char data_dir_g[1024];
static long long max_grains_g = 5000000;
static atomic_uint upload_seq;

void packings_set_max_grains(long long max_grains) {
  if (max_grains > 0) max_grains_g = max_grains;
}

/* The packings stored before the side_walls column (migration 16), read
** from their own (canonical) files: every id and kind first, then the
** updates, so that no row is changed under the open query. */
typedef struct walls_found {
  size_t n, cap;
  int64_t *id;
  dem_walls_kind *walls;
  int out_of_memory;
} walls_found;

static void note_walls(void *user, const store_packing *p) {
  walls_found *w = user;
  char abs[1400];
  packings_abs_path(p, abs, sizeof abs);
  dem_walls_kind walls;
  cr_error err;
  cr_error_clear(&err);
  if (dem_packing_read_walls_h5(abs, &walls, &err) != 0) {
    /* kept NULL (answered null) rather than guessed */
    log_warn(0, "packings: side_walls of %s not known: %s", p->path, err.message);
    return;
  }
  if (w->n == w->cap) {
    size_t cap = w->cap ? 2 * w->cap : 64;
    int64_t *id = realloc(w->id, cap * sizeof *id);
    if (id) w->id = id;
    dem_walls_kind *k = id ? realloc(w->walls, cap * sizeof *k) : NULL;
    if (k) w->walls = k;
    if (!id || !k) {
      w->out_of_memory = 1;
      return;
    }
    w->cap = cap;
  }
  w->id[w->n] = p->id;
  w->walls[w->n++] = walls;
}

static void fill_side_walls(void) {
  walls_found w = {0};
  int filled = 0;
  if (store_packings_without_walls(note_walls, &w) >= 0)
    for (size_t k = 0; k < w.n; k++)
      filled += store_packing_set_walls(w.id[k], dem_walls_kind_name(w.walls[k])) == 0;
  if (w.out_of_memory) log_warn(0, "packings: out of memory recording older side_walls");
  if (filled) log_info(0, "packings: side_walls recorded for %d older packing(s)", filled);
  free(w.id);
  free(w.walls);
}

int packings_init(const char *data_dir, long long max_grains) {
  snprintf(data_dir_g, sizeof data_dir_g, "%s", data_dir);
  packings_set_max_grains(max_grains);
  char dir[1200];
  snprintf(dir, sizeof dir, "%s/packings", data_dir);
  if (cr_mkdir_p(dir) < 0) return -1;
  int n = result_remove_stale_tmp(dir);
  if (n > 0) log_info(0, "packings: removed %d temporary file(s) of interrupted uploads", n);
  fill_side_walls();
  return 0;
}

/* Does ct start with type, followed by nothing or parameters? */
static int media_is(const char *ct, const char *type) {
  while (*ct == ' ') ct++;
  size_t n = strlen(type);
  if (strncasecmp(ct, type, n) != 0) return 0;
  ct += n;
  while (*ct == ' ' || *ct == '\t') ct++;
  return *ct == '\0' || *ct == ';';
}

packing_format packings_content_format(const char *ct) {
  if (!ct) return PACKING_FORMAT_NONE;
  if (media_is(ct, "text/plain") || media_is(ct, "application/x-lammps-data"))
    return PACKING_LAMMPS;
  if (media_is(ct, "application/x-hdf5")) return PACKING_HDF5;
  return PACKING_FORMAT_NONE;
}

int packings_upload_open(char *path, size_t n) {
  unsigned k = atomic_fetch_add(&upload_seq, 1);
  int w = snprintf(path, n, "%s/packings/upload.tmp.%ld.%u", data_dir_g, (long)getpid(), k);
  if (w < 0 || (size_t)w >= n) return -1;
  return open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0640);
}

void packings_abs_path(const store_packing *p, char *out, size_t n) {
  snprintf(out, n, "%s/%s", data_dir_g, p->path);
}

/* ---- reading and checking ------------------------------------------- */

static int has_hdf5_signature(const char *path) {
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  unsigned char buf[8];
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  size_t got = fread(buf, 1, sizeof buf, f);
  fclose(f);
  return got == sizeof buf && memcmp(buf, sig, sizeof sig) == 0;
}

/* Whether p, after spaces, is word followed by nothing or a space. */
static int is_word(const char *p, const char *word) {
  while (*p == ' ' || *p == '\t') p++;
  size_t n = strlen(word);
  return strncmp(p, word, n) == 0 && (p[n] == '\0' || isspace((unsigned char)p[n]));
}

/* The "N atoms" of a LAMMPS data header and the largest atom id of its
** Atoms section, found before the reader allocates: it sizes its tables by
** both, so a file that declares 10^9 atoms, or names one atom 10^9, must
** be refused here.  *natoms = -1 if the header has none. */
static void lammps_precheck(const char *path, long long *natoms, long long *max_id) {
  *natoms = -1;
  *max_id = 0;
  FILE *f = fopen(path, "r");
  if (!f) return;
  char line[512];
  int lineno = 0, in_atoms = 0, in_header = 1;
  while (fgets(line, sizeof line, f)) {
    lineno++;
    char *t = line;
    while (*t == ' ' || *t == '\t') t++;
    long long v;
    if (lineno > 1 && isalpha((unsigned char)*t)) { /* a section title */
      in_header = 0;
      in_atoms = strncmp(t, "Atoms", 5) == 0;
      continue;
    }
    /* a number beyond 64 bits is skipped: the reader names its line */
    const char *p = t;
    if (in_header && lineno > 1 && isdigit((unsigned char)*t) &&
        cr_text_ll(&p, 0, LLONG_MAX, &v) == CR_TEXT_OK && is_word(p, "atoms"))
      *natoms = v;
    else if (in_atoms && cr_text_ll(&p, LLONG_MIN, LLONG_MAX, &v) == CR_TEXT_OK && v > *max_id)
      *max_id = v;
    if (!strchr(line, '\n')) { /* a line longer than the buffer: skip its rest */
      int c;
      while ((c = fgetc(f)) != EOF && c != '\n') {}
    }
  }
  fclose(f);
}

static long long hdf5_declared_grains(const char *path) {
  long long n = -1;
  cr_h5_lock();
  hid_t f = cr_h5_open_read(path);
  if (f >= 0) {
    hid_t g = H5Gopen2(f, "packing", H5P_DEFAULT);
    if (g >= 0) {
      if (cr_h5_read_attr_int(g, "n_grains", &n) < 0) n = -1;
      H5Gclose(g);
    }
    H5Fclose(f);
  }
  cr_h5_unlock();
  return n;
}

/* The reader's message without the server's temporary path in it. */
static void set_reader_error(cr_error *err, const char *path, const char *what,
                             const cr_error *mine) {
  char text[sizeof mine->message];
  const char *m = mine->message;
  const char *colon = strstr(m, ": ");
  if (mine->field[0] && colon && strncmp(m, mine->field, (size_t)(colon - m)) == 0)
    m = colon + 2; /* drop the reader's own "params.packing...: " */
  size_t used = 0, plen = strlen(path);
  while (*m && used + 8 < sizeof text) {
    if (plen && strncmp(m, path, plen) == 0) {
      used += (size_t)snprintf(text + used, sizeof text - used, "the body");
      m += plen;
    } else {
      text[used++] = *m++;
    }
  }
  text[used] = '\0';
  cr_error_set(err, CR_EINVAL, FIELD, "not a usable %s: %s", what, text);
}

/* The physical rules (dem_packing_check, as every use applies them) with
** the radius range an HDF5 packing's summary declares, then the figures of
** the row; refuses what no sweep could run from. */
static int check_state(const dem_state *s, const dem_packing_rules *rules,
                       store_packing *p, cr_error *err) {
  if (s->n == 0) return cr_error_set(err, CR_EINVAL, FIELD, "the packing has no grains");
  if (dem_packing_check(s, rules, FIELD, err)) return -1;
  double d_min = INFINITY, d_max = 0, sum_d = 0;
  long long mobile = 0;
  for (size_t i = 0; i < s->n; i++) {
    double d = 2 * s->radius[i];
    if (d < d_min) d_min = d;
    if (d > d_max) d_max = d;
    if (s->type[i] != DEM_TYPE_FROZEN) {
      mobile++;
      sum_d += d;
    }
  }
  if (mobile == 0)
    return cr_error_set(err, CR_EINVAL, FIELD,
                        "the packing has no mobile grains (every grain is type %d, the "
                        "frozen base)", DEM_TYPE_FROZEN);
  p->grains = (long long)s->n;
  p->mobile_grains = mobile;
  memcpy(p->box_lo_m, s->lo, sizeof p->box_lo_m);
  memcpy(p->box_hi_m, s->hi, sizeof p->box_hi_m);
  p->d_min_m = d_min;
  p->d_max_m = d_max;
  p->d_mean_m = sum_d / (double)mobile;
  return 0;
}

/* A body that is not a usable packing: 422 on "body". */
static int refuse(cr_error *err, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int refuse(cr_error *err, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  cr_error_vset(err, CR_EINVAL, FIELD, fmt, ap);
  va_end(ap);
  return -1;
}

/* The grains, and what the packing was built for in y: an HDF5 packing
** says so in its side_walls attribute (none when absent); a LAMMPS data
** file cannot, and counts as periodic, as the sweep reads it. */
static int read_packing(const char *path, packing_format fmt, long long size,
                        dem_state *s, dem_walls_kind *walls, dem_packing_rules *rules,
                        cr_error *err) {
  const char *what = fmt == PACKING_HDF5 ? "HDF5 packing" : "LAMMPS data file";
  int h5 = has_hdf5_signature(path);
  if (fmt == PACKING_HDF5 && !h5)
    return refuse(err,
                        "Content-Type says HDF5 but the body is not an HDF5 file");
  if (fmt == PACKING_LAMMPS && h5)
    return refuse(err,
                        "the body is an HDF5 file; send it as application/x-hdf5");
  long long declared = -1, max_id = 0;
  if (h5) declared = hdf5_declared_grains(path);
  else lammps_precheck(path, &declared, &max_id);
  if (h5 && declared < 0)
    return refuse(err,
                        "not a usable HDF5 packing: no /packing group with an n_grains "
                        "attribute (write it with creepd, or send a LAMMPS data file)");
  long long most = max_grains_g;
  long long per_grain = h5 ? MIN_H5_GRAIN_BYTES : MIN_ATOM_LINE_BYTES;
  if (size / per_grain < most) most = size / per_grain;
  if (declared > most)
    return refuse(err,
                        "the %s declares %lld grains; at most %lld are accepted%s", what,
                        declared, most,
                        declared > max_grains_g ? " (sweep_max_grains)" : " in a body this size");
  /* Sparse ids are fine, absurd ones are not (the reader indexes by id). */
  long long id_bound = 16 * (declared > 0 ? declared : 1) + 1000000;
  if (max_id > id_bound)
    return refuse(err,
                        "atom id %lld is too large for %lld atoms (at most %lld)", max_id,
                        declared, id_bound);
  cr_error mine;
  cr_error_clear(&mine);
  *walls = DEM_WALLS_NONE;
  int rc = h5 ? dem_packing_read_h5(path, s, &mine) : dem_lammps_data_read(path, s, &mine);
  if (rc == 0 && h5 && dem_packing_read_walls_h5(path, walls, &mine) != 0) {
    dem_state_free(s);
    rc = -1;
  }
  dem_packing_rules_default(rules);
  dem_packing_summary declared_sum;
  cr_error no_summary = {0};
  if (rc == 0 && h5 && dem_packing_read_summary_h5(path, &declared_sum, &no_summary) == 0) {
    rules->r_min_m = declared_sum.r_min_m;
    rules->r_max_m = declared_sum.r_max_m;
  }
  if (rc != 0) {
    set_reader_error(err, path, what, &mine);
    return -1;
  }
  return 0;
}

/* Size and SHA-256 of a stored file. */
static int file_facts(const char *path, store_packing *p, cr_error *err) {
  struct stat st;
  if (stat(path, &st) < 0 || sha256_file_hex(path, p->sha256) < 0)
    return cr_error_set(err, CR_EIO, NULL, "cannot read back %s: %s", path, strerror(errno));
  p->bytes = (long long)st.st_size;
  return 0;
}

typedef struct place_ctx {
  const char *tmp;
} place_ctx;

/* store_place_fn: the checked file takes the name of its id. */
static int place_upload(void *user, int64_t id, store_packing *p) {
  place_ctx *pc = user;
  char idtext[PACKING_ID_MAX], final[1400];
  store_packing_id_text(id, idtext);
  snprintf(p->path, sizeof p->path, "packings/%s.h5", idtext);
  packings_abs_path(p, final, sizeof final);
  if (cr_file_commit(pc->tmp, final) < 0) {
    log_error(0, "packings: cannot commit %s: %s", final, strerror(errno));
    return -1;
  }
  return 0;
}

int packings_read_upload(const char *in, packing_format fmt, dem_state *s,
                         dem_walls_kind *walls, dem_packing_rules *rules, cr_error *err) {
  memset(s, 0, sizeof *s);
  struct stat st;
  if (stat(in, &st) < 0)
    return cr_error_set(err, CR_EIO, NULL, "upload vanished: %s", strerror(errno)), -1;
  if (st.st_size == 0) return refuse(err, "the body is empty");
  if (read_packing(in, fmt, (long long)st.st_size, s, walls, rules, err) < 0) return -1;
  store_packing figures;
  if (check_state(s, rules, &figures, err) == 0) return 0;
  dem_state_free(s);
  return -1;
}

int packings_write_canonical(const dem_state *s, dem_walls_kind walls,
                             const dem_packing_rules *rules, const char *out,
                             store_packing *p, cr_error *err) {
  if (check_state(s, rules, p, err) < 0) return -1;
  snprintf(p->side_walls, sizeof p->side_walls, "%s", dem_walls_kind_name(walls));
  /* Rewritten, not kept as sent: the stored file is exactly a packing
  ** (nothing else an HDF5 upload may carry), whatever came in, and the
  ** side walls it was built for, which decide the sweeps it may start
  ** (a walled one uploaded as periodic would be refused under its walls). */
  return dem_packing_write_h5_walls(out, s, walls, err) != 0 ? -1 : 0;
}

int packings_convert(const char *in, packing_format fmt, const char *out,
                     store_packing *p, cr_error *err) {
  dem_state s;
  dem_walls_kind walls;
  dem_packing_rules rules;
  if (packings_read_upload(in, fmt, &s, &walls, &rules, err) < 0) return -1;
  int rc = packings_write_canonical(&s, walls, &rules, out, p, err);
  dem_state_free(&s);
  return rc;
}

/* The figures of a packing creepd wrote (a canonical file): read back and
** checked as every use checks it. */
static int describe_file(const char *path, const char *what, store_packing *p,
                         cr_error *err) {
  dem_state s;
  cr_error mine;
  cr_error_clear(&mine);
  if (dem_packing_read_h5(path, &s, &mine) != 0)
    return cr_error_set(err, CR_EIO, NULL, "cannot read %s: %s", what, mine.message), -1;
  dem_packing_rules rules;
  dem_packing_rules_default(&rules);
  int rc = check_state(&s, &rules, p, err);
  dem_state_free(&s);
  if (rc != 0) return rc;
  dem_walls_kind walls;
  if (dem_packing_read_walls_h5(path, &walls, &mine) != 0) {
    cr_error_set(err, CR_EIO, NULL, "cannot read %s: %s", what, mine.message);
    return -1;
  }
  snprintf(p->side_walls, sizeof p->side_walls, "%s", dem_walls_kind_name(walls));
  return 0;
}

/* The upload as a canonical packing at tmp, with its figures in *p.  An
** HDF5 body is read by a child under limits when the daemon runs
** (packing_sandbox.h), whose answer is grains on a pipe, never a file to
** parse: the daemon checks them and writes tmp itself. */
static int convert_upload(const char *path, packing_format fmt, const char *tmp,
                          store_packing *p, cr_error *err) {
  if (fmt != PACKING_HDF5 || !packing_sandbox_enabled())
    return packings_convert(path, fmt, tmp, p, err);
  dem_state s;
  dem_walls_kind walls;
  dem_packing_rules rules;
  if (packing_sandbox_read(path, &s, &walls, &rules, err) < 0) return -1;
  int rc = packings_write_canonical(&s, walls, &rules, tmp, p, err);
  dem_state_free(&s);
  return rc;
}

int packings_ingest(const char *path, packing_format fmt, int64_t owner_id,
                    store_packing *out, cr_error *err) {
  memset(out, 0, sizeof *out);
  out->owner_id = owner_id;
  char canon[1200], tmp[1400];
  snprintf(canon, sizeof canon, "%s/packings/new.h5", data_dir_g);
  if (cr_tmp_path_for(canon, tmp, sizeof tmp) < 0)
    return cr_error_set(err, CR_EIO, NULL, "data directory path too long"), -1;
  int rc = convert_upload(path, fmt, tmp, out, err);
  if (rc == 0) rc = file_facts(tmp, out, err);
  if (rc == 0) {
    snprintf(out->source, sizeof out->source, "upload");
    snprintf(out->format, sizeof out->format, "%s",
             fmt == PACKING_HDF5 ? "hdf5" : "lammps-data");
    place_ctx pc = {tmp};
    if (store_packing_insert(out, place_upload, &pc) < 0)
      rc = cr_error_set(err, CR_EIO, NULL, "could not store the packing");
  }
  unlink(tmp); /* gone already if placed */
  return rc == 0 ? 0 : -1;
}

int packings_describe(const char *rel_path, store_packing *out, cr_error *err) {
  memset(out, 0, sizeof *out);
  snprintf(out->path, sizeof out->path, "%s", rel_path);
  char abs[1400];
  packings_abs_path(out, abs, sizeof abs);
  int rc = describe_file(abs, rel_path, out, err);
  if (rc == 0) rc = file_facts(abs, out, err);
  snprintf(out->source, sizeof out->source, "sweep");
  snprintf(out->format, sizeof out->format, "hdf5");
  return rc == 0 ? 0 : -1;
}

/* ---- lookup and JSON ------------------------------------------------ */

int packings_resolve(const char *id_text, char *path, size_t path_size,
                     cr_error *err) {
  static const char field[] = "params.packing.id";
  int64_t id;
  store_packing p;
  if (!store_packing_id_parse(id_text, strlen(id_text), &id))
    return cr_error_set(err, CR_EINVAL, field,
                        "\"%.64s\" is not a packing id (ids look like pk-0001)", id_text), -1;
  int found = store_packing_get(id, &p);
  if (found < 0) return cr_error_set(err, CR_EINTERNAL, field, "cannot read the packings"), -1;
  /* Another user's packing is answered as if absent (auth.h). */
  const user_info *who = auth_current();
  if (found == 1 && who && !auth_can_read(who, p.owner_id, 0)) found = 0;
  if (found == 0)
    return cr_error_set(err, CR_EINVAL, field,
                        "no packing with id \"%.64s\" (POST /v1/packings uploads one)",
                        id_text), -1;
  packings_abs_path(&p, path, path_size);
  if (access(path, R_OK) != 0) {
    log_error(0, "packings: %s of %s: %s", p.path, id_text, strerror(errno));
    return cr_error_set(err, CR_EINTERNAL, field, "the file of packing %s is missing",
                        id_text), -1;
  }
  return 0;
}

static json_t *vec3(const double v[3]) { return json_pack("[f,f,f]", v[0], v[1], v[2]); }

json_t *packing_to_json(const store_packing *p) {
  char idtext[PACKING_ID_MAX], self[64], h5[64], created[32];
  store_packing_id_text(p->id, idtext);
  snprintf(self, sizeof self, "/v1/packings/%s", idtext);
  snprintf(h5, sizeof h5, "%s.h5", self);
  time_format_rfc3339(p->created_at_ms, created);
  json_t *box = json_pack("{s:o, s:o, s:f, s:f, s:f}", "lo_m", vec3(p->box_lo_m), "hi_m",
                          vec3(p->box_hi_m), "L_x_m", p->box_hi_m[0] - p->box_lo_m[0],
                          "L_y_m", p->box_hi_m[1] - p->box_lo_m[1], "L_z_m",
                          p->box_hi_m[2] - p->box_lo_m[2]);
  return json_pack("{s:s, s:s, s:o, s:s, s:I, s:I, s:o, s:o, s:f, s:f, s:f, s:I, s:s, s:s, "
                   "s:{s:s, s:s}}",
                   "id", idtext, "source", p->source, "job_id",
                   p->job_id > 0 ? json_integer(p->job_id) : json_null(), "format",
                   p->format, "grains", (json_int_t)p->grains, "mobile_grains",
                   (json_int_t)p->mobile_grains, "side_walls",
                   p->side_walls[0] ? json_string(p->side_walls) : json_null(),
                   "box", box ? box : json_null(),
                   "d_min_m", p->d_min_m, "d_max_m", p->d_max_m, "d_mean_m", p->d_mean_m,
                   "bytes", (json_int_t)p->bytes, "sha256", p->sha256, "created_at",
                   created, "links", "self", self, "h5", h5);
}
