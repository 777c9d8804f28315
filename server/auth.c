/*
** auth: bearer tokens to users, and the visibility rules (see auth.h).
*/
#include "auth.h"

#include <string.h>
#include <strings.h>

#include "token.h"

static _Thread_local const user_info *current_caller;

auth_result auth_resolve(const char *authorization, user_info *out) {
  if (!authorization) return AUTH_MISSING;
  const char *p = authorization;
  while (*p == ' ' || *p == '\t') p++;
  if (strncasecmp(p, "Bearer", 6) != 0 || (p[6] != ' ' && p[6] != '\t')) return AUTH_BAD;
  p += 6;
  while (*p == ' ' || *p == '\t') p++;
  size_t n = strlen(p);
  while (n > 0 && (p[n - 1] == ' ' || p[n - 1] == '\t')) n--;
  int found = users_find_by_token(p, n, out);
  if (found < 0) return AUTH_ERROR;
  return found == 1 ? AUTH_OK : AUTH_BAD;
}

int auth_query_has_token(const char *key, const char *value) {
  if (strcasecmp(key, "access_token") == 0 || strcasecmp(key, "token") == 0) return 1;
  if (value && strstr(value, TOKEN_PREFIX)) return 1;
  return strstr(key, TOKEN_PREFIX) != NULL;
}

int auth_can_read(const user_info *caller, int64_t owner_id, int shared) {
  if (!caller) return 0;
  return caller->admin || shared || (owner_id != 0 && owner_id == caller->id);
}

int auth_can_change(const user_info *caller, int64_t owner_id) {
  if (!caller) return 0;
  return caller->admin || (owner_id != 0 && owner_id == caller->id);
}

void auth_set_current(const user_info *caller) { current_caller = caller; }
const user_info *auth_current(void) { return current_caller; }
