#include <string.h>

#include "registry.h"

/* The name is the entry's first member. */
static const char *name_of(const void *entry)
{
  return *(const char *const *)entry;
}

void PnRegistryNames(const void *const *table, size_t n, char *buf, size_t len)
{
  buf[0] = 0;
  for (size_t i = 0; i < n; i++) {
    if (i) strncat(buf, ", ", len - strlen(buf) - 1);
    strncat(buf, name_of(table[i]), len - strlen(buf) - 1);
  }
}

PetscErrorCode PnRegistryFind(const void *const *table, size_t n, const char *what, const char *name, const void **entry)
{
  char names[512];

  PetscFunctionBeginUser;
  for (size_t i = 0; i < n; i++)
    if (!strcmp(name_of(table[i]), name)) {
      *entry = table[i];
      PetscFunctionReturn(0);
    }
  PnRegistryNames(table, n, names, sizeof(names));
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "unknown %s '%s' (known: %s)", what, name, names);
}
