/*
** suggest: nearest known name by edit distance (see suggest.h).
*/
#include "suggest.h"

#include <stdio.h>
#include <string.h>

/* Names are short (fields, flags); longer words are never a typo of one. */
#define WORD_MAX 64

static int min3(int a, int b, int c) {
  int m = a < b ? a : b;
  return m < c ? m : c;
}

int cr_edit_distance(const char *a, const char *b) {
  size_t n = strlen(a), m = strlen(b);
  if (n > WORD_MAX || m > WORD_MAX) return CR_SUGGEST_FAR;
  /* three rows of the (n+1) x (m+1) table: i-2, i-1, i */
  int rows[3][WORD_MAX + 1];
  for (size_t j = 0; j <= m; j++) rows[1][j] = (int)j;
  for (size_t i = 1; i <= n; i++) {
    int *cur = rows[(i + 1) % 3], *prev = rows[i % 3], *prev2 = rows[(i + 2) % 3];
    cur[0] = (int)i;
    for (size_t j = 1; j <= m; j++) {
      int cost = a[i - 1] != b[j - 1];
      int d = min3(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost);
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
          prev2[j - 2] + 1 < d)
        d = prev2[j - 2] + 1;
      cur[j] = d;
    }
  }
  return rows[(n + 1) % 3][m];
}

const char *cr_suggest(const char *word, const char *const *known) {
  const char *best = NULL;
  int best_d = CR_SUGGEST_FAR;
  int len = (int)strlen(word);
  for (const char *const *k = known; k && *k; k++) {
    int d = cr_edit_distance(word, *k);
    int allowed = (int)strlen(*k) / 3;
    if (allowed < 1) allowed = 1;
    if (d > 0 && d <= allowed && d < len && d < best_d) {
      best = *k;
      best_d = d;
    }
  }
  return best;
}

const char *cr_suggest_text(char *buf, size_t n, const char *word, const char *const *known) {
  const char *s = cr_suggest(word, known);
  if (s) snprintf(buf, n, " (did you mean \"%s\"?)", s);
  else if (n) buf[0] = '\0';
  return buf;
}
