/* Throats from cells, bonds onto throats, and the validity test that
 * decides whether moved grains still fit the previous cells. */
#include "porenet_impl.h"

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

/* The box side a hull edge from grain a to grain b (outward normal to its
 * right) drains to: of the two sides its normal faces, the nearer to the
 * edge's midpoint. The normal alone sends a notch in the hull half-way up
 * a side wall, whose normal points up, to the top. */
static PnSide facing_side(const double box[4], const PnDisk *a, const PnDisk *b)
{
  const double nx = b->y - a->y, ny = -(b->x - a->x), mx = 0.5 * (a->x + b->x), my = 0.5 * (a->y + b->y);
  const PnSide sx = nx < 0 ? PN_SIDE_XMIN : PN_SIDE_XMAX, sy = ny < 0 ? PN_SIDE_YMIN : PN_SIDE_YMAX;
  const double dx = nx < 0 ? mx - box[0] : box[1] - mx, dy = ny < 0 ? my - box[2] : box[3] - my;
  if (nx == 0 || ny == 0) return nx == 0 ? sy : sx;
  return dx < dy || (dx == dy && PetscAbsReal(nx) >= PetscAbsReal(ny)) ? sx : sy;
}

/* Edges are matched through buckets keyed by their lower grain (a
 * counting sort, O(n)); throats are numbered in cell order, so that a
 * spatially ordered set of cells gives spatially ordered throats. */
PetscErrorCode PnNetworkBuildThroats(PnNetwork net)
{
  PetscInt *start, *entry, *corner_pore, nt = 0;

  PetscFunctionBeginUser;
  net->ncorner = net->cell_ptr[net->npore];
  PetscCall(PetscCalloc1(net->ngrain + 1, &start));
  PetscCall(PetscMalloc2(net->ncorner + 1, &entry, net->ncorner + 1, &corner_pore));
  for (PetscInt p = 0; p < net->npore; p++) {
    const PetscInt s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
    for (PetscInt k = 0; k < m; k++) {
      corner_pore[s + k] = p;
      start[PetscMin(net->cell_grain[s + k], net->cell_grain[s + PnCornerNext(k, m)]) + 1]++;
    }
  }
  for (PetscInt g = 0; g < net->ngrain; g++) start[g + 1] += start[g];
  for (PetscInt p = 0; p < net->npore; p++) {
    const PetscInt s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
    for (PetscInt k = 0; k < m; k++) entry[start[PetscMin(net->cell_grain[s + k], net->cell_grain[s + PnCornerNext(k, m)])]++] = s + k;
  }
  for (PetscInt g = net->ngrain; g > 0; g--) start[g] = start[g - 1]; /* back to bucket starts */
  start[0] = 0;
  PetscCall(PetscMalloc1(net->ncorner + 1, &net->throat));
  PetscCall(PetscMalloc1(net->ncorner + 1, &net->corner_throat_next));
  for (PetscInt c = 0; c < net->ncorner; c++) net->corner_throat_next[c] = -1;
  for (PetscInt p = 0; p < net->npore; p++) {
    const PetscInt s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
    for (PetscInt k = 0; k < m; k++) {
      const PetscInt a = net->cell_grain[s + k], b = net->cell_grain[s + PnCornerNext(k, m)], lo = PetscMin(a, b);
      PnThroat      *t = &net->throat[nt];
      PetscInt       twins = 0;
      if (net->corner_throat_next[s + k] >= 0) continue;
      *t                            = (PnThroat){a, b, p, 0, find_bond(net, a, b)};
      net->corner_throat_next[s + k] = nt;
      for (PetscInt e = start[lo]; e < start[lo + 1]; e++) {
        const PetscInt c = entry[e], q = corner_pore[c], cs = net->cell_ptr[q], cm = net->cell_ptr[q + 1] - cs;
        const PetscInt ca = net->cell_grain[c], cb = net->cell_grain[cs + (c - cs + 1) % cm];
        if (c == s + k || PetscMax(ca, cb) != PetscMax(a, b)) continue;
        twins++;
        t->q                         = q;
        net->corner_throat_next[c] = nt;
      }
      PetscCheck(twins <= 1, PETSC_COMM_SELF, PETSC_ERR_PLIB, "edge %" PetscInt_FMT "-%" PetscInt_FMT " is shared by more than two cells", a, b);
      if (!twins) {
        const PnDisk *ga = &net->grain[a], *gb = &net->grain[b];
        t->q = -1 - (PetscInt)facing_side(net->box, ga, gb);
      }
      nt++;
    }
  }
  net->nthroat = nt;
  PetscCall(PetscFree(start));
  PetscCall(PetscFree2(entry, corner_pore));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkFreeTopology(PnNetwork net)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(net->cell_ptr));
  PetscCall(PetscFree(net->cell_grain));
  PetscCall(PetscFree(net->corner_throat_next));
  PetscCall(PetscFree(net->throat));
  net->npore = net->ncorner = net->nthroat = net->nhull = 0; /* the hull list is of these throats */
  net->suspect_valid = PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* Power of point d with respect to the orthogonal circle of a, b, c. */
static double power_excess(const PnDisk *a, const PnDisk *b, const PnDisk *c, const PnDisk *d)
{
  /* Work relative to a: the orthocentre z solves 2 (x_i - x_a).z = w_i with
   * w_i = |x_i - x_a|^2 - r_i^2 + r_a^2, and the power of d, |d - z|^2 -
   * r_d^2 less the circle's |z|^2 - r_a^2, is w_d - 2 d.z: |z|^2 cancels
   * exactly, one division instead of two. */
  const double bx = b->x - a->x, by = b->y - a->y, cx = c->x - a->x, cy = c->y - a->y, dx = d->x - a->x, dy = d->y - a->y;
  const double wb = bx * bx + by * by - b->r * b->r + a->r * a->r, wc = cx * cx + cy * cy - c->r * c->r + a->r * a->r;
  const double wd = dx * dx + dy * dy - d->r * d->r + a->r * a->r, det = 2 * (bx * cy - by * cx);
  if (det == 0) return 0;
  return wd - 2 * (dx * (wb * cy - wc * by) + dy * (bx * wc - cx * wb)) / det;
}

/* Largest turn against cell p's orientation (an inverted triangle, or a
 * concave corner of a merged polygon), / r_mean^2; 0 if it is convex.
 * Beyond TURN_ROUNDOFF a cell is inverted: below it, collinear grains'
 * round-off, which the power test, the drops and the repair all accept. */
#define TURN_ROUNDOFF 1e-12
static double cell_turn(const PnNetwork net, PetscInt p)
{
  const PetscInt s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
  double         w = 0;
  /* a triangle turns alike at its three corners, to a round-off far below
   * TURN_ROUNDOFF: one corner tells */
  for (PetscInt k = 0; k < (m == 3 ? 1 : m); k++)
    w = PetscMax(w, -PnOrientation(&net->grain[net->cell_grain[s + k]], &net->grain[net->cell_grain[s + PnCornerNext(k, m)]], &net->grain[net->cell_grain[s + PnCornerNext(PnCornerNext(k, m), m)]]));
  return w / (net->r_mean * net->r_mean);
}

/* Whether point g lies strictly inside (convex, ccw) cell p. */
static PetscBool inside_cell(const PnNetwork net, PetscInt p, const PnDisk *g)
{
  const PetscInt s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
  for (PetscInt k = 0; k < m; k++)
    if (PnOrientation(&net->grain[net->cell_grain[s + k]], &net->grain[net->cell_grain[s + PnCornerNext(k, m)]], g) <= 0) return PETSC_FALSE;
  return PETSC_TRUE;
}

/* An inverted triangle on the hull, such as three grains of a row along a
 * flat wall, the middle one just past the hull edge of the other two
 * (qhull makes such a cell of no area where they are collinear, and the
 * slightest motion inverts it). Dropping it puts the middle grain on the
 * network's boundary, which then has a dent of no area where a fresh
 * triangulation would make new slivers of the neighbouring grains: the
 * same pores less one of no volume, and no qhull. */
static PetscBool inverted_hull_triangle(const PnNetwork net, PetscInt p)
{
  const PetscInt s = net->cell_ptr[p];
  PetscBool      hull = PETSC_FALSE;
  if (net->cell_ptr[p + 1] - s != 3 || cell_turn(net, p) <= TURN_ROUNDOFF) return PETSC_FALSE;
  for (PetscInt k = 0; k < 3; k++) {
    const PnThroat *th = &net->throat[net->corner_throat_next[s + k]];
    if (th->q < 0) hull = PETSC_TRUE;
    /* a corner that moved into the cell across its opposite edge is no
     * wobble along a wall: that needs the retriangulation */
    else if (inside_cell(net, th->p == p ? th->q : th->p, &net->grain[net->cell_grain[s + (k + 2) % 3]])) return PETSC_FALSE;
  }
  return hull;
}

/* Violation (/ r_mean^2, 0 if none) of the power test across throat t: the
 * grains of q beyond the throat against the orthogonal circle of p. */
PetscErrorCode PnNetworkPowerTestThroat(PnNetwork net, PetscInt t, double *violation)
{
  const PnThroat *th = &net->throat[t];
  PetscInt        s, m, k, c;
  double          w = 0;

  PetscFunctionBeginUser;
  *violation = 0;
  if (th->q < 0) PetscFunctionReturn(0);
  s = net->cell_ptr[th->p];
  m = net->cell_ptr[th->p + 1] - s;
  if (m == 3 && net->cell_ptr[th->q + 1] - net->cell_ptr[th->q] == 3) {
    /* Two triangles: the third grain of each is what is left of its three
     * once a and b are taken out (by exclusive or, no search: the
     * searches below branch where nothing predicts them). */
    const PetscInt *gp = &net->cell_grain[s], *gq = &net->cell_grain[net->cell_ptr[th->q]];
    const PetscInt  ab = th->a ^ th->b;
    c                  = gp[0] ^ gp[1] ^ gp[2] ^ ab;
    w                  = -power_excess(&net->grain[th->a], &net->grain[th->b], &net->grain[c], &net->grain[gq[0] ^ gq[1] ^ gq[2] ^ ab]);
    *violation         = PetscMax(0, w) / (net->r_mean * net->r_mean);
    PetscFunctionReturn(0);
  }
  for (k = 0; k < m && net->cell_grain[s + k] != th->b; k++) {}
  c = net->cell_grain[s + PnCornerNext(k, m)];
  s = net->cell_ptr[th->q];
  m = net->cell_ptr[th->q + 1] - s;
  for (k = 0; k < m; k++) {
    PetscInt g = net->cell_grain[s + k];
    if (g == th->a || g == th->b) continue;
    w = PetscMax(w, -power_excess(&net->grain[th->a], &net->grain[th->b], &net->grain[c], &net->grain[g]));
  }
  *violation = w / (net->r_mean * net->r_mean);
  PetscFunctionReturn(0);
}

/* Also records, for PnNetworkRepairByFlips, the throats within half the
 * tolerance of a violation and the inverted cells: its first pass tests
 * those throats and its final check those cells, instead of the whole
 * network again (a pass over every throat and two over every cell, at
 * 2e6 pores in every step that flips). The record serves the repair that
 * directly follows the test; PnNetworkUpdate drops it otherwise. */
PetscErrorCode PnNetworkPowerTest(PnNetwork net, double *worst)
{
  double w = 0;

  PetscFunctionBeginUser;
  if (net->suspect_cap < net->nthroat + net->npore) {
    net->suspect_cap = net->nthroat + net->npore;
    PetscCall(PetscFree(net->suspect));
    PetscCall(PetscMalloc1(net->suspect_cap, &net->suspect));
  }
  net->nsuspect_throat = net->nsuspect_cell = 0;
  for (PetscInt t = 0; t < net->nthroat; t++) {
    double wt;
    PetscCall(PnNetworkPowerTestThroat(net, t, &wt));
    w = PetscMax(w, wt);
    if (wt > 0.5 * net->update_tol) net->suspect[net->nsuspect_throat++] = t;
  }
  for (PetscInt p = 0; p < net->npore; p++)
    if (cell_turn(net, p) > TURN_ROUNDOFF) net->suspect[net->nsuspect_throat + net->nsuspect_cell++] = p;
  /* an inverted or concave corner beyond round-off always needs a repair */
  if (net->nsuspect_cell) w = PETSC_MAX_REAL;
  net->suspect_valid = PETSC_TRUE;
  *worst = w;
  PetscFunctionReturn(0);
}

/* A throat's corner in cell p: the corner whose edge runs a -> b. */
static PetscInt corner_of_edge(const PnNetwork net, PetscInt p, PetscInt a, PetscInt b)
{
  const PetscInt s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
  for (PetscInt k = 0; k < m; k++)
    if (net->cell_grain[s + k] == a && net->cell_grain[s + PnCornerNext(k, m)] == b) return s + k;
  return -1;
}

/* Throats given as they were (a checkpoint's): the corners' links and the
 * bonds follow from the cells. */
PetscErrorCode PnNetworkLinkThroats(PnNetwork net)
{
  PetscFunctionBeginUser;
  net->ncorner = net->cell_ptr[net->npore];
  PetscCall(PetscMalloc1(net->ncorner + 1, &net->corner_throat_next));
  for (PetscInt c = 0; c < net->ncorner; c++) net->corner_throat_next[c] = -1;
  for (PetscInt t = 0; t < net->nthroat; t++) {
    PnThroat *th = &net->throat[t];
    PetscInt  c  = th->p >= 0 && th->p < net->npore ? corner_of_edge(net, th->p, th->a, th->b) : -1;
    PetscInt  d  = th->q >= 0 ? (th->q < net->npore ? corner_of_edge(net, th->q, th->b, th->a) : -1) : 0;
    PetscCheck(c >= 0 && d >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "throat %" PetscInt_FMT " (grains %" PetscInt_FMT "-%" PetscInt_FMT ") is no edge of its cells", t, th->a,
               th->b);
    net->corner_throat_next[c] = t;
    if (th->q >= 0) net->corner_throat_next[d] = t;
    th->bond = find_bond(net, th->a, th->b);
  }
  for (PetscInt c = 0; c < net->ncorner; c++) PetscCheck(net->corner_throat_next[c] >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "a cell edge has no throat");
  PetscFunctionReturn(0);
}

/* Flipping the throat t between P = (a, b, c) and Q = (b, a, d) gives
 * P = (a, d, c) and Q = (d, b, c). The pores keep their numbers and the
 * throats theirs: t joins P and Q across d -> c, the throat of b -> c
 * moves from P to Q and that of a -> d from Q to P. Only the two cells'
 * corners and three throats change, so a flip costs O(1). Appends the five
 * throats of the two cells to touched_throats. */
static void flip_throat(PnNetwork net, PetscInt t, PetscInt *touched_throats, PetscInt *ntouched)
{
  PnThroat      *th = &net->throat[t];
  const PetscInt a = th->a, b = th->b, P = th->p, Q = th->q;
  const PetscInt sP = net->cell_ptr[P], sQ = net->cell_ptr[Q];
  const PetscInt kP = corner_of_edge(net, P, a, b) - sP, kQ = corner_of_edge(net, Q, b, a) - sQ;
  const PetscInt c = net->cell_grain[sP + (kP + 2) % 3], d = net->cell_grain[sQ + (kQ + 2) % 3];
  const PetscInt t_bc = net->corner_throat_next[sP + (kP + 1) % 3], t_ca = net->corner_throat_next[sP + (kP + 2) % 3];
  const PetscInt t_ad = net->corner_throat_next[sQ + (kQ + 1) % 3], t_db = net->corner_throat_next[sQ + (kQ + 2) % 3];
  PetscInt      *cP = &net->cell_grain[sP], *cQ = &net->cell_grain[sQ], *lP = &net->corner_throat_next[sP], *lQ = &net->corner_throat_next[sQ];
  PnThroat      *bc = &net->throat[t_bc], *ad = &net->throat[t_ad];

  cP[0] = a; cP[1] = d; cP[2] = c;
  lP[0] = t_ad; lP[1] = t; lP[2] = t_ca;
  cQ[0] = d; cQ[1] = b; cQ[2] = c;
  lQ[0] = t_db; lQ[1] = t_bc; lQ[2] = t;
  *th = (PnThroat){d, c, P, Q, find_bond(net, d, c)};
  if (bc->p == P) bc->p = Q;
  else bc->q = Q;
  if (ad->p == Q) ad->p = P;
  else ad->q = P;
  touched_throats[(*ntouched)++] = t;
  touched_throats[(*ntouched)++] = t_bc;
  touched_throats[(*ntouched)++] = t_ca;
  touched_throats[(*ntouched)++] = t_ad;
  touched_throats[(*ntouched)++] = t_db;
}

/* Lawson flips for the local power test, in passes: the first pass tests
 * every throat, each later one the throats of the cells the pass before
 * flipped. A pass flips every violating throat between two triangles whose
 * cells no other flip of the pass touches. A violation on a polygon cell,
 * an unflippable (non-convex) pair, or a cell still inverted when no flip
 * is left ends the repair unfinished, and the caller retriangulates from
 * scratch, unless the inverted cells are all hull triangles: then drop
 * (npore entries) marks them and ndrop counts them, for the caller to
 * remove. flipped_pairs (2 per flip, the caller
 * frees it) names the two pores of each flip. */
PetscErrorCode PnNetworkRepairByFlips(PnNetwork net, PetscBool *repaired, PetscBool *drop, PetscInt *ndrop, PetscInt *nflips, PetscInt **flipped_pairs)
{
  const double r2 = net->r_mean * net->r_mean, tol = net->update_tol * r2;
  PetscBool   *touched, *queued;
  PetscInt    *list, *next, nlist = net->nthroat, *pairs = NULL, npairs_max = 0;
  const int    max_passes = 32;

  PetscFunctionBeginUser;
  *repaired = PETSC_FALSE;
  *nflips   = 0;
  *ndrop    = 0;
  PetscCall(PetscArrayzero(drop, net->npore));
  /* a pass touches at most every throat once; five per flip are queued,
   * deduplicated below */
  PetscCall(PetscMalloc2(net->npore + 1, &touched, net->nthroat + 1, &queued));
  PetscCall(PetscMalloc2(net->nthroat + 1, &list, 5 * net->npore + 5, &next));
  PetscCall(PetscArrayzero(touched, net->npore));
  PetscCall(PetscArrayzero(queued, net->nthroat));
  /* The first pass needs only the throats the power test found near a
   * violation (in the same order): every other one passes, and its
   * cells change only by flips, whose throats the next pass tests. */
  if (net->suspect_valid) {
    nlist = net->nsuspect_throat;
    PetscCall(PetscArraycpy(list, net->suspect, nlist));
  } else
    for (PetscInt t = 0; t < net->nthroat; t++) list[t] = t;
  for (int pass = 0; pass < max_passes; pass++) {
    PetscInt flips = 0, blocked = 0, nnext = 0;
    for (PetscInt i = 0; i < nlist && !blocked; i++) {
      const PetscInt  t  = list[i];
      const PnThroat *th = &net->throat[t];
      PetscInt       *P, *Q, c = -1, d = -1;
      if (th->q < 0 || drop[th->p] || drop[th->q]) continue;
      if (touched[th->p] || touched[th->q]) continue; /* next pass */
      P = &net->cell_grain[net->cell_ptr[th->p]];
      Q = &net->cell_grain[net->cell_ptr[th->q]];
      /* P = (a, b, c) and Q = (b, a, d), both ccw */
      if (net->cell_ptr[th->p + 1] - net->cell_ptr[th->p] == 3)
        for (int k = 0; k < 3; k++)
          if (P[k] == th->b) c = P[(k + 1) % 3];
      if (net->cell_ptr[th->q + 1] - net->cell_ptr[th->q] == 3)
        for (int k = 0; k < 3; k++)
          if (Q[k] == th->a) d = Q[(k + 1) % 3];
      if (c < 0 || d < 0) {
        /* a polygon cell: only a violation needs handling */
        double w = 0;
        PetscCall(PnNetworkPowerTestThroat(net, t, &w));
        if (w * r2 > tol) {
          PetscCall(PetscInfo(NULL, "throat %" PetscInt_FMT " of polygon cells %" PetscInt_FMT " (%" PetscInt_FMT " corners) and %" PetscInt_FMT " (%" PetscInt_FMT ") violates the power test by %g r^2: retriangulate\n", t, th->p,
                              net->cell_ptr[th->p + 1] - net->cell_ptr[th->p], th->q, net->cell_ptr[th->q + 1] - net->cell_ptr[th->q], w));
          blocked++;
        }
        continue;
      }
      if (power_excess(&net->grain[th->a], &net->grain[th->b], &net->grain[c], &net->grain[d]) >= -tol) continue;
      if (PnOrientation(&net->grain[th->a], &net->grain[d], &net->grain[c]) <= 0 || PnOrientation(&net->grain[d], &net->grain[th->b], &net->grain[c]) <= 0) {
        /* an inverted hull sliver fails the test against any neighbour
         * (its orthogonal circle has passed through infinity): dropped,
         * not flipped */
        if (inverted_hull_triangle(net, th->p)) drop[th->p] = PETSC_TRUE;
        else if (inverted_hull_triangle(net, th->q)) drop[th->q] = PETSC_TRUE;
        if (drop[th->p] || drop[th->q]) continue;
        PetscCall(PetscInfo(NULL, "throat %" PetscInt_FMT " violates the power test but its two cells are not convex together: retriangulate\n", t));
        blocked++;
        continue;
      }
      touched[th->p] = touched[th->q] = PETSC_TRUE;
      if (2 * (*nflips + flips) + 2 > npairs_max) {
        npairs_max = 2 * npairs_max + 64;
        PetscCall(PetscRealloc(sizeof(*pairs) * npairs_max, &pairs));
      }
      pairs[2 * (*nflips + flips)]     = th->p;
      pairs[2 * (*nflips + flips) + 1] = th->q;
      flip_throat(net, t, next, &nnext);
      flips++;
    }
    if (blocked) break;
    if (!flips) {
      /* flips also undo inversions; one left needs the cell dropped (a
       * hull triangle) or a retriangulation. The marks made during the
       * passes only kept those cells out of flips: the cells around them
       * may have flipped since, so each is judged again on the final ones.
       * Only a cell inverted at the power test can be: a flip makes two
       * convex cells, and every other cell kept its corners. */
      PetscInt cell = -1, ncheck = net->suspect_valid ? net->nsuspect_cell : net->npore;
      double   turn = 0;
      for (PetscInt k = 0; k < ncheck; k++) {
        const PetscInt p = net->suspect_valid ? net->suspect[net->nsuspect_throat + k] : k;
        double         w = cell_turn(net, p);
        drop[p]          = w > TURN_ROUNDOFF && inverted_hull_triangle(net, p);
        if (drop[p]) (*ndrop)++;
        else if (w > turn) turn = w, cell = p;
      }
      *repaired = turn > TURN_ROUNDOFF || *ndrop ? PETSC_FALSE : PETSC_TRUE;
      if (turn > TURN_ROUNDOFF) {
        PetscCall(PetscInfo(NULL, "cell %" PetscInt_FMT " is inverted (by %g r^2 of twice its area): retriangulate\n", cell, turn));
        *ndrop = 0;
      } else if (*ndrop == net->npore) {
        /* a pack of wall slivers only is triangulated again, not emptied */
        PetscCall(PetscInfo(NULL, "every cell is an inverted hull cell: retriangulate\n"));
        *ndrop = 0;
      } else if (*ndrop) PetscCall(PetscInfo(NULL, "%" PetscInt_FMT " inverted hull cells dropped\n", *ndrop));
      break;
    }
    *nflips += flips;
    nlist = 0;
    for (PetscInt i = 0; i < nnext; i++) {
      const PnThroat *th = &net->throat[next[i]];
      touched[th->p] = PETSC_FALSE;
      if (th->q >= 0) touched[th->q] = PETSC_FALSE;
      if (!queued[next[i]]) {
        queued[next[i]] = PETSC_TRUE;
        list[nlist++]   = next[i];
      }
    }
    for (PetscInt i = 0; i < nlist; i++) queued[list[i]] = PETSC_FALSE;
  }
  PetscCall(PetscFree2(touched, queued));
  PetscCall(PetscFree2(list, next));
  net->suspect_valid = PETSC_FALSE; /* the cells have changed */
  *flipped_pairs = pairs;
  PetscFunctionReturn(0);
}
