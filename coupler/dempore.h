/* dempore: bonded DEM in LIGGGHTS coupled to the porenet pore network.
 *
 * Every DEM step the coupler's fix-external callback adds the forces it
 * owns (bonds, walls, local damping, pore pressures); every coupling
 * interval it reads the grains, updates the pore network, solves brine
 * pressures over the interval (backward Euler, compressible) and holds the
 * resulting grain forces until the next interval:
 *
 *   grains (LIGGGHTS) -> disks -> PnNetworkUpdate -> SolveTransient
 *                     -> ComputeForces -> fix external -> grains
 *
 * Life cycle, PETSc style:
 *   DpCouplerCreate -> SetFromOptions -> Prepare (pack, compaction, bonds)
 *   -> Run (the scene chosen by -dempore_scene) -> Destroy */
#ifndef DEMPORE_H
#define DEMPORE_H
#include <petscsys.h>

typedef struct _p_DpCoupler *DpCoupler;

PetscErrorCode DpCouplerCreate(MPI_Comm comm, DpCoupler *dp);
PetscErrorCode DpCouplerSetFromOptions(DpCoupler dp);
PetscErrorCode DpCouplerPrepare(DpCoupler dp);
PetscErrorCode DpCouplerRun(DpCoupler dp);
PetscErrorCode DpCouplerDestroy(DpCoupler *dp);
#endif
