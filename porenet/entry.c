#include "entry.h"

extern const PnEntryLaw PnEntryYoungLaplace;

static const PnEntryLaw *const laws[] = {&PnEntryYoungLaplace};

const char *PnEntryLawNames(void)
{
  return "young-laplace";
}

PetscErrorCode PnEntryLawFind(const char *name, const PnEntryLaw **law)
{
  PetscFunctionBeginUser;
  for (size_t i = 0; i < sizeof(laws) / sizeof(laws[0]); i++) {
    PetscBool match;
    PetscCall(PetscStrcmp(name, laws[i]->name, &match));
    if (match) {
      *law = laws[i];
      PetscFunctionReturn(0);
    }
  }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "unknown entry-pressure law '%s' (known: %s)", name, PnEntryLawNames());
}
