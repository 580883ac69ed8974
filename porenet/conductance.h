/* Throat conductance models: one file each, registered in conductance.c.
 * A model maps one throat's geometry to its hydraulic conductance
 * (m^3 / (Pa s)); 0 means the throat is closed and is left out of the flow
 * problem exactly. */
#ifndef PN_CONDUCTANCE_H
#define PN_CONDUCTANCE_H

#include <petscsys.h>

typedef struct {
  double gap;         /* surface gap w = |xa - xb| - ra - rb (m), < 0: overlap */
  double length;      /* distance between the two pore nodes (m) */
  double r_harmonic;  /* 2 ra rb / (ra + rb) (m) */
  PetscBool bonded;   /* the two grains share a bond */
  PetscBool intact;   /* ... and it is intact */
} PnThroatGeometry;

typedef struct {
  double thickness;        /* out-of-plane depth h (m) */
  double viscosity;        /* mu (Pa s) */
  double residual_factor;  /* aperture: virtual aperture a_res = beta r_harmonic */
  double min_gap;          /* bond-gated: smallest open gap w_min (m) */
} PnConductanceParams;

typedef struct {
  const char *name;
  const char *description;
  double (*conductance)(const PnConductanceParams *par, const PnThroatGeometry *t);
} PnConductanceModel;

/* Plane Poiseuille slot of width a, depth h, length L: h a^3 / (12 mu L). */
double PnSlotConductance(const PnConductanceParams *par, double aperture, double length);

PetscErrorCode PnConductanceModelFind(const char *name, const PnConductanceModel **model);
/* Comma-separated names, for help and errors. */
const char    *PnConductanceModelNames(void);

#endif
