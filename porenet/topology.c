/* Throats from cells, bonds onto throats, and the validity test that
 * decides whether moved grains still fit the previous cells. */
#include <stdlib.h>

#include "porenet_impl.h"

typedef struct {
  PetscInt lo, hi, corner, pore;
} EdgeKey;

static int compare_edges(const void *pa, const void *pb)
{
  const EdgeKey *a = pa, *b = pb;
  if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
  return 0;
}

static PetscInt find_bond(const PnNetwork net, PetscInt a, PetscInt b)
{
  PetscInt lo = PetscMin(a, b), hi = PetscMax(a, b), l = 0, u = net->nbond - 1;
  while (l <= u) {
    PetscInt m = (l + u) / 2;
    if (net->bond[m].a == lo && net->bond[m].b == hi) return m;
    if (net->bond[m].a < lo || (net->bond[m].a == lo && net->bond[m].b < hi)) l = m + 1;
    else u = m - 1;
  }
  return -1;
}

/* The box side that the outward normal (nx, ny) of a hull edge faces. */
static PnSide facing_side(double nx, double ny)
{
  if (PetscAbsReal(nx) >= PetscAbsReal(ny)) return nx < 0 ? PN_SIDE_XMIN : PN_SIDE_XMAX;
  return ny < 0 ? PN_SIDE_YMIN : PN_SIDE_YMAX;
}

PetscErrorCode PnNetworkBuildThroats(PnNetwork net)
{
  EdgeKey *e;
  PetscInt nt = 0;

  PetscFunctionBeginUser;
  net->ncorner = net->cell_ptr[net->npore];
  PetscCall(PetscMalloc1(net->ncorner, &e));
  for (PetscInt p = 0; p < net->npore; p++) {
    const PetscInt s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
    for (PetscInt k = 0; k < m; k++) {
      PetscInt a = net->cell_grain[s + k], b = net->cell_grain[s + (k + 1) % m];
      e[s + k]   = (EdgeKey){PetscMin(a, b), PetscMax(a, b), s + k, p};
    }
  }
  qsort(e, (size_t)net->ncorner, sizeof(*e), compare_edges);
  PetscCall(PetscMalloc1(net->ncorner, &net->throat));
  PetscCall(PetscMalloc1(net->ncorner, &net->corner_throat_next));
  for (PetscInt k = 0; k < net->ncorner;) {
    const EdgeKey *first = &e[k];
    PetscInt       a     = net->cell_grain[first->corner];
    PetscInt       pnext = net->cell_ptr[first->pore + 1], pstart = net->cell_ptr[first->pore];
    PetscInt       b     = net->cell_grain[first->corner + 1 < pnext ? first->corner + 1 : pstart];
    PnThroat      *t     = &net->throat[nt];
    t->a = a;
    t->b = b;
    t->p = first->pore;
    t->bond = find_bond(net, a, b);
    net->corner_throat_next[first->corner] = nt;
    if (k + 1 < net->ncorner && !compare_edges(&e[k], &e[k + 1])) {
      PetscCheck(k + 2 >= net->ncorner || compare_edges(&e[k], &e[k + 2]), PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "edge %" PetscInt_FMT "-%" PetscInt_FMT " is shared by more than two cells", a, b);
      t->q = e[k + 1].pore;
      net->corner_throat_next[e[k + 1].corner] = nt;
      k += 2;
    } else {
      const PnDisk *ga = &net->grain[a], *gb = &net->grain[b];
      t->q = -1 - (PetscInt)facing_side(gb->y - ga->y, -(gb->x - ga->x));
      k += 1;
    }
    nt++;
  }
  net->nthroat = nt;
  PetscCall(PetscFree(e));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkFreeTopology(PnNetwork net)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(net->cell_ptr));
  PetscCall(PetscFree(net->cell_grain));
  PetscCall(PetscFree(net->corner_throat_next));
  PetscCall(PetscFree(net->throat));
  net->npore = net->ncorner = net->nthroat = 0;
  PetscFunctionReturn(0);
}

/* Power of point d with respect to the orthogonal circle of a, b, c. */
static double power_excess(const PnDisk *a, const PnDisk *b, const PnDisk *c, const PnDisk *d)
{
  /* Work relative to a: the orthocentre z solves 2 (x_i - x_a).z = w_i with
   * w_i = |x_i - x_a|^2 - r_i^2 + r_a^2. */
  double bx = b->x - a->x, by = b->y - a->y, cx = c->x - a->x, cy = c->y - a->y, dx = d->x - a->x, dy = d->y - a->y;
  double wb = bx * bx + by * by - b->r * b->r + a->r * a->r, wc = cx * cx + cy * cy - c->r * c->r + a->r * a->r;
  double det = 2 * (bx * cy - by * cx), zx, zy;
  if (det == 0) return 0;
  zx = (wb * cy - wc * by) / det;
  zy = (bx * wc - cx * wb) / det;
  return (PetscSqr(dx - zx) + PetscSqr(dy - zy) - d->r * d->r) - (zx * zx + zy * zy - a->r * a->r);
}

PetscErrorCode PnNetworkPowerTest(PnNetwork net, double *worst)
{
  const double r2 = net->r_mean * net->r_mean;
  double       w  = 0;

  PetscFunctionBeginUser;
  /* A turn against the cell's orientation (an inverted triangle, or a
   * concave corner of a merged polygon) counts on the same scale. */
  for (PetscInt p = 0; p < net->npore; p++) {
    const PetscInt s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
    for (PetscInt k = 0; k < m; k++) {
      const PnDisk *o = &net->grain[net->cell_grain[s + k]], *a = &net->grain[net->cell_grain[s + (k + 1) % m]],
                   *b = &net->grain[net->cell_grain[s + (k + 2) % m]];
      double turn = (a->x - o->x) * (b->y - a->y) - (a->y - o->y) * (b->x - a->x);
      w = PetscMax(w, -turn / r2);
    }
  }
  for (PetscInt t = 0; t < net->nthroat; t++) {
    const PnThroat *th = &net->throat[t];
    PetscInt        s, m, k, c;
    if (th->q < 0) continue;
    /* third grain of p: the one after b, going ccw around p */
    s = net->cell_ptr[th->p];
    m = net->cell_ptr[th->p + 1] - s;
    for (k = 0; k < m && net->cell_grain[s + k] != th->b; k++) {}
    c = net->cell_grain[s + (k + 1) % m];
    s = net->cell_ptr[th->q];
    m = net->cell_ptr[th->q + 1] - s;
    for (k = 0; k < m; k++) {
      PetscInt g = net->cell_grain[s + k];
      if (g == th->a || g == th->b) continue;
      w = PetscMax(w, -power_excess(&net->grain[th->a], &net->grain[th->b], &net->grain[c], &net->grain[g]) / r2);
    }
  }
  *worst = w;
  PetscFunctionReturn(0);
}
