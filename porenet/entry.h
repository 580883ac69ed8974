/* Capillary entry-pressure laws for the gas/brine membrane: one file each,
 * registered in entry.c. A law gives the gas-brine pressure difference at
 * which gas enters a throat; PETSC_MAX_REAL means never (closed or
 * touching). Whether a throat is open at all (its bond) is decided before. */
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
  double (*entry_pressure)(const PnCapillaryParams *par, const PnThroatGeometry *t);
} PnEntryLaw;

PetscErrorCode PnEntryLawFind(const char *name, const PnEntryLaw **law);
const char    *PnEntryLawNames(void);
#endif
