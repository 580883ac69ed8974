/* Hold: the prepared sample kept at its confining stresses with the flow
 * on (drained at the top, other sides closed) and nothing else happening.
 * It is what the benchmarks time: a coupling step with no physics of its
 * own (cases/dempore_bench). */
#include "coupler_impl.h"

static PetscErrorCode start(DpCoupler dp, void *ctx)
{
  PetscFunctionBeginUser;
  (void)ctx;
  for (int w = 0; w < PN_NSIDES; w++) {
    dp->walls.control[w]  = w == PN_SIDE_YMAX ? DP_WALL_STRESS : DP_WALL_FIXED;
    dp->walls.velocity[w] = 0;
    dp->bc_type[w]        = w == PN_SIDE_YMAX ? PN_BC_PRESSURE : PN_BC_NOFLOW;
  }
  dp->bc_pressure[PN_SIDE_YMAX] = 0;
  dp->scene_step0               = dp->step;
  PetscCall(DpCouplerFlowStart(dp, 0));
  PetscFunctionReturn(0);
}

const DpScene DpSceneHold = {"hold", "the confined sample held, flow on, nothing else (benchmarks)", 0, NULL, start, NULL, NULL, NULL};
