/* The PQS solver object: grid, fields, trapping, the steady-state loop and
 * the kinematic grain step, built on the kernels of kernels.c. */
#include "pqs.h"

#include <math.h>
#include <string.h>

#define PQS_FAR 1e20 /* "not in the set" for the distance transform */

/* phi on the band at one step, to measure how far the free interface has
 * moved since; float holds it to ~1e-7 of a cell at the interface, far
 * below the smallest move the steady-state test tells apart (tol x window
 * x dt a, ~5e-4 of a cell at R/20) */
typedef struct {
  float    *phi;
  PetscInt *stamp; /* stamp[k] == id: cell k was in the band then */
  PetscInt  id, it;
} PhiMark;

struct _p_PqsSolver {
  PqsGrid   g;
  PqsParams p;
  PetscInt  n;
  PnDisk   *disk, *disk0, *disk_save; /* current, initial, saved */
  double    cap;                      /* psi is exact down to -cap */
  double    sw_stop;                  /* PqsSolverSetStop */
  PqsSide   outlet;
  double    outlet_skip; /* Free: cells from the outlet face left out */
  double   *phi, *psi, *phi0, *rate, *edt, *work;
  double   *phi_save, *psi_save;
  PhiMark   window, reinit; /* at the last check, at the last reinitialisation */
  PetscInt *near, *near_save, *band, nband, *stack, *iwork, *comp, *uf;
  PetscInt *seed, nseed, *candidate; /* BuildBand's: the band's seeds, cells to test */
  char     *is_candidate;
  char     *in, *label, *trap_w, *trap_nw, *trap_w_save, *trap_nw_save;
};

PetscErrorCode PqsParamsDefault(PqsParams *p)
{
  PetscFunctionBeginUser;
  p->ckin         = 0;
  p->tol          = 1e-3;
  p->sw_tol       = 1e-6;
  p->max_it       = 50000;
  p->check_every  = 20;
  p->reinit_shift = 4;
  p->cfl          = 0.9;
  /* Between reinitialisations the level sets beside a steady meniscus
   * drift apart (each moves by its own curvature, 1/(R +- d), not C) and
   * phi flattens at the interface; the frozen cells past the band hold
   * that drift. A wider band let small menisci creep through throats
   * below 2/g, a narrower one kept large menisci from settling
   * (pqs/README.md, "Motion"). */
  p->band         = 5;
  p->overlap      = 0.8;
  PetscFunctionReturn(0);
}

static PetscErrorCode ApplyMask(PqsSolver s)
{
  PetscFunctionBeginUser;
  for (PetscInt j = 0; j < s->g.ny; j++)
    for (PetscInt i = 0; i < s->g.nx; i++) {
      const PetscInt k = PqsIdx(&s->g, i, j);
      s->phi[k]        = PetscMax(s->phi[k], s->psi[k]);
    }
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverCreate(const PnPack *pack, const double box[4], double dx, PqsSide inlet, PqsSide outlet, const PqsParams *p, double c_min,
                               PqsSolver *out)
{
  PqsSolver s;
  PqsGrid  *g;
  PetscInt  N, m;
  double    L;

  PetscFunctionBeginUser;
  PetscCheck(inlet != outlet, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-pqs_inlet and -pqs_outlet must be different sides");
  PetscCheck(dx > 0 && isfinite(dx), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "grid spacing must be positive, got %g", dx);
  PetscCheck(p->band >= 3, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "-pqs_band must be at least 3 cells (the ENO stencil's 2 and one to move in), got %" PetscInt_FMT, p->band);
  PetscCheck(box[1] > box[0] && box[3] > box[2], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "box needs xmin < xmax and ymin < ymax, got %g,%g,%g,%g", box[0],
             box[1], box[2], box[3]);
  PetscCheck(pack->n > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "the pack has no disks");
  for (PetscInt i = 0; i < pack->n; i++) {
    const PnDisk *d = &pack->disk[i];
    PetscCheck(d->x + d->r > box[0] && d->x - d->r < box[1] && d->y + d->r > box[2] && d->y - d->r < box[3], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
               "disk %" PetscInt_FMT " (x %g, y %g, r %g) lies entirely outside the box [%g,%g]x[%g,%g]", i + 1, d->x, d->y, d->r, box[0], box[1], box[2],
               box[3]);
    PetscCheck(d->r >= 2 * dx, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "grid spacing %g is too coarse for disk %" PetscInt_FMT " of radius %g: need at least 2 cells per radius (dx <= %g)", dx, i + 1, d->r, d->r / 2);
  }
  PetscCall(PetscNew(&s));
  s->sw_stop = -PETSC_INFINITY;
  s->p = *p;
  g    = &s->g;
  /* cells fit the inlet-outlet axis exactly; the other axis is rounded up
   * and the overhang lies in the wall */
  if (outlet == PQS_LEFT || outlet == PQS_RIGHT) {
    L     = box[1] - box[0];
    g->nx = PetscMax(1, (PetscInt)ceil(L / dx - 1e-9));
    g->dx = L / g->nx;
    g->ny = (PetscInt)ceil((box[3] - box[2]) / g->dx - 1e-9);
  } else {
    L     = box[3] - box[2];
    g->ny = PetscMax(1, (PetscInt)ceil(L / dx - 1e-9));
    g->dx = L / g->ny;
    g->nx = (PetscInt)ceil((box[1] - box[0]) / g->dx - 1e-9);
  }
  PetscCheck(g->nx >= 4 && g->ny >= 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "grid of %" PetscInt_FMT " x %" PetscInt_FMT " cells is too coarse", g->nx,
             g->ny);
  PetscCall(PetscArraycpy(g->box, box, 4));
  for (int k = 0; k < 4; k++) g->side[k] = PQS_WALL;
  g->side[inlet]  = PQS_INLET;
  g->side[outlet] = PQS_OUTLET;
  s->outlet       = outlet;
  /* A wall is solid cells inside the grid, as deep as the band reaches
   * into a grain, so that the level set meets it as it meets a grain (at
   * 0 degrees); ghost cells that mirrored phi made walls meet the NW at
   * 90 degrees, and a disk with gaps g to two walls drained at about 1/g. */
  {
    const PetscInt pad[4] = {g->side[PQS_LEFT] == PQS_WALL ? p->band + 2 : 0, g->side[PQS_RIGHT] == PQS_WALL ? p->band + 2 : 0,
                             g->side[PQS_BOTTOM] == PQS_WALL ? p->band + 2 : 0, g->side[PQS_TOP] == PQS_WALL ? p->band + 2 : 0};
    g->nx += pad[PQS_LEFT] + pad[PQS_RIGHT];
    g->ny += pad[PQS_BOTTOM] + pad[PQS_TOP];
    g->x0 = box[0] - pad[PQS_LEFT] * g->dx;
    g->y0 = box[2] - pad[PQS_BOTTOM] * g->dx;
  }
  /* the initial guess needs the distance to solids up to 1/c_min, the band
   * a few cells */
  s->cap = PetscMax(c_min > 0 ? 1.0 / c_min : 0, (p->band + 2) * g->dx) + 2 * g->dx;

  s->n = pack->n;
  PetscCall(PetscMalloc3(s->n, &s->disk, s->n, &s->disk0, s->n, &s->disk_save));
  PetscCall(PetscArraycpy(s->disk, pack->disk, s->n));
  PetscCall(PetscArraycpy(s->disk0, pack->disk, s->n));
  N = PqsSize(g);
  m = PetscMax(g->nx, g->ny);
  PetscCall(PetscMalloc6(N, &s->phi, N, &s->psi, N, &s->phi0, N, &s->rate, N, &s->edt, 3 * m + 1, &s->work));
  PetscCall(PetscMalloc2(N, &s->phi_save, N, &s->psi_save));
  PetscCall(PetscMalloc4(N, &s->window.phi, N, &s->window.stamp, N, &s->reinit.phi, N, &s->reinit.stamp));
  PetscCall(PetscArrayzero(s->window.stamp, N));
  PetscCall(PetscArrayzero(s->reinit.stamp, N));
  s->window.id = s->reinit.id = 0;
  PetscCall(PetscMalloc5(N, &s->near, N, &s->near_save, N, &s->band, N, &s->stack, m, &s->iwork));
  PetscCall(PetscMalloc2(N, &s->comp, N, &s->uf));
  PetscCall(PetscMalloc3(N, &s->seed, N, &s->candidate, N, &s->is_candidate));
  PetscCall(PetscArrayzero(s->is_candidate, N));
  PetscCall(PetscMalloc6(N, &s->in, N, &s->label, N, &s->trap_w, N, &s->trap_nw, N, &s->trap_w_save, N, &s->trap_nw_save));
  PetscCall(PetscArrayzero(s->in, N));
  PetscCall(PetscArrayzero(s->trap_w, N));
  PetscCall(PetscArrayzero(s->trap_nw, N));
  for (PetscInt k = 0; k < N; k++) {
    s->psi[k]  = -s->cap;
    s->near[k] = -5;
    s->phi[k]  = s->cap; /* all wetting: the NW enters from the inlet ghosts */
  }
  PqsMaskWindow(g, s->n, s->disk, s->cap, 0, g->nx, 0, g->ny, s->psi, s->near);
  PetscCall(ApplyMask(s));
  *out = s;
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverDestroy(PqsSolver *s)
{
  PetscFunctionBeginUser;
  if (!*s) PetscFunctionReturn(0);
  PetscCall(PetscFree3((*s)->disk, (*s)->disk0, (*s)->disk_save));
  PetscCall(PetscFree6((*s)->phi, (*s)->psi, (*s)->phi0, (*s)->rate, (*s)->edt, (*s)->work));
  PetscCall(PetscFree2((*s)->phi_save, (*s)->psi_save));
  PetscCall(PetscFree4((*s)->window.phi, (*s)->window.stamp, (*s)->reinit.phi, (*s)->reinit.stamp));
  PetscCall(PetscFree5((*s)->near, (*s)->near_save, (*s)->band, (*s)->stack, (*s)->iwork));
  PetscCall(PetscFree2((*s)->comp, (*s)->uf));
  PetscCall(PetscFree3((*s)->seed, (*s)->candidate, (*s)->is_candidate));
  PetscCall(PetscFree6((*s)->in, (*s)->label, (*s)->trap_w, (*s)->trap_nw, (*s)->trap_w_save, (*s)->trap_nw_save));
  PetscCall(PetscFree(*s));
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverGetGrid(PqsSolver s, const PqsGrid **g)
{
  PetscFunctionBeginUser;
  *g = &s->g;
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverGetFields(PqsSolver s, const double **phi, const double **psi)
{
  PetscFunctionBeginUser;
  if (phi) *phi = s->phi;
  if (psi) *psi = s->psi;
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverGetPhi(PqsSolver s, double **phi)
{
  PetscFunctionBeginUser;
  *phi = s->phi;
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverGetDisks(PqsSolver s, PetscInt *n, const PnDisk **current, const PnDisk **initial)
{
  PetscFunctionBeginUser;
  if (n) *n = s->n;
  if (current) *current = s->disk;
  if (initial) *initial = s->disk0;
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverMinGap(PqsSolver s, double *gap, PetscInt *imin, PetscInt *jmin)
{
  PetscFunctionBeginUser;
  *gap  = INFINITY;
  *imin = *jmin = -1;
  for (PetscInt i = 0; i < s->n; i++)
    for (PetscInt j = i + 1; j < s->n; j++) {
      const PnDisk *a = &s->disk[i], *b = &s->disk[j];
      const double  w = sqrt((a->x - b->x) * (a->x - b->x) + (a->y - b->y) * (a->y - b->y)) - a->r - b->r;
      if (w > 0 && w < *gap) {
        *gap  = w;
        *imin = i;
        *jmin = j;
      }
    }
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverSaturation(PqsSolver s, double *sw, PetscInt *nw_cells)
{
  PetscInt pore = 0, nw = 0;

  PetscFunctionBeginUser;
  for (PetscInt j = 0; j < s->g.ny; j++)
    for (PetscInt i = 0; i < s->g.nx; i++) {
      const PetscInt k = PqsIdx(&s->g, i, j);
      if (s->psi[k] >= 0) continue;
      pore++;
      if (s->phi[k] < 0) nw++;
    }
  *sw = pore ? 1.0 - (double)nw / pore : 0;
  if (nw_cells) *nw_cells = nw;
  PetscFunctionReturn(0);
}

/* The interior cells next to a side, as (first cell, stride, count). */
static void SideCells(const PqsGrid *g, PqsSide side, PetscInt *k0, PetscInt *st, PetscInt *cnt)
{
  const PetscInt sy = g->nx + 2 * PQS_GHOST;
  switch (side) {
  case PQS_LEFT:
    *k0 = PqsIdx(g, 0, 0), *st = sy, *cnt = g->ny;
    break;
  case PQS_RIGHT:
    *k0 = PqsIdx(g, g->nx - 1, 0), *st = sy, *cnt = g->ny;
    break;
  case PQS_BOTTOM:
    *k0 = PqsIdx(g, 0, 0), *st = 1, *cnt = g->nx;
    break;
  default:
    *k0 = PqsIdx(g, 0, g->ny - 1), *st = 1, *cnt = g->nx;
  }
}

static PqsSide FindSide(const PqsGrid *g, PqsBoundary b)
{
  for (int s = 0; s < 4; s++)
    if (g->side[s] == b) return (PqsSide)s;
  return PQS_LEFT;
}

PetscErrorCode PqsSolverPercolated(PqsSolver s, PetscBool *perc)
{
  PetscInt k0, st, cnt;

  PetscFunctionBeginUser;
  SideCells(&s->g, FindSide(&s->g, PQS_OUTLET), &k0, &st, &cnt);
  *perc = PETSC_FALSE;
  for (PetscInt c = 0; c < cnt; c++) {
    const PetscInt k = k0 + c * st;
    if (s->phi[k] < 0 && s->psi[k] < 0) *perc = PETSC_TRUE;
  }
  PetscFunctionReturn(0);
}

/* Trapping is decided on converged states only: at a fixed curvature every
 * pore the NW can reach drains, so a wetting region that the pseudo-time
 * front happens to surround before its throat is crossed must stay free
 * until the step has converged. The complementary pair (wetting 8-, NW
 * 4-connected) keeps a diagonal pair of cells from connecting both phases. */
PetscErrorCode PqsSolverUpdateTrapping(PqsSolver s)
{
  const PqsGrid *g = &s->g;
  const PetscInt N = PqsSize(g);

  PetscFunctionBeginUser;
  PetscCall(PetscArrayzero(s->in, N));
  for (PetscInt j = 0; j < g->ny; j++)
    for (PetscInt i = 0; i < g->nx; i++) {
      const PetscInt k = PqsIdx(g, i, j);
      s->in[k]         = s->phi[k] > 0 && s->psi[k] < 0;
    }
  PqsConnected(g, s->in, 8, FindSide(g, PQS_OUTLET), s->label, s->stack);
  for (PetscInt k = 0; k < N; k++) s->trap_w[k] = s->in[k] && !s->label[k];
  for (PetscInt j = 0; j < g->ny; j++)
    for (PetscInt i = 0; i < g->nx; i++) {
      const PetscInt k = PqsIdx(g, i, j);
      s->in[k]         = s->phi[k] < 0;
    }
  PqsConnected(g, s->in, 4, FindSide(g, PQS_INLET), s->label, s->stack);
  for (PetscInt k = 0; k < N; k++) s->trap_nw[k] = s->in[k] && !s->label[k];
  PetscCall(PetscArrayzero(s->in, N));
  PetscFunctionReturn(0);
}

/* Interior cell (i, j) of array index k. */
static void CellIJ(const PqsGrid *g, PetscInt k, PetscInt *i, PetscInt *j)
{
  const PetscInt sy = g->nx + 2 * PQS_GHOST;
  *i                = k % sy - PQS_GHOST;
  *j                = k / sy - PQS_GHOST;
}

/* A seed of the band: a sign change to a 4-neighbour, both outside the
 * solids. */
static PetscBool IsSeed(PqsSolver s, PetscInt k)
{
  const PetscInt  sy = s->g.nx + 2 * PQS_GHOST, off[4] = {1, -1, sy, -sy};
  const PetscBool n  = (PetscBool)(s->phi[k] < 0);
  if (s->psi[k] >= 0) return PETSC_FALSE;
  for (int o = 0; o < 4; o++)
    if (n != (s->phi[k + off[o]] < 0) && s->psi[k + off[o]] < 0) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* Interior cell m, once, into BuildBand's cells to test. */
static void AddCandidate(PqsSolver s, PetscInt m, PetscInt *nc)
{
  PetscInt i, j;
  CellIJ(&s->g, m, &i, &j);
  if (i < 0 || i >= s->g.nx || j < 0 || j >= s->g.ny || s->is_candidate[m]) return;
  s->is_candidate[m]    = 1;
  s->candidate[(*nc)++] = m;
}

static int CompareIndex(const void *a, const void *b)
{
  const PetscInt x = *(const PetscInt *)a, y = *(const PetscInt *)b;
  return (x > y) - (x < y);
}

/* Cells that evolve: within band cells of a seed (the free interface),
 * not trapped, not deep inside a solid. Where the NW lies on a grain the
 * mask holds it (phi = psi, and the grain's own curvature keeps the NW
 * there), so that boundary is left out: after a flood it is most of the
 * pore surface, and banding it made the band most of the domain. The band
 * is found by distance in cells, not by |phi|, because away from the
 * interface phi need not be a distance (the guess only lowers it).
 *
 * A build that is not full (within one relaxation, after Reinitialise's
 * full one) tests for seeds only the last seeds, the band and its
 * 4-neighbours, and the cells along the inlet and outlet, instead of the
 * whole grid, which took a quarter of a Figure 8 run. That finds every
 * seed as long as, within a relaxation, phi changes only at band cells
 * (psi, the traps and label do not change at all; the mask's max keeps
 * the sign where psi < 0), and the cells along the inlet and outlet cover
 * their ghosts, which may have been filled only after the full build (the
 * walls lie inside the grid, their ghosts beyond the band's reach). Seeds
 * in index order, so the band is the one a full scan makes. */
static PetscErrorCode BuildBand(PqsSolver s, PetscBool full)
{
  const PqsGrid *g = &s->g;
  const PetscInt sy = g->nx + 2 * PQS_GHOST, w = s->p.band, off[5] = {0, 1, -1, sy, -sy};

  PetscFunctionBeginUser;
  if (full) {
    for (PetscInt k = 0; k < PqsSize(g); k++) s->label[k] = 0;
    s->nseed = 0;
    for (PetscInt j = 0; j < g->ny; j++)
      for (PetscInt i = 0; i < g->nx; i++)
        if (IsSeed(s, PqsIdx(g, i, j))) s->seed[s->nseed++] = PqsIdx(g, i, j);
  } else {
    PetscInt nc = 0;
    for (PetscInt q = 0; q < s->nseed; q++) AddCandidate(s, s->seed[q], &nc);
    for (PetscInt side = 0; side < 4; side++) {
      PetscInt k0, st, cnt;
      if (g->side[side] == PQS_WALL) continue;
      SideCells(g, (PqsSide)side, &k0, &st, &cnt);
      for (PetscInt c = 0; c < cnt; c++) AddCandidate(s, k0 + c * st, &nc);
    }
    for (PetscInt q = 0; q < s->nband; q++) {
      s->label[s->band[q]] = 0;
      for (int o = 0; o < 5; o++) AddCandidate(s, s->band[q] + off[o], &nc);
    }
    s->nseed = 0;
    for (PetscInt c = 0; c < nc; c++) {
      s->is_candidate[s->candidate[c]] = 0;
      if (IsSeed(s, s->candidate[c])) s->seed[s->nseed++] = s->candidate[c];
    }
    qsort(s->seed, (size_t)s->nseed, sizeof(*s->seed), CompareIndex);
  }
  s->nband = 0;
  for (PetscInt q = 0; q < s->nseed; q++) {
    PetscInt i, j;
    CellIJ(g, s->seed[q], &i, &j);
    for (PetscInt jj = PetscMax(0, j - w); jj <= PetscMin(g->ny - 1, j + w); jj++)
      for (PetscInt ii = PetscMax(0, i - w); ii <= PetscMin(g->nx - 1, i + w); ii++) {
        const PetscInt m = PqsIdx(g, ii, jj);
        if (s->label[m] || s->trap_w[m] || s->trap_nw[m] || s->psi[m] > w * g->dx) continue;
        s->label[m]          = 1;
        s->band[s->nband++] = m;
      }
  }
  PetscFunctionReturn(0);
}

/* A cell may change phase only from a free neighbour of the new phase, so
 * trapped regions neither grow nor shrink. */
static PetscBool MayFlip(PqsSolver s, PetscInt k, double newval)
{
  const PetscInt sy = s->g.nx + 2 * PQS_GHOST, off[4] = {1, -1, sy, -sy};
  const double   old = s->phi[k];

  if ((old < 0) == (newval < 0)) return PETSC_TRUE;
  for (int o = 0; o < 4; o++) {
    const PetscInt m = k + off[o];
    if (newval < 0 && s->phi[m] < 0 && !s->trap_nw[m]) return PETSC_TRUE;
    if (newval >= 0 && s->phi[m] >= 0 && !s->trap_w[m] && s->psi[m] < 0) return PETSC_TRUE;
  }
  return PETSC_FALSE;
}

static PetscBool Trapped(PqsSolver s, PetscInt k)
{
  return (PetscBool)(s->trap_w[k] || s->trap_nw[k]);
}

static PetscBool Counts(PqsSolver s, PetscInt i, PetscInt j)
{
  const PqsGrid *g = &s->g;
  if (i < 0) return (PetscBool)(g->side[PQS_LEFT] != PQS_OUTLET);
  if (i >= g->nx) return (PetscBool)(g->side[PQS_RIGHT] != PQS_OUTLET);
  if (j < 0) return (PetscBool)(g->side[PQS_BOTTOM] != PQS_OUTLET);
  if (j >= g->ny) return (PetscBool)(g->side[PQS_TOP] != PQS_OUTLET);
  return PETSC_TRUE;
}

/* A cell of the free interface: a sign change to a 4-neighbour, more than
 * 1.5 cells from every solid. Closer in, cells switch between held by the
 * mask and free in a bounded cycle of a fraction of a cell; their drift
 * shows in the saturation test instead. */
static PetscBool Free(PqsSolver s, PetscInt k)
{
  const PetscInt sy = s->g.nx + 2 * PQS_GHOST;
  const double  *p  = s->phi + k;
  const PetscBool n = (PetscBool)(p[0] < 0);
  PetscInt        i, j;
  if (!(s->psi[k] < -1.5 * s->g.dx)) return PETSC_FALSE;
  CellIJ(&s->g, k, &i, &j);
  {
    const double from_side[4] = {i + 0.5, s->g.nx - i - 0.5, j + 0.5, s->g.ny - j - 0.5};
    if (from_side[s->outlet] < s->outlet_skip) return PETSC_FALSE;
  }
  /* sign changes against the outlet's ghost cells do not count (after
   * percolation the NW leaves the box there and no meniscus stands), nor
   * against trapped cells (that interface is held by the trapping) */
  return (PetscBool)((Counts(s, i + 1, j) && n != (p[1] < 0) && !Trapped(s, k + 1)) || (Counts(s, i - 1, j) && n != (p[-1] < 0) && !Trapped(s, k - 1)) ||
                     (Counts(s, i, j + 1) && n != (p[sy] < 0) && !Trapped(s, k + sy)) || (Counts(s, i, j - 1) && n != (p[-sy] < 0) && !Trapped(s, k - sy)));
}

static void MarkTake(PqsSolver s, PhiMark *m, PetscInt it)
{
  m->id++;
  m->it = it;
  for (PetscInt q = 0; q < s->nband; q++) {
    const PetscInt k = s->band[q];
    m->phi[k]        = (float)s->phi[k];
    m->stamp[k]      = m->id;
  }
}

/* How far cell k's phi, now v, has moved since the mark; a cell that was
 * not in the band then is far from where the interface was: infinite. */
static double MarkMove(const PhiMark *m, PetscInt k, double v)
{
  return m->stamp[k] == m->id ? fabs(v - m->phi[k]) : INFINITY;
}

/* Reinitialises phi at pseudo-time step `step` of a relaxation; the motion
 * since and the steadiness window are measured from here. */
static PetscErrorCode Reinitialise(PqsSolver s, PetscInt step)
{
  const PetscInt iters = 2 * s->p.band + 2;

  PetscFunctionBeginUser;
  /* the band's seeds include sign changes against the inlet's ghosts */
  PqsFillGhosts(&s->g, s->phi);
  PetscCall(BuildBand(s, PETSC_TRUE));
  PetscCall(PetscArraycpy(s->phi0, s->phi, PqsSize(&s->g)));
  for (PetscInt it = 0; it < iters; it++) {
    PqsFillGhosts(&s->g, s->phi);
    PqsReinitStep(&s->g, s->phi0, s->phi, s->nband, s->band, s->rate);
    for (PetscInt c = 0; c < s->nband; c++) {
      const PetscInt k = s->band[c];
      /* the subcell fix keeps the interface; this keeps every sign too */
      const double v = s->rate[k];
      s->phi[k]      = (v < 0) == (s->phi0[k] < 0) ? v : s->phi0[k];
    }
  }
  PetscCall(ApplyMask(s));
  /* the relaxation uses phi0 as its stage buffer: it must match phi */
  PetscCall(PetscArraycpy(s->phi0, s->phi, PqsSize(&s->g)));
  MarkTake(s, &s->reinit, step);
  MarkTake(s, &s->window, step);
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverRelax(PqsSolver s, double c, PqsStepInfo *info)
{
  const double b = 1.0, a = c * b, dx = s->g.dx;
  const double dt = s->p.cfl * PetscMin(dx * dx / (4 * b), a > 0 ? 0.5 * dx / a : INFINITY);
  double       sw_last, res = INFINITY;
  PetscInt     it, calm = 0;
  PetscBool    may_stop;

  PetscFunctionBeginUser;
  /* a meniscus from a wall to the outlet face ends on the reservoir, whose
   * ghosts reset it every step: within its radius of the face the
   * saturation test judges alone */
  s->outlet_skip = 1.0 / (c * dx) + 1.5;
  PetscCall(Reinitialise(s, 0));
  PetscCall(PqsSolverSaturation(s, &sw_last, NULL));
  info->converged = info->stopped = PETSC_FALSE;
  may_stop        = sw_last >= s->sw_stop ? PETSC_TRUE : PETSC_FALSE;
  for (it = 1; it <= s->p.max_it; it++) {
    const PetscBool check = (PetscBool)(it % s->p.check_every == 0);
    double          moved = 0, windowed = 0; /* largest free moves since the reinitialisation, the window's start */
    /* TVD Runge-Kutta 2 (Heun), masked after each stage: forward Euler
     * with second-order ENO is unstable as the grid is refined */
    PqsFillGhosts(&s->g, s->phi);
    PqsRate(&s->g, a, b, s->phi, s->nband, s->band, s->rate);
    for (PetscInt q = 0; q < s->nband; q++) {
      const PetscInt k = s->band[q];
      s->phi0[k]       = PetscMax(s->phi[k] + dt * s->rate[q], s->psi[k]);
    }
    PqsFillGhosts(&s->g, s->phi0);
    PqsRate(&s->g, a, b, s->phi0, s->nband, s->band, s->rate);
    for (PetscInt q = 0; q < s->nband; q++) {
      const PetscInt k = s->band[q];
      double         v = PetscMax(0.5 * (s->phi[k] + PetscMax(s->phi0[k] + dt * s->rate[q], s->psi[k])), s->psi[k]);
      if (!MayFlip(s, k, v)) v = s->phi[k];
      if (Free(s, k)) {
        moved = PetscMax(moved, MarkMove(&s->reinit, k, v));
        if (check) windowed = PetscMax(windowed, MarkMove(&s->window, k, v));
      }
      s->rate[q] = v;
    }
    for (PetscInt q = 0; q < s->nband; q++) s->phi[s->band[q]] = s->phi0[s->band[q]] = s->rate[q];
    if (check) {
      const PetscInt  span   = it - s->window.it;
      const PetscBool judged = (PetscBool)(span >= s->p.check_every);
      double          sw;
      PetscCall(PqsSolverSaturation(s, &sw, NULL));
      /* the largest move of the free interface over a window of at least
       * check_every steps, over the move at speed a: beside a solid, where
       * the meniscus of a large curvature lies within two cells of the
       * grains, the masked stencil can settle into a cycle of a few steps
       * that moves phi back and forth by ~4e-4 cell, never to a fixed
       * point, and the window divides its amplitude by its length. A
       * window cut short by a reinitialisation would divide it by less,
       * so it is not judged. */
      res = !judged ? INFINITY : windowed > 0 ? windowed / ((double)span * dt * a) : 0;
      if (judged) MarkTake(s, &s->window, it);
      /* converged: the interface is still (residual) and the drained area
       * has stopped changing, twice in a row so that a creeping meniscus
       * passing a Haines point is not taken for a steady one */
      if (res < s->p.tol && fabs(sw - sw_last) < s->p.sw_tol) calm++;
      else calm = 0;
      sw_last = sw;
      if (calm >= 2) {
        info->converged = PETSC_TRUE;
        break;
      }
      if (may_stop && sw < s->sw_stop) {
        info->stopped = PETSC_TRUE;
        break;
      }
    }
    /* reinitialising perturbs a converged state (the curvature is taken
     * from neighbours it changes), so do it only when the free interface
     * has moved far enough to leave the band's accurate part: its
     * displacement, not a sum of per-step moves, in which the decay of a
     * reinitialisation's perturbation and any cycle count as motion
     * (pqs/README.md, "Reinitialisation") */
    if (moved > s->p.reinit_shift * dx) PetscCall(Reinitialise(s, it));
    else if (it % 5 == 0) PetscCall(BuildBand(s, PETSC_FALSE));
  }
  info->iterations += PetscMin(it, s->p.max_it);
  info->residual = res;
  PetscFunctionReturn(0);
}

/* Distance from (x,y) to the nearest solid (disks and wall sides). */
static double SolidDistance(PqsSolver s, double x, double y)
{
  double d = INFINITY;
  if (s->g.side[PQS_LEFT] == PQS_WALL) d = PetscMin(d, x - s->g.box[0]);
  if (s->g.side[PQS_RIGHT] == PQS_WALL) d = PetscMin(d, s->g.box[1] - x);
  if (s->g.side[PQS_BOTTOM] == PQS_WALL) d = PetscMin(d, y - s->g.box[2]);
  if (s->g.side[PQS_TOP] == PQS_WALL) d = PetscMin(d, s->g.box[3] - y);
  for (PetscInt i = 0; i < s->n; i++) d = PetscMin(d, sqrt((x - s->disk[i].x) * (x - s->disk[i].x) + (y - s->disk[i].y) * (y - s->disk[i].y)) - s->disk[i].r);
  return d;
}

static PetscInt Root(PetscInt *uf, PetscInt a)
{
  while (uf[a] != a) a = uf[a] = uf[uf[a]];
  return a;
}

typedef struct {
  double   *xy;  /* bridge points, x y pairs */
  PetscInt *own; /* a component the bridge touches, per point */
  PetscInt  n, cap;
} Bridges;

/* A throat of surface gap w with 2R <= w: the set of ball centres contains
 * the whole line through the throat's saddle point (x,y) along (tx,ty)
 * (clearance >= w/2 >= R along it), and across the throat the centres
 * form an interval around that line, so every component with a cell on
 * the line is joined through it, even where the neck is thinner than a
 * cell. Near the saddle the grid's centres there can be islands (a throat
 * turned against the grid cuts the thin neck into cells that touch only
 * diagonally), so the walk joins every component it meets and goes on
 * until the line's clearance exceeds R by two cells, where the centres
 * form a band wide enough to be joined cell to cell (along a wall the
 * clearance stays w/2, and the walk runs to its reach); it stops at
 * trapped cells, which hold no centres. The points whose cell holds no
 * centre are kept, so that the neck itself is drained too. */
static PetscErrorCode Bridge(PqsSolver s, double R, double x, double y, double tx, double ty, double reach, Bridges *br)
{
  const PqsGrid *g = &s->g;
  const double   h = 0.25 * g->dx;
  PetscInt       first = br->n, hit = -1;

  PetscFunctionBeginUser;
  for (int dir = -1; dir <= 1; dir += 2)
    for (double q = 0; q <= reach; q += h) {
      const double   px = x + dir * q * tx, py = y + dir * q * ty;
      const PetscInt i = (PetscInt)floor((px - g->x0) / g->dx), j = (PetscInt)floor((py - g->y0) / g->dx);
      PetscInt       k;
      double         clear;
      if (i < 0 || j < 0 || i >= g->nx || j >= g->ny) break;
      k = PqsIdx(g, i, j);
      if (s->trap_w[k] || s->trap_nw[k]) break;
      clear = SolidDistance(s, px, py);
      if (clear < R) break;
      if (s->comp[k] >= 0) {
        if (hit >= 0) s->uf[Root(s->uf, s->comp[k])] = Root(s->uf, hit);
        hit = s->comp[k];
        if (clear > R + 2 * g->dx) break;
        continue;
      }
      if (br->n == br->cap) {
        br->cap = 2 * br->cap + 64;
        PetscCall(PetscRealloc(2 * br->cap * sizeof(double), &br->xy));
        PetscCall(PetscRealloc(br->cap * sizeof(PetscInt), &br->own));
      }
      br->xy[2 * br->n]     = px;
      br->xy[2 * br->n + 1] = py;
      br->own[br->n++]      = -1;
    }
  for (PetscInt q = first; q < br->n; q++) br->own[q] = hit;
  PetscFunctionReturn(0);
}

/* Initial guess: the union of balls of radius 1/c whose centres are
 * reachable from the inlet with clearance 1/c from every solid, merged
 * with the previous state. For a perfectly wetting medium this is the
 * drained region at curvature c (Hilpert & Miller 2001), computed here in
 * continuous geometry at throats; the level set then relaxes it to the
 * steady state of the prescribed-curvature problem. */
static PetscErrorCode Guess(PqsSolver s, double c)
{
  const PqsGrid *g = &s->g;
  const double   R = 1.0 / c, dx = g->dx;
  PetscInt       ncomp, nreach = 0;
  Bridges        br = {NULL, NULL, 0, 0};
  char          *reach;

  PetscFunctionBeginUser;
  if (!(c > 0) || R > s->cap - 2 * dx) PetscFunctionReturn(0);
  for (PetscInt j = 0; j < g->ny; j++)
    for (PetscInt i = 0; i < g->nx; i++) {
      const PetscInt k = PqsIdx(g, i, j);
      s->in[k]         = !s->trap_w[k] && !s->trap_nw[k];
    }
  ncomp = PqsCentreComponents(g, s->disk, s->psi, s->near, s->in, R, s->comp, s->stack);
  for (PetscInt k = 0; k < PqsSize(g); k++) s->in[k] = 0;
  if (!ncomp) PetscFunctionReturn(0);
  for (PetscInt q = 0; q < ncomp; q++) s->uf[q] = q;
  /* bridge only throats whose neck (width 2 (w/2 - R) along the throat
   * line) may hold no cell centre; wider ones are joined cell to cell */
  for (PetscInt i = 0; i < s->n; i++) {
    const PnDisk *a = &s->disk[i];
    for (PetscInt j = i + 1; j < s->n; j++) {
      const PnDisk *b = &s->disk[j];
      const double  dist = sqrt((b->x - a->x) * (b->x - a->x) + (b->y - a->y) * (b->y - a->y)), w = dist - a->r - b->r;
      double        ux, uy;
      if (w < 2 * R || w > 2 * R + 4 * dx) continue;
      ux = (b->x - a->x) / dist;
      uy = (b->y - a->y) / dist;
      PetscCall(Bridge(s, R, a->x + (a->r + 0.5 * w) * ux, a->y + (a->r + 0.5 * w) * uy, -uy, ux, a->r + b->r + 2 * s->cap, &br));
    }
    for (int side = 0; side < 4; side++) {
      const double nx[4] = {-1, 1, 0, 0}, ny[4] = {0, 0, -1, 1};
      const double w = (side == PQS_LEFT ? a->x - g->box[0] : side == PQS_RIGHT ? g->box[1] - a->x : side == PQS_BOTTOM ? a->y - g->box[2] : g->box[3] - a->y) - a->r;
      if (g->side[side] != PQS_WALL || w < 2 * R || w > 2 * R + 4 * dx) continue;
      PetscCall(Bridge(s, R, a->x + (a->r + 0.5 * w) * nx[side], a->y + (a->r + 0.5 * w) * ny[side], -ny[side], nx[side], 2 * a->r + 2 * s->cap, &br));
    }
  }
  PetscCall(PetscCalloc1(ncomp, &reach));
  {
    PetscInt k0, st, cnt;
    SideCells(g, FindSide(g, PQS_INLET), &k0, &st, &cnt);
    for (PetscInt q = 0; q < cnt; q++)
      if (s->comp[k0 + q * st] >= 0) reach[Root(s->uf, s->comp[k0 + q * st])] = 1;
  }
  for (PetscInt k = 0; k < PqsSize(g); k++) {
    const PetscBool in = (PetscBool)(s->comp[k] >= 0 && reach[Root(s->uf, s->comp[k])]);
    s->edt[k]          = in ? 0 : PQS_FAR;
    nreach += in;
  }
  if (nreach) {
    PqsDistanceTransform(g, s->edt, s->work, s->iwork);
    for (PetscInt j = 0; j < g->ny; j++)
      for (PetscInt i = 0; i < g->nx; i++) {
        const PetscInt k = PqsIdx(g, i, j);
        if (s->trap_w[k] || s->trap_nw[k]) continue;
        s->phi[k] = PetscMin(s->phi[k], dx * sqrt(s->edt[k]) - R);
      }
    for (PetscInt q = 0; q < br.n; q++) {
      const double   px = br.xy[2 * q], py = br.xy[2 * q + 1], reachR = R + s->p.band * dx;
      const PetscInt i0 = (PetscInt)floor((px - reachR - g->x0) / dx), i1 = (PetscInt)ceil((px + reachR - g->x0) / dx);
      const PetscInt j0 = (PetscInt)floor((py - reachR - g->y0) / dx), j1 = (PetscInt)ceil((py + reachR - g->y0) / dx);
      if (br.own[q] < 0 || !reach[Root(s->uf, br.own[q])]) continue;
      for (PetscInt j = PetscMax(j0, 0); j < PetscMin(j1, g->ny); j++)
        for (PetscInt i = PetscMax(i0, 0); i < PetscMin(i1, g->nx); i++) {
          const PetscInt k = PqsIdx(g, i, j);
          const double   x = g->x0 + (i + 0.5) * dx, y = g->y0 + (j + 0.5) * dx;
          if (s->trap_w[k] || s->trap_nw[k]) continue;
          s->phi[k] = PetscMin(s->phi[k], sqrt((x - px) * (x - px) + (y - py) * (y - py)) - R);
        }
    }
    PetscCall(ApplyMask(s));
  }
  PetscCall(PetscFree(reach));
  PetscCall(PetscFree(br.xy));
  PetscCall(PetscFree(br.own));
  PetscFunctionReturn(0);
}

/* Recompute psi around a moved disk (old and new place) and re-mask. */
static PetscErrorCode UpdateMaskAround(PqsSolver s, const PnDisk *old, const PnDisk *now)
{
  const PqsGrid *g = &s->g;
  const double   reach = s->cap + old->r + g->dx;
  const double   xlo = PetscMin(old->x, now->x) - reach, xhi = PetscMax(old->x, now->x) + reach;
  const double   ylo = PetscMin(old->y, now->y) - reach, yhi = PetscMax(old->y, now->y) + reach;
  const PetscInt i0 = (PetscInt)floor((xlo - g->x0) / g->dx), i1 = (PetscInt)ceil((xhi - g->x0) / g->dx) + 1;
  const PetscInt j0 = (PetscInt)floor((ylo - g->y0) / g->dx), j1 = (PetscInt)ceil((yhi - g->y0) / g->dx) + 1;

  PetscFunctionBeginUser;
  PqsMaskWindow(g, s->n, s->disk, s->cap, i0, i1, j0, j1, s->psi, s->near);
  for (PetscInt j = PetscMax(j0, 0); j < PetscMin(j1, g->ny); j++)
    for (PetscInt i = PetscMax(i0, 0); i < PetscMin(i1, g->nx); i++) {
      const PetscInt k = PqsIdx(g, i, j);
      /* cells a grain has left are wetting fluid that it dragged along */
      if (s->phi[k] > 0 && s->psi[k] < 0) s->trap_nw[k] = 0;
      s->phi[k] = PetscMax(s->phi[k], s->psi[k]);
      if (s->psi[k] >= 0) s->trap_w[k] = s->trap_nw[k] = 0;
    }
  PetscFunctionReturn(0);
}

/* The seed's kinematic rule, all forces from the same converged state. */
static PetscErrorCode MoveGrains(PqsSolver s, PetscInt *moved)
{
  const PqsGrid *g = &s->g;

  PetscFunctionBeginUser;
  *moved = 0;
  PqsFillGhosts(g, s->phi);
  /* rate[] is free between relaxations: use it for the displacements */
  for (PetscInt i = 0; i < s->n; i++) {
    const PetscInt ns = PetscMax(64, (PetscInt)ceil(4 * M_PI * s->disk[i].r / g->dx));
    double         frac, f[2];
    PqsGasContact(g, s->phi, s->psi, &s->disk[i], ns, &frac, f);
    s->rate[2 * i]     = 4 * frac * (1 - frac) * s->p.ckin * f[0];
    s->rate[2 * i + 1] = 4 * frac * (1 - frac) * s->p.ckin * f[1];
  }
  for (PetscInt i = 0; i < s->n; i++) {
    const PnDisk old = s->disk[i];
    const double sv[2] = {s->rate[2 * i], s->rate[2 * i + 1]};
    if (PqsTryMove(s->n, s->disk, i, sv, s->p.overlap, g->box)) {
      (*moved)++;
      PetscCall(UpdateMaskAround(s, &old, &s->disk[i]));
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverStep(PqsSolver s, double c, PetscBool use_guess, PqsStepInfo *info)
{
  PetscLogDouble t0, t1;

  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  PetscCall(PetscMemzero(info, sizeof(*info)));
  info->curvature = c;
  PetscCall(PqsSolverUpdateTrapping(s));
  if (use_guess) PetscCall(Guess(s, c));
  PetscCall(PqsSolverRelax(s, c, info));
  if (s->p.ckin > 0 && !info->stopped) {
    PetscCall(MoveGrains(s, &info->moved));
    if (info->moved) {
      PqsStepInfo again;
      PetscCall(PetscMemzero(&again, sizeof(again)));
      if (use_guess) PetscCall(Guess(s, c));
      PetscCall(PqsSolverRelax(s, c, &again));
      info->iterations += again.iterations;
      info->residual  = again.residual;
      info->converged = (PetscBool)(info->converged && again.converged);
      info->stopped   = again.stopped;
    }
  }
  PetscCall(PqsSolverSaturation(s, &info->sw, NULL));
  PetscCall(PqsSolverPercolated(s, &info->percolated));
  PetscCall(PetscTime(&t1));
  info->seconds = t1 - t0;
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverSetStop(PqsSolver s, double sw_stop)
{
  PetscFunctionBeginUser;
  s->sw_stop = sw_stop;
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverPredict(PqsSolver s, double c, double *sw, PetscBool *percolated)
{
  const PetscInt N = PqsSize(&s->g);

  PetscFunctionBeginUser;
  /* phi0 is only a stage buffer inside a relaxation, free here */
  PetscCall(PetscArraycpy(s->phi0, s->phi, N));
  PetscCall(PqsSolverUpdateTrapping(s));
  PetscCall(Guess(s, c));
  PetscCall(PqsSolverSaturation(s, sw, NULL));
  PetscCall(PqsSolverPercolated(s, percolated));
  PetscCall(PetscArraycpy(s->phi, s->phi0, N));
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverSave(PqsSolver s)
{
  const PetscInt N = PqsSize(&s->g);

  PetscFunctionBeginUser;
  PetscCall(PetscArraycpy(s->phi_save, s->phi, N));
  PetscCall(PetscArraycpy(s->psi_save, s->psi, N));
  PetscCall(PetscArraycpy(s->near_save, s->near, N));
  PetscCall(PetscArraycpy(s->trap_w_save, s->trap_w, N));
  PetscCall(PetscArraycpy(s->trap_nw_save, s->trap_nw, N));
  PetscCall(PetscArraycpy(s->disk_save, s->disk, s->n));
  PetscFunctionReturn(0);
}

PetscErrorCode PqsSolverRestore(PqsSolver s)
{
  const PetscInt N = PqsSize(&s->g);

  PetscFunctionBeginUser;
  PetscCall(PetscArraycpy(s->phi, s->phi_save, N));
  PetscCall(PetscArraycpy(s->psi, s->psi_save, N));
  PetscCall(PetscArraycpy(s->near, s->near_save, N));
  PetscCall(PetscArraycpy(s->trap_w, s->trap_w_save, N));
  PetscCall(PetscArraycpy(s->trap_nw, s->trap_nw_save, N));
  PetscCall(PetscArraycpy(s->disk, s->disk_save, s->n));
  PetscFunctionReturn(0);
}
