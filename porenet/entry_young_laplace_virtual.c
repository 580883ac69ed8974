/* Young-Laplace through the throat the brine flows through: the slot
 * aperture max(w, a_res), a_res = beta r_harmonic, that the aperture
 * conductance uses. A 2D section seals every contact, but in the sediment
 * it stands for, the pore space between touching grains is connected out
 * of plane; a_res is that connection's size, so gas can enter between
 * touching, unbonded grains at p_e = 2 gamma cos(theta) / (beta r_harmonic),
 * which falls with grain size as capillary invasion needs. Without this a
 * 2D dense pack has no percolating capillary path (the open gaps are about
 * a third of the throats, below the bond-percolation threshold 0.65 of the
 * pores' three-connected graph), and gas could only advance by pushing
 * grains apart. */
#include "entry.h"

static double young_laplace_virtual(const PnCapillaryParams *cap, const PnConductanceParams *aperture, const PnThroatGeometry *t)
{
  const double a_res = aperture->residual_factor * t->r_harmonic;
  return PnSlotEntryPressure(cap, t->gap > a_res ? t->gap : a_res);
}

const PnEntryLaw PnEntryYoungLaplaceVirtual = {"young-laplace-virtual", "2 gamma cos(theta) / max(w, beta r_harmonic): touching grains open out of plane at the virtual aperture",
                                               young_laplace_virtual};
