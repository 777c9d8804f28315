/*
** packing_sandbox: HDF5 uploads read in a child under limits (see
** packing_sandbox.h).  The child's answer on its stdout is the grains it
** read and checked, or its refusal, as a packing_wire stream
** (engine/dem/packing_wire.h), which the parent reads within the same
** limits of bytes and grains.
*/
#include "packing_sandbox.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "h5util.h"
#include "lammps_proc.h"
#include "log.h"
#include "packing_wire.h"
#include "packings.h"
#include "sandbox_confine.h"
#include "timeutil.h"

#if defined(__SANITIZE_ADDRESS__)
#define SANDBOX_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SANDBOX_ASAN 1
#endif
#endif

#define FIELD "body"
/* How often the parent looks at the child's memory and the clock. */
#define WATCH_MS 20
/* What one read of the child's pipe takes. */
#define PIPE_CHUNK (1 << 16)

extern char **environ;

static char exe_g[1024];
static packing_sandbox_limits lim_g;
static char **env_g; /* the child's environment under ASan; else environ */

/* Under ASan an address-space limit cannot work (the shadow memory alone
** reserves terabytes): the child is bounded by the parent's watch on its
** resident memory instead, and, like glibc under RLIMIT_AS, gets NULL for
** a single allocation beyond the limit rather than an ASan abort.  And
** CREEPD_SANDBOX_LSAN_OPTIONS, when set, becomes the child's LSAN_OPTIONS
** (only the child's): the tests suppress HDF5's own leak on corrupt object
** headers there (tests/fuzz/lsan-hdf5.supp) and nowhere in the daemon,
** which reads no uploaded HDF5 byte. */
static int child_environment(void) {
#ifdef SANDBOX_ASAN
  static char asan_options_g[2048], lsan_options_g[2048];
  const char *lsan = getenv("CREEPD_SANDBOX_LSAN_OPTIONS");
  size_t n = 0;
  while (environ && environ[n]) n++;
  free(env_g); /* enabled again (the unit test) */
  env_g = calloc(n + 3, sizeof *env_g);
  if (!env_g) return -1;
  size_t k = 0;
  const char *asan = "";
  for (size_t i = 0; i < n; i++) {
    if (strncmp(environ[i], "ASAN_OPTIONS=", 13) == 0) asan = environ[i] + 13;
    else if (!(lsan && strncmp(environ[i], "LSAN_OPTIONS=", 13) == 0)) env_g[k++] = environ[i];
  }
  /* a suppression matches the allocation's stack, and libhdf5 has no frame
  ** pointers: with one, the slow unwinder, 8 frames deep (deeper makes
  ** the library's unbounded allocations too slow to reach the limit) */
  snprintf(asan_options_g, sizeof asan_options_g,
           "ASAN_OPTIONS=%s%sallocator_may_return_null=1:max_allocation_size_mb=%zu%s", asan,
           asan[0] ? ":" : "", lim_g.max_bytes >> 20, lsan ? ":fast_unwind_on_malloc=0:malloc_context_size=8" : "");
  env_g[k++] = asan_options_g;
  if (lsan) {
    snprintf(lsan_options_g, sizeof lsan_options_g, "LSAN_OPTIONS=%s", lsan);
    env_g[k++] = lsan_options_g;
  }
  env_g[k] = NULL;
#endif
  return 0;
}

int packing_sandbox_enable(const char *exe, const packing_sandbox_limits *lim) {
  snprintf(exe_g, sizeof exe_g, "%s", exe);
  lim_g = *lim;
  int abi = sandbox_confine_landlock_abi();
  if (abi > 0)
    log_info(0, "packings: HDF5 uploads are read in children confined by seccomp and "
             "Landlock (ABI %d: the upload is the only file they may open)", abi);
  else
    log_warn(0, "packings: this kernel has no Landlock: HDF5 uploads are read in children "
             "confined by seccomp only (they may still open other files read-only)");
  return child_environment();
}

int packing_sandbox_enabled(void) { return exe_g[0] != '\0'; }

/* ---- the parent ----------------------------------------------------- */

typedef enum { STOP_NONE, STOP_TIME, STOP_MEMORY } stop_cause;

static long long resident_bytes(pid_t pid) {
  char path[64];
  snprintf(path, sizeof path, "/proc/%ld/statm", (long)pid);
  FILE *f = fopen(path, "r");
  long long size = 0, rss = 0;
  if (!f) return 0;
  if (fscanf(f, "%lld %lld", &size, &rss) != 2) rss = 0;
  fclose(f);
  return rss * sysconf(_SC_PAGESIZE);
}

static int spawn_child(const char *in, int out_fd, pid_t *pid) {
  char bytes[32], secs[32], grains[32], parent[32];
  snprintf(bytes, sizeof bytes, "%zu", lim_g.max_bytes);
  snprintf(secs, sizeof secs, "%g", lim_g.timeout_s);
  snprintf(grains, sizeof grains, "%lld", lim_g.max_grains);
  snprintf(parent, sizeof parent, "%ld", (long)getpid());
  char *argv[] = {"creepd", "packing-convert", "--max-bytes", bytes, "--timeout-s", secs,
                  "--max-grains", grains, "--parent", parent, (char *)in, NULL};
  posix_spawn_file_actions_t fa;
  posix_spawnattr_t at;
  int rc = posix_spawn_file_actions_init(&fa); /* these return the error number */
  if (rc) return rc;
  if ((rc = posix_spawnattr_init(&at))) {
    posix_spawn_file_actions_destroy(&fa);
    return rc;
  }
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  rc = posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  if (!rc) rc = posix_spawn_file_actions_adddup2(&fa, out_fd, 1);
  if (!rc) rc = posix_spawn_file_actions_addclosefrom_np(&fa, 3);
  /* The daemon blocks its stop signals (signals.c) and ignores SIGPIPE; the
  ** child gets neither, so that SIGXCPU and a kill of its group end it. */
  if (!rc) rc = posix_spawnattr_setflags(&at, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF |
                                                  POSIX_SPAWN_SETPGROUP);
  if (!rc) rc = posix_spawnattr_setsigmask(&at, &none);
  if (!rc) rc = posix_spawnattr_setsigdefault(&at, &all);
  if (!rc) rc = posix_spawnattr_setpgroup(&at, 0);
  if (!rc) rc = posix_spawn(pid, exe_g, &fa, &at, argv, env_g ? env_g : environ);
  posix_spawnattr_destroy(&at);
  posix_spawn_file_actions_destroy(&fa);
  return rc;
}

/* What the pipe gave: the reader of the child's answer, and how its stream
** went (0 open, 1 ended, -1 broken: the reader refused it, in *err). */
typedef struct answer_pipe {
  int fd;
  int state;
  unsigned char *chunk; /* PIPE_CHUNK bytes */
  dem_wire_reader wire;
  cr_error err;
} answer_pipe;

/* Feeds what the pipe holds now to the reader; 0 when it would block. */
static void drain(answer_pipe *a) {
  while (a->state == 0) {
    ssize_t r = read(a->fd, a->chunk, PIPE_CHUNK);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && errno == EAGAIN) return;
    if (r <= 0) {
      a->state = 1;
      return;
    }
    if (dem_wire_reader_feed(&a->wire, a->chunk, (size_t)r, &a->err) < 0) a->state = -1;
  }
}

/* Reads the child's answer until it exits, its deadline passes, its
** memory exceeds the limit or its stream breaks the reader's rules; then
** the child is reaped (killed first if need be). */
static stop_cause watch_child(cr_proc *p, answer_pipe *a) {
  double deadline = time_mono_s() + lim_g.timeout_s, next_look = 0;
  stop_cause cause = STOP_NONE;
  while (!cr_proc_poll(p)) {
    double now = time_mono_s();
    if (now >= deadline) cause = STOP_TIME;
    else if (now >= next_look && resident_bytes(p->pid) > (long long)lim_g.max_bytes)
      cause = STOP_MEMORY;
    if (cause != STOP_NONE || a->state < 0) {
      cr_proc_kill(p, 0);
      break;
    }
    if (now >= next_look) next_look = now + WATCH_MS / 1000.0;
    struct pollfd pfd = {a->fd, POLLIN, 0};
    if (a->state != 0) usleep(WATCH_MS * 1000);
    else if (poll(&pfd, 1, WATCH_MS) > 0) drain(a);
  }
  if (cause == STOP_NONE) drain(a); /* what the child wrote before exiting */
  return cause;
}

static int limit_refusal(stop_cause cause, cr_error *err) {
  double mib = (double)lim_g.max_bytes / (1 << 20);
  if (cause == STOP_TIME)
    return cr_error_set(err, CR_EINVAL, FIELD,
                        "the HDF5 body could not be read within %g s "
                        "(packing_read_timeout_s)", lim_g.timeout_s), -1;
  if (cause == STOP_MEMORY)
    return cr_error_set(err, CR_EINVAL, FIELD,
                        "the HDF5 body could not be read within %.0f MiB of memory "
                        "(packing_read_max_bytes)", mib), -1;
  return cr_error_set(err, CR_EINVAL, FIELD,
                      "the HDF5 body could not be read within %.0f MiB of memory and %g s "
                      "(packing_read_max_bytes, packing_read_timeout_s)", mib,
                      lim_g.timeout_s), -1;
}

/* The child's refusal, in its words and on its field. */
static int child_refusal(const dem_wire_answer *ans, cr_error *err) {
  const cr_error *c = &ans->refusal;
  const char *m = c->message;
  size_t nf = strlen(c->field);
  if (nf && strncmp(m, c->field, nf) == 0 && strncmp(m + nf, ": ", 2) == 0)
    m += nf + 2; /* cr_error_set writes the field again */
  if (ans->out_of_memory) return limit_refusal(STOP_MEMORY, err);
  if (c->code == CR_EINVAL) return cr_error_set(err, CR_EINVAL, c->field, "%s", m), -1;
  return cr_error_set(err, CR_EIO, NULL, "reading the upload: %s", m), -1;
}

/* An answer that broke the stream's rules: the upload subverted its
** reader, or the reader is broken; either way the body is refused. */
static int malformed_answer(const answer_pipe *a, cr_error *err) {
  return cr_error_set(err, CR_EINVAL, FIELD, "the HDF5 body's reader gave no usable answer (%s)",
                      a->err.message), -1;
}

static stop_cause cause_of_exit(const cr_proc *p) {
  int sig = p->signaled ? p->exit_code - 128 : 0;
  if (sig == SIGXCPU || sig == SIGKILL) return STOP_TIME; /* RLIMIT_CPU soft, hard */
  return STOP_NONE;
}

/* The answer of a child that ran to its end: its packing, its refusal, or
** why there is neither. */
static int child_answer(const cr_proc *p, answer_pipe *a, dem_state *s,
                        dem_walls_kind *walls, dem_packing_rules *rules, cr_error *err) {
  dem_wire_answer ans;
  int whole = a->state > 0 && dem_wire_reader_finish(&a->wire, &ans, &a->err) == 0;
  int clean = !p->signaled && p->exit_code == 0;
  if (whole && ans.kind == DEM_WIRE_PACKING && clean) {
    *s = ans.state;
    *walls = ans.walls;
    *rules = ans.rules;
    return 0;
  }
  if (whole && ans.kind == DEM_WIRE_REFUSAL) {
    child_refusal(&ans, err);
    dem_wire_answer_free(&ans);
    return -1;
  }
  if (whole) dem_wire_answer_free(&ans);
  int said = a->wire.got > 0;
  log_warn(0, "packings: an HDF5 upload's reader ended with %s %d%s%s",
           p->signaled ? "signal" : "status", p->signaled ? p->exit_code - 128 : p->exit_code,
           whole ? " after its answer" : said ? ", its answer refused: " : " and no answer",
           whole || !said ? "" : a->err.message);
  if (!p->signaled && (p->exit_code == 127 || p->exit_code == 2))
    return cr_error_set(err, CR_EIO, NULL, "the packing reader could not run"), -1;
  int sig = p->signaled ? p->exit_code - 128 : 0;
  if (sig && cause_of_exit(p) == STOP_NONE)
    return cr_error_set(err, CR_EINVAL, FIELD,
                        "the HDF5 body broke its reader (signal %d; HDF5 1.10.8 fails so on "
                        "some corrupt files): not a usable packing", sig), -1;
  if (said && !whole && clean) return malformed_answer(a, err);
  return limit_refusal(cause_of_exit(p), err);
}

/* The most grains an answer may hold: sweep_max_grains, and no more than
** the upload's bytes can declare (the readers' rule, MIN_H5_GRAIN_BYTES in
** packings.c), so that a child lying about its count cannot make the
** daemon reserve more than the upload's worth. */
static long long answer_max_grains(const char *in) {
  struct stat st;
  long long most = lim_g.max_grains;
  if (stat(in, &st) == 0 && st.st_size / DEM_PACKING_H5_MIN_GRAIN_BYTES < most)
    most = (long long)(st.st_size / DEM_PACKING_H5_MIN_GRAIN_BYTES);
  return most;
}

int packing_sandbox_read(const char *in, dem_state *s, dem_walls_kind *walls,
                         dem_packing_rules *rules, cr_error *err) {
  memset(s, 0, sizeof *s);
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) < 0)
    return cr_error_set(err, CR_EIO, NULL, "pipe: %s", strerror(errno)), -1;
  cr_proc p = {0};
  int e = spawn_child(in, fds[1], &p.pid);
  close(fds[1]);
  if (e != 0) {
    close(fds[0]);
    return cr_error_set(err, CR_EIO, NULL, "cannot start %s packing-convert: %s", exe_g,
                        strerror(e)), -1;
  }
  answer_pipe a = {.fd = fds[0], .chunk = malloc(PIPE_CHUNK)};
  cr_error_clear(&a.err);
  dem_wire_reader_init(&a.wire, lim_g.max_bytes, answer_max_grains(in));
  int rc = -1;
  if (!a.chunk || fcntl(a.fd, F_SETFL, O_NONBLOCK) < 0) {
    cr_proc_kill(&p, 0);
    cr_error_set(err, CR_EIO, NULL, "reading the packing reader's answer: %s",
                 a.chunk ? strerror(errno) : "out of memory");
  } else {
    stop_cause cause = watch_child(&p, &a);
    if (cause != STOP_NONE) {
      log_warn(0, "packings: an HDF5 upload's reader was stopped at its %s limit",
               cause == STOP_TIME ? "time" : "memory");
      limit_refusal(cause, err);
    } else if (a.state < 0) {
      log_warn(0, "packings: an HDF5 upload's reader was stopped: its answer: %s",
               a.err.message);
      malformed_answer(&a, err);
    } else {
      rc = child_answer(&p, &a, s, walls, rules, err);
    }
  }
  close(a.fd);
  free(a.chunk);
  dem_wire_reader_free(&a.wire);
  return rc;
}

/* ---- the child ------------------------------------------------------ */

static int set_limit(int resource, rlim_t soft, rlim_t hard) {
  struct rlimit rl = {soft, hard};
  return setrlimit(resource, &rl);
}

static int apply_limits(size_t max_bytes, double timeout_s) {
  rlim_t cpu = (rlim_t)ceil(timeout_s);
  int rc = set_limit(RLIMIT_CPU, cpu, cpu + 1) | set_limit(RLIMIT_CORE, 0, 0);
#ifndef SANDBOX_ASAN
  rc |= set_limit(RLIMIT_AS, max_bytes, max_bytes);
#else
  (void)max_bytes; /* the parent watches the child's resident memory */
#endif
  return rc;
}

int packing_sandbox_child_main(int argc, char **argv) {
  if (argc != 10 || strcmp(argv[1], "--max-bytes") || strcmp(argv[3], "--timeout-s") ||
      strcmp(argv[5], "--max-grains") || strcmp(argv[7], "--parent")) {
    fprintf(stderr, "creepd packing-convert: for the daemon's own use\n");
    return 2;
  }
  size_t max_bytes = (size_t)strtoull(argv[2], NULL, 10);
  double timeout_s = strtod(argv[4], NULL);
  /* A daemon killed with -9 takes its reader with it. */
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != (pid_t)strtol(argv[8], NULL, 10)) return 2;
  if (max_bytes == 0 || !(timeout_s > 0) || apply_limits(max_bytes, timeout_s) < 0) {
    fprintf(stderr, "creepd packing-convert: cannot set its limits: %s\n", strerror(errno));
    return 2;
  }
  packings_set_max_grains(strtoll(argv[6], NULL, 10));
  cr_h5_lock();
  cr_h5_quiet();
  cr_h5_unlock();
  dem_state s;
  dem_walls_kind walls;
  dem_packing_rules rules;
  cr_error err;
  cr_error_clear(&err);
  /* From here the library may be subverted by the file it reads. */
  sandbox_confinement conf;
  if (sandbox_confine(argv[9], &conf, &err) < 0) {
    fprintf(stderr, "creepd packing-convert: cannot confine itself: %s\n", err.message);
    return 2;
  }
  errno = 0;
  int rc = packings_read_upload(argv[9], PACKING_HDF5, &s, &walls, &rules, &err);
  /* An allocation refused under the limit leaves ENOMEM behind, whatever
  ** message the library then gave. */
  int out_of_memory = rc != 0 && errno == ENOMEM;
  int put = rc == 0 ? dem_wire_write_packing(stdout, &s, walls, &rules)
                    : dem_wire_write_refusal(stdout, &err, out_of_memory);
  if (rc == 0) dem_state_free(&s);
  if (put < 0) return 2;
  return rc == 0 ? 0 : 1;
}
