/*
** settings: reading a kind's limits from the daemon's settings object (the
** JSON of its config keys that cr_kind.configure receives).
*/
#ifndef CR_SETTINGS_H
#define CR_SETTINGS_H

#include <jansson.h>

#include "cr_error.h"

/* settings[key] into *out when present (absent: *out is kept); -1 with err
** on key when it is not a number. */
int cr_settings_number(const json_t *settings, const char *key, double *out,
                       cr_error *err);

#endif
