/* 2D Young-Laplace: a meniscus spanning a slot of width w (the surface
 * gap of the two grains, out of plane straight) passes when its radius
 * reaches w / (2 cos theta): p_e = 2 gamma cos(theta) / w. This is the same
 * limiting arc of curvature 2 / g that pqs verifies between two disks (a
 * circle of radius g / 2 on the throat line, contact angle 0). A gap below
 * w_min, touching or overlapping grains (w <= 0) never let gas through:
 * the 2D section is taken literally. */
#include "entry.h"

static double young_laplace(const PnCapillaryParams *cap, const PnConductanceParams *aperture, const PnThroatGeometry *t)
{
  return t->gap < aperture->min_gap ? PETSC_MAX_REAL : PnSlotEntryPressure(cap, t->gap);
}

const PnEntryLaw PnEntryYoungLaplace = {"young-laplace", "2 gamma cos(theta) / w, the 2D meniscus in a slot of the throat's gap; touching grains closed", young_laplace};
