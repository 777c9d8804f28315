/*
** presets: a kind's named parameter sets, and the one rule by which a
** spec's params override them, for every kind that has presets (landscape,
** dem_sweep).
**
** {"kind": K, "preset": NAME, "params": P}: the preset's params with P
** merged over them (cr_json_merge: objects merge key by key, anything else,
** arrays included, is replaced; a null replaces too, and the kinds' readers
** take a null as absent, so it removes a preset's field).  A member named in
** the table's `whole` list is replaced whole by P's, and one in `typed` is
** replaced whole when P's names another "type" than the preset's (it then
** shares no fields with it).  The result goes to the kind's own reader, the
** one a hand-written spec goes through: a preset is a spec, never a second
** set of rules.
*/
#ifndef CR_PRESETS_H
#define CR_PRESETS_H

#include <jansson.h>

#include "cr_error.h"

typedef struct cr_preset_table {
  const char *const *names;  /* NULL-terminated */
  const char *const *params; /* the JSON text of each one's params, same order */
  const char *const *whole;  /* members replaced whole; NULL or NULL-terminated */
  const char *const *typed;  /* replaced whole on another "type"; likewise */
  /* Fields renamed to carry their unit; a spec's old spelling wins the
  ** merge (cr_spec_respell_like).  NULL: none. */
  const struct cr_spec_alias_site *aliases;
} cr_preset_table;

/* The params of preset name (a new reference), or NULL if there is none. */
json_t *cr_preset_params(const cr_preset_table *t, const char *name);

/* The params to validate: without a preset a copy of params (then
** required: "params: is required"); with one, the preset's params under
** params.  An unknown name is refused on the field "preset", listing the
** names.  New reference, or NULL with *err. */
json_t *cr_preset_apply(const cr_preset_table *t, const json_t *params,
                        const char *name, cr_error *err);

#endif
