/*
** kinds: kind registry (see kinds.h).  Adding a kind is its adapter file in
** an engine library plus one registry line below (with its header's include
** and, when it is a new engine, its library in server/CMakeLists.txt).
*/
#include "kinds.h"

#include <stdio.h>
#include <string.h>

#include "dem_kind.h"
#include "flux_fit_kind.h"
#include "landscape_kind.h"
#include "sweep_kind.h"

#define KINDS_MAX 32

typedef struct entry {
  const cr_kind *kind;
  unsigned flags;
  void *config;
} entry;

static entry table[KINDS_MAX];
static size_t table_len;
static int builtins_done;
static const cr_kind_host *host_services;

int kinds_register(const cr_kind *kind, unsigned flags) {
  if (!kind || !kind->name || table_len >= KINDS_MAX) return -1;
  if (kinds_find(kind->name, NULL)) return -1;
  table[table_len++] = (entry){kind, flags, NULL};
  return 0;
}

void kinds_init(void) {
  if (builtins_done) return;
  builtins_done = 1;
  kinds_register(&cr_kind_landscape, 0);
  kinds_register(&cr_kind_flux_fit, 0);
  kinds_register(&cr_kind_dem, KIND_CLI_ONLY); /* a packing file on the server */
  kinds_register(&cr_kind_dem_sweep, 0);
}

static entry *entry_of(const cr_kind *kind) {
  for (size_t i = 0; i < table_len; i++)
    if (table[i].kind == kind) return &table[i];
  return NULL;
}

int kinds_configure(const json_t *settings, const cr_kind_host *host, kinds_note_fn note,
                    cr_error *err) {
  kinds_unconfigure();
  host_services = host;
  for (size_t i = 0; i < table_len; i++) {
    const cr_kind *k = table[i].kind;
    if (!k->configure) continue;
    char text[1024] = "";
    cr_error mine;
    cr_error_clear(&mine);
    table[i].config = k->configure(settings, text, sizeof text, &mine);
    if (!table[i].config) {
      cr_error_set(err, mine.code ? mine.code : CR_EINTERNAL, mine.field, "%s: %s", k->name,
                   mine.message[0] ? mine.message : "settings refused");
      kinds_unconfigure();
      return -1;
    }
    if (note && text[0]) note(k->name, text);
  }
  return 0;
}

void kinds_unconfigure(void) {
  for (size_t i = 0; i < table_len; i++) {
    if (table[i].config && table[i].kind->config_free)
      table[i].kind->config_free(table[i].config);
    table[i].config = NULL;
  }
  host_services = NULL;
}

const void *kinds_config(const cr_kind *kind) {
  const entry *e = entry_of(kind);
  return e ? e->config : NULL;
}

const cr_kind_host *kinds_host(void) { return host_services; }

int kinds_units(const char *name, const json_t *params) {
  const cr_kind *k = kinds_find(name, NULL);
  if (!k || !k->units) return 1;
  int n = k->units(params);
  return n >= 1 ? n : 1;
}

const cr_kind *kinds_find(const char *name, unsigned *flags) {
  for (size_t i = 0; i < table_len; i++)
    if (strcmp(table[i].kind->name, name) == 0) {
      if (flags) *flags = table[i].flags;
      return table[i].kind;
    }
  return NULL;
}

size_t kinds_count(void) { return table_len; }

const cr_kind *kinds_at(size_t i, unsigned *flags) {
  if (i >= table_len) return NULL;
  if (flags) *flags = table[i].flags;
  return table[i].kind;
}

void kinds_list_text(int http_only, char *out, size_t n) {
  size_t used = 0;
  out[0] = '\0';
  for (size_t i = 0; i < table_len && used < n; i++) {
    if (http_only && (table[i].flags & KIND_CLI_ONLY)) continue;
    int w = snprintf(out + used, n - used, "%s\"%s\"", used ? ", " : "",
                     table[i].kind->name);
    if (w < 0) break;
    used += (size_t)w;
  }
  if (!out[0]) snprintf(out, n, "(none)");
}
