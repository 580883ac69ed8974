/* Cemented bonds between grains, computed by the coupler every DEM step.
 *
 * Why coupler-side and not LIGGGHTS bonds: LIGGGHTS-PUBLIC 3.8 has only
 * `bond_style harmonic`, a central spring with one rest length per bond
 * type (a pack needs one type per bond), no shear, no breaking, and its
 * bonded pairs still touch as granular contacts. A law evaluated in the
 * `fix external` callback every step has per-bond rest lengths, shear,
 * tensile and shear strengths, breaks on the step the strength is reached
 * whatever the coupling interval, and is one file per law behind the table
 * below (tests/coupler/test_bond.c measures the breaking loads).
 *
 * A bond acts in parallel with the granular contact of its two grains (as a
 * parallel bond in PFC): it carries tension, compression, shear and a
 * bending moment (without which a bonded pair rolls freely on itself and
 * the pack creeps); its cross-section is a beam of width 2 R, R = lambda
 * min(r_a, r_b), and depth h: A = 2 R h, I = h (2 R)^3 / 12. Broken bonds
 * never heal. */
#ifndef DP_BOND_H
#define DP_BOND_H
#include <mpi.h>
#include <petscsys.h>

typedef struct {
  double kn, ks;        /* normal and shear stiffness per area (Pa/m) */
  double sigma_t, tau;  /* tensile and shear strength (Pa) */
} DpBondParams;

typedef struct {
  int    a, b;   /* grain ids - 1 (the porenet disk indices) */
  double L0;     /* centre distance at creation (m) */
  double area;   /* cross-section A (m^2) */
  double inertia; /* second moment of the cross-section I (m^4) */
  double radius;  /* half width R of the cross-section (m) */
  double fs;     /* shear force carried, along t = z x n, n from a to b (N) */
  double moment; /* bending moment carried, resisting b's rotation relative to a (N m) */
  double strength; /* its strengths over the mean ones, sigma_t and tau (1: all bonds alike) */
  int    broken;     /* never reset once set */
  int    broke_mode; /* 1 tension, 2 shear */
} DpBond;

/* Relative kinematics of the two grains of a bond at one step. */
typedef struct {
  double xa[2], xb[2], va[2], vb[2];
  double wa, wb; /* angular velocities about z */
  double ra, rb;
} DpBondKinematics;

/* Force on grain a (grain b gets minus it) and the torques on both. */
typedef struct {
  double f[2], torque_a, torque_b;
} DpBondLoad;

/* A bond law: advance the bond over dt (history update), return its load
 * and set broken/broke_mode when a strength is exceeded (then the load is
 * zero). When dt is 0 the state is not advanced (a re-evaluation). */
typedef void (*DpBondLawFn)(const DpBondParams *par, DpBond *bond, const DpBondKinematics *k, double dt, DpBondLoad *load);

typedef struct {
  const char *name, *description;
  DpBondLawFn step;
} DpBondLaw;

PetscErrorCode DpBondLawFind(const char *name, const DpBondLaw **law);

extern const DpBondLaw DpBondLawLinearBrittle; /* bond_linear_brittle.c */

/* Bond state packed for the MPI synchronisation (3 doubles per bond). */
void DpBondPack(const DpBond *b, double *buf);
void DpBondUnpack(const double *buf, DpBond *b);

/* Bonds between pairs of disks whose surface gap is at most gap_tol (m),
 * each pair kept with probability fraction (a hash of the pair, the same on
 * every rank and run), with rest length the present centre distance and
 * cross-section 2 lambda min(r) h; ncontact counts every such pair, bonded
 * or not. weibull_m > 0 draws each bond's strength factor from a Weibull
 * distribution of that modulus and mean 1 (another hash of the pair), as
 * cemented contacts vary; 0 makes every factor 1. O(n) with a cell list. */
PetscErrorCode DpBondsAtContacts(PetscInt n, const double *xy, const double *r, double gap_tol, double fraction, double lambda, double h, double weibull_m,
                                 PetscInt *ncontact, PetscInt *nbond, DpBond **bonds);

#endif
