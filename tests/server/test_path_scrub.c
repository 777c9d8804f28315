/*
** test_path_scrub: messages leave the daemon without server paths: the data
** directory's become relative, other paths of this machine keep their last
** component, routes and HDF5 group paths stay, and a long message is cut,
** never overrun.
*/
#include <string.h>

#include "check.h"
#include "path_scrub.h"

static const char *scrub(const char *text) {
  static char out[1024];
  path_scrub(text, out, sizeof out);
  return out;
}

int main(void) {
  path_scrub_set_data_dir("/var/lib/creepd/");
  CHECK_STR(scrub("cannot write /var/lib/creepd/results/7/result.h5.tmp.12.0"),
            "cannot write results/7/result.h5.tmp.12.0");
  CHECK_STR(scrub("closing the HDF5 result /var/lib/creepd/results/1/result.h5 failed"),
            "closing the HDF5 result results/1/result.h5 failed");
  CHECK_STR(scrub("cannot run \"/usr/bin/lmp\": No such file"), "cannot run \"lmp\": No such file");
  CHECK_STR(scrub("(/tmp/creepd-x/spec.json)"), "(spec.json)");
  CHECK_STR(scrub("purge some (DELETE /v1/jobs/{id}?purge=true)"),
            "purge some (DELETE /v1/jobs/{id}?purge=true)");
  CHECK_STR(scrub("no /packing group"), "no /packing group");
  CHECK_STR(scrub("job 3 has no /final/z_m"), "job 3 has no /final/z_m");
  CHECK_STR(scrub("see /metrics"), "see /metrics");
  CHECK_STR(scrub("a/b/c and http://host/x"), "a/b/c and http://host/x");
  CHECK_STR(scrub(""), "");
  /* The data directory's own prefix only: /var/lib/creepd2 is another path. */
  CHECK_STR(scrub("/var/lib/creepd2/x"), "x");

  char small[8];
  path_scrub("/var/lib/creepd/results/123456789", small, sizeof small);
  CHECK_STR(small, "results");
  path_scrub_set_data_dir(NULL);
  CHECK_STR(scrub("/var/lib/creepd/results/1"), "1");
  return check_report("test_path_scrub");
}
