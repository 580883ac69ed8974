#include <math.h>

#include "entry.h"
#include "registry.h"

extern const PnEntryLaw PnEntryYoungLaplace, PnEntryYoungLaplaceVirtual;

static const PnEntryLaw *const laws[] = {&PnEntryYoungLaplace, &PnEntryYoungLaplaceVirtual};

double PnSlotEntryPressure(const PnCapillaryParams *cap, double width)
{
  const double c = cos(cap->contact_angle);
  if (width <= 0) return PETSC_MAX_REAL;
  if (c <= 0) return 0; /* non-wetting brine: no barrier */
  return 2 * cap->surface_tension * c / width;
}

const char *PnEntryLawNames(void)
{
  static char names[256];
  PnRegistryNames((const void *const *)laws, sizeof(laws) / sizeof(laws[0]), names, sizeof(names));
  return names;
}

PetscErrorCode PnEntryLawFind(const char *name, const PnEntryLaw **law)
{
  return PnRegistryFind((const void *const *)laws, sizeof(laws) / sizeof(laws[0]), "entry-pressure law", name, (const void **)law);
}
