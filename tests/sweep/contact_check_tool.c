/*
** contact_check_tool: the engine's own check of contact parameters
** (dem_params_check, as dem_sim_create and a checkpoint load run it) on the
** values of params.contact of each job spec file, taken as they are, with
** no reader in between: numbers straight into dem_contact_params, damping
** and model by name (an unknown damping name becomes an invalid enum
** value).  One line per file, as dem_validate_spec and sweep_validate_spec:
**     FILE<TAB>OK
**     FILE<TAB>ERR<TAB>FIELD<TAB>MESSAGE
** --models prints the registry's contact laws, one per line.
** test_contact_rules.py compares the verdicts with the kinds' validators
** and the JSON Schemas.
*/
#include <jansson.h>
#include <stdio.h>
#include <string.h>

#include "contact.h"
#include "dem.h"

static void take_number(const json_t *c, const char *key, double *out) {
  const json_t *v = json_object_get(c, key);
  if (json_is_number(v)) *out = json_number_value(v);
}

/* Raw values of contact over the engine's defaults (p->model borrows c). */
static void raw_contact(const json_t *c, dem_contact_params *p) {
  take_number(c, "E_Pa", &p->E_Pa);
  take_number(c, "poisson", &p->poisson);
  take_number(c, "friction", &p->friction);
  take_number(c, "restitution", &p->restitution);
  take_number(c, "tangential_damping", &p->tangential_damping);
  const json_t *v = json_object_get(c, "limit_damping");
  if (json_is_boolean(v)) p->limit_damping = json_is_true(v);
  v = json_object_get(c, "model");
  if (json_is_string(v)) p->model = json_string_value(v);
  v = json_object_get(c, "damping");
  if (json_is_string(v)) {
    const char *d = json_string_value(v);
    p->damping = strcmp(d, "tsuji") == 0 ? DEM_DAMPING_TSUJI
                 : strcmp(d, "coeff_restitution") == 0
                     ? DEM_DAMPING_COEFF_RESTITUTION
                     : (dem_damping)99;
  }
}

int main(int argc, char **argv) {
  if (argc == 2 && strcmp(argv[1], "--models") == 0) {
    const dem_contact_law *law;
    for (size_t k = 0; (law = dem_contact_law_at(k)); k++)
      printf("%s\n", law->name);
    return 0;
  }
  for (int i = 1; i < argc; i++) {
    json_error_t je;
    cr_error err;
    cr_error_clear(&err);
    json_t *spec = json_load_file(argv[i], 0, &je);
    if (!spec) {
      fprintf(stderr, "%s: not JSON: %s\n", argv[i], je.text);
      return 2;
    }
    dem_params p;
    dem_params_default(&p);
    raw_contact(json_object_get(json_object_get(spec, "params"), "contact"),
                &p.contact);
    if (dem_params_check(&p, &err) == 0) printf("%s\tOK\n", argv[i]);
    else printf("%s\tERR\t%s\t%s\n", argv[i], err.field, err.message);
    json_decref(spec);
  }
  return 0;
}
