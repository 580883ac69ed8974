/* Uniaxial flow test (the seed's Figures 1 and 2): the bonded sample in a
 * pressure cell (side walls and base fixed, no flow through the sides), the
 * top wall held at sigma_v and drained (p = 0), a pressure step p_in at the
 * base at t = 0. The DEM-coupled inflow, outflow and pressure profile are
 * compared with 1D diffusion, c = k / (mu S), S = n / K_f + alpha / K_v,
 * where the porosity n and the permeability k come from the network, and
 * the drained modulus K_v and the Biot coefficient alpha = dV_pore / dV_bulk
 * from an unloading step of the same sample in the DEM, all measured before
 * the flow starts.
 *
 * Why alpha: see scene_util.h. */
#include <math.h>

#include "scene_util.h"
#include "theory.h"

#define NBINS 10

typedef struct {
  double        p_in, area, qref, err_p, T_min;
  DpPoroelastic pe;
  DpTable       rec; /* t, q_in, q_out */
  FILE         *series, *profile;
} UniaxialFlow;

static PetscErrorCode set_from_options(DpCoupler dp, void *ctx)
{
  UniaxialFlow *s = (UniaxialFlow *)ctx;

  PetscFunctionBeginUser;
  s->p_in          = 0.1 * dp->sigma_v;
  s->T_min         = 0.05;
  PetscOptionsBegin(dp->comm, NULL, "Scene uniaxial-flow", NULL);
  PetscCall(PetscOptionsReal("-uniaxial_p_in", "Inlet pressure step (Pa); default 0.1 sigma_v", NULL, s->p_in, &s->p_in, NULL));
  PetscCall(PetscOptionsReal("-uniaxial_T_min", "Errors are taken over T = c t / H^2 >= T_min (the step rings the skeleton before)", NULL, s->T_min, &s->T_min, NULL));
  PetscOptionsEnd();
  PetscCheck(s->p_in > 0 && s->p_in < dp->sigma_v, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-uniaxial_p_in %g must be in (0, sigma_v = %g)", s->p_in, dp->sigma_v);
  s->rec.ncol = 3;
  PetscFunctionReturn(0);
}

static PetscErrorCode start(DpCoupler dp, void *ctx)
{
  UniaxialFlow *s = (UniaxialFlow *)ctx;
  char          path[PETSC_MAX_PATH_LEN];
  double        H;

  PetscFunctionBeginUser;
  /* p_in / 2 is the mean effective-stress drop the pressure step causes. */
  PetscCall(DpMeasureDrained(dp, 0.5 * s->p_in, &s->pe));
  PetscCall(DpDrainedStage(dp, dp->sigma_v, &H)); /* the flow starts at sigma_v */
  dp->bc_type[PN_SIDE_XMIN] = dp->bc_type[PN_SIDE_XMAX] = PN_BC_NOFLOW;
  dp->bc_type[PN_SIDE_YMIN] = dp->bc_type[PN_SIDE_YMAX] = PN_BC_PRESSURE;
  dp->bc_pressure[PN_SIDE_YMIN] = s->p_in;
  dp->bc_pressure[PN_SIDE_YMAX] = 0;
  dp->scene_step0               = dp->step;
  PetscCall(DpCouplerFlowStart(dp, 0));
  PetscCall(DpMeasureNetwork(dp, &s->pe));
  s->area = s->pe.W * dp->thickness;
  s->qref = s->pe.k * s->p_in * s->area / (s->pe.mu * s->pe.H);
  if (dp->rank == 0) {
    PetscCall(DpOutputPath(dp, "uniaxial_series.csv", path));
    s->series = fopen(path, "w");
    PetscCall(DpOutputPath(dp, "uniaxial_profile.csv", path));
    s->profile = fopen(path, "w");
    PetscCheck(s->series && s->profile, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write the CSV files in %s", dp->outdir);
    fprintf(s->series, "# uniaxial flow: p_in %g Pa, H %g m, W %g m, h %g m, k %g m^2, mu %g Pa s, K_f %g Pa, K_v %g Pa, alpha %g, n %g, c %g m^2/s\n", s->p_in, s->pe.H,
            s->pe.W, dp->thickness, s->pe.k, s->pe.mu, s->pe.Kf, s->pe.Kv, s->pe.alpha, s->pe.n, s->pe.c);
    fprintf(s->series, "t,T,q_in,q_out,q_in_theory,q_out_theory\n");
    fprintf(s->profile, "t,T,z,p,p_theory\n");
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode report(DpCoupler dp, void *ctx)
{
  UniaxialFlow *s = (UniaxialFlow *)ctx;
  const double  t = DpCouplerSceneTime(dp), T = s->pe.c * t / (s->pe.H * s->pe.H);
  double        row[3], tin, tout, pm[NBINS];

  PetscFunctionBeginUser;
  if (dp->rank) PetscFunctionReturn(0);
  row[0] = t;
  PetscCall(PnNetworkGetBoundaryInflow(dp->net, PN_SIDE_YMIN, &row[1]));
  PetscCall(PnNetworkGetBoundaryInflow(dp->net, PN_SIDE_YMAX, &row[2]));
  row[2] = -row[2];
  PetscCall(DpTableAppend(&s->rec, row));
  DpStepFluxes(T, &tin, &tout);
  fprintf(s->series, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, T, row[1], row[2], tin * s->qref, tout * s->qref);
  fflush(s->series);
  /* Layer means of the pore pressures against the solution at the layer
   * centres; the end layers, whose pores crowd against the walls, are not
   * compared. */
  PetscCall(DpLayerPressures(dp, NBINS, pm));
  for (int b = 0; b < NBINS; b++) {
    const double z = (b + 0.5) / NBINS, pt = s->p_in * DpStepPressure(z, T);
    fprintf(s->profile, "%.9g,%.9g,%.6g,%.9g,%.9g\n", t, T, z, pm[b], pt);
    if (b > 0 && b < NBINS - 1 && T >= s->T_min) s->err_p = PetscMax(s->err_p, fabs(pm[b] - pt) / s->p_in);
  }
  fflush(s->profile);
  PetscFunctionReturn(0);
}

typedef struct {
  const UniaxialFlow *s;
  int                 col; /* 1 inflow, 2 outflow */
} FluxFit;

/* Max |q - q_theory| / q_steady over the records with T >= T_min for a
 * diffusivity c (T measured with the predicted c, so the window is fixed). */
static double flux_error(double c, void *ctx)
{
  const FluxFit      *fit = (const FluxFit *)ctx;
  const UniaxialFlow *s   = fit->s;
  double              err = 0;
  for (PetscInt r = 0; r < s->rec.nrow; r++) {
    const double *row = &s->rec.v[3 * r], L2 = s->pe.H * s->pe.H;
    double        tin, tout;
    if (s->pe.c * row[0] / L2 < s->T_min) continue;
    DpStepFluxes(c * row[0] / L2, &tin, &tout);
    err = PetscMax(err, fabs(row[fit->col] - (fit->col == 1 ? tin : tout) * s->qref) / s->qref);
  }
  return err;
}

static PetscErrorCode finish(DpCoupler dp, void *ctx)
{
  UniaxialFlow *s = (UniaxialFlow *)ctx;

  PetscFunctionBeginUser;
  if (dp->rank == 0) {
    FluxFit      in = {s, 1}, out = {s, 2};
    const double err_in = flux_error(s->pe.c, &in), err_out = flux_error(s->pe.c, &out);
    double       k_back, k_end, kx, c_fit;
    PetscCheck(s->rec.nrow > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "uniaxial-flow: no report was made (-coupler_steps < -coupler_report)");
    /* The final mean of inflow and outflow gives k back (their difference
     * is what the skeleton still stores or releases as it creeps); the
     * outflow curve gives c. */
    k_back = 0.5 * (s->rec.v[3 * (s->rec.nrow - 1) + 1] + s->rec.v[3 * (s->rec.nrow - 1) + 2]) * s->pe.mu * (dp->walls.pos[PN_SIDE_YMAX] - dp->walls.pos[PN_SIDE_YMIN]) /
             (s->p_in * s->area);
    c_fit  = DpMinimizeLog(flux_error, &out, s->pe.c / 4, s->pe.c * 4);
    /* The flow itself changes the sample (lower effective stress, wider
     * gaps): the network's permeability now is what the final flow checks. */
    PetscCall(PnNetworkPermeability(dp->net, &kx, &k_end));
    fclose(s->series);
    fclose(s->profile);
    s->series = s->profile = NULL;
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "uniaxial-flow: max error vs 1D diffusion (T >= %g): inflow %.4f, outflow %.4f (of the steady rate), pressure %.4f (of p_in)\n",
                          s->T_min, err_in, err_out, s->err_p));
    PetscCall(PetscPrintf(PETSC_COMM_SELF,
                          "uniaxial-flow: k from the network %.5g m^2 at the start, %.5g at the end, from the final flow %.5g m^2; c predicted %.5g, fitted to the outflow %.5g m^2/s (ratio %.4f)\n",
                          s->pe.k, k_end, k_back, s->pe.c, c_fit, c_fit / s->pe.c));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "k=%.6g k_end=%.6g k_back=%.6g Kv=%.6g alpha=%.6g n=%.6g c=%.6g c_fit=%.6g err_qin=%.6g err_qout=%.6g err_p=%.6g\n", s->pe.k, k_end, k_back,
                          s->pe.Kv, s->pe.alpha, s->pe.n, s->pe.c, c_fit, err_in, err_out, s->err_p));
  }
  PetscCall(DpTableFree(&s->rec));
  PetscFunctionReturn(0);
}

static PetscErrorCode checkpoint(DpCoupler dp, void *ctx, hid_t g)
{
  UniaxialFlow *s = (UniaxialFlow *)ctx;
  (void)dp;
  return DpPoroSceneCheckpoint(g, s, sizeof(*s), &s->rec, s->series, s->profile);
}

static PetscErrorCode restore(DpCoupler dp, void *ctx, hid_t g)
{
  UniaxialFlow *s = (UniaxialFlow *)ctx;
  return DpPoroSceneRestore(dp, g, "uniaxial", s, sizeof(*s), &s->rec, &s->series, &s->profile);
}

const DpScene DpSceneUniaxialFlow = {"uniaxial-flow", "pressure step across a confined bonded sample, against 1D diffusion", sizeof(UniaxialFlow),
                                     set_from_options, start, report, finish, NULL, checkpoint, restore};
