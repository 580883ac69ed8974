/* The C view of a running LIGGGHTS instance that the coupler needs beyond
 * LIGGGHTS's own C library interface (library.h): setting the callback of a
 * `fix external pf/callback` and reading the per-atom arrays, owned and
 * ghost, at the moment of the callback. These are C++ members, so this is
 * the project's only C++ (liggghts_bridge.cpp). */
#ifndef LIGGGHTS_BRIDGE_H
#define LIGGGHTS_BRIDGE_H
#ifdef __cplusplus
extern "C" {
#endif

/* Called by the fix every DEM step after the pair forces, before the final
 * integration; fext[i] is added to the force of owned atom i. */
typedef void (*LbStepFn)(void *ctx, long step, double **fext);

/* 0 on success, 1 if no fix with that id exists, 2 if it is not `external`. */
int lb_set_callback(void *lmp, const char *fix_id, LbStepFn fn, void *ctx);

typedef struct {
  int           nlocal, nghost; /* owned atoms first, then ghosts */
  const int    *tag;            /* atom ids (1-based) */
  double      **x, **v, **omega, **torque;
  const double *radius, *rmass;
  int           neighbor_ago; /* steps since the last reneighbouring (0: now) */
  double        dt;           /* DEM time step (s) */
} LbAtoms;

void lb_get_atoms(void *lmp, LbAtoms *atoms);
/* Local index (owned or ghost) of the atom with this id, -1 if absent. */
int lb_atom_map(void *lmp, int tag);

#ifdef __cplusplus
}
#endif
#endif
