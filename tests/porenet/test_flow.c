/* Steady flow: closed-form lattice permeability, mass conservation,
 * scaling and symmetry, sealed clusters, extreme conductance contrast. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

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
 * slot of width a and length s; hull throats run from the node to their
 * edge, s/2. A row of pores across x is a series of throats adding up to
 * the spacing of its outer columns, (C - 1) s, and the R - 1 rows are in
 * parallel:
 *   Q = (R - 1) h a^3 dp / (12 mu (C - 1) s)
 *   =>  kx = Q mu Lx / (h Ly dp) = (R - 1) a^3 Lx / (12 Ly (C - 1) s). */
static void square_lattice_closed_form(void **state)
{
  const double r = 1e-4, a = 2e-5, s = 2 * r + a;
  const PetscInt R = 7, C = 11;
  const double Lx = (C - 1) * s + 2 * r, Ly = (R - 1) * s + 2 * r;
  PnPack pack;
  double kx, ky, kx_hand = (R - 1) * a * a * a * Lx / (12 * Ly * (C - 1) * s), ky_hand = (C - 1) * a * a * a * Ly / (12 * Lx * (R - 1) * s);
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

/* Touching grains (gap 0, virtual aperture 1e-4 r) next to the wide
 * throats across two-grain holes: conductance contrast C above 1e12
 * (checked). Mass balance holds to the residual bound as at any contrast.
 * How well any double-precision solve knows k is limited by the diagonal
 * of a row that adds conductances C apart, which carries round-off C eps:
 * CG + AMG, run to rtol 1e-14, must agree with a direct Cholesky solve
 * within 10 C eps. */
static void conductance_contrast_1e12(void **state)
{
  PnPack    pack, holed;
  PnNetwork net;
  double    kx, ky, kxd, kyd, gmin = PETSC_MAX_REAL, gmax = 0, qin, qout, bnorm = 0, limit;
  PetscInt  n = 0;
  (void)state;
  OK(PnPackTriangular(1e-4, 0, 16, 16, &pack));
  holed = pack;
  OK(PetscMalloc1(pack.n, &holed.disk));
  for (PetscInt i = 0; i < pack.n; i++) {
    PetscInt  row = i / 16, col = i % 16;
    PetscBool hole = PETSC_FALSE;
    for (PetscInt c = col - 1; c <= col; c++)
      if (row > 1 && row < 14 && c > 1 && c < 13 && (row * 7 + c * 3) % 11 == 0) hole = PETSC_TRUE;
    if (!hole) holed.disk[n++] = pack.disk[i];
  }
  holed.n = n;
  OK(PetscOptionsSetValue(NULL, "-porenet_residual_aperture", "1e-4"));
  net = network_on(&holed);
  OK(PnNetworkSetBoundary(net, PN_SIDE_XMIN, PN_BC_PRESSURE, 1.0));
  OK(PnNetworkSetBoundary(net, PN_SIDE_XMAX, PN_BC_PRESSURE, 0.0));
  OK(PnNetworkSetUp(net));
  for (PetscInt t = 0; t < net->nthroat; t++)
    if (net->throat[t].q >= 0) {
      gmin = PetscMin(gmin, net->throat_cond[t]);
      gmax = PetscMax(gmax, net->throat_cond[t]);
    }
  OK(PnNetworkSolveSteady(net));
  OK(PnNetworkGetBoundaryInflow(net, PN_SIDE_XMIN, &qin));
  OK(PnNetworkGetBoundaryInflow(net, PN_SIDE_XMAX, &qout));
  for (PetscInt t = 0; t < net->nthroat; t++)
    if (net->throat[t].q == -1 - PN_SIDE_XMIN) bnorm += PetscSqr(net->throat_cond[t]);
  assert_true(fabs(qin + qout) <= sqrt((double)net->npore) * rtol * sqrt(bnorm));
  OK(PnNetworkDestroy(&net));
  OK(PetscOptionsSetValue(NULL, "-ksp_rtol", "1e-14"));
  permeability_of(&holed, &kx, &ky);
  OK(PetscOptionsClearValue(NULL, "-ksp_rtol"));
  OK(PetscOptionsSetValue(NULL, "-ksp_type", "preonly"));
  OK(PetscOptionsSetValue(NULL, "-pc_type", "cholesky"));
  permeability_of(&holed, &kxd, &kyd);
  OK(PetscOptionsClearValue(NULL, "-ksp_type"));
  OK(PetscOptionsClearValue(NULL, "-pc_type"));
  OK(PetscOptionsClearValue(NULL, "-porenet_residual_aperture"));
  limit = 10 * (gmax / gmin) * PETSC_MACHINE_EPSILON;
  print_message("contrast %.2g: mass imbalance %.3g of inflow; CG+AMG kx %.10g ky %.10g, Cholesky kx %.10g ky %.10g (limit %.2g)\n", gmax / gmin,
                fabs(qin + qout) / qin, kx, ky, kxd, kyd, limit);
  assert_true(gmax / gmin >= 1e12);
  assert_true(fabs(kx / kxd - 1) < limit);
  assert_true(fabs(ky / kyd - 1) < limit);
  OK(PetscFree(holed.disk));
  OK(PnPackFree(&pack));
}

/* Fluid and thickness changed after set-up reach the conductances: k is a
 * property of the pack alone. Permeability leaves the state of a running
 * network as it found it. */
static void parameters_after_setup(void **state)
{
  PnPack    pack;
  PnNetwork net;
  double    kx, ky, kx2, ky2, *p0;
  const double *p;
  (void)state;
  OK(PnPackSquare(1e-4, 2e-5, 7, 11, &pack));
  net = network_on(&pack);
  OK(PnNetworkSetUp(net));
  OK(PnNetworkPermeability(net, &kx, &ky));
  OK(PnNetworkSetFluid(net, 2e-3, 2.2e9));
  OK(PnNetworkSetThickness(net, 4 * net->h));
  OK(PnNetworkPermeability(net, &kx2, &ky2));
  assert_true(fabs(kx2 / kx - 1) < 1e-8 && fabs(ky2 / ky - 1) < 1e-8);
  OK(PetscMalloc1(net->npore, &p0));
  for (PetscInt i = 0; i < net->npore; i++) p0[i] = 1e3 * i;
  OK(PnNetworkSetPressures(net, p0));
  OK(PnNetworkPermeability(net, &kx2, &ky2));
  OK(PnNetworkGetPressures(net, &p));
  for (PetscInt i = 0; i < net->npore; i++) assert_true(p[i] == p0[i]);
  OK(PetscFree(p0));
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

/* Transient flow with the volume-change source: a pack squeezed slowly
 * toward its drained top. Per step, brine mass balances:
 *   sum_i [ (V_i p_i - V_i^n p_i^n) / K + (V_i - V_i^n) ] / dt = inflow through ymax
 * up to the solve's residual, |sum r_i| <= sqrt(n) rtol ||b||. */
static void transient_mass_balance(void **state)
{
  const double K = 2.2e9, dt = 1e-6, rtol = 1e-10;
  PnPack       pack;
  PnNetwork    net;
  PnDisk      *moved;
  double      *p_old, *v_old, *c_old;
  (void)state;
  OK(PnPackRandom(2000, 5e-5, 1e-4, 0.75, 31, 0.02, &pack));
  OK(PetscMalloc4(pack.n, &moved, 2 * pack.n, &p_old, 2 * pack.n, &v_old, 2 * pack.n, &c_old));
  net = network_on(&pack);
  OK(PnNetworkSetBoundary(net, PN_SIDE_YMAX, PN_BC_PRESSURE, 0));
  OK(PnNetworkSetUp(net));
  for (PetscInt s = 1; s <= 5; s++) {
    const double squeeze = 1 - 2e-6 * s;
    double       storage = 0, inflow, bnorm;
    for (PetscInt i = 0; i < pack.n; i++) moved[i] = (PnDisk){pack.disk[i].x, pack.box[3] - (pack.box[3] - pack.disk[i].y) * squeeze, pack.disk[i].r};
    OK(PetscArraycpy(p_old, net->pressure, net->npore));
    OK(PetscArraycpy(v_old, net->pore_swept, net->npore));
    OK(PetscArraycpy(c_old, net->pore_volume, net->npore));
    OK(PnNetworkUpdate(net, moved, NULL));
    assert_true(net->pore_origin == NULL); /* same pores: p_old and v_old apply */
    OK(PnNetworkSolveTransient(net, dt));
    /* the brine held, V (1 + p / K_f), changes by what flows in */
    for (PetscInt i = 0; i < net->npore; i++) storage += ((net->pore_volume[i] * net->pressure[i] - c_old[i] * p_old[i]) / K + net->pore_swept[i] - v_old[i]) / dt;
    OK(PnNetworkGetBoundaryInflow(net, PN_SIDE_YMAX, &inflow));
    /* ||b|| in SI: the system is solved scaled by its largest diagonal */
    OK(VecNorm(net->rhs, NORM_2, &bnorm));
    {
      double dmax = 0, *d;
      OK(PetscMalloc1(net->npore, &d));
      for (PetscInt i = 0; i < net->npore; i++) d[i] = net->pore_volume[i] / (K * dt);
      for (PetscInt t = 0; t < net->nthroat; t++) {
        const PnThroat *th = &net->throat[t];
        if (th->q >= 0) d[th->q] += net->throat_cond[t];
        if (th->q >= 0 || net->bc_type[-1 - th->q] == PN_BC_PRESSURE) d[th->p] += net->throat_cond[t];
      }
      for (PetscInt i = 0; i < net->npore; i++) dmax = PetscMax(dmax, d[i]);
      OK(PetscFree(d));
      bnorm *= dmax;
    }
    if (s == 5)
      print_message("transient balance: storage + dV %.6g m^3/s, inflow %.6g m^3/s, imbalance %.3g (bound %.3g)\n", storage, inflow, storage - inflow,
                    sqrt((double)net->npore) * rtol * bnorm);
    assert_true(fabs(storage) > 0);
    assert_true(fabs(storage - inflow) <= sqrt((double)net->npore) * rtol * bnorm);
  }
  OK(PetscFree4(moved, p_old, v_old, c_old));
  OK(PnNetworkDestroy(&net));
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
  {
    double *held;
    OK(PetscMalloc1(net->npore, &held));
    for (PetscInt i = 0; i < net->npore; i++) held[i] = 5.0e3 + i;
    OK(PnNetworkSetPressures(net, held));
    OK(PetscFree(held));
  }
  OK(PnNetworkSolveSteady(net));
  OK(PnNetworkGetPressures(net, &p));
  for (PetscInt i = 0; i < net->npore; i++) assert_true(p[i] == 5.0e3 + i);
  {
    double *zero;
    OK(PetscCalloc1(net->npore, &zero));
    OK(PnNetworkSetPressures(net, zero));
    OK(PetscFree(zero));
  }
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
  OK(PnNetworkSetFluid(net, 1e-3, INFINITY));
  OK(PnNetworkUpdate(net, moved, NULL));
  FAILS_WITH(PnNetworkSolveTransient(net, dt), "sealed from every fixed-pressure side");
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

/* CHOLMOD's factor kind as the KSP reports it (Common.supernodal: 0
 * simplicial, 1 its own choice, 2 supernodal) after a steady solve with
 * the options given (name, value pairs, cleared after). */
static int cholmod_kind_after_solve(const PnPack *pack, const char *const *options, int nopt)
{
  PnNetwork   net;
  PetscViewer viewer;
  char        path[] = "/tmp/porenet_kspviewXXXXXX", line[256];
  int         kind = -1, fd = mkstemp(path);
  FILE       *in;
  assert_true(fd >= 0);
  close(fd);
  for (int k = 0; k < nopt; k++) OK(PetscOptionsSetValue(NULL, options[2 * k], options[2 * k + 1]));
  net = network_on(pack);
  OK(PnNetworkSetBoundary(net, PN_SIDE_XMIN, PN_BC_PRESSURE, 1.0));
  OK(PnNetworkSetBoundary(net, PN_SIDE_XMAX, PN_BC_PRESSURE, 0.0));
  OK(PnNetworkSetUp(net));
  OK(PnNetworkSolveSteady(net));
  OK(PetscViewerASCIIOpen(PETSC_COMM_SELF, path, &viewer));
  OK(KSPView(net->ksp, viewer));
  OK(PetscViewerDestroy(&viewer));
  in = fopen(path, "r");
  assert_non_null(in);
  while (fgets(line, sizeof(line), in))
    if (strstr(line, "Common.supernodal ")) kind = atoi(strstr(line, "Common.supernodal ") + strlen("Common.supernodal "));
  fclose(in);
  remove(path);
  OK(PnNetworkDestroy(&net));
  for (int k = 0; k < nopt; k++) OK(PetscOptionsClearValue(NULL, options[2 * k]));
  return kind;
}

/* A CHOLMOD factor that CG reuses is simplicial, and the request is gone
 * from the options once it is built; a direct solve keeps CHOLMOD's own
 * choice, and a kind the user gives is kept. */
static void reused_cholmod_factor_is_simplicial(void **state)
{
  const char *const cg[]      = {"-pc_type", "cholesky", "-pc_factor_mat_solver_type", "cholmod"};
  const char *const direct[]  = {"-pc_type", "cholesky", "-pc_factor_mat_solver_type", "cholmod", "-ksp_type", "preonly"};
  const char *const chosen[]  = {"-pc_type", "cholesky", "-pc_factor_mat_solver_type", "CHOLMOD", "-mat_cholmod_factor", "supernodal"};
  PnPack            pack;
  PetscBool         left;
  (void)state;
  OK(PnPackRandom(500, 5e-5, 1e-4, 0.75, 23, 0.02, &pack));
  assert_int_equal(cholmod_kind_after_solve(&pack, cg, 2), 0);
  OK(PetscOptionsHasName(NULL, NULL, "-mat_cholmod_factor", &left));
  assert_false(left);
  assert_int_equal(cholmod_kind_after_solve(&pack, direct, 3), 1);
  assert_int_equal(cholmod_kind_after_solve(&pack, chosen, 3), 2);
  OK(PnPackFree(&pack));
}

int main(int argc, char **argv)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(square_lattice_closed_form), cmocka_unit_test(permeability_scales_as_d2), cmocka_unit_test(rotation_swaps_kx_ky),
    cmocka_unit_test(steady_flow_conserves_mass), cmocka_unit_test(conductance_contrast_1e12), cmocka_unit_test(sealed_clusters),
    cmocka_unit_test(bond_gate), cmocka_unit_test(diverged_solve_is_an_error), cmocka_unit_test(reused_cholmod_factor_is_simplicial), cmocka_unit_test(parameters_after_setup),
    cmocka_unit_test(transient_mass_balance),
  };
  return RUN(tests);
}
