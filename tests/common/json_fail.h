/*
** json_fail: jansson allocation failures for the tests, through jansson's
** own allocator hook (json_set_alloc_funcs: libjansson's mallocs are out of
** reach of -Wl,--wrap).  json_fail_install() once; json_fail_arm(k) makes
** the k-th allocation from then on return NULL (0: none fail), and
** json_fail_hit says whether it came.
*/
#ifndef CR_TESTS_COMMON_JSON_FAIL_H
#define CR_TESTS_COMMON_JSON_FAIL_H

#include <jansson.h>
#include <stdlib.h>

static long json_fail_count, json_fail_at;
static int json_fail_hit;

static void *json_fail_malloc(size_t n) {
  if (json_fail_at > 0 && ++json_fail_count == json_fail_at) {
    json_fail_hit = 1;
    return NULL;
  }
  return malloc(n);
}

static inline void json_fail_install(void) { json_set_alloc_funcs(json_fail_malloc, free); }

static inline void json_fail_arm(long k) {
  json_fail_count = 0;
  json_fail_at = k;
  json_fail_hit = 0;
}

/* Stops failing; json_fail_hit stays for the caller to read. */
static inline void json_fail_disarm(void) { json_fail_at = 0; }

#endif
