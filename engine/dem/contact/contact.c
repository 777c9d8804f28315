/*
** contact: the registry of contact laws (contact.h).  Adding a law is one
** new file defining its dem_contact_law plus one line here.
*/
#include <string.h>

#include "contact.h"

const dem_contact_law *dem_contact_law_find(const char *name) {
  static const dem_contact_law *const laws[] = {&dem_law_hertz_mindlin};
  if (!name) return NULL;
  for (size_t k = 0; k < sizeof laws / sizeof laws[0]; k++)
    if (strcmp(laws[k]->name, name) == 0) return laws[k];
  return NULL;
}
