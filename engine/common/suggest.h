/*
** suggest: "did you mean" for a misspelt name.
**
** One helper serves every place a user types a name from a known list: spec
** fields (spec_reader.c's unknown-field error), creepctl's and `creepd run`'s
** flags.  Distance is Damerau-Levenshtein (optimal string alignment: a
** transposition of neighbours counts one edit), so "threds", "cell" and
** "--limti" all find their name.
*/
#ifndef CR_SUGGEST_H
#define CR_SUGGEST_H

#include <stddef.h>

/* Edits (insert, delete, substitute, swap neighbours) from a to b, capped at
** CR_SUGGEST_FAR for long or very different strings. */
#define CR_SUGGEST_FAR 99
int cr_edit_distance(const char *a, const char *b);

/* The known name nearest to word (the first of equals), when it is close
** enough to be a typo: at most one edit per three characters of the known
** name, and at least one, and fewer edits than word has characters; else
** NULL.  known is NULL-terminated. */
const char *cr_suggest(const char *word, const char *const *known);

/* " (did you mean \"NAME\"?)" into buf, or "" when nothing is near; returns
** buf, for a message's last %s. */
const char *cr_suggest_text(char *buf, size_t n, const char *word, const char *const *known);

#endif
