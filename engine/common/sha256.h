/*
** sha256: the SHA-256 digest (FIPS 180-4), for spec hashes and result file
** checksums.  Written here because no Debian crypto library is otherwise a
** dependency of creepd and a checksum does not justify one.
*/
#ifndef CREEPD_SHA256_H
#define CREEPD_SHA256_H

#include <stddef.h>
#include <stdint.h>

typedef struct sha256_ctx {
  uint32_t h[8];
  uint64_t length_bytes;
  unsigned char block[64];
  size_t block_used;
} sha256_ctx;

void sha256_init(sha256_ctx *c);
void sha256_update(sha256_ctx *c, const void *data, size_t n);
void sha256_final(sha256_ctx *c, unsigned char digest[32]);

/* One-shot digest as 64 lowercase hex digits plus NUL. */
void sha256_hex(const void *data, size_t n, char hex[65]);
void sha256_to_hex(const unsigned char digest[32], char hex[65]);
/* Digest of a whole file; 0 on success, -1 on an I/O error. */
int sha256_file_hex(const char *path, char hex[65]);

#endif
