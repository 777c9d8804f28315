/*
** test_sweep_kill9: a sweep killed with SIGKILL mid-angle resumes from its
** checkpoints and ends bit-identical to an uninterrupted sweep (native
** engine, same thread counts).
**
** A child process runs the sweep with 0.2 s checkpoints; the parent waits
** until the first angle has committed a checkpoint and the child has run on
** past it, kills it with SIGKILL (no chance to clean up), then runs the same
** job again on the same work directory, as the daemon does after a restart.
** Half-written files must not matter: checkpoints and results are atomic.
*/
#include <signal.h>
#include <stdatomic.h>
#include <sys/wait.h>
#include <time.h>

#include "check.h"
#include "sweep_fixture.h"

/* Long enough that angle 1 checkpoints well before it ends: the chunk a
** checkpoint waits for grows to ~0.25 s of wall time (CHUNK_WALL_S), and at 30,000 steps
** (~0.35 s an angle on an idle core) the first checkpoint of angle 1 often
** came with its last step, leaving nothing to kill. */
static json_t *slow_params(void) {
  json_t *p = fixture_params(NULL);
  json_object_set_new(p, "run_steps", json_integer(150000));
  json_object_set_new(p, "average_last_steps", json_integer(75000));
  return p;
}

static void sleep_ms(int ms) {
  struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
}

int main(void) {
  cr_h5_quiet();
  char *tmp = fixture_tmpdir("test_sweep_kill9");
  json_t *params = slow_params();
  char d_ref[512], d_kill[512], ck[700], done0[700];
  snprintf(d_ref, sizeof d_ref, "%s/ref", tmp);
  snprintf(d_kill, sizeof d_kill, "%s/killed", tmp);
  snprintf(ck, sizeof ck, "%s/checkpoint/angle-001/checkpoint.h5", d_kill);
  snprintf(done0, sizeof done0, "%s/checkpoint/angle-000/result.h5", d_kill);
  json_t *ref;
  cr_error err;
  int rc = fixture_run(params, d_ref, 1, NULL, NULL, NULL, &ref, &err);
  CHECK_MSG(rc == 0, "reference: %s", err.message);

  pid_t pid = fork();
  if (pid == 0) {
    json_t *res;
    cr_error e;
    int crc = fixture_run(params, d_kill, 1, NULL, NULL, NULL, &res, &e);
    _exit(crc == 0 ? 0 : 3);
  }
  CHECK(pid > 0);
  /* Kill once angle 0 is finished and angle 1 has a checkpoint and has run
  ** on past it. */
  int seen = 0;
  for (int i = 0; i < 3000 && !seen; i++) {
    seen = access(done0, F_OK) == 0 && access(ck, F_OK) == 0;
    if (!seen) sleep_ms(10);
  }
  CHECK_MSG(seen, "the child never checkpointed angle 1");
  sleep_ms(150);
  int status = 0;
  pid_t w = waitpid(pid, &status, WNOHANG);
  CHECK_MSG(w == 0, "the child finished before it could be killed");
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

  json_t *res;
  rc = fixture_run(params, d_kill, 1, NULL, NULL, NULL, &res, &err);
  CHECK_MSG(rc == 0, "after kill -9: %s", err.message);
  if (rc == 0 && ref) {
    json_t *run1 = json_object_get(json_array_get(json_object_get(res, "angles"), 1), "run");
    CHECK(json_is_true(json_object_get(run1, "resumed")));
    json_t *a = fixture_science(ref), *b = fixture_science(res);
    CHECK_MSG(json_equal(a, b), "the sweep resumed after kill -9 differs");
    json_decref(a);
    json_decref(b);
  }
  json_decref(res);
  json_decref(ref);
  json_decref(params);
  if (!check_failures) fixture_rmdir(tmp);
  free(tmp);
  return check_report("test_sweep_kill9");
}
