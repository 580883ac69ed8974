/* pqs: level-set progressive quasistatic (PQS) drainage of a 2D disk pack,
 * with the kinematic grain displacement of the seed's Task 5.
 *
 * Conventions: phi < 0 in the non-wetting (NW) phase, phi > 0 in the wetting
 * phase and in the grains; psi > 0 inside grains and walls (psi = minus the
 * distance to the nearest solid outside it); phi >= psi always. Arrays live
 * on a cell-centred grid with PQS_GHOST ghost layers on each side, cell (i,j)
 * at index PqsIdx(g,i,j), centre (x0 + (i + 1/2) dx, y0 + (j + 1/2) dx). */
#ifndef PQS_H
#define PQS_H

#include <petscsys.h>
#include "pack.h"

#define PQS_GHOST 2

typedef enum { PQS_LEFT, PQS_RIGHT, PQS_BOTTOM, PQS_TOP } PqsSide;
typedef enum { PQS_WALL, PQS_INLET, PQS_OUTLET } PqsBoundary;

typedef struct {
  PetscInt    nx, ny; /* interior cells: the box and, beyond each wall, band + 2 cells of it */
  double      x0, y0, dx; /* lower left corner of the interior cells */
  double      box[4];  /* xmin, xmax, ymin, ymax of the physical domain */
  PqsBoundary side[4]; /* indexed by PqsSide */
} PqsGrid;

static inline PetscInt PqsIdx(const PqsGrid *g, PetscInt i, PetscInt j)
{
  return (j + PQS_GHOST) * (g->nx + 2 * PQS_GHOST) + i + PQS_GHOST;
}
static inline PetscInt PqsSize(const PqsGrid *g)
{
  return (g->nx + 2 * PQS_GHOST) * (g->ny + 2 * PQS_GHOST);
}

/* ---- kernels: arrays and sizes in, nothing allocated (kernels.c) ---- */

/* psi = max(-cap, max over disks and wall sides of -distance), and near =
 * index of the nearest disk (-1 - side for a wall), over the cells of the
 * index window [i0,i1) x [j0,j1) only (for local updates after a move). */
void PqsMaskWindow(const PqsGrid *g, PetscInt n, const PnDisk *disk, double cap, PetscInt i0, PetscInt i1, PetscInt j0, PetscInt j1,
                   double *psi, PetscInt *near);
/* Ghost values of phi: the inlet is a NW reservoir and the outlet a
 * wetting reservoir just beyond the box side; beyond a wall, which the
 * grid reaches into, the ghosts lie deep in the solid and mirror. */
void PqsFillGhosts(const PqsGrid *g, double *phi);
/* rate[c] = -(a - b kappa)|grad phi| at cell[c], c in [0, ncell): ENO2
 * Godunov upwinding for the normal term, central differences for kappa.
 * rate must not alias phi. */
void PqsRate(const PqsGrid *g, double a, double b, const double *phi, PetscInt ncell, const PetscInt *cell, double *rate);
/* One pseudo-time step of reinitialisation to a signed distance
 * (Russo-Smereka subcell fix: cells next to the interface keep its
 * position as given by phi0). */
void PqsReinitStep(const PqsGrid *g, const double *phi0, const double *phi, PetscInt ncell, const PetscInt *cell, double *out);
/* Label the cells with in[k] != 0 that are connected (4- or 8-connectivity)
 * to the given side: label[k] = 1 if reached, else 0. stack holds
 * nx*ny PetscInts. */
void PqsConnected(const PqsGrid *g, const char *in, PetscInt conn, PqsSide side, char *label, PetscInt *stack);
/* Squared Euclidean distance transform (in cells^2) of the set f == 0 over
 * the interior cells; f holds 0 (in the set) or a large number; work holds
 * 2*max(nx,ny)+1 doubles and max(nx,ny) PetscInts. In place. */
void PqsDistanceTransform(const PqsGrid *g, double *f, double *work, PetscInt *iwork);
/* Gas contact of a disk: fraction of its perimeter wetted by NW, and the
 * unit vector of the interface normal integrated over that part (pointing
 * from the gas into the grain). Samples nsample points just outside it. */
void PqsGasContact(const PqsGrid *g, const double *phi, const double *psi, const PnDisk *d, PetscInt nsample, double *frac, double f[2]);
/* Kinematic rule: s = 4 frac (1 - frac) ckin f. Disk i moves by s unless its
 * centre would come within overlap * (r_i + r_j) of another disk or leave
 * the box; returns PETSC_TRUE if it moved. */
PetscBool PqsTryMove(PetscInt n, PnDisk *disk, PetscInt i, const double s[2], double overlap, const double box[4]);
/* Ball centres of radius R: cells with distance >= R to every solid and
 * allowed[k] != 0, grouped into components (comp[k] = id, -1 elsewhere)
 * joined by 4-neighbour segments that keep that clearance. Returns the
 * number of components. stack holds nx*ny ints. A throat whose neck is
 * narrower than a cell joins nothing here: the caller bridges it. */
PetscInt PqsCentreComponents(const PqsGrid *g, const PnDisk *disk, const double *psi, const PetscInt *near, const char *allowed, double R, PetscInt *comp,
                             PetscInt *stack);
/* Bilinear interpolation of a cell-centred field (ghosts included). */
double PqsInterp(const PqsGrid *g, const double *u, double x, double y);

/* ---- solver object (solver.c) ---- */

typedef struct {
  double   ckin;      /* kinematic constant (length); 0: stationary grains */
  double   tol;       /* steady state: free interface's largest move over a check window / (window dt a) */
  double   sw_tol;    /* steady state: |Sw change| between two checks */
  PetscInt max_it;    /* pseudo-time steps per curvature, then give up */
  PetscInt check_every;
  double   reinit_shift; /* reinitialise after the interface moved this many cells */
  double   cfl;
  PetscInt band;      /* narrow band half width, in cells */
  double   overlap;   /* 0.8: the seed's refusal threshold */
} PqsParams;

typedef struct _p_PqsSolver *PqsSolver;

typedef struct {
  double    curvature, sw;
  PetscBool percolated, converged, stopped; /* stopped: drained below the stop (PqsSolverSetStop) */
  PetscInt  iterations, moved;
  double    residual, seconds;
} PqsStepInfo;

PetscErrorCode PqsParamsDefault(PqsParams *p);
/* dx > 0; box as in the pack convention. Checks the pack against the grid. */
PetscErrorCode PqsSolverCreate(const PnPack *pack, const double box[4], double dx, PqsSide inlet, PqsSide outlet, const PqsParams *p, double c_min,
                               PqsSolver *s);
PetscErrorCode PqsSolverDestroy(PqsSolver *s);
PetscErrorCode PqsSolverGetGrid(PqsSolver s, const PqsGrid **g);
PetscErrorCode PqsSolverGetFields(PqsSolver s, const double **phi, const double **psi);
PetscErrorCode PqsSolverGetDisks(PqsSolver s, PetscInt *n, const PnDisk **current, const PnDisk **initial);
/* Writable phi for tests that impose a state (e.g. an isolated blob). */
PetscErrorCode PqsSolverGetPhi(PqsSolver s, double **phi);
/* Smallest positive surface gap between two disks and where it is. */
PetscErrorCode PqsSolverMinGap(PqsSolver s, double *gap, PetscInt *i, PetscInt *j);
/* Converge at curvature c (and then move grains and re-converge if
 * ckin > 0). use_guess: start from the geometric drainage estimate. */
PetscErrorCode PqsSolverStep(PqsSolver s, double c, PetscBool use_guess, PqsStepInfo *info);
/* A relaxation whose saturation falls below sw_stop, from above it, stops
 * there unconverged, without moving grains (a trial the caller will undo
 * either way: a flood then costs the relaxation down to sw_stop instead
 * of all of it). -PETSC_INFINITY: never (the default). */
PetscErrorCode PqsSolverSetStop(PqsSolver s, double sw_stop);
/* Relax at curvature c from the current phi without guess, trapping
 * update or grain motion (used by Step and by tests). */
PetscErrorCode PqsSolverRelax(PqsSolver s, double c, PqsStepInfo *info);
/* The geometric estimate alone at curvature c from the current state
 * (trapping as a step would take it, then the guess, no relaxation): its
 * saturation and whether it percolates; phi is left as it was. Costs one
 * distance transform, so the step refinement can locate a jump with it
 * before it pays for level-set relaxations. */
PetscErrorCode PqsSolverPredict(PqsSolver s, double c, double *sw, PetscBool *percolated);
/* Save / restore phi, the disks and the trapped masks (for bisection). */
PetscErrorCode PqsSolverSave(PqsSolver s);
PetscErrorCode PqsSolverRestore(PqsSolver s);
/* Wetting saturation of the pore space (cells outside solids); nw cells. */
PetscErrorCode PqsSolverSaturation(PqsSolver s, double *sw, PetscInt *nw_cells);
PetscErrorCode PqsSolverPercolated(PqsSolver s, PetscBool *perc);
/* Recompute the trapped masks from the current phi. */
PetscErrorCode PqsSolverUpdateTrapping(PqsSolver s);

/* ---- output (png.c, h5.c) ---- */
PetscErrorCode PqsWritePNG(PqsSolver s, const char *path);
/* One HDF5 file per run: grid attributes at the root, then per converged
 * step a group step_NNNN with phi, psi (interior cells, [y][x]), the disks
 * and the step's curvature, sw and percolated; flushed after each step. */
typedef struct _p_PqsH5 *PqsH5;
PetscErrorCode PqsH5Create(const char *path, PqsSolver s, PqsH5 *h);
PetscErrorCode PqsH5WriteStep(PqsH5 h, PqsSolver s, PetscInt step, const PqsStepInfo *info);
PetscErrorCode PqsH5Destroy(PqsH5 *h);

#endif
