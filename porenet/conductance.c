#include "conductance.h"
#include "registry.h"

extern const PnConductanceModel PnConductanceAperture;
extern const PnConductanceModel PnConductanceBondGated;

static const PnConductanceModel *const models[] = {&PnConductanceAperture, &PnConductanceBondGated};

double PnSlotConductance(const PnConductanceParams *par, double aperture, double length)
{
  return par->thickness * aperture * aperture * aperture / (12 * par->viscosity * length);
}

const char *PnConductanceModelNames(void)
{
  static char names[256];
  PnRegistryNames((const void *const *)models, sizeof(models) / sizeof(models[0]), names, sizeof(names));
  return names;
}

PetscErrorCode PnConductanceModelFind(const char *name, const PnConductanceModel **model)
{
  return PnRegistryFind((const void *const *)models, sizeof(models) / sizeof(models[0]), "conductance model", name, (const void **)model);
}
