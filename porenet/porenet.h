/* porenet: the pore network of a 2D disk pack and its brine pressures.
 *
 * Pores are the cells of the regular (power) triangulation of the disk
 * centres with weights r^2; co-circular cells (lattices) stay one polygon
 * pore instead of being split arbitrarily. Throats are the cell edges, each
 * between the two grains of its edge; edges on the hull are throats to the
 * box side they face. Pressures are gauge pressures (Pa); the exterior arcs
 * of hull grains carry none.
 *
 * Life cycle, PETSc style:
 *   PnNetworkCreate -> Set{Disks,Box,Boundary,Bonds,...} -> SetFromOptions
 *   -> SetUp (triangulate + geometry) -> Solve{Steady,Transient}
 *   -> [Update(moved disks) -> Solve...]* -> Destroy
 */
#ifndef PORENET_H
#define PORENET_H

#include <hdf5.h>
#include <petscksp.h>

#include "pack.h"

typedef struct _p_PnNetwork *PnNetwork;

typedef enum { PN_SIDE_XMIN, PN_SIDE_XMAX, PN_SIDE_YMIN, PN_SIDE_YMAX, PN_NSIDES } PnSide;
typedef enum { PN_BC_NOFLOW, PN_BC_PRESSURE } PnBCType;
/* A filling pore: the membrane has passed a throat into it and its brine
 * is leaving at the rate the brine network takes it, held at p_gas less
 * the capillary pressure of the meniscus in the pore body; it is gas once
 * its brine is gone. */
typedef enum { PN_BRINE = 0, PN_GAS = 1, PN_FILLING = 2 } PnPhase;
extern const char *const PnSideNames[];

typedef struct {
  PetscInt  a, b;   /* grain indices */
  PetscBool intact; /* an intact bond seals the throat for bond-gated flow */
} PnBond;

/* What PnNetworkUpdate did to the topology. */
typedef struct {
  PetscBool rebuilt;        /* the previous cells failed the validity test */
  PetscInt  flips;          /* edge flips that repaired them */
  PetscBool retriangulated; /* flips could not: triangulated from scratch */
  PetscInt  dropped;        /* or inverted hull cells dropped instead (no retriangulation) */
  PetscInt  pores_kept;  /* pores whose grains are unchanged (state kept) */
  PetscInt  pores_new;   /* pores created by the rebuild (state estimated) */
  PetscInt  pores_gone;  /* previous pores that no longer exist */
  double    worst_power; /* largest violation of the local power test / r^2 */
} PnUpdateInfo;

PetscErrorCode PnNetworkCreate(PnNetwork *net);
PetscErrorCode PnNetworkDestroy(PnNetwork *net);

/* Inputs. Disks and bonds are copied. */
PetscErrorCode PnNetworkSetDisks(PnNetwork net, PetscInt n, const PnDisk *disks);
PetscErrorCode PnNetworkSetBox(PnNetwork net, const double box[4]);
PetscErrorCode PnNetworkSetBoundary(PnNetwork net, PnSide side, PnBCType type, double pressure);
PetscErrorCode PnNetworkSetBonds(PnNetwork net, PetscInt n, const PnBond *bonds);
/* Change intact flags of the bonds given to SetBonds (same order). */
PetscErrorCode PnNetworkSetBondStates(PnNetwork net, const PetscBool *intact);
PetscErrorCode PnNetworkSetThickness(PnNetwork net, double h);
PetscErrorCode PnNetworkSetFluid(PnNetwork net, double viscosity, double bulk_modulus);
PetscErrorCode PnNetworkGetFluid(PnNetwork net, double *viscosity, double *bulk_modulus);
PetscErrorCode PnNetworkSetConductanceModel(PnNetwork net, const char *name);
/* -porenet_* options; also the KSP's -ksp_* and -pc_* options. */
PetscErrorCode PnNetworkSetFromOptions(PnNetwork net);
PetscErrorCode PnNetworkSetUp(PnNetwork net);

/* Moved disks (same count and order as SetDisks): repair the network,
 * keeping pore identities where the cells did not change. */
PetscErrorCode PnNetworkUpdate(PnNetwork net, const PnDisk *disks, PnUpdateInfo *info);

/* After PnNetworkUpdate: for each pore its index before the update, or -1
 * for a new pore, so callers can carry per-pore state of their own. NULL
 * when the update kept every pore (the identity). */
PetscErrorCode PnNetworkGetPoreOrigin(PnNetwork net, const PetscInt **origin);

/* Steady flow. Pores in clusters sealed from every fixed-pressure side keep
 * their current pressure (their steady pressure is undetermined). */
PetscErrorCode PnNetworkSolveSteady(PnNetwork net);
/* One backward-Euler step of compressible flow over dt, with the pore
 * volume change since the previous step as a source. */
PetscErrorCode PnNetworkSolveTransient(PnNetwork net, double dt);

/* Results. Arrays are owned by the network, valid until the next update. */
PetscErrorCode PnNetworkGetSizes(PnNetwork net, PetscInt *npores, PetscInt *nthroats);
PetscErrorCode PnNetworkGetPressures(PnNetwork net, const double **p);
PetscErrorCode PnNetworkSetPressures(PnNetwork net, const double *p);
PetscErrorCode PnNetworkGetPoreVolumes(PnNetwork net, const double **volume);
/* Swept volume of every pore: the cell minus the full sectors of its
 * grains, without the overlap correction. Grains keep their volume (an
 * overlap stands for contact deformation), so a pore takes in the change of
 * this volume, which changes with the bulk volume exactly; the transient
 * solve's source term is its rate of change. */
PetscErrorCode PnNetworkGetSweptVolumes(PnNetwork net, const double **volume);
/* Node (pressure point) of every pore: xy[2*i], xy[2*i+1] (m). */
PetscErrorCode PnNetworkGetPoreNodes(PnNetwork net, const double **xy);
/* Volumetric inflow (m^3/s, into the network) through one box side. */
PetscErrorCode PnNetworkGetBoundaryInflow(PnNetwork net, PnSide side, double *inflow);
/* Force of the pore pressures on every grain: f[2*i], f[2*i+1] (N); of
 * the network's pressures, or of any pressures per pore. */
PetscErrorCode PnNetworkComputeForces(PnNetwork net, double *f);
PetscErrorCode PnNetworkComputeForcesFrom(PnNetwork net, const double *p, double *f);
/* Undrained split of the coupling (undrained.c), between two solves: one
 * DEM step of dt with the disks now at `disks` (moved from where the last
 * update put them). Each brine pore takes up the change of its swept
 * volume (to first order in the displacements) and drains toward its
 * neighbours by -porenet_split_sweeps point-implicit Gauss-Seidel sweeps of the
 * backward-Euler step, starting from the last solve's pressures; gas pores
 * keep theirs (filling pores are refused). Returns the pressures (owned by the network, valid until
 * the next call or solve). O(corners). */
PetscErrorCode PnNetworkStepUndrained(PnNetwork net, const PnDisk *disks, double dt, const double **p);
/* The split's pressures, swept volumes (the linear change added to the
 * volume history) and outflow become the network's state, as after a
 * solve; the next update and transient solve (one DEM step) go on from
 * there, the solve taking up what the first-order volumes missed. */
PetscErrorCode PnNetworkCommitUndrained(PnNetwork net);
/* d(swept area of each cell) / d(centre of each of its grains), 2 per
 * corner in the cells' corner order (m). A grain's part past a cell's edge
 * also changes the cell across, whose corner it is not: that part is only
 * in PnNetworkGetLinearSweptChange(). */
PetscErrorCode PnNetworkGetSweptGradient(PnNetwork net, const double **dswept);
/* Each pore's swept-volume change (m^3, caller's array of npores) for the
 * disks moved to `disks` from where the last update put them, to first
 * order in the displacements: a volume change across states whose
 * topology may differ (an update would re-peel the hull). O(corners). */
PetscErrorCode PnNetworkGetLinearSweptChange(PnNetwork net, const PnDisk *disks, double *dV);
PetscErrorCode PnNetworkGetSolveInfo(PnNetwork net, PetscInt *iterations, double *residual_norm);
/* Permeability (m^2) across x or y of the box: unit pressure drop between
 * the two opposite sides, no flow through the other two. */
PetscErrorCode PnNetworkPermeability(PnNetwork net, double *kx, double *ky);

/* Two fluids (DESIGN 5). Every pore is brine, gas or filling; gas pores
 * hold the gas pressure, take no brine, and the gas/brine interface (the
 * membrane) lets no brine through, so the brine is solved in its own pores
 * only; filling pores hold p_gas - p_body and push their brine into the
 * brine pores and held sides they touch; every pore's pressure loads the
 * grain arcs of that pore (ComputeForces). SetPhase sets brine or gas. */
PetscErrorCode PnNetworkSetPhase(PnNetwork net, PetscInt pore, PnPhase phase);
PetscErrorCode PnNetworkGetPhases(PnNetwork net, const PnPhase **phase);
/* The gas is held at p_gas (pressure control) ... */
PetscErrorCode PnNetworkSetGasPressure(PnNetwork net, double p_gas);
/* ... or is an isothermal ideal gas of this amount (p V, Pa m^3) spread
 * over the gas pores: p_gas = amount / V_gas, which follows every pore the
 * gas invades (rate control). */
PetscErrorCode PnNetworkSetGasAmount(PnNetwork net, double amount);
/* Gas pores' volume plus the gas already in filling pores (m^3). */
PetscErrorCode PnNetworkGetGasVolume(PnNetwork net, double *volume);
/* Brine in the network as the transient solves count it (the volumes of
 * brine pores at the last step plus their compression V p / K_f, and what
 * is left in filling pores), and the brine that has left through the held
 * sides since set-up (m^3): their sum changes only by the solver's
 * tolerance, also while pores move, flip and fill. */
PetscErrorCode PnNetworkGetBrineVolume(PnNetwork net, double *volume, double *outflow);
/* Capillary parameters of the entry-pressure law (-porenet_surface_tension,
 * -porenet_contact_angle in degrees, -porenet_entry_law). */
PetscErrorCode PnNetworkSetCapillary(PnNetwork net, double surface_tension, double contact_angle);
/* Entry pressure of throat t (Pa): PETSC_MAX_REAL where gas cannot enter
 * (an intact bond, or a throat the law closes: for young-laplace a gap
 * below w_min or touching grains; young-laplace-virtual opens those at the
 * virtual aperture beta r_harmonic). */
PetscErrorCode PnNetworkGetEntryPressure(PnNetwork net, PetscInt t, double *p_entry);
/* One burst of invasion: the membrane enters every brine pore of the gas
 * front whose brine can leave (it reaches a held side through brine pores
 * and open throats; otherwise it is trapped) and that the gas pressure
 * reaches, p_gas >= p_brine + p_entry, in order of the gas pressure each
 * needs. Entered pores become filling: the membrane advances no faster
 * than their brine drains, which the transient solves resolve (each step
 * moves the brine that left a filling pore into its gas; with the pore
 * empty it is gas, and the front moves on at the next burst; if the brine
 * pushes back, the membrane retreats and the pore is brine again). Brine
 * mass is conserved by the solve itself. Enters at most max_entries pores
 * (1, with solves to rest between bursts, is invasion percolation's
 * quasi-static limit); returns how many it entered. */
PetscErrorCode PnNetworkInvade(PnNetwork net, PetscInt max_entries, PetscInt *ninvaded);
/* Whether throat t's two grains share a bond, and whether it is intact. */
PetscErrorCode PnNetworkGetThroatBond(PnNetwork net, PetscInt t, PetscBool *bonded, PetscBool *intact);
/* The pores of throat t: q < 0 for a throat to box side -1 - q. */
PetscErrorCode PnNetworkGetThroatPores(PnNetwork net, PetscInt t, PetscInt *p, PetscInt *q);
/* Whether a gas pore touches a box side (breakthrough at a drained side). */
PetscErrorCode PnNetworkGasAtSide(PnNetwork net, PnSide side, PetscBool *reached);

/* Checkpoint: what the network needs to continue a run as if unbroken
 * (the disks and cells as the last update left them, per-pore state, the
 * gas, boundary conditions, bond states), written under an open HDF5
 * group. Writing one makes the next solve build a fresh preconditioner, as
 * the restored network's first solve does, so that both continue alike. */
PetscErrorCode PnNetworkCheckpoint(PnNetwork net, hid_t group);
/* In place of SetDisks, SetBox, SetBoundary and SetUp: the network of a
 * checkpoint. Options, thickness, fluid and the bond list (SetBonds) are
 * set first, as in the run that wrote it. */
PetscErrorCode PnNetworkSetUpFromCheckpoint(PnNetwork net, hid_t group);

/* HDF5 file with grains, pores, throats and pressures, plus an XDMF
 * sidecar (path with .xmf) for ParaView. */
PetscErrorCode PnNetworkWriteHDF5(PnNetwork net, const char *path);

#endif
