#include "conductance.h"

extern const PnConductanceModel PnConductanceAperture;
extern const PnConductanceModel PnConductanceBondGated;

static const PnConductanceModel *const models[] = {&PnConductanceAperture, &PnConductanceBondGated};

double PnSlotConductance(const PnConductanceParams *par, double aperture, double length)
{
  return par->thickness * aperture * aperture * aperture / (12 * par->viscosity * length);
}

const char *PnConductanceModelNames(void)
{
  return "aperture, bond-gated";
}

PetscErrorCode PnConductanceModelFind(const char *name, const PnConductanceModel **model)
{
  PetscFunctionBeginUser;
  for (size_t i = 0; i < sizeof(models) / sizeof(models[0]); i++) {
    PetscBool match;
    PetscCall(PetscStrcmp(name, models[i]->name, &match));
    if (match) {
      *model = models[i];
      PetscFunctionReturn(0);
    }
  }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "unknown conductance model '%s' (known: %s)", name, PnConductanceModelNames());
}
