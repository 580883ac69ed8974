/* Checkpoints: a run continued from one repeats the run that wrote it.
 *
 * A checkpoint is taken at a report, between two LIGGGHTS runs, as two
 * files: LIGGGHTS's own restart file (grains, velocities and the contacts'
 * tangential histories, which only LIGGGHTS can write) and an HDF5 file
 * with everything of the coupler's (step counters, walls, bonds, the pore
 * forces held over the interval, the network and the scene's state). The
 * HDF5 file is written last and renamed into place, so a run killed while
 * writing leaves the previous checkpoint whole. After write_restart, which
 * migrates atoms between ranks, LIGGGHTS sets up in full, as it does after
 * read_restart, so the run that wrote the checkpoint and the one that
 * continues it take the same steps. */
#include <library.h> /* LIGGGHTS C library interface */

#include "coupler_impl.h"

PetscErrorCode DpCheckpointWriteBlob(hid_t g, const char *name, const void *data, size_t size)
{
  hsize_t dims[1] = {size};
  return PnH5WriteDataset(g, name, H5T_NATIVE_UCHAR, 1, dims, data, "bytes of a dempore struct (read by the build that wrote it)");
}

PetscErrorCode DpCheckpointReadBlob(hid_t g, const char *name, void *data, size_t size)
{
  size_t n;

  PetscFunctionBeginUser;
  PetscCall(PnH5DatasetSize(g, name, &n));
  PetscCheck(n == size, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "checkpoint: %s holds %zu bytes where this dempore keeps %zu: it was written by another version; restart with the build that wrote it", name, n,
             size);
  PetscCall(PnH5ReadDataset(g, name, H5T_NATIVE_UCHAR, size, data));
  PetscFunctionReturn(0);
}

/* The coupler's scalars, in this order in the file's "scalars". */
enum { CK_STEP, CK_LAST_STEP, CK_SCENE_STEP0, CK_DONE, CK_NBROKEN, CK_NFRAME, CK_STOP, CK_FLOW, CK_NGRAIN, CK_NBOND, CK_INTERVAL, CK_DT, CK_CHECKPOINT, CK_SPLIT, CK_N };

static PetscErrorCode restart_file(const char *h5, char *path, size_t len)
{
  size_t n = strlen(h5);

  PetscFunctionBeginUser;
  PetscCheck(n > 3 && !strcmp(h5 + n - 3, ".h5"), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-dempore_restart %s: name the checkpoint's .h5 file", h5);
  PetscCall(PetscSNPrintf(path, len, "%.*s.restart", (int)(n - 3), h5));
  PetscFunctionReturn(0);
}

/* Rank 0's part of a checkpoint: the coupler's HDF5 file. */
static PetscErrorCode write_coupler_state(DpCoupler dp, PetscInt done, const char *h5)
{
  char   tmp[PETSC_MAX_PATH_LEN + 4];
  double sc[CK_N];
  hid_t  f, g;

  PetscFunctionBeginUser;
  {
    PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", h5));
    f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    PN_H5CHECK(f, "create a checkpoint");
    sc[CK_STEP]        = (double)dp->step;
    sc[CK_LAST_STEP]   = (double)dp->last_step;
    sc[CK_SCENE_STEP0] = (double)dp->scene_step0;
    sc[CK_DONE]        = (double)done;
    sc[CK_NBROKEN]     = (double)dp->nbroken;
    sc[CK_NFRAME]      = (double)dp->nframe;
    sc[CK_STOP]        = dp->stop ? 1 : 0;
    sc[CK_FLOW]        = dp->flow ? 1 : 0;
    sc[CK_NGRAIN]      = (double)dp->ngrain;
    sc[CK_NBOND]       = (double)dp->nbond;
    sc[CK_INTERVAL]    = (double)dp->interval;
    sc[CK_DT]          = dp->dt;
    sc[CK_CHECKPOINT]  = (double)dp->checkpoint_steps;
    sc[CK_SPLIT]       = dp->undrained_split ? 1 : 0;
    {
      hsize_t dims[1] = {CK_N};
      PetscCall(PnH5WriteDataset(f, "scalars", H5T_NATIVE_DOUBLE, 1, dims, sc, "step, last step, scene's first step, scene steps done, broken bonds, frames, stop, flow, grains, bonds, interval, dt, checkpoint interval, undrained split"));
      dims[0] = (hsize_t)dp->ngrain;
      PetscCall(PnH5WriteDataset(f, "radius", H5T_NATIVE_DOUBLE, 1, dims, dp->radius, "m"));
      dims[0] = 2 * (hsize_t)dp->ngrain;
      PetscCall(PnH5WriteDataset(f, "pore_force", H5T_NATIVE_DOUBLE, 1, dims, dp->pore_force, "N"));
      dims[0] = 4;
      PetscCall(PnH5WriteDataset(f, "dem_box", H5T_NATIVE_DOUBLE, 1, dims, dp->dem_box, "m"));
      dims[0] = (hsize_t)dp->nframe;
      PetscCall(PnH5WriteDataset(f, "frame_time", H5T_NATIVE_DOUBLE, 1, dims, dp->frame_time, "s"));
      PetscCall(PnH5WriteDataset(f, "frame_npore", PN_H5T_PETSCINT, 1, dims, dp->frame_npore, "pores per frame"));
    }
    PetscCall(DpCheckpointWriteBlob(f, "scene_name", dp->scene_name, sizeof(dp->scene_name)));
    PetscCall(DpCheckpointWriteBlob(f, "walls", &dp->walls, sizeof(dp->walls)));
    PetscCall(DpCheckpointWriteBlob(f, "bonds", dp->bond, sizeof(DpBond) * (size_t)dp->nbond));
    if (dp->flow) {
      PetscCall(DpCheckpointWriteBlob(f, "disks", dp->disk, sizeof(PnDisk) * (size_t)dp->ngrain));
      g = H5Gcreate2(f, "network", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      PN_H5CHECK(g, "create /network");
      PetscCall(PnNetworkCheckpoint(dp->net, g));
      H5Gclose(g);
    }
    g = H5Gcreate2(f, "scene", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    PN_H5CHECK(g, "create /scene");
    PetscCall(dp->scene->checkpoint(dp, dp->scene_ctx, g));
    H5Gclose(g);
    PN_H5CHECK(H5Fclose(f), "close the checkpoint");
    PetscCheck(rename(tmp, h5) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename %s to %s", tmp, h5);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode DpCheckpointWrite(DpCoupler dp, PetscInt done)
{
  char h5[PETSC_MAX_PATH_LEN], lig[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(h5, sizeof(h5), "%s/checkpoint_%08ld.h5", dp->outdir, dp->step));
  PetscCall(restart_file(h5, lig, sizeof(lig)));
  /* Rank 0 writes every bond; between couplings it holds only its own up
   * to date. Every rank holding a bond has the same state, so this leaves
   * the run as it was. */
  if (dp->size > 1) PetscCall(DpCouplerSyncBonds(dp));
  PetscCall(DpCouplerCommand(dp, "write_restart %s", lig));
  dp->full_setup = PETSC_TRUE;
  /* a rank-0 failure (a full disk) must not leave the others waiting */
  if (dp->rank == 0) PetscCallAbort(dp->comm, write_coupler_state(dp, done, h5));
  PetscCall(PetscPrintf(dp->comm, "dempore: checkpoint %s (continue with -dempore_restart %s)\n", h5, h5));
  PetscFunctionReturn(0);
}

PetscErrorCode DpCheckpointRead(DpCoupler dp)
{
  char   lig[PETSC_MAX_PATH_LEN], scene[sizeof(dp->scene_name)];
  double sc[CK_N];
  int    opened = 0; /* rank 0: 0 no LIGGGHTS file, 1 no HDF5 file, 2 both open */

  PetscFunctionBeginUser;
  PetscCall(restart_file(dp->restart, lig, sizeof(lig)));
  if (dp->rank == 0) {
    FILE *fp = fopen(lig, "r");
    opened   = fp ? 1 : 0;
    if (fp) {
      H5E_auto2_t handler;
      void       *data;
      fclose(fp);
      H5Eget_auto2(H5E_DEFAULT, &handler, &data);
      H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* our message, not HDF5's stack */
      dp->restart_h5 = H5Fopen(dp->restart, H5F_ACC_RDONLY, H5P_DEFAULT);
      H5Eset_auto2(H5E_DEFAULT, handler, data);
      opened = dp->restart_h5 >= 0 ? 2 : 1;
    }
  }
  PetscCallMPI(MPI_Bcast(&opened, 1, MPI_INT, 0, dp->comm));
  PetscCheck(opened > 0, dp->comm, PETSC_ERR_FILE_OPEN, "-dempore_restart: cannot read LIGGGHTS's restart file %s that goes with %s", lig, dp->restart);
  PetscCheck(opened > 1, dp->comm, PETSC_ERR_FILE_OPEN, "-dempore_restart: cannot open the checkpoint %s", dp->restart);
  if (dp->rank == 0) {
    PetscCallAbort(dp->comm, PnH5ReadDataset(dp->restart_h5, "scalars", H5T_NATIVE_DOUBLE, CK_N, sc));
    PetscCallAbort(dp->comm, DpCheckpointReadBlob(dp->restart_h5, "scene_name", scene, sizeof(scene)));
  }
  PetscCallMPI(MPI_Bcast(sc, CK_N, MPI_DOUBLE, 0, dp->comm));
  PetscCallMPI(MPI_Bcast(scene, sizeof(scene), MPI_CHAR, 0, dp->comm));
  PetscCheck((sc[CK_SPLIT] != 0) == (dp->undrained_split == PETSC_TRUE), dp->comm, PETSC_ERR_ARG_INCOMP, "-dempore_restart %s was written %s -coupler_undrained_split: restart with the options of the run that wrote it",
             dp->restart, sc[CK_SPLIT] != 0 ? "with" : "without");
  PetscCheck(!strcmp(scene, dp->scene_name) && (PetscInt)sc[CK_NGRAIN] == dp->ngrain && (PetscInt)sc[CK_INTERVAL] == dp->interval && sc[CK_DT] == dp->dt, dp->comm,
             PETSC_ERR_ARG_INCOMP,
             "-dempore_restart %s was written by scene %s with %" PetscInt_FMT " grains, interval %" PetscInt_FMT ", dt %g; these options give %s, %" PetscInt_FMT ", %" PetscInt_FMT
             ", %g: restart with the options of the run that wrote it",
             dp->restart, scene, (PetscInt)sc[CK_NGRAIN], (PetscInt)sc[CK_INTERVAL], sc[CK_DT], dp->scene_name, dp->ngrain, dp->interval, dp->dt);
  dp->step         = (long)sc[CK_STEP];
  dp->last_step    = (long)sc[CK_LAST_STEP];
  dp->scene_step0  = (long)sc[CK_SCENE_STEP0];
  dp->restart_done = (PetscInt)sc[CK_DONE];
  dp->nbroken      = (PetscInt)sc[CK_NBROKEN];
  dp->stop         = sc[CK_STOP] != 0 ? PETSC_TRUE : PETSC_FALSE;
  dp->flow         = sc[CK_FLOW] != 0 ? PETSC_TRUE : PETSC_FALSE;
  dp->nbond        = (PetscInt)sc[CK_NBOND];
  dp->full_setup   = PETSC_TRUE;
  /* Taking a checkpoint perturbs the run by round-off (LIGGGHTS sets up
   * again, the preconditioner is rebuilt): the continuation repeats the
   * run bit for bit when it takes its checkpoints at the same steps. */
  if (!dp->checkpoint_given) dp->checkpoint_steps = (PetscInt)sc[CK_CHECKPOINT];
  PetscCall(PetscMalloc3(dp->ngrain, &dp->radius, 2 * dp->ngrain, &dp->pore_force, 3 * dp->ngrain, &dp->gather));
  PetscCall(PetscMalloc1(dp->nbond + 1, &dp->bond));
  PetscCall(PetscCalloc1(dp->nbond + 1, &dp->bond_auth));
  if (dp->rank == 0) {
    const hid_t f = dp->restart_h5;
    dp->nframe    = (PetscInt)sc[CK_NFRAME];
    PetscCallAbort(dp->comm, PetscMalloc1(dp->nframe + 1, &dp->frame_time));
    PetscCallAbort(dp->comm, PetscMalloc1(dp->nframe + 1, &dp->frame_npore));
    PetscCallAbort(dp->comm, PnH5ReadDataset(f, "frame_time", H5T_NATIVE_DOUBLE, (size_t)dp->nframe, dp->frame_time));
    PetscCallAbort(dp->comm, PnH5ReadDataset(f, "frame_npore", PN_H5T_PETSCINT, (size_t)dp->nframe, dp->frame_npore));
    PetscCallAbort(dp->comm, PnH5ReadDataset(f, "radius", H5T_NATIVE_DOUBLE, (size_t)dp->ngrain, dp->radius));
    PetscCallAbort(dp->comm, PnH5ReadDataset(f, "pore_force", H5T_NATIVE_DOUBLE, 2 * (size_t)dp->ngrain, dp->pore_force));
    PetscCallAbort(dp->comm, PnH5ReadDataset(f, "dem_box", H5T_NATIVE_DOUBLE, 4, dp->dem_box));
    PetscCallAbort(dp->comm, DpCheckpointReadBlob(f, "walls", &dp->walls, sizeof(dp->walls)));
    PetscCallAbort(dp->comm, DpCheckpointReadBlob(f, "bonds", dp->bond, sizeof(DpBond) * (size_t)dp->nbond));
  }
  PetscCallMPI(MPI_Bcast(dp->radius, (int)dp->ngrain, MPI_DOUBLE, 0, dp->comm));
  PetscCallMPI(MPI_Bcast(dp->pore_force, (int)(2 * dp->ngrain), MPI_DOUBLE, 0, dp->comm));
  PetscCallMPI(MPI_Bcast(dp->dem_box, 4, MPI_DOUBLE, 0, dp->comm));
  PetscCallMPI(MPI_Bcast(&dp->walls, (int)sizeof(dp->walls), MPI_BYTE, 0, dp->comm));
  PetscCallMPI(MPI_Bcast(dp->bond, (int)(sizeof(DpBond) * (size_t)dp->nbond), MPI_BYTE, 0, dp->comm));
  /* every rank holds every bond's state now: rank 0's stands until the
   * first step says which rank owns each */
  for (PetscInt k = 0; k < dp->nbond; k++) dp->bond_auth[k] = dp->rank == 0;
  PetscCall(PetscPrintf(dp->comm, "dempore: %" PetscInt_FMT " grains, %" PetscInt_FMT " bonds (%" PetscInt_FMT " broken), dt %g s, %d rank(s): continuing %s at DEM step %ld, scene step %" PetscInt_FMT " of %" PetscInt_FMT "\n",
                        dp->ngrain, dp->nbond, dp->nbroken, dp->dt, dp->size, dp->restart, dp->step, dp->restart_done, dp->scene_steps));
  PetscCall(DpCouplerOpenLiggghts(dp, "read_restart", lig));
  {
    const long nt = (long)*(int64_t *)lammps_extract_global(dp->lmp, (char *)"ntimestep");
    PetscCheck(nt == dp->step, dp->comm, PETSC_ERR_FILE_UNEXPECTED, "%s is at DEM step %ld, its checkpoint at %ld: the two files are not of one checkpoint", lig, nt, dp->step);
  }
  PetscFunctionReturn(0);
}

/* Rank 0: the network and the scene from the checkpoint. */
static PetscErrorCode restore_rank0(DpCoupler dp)
{
  hid_t g;

  PetscFunctionBeginUser;
  if (dp->flow) {
    PetscCall(PetscMalloc1(dp->ngrain, &dp->disk));
    PetscCall(DpCheckpointReadBlob(dp->restart_h5, "disks", dp->disk, sizeof(PnDisk) * (size_t)dp->ngrain));
    PetscCall(DpCouplerNetworkBonds(dp, PETSC_TRUE));
    g = H5Gopen2(dp->restart_h5, "network", H5P_DEFAULT);
    PN_H5CHECK(g, "open the checkpoint's /network");
    PetscCall(PnNetworkSetUpFromCheckpoint(dp->net, g));
    H5Gclose(g);
  }
  g = H5Gopen2(dp->restart_h5, "scene", H5P_DEFAULT);
  PN_H5CHECK(g, "open the checkpoint's /scene");
  PetscCall(dp->scene->restore(dp, dp->scene_ctx, g));
  H5Gclose(g);
  H5Fclose(dp->restart_h5);
  dp->restart_h5 = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode DpCheckpointRestoreRun(DpCoupler dp)
{
  PetscFunctionBeginUser;
  /* a corrupt file or options the scene refuses stop every rank */
  if (dp->rank == 0) PetscCallAbort(dp->comm, restore_rank0(dp));
  PetscFunctionReturn(0);
}
