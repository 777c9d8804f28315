/*
** submission: envelope validation shared by the HTTP API and `creepd run`
** (see submission.h).
*/
#include "submission.h"

#include <stdlib.h>
#include <string.h>

#include "canon.h"
#include "kinds.h"
#include "spec_reader.h"

static size_t utf8_chars(const char *s) {
  size_t n = 0;
  for (; *s; s++)
    if (((unsigned char)*s & 0xC0) != 0x80) n++;
  return n;
}

static int read_kind(const json_t *spec, int via_http, const cr_kind **kind,
                     cr_error *err) {
  const json_t *v = json_object_get(spec, "kind");
  if (!v || json_is_null(v))
    return cr_error_set(err, CR_EINVAL, "kind", "is required"), -1;
  if (!json_is_string(v))
    return cr_error_set(err, CR_EINVAL, "kind", "must be a string"), -1;
  const char *name = json_string_value(v);
  unsigned flags = 0;
  *kind = kinds_find(name, &flags);
  char known[512];
  kinds_list_text(via_http, known, sizeof known);
  if (!*kind) {
    cr_error_set(err, CR_EINVAL, "kind", "unknown kind \"%.64s\"; known kinds: %s",
                 name, known);
    return -1;
  }
  if (via_http && (flags & KIND_CLI_ONLY)) {
    cr_error_set(err, CR_EINVAL, "kind",
                 "kind \"%s\" reads files on the server and runs only with "
                 "`creepd run`; kinds accepted over HTTP: %s",
                 name, known);
    return -1;
  }
  return 0;
}

static int read_name(const json_t *spec, char **name, cr_error *err) {
  const json_t *v = json_object_get(spec, "name");
  *name = NULL;
  if (!v || json_is_null(v)) return 0;
  if (!json_is_string(v))
    return cr_error_set(err, CR_EINVAL, "name", "must be a string or null"), -1;
  size_t chars = utf8_chars(json_string_value(v));
  if (chars > SUBMISSION_NAME_MAX_CHARS) {
    cr_error_set(err, CR_EINVAL, "name", "must be at most %d characters, got %zu",
                 SUBMISSION_NAME_MAX_CHARS, chars);
    return -1;
  }
  if (strlen(json_string_value(v)) != json_string_length(v))
    return cr_error_set(err, CR_EINVAL, "name", "must not contain NUL"), -1;
  *name = strdup(json_string_value(v));
  if (!*name) return cr_error_set(err, CR_ENOMEM, "name", "out of memory"), -1;
  return 0;
}

int submission_validate(const json_t *spec, int via_http,
                        const cr_spec_opts *opts, submission *out,
                        cr_error *err) {
  static const char *const allowed[] = {"kind", "name", "priority", "reuse",
                                        "shared", "preset", "params", NULL};
  memset(out, 0, sizeof *out);
  if (!json_is_object(spec)) {
    cr_error_set(err, CR_EINVAL, NULL, "the job spec must be a JSON object");
    return -1;
  }
  if (cr_spec_no_unknown_keys(spec, "", allowed, err) < 0) return -1;
  if (read_kind(spec, via_http, &out->kind, err) < 0) return -1;
  long long priority;
  if (cr_spec_integer(spec, "", "priority", 0, 0, &priority, err) < 0 ||
      cr_rule_range((double)priority, -100, 100, "priority", err) < 0)
    return -1;
  out->priority = (int)priority;
  if (cr_spec_bool(spec, "", "reuse", 0, 0, &out->reuse, err) < 0) return -1;
  if (cr_spec_bool(spec, "", "shared", 0, 0, &out->shared, err) < 0) return -1;
  const json_t *preset = json_object_get(spec, "preset");
  if (preset && !json_is_null(preset) && !json_is_string(preset))
    return cr_error_set(err, CR_EINVAL, "preset", "must be a string"), -1;
  const json_t *params = NULL;
  if (cr_spec_object(spec, "", "params", 0, &params, err) < 0) return -1;
  if (read_name(spec, &out->name, err) < 0) return -1;

  /* The kind's settings and the host's services come from the registry. */
  cr_spec_opts kind_opts = opts ? *opts : (cr_spec_opts){0};
  kind_opts.config = kinds_config(out->kind);
  kind_opts.host = kinds_host();
  out->params = out->kind->validate(
      params, json_is_string(preset) ? json_string_value(preset) : NULL, &kind_opts,
      err);
  if (!out->params) {
    if (err->code == CR_OK)
      cr_error_set(err, CR_EINTERNAL, "params", "kind \"%s\" rejected the params without a reason",
                   out->kind->name);
    submission_free(out);
    return -1;
  }
  if (!json_is_object(out->params) ||
      canon_spec_hash(out->kind->name, out->params, out->spec_hash) < 0) {
    cr_error_set(err, CR_EINTERNAL, "params", "kind \"%s\" produced params that cannot be hashed",
                 out->kind->name);
    submission_free(out);
    return -1;
  }
  return 0;
}

void submission_free(submission *s) {
  if (!s) return;
  free(s->name);
  json_decref(s->params);
  s->name = NULL;
  s->params = NULL;
}
