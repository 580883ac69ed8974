/* HDF5 datasets with units, shared by the writers of porenet and the coupler. */
#include <string.h>

#include "h5util.h"

PetscErrorCode PnH5WriteDataset(hid_t loc, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data, const char *units)
{
  return PnH5WriteDatasetText(loc, name, type, rank, dims, data, "units", units);
}

PetscErrorCode PnH5WriteDatasetText(hid_t file, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data, const char *key, const char *units)
{
  hid_t space, set, atype, aspace, attr;

  PetscFunctionBeginUser;
  space = H5Screate_simple(rank, dims, NULL);
  PN_H5CHECK(space, "create a dataspace");
  set = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  PN_H5CHECK(set, name);
  if (dims[0] > 0) PN_H5CHECK(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
  atype = H5Tcopy(H5T_C_S1);
  PN_H5CHECK(H5Tset_size(atype, strlen(units) + 1), "size a string");
  aspace = H5Screate(H5S_SCALAR);
  attr   = H5Acreate2(set, key, atype, aspace, H5P_DEFAULT, H5P_DEFAULT);
  PN_H5CHECK(attr, key);
  PN_H5CHECK(H5Awrite(attr, atype, units), key);
  H5Aclose(attr);
  H5Sclose(aspace);
  H5Tclose(atype);
  H5Dclose(set);
  H5Sclose(space);
  PetscFunctionReturn(0);
}

PetscErrorCode PnH5WriteScalarAttribute(hid_t loc, const char *name, double value)
{
  return PnH5WriteAttribute(loc, name, H5T_NATIVE_DOUBLE, &value);
}

PetscErrorCode PnH5WriteAttribute(hid_t loc, const char *name, hid_t type, const void *value)
{
  hid_t space = H5Screate(H5S_SCALAR), attr;

  PetscFunctionBeginUser;
  PN_H5CHECK(space, "create a dataspace");
  attr = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  PN_H5CHECK(attr, name);
  PN_H5CHECK(H5Awrite(attr, type, value), name);
  H5Aclose(attr);
  H5Sclose(space);
  PetscFunctionReturn(0);
}

PetscErrorCode PnH5DatasetSize(hid_t loc, const char *name, size_t *count)
{
  hid_t    set, space;
  hssize_t n;

  PetscFunctionBeginUser;
  PetscCheck(H5Lexists(loc, name, H5P_DEFAULT) > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "HDF5: no dataset %s", name);
  set = H5Dopen2(loc, name, H5P_DEFAULT);
  PN_H5CHECK(set, name);
  space = H5Dget_space(set);
  PN_H5CHECK(space, name);
  n = H5Sget_simple_extent_npoints(space);
  H5Sclose(space);
  H5Dclose(set);
  PN_H5CHECK(n, name);
  *count = (size_t)n;
  PetscFunctionReturn(0);
}

PetscErrorCode PnH5ReadDataset(hid_t loc, const char *name, hid_t type, size_t count, void *data)
{
  size_t n;
  hid_t  set;

  PetscFunctionBeginUser;
  PetscCall(PnH5DatasetSize(loc, name, &n));
  PetscCheck(n == count, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "HDF5: dataset %s has %zu elements, expected %zu", name, n, count);
  if (!count) PetscFunctionReturn(0);
  set = H5Dopen2(loc, name, H5P_DEFAULT);
  PN_H5CHECK(set, name);
  PN_H5CHECK(H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), name);
  H5Dclose(set);
  PetscFunctionReturn(0);
}

PetscErrorCode PnH5ReadScalarAttribute(hid_t loc, const char *name, double *value)
{
  hid_t attr;

  PetscFunctionBeginUser;
  PetscCheck(H5Aexists(loc, name) > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "HDF5: no attribute %s", name);
  attr = H5Aopen(loc, name, H5P_DEFAULT);
  PN_H5CHECK(attr, name);
  PN_H5CHECK(H5Aread(attr, H5T_NATIVE_DOUBLE, value), name);
  H5Aclose(attr);
  PetscFunctionReturn(0);
}
