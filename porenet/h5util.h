/* Small HDF5 helpers: every dataset carries its units as an attribute. */
#ifndef PN_H5UTIL_H
#define PN_H5UTIL_H
#include <hdf5.h>
#include <petscsys.h>

#define PN_H5CHECK(expr, what) PetscCheck((expr) >= 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "HDF5: cannot %s", what)

/* Dataset `name` under loc with a "units" string attribute. */
PetscErrorCode PnH5WriteDataset(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data, const char *units);
PetscErrorCode PnH5WriteScalarAttribute(hid_t loc, const char *name, double value);
#endif
