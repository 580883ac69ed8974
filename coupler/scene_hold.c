/* Hold: the prepared sample kept at its confining stresses with the flow
 * on (drained at the top, other sides closed) and nothing else happening.
 * It is what the benchmarks time: a coupling step with no physics of its
 * own (cases/dempore_bench). */
#include "scene_util.h"

static PetscErrorCode start(DpCoupler dp, void *ctx)
{
  PetscFunctionBeginUser;
  (void)ctx;
  DpSetCell(dp, DpOedometer, PN_SIDE_YMAX);
  dp->scene_step0 = dp->step;
  PetscCall(DpCouplerFlowStart(dp, 0));
  PetscFunctionReturn(0);
}

/* Nothing of its own to keep. */
static PetscErrorCode keep_nothing(DpCoupler dp, void *ctx, hid_t g)
{
  (void)dp, (void)ctx, (void)g;
  return 0;
}

const DpScene DpSceneHold = {"hold", "the confined sample held, flow on, nothing else (benchmarks)", 0, NULL, start, NULL, NULL, NULL, keep_nothing, keep_nothing};
