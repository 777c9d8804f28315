/*
** packing_sandbox: HDF5 uploads read in a child under limits (see
** packing_sandbox.h).  The child's verdict is one JSON object on its
** stdout: {"ok": true}, or {"code": N, "message": "...", "out_of_memory": b}.
*/
#include "packing_sandbox.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "h5util.h"
#include "lammps_proc.h"
#include "log.h"
#include "packings.h"
#include "timeutil.h"

#if defined(__SANITIZE_ADDRESS__)
#define SANDBOX_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SANDBOX_ASAN 1
#endif
#endif

#define FIELD "body"
#define VERDICT_MAX 4096
/* How often the parent looks at the child's memory and the clock. */
#define WATCH_MS 20

extern char **environ;

static char exe_g[1024];
static packing_sandbox_limits lim_g;
static char **env_g; /* the child's environment under ASan; else environ */

/* Under ASan an address-space limit cannot work (the shadow memory alone
** reserves terabytes): the child is bounded by the parent's watch on its
** resident memory instead, and, like glibc under RLIMIT_AS, gets NULL for
** a single allocation beyond the limit rather than an ASan abort. */
static int child_environment(void) {
#ifdef SANDBOX_ASAN
  static char asan_options_g[2048];
  size_t n = 0;
  while (environ && environ[n]) n++;
  free(env_g); /* enabled again (the unit test) */
  env_g = calloc(n + 2, sizeof *env_g);
  if (!env_g) return -1;
  size_t k = 0;
  const char *asan = "";
  for (size_t i = 0; i < n; i++) {
    if (strncmp(environ[i], "ASAN_OPTIONS=", 13) == 0) asan = environ[i] + 13;
    else env_g[k++] = environ[i];
  }
  snprintf(asan_options_g, sizeof asan_options_g,
           "ASAN_OPTIONS=%s%sallocator_may_return_null=1:max_allocation_size_mb=%zu", asan,
           asan[0] ? ":" : "", lim_g.max_bytes >> 20);
  env_g[k++] = asan_options_g;
  env_g[k] = NULL;
#endif
  return 0;
}

int packing_sandbox_enable(const char *exe, const packing_sandbox_limits *lim) {
  snprintf(exe_g, sizeof exe_g, "%s", exe);
  lim_g = *lim;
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

static int spawn_child(const char *in, const char *out, int out_fd, pid_t *pid) {
  char bytes[32], secs[32], grains[32], parent[32];
  snprintf(bytes, sizeof bytes, "%zu", lim_g.max_bytes);
  snprintf(secs, sizeof secs, "%g", lim_g.timeout_s);
  snprintf(grains, sizeof grains, "%lld", lim_g.max_grains);
  snprintf(parent, sizeof parent, "%ld", (long)getpid());
  char *argv[] = {"creepd", "packing-convert", "--max-bytes", bytes, "--timeout-s", secs,
                  "--max-grains", grains, "--parent", parent, (char *)in, (char *)out, NULL};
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

/* Reads the child's verdict (at most VERDICT_MAX bytes, the rest dropped)
** until it exits, its deadline passes or its memory exceeds the limit;
** then the child is reaped (killed first if need be). */
static stop_cause watch_child(cr_proc *p, int fd, char *buf, size_t *len) {
  double deadline = time_mono_s() + lim_g.timeout_s;
  stop_cause cause = STOP_NONE;
  int open_fd = 1;
  while (!cr_proc_poll(p)) {
    if (time_mono_s() >= deadline) cause = STOP_TIME;
    else if (resident_bytes(p->pid) > (long long)lim_g.max_bytes) cause = STOP_MEMORY;
    if (cause != STOP_NONE) {
      cr_proc_kill(p, 0);
      break;
    }
    struct pollfd pfd = {fd, POLLIN, 0};
    if (!open_fd || poll(&pfd, 1, WATCH_MS) <= 0) {
      if (!open_fd) usleep(WATCH_MS * 1000);
      continue;
    }
    char chunk[512];
    ssize_t r = read(fd, chunk, sizeof chunk);
    if (r <= 0) {
      if (r == 0 || errno != EINTR) open_fd = 0;
      continue;
    }
    size_t take = (size_t)r < VERDICT_MAX - *len ? (size_t)r : VERDICT_MAX - *len;
    memcpy(buf + *len, chunk, take);
    *len += take;
  }
  if (open_fd && cause == STOP_NONE) { /* what the child wrote before exiting */
    ssize_t r;
    while (*len < VERDICT_MAX && (r = read(fd, buf + *len, VERDICT_MAX - *len)) > 0)
      *len += (size_t)r;
  }
  return cause;
}

/* A child killed while writing leaves its atomic writer's temporary file,
** out.tmp.CHILD.N (cr_tmp_path_for), beside out. */
static void remove_child_tmp(const char *out, pid_t child) {
  char prefix[1200], dir[1200];
  const char *slash = strrchr(out, '/');
  snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - out) : 1, slash ? out : ".");
  int n = snprintf(prefix, sizeof prefix, "%s.tmp.%ld.", slash ? slash + 1 : out, (long)child);
  DIR *d = opendir(dir);
  if (!d || n < 0 || (size_t)n >= sizeof prefix) {
    if (d) closedir(d);
    return;
  }
  struct dirent *e;
  while ((e = readdir(d)))
    if (strncmp(e->d_name, prefix, (size_t)n) == 0 && unlinkat(dirfd(d), e->d_name, 0) < 0)
      log_warn(0, "packings: cannot remove %s/%s: %s", dir, e->d_name, strerror(errno));
  closedir(d);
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

/* The child's own verdict; 1 if it gave none. */
static int child_verdict(const char *buf, size_t len, cr_error *err) {
  json_t *v = json_loadb(buf, len, 0, NULL);
  int rc = 1;
  if (json_is_true(json_object_get(v, "ok"))) {
    rc = 0;
  } else if (json_is_string(json_object_get(v, "message"))) {
    const char *m = json_string_value(json_object_get(v, "message"));
    if (strncmp(m, FIELD ": ", strlen(FIELD) + 2) == 0) m += strlen(FIELD) + 2; /* set again */
    rc = -1; /* cr_error_set returns the code */
    if (json_is_true(json_object_get(v, "out_of_memory")))
      limit_refusal(STOP_MEMORY, err);
    else if (json_integer_value(json_object_get(v, "code")) == CR_EINVAL)
      cr_error_set(err, CR_EINVAL, FIELD, "%s", m);
    else
      cr_error_set(err, CR_EIO, NULL, "reading the upload: %s", m);
  }
  json_decref(v);
  return rc;
}

static stop_cause cause_of_exit(const cr_proc *p) {
  int sig = p->signaled ? p->exit_code - 128 : 0;
  if (sig == SIGXCPU || sig == SIGKILL) return STOP_TIME; /* RLIMIT_CPU soft, hard */
  return STOP_NONE;
}

int packing_sandbox_convert(const char *in, const char *out, cr_error *err) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) < 0)
    return cr_error_set(err, CR_EIO, NULL, "pipe: %s", strerror(errno)), -1;
  cr_proc p = {0};
  int e = spawn_child(in, out, fds[1], &p.pid);
  close(fds[1]);
  if (e != 0) {
    close(fds[0]);
    return cr_error_set(err, CR_EIO, NULL, "cannot start %s packing-convert: %s", exe_g,
                        strerror(e)), -1;
  }
  char buf[VERDICT_MAX];
  size_t len = 0;
  pid_t child = p.pid;
  stop_cause cause = watch_child(&p, fds[0], buf, &len);
  close(fds[0]);
  if (cause != STOP_NONE || p.signaled) remove_child_tmp(out, child);
  if (cause != STOP_NONE) {
    log_warn(0, "packings: an HDF5 upload's reader was stopped at its %s limit",
             cause == STOP_TIME ? "time" : "memory");
    return limit_refusal(cause, err);
  }
  int rc = child_verdict(buf, len, err);
  if (rc == 0 && !p.signaled && p.exit_code == 0) return 0;
  if (rc < 0) return -1;
  log_warn(0, "packings: an HDF5 upload's reader ended with %s %d%s",
           p.signaled ? "signal" : "status", p.signaled ? p.exit_code - 128 : p.exit_code,
           rc == 1 ? " and no verdict" : " after its verdict");
  if (!p.signaled && (p.exit_code == 127 || p.exit_code == 2))
    return cr_error_set(err, CR_EIO, NULL, "the packing reader could not run"), -1;
  return limit_refusal(cause_of_exit(&p), err);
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

static int print_verdict(int rc, const cr_error *err, int out_of_memory) {
  json_t *v = rc == 0 ? json_pack("{s:b}", "ok", 1)
                      : json_pack("{s:i, s:s, s:b}", "code", (int)err->code, "message",
                                  err->message, "out_of_memory", out_of_memory);
  int ok = v && json_dumpf(v, stdout, JSON_COMPACT) == 0 && fflush(stdout) == 0;
  json_decref(v);
  return ok ? 0 : -1;
}

int packing_sandbox_child_main(int argc, char **argv) {
  if (argc != 11 || strcmp(argv[1], "--max-bytes") || strcmp(argv[3], "--timeout-s") ||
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
  store_packing figures;
  cr_error err;
  cr_error_clear(&err);
  errno = 0;
  int rc = packings_convert(argv[9], PACKING_HDF5, argv[10], &figures, &err);
  /* An allocation refused under the limit leaves ENOMEM behind, whatever
  ** message the library then gave. */
  int out_of_memory = rc != 0 && errno == ENOMEM;
  if (rc != 0) unlink(argv[10]);
  if (print_verdict(rc, &err, out_of_memory) < 0) return 2;
  return rc == 0 ? 0 : 1;
}
