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

/* after[k]: a job id, or {"array_index": N}. */
static int read_dep(const json_t *v, const char *field, submission_dep *d, cr_error *err) {
  if (json_is_integer(v)) {
    json_int_t id = json_integer_value(v);
    if (id < 1 || id > ((json_int_t)1 << 53))
      return cr_error_set(err, CR_EINVAL, field, "must be a job id (a positive integer), got %lld",
                          (long long)id), -1;
    d->id = id;
    return 0;
  }
  static const char *const keys[] = {"array_index", NULL};
  long long index;
  if (!json_is_object(v))
    return cr_error_set(err, CR_EINVAL, field,
                        "must be a job id or {\"array_index\": N} (an element of the same array)"), -1;
  if (cr_spec_no_unknown_keys(v, field, keys, err) < 0 ||
      cr_spec_integer(v, field, "array_index", 1, 0, &index, err) < 0)
    return -1;
  if (index < 0) {
    char f[CR_PATH_MAX];
    cr_path_key(f, field, "array_index");
    return cr_error_set(err, CR_EINVAL, f, "must be >= 0, got %lld", index), -1;
  }
  d->id = 0;
  d->index = (size_t)index;
  return 0;
}

/* "after": at most SUBMISSION_AFTER_MAX distinct entries; only over HTTP
** (a job of `creepd run` has no queue to wait in) and not with reuse (a
** reused job is answered at once). */
static int read_after(const json_t *spec, int via_http, submission *out, cr_error *err) {
  const json_t *after = NULL;
  if (cr_spec_array(spec, "", "after", 0, &after, err) < 0) return -1;
  if (!after) return 0;
  if (!via_http)
    return cr_error_set(err, CR_EINVAL, "after", "only for jobs submitted to the daemon; "
                        "`creepd run` runs the spec at once"), -1;
  if (out->reuse && json_array_size(after) > 0)
    return cr_error_set(err, CR_EINVAL, "after", "cannot go with reuse: a reused job is "
                        "answered at once, before the jobs it would wait for"), -1;
  if (json_array_size(after) > SUBMISSION_AFTER_MAX)
    return cr_error_set(err, CR_EINVAL, "after", "must name at most %d jobs, got %zu",
                        SUBMISSION_AFTER_MAX, json_array_size(after)), -1;
  size_t k;
  const json_t *v;
  json_array_foreach(after, k, v) {
    char field[CR_PATH_MAX];
    cr_path_index(field, "after", k);
    submission_dep *d = &out->after[k];
    if (read_dep(v, field, d, err) < 0) return -1;
    for (size_t e = 0; e < k; e++)
      if (out->after[e].id == d->id && (d->id > 0 || out->after[e].index == d->index))
        return cr_error_set(err, CR_EINVAL, field, "names the same job as after[%zu]", e), -1;
    out->n_after = k + 1;
  }
  return 0;
}

int submission_validate(const json_t *spec, int via_http,
                        const cr_spec_opts *opts, submission *out,
                        cr_error *err) {
  static const char *const allowed[] = {"kind", "name", "priority", "reuse",
                                        "shared", "preset", "params", "after", NULL};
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
  if (read_after(spec, via_http, out, err) < 0) {
    submission_free(out);
    return -1;
  }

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
