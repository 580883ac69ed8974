/* Update after grain motion: identities kept, rebuild when the cells no
 * longer fit, state carried over; preconditioner reuse within tolerance. */
#include <math.h>

#include <gsl/gsl_rng.h>

#include "testutil.h"
#include "../../porenet/porenet_impl.h"

static void jitter(const PnPack *pack, double amplitude, unsigned long seed, PnDisk *out)
{
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  for (PetscInt i = 0; i < pack->n; i++) {
    out[i] = pack->disk[i];
    out[i].x += amplitude * (2 * gsl_rng_uniform(rng) - 1);
    out[i].y += amplitude * (2 * gsl_rng_uniform(rng) - 1);
  }
  gsl_rng_free(rng);
}

/* The pressures a network holds must meet the solver tolerance in its own
 * last system, checked by an independent true residual: ||A x - b|| <=
 * rtol ||b|| + the round-off of computing A x, m eps ||A||_F ||x|| (m the
 * longest row). */
static void assert_meets_solver_tolerance(PnNetwork net, const char *what)
{
  const double rtol = 1e-10;
  Vec          x, r;
  PetscScalar *xa;
  PetscReal    rnorm, bnorm, anorm, xnorm, floor;
  PetscInt     m;
  OK(VecDuplicate(net->x, &x));
  OK(VecDuplicate(net->x, &r));
  OK(VecGetArray(x, &xa));
  OK(PetscArraycpy(xa, net->pressure, net->npore));
  OK(VecRestoreArray(x, &xa));
  OK(MatMult(net->A, x, r));
  OK(VecAXPY(r, -1.0, net->rhs));
  OK(VecNorm(r, NORM_2, &rnorm));
  OK(VecNorm(net->rhs, NORM_2, &bnorm));
  OK(MatNorm(net->A, NORM_FROBENIUS, &anorm));
  OK(VecNorm(x, NORM_2, &xnorm));
  OK(MatSeqAIJGetMaxRowNonzeros(net->A, &m));
  floor = m * PETSC_MACHINE_EPSILON * anorm * xnorm;
  print_message("%s: true ||Ax - b|| = %.3g; rtol ||b|| = %.3g, round-off of Ax %.3g\n", what, rnorm, rtol * bnorm, floor);
  assert_true(rnorm <= rtol * bnorm + floor);
  OK(VecDestroy(&x));
  OK(VecDestroy(&r));
}

/* A pore's pressure is set to a function of its grains; after a rebuild
 * every pore reported as kept must still carry the value of its grains. */
static double grain_signature(const PnNetwork net, PetscInt p)
{
  double s = 0; /* integer-valued, so exact in any summation order */
  for (PetscInt k = net->cell_ptr[p]; k < net->cell_ptr[p + 1]; k++) s += PetscSqr((double)net->cell_grain[k] + 1);
  return s;
}

static void keeps_identities(void **state)
{
  PnPack       pack;
  PnNetwork    net;
  PnDisk      *moved;
  double      *p;
  PnUpdateInfo info;
  PetscInt     n0, matched = 0;
  (void)state;
  OK(PnPackRandom(2000, 5e-5, 1e-4, 0.75, 17, 0.02, &pack));
  OK(PetscMalloc1(pack.n, &moved));
  net = network_on(&pack);
  OK(PnNetworkSetBoundary(net, PN_SIDE_XMIN, PN_BC_PRESSURE, 1.0));
  OK(PnNetworkSetUp(net));
  OK(PnNetworkSolveSteady(net));
  n0 = net->npore;
  /* tiny motion: same cells */
  jitter(&pack, 1e-9, 1, moved);
  OK(PnNetworkUpdate(net, moved, &info));
  assert_false(info.rebuilt);
  assert_int_equal(info.pores_kept, n0);
  /* a grain leaving the box is an error that names it, and changes nothing */
  moved[7].x = pack.box[1] + 1e-3;
  FAILS(PnNetworkUpdate(net, moved, &info));
  moved[7].x = pack.disk[7].x;
  /* large motion: rebuild, most pores kept with their state */
  OK(PetscMalloc1(net->npore, &p));
  for (PetscInt i = 0; i < net->npore; i++) p[i] = grain_signature(net, i);
  OK(PnNetworkSetPressures(net, p));
  OK(PetscFree(p));
  jitter(&pack, 2e-5, 2, moved);
  for (PetscInt i = 0; i < pack.n; i++) {
    moved[i].x = PetscMin(pack.box[1], PetscMax(pack.box[0], moved[i].x));
    moved[i].y = PetscMin(pack.box[3], PetscMax(pack.box[2], moved[i].y));
  }
  OK(PnNetworkUpdate(net, moved, &info));
  print_message("update after 0.2 r jitter: rebuilt %d (%d flips, %d hull cells dropped, retriangulated %d), kept %d, new %d, gone %d (worst power test %.3g)\n",
                (int)info.rebuilt, (int)info.flips, (int)info.dropped, (int)info.retriangulated, (int)info.pores_kept, (int)info.pores_new, (int)info.pores_gone,
                info.worst_power);
  assert_true(info.rebuilt);
  assert_int_equal(info.pores_kept + info.pores_new, net->npore);
  assert_true(info.pores_kept > net->npore / 2 && info.pores_new > 0);
  for (PetscInt i = 0; i < net->npore; i++)
    if (net->pressure[i] == grain_signature(net, i)) matched++;
  assert_true(matched >= info.pores_kept);
  {
    const PetscInt *origin;
    PetscInt        kept = 0;
    OK(PnNetworkGetPoreOrigin(net, &origin));
    assert_non_null(origin);
    for (PetscInt i = 0; i < net->npore; i++)
      if (origin[i] >= 0) {
        assert_true(net->pressure[i] == grain_signature(net, i));
        kept++;
      }
    assert_int_equal(kept, info.pores_kept);
  }
  /* the solver follows a topology with another number of pores */
  assert_int_not_equal(net->npore, n0);
  OK(PnNetworkSolveTransient(net, 1e-6));
  /* the rebuilt cells pass the test they were rebuilt for */
  {
    double worst;
    OK(PnNetworkPowerTest(net, &worst));
    assert_true(worst <= net->update_tol);
  }
  OK(PetscFree(moved));
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

/* Step s of a slow uniaxial compaction: heights scaled by 1 - 1e-5 s. */
static void compacted(const PnPack *pack, PetscInt s, PnDisk *moved)
{
  const double squeeze = 1 - 1e-5 * s;
  for (PetscInt i = 0; i < pack->n; i++) moved[i] = (PnDisk){pack->disk[i].x, pack->box[2] + (pack->disk[i].y - pack->box[2]) * squeeze, pack->disk[i].r};
}

/* A network on the pack drained at the top, set up. */
static PnNetwork drained_top(const PnPack *pack)
{
  PnNetwork net = network_on(pack);
  OK(PnNetworkSetBoundary(net, PN_SIDE_YMAX, PN_BC_PRESSURE, 0));
  OK(PnNetworkSetUp(net));
  return net;
}

/* Transient steps under slow compaction, with and without reusing the
 * preconditioner: the reused one's answer meets the solver tolerance. */
static void preconditioner_reuse_within_tolerance(void **state)
{
  const double   dt    = 1e-4;
  const PetscInt steps = 8;
  PnPack         pack;
  PnNetwork      net[2];
  PnDisk        *moved;
  (void)state;
  OK(PnPackRandom(3000, 5e-5, 1e-4, 0.75, 19, 0.02, &pack));
  OK(PetscMalloc1(pack.n, &moved));
  for (int k = 0; k < 2; k++) {
    OK(PetscOptionsSetValue(NULL, "-porenet_pc_reuse", k ? "100" : "0"));
    net[k] = drained_top(&pack);
  }
  OK(PetscOptionsClearValue(NULL, "-porenet_pc_reuse"));
  for (PetscInt s = 1; s <= steps; s++) {
    compacted(&pack, s, moved);
    for (int k = 0; k < 2; k++) {
      OK(PnNetworkUpdate(net[k], moved, NULL));
      OK(PnNetworkSolveTransient(net[k], dt));
    }
  }
  assert_true(net[1]->pc_age > 1); /* it was reused */
  assert_meets_solver_tolerance(net[1], "pc reuse: reused-preconditioner answer");
  for (int k = 0; k < 2; k++) OK(PnNetworkDestroy(&net[k]));
  OK(PetscFree(moved));
  OK(PnPackFree(&pack));
}

/* Under steady compaction the pressures change smoothly: the first guess
 * extrapolated from the last step must save iterations against starting
 * from the last pressures (reset by setting them), and its answer meet the
 * same tolerance. Then a step in the drained side's pressure, which the
 * extrapolation knows nothing of, must still be solved to tolerance, and
 * so must the solve after it, in no more iterations than from the last
 * pressures (7 and 7).
 * Sixteen steps: over the first eight the saving was once 2 iterations of
 * 63, which a change of the pore areas in the last bit wiped out (a trial
 * that took one angle of each triangle as pi less the other two); over
 * steps 3-16 it is 108 against 143. */
static void extrapolated_guess_saves_iterations(void **state)
{
  const double   dt    = 1e-4;
  const PetscInt steps = 16;
  PnPack         pack;
  PnNetwork      net[2];
  PnDisk        *moved;
  PetscInt       its[2] = {0, 0};
  (void)state;
  OK(PnPackRandom(3000, 5e-5, 1e-4, 0.75, 23, 0.02, &pack));
  OK(PetscMalloc1(pack.n, &moved));
  for (int k = 0; k < 2; k++) net[k] = drained_top(&pack);
  for (PetscInt s = 1; s <= steps; s++) {
    compacted(&pack, s, moved);
    for (int k = 0; k < 2; k++) {
      PetscInt n;
      OK(PnNetworkUpdate(net[k], moved, NULL));
      if (k) OK(PnNetworkSetPressures(net[k], net[k]->pressure));
      OK(PnNetworkSolveTransient(net[k], dt));
      OK(PnNetworkGetSolveInfo(net[k], &n, NULL));
      if (s > 2) its[k] += n; /* from the third step on both have a history to use */
    }
  }
  print_message("iterations over steps 3-%d: %d extrapolated, %d from the last pressures\n", (int)steps, (int)its[0], (int)its[1]);
  assert_true(its[0] < its[1]);
  assert_meets_solver_tolerance(net[0], "extrapolated guess");
  for (int k = 0; k < 2; k++) {
    OK(PnNetworkSetBoundary(net[k], PN_SIDE_YMAX, PN_BC_PRESSURE, 1e3));
    OK(PnNetworkSolveTransient(net[k], dt));
  }
  assert_meets_solver_tolerance(net[0], "extrapolated guess, after a step in the side's pressure");
  /* the solve after the step costs no more than one from the last pressures */
  for (int k = 0; k < 2; k++) {
    OK(PnNetworkUpdate(net[k], moved, NULL));
    if (k) OK(PnNetworkSetPressures(net[k], net[k]->pressure));
    OK(PnNetworkSolveTransient(net[k], dt));
    OK(PnNetworkGetSolveInfo(net[k], &its[k], NULL));
  }
  print_message("iterations of the solve after the step: %d, %d from the last pressures\n", (int)its[0], (int)its[1]);
  assert_true(its[0] <= its[1]);
  assert_meets_solver_tolerance(net[0], "the solve after the step in the side's pressure");
  for (int k = 0; k < 2; k++) OK(PnNetworkDestroy(&net[k]));
  OK(PetscFree(moved));
  OK(PnPackFree(&pack));
}

/* An interior throat is the same whichever of its pores it is seen from:
 * see it from the lower-numbered one. */
static void canonical_throats(PnThroat *t, PetscInt n)
{
  for (PetscInt i = 0; i < n; i++)
    if (t[i].q >= 0 && t[i].q < t[i].p) t[i] = (PnThroat){t[i].b, t[i].a, t[i].q, t[i].p, t[i].bond};
}

static int compare_throats(const void *pa, const void *pb)
{
  const PnThroat *a = pa, *b = pb;
  if (a->a != b->a) return a->a < b->a ? -1 : 1;
  if (a->b != b->b) return a->b < b->b ? -1 : 1;
  return (a->p > b->p) - (a->p < b->p);
}

/* Moderate motion is repaired by flips alone. With the tolerance at
 * round-off the flipped cells must be those of a triangulation from scratch
 * (inside; at the hull the old boundary is kept, so there they may
 * differ). */
/* A network on the pack whose every power-test violation is repaired
 * (flips even for small motions), held at 1 Pa at the bottom, after one
 * transient solve. */
static PnNetwork flipping_network(const PnPack *pack)
{
  PnNetwork net;
  OK(PetscOptionsSetValue(NULL, "-porenet_update_tol", "1e-12"));
  net = network_on(pack);
  OK(PetscOptionsClearValue(NULL, "-porenet_update_tol"));
  OK(PnNetworkSetBoundary(net, PN_SIDE_YMIN, PN_BC_PRESSURE, 1.0));
  OK(PnNetworkSetUp(net));
  OK(PnNetworkSolveTransient(net, 1e-6));
  return net;
}

/* A network made by make() whose preconditioner is the followed factor. */
static PnNetwork with_factor_updates(PnNetwork (*make)(const PnPack *), const PnPack *pack)
{
  PnNetwork net;
  OK(PetscOptionsSetValue(NULL, "-porenet_factor_updates", "1"));
  net = make(pack);
  OK(PetscOptionsClearValue(NULL, "-porenet_factor_updates"));
  return net;
}

static void flips_repair_moderate_motion(void **state)
{
  PnPack       pack;
  PnNetwork    net, fresh;
  PnDisk      *moved;
  PnUpdateInfo info;
  double       worst;
  (void)state;
  OK(PnPackRandom(2000, 5e-5, 1e-4, 0.75, 29, 0.02, &pack));
  OK(PetscMalloc1(pack.n, &moved));
  net = flipping_network(&pack);
  jitter(&pack, 3e-6, 4, moved);
  {
    /* the flipped pores share their previous volume and their brine: both
     * totals are kept to round-off */
    double v0 = 0, m0 = 0, v1 = 0, m1 = 0;
    for (PetscInt i = 0; i < net->npore; i++) {
      v0 += net->volume_prev[i];
      m0 += net->volume_prev[i] * net->pressure[i];
    }
    OK(PnNetworkUpdate(net, moved, &info));
    for (PetscInt i = 0; i < net->npore; i++) {
      v1 += net->volume_prev[i];
      m1 += net->volume_prev[i] * net->pressure[i];
    }
    print_message("update after 0.04 r jitter: %d flips, retriangulated %d, kept %d, new %d; previous volume %.3g -> %.3g, x pressure %.3g -> %.3g\n",
                  (int)info.flips, (int)info.retriangulated, (int)info.pores_kept, (int)info.pores_new, v0, v1, m0, m1);
    assert_true(info.rebuilt && info.flips > 0 && !info.retriangulated);
    assert_true(PetscAbsReal(v1 - v0) <= 1e-13 * v0 && PetscAbsReal(m1 - m0) <= 1e-13 * PetscAbsReal(m0));
  }
  OK(PnNetworkPowerTest(net, &worst));
  assert_true(worst <= net->update_tol);
  {
    PnPack moved_pack = {pack.n, moved, PETSC_TRUE, {pack.box[0], pack.box[1], pack.box[2], pack.box[3]}};
    PetscInt misses = 0, interior = 0;
    fresh = network_on(&moved_pack);
    OK(PnNetworkSetUp(fresh));
    /* interior cells: every throat leads to another cell */
    for (PetscInt p = 0; p < net->npore; p++) {
      PetscBool inner = PETSC_TRUE, found = PETSC_FALSE;
      for (PetscInt c = net->cell_ptr[p]; c < net->cell_ptr[p + 1]; c++)
        if (net->throat[net->corner_throat_next[c]].q < 0) inner = PETSC_FALSE;
      if (!inner) continue;
      interior++;
      for (PetscInt q = 0; q < fresh->npore && !found; q++) {
        PetscBool same = fresh->cell_ptr[q + 1] - fresh->cell_ptr[q] == net->cell_ptr[p + 1] - net->cell_ptr[p] ? PETSC_TRUE : PETSC_FALSE;
        for (PetscInt c = net->cell_ptr[p]; same && c < net->cell_ptr[p + 1]; c++) {
          PetscBool has = PETSC_FALSE;
          for (PetscInt e = fresh->cell_ptr[q]; e < fresh->cell_ptr[q + 1]; e++) has = has || fresh->cell_grain[e] == net->cell_grain[c];
          same = has;
        }
        found = same;
      }
      if (!found) misses++;
    }
    print_message("flipped vs fresh: %d of %d interior cells differ; pores %d vs %d\n", (int)misses, (int)interior, (int)net->npore, (int)fresh->npore);
    assert_int_equal(misses, 0);
    OK(PnNetworkDestroy(&fresh));
  }
  {
    /* the throats the flips patched in place are those the cells give when
     * built from scratch (as sets), each an edge of its cells with the
     * corners linked to it */
    PetscInt  nt = net->nthroat, *link;
    PnThroat *patched, *built;
    OK(PetscMalloc3(nt, &patched, nt, &built, net->ncorner, &link));
    OK(PetscArraycpy(patched, net->throat, nt));
    OK(PetscArraycpy(link, net->corner_throat_next, net->ncorner));
    OK(PetscFree(net->corner_throat_next));
    OK(PnNetworkLinkThroats(net));
    for (PetscInt c = 0; c < net->ncorner; c++) assert_int_equal(link[c], net->corner_throat_next[c]);
    OK(PetscFree(net->corner_throat_next));
    OK(PetscFree(net->throat));
    OK(PnNetworkBuildThroats(net));
    assert_int_equal(net->nthroat, nt);
    OK(PetscArraycpy(built, net->throat, nt));
    canonical_throats(patched, nt);
    canonical_throats(built, nt);
    qsort(patched, (size_t)nt, sizeof(*patched), compare_throats);
    qsort(built, (size_t)nt, sizeof(*built), compare_throats);
    for (PetscInt t = 0; t < nt; t++) assert_memory_equal(&patched[t], &built[t], sizeof(PnThroat));
    OK(PetscFree3(patched, built, link));
    OK(PnNetworkFinishTopology(net, PETSC_TRUE, 0, NULL)); /* geometry for the rebuilt throats */
  }
  /* the preconditioner of the matrix before the flips serves the new one,
   * and the answer still meets the solver tolerance on the new system */
  OK(PnNetworkSolveTransient(net, 1e-6));
  assert_true(net->P != net->A);
  assert_meets_solver_tolerance(net, "after flips, the old preconditioner");
  OK(PetscFree(moved));
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

/* The factor followed by rank updates, on the matrices of one network
 * before and after flips (a new pattern: pairs gained and lost). */
typedef struct {
  PnFactor f;
  double   scale;
} FactorContext;

static PetscErrorCode apply_followed_factor(PC pc, Vec x, Vec y)
{
  FactorContext *ctx;
  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &ctx));
  PetscCall(PnFactorSolve(ctx->f, ctx->scale, x, y));
  PetscFunctionReturn(0);
}

/* CG iterations on A with the factor as preconditioner, from x = 0 until
 * the natural norm of the residual, sqrt(r^T M^-1 r), has fallen by 1e-10. */
static PetscInt cg_iterations(Mat A, FactorContext *ctx)
{
  KSP      ksp;
  PC       pc;
  Vec      x, b;
  PetscInt its;
  OK(MatCreateVecs(A, &x, &b));
  OK(VecSet(b, 1.0));
  OK(KSPCreate(PETSC_COMM_SELF, &ksp));
  OK(KSPSetType(ksp, KSPCG));
  OK(KSPSetNormType(ksp, KSP_NORM_NATURAL));
  OK(KSPSetTolerances(ksp, 1e-10, 1e-300, PETSC_MAX_REAL, 1000));
  OK(KSPSetOperators(ksp, A, A));
  OK(KSPGetPC(ksp, &pc));
  OK(PCSetType(pc, PCSHELL));
  OK(PCShellSetContext(pc, ctx));
  OK(PCShellSetApply(pc, apply_followed_factor));
  OK(KSPSolve(ksp, b, x));
  OK(KSPGetIterationNumber(ksp, &its));
  OK(KSPDestroy(&ksp));
  OK(VecDestroy(&x));
  OK(VecDestroy(&b));
  return its;
}

static void factor_follows_the_matrix(void **state)
{
  PnPack        pack;
  PnNetwork     net;
  PnDisk       *moved;
  PnUpdateInfo  info;
  Mat           A0;
  double        scale0;
  FactorContext ctx;
  PetscInt      changed, its_stale, its_followed;
  (void)state;
  OK(PnPackRandom(2000, 5e-5, 1e-4, 0.75, 29, 0.02, &pack));
  OK(PetscMalloc1(pack.n, &moved));
  net = flipping_network(&pack);
  OK(MatDuplicate(net->A, MAT_COPY_VALUES, &A0));
  scale0 = net->matrix_scale;
  jitter(&pack, 3e-6, 4, moved);
  OK(PnNetworkUpdate(net, moved, &info));
  OK(PnNetworkSolveTransient(net, 1e-6));
  assert_true(info.flips > 0 && !info.retriangulated);
  ctx.scale = net->matrix_scale;
  OK(PnFactorCreate(&ctx.f));
  /* every term that changed at all brought in: the factor is the new
   * matrix's, to round-off */
  OK(PnFactorBuild(ctx.f, A0, scale0));
  OK(PnFactorFollow(ctx.f, net->A, net->matrix_scale, 1e-14, &changed));
  {
    Vec          x, ax, y;
    PetscReal    err, norm;
    PetscRandom  rnd;
    OK(MatCreateVecs(net->A, &x, &ax));
    OK(VecDuplicate(x, &y));
    OK(PetscRandomCreate(PETSC_COMM_SELF, &rnd));
    OK(VecSetRandom(x, rnd));
    OK(MatMult(net->A, x, ax));
    OK(PnFactorSolve(ctx.f, net->matrix_scale, ax, y));
    OK(VecAXPY(y, -1.0, x));
    OK(VecNorm(y, NORM_2, &err));
    OK(VecNorm(x, NORM_2, &norm));
    print_message("factor followed through %d flips by %d terms: ||M^-1 A x - x|| / ||x|| = %.2g\n", (int)info.flips, (int)changed, err / norm);
    assert_true(changed > 0 && err <= 1e-8 * norm);
    OK(PetscRandomDestroy(&rnd));
    OK(VecDestroy(&x));
    OK(VecDestroy(&ax));
    OK(VecDestroy(&y));
  }
  /* followed only where a term moved by more than half: the eigenvalues of
   * M^-1 A lie in [1/1.5, 1/0.5], condition number k = 3, and CG's
   * Chebyshev bound on the energy norm of the error, 2 rho^m with
   * rho = (sqrt k - 1)/(sqrt k + 1), times sqrt k for the natural norm,
   * reaches 1e-10 at m = ln(2 sqrt(3) 1e10)/ln(1/rho) = 18.4 */
  OK(PnFactorBuild(ctx.f, A0, scale0));
  its_stale = cg_iterations(net->A, &ctx);
  OK(PnFactorFollow(ctx.f, net->A, net->matrix_scale, 0.5, &changed));
  its_followed = cg_iterations(net->A, &ctx);
  print_message("CG iterations to 1e-10 from zero: %d on the factor before the flips, %d followed (%d terms)\n", (int)its_stale, (int)its_followed, (int)changed);
  assert_true(its_followed <= 19);
  OK(PnFactorDestroy(&ctx.f));
  OK(MatDestroy(&A0));
  OK(PetscFree(moved));
  OK(PnNetworkDestroy(&net));
  OK(PnPackFree(&pack));
}

/* Transient steps of flipping grains on a reused, followed factor: the
 * answer meets the solver tolerance, as with every other preconditioner. */
static void followed_factor_within_tolerance(void **state)
{
  PnPack    pack;
  PnNetwork net;
  PnDisk   *moved;
  PetscInt  followed = 0;
  (void)state;
  OK(PnPackRandom(2000, 5e-5, 1e-4, 0.75, 31, 0.02, &pack));
  OK(PetscMalloc1(pack.n, &moved));
  net = with_factor_updates(network_on, &pack);
  OK(PnNetworkSetBoundary(net, PN_SIDE_YMAX, PN_BC_PRESSURE, 0));
  OK(PnNetworkSetUp(net));
  OK(PnNetworkSolveTransient(net, 1e-6));
  for (PetscInt s = 1; s <= 6; s++) {
    jitter(&pack, 2e-6, 100 + (unsigned long)s, moved);
    OK(PnNetworkUpdate(net, moved, NULL));
    OK(PnNetworkSolveTransient(net, 1e-6));
    if (net->pc_age > 1 && net->factor_changes > 0) followed++;
    assert_meets_solver_tolerance(net, "followed factor");
  }
  assert_true(followed > 0);
  OK(PnNetworkDestroy(&net));
  OK(PetscFree(moved));
  OK(PnPackFree(&pack));
}

/* The matrix pattern against the throats, not the code that built it:
 * every row sorted and holding its diagonal where diag_pos says; each
 * interior throat's two positions in its pores' rows at the other pore's
 * column, a hull throat's none; no row longer than its throats make it. */
static void assert_pattern_matches_throats(PnNetwork net)
{
  const PetscInt *ia, *ja;
  PetscInt        n, *length;
  PetscBool       done;
  OK(MatGetRowIJ(net->A, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done));
  assert_true(done && n == net->npore);
  OK(PetscCalloc1(n, &length));
  for (PetscInt i = 0; i < n; i++) {
    for (PetscInt k = ia[i] + 1; k < ia[i + 1]; k++) assert_true(ja[k - 1] < ja[k]);
    assert_true(net->diag_pos[i] >= ia[i] && net->diag_pos[i] < ia[i + 1] && ja[net->diag_pos[i]] == i);
    length[i] = 1;
  }
  for (PetscInt t = 0; t < net->nthroat; t++) {
    const PnThroat *th = &net->throat[t];
    const PetscInt  at_p = net->throat_pos[2 * t], at_q = net->throat_pos[2 * t + 1];
    if (th->q < 0) {
      assert_true(at_p == -1 && at_q == -1);
      continue;
    }
    assert_true(at_p >= ia[th->p] && at_p < ia[th->p + 1] && ja[at_p] == th->q);
    assert_true(at_q >= ia[th->q] && at_q < ia[th->q + 1] && ja[at_q] == th->p);
    length[th->p]++; /* two throats between the same pores share an entry: at most */
    length[th->q]++;
  }
  for (PetscInt i = 0; i < n; i++) assert_true(ia[i + 1] - ia[i] <= length[i]);
  OK(MatRestoreRowIJ(net->A, 0, PETSC_FALSE, PETSC_FALSE, &n, &ia, &ja, &done));
  OK(PetscFree(length));
}

/* With the followed factor, flips patch the rows of the matrix pattern
 * they change in place (the same matrix object); the patched pattern
 * matches the throats, and the transient solve on it, and on patches of
 * patches, meets the solver tolerance. */
static void patched_pattern_matches_throats(void **state)
{
  PnPack       pack;
  PnNetwork    net;
  PnDisk      *moved;
  PnUpdateInfo info;
  PetscInt     patched_steps = 0;
  (void)state;
  OK(PnPackRandom(2000, 5e-5, 1e-4, 0.75, 29, 0.02, &pack));
  OK(PetscMalloc1(pack.n, &moved));
  net = with_factor_updates(flipping_network, &pack);
  for (PetscInt s = 1; s <= 4; s++) {
    PetscObjectId before, after;
    jitter(&pack, 1.5e-6 * (PetscReal)s, 40 + (unsigned long)s, moved);
    OK(PetscObjectGetId((PetscObject)net->A, &before));
    OK(PnNetworkUpdate(net, moved, &info));
    OK(PetscObjectGetId((PetscObject)net->A, &after));
    assert_true(info.rebuilt && info.flips > 0 && !info.retriangulated && !info.dropped);
    print_message("step %d: %d flips, pattern %s\n", (int)s, (int)info.flips, after == before ? "patched in place" : "built");
    if (after == before) patched_steps++;
    assert_pattern_matches_throats(net);
    OK(PnNetworkSolveTransient(net, 1e-6));
    assert_meets_solver_tolerance(net, after == before ? "patched pattern" : "built pattern");
  }
  assert_true(patched_steps >= 2);
  OK(PnNetworkDestroy(&net));
  OK(PetscFree(moved));
  OK(PnPackFree(&pack));
}

/* Two brine pores flipped with each other pool their pressure as a mean
 * weighted by their previous volumes, of which a pore closed by overlaps
 * has none: its swept volume below zero counts as nothing, and the mean
 * stays between the two pressures (weighted by -0.5 and 1 it was -1). */
static void flip_pressure_mean(void **state)
{
  PnDisk       disk[4] = {{8, -1.5, 1}, {10.5, -3.2, 1}, {13, -1.5, 1}, {10.5, 0, 1}};
  const double box[4]  = {6, 15, -8, 2}, press[2] = {0, 1};
  PnNetwork    net;
  PnUpdateInfo info;
  (void)state;
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, 4, disk));
  OK(PnNetworkSetBox(net, box));
  net->hull_max_gap = 100;
  OK(PnNetworkSetUp(net));
  assert_int_equal(net->npore, 2);
  OK(PnNetworkSetPressures(net, press));
  net->volume_prev[0] = 1;
  net->volume_prev[1] = -0.5;
  disk[1].y           = -6;
  OK(PnNetworkUpdate(net, disk, &info));
  assert_int_equal(info.flips, 1);
  print_message("flipped pair: pressures %g and %g from 0 and 1\n", net->pressure[0], net->pressure[1]);
  for (PetscInt p = 0; p < 2; p++) assert_true(net->pressure[p] == 0);
  OK(PnNetworkDestroy(&net));
}

int main(int argc, char **argv)
{
  const struct CMUnitTest tests[] = {cmocka_unit_test(keeps_identities), cmocka_unit_test(flips_repair_moderate_motion),
                                     cmocka_unit_test(preconditioner_reuse_within_tolerance), cmocka_unit_test(extrapolated_guess_saves_iterations),
                                     cmocka_unit_test(factor_follows_the_matrix), cmocka_unit_test(followed_factor_within_tolerance), cmocka_unit_test(patched_pattern_matches_throats),
                                     cmocka_unit_test(flip_pressure_mean)};
  return RUN(tests);
}
