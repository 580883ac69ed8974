/* Linear elastic, brittle bond (PFC's parallel bond in 2D):
 *   F_n = kn A (L - L0)               (tension positive)
 *   F_s += ks A v_t dt                v_t: relative tangential velocity of the
 *                                     two contact points, spins included
 *   M   += kn I (w_b - w_a) dt        relative rotation
 * breaking when the largest tensile stress of the cross-section,
 * F_n / A + |M| R / I, reaches sigma_t, or |F_s| / A reaches tau (each
 * times the bond's own strength factor). The
 * incremental forms need no grain orientation, which LIGGGHTS does not
 * keep for spheres. */
#include <math.h>

#include "bond.h"

static void linear_brittle(const DpBondParams *par, DpBond *bond, const DpBondKinematics *k, double dt, DpBondLoad *load)
{
  double ex = k->xb[0] - k->xa[0], ey = k->xb[1] - k->xa[1], L = sqrt(ex * ex + ey * ey), nx, ny, tx, ty, vt, fn;

  load->f[0] = load->f[1] = load->torque_a = load->torque_b = 0;
  if (bond->broken || L == 0) return;
  nx = ex / L;
  ny = ey / L;
  tx = -ny;
  ty = nx;
  /* Contact points at r_a n from a and -r_b n from b; omega x (r n) = r omega t. */
  vt = (k->vb[0] - k->va[0]) * tx + (k->vb[1] - k->va[1]) * ty - k->rb * k->wb - k->ra * k->wa;
  bond->fs += par->ks * bond->area * vt * dt;
  bond->moment += par->kn * bond->inertia * (k->wb - k->wa) * dt;
  fn = par->kn * bond->area * (L - bond->L0);
  if (fn / bond->area + fabs(bond->moment) * bond->radius / bond->inertia >= par->sigma_t * bond->strength || fabs(bond->fs) >= par->tau * bond->strength * bond->area) {
    bond->broke_mode = fabs(bond->fs) >= par->tau * bond->strength * bond->area ? 2 : 1;
    bond->broken     = 1;
    bond->fs = bond->moment = 0;
    return;
  }
  load->f[0]     = fn * nx + bond->fs * tx;
  load->f[1]     = fn * ny + bond->fs * ty;
  load->torque_a = k->ra * bond->fs + bond->moment;
  load->torque_b = k->rb * bond->fs - bond->moment;
}

const DpBondLaw DpBondLawLinearBrittle = {"linear-brittle", "linear normal and shear springs, breaks at its tensile or shear strength", linear_brittle};
