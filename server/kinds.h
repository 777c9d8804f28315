/*
** kinds: the registry of job kinds, name -> const cr_kind*, with each
** kind's config (from its configure()) and the host services lent to every
** kind.  Everything else the daemon and creepctl know of a kind comes from
** what its cr_kind declares (engine/common/kind.h).
**
** Every engine library is always built and linked, so every built-in kind
** is registered (kinds_init: one line per kind).  Each entry carries flags; a CLI-only kind (one whose spec names files on
** the server, such as the DEM single-angle kind "dem") is runnable with
** `creepd run` but refused over HTTP.  The registry is its own library
** (creepd_kinds) so that creepctl finds the kinds' summaries in it too.
*/
#ifndef CREEPD_KINDS_H
#define CREEPD_KINDS_H

#include <jansson.h>
#include <stddef.h>

#include "kind.h"

enum { KIND_CLI_ONLY = 1u };

/* Registers the built-in kinds; idempotent.  Call before threads start. */
void kinds_init(void);
/* Adds a kind (tests register their own); -1 if the name is taken or the
** table is full.  Call before threads start. */
int kinds_register(const cr_kind *kind, unsigned flags);

/* Hands each kind its settings (the daemon's config as a JSON object) and
** sets the host's services.  note(kind, text) gets each kind's one-line
** account of its settings.  0, or -1 with err naming the kind and the
** setting.  Call once, before threads start; without it every kind runs
** on its defaults and without host services (`creepd run`). */
typedef void (*kinds_note_fn)(const char *kind, const char *text);
int kinds_configure(const json_t *settings, const cr_kind_host *host, kinds_note_fn note,
                    cr_error *err);
/* Frees the configs (kinds_configure may be called again afterwards). */
void kinds_unconfigure(void);
/* The kind's config (NULL: defaults) and the host services (may be NULL). */
const void *kinds_config(const cr_kind *kind);
const cr_kind_host *kinds_host(void);

/* >= 1: the parallel parts of a job of kind name (1 if it has no units). */
int kinds_units(const char *name, const json_t *params);

const cr_kind *kinds_find(const char *name, unsigned *flags);
size_t kinds_count(void);
const cr_kind *kinds_at(size_t i, unsigned *flags);

/* "a", "b" and "c": the names reachable over HTTP (http_only) or all, for
** error messages.  Writes into out (size n). */
void kinds_list_text(int http_only, char *out, size_t n);

#endif
