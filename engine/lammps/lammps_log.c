/*
** lammps_log: incremental parsing of LAMMPS logs (see lammps_log.h).
*/
#include "lammps_log.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void cr_lammps_log_init(cr_lammps_log *lg) {
  memset(lg, 0, sizeof *lg);
  lg->col_step = lg->col_time = -1;
  lg->time_s = NAN;
}

/* Splits a line into at most max blank-separated words (in place). */
static int split_words(char *line, char **words, int max) {
  int n = 0;
  char *save = NULL;
  for (char *w = strtok_r(line, " \t\r", &save); w && n < max;
       w = strtok_r(NULL, " \t\r", &save))
    words[n++] = w;
  return n;
}

static int is_number(const char *s) {
  char *end;
  strtod(s, &end);
  return end != s && *end == '\0';
}

static void header_line(cr_lammps_log *lg, char **w, int n) {
  lg->col_step = lg->col_time = -1;
  lg->n_cols = n;
  for (int i = 0; i < n; i++) {
    if (strcmp(w[i], "Step") == 0) lg->col_step = i;
    if (strcmp(w[i], "Time") == 0) lg->col_time = i;
  }
}

/* A thermo row: as many numbers as the header has columns. */
static void thermo_row(cr_lammps_log *lg, char **w, int n) {
  if (lg->col_step < 0 || n != lg->n_cols) return;
  for (int i = 0; i < n; i++)
    if (!is_number(w[i])) return;
  lg->step = strtoll(w[lg->col_step], NULL, 10);
  lg->have_step = 1;
  if (lg->col_time >= 0) lg->time_s = strtod(w[lg->col_time], NULL);
}

static void loop_line(cr_lammps_log *lg, const char *line) {
  double t;
  int procs;
  long long steps;
  if (sscanf(line, "Loop time of %lf on %d procs for %lld steps", &t, &procs,
             &steps) == 3) {
    lg->loop_time_s += t;
    lg->loop_steps += steps;
  }
}

static void remember(cr_lammps_log *lg, const char *line) {
  snprintf(lg->tail[lg->tail_count % CR_LAMMPS_LOG_TAIL], CR_LAMMPS_LOG_LINE,
           "%s", line);
  lg->tail_count++;
}

static void parse_line(cr_lammps_log *lg, const char *line) {
  while (*line == ' ' || *line == '\t') line++;
  if (!*line) return;
  remember(lg, line);
  if (strncmp(line, "ERROR", 5) == 0 && !lg->error[0])
    snprintf(lg->error, sizeof lg->error, "%s", line);
  long long final;
  if (sscanf(line, "CREEPD_STEP %lld", &final) == 1 &&
      strncmp(line, "CREEPD_STEP", 11) == 0) {
    lg->final_step = final;
    lg->have_final = 1;
    return;
  }
  if (strncmp(line, "Loop time of", 12) == 0) {
    loop_line(lg, line);
    return;
  }
  char copy[CR_LAMMPS_LOG_LINE];
  snprintf(copy, sizeof copy, "%s", line);
  char *words[64];
  int n = split_words(copy, words, 64);
  if (n == 0) return;
  if (strcmp(words[0], "Step") == 0)
    header_line(lg, words, n);
  else if (isdigit((unsigned char)words[0][0]) || words[0][0] == '-')
    thermo_row(lg, words, n);
}

void cr_lammps_log_feed(cr_lammps_log *lg, const char *data, size_t n) {
  for (size_t i = 0; i < n; i++) {
    char c = data[i];
    if (c == '\n') {
      lg->partial[lg->partial_len] = '\0';
      parse_line(lg, lg->partial);
      lg->partial_len = 0;
    } else if (lg->partial_len + 1 < sizeof lg->partial) {
      lg->partial[lg->partial_len++] = c; /* over-long lines are cut */
    }
  }
}

void cr_lammps_log_finish(cr_lammps_log *lg) {
  if (!lg->partial_len) return;
  lg->partial[lg->partial_len] = '\0';
  parse_line(lg, lg->partial);
  lg->partial_len = 0;
}

int cr_lammps_log_update(cr_lammps_log *lg, const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  int rc = 0;
  if (fseek(f, lg->offset, SEEK_SET) != 0) {
    fclose(f);
    return -1;
  }
  char buf[16384];
  size_t got;
  while ((got = fread(buf, 1, sizeof buf, f)) > 0) {
    cr_lammps_log_feed(lg, buf, got);
    lg->offset += (long)got;
  }
  if (ferror(f)) rc = -1;
  fclose(f);
  return rc;
}

void cr_lammps_log_tail(const cr_lammps_log *lg, int lines, char *out,
                        size_t n) {
  if (n == 0) return;
  out[0] = '\0';
  size_t have = lg->tail_count < CR_LAMMPS_LOG_TAIL ? lg->tail_count
                                                    : CR_LAMMPS_LOG_TAIL;
  size_t want = lines < 0 ? 0 : (size_t)lines;
  if (want > have) want = have;
  size_t used = 0;
  for (size_t k = lg->tail_count - want; k < lg->tail_count; k++) {
    int w = snprintf(out + used, n - used, "%s%s", used ? " | " : "",
                     lg->tail[k % CR_LAMMPS_LOG_TAIL]);
    if (w < 0 || (size_t)w >= n - used) break;
    used += (size_t)w;
  }
}
