/*
** lammps_proc: child processes in their own process group (see
** lammps_proc.h).
*/
#include "lammps_proc.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "mono_clock.h"

extern char **environ;

int cr_proc_which(const char *name, char *out, size_t n) {
  if (!name || !name[0]) return -1;
  if (strchr(name, '/')) {
    if (access(name, X_OK) != 0) return -1;
    return snprintf(out, n, "%s", name) < (int)n ? 0 : -1;
  }
  const char *path = getenv("PATH");
  if (!path) path = "/usr/local/bin:/usr/bin:/bin";
  while (*path) {
    const char *end = strchr(path, ':');
    size_t len = end ? (size_t)(end - path) : strlen(path);
    int w = snprintf(out, n, "%.*s/%s", (int)len, len ? path : ".", name);
    struct stat st;
    if (w > 0 && (size_t)w < n && stat(out, &st) == 0 && S_ISREG(st.st_mode) &&
        access(out, X_OK) == 0)
      return 0;
    path += len + (end ? 1 : 0);
    if (!end) break;
  }
  return -1;
}

int cr_proc_split(const char *cmd, char *buf, size_t buf_size, char **argv,
                  int *argc, int max) {
  if (snprintf(buf, buf_size, "%s", cmd ? cmd : "") >= (int)buf_size) return -1;
  char *save = NULL;
  for (char *w = strtok_r(buf, " \t\n", &save); w; w = strtok_r(NULL, " \t\n", &save)) {
    if (*argc + 1 >= max) return -1;
    argv[(*argc)++] = w;
  }
  argv[*argc] = NULL;
  return 0;
}

/* environ plus extra, as a malloc'd NULL-terminated array (strings shared). */
static char **build_env(char *const extra[]) {
  size_t n_env = 0, n_extra = 0;
  while (environ && environ[n_env]) n_env++;
  while (extra && extra[n_extra]) n_extra++;
  char **env = malloc((n_env + n_extra + 1) * sizeof *env);
  if (!env) return NULL;
  size_t k = 0;
  for (size_t i = 0; i < n_env; i++) {
    int overridden = 0;
    for (size_t j = 0; j < n_extra && !overridden; j++) {
      const char *eq = strchr(extra[j], '=');
      size_t len = eq ? (size_t)(eq - extra[j]) : strlen(extra[j]);
      overridden = strncmp(environ[i], extra[j], len) == 0 && environ[i][len] == '=';
    }
    if (!overridden) env[k++] = environ[i];
  }
  for (size_t j = 0; j < n_extra; j++) env[k++] = extra[j];
  env[k] = NULL;
  return env;
}

/* The child: only async-signal-safe calls until execve.  Reports errno
** through the close-on-exec pipe fd when something fails. */
static void child_exec(const char *prog, char *const argv[], char **env,
                       const char *cwd, const char *out_path, int fd,
                       pid_t parent) {
  int e;
  setpgid(0, 0);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) _exit(127); /* the parent died before prctl */
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, NULL);
  int in = open("/dev/null", O_RDONLY);
  int out = open(out_path ? out_path : "/dev/null",
                 O_WRONLY | O_CREAT | O_APPEND, 0640);
  if (in < 0 || out < 0) goto fail;
  if (dup2(in, 0) < 0 || dup2(out, 1) < 0 || dup2(out, 2) < 0) goto fail;
  if (cwd && chdir(cwd) != 0) goto fail;
  execve(prog, argv, env);
fail:
  e = errno;
  ssize_t w = write(fd, &e, sizeof e);
  (void)w;
  _exit(127);
}

int cr_proc_spawn(cr_proc *p, char *const argv[], const char *cwd,
                  const char *out_path, char *const extra_env[], cr_error *err) {
  memset(p, 0, sizeof *p);
  char prog[4096];
  if (!argv || !argv[0] || cr_proc_which(argv[0], prog, sizeof prog) < 0)
    return cr_error_set(err, CR_EIO, "", "cannot run \"%s\": not found on PATH "
                        "or not executable", argv && argv[0] ? argv[0] : ""), -1;
  char **env = build_env(extra_env);
  if (!env) return cr_error_set(err, CR_ENOMEM, "", "out of memory"), -1;
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) < 0) {
    free(env);
    return cr_error_set(err, CR_EIO, "", "pipe: %s", strerror(errno)), -1;
  }
  pid_t parent = getpid();
  pid_t pid = fork();
  if (pid == 0) child_exec(prog, argv, env, cwd, out_path, fds[1], parent);
  int fork_errno = errno;
  close(fds[1]);
  free(env);
  if (pid < 0) {
    close(fds[0]);
    return cr_error_set(err, CR_EIO, "", "fork: %s", strerror(fork_errno)), -1;
  }
  setpgid(pid, pid); /* also from here, so a kill right after spawn reaches it */
  int child_errno = 0;
  ssize_t r;
  do r = read(fds[0], &child_errno, sizeof child_errno);
  while (r < 0 && errno == EINTR);
  close(fds[0]);
  p->pid = pid;
  if (r == (ssize_t)sizeof child_errno) {
    cr_proc_wait(p, -1);
    p->pid = 0;
    return cr_error_set(err, CR_EIO, "", "cannot run %s: %s", prog,
                        strerror(child_errno)), -1;
  }
  return 0;
}

static void record_status(cr_proc *p, int status) {
  p->exited = 1;
  if (WIFEXITED(status)) {
    p->exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    p->signaled = 1;
    p->exit_code = 128 + WTERMSIG(status);
  }
}

int cr_proc_poll(cr_proc *p) {
  if (p->exited || p->pid <= 0) return 1;
  int status;
  pid_t r = waitpid(p->pid, &status, WNOHANG);
  if (r == p->pid) record_status(p, status);
  else if (r < 0 && errno == ECHILD) p->exited = 1;
  return p->exited;
}

int cr_proc_wait(cr_proc *p, double timeout_s) {
  if (timeout_s < 0) {
    while (!p->exited && p->pid > 0) {
      int status;
      pid_t r = waitpid(p->pid, &status, 0);
      if (r == p->pid) record_status(p, status);
      else if (r < 0 && errno != EINTR) p->exited = 1;
    }
    return 1;
  }
  double end = cr_mono_s() + timeout_s;
  while (!cr_proc_poll(p)) {
    if (cr_mono_s() >= end) return 0;
    struct timespec nap = {0, 10 * 1000 * 1000};
    nanosleep(&nap, NULL);
  }
  return 1;
}

void cr_proc_kill(cr_proc *p, double grace_s) {
  if (p->pid <= 0 || cr_proc_poll(p)) return;
  kill(-p->pid, SIGTERM);
  if (!cr_proc_wait(p, grace_s > 0 ? grace_s : 0)) {
    kill(-p->pid, SIGKILL);
    cr_proc_wait(p, -1);
  }
}
