// LIGGGHTS's C++ members behind the C interface of liggghts_bridge.h.
#include "liggghts_bridge.h"

#include <cstring>

#include "atom.h"
#include "fix_external.h"
#include "lammps.h"
#include "modify.h"
#include "neighbor.h"
#include "update.h"

using namespace LAMMPS_NS;

namespace {
struct Trampoline {
  LbStepFn fn;
  void    *ctx;
};
// One fix per LIGGGHTS instance is all the coupler uses; the table keeps
// the trampolines alive as long as the process.
Trampoline trampolines[8];
int        ntrampolines = 0;

void step_callback(void *ptr, bigint step, int, int *, double **, double **fext)
{
  Trampoline *t = static_cast<Trampoline *>(ptr);
  t->fn(t->ctx, (long)step, fext);
}
} // namespace

extern "C" int lb_set_callback(void *lmp, const char *fix_id, LbStepFn fn, void *ctx)
{
  LAMMPS *l = static_cast<LAMMPS *>(lmp);
  int     i = l->modify->find_fix(fix_id);
  if (i < 0) return 1;
  if (std::strcmp(l->modify->fix[i]->style, "external") != 0) return 2;
  if (ntrampolines == (int)(sizeof(trampolines) / sizeof(trampolines[0]))) return 3;
  Trampoline *t = &trampolines[ntrampolines++];
  t->fn         = fn;
  t->ctx        = ctx;
  static_cast<FixExternal *>(l->modify->fix[i])->set_callback(step_callback, t);
  return 0;
}

extern "C" void lb_get_atoms(void *lmp, LbAtoms *a)
{
  LAMMPS *l     = static_cast<LAMMPS *>(lmp);
  Atom   *atom  = l->atom;
  a->nlocal       = atom->nlocal;
  a->nghost       = atom->nghost;
  a->tag          = atom->tag;
  a->x            = atom->x;
  a->v            = atom->v;
  a->omega        = atom->omega;
  a->torque       = atom->torque;
  a->radius       = atom->radius;
  a->rmass        = atom->rmass;
  a->neighbor_ago = l->neighbor->ago;
  a->dt           = l->update->dt;
}

extern "C" int lb_atom_map(void *lmp, int tag)
{
  return static_cast<LAMMPS *>(lmp)->atom->map(tag);
}
