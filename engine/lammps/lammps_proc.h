/*
** lammps_proc: runs an external program (mpirun or lmp) as a child that can
** be stopped as a whole.
**
** The child leads its own process group, so that a cancel reaches mpirun and
** whatever it forked locally; it gets SIGKILL when the thread that spawned
** it dies (PR_SET_PDEATHSIG), so that a daemon killed with -9 leaves no
** simulation running behind it (Open MPI ranks exit when their mpirun dies).
** Its stdin is /dev/null and its stdout and stderr go to one file.  Exec
** failures (no such program) are reported by spawn itself, with errno text.
**
** fork() in a threaded process: the child only calls async-signal-safe
** functions (setpgid, prctl, open, dup2, chdir, execve), so the program path
** is looked up on PATH and the environment built before forking.
*/
#ifndef CR_LAMMPS_PROC_H
#define CR_LAMMPS_PROC_H

#include <sys/types.h>

#include <stddef.h>

#include "cr_error.h"

typedef struct cr_proc {
  pid_t pid;        /* also the process group id; 0 when none */
  int exited;       /* 1 once reaped */
  int exit_code;    /* exit status, or 128 + signal */
  int signaled;     /* 1 if killed by a signal */
} cr_proc;

/* Looks a program name up on PATH (a name with a '/' is taken as is) and
** writes the full path; -1 when none is executable. */
int cr_proc_which(const char *name, char *out, size_t n);

/* Starts argv[0] (looked up on PATH) with arguments argv, in directory cwd
** (NULL: current), output to out_path (NULL: /dev/null), with the current
** environment plus extra_env ("NAME=value" strings, NULL-terminated, may be
** NULL).  Returns 0, or -1 with err saying why the program could not start. */
int cr_proc_spawn(cr_proc *p, char *const argv[], const char *cwd,
                  const char *out_path, char *const extra_env[], cr_error *err);

/* 1 if the child has exited (p->exit_code set), 0 if it still runs. */
int cr_proc_poll(cr_proc *p);
/* Waits for exit up to timeout_s (< 0: forever); returns cr_proc_poll(). */
int cr_proc_wait(cr_proc *p, double timeout_s);
/* SIGTERM to the whole group, then SIGKILL after grace_s, and reaps. */
void cr_proc_kill(cr_proc *p, double grace_s);

/* Splits a command line on blanks into a NULL-terminated argv appended at
** argv[*argc] (at most max entries in all); the words point into buf, which
** receives a copy of cmd.  Returns 0, -1 when it does not fit. */
int cr_proc_split(const char *cmd, char *buf, size_t buf_size, char **argv,
                  int *argc, int max);

#endif
