/* Small HDF5 helpers (shared by porenet, pqs and the coupler): every
 * dataset carries its units or meaning as a string attribute. */
#ifndef PN_H5UTIL_H
#define PN_H5UTIL_H
#include <hdf5.h>
#include <petscsys.h>

#define PN_H5CHECK(expr, what) PetscCheck((expr) >= 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "HDF5: cannot %s", what)

/* Dataset `name` under loc with a "units" string attribute. */
PetscErrorCode PnH5WriteDataset(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data, const char *units);
/* The same with a string attribute of another name (e.g. "meaning"). */
PetscErrorCode PnH5WriteDatasetText(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data, const char *key, const char *text);
PetscErrorCode PnH5WriteAttribute(hid_t loc, const char *name, hid_t type, const void *value);
PetscErrorCode PnH5WriteScalarAttribute(hid_t loc, const char *name, double value);
#endif
