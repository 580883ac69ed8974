/* Triangulation, geometry and forces; degenerate and invalid input. */
#include <math.h>
#include <gsl/gsl_rng.h>

#include "testutil.h"
#include "../../porenet/porenet_impl.h"

/* A square lattice is co-circular everywhere: every pore must be one whole
 * square, with area s^2 - pi r^2. */
static void square_lattice_cells(void **state)
{
  PnPack    pack;
  PnNetwork net;
  const double r = 1.0, gap = 0.25, s = 2 * r + gap;
  (void)state;
  OK(PnPackSquare(r, gap, 6, 7, &pack));
  net = network_on(&pack);
  OK(PnNetworkSetUp(net));
  assert_int_equal(net->npore, 5 * 6);
  for (PetscInt p = 0; p < net->npore; p++) {
    assert_int_equal(net->cell_ptr[p + 1] - net->cell_ptr[p], 4);
    assert_true(fabs(net->pore_area[p] - (s * s - M_PI * r * r)) < 1e-12 * s * s);
  }
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

/* Triangular lattice: all cells are equilateral triangles of area
 * sqrt(3)/4 s^2 - pi r^2 / 2. */
static void triangular_lattice_cells(void **state)
{
  PnPack    pack;
  PnNetwork net;
  const double r = 1.0, gap = 2.0 / 11, s = 2 * r + gap;
  (void)state;
  OK(PnPackTriangular(r, gap, 8, 9, &pack));
  net = network_on(&pack);
  OK(PnNetworkSetUp(net));
  assert_true(net->npore > 0);
  for (PetscInt p = 0; p < net->npore; p++) {
    assert_int_equal(net->cell_ptr[p + 1] - net->cell_ptr[p], 3);
    assert_true(fabs(net->pore_area[p] - (sqrt(3.0) / 4 * s * s - M_PI * r * r / 2)) < 1e-12 * s * s);
  }
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

/* Two overlapping unit disks in a pore: the half-lens inside the cell is
 * added back once. Three disks, pairwise distance d < 2. */
static void overlap_correction(void **state)
{
  const double d = 1.9, r = 1.0;
  PnDisk       disk[3] = {{0, 0, r}, {d, 0, r}, {d / 2, d * sqrt(3.0) / 2, r}};
  PnNetwork    net;
  double       lens, area;
  (void)state;
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, 3, disk));
  OK(PnNetworkSetUp(net));
  assert_int_equal(net->npore, 1);
  lens = 2 * r * r * acos(d / (2 * r)) - 0.5 * d * sqrt(4 * r * r - d * d);
  area = sqrt(3.0) / 4 * d * d - M_PI * r * r / 2 + 3 * lens / 2;
  assert_true(fabs(net->pore_area[0] - area) < 1e-12);
  OK(PnNetworkDestroy(&net));
}

/* Uniform pressure: the arcs around every grain close, the outer arcs of
 * boundary grains included (they face the fluid between hull and box side
 * at the side's pressure, or the hull pore's when the side is closed), so
 * the net force is zero to round-off (relative to p h r): with closed sides
 * and with every side held at the same pressure. */
static void uniform_pressure_zero_force(void **state)
{
  PnPack    pack;
  PnNetwork net;
  double   *f, *p, scale;
  (void)state;
  OK(PnPackRandom(3000, 0.5e-4, 1e-4, 0.78, 7, 0.02, &pack));
  net = network_on(&pack);
  OK(PnNetworkSetUp(net));
  OK(PetscMalloc2(2 * pack.n, &f, net->npore, &p));
  for (PetscInt i = 0; i < net->npore; i++) p[i] = 1.0e5;
  OK(PnNetworkSetPressures(net, p));
  scale = 1.0e5 * net->h * 1e-4;
  for (int held = 0; held < 2; held++) {
    double worst = 0;
    for (int s = 0; s < PN_NSIDES && held; s++) OK(PnNetworkSetBoundary(net, (PnSide)s, PN_BC_PRESSURE, 1.0e5));
    OK(PnNetworkComputeForces(net, f));
    for (PetscInt i = 0; i < pack.n; i++) worst = PetscMax(worst, hypot(f[2 * i], f[2 * i + 1]));
    print_message("uniform pressure, sides %s: largest net force on a grain %.3g of p h r\n", held ? "held at p" : "closed", worst / scale);
    assert_true(worst < 1e-12 * scale);
  }
  OK(PetscFree2(f, p));
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

/* Grains keep their volume, and the hull pores own the space out to the
 * box: when the box and the grain centres are squeezed affinely (angles
 * kept, overlaps growing) the swept volumes change by the change of the box
 * exactly, while the exact pore volume loses less (the growing lenses hand
 * it solid area that a real, deformed grain would not). */
static void swept_volume_follows_bulk(void **state)
{
  PnPack        pack;
  PnNetwork     net;
  PnDisk       *moved;
  const double  f = 0.98;
  double        swept0 = 0, swept1 = 0, exact0 = 0, exact1 = 0, box[4], box_area;
  const double *v;
  (void)state;
  OK(PnPackRandom(1000, 0.5e-4, 1e-4, 0.8, 3, 0.02, &pack));
  net = network_on(&pack);
  net->outer_regions = PETSC_TRUE;
  OK(PnNetworkSetUp(net));
  for (PetscInt i = 0; i < net->npore; i++) {
    swept0 += net->pore_swept[i];
    exact0 += net->pore_volume[i];
  }
  box_area = (net->box[1] - net->box[0]) * (net->box[3] - net->box[2]);
  for (int k = 0; k < 4; k++) box[k] = f * net->box[k];
  OK(PetscMalloc1(pack.n, &moved));
  for (PetscInt i = 0; i < pack.n; i++) moved[i] = (PnDisk){f * pack.disk[i].x, f * pack.disk[i].y, pack.disk[i].r};
  OK(PnNetworkSetBox(net, box));
  OK(PnNetworkUpdate(net, moved, NULL));
  OK(PnNetworkGetSweptVolumes(net, &v));
  for (PetscInt i = 0; i < net->npore; i++) {
    swept1 += v[i];
    exact1 += net->pore_volume[i];
  }
  print_message("affine squeeze: swept change %.6g, box change %.6g, exact change %.6g (m^3)\n", swept1 - swept0, (f * f - 1) * box_area * net->h, exact1 - exact0);
  assert_true(fabs((swept1 - swept0) - (f * f - 1) * box_area * net->h) < 1e-9 * fabs(swept1 - swept0));
  assert_true(exact1 - exact0 > swept1 - swept0); /* the lenses grew */
  OK(PetscFree(moved));
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

/* A grain at the edge of one pore gets F = p h 2 r sin(theta/2) toward its
 * centre; theta = 60 degrees in an equilateral cell. The box sides are held
 * at zero pressure, so the outer arcs carry none. */
static void single_pore_force(void **state)
{
  const double d = 2.5, r = 1.0, p = 3.0, h = 0.5;
  PnDisk       disk[3] = {{0, 0, r}, {d, 0, r}, {d / 2, d * sqrt(3.0) / 2, r}};
  PnNetwork    net;
  double       f[6], press = p;
  (void)state;
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, 3, disk));
  OK(PnNetworkSetThickness(net, h));
  for (int s = 0; s < PN_NSIDES; s++) OK(PnNetworkSetBoundary(net, (PnSide)s, PN_BC_PRESSURE, 0));
  OK(PnNetworkSetUp(net));
  OK(PnNetworkSetPressures(net, &press));
  OK(PnNetworkComputeForces(net, f));
  /* grain 0: toward its centre, i.e. along -(cos 30, sin 30) */
  assert_true(fabs(f[0] + p * h * 2 * r * sin(M_PI / 6) * cos(M_PI / 6)) < 1e-12);
  assert_true(fabs(f[1] + p * h * 2 * r * sin(M_PI / 6) * sin(M_PI / 6)) < 1e-12);
  OK(PnNetworkDestroy(&net));
}

/* A sliver A-B-C: B just inside the edge A-C reaches past it, beyond the
 * hull (across = 0) or into the cell A-C-E (across = 1). Each pore's swept
 * area is its cell less the grain area inside it, by sampling (no overlaps
 * here, so that is the exact pore space), where whole sectors would give
 * the sliver about -pi r^2 / 2. B's force is the pressure on its arc of
 * the region each part lies in (the sliver at 2, the cell across at 0.5,
 * the held sides and the other pores at 0), also by sampling; and the
 * linear swept change of a small move of B is the exact one to second
 * order, the cell across included. */
static double sampled_pore_space(const PnDisk *disk, int n, const PnDisk *c[3], double eps)
{
  double area = 0, xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (int k = 0; k < 3; k++) xmin = PetscMin(xmin, c[k]->x), xmax = PetscMax(xmax, c[k]->x), ymin = PetscMin(ymin, c[k]->y), ymax = PetscMax(ymax, c[k]->y);
  for (double x = xmin + eps / 2; x < xmax; x += eps)
    for (double y = ymin + eps / 2; y < ymax; y += eps) {
      PetscBool in = PETSC_TRUE;
      for (int k = 0; k < 3 && in; k++) {
        const PnDisk *a = c[k], *b = c[(k + 1) % 3];
        if ((b->x - a->x) * (y - a->y) - (b->y - a->y) * (x - a->x) < 0) in = PETSC_FALSE;
      }
      for (int g = 0; g < n && in; g++)
        if (PetscSqr(x - disk[g].x) + PetscSqr(y - disk[g].y) < disk[g].r * disk[g].r) in = PETSC_FALSE;
      area += in ? eps * eps : 0;
    }
  return area;
}

static void sliver_case(int across)
{
  const double r = 1.0, P = 2.0, P_across = 0.5, eps = 2e-3, move = 1e-4;
  PnDisk       disk[5] = {{-2.2, 0, r}, {0, -0.6, r}, {2.2, 0, r}, {0, -2.8, r}, {0, 8.6, r}}, moved[5];
  const int    n = across ? 5 : 4;
  PnNetwork    net;
  double       press[4], f[10], fb[2] = {0, 0}, dV[4], V0[4];
  PetscInt     sliver = -1, beyond = -1;
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, n, disk));
  for (int s = 0; s < PN_NSIDES; s++) OK(PnNetworkSetBoundary(net, (PnSide)s, PN_BC_PRESSURE, 0));
  net->hull_max_gap = 10; /* keep the thin hull cells */
  OK(PnNetworkSetUp(net));
  assert_int_equal(net->npore, 3 + across);
  for (PetscInt p = 0; p < net->npore; p++) {
    const PnDisk *c[3];
    double        sampled;
    int           on_line = 0;
    for (int k = 0; k < 3; k++) {
      c[k] = &disk[net->cell_grain[net->cell_ptr[p] + k]];
      on_line += c[k]->y == 0;
    }
    sampled = sampled_pore_space(disk, n, c, eps);
    print_message("pore %d: swept area %.5f, cell less grains by sampling %.5f\n", (int)p, net->pore_swept[p] / net->h, sampled);
    assert_true(fabs(net->pore_swept[p] / net->h - sampled) < 5 * eps);
    for (int k = 0; k < 3; k++)
      if (on_line == 2 && c[k] == &disk[1]) sliver = p;
      else if (on_line == 2 && c[k] == &disk[4]) beyond = p;
  }
  assert_true(sliver >= 0 && (beyond >= 0) == across);
  for (PetscInt p = 0; p < net->npore; p++) press[p] = p == sliver ? P : p == beyond ? P_across : 0;
  OK(PnNetworkSetPressures(net, press));
  OK(PnNetworkComputeForces(net, f));
  for (int k = 0; k < 200000; k++) {
    const double a = 2 * M_PI * (k + 0.5) / 200000, x = disk[1].x + r * cos(a), y = disk[1].y + r * sin(a), ds = 2 * M_PI * r / 200000;
    const double toA = (disk[0].x - disk[1].x) * (y - disk[1].y) - (disk[0].y - disk[1].y) * (x - disk[1].x);
    const double toC = (disk[2].x - disk[1].x) * (y - disk[1].y) - (disk[2].y - disk[1].y) * (x - disk[1].x);
    const double p   = y > 0 ? (across ? P_across : 0) : toA <= 0 && toC >= 0 ? P : 0;
    fb[0] -= p * net->h * cos(a) * ds;
    fb[1] -= p * net->h * sin(a) * ds;
  }
  print_message("force on the sliver's middle grain: (%.6f, %.6f), by sampling its arc (%.6f, %.6f)\n", f[2], f[3], fb[0], fb[1]);
  assert_true(fabs(f[2] - fb[0]) < 1e-4 && fabs(f[3] - fb[1]) < 1e-4);
  for (int g = 0; g < n; g++) moved[g] = disk[g];
  moved[1].x += 0.6 * move, moved[1].y += 0.8 * move;
  OK(PnNetworkGetLinearSweptChange(net, moved, dV));
  OK(PetscArraycpy(V0, net->pore_swept, net->npore));
  OK(PnNetworkUpdate(net, moved, NULL));
  for (PetscInt p = 0; p < net->npore; p++) {
    print_message("pore %d: swept change %.6e, linear %.6e\n", (int)p, net->pore_swept[p] - V0[p], dV[p]);
    assert_true(fabs(dV[p] - (net->pore_swept[p] - V0[p])) < 10 * move * move * net->h);
  }
  OK(PnNetworkDestroy(&net));
}

/* C, small, moves along the line A-C into B's disk (|BC| from 1.0058 to
 * 0.9962 r): the part of B past the edge is clipped at C, so the sliver's
 * swept area changes by about the move (0.0125), where dropping the part
 * once C is inside would jump by the whole segment, r^2 acos(0.6) - 0.48 =
 * 0.45 r^2. */
static void sliver_clipped(void)
{
  PnDisk       disk[4] = {{-2.2, 0, 1}, {0, -0.6, 1}, {0.8077, 0, 0.3}, {0, -2.8, 1}};
  PnNetwork    net;
  PnUpdateInfo info;
  double       before[3];
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, 4, disk));
  net->hull_max_gap = 10;
  OK(PnNetworkSetUp(net));
  assert_int_equal(net->npore, 3);
  OK(PetscArraycpy(before, net->pore_swept, 3));
  disk[2].x = 0.7952;
  OK(PnNetworkUpdate(net, disk, &info));
  assert_false(info.rebuilt);
  for (PetscInt p = 0; p < 3; p++) {
    print_message("C into B's disk: pore %d swept area %.5f -> %.5f\n", (int)p, before[p] / net->h, net->pore_swept[p] / net->h);
    assert_true(fabs(net->pore_swept[p] - before[p]) < 0.03 * net->h);
  }
  OK(PnNetworkDestroy(&net));
}

/* B of the hull sliver A-B-C crosses the hull edge A-C. The geometry of
 * the cells as they are passes through the inversion continuously (the
 * sliver's swept area 2e-4 -> 0 -> -2e-4 r^2 for B from 0.001 r inside to
 * 0.001 r past): a wrapped angle of A or C would jump it by -2 pi r^2 in
 * a cell inverted by round-off, which the repair accepts. An update with
 * B 0.001 r past drops the cell, as a fresh triangulation would have it
 * (B on the hull), without one; the other two pores keep their state. */
static void sliver_inverted(void)
{
  PnDisk       disk[4] = {{-2.2, 0, 1}, {0, -0.001, 1}, {2.2, 0, 1}, {0, -2.8, 1}};
  PnNetwork    net;
  PnUpdateInfo info;
  double       last = 0;
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, 4, disk));
  net->hull_max_gap = 10;
  net->hull_sliver  = 0; /* keep the sliver the build would peel */
  OK(PnNetworkSetUp(net));
  assert_int_equal(net->npore, 3);
  for (int k = 0; k <= 10; k++) {
    PetscInt sliver = -1;
    net->grain[1].y = -0.001 + 2e-4 * k;
    OK(PnNetworkComputeGeometry(net));
    for (PetscInt p = 0; p < 3; p++)
      if (fabs(net->pore_swept[p]) < 0.01 * net->h) sliver = p;
    assert_true(sliver >= 0);
    print_message("B at y = %+.4f r: sliver swept area %+.6f r^2\n", net->grain[1].y, net->pore_swept[sliver] / net->h);
    if (k) assert_true(fabs(net->pore_swept[sliver] - last + 0.2 * 2e-4 * net->h) < 1e-6 * net->h); /* 0.2 r per r moved, by hand: the triangle, 4.4 r d / 2, less B's chord strip, 2 r d */
    last = net->pore_swept[sliver];
  }
  disk[1].y = 0.001;
  OK(PnNetworkUpdate(net, disk, &info));
  assert_true(info.rebuilt && !info.retriangulated);
  assert_int_equal(info.dropped, 1);
  assert_int_equal(net->npore, 2);
  assert_int_equal(info.pores_kept, 2);
  OK(PnNetworkDestroy(&net));
}

/* The same sliver with B within 0.01 r of the hull edge A-C (0.001 and
 * 0.005 r inside) is peeled by the build, at 0.02 r it is kept; once
 * peeled, B passing the edge changes no cell: the update keeps the
 * pattern (no rebuild, no drop). */
static void sliver_peeled(void)
{
  const double depth[3] = {0.001, 0.005, 0.02};
  for (int c = 0; c < 3; c++) {
    PnDisk       disk[4] = {{-2.2, 0, 1}, {0, -depth[c], 1}, {2.2, 0, 1}, {0, -2.8, 1}};
    PnNetwork    net;
    PnUpdateInfo info;
    OK(PnNetworkCreate(&net));
    OK(PnNetworkSetDisks(net, 4, disk));
    net->hull_max_gap = 10;
    OK(PnNetworkSetUp(net));
    print_message("B %.3f r inside the hull edge: %d pores\n", depth[c], (int)net->npore);
    assert_int_equal(net->npore, depth[c] < 0.01 ? 2 : 3);
    if (c == 0) {
      disk[1].y = 0.001;
      OK(PnNetworkUpdate(net, disk, &info));
      assert_false(info.rebuilt);
      assert_int_equal(info.dropped, 0);
      assert_int_equal(net->npore, 2);
    }
    OK(PnNetworkDestroy(&net));
  }
}

/* A drop and a flip in one update: the flipped pair shares what it held,
 * and only the dropped sliver's brine moves, to the pores that share a
 * grain with it. The sliver of sliver_inverted, and far from it a quad
 * E F G H whose diagonal flips when F moves away from H. */
static void sliver_dropped_with_flips(void)
{
  PnDisk       disk[8] = {{-2.2, 0, 1}, {0, -0.001, 1}, {2.2, 0, 1}, {0, -2.8, 1}, {8, -1.5, 1}, {10.5, -3.2, 1}, {13, -1.5, 1}, {10.5, 0, 1}};
  const double box[4]  = {-4, 15, -8, 2};
  PnNetwork    net;
  PnUpdateInfo info;
  double       held[8], flipped = 0, total = 0, sliver = 0, gained = 0;
  PetscInt     n0, is_sliver[8];
  PetscBool    kept_old[8] = {PETSC_FALSE};
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, 8, disk));
  OK(PnNetworkSetBox(net, box));
  net->hull_max_gap = 100;
  net->hull_sliver  = 0;
  OK(PnNetworkSetUp(net));
  n0 = net->npore;
  assert_int_equal(n0, 8);
  for (PetscInt p = 0; p < n0; p++) {
    net->volume_prev[p] = 1 + p; /* brine held, each pore its own */
    held[p]             = PnBrineHeld(net, p);
    is_sliver[p]        = fabs(net->pore_swept[p]) < 0.01 * net->h;
    total += held[p];
  }
  disk[1].y = 0.001;
  disk[5].y = -6;
  OK(PnNetworkUpdate(net, disk, &info));
  assert_true(info.rebuilt && !info.retriangulated);
  assert_int_equal(info.flips, 1);
  assert_int_equal(info.dropped, 1);
  assert_int_equal(net->npore, n0 - 1);
  assert_int_equal(info.pores_new, 2);
  assert_int_equal(info.pores_kept, n0 - 3);
  for (PetscInt i = 0; i < net->npore; i++) {
    const PetscInt o = net->pore_origin[i];
    if (o < 0) flipped += PnBrineHeld(net, i);
    else {
      PetscBool near = PETSC_FALSE;
      kept_old[o] = PETSC_TRUE;
      for (PetscInt k = net->cell_ptr[i]; k < net->cell_ptr[i + 1]; k++) near = near || net->cell_grain[k] <= 2;
      /* only the pores around the sliver take its brine */
      if (!near) assert_true(PnBrineHeld(net, i) == held[o]);
      gained += PnBrineHeld(net, i) - held[o];
    }
    total -= PnBrineHeld(net, i);
  }
  for (PetscInt p = 0; p < n0; p++)
    if (!kept_old[p]) {
      if (is_sliver[p]) sliver += held[p];
      else flipped -= held[p];
    }
  print_message("drop with a flip: the flipped pair holds %.3g more than before, the pores around the sliver gained %.6g of its %.6g, total changed by %.3g\n", flipped, gained,
                sliver, total);
  assert_true(fabs(flipped) < 1e-12 && fabs(gained - sliver) < 1e-12 && fabs(total) < 1e-12);
  OK(PnNetworkDestroy(&net));
}

static void sliver_cell(void **state)
{
  (void)state;
  sliver_case(0);
  sliver_case(1);
  sliver_clipped();
  sliver_inverted();
  sliver_peeled();
  sliver_dropped_with_flips();
}

static PetscErrorCode setup_disks(PetscInt n, const PnDisk *d)
{
  PnNetwork      net;
  PetscErrorCode e;
  PetscFunctionBeginUser;
  PetscCall(PnNetworkCreate(&net));
  e = PnNetworkSetDisks(net, n, d);
  if (!e) e = PnNetworkSetUp(net);
  PetscCall(PnNetworkDestroy(&net));
  return e;
}

static void degenerate_input(void **state)
{
  PnDisk collinear[5] = {{0, 0, 1}, {2, 0, 1}, {4, 0, 1}, {6, 0, 1}, {8, 0, 1}};
  PnDisk duplicate[4] = {{0, 0, 1}, {3, 0, 1}, {0, 3, 1}, {3, 0, 1}};
  PnDisk one[1]       = {{0, 0, 1}};
  PnDisk bad_r[3]     = {{0, 0, 1}, {3, 0, -1}, {0, 3, 1}};
  PnDisk nan_r[3]     = {{0, 0, 1}, {3, 0, NAN}, {0, 3, 1}};
  PnDisk nan_x[3]     = {{0, 0, 1}, {NAN, 0, 1}, {0, 3, 1}};
  PnDisk touching[4]  = {{0, 0, 1}, {2, 0, 1}, {1, sqrt(3.0), 1}, {3, sqrt(3.0), 1}};
  PnDisk cocircular[4] = {{0, 0, 1}, {3, 0, 1}, {3, 3, 1}, {0, 3, 1}};
  (void)state;
  FAILS(setup_disks(5, collinear));
  FAILS(setup_disks(4, duplicate));
  FAILS(setup_disks(1, one));
  FAILS(setup_disks(0, one));
  FAILS(setup_disks(3, bad_r));
  FAILS(setup_disks(3, nan_r));
  FAILS(setup_disks(3, nan_x));
  OK(setup_disks(4, touching));
  OK(setup_disks(4, cocircular));
}

/* The inlined arctangent against libm's over every octant, across 40
 * decades of |y / x| (throat directions range from grains nearly in line
 * to nearly across), at the axes with either zero's sign, the diagonals
 * and the ends of its intervals, and on what it hands to libm: within 4
 * units in the last place of the answer (the spacing of doubles in its
 * binade), libm's being within 1, with the same sign and NaN where libm's
 * is. */
static void atan2_matches_libm(void **state)
{
  const double edge[][2] = {{0, 1}, {-0.0, 1}, {0, -1}, {-0.0, -1}, {1, 0}, {1, -0.0}, {-1, 0}, {-1, -0.0}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1},
                            {0.098491403357164253, 1}, {0.30334668360734239, 1}, {-0.53451113595079159, -1}, {1, 0.82067879082866024}, {0.82067879082866024, -1}, {1e-300, 1}, {1, 1e-300},
                            {0, 0}, {-0.0, -0.0}, {1e-310, 1e-310}, {0.9e308, 1e308}, {1, INFINITY}, {-INFINITY, 1}, {NAN, 1}, {1, NAN}};
  const int    nedge   = (int)(sizeof(edge) / sizeof(edge[0]));
  double       worst   = 0;
  gsl_rng     *rng     = gsl_rng_alloc(gsl_rng_mt19937);
  (void)state;
  gsl_rng_set(rng, 12345);
  for (int i = 0; i < 2000000 + nedge; i++) {
    double y, x, want, got, ulp;
    if (i < nedge) y = edge[i][0], x = edge[i][1];
    else {
      double v[3];
      for (int k = 0; k < 3; k++) v[k] = gsl_rng_uniform(rng);
      x = 2 * v[0] - 1;
      y = (2 * v[1] - 1) * pow(10, 40 * v[2] - 20);
      if (i % 2) x = y, y = 2 * v[0] - 1; /* both sides of the diagonal */
    }
    want = atan2(y, x);
    got  = PnAtan2(y, x);
    if (isnan(want) || want == 0) {
      if (isnan(want) != isnan(got) || (!isnan(want) && (got != 0 || signbit(got) != signbit(want)))) fail_msg("atan2(%g, %g) = %g, libm %g", y, x, got, want);
      continue;
    }
    ulp   = ldexp(1.0, ilogb(want) - 52);
    worst = fmax(worst, fabs(got - want) / ulp);
    if (fabs(got - want) > 4 * ulp || signbit(got) != signbit(want)) fail_msg("atan2(%.17g, %.17g) = %.17g, libm %.17g", y, x, got, want);
  }
  gsl_rng_free(rng);
  print_message("inlined atan2: worst %.2f units in the last place of libm's\n", worst);
}

int main(int argc, char **argv)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(square_lattice_cells), cmocka_unit_test(triangular_lattice_cells), cmocka_unit_test(overlap_correction),
    cmocka_unit_test(uniform_pressure_zero_force), cmocka_unit_test(single_pore_force), cmocka_unit_test(sliver_cell), cmocka_unit_test(swept_volume_follows_bulk), cmocka_unit_test(degenerate_input),
    cmocka_unit_test(atan2_matches_libm),
  };
  return RUN(tests);
}
