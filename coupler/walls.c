#include <math.h>

#include "walls.h"

static const int wall_axis[PN_NSIDES]    = {0, 0, 1, 1};
static const double wall_normal[PN_NSIDES] = {1, -1, 1, -1}; /* into the cell */

/* Length of a wall: the span between the two walls across it. */
static double wall_length(const DpWalls *w, int s)
{
  return wall_axis[s] == 0 ? w->pos[PN_SIDE_YMAX] - w->pos[PN_SIDE_YMIN] : w->pos[PN_SIDE_XMAX] - w->pos[PN_SIDE_XMIN];
}

PetscErrorCode DpWallsStep(DpWalls *w, MPI_Comm comm, double dt, int nlocal, double **x, const double *radius, double **fext)
{
  double local[2 * PN_NSIDES] = {0}, total[2 * PN_NSIDES];

  PetscFunctionBeginUser;
  for (int i = 0; i < nlocal; i++)
    for (int s = 0; s < PN_NSIDES; s++) {
      const int    d       = wall_axis[s];
      const double overlap = radius[i] - wall_normal[s] * (x[i][d] - w->pos[s]);
      if (overlap <= 0) continue;
      fext[i][d] += wall_normal[s] * w->stiffness * overlap;
      local[s] += w->stiffness * overlap;
      local[PN_NSIDES + s] += 1;
    }
  PetscCallMPI(MPI_Allreduce(local, total, 2 * PN_NSIDES, MPI_DOUBLE, MPI_SUM, comm));
  for (int s = 0; s < PN_NSIDES; s++) {
    w->force[s]    = total[s];
    w->contacts[s] = (int)total[PN_NSIDES + s];
  }
  for (int s = 0; s < PN_NSIDES; s++) {
    double push, accel;
    if (w->control[s] != DP_WALL_STRESS || dt == 0) continue;
    push  = w->target[s] * wall_length(w, s) * w->thickness - w->force[s];
    push -= w->damping * fabs(push) * (w->velocity[s] > 0 ? 1 : w->velocity[s] < 0 ? -1 : 0);
    accel = push / w->mass[s];
    w->velocity[s] += accel * dt;
    w->pos[s] += wall_normal[s] * w->velocity[s] * dt;
  }
  PetscFunctionReturn(0);
}

double DpWallsStress(const DpWalls *w, PnSide side)
{
  return w->force[side] / (wall_length(w, side) * w->thickness);
}

double DpWallsLength(const DpWalls *w, PnSide side)
{
  return wall_length(w, side);
}

double DpWallsStressError(const DpWalls *w)
{
  double worst = 0;
  for (int s = 0; s < PN_NSIDES; s++)
    if (w->control[s] == DP_WALL_STRESS) worst = PetscMax(worst, fabs(DpWallsStress(w, (PnSide)s) - w->target[s]) / w->target[s]);
  return worst;
}
