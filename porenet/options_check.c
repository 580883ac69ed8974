#include <string.h>

#include "options_check.h"

PetscErrorCode PnCheckUnusedOptions(PetscBool final)
{
  static const char *const late[] = {"ksp_", "pc_", "mat_", "vec_", "log", "info", "malloc", "options_"};
  PetscInt                 N;
  char                   **names, **values, msg[1024] = "";

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(NULL, &N, &names, &values));
  for (PetscInt i = 0; i < N; i++) {
    PetscBool skip = PETSC_FALSE;
    for (size_t k = 0; !final && k < sizeof(late) / sizeof(late[0]); k++)
      if (!strncmp(names[i], late[k], strlen(late[k]))) skip = PETSC_TRUE;
    if (skip) continue;
    PetscCall(PetscStrlcat(msg, " -", sizeof(msg)));
    PetscCall(PetscStrlcat(msg, names[i], sizeof(msg)));
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &N, &names, &values));
  PetscCheck(!msg[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "unknown option(s):%s (see -help)", msg);
  PetscFunctionReturn(0);
}
