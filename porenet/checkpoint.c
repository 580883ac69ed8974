/* A network's checkpoint: what a run needs to continue as if it had not
 * stopped. The cells are kept as they are, not triangulated again: a
 * repaired network numbers its pores in the order its history left them,
 * and the pore order is the matrix's, so a rebuilt one would solve the same
 * problem only to round-off. The throats are kept too: flips renumber
 * none, so their order is also the history's (and the order of the sums
 * in the assembly). Geometry is recomputed from the disks. */
#include "h5util.h"
#include "porenet_impl.h"

PetscErrorCode PnNetworkCheckpoint(PnNetwork net, hid_t g)
{
  hsize_t        dims[2];
  PetscInt       bc[PN_NSIDES];
  unsigned char *intact;
  int           *phase;

  PetscFunctionBeginUser;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() before PnNetworkCheckpoint()");
  dims[0] = (hsize_t)net->ngrain;
  dims[1] = 3;
  PetscCall(PnH5WriteDataset(g, "disks", H5T_NATIVE_DOUBLE, 2, dims, net->grain, "x y r (m), as the last update saw them"));
  dims[0] = PN_NSIDES;
  PetscCall(PnH5WriteDataset(g, "box", H5T_NATIVE_DOUBLE, 1, dims, net->box, "m"));
  for (int s = 0; s < PN_NSIDES; s++) bc[s] = net->bc_type[s];
  PetscCall(PnH5WriteDataset(g, "bc_type", PN_H5T_PETSCINT, 1, dims, bc, "PnBCType per side"));
  PetscCall(PnH5WriteDataset(g, "bc_pressure", H5T_NATIVE_DOUBLE, 1, dims, net->bc_pressure, "Pa"));
  dims[0] = (hsize_t)net->npore + 1;
  PetscCall(PnH5WriteDataset(g, "cell_ptr", PN_H5T_PETSCINT, 1, dims, net->cell_ptr, "pore i: cell_grain[cell_ptr[i] .. cell_ptr[i+1])"));
  dims[0] = (hsize_t)net->ncorner;
  PetscCall(PnH5WriteDataset(g, "cell_grain", PN_H5T_PETSCINT, 1, dims, net->cell_grain, "grain index, ccw per pore"));
  {
    PetscInt *abpq;
    PetscCall(PetscMalloc1(4 * net->nthroat + 1, &abpq));
    for (PetscInt t = 0; t < net->nthroat; t++) {
      const PnThroat *th = &net->throat[t];
      abpq[4 * t] = th->a; abpq[4 * t + 1] = th->b; abpq[4 * t + 2] = th->p; abpq[4 * t + 3] = th->q;
    }
    dims[0] = (hsize_t)net->nthroat;
    dims[1] = 4;
    PetscCall(PnH5WriteDataset(g, "throats", PN_H5T_PETSCINT, 2, dims, abpq, "grains a, b (ccw around p), pores p, q (q < 0: box side -1 - q)"));
    PetscCall(PetscFree(abpq));
  }
  dims[0] = (hsize_t)net->npore;
  PetscCall(PnH5WriteDataset(g, "pressure", H5T_NATIVE_DOUBLE, 1, dims, net->pressure, "Pa"));
  PetscCall(PnH5WriteDataset(g, "volume_prev", H5T_NATIVE_DOUBLE, 1, dims, net->volume_prev, "m^3"));
  PetscCall(PnH5WriteDataset(g, "stored_prev", H5T_NATIVE_DOUBLE, 1, dims, net->stored_prev, "m^3"));
  PetscCall(PnH5WriteDataset(g, "fill_volume", H5T_NATIVE_DOUBLE, 1, dims, net->fill_volume, "m^3"));
  PetscCall(PnH5WriteDataset(g, "fill_capillary", H5T_NATIVE_DOUBLE, 1, dims, net->fill_capillary, "Pa"));
  PetscCall(PetscMalloc1(net->npore + 1, &phase));
  for (PetscInt i = 0; i < net->npore; i++) phase[i] = (int)net->phase[i];
  PetscCall(PnH5WriteDataset(g, "phase", H5T_NATIVE_INT, 1, dims, phase, "0 brine, 1 gas, 2 filling"));
  PetscCall(PetscFree(phase));
  PetscCall(PetscMalloc1(net->nbond + 1, &intact));
  for (PetscInt k = 0; k < net->nbond; k++) intact[k] = net->bond[k].intact ? 1 : 0;
  dims[0] = (hsize_t)net->nbond;
  PetscCall(PnH5WriteDataset(g, "bond_intact", H5T_NATIVE_UCHAR, 1, dims, intact, "per bond, sorted by grain pair"));
  PetscCall(PetscFree(intact));
  PetscCall(PnH5WriteScalarAttribute(g, "swept_measure", PN_SWEPT_MEASURE));
  PetscCall(PnH5WriteScalarAttribute(g, "gas_pressure", net->gas_pressure));
  PetscCall(PnH5WriteScalarAttribute(g, "gas_amount", net->gas_amount));
  PetscCall(PnH5WriteScalarAttribute(g, "brine_outflow", net->brine_outflow));
  PetscCall(PnH5WriteScalarAttribute(g, "have_volume_prev", net->have_volume_prev ? 1 : 0));
  PetscCall(PnH5WriteScalarAttribute(g, "split_valid", net->split_valid ? 1 : 0));
  if (net->split_valid) {
    dims[0] = (hsize_t)net->npore;
    PetscCall(PnH5WriteDataset(g, "split_p", H5T_NATIVE_DOUBLE, 1, dims, net->split_p, "Pa"));
    PetscCall(PnH5WriteDataset(g, "split_dV", H5T_NATIVE_DOUBLE, 1, dims, net->split_dV, "m^3"));
    PetscCall(PnH5WriteScalarAttribute(g, "split_outflow", net->split_outflow));
  }
  /* Neither the preconditioner nor the last pressure change is saved: the
   * next solve of the running network builds a fresh preconditioner and
   * starts from the pressures, as the restored network's first does. */
  net->pc_age     = PN_PC_STALE;
  net->dp_last_dt = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetUpFromCheckpoint(PnNetwork net, hid_t g)
{
  size_t         n;
  PetscInt       bc[PN_NSIDES];
  unsigned char *intact;
  int           *phase;
  PnDisk        *disks;

  PetscFunctionBeginUser;
  PetscCall(PnH5DatasetSize(g, "disks", &n));
  PetscCall(PetscMalloc1(n / 3 + 1, &disks));
  PetscCall(PnH5ReadDataset(g, "disks", H5T_NATIVE_DOUBLE, n, disks));
  PetscCall(PnNetworkSetDisks(net, (PetscInt)(n / 3), disks));
  PetscCall(PetscFree(disks));
  PetscCall(PnH5ReadDataset(g, "box", H5T_NATIVE_DOUBLE, PN_NSIDES, net->box));
  net->box_set = PETSC_TRUE;
  PetscCall(PnH5ReadDataset(g, "bc_type", PN_H5T_PETSCINT, PN_NSIDES, bc));
  PetscCall(PnH5ReadDataset(g, "bc_pressure", H5T_NATIVE_DOUBLE, PN_NSIDES, net->bc_pressure));
  for (int s = 0; s < PN_NSIDES; s++) net->bc_type[s] = (PnBCType)bc[s];
  PetscCall(PetscMalloc1(net->nbond + 1, &intact));
  PetscCall(PnH5ReadDataset(g, "bond_intact", H5T_NATIVE_UCHAR, (size_t)net->nbond, intact));
  for (PetscInt k = 0; k < net->nbond; k++) net->bond[k].intact = intact[k] ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscFree(intact));
  PetscCall(PnNetworkSetUpInputs(net));

  PetscCall(PnH5DatasetSize(g, "cell_ptr", &n));
  net->npore = (PetscInt)n - 1;
  PetscCall(PetscMalloc1(n, &net->cell_ptr));
  PetscCall(PnH5ReadDataset(g, "cell_ptr", PN_H5T_PETSCINT, n, net->cell_ptr));
  PetscCall(PetscMalloc1(net->cell_ptr[net->npore] + 1, &net->cell_grain));
  PetscCall(PnH5ReadDataset(g, "cell_grain", PN_H5T_PETSCINT, (size_t)net->cell_ptr[net->npore], net->cell_grain));
  for (PetscInt c = 0; c < net->cell_ptr[net->npore]; c++)
    PetscCheck(net->cell_grain[c] >= 0 && net->cell_grain[c] < net->ngrain, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "checkpoint: a cell names grain %" PetscInt_FMT " of %" PetscInt_FMT,
               net->cell_grain[c], net->ngrain);
  {
    PetscInt *abpq;
    PetscCall(PnH5DatasetSize(g, "throats", &n));
    net->nthroat = (PetscInt)(n / 4);
    PetscCall(PetscMalloc1(n + 1, &abpq));
    PetscCall(PnH5ReadDataset(g, "throats", PN_H5T_PETSCINT, n, abpq));
    PetscCall(PetscMalloc1(net->nthroat + 1, &net->throat));
    for (PetscInt t = 0; t < net->nthroat; t++) net->throat[t] = (PnThroat){abpq[4 * t], abpq[4 * t + 1], abpq[4 * t + 2], abpq[4 * t + 3], -1};
    PetscCall(PetscFree(abpq));
    for (PetscInt t = 0; t < net->nthroat; t++)
      PetscCheck(net->throat[t].a >= 0 && net->throat[t].a < net->ngrain && net->throat[t].b >= 0 && net->throat[t].b < net->ngrain && net->throat[t].q >= -PN_NSIDES,
                 PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "checkpoint: throat %" PetscInt_FMT " names a grain or side that does not exist", t);
  }
  {
    /* the volume history is of the swept volumes as they were measured then */
    double measure = 1;
    if (H5Aexists(g, "swept_measure") > 0) PetscCall(PnH5ReadScalarAttribute(g, "swept_measure", &measure));
    PetscCheck(measure == PN_SWEPT_MEASURE, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "checkpoint: written when swept volumes were measured otherwise (version %g, this build %d: a grain's part past a cell's edge now counts in the cell across), so its volume history would be a false brine source; restart with the build that wrote it",
               measure, PN_SWEPT_MEASURE);
  }
  PetscCall(PnNetworkLinkThroats(net));
  PetscCall(PnNetworkFinishTopology(net, PETSC_FALSE, 0, NULL));
  PetscCall(PnNetworkAllocState(net));

  n = (size_t)net->npore;
  PetscCall(PnH5ReadDataset(g, "pressure", H5T_NATIVE_DOUBLE, n, net->pressure));
  PetscCall(PnH5ReadDataset(g, "volume_prev", H5T_NATIVE_DOUBLE, n, net->volume_prev));
  PetscCall(PnH5ReadDataset(g, "fill_volume", H5T_NATIVE_DOUBLE, n, net->fill_volume));
  PetscCall(PnH5ReadDataset(g, "fill_capillary", H5T_NATIVE_DOUBLE, n, net->fill_capillary));
  PetscCall(PetscMalloc1(n + 1, &phase));
  PetscCall(PnH5ReadDataset(g, "phase", H5T_NATIVE_INT, n, phase));
  for (size_t i = 0; i < n; i++) net->phase[i] = (PnPhase)phase[i];
  PetscCall(PetscFree(phase));
  /* written before the storage was kept apart: what the pressures store */
  if (H5Lexists(g, "stored_prev", H5P_DEFAULT) > 0) PetscCall(PnH5ReadDataset(g, "stored_prev", H5T_NATIVE_DOUBLE, n, net->stored_prev));
  else
    for (size_t i = 0; i < n; i++) net->stored_prev[i] = net->phase[i] == PN_BRINE ? PnStoredByCompression(net, (PetscInt)i) : 0;
  {
    double have;
    PetscCall(PnH5ReadScalarAttribute(g, "gas_pressure", &net->gas_pressure));
    PetscCall(PnH5ReadScalarAttribute(g, "gas_amount", &net->gas_amount));
    PetscCall(PnH5ReadScalarAttribute(g, "brine_outflow", &net->brine_outflow));
    PetscCall(PnH5ReadScalarAttribute(g, "have_volume_prev", &have));
    net->have_volume_prev = have != 0 ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PnH5ReadScalarAttribute(g, "split_valid", &have));
    if (have != 0) {
      PetscCall(PnNetworkAllocSplit(net));
      PetscCall(PnH5ReadDataset(g, "split_p", H5T_NATIVE_DOUBLE, n, net->split_p));
      PetscCall(PnH5ReadDataset(g, "split_dV", H5T_NATIVE_DOUBLE, n, net->split_dV));
      PetscCall(PnH5ReadScalarAttribute(g, "split_outflow", &net->split_outflow));
      net->split_valid = PETSC_TRUE;
    }
  }
  PetscFunctionReturn(0);
}
