/* What the poromechanics scenes share: the drained properties of the
 * prepared sample measured in the DEM and the network, and a 1D fit. */
#ifndef DP_SCENE_UTIL_H
#define DP_SCENE_UTIL_H
#include "coupler_impl.h"

typedef struct {
  double H, W;         /* sample height and width between the walls (m) */
  double Kv, Kv_reload; /* drained oedometric modulus on unloading, reloading (Pa) */
  double alpha;        /* Biot coefficient dV_pore / dV_bulk (drained) */
  double n, k;         /* porosity, permeability across y (m^2), from the network */
  double mu, Kf;       /* brine viscosity (Pa s) and bulk modulus (Pa) */
  double S, c;         /* storage n / K_f + alpha^2 / K_v (1/Pa), c = k / (mu S) (m^2/s) */
} DpPoroelastic;

/* Oedometric cell: side walls and base fixed, the top wall stress
 * controlled at sigma_v. Then unload the top by dsigma and reload, steps
 * DEM steps per stage: K_v and alpha. Collective. */
PetscErrorCode DpMeasureDrained(DpCoupler dp, double dsigma, PetscInt steps, DpPoroelastic *pe);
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
#endif
