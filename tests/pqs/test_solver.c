/* Trapping: a NW blob cut off from the inlet and a wetting pocket cut off
 * from the outlet keep their cells while the rest relaxes at a curvature
 * that would make a free blob grow and a free pocket drain. Also the stop
 * of a flooding relaxation, and the HDF5 output. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include <hdf5.h>

#include "pqs.h"

static PqsSolver make(void)
{
  PnPack    pack;
  PqsParams p;
  PqsSolver s;
  PnDisk    d[2] = {{0, -1.15, 1}, {0, 1.15, 1}};
  double    box[4] = {-1.2, 1.2, -1.5, 1.5};
  pack.n           = 2;
  pack.disk        = d;
  pack.has_box     = PETSC_FALSE;
  PqsParamsDefault(&p);
  assert_int_equal(PqsSolverCreate(&pack, box, 0.05, PQS_LEFT, PQS_RIGHT, &p, 5, &s), 0);
  return s;
}

/* phi: sign * (distance to the circle of radius 0.3 at (0.8, 0)). */
static void impose(PqsSolver s, double sign)
{
  const PqsGrid *g;
  const double  *psi;
  double        *phi;
  PqsSolverGetGrid(s, &g);
  PqsSolverGetFields(s, NULL, &psi);
  PqsSolverGetPhi(s, &phi);
  for (PetscInt j = 0; j < g->ny; j++)
    for (PetscInt i = 0; i < g->nx; i++) {
      const PetscInt k = PqsIdx(g, i, j);
      const double   x = g->x0 + (i + 0.5) * g->dx, y = g->y0 + (j + 0.5) * g->dx;
      phi[k]           = fmax(sign * (hypot(x - 0.8, y) - 0.3), psi[k]);
    }
}

/* cells of the given phase within 0.6 of the circle's centre (beyond the
 * throat, and away from the corners where the walls cut the disks, whose
 * wetting phase is free and comes in from the outlet) */
static PetscInt count(PqsSolver s, PetscBool nw)
{
  const PqsGrid *g;
  const double  *phi, *psi;
  PetscInt       n = 0;
  PqsSolverGetGrid(s, &g);
  PqsSolverGetFields(s, &phi, &psi);
  for (PetscInt j = 0; j < g->ny; j++)
    for (PetscInt i = 0; i < g->nx; i++) {
      const PetscInt k = PqsIdx(g, i, j);
      if (hypot(g->x0 + (i + 0.5) * g->dx - 0.8, g->y0 + (j + 0.5) * g->dx) < 0.6 && psi[k] < 0 && (phi[k] < 0) == nw) n++;
    }
  return n;
}

/* A trapped phase (sign +1: a non-wetting blob; -1: a wetting pocket)
 * keeps every one of its cells through a relaxation at C = 5. */
static void check_trapped_phase_kept(int sign)
{
  const PetscBool nw = sign > 0 ? PETSC_TRUE : PETSC_FALSE;
  PqsSolver       s  = make();
  PqsStepInfo     info = {0};
  PetscInt        before;
  impose(s, sign);
  before = count(s, nw);
  assert_true(before > 100);
  assert_int_equal(PqsSolverUpdateTrapping(s), 0);
  assert_int_equal(PqsSolverRelax(s, 5, &info), 0);
  print_message("%s: %d cells before, %d after, residual %g after %d steps\n", nw ? "blob" : "pocket", (int)before, (int)count(s, nw), info.residual,
                (int)info.iterations);
  assert_true(info.converged);
  assert_int_equal(count(s, nw), before);
  PqsSolverDestroy(&s);
}

static void test_trapped_nw_blob(void **state)
{
  (void)state;
  check_trapped_phase_kept(1);
}

static void test_trapped_wetting_pocket(void **state)
{
  (void)state;
  check_trapped_phase_kept(-1);
}

/* Control: without trapping the same blob is not held (it grows at C = 5,
 * above its own curvature 1/0.3), so the tests above are not vacuous. */
static void test_free_blob_grows(void **state)
{
  PqsSolver   s = make();
  PqsStepInfo info = {0};
  PetscInt    before;
  (void)state;
  impose(s, 1);
  before = count(s, PETSC_TRUE);
  assert_int_equal(PqsSolverRelax(s, 5, &info), 0);
  assert_true(count(s, PETSC_TRUE) > before);
  PqsSolverDestroy(&s);
}

/* A relaxation told to stop below a saturation (a refinement trial the
 * caller will undo) stops there, unconverged, earlier than the flood it
 * would relax to; one that starts below it relaxes to the end. The throat
 * (2/g = 6.67) floods at C = 9 from the inlet. */
static void test_stop_on_flood(void **state)
{
  PqsSolver   s = make();
  PqsStepInfo full, stopped, below;
  double      sw0;
  (void)state;
  assert_int_equal(PqsSolverSaturation(s, &sw0, NULL), 0);
  assert_int_equal(PqsSolverSave(s), 0);
  assert_int_equal(PqsSolverStep(s, 9, PETSC_FALSE, &full), 0);
  assert_true(full.converged && !full.stopped && full.sw < sw0 - 0.2);
  assert_int_equal(PqsSolverRestore(s), 0);
  assert_int_equal(PqsSolverSetStop(s, sw0 - 0.05), 0);
  assert_int_equal(PqsSolverStep(s, 9, PETSC_FALSE, &stopped), 0);
  print_message("flood at C = 9 from Sw %.4f: %.4f after %d steps; stopped below %.4f at %.4f after %d\n", sw0, full.sw, (int)full.iterations, sw0 - 0.05,
                stopped.sw, (int)stopped.iterations);
  assert_true(stopped.stopped && !stopped.converged);
  assert_true(stopped.sw < sw0 - 0.05 && stopped.sw > full.sw);
  assert_true(stopped.iterations < full.iterations);
  assert_int_equal(PqsSolverRestore(s), 0);
  assert_int_equal(PqsSolverSetStop(s, sw0 + 0.01), 0); /* the start is below it already */
  assert_int_equal(PqsSolverStep(s, 9, PETSC_FALSE, &below), 0);
  assert_true(below.converged && !below.stopped && below.sw == full.sw);
  PqsSolverDestroy(&s);
}

/* HDF5 output: what is read back from step_0000 is the solver's state,
 * bit for bit (doubles are stored as doubles), with the step's curvature. */
static void test_hdf5_roundtrip(void **state)
{
  PqsSolver      s = make();
  PqsStepInfo    info;
  PqsH5          h5;
  const PqsGrid *g;
  const double  *phi, *psi;
  char           path[] = "/tmp/pqs_h5_XXXXXX";
  double        *buf, c = 0;
  hid_t          file, set, attr;
  int            fd = mkstemp(path);
  (void)state;
  assert_true(fd >= 0);
  close(fd);
  assert_int_equal(PqsSolverStep(s, 5, PETSC_TRUE, &info), 0);
  assert_int_equal(PqsH5Create(path, s, &h5), 0);
  assert_int_equal(PqsH5WriteStep(h5, s, 0, &info), 0);
  assert_int_equal(PqsH5Destroy(&h5), 0);
  PqsSolverGetGrid(s, &g);
  PqsSolverGetFields(s, &phi, &psi);
  buf  = malloc(sizeof(double) * g->nx * g->ny);
  file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
  assert_true(file >= 0);
  for (int f = 0; f < 2; f++) {
    const double *want = f ? psi : phi;
    set                = H5Dopen2(file, f ? "step_0000/psi" : "step_0000/phi", H5P_DEFAULT);
    assert_true(set >= 0);
    assert_true(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0);
    H5Dclose(set);
    for (PetscInt j = 0; j < g->ny; j++)
      for (PetscInt i = 0; i < g->nx; i++) assert_true(buf[j * g->nx + i] == want[PqsIdx(g, i, j)]);
  }
  attr = H5Aopen_by_name(file, "step_0000", "curvature", H5P_DEFAULT, H5P_DEFAULT);
  assert_true(attr >= 0);
  assert_true(H5Aread(attr, H5T_NATIVE_DOUBLE, &c) >= 0);
  H5Aclose(attr);
  assert_true(c == 5);
  H5Fclose(file);
  free(buf);
  remove(path);
  PqsSolverDestroy(&s);
}

int main(int argc, char **argv)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_trapped_nw_blob),
    cmocka_unit_test(test_trapped_wetting_pocket),
    cmocka_unit_test(test_free_blob_grows),
    cmocka_unit_test(test_stop_on_flood),
    cmocka_unit_test(test_hdf5_roundtrip),
  };
  int rc;
  if (PetscInitialize(&argc, &argv, NULL, NULL)) return 1;
  rc = cmocka_run_group_tests(tests, NULL, NULL);
  if (PetscFinalize()) return 1;
  return rc;
}
