/*
** check: the assertion macros of every C test (tests/client, tests/server,
** tests/sweep, tests/dem, tests/landscape).  A failed check prints file:line,
** the expression and the values compared, counts, and the test goes on, so
** one run shows every broken case; main returns check_report("name").
**
**   CHECK(cond)                             cond holds
**   CHECK_MSG(cond, fmt, ...)               ... and says why when not
**   CHECK_INT(got, want)                    equal as long long
**   CHECK_STR(got, want)                    equal strings (NULL fails)
**   CHECK_HAS(haystack, needle)             haystack contains needle
**   CHECK_NEAR(got, want, tol_abs, tol_rel) |got - want| <= tol_abs +
**                                           tol_rel |want| (NaN fails)
**   REQUIRE_OK(expr, err)                   expr is 0, else counts, prints
**                                           err.message (a cr_error) and
**                                           returns 1 from the caller: for
**                                           steps the rest cannot run without
** Test areas add tests/common to their include directories.
*/
#ifndef CR_TESTS_COMMON_CHECK_H
#define CR_TESTS_COMMON_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int check_failures;

#define CHECK(cond)                                                          \
  do {                                                                       \
    if (!(cond)) {                                                           \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      check_failures++;                                                      \
    }                                                                        \
  } while (0)

#define CHECK_MSG(cond, ...)                                                 \
  do {                                                                       \
    if (!(cond)) {                                                           \
      fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                                          \
      fputc('\n', stderr);                                                   \
      check_failures++;                                                      \
    }                                                                        \
  } while (0)

#define CHECK_INT(got, want)                                                 \
  do {                                                                       \
    long long g_ = (long long)(got), w_ = (long long)(want);                 \
    if (g_ != w_) {                                                          \
      fprintf(stderr, "%s:%d: CHECK_INT failed: %s = %lld, want %lld\n",     \
              __FILE__, __LINE__, #got, g_, w_);                             \
      check_failures++;                                                      \
    }                                                                        \
  } while (0)

/* Both strings in brackets on lines of their own: outputs are often long. */
#define CHECK_STR(got, want)                                                 \
  do {                                                                       \
    const char *g_ = (got), *w_ = (want);                                    \
    if (!g_ || !w_ || strcmp(g_, w_) != 0) {                                 \
      fprintf(stderr, "%s:%d: CHECK_STR failed: %s =\n  [%s]\nwant\n  [%s]\n", \
              __FILE__, __LINE__, #got, g_ ? g_ : "(null)",                  \
              w_ ? w_ : "(null)");                                           \
      check_failures++;                                                      \
    }                                                                        \
  } while (0)

#define CHECK_HAS(haystack, needle)                                          \
  do {                                                                       \
    const char *h_ = (haystack), *n_ = (needle);                             \
    if (!h_ || !strstr(h_, n_)) {                                            \
      fprintf(stderr, "%s:%d: CHECK_HAS failed: %s lacks [%s]; it is:\n%s\n", \
              __FILE__, __LINE__, #haystack, n_, h_ ? h_ : "(null)");        \
      check_failures++;                                                      \
    }                                                                        \
  } while (0)

#define CHECK_NEAR(got, want, tol_abs, tol_rel)                              \
  do {                                                                       \
    double g_ = (got), w_ = (want), ta_ = (tol_abs), tr_ = (tol_rel);        \
    if (!(fabs(g_ - w_) <= ta_ + tr_ * fabs(w_))) {                          \
      fprintf(stderr,                                                        \
              "%s:%d: CHECK_NEAR failed: %s = %.17g, want %.17g "            \
              "(tolerance %.3g + %.3g relative)\n",                          \
              __FILE__, __LINE__, #got, g_, w_, ta_, tr_);                   \
      check_failures++;                                                      \
    }                                                                        \
  } while (0)

#define REQUIRE_OK(expr, err)                                                \
  do {                                                                       \
    if ((expr) != 0) {                                                       \
      fprintf(stderr, "%s:%d: REQUIRE_OK failed: %s: %s\n", __FILE__,        \
              __LINE__, #expr, (err).message);                               \
      check_failures++;                                                      \
      return 1;                                                              \
    }                                                                        \
  } while (0)

/* Prints the verdict; 1 when a check failed, else 0 (main's exit status). */
static inline int check_report(const char *name) {
  if (check_failures) fprintf(stderr, "%s: %d check(s) failed\n", name, check_failures);
  else printf("%s: all checks passed\n", name);
  return check_failures ? 1 : 0;
}

#endif
