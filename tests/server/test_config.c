/*
** test_config: defaults, the "key = value" file (comments, blanks, errors
** with file:line), flags overriding the file, and range checks.
*/
#include <stdlib.h>
#include <unistd.h>

#include "check.h"
#include "config.h"
#include "log.h"

static void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  CHECK(f != NULL);
  if (!f) return;
  fputs(text, f);
  fclose(f);
}

int main(void) {
  creepd_config c;
  char err[512];
  config_defaults(&c);
  CHECK_STR(c.listen, "127.0.0.1");
  CHECK_INT(c.port, 8080);
  CHECK_STR(c.data_dir, "./var");
  CHECK_INT(c.workers, sysconf(_SC_NPROCESSORS_ONLN));
  CHECK_INT(c.max_body_bytes, 4 << 20);

  char path[64];
  snprintf(path, sizeof path, "/tmp/test_config_%ld.conf", (long)getpid());
  write_file(path,
             "# creepd settings\n"
             "\n"
             "listen = 0.0.0.0\n"
             "port=9000\n"
             "  workers =  3  \n"
             "data_dir = /srv/creepd\n"
             "log_level = debug\n"
             "max_body_bytes = 1048576\n"
             "db_synchronous = full\n"
             "shutdown_grace_s = 2.5\n");
  char *argv[] = {"serve", "--config", path, "--port", "9100", "--workers=5",
                  "--data-dir", "/tmp/x"};
  config_defaults(&c);
  CHECK_INT(config_from_args(&c, 8, argv, err, sizeof err), 0);
  CHECK_STR(c.listen, "0.0.0.0");      /* from the file */
  CHECK_INT(c.port, 9100);             /* flag beats file */
  CHECK_INT(c.workers, 5);
  CHECK_STR(c.data_dir, "/tmp/x");
  CHECK_INT(c.log_level, LOG_DEBUG);
  CHECK_INT(c.max_body_bytes, 1048576);
  CHECK_INT(c.db_sync_full, 1);
  CHECK(c.shutdown_grace_s == 2.5);

  /* Flags may come before --config and still win. */
  char *argv2[] = {"serve", "--port", "9200", "--config", path};
  config_defaults(&c);
  CHECK_INT(config_from_args(&c, 5, argv2, err, sizeof err), 0);
  CHECK_INT(c.port, 9200);

  write_file(path, "port = 8080\nworkers = lots\n");
  config_defaults(&c);
  CHECK(config_load_file(&c, path, err, sizeof err) < 0);
  CHECK(strstr(err, ":2: workers") != NULL);
  write_file(path, "colour = blue\n");
  CHECK(config_load_file(&c, path, err, sizeof err) < 0);
  CHECK(strstr(err, ":1: unknown setting \"colour\"") != NULL);
  write_file(path, "just some words\n");
  CHECK(config_load_file(&c, path, err, sizeof err) < 0);
  CHECK(strstr(err, "key = value") != NULL);

  CHECK(config_set(&c, "port", "65536", err, sizeof err) < 0);
  CHECK(config_set(&c, "port", "0", err, sizeof err) == 0);
  CHECK(config_set(&c, "workers", "0", err, sizeof err) < 0);
  CHECK(config_set(&c, "log_level", "loud", err, sizeof err) < 0);
  CHECK(config_set(&c, "db_synchronous", "off", err, sizeof err) < 0);
  CHECK(config_set(&c, "max_body_bytes", "1.5", err, sizeof err) < 0);

  /* Faults: files 0640 or stricter, so a umask must mask 027. */
  config_defaults(&c);
  CHECK_INT(c.umask, 027);
  CHECK_INT(c.min_free_bytes, 256 << 20);
  CHECK_STR(c.log_file, "");
  CHECK(config_set(&c, "umask", "077", err, sizeof err) == 0);
  CHECK_INT(c.umask, 077);
  const char *loose[] = {"022", "007", "0", "0644", "1000", "8", "", "27x"};
  for (size_t i = 0; i < sizeof loose / sizeof loose[0]; i++) {
    err[0] = '\0';
    CHECK_MSG(config_set(&c, "umask", loose[i], err, sizeof err) < 0, "umask %s accepted", loose[i]);
    CHECK_HAS(err, "umask: must be an octal mask");
  }
  CHECK_INT(c.umask, 077);
  char *faults[] = {"serve", "--log-file", "/tmp/l.log", "--min-free-bytes", "0"};
  CHECK_INT(config_from_args(&c, 5, faults, err, sizeof err), 0);
  CHECK_STR(c.log_file, "/tmp/l.log");
  CHECK_INT(c.min_free_bytes, 0);

  /* The HDF5 upload reader's limits (packing_sandbox.h). */
  config_defaults(&c);
  CHECK_INT(c.packing_read_max_bytes, 1u << 30);
  CHECK(c.packing_read_timeout_s == 30);
  CHECK(config_set(&c, "packing_read_max_bytes", "268435456", err, sizeof err) == 0);
  CHECK_INT(c.packing_read_max_bytes, 256 << 20);
  CHECK(config_set(&c, "packing_read_max_bytes", "1048576", err, sizeof err) < 0);
  CHECK(config_set(&c, "packing_read_timeout_s", "0", err, sizeof err) < 0);
  CHECK(config_set(&c, "packing_read_timeout_s", "2.5", err, sizeof err) == 0);
  CHECK(c.packing_read_timeout_s == 2.5);

  char *bad[] = {"serve", "--colour", "red"};
  CHECK(config_from_args(&c, 3, bad, err, sizeof err) < 0);
  CHECK(strstr(err, "--colour") != NULL);
  char *missing[] = {"serve", "--port"};
  CHECK(config_from_args(&c, 2, missing, err, sizeof err) < 0);
  char *nofile[] = {"serve", "--config", "/nonexistent/creepd.conf"};
  CHECK(config_from_args(&c, 3, nofile, err, sizeof err) < 0);
  CHECK(strstr(err, "/nonexistent/creepd.conf") != NULL);

  /* The shipped example file parses. */
  config_defaults(&c);
  CHECK_INT(config_load_file(&c, CREEPD_CONF_EXAMPLE, err, sizeof err), 0);
  if (err[0] && check_failures) fprintf(stderr, "  %s\n", err);
  unlink(path);
  return check_report("test_config");
}
