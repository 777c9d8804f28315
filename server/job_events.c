/*
** job_events: every committed change of a job row becomes a "job" event on
** GET /v1/events, whose data is the job as GET /v1/jobs lists it (the
** summary object: no spec, no params), so that a page replaces its row
** with it as it is.  The row is read back after the commit, on the thread
** that changed it; progress writes are already throttled by the workers
** (progress_interval_ms), so this costs one indexed read per write.
*/
#include "job_events.h"

#include <stdlib.h>

#include "canon.h"
#include "events.h"
#include "job_json.h"
#include "log.h"
#include "store.h"

static void on_job_changed(int64_t id) {
  job_row row;
  int found = store_get_job(id, 0, &row);
  if (found <= 0) {
    if (found < 0) log_warn(0, "events: cannot read job %lld back; its event is lost", (long long)id);
    return;
  }
  json_t *j = job_to_json(&row, 0);
  char *text = j ? canon_dump(j, 0, NULL) : NULL;
  if (text) events_publish("job", text, row.owner_id, row.shared);
  else log_error(0, "events: out of memory; the event of job %lld is lost", (long long)id);
  free(text);
  json_decref(j);
  job_row_free(&row);
}

void job_events_start(void) { store_set_job_observer(on_job_changed); }
void job_events_stop(void) { store_set_job_observer(NULL); }
