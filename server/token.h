/*
** token: the bearer tokens of creepd's users.  A token is "creepd_" and 64
** hex digits, 256 bits from getrandom(2); only its SHA-256 (hex) is ever
** stored, and the comparison of digests takes the same time whatever they
** hold.  The prefix lets a leaked token be recognised (secret scanners, the
** query-string refusal) and a malformed one be refused before any lookup.
*/
#ifndef CREEPD_TOKEN_H
#define CREEPD_TOKEN_H

#include <stddef.h>

#define TOKEN_PREFIX "creepd_"
#define TOKEN_LEN 71 /* prefix + 64 hex digits */

/* n bytes from the kernel's random source (getrandom); 0, or -1. */
int token_random(unsigned char *buf, size_t n);
/* A new token into out (NUL-terminated); 0, or -1 if the kernel's random
** source failed (errno set). */
int token_new(char out[TOKEN_LEN + 1]);
/* 1 if s (n bytes) has the form of a token. */
int token_well_formed(const char *s, size_t n);
/* The SHA-256 of the token's text, as 64 hex digits: what the store keeps. */
void token_hash_hex(const char *token, size_t n, char hex[65]);
/* 1 if the two 64-digit digests are equal, in time independent of where
** they differ. */
int token_digest_equal(const char *a, const char *b);

#endif
