/* pqs: level-set progressive quasistatic drainage of a disk pack, with
 * optional kinematic grain displacement. Configured only by options. */
#include "pqs.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static const char help[] = "Level-set progressive quasistatic drainage of a 2D disk pack (see pqs/README.md).\n";

static const char *const side_names[] = {"left", "right", "bottom", "top", "PqsSide", "PQS_", NULL};

typedef struct {
  char      pack[PETSC_MAX_PATH_LEN], out[PETSC_MAX_PATH_LEN];
  double    box[4], dx, c_start, c_step, c_max, c_tol, sw_jump, snap[64];
  PetscInt  nsnap;
  PetscBool has_box, guess, hdf5;
  PqsSide   inlet, outlet;
  PqsParams par;
} Options;

static PetscErrorCode GetOptions(Options *o, PetscBool *help)
{
  PetscBool set, set_dx, set_cpr;
  PetscInt  nbox = 4, inlet = PQS_LEFT, outlet = PQS_RIGHT;
  double    cpr  = 20;

  PetscFunctionBeginUser;
  PetscCall(PetscMemzero(o, sizeof(*o)));
  PetscCall(PqsParamsDefault(&o->par));
  PetscCall(PetscStrcpy(o->out, "pqs_out"));
  o->c_start = 1;
  o->c_step  = 0.5;
  o->c_max   = 20;
  o->c_tol   = 1e-3;
  o->sw_jump = 0.02;
  o->guess   = PETSC_TRUE;
  o->nsnap   = 64;
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "pqs: level-set PQS drainage", NULL);
  PetscCall(PetscOptionsString("-pqs_pack", "disk pack file, one 'x y r' per line (required)", NULL, o->pack, o->pack, sizeof(o->pack), &set));
  PetscCall(PetscOptionsRealArray("-pqs_box", "domain xmin,xmax,ymin,ymax (default: the pack's box line, else the disks' bounding box)", NULL, o->box,
                                  &nbox, &o->has_box));
  PetscCheck(!o->has_box || nbox == 4, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-pqs_box: expected 4 numbers xmin,xmax,ymin,ymax, got %" PetscInt_FMT, nbox);
  PetscCall(PetscOptionsReal("-pqs_dx", "grid spacing (pack length units)", NULL, o->dx, &o->dx, &set_dx));
  PetscCall(PetscOptionsReal("-pqs_cells_per_radius", "grid cells per smallest disk radius (when -pqs_dx is not given)", NULL, cpr, &cpr, &set_cpr));
  PetscCheck(!(set_dx && set_cpr), PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "give -pqs_dx or -pqs_cells_per_radius, not both");
  PetscCheck(!set_cpr || cpr > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-pqs_cells_per_radius must be positive, got %g", cpr);
  PetscCall(PetscOptionsEList("-pqs_inlet", "side where the non-wetting phase enters", NULL, side_names, 4, side_names[inlet], &inlet, NULL));
  PetscCall(PetscOptionsEList("-pqs_outlet", "side where the wetting phase leaves", NULL, side_names, 4, side_names[outlet], &outlet, NULL));
  PetscCall(PetscOptionsReal("-pqs_c_start", "first curvature (1/length)", NULL, o->c_start, &o->c_start, NULL));
  PetscCall(PetscOptionsReal("-pqs_c_step", "curvature step", NULL, o->c_step, &o->c_step, NULL));
  PetscCall(PetscOptionsReal("-pqs_c_max", "last curvature", NULL, o->c_max, &o->c_max, NULL));
  PetscCall(PetscOptionsReal("-pqs_c_tol", "relative curvature resolution of the automatic step refinement", NULL, o->c_tol, &o->c_tol, NULL));
  PetscCall(PetscOptionsReal("-pqs_sw_jump", "saturation drop in one step that triggers step refinement", NULL, o->sw_jump, &o->sw_jump, NULL));
  PetscCall(PetscOptionsReal("-pqs_ckin", "kinematic constant C_kin (length; 0: stationary grains)", NULL, o->par.ckin, &o->par.ckin, NULL));
  PetscCall(PetscOptionsReal("-pqs_tol", "steady state: max free-interface move over a check window / (window b C dt)", NULL, o->par.tol, &o->par.tol, NULL));
  PetscCall(PetscOptionsReal("-pqs_sw_tol", "steady state: saturation change between checks", NULL, o->par.sw_tol, &o->par.sw_tol, NULL));
  PetscCall(PetscOptionsInt("-pqs_max_it", "pseudo-time steps per relaxation before giving up", NULL, o->par.max_it, &o->par.max_it, NULL));
  PetscCall(PetscOptionsInt("-pqs_check_every", "steps between steady-state checks", NULL, o->par.check_every, &o->par.check_every, NULL));
  PetscCall(PetscOptionsReal("-pqs_reinit_shift", "reinitialise once the free interface has moved this many cells", NULL, o->par.reinit_shift,
                             &o->par.reinit_shift, NULL));
  PetscCall(PetscOptionsInt("-pqs_band", "half width of the narrow band around the free interface, in cells", NULL, o->par.band, &o->par.band, NULL));
  PetscCall(PetscOptionsReal("-pqs_cfl", "fraction of the explicit stability limit", NULL, o->par.cfl, &o->par.cfl, NULL));
  PetscCall(PetscOptionsReal("-pqs_overlap", "a move is refused below this fraction of the radii sum", NULL, o->par.overlap, &o->par.overlap, NULL));
  PetscCall(PetscOptionsBool("-pqs_guess", "start each step from the geometric drainage estimate", NULL, o->guess, &o->guess, NULL));
  PetscCall(PetscOptionsRealArray("-pqs_snapshots", "curvatures at which to write PNG snapshots (also the first step and percolation)", NULL, o->snap,
                                  &o->nsnap, &set));
  if (!set) o->nsnap = 0;
  PetscCall(PetscOptionsString("-pqs_out", "output directory", NULL, o->out, o->out, sizeof(o->out), NULL));
  PetscCall(PetscOptionsBool("-pqs_hdf5", "write DIR/pqs.h5: level set, mask and disks after every converged step", NULL, o->hdf5, &o->hdf5, NULL));
  PetscOptionsEnd();
  PetscCall(PetscOptionsHasHelp(NULL, help));
  if (*help) PetscFunctionReturn(0);
  PetscCheck(o->pack[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-pqs_pack FILE is required");
  PetscCheck(o->c_start > 0 && o->c_step > 0 && o->c_max >= o->c_start, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "curvatures: need -pqs_c_start > 0, -pqs_c_step > 0 and -pqs_c_max >= -pqs_c_start (got %g, %g, %g)", o->c_start, o->c_step, o->c_max);
  PetscCheck(o->par.ckin >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-pqs_ckin must be >= 0, got %g", o->par.ckin);
  PetscCheck(o->par.tol > 0 && o->par.sw_tol > 0 && o->par.max_it > 0 && o->par.check_every > 0 && o->par.reinit_shift > 0, PETSC_COMM_SELF,
             PETSC_ERR_ARG_OUTOFRANGE, "-pqs_tol, -pqs_sw_tol, -pqs_max_it, -pqs_check_every, -pqs_reinit_shift must be positive");
  PetscCheck(o->par.cfl > 0 && o->par.cfl <= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-pqs_cfl must be in (0, 1], got %g", o->par.cfl);
  o->inlet  = (PqsSide)inlet;
  o->outlet = (PqsSide)outlet;
  o->dx     = set_dx ? o->dx : -cpr; /* negative: cells per radius, resolved once the pack is read */
  PetscFunctionReturn(0);
}

/* Every option must have been read: a leftover one is a typo. */
static PetscErrorCode CheckUnused(void)
{
  PetscInt n;
  char   **names, **values;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(NULL, &n, &names, &values));
  if (n > 0) {
    char key[256];
    PetscCall(PetscStrncpy(key, names[0], sizeof(key)));
    PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "unknown option -%s (see -help)", key);
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
  PetscFunctionReturn(0);
}

static PetscErrorCode Snapshot(PqsSolver s, const Options *o, PetscInt step, double c)
{
  char path[PETSC_MAX_PATH_LEN + 64];

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/snap_%03" PetscInt_FMT "_C%.4f.png", o->out, step, c));
  PetscCall(PqsWritePNG(s, path));
  PetscFunctionReturn(0);
}

/* A step refinement trigger: Sw drops by more than sw_jump, or the NW
 * reaches the outlet for the first time. */
static PetscBool Jumped(const Options *o, const PqsStepInfo *prev, double sw, PetscBool percolated)
{
  return (PetscBool)(prev->sw - sw > o->sw_jump || (percolated && !prev->percolated));
}

/* The next curvature to relax at, on the way to target. Relaxations that
 * flood a jump are the expensive ones and bisection pays one per halving
 * that lands above the jump, so the jump is first located on the
 * geometric estimate (PqsSolverPredict, no relaxation): the trial is the
 * lower end of the predicted c_tol bracket and *hi its upper end, so that
 * in the usual case one cheap relaxation below and one flood above the
 * jump resolve it. The level set decides: where it jumps elsewhere than
 * predicted, the caller's bisection takes over. Without a predicted jump,
 * or one within c_tol of prev (no information), the trial is target. */
static PetscErrorCode Trial(PqsSolver s, const Options *o, const PqsStepInfo *prev, double target, double *hi, double *trial)
{
  double    lo = prev->curvature, up = target, sw;
  PetscBool perc;

  PetscFunctionBeginUser;
  *trial = target;
  if (!o->guess || target - lo <= o->c_tol * target) PetscFunctionReturn(0);
  PetscCall(PqsSolverPredict(s, target, &sw, &perc));
  if (!Jumped(o, prev, sw, perc)) PetscFunctionReturn(0);
  while (up - lo > o->c_tol * up) {
    const double mid = 0.5 * (lo + up);
    PetscCall(PqsSolverPredict(s, mid, &sw, &perc));
    if (Jumped(o, prev, sw, perc)) up = mid;
    else lo = mid;
  }
  if (lo > prev->curvature) {
    *trial = lo;
    *hi    = up;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Run(void)
{
  Options     o;
  PnPack      pack;
  PqsSolver   s = NULL;
  PqsH5       h5 = NULL;
  PqsStepInfo prev, info;
  PetscBool   help, snapped[64] = {PETSC_FALSE};
  double      box[4], rmin = INFINITY, gap, perc_c = -1, next, hi = INFINITY, trial;
  PetscInt    gi, gj, step = 0, ndisk;
  FILE       *csv;
  char        path[PETSC_MAX_PATH_LEN + 32];
  const PqsGrid *g;

  PetscFunctionBeginUser;
  PetscCall(GetOptions(&o, &help));
  PetscCall(CheckUnused());
  if (help) PetscFunctionReturn(0);
  PetscCall(PnPackRead(o.pack, &pack));
  PetscCheck(pack.n > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no disks in the pack", o.pack);
  if (o.has_box) PetscCall(PetscArraycpy(box, o.box, 4));
  else PetscCall(PnPackGetBox(&pack, box));
  for (PetscInt i = 0; i < pack.n; i++) rmin = PetscMin(rmin, pack.disk[i].r);
  if (o.dx < 0) o.dx = rmin / -o.dx;
  PetscCall(PqsSolverCreate(&pack, box, o.dx, o.inlet, o.outlet, &o.par, o.c_start, &s));
  ndisk = pack.n;
  PetscCall(PnPackFree(&pack));
  PetscCall(PqsSolverGetGrid(s, &g));
  PetscCall(PqsSolverMinGap(s, &gap, &gi, &gj));
  if (gap < 2 * g->dx)
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, stderr,
                           "pqs: warning: the throat between disks %" PetscInt_FMT " and %" PetscInt_FMT
                           " has gap %g < 2 dx = %g: its entry curvature (2/gap = %g) is under-resolved\n",
                           gi + 1, gj + 1, gap, 2 * g->dx, 2 / gap));

  PetscCall(PetscMkdir(o.out));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/pqs.csv", o.out));
  csv = fopen(path, "w");
  PetscCheck(csv, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot write: %s", path, strerror(errno));
  PetscCall(PetscPrintf(PETSC_COMM_SELF,
                        "pqs: pack %s, %" PetscInt_FMT " disks, box [%g,%g]x[%g,%g], grid %" PetscInt_FMT " x %" PetscInt_FMT
                        ", dx %g (%.1f cells per smallest radius), inlet %s, outlet %s\n",
                        o.pack, ndisk, box[0], box[1], box[2], box[3], g->nx, g->ny, g->dx, rmin / g->dx, side_names[o.inlet],
                        side_names[o.outlet]));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "pqs: C from %g to %g step %g (refined to %g relative where Sw drops by > %g), C_kin %g, tol %g, sw_tol %g\n",
                        o.c_start, o.c_max, o.c_step, o.c_tol, o.sw_jump, o.par.ckin, o.par.tol, o.par.sw_tol));
  fprintf(csv, "curvature,sw,percolated,iterations,moved,residual,converged,seconds\n");
  if (o.hdf5) {
    PetscCall(PetscSNPrintf(path, sizeof(path), "%s/pqs.h5", o.out));
    PetscCall(PqsH5Create(path, s, &h5));
  }

  PetscCall(PqsSolverStep(s, o.c_start, o.guess, &prev));
  next = o.c_start;
  info = prev;
  for (;;) {
    const PqsStepInfo *r = &info;
    PetscBool          snap = (PetscBool)(step == 0);
    fprintf(csv, "%.10g,%.8f,%d,%" PetscInt_FMT ",%" PetscInt_FMT ",%.3e,%d,%.4f\n", r->curvature, r->sw, (int)r->percolated, r->iterations, r->moved,
            r->residual, (int)r->converged, r->seconds);
    fflush(csv);
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "step %4" PetscInt_FMT " C %-10.6g Sw %.5f percolated %d iterations %7" PetscInt_FMT " moved %3" PetscInt_FMT
                                           " residual %.2e %s%.3f s\n",
                          step, r->curvature, r->sw, (int)r->percolated, r->iterations, r->moved, r->residual, r->converged ? "" : "NOT CONVERGED ", r->seconds));
    fflush(stdout); /* progress must show when piped too */
    for (PetscInt k = 0; k < o.nsnap; k++)
      if (!snapped[k] && r->curvature >= o.snap[k] * (1 - 1e-12)) snap = snapped[k] = PETSC_TRUE;
    if (r->percolated && perc_c < 0) {
      perc_c = r->curvature;
      snap   = PETSC_TRUE;
    }
    if (snap) PetscCall(Snapshot(s, &o, step, r->curvature));
    if (h5) PetscCall(PqsH5WriteStep(h5, s, step, r));
    step++;
    prev = info;
    if (next <= prev.curvature * (1 + 1e-12)) next += o.c_step;
    if (next > o.c_max * (1 + 1e-12)) break;
    if (hi <= prev.curvature * (1 + 1e-12)) hi = INFINITY;
    /* where the saturation jumps or percolation first happens, the step is
     * bisected until it is below c_tol, so the critical curvature is
     * bracketed that finely. hi, the lowest curvature seen to jump from
     * the accepted state, is kept across accepted steps: a trial that does
     * not jump moves the lower end up and the next trial halves [prev, hi]
     * instead of flooding at the grid curvature again */
    PetscCall(Trial(s, &o, &prev, PetscMin(next, hi), &hi, &trial));
    PetscCall(PqsSolverSave(s));
    for (;;) {
      /* a trial still wider than c_tol that jumps is undone: it may stop
       * as soon as it has */
      const PetscBool coarse = trial - prev.curvature > o.c_tol * trial ? PETSC_TRUE : PETSC_FALSE;
      PetscCall(PqsSolverSetStop(s, coarse ? prev.sw - o.sw_jump : -PETSC_INFINITY));
      PetscCall(PqsSolverStep(s, trial, o.guess, &info));
      if (!coarse || (!info.stopped && !Jumped(&o, &prev, info.sw, info.percolated))) break;
      hi = trial;
      PetscCall(PqsSolverRestore(s));
      trial = 0.5 * (prev.curvature + trial);
    }
  }
  fclose(csv);
  PetscCall(PqsH5Destroy(&h5));
  PetscCall(PqsSolverDestroy(&s));
  if (perc_c > 0) PetscCall(PetscPrintf(PETSC_COMM_SELF, "percolation_curvature=%.6g\n", perc_c));
  else PetscCall(PetscPrintf(PETSC_COMM_SELF, "percolation_curvature=none\n"));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr;

  ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) return 1;
  /* errors come back as codes and are reported in one line below, not as
   * a traceback */
  ierr = PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  if (!ierr) ierr = Run();
  if (ierr) {
    const char *text;
    char       *specific = NULL;
    PetscErrorMessage(ierr, &text, &specific);
    fprintf(stderr, "pqs: error: %s\n", specific && specific[0] ? specific : text);
  }
  PetscPopErrorHandler();
  if (PetscFinalize()) return 1;
  return ierr ? 1 : 0;
}
