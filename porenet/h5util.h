/* Small HDF5 helpers (shared by porenet, pqs and the coupler): every
 * dataset carries its units or meaning as a string attribute. */
#ifndef PN_H5UTIL_H
#define PN_H5UTIL_H
#include <hdf5.h>
#include <petscsys.h>

/* The HDF5 memory type of a PetscInt (32 or 64 bits, as PETSc was built). */
#define PN_H5T_PETSCINT (sizeof(PetscInt) == 8 ? H5T_NATIVE_INT64 : H5T_NATIVE_INT32)
#define PN_H5CHECK(expr, what) PetscCheck((expr) >= 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "HDF5: cannot %s", what)

/* Dataset `name` under loc with a "units" string attribute. */
PetscErrorCode PnH5WriteDataset(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data, const char *units);
/* The same with a string attribute of another name (e.g. "meaning"). */
PetscErrorCode PnH5WriteDatasetText(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data, const char *key, const char *text);
PetscErrorCode PnH5WriteAttribute(hid_t loc, const char *name, hid_t type, const void *value);
PetscErrorCode PnH5WriteScalarAttribute(hid_t loc, const char *name, double value);
/* Read a dataset of exactly count elements of the memory type into data;
 * a missing dataset or another size is an error naming both. */
PetscErrorCode PnH5ReadDataset(hid_t loc, const char *name, hid_t type, size_t count, void *data);
/* Number of elements of a dataset. */
PetscErrorCode PnH5DatasetSize(hid_t loc, const char *name, size_t *count);
PetscErrorCode PnH5ReadScalarAttribute(hid_t loc, const char *name, double *value);
#endif
