/*
** lammps_log: follows a growing LAMMPS log file for progress and errors.
**
** LAMMPS writes, for every run, a thermo header ("Step Time Atoms ...", the
** columns of thermo_style custom) and then one numeric row per thermo step;
** `thermo_modify flush yes` makes the rows reach the file as they happen.
** The parser is fed bytes as the file grows and keeps: the latest step and
** simulated time from the thermo rows, the "CREEPD_STEP N" line that the
** generated decks print at the end of a segment, the first "ERROR" line, the
** "Loop time of T on P procs for N steps" totals (the measured step rate),
** and a ring of the last lines, which go into the error of a failed angle.
*/
#ifndef CR_LAMMPS_LOG_H
#define CR_LAMMPS_LOG_H

#include <stddef.h>

#define CR_LAMMPS_LOG_TAIL 16
#define CR_LAMMPS_LOG_LINE 512

typedef struct cr_lammps_log {
  long offset;                        /* bytes of the file consumed */
  char partial[CR_LAMMPS_LOG_LINE];   /* an unfinished last line */
  size_t partial_len;
  int col_step, col_time, n_cols;     /* thermo header columns, -1 unknown */
  int have_step;
  long long step;                     /* latest thermo step */
  double time_s;                      /* its simulated time (NAN unknown) */
  int have_final;
  long long final_step;               /* from "CREEPD_STEP N" */
  char error[CR_LAMMPS_LOG_LINE];     /* first line starting with ERROR */
  double loop_time_s;                 /* sum of "Loop time of T" */
  long long loop_steps;               /* sum of "... for N steps" */
  char tail[CR_LAMMPS_LOG_TAIL][CR_LAMMPS_LOG_LINE];
  size_t tail_count;                  /* lines seen (ring index = count % N) */
} cr_lammps_log;

void cr_lammps_log_init(cr_lammps_log *lg);
/* Feeds raw bytes (any split, lines may span calls). */
void cr_lammps_log_feed(cr_lammps_log *lg, const char *data, size_t n);
/* Reads what the file at path gained since the last call; a missing file is
** not an error (the process may not have created it yet).  Returns 0, -1 on
** a read error. */
int cr_lammps_log_update(cr_lammps_log *lg, const char *path);
/* Flushes an unterminated last line (at process exit). */
void cr_lammps_log_finish(cr_lammps_log *lg);
/* The last `lines` lines (at most CR_LAMMPS_LOG_TAIL), joined by " | ". */
void cr_lammps_log_tail(const cr_lammps_log *lg, int lines, char *out,
                        size_t n);

#endif
