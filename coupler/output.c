/* dempore's time series: one HDF5 file per run (rank 0), a group per frame
 * with the grains, the bond states and, once the flow is on, the pores and
 * their pressures; flushed after every frame, so a run that is killed or
 * stopped by an error leaves a readable file. The XDMF sidecar (rewritten
 * at every frame) lets ParaView step through the frames. */
#include <stdio.h>

#include "coupler_impl.h"
#include "h5util.h"

static hid_t group_create(hid_t loc, const char *name)
{
  return H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
}

PetscErrorCode DpOutputOpen(DpCoupler dp)
{
  hid_t   g;
  hsize_t dims[2];
  int    *pairs;

  PetscFunctionBeginUser;
  if (dp->rank) PetscFunctionReturn(0);
  PetscCall(PetscSNPrintf(dp->h5path, sizeof(dp->h5path), "%s/dempore.h5", dp->outdir));
  if (dp->restart[0]) {
    char name[32];
    dp->h5 = H5Fopen(dp->h5path, H5F_ACC_RDWR, H5P_DEFAULT);
    PetscCheck(dp->h5 >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN,
               "-dempore_restart continues the time series %s, which cannot be opened: restart in the directory of the run that wrote the checkpoint, or a copy of it (-dempore_out)",
               dp->h5path);
    for (PetscInt i = dp->nframe;; i++) { /* frames the run wrote after its checkpoint */
      PetscCall(PetscSNPrintf(name, sizeof(name), "frames/%06" PetscInt_FMT, i));
      if (H5Lexists(dp->h5, name, H5P_DEFAULT) <= 0) break;
      PN_H5CHECK(H5Ldelete(dp->h5, name, H5P_DEFAULT), "drop a frame after the checkpoint");
    }
    PetscFunctionReturn(0);
  }
  dp->h5 = H5Fcreate(dp->h5path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  PN_H5CHECK(dp->h5, "create the output file");
  PetscCall(PnH5WriteScalarAttribute(dp->h5, "thickness_m", dp->thickness));
  PetscCall(PnH5WriteScalarAttribute(dp->h5, "dem_dt_s", dp->dt));
  PetscCall(PnH5WriteScalarAttribute(dp->h5, "coupling_interval_steps", (double)dp->interval));
  g = group_create(dp->h5, "grains");
  PN_H5CHECK(g, "create /grains");
  dims[0] = (hsize_t)dp->ngrain;
  PetscCall(PnH5WriteDataset(g, "radius", H5T_NATIVE_DOUBLE, 1, dims, dp->radius, "m"));
  H5Gclose(g);
  g = group_create(dp->h5, "bonds");
  PN_H5CHECK(g, "create /bonds");
  PetscCall(PetscMalloc1(2 * dp->nbond + 1, &pairs));
  for (PetscInt k = 0; k < dp->nbond; k++) {
    pairs[2 * k]     = dp->bond[k].a;
    pairs[2 * k + 1] = dp->bond[k].b;
  }
  dims[0] = (hsize_t)dp->nbond;
  dims[1] = 2;
  PetscCall(PnH5WriteDataset(g, "grains", H5T_NATIVE_INT, 2, dims, pairs, "grain index"));
  PetscCall(PetscFree(pairs));
  H5Gclose(g);
  PN_H5CHECK(H5Fflush(dp->h5, H5F_SCOPE_GLOBAL), "flush the output file");
  PetscFunctionReturn(0);
}

static PetscErrorCode write_xdmf(DpCoupler dp)
{
  char        path[PETSC_MAX_PATH_LEN], tmp[PETSC_MAX_PATH_LEN];
  const char *h5 = "dempore.h5";
  FILE       *f;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/dempore.xmf", dp->outdir));
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", path));
  f = fopen(tmp, "w");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", tmp);
  fprintf(f, "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n<Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (PetscInt i = 0; i < dp->nframe; i++) {
    fprintf(f, "<Grid Name=\"frame %" PetscInt_FMT "\" GridType=\"Uniform\"><Time Value=\"%.9g\"/>\n", i, dp->frame_time[i]);
    fprintf(f, "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%" PetscInt_FMT "\"/>\n", dp->ngrain);
    fprintf(f, "<Geometry GeometryType=\"XY\"><DataItem Dimensions=\"%" PetscInt_FMT " 2\" Format=\"HDF\">%s:/frames/%06" PetscInt_FMT "/grain_xy</DataItem></Geometry>\n",
            dp->ngrain, h5, i);
    fprintf(f, "<Attribute Name=\"radius\" Center=\"Node\"><DataItem Dimensions=\"%" PetscInt_FMT "\" Format=\"HDF\">%s:/grains/radius</DataItem></Attribute>\n</Grid>\n",
            dp->ngrain, h5);
  }
  fprintf(f, "</Grid>\n");
  if (dp->nbond) {
    fprintf(f, "<Grid Name=\"bonds\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (PetscInt i = 0; i < dp->nframe; i++) {
      fprintf(f, "<Grid Name=\"frame %" PetscInt_FMT "\" GridType=\"Uniform\"><Time Value=\"%.9g\"/>\n", i, dp->frame_time[i]);
      fprintf(f, "<Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"%" PetscInt_FMT "\"><DataItem Dimensions=\"%" PetscInt_FMT " 2\" NumberType=\"Int\" Format=\"HDF\">%s:/bonds/grains</DataItem></Topology>\n",
              dp->nbond, dp->nbond, h5);
      fprintf(f, "<Geometry GeometryType=\"XY\"><DataItem Dimensions=\"%" PetscInt_FMT " 2\" Format=\"HDF\">%s:/frames/%06" PetscInt_FMT "/grain_xy</DataItem></Geometry>\n", dp->ngrain,
              h5, i);
      fprintf(f, "<Attribute Name=\"intact\" Center=\"Cell\"><DataItem Dimensions=\"%" PetscInt_FMT "\" NumberType=\"Char\" Format=\"HDF\">%s:/frames/%06" PetscInt_FMT "/bond_intact</DataItem></Attribute>\n</Grid>\n",
              dp->nbond, h5, i);
    }
    fprintf(f, "</Grid>\n");
  }
  fprintf(f, "<Grid Name=\"pores\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
  for (PetscInt i = 0; i < dp->nframe; i++) {
    if (!dp->frame_npore[i]) continue;
    fprintf(f, "<Grid Name=\"frame %" PetscInt_FMT "\" GridType=\"Uniform\"><Time Value=\"%.9g\"/>\n", i, dp->frame_time[i]);
    fprintf(f, "<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"%" PetscInt_FMT "\"/>\n", dp->frame_npore[i]);
    fprintf(f, "<Geometry GeometryType=\"XY\"><DataItem Dimensions=\"%" PetscInt_FMT " 2\" Format=\"HDF\">%s:/frames/%06" PetscInt_FMT "/pore_xy</DataItem></Geometry>\n",
            dp->frame_npore[i], h5, i);
    fprintf(f, "<Attribute Name=\"pressure\" Center=\"Node\"><DataItem Dimensions=\"%" PetscInt_FMT "\" Format=\"HDF\">%s:/frames/%06" PetscInt_FMT "/pore_pressure</DataItem></Attribute>\n",
            dp->frame_npore[i], h5, i);
    fprintf(f, "<Attribute Name=\"gas\" Center=\"Node\"><DataItem Dimensions=\"%" PetscInt_FMT "\" NumberType=\"Char\" Format=\"HDF\">%s:/frames/%06" PetscInt_FMT "/pore_gas</DataItem></Attribute>\n</Grid>\n",
            dp->frame_npore[i], h5, i);
  }
  fprintf(f, "</Grid>\n</Domain>\n</Xdmf>\n");
  PetscCheck(fclose(f) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "error writing %s", tmp);
  PetscCheck(rename(tmp, path) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename %s", tmp);
  PetscFunctionReturn(0);
}

PetscErrorCode DpOutputFrame(DpCoupler dp)
{
  double       *xy;
  char          name[32];
  hid_t         g;
  hsize_t       dims[2];
  unsigned char *intact;
  PetscInt      npore = 0;

  PetscFunctionBeginUser;
  /* Collective: every rank takes part in gathering the grains. */
  PetscCall(PetscMalloc1(2 * dp->ngrain, &xy));
  PetscCall(DpCouplerGatherGrains(dp, xy));
  if (dp->rank) {
    PetscCall(PetscFree(xy));
    PetscFunctionReturn(0);
  }
  PetscCall(PetscSNPrintf(name, sizeof(name), "frames/%06" PetscInt_FMT, dp->nframe));
  if (dp->nframe == 0) {
    g = group_create(dp->h5, "frames");
    PN_H5CHECK(g, "create /frames");
    H5Gclose(g);
  }
  g = group_create(dp->h5, name);
  PN_H5CHECK(g, name);
  PetscCall(PnH5WriteScalarAttribute(g, "time_s", DpCouplerSceneTime(dp)));
  PetscCall(PnH5WriteScalarAttribute(g, "dem_step", (double)dp->step));
  PetscCall(PnH5WriteScalarAttribute(g, "broken_bonds", (double)dp->nbroken));
  dims[0] = (hsize_t)dp->ngrain;
  dims[1] = 2;
  PetscCall(PnH5WriteDataset(g, "grain_xy", H5T_NATIVE_DOUBLE, 2, dims, xy, "m"));
  PetscCall(PetscMalloc1(dp->nbond + 1, &intact));
  for (PetscInt k = 0; k < dp->nbond; k++) intact[k] = dp->bond[k].broken ? 0 : 1;
  dims[0] = (hsize_t)dp->nbond;
  PetscCall(PnH5WriteDataset(g, "bond_intact", H5T_NATIVE_UCHAR, 1, dims, intact, "1 intact, 0 broken"));
  PetscCall(PetscFree(intact));
  if (dp->flow) {
    const double *p, *node;
    PetscCall(PnNetworkGetSizes(dp->net, &npore, NULL));
    PetscCall(PnNetworkGetPressures(dp->net, &p));
    PetscCall(PnNetworkGetPoreNodes(dp->net, &node));
    dims[0] = (hsize_t)npore;
    PetscCall(PnH5WriteDataset(g, "pore_xy", H5T_NATIVE_DOUBLE, 2, dims, node, "m"));
    PetscCall(PnH5WriteDataset(g, "pore_pressure", H5T_NATIVE_DOUBLE, 1, dims, p, "Pa"));
    {
      const PnPhase *phase;
      unsigned char *gas;
      PetscCall(PnNetworkGetPhases(dp->net, &phase));
      PetscCall(PetscMalloc1(npore + 1, &gas));
      for (PetscInt i = 0; i < npore; i++) gas[i] = (unsigned char)phase[i];
      PetscCall(PnH5WriteDataset(g, "pore_gas", H5T_NATIVE_UCHAR, 1, dims, gas, "0 brine, 1 gas, 2 filling (the membrane entering)"));
      PetscCall(PetscFree(gas));
    }
  }
  H5Gclose(g);
  PN_H5CHECK(H5Fflush(dp->h5, H5F_SCOPE_GLOBAL), "flush the output file");
  PetscCall(PetscFree(xy));
  PetscCall(PetscRealloc((dp->nframe + 1) * sizeof(double), &dp->frame_time));
  PetscCall(PetscRealloc((dp->nframe + 1) * sizeof(PetscInt), &dp->frame_npore));
  dp->frame_time[dp->nframe]  = DpCouplerSceneTime(dp);
  dp->frame_npore[dp->nframe] = npore;
  dp->nframe++;
  PetscCall(write_xdmf(dp));
  PetscFunctionReturn(0);
}

PetscErrorCode DpOutputClose(DpCoupler dp)
{
  PetscFunctionBeginUser;
  if (dp->h5 > 0) H5Fclose(dp->h5);
  dp->h5 = 0;
  PetscCall(PetscFree(dp->frame_time));
  PetscCall(PetscFree(dp->frame_npore));
  PetscFunctionReturn(0);
}
