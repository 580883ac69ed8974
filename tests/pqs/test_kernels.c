/* Unit tests of the pqs kernels: each against an exact answer. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "pqs.h"

static PqsGrid grid(PetscInt nx, PetscInt ny, double dx)
{
  PqsGrid g;
  g.nx     = nx;
  g.ny     = ny;
  g.dx     = dx;
  g.x0     = 0;
  g.y0     = 0;
  g.box[0] = 0;
  g.box[1] = nx * dx;
  g.box[2] = 0;
  g.box[3] = ny * dx;
  for (int s = 0; s < 4; s++) g.side[s] = PQS_WALL;
  g.side[PQS_LEFT]  = PQS_INLET;
  g.side[PQS_RIGHT] = PQS_OUTLET;
  return g;
}

/* The distance transform against brute force over a scattered set. */
static void test_distance_transform(void **state)
{
  PqsGrid   g = grid(37, 23, 1);
  double   *f = calloc(PqsSize(&g), sizeof(double)), *work = calloc(3 * 37 + 1, sizeof(double));
  PetscInt *iw = calloc(37, sizeof(PetscInt));
  int       pts[5][2] = {{3, 4}, {30, 20}, {18, 0}, {0, 22}, {36, 11}};
  (void)state;
  for (PetscInt k = 0; k < PqsSize(&g); k++) f[k] = 1e20;
  for (int p = 0; p < 5; p++) f[PqsIdx(&g, pts[p][0], pts[p][1])] = 0;
  PqsDistanceTransform(&g, f, work, iw);
  for (PetscInt j = 0; j < g.ny; j++)
    for (PetscInt i = 0; i < g.nx; i++) {
      double best = 1e30;
      for (int p = 0; p < 5; p++) best = fmin(best, (double)((i - pts[p][0]) * (i - pts[p][0]) + (j - pts[p][1]) * (j - pts[p][1])));
      assert_true(f[PqsIdx(&g, i, j)] == best);
    }
  free(f);
  free(work);
  free(iw);
}

/* Two cells touching only at a corner: joined with 8-, not 4-connectivity. */
static void test_connectivity_pair(void **state)
{
  PqsGrid   g     = grid(4, 4, 1);
  char     *in    = calloc(PqsSize(&g), 1), *label = calloc(PqsSize(&g), 1);
  PetscInt *stack = calloc(PqsSize(&g), sizeof(PetscInt));
  (void)state;
  in[PqsIdx(&g, 0, 0)] = 1;
  in[PqsIdx(&g, 1, 1)] = 1;
  PqsConnected(&g, in, 4, PQS_LEFT, label, stack);
  assert_int_equal(label[PqsIdx(&g, 1, 1)], 0);
  PqsConnected(&g, in, 8, PQS_LEFT, label, stack);
  assert_int_equal(label[PqsIdx(&g, 1, 1)], 1);
  free(in);
  free(label);
  free(stack);
}

/* A grain wetted by gas on exactly its left half: contact fraction 1/2,
 * force along +x, and s = 4 r (1 - r) C_kin f has length C_kin. */
static void test_half_wetted_grain(void **state)
{
  const double dx = 0.02, ckin = 0.1;
  PqsGrid      g   = grid(200, 200, dx);
  double      *phi = calloc(PqsSize(&g), sizeof(double)), *psi = calloc(PqsSize(&g), sizeof(double));
  PetscInt    *near = calloc(PqsSize(&g), sizeof(PetscInt));
  PnDisk       d[2] = {{2, 2, 1}, {3.7, 2, 0.5}};
  double       frac, f[2], s[2];
  (void)state;
  PqsMaskWindow(&g, 1, d, 1.0, 0, g.nx, 0, g.ny, psi, near);
  for (PetscInt j = -PQS_GHOST; j < g.ny + PQS_GHOST; j++)
    for (PetscInt i = -PQS_GHOST; i < g.nx + PQS_GHOST; i++) {
      const PetscInt k = PqsIdx(&g, i, j);
      phi[k]           = fmax((g.x0 + (i + 0.5) * dx) - 2.0, psi[k]); /* NW for x < 2 */
    }
  PqsGasContact(&g, phi, psi, &d[0], 400, &frac, f);
  assert_true(fabs(frac - 0.5) < 0.01);
  assert_true(fabs(f[0] - 1) < 1e-6 && fabs(f[1]) < 1e-3);
  s[0] = 4 * frac * (1 - frac) * ckin * f[0];
  s[1] = 4 * frac * (1 - frac) * ckin * f[1];
  assert_true(fabs(hypot(s[0], s[1]) - ckin) < 1e-3 * ckin);
  /* the move is refused: centre distance 1.7 - 0.1 = 1.6 > 0.8 * 1.5 = 1.2
   * passes, but a step of 0.6 would bring it to 1.1 < 1.2 */
  assert_true(PqsTryMove(2, d, 0, s, 0.8, g.box));
  assert_true(fabs(d[0].x - 2.1) < 1e-3);
  {
    const double big[2] = {0.6, 0};
    assert_false(PqsTryMove(2, d, 0, big, 0.8, g.box));
    assert_true(fabs(d[0].x - 2.1) < 1e-3);
  }
  free(phi);
  free(psi);
  free(near);
}

/* psi is minus the exact distance to the nearest disk or wall. */
static void test_mask(void **state)
{
  PqsGrid   g    = grid(50, 40, 0.1);
  double   *psi  = calloc(PqsSize(&g), sizeof(double));
  PetscInt *near = calloc(PqsSize(&g), sizeof(PetscInt));
  PnDisk    d    = {2.5, 2, 0.7};
  (void)state;
  PqsMaskWindow(&g, 1, &d, 10, 0, g.nx, 0, g.ny, psi, near);
  for (PetscInt j = 0; j < g.ny; j++)
    for (PetscInt i = 0; i < g.nx; i++) {
      const double x = (i + 0.5) * 0.1, y = (j + 0.5) * 0.1;
      const double e = fmax(0.7 - hypot(x - 2.5, y - 2), fmax(-y, y - 4)); /* bottom and top are walls */
      assert_true(fabs(psi[PqsIdx(&g, i, j)] - e) < 1e-12);
    }
  free(psi);
  free(near);
}

int main(int argc, char **argv)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_distance_transform),
    cmocka_unit_test(test_connectivity_pair),
    cmocka_unit_test(test_half_wetted_grain),
    cmocka_unit_test(test_mask),
  };
  int rc;
  if (PetscInitialize(&argc, &argv, NULL, NULL)) return 1;
  rc = cmocka_run_group_tests(tests, NULL, NULL);
  if (PetscFinalize()) return 1;
  return rc;
}
