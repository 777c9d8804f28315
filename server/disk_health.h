/*
** disk_health: is the data directory still fit to take what the daemon
** accepts?  It must be writable, hold at least min_free_bytes, and still be
** the directory (and database) the daemon opened at start: a directory
** deleted or replaced under a running daemon leaves SQLite writing to an
** unlinked file, so that every later submission would vanish at the next
** start.  Job outcomes the store could not take (outcomes.h) count too.
** /v1/health reports the verdict (503 "degraded"), submissions are refused
** while it is not ok, and workers start no job meanwhile.
*/
#ifndef CREEPD_DISK_HEALTH_H
#define CREEPD_DISK_HEALTH_H

#include <stdint.h>

#include "api.h"

typedef enum {
  DISK_OK = 0,
  DISK_NOT_WRITABLE,     /* read-only file system, or no write permission */
  DISK_LOW_SPACE,        /* under min_free_bytes */
  DISK_REPLACED,         /* deleted, or another directory or database there now */
  DISK_OUTCOMES_PENDING  /* job outcomes the store has not taken yet */
} disk_problem;

typedef struct disk_status {
  disk_problem problem;
  int64_t free_bytes;    /* -1 when unknown */
  char message[256];     /* names no server path */
} disk_status;

/* Remembers the data directory and its database as they are now (call
** after the store is open); min_free_bytes is the threshold. */
int disk_health_init(const char *data_dir, uint64_t min_free_bytes);
uint64_t disk_health_min_free_bytes(void);
void disk_health_check(disk_status *out);
/* Stable names of the problems ("ok", "not_writable", ...). */
const char *disk_problem_name(disk_problem p);
/* 0 if a submission may be accepted; otherwise rs holds the refusal: 507
** (low space, with limit min_free_bytes) or 503 with Retry-After. */
int disk_health_refuse(api_response *rs, const char *what);

#endif
