/*
** test_suggest: the one "did you mean" helper (engine/common/suggest.c)
** that spec fields, creepctl's and `creepd run`'s flags and the list's
** query keys share: its distance and when it stays silent.
*/
#include "check.h"
#include "suggest.h"

int main(void) {
  CHECK_INT(cr_edit_distance("", ""), 0);
  CHECK_INT(cr_edit_distance("cells", "cells"), 0);
  CHECK_INT(cr_edit_distance("cell", "cells"), 1);        /* insertion */
  CHECK_INT(cr_edit_distance("--threds", "--threads"), 1);
  CHECK_INT(cr_edit_distance("lsit", "list"), 1);         /* neighbours swapped */
  CHECK_INT(cr_edit_distance("kitten", "sitting"), 3);
  CHECK_INT(cr_edit_distance("abc", ""), 3);
  char long_word[100];
  memset(long_word, 'a', sizeof long_word - 1);
  long_word[sizeof long_word - 1] = '\0';
  CHECK_INT(cr_edit_distance(long_word, "a"), CR_SUGGEST_FAR);

  static const char *const fields[] = {"cells", "length_m", "q_sc_m2_per_yr", "duration_s", NULL};
  CHECK_STR(cr_suggest("cell", fields), "cells");
  CHECK_STR(cr_suggest("lenght_m", fields), "length_m");
  CHECK_STR(cr_suggest("duratoin_s", fields), "duration_s");
  CHECK(cr_suggest("cells", fields) == NULL);    /* an exact name needs no hint */
  CHECK(cr_suggest("x", fields) == NULL);        /* nothing near */
  CHECK(cr_suggest("seed", fields) == NULL);
  CHECK(cr_suggest("ab", (const char *const[]){"cd", NULL}) == NULL); /* all of it replaced */
  static const char *const flags[] = {"--out", "--threads", NULL};
  CHECK_STR(cr_suggest("--threds", flags), "--threads");
  CHECK_STR(cr_suggest("--ot", flags), "--out");

  char buf[64];
  CHECK_STR(cr_suggest_text(buf, sizeof buf, "cell", fields), " (did you mean \"cells\"?)");
  CHECK_STR(cr_suggest_text(buf, sizeof buf, "zzzz", fields), "");
  return check_report("test_suggest");
}
