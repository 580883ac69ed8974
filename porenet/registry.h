/* Tables of named styles (conductance models, entry laws, bond laws, scenes): arrays of pointers to structs
 * whose first member is the style's name, looked up the same way. */
#ifndef PN_REGISTRY_H
#define PN_REGISTRY_H
#include <petscsys.h>

/* The entry called name, or an error naming what (e.g. "bond law") and
 * every known name. */
PetscErrorCode PnRegistryFind(const void *const *table, size_t n, const char *what, const char *name, const void **entry);
/* The names, comma separated, into buf. */
void PnRegistryNames(const void *const *table, size_t n, char *buf, size_t len);
#endif
