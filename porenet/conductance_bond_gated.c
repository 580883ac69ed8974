/* bond-gated (the seed's two-fluid formulation): fluid passes only where the
 * bond between the two grains is broken (or was never there) and the gap has
 * opened to at least w_min; the open throat is a slot of its gap. */
#include "conductance.h"

static double bond_gated_conductance(const PnConductanceParams *par, const PnThroatGeometry *t)
{
  if (t->bonded && t->intact) return 0;
  if (t->gap < par->min_gap || t->gap <= 0) return 0;
  return PnSlotConductance(par, t->gap, t->length);
}

const PnConductanceModel PnConductanceBondGated = {"bond-gated", "open only if the bond is broken and the gap >= w_min", bond_gated_conductance};
