/* Inside the coupler: the object, and the interface every scene implements. */
#ifndef DP_COUPLER_IMPL_H
#define DP_COUPLER_IMPL_H
#include <math.h>
#include <petsctime.h>

#include "bond.h"
#include "h5util.h"
#include "dempore.h"
#include "liggghts_bridge.h"
#include "porenet.h"
#include "walls.h"

/* A scene: what happens after the sample is prepared. One file per scene
 * (scene_*.c) behind the table in scene.c; the coupling step names none. */
typedef struct {
  const char *name, *description;
  size_t      ctx_size; /* the scene's own state, zeroed, freed by the coupler */
  PetscErrorCode (*set_from_options)(DpCoupler dp, void *ctx);
  PetscErrorCode (*start)(DpCoupler dp, void *ctx);    /* walls, flow, loads */
  PetscErrorCode (*report)(DpCoupler dp, void *ctx);   /* every report interval */
  PetscErrorCode (*finish)(DpCoupler dp, void *ctx);   /* measured results */
  PetscErrorCode (*before_solve)(DpCoupler dp, void *ctx); /* rank 0, every coupling: after the network update, before the brine solve */
  /* rank 0: the scene's state into a checkpoint's group, and back (after
   * the network is restored); a scene without them cannot be restarted */
  PetscErrorCode (*checkpoint)(DpCoupler dp, void *ctx, hid_t group);
  PetscErrorCode (*restore)(DpCoupler dp, void *ctx, hid_t group);
} DpScene;

PetscErrorCode DpSceneFind(const char *name, const DpScene **scene);
/* -help: every other scene lists its options too. */
PetscErrorCode DpSceneHelpAll(DpCoupler dp);

typedef struct {
  PetscLogDouble total, coupler, network; /* wall seconds: the whole step loop, the coupler's callback in it, the pore network's part of that */
  PetscInt       couplings, ksp_its;
} DpTimers;

struct _p_DpCoupler {
  MPI_Comm    comm;
  PetscMPIInt rank, size;
  void       *lmp;

  /* sample */
  PetscInt  ngrain, seed;
  double    rmin, rmax, phi0, aspect, density, mass_scaling, youngs, poisson, restitution, friction;
  double    layer_fraction, layer_scale; /* the top fraction of the height holds grains scaled by layer_scale */
  PetscBool lattice;                      /* grains on a triangular lattice of lattice_rows x lattice_cols */
  PetscInt  lattice_rows, lattice_cols;
  double    rsmall, rlarge;              /* smallest and largest radius of the sample */
  double    dt, skin, damping, thickness, sigma_v, sigma_h, wall_stiffness;
  double    prep_tol;
  PetscInt  prep_max_steps, prep_min_steps, settle_steps;
  double    drained_tol; /* drained test: a stage is at rest below this height range / displacement */
  PetscInt  drained_max_steps;
  double   *radius; /* per grain (id - 1) */
  char      outdir[PETSC_MAX_PATH_LEN], inputs[PETSC_MAX_PATH_LEN];
  DpWalls   walls;
  double    dem_box[4]; /* LIGGGHTS's domain: the walls must stay inside it */

  /* bonds */
  const DpBondLaw *bond_law;
  DpBondParams     bond_par;
  double           bond_lambda, bond_gap_tol, bond_fraction, bond_weibull_m;
  PetscInt         nbond, nbroken;
  DpBond          *bond;
  char            *bond_auth;   /* this rank owned grain a of the bond last step */
  PetscBool       *bond_intact; /* rank 0: the states handed to the network */

  /* flow */
  PetscBool  flow;          /* the pore network is on */
  PetscInt   interval;      /* DEM steps per coupling interval */
  PetscBool  undrained_split; /* between solves the brine answers the grains' motion every DEM step (porenet's undrained split) */
  PnNetwork  net;           /* rank 0 only */
  PnDisk    *disk;          /* rank 0: grains as porenet disks */
  double    *pore_force;    /* 2 per grain, held over the interval */
  double    *gather;        /* 3 per grain, lammps_gather_atoms buffer */
  PetscBool  gathered;      /* the buffer holds positions */
  PnBCType   bc_type[PN_NSIDES];
  double     bc_pressure[PN_NSIDES];

  /* stepping */
  long      step, last_step; /* DEM step now, last step the callback advanced */
  long      scene_step0;     /* first step of the scene */
  PetscInt  report_steps, scene_steps;
  PetscBool stop;     /* the scene is over (set by the scene on rank 0, seen by all at the next report) */
  DpTimers  timers;
  char      scene_name[64];
  const DpScene *scene;
  void          *scene_ctx;

  /* checkpoints (checkpoint.c) */
  PetscInt  checkpoint_steps; /* scene steps between checkpoints, 0: none */
  PetscBool checkpoint_given; /* by the options (else a restart keeps the checkpoint's) */
  char      restart[PETSC_MAX_PATH_LEN]; /* the checkpoint this run continues, or "" */
  hid_t     restart_h5;       /* rank 0: it, open from Prepare to Run */
  PetscInt  restart_done;     /* scene steps done at the checkpoint */
  PetscBool full_setup;       /* the next LIGGGHTS run must set up in full (after write_restart, read_restart) */

  /* output (rank 0) */
  hid_t     h5;
  char      h5path[PETSC_MAX_PATH_LEN];
  PetscInt  nframe;
  double   *frame_time;
  PetscInt *frame_npore;
};

/* output.c: the HDF5 time series and its XDMF sidecar. Open creates it,
 * or on a restart reopens it and drops the frames after the checkpoint's. */
PetscErrorCode DpOutputOpen(DpCoupler dp);
PetscErrorCode DpOutputFrame(DpCoupler dp); /* collective */
PetscErrorCode DpOutputClose(DpCoupler dp);

/* checkpoint.c: write one (collective; done = scene steps so far); read
 * one in place of preparing a sample (collective: LIGGGHTS opened from its
 * restart file); restore the network and the scene from it at the start
 * of the run. Scenes keep their plain state as a blob of their struct
 * (a checkpoint is read by the build that wrote it). */
PetscErrorCode DpCheckpointWrite(DpCoupler dp, PetscInt done);
PetscErrorCode DpCheckpointRead(DpCoupler dp);
PetscErrorCode DpCheckpointRestoreRun(DpCoupler dp);
PetscErrorCode DpCheckpointWriteBlob(hid_t g, const char *name, const void *data, size_t size);
PetscErrorCode DpCheckpointReadBlob(hid_t g, const char *name, void *data, size_t size);
/* LIGGGHTS: run a command (printf-style); open the instance on a data or restart file. */
PetscErrorCode DpCouplerCommand(DpCoupler dp, const char *fmt, ...);
PetscErrorCode DpCouplerOpenLiggghts(DpCoupler dp, const char *read_command, const char *file);
/* Every rank's bonds from the ranks that hold them (collective). */
PetscErrorCode DpCouplerSyncBonds(DpCoupler dp);
/* Hand the network its bonds: the list (first) or their intact flags. */
PetscErrorCode DpCouplerNetworkBonds(DpCoupler dp, PetscBool first);

/* Run n DEM steps (LIGGGHTS `run`), the callback doing the coupling. */
PetscErrorCode DpCouplerRunSteps(DpCoupler dp, PetscInt n);
/* Switch the pore network on with the current boundary conditions
 * (dp->bc_type / bc_pressure); pressures start at p0 everywhere. */
PetscErrorCode DpCouplerFlowStart(DpCoupler dp, double p0);
/* Mass of a grain of radius r in the DEM: a cylinder of the thickness h,
 * times the mass scaling (kg). */
static inline double DpGrainMass(DpCoupler dp, double r)
{
  return dp->mass_scaling * dp->density * M_PI * r * r * dp->thickness;
}
/* Seconds of simulated time since the scene started. */
double DpCouplerSceneTime(DpCoupler dp);
/* Gathered grain positions (x, y per grain, all ranks); valid after a coupling. */
PetscErrorCode DpCouplerGatherGrains(DpCoupler dp, double *xy);
/* The same as porenet disks, where disk is not NULL (collective). */
PetscErrorCode DpCouplerGatherDisks(DpCoupler dp, PnDisk *disk);
#endif
