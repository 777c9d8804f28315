/*
** request_id: checking and making request ids (see request_id.h).
*/
#include "request_id.h"

#include <stdatomic.h>
#include <stdio.h>
#include <string.h>

#include "timeutil.h"
#include "token.h"

int request_id_valid(const char *s) {
  size_t n = s ? strlen(s) : 0;
  if (n < 1 || n > REQUEST_ID_MAX) return 0;
  for (size_t i = 0; i < n; i++) {
    char ch = s[i];
    int ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
             ch == '.' || ch == '_' || ch == ':' || ch == '-';
    if (!ok) return 0;
  }
  return 1;
}

void request_id_pick(const char *given, char out[REQUEST_ID_MAX + 1]) {
  if (request_id_valid(given)) {
    snprintf(out, REQUEST_ID_MAX + 1, "%s", given);
    return;
  }
  unsigned char raw[16];
  if (token_random(raw, sizeof raw) < 0) {
    /* Unique within this process even without the kernel's randomness. */
    static atomic_llong counter;
    snprintf(out, REQUEST_ID_MAX + 1, "t%lld-%lld", (long long)time_now_ms(),
             (long long)atomic_fetch_add(&counter, 1));
    return;
  }
  for (size_t i = 0; i < sizeof raw; i++) snprintf(out + 2 * i, 3, "%02x", raw[i]);
}
