/* 2D Young-Laplace: a meniscus spanning a slot of width w (the surface
 * gap of the two grains, out of plane straight) passes when its radius
 * reaches w / (2 cos theta): p_e = 2 gamma cos(theta) / w. This is the same
 * limiting arc of curvature 2 / g that pqs verifies between two disks (a
 * circle of radius g / 2 on the throat line, contact angle 0). Touching or
 * overlapping grains (w <= 0) never let gas through. */
#include <math.h>

#include "entry.h"

static double young_laplace(const PnCapillaryParams *par, const PnThroatGeometry *t)
{
  const double c = cos(par->contact_angle);
  if (t->gap <= 0 || c <= 0) return c <= 0 && t->gap > 0 ? 0 : PETSC_MAX_REAL; /* non-wetting brine: no barrier */
  return 2 * par->surface_tension * c / t->gap;
}

const PnEntryLaw PnEntryYoungLaplace = {"young-laplace", "2 gamma cos(theta) / w, the 2D meniscus in a slot of the throat's gap", young_laplace};
