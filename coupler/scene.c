/* The scene table: a new scene is one file and one line here. */
#include <string.h>

#include "coupler_impl.h"

extern const DpScene DpSceneUniaxialFlow; /* scene_uniaxial_flow.c */
extern const DpScene DpSceneTerzaghi;     /* scene_terzaghi.c */
extern const DpScene DpSceneHold;         /* scene_hold.c */

static const DpScene *const scenes[] = {&DpSceneUniaxialFlow, &DpSceneTerzaghi, &DpSceneHold};

PetscErrorCode DpSceneFind(const char *name, const DpScene **scene)
{
  PetscFunctionBeginUser;
  for (size_t i = 0; i < sizeof(scenes) / sizeof(scenes[0]); i++)
    if (!strcmp(scenes[i]->name, name)) {
      *scene = scenes[i];
      PetscFunctionReturn(0);
    }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_UNKNOWN_TYPE, "unknown scene '%s' (-dempore_scene; known: %s)", name, DpSceneNames());
}

const char *DpSceneNames(void)
{
  static char names[512];
  names[0] = 0;
  for (size_t i = 0; i < sizeof(scenes) / sizeof(scenes[0]); i++) {
    if (i) strncat(names, ", ", sizeof(names) - strlen(names) - 1);
    strncat(names, scenes[i]->name, sizeof(names) - strlen(names) - 1);
  }
  return names;
}
