/* What the poromechanics scenes share: the drained properties of the
 * prepared sample measured in the DEM and the network, and a 1D fit.
 *
 * Storage: S = n / K_f + alpha_v alpha_s / K_v. The stress coefficient
 * alpha_s is 1, because a uniform pore pressure loads no grain (porenet's
 * arcs close around every grain), so the effective stress is sigma - p.
 * The volume coefficient alpha_v = dV_pore / dV_bulk is measured: the swept
 * pore volume excludes the fluid between the hull and the walls (porenet's
 * outer regions are off), so alpha_v < 1 on small samples (0.87 on 200
 * grains between rigid platens). With alpha_s = 1 the Skempton coefficient
 * predicted for stiff brine is about 1; cases/terzaghi measures 0.998
 * against 0.999 on the lattice at its first report, and the settlement
 * follows (q - p) / K_v within 1 % there, as alpha_s = 1 says. */
#ifndef DP_SCENE_UTIL_H
#define DP_SCENE_UTIL_H
#include "coupler_impl.h"

typedef struct {
  double H, W;         /* sample height and width between the walls (m) */
  double Kv, Kv_reload; /* drained oedometric modulus on unloading, reloading (Pa) */
  double alpha;        /* Biot coefficient of volume, dV_pore / dV_bulk (drained) */
  double n, k;         /* porosity, permeability across y (m^2), from the network */
  double mu, Kf;       /* brine viscosity (Pa s) and bulk modulus (Pa) */
  double S, c;         /* storage n / K_f + alpha / K_v (1/Pa), c = k / (mu S) (m^2/s) */
} DpPoroelastic;

/* The cell of a scene: walls with the given controls, at rest, and one
 * drained side held at p = 0, the others closed. The walls' stress
 * targets stay as they are. */
void DpSetCell(DpCoupler dp, const DpWallControl control[PN_NSIDES], PnSide drained);
/* The oedometer: base and sides fixed, top stress-controlled. */
extern const DpWallControl DpOedometer[PN_NSIDES];

/* Top wall stress-controlled at sigma: run until the sample is at rest
 * (-dem_drained_tol, -dem_drained_max_steps); its height then. Collective. */
PetscErrorCode DpDrainedStage(DpCoupler dp, double sigma, double *H);
/* Oedometric cell (side walls and base fixed, top stress-controlled):
 * unload the top from sigma_v by dsigma, reload, unload again, each stage
 * to rest: K_v and alpha from the second unloading, K_v_reload from the
 * reloading. Ends at rest at sigma_v - dsigma. Collective. */
PetscErrorCode DpMeasureDrained(DpCoupler dp, double dsigma, DpPoroelastic *pe);
/* After DpCouplerFlowStart: n, k and the fluid from the network, then S
 * and c; known on every rank. */
PetscErrorCode DpMeasureNetwork(DpCoupler dp, DpPoroelastic *pe);

/* Mean pore pressure of nbins horizontal layers of the sample (rank 0). */
PetscErrorCode DpLayerPressures(DpCoupler dp, int nbins, double *pmean);

/* The x in [lo, hi] (both > 0) minimising f, by golden section in log x. */
double DpMinimizeLog(double (*f)(double x, void *ctx), void *ctx, double lo, double hi);

/* A growable table of rows of ncol doubles (scenes' records). */
typedef struct {
  PetscInt ncol, nrow, cap;
  double  *v;
} DpTable;
PetscErrorCode DpTableAppend(DpTable *t, const double *row);
PetscErrorCode DpTableFree(DpTable *t);

/* Scene checkpoints: a table's rows (restored into new storage, t->ncol
 * as set), and an open text series, whose length is kept and to which
 * the file is cut back on restart before it is reopened to append. */
PetscErrorCode DpTableCheckpoint(hid_t g, const char *name, const DpTable *t);
PetscErrorCode DpTableRestore(hid_t g, const char *name, DpTable *t);
PetscErrorCode DpSeriesCheckpoint(hid_t g, const char *name, FILE *fp);
PetscErrorCode DpSeriesRestore(hid_t g, const char *name, const char *path, FILE **fp);
/* The poromechanics scenes keep their struct (state, size), whose record
 * table and two series <prefix>_series.csv and <prefix>_profile.csv are
 * restored after the struct's bytes. */
PetscErrorCode DpPoroSceneCheckpoint(hid_t g, const void *state, size_t size, const DpTable *rec, FILE *series, FILE *profile);
PetscErrorCode DpPoroSceneRestore(DpCoupler dp, hid_t g, const char *prefix, void *state, size_t size, DpTable *rec, FILE **series, FILE **profile);
/* dir/name, the path of a scene's output file. */
PetscErrorCode DpOutputPath(DpCoupler dp, const char *name, char path[PETSC_MAX_PATH_LEN]);
#endif
