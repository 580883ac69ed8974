/* The scene table: a new scene is one file and one line here. */
#include "coupler_impl.h"
#include "registry.h"

extern const DpScene DpSceneUniaxialFlow; /* scene_uniaxial_flow.c */
extern const DpScene DpSceneTerzaghi;     /* scene_terzaghi.c */
extern const DpScene DpSceneHold;         /* scene_hold.c */
extern const DpScene DpSceneGasInjection; /* scene_gas_injection.c */

static const DpScene *const scenes[] = {&DpSceneUniaxialFlow, &DpSceneTerzaghi, &DpSceneHold, &DpSceneGasInjection};

PetscErrorCode DpSceneFind(const char *name, const DpScene **scene)
{
  return PnRegistryFind((const void *const *)scenes, sizeof(scenes) / sizeof(scenes[0]), "scene", name, (const void **)scene);
}

PetscErrorCode DpSceneHelpAll(DpCoupler dp)
{
  PetscFunctionBeginUser;
  for (size_t i = 0; i < sizeof(scenes) / sizeof(scenes[0]); i++) {
    void *ctx;
    if (scenes[i] == dp->scene || !scenes[i]->set_from_options) continue;
    PetscCall(PetscCalloc(scenes[i]->ctx_size ? scenes[i]->ctx_size : 1, &ctx));
    PetscCall(scenes[i]->set_from_options(dp, ctx));
    PetscCall(PetscFree(ctx));
  }
  PetscFunctionReturn(0);
}
