/* The bond law alone: driven at a constant rate it breaks at its strength,
 * in tension, in shear and in bending; the load at the step before the
 * break is the strength to within one step's increment. Also the analytical
 * solutions the scenes are verified against. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cmocka.h>

#include "bond.h"
#include "theory.h"

static const DpBondParams par = {.kn = 1e11, .ks = 5e10, .sigma_t = 2e5, .tau = 3e5};

static DpBond unit_bond(void)
{
  const double R = 5e-4, h = 1e-3;
  return (DpBond){.a = 0, .b = 1, .L0 = 1e-3, .area = 2 * R * h, .inertia = h * pow(2 * R, 3) / 12, .radius = R, .strength = 1};
}

/* Drive grain b (a at the origin) at velocity vb, the two spinning at wa
 * and wb, for up to n steps of dt; return the step that broke the bond and
 * the last intact load. */
static int drive(const DpBondParams *p, DpBond *b, const double vb[2], double wa, double wb, double dt, DpBondLoad *last)
{
  DpBondKinematics k = {.xa = {0, 0}, .xb = {b->L0, 0}, .vb = {vb[0], vb[1]}, .wa = wa, .wb = wb, .ra = 5e-4, .rb = 5e-4};
  for (int s = 0; s < 10000000; s++) {
    DpBondLoad load;
    k.xb[0] += vb[0] * dt;
    k.xb[1] += vb[1] * dt;
    DpBondLawLinearBrittle.step(p, b, &k, dt, &load);
    if (b->broken) return s;
    *last = load;
  }
  return -1;
}

/* Also with the bond's own strength factor, which scales the strength. */
static void breaks_in_tension_at_strength(void **state)
{
  const double factor[] = {1, 0.5, 2};
  (void)state;
  for (int k = 0; k < 3; k++) {
    DpBond       b    = unit_bond();
    const double v[2] = {1e-3, 0}, dt = 1e-7, step = par.kn * b.area * v[0] * dt;
    DpBondLoad   last;
    b.strength = factor[k];
    assert_true(drive(&par, &b, v, 0, 0, dt, &last) > 0);
    assert_int_equal(b.broke_mode, 1);
    print_message("tension, strength factor %g: last intact force %.6g N, strength %.6g N (one step adds %.2g)\n", factor[k], last.f[0],
                  factor[k] * par.sigma_t * b.area, step);
    assert_true(fabs(last.f[0] - factor[k] * par.sigma_t * b.area) <= step);
  }
}

/* Strength factors at the contacts of a touching triangular lattice: all 1
 * without variation; with Weibull modulus m, the mean 1 and the variance
 * Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1 within four standard errors of
 * their sample estimates. */
static void bond_strengths_weibull(void **state)
{
  const int    rows = 120, cols = 120, n = rows * cols;
  const double r = 5e-4, m = 3, var_theory = tgamma(1 + 2 / m) / pow(tgamma(1 + 1 / m), 2) - 1;
  double      *xy = malloc(2 * sizeof(double) * n), *rad = malloc(sizeof(double) * n);
  for (int i = 0; i < rows; i++)
    for (int j = 0; j < cols; j++) {
      xy[2 * (i * cols + j)]     = 2 * r * (j + 0.5 * (i % 2));
      xy[2 * (i * cols + j) + 1] = sqrt(3.0) * r * i;
      rad[i * cols + j]          = r;
    }
  (void)state;
  for (int vary = 0; vary < 2; vary++) {
    PetscInt ncontact, nbond;
    DpBond  *bond;
    double   mean = 0, var = 0, m4 = 0;
    assert_int_equal(DpBondsAtContacts(n, xy, rad, 1e-9, 1, 1, 1e-3, vary ? m : 0, &ncontact, &nbond, &bond), 0);
    assert_true(nbond == ncontact && nbond > 2 * n);
    for (PetscInt k = 0; k < nbond; k++) mean += bond[k].strength / nbond;
    for (PetscInt k = 0; k < nbond; k++) {
      var += pow(bond[k].strength - mean, 2) / nbond;
      m4 += pow(bond[k].strength - mean, 4) / nbond;
    }
    if (!vary)
      for (PetscInt k = 0; k < nbond; k++) assert_true(bond[k].strength == 1);
    else {
      const double se_mean = sqrt(var / nbond), se_var = sqrt((m4 - var * var) / nbond);
      print_message("Weibull m = %g over %d bonds: mean %.4f (se %.1e), variance %.4f (theory %.4f, se %.1e)\n", m, (int)nbond, mean, se_mean, var, var_theory,
                    se_var);
      assert_true(fabs(mean - 1) <= 4 * se_mean);
      assert_true(fabs(var - var_theory) <= 4 * se_var);
    }
    assert_int_equal(PetscFree(bond), 0);
  }
  free(xy);
  free(rad);
}

/* Shear: b slides along t = (0, 1) without spin; bending is kept out of
 * reach (the couple of the shear force is the grains' torques r F_s). */
static void breaks_in_shear_at_strength(void **state)
{
  DpBond       b    = unit_bond();
  DpBondParams p    = par;
  const double v[2] = {0, 1e-3}, dt = 1e-7, step = par.ks * b.area * v[1] * dt;
  DpBondLoad   last;
  (void)state;
  p.sigma_t = 1e12;
  assert_true(drive(&p, &b, v, 0, 0, dt, &last) > 0);
  assert_int_equal(b.broke_mode, 2);
  /* F_s is read from the torque r_a F_s on a (the sliding also stretches
   * the bond a little, so the force has a normal part too) */
  print_message("shear: last intact shear force %.6g N, strength %.6g N (one step adds %.2g)\n", last.torque_a / 5e-4, par.tau * b.area, step);
  assert_true(last.f[1] > 0); /* a is dragged along with b */
  assert_true(fabs(last.torque_a / 5e-4 - par.tau * b.area) <= step * (1 + 1e-9));
  assert_true(fabs(last.torque_a - last.torque_b) < 1e-15);
}

/* Bending: the grains counter-rotate (w_a = -w_b, so the contact points do
 * not slide); M = kn I (w_b - w_a) t breaks when M R / I reaches sigma_t. */
static void breaks_in_bending_at_strength(void **state)
{
  DpBond       b    = unit_bond();
  const double v[2] = {0, 0}, w = 1.0, dt = 1e-7, step = par.kn * b.inertia * 2 * w * dt, strength = par.sigma_t * b.inertia / b.radius;
  DpBondLoad   last;
  (void)state;
  assert_true(drive(&par, &b, v, -w, w, dt, &last) > 0);
  assert_int_equal(b.broke_mode, 1);
  print_message("bending: last intact moment %.6g N m, strength %.6g N m (one step adds %.2g)\n", last.torque_a, strength, step);
  assert_true(fabs(last.f[0]) < 1e-15 && fabs(last.f[1]) < 1e-15);
  assert_true(fabs(last.torque_a - strength) <= step);
}

static void analytical_solutions(void **state)
{
  double in, out;
  (void)state;
  /* steady state: linear profile, unit fluxes */
  assert_true(fabs(DpStepPressure(0.25, 50) - 0.75) < 1e-12);
  DpStepFluxes(50, &in, &out);
  assert_true(fabs(in - 1) < 1e-12 && fabs(out - 1) < 1e-12);
  /* early times: the outlet has seen nothing, the inlet flux ~ 1 / sqrt(pi T) */
  DpStepFluxes(1e-4, &in, &out);
  assert_true(fabs(out) < 1e-12);
  assert_true(fabs(in - 1 / sqrt(M_PI * 1e-4)) / in < 1e-3);
  /* Terzaghi: U = 2 sqrt(T / pi) for small T, U(1) from the series */
  assert_true(fabs(DpTerzaghiDegree(1e-3) - 2 * sqrt(1e-3 / M_PI)) < 1e-6);
  assert_true(fabs(DpTerzaghiPressure(0.5, 1e-6) - 1) < 1e-6);
  assert_true(DpTerzaghiDegree(2) > 0.99 && DpTerzaghiDegree(2) < 1);
}

int main(int argc, char **argv)
{
  int failed;
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(breaks_in_tension_at_strength),
    cmocka_unit_test(bond_strengths_weibull),
    cmocka_unit_test(breaks_in_shear_at_strength),
    cmocka_unit_test(breaks_in_bending_at_strength),
    cmocka_unit_test(analytical_solutions),
  };
  if (PetscInitialize(&argc, &argv, NULL, NULL)) return 1;
  failed = cmocka_run_group_tests(tests, NULL, NULL);
  if (PetscFinalize()) return 1;
  return failed;
}
