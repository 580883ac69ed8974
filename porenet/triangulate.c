/* Regular (power) triangulation of disk centres with weights r^2, as the
 * lower convex hull of the lifted points (x, y, x^2 + y^2 - r^2), computed by
 * qhull. Qhull merges facets that are coplanar within round-off, so
 * co-circular groups (square lattices, hexagons of a triangular lattice with
 * its centre missing) come out as one polygon instead of an arbitrary split
 * that would break the lattice's symmetry. */
#define _GNU_SOURCE
#include <stdio.h>
#include <stdlib.h>

#include <libqhull_r/qhull_ra.h>

#include "porenet_impl.h"

typedef struct {
  double   x, y;
  PetscInt i;
} SortedPoint;

static int compare_points(const void *pa, const void *pb)
{
  const SortedPoint *a = pa, *b = pb;
  if (a->x != b->x) return a->x < b->x ? -1 : 1;
  if (a->y != b->y) return a->y < b->y ? -1 : 1;
  return 0;
}

/* Duplicate centres have no triangulation; collinear centres have no pores.
 * Both are input errors worth naming before qhull sees them. */
static PetscErrorCode check_degenerate(PetscInt n, const PnDisk *d, double scale)
{
  SortedPoint *s;
  double       ex, ey, len, worst = 0;
  PetscInt     far = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(n, &s));
  for (PetscInt i = 0; i < n; i++) {
    s[i].x = d[i].x;
    s[i].y = d[i].y;
    s[i].i = i;
  }
  qsort(s, (size_t)n, sizeof(*s), compare_points);
  for (PetscInt k = 1; k < n; k++) {
    if (PetscAbsReal(s[k].x - s[k - 1].x) <= 1e-12 * scale && PetscAbsReal(s[k].y - s[k - 1].y) <= 1e-12 * scale) {
      PetscInt a = PetscMin(s[k].i, s[k - 1].i), b = PetscMax(s[k].i, s[k - 1].i);
      PetscCall(PetscFree(s));
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "disks %" PetscInt_FMT " and %" PetscInt_FMT " (0-based) have the same centre (%g, %g)", a, b,
              d[a].x, d[a].y);
    }
  }
  PetscCall(PetscFree(s));
  for (PetscInt i = 1; i < n; i++) {
    double dd = PetscSqr(d[i].x - d[0].x) + PetscSqr(d[i].y - d[0].y);
    if (dd > PetscSqr(d[far].x - d[0].x) + PetscSqr(d[far].y - d[0].y)) far = i;
  }
  ex  = d[far].x - d[0].x;
  ey  = d[far].y - d[0].y;
  len = PetscSqrtReal(ex * ex + ey * ey);
  for (PetscInt i = 1; i < n; i++) worst = PetscMax(worst, PetscAbsReal(ex * (d[i].y - d[0].y) - ey * (d[i].x - d[0].x)) / len);
  PetscCheck(worst > 1e-10 * scale, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "all %" PetscInt_FMT " disk centres are collinear: the pack has no pores", n);
  PetscFunctionReturn(0);
}

typedef struct {
  uint64_t key;
  PetscInt cell;
} KeyedCell;

static int compare_cells(const void *pa, const void *pb)
{
  const KeyedCell *a = pa, *b = pb;
  return (a->key > b->key) - (a->key < b->key);
}

/* Qhull lists facets in no spatial order; renumber cells along the Z-order
 * curve of their vertex means so that neighbours are near in memory. */
static PetscErrorCode order_cells(const PnDisk *d, double xmin, double xmax, double ymin, double ymax, PetscInt ncell, PetscInt *ptr, PetscInt *grain)
{
  const double box[4] = {xmin, xmax, ymin, ymax};
  KeyedCell   *k;
  PetscInt    *ptr2, *grain2, nc = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(ncell + 1, &k));
  for (PetscInt c = 0; c < ncell; c++) {
    double x = 0, y = 0;
    for (PetscInt j = ptr[c]; j < ptr[c + 1]; j++) {
      x += d[grain[j]].x;
      y += d[grain[j]].y;
    }
    k[c] = (KeyedCell){PnMortonKey(x / (ptr[c + 1] - ptr[c]), y / (ptr[c + 1] - ptr[c]), box), c};
  }
  qsort(k, (size_t)ncell, sizeof(*k), compare_cells);
  PetscCall(PetscMalloc2(ncell + 1, &ptr2, ptr[ncell] + 1, &grain2));
  for (PetscInt c = 0; c < ncell; c++) {
    ptr2[c] = nc;
    for (PetscInt j = ptr[k[c].cell]; j < ptr[k[c].cell + 1]; j++) grain2[nc++] = grain[j];
  }
  ptr2[ncell] = nc;
  PetscCall(PetscArraycpy(ptr, ptr2, ncell + 1));
  PetscCall(PetscArraycpy(grain, grain2, nc));
  PetscCall(PetscFree2(ptr2, grain2));
  PetscCall(PetscFree(k));
  PetscFunctionReturn(0);
}

PetscErrorCode PnTriangulate(PetscInt n, const PnDisk *d, PetscInt *npore, PetscInt **cell_ptr, PetscInt **cell_grain)
{
  qhT      qh_qh, *qh = &qh_qh;
  coordT  *pts;
  double   xmin = PETSC_MAX_REAL, xmax = PETSC_MIN_REAL, ymin = PETSC_MAX_REAL, ymax = PETSC_MIN_REAL, zmin = PETSC_MAX_REAL, zmax = PETSC_MIN_REAL;
  double   cx, cy, scale, zscale;
  char    *errbuf = NULL;
  size_t   errlen = 0;
  FILE    *errfile;
  int      exitcode, curlong, totlong;
  facetT  *facet;
  PetscInt ncell = 0, ncorner = 0, cap_cell, cap_corner;

  PetscFunctionBeginUser;
  *npore = 0;
  PetscCall(PetscMalloc1(1, cell_ptr));
  (*cell_ptr)[0] = 0;
  *cell_grain    = NULL;
  if (n < 3) PetscFunctionReturn(0);
  for (PetscInt i = 0; i < n; i++) {
    xmin = PetscMin(xmin, d[i].x);
    xmax = PetscMax(xmax, d[i].x);
    ymin = PetscMin(ymin, d[i].y);
    ymax = PetscMax(ymax, d[i].y);
  }
  scale = PetscMax(xmax - xmin, ymax - ymin);
  PetscCall(check_degenerate(n, d, scale));

  /* Centre and scale x, y to O(1), and the lift to the same range, so that
   * qhull's round-off estimates are the same in every coordinate; affine
   * changes of the lift leave the lower hull's combinatorics unchanged. */
  cx = 0.5 * (xmin + xmax);
  cy = 0.5 * (ymin + ymax);
  PetscCall(PetscMalloc1(3 * (n + 1), &pts));
  for (PetscInt i = 0; i < n; i++) {
    double x = (d[i].x - cx) / scale, y = (d[i].y - cy) / scale, r = d[i].r / scale;
    pts[3 * i]     = x;
    pts[3 * i + 1] = y;
    pts[3 * i + 2] = x * x + y * y - r * r;
    zmin           = PetscMin(zmin, pts[3 * i + 2]);
    zmax           = PetscMax(zmax, pts[3 * i + 2]);
  }
  zscale = zmax > zmin ? 1.0 / (zmax - zmin) : 1.0;
  for (PetscInt i = 0; i < n; i++) pts[3 * i + 2] = (pts[3 * i + 2] - zmin) * zscale;
  /* An apex far above keeps the hull three-dimensional when every lifted
   * point is coplanar (all centres co-circular); it only makes upper facets. */
  pts[3 * n]     = 0;
  pts[3 * n + 1] = 0;
  pts[3 * n + 2] = 4.0;

  errfile = open_memstream(&errbuf, &errlen);
  PetscCheck(errfile, PETSC_COMM_SELF, PETSC_ERR_MEM, "cannot open a buffer for qhull's messages");
  qh_zero(qh, errfile);
  exitcode = qh_new_qhull(qh, 3, (int)(n + 1), pts, False, (char *)"qhull Pp", NULL, errfile);
  fclose(errfile);
  if (exitcode) {
    qh_freeqhull(qh, !qh_ALL);
    qh_memfreeshort(qh, &curlong, &totlong);
    PetscCall(PetscFree(pts));
    PetscCall(PetscInfo(NULL, "qhull: %s\n", errbuf ? errbuf : ""));
    PetscCheck(PETSC_FALSE, PETSC_COMM_SELF, PETSC_ERR_LIB, "qhull failed (exit %d) on %" PetscInt_FMT " disks: %.400s", exitcode, n,
               errbuf ? errbuf : "");
  }
  free(errbuf);

  cap_cell   = 2 * n + 8;
  cap_corner = 3 * cap_cell;
  PetscCall(PetscRealloc(sizeof(PetscInt) * (cap_cell + 1), cell_ptr));
  PetscCall(PetscMalloc1(cap_corner, cell_grain));
  FORALLfacets {
    setT    *ordered;
    vertexT *vertex, **vertexp;
    PetscInt m = 0, first = ncorner;
    PetscBool apex = PETSC_FALSE;
    double   area2 = 0;

    /* Lower facets only; nearly vertical ones are slivers of almost
     * collinear hull grains that hold no pore space. */
    if (facet->normal[2] > -1e-9) continue;
    FOREACHvertex_(facet->vertices) if (qh_pointid(qh, vertex->point) == n) apex = PETSC_TRUE;
    if (apex) continue;
    ordered = qh_facet3vertex(qh, facet);
    m       = qh_setsize(qh, ordered);
    if (ncell + 1 > cap_cell) {
      cap_cell *= 2;
      PetscCall(PetscRealloc(sizeof(PetscInt) * (cap_cell + 1), cell_ptr));
    }
    if (ncorner + m > cap_corner) {
      cap_corner = 2 * (ncorner + m);
      PetscCall(PetscRealloc(sizeof(PetscInt) * cap_corner, cell_grain));
    }
    FOREACHvertex_(ordered)(*cell_grain)[ncorner++] = qh_pointid(qh, vertex->point);
    qh_settempfree(qh, &ordered);
    for (PetscInt k = 1; k + 1 < m; k++) {
      const PnDisk *o = &d[(*cell_grain)[first]], *a = &d[(*cell_grain)[first + k]], *b = &d[(*cell_grain)[first + k + 1]];
      area2 += (a->x - o->x) * (b->y - o->y) - (a->y - o->y) * (b->x - o->x);
    }
    if (area2 < 0)
      for (PetscInt k = 0; k < m / 2; k++) {
        PetscInt t                          = (*cell_grain)[first + k];
        (*cell_grain)[first + k]            = (*cell_grain)[first + m - 1 - k];
        (*cell_grain)[first + m - 1 - k]    = t;
      }
    (*cell_ptr)[ncell++] = first;
  }
  (*cell_ptr)[ncell] = ncorner;
  *npore             = ncell;
  qh_freeqhull(qh, !qh_ALL);
  qh_memfreeshort(qh, &curlong, &totlong);
  PetscCall(PetscFree(pts));
  PetscCall(order_cells(d, xmin, xmax, ymin, ymax, ncell, *cell_ptr, *cell_grain));
  PetscFunctionReturn(0);
}
