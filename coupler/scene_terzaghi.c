/* Terzaghi consolidation of the bonded sample: oedometric cell (side walls
 * and base fixed and sealed), drained top (p = 0) under the stress-
 * controlled top wall. The sample is unloaded to sigma_v - q and settled,
 * then at t = 0 the top load steps back to sigma_v. With the drained
 * properties measured in the DEM (scene_util.h): the undrained pore
 * pressure p0 = alpha q / (K_v S), c_v = k / (mu S), and
 *   p(z, t) = p0 sum_m (2 / M) sin(M z / H) exp(-M^2 T_v),  z from the top,
 *   U(T_v)  = settlement / (q H / K_v).
 * Reported: max |U - U_theory| over 0.01 <= T_v <= 2 and the c_v that fits
 * the settlement curve, against the predicted one; the Skempton
 * coefficient of the step, p(0+) / q, against alpha / (K_v S). The modulus
 * is the reloading one (the step reloads the sample to sigma_v). */
#include <math.h>

#include "scene_util.h"
#include "theory.h"

#define NBINS 10

typedef struct {
  double        q, H0, p0, B_measured, err_U, U_end, Kv_unload, T_window[2];
  DpPoroelastic pe;
  DpTable       rec; /* t, settlement, mean pore pressure */
  FILE         *series, *profile;
} Terzaghi;

static PetscErrorCode set_from_options(DpCoupler dp, void *ctx)
{
  Terzaghi *s = (Terzaghi *)ctx;

  PetscFunctionBeginUser;
  s->q             = 0.1 * dp->sigma_v;
  s->T_window[0]   = 0.01;
  s->T_window[1]   = 2;
  PetscOptionsBegin(dp->comm, NULL, "Scene terzaghi", NULL);
  PetscCall(PetscOptionsReal("-terzaghi_q", "Load step on the top wall (Pa); default 0.1 sigma_v", NULL, s->q, &s->q, NULL));
  PetscOptionsEnd();
  PetscCheck(s->q > 0 && s->q < dp->sigma_v, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-terzaghi_q %g must be in (0, sigma_v = %g)", s->q, dp->sigma_v);
  s->rec.ncol = 3;
  PetscFunctionReturn(0);
}

static double height(DpCoupler dp)
{
  return dp->walls.pos[PN_SIDE_YMAX] - dp->walls.pos[PN_SIDE_YMIN];
}

static PetscErrorCode start(DpCoupler dp, void *ctx)
{
  Terzaghi *s = (Terzaghi *)ctx;
  char      path[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  /* ends at rest at sigma_v - q, where the step starts */
  PetscCall(DpMeasureDrained(dp, s->q, &s->pe));
  s->Kv_unload = s->pe.Kv;
  s->pe.Kv     = s->pe.Kv_reload;
  dp->scene_step0               = dp->step;
  PetscCall(DpCouplerFlowStart(dp, 0));
  PetscCall(DpMeasureNetwork(dp, &s->pe));
  s->H0                          = height(dp);
  s->p0                          = s->pe.alpha * s->q / (s->pe.Kv * s->pe.S); /* alpha_s = 1 */
  dp->walls.target[PN_SIDE_YMAX] = dp->sigma_v;
  if (dp->rank == 0) {
    PetscCall(DpOutputPath(dp, "terzaghi_series.csv", path));
    s->series = fopen(path, "w");
    PetscCall(DpOutputPath(dp, "terzaghi_profile.csv", path));
    s->profile = fopen(path, "w");
    PetscCheck(s->series && s->profile, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write the CSV files in %s", dp->outdir);
    fprintf(s->series, "# terzaghi: q %g Pa, H %g m, W %g m, h %g m, k %g m^2, mu %g Pa s, K_f %g Pa, K_v %g Pa, alpha %g, n %g, c_v %g m^2/s, p0 %g Pa\n", s->q, s->pe.H,
            s->pe.W, dp->thickness, s->pe.k, s->pe.mu, s->pe.Kf, s->pe.Kv, s->pe.alpha, s->pe.n, s->pe.c, s->p0);
    fprintf(s->series, "t,T,U,U_theory,p_mean,p_mean_theory\n");
    fprintf(s->profile, "t,T,depth,p,p_theory\n");
  }
  PetscCall(PetscPrintf(dp->comm, "terzaghi: load step %g Pa; predicted undrained pore pressure %.5g Pa (Skempton B %.4f)\n", s->q, s->p0, s->p0 / s->q));
  PetscFunctionReturn(0);
}

static PetscErrorCode report(DpCoupler dp, void *ctx)
{
  Terzaghi    *s = (Terzaghi *)ctx;
  const double t = DpCouplerSceneTime(dp), T = s->pe.c * t / (s->pe.H * s->pe.H), final = s->q * s->H0 / s->pe.Kv;
  double       row[3], pm[NBINS], U, Ut;

  PetscFunctionBeginUser;
  if (dp->rank) PetscFunctionReturn(0);
  PetscCall(DpLayerPressures(dp, NBINS, pm));
  row[0] = t;
  row[1] = s->H0 - height(dp);
  row[2] = 0;
  for (int b = 0; b < NBINS; b++) row[2] += pm[b] / NBINS;
  PetscCall(DpTableAppend(&s->rec, row));
  U  = row[1] / final;
  s->U_end = U;
  Ut = DpTerzaghiDegree(T);
  fprintf(s->series, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, T, U, Ut, row[2], s->p0 * (1 - Ut));
  fflush(s->series);
  if (T >= s->T_window[0] && T <= s->T_window[1]) s->err_U = PetscMax(s->err_U, fabs(U - Ut));
  for (int b = 0; b < NBINS; b++) {
    const double depth = 1 - (b + 0.5) / NBINS; /* from the drained top */
    fprintf(s->profile, "%.9g,%.9g,%.6g,%.9g,%.9g\n", t, T, depth, pm[b], s->p0 * DpTerzaghiPressure(depth, T));
  }
  fflush(s->profile);
  if (s->rec.nrow == 1) s->B_measured = row[2] / s->q / (1 - Ut);
  PetscFunctionReturn(0);
}

/* Max |U - U_theory(c t / H^2)| over the records in the T window of the
 * predicted c. */
static double settlement_error(double c, void *ctx)
{
  const Terzaghi *s     = (const Terzaghi *)ctx;
  const double    final = s->q * s->H0 / s->pe.Kv, L2 = s->pe.H * s->pe.H;
  double          err   = 0;
  for (PetscInt r = 0; r < s->rec.nrow; r++) {
    const double *row = &s->rec.v[3 * r], T = s->pe.c * row[0] / L2;
    if (T < s->T_window[0] || T > s->T_window[1]) continue;
    err = PetscMax(err, fabs(row[1] / final - DpTerzaghiDegree(c * row[0] / L2)));
  }
  return err;
}

static PetscErrorCode finish(DpCoupler dp, void *ctx)
{
  Terzaghi *s = (Terzaghi *)ctx;

  PetscFunctionBeginUser;
  if (dp->rank == 0) {
    double c_fit;
    PetscCheck(s->rec.nrow > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "terzaghi: no report was made (-coupler_steps < -coupler_report)");
    c_fit = DpMinimizeLog(settlement_error, s, s->pe.c / 4, s->pe.c * 4);
    fclose(s->series);
    fclose(s->profile);
    s->series = s->profile = NULL;
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "terzaghi: max |U - U_theory| over %g <= T_v <= %g: %.4f; c_v predicted %.5g, fitted %.5g m^2/s (ratio %.4f); Skempton B %.4f measured at the first report, %.4f predicted\n",
                          s->T_window[0], s->T_window[1], s->err_U, s->pe.c, c_fit, c_fit / s->pe.c, s->B_measured, s->p0 / s->q));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "err_U=%.6g U_end=%.6g cv=%.6g cv_fit=%.6g cv_ratio=%.6g alpha=%.6g Kv=%.6g Kv_unload=%.6g k=%.6g B=%.6g B_theory=%.6g\n", s->err_U, s->U_end, s->pe.c, c_fit,
                          c_fit / s->pe.c, s->pe.alpha, s->pe.Kv, s->Kv_unload, s->pe.k, s->B_measured, s->p0 / s->q));
  }
  PetscCall(DpTableFree(&s->rec));
  PetscFunctionReturn(0);
}

static PetscErrorCode checkpoint(DpCoupler dp, void *ctx, hid_t g)
{
  Terzaghi *s = (Terzaghi *)ctx;
  (void)dp;
  return DpPoroSceneCheckpoint(g, s, sizeof(*s), &s->rec, s->series, s->profile);
}

static PetscErrorCode restore(DpCoupler dp, void *ctx, hid_t g)
{
  Terzaghi *s = (Terzaghi *)ctx;
  return DpPoroSceneRestore(dp, g, "terzaghi", s, sizeof(*s), &s->rec, &s->series, &s->profile);
}

const DpScene DpSceneTerzaghi = {"terzaghi", "load step on a drained-top oedometer sample, against Terzaghi consolidation", sizeof(Terzaghi), set_from_options, start, report, finish, NULL, checkpoint, restore};
