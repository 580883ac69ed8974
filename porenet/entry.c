#include "entry.h"
#include "registry.h"

extern const PnEntryLaw PnEntryYoungLaplace;

static const PnEntryLaw *const laws[] = {&PnEntryYoungLaplace};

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
