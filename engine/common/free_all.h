/*
** free_all: release the heap arrays a struct owns in one statement.
** Structs such as a neighbour list, a dump frame or a velocity window own
** a dozen arrays each; naming them once in a list, in the order the struct
** declares them, is easier to check against the struct than a column of
** free() calls, and free(NULL) keeps a half-built struct safe to release.
*/
#ifndef CR_FREE_ALL_H
#define CR_FREE_ALL_H
#include <stddef.h>
#include <stdlib.h>

static inline void cr_free_each(void *const *ptrs, size_t n) {
  for (size_t i = 0; i < n; i++) free(ptrs[i]);
}

#define CR_FREE_ALL(...)                                   \
  cr_free_each((void *const[]){__VA_ARGS__},               \
               sizeof((void *const[]){__VA_ARGS__}) / sizeof(void *))
#endif
