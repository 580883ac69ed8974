/* The four walls of the sample cell, as the coupler's boundary law.
 *
 * Frictionless linear walls (force k_w * overlap on a grain that crosses
 * one), each fixed or stress-controlled. A stress-controlled wall is a
 * piston of mass M_w (a row of mean grains) pushed by the target stress and
 * by the grains, locally damped like the grains: it follows the sample at
 * the sample's own elastic speed. (A kinematic servo, v = G (F - F_target)
 * with PFC's gain G ~ 1 / (k_w N_c dt), was measured here to take 3e4 DEM
 * steps to settle a 5 % load step on 200 soft grains, because the sample is
 * far softer than its wall contacts.) The walls are the coupler's rather
 * than LIGGGHTS primitive walls because those cannot be stress-controlled
 * (only mesh walls can, through STL files), and because the pore network
 * needs the walls' positions as its box every coupling interval.
 * Stress = force / (wall length between the other two walls * h). */
#ifndef DP_WALLS_H
#define DP_WALLS_H
#include <mpi.h>
#include <petscsys.h>

#include "porenet.h" /* PnSide: the wall order is the box side order */

typedef enum { DP_WALL_FIXED, DP_WALL_STRESS } DpWallControl;

typedef struct {
  double        pos[PN_NSIDES];     /* xmin, xmax, ymin, ymax (m) */
  DpWallControl control[PN_NSIDES];
  double        target[PN_NSIDES];  /* stress control: compressive normal stress (Pa) */
  double        velocity[PN_NSIDES]; /* inward (m/s) */
  double        mass[PN_NSIDES];    /* M_w (kg) */
  double        stiffness;          /* k_w (N/m) */
  double        damping;            /* local damping of the pistons, as the grains' */
  double        thickness;          /* h (m) */
  double        force[PN_NSIDES];   /* compressive force of the grains on each wall, last step (N) */
  int           contacts[PN_NSIDES];
} DpWalls;

/* Add the wall forces on the nlocal owned grains to fext and advance the
 * stress-controlled walls over dt by the total (all ranks) wall force.
 * dt = 0 re-evaluates without moving. Collective on comm. */
PetscErrorCode DpWallsStep(DpWalls *w, MPI_Comm comm, double dt, int nlocal, double **x, const double *radius, double **fext);
/* Normal stress on one wall (Pa), compressive positive. */
double DpWallsStress(const DpWalls *w, PnSide side);
/* Largest |stress - target| / target over the stress-controlled walls. */
double DpWallsStressError(const DpWalls *w);
/* Wall length: the span between the two walls across it (m). */
double DpWallsLength(const DpWalls *w, PnSide side);
#endif
