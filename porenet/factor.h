/* A Cholesky factor of the network matrix that follows the matrix where it
 * moved far from it, by low-rank updates instead of a new factorisation
 * (CHOLMOD's update/downdate). Used as CG's preconditioner with
 * -porenet_factor_updates. */
#ifndef PORENET_FACTOR_H
#define PORENET_FACTOR_H
#include <petscmat.h>

typedef struct _p_PnFactor *PnFactor;

PetscErrorCode PnFactorCreate(PnFactor *f);
PetscErrorCode PnFactorDestroy(PnFactor *f);
/* Factorises A, an SPD matrix with non-positive off-diagonals and
 * non-negative row sums (the network's), which was assembled divided by
 * scale. */
PetscErrorCode PnFactorBuild(PnFactor f, Mat A, double scale);
/* Brings every coupling and every row sum of the factored matrix that
 * differs from A's by more than tol (relative) to A's value; returns how
 * many it changed, or -1 if the factor was lost (a downdate that round-off
 * made indefinite): build it again. A's pores must be the factor's. */
PetscErrorCode PnFactorFollow(PnFactor f, Mat A, double scale, double tol, PetscInt *nchanged);
/* y = M^-1 x for the current A (assembled divided by scale). */
PetscErrorCode PnFactorSolve(PnFactor f, double scale, Vec x, Vec y);
/* The next build orders the matrix afresh (the pores were renumbered). */
PetscErrorCode PnFactorForgetOrdering(PnFactor f);
#endif
