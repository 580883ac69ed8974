/* Pore and throat geometry from the current grain positions: O(corners),
 * no allocation, so it runs every coupling step. */
#include "porenet_impl.h"

/* Area of the lens shared by two disks at centre distance d < ra + rb. */
static double lens_area(double d, double ra, double rb)
{
  double ca, cb, k;
  if (d <= PetscAbsReal(ra - rb)) return PETSC_PI * PetscSqr(PetscMin(ra, rb));
  ca = PetscClipInterval((d * d + ra * ra - rb * rb) / (2 * d * ra), -1.0, 1.0);
  cb = PetscClipInterval((d * d + rb * rb - ra * ra) / (2 * d * rb), -1.0, 1.0);
  k  = (-d + ra + rb) * (d + ra - rb) * (d - ra + rb) * (d + ra + rb);
  return ra * ra * PetscAcosReal(ca) + rb * rb * PetscAcosReal(cb) - 0.5 * PetscSqrtReal(PetscMax(k, 0.0));
}

/* Unit vector from grain g along throat t; returns its polar angle, in
 * (-pi, 2 pi]. */
static inline double direction_from(const PnNetwork net, PetscInt t, PetscInt g, double *ux, double *uy)
{
  /* Arithmetic, not a branch: whether g is the throat's first end depends
   * on which of its two cells was numbered first, which no branch
   * predictor can learn. */
  const double from_a = net->throat[t].a == g, s = 2 * from_a - 1;
  *ux                 = s * net->throat_dir[2 * t];
  *uy                 = s * net->throat_dir[2 * t + 1];
  return net->throat_angle[t] + (1 - from_a) * PETSC_PI;
}

void PnNetworkThroatGeometry(PnNetwork net, PetscInt t, PnThroatGeometry *g)
{
  const PnThroat *th = &net->throat[t];
  const double    ra = net->grain[th->a].r, rb = net->grain[th->b].r;
  g->gap        = net->throat_gap[t];
  g->length     = net->throat_length[t];
  g->r_harmonic = 2 * ra * rb / (ra + rb);
  g->bonded     = th->bond >= 0 ? PETSC_TRUE : PETSC_FALSE;
  g->intact     = th->bond >= 0 ? net->bond[th->bond].intact : PETSC_FALSE;
}

static void refresh_conductance(PnNetwork net, PetscInt t)
{
  PnThroatGeometry g;
  PnNetworkThroatGeometry(net, t, &g);
  net->throat_cond[t] = net->model->conductance(&net->cpar, &g);
}

PetscErrorCode PnNetworkRefreshConductances(PnNetwork net)
{
  PetscFunctionBeginUser;
  for (PetscInt t = 0; t < net->nthroat; t++) refresh_conductance(net, t);
  PetscFunctionReturn(0);
}

/* Force per unit p h of a pressure on the arc of a disk of radius r from
 * direction v1 counter-clockwise to v2: -r times the integral of the
 * outward normal. */
static void arc_force(double r, const double v1[2], const double v2[2], double *f)
{
  f[0] = -r * (v2[1] - v1[1]);
  f[1] = -r * (v1[0] - v2[0]);
}

/* Counter-clockwise angle from v1 to v2, in (0, 2 pi]. */
static double ccw_angle(const double v1[2], const double v2[2])
{
  double phi = PetscAtan2Real(v1[0] * v2[1] - v1[1] * v2[0], v1[0] * v2[0] + v1[1] * v2[1]);
  return phi <= 0 ? phi + 2 * PETSC_PI : phi;
}

static const double side_normal[PN_NSIDES][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1}}; /* towards the side */

/* Distance from a point to a box side. */
static double to_side(const PnNetwork net, PnSide s, const PnDisk *g)
{
  switch (s) {
  case PN_SIDE_XMIN: return g->x - net->box[0];
  case PN_SIDE_XMAX: return net->box[1] - g->x;
  case PN_SIDE_YMIN: return g->y - net->box[2];
  default: return net->box[3] - g->y;
  }
}

/* The space between the hull and the box sides belongs to the hull pores:
 * hull throat a -> b (its pore on the left) owns the region between the
 * edge, the perpendiculars from a and b to the side it faces, and that
 * side, less the grain sectors in it (then scaled, see below). Where the hull turns from one side
 * to the next at grain a, the box corner between the two perpendiculars
 * goes to the throat leaving a. The grains' outer arcs are split the same
 * way, so the pressure on each arc is minus the gradient of its region's
 * area: a uniform pressure loads every grain with zero net force, and the
 * swept volumes tile the box, so they change with it exactly (rigid grains,
 * Biot alpha = 1, up to the wall overlaps). The outer fluid is at the
 * hull pore's pressure or, on a held side, at the side's. The region adds
 * to the hull pore's volumes, not to its cell area. */
static void exterior_regions(PnNetwork net, double cells_area)
{
  double sum = 0, scale;
  for (PetscInt h = 0; h < net->nhull; h++) net->hull_in[net->throat[net->hull_throat[h]].b] = -1;
  for (PetscInt h = 0; h < net->nhull; h++) {
    const PetscInt t = net->hull_throat[h], b = net->throat[t].b;
    net->hull_in[b]  = net->hull_in[b] == -1 ? t : -2;
  }
  for (PetscInt h = 0; h < net->nhull; h++) {
    const PetscInt  t  = net->hull_throat[h];
    const PnThroat *th = &net->throat[t];
    const PnSide    side = (PnSide)(-1 - th->q);
    const PnDisk   *ga = &net->grain[th->a], *gb = &net->grain[th->b];
    const double    u[2] = {net->throat_dir[2 * t], net->throat_dir[2 * t + 1]}, back[2] = {-u[0], -u[1]}, *w = side_normal[side];
    const double    da = to_side(net, side, ga), db = to_side(net, side, gb);
    const double    along = PetscAbsReal(w[0] * (gb->y - ga->y) - w[1] * (gb->x - ga->x));
    const double   *start = w;
    double          area = 0.5 * (da + db) * along;
    const PetscInt  in   = net->hull_in[th->a];
    if (in >= 0 && net->throat[in].q != th->q) {
      /* The arc starts where the incoming throat's arc ended, so that the
       * arcs close around the grain whatever the turn (at a notch left by
       * peeling the two sides can even be opposite); at a box corner the
       * corner rectangle joins the region. */
      const PnSide s_in = (PnSide)(-1 - net->throat[in].q);
      const double *w_in = side_normal[s_in];
      start = w_in;
      if (w_in[0] * w[0] + w_in[1] * w[1] == 0) area += to_side(net, s_in, ga) * da;
    }
    arc_force(ga->r, start, u, &net->exterior_force[4 * t]);
    arc_force(gb->r, back, w, &net->exterior_force[4 * t + 2]);
    net->exterior_area[2 * t]     = area;
    net->exterior_area[2 * t + 1] = 0.5 * ga->r * ga->r * ccw_angle(start, u) + 0.5 * gb->r * gb->r * ccw_angle(back, w);
    sum += area;
  }
  /* Where hull cells were peeled the hull is not convex and the regions
   * overlap; scaled to the box area the cells leave, they tile it in total. */
  scale = sum > 0 ? ((net->box[1] - net->box[0]) * (net->box[3] - net->box[2]) - cells_area) / sum : 0;
  /* a grain that reaches past a hull edge covers its region as the sectors do (corner_leak) */
  for (PetscInt k = 0; k < net->nleak; k++)
    if (net->throat[net->leak[k].edge].q < 0) net->exterior_area[2 * net->leak[k].edge + 1] += net->leak[k].area;
  for (PetscInt h = 0; h < net->nhull && net->outer_regions; h++) {
    const PetscInt  t    = net->hull_throat[h];
    const PnThroat *th   = &net->throat[t];
    const double    area = scale * net->exterior_area[2 * t] - net->exterior_area[2 * t + 1];
    /* grains across the box side can cover more than the region: the
     * capacity stays positive, the swept volume keeps the true change */
    net->pore_volume[th->p] += PetscMax(area, 0) * net->h;
    net->pore_swept[th->p] += area * net->h;
  }
}

/* The part of disk b past the line n1 -> n2 (b on its left) that lies
 * within b's corner, between the rays to n1 and n2: the disk's chord on
 * the line clipped to the edge, a sector less the triangle it spans.
 * Optionally the integral of b's outward normal over that arc. */
static double segment_past(const PnDisk *b, const PnDisk *n1, const PnDisk *n2, double arc[2])
{
  const double ex = n2->x - n1->x, ey = n2->y - n1->y, L = PetscSqrtReal(ex * ex + ey * ey), u[2] = {ex / L, ey / L};
  const double bx = b->x - n1->x, by = b->y - n1->y, d = u[0] * by - u[1] * bx, f = bx * u[0] + by * u[1], r = b->r;
  double       half, lo, hi, v1[2], v2[2], cross, theta, l1, l2;
  if (arc) arc[0] = arc[1] = 0;
  if (PetscAbsReal(d) >= r) return 0; /* d < 0: b just past the line, a cell inverted within the repair's tolerance */
  half = PetscSqrtReal(r * r - d * d);
  lo   = PetscMax(f - half, 0);
  hi   = PetscMin(f + half, L);
  if (lo >= hi) return 0;
  v1[0] = lo * u[0] - bx, v1[1] = lo * u[1] - by;
  v2[0] = hi * u[0] - bx, v2[1] = hi * u[1] - by;
  cross = v1[0] * v2[1] - v1[1] * v2[0];
  if (arc) {
    l1 = PetscSqrtReal(v1[0] * v1[0] + v1[1] * v1[1]), l2 = PetscSqrtReal(v2[0] * v2[0] + v2[1] * v2[1]);
    arc[0] = r * (v2[1] / l2 - v1[1] / l1);
    arc[1] = r * (v1[0] / l1 - v2[0] / l2);
  }
  /* the angle from v1 to v2 counter-clockwise: past pi once b is past the line */
  theta = PetscAtan2Real(cross, v1[0] * v2[0] + v1[1] * v2[1]);
  if (theta < 0) theta += 2 * PETSC_PI;
  return 0.5 * r * r * theta - 0.5 * cross;
}

/* A grain at an obtuse corner nearer to the opposite edge than its radius
 * reaches past that edge: in a sliver of nearly collinear grains its
 * sector is half a disk in a cell of no area, and the cell's swept volume
 * is -pi r^2 h / 2. That part lies in the cell across the edge, so it
 * moves there: every pore's swept volume is then its cell less the grain
 * area inside it, a sliver's about zero. (Bookkeeping the brine on
 * -pi r^2 h / 2 handed a sealed sliver 500 times its capacity in one
 * coupling, 1.2e12 Pa.) Beyond a hull edge the part lies in the outer
 * region: the same pore's with -porenet_outer_regions (exterior_regions
 * takes it from there), untracked without. Clipped to the edge, the area
 * is continuous also when a neighbour's centre enters the disk. Its
 * gradient is taken by central differences: such corners are few. (The
 * half-lens correction of the overlaps still adds back the part of a lens
 * past the edge: a sliver's capacity is too large by it.)
 * This records the leak of corner k of triangular cell p; apply_leaks
 * moves the areas once every cell has its own. */
static PetscErrorCode corner_leak(PnNetwork net, PetscInt p, PetscInt k)
{
  const PetscInt s = net->cell_ptr[p];
  PnDisk         c[3];
  PnLeak         l = {s + k, p, net->corner_throat_next[s + (k + 1) % 3], 0, {0}, {0}};
  double         eps;

  PetscFunctionBeginUser;
  for (int j = 0; j < 3; j++) c[j] = net->grain[net->cell_grain[s + (k + j) % 3]];
  l.area = segment_past(&c[0], &c[1], &c[2], l.arc);
  if (l.area == 0) PetscFunctionReturn(0);
  eps = 1e-7 * c[0].r;
  for (int j = 0; j < 6; j++) {
    double *x = j % 2 ? &c[j / 2].y : &c[j / 2].x, x0 = *x, up, down;
    *x        = x0 + eps;
    up        = segment_past(&c[0], &c[1], &c[2], NULL);
    *x        = x0 - eps;
    down      = segment_past(&c[0], &c[1], &c[2], NULL);
    *x        = x0;
    l.grad[j] = (up - down) / (2 * eps);
  }
  if (net->nleak == net->nleak_max) {
    net->nleak_max = 2 * net->nleak_max + 16;
    PetscCall(PetscRealloc(sizeof(*net->leak) * net->nleak_max, &net->leak));
  }
  net->leak[net->nleak++] = l;
  PetscFunctionReturn(0);
}

static void apply_leaks(PnNetwork net)
{
  for (PetscInt k = 0; k < net->nleak; k++) {
    const PnLeak  *l  = &net->leak[k];
    const PetscInt to = PnLeakRecipient(net, l);
    net->pore_area[l->pore] += l->area;
    net->pore_swept[l->pore] += l->area * net->h;
    if (to >= 0) {
      net->pore_area[to] -= l->area;
      net->pore_swept[to] -= l->area * net->h;
    }
  }
}

PetscErrorCode PnNetworkComputeGeometry(PnNetwork net)
{
  const double min_length = 1e-2 * net->r_mean, min_area = 1e-6 * net->r_mean * net->r_mean;
  PetscInt     clamped    = 0;
  double       cells_area = 0;

  PetscFunctionBeginUser;
  net->dswept_valid = PETSC_FALSE;
  net->nhull        = 0;
  PetscCall(PetscArrayzero(net->pore_area, net->npore)); /* the half-lenses gather here first */
  for (PetscInt t = 0; t < net->nthroat; t++) {
    const PnThroat *th = &net->throat[t];
    const PnDisk   *a = &net->grain[th->a], *b = &net->grain[th->b];
    double          ex = b->x - a->x, ey = b->y - a->y, d = PetscSqrtReal(ex * ex + ey * ey);
    net->throat_dir[2 * t]     = ex / d;
    net->throat_dir[2 * t + 1] = ey / d;
    net->throat_angle[t]       = PnAtan2(ey, ex);
    net->throat_gap[t]         = d - a->r - b->r;
    if (th->q < 0) net->hull_throat[net->nhull++] = t;
    if (net->throat_gap[t] < 0) {
      /* Overlapping neighbours: both sectors covered the half-lens inside
       * each cell, so it was subtracted twice. */
      const double half = 0.5 * lens_area(d, a->r, b->r);
      net->pore_area[th->p] += half;
      if (th->q >= 0) net->pore_area[th->q] += half;
    }
  }
  net->nleak = 0;
  for (PetscInt p = 0; p < net->npore; p++) {
    const PetscInt s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
    const PnDisk  *o = &net->grain[net->cell_grain[s]];
    double         nx = 0, ny = 0, area2 = 0, sectors = 0, edge2[3] = {0, 0, 0}, wrap_all = 0, wrap_straightest = 0, theta_min = PETSC_MAX_REAL, cell;
    for (PetscInt k = 0; k < m; k++) {
      const PetscInt g = net->cell_grain[s + k], t_next = net->corner_throat_next[s + k];
      const PnDisk  *c = &net->grain[g], *n = &net->grain[net->cell_grain[s + PnCornerNext(k, m)]];
      double         tnx, tny, tpx, tpy, theta;
      nx += c->x;
      ny += c->y;
      area2 += (c->x - o->x) * (n->y - o->y) - (c->y - o->y) * (n->x - o->x);
      if (m == 3) edge2[(k + 2) % 3] = PetscSqr(n->x - c->x) + PetscSqr(n->y - c->y); /* the edge opposite corner k + 2 */
      /* the angle from t_next ccw to t_prev, in (-pi, pi]: from the
       * throats' angles, one arctangent per throat instead of one per corner */
      theta = direction_from(net, net->corner_throat_next[s + PnCornerPrev(k, m)], g, &tpx, &tpy);
      theta -= direction_from(net, t_next, g, &tnx, &tny);
      if (theta > PETSC_PI) theta -= 2 * PETSC_PI;
      else if (theta <= -PETSC_PI) theta += 2 * PETSC_PI;
      sectors += 0.5 * c->r * c->r * theta;
      if (theta < 0) wrap_all += PETSC_PI * c->r * c->r;
      if (theta < theta_min) theta_min = theta, wrap_straightest = PETSC_PI * c->r * c->r;
      /* Pressure on the arc from direction t_next ccw to t_prev:
       * -p h r * integral of the outward normal = -p h r (tp_y - tn_y, tn_x - tp_x).
       * Neighbouring cells share the throat directions exactly, so around an
       * interior grain these sum to zero to round-off. */
      net->corner_force[2 * (s + k)]     = -c->r * (tpy - tny);
      net->corner_force[2 * (s + k) + 1] = -c->r * (tnx - tpx);
    }
    /* A corner that turned past straight keeps its angle continuous, above
     * pi. In a triangle inverted by its corner passing the opposite edge
     * (a hull sliver, until the update drops it) that is the straightest
     * corner only: the other two close to angles just below zero, so the
     * angles still sum to pi and the area passes through zero smoothly. */
    sectors += m == 3 && area2 < 0 ? wrap_straightest : wrap_all;
    /* a grain reaches past the opposite edge only if its distance to it,
     * |area2| / edge, is below its radius: a test without a square root
     * that spares corner_leak (which decides exactly) nearly every corner */
    for (PetscInt k = 0; k < m && m == 3; k++) {
      const double r = net->grain[net->cell_grain[s + k]].r;
      if (area2 * area2 < (1 + 1e-6) * r * r * edge2[k]) PetscCall(corner_leak(net, p, k));
    }
    net->pore_node[2 * p]     = nx / m;
    net->pore_node[2 * p + 1] = ny / m;
    cell                      = 0.5 * area2 - sectors;
    net->pore_swept[p]        = cell * net->h;
    net->pore_area[p] += cell;
    cells_area += 0.5 * area2;
  }
  apply_leaks(net);
  for (PetscInt p = 0; p < net->npore; p++) {
    if (net->pore_area[p] < min_area) {
      net->pore_area[p] = min_area;
      clamped++;
    }
    net->pore_volume[p] = net->pore_area[p] * net->h;
  }
  if (clamped) PetscCall(PetscInfo(NULL, "%" PetscInt_FMT " pores closed by overlaps were given area %g\n", clamped, min_area));
  exterior_regions(net, cells_area);
  for (PetscInt t = 0; t < net->nthroat; t++) {
    const PnThroat *th = &net->throat[t];
    const double   *np = &net->pore_node[2 * th->p];
    double          L;
    if (th->q >= 0) L = PetscSqrtReal(PetscSqr(np[0] - net->pore_node[2 * th->q]) + PetscSqr(np[1] - net->pore_node[2 * th->q + 1]));
    else {
      /* A hull throat is half of the slot an interior throat would be to
       * the pore's mirror image across the edge: from the node to the
       * edge's line, beyond which lies the open space along the box side.
       * (A slot out to the side made a drained side resist like nearly a
       * whole extra row of throats: Terzaghi's pressures on a lattice then
       * lagged by 2 %.) No shorter than the gap: an opening wider than it
       * is deep resists by its entrance, a slot about as long as wide. */
      const PnDisk *a = &net->grain[th->a];
      const double *u = &net->throat_dir[2 * t];
      L = PetscMax(PetscAbsReal(u[0] * (np[1] - a->y) - u[1] * (np[0] - a->x)), net->throat_gap[t]);
    }
    net->throat_length[t] = PetscMax(L, min_length);
    refresh_conductance(net, t);
  }
  PetscFunctionReturn(0);
}
