#include <math.h>

#include <unistd.h>

#include "scene_util.h"

const DpWallControl DpOedometer[PN_NSIDES] = {DP_WALL_FIXED, DP_WALL_FIXED, DP_WALL_FIXED, DP_WALL_STRESS};

void DpSetCell(DpCoupler dp, const DpWallControl control[PN_NSIDES], PnSide drained)
{
  for (int w = 0; w < PN_NSIDES; w++) {
    dp->walls.control[w]  = control[w];
    dp->walls.velocity[w] = 0;
    dp->bc_type[w]        = w == (int)drained ? PN_BC_PRESSURE : PN_BC_NOFLOW;
    dp->bc_pressure[w]    = 0;
  }
}

static double height(DpCoupler dp)
{
  return dp->walls.pos[PN_SIDE_YMAX] - dp->walls.pos[PN_SIDE_YMIN];
}

/* One stage of the drained test: the top wall's target set to sigma, run
 * until the sample has come to rest. A mass-scaled sample rings after a
 * load change (200 grains: a period of about 4e4 DEM steps, decaying over
 * 2e5), so a fixed number of steps reads its height at an arbitrary phase:
 * 4e4 steps misread the reloading modulus by 14 %. The stage ends when the
 * height's range over the last window is below -dem_drained_tol of the
 * stage's displacement; the window is twice the longest interval between
 * successive extrema of the height seen in the stage (a full period of the
 * ringing), at least DRAINED_MIN_WINDOW samples. */
#define DRAINED_CHUNK      1000
#define DRAINED_MIN_WINDOW 10
PetscErrorCode DpDrainedStage(DpCoupler dp, double sigma, double *H)
{
  const double H_start = height(dp);
  double      *h       = NULL;
  PetscInt     n = 0, cap = 0, last_extremum = 0, longest = 0, window = DRAINED_MIN_WINDOW;
  double       range = 0;

  PetscFunctionBeginUser;
  dp->walls.target[PN_SIDE_YMAX] = sigma;
  for (;;) {
    PetscCheck(n * DRAINED_CHUNK < dp->drained_max_steps, dp->comm, PETSC_ERR_NOT_CONVERGED,
               "drained test: the sample did not come to rest at a top stress of %g Pa within %" PetscInt_FMT " DEM steps (-dem_drained_max_steps): height range %.3g of the stage's displacement over the last %" PetscInt_FMT " steps (-dem_drained_tol %g)",
               sigma, dp->drained_max_steps, range, window * DRAINED_CHUNK, dp->drained_tol);
    PetscCall(DpCouplerRunSteps(dp, DRAINED_CHUNK));
    if (n == cap) {
      cap = PetscMax(64, 2 * cap);
      PetscCall(PetscRealloc(cap * sizeof(*h), &h));
    }
    h[n++] = height(dp);
    if (n >= 3 && (h[n - 1] - h[n - 2]) * (h[n - 2] - h[n - 3]) < 0) {
      longest       = PetscMax(longest, n - 2 - last_extremum);
      last_extremum = n - 2;
      window        = PetscMax(DRAINED_MIN_WINDOW, 2 * longest);
    }
    if (n < window) continue;
    {
      double lo = h[n - 1], hi = h[n - 1];
      for (PetscInt i = n - window; i < n; i++) lo = PetscMin(lo, h[i]), hi = PetscMax(hi, h[i]);
      range = (hi - lo) / PetscMax(fabs(h[n - 1] - H_start), PETSC_SMALL * H_start);
    }
    if (range < dp->drained_tol) break;
  }
  PetscCall(PetscPrintf(dp->comm, "drained test: top stress %g Pa, at rest after %" PetscInt_FMT " DEM steps (height %.9g m, range %.2g of the stage's displacement over the last %" PetscInt_FMT ")\n", sigma,
                        n * DRAINED_CHUNK, h[n - 1], range, window * DRAINED_CHUNK));
  *H = h[n - 1];
  PetscCall(PetscFree(h));
  PetscFunctionReturn(0);
}

/* A network of the present grains (rank 0) with the coupled network's
 * options (with -porenet_outer_regions the volumes include the fluid out
 * to the walls here too). */
static PetscErrorCode probe_network(DpCoupler dp, PnNetwork *probe)
{
  PnDisk *disk;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(dp->ngrain, &disk));
  PetscCall(DpCouplerGatherDisks(dp, disk));
  if (dp->rank == 0) {
    PetscCall(PnNetworkCreate(probe));
    PetscCall(PnNetworkSetFromOptions(*probe));
    PetscCall(PnNetworkSetThickness(*probe, dp->thickness));
    PetscCall(PnNetworkSetBox(*probe, dp->walls.pos));
    PetscCall(PnNetworkSetDisks(*probe, dp->ngrain, disk));
    PetscCall(PnNetworkSetUp(*probe));
  }
  PetscCall(PetscFree(disk));
  PetscFunctionReturn(0);
}

/* The change of the total swept pore volume (the volume whose change is
 * the fluid taken in, porenet.h) from the state `probe` was built on to
 * the present grains (rank 0), to first order: the strain of a drained
 * stage is about 1e-4, and an update between the two states could peel or
 * restore a hull cell, a jump larger than the change measured (it made
 * alpha 0.08 on stiffer grains). */
static PetscErrorCode swept_change(DpCoupler dp, PnNetwork probe, double *dV)
{
  PnDisk *disk;
  double *dv;
  PetscInt npore;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(dp->ngrain, &disk));
  PetscCall(DpCouplerGatherDisks(dp, disk));
  *dV = 0;
  if (dp->rank == 0) {
    PetscCall(PnNetworkGetSizes(probe, &npore, NULL));
    PetscCall(PetscMalloc1(npore, &dv));
    PetscCall(PnNetworkGetLinearSweptChange(probe, disk, dv));
    for (PetscInt i = 0; i < npore; i++) *dV += dv[i];
    PetscCall(PetscFree(dv));
  }
  PetscCall(PetscFree(disk));
  PetscFunctionReturn(0);
}

PetscErrorCode DpMeasureDrained(DpCoupler dp, double ds, DpPoroelastic *pe)
{
  double    H0, H1, H2, dV = 0;
  PnNetwork probe = NULL;

  PetscFunctionBeginUser;
  DpSetCell(dp, DpOedometer, PN_SIDE_YMAX);
  PetscCall(DpDrainedStage(dp, dp->sigma_v - ds, &H0));
  PetscCall(DpDrainedStage(dp, dp->sigma_v, &H1));
  PetscCall(probe_network(dp, &probe));
  PetscCall(DpDrainedStage(dp, dp->sigma_v - ds, &H2));
  PetscCall(swept_change(dp, probe, &dV));
  PetscCall(PnNetworkDestroy(&probe));
  PetscCheck(H0 > H1 && H2 > H1, dp->comm, PETSC_ERR_NOT_CONVERGED, "drained test: the sample did not swell on unloading (H %.9g -> %.9g -> %.9g m)", H0, H1, H2);
  pe->Kv_reload = ds * H0 / (H0 - H1);
  pe->Kv        = ds * H1 / (H2 - H1);
  pe->alpha     = dV / ((H2 - H1) * DpWallsLength(&dp->walls, PN_SIDE_YMAX) * dp->thickness);
  PetscCallMPI(MPI_Bcast(&pe->alpha, 1, MPI_DOUBLE, 0, dp->comm));
  PetscFunctionReturn(0);
}

PetscErrorCode DpMeasureNetwork(DpCoupler dp, DpPoroelastic *pe)
{
  double buf[5] = {0};

  PetscFunctionBeginUser;
  pe->H = height(dp);
  pe->W = DpWallsLength(&dp->walls, PN_SIDE_YMAX);
  if (dp->rank == 0) {
    const double *vol;
    PetscInt      npore;
    double        kx, V = 0;
    PetscCall(PnNetworkGetFluid(dp->net, &buf[3], &buf[4]));
    PetscCall(PnNetworkGetSizes(dp->net, &npore, NULL));
    PetscCall(PnNetworkGetPoreVolumes(dp->net, &vol));
    for (PetscInt i = 0; i < npore; i++) V += vol[i];
    buf[0] = V / (pe->H * pe->W * dp->thickness);
    PetscCall(PnNetworkPermeability(dp->net, &kx, &buf[1]));
  }
  PetscCallMPI(MPI_Bcast(buf, 5, MPI_DOUBLE, 0, dp->comm));
  pe->n  = buf[0];
  pe->k  = buf[1];
  pe->mu = buf[3];
  pe->Kf = buf[4];
  pe->S  = pe->n / pe->Kf + pe->alpha / pe->Kv;
  pe->c  = pe->k / (pe->mu * pe->S);
  PetscCall(PetscPrintf(dp->comm,
                        "sample: H %.4g mm, W %.4g mm, porosity %.4f, k %.4g m^2, drained K_v %.4g Pa (reload %.4g), Biot alpha %.4f; mu %g Pa s, K_f %g Pa -> S %.4g 1/Pa, c %.4g m^2/s, H^2/c %.4g s (%.0f DEM steps)\n",
                        1e3 * pe->H, 1e3 * pe->W, pe->n, pe->k, pe->Kv, pe->Kv_reload, pe->alpha, pe->mu, pe->Kf, pe->S, pe->c, pe->H * pe->H / pe->c,
                        pe->H * pe->H / pe->c / dp->dt));
  PetscFunctionReturn(0);
}

PetscErrorCode DpLayerPressures(DpCoupler dp, int nbins, double *pmean)
{
  const double *p, *node;
  PetscInt      npore;
  double       *count;
  const double  H = height(dp);

  PetscFunctionBeginUser;
  PetscCall(PetscCalloc1(nbins, &count));
  PetscCall(PetscArrayzero(pmean, nbins));
  PetscCall(PnNetworkGetSizes(dp->net, &npore, NULL));
  PetscCall(PnNetworkGetPressures(dp->net, &p));
  PetscCall(PnNetworkGetPoreNodes(dp->net, &node));
  for (PetscInt i = 0; i < npore; i++) {
    const int b = PetscMax(0, PetscMin(nbins - 1, (int)((node[2 * i + 1] - dp->walls.pos[PN_SIDE_YMIN]) / H * nbins)));
    pmean[b] += p[i];
    count[b] += 1;
  }
  for (int b = 0; b < nbins; b++) pmean[b] = count[b] ? pmean[b] / count[b] : NAN;
  PetscCall(PetscFree(count));
  PetscFunctionReturn(0);
}

double DpMinimizeLog(double (*f)(double, void *), void *ctx, double lo, double hi)
{
  const double g = 0.5 * (sqrt(5.0) - 1);
  double       a = log(lo), b = log(hi);
  for (int it = 0; it < 80; it++) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (f(exp(x1), ctx) < f(exp(x2), ctx)) b = x2;
    else a = x1;
  }
  return exp(0.5 * (a + b));
}

PetscErrorCode DpTableAppend(DpTable *t, const double *row)
{
  PetscFunctionBeginUser;
  if (t->nrow == t->cap) {
    t->cap = 2 * t->cap + 64;
    PetscCall(PetscRealloc(t->cap * t->ncol * sizeof(double), &t->v));
  }
  PetscCall(PetscArraycpy(&t->v[t->nrow * t->ncol], row, t->ncol));
  t->nrow++;
  PetscFunctionReturn(0);
}

PetscErrorCode DpTableFree(DpTable *t)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(t->v));
  t->nrow = t->cap = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode DpTableCheckpoint(hid_t g, const char *name, const DpTable *t)
{
  hsize_t dims[2] = {(hsize_t)t->nrow, (hsize_t)t->ncol};
  return PnH5WriteDataset(g, name, H5T_NATIVE_DOUBLE, 2, dims, t->v, "the scene's records");
}

PetscErrorCode DpTableRestore(hid_t g, const char *name, DpTable *t)
{
  size_t n;

  PetscFunctionBeginUser;
  PetscCall(PnH5DatasetSize(g, name, &n));
  PetscCheck(n % (size_t)t->ncol == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "checkpoint: %s has %zu values, not rows of %" PetscInt_FMT, name, n, t->ncol);
  t->nrow = t->cap = (PetscInt)(n / (size_t)t->ncol);
  PetscCall(PetscMalloc1(n + 1, &t->v));
  PetscCall(PnH5ReadDataset(g, name, H5T_NATIVE_DOUBLE, n, t->v));
  PetscFunctionReturn(0);
}

PetscErrorCode DpSeriesCheckpoint(hid_t g, const char *name, FILE *fp)
{
  PetscFunctionBeginUser;
  PetscCheck(fflush(fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot flush a series file");
  PetscCall(PnH5WriteScalarAttribute(g, name, (double)ftell(fp)));
  PetscFunctionReturn(0);
}

PetscErrorCode DpSeriesRestore(hid_t g, const char *name, const char *path, FILE **fp)
{
  double bytes;

  PetscFunctionBeginUser;
  PetscCall(PnH5ReadScalarAttribute(g, name, &bytes));
  PetscCheck(truncate(path, (off_t)bytes) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot cut %s back to its %.0f bytes at the checkpoint", path, bytes);
  *fp = fopen(path, "a");
  PetscCheck(*fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot append to %s", path);
  PetscFunctionReturn(0);
}

PetscErrorCode DpOutputPath(DpCoupler dp, const char *name, char path[PETSC_MAX_PATH_LEN])
{
  return PetscSNPrintf(path, PETSC_MAX_PATH_LEN, "%s/%s", dp->outdir, name);
}

PetscErrorCode DpPoroSceneCheckpoint(hid_t g, const void *state, size_t size, const DpTable *rec, FILE *series, FILE *profile)
{
  PetscFunctionBeginUser;
  PetscCall(DpCheckpointWriteBlob(g, "state", state, size));
  PetscCall(DpTableCheckpoint(g, "records", rec));
  PetscCall(DpSeriesCheckpoint(g, "series_bytes", series));
  PetscCall(DpSeriesCheckpoint(g, "profile_bytes", profile));
  PetscFunctionReturn(0);
}

PetscErrorCode DpPoroSceneRestore(DpCoupler dp, hid_t g, const char *prefix, void *state, size_t size, DpTable *rec, FILE **series, FILE **profile)
{
  char     name[64], path[PETSC_MAX_PATH_LEN];
  PetscInt ncol = rec->ncol;

  PetscFunctionBeginUser;
  PetscCall(DpCheckpointReadBlob(g, "state", state, size));
  *rec = (DpTable){.ncol = ncol};
  PetscCall(DpTableRestore(g, "records", rec));
  PetscCall(PetscSNPrintf(name, sizeof(name), "%s_series.csv", prefix));
  PetscCall(DpOutputPath(dp, name, path));
  PetscCall(DpSeriesRestore(g, "series_bytes", path, series));
  PetscCall(PetscSNPrintf(name, sizeof(name), "%s_profile.csv", prefix));
  PetscCall(DpOutputPath(dp, name, path));
  PetscCall(DpSeriesRestore(g, "profile_bytes", path, profile));
  PetscFunctionReturn(0);
}
