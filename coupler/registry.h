/* Tables of named styles (bond laws, scenes): arrays of pointers to structs
 * whose first member is the style's name, looked up the same way. */
#ifndef DP_REGISTRY_H
#define DP_REGISTRY_H
#include <petscsys.h>

/* The entry called name, or an error naming what (e.g. "bond law") and
 * every known name. */
PetscErrorCode DpRegistryFind(const void *const *table, size_t n, const char *what, const char *name, const void **entry);
/* The names, comma separated, into buf. */
void DpRegistryNames(const void *const *table, size_t n, char *buf, size_t len);
#endif
