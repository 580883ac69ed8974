/* The coupler object: options, the LIGGGHTS instance, sample preparation,
 * and the per-step callback that carries bonds, walls, damping and the
 * coupling to the pore network. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <library.h> /* LIGGGHTS C library interface */

#include "coupler_impl.h"

#ifndef DEMPORE_INPUTS_DIR
#define DEMPORE_INPUTS_DIR "liggghts_inputs"
#endif

static PetscLogEvent DP_EVENT_DEM, DP_EVENT_BONDS, DP_EVENT_COUPLE, DP_EVENT_NETWORK_SETUP, DP_EVENT_SPLIT;

/* LIGGGHTS writes its errors to its log (its screen output is off, the
 * progress lines are ours) and then exits the process; this makes its last
 * word reach the user. */
static char liggghts_log[PETSC_MAX_PATH_LEN];
static int  liggghts_running;

static void report_liggghts_exit(void)
{
  char  line[1024], last[1024] = "";
  FILE *fp;
  if (!liggghts_running || !(fp = fopen(liggghts_log, "r"))) return;
  while (fgets(line, sizeof(line), fp))
    if (!strncmp(line, "ERROR", 5)) PetscStrncpy(last, line, sizeof(last));
  fclose(fp);
  if (last[0]) fprintf(stderr, "dempore: LIGGGHTS stopped the run: %s(full log: %s)\n", last, liggghts_log);
}


PetscErrorCode DpCouplerCreate(MPI_Comm comm, DpCoupler *out)
{
  DpCoupler dp;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&dp));
  dp->comm = comm;
  PetscCallMPI(MPI_Comm_rank(comm, &dp->rank));
  PetscCallMPI(MPI_Comm_size(comm, &dp->size));
  dp->ngrain         = 400;
  dp->seed           = 1;
  dp->rmin           = 0.4e-3;
  dp->rmax           = 0.6e-3;
  dp->phi0           = 0.75;
  dp->aspect         = 2;
  dp->layer_scale    = 0.5;
  dp->density        = 2650;
  /* Quasi-static DEM: the grains' inertial time must stay short against
   * the loading (inertial number << 1) and the explicit coupling to stiff
   * brine stable; at the physical mass (1) the gas-injection case blew a
   * grain through a wall at 170 m/s. 1000 is what earlier versions used
   * unknowingly for 1 mm thickness (LIGGGHTS took rho as mass per area),
   * now the same for every grain size, so the mechanics stay
   * scale-invariant. */
  dp->mass_scaling   = 1000;
  dp->youngs         = 1e9;
  dp->poisson        = 0.3;
  dp->restitution    = 0.3;
  dp->friction       = 0.5;
  dp->damping        = 0.7;
  dp->sigma_v        = 1e5;
  dp->sigma_h        = 1e5;
  dp->prep_tol       = 0.02;
  dp->prep_max_steps = 400000;
  dp->prep_min_steps = 0;
  dp->settle_steps   = 5000;
  dp->drained_tol       = 1e-3;
  dp->drained_max_steps = 2000000;
  dp->bond_par       = (DpBondParams){.kn = 0, .ks = 0, .sigma_t = 1e6, .tau = 1e6};
  dp->bond_lambda    = 1;
  dp->bond_fraction  = 1;
  dp->interval       = 10;
  dp->report_steps   = 1000;
  dp->scene_steps    = 10000;
  dp->last_step      = -1;
  PetscCall(PetscStrncpy(dp->outdir, "dempore_out", sizeof(dp->outdir)));
  PetscCall(PetscStrncpy(dp->inputs, DEMPORE_INPUTS_DIR, sizeof(dp->inputs)));
  PetscCall(PetscStrncpy(dp->scene_name, "uniaxial-flow", sizeof(dp->scene_name)));
  PetscCall(DpBondLawFind("linear-brittle", &dp->bond_law));
  if (!DP_EVENT_DEM) {
    PetscClassId id;
    PetscCall(PetscClassIdRegister("dempore", &id));
    PetscCall(PetscLogEventRegister("DpDEM", id, &DP_EVENT_DEM));
    PetscCall(PetscLogEventRegister("DpBondsWalls", id, &DP_EVENT_BONDS));
    PetscCall(PetscLogEventRegister("DpCouple", id, &DP_EVENT_COUPLE));
    PetscCall(PetscLogEventRegister("DpNetworkSetUp", id, &DP_EVENT_NETWORK_SETUP));
    PetscCall(PetscLogEventRegister("DpUndrainedSplit", id, &DP_EVENT_SPLIT));
  }
  *out = dp;
  PetscFunctionReturn(0);
}

PetscErrorCode DpCouplerDestroy(DpCoupler *pdp)
{
  DpCoupler dp = *pdp;

  PetscFunctionBeginUser;
  if (!dp) PetscFunctionReturn(0);
  if (dp->lmp) lammps_close(dp->lmp);
  liggghts_running = 0;
  PetscCall(PnNetworkDestroy(&dp->net));
  PetscCall(DpOutputClose(dp));
  PetscCall(PetscFree(dp->scene_ctx));
  PetscCall(PetscFree3(dp->radius, dp->pore_force, dp->gather));
  PetscCall(PetscFree(dp->bond));
  PetscCall(PetscFree(dp->bond_auth));
  PetscCall(PetscFree(dp->bond_intact));
  PetscCall(PetscFree(dp->disk));
  PetscCall(PetscFree(dp));
  *pdp = NULL;
  PetscFunctionReturn(0);
}

/* Rows and columns of the triangular lattice: the factor pair of the
 * grain count whose aspect (rows sqrt(3) r over 2 r columns) is nearest
 * the one asked for. */
static PetscErrorCode lattice_shape(DpCoupler dp)
{
  double best = PETSC_MAX_REAL;

  PetscFunctionBeginUser;
  PetscCheck(dp->rmin == dp->rmax && dp->layer_fraction == 0, dp->comm, PETSC_ERR_ARG_INCOMP, "-dem_lattice takes grains of one radius (-dem_rmin = -dem_rmax; given %g and %g) and one layer", dp->rmin, dp->rmax);
  for (PetscInt cols = 1; cols <= dp->ngrain; cols++) {
    double miss;
    if (dp->ngrain % cols) continue;
    miss = fabs(log((dp->ngrain / cols) * sqrt(3.0) / (2.0 * cols) / dp->aspect));
    if (miss < best) best = miss, dp->lattice_cols = cols, dp->lattice_rows = dp->ngrain / cols;
  }
  PetscCheck(best < log(1.5), dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-dem_lattice: %" PetscInt_FMT " grains make no lattice within a factor 1.5 of -dem_aspect %g (the nearest is %" PetscInt_FMT " rows of %" PetscInt_FMT "); choose a grain count with a factor near sqrt(n sqrt(3) / (2 aspect))",
             dp->ngrain, dp->aspect, dp->lattice_rows, dp->lattice_cols);
  PetscFunctionReturn(0);
}

PetscErrorCode DpCouplerSetFromOptions(DpCoupler dp)
{
  char      law[64] = "linear-brittle";
  PetscBool set;

  PetscFunctionBeginUser;
  PetscOptionsBegin(dp->comm, NULL, "dempore: bonded DEM (LIGGGHTS) + pore network (porenet)", NULL);
  PetscCall(PetscOptionsString("-dempore_scene", "Scene to run after preparing the sample", NULL, dp->scene_name, dp->scene_name, sizeof(dp->scene_name), NULL));
  PetscCall(PetscOptionsString("-dempore_out", "Output directory", NULL, dp->outdir, dp->outdir, sizeof(dp->outdir), NULL));
  PetscCall(PetscOptionsString("-dempore_inputs", "Directory of the LIGGGHTS input files", NULL, dp->inputs, dp->inputs, sizeof(dp->inputs), NULL));
  PetscCall(PetscOptionsInt("-dem_grains", "Number of grains", NULL, dp->ngrain, &dp->ngrain, NULL));
  PetscCall(PetscOptionsInt("-dem_seed", "Seed of the pack generator", NULL, dp->seed, &dp->seed, NULL));
  PetscCall(PetscOptionsReal("-dem_rmin", "Smallest grain radius (m); radii uniform in [rmin, rmax]", NULL, dp->rmin, &dp->rmin, NULL));
  PetscCall(PetscOptionsReal("-dem_rmax", "Largest grain radius (m)", NULL, dp->rmax, &dp->rmax, NULL));
  PetscCall(PetscOptionsReal("-dem_phi0", "Packing fraction of the generated pack before compaction", NULL, dp->phi0, &dp->phi0, NULL));
  PetscCall(PetscOptionsReal("-dem_aspect", "Sample height / width", NULL, dp->aspect, &dp->aspect, NULL));
  PetscCall(PetscOptionsReal("-dem_layer_fraction", "Layered sample: this fraction of the height, at the top, holds grains of radii scaled by -dem_layer_scale (0: one layer)", NULL,
                             dp->layer_fraction, &dp->layer_fraction, NULL));
  PetscCall(PetscOptionsReal("-dem_layer_scale", "Layered sample: radius scale of the top layer's grains (below 1: fine over coarse)", NULL, dp->layer_scale, &dp->layer_scale, NULL));
  PetscCall(PetscOptionsBool("-dem_lattice", "Grains of one radius (rmin = rmax) on a triangular lattice, rows x columns = -dem_grains nearest -dem_aspect: a homogeneous sample",
                             NULL, dp->lattice, &dp->lattice, NULL));
  PetscCall(PetscOptionsReal("-dem_density", "Grain density (kg/m^3)", NULL, dp->density, &dp->density, NULL));
  PetscCall(PetscOptionsReal("-dem_mass_scaling", "Grains (not the walls) are this many times heavier than cylinders of the thickness h: quasi-static mass scaling; 1 is the physical mass",
                             NULL, dp->mass_scaling, &dp->mass_scaling, NULL));
  PetscCall(PetscOptionsReal("-dem_youngs", "Hertz contact: grain Young's modulus (Pa)", NULL, dp->youngs, &dp->youngs, NULL));
  PetscCall(PetscOptionsReal("-dem_poisson", "Hertz contact: Poisson ratio", NULL, dp->poisson, &dp->poisson, NULL));
  PetscCall(PetscOptionsReal("-dem_restitution", "Contact coefficient of restitution", NULL, dp->restitution, &dp->restitution, NULL));
  PetscCall(PetscOptionsReal("-dem_friction", "Contact friction coefficient", NULL, dp->friction, &dp->friction, NULL));
  PetscCall(PetscOptionsReal("-dem_damping", "Local (non-viscous) damping coefficient alpha in [0, 1)", NULL, dp->damping, &dp->damping, NULL));
  PetscCall(PetscOptionsReal("-dem_dt", "DEM time step (s); default 0.2 of the Rayleigh time of the smallest grain, or less for stiff bonds", NULL, dp->dt, &dp->dt, NULL));
  PetscCall(PetscOptionsReal("-dem_thickness", "Out-of-plane thickness h (m) of the disks for stresses and pore volumes; default the mean diameter", NULL,
                             dp->thickness, &dp->thickness, NULL));
  PetscCall(PetscOptionsReal("-dem_sigma_v", "Vertical confining stress (Pa)", NULL, dp->sigma_v, &dp->sigma_v, NULL));
  PetscCall(PetscOptionsReal("-dem_sigma_h", "Horizontal confining stress (Pa)", NULL, dp->sigma_h, &dp->sigma_h, NULL));
  PetscCall(PetscOptionsReal("-dem_wall_stiffness", "Wall stiffness k_w (N/m); default 0.5 E r_mean (overlaps of 1 % of r at 100 kPa)", NULL, dp->wall_stiffness, &dp->wall_stiffness, NULL));
  PetscCall(PetscOptionsReal("-dem_prep_tol", "Compaction ends when every wall stress is within this fraction of its target", NULL, dp->prep_tol, &dp->prep_tol, NULL));
  PetscCall(PetscOptionsInt("-dem_prep_max_steps", "Compaction: give up after this many DEM steps", NULL, dp->prep_max_steps, &dp->prep_max_steps, NULL));
  PetscCall(PetscOptionsInt("-dem_prep_min_steps", "Compaction: at least this many DEM steps (large packs, whose walls meet their stresses before the interior is dense)", NULL, dp->prep_min_steps,
                            &dp->prep_min_steps, NULL));
  PetscCall(PetscOptionsInt("-dem_settle_steps", "DEM steps after bonding, before the scene", NULL, dp->settle_steps, &dp->settle_steps, NULL));
  PetscCall(PetscOptionsReal("-dem_drained_tol", "Drained test (poromechanics scenes): a load stage ends when the height's range over a period of the sample's ringing is below this fraction of the stage's displacement", NULL,
                             dp->drained_tol, &dp->drained_tol, NULL));
  PetscCall(PetscOptionsInt("-dem_drained_max_steps", "Drained test: give up on a load stage after this many DEM steps", NULL, dp->drained_max_steps, &dp->drained_max_steps, NULL));
  PetscCall(PetscOptionsString("-bond_law", "Bond law", NULL, law, law, sizeof(law), &set));
  if (set) PetscCall(DpBondLawFind(law, &dp->bond_law));
  PetscCall(PetscOptionsReal("-bond_kn", "Bond normal stiffness per area (Pa/m); default 0.1 E / (2 r_mean), a cement ten times softer than the grains", NULL, dp->bond_par.kn, &dp->bond_par.kn, NULL));
  PetscCall(PetscOptionsReal("-bond_ks", "Bond shear stiffness per area (Pa/m); default kn / 2", NULL, dp->bond_par.ks, &dp->bond_par.ks, NULL));
  PetscCall(PetscOptionsReal("-bond_sigma_t", "Bond tensile strength (Pa); 0 for an unbonded sample", NULL, dp->bond_par.sigma_t, &dp->bond_par.sigma_t, NULL));
  PetscCall(PetscOptionsReal("-bond_tau", "Bond shear strength (Pa)", NULL, dp->bond_par.tau, &dp->bond_par.tau, NULL));
  PetscCall(PetscOptionsReal("-bond_lambda", "Bond radius / smaller grain radius", NULL, dp->bond_lambda, &dp->bond_lambda, NULL));
  PetscCall(PetscOptionsReal("-bond_fraction", "Fraction of the contacts bonded (chosen by a hash of the pair)", NULL, dp->bond_fraction, &dp->bond_fraction, NULL));
  PetscCall(PetscOptionsReal("-bond_weibull_m", "Bond strengths vary from bond to bond: Weibull modulus of their factor of mean 1 (0: all bonds alike)", NULL, dp->bond_weibull_m,
                             &dp->bond_weibull_m, NULL));
  PetscCall(PetscOptionsReal("-bond_gap", "Bond every pair closer than this surface gap (m); default 0.02 rmin", NULL, dp->bond_gap_tol, &dp->bond_gap_tol, NULL));
  PetscCall(PetscOptionsInt("-coupler_interval", "DEM steps per coupling interval", NULL, dp->interval, &dp->interval, NULL));
  PetscCall(PetscOptionsBool("-coupler_undrained_split",
                             "Between flow solves the brine answers the grains' motion every DEM step (compression, drainage to the neighbours): stable at any interval with stiff brine",
                             NULL, dp->undrained_split, &dp->undrained_split, NULL));
  PetscCall(PetscOptionsInt("-coupler_report", "DEM steps per progress line and output frame", NULL, dp->report_steps, &dp->report_steps, NULL));
  PetscCall(PetscOptionsInt("-coupler_steps", "DEM steps of the scene", NULL, dp->scene_steps, &dp->scene_steps, NULL));
  PetscCall(PetscOptionsInt("-dempore_checkpoint", "Write a checkpoint every this many DEM steps of the scene (a multiple of -coupler_report; 0: none) as -dempore_out/checkpoint_<step>.h5 and .restart",
                            NULL, dp->checkpoint_steps, &dp->checkpoint_steps, &dp->checkpoint_given));
  PetscCall(PetscOptionsString("-dempore_restart", "Continue the run of this checkpoint (.h5) with the same options, appending to -dempore_out/dempore.h5; it takes checkpoints as that run did unless -dempore_checkpoint is given", NULL, dp->restart, dp->restart,
                               sizeof(dp->restart), NULL));
  PetscOptionsEnd();

  PetscCheck(dp->ngrain >= 2, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-dem_grains %" PetscInt_FMT ": need at least 2", dp->ngrain);
  PetscCheck(dp->rmin > 0 && dp->rmax >= dp->rmin, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-dem_rmin %g -dem_rmax %g: need 0 < rmin <= rmax", dp->rmin, dp->rmax);
  PetscCheck(dp->layer_fraction >= 0 && dp->layer_fraction < 1 && dp->layer_scale > 0, dp->comm, PETSC_ERR_ARG_OUTOFRANGE,
             "-dem_layer_fraction %g must be in [0, 1) and -dem_layer_scale %g positive", dp->layer_fraction, dp->layer_scale);
  if (dp->lattice) PetscCall(lattice_shape(dp));
  dp->rsmall = dp->layer_fraction > 0 ? PetscMin(1, dp->layer_scale) * dp->rmin : dp->rmin;
  dp->rlarge = dp->layer_fraction > 0 ? PetscMax(1, dp->layer_scale) * dp->rmax : dp->rmax;
  PetscCheck(dp->bond_fraction >= 0 && dp->bond_fraction <= 1, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-bond_fraction %g must be in [0, 1]", dp->bond_fraction);
  PetscCheck(dp->bond_weibull_m >= 0, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-bond_weibull_m %g must be >= 0 (0: all bonds alike)", dp->bond_weibull_m);
  PetscCheck(dp->drained_tol > 0 && dp->drained_max_steps > 0, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-dem_drained_tol %g and -dem_drained_max_steps %" PetscInt_FMT " must be positive", dp->drained_tol, dp->drained_max_steps);
  PetscCheck(dp->damping >= 0 && dp->damping < 1, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-dem_damping %g: need 0 <= alpha < 1", dp->damping);
  PetscCheck(dp->sigma_v > 0 && dp->sigma_h > 0, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-dem_sigma_v %g -dem_sigma_h %g: stresses must be positive", dp->sigma_v,
             dp->sigma_h);
  PetscCheck(dp->interval >= 1 && dp->report_steps >= 1 && dp->scene_steps >= 0, dp->comm, PETSC_ERR_ARG_OUTOFRANGE,
             "-coupler_interval, -coupler_report must be >= 1 and -coupler_steps >= 0");
  PetscCheck(dp->checkpoint_steps >= 0 && dp->checkpoint_steps % dp->report_steps == 0, dp->comm, PETSC_ERR_ARG_OUTOFRANGE,
             "-dempore_checkpoint %" PetscInt_FMT " must be a multiple of -coupler_report %" PetscInt_FMT " (checkpoints are taken at reports)", dp->checkpoint_steps, dp->report_steps);
  PetscCheck(dp->youngs > 0 && dp->density > 0 && dp->mass_scaling >= 1, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-dem_youngs and -dem_density must be positive, -dem_mass_scaling at least 1");
  {
    const double rmean = 0.5 * (dp->rmin + dp->rmax), G = dp->youngs / (2 * (1 + dp->poisson));
    if (dp->thickness <= 0) dp->thickness = 2 * rmean;
    if (dp->wall_stiffness <= 0) dp->wall_stiffness = 0.5 * dp->youngs * rmean;
    if (dp->bond_par.kn <= 0) dp->bond_par.kn = 0.1 * dp->youngs / (2 * rmean);
    if (dp->bond_par.ks <= 0) dp->bond_par.ks = 0.5 * dp->bond_par.kn;
    if (dp->bond_gap_tol <= 0) dp->bond_gap_tol = 0.02 * dp->rsmall;
    /* The step resolves the Hertz contacts (a fifth of the Rayleigh time) and
     * the stiffest bond on the lightest grain (60 steps per period). */
    if (dp->dt <= 0) {
      const double m_min = DpGrainMass(dp, dp->rsmall) / dp->mass_scaling, k_bond = dp->bond_par.kn * 2 * dp->bond_lambda * dp->rlarge * dp->thickness;
      dp->dt = 0.2 * M_PI * dp->rsmall * sqrt(dp->density / G) / (0.1631 * dp->poisson + 0.8766);
      if (dp->bond_par.sigma_t > 0) dp->dt = PetscMin(dp->dt, 0.1 * sqrt(m_min / k_bond));
    }
  }
  /* The network's options are read now, on every rank, so that a typo is
   * caught before the run; only rank 0 builds and solves the network. */
  {
    PetscBool own_h;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-porenet_thickness", &own_h));
    PetscCheck(!own_h, dp->comm, PETSC_ERR_ARG_WRONG, "dempore sets the pore network's thickness from -dem_thickness; drop -porenet_thickness");
    /* The coupling solves one slowly changing matrix many times: CG on a
     * reused sparse Cholesky factor (CHOLMOD) costs a tenth of BoomerAMG
     * there (0.15 against 1.4 ms per solve at 1e3 grains, measured with
     * cases/dempore_bench), so it is dempore's default unless the options
     * choose another preconditioner. */
    PetscBool pc_given, reuse_given, follow = PETSC_FALSE;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-pc_type", &pc_given));
    PetscCall(PetscOptionsGetBool(NULL, NULL, "-porenet_factor_updates", &follow, NULL)); /* chooses its own */
    pc_given = pc_given || follow ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-porenet_pc_reuse", &reuse_given));
    if (!pc_given) {
      /* porenet makes this factor simplicial (network.c) */
      PetscCall(PetscOptionsSetValue(NULL, "-pc_type", "cholesky"));
      PetscCall(PetscOptionsSetValue(NULL, "-pc_factor_mat_solver_type", "cholmod"));
    }
    if (!reuse_given) PetscCall(PetscOptionsSetValue(NULL, "-porenet_pc_reuse", "50"));
    PetscCall(PnNetworkCreate(&dp->net));
    PetscCall(PnNetworkSetFromOptions(dp->net));
    PetscCall(PnNetworkSetThickness(dp->net, dp->thickness));
  }
  PetscCall(DpSceneFind(dp->scene_name, &dp->scene));
  PetscCall(PetscCalloc(dp->scene->ctx_size ? dp->scene->ctx_size : 1, &dp->scene_ctx));
  if (dp->scene->set_from_options) PetscCall(dp->scene->set_from_options(dp, dp->scene_ctx));
  PetscCheck(!(dp->checkpoint_steps || dp->restart[0]) || (dp->scene->checkpoint && dp->scene->restore), dp->comm, PETSC_ERR_SUP,
             "scene %s cannot be checkpointed or restarted (-dempore_checkpoint, -dempore_restart)", dp->scene_name);
  {
    PetscBool help;
    PetscCall(PetscOptionsHasHelp(NULL, &help));
    if (help) PetscCall(DpSceneHelpAll(dp));
  }
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------------------ */
/* The per-step callback                                                     */

/* Bond states are replicated on every rank; each rank advances the bonds
 * whose two grains it holds (owned or ghost) and applies the loads to its
 * owned grains. Ghost positions and velocities are exact copies, so every
 * rank holding a bond computes the same state. A rank that starts holding
 * a bond at a reneighbouring would have a stale copy: there the state is
 * taken from the rank that owned grain a at the previous step. */
PetscErrorCode DpCouplerSyncBonds(DpCoupler dp)
{
  double *buf;

  PetscFunctionBeginUser;
  PetscCall(PetscCalloc1(3 * dp->nbond, &buf));
  for (PetscInt k = 0; k < dp->nbond; k++)
    if (dp->bond_auth[k]) DpBondPack(&dp->bond[k], &buf[3 * k]);
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, buf, (int)(3 * dp->nbond), MPI_DOUBLE, MPI_SUM, dp->comm));
  dp->nbroken = 0;
  for (PetscInt k = 0; k < dp->nbond; k++) {
    DpBondUnpack(&buf[3 * k], &dp->bond[k]);
    dp->nbroken += dp->bond[k].broken ? 1 : 0;
  }
  PetscCall(PetscFree(buf));
  PetscFunctionReturn(0);
}

static PetscErrorCode step_bonds(DpCoupler dp, const LbAtoms *at, double **fext, double step_dt)
{
  PetscInt broken = 0;

  PetscFunctionBeginUser;
  if (dp->size > 1 && at->neighbor_ago == 0 && step_dt > 0) PetscCall(DpCouplerSyncBonds(dp));
  for (PetscInt k = 0; k < dp->nbond; k++) {
    DpBond          *b  = &dp->bond[k];
    const int        ia = lb_atom_map(dp->lmp, b->a + 1), ib = lb_atom_map(dp->lmp, b->b + 1);
    DpBondKinematics kin;
    DpBondLoad       load;
    dp->bond_auth[k] = ia >= 0 && ia < at->nlocal;
    if (!b->broken && ia >= 0 && ib >= 0 && (ia < at->nlocal || ib < at->nlocal)) {
      kin = (DpBondKinematics){.xa = {at->x[ia][0], at->x[ia][1]},
                               .xb = {at->x[ib][0], at->x[ib][1]},
                               .va = {at->v[ia][0], at->v[ia][1]},
                               .vb = {at->v[ib][0], at->v[ib][1]},
                               .wa = at->omega[ia][2],
                               .wb = at->omega[ib][2],
                               .ra = at->radius[ia],
                               .rb = at->radius[ib]};
      dp->bond_law->step(&dp->bond_par, b, &kin, step_dt, &load);
      if (ia < at->nlocal) {
        fext[ia][0] += load.f[0];
        fext[ia][1] += load.f[1];
        at->torque[ia][2] += load.torque_a;
      }
      if (ib < at->nlocal) {
        fext[ib][0] -= load.f[0];
        fext[ib][1] -= load.f[1];
        at->torque[ib][2] += load.torque_b;
      }
    }
    broken += b->broken ? 1 : 0;
  }
  /* On several ranks a rank may not have seen a bond of another break yet:
   * the count is taken after each synchronisation instead (DpCouplerSyncBonds). */
  if (dp->size == 1) dp->nbroken = broken;
  PetscFunctionReturn(0);
}

/* LIGGGHTS deletes a grain that has left its domain at the next
 * re-neighbouring but counts its atoms again only at thermo output; until
 * then lammps_gather_atoms only warns and leaves the buffer as it was, and
 * the coupling would go on with stale positions. So count the grains the
 * ranks hold. */
static PetscErrorCode check_no_grain_lost(DpCoupler dp)
{
  LbAtoms at;
  int     held;

  PetscFunctionBeginUser;
  lb_get_atoms(dp->lmp, &at);
  PetscCallMPI(MPI_Allreduce(&at.nlocal, &held, 1, MPI_INT, MPI_SUM, dp->comm));
  PetscCheck(held <= dp->ngrain, dp->comm, PETSC_ERR_PLIB, "LIGGGHTS holds %d grains where the sample has %" PetscInt_FMT ": did the inputs insert more?", held, dp->ngrain);
  if (held < dp->ngrain) {
    unsigned char *present;
    PetscInt       lost = 0;
    char           seen[160] = "before the first gather";
    PetscCall(PetscCalloc1(dp->ngrain, &present));
    for (int i = 0; i < at.nlocal; i++)
      if (at.tag[i] >= 1 && at.tag[i] <= dp->ngrain) present[at.tag[i] - 1] = 1;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, present, (int)dp->ngrain, MPI_UNSIGNED_CHAR, MPI_MAX, dp->comm));
    while (lost < dp->ngrain - 1 && present[lost]) lost++;
    PetscCall(PetscFree(present));
    if (dp->gathered) PetscCall(PetscSNPrintf(seen, sizeof(seen), "last gathered at (%g, %g) m", dp->gather[3 * lost], dp->gather[3 * lost + 1]));
    SETERRQ(dp->comm, PETSC_ERR_NOT_CONVERGED,
            "grain %" PetscInt_FMT " left LIGGGHTS's domain by DEM step %ld (%d of %" PetscInt_FMT " grains are left; it was %s, and inside every wall at every "
            "step before): it moved more than the margin between the walls and the domain's edge in one step, so the grains blew apart; the last frame in %s is intact",
            lost + 1, dp->step, held, dp->ngrain, seen, dp->h5path);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode DpCouplerGatherGrains(DpCoupler dp, double *xy)
{
  PetscFunctionBeginUser;
  PetscCall(check_no_grain_lost(dp));
  lammps_gather_atoms(dp->lmp, (char *)"x", 1, 3, dp->gather);
  dp->gathered = PETSC_TRUE;
  for (PetscInt i = 0; i < dp->ngrain; i++) {
    xy[2 * i]     = dp->gather[3 * i];
    xy[2 * i + 1] = dp->gather[3 * i + 1];
  }
  PetscFunctionReturn(0);
}

PetscErrorCode DpCouplerGatherDisks(DpCoupler dp, PnDisk *disk)
{
  PetscFunctionBeginUser;
  PetscCall(check_no_grain_lost(dp));
  lammps_gather_atoms(dp->lmp, (char *)"x", 1, 3, dp->gather);
  dp->gathered = PETSC_TRUE;
  for (PetscInt i = 0; disk && i < dp->ngrain; i++) disk[i] = (PnDisk){.x = dp->gather[3 * i], .y = dp->gather[3 * i + 1], .r = dp->radius[i]};
  PetscFunctionReturn(0);
}

/* The bonds as porenet sees them: the list once, before set-up; then
 * their intact flags every coupling. */
PetscErrorCode DpCouplerNetworkBonds(DpCoupler dp, PetscBool first)
{
  PetscFunctionBeginUser;
  if (!dp->nbond) PetscFunctionReturn(0);
  if (first) {
    PnBond *pb;
    PetscCall(PetscMalloc1(dp->nbond, &pb));
    for (PetscInt k = 0; k < dp->nbond; k++) pb[k] = (PnBond){.a = dp->bond[k].a, .b = dp->bond[k].b, .intact = dp->bond[k].broken ? PETSC_FALSE : PETSC_TRUE};
    PetscCall(PnNetworkSetBonds(dp->net, dp->nbond, pb));
    PetscCall(PetscFree(pb));
  } else {
    if (!dp->bond_intact) PetscCall(PetscMalloc1(dp->nbond, &dp->bond_intact));
    for (PetscInt k = 0; k < dp->nbond; k++) dp->bond_intact[k] = dp->bond[k].broken ? PETSC_FALSE : PETSC_TRUE;
    PetscCall(PnNetworkSetBondStates(dp->net, dp->bond_intact));
  }
  PetscFunctionReturn(0);
}

/* A pore-network stage, collective: the grains gathered, rank0 (on rank 0)
 * turns them into pore forces, which reach every rank; timed as the
 * network's share and logged as event ev. */
static PetscErrorCode network_stage(DpCoupler dp, PetscLogEvent ev, PetscErrorCode (*rank0)(DpCoupler, const void *), const void *arg)
{
  PetscLogDouble t0, t1;

  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  PetscCall(PetscLogEventBegin(ev, 0, 0, 0, 0));
  PetscCall(DpCouplerGatherDisks(dp, dp->rank == 0 ? dp->disk : NULL));
  if (dp->rank == 0) PetscCall(rank0(dp, arg));
  PetscCallMPI(MPI_Bcast(dp->pore_force, (int)(2 * dp->ngrain), MPI_DOUBLE, 0, dp->comm));
  PetscCall(PetscLogEventEnd(ev, 0, 0, 0, 0));
  PetscCall(PetscTime(&t1));
  dp->timers.network += t1 - t0;
  PetscFunctionReturn(0);
}

/* Disks -> network -> pressures -> forces (rank 0); arg: first or not. */
static PetscErrorCode couple_rank0(DpCoupler dp, const void *arg)
{
  const PetscBool first = *(const PetscBool *)arg;

  PetscFunctionBeginUser;
  PetscCall(PnNetworkSetBox(dp->net, dp->walls.pos));
  if (first) {
    PetscCall(PnNetworkSetDisks(dp->net, dp->ngrain, dp->disk));
    PetscCall(DpCouplerNetworkBonds(dp, PETSC_TRUE));
    PetscCall(PnNetworkSetUp(dp->net));
  } else {
    PetscInt its;
    /* With the undrained split the brine has been stepped with the grains
     * up to the previous step: the solve is the interval's last step, and
     * implicit, so the pressure everywhere answers the network as a whole. */
    if (dp->undrained_split) PetscCall(PnNetworkCommitUndrained(dp->net));
    PetscCall(PnNetworkUpdate(dp->net, dp->disk, NULL));
    PetscCall(DpCouplerNetworkBonds(dp, PETSC_FALSE));
    if (dp->scene->before_solve) PetscCall(dp->scene->before_solve(dp, dp->scene_ctx));
    PetscCall(PnNetworkSolveTransient(dp->net, (dp->undrained_split ? 1 : dp->interval) * dp->dt));
    PetscCall(PnNetworkGetSolveInfo(dp->net, &its, NULL));
    dp->timers.ksp_its += its;
  }
  PetscCall(PnNetworkComputeForces(dp->net, dp->pore_force));
  PetscFunctionReturn(0);
}

/* Positions -> network -> pressures -> forces, on rank 0; forces to all. */
static PetscErrorCode couple(DpCoupler dp, PetscBool first)
{
  PetscFunctionBeginUser;
  /* the network's first build apart, so that DpCouple is the per-step cost */
  PetscCall(network_stage(dp, first ? DP_EVENT_NETWORK_SETUP : DP_EVENT_COUPLE, couple_rank0, &first));
  dp->timers.couplings++;
  PetscFunctionReturn(0);
}

/* Between solves, with the undrained split (rank 0): the brine's answer
 * to this step's motion; arg: the step (s). */
static PetscErrorCode undrained_rank0(DpCoupler dp, const void *arg)
{
  const double *p;

  PetscFunctionBeginUser;
  PetscCall(PnNetworkStepUndrained(dp->net, dp->disk, *(const double *)arg, &p));
  PetscCall(PnNetworkComputeForcesFrom(dp->net, p, dp->pore_force));
  PetscFunctionReturn(0);
}

static PetscErrorCode step(DpCoupler dp, long ntimestep, double **fext)
{
  LbAtoms        at;
  /* LIGGGHTS calls back once more at the set-up of every `run` for a step
   * already taken: forces are re-evaluated, histories not advanced. */
  const PetscBool advance = ntimestep != dp->last_step ? PETSC_TRUE : PETSC_FALSE;
  PetscLogDouble t0, t1;

  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  dp->step = ntimestep;
  lb_get_atoms(dp->lmp, &at);
  for (int i = 0; i < at.nlocal; i++) fext[i][0] = fext[i][1] = fext[i][2] = 0;
  PetscCall(PetscLogEventBegin(DP_EVENT_BONDS, 0, 0, 0, 0));
  PetscCall(step_bonds(dp, &at, fext, advance ? at.dt : 0));
  PetscCall(DpWallsStep(&dp->walls, dp->comm, advance ? at.dt : 0, at.nlocal, at.x, at.radius, fext));
  /* A grain whose centre is past a wall has gone through it (the overlap
   * is more than its radius): the run is lost (a force the wall could not
   * hold); say so now rather than when LIGGGHTS loses the grain. */
  for (int i = 0; i < at.nlocal; i++)
    for (int s = 0; s < PN_NSIDES; s++) {
      const double inside = (s % 2 ? -1 : 1) * (at.x[i][s / 2] - dp->walls.pos[s]);
      PetscCheck(inside > 0, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
                 "grain %d went through the %s wall at DEM step %ld (%g m beyond it, speed %g m/s; the pore pressures pushed it with %g N at the last "
                 "coupling); the last frame in %s is intact. With stiff brine a coupling interval longer than the sample's undrained response "
                 "(-coupler_interval) does this",
                 at.tag[i], PnSideNames[s], ntimestep, -inside, hypot(at.v[i][0], at.v[i][1]),
                 dp->flow ? hypot(dp->pore_force[2 * (at.tag[i] - 1)], dp->pore_force[2 * (at.tag[i] - 1) + 1]) : 0.0, dp->h5path);
    }
  for (int s = 0; s < PN_NSIDES; s++)
    PetscCheck((s % 2 ? -1 : 1) * (dp->walls.pos[s] - dp->dem_box[s]) > dp->rmax, dp->comm, PETSC_ERR_NOT_CONVERGED,
               "the %s wall reached the edge of LIGGGHTS's domain at DEM step %ld: the sample blew open (a pore or gas pressure above the confining stress of "
               "a stress-controlled wall?); the last frame in %s is intact",
               PnSideNames[s], ntimestep, dp->h5path);
  PetscCall(PetscLogEventEnd(DP_EVENT_BONDS, 0, 0, 0, 0));
  if (dp->flow && advance && (ntimestep - dp->scene_step0) % dp->interval == 0) {
    /* The network (rank 0) gates on every bond's state now, including the
     * bonds only other ranks hold. */
    if (dp->size > 1) PetscCall(DpCouplerSyncBonds(dp));
    PetscCall(couple(dp, PETSC_FALSE));
  } else if (dp->flow && advance && dp->undrained_split) PetscCall(network_stage(dp, DP_EVENT_SPLIT, undrained_rank0, &at.dt));
  if (dp->flow)
    for (int i = 0; i < at.nlocal; i++) {
      const int g = at.tag[i] - 1;
      fext[i][0] += dp->pore_force[2 * g];
      fext[i][1] += dp->pore_force[2 * g + 1];
    }
  /* Local damping (Cundall): -alpha |F| sign(v) per component, on the total
   * force, so a quasi-static pack comes to rest without viscous drag that
   * would act like an extra fluid. */
  if (dp->damping > 0) {
    double **f = (double **)lammps_extract_atom(dp->lmp, (char *)"f");
    for (int i = 0; i < at.nlocal; i++) {
      for (int d = 0; d < 2; d++) {
        const double F = f[i][d] + fext[i][d];
        if (at.v[i][d] != 0) fext[i][d] -= dp->damping * fabs(F) * (at.v[i][d] > 0 ? 1 : -1);
      }
      if (at.omega[i][2] != 0) at.torque[i][2] -= dp->damping * fabs(at.torque[i][2]) * (at.omega[i][2] > 0 ? 1 : -1);
    }
  }
  dp->last_step = ntimestep;
  PetscCall(PetscTime(&t1));
  dp->timers.coupler += t1 - t0;
  PetscFunctionReturn(0);
}

static void step_callback(void *ctx, long ntimestep, double **fext)
{
  DpCoupler dp = (DpCoupler)ctx;
  PetscCallAbort(dp->comm, step(dp, ntimestep, fext));
}

/* ------------------------------------------------------------------------ */
/* LIGGGHTS                                                                  */

PetscErrorCode DpCouplerCommand(DpCoupler dp, const char *fmt, ...)
{
  char    cmd[2 * PETSC_MAX_PATH_LEN];
  va_list ap;

  PetscFunctionBeginUser;
  va_start(ap, fmt);
  vsnprintf(cmd, sizeof(cmd), fmt, ap);
  va_end(ap);
  lammps_command(dp->lmp, cmd);
  PetscFunctionReturn(0);
}

PetscErrorCode DpCouplerRunSteps(DpCoupler dp, PetscInt n)
{
  PetscLogDouble t0, t1;

  PetscFunctionBeginUser;
  if (n <= 0) PetscFunctionReturn(0);
  PetscCall(PetscTime(&t0));
  PetscCall(PetscLogEventBegin(DP_EVENT_DEM, 0, 0, 0, 0));
  /* "pre no" keeps LIGGGHTS's neighbour lists across our runs; after
   * write_restart (which migrates atoms) or read_restart it must set up. */
  PetscCall(DpCouplerCommand(dp, "run %" PetscInt_FMT " pre %s post no", n, dp->full_setup ? "yes" : "no"));
  dp->full_setup = PETSC_FALSE;
  PetscCall(PetscLogEventEnd(DP_EVENT_DEM, 0, 0, 0, 0));
  PetscCall(PetscTime(&t1));
  dp->timers.total += t1 - t0;
  PetscCall(check_no_grain_lost(dp));
  PetscFunctionReturn(0);
}

/* The pack: a triangular lattice of touching grains, or random: one layer, or two stacked (the top fraction f of the
 * height with radii scaled by s), each generated at the same packing
 * fraction and width, their grain numbers in proportion to area over mean
 * grain area. */
static PetscErrorCode generate_pack(DpCoupler dp, PnPack *pack)
{
  const double f = dp->layer_fraction, s = dp->layer_scale;
  PnPack       top;
  PetscInt     ntop;
  double       shift;

  PetscFunctionBeginUser;
  if (dp->lattice) {
    PetscCall(PnPackTriangular(dp->rmin, 0, dp->lattice_rows, dp->lattice_cols, pack));
    PetscCall(PnPackGetBox(pack, pack->box)); /* no box given: the disks' bounding box */
    PetscFunctionReturn(0);
  }
  if (f == 0) {
    PetscCall(PnPackRandomRect(dp->ngrain, dp->rmin, dp->rmax, dp->phi0, dp->aspect, (unsigned long)dp->seed, 0.02, pack));
    PetscFunctionReturn(0);
  }
  ntop = (PetscInt)(dp->ngrain * (f / (s * s)) / ((1 - f) + f / (s * s)) + 0.5);
  PetscCheck(ntop >= 1 && ntop < dp->ngrain, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-dem_layer_fraction %g with %" PetscInt_FMT " grains leaves a layer empty", f, dp->ngrain);
  {
    /* a common width W = sqrt(A / aspect): each layer's height / W is the
     * sample's aspect times the layer's share of the grain area */
    const double a_bottom = (double)(dp->ngrain - ntop), a_top = ntop * s * s;
    PetscCall(PnPackRandomRect(dp->ngrain - ntop, dp->rmin, dp->rmax, dp->phi0, dp->aspect * a_bottom / (a_bottom + a_top), (unsigned long)dp->seed, 0.02, pack));
    PetscCall(PnPackRandomRect(ntop, s * dp->rmin, s * dp->rmax, dp->phi0, dp->aspect * a_top / (a_bottom + a_top), (unsigned long)dp->seed + 1, 0.02, &top));
  }
  shift = pack->box[3] - top.box[2];
  PetscCall(PetscRealloc(sizeof(PnDisk) * (size_t)dp->ngrain, &pack->disk));
  for (PetscInt i = 0; i < ntop; i++) pack->disk[pack->n + i] = (PnDisk){top.disk[i].x - top.box[0] + pack->box[0], top.disk[i].y + shift, top.disk[i].r};
  pack->n      = dp->ngrain;
  pack->box[1] = PetscMax(pack->box[1], pack->box[0] + top.box[1] - top.box[0]);
  pack->box[3] = top.box[3] + shift;
  PetscCall(PnPackFree(&top));
  PetscFunctionReturn(0);
}

static PetscErrorCode write_data_file(DpCoupler dp, const PnPack *pack, const char *path)
{
  FILE *fp;

  PetscFunctionBeginUser;
  fp = fopen(path, "w");
  PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", path);
  fprintf(fp, "dempore grains (SI units)\n\n%" PetscInt_FMT " atoms\n1 atom types\n\n", pack->n);
  fprintf(fp, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms\n\n", dp->dem_box[0], dp->dem_box[1], dp->dem_box[2], dp->dem_box[3], -dp->rlarge,
          dp->rlarge);
  /* LIGGGHTS in 2D reads the density column as mass per area (measured:
   * rmass = pi r^2 times the column, not the sphere's 4/3 pi r^3 rho), so
   * the column is S rho h: the disks are cylinders of the thickness h the
   * pore network and the walls use, mass-scaled by S. */
  for (PetscInt i = 0; i < pack->n; i++)
    fprintf(fp, "%" PetscInt_FMT " 1 %.17g %.17g %.17g %.17g 0\n", i + 1, 2 * pack->disk[i].r, dp->mass_scaling * dp->density * dp->thickness, pack->disk[i].x, pack->disk[i].y);
  PetscCheck(fclose(fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "error writing %s", path);
  PetscFunctionReturn(0);
}

PetscErrorCode DpCouplerOpenLiggghts(DpCoupler dp, const char *read_command, const char *datafile)
{
  char  logfile[PETSC_MAX_PATH_LEN], input[PETSC_MAX_PATH_LEN];
  char *argv[] = {(char *)"dempore", (char *)"-screen", (char *)"none", (char *)"-log", logfile};
  int   rc;
  FILE *fp;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(logfile, sizeof(logfile), "%s/liggghts.log", dp->outdir));
  PetscCall(PetscSNPrintf(input, sizeof(input), "%s/sample.in", dp->inputs));
  fp = fopen(input, "r");
  PetscCheck(fp, dp->comm, PETSC_ERR_FILE_OPEN, "cannot read the LIGGGHTS input %s (set -dempore_inputs)", input);
  fclose(fp);
  if (dp->rank == 0 && !liggghts_log[0]) {
    PetscCall(PetscStrncpy(liggghts_log, logfile, sizeof(liggghts_log)));
    atexit(report_liggghts_exit);
  }
  liggghts_running = 1;
  lammps_open(5, argv, dp->comm, &dp->lmp);
  PetscCall(DpCouplerCommand(dp, "variable read string %s", read_command));
  PetscCall(DpCouplerCommand(dp, "variable datafile string %s", datafile));
  PetscCall(DpCouplerCommand(dp, "variable youngs equal %.17g", dp->youngs));
  PetscCall(DpCouplerCommand(dp, "variable poisson equal %.17g", dp->poisson));
  PetscCall(DpCouplerCommand(dp, "variable restitution equal %.17g", dp->restitution));
  PetscCall(DpCouplerCommand(dp, "variable friction equal %.17g", dp->friction));
  PetscCall(DpCouplerCommand(dp, "variable dt equal %.17g", dp->dt));
  PetscCall(DpCouplerCommand(dp, "variable skin equal %.17g", 0.2 * dp->rlarge));
  lammps_file(dp->lmp, input);
  rc = lb_set_callback(dp->lmp, "coupler", step_callback, dp);
  PetscCheck(rc == 0, dp->comm, PETSC_ERR_ARG_WRONG, "%s must define `fix coupler all external pf/callback 1 1` (error %d)", input, rc);
  PetscFunctionReturn(0);
}

static double solid_fraction(DpCoupler dp)
{
  double a = 0;
  for (PetscInt i = 0; i < dp->ngrain; i++) a += M_PI * dp->radius[i] * dp->radius[i];
  return a / ((dp->walls.pos[1] - dp->walls.pos[0]) * (dp->walls.pos[3] - dp->walls.pos[2]));
}

static PetscErrorCode report_prep(DpCoupler dp, const char *phase, PetscInt steps)
{
  PetscFunctionBeginUser;
  PetscCall(PetscPrintf(dp->comm, "%-8s step %8ld  phi %.4f  sigma_xx %9.4g %9.4g  sigma_yy %9.4g %9.4g Pa  box %.4g x %.4g mm  %" PetscInt_FMT " steps\n", phase, dp->step,
                        solid_fraction(dp), DpWallsStress(&dp->walls, PN_SIDE_XMIN), DpWallsStress(&dp->walls, PN_SIDE_XMAX), DpWallsStress(&dp->walls, PN_SIDE_YMIN),
                        DpWallsStress(&dp->walls, PN_SIDE_YMAX), 1e3 * (dp->walls.pos[1] - dp->walls.pos[0]), 1e3 * (dp->walls.pos[3] - dp->walls.pos[2]),
                        steps));
  PetscFunctionReturn(0);
}

PetscErrorCode DpCouplerPrepare(DpCoupler dp)
{
  PnPack   pack;
  double   box[4];
  char     datafile[PETSC_MAX_PATH_LEN];
  double  *xy;
  PetscInt steps = 0;
  double   creep;
  const PetscInt chunk = 2000;

  PetscFunctionBeginUser;
  if (dp->restart[0]) {
    PetscCall(DpCheckpointRead(dp));
    PetscFunctionReturn(0);
  }
  PetscCall(PetscSNPrintf(datafile, sizeof(datafile), "%s/grains.data", dp->outdir));
  if (dp->rank == 0) {
    PetscCall(PetscMkdir(dp->outdir));
    PetscCall(generate_pack(dp, &pack));
    /* LIGGGHTS's domain leaves room around the walls; a grain reaching
     * its edge would be lost. */
    for (int d = 0; d < 2; d++) {
      const double span = pack.box[2 * d + 1] - pack.box[2 * d];
      dp->dem_box[2 * d]     = pack.box[2 * d] - 0.5 * span;
      dp->dem_box[2 * d + 1] = pack.box[2 * d + 1] + 0.5 * span;
    }
    PetscCall(write_data_file(dp, &pack, datafile));
  } else PetscCall(PetscMemzero(&pack, sizeof(pack)));
  PetscCall(PetscArraycpy(box, pack.box, 4));
  PetscCallMPI(MPI_Bcast(box, 4, MPI_DOUBLE, 0, dp->comm));
  PetscCallMPI(MPI_Bcast(dp->dem_box, 4, MPI_DOUBLE, 0, dp->comm));
  PetscCall(PetscMalloc3(dp->ngrain, &dp->radius, 2 * dp->ngrain, &dp->pore_force, 3 * dp->ngrain, &dp->gather));
  PetscCall(PetscArrayzero(dp->pore_force, 2 * dp->ngrain));
  if (dp->rank == 0)
    for (PetscInt i = 0; i < dp->ngrain; i++) dp->radius[i] = pack.disk[i].r;
  PetscCallMPI(MPI_Bcast(dp->radius, (int)dp->ngrain, MPI_DOUBLE, 0, dp->comm));
  PetscCall(PnPackFree(&pack));

  PetscCall(PetscPrintf(dp->comm, "dempore: %" PetscInt_FMT " grains, r %g-%g mm, h %g mm, E %g Pa, dt %g s, %d rank(s); LIGGGHTS log in %s/liggghts.log\n", dp->ngrain,
                        1e3 * dp->rmin, 1e3 * dp->rmax, 1e3 * dp->thickness, dp->youngs, dp->dt, dp->size, dp->outdir));
  PetscCall(DpCouplerOpenLiggghts(dp, "read_data", datafile));

  /* Compaction: all four walls stress-controlled to the confining stresses. */
  dp->walls = (DpWalls){.stiffness = dp->wall_stiffness, .damping = dp->damping, .thickness = dp->thickness};
  PetscCall(PetscArraycpy(dp->walls.pos, box, 4));
  for (int s = 0; s < PN_NSIDES; s++) {
    const double rmean = 0.5 * (dp->rmin + dp->rmax);
    dp->walls.control[s] = DP_WALL_STRESS;
    dp->walls.target[s]  = s < 2 ? dp->sigma_h : dp->sigma_v;
    /* a light piston (a row of grains at their physical mass, not scaled)
     * follows its stress faster than the mass-scaled sample responds; a
     * row of scaled grains nearly doubled the uniaxial case's outflow
     * error (0.089 against 0.049) */
    dp->walls.mass[s] = DpGrainMass(dp, rmean) / dp->mass_scaling * DpWallsLength(&dp->walls, (PnSide)s) / (2 * rmean);
  }
  /* Done when the stresses are on target and the pack has stopped creeping
   * (the servo holds the stresses while grains still rearrange). */
  do {
    const double area = (dp->walls.pos[1] - dp->walls.pos[0]) * (dp->walls.pos[3] - dp->walls.pos[2]);
    PetscCall(DpCouplerRunSteps(dp, chunk));
    steps += chunk;
    creep = fabs((dp->walls.pos[1] - dp->walls.pos[0]) * (dp->walls.pos[3] - dp->walls.pos[2]) / area - 1);
    PetscCall(report_prep(dp, "compact", steps));
  } while ((DpWallsStressError(&dp->walls) > dp->prep_tol || creep > 1e-2 * dp->prep_tol || steps < dp->prep_min_steps) && steps < dp->prep_max_steps);
  PetscCheck(steps < dp->prep_max_steps, dp->comm, PETSC_ERR_NOT_CONVERGED,
             "compaction did not settle at the confining stresses (within %g, area creep %g per %" PetscInt_FMT " steps) in %" PetscInt_FMT " steps (-dem_prep_max_steps)",
             dp->prep_tol, creep, chunk, dp->prep_max_steps);

  PetscCall(PetscMalloc1(2 * dp->ngrain, &xy));
  PetscCall(DpCouplerGatherGrains(dp, xy));
  /* On a large pack the walls can meet their stresses, and the area stop
   * creeping over a chunk, before the interior has felt them (1e5 grains
   * after 2000 steps: 0.09 contacts per grain); a jammed frictional pack
   * has three or more, so fewer than two (on 50 grains or more, where the
   * boundary does not dominate) is a pack still loose. */
  /* Bonds at the contacts of the compacted pack, stress free as made. */
  {
    const PetscBool bonded = dp->bond_par.sigma_t > 0 ? PETSC_TRUE : PETSC_FALSE;
    PetscInt        ncontact, nbond;
    DpBond         *bond;
    PetscCall(DpBondsAtContacts(dp->ngrain, xy, dp->radius, dp->bond_gap_tol, bonded ? dp->bond_fraction : 0, dp->bond_lambda, dp->thickness, dp->bond_weibull_m, &ncontact, &nbond,
                                &bond));
    PetscCall(PetscFree(xy));
    PetscCheck(dp->ngrain < 50 || 2.0 * ncontact / dp->ngrain >= 2, dp->comm, PETSC_ERR_NOT_CONVERGED,
               "compaction ended after %" PetscInt_FMT " steps with %.2f contacts per grain: the walls met their stresses before the pack's interior felt them; give it more steps with -dem_prep_min_steps",
               steps, 2.0 * ncontact / dp->ngrain);
    if (bonded) {
      dp->nbond = nbond;
      dp->bond  = bond;
      PetscCall(PetscCalloc1(dp->nbond, &dp->bond_auth));
    } else PetscCall(PetscFree(bond));
  }
  PetscCall(DpCouplerRunSteps(dp, dp->settle_steps));
  PetscCall(report_prep(dp, "bonded", dp->settle_steps));
  PetscCall(PetscPrintf(dp->comm, "dempore: %" PetscInt_FMT " bonds (%.2f per grain), %" PetscInt_FMT " broken while settling\n", dp->nbond,
                        2.0 * dp->nbond / dp->ngrain, dp->nbroken));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------------------ */
/* Flow and the scene loop                                                   */

PetscErrorCode DpCouplerFlowStart(DpCoupler dp, double p0)
{
  PetscFunctionBeginUser;
  if (dp->rank == 0) {
    for (int s = 0; s < PN_NSIDES; s++) PetscCall(PnNetworkSetBoundary(dp->net, (PnSide)s, dp->bc_type[s], dp->bc_pressure[s]));
    PetscCall(PetscMalloc1(dp->ngrain, &dp->disk));
  }
  /* The first coupling builds the network from the present grains. */
  PetscCall(couple(dp, PETSC_TRUE));
  if (dp->rank == 0) {
    double  *p;
    PetscInt npore;
    PetscCall(PnNetworkGetSizes(dp->net, &npore, NULL));
    PetscCall(PetscMalloc1(npore, &p));
    for (PetscInt i = 0; i < npore; i++) p[i] = p0;
    PetscCall(PnNetworkSetPressures(dp->net, p));
    PetscCall(PetscFree(p));
    PetscCall(PnNetworkComputeForces(dp->net, dp->pore_force));
  }
  PetscCallMPI(MPI_Bcast(dp->pore_force, (int)(2 * dp->ngrain), MPI_DOUBLE, 0, dp->comm));
  dp->flow = PETSC_TRUE;
  PetscFunctionReturn(0);
}

double DpCouplerSceneTime(DpCoupler dp)
{
  return (dp->step - dp->scene_step0) * dp->dt;
}

PetscErrorCode DpCouplerRun(DpCoupler dp)
{
  PetscInt done = 0;
  DpTimers t0;

  PetscFunctionBeginUser;
  if (dp->restart[0]) {
    PetscCall(DpOutputOpen(dp));
    PetscCall(DpCheckpointRestoreRun(dp));
    done = dp->restart_done;
  } else {
    dp->scene_step0 = dp->step;
    PetscCall(DpOutputOpen(dp));
    PetscCall(dp->scene->start(dp, dp->scene_ctx));
    PetscCall(DpOutputFrame(dp));
  }
  t0 = dp->timers;
  while (done < dp->scene_steps && !dp->stop) {
    const PetscInt n = PetscMin(dp->report_steps, dp->scene_steps - done);
    PetscInt       couplings;
    PetscCall(DpCouplerRunSteps(dp, n));
    done += n;
    couplings = dp->timers.couplings - t0.couplings;
    PetscCall(PetscPrintf(dp->comm, "t %10.4e s  step %8ld  ksp its/coupling %5.1f  broken bonds %6" PetscInt_FMT "  %.3g ms/coupling step  coupler %4.1f%%  network %4.1f%%\n",
                          DpCouplerSceneTime(dp), dp->step, couplings ? (double)(dp->timers.ksp_its - t0.ksp_its) / couplings : 0.0, dp->nbroken,
                          couplings ? 1e3 * (dp->timers.total - t0.total) / couplings : 0.0,
                          100 * (dp->timers.coupler - t0.coupler) / PetscMax(1e-30, dp->timers.total - t0.total),
                          100 * (dp->timers.network - t0.network) / PetscMax(1e-30, dp->timers.total - t0.total)));
    if (dp->scene->report) PetscCall(dp->scene->report(dp, dp->scene_ctx));
    PetscCall(DpOutputFrame(dp));
    PetscCallMPI(MPI_Bcast(&dp->stop, 1, MPIU_BOOL, 0, dp->comm));
    if (dp->checkpoint_steps && done % dp->checkpoint_steps == 0 && done < dp->scene_steps && !dp->stop) PetscCall(DpCheckpointWrite(dp, done));
  }
  if (dp->scene->finish) PetscCall(dp->scene->finish(dp, dp->scene_ctx));
  PetscCall(PetscPrintf(dp->comm, "dempore: wrote %s/dempore.h5 (%" PetscInt_FMT " frames; open dempore.xmf in ParaView)\n", dp->outdir, dp->nframe));
  PetscFunctionReturn(0);
}
