/* dempore: mpirun -np N dempore -options_file case.opts (or without mpirun
 * for one rank). Every parameter is a PETSc option; -help lists them all;
 * an option nothing read (a typo) is an error before any work starts. */
#include "dempore.h"
#include "options_check.h"

static const char help[] = "dempore: bonded DEM (LIGGGHTS) coupled to a pore network (porenet).\n"
                           "usage: [mpirun -np N] dempore [-options_file case.opts] [options]\n";

int main(int argc, char **argv)
{
  DpCoupler   dp;
  PetscBool   help_only;
  PetscMPIInt rank;

  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCall(DpCouplerCreate(PETSC_COMM_WORLD, &dp));
  PetscCall(DpCouplerSetFromOptions(dp));
  PetscCall(PetscOptionsHasHelp(NULL, &help_only));
  if (!help_only) {
    PetscCall(PnCheckUnusedOptions(PETSC_FALSE));
    PetscCall(DpCouplerPrepare(dp));
    PetscCall(DpCouplerRun(dp));
    /* only rank 0 sets up and solves the network, so only there are the
     * options read at set-up or solve (-mat_cholmod_*, -ksp_view) used;
     * rank 0 alone refusing one ends the job (mpirun stops the others) */
    PetscCall(PnCheckUnusedOptions(rank == 0 ? PETSC_TRUE : PETSC_FALSE));
  }
  PetscCall(DpCouplerDestroy(&dp));
  PetscCall(PetscFinalize());
  return 0;
}
