/* The undrained split of the coupling (after Kim, Tchelepi and Juanes
 * 2011): between two flow solves the grains move under the pressures their
 * own motion gives the brine, and the solve at the end of the interval then
 * drains what the motion compressed, from the pressures of the last solve.
 * Handing the grains the last solve's pressures for a whole interval
 * instead is conditionally stable: stiff brine pushes a grain through a
 * wall once the interval exceeds the undrained response.
 *
 * The swept volume change is taken to first order in the displacements,
 * with the exact gradient of each cell's swept area (cell polygon minus
 * the grains' sectors) with respect to its grain centres, cached per
 * update, with the grains' segments past an opposite edge (geometry.c).
 * Hull pores' outer regions (-porenet_outer_regions) are not in the
 * gradient. */
#include "porenet_impl.h"

/* d(swept area of each cell) / d(centre of each of its grains), 2 per corner. */
static PetscErrorCode swept_gradient(PnNetwork net)
{
  PetscFunctionBeginUser;
  if (!net->corner_dswept) PetscCall(PetscMalloc1(2 * net->ncorner + 1, &net->corner_dswept));
  PetscCall(PetscArrayzero(net->corner_dswept, 2 * net->ncorner));
  for (PetscInt p = 0; p < net->npore; p++) {
    const PetscInt s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
    double        *G = &net->corner_dswept[2 * s];
    for (PetscInt k = 0; k < m; k++) {
      const PetscInt next = PnCornerNext(k, m), prev = PnCornerPrev(k, m);
      const PnDisk  *c = &net->grain[net->cell_grain[s + k]], *cn = &net->grain[net->cell_grain[s + next]], *cp = &net->grain[net->cell_grain[s + prev]];
      const double   nx = cn->x - c->x, ny = cn->y - c->y, px = cp->x - c->x, py = cp->y - c->y;
      const double   nn = nx * nx + ny * ny, pp = px * px + py * py, sector = 0.5 * c->r * c->r;
      /* the corner angle runs ccw from the edge to next to the edge to prev */
      const double dtn[2] = {ny / nn, -nx / nn}, dtp[2] = {-py / pp, px / pp};
      /* polygon area (shoelace, ccw) */
      G[2 * k] += 0.5 * (cn->y - cp->y);
      G[2 * k + 1] += 0.5 * (cp->x - cn->x);
      /* less the sector r^2 theta / 2 */
      G[2 * k] += sector * (dtn[0] + dtp[0]);
      G[2 * k + 1] += sector * (dtn[1] + dtp[1]);
      G[2 * next] -= sector * dtn[0];
      G[2 * next + 1] -= sector * dtn[1];
      G[2 * prev] -= sector * dtp[0];
      G[2 * prev + 1] -= sector * dtp[1];
    }
  }
  /* plus the corner grains' parts past an opposite edge */
  for (PetscInt i = 0; i < net->nleak; i++) {
    const PnLeak  *l = &net->leak[i];
    const PetscInt s = net->cell_ptr[l->pore];
    for (PetscInt j = 0; j < 3; j++) {
      double *G = &net->corner_dswept[2 * (s + (l->corner - s + j) % 3)];
      G[0] += l->grad[2 * j];
      G[1] += l->grad[2 * j + 1];
    }
  }
  net->dswept_valid = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetSweptGradient(PnNetwork net, const double **dswept)
{
  PetscFunctionBeginUser;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() first");
  if (!net->dswept_valid) PetscCall(swept_gradient(net));
  *dswept = net->corner_dswept;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetLinearSweptChange(PnNetwork net, const PnDisk *disks, double *dV)
{
  const double *G;

  PetscFunctionBeginUser;
  PetscCall(PnNetworkGetSweptGradient(net, &G));
  for (PetscInt i = 0; i < net->npore; i++) {
    double d = 0;
    for (PetscInt k = net->cell_ptr[i]; k < net->cell_ptr[i + 1]; k++) {
      const PnDisk *now = &disks[net->cell_grain[k]], *then = &net->grain[net->cell_grain[k]];
      d += G[2 * k] * (now->x - then->x) + G[2 * k + 1] * (now->y - then->y);
    }
    dV[i] = d * net->h;
  }
  /* the parts past an edge, taken from the pores across (corner_leak) */
  for (PetscInt i = 0; i < net->nleak; i++) {
    const PnLeak  *l = &net->leak[i];
    const PetscInt s = net->cell_ptr[l->pore], to = PnLeakRecipient(net, l);
    double         d = 0;
    if (to < 0) continue;
    for (PetscInt j = 0; j < 3; j++) {
      const PetscInt g = net->cell_grain[s + (l->corner - s + j) % 3];
      d += l->grad[2 * j] * (disks[g].x - net->grain[g].x) + l->grad[2 * j + 1] * (disks[g].y - net->grain[g].y);
    }
    dV[to] -= d * net->h;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkAllocSplit(PnNetwork net)
{
  PetscFunctionBeginUser;
  if (!net->split_p) PetscCall(PetscMalloc3(net->npore + 1, &net->split_p, net->npore + 1, &net->split_dV, 3 * (net->npore + 1), &net->split_work));
  PetscFunctionReturn(0);
}

/* One DEM step of dt between solves, the disks now at `disks`: each brine
 * pore takes up the change of its swept volume since the last step and
 * relaxes toward its neighbours by point-implicit Gauss-Seidel sweeps of
 * the backward-Euler step from the previous step's pressures,
 *   (S/dt + sum g) p = S/dt p_old - dV/dt + sum g p_j,  S = V / K_f.
 * The weights are positive, so no pressure leaves the range of its
 * neighbours' and its own plus what its compression adds: stable at any dt.
 * A large pore answers its compression as the undrained brine would (a
 * spring of K_f); a pore too small to hold brine passes its neighbours'
 * pressure plus a dashpot dV / (g dt), as an implicit solve every step
 * would: the split stays stable on packs with nearly closed pores. */
PetscErrorCode PnNetworkStepUndrained(PnNetwork net, const PnDisk *disks, double dt, const double **p)
{
  double *self, *self_den, *dV;

  PetscFunctionBeginUser;
  PetscCheck(net->Kf > 0 && PetscIsNormalReal(net->Kf) && dt > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "the undrained split needs compressible brine (a finite -porenet_bulk_modulus) and a positive step");
  PetscCall(PnNetworkAllocSplit(net));
  if (!net->split_valid) { /* the first step after a solve; phases change only at solves */
    for (PetscInt i = 0; i < net->npore; i++)
      PetscCheck(net->phase[i] != PN_FILLING, PETSC_COMM_SELF, PETSC_ERR_SUP, "the undrained split is for brine and gas pores; a filling pore's brine leaves through the transient solves");
    PetscCall(PetscArraycpy(net->split_p, net->pressure, net->npore));
    PetscCall(PetscArrayzero(net->split_dV, net->npore));
    /* a dry pocket holds no brine to compress: it keeps its pressure, as in
     * a transient solve (PnNetworkFindDryPockets) */
    net->split_pockets = net->have_volume_prev ? PnNetworkFindDryPockets(net, net->sealed) : 0;
    net->split_outflow = 0;
    net->split_valid   = PETSC_TRUE;
  }
  self     = net->split_work;
  self_den = self + net->npore;
  dV       = self_den + net->npore;
  PetscCall(PnNetworkGetLinearSweptChange(net, disks, dV));
  for (PetscInt i = 0; i < net->npore; i++) {
    const double S = net->pore_volume[i] / (net->Kf * dt);
    self[i]          = S * net->split_p[i] - (dV[i] - net->split_dV[i]) / dt;
    self_den[i]      = S;
    net->split_dV[i] = dV[i];
  }
  /* Point-implicit symmetric Gauss-Seidel sweeps of the step's
   * backward-Euler system (its own terms self, self_den; every neighbour
   * at its latest value; the sweeps alternate direction). The fluxes of
   * the last sweep are not antisymmetric: where a neighbour j is updated
   * after pore i, a step makes dt g (p_j,before - p_j,after) of brine in i.
   * With one sweep that telescopes over the steps to one step's flux of
   * the whole pressure change; more sweeps shrink it. One sweep moves
   * pressure only so far per step and lags where pores drain in less than
   * a step (measured with Jacobi sweeps: inflow error 0.54 at one sweep,
   * 0.37 at 3, 0.30 at 30, 0.29 coupled every 10 steps without the split). */
  for (PetscInt sweep = 0; sweep < net->split_sweeps; sweep++)
    for (PetscInt k = 0; k < net->npore; k++) {
      const PetscInt i = sweep % 2 ? net->npore - 1 - k : k;
      double         n = self[i], d = self_den[i];
      if (net->phase[i] != PN_BRINE || (net->split_pockets && net->sealed[i])) continue;
      for (PetscInt c = net->cell_ptr[i]; c < net->cell_ptr[i + 1]; c++) {
        const PetscInt  t  = net->corner_throat_next[c];
        const PnThroat *th = &net->throat[t];
        const double    g  = PnFlowConductance(net, t);
        if (g == 0) continue;
        if (th->q >= 0) n += g * net->split_p[th->p == i ? th->q : th->p];
        else if (net->bc_type[-1 - th->q] == PN_BC_PRESSURE) n += g * net->bc_pressure[-1 - th->q];
        else continue;
        d += g;
      }
      net->split_p[i] = n / d;
    }
  {
    double q[PN_NSIDES];
    PnNetworkBoundaryInflows(net, net->split_p, q);
    for (int s = 0; s < PN_NSIDES; s++) net->split_outflow -= q[s] * dt;
  }
  *p = net->split_p;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkCommitUndrained(PnNetwork net)
{
  PetscFunctionBeginUser;
  if (!net->split_valid) PetscFunctionReturn(0);
  for (PetscInt i = 0; i < net->npore; i++) {
    if (net->split_pockets && net->sealed[i]) continue; /* kept as it was */
    /* the brine held as the split left it: moved by dV, compressed to its pressure */
    net->pressure[i] = net->split_p[i];
    net->volume_prev[i] += net->split_dV[i];
    if (net->phase[i] == PN_BRINE) net->stored_prev[i] = PnStoredByCompression(net, i);
  }
  net->brine_outflow += net->split_outflow;
  net->split_valid = PETSC_FALSE;
  PetscFunctionReturn(0);
}
