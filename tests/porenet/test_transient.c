/* Transient flow in a column of pores against 1D diffusion:
 * a square lattice of two rows gives a row of N square pores, pressure 1
 * at the left face (box side at the first grain column), no flow elsewhere.
 * Each pore i obeys (V/K) dp_i/dt = g (p_{i-1} - 2 p_i + p_{i+1}), a
 * cell-centred discretisation of p_t = D p_xx with D = g s^2 K / V on
 * [0, N s], p(0) = 1, p_x(N s) = 0:
 *   p = 1 - sum_m (2/M) sin(M x / l) exp(-M^2 D t / l^2), M = (2m+1) pi / 2.
 * Expected: first order in dt (backward Euler), second order in 1/N.
 * And the undrained split: its swept-volume gradient against exact swept
 * volumes, its per-step drainage monotone. */
#include <math.h>

#include "testutil.h"
#include "../../porenet/porenet_impl.h"

static double column_exact(double xi, double tau)
{
  double p = 1;
  for (int m = 0; m < 200; m++) {
    const double M = (2 * m + 1) * M_PI / 2;
    p -= 2 / M * sin(M * xi) * exp(-M * M * tau);
  }
  return p;
}

static const double column_r = 1e-4, column_gap = 2e-5;

/* The column of N pores (disks of radius column_r, gaps column_gap),
 * pressure 1 at its left face, no flow elsewhere; its disks in pack. */
static PnNetwork column_network(PetscInt N, PnPack *pack)
{
  PnNetwork net;
  double    box[4];
  OK(PnPackSquare(column_r, column_gap, 2, N + 1, pack));
  box[0] = pack->disk[0].x;
  box[1] = pack->disk[N].x;
  box[2] = 0;
  box[3] = pack->disk[pack->n - 1].y + column_r;
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, pack->n, pack->disk));
  OK(PnNetworkSetBox(net, box));
  OK(PnNetworkSetFromOptions(net));
  net->outer_regions = PETSC_FALSE; /* the discretisation of the cells alone: the box cuts through the end grains */
  OK(PnNetworkSetBoundary(net, PN_SIDE_XMIN, PN_BC_PRESSURE, 1.0));
  OK(PnNetworkSetUp(net));
  assert_int_equal(net->npore, N);
  return net;
}

/* Max error against the exact solution at tau = D t / l^2, and optionally
 * the pressures. */
static double column_error(PetscInt N, PetscInt steps, double tau, double *pout)
{
  const double s = 2 * column_r + column_gap, K = 2.2e9;
  PnPack       pack;
  PnNetwork    net = column_network(N, &pack);
  double       D, dt, err = 0, g = 0;
  const double *p;
  for (PetscInt t = 0; t < net->nthroat; t++)
    if (net->throat[t].q >= 0) g = net->throat_cond[t];
  D  = g * s * s * K / net->pore_volume[0];
  dt = tau * PetscSqr(N * s) / D / steps;
  for (PetscInt k = 0; k < steps; k++) OK(PnNetworkSolveTransient(net, dt));
  OK(PnNetworkGetPressures(net, &p));
  for (PetscInt i = 0; i < N; i++) {
    const double xi = (net->pore_node[2 * i] - net->box[0]) / (N * s);
    err             = PetscMax(err, fabs(p[i] - column_exact(xi, tau)));
  }
  if (pout) OK(PetscArraycpy(pout, p, N));
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
  return err;
}

static void converges_in_column_length(void **state)
{
  double e[3];
  (void)state;
  for (int k = 0; k < 3; k++) e[k] = column_error(10 << k, 4000, 0.1, NULL);
  print_message("column length N = 10, 20, 40: max error %.3g %.3g %.3g, observed order %.2f %.2f\n", e[0], e[1], e[2], log2(e[0] / e[1]),
                log2(e[1] / e[2]));
  /* second order, with the O(dt) part (~1e-5 here) well below */
  assert_true(log2(e[0] / e[1]) > 1.8 && log2(e[1] / e[2]) > 1.8);
  assert_true(e[2] < 1e-3);
}

static void converges_in_dt(void **state)
{
  const PetscInt N = 20, steps[4] = {25, 50, 100, 3200};
  double         p[4][20], e[3];
  (void)state;
  for (int k = 0; k < 4; k++) column_error(N, steps[k], 0.1, p[k]);
  for (int k = 0; k < 3; k++) {
    e[k] = 0;
    for (PetscInt i = 0; i < N; i++) e[k] = PetscMax(e[k], fabs(p[k][i] - p[3][i]));
  }
  print_message("dt halved twice: time error %.3g %.3g %.3g, observed order %.2f %.2f\n", e[0], e[1], e[2], log2(e[0] / e[1]), log2(e[1] / e[2]));
  /* backward Euler: first order (the finest run as reference biases the
   * ratio up by at most 1/32) */
  assert_true(fabs(log2(e[0] / e[1]) - 1) < 0.15 && fabs(log2(e[1] / e[2]) - 1) < 0.15);
}

/* The swept-volume gradient of the undrained split against exact swept
 * volumes: every disk of a random pack moved by eps r in a direction of its
 * own; the first-order change G . dx and the moved cells' exact change
 * differ by a fraction of the change that falls with eps. */
static double swept_gradient_error(double eps)
{
  PnPack        pack;
  PnNetwork     net;
  PnDisk       *moved;
  double       *pred, *V0, err = 0, dmax = 0;
  OK(PnPackRandom(400, 0.5e-4, 1e-4, 0.75, 3, 0.02, &pack));
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, pack.n, pack.disk));
  OK(PnNetworkSetBox(net, pack.box));
  OK(PnNetworkSetUp(net));
  OK(PetscMalloc3(pack.n, &moved, net->npore, &pred, net->npore, &V0));
  for (PetscInt i = 0; i < pack.n; i++) moved[i] = (PnDisk){pack.disk[i].x + eps * pack.disk[i].r * cos(2.4 * i), pack.disk[i].y + eps * pack.disk[i].r * sin(2.4 * i), pack.disk[i].r};
  OK(PnNetworkGetLinearSweptChange(net, moved, pred));
  OK(PetscArraycpy(V0, net->pore_swept, net->npore));
  {
    PnUpdateInfo info;
    OK(PnNetworkUpdate(net, moved, &info));
    assert_false(info.rebuilt); /* same cells: the exact volumes are of the same pores */
  }
  for (PetscInt i = 0; i < net->npore; i++) {
    dmax = PetscMax(dmax, fabs(net->pore_swept[i] - V0[i]));
    err  = PetscMax(err, fabs(pred[i] - (net->pore_swept[i] - V0[i])));
  }
  OK(PetscFree3(moved, pred, V0));
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
  return err / dmax;
}

static void swept_gradient_is_exact_to_first_order(void **state)
{
  const double e1 = swept_gradient_error(1e-3), e2 = swept_gradient_error(1e-4);
  (void)state;
  print_message("swept volumes, disks moved by 1e-3 r: first-order error %.3g of the largest change; by 1e-4 r: %.3g\n", e1, e2);
  assert_true(e1 < 10 * 1e-3 && e2 < 10 * 1e-4);
  assert_true(e2 < 0.2 * e1); /* falls with eps */
}

/* The split's per-step drainage on a rigid network (the column of
 * column_error, pressure 1 at its left face): monotone, never above the
 * held pressure nor below 0, and after many steps at the steady state;
 * with one sweep per step the brine it makes is one step's flux of the
 * whole pressure change, dt sum g (|dp_p| + |dp_q|) over the throats,
 * and with more sweeps less. */
static void undrained_steps(PetscInt sweeps)
{
  const PetscInt N = 16;
  PnPack         pack;
  PnNetwork      net = column_network(N, &pack);
  double         worst = 0, lo = 0, hi = 0, W0, O0, W, O, bound = 0;
  const double  *p;
  net->split_sweeps = sweeps;
  OK(PnNetworkGetBrineVolume(net, &W0, &O0));
  for (int k = 0; k < 20000; k++) {
    OK(PnNetworkStepUndrained(net, pack.disk, 1e-3, &p));
    for (PetscInt i = 0; i < N; i++) lo = PetscMin(lo, p[i]), hi = PetscMax(hi, p[i]);
  }
  for (PetscInt i = 0; i < N; i++) worst = PetscMax(worst, fabs(p[i] - 1));
  OK(PnNetworkCommitUndrained(net));
  OK(PnNetworkGetBrineVolume(net, &W, &O));
  for (PetscInt t = 0; t < net->nthroat; t++)
    if (net->throat[t].q >= 0) bound += 1e-3 * net->throat_cond[t] * (fabs(p[net->throat[t].p]) + fabs(p[net->throat[t].q])); /* from 0 */
  print_message("20000 undrained-split steps of %d sweeps on a rigid %d-pore column: pressures in [%g, %g], %.2e from the steady state; brine in + out changed by %.3g of one step's flux change\n", (int)sweeps, (int)N, lo, hi, worst, (W + O - W0 - O0) / bound);
  assert_true(fabs(W + O - W0 - O0) <= bound * (1 + 1e-9));
  assert_true(lo >= 0 && hi <= 1 + 1e-15);
  assert_true(worst < 1e-6);
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

static void undrained_steps_drain_monotonically(void **state)
{
  (void)state;
  undrained_steps(1);
  undrained_steps(4);
}

/* A dry pocket: three disks overlapping so far that their cell's swept
 * volume (the triangle less the half disk of sectors in it) is negative,
 * every throat closed (bond-gated flow, overlapping grains). Its swept
 * volume changes as a grain moves; over the little capacity the lenses
 * leave, K_f dV / V would be a pressure of tens of MPa per step. It holds
 * no brine to pressurise: it keeps its pressure and its record of brine. */
static void dry_pocket_keeps_its_pressure(void **state)
{
  const double s = 1.8; /* centre distance of unit disks: lenses 0.2 deep */
  PnDisk       disk[3] = {{0, 0, 1}, {s, 0, 1}, {s / 2, s * sqrt(3.0) / 2, 1}};
  PnNetwork    net;
  double       held;
  (void)state;
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, 3, disk));
  OK(PnNetworkSetConductanceModel(net, "bond-gated"));
  OK(PnNetworkSetFluid(net, 1e-3, 2.2e9));
  OK(PnNetworkSetUp(net));
  assert_int_equal(net->npore, 1);
  assert_true(net->pore_swept[0] < 0 && net->pore_volume[0] > 0);
  OK(PnNetworkSolveTransient(net, 1e-6));
  {
    const double p_trapped = 5e4; /* what it held when it went dry */
    OK(PnNetworkSetPressures(net, &p_trapped));
  }
  held = PnBrineHeld(net, 0);
  for (int k = 1; k <= 4; k++) {
    const double p0 = net->pressure[0], v0 = net->pore_swept[0];
    disk[2].y += (k % 2 ? 1 : -1) * 1e-3; /* back and forth */
    OK(PnNetworkUpdate(net, disk, NULL));
    OK(PnNetworkSolveTransient(net, 1e-6));
    print_message("dry pocket, step %d: swept volume %.6g -> %.6g (capacity %.3g), K_f dV / V %.3g Pa; pressure %.3g -> %.3g Pa\n", k, v0, net->pore_swept[0],
                  net->pore_volume[0], 2.2e9 * (net->pore_swept[0] - v0) / net->pore_volume[0], p0, net->pressure[0]);
    assert_true(net->pore_swept[0] != v0);
    assert_true(net->pressure[0] == p0 && p0 == 5e4);
    assert_true(PnBrineHeld(net, 0) == held);
  }
  /* and between solves, stepped by the undrained split */
  for (int k = 1; k <= 4; k++) {
    const double *p;
    disk[2].y += (k % 2 ? 1 : -1) * 1e-3;
    OK(PnNetworkStepUndrained(net, disk, 1e-7, &p));
    assert_true(p[0] == 5e4);
  }
  OK(PnNetworkCommitUndrained(net));
  assert_true(net->pressure[0] == 5e4 && PnBrineHeld(net, 0) == held);
  OK(PnNetworkDestroy(&net));
}

int main(int argc, char **argv)
{
  const struct CMUnitTest tests[] = {cmocka_unit_test(converges_in_column_length), cmocka_unit_test(converges_in_dt),
                                     cmocka_unit_test(swept_gradient_is_exact_to_first_order),
                                     cmocka_unit_test(undrained_steps_drain_monotonically), cmocka_unit_test(dry_pocket_keeps_its_pressure)};
  return RUN(tests);
}
