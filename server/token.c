/*
** token: making, checking and hashing bearer tokens (see token.h).
*/
#include "token.h"

#include <errno.h>
#include <string.h>
#include <sys/random.h>

#include "sha256.h"

#define TOKEN_BYTES 32

/* getrandom may return fewer bytes than asked (and EINTR) only for requests
** over 256 bytes or before the pool is ready; loop anyway. */
int token_random(unsigned char *buf, size_t n) {
  size_t got = 0;
  while (got < n) {
    ssize_t r = getrandom(buf + got, n - got, 0);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return -1;
    got += (size_t)r;
  }
  return 0;
}

int token_new(char out[TOKEN_LEN + 1]) {
  static const char hex[] = "0123456789abcdef";
  unsigned char raw[TOKEN_BYTES];
  if (token_random(raw, sizeof raw) < 0) return -1;
  size_t p = strlen(TOKEN_PREFIX);
  memcpy(out, TOKEN_PREFIX, p);
  for (size_t i = 0; i < TOKEN_BYTES; i++) {
    out[p++] = hex[raw[i] >> 4];
    out[p++] = hex[raw[i] & 15];
  }
  out[p] = '\0';
  memset(raw, 0, sizeof raw);
  return 0;
}

int token_well_formed(const char *s, size_t n) {
  size_t p = strlen(TOKEN_PREFIX);
  if (n != TOKEN_LEN || strncmp(s, TOKEN_PREFIX, p) != 0) return 0;
  for (size_t i = p; i < n; i++)
    if (!((s[i] >= '0' && s[i] <= '9') || (s[i] >= 'a' && s[i] <= 'f'))) return 0;
  return 1;
}

void token_hash_hex(const char *token, size_t n, char hex[65]) { sha256_hex(token, n, hex); }

int token_digest_equal(const char *a, const char *b) {
  unsigned char diff = 0;
  for (size_t i = 0; i < 64; i++) diff |= (unsigned char)(a[i] ^ b[i]);
  return diff == 0;
}
