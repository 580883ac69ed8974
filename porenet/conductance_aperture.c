/* aperture: every throat is a slot of its surface gap, but never narrower
 * than a_res = beta r_harmonic. In a 2D monolayer touching disks would seal
 * the pack completely; a_res stands for the out-of-plane connectivity that
 * a real 3D pack keeps between touching grains. */
#include "conductance.h"

static double aperture_conductance(const PnConductanceParams *par, const PnThroatGeometry *t)
{
  const double a_res = par->residual_factor * t->r_harmonic;
  return PnSlotConductance(par, t->gap > a_res ? t->gap : a_res, t->length);
}

const PnConductanceModel PnConductanceAperture = {"aperture", "slot of the gap, at least beta * r_harmonic wide", aperture_conductance};
