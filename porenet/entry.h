/* Capillary entry-pressure laws for the gas/brine membrane: one file each,
 * registered in entry.c. A law gives the gas-brine pressure difference at
 * which gas enters a throat; PETSC_MAX_REAL means never. The bond gate
 * (an intact bond seals the throat) is applied before; the aperture the
 * meniscus must pass, and whether too narrow a gap is closed, is the law's:
 * it reads the same aperture parameters as the conductance models (w_min,
 * the virtual aperture factor beta). */
#ifndef PN_ENTRY_H
#define PN_ENTRY_H

#include "conductance.h" /* PnThroatGeometry */

typedef struct {
  double surface_tension; /* gamma (N/m) */
  double contact_angle;   /* theta through the brine (rad) */
} PnCapillaryParams;

typedef struct {
  const char *name;
  const char *description;
  double (*entry_pressure)(const PnCapillaryParams *cap, const PnConductanceParams *aperture, const PnThroatGeometry *t);
} PnEntryLaw;

/* 2 gamma cos(theta) / w for a slot of width w > 0; the no-barrier and
 * closed cases of the wetting angle handled once for every law. */
double PnSlotEntryPressure(const PnCapillaryParams *cap, double width);

PetscErrorCode PnEntryLawFind(const char *name, const PnEntryLaw **law);
const char    *PnEntryLawNames(void);
#endif
