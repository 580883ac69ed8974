/* Steady flow: closed-form lattice permeability, mass conservation,
 * scaling and symmetry, sealed clusters, extreme conductance contrast. */
#include <math.h>

#include "testutil.h"
#include "../../porenet/porenet_impl.h"

static const double rtol = 1e-10; /* the default -ksp_rtol */

static void permeability_of(const PnPack *pack, double *kx, double *ky)
{
  PnNetwork net = network_on(pack);
  OK(PnNetworkSetUp(net));
  OK(PnNetworkPermeability(net, kx, ky));
  OK(PnNetworkDestroy(&net));
}

/* Square lattice, spacing s, gap a (> a_res): every interior throat is a
 * slot of width a and length s; hull throats run from the node to the box
 * side, s/2 + r. A row of pores across x is a series of throats adding up
 * to the box width Lx, and the R - 1 rows are in parallel:
 *   Q = (R - 1) h a^3 dp / (12 mu Lx)  =>  kx = (R - 1) a^3 / (12 Ly). */
static void square_lattice_closed_form(void **state)
{
  const double r = 1e-4, a = 2e-5, s = 2 * r + a;
  const PetscInt R = 7, C = 11;
  const double Lx = (C - 1) * s + 2 * r, Ly = (R - 1) * s + 2 * r;
  PnPack pack;
  double kx, ky, kx_hand = (R - 1) * a * a * a / (12 * Ly), ky_hand = (C - 1) * a * a * a / (12 * Lx);
  (void)state;
  OK(PnPackSquare(r, a, R, C, &pack));
  permeability_of(&pack, &kx, &ky);
  print_message("square lattice: kx %.12g (hand %.12g), ky %.12g (hand %.12g)\n", kx, kx_hand, ky, ky_hand);
  assert_true(fabs(kx / kx_hand - 1) < 1e-8);
  assert_true(fabs(ky / ky_hand - 1) < 1e-8);
  OK(PnPackFree(&pack));
  /* and a square sample of it is isotropic */
  OK(PnPackSquare(r, a, 9, 9, &pack));
  permeability_of(&pack, &kx, &ky);
  assert_true(fabs(kx / ky - 1) < 1e-8);
  OK(PnPackFree(&pack));
}

/* Scaling every length by lambda scales k by lambda^2, exactly. */
static void permeability_scales_as_d2(void **state)
{
  const double lambda = 3.0;
  PnPack       pack;
  double       kx, ky, kx2, ky2;
  (void)state;
  OK(PnPackRandom(1500, 5e-5, 1e-4, 0.75, 3, 0.02, &pack));
  permeability_of(&pack, &kx, &ky);
  for (PetscInt i = 0; i < pack.n; i++) {
    pack.disk[i].x *= lambda;
    pack.disk[i].y *= lambda;
    pack.disk[i].r *= lambda;
  }
  for (int k = 0; k < 4; k++) pack.box[k] *= lambda;
  permeability_of(&pack, &kx2, &ky2);
  assert_true(fabs(kx2 / (lambda * lambda * kx) - 1) < 1e-8);
  assert_true(fabs(ky2 / (lambda * lambda * ky) - 1) < 1e-8);
  OK(PnPackFree(&pack));
}

/* Rotating the pack by 90 degrees swaps kx and ky. */
static void rotation_swaps_kx_ky(void **state)
{
  PnPack pack;
  double kx, ky, kx2, ky2, box[4];
  (void)state;
  OK(PnPackRandom(1500, 5e-5, 1e-4, 0.75, 5, 0.02, &pack));
  permeability_of(&pack, &kx, &ky);
  for (PetscInt i = 0; i < pack.n; i++) {
    double x       = pack.disk[i].x;
    pack.disk[i].x = -pack.disk[i].y;
    pack.disk[i].y = x;
  }
  box[0] = -pack.box[3];
  box[1] = -pack.box[2];
  box[2] = pack.box[0];
  box[3] = pack.box[1];
  for (int k = 0; k < 4; k++) pack.box[k] = box[k];
  permeability_of(&pack, &kx2, &ky2);
  print_message("rotation: kx %.10g ky %.10g -> kx %.10g ky %.10g\n", kx, ky, kx2, ky2);
  assert_true(fabs(kx2 / ky - 1) < 1e-8);
  assert_true(fabs(ky2 / kx - 1) < 1e-8);
  OK(PnPackFree(&pack));
}

/* Inflow + outflow = sum of the final residual, so
 * |Q_in + Q_out| <= sqrt(n) ||r|| <= sqrt(n) rtol ||b||. */
static void steady_flow_conserves_mass(void **state)
{
  PnPack    pack;
  PnNetwork net;
  double    qin, qout, bnorm = 0;
  (void)state;
  OK(PnPackRandom(4000, 5e-5, 1e-4, 0.78, 11, 0.02, &pack));
  net = network_on(&pack);
  OK(PnNetworkSetBoundary(net, PN_SIDE_XMIN, PN_BC_PRESSURE, 2.0e3));
  OK(PnNetworkSetBoundary(net, PN_SIDE_XMAX, PN_BC_PRESSURE, 0.0));
  OK(PnNetworkSetUp(net));
  OK(PnNetworkSolveSteady(net));
  OK(PnNetworkGetBoundaryInflow(net, PN_SIDE_XMIN, &qin));
  OK(PnNetworkGetBoundaryInflow(net, PN_SIDE_XMAX, &qout));
  for (PetscInt t = 0; t < net->nthroat; t++)
    if (net->throat[t].q == -1 - PN_SIDE_XMIN) bnorm += PetscSqr(net->throat_cond[t] * 2.0e3);
  bnorm = sqrt(bnorm);
  print_message("mass balance: in %.6g, out %.6g m^3/s, imbalance %.3g (bound %.3g)\n", qin, -qout, qin + qout, sqrt(net->npore) * rtol * bnorm);
  assert_true(qin > 0);
  assert_true(fabs(qin + qout) <= sqrt((double)net->npore) * rtol * bnorm);
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

/* Touching grains with a virtual aperture of 1e-4 r next to open throats:
 * conductance contrast ~1e12. CG + AMG must agree with a direct solve. */
static void conductance_contrast_1e12(void **state)
{
  PnPack pack;
  double kx, ky, kxd, kyd;
  (void)state;
  OK(PnPackRandom(3000, 5e-5, 1e-4, 0.8, 13, 0.02, &pack));
  OK(PetscOptionsSetValue(NULL, "-porenet_residual_aperture", "1e-4"));
  permeability_of(&pack, &kx, &ky);
  OK(PetscOptionsSetValue(NULL, "-ksp_type", "preonly"));
  OK(PetscOptionsSetValue(NULL, "-pc_type", "cholesky"));
  permeability_of(&pack, &kxd, &kyd);
  OK(PetscOptionsClearValue(NULL, "-ksp_type"));
  OK(PetscOptionsClearValue(NULL, "-pc_type"));
  OK(PetscOptionsClearValue(NULL, "-porenet_residual_aperture"));
  print_message("contrast 1e12: CG+AMG kx %.10g ky %.10g, Cholesky kx %.10g ky %.10g\n", kx, ky, kxd, kyd);
  assert_true(fabs(kx / kxd - 1) < 1e-6);
  assert_true(fabs(ky / kyd - 1) < 1e-6);
  OK(PnPackFree(&pack));
}

/* Every bond intact under bond-gated flow: every pore is sealed. Steady
 * holds their pressure; compressible transient gives p = -K dV / V
 * exactly (no flow); incompressible transient with a volume change has no
 * solution and must say so. */
static void sealed_clusters(void **state)
{
  PnPack     pack;
  PnNetwork  net;
  PnBond    *bonds;
  PnDisk    *moved;
  PetscInt   nb = 0;
  const double *p, *v;
  double    *v0, K = 2.2e9, dt = 1e-3;
  (void)state;
  OK(PnPackTriangular(1e-4, 1e-6, 6, 6, &pack));
  OK(PetscMalloc2(3 * pack.n, &bonds, pack.n, &moved));
  for (PetscInt i = 0; i < pack.n; i++)
    for (PetscInt j = i + 1; j < pack.n; j++)
      if (hypot(pack.disk[i].x - pack.disk[j].x, pack.disk[i].y - pack.disk[j].y) < 2.1e-4) bonds[nb++] = (PnBond){i, j, PETSC_TRUE};
  net = network_on(&pack);
  OK(PnNetworkSetConductanceModel(net, "bond-gated"));
  OK(PnNetworkSetBonds(net, nb, bonds));
  /* every hull throat facing ymin is bonded, so this side is sealed too */
  OK(PnNetworkSetBoundary(net, PN_SIDE_YMIN, PN_BC_PRESSURE, 1.0e4));
  OK(PnNetworkSetUp(net));
  OK(PnNetworkSolveSteady(net));
  OK(PnNetworkGetPressures(net, &p));
  for (PetscInt i = 0; i < net->npore; i++) assert_true(p[i] == 0.0);
  OK(PnNetworkGetPoreVolumes(net, &v));
  OK(PetscMalloc1(net->npore, &v0));
  OK(PetscArraycpy(v0, v, net->npore));
  for (PetscInt i = 0; i < pack.n; i++) moved[i] = (PnDisk){pack.disk[i].x * 0.9999, pack.disk[i].y * 0.9999, pack.disk[i].r};
  OK(PnNetworkUpdate(net, moved, NULL));
  OK(PnNetworkSolveTransient(net, dt));
  OK(PnNetworkGetPressures(net, &p));
  OK(PnNetworkGetPoreVolumes(net, &v));
  for (PetscInt i = 0; i < net->npore; i++) assert_true(fabs(p[i] + K * (v[i] - v0[i]) / v[i]) <= 1e-9 * fabs(p[i]) + 1e-12);
  for (PetscInt i = 0; i < pack.n; i++) moved[i] = (PnDisk){pack.disk[i].x * 0.9998, pack.disk[i].y * 0.9998, pack.disk[i].r};
  OK(PnNetworkSetFluid(net, 1e-3, PETSC_INFINITY));
  OK(PnNetworkUpdate(net, moved, NULL));
  FAILS(PnNetworkSolveTransient(net, dt));
  OK(PetscFree(v0));
  OK(PetscFree2(bonds, moved));
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

/* bond-gated: a broken bond with a gap >= w_min opens exactly its throat. */
static void bond_gate(void **state)
{
  PnDisk    disk[4] = {{0, 0, 1}, {2.5, 0, 1}, {1.25, 2.2, 1}, {1.25, -2.2, 1}};
  PnBond    bonds[5] = {{0, 1, PETSC_TRUE}, {0, 2, PETSC_TRUE}, {1, 2, PETSC_TRUE}, {0, 3, PETSC_TRUE}, {1, 3, PETSC_TRUE}};
  PetscBool intact[5] = {PETSC_FALSE, PETSC_TRUE, PETSC_TRUE, PETSC_TRUE, PETSC_TRUE};
  PnNetwork net;
  PetscInt  open = 0;
  (void)state;
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, 4, disk));
  OK(PnNetworkSetBonds(net, 5, bonds));
  OK(PnNetworkSetConductanceModel(net, "bond-gated"));
  OK(PnNetworkSetUp(net));
  for (PetscInt t = 0; t < net->nthroat; t++) assert_true(net->throat_cond[t] == 0);
  OK(PnNetworkSetBondStates(net, intact));
  for (PetscInt t = 0; t < net->nthroat; t++) {
    PetscInt lo = PetscMin(net->throat[t].a, net->throat[t].b), hi = PetscMax(net->throat[t].a, net->throat[t].b);
    if (net->throat_cond[t] > 0) {
      open++;
      assert_true(lo == 0 && hi == 1);
    }
  }
  assert_int_equal(open, 1);
  /* narrower than w_min: closed again */
  OK(PetscOptionsSetValue(NULL, "-porenet_min_gap", "0.6"));
  OK(PnNetworkSetFromOptions(net));
  OK(PetscOptionsClearValue(NULL, "-porenet_min_gap"));
  OK(PnNetworkSetBondStates(net, intact));
  for (PetscInt t = 0; t < net->nthroat; t++) assert_true(net->throat_cond[t] == 0);
  OK(PnNetworkDestroy(&net));
}

/* A solve that does not converge is an error, never a result. */
static void diverged_solve_is_an_error(void **state)
{
  PnPack    pack;
  PnNetwork net;
  (void)state;
  OK(PnPackRandom(500, 5e-5, 1e-4, 0.75, 23, 0.02, &pack));
  OK(PetscOptionsSetValue(NULL, "-ksp_max_it", "1"));
  net = network_on(&pack);
  OK(PetscOptionsClearValue(NULL, "-ksp_max_it"));
  OK(PnNetworkSetBoundary(net, PN_SIDE_XMIN, PN_BC_PRESSURE, 1.0));
  OK(PnNetworkSetBoundary(net, PN_SIDE_XMAX, PN_BC_PRESSURE, 0.0));
  OK(PnNetworkSetUp(net));
  FAILS(PnNetworkSolveSteady(net));
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

int main(int argc, char **argv)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(square_lattice_closed_form), cmocka_unit_test(permeability_scales_as_d2), cmocka_unit_test(rotation_swaps_kx_ky),
    cmocka_unit_test(steady_flow_conserves_mass), cmocka_unit_test(conductance_contrast_1e12), cmocka_unit_test(sealed_clusters),
    cmocka_unit_test(bond_gate), cmocka_unit_test(diverged_solve_is_an_error),
  };
  return RUN(tests);
}
