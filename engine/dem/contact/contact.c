/*
** contact: the registry of contact laws (contact.h) and the dispatch of
** params.contact to the law it names.  Adding a law is one new file
** defining its dem_contact_law plus one line in laws[]; the list of model
** names in error messages comes from here.
*/
#include <stdio.h>
#include <string.h>

#include "contact.h"
#include "spec_reader.h"

/* laws[0] is the default model. */
static const dem_contact_law *const laws[] = {&dem_law_hertz_mindlin};
#define N_LAWS (sizeof laws / sizeof laws[0])

const dem_contact_law *dem_contact_law_find(const char *name) {
  if (!name) return NULL;
  for (size_t k = 0; k < N_LAWS; k++)
    if (strcmp(laws[k]->name, name) == 0) return laws[k];
  return NULL;
}

const dem_contact_law *dem_contact_law_at(size_t k) {
  return k < N_LAWS ? laws[k] : NULL;
}

void dem_contact_default(dem_contact_params *p) { laws[0]->default_params(p); }

int dem_contact_read(const json_t *contact, const char *path,
                     dem_contact_params *p, cr_error *err) {
  if (!contact) {
    dem_contact_default(p);
    return 0;
  }
  const char *names[N_LAWS + 1];
  for (size_t k = 0; k < N_LAWS; k++) names[k] = laws[k]->name;
  names[N_LAWS] = NULL;
  int k = 0;
  if (cr_spec_enum(contact, path, "model", 0, laws[0]->name, names, &k, err))
    return -1;
  return laws[k]->read_params(contact, path, p, err);
}

int dem_contact_check(const dem_contact_params *p, const char *path,
                      cr_error *err) {
  const dem_contact_law *law = dem_contact_law_find(p->model);
  if (law) return law->check_params(p, path, err);
  char f[CR_PATH_MAX], known[256] = "";
  for (size_t k = 0, used = 0; k < N_LAWS && used < sizeof known; k++) {
    int w = snprintf(known + used, sizeof known - used, "%s\"%s\"",
                     k ? ", " : "", laws[k]->name);
    if (w < 0) break;
    used += (size_t)w;
  }
  cr_path_key(f, path, "model");
  return cr_error_set(err, CR_EINVAL, f, "must be one of %s, got \"%.64s\"",
                      known, p->model ? p->model : "(null)");
}

json_t *dem_contact_to_json(const dem_contact_params *p) {
  const dem_contact_law *law = dem_contact_law_find(p->model);
  return law ? law->write_params(p) : NULL;
}
