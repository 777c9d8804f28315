/*
** test_sandbox_confine: what the HDF5 upload reader can still do once it
** confined itself (server/sandbox_confine.c), tried from a forked child
** the way a subverted reader would: each attempt is a system call that
** must fail with EPERM or EACCES (or succeed, for what the reader needs).
** The child reports through its exit status and stderr only, which is all
** it still has.
**
** Allowed: reading the upload, writing to stdout and stderr, memory, a
** signal to itself.  Refused: another file (Landlock, where the kernel
** has it; the ASan build reads everything, for the sanitizer runtime), a
** file opened for writing or created, removing or renaming the upload,
** a write to any other descriptor, sockets, a new program, a new process
** and a signal to the parent (the release build: LeakSanitizer's tracer
** needs them in the ASan build).
*/
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "sandbox_confine.h"

#if defined(__SANITIZE_ADDRESS__)
#define TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TEST_ASAN 1
#endif
#endif

static int failures_c; /* in the child */

static void expect(int ok, const char *what, int rc, int e) {
  if (ok) return;
  failures_c++;
  fprintf(stderr, "confined: %s: rc %d, %s\n", what, rc, strerror(e));
}

static void refused(const char *what, int rc) {
  int e = errno;
  expect(rc < 0 && (e == EPERM || e == EACCES), what, rc, e);
}

static void allowed(const char *what, int rc) { expect(rc >= 0, what, rc, errno); }

static void confined_child(const char *upload, const char *other, int spare_fd,
                           int landlock_expected) {
  sandbox_confinement c;
  cr_error err;
  cr_error_clear(&err);
  if (sandbox_confine(upload, &c, &err) < 0) {
    fprintf(stderr, "confined: %s\n", err.message);
    _exit(100);
  }
  if (!c.seccomp) _exit(101);
  if (landlock_expected && c.landlock_abi < 1) _exit(102);
  int fd = open(upload, O_RDONLY);
  allowed("read the upload", fd);
  char buf[4];
  allowed("read from it", fd >= 0 ? (int)read(fd, buf, sizeof buf) : -1);
  if (fd >= 0) close(fd);
  allowed("write to stderr", (int)write(2, "", 0));
  char *big = malloc(64 << 20);
  allowed("64 MiB of memory", big ? 0 : -1);
  if (big) memset(big, 1, 64 << 20);
  free(big);
  allowed("a signal to itself", kill(getpid(), 0));
#ifndef TEST_ASAN
  if (c.landlock_abi > 0) { /* without Landlock, other files stay readable */
    refused("open another file", open(other, O_RDONLY));
    refused("open /etc/passwd", open("/etc/passwd", O_RDONLY));
  }
  pid_t child = fork();
  if (child == 0) _exit(0); /* only where the filter failed */
  refused("fork", (int)child);
  refused("a signal to the parent", kill(getppid(), 0));
  refused("a signal to the process group", kill(0, 0));
#endif
  refused("open the upload for writing", open(upload, O_WRONLY));
  refused("open it for appending", open(upload, O_RDONLY | O_APPEND));
  refused("create a file", open(other, O_RDONLY | O_CREAT, 0600));
  refused("creat", creat("/tmp/creepd-confined", 0600));
  refused("an unnamed file for writing", open("/tmp", O_TMPFILE | O_RDWR, 0600));
  /* The filter never refuses a directory (O_TMPFILE shares O_DIRECTORY's
  ** bit); Landlock does, in the release build, with EACCES. */
  int dfd = open("/proc/self/task", O_RDONLY | O_DIRECTORY);
  int de = errno;
#ifdef TEST_ASAN
  (void)de;
  allowed("open a directory to list it", dfd);
#else
  if (c.landlock_abi > 0)
    expect(dfd < 0 && de == EACCES, "a directory: Landlock's refusal, not the filter's", dfd, de);
  else
    allowed("open a directory to list it", dfd);
#endif
  refused("remove the upload", unlink(upload));
  refused("rename the upload", rename(upload, other));
  refused("write to another descriptor", (int)write(spare_fd, "x", 1));
  refused("a TCP socket", socket(AF_INET, SOCK_STREAM, 0));
  refused("a Unix socket", socket(AF_UNIX, SOCK_STREAM, 0));
  char *argv[] = {"/bin/true", NULL};
  refused("execve", execv("/bin/true", argv));
  _exit(failures_c ? 1 : 0);
}

int main(void) {
  char dir[] = "/tmp/test_confine.XXXXXX";
  if (!mkdtemp(dir)) return 1;
  char upload[128], other[128];
  snprintf(upload, sizeof upload, "%s/upload.h5", dir);
  snprintf(other, sizeof other, "%s/other", dir);
  FILE *f = fopen(upload, "w");
  FILE *g = fopen(other, "w");
  CHECK(f && g && fputs("data", f) >= 0 && fputs("other", g) >= 0);
  if (f) fclose(f);
  if (g) fclose(g);
  int abi = sandbox_confine_landlock_abi();
  fprintf(stderr, "test_sandbox_confine: Landlock ABI %d on this kernel\n", abi);
  int spare[2];
  CHECK(pipe(spare) == 0);
  pid_t pid = fork();
  if (pid == 0) confined_child(upload, other, spare[1], abi > 0);
  int status = 0;
  CHECK(pid > 0 && waitpid(pid, &status, 0) == pid);
  CHECK_MSG(WIFEXITED(status) && WEXITSTATUS(status) == 0,
            "the confined child: %s %d (100: not confined; 101: no seccomp; 102: no "
            "Landlock; 1: see its lines above)",
            WIFEXITED(status) ? "exit" : "signal",
            WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status));
  /* The parent is not confined by its child's filter. */
  CHECK(socket(AF_UNIX, SOCK_STREAM, 0) >= 0);
  CHECK(access(upload, F_OK) == 0 && access(other, F_OK) == 0);
  unlink(upload);
  unlink(other);
  rmdir(dir);
  return check_report("test_sandbox_confine");
}
