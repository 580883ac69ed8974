/* HDF5 output of one network state, with an XDMF sidecar for ParaView.
 * Written to a temporary name and renamed, so a failed write never leaves
 * a half-written file in place of a good one. */
#include <stdio.h>

#include <hdf5.h>

#include "h5util.h"
#include "porenet_impl.h"

static const char *base_name(const char *path)
{
  const char *s = strrchr(path, '/');
  return s ? s + 1 : path;
}

static PetscErrorCode write_xdmf(PnNetwork net, const char *h5path, hsize_t ncells)
{
  char        xpath[PETSC_MAX_PATH_LEN], tmp[PETSC_MAX_PATH_LEN];
  const char *h5 = base_name(h5path);
  FILE       *f;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(xpath, sizeof(xpath), "%s", h5path));
  {
    char *dot = strrchr(xpath, '.');
    if (dot && !strchr(dot, '/')) *dot = '\0';
  }
  PetscCall(PetscStrlcat(xpath, ".xmf", sizeof(xpath)));
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", xpath));
  f = fopen(tmp, "w");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", tmp);
  fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n");
#define GEOMETRY \
  "   <Geometry GeometryType=\"XY\">\n    <DataItem Dimensions=\"%" PetscInt_FMT " 2\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s:/grains/xy</DataItem>\n   </Geometry>\n"
#define ATTRIBUTE \
  "   <Attribute Name=\"%s\" AttributeType=\"Scalar\" Center=\"%s\">\n    <DataItem Dimensions=\"%" PetscInt_FMT "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s:%s</DataItem>\n   </Attribute>\n"
  fprintf(f, "  <Grid Name=\"pores\" GridType=\"Uniform\">\n");
  fprintf(f, "   <Topology TopologyType=\"Mixed\" NumberOfElements=\"%" PetscInt_FMT "\">\n", net->npore);
  fprintf(f, "    <DataItem Dimensions=\"%llu\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">%s:/pores/cells</DataItem>\n   </Topology>\n",
          (unsigned long long)ncells, h5);
  fprintf(f, GEOMETRY, net->ngrain, h5);
  fprintf(f, ATTRIBUTE, "pressure (Pa)", "Cell", net->npore, h5, "/pores/pressure");
  fprintf(f, ATTRIBUTE, "area (m^2)", "Cell", net->npore, h5, "/pores/area");
  fprintf(f, "  </Grid>\n  <Grid Name=\"throats\" GridType=\"Uniform\">\n");
  fprintf(f, "   <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"%" PetscInt_FMT "\">\n", net->nthroat);
  fprintf(f, "    <DataItem Dimensions=\"%" PetscInt_FMT " 2\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">%s:/throats/grains</DataItem>\n   </Topology>\n",
          net->nthroat, h5);
  fprintf(f, GEOMETRY, net->ngrain, h5);
  fprintf(f, ATTRIBUTE, "gap (m)", "Cell", net->nthroat, h5, "/throats/gap");
  fprintf(f, ATTRIBUTE, "conductance (m^3/(Pa s))", "Cell", net->nthroat, h5, "/throats/conductance");
  fprintf(f, "  </Grid>\n  <Grid Name=\"grains\" GridType=\"Uniform\">\n");
  fprintf(f, "   <Topology TopologyType=\"Polyvertex\" NodesPerElement=\"1\" NumberOfElements=\"%" PetscInt_FMT "\">\n", net->ngrain);
  fprintf(f, "    <DataItem Dimensions=\"%" PetscInt_FMT "\" NumberType=\"Int\" Precision=\"8\" Format=\"HDF\">%s:/grains/id</DataItem>\n   </Topology>\n",
          net->ngrain, h5);
  fprintf(f, GEOMETRY, net->ngrain, h5);
  fprintf(f, ATTRIBUTE, "radius (m)", "Node", net->ngrain, h5, "/grains/radius");
  fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
#undef GEOMETRY
#undef ATTRIBUTE
  PetscCheck(fclose(f) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write %s", tmp);
  PetscCheck(rename(tmp, xpath) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename %s to %s", tmp, xpath);
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkWriteHDF5(PnNetwork net, const char *path)
{
  char     tmp[PETSC_MAX_PATH_LEN];
  hid_t    file, group;
  hsize_t  dims[2];
  double  *xy, *r, *col;
  int64_t *cells, *ids, *pairs;
  hsize_t  ncells = (hsize_t)(2 * net->npore + net->ncorner);

  PetscFunctionBeginUser;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() before writing");
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", path));
  file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  PetscCheck(file >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot create HDF5 file %s", tmp);
  PetscCall(PnH5WriteScalarAttribute(file, "thickness_m", net->h));
  PetscCall(PnH5WriteScalarAttribute(file, "viscosity_Pa_s", net->mu));
  PetscCall(PnH5WriteScalarAttribute(file, "bulk_modulus_Pa", net->Kf));
  PetscCall(PetscMalloc3(2 * net->ngrain + 1, &xy, net->ngrain + 1, &r, net->ngrain + 1, &ids));
  for (PetscInt i = 0; i < net->ngrain; i++) {
    xy[2 * i]     = net->grain[i].x;
    xy[2 * i + 1] = net->grain[i].y;
    r[i]          = net->grain[i].r;
    ids[i]        = i;
  }
  group = H5Gcreate2(file, "grains", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  dims[0] = (hsize_t)net->ngrain;
  dims[1] = 2;
  PetscCall(PnH5WriteDataset(group, "xy", H5T_NATIVE_DOUBLE, 2, dims, xy, "m"));
  PetscCall(PnH5WriteDataset(group, "radius", H5T_NATIVE_DOUBLE, 1, dims, r, "m"));
  PetscCall(PnH5WriteDataset(group, "id", H5T_NATIVE_INT64, 1, dims, ids, "1"));
  H5Gclose(group);
  PetscCall(PetscFree3(xy, r, ids));

  /* XDMF mixed topology: polygon type 3, vertex count, vertices */
  PetscCall(PetscMalloc1(ncells + 1, &cells));
  {
    hsize_t k = 0;
    for (PetscInt p = 0; p < net->npore; p++) {
      cells[k++] = 3;
      cells[k++] = net->cell_ptr[p + 1] - net->cell_ptr[p];
      for (PetscInt c = net->cell_ptr[p]; c < net->cell_ptr[p + 1]; c++) cells[k++] = net->cell_grain[c];
    }
  }
  group   = H5Gcreate2(file, "pores", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  dims[0] = ncells;
  PetscCall(PnH5WriteDataset(group, "cells", H5T_NATIVE_INT64, 1, dims, cells, "1"));
  PetscCall(PetscFree(cells));
  dims[0] = (hsize_t)net->npore;
  PetscCall(PnH5WriteDataset(group, "pressure", H5T_NATIVE_DOUBLE, 1, dims, net->pressure, "Pa"));
  PetscCall(PnH5WriteDataset(group, "area", H5T_NATIVE_DOUBLE, 1, dims, net->pore_area, "m^2"));
  PetscCall(PnH5WriteDataset(group, "volume", H5T_NATIVE_DOUBLE, 1, dims, net->pore_volume, "m^3"));
  PetscCall(PnH5WriteDataset(group, "node", H5T_NATIVE_DOUBLE, 2, dims, net->pore_node, "m"));
  H5Gclose(group);

  group = H5Gcreate2(file, "throats", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  PetscCall(PetscMalloc2(2 * net->nthroat + 1, &pairs, net->nthroat + 1, &col));
  dims[0] = (hsize_t)net->nthroat;
  for (PetscInt t = 0; t < net->nthroat; t++) {
    pairs[2 * t]     = net->throat[t].a;
    pairs[2 * t + 1] = net->throat[t].b;
  }
  PetscCall(PnH5WriteDataset(group, "grains", H5T_NATIVE_INT64, 2, dims, pairs, "1"));
  for (PetscInt t = 0; t < net->nthroat; t++) {
    pairs[2 * t]     = net->throat[t].p;
    pairs[2 * t + 1] = net->throat[t].q;
  }
  PetscCall(PnH5WriteDataset(group, "pores", H5T_NATIVE_INT64, 2, dims, pairs, "1 (negative: box side -1-q, in order xmin xmax ymin ymax)"));
  PetscCall(PnH5WriteDataset(group, "gap", H5T_NATIVE_DOUBLE, 1, dims, net->throat_gap, "m"));
  PetscCall(PnH5WriteDataset(group, "length", H5T_NATIVE_DOUBLE, 1, dims, net->throat_length, "m"));
  PetscCall(PnH5WriteDataset(group, "conductance", H5T_NATIVE_DOUBLE, 1, dims, net->throat_cond, "m^3/(Pa s)"));
  for (PetscInt t = 0; t < net->nthroat; t++) col[t] = net->throat[t].bond >= 0 ? (net->bond[net->throat[t].bond].intact ? 1 : 0) : -1;
  PetscCall(PnH5WriteDataset(group, "bond_state", H5T_NATIVE_DOUBLE, 1, dims, col, "1 intact, 0 broken, -1 unbonded"));
  PetscCall(PetscFree2(pairs, col));
  H5Gclose(group);
  PN_H5CHECK(H5Fclose(file), "close the file");
  PetscCheck(rename(tmp, path) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename %s to %s", tmp, path);
  PetscCall(write_xdmf(net, path, ncells));
  PetscFunctionReturn(0);
}
