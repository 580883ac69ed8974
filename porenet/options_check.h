/* Every executable here is configured by PETSc options only, so a typo in
 * an option name would silently leave a default in place; this refuses it. */
#ifndef PN_OPTIONS_CHECK_H
#define PN_OPTIONS_CHECK_H
#include <petscsys.h>

/* Error naming every option that nothing read. Before the work starts
 * (final = false) PETSc's solver and viewer options are skipped, since some
 * of them (-ksp_view, -ksp_converged_reason, ...) are only read during the
 * first solve; call it once more with final = true at the end. */
PetscErrorCode PnCheckUnusedOptions(PetscBool final);
#endif
