/* porenet per-coupling-step cost on random packs.
 * For one pack: the from-scratch build, -bench_warmup untimed coupling steps,
 * then -bench_steps timed coupling steps of
 * (small random displacement -> update -> geometry -> assemble -> transient
 * solve warm-started from the previous pressures -> forces), timed by the
 * library's own PETSc log events. Prints one table row.
 * Two kinds of motion (-bench_motion): 'drift', every grain moving at its
 * own constant random velocity, as DEM grains do over a few coupling steps,
 * so the pressure field evolves smoothly; 'jitter', a fresh random
 * displacement every step, the worst case for a warm start. */
#include <sys/resource.h>

#include <gsl/gsl_rng.h>

#include "porenet.h"

extern PetscLogEvent PN_EVENT_TRIANGULATE, PN_EVENT_UPDATE, PN_EVENT_GEOMETRY, PN_EVENT_ASSEMBLE, PN_EVENT_SOLVE, PN_EVENT_FORCES;

static double event_seconds(PetscLogEvent e)
{
  PetscEventPerfInfo info;
  if (PetscLogEventGetPerfInfo(0, e, &info)) return -1;
  return info.time;
}

int main(int argc, char **argv)
{
  char           pack_path[PETSC_MAX_PATH_LEN] = "", label[64] = "iterative", motion[16] = "drift";
  PetscBool      drift;
  PetscInt       steps = 30, warmup = 10, npore, nthroat, its_total = 0;
  PnPack         pack;
  PnNetwork      net;
  PnDisk        *moved;
  double        *f, *velocity, jitter = 1e-4, t_build, t_steps = 0, t_step, dt = 1e-6;
  double         t_update = 0, t_geom = 0, t_asm = 0, t_solve = 0, t_forces = 0; /* event times when the timed steps start */
  PetscLogDouble mem, w0, w1;
  gsl_rng       *rng;

  PetscCall(PetscInitialize(&argc, &argv, NULL, "porenet coupling-step benchmark\n"));
  PetscCall(PetscLogDefaultBegin());
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "Benchmark", NULL);
  PetscCall(PetscOptionsString("-bench_pack", "Pack file", NULL, pack_path, pack_path, sizeof(pack_path), NULL));
  PetscCall(PetscOptionsInt("-bench_steps", "Coupling steps to time", NULL, steps, &steps, NULL));
  PetscCall(PetscOptionsInt("-bench_warmup", "Coupling steps run before the timed ones", NULL, warmup, &warmup, NULL));
  PetscCall(PetscOptionsReal("-bench_jitter", "Largest displacement of a grain per step, in mean radii", NULL, jitter, &jitter, NULL));
  PetscCall(PetscOptionsReal("-bench_dt", "Coupling interval (s): 10 DEM steps of 1e-7 s", NULL, dt, &dt, NULL));
  PetscCall(PetscOptionsString("-bench_label", "Solver label for the table", NULL, label, label, sizeof(label), NULL));
  PetscCall(PetscOptionsString("-bench_motion", "drift (constant random velocities) or jitter (new random displacement each step)", NULL, motion, motion,
                               sizeof(motion), NULL));
  PetscOptionsEnd();
  PetscCheck(pack_path[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "give -bench_pack FILE");
  PetscCheck(steps >= 1 && warmup >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-bench_steps %" PetscInt_FMT " must be >= 1 and -bench_warmup %" PetscInt_FMT " >= 0", steps, warmup);
  PetscCall(PetscStrcmp(motion, "drift", &drift));
  {
    PetscBool jitter_motion;
    PetscCall(PetscStrcmp(motion, "jitter", &jitter_motion));
    PetscCheck(drift || jitter_motion, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-bench_motion: expected drift or jitter, got %s", motion);
  }
  PetscCall(PnPackRead(pack_path, &pack));
  PetscCall(PnNetworkCreate(&net));
  PetscCall(PnNetworkSetDisks(net, pack.n, pack.disk));
  if (pack.has_box) PetscCall(PnNetworkSetBox(net, pack.box));
  PetscCall(PnNetworkSetBoundary(net, PN_SIDE_YMAX, PN_BC_PRESSURE, 0));
  PetscCall(PnNetworkSetBoundary(net, PN_SIDE_YMIN, PN_BC_PRESSURE, 1e4));
  PetscCall(PnNetworkSetFromOptions(net));
  PetscCall(PetscTime(&w0));
  PetscCall(PnNetworkSetUp(net));
  PetscCall(PnNetworkSolveSteady(net));
  PetscCall(PetscTime(&w1));
  t_build = w1 - w0;
  PetscCall(PnNetworkGetSizes(net, &npore, &nthroat));
  PetscCall(PetscMalloc3(pack.n, &moved, 2 * pack.n, &f, 2 * pack.n, &velocity));
  {
    double rmean = 0;
    for (PetscInt i = 0; i < pack.n; i++) rmean += pack.disk[i].r / pack.n;
    jitter *= rmean;
  }
  rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 1);
  for (PetscInt i = 0; i < 2 * pack.n; i++) velocity[i] = jitter * (2 * gsl_rng_uniform(rng) - 1);
  for (PetscInt s = 0; s < warmup + steps; s++) {
    PetscInt its;
    if (s == warmup) {
      /* the preconditioner's reuse and the warm start have reached their
       * cycle: time from here */
      t_update = event_seconds(PN_EVENT_UPDATE);
      t_geom   = event_seconds(PN_EVENT_GEOMETRY);
      t_asm    = event_seconds(PN_EVENT_ASSEMBLE);
      t_solve  = event_seconds(PN_EVENT_SOLVE);
      t_forces = event_seconds(PN_EVENT_FORCES);
      t_steps   = 0;
      its_total = 0;
    }
    for (PetscInt i = 0; i < pack.n; i++) {
      moved[i] = pack.disk[i];
      if (drift) {
        moved[i].x += (s + 1) * velocity[2 * i];
        moved[i].y += (s + 1) * velocity[2 * i + 1];
      } else {
        moved[i].x += jitter * (2 * gsl_rng_uniform(rng) - 1);
        moved[i].y += jitter * (2 * gsl_rng_uniform(rng) - 1);
      }
    }
    /* the step total times the library's calls, not the motion made up
     * here (about 0.01 us/pore; in a coupled run the DEM moves the grains) */
    PetscCall(PetscTime(&w0));
    PetscCall(PnNetworkUpdate(net, moved, NULL));
    PetscCall(PnNetworkSolveTransient(net, dt));
    PetscCall(PnNetworkComputeForces(net, f));
    PetscCall(PetscTime(&w1));
    PetscCall(PnNetworkGetSolveInfo(net, &its, NULL));
    its_total += its;
    t_steps += w1 - w0;
  }
  t_step = t_steps / steps;
  t_update = (event_seconds(PN_EVENT_UPDATE) - t_update) / steps;
  t_geom   = (event_seconds(PN_EVENT_GEOMETRY) - t_geom) / steps;
  t_asm    = (event_seconds(PN_EVENT_ASSEMBLE) - t_asm) / steps;
  t_solve  = (event_seconds(PN_EVENT_SOLVE) - t_solve) / steps;
  t_forces = (event_seconds(PN_EVENT_FORCES) - t_forces) / steps;
  {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    mem = ru.ru_maxrss * 1024.0;
  }
  PetscCall(PetscPrintf(PETSC_COMM_SELF,
                        "| %9" PetscInt_FMT " | %9" PetscInt_FMT " | %-6s | %-9s | %8.3f | %7.3f | %7.3f | %7.3f | %7.3f | %5.1f | %7.3f | %8.3f | %6.0f |\n",
                        pack.n, npore, motion, label, t_build, 1e6 * t_update / npore, 1e6 * t_geom / npore, 1e6 * t_asm / npore, 1e6 * t_solve / npore,
                        (double)its_total / steps, 1e6 * t_forces / npore, 1e6 * t_step / npore, mem / 1048576.0));
  gsl_rng_free(rng);
  PetscCall(PetscFree3(moved, f, velocity));
  PetscCall(PnNetworkDestroy(&net));
  PetscCall(PnPackFree(&pack));
  PetscCall(PetscFinalize());
  return 0;
}
