/* Private to porenet: the network object and the stage interfaces. */
#ifndef PORENET_IMPL_H
#define PORENET_IMPL_H

#include "porenet.h"
#include "conductance.h"
#include "entry.h"
#include "factor.h"

#define PN_SWEPT_MEASURE 2 /* how swept volumes are measured, in checkpoints: 2 since the grains' parts past an edge (geometry.c) */

/* A corner grain of a triangular cell that reaches past the opposite
 * edge (geometry.c, corner_leak): that part, of area `area`, lies in the
 * pore across `edge` (the throat), not in `pore`. Its gradient with respect
 * to the centres of the corner's grain, the next and the previous corner's
 * (m), and the integral of the grain's outward normal over its arc (m). */
typedef struct {
  PetscInt corner, pore, edge;
  double   area, grad[6], arc[2];
} PnLeak;

/* A throat between pores p and q, across the edge of grains a and b
 * (a -> b runs counter-clockwise around p). A hull throat has q < 0 and
 * leads to box side -1 - q. */
typedef struct {
  PetscInt a, b, p, q;
  PetscInt bond; /* index into bonds, -1 when the pair is not bonded */
} PnThroat;

struct _p_PnNetwork {
  /* inputs */
  PetscInt  ngrain;
  PnDisk   *grain;
  PetscInt  nbond;
  PnBond   *bond;      /* sorted by (a, b), a < b */
  PetscInt *bond_slot; /* caller's bond i is bond[bond_slot[i]] */
  PetscBool box_set;
  double    box[4];
  PnBCType  bc_type[PN_NSIDES];
  double    bc_pressure[PN_NSIDES];
  double    h, mu, Kf;
  PnConductanceParams           cpar;
  const PnConductanceModel     *model;
  double    update_tol;   /* tolerated local power-test violation, / r^2 */
  PetscBool outer_regions; /* the hull pores hold the fluid out to the box */
  PnCapillaryParams  cap;
  const PnEntryLaw  *entry_law;
  double    hull_max_gap; /* widest hull throat kept, in mean diameters */
  double    hull_sliver;  /* a hull triangle flatter than this, in mean radii, is peeled */
  PetscBool setup;

  /* topology: pore i has grains cell_grain[cell_ptr[i] .. cell_ptr[i+1]) ccw */
  PetscInt  npore, ncorner;
  PetscInt *cell_ptr, *cell_grain;
  PetscInt *corner_throat_next; /* throat on edge corner k -> k+1 */
  PetscInt  nthroat;
  PnThroat *throat;
  /* What the last power test found, for the repair that follows it
   * (topology.c): suspect[0 .. nsuspect_throat) are the throats near a
   * violation, the next nsuspect_cell entries the inverted cells. */
  PetscInt *suspect, nsuspect_throat, nsuspect_cell, suspect_cap;
  PetscBool suspect_valid;

  /* geometry, refreshed by every update */
  double *pore_area, *pore_volume, *pore_node; /* area: of the cell; volume: also the hull pores' outer regions; node: 2 per pore */
  /* Swept volume: cell minus the grain area inside it (the full sectors,
   * a sector's part past the opposite edge moved to the cell across, see
   * corner_leak), i.e. without the overlap correction. Grains keep their volume (an overlap stands for
   * contact deformation), so this, not the exact pore volume, changes by
   * the fluid a pore takes in; the transient's volume history is of it. */
  double *pore_swept;
  double *throat_gap, *throat_length, *throat_cond;
  double *throat_dir;    /* unit vector a -> b, 2 per throat */
  double *throat_angle;  /* polar angle of throat_dir */
  double *corner_force;  /* force per unit p h on the corner's grain, 2 per corner */
  double *corner_dswept; /* d(swept area of the cell) / d(the corner grain's centre), 2 per corner (undrained.c) */
  PnLeak  *leak; /* the few corners whose grain reaches past the opposite edge */
  PetscInt nleak, nleak_max;
  PetscBool dswept_valid; /* corner_dswept is of the present geometry */
  /* undrained split between solves (undrained.c): pressures, each pore's
   * swept volume change at the last step, scratch; valid until a solve */
  double   *split_p, *split_dV, *split_work;
  PetscInt  split_sweeps; /* Gauss-Seidel sweeps per step, alternating direction */
  double    split_outflow; /* brine out through the held sides over the split's steps (m^3) */
  PetscBool split_valid;
  PetscInt  split_pockets; /* dry pockets marked in sealed[] for the split's steps */
  double *exterior_force; /* hull throat: force per unit p h on its grains' outer arcs, a then b, 4 per throat */
  PetscInt *hull_throat, nhull; /* the throats with q < 0, ascending, listed by every geometry pass */
  PetscInt *hull_in; /* scratch, per grain: the hull throat ending there */
  double   *exterior_area; /* scratch, per throat: outer region polygon and sectors */
  double  r_mean;
  PetscInt geometry_size[3]; /* pores, throats, corners the geometry arrays were allocated for */

  /* state */
  PnPhase  *phase;        /* per pore; gas pores hold gas_pressure and take no brine */
  double    gas_pressure;
  double    gas_amount; /* isothermal ideal gas as p V (Pa m^3), or < 0: gas_pressure held */
  double   *fill_volume; /* filling pores: gas already in them (m^3) */
  double   *fill_capillary; /* filling pores: capillary pressure of the meniscus in the pore body */
  double    brine_outflow;   /* brine volume out through the held sides over all transient steps (m^3) */
  /* At the last solve: volume_prev, the swept volumes (plus brine handed
   * on since); stored_prev, what compression put into brine pores beyond
   * that, V p / K_f (0 in the others). Their sum is the brine a pore held,
   * as volume at zero pressure, which the backward-Euler step conserves;
   * kept apart so that V p / K_f (1e-10 of V at 1 Pa) loses no digits. */
  double   *pressure, *volume_prev, *stored_prev;
  PetscInt *pore_origin; /* previous index of each pore after a rebuild, -1 new; NULL: identity */
  PetscBool have_volume_prev;

  /* solver: fixed CSR pattern filled in place */
  Mat       A, P; /* P: the matrix the preconditioner was built from */
  Vec       x, rhs, r, guess;
  /* the last transient solve's pressure change and its time step (0: none),
   * from which the next solve's first guess is extrapolated */
  Vec       dp_last;
  double    dp_last_dt;
  PetscBool extrapolate; /* whether the next solve starts from an extrapolation of dp_last (solve.c, initial_guess) */
  double    pc_dt; /* time step of the matrix the preconditioner was built from (0: steady) */
  PetscBool true_residual_check; /* a direct solve (preonly) has none to make */
  PetscBool cholmod_simplicial;  /* ask CHOLMOD for a simplicial factor while the preconditioner is built */
  KSP       ksp;
  PetscInt *diag_pos, *throat_pos; /* throat_pos: 2 per throat */
  PetscInt  throat_pos_size;
  PetscInt  pc_reuse_max, pc_age, pc_iterations_ref; /* pc_reuse_max: -porenet_pc_reuse, PETSC_DECIDE by default */
  PetscLogDouble pc_setup_flops, pc_cycle_flops; /* the reuse rule's costs (solve.c) */
  PnFactor  factor;        /* -porenet_factor_updates: CG's preconditioner, followed by rank updates (factor.c) */
  double    factor_tol;    /* -porenet_factor_update_tol */
  PetscInt  factor_changes; /* terms the last solve brought into the factor */
  double    matrix_scale;  /* the assembled matrix is the physical one divided by this */
  PetscInt  last_iterations;
  double    last_rnorm;
  PetscInt  nnz;
  PetscInt  cell_size_max; /* corners of the largest cell, at the last full pattern */
  PetscBool pattern_patchable; /* PETSc holds no copy of the pattern's columns */
  PetscInt *cluster, *sealed; /* scratch, npore */
};

/* CG's preconditioner becomes a CHOLMOD factor followed by rank updates
 * (-porenet_factor_updates; solve.c, factor.c). */
PetscErrorCode PnNetworkUseFactorUpdates(PnNetwork net);

/* The next and previous of a cell's m corners, without the integer
 * division of (k + 1) % m: they run for every corner every coupling step. */
static inline PetscInt PnCornerNext(PetscInt k, PetscInt m)
{
  return k + 1 < m ? k + 1 : 0;
}
static inline PetscInt PnCornerPrev(PetscInt k, PetscInt m)
{
  return k > 0 ? k - 1 : m - 1;
}

/* solve.c: brine flow into the network through each held side (m^3/s)
 * at the given pore pressures, in one pass over the hull throats. */
void PnNetworkBoundaryInflows(PnNetwork net, const double *pressure, double q[PN_NSIDES]);

/* Twice the signed area of the triangle a b c: positive counter-clockwise. */
static inline double PnOrientation(const PnDisk *a, const PnDisk *b, const PnDisk *c)
{
  return (b->x - a->x) * (c->y - a->y) - (b->y - a->y) * (c->x - a->x);
}

/* atan2(y, x), inlined for the throat pass, where libm's call was a
 * twentieth of a coupling step at 2e6 pores. The first octant's ratio t
 * is shifted to u = (t - t_k) / (1 + t t_k), t_k = tan(k pi / 16) the
 * nearest of five, so that |atan u| <= pi / 32 (one division, from y and x
 * directly), where the Taylor series to u^15 leaves 5e-18 of u. No
 * branch on the octant: throat directions fall in any, and mispredicted
 * branches made a first version as slow as libm. The answer is libm's to a
 * few units in the last place (test_network's atan2_matches_libm); what no
 * throat gives (both zero, subnormal or huge sizes, inf, NaN) goes to libm. */
static inline double PnAtan2(double y, double x)
{
  static const double tan_k[5] = {0, 0.19891236737965800691, 0.41421356237309504880, 0.66817863791929891999, 1};
  const double        ax = fabs(x), ay = fabs(y), num = fmin(ax, ay), den = fmax(ax, ay), swap = ay > ax, left = x < 0;
  double              tk, u, z, z2, p, a;
  int                 k;
  if (!(den > 1e-300 && ax + ay < 1e300)) return atan2(y, x); /* zero, subnormal, huge, inf or NaN: no throat's */
  /* the interval's ends are tan((2k - 1) pi / 32) */
  k  = (num > 0.098491403357164253 * den) + (num > 0.30334668360734239 * den) + (num > 0.53451113595079159 * den) + (num > 0.82067879082866024 * den);
  tk = tan_k[k];
  u  = (num - tk * den) / (den + tk * num);
  z  = u * u;
  z2 = z * z;
  /* atan u = u - u z p, p = 1/3 - z/5 + z^2/7 - ... + z^6/15, by Estrin's scheme */
  p = ((1.0 / 3 - z * (1.0 / 5)) + z2 * (1.0 / 7 - z * (1.0 / 9))) + z2 * z2 * ((1.0 / 11 - z * (1.0 / 13)) + z2 * (1.0 / 15));
  a = k * (PETSC_PI / 16) + (u - u * z * p);
  a = swap * (PETSC_PI / 2) + (1 - 2 * swap) * a;
  a = left * PETSC_PI + (1 - 2 * left) * a;
  return copysign(a, y);
}

/* Union-find: the root of i's set, halving the path on the way. */
static inline PetscInt PnFindRoot(PetscInt *parent, PetscInt i)
{
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

/* pc_age at or beyond any limit: the next solve builds a fresh preconditioner. */
#define PN_PC_STALE (PETSC_MAX_INT / 2)

/* How many solves a preconditioner may serve. By default a factorisation
 * (its set-up counted in flops) serves until it stops paying (solve.c),
 * and one whose set-up is not counted (hypre's) at most 10: measured on
 * the 2e5-pore benchmark, 100 cost BoomerAMG 40 % more than 10. */
static inline PetscInt PnPreconditionerReuseLimit(const PnNetwork net)
{
  if (net->pc_reuse_max != PETSC_DECIDE) return net->pc_reuse_max;
  return net->pc_setup_flops > 0 ? PN_PC_STALE - 1 : 10;
}

/* The conductance the brine sees: none across the gas/brine membrane. */
static inline double PnFlowConductance(const PnNetwork net, PetscInt t)
{
  const PnThroat *th = &net->throat[t];
  if (net->phase[th->p] == PN_GAS || (th->q >= 0 && net->phase[th->q] == PN_GAS)) return 0;
  return net->throat_cond[t];
}

/* PETSc log events, one per stage (registered in network.c). */
extern PetscLogEvent PN_EVENT_TRIANGULATE, PN_EVENT_UPDATE, PN_EVENT_GEOMETRY, PN_EVENT_ASSEMBLE, PN_EVENT_SOLVE, PN_EVENT_FORCES;
/* within PnSolve: the followed factor's factorisations and updates */
extern PetscLogEvent PN_EVENT_FACTOR_BUILD, PN_EVENT_FACTOR_FOLLOW;

/* triangulate.c: regular triangulation cells of the grains (ccw lists). */
PetscErrorCode PnTriangulate(PetscInt n, const PnDisk *d, PetscInt *npore, PetscInt **cell_ptr, PetscInt **cell_grain);
/* topology.c */
PetscErrorCode PnNetworkBuildThroats(PnNetwork net);
PetscErrorCode PnNetworkLinkThroats(PnNetwork net);
PetscErrorCode PnNetworkFreeTopology(PnNetwork net);
PetscErrorCode PnNetworkPowerTest(PnNetwork net, double *worst);
PetscErrorCode PnNetworkPowerTestThroat(PnNetwork net, PetscInt t, double *violation);
PetscErrorCode PnNetworkRepairByFlips(PnNetwork net, PetscBool *repaired, PetscBool *drop, PetscInt *ndrop, PetscInt *nflips, PetscInt **flipped_pairs);
/* network.c: the stages of PnNetworkSetUp, shared with the checkpoint's
 * set-up: inputs checked (box, mean radius, thickness); geometry arrays,
 * geometry and matrix pattern of the present cells; per-pore state of a
 * new network (all brine at 0). */
PetscErrorCode PnNetworkSetUpInputs(PnNetwork net);
PetscErrorCode PnNetworkFinishTopology(PnNetwork net, PetscBool keep_pc, PetscInt nflips, const PetscInt *flipped_pairs);
PetscErrorCode PnNetworkAllocState(PnNetwork net);
/* The undrained split's arrays for the present pores, once per geometry. */
PetscErrorCode PnNetworkAllocSplit(PnNetwork net);
/* geometry.c */
PetscErrorCode PnNetworkComputeGeometry(PnNetwork net);
PetscErrorCode PnNetworkRefreshConductances(PnNetwork net);
void           PnNetworkThroatGeometry(PnNetwork net, PetscInt t, PnThroatGeometry *g);
/* solve.c */
PetscErrorCode PnNetworkBuildMatrixPattern(PnNetwork net, PetscBool keep_pc, PetscInt nflips, const PetscInt *flipped_pairs);
/* Marks the brine pores no open throat reaches whose swept volume is not
 * positive (pocket[i] = 1), which keep their pressure and brine; returns
 * their number. */
PetscInt PnNetworkFindDryPockets(PnNetwork net, PetscInt *pocket);
PetscErrorCode PnNetworkFreeSolver(PnNetwork net);
/* Where a leak's part lies: the pore across its edge, or -1 - side beyond
 * a hull edge. */
static inline PetscInt PnLeakRecipient(const PnNetwork net, const PnLeak *l)
{
  const PnThroat *th = &net->throat[l->edge];
  return th->p == l->pore ? th->q : th->p;
}

/* What compression puts into brine pore i at its present pressure and
 * volume beyond its swept volume. */
static inline double PnStoredByCompression(const PnNetwork net, PetscInt i)
{
  return net->Kf < PETSC_INFINITY ? net->pore_volume[i] * net->pressure[i] / net->Kf : 0;
}

/* The brine pore i holds, as volume at zero pressure: all of a brine
 * pore, what a filling pore has not pushed out yet, none of a gas pore. */
static inline double PnBrineHeld(const PnNetwork net, PetscInt i)
{
  if (net->phase[i] == PN_GAS) return 0;
  return net->volume_prev[i] + net->stored_prev[i] - (net->phase[i] == PN_FILLING ? net->fill_volume[i] : 0);
}

/* Past the throat the meniscus relaxes to the pore body's curvature (the
 * Haines jump): in 2D a circle of the body's size, radius R from its area
 * (pi R^2 = V / h), p_body = gamma cos(theta) / R, which is below the
 * throat's 2 gamma cos(theta) / w wherever the body is wider than the
 * throat. The lower capillary pressure drives the brine out and keeps
 * the meniscus from retreating at the brine's smallest fluctuation. */
static inline double PnBodyCapillaryPressure(const PnNetwork net, PetscInt pore)
{
  const double c = cos(net->cap.contact_angle), R = sqrt(PetscMax(net->pore_volume[pore], 0) / (net->h * PETSC_PI));
  if (c <= 0) return 0;
  return R > 0 ? net->cap.surface_tension * c / R : PETSC_MAX_REAL;
}

/* twophase.c: the held pressure of a filling pore, and moving the brine
 * that left filling pores over a step of dt into their gas. */
static inline double PnFillingPressure(const PnNetwork net, PetscInt i)
{
  return net->gas_pressure - net->fill_capillary[i];
}
PetscErrorCode PnNetworkAdvanceFilling(PnNetwork net, double dt);

#endif
