/* Optional HDF5 output of a run: one file, one group per converged step
 * with the level set, the grain mask and the disks, flushed after every
 * step so that a killed run leaves a readable file (DESIGN 8). */
#include "pqs.h"

#include <string.h>

#include "h5util.h"

struct _p_PqsH5 {
  hid_t file;
};

PetscErrorCode PqsH5Create(const char *path, PqsSolver s, PqsH5 *out)
{
  const PqsGrid *g;
  PqsH5          h;
  hid_t          file;
  long long      n[2];

  PetscFunctionBeginUser;
  PetscCall(PqsSolverGetGrid(s, &g));
  file = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  PetscCheck(file >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot create HDF5 file %s", path);
  PetscCall(PetscNew(&h));
  h->file = file;
  n[0] = g->ny;
  n[1] = g->nx;
  PetscCall(PnH5WriteAttribute(h->file, "dx", H5T_NATIVE_DOUBLE, &g->dx));
  PetscCall(PnH5WriteAttribute(h->file, "x0", H5T_NATIVE_DOUBLE, &g->x0));
  PetscCall(PnH5WriteAttribute(h->file, "y0", H5T_NATIVE_DOUBLE, &g->y0));
  PetscCall(PnH5WriteAttribute(h->file, "ny", H5T_NATIVE_LLONG, &n[0]));
  PetscCall(PnH5WriteAttribute(h->file, "nx", H5T_NATIVE_LLONG, &n[1]));
  *out = h;
  PetscFunctionReturn(0);
}

PetscErrorCode PqsH5WriteStep(PqsH5 h, PqsSolver s, PetscInt step, const PqsStepInfo *info)
{
  const PqsGrid *g;
  const PnDisk  *disk;
  const double  *phi, *psi;
  PetscInt       n;
  double        *buf;
  char           name[32];
  hid_t          group;
  hsize_t        dims[2];
  const int      perc = info->percolated;

  PetscFunctionBeginUser;
  PetscCall(PqsSolverGetGrid(s, &g));
  PetscCall(PqsSolverGetFields(s, &phi, &psi));
  PetscCall(PqsSolverGetDisks(s, &n, &disk, NULL));
  PetscCall(PetscSNPrintf(name, sizeof(name), "step_%04" PetscInt_FMT, step));
  group = H5Gcreate2(h->file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  PN_H5CHECK(group, "create a step group");
  PetscCall(PnH5WriteAttribute(group, "curvature", H5T_NATIVE_DOUBLE, &info->curvature));
  PetscCall(PnH5WriteAttribute(group, "sw", H5T_NATIVE_DOUBLE, &info->sw));
  PetscCall(PnH5WriteAttribute(group, "percolated", H5T_NATIVE_INT, &perc));
  PetscCall(PetscMalloc1(PetscMax(g->nx * g->ny, 3 * n), &buf));
  dims[0] = (hsize_t)g->ny;
  dims[1] = (hsize_t)g->nx;
  /* interior cells only, row j = y index, in the pack's length unit */
  for (PetscInt j = 0; j < g->ny; j++)
    for (PetscInt i = 0; i < g->nx; i++) buf[j * g->nx + i] = phi[PqsIdx(g, i, j)];
  PetscCall(PnH5WriteDatasetText(group, "phi", H5T_NATIVE_DOUBLE, 2, dims, buf, "meaning", "level set at cell centres [y][x]: < 0 non-wetting phase, > 0 wetting phase or grain"));
  for (PetscInt j = 0; j < g->ny; j++)
    for (PetscInt i = 0; i < g->nx; i++) buf[j * g->nx + i] = psi[PqsIdx(g, i, j)];
  PetscCall(PnH5WriteDatasetText(group, "psi", H5T_NATIVE_DOUBLE, 2, dims, buf, "meaning", "grain mask at cell centres [y][x]: > 0 in grains and walls, minus the distance to them outside"));
  for (PetscInt i = 0; i < n; i++) {
    buf[3 * i]     = disk[i].x;
    buf[3 * i + 1] = disk[i].y;
    buf[3 * i + 2] = disk[i].r;
  }
  dims[0] = (hsize_t)n;
  dims[1] = 3;
  PetscCall(PnH5WriteDatasetText(group, "disks", H5T_NATIVE_DOUBLE, 2, dims, buf, "meaning", "current disks: x y r"));
  PetscCall(PetscFree(buf));
  H5Gclose(group);
  PN_H5CHECK(H5Fflush(h->file, H5F_SCOPE_GLOBAL), "flush the file");
  PetscFunctionReturn(0);
}

PetscErrorCode PqsH5Destroy(PqsH5 *h)
{
  PetscFunctionBeginUser;
  if (!*h) PetscFunctionReturn(0);
  H5Fclose((*h)->file);
  PetscCall(PetscFree(*h));
  PetscFunctionReturn(0);
}
