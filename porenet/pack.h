/* Disk packs: the one text format every executable here reads.
 *
 * Format (SI units): one disk per line, "x y r"; blank lines and lines whose
 * first non-blank character is '#' are ignored; an optional line
 * "box xmin xmax ymin ymax" gives the domain, otherwise it is the bounding
 * box of the disks (centres +- radii). Radii must be finite and positive,
 * coordinates finite. Every error names the file and line. */
#ifndef PN_PACK_H
#define PN_PACK_H

#include <stdint.h>

#include <petscsys.h>

typedef struct {
  double x, y, r;
} PnDisk;

typedef struct {
  PetscInt  n;       /* number of disks */
  PnDisk   *disk;    /* n disks, PetscMalloc'd */
  PetscBool has_box; /* box given in the file (or set by the caller) */
  double    box[4];  /* xmin, xmax, ymin, ymax */
} PnPack;

PetscErrorCode PnPackRead(const char *path, PnPack *pack);
PetscErrorCode PnPackWrite(const char *path, const PnPack *pack, const char *comment);
PetscErrorCode PnPackFree(PnPack *pack);
/* The box of the pack: the given one, else the disks' bounding box. */
PetscErrorCode PnPackGetBox(const PnPack *pack, double box[4]);

/* Generators (lattices are filled row by row from the origin). */
PetscErrorCode PnPackTriangular(double radius, double gap, PetscInt rows, PetscInt cols, PnPack *pack);
PetscErrorCode PnPackSquare(double radius, double gap, PetscInt rows, PetscInt cols, PnPack *pack);
/* Dense random polydisperse pack: n disks with radii uniform in
 * [rmin, rmax], in a square box sized for packing fraction phi, relaxed
 * until no pair overlaps by more than relax_tol * rmin, then expanded
 * affinely (radii kept) so that no pair overlaps at all; the final packing
 * fraction is phi (1 - relax_tol / 2)^2 or more. */
PetscErrorCode PnPackRandom(PetscInt n, double rmin, double rmax, double phi, unsigned long seed,
                            double relax_tol, PnPack *pack);
/* The same in a box of height / width = aspect. */
PetscErrorCode PnPackRandomRect(PetscInt n, double rmin, double rmax, double phi, double aspect,
                                unsigned long seed, double relax_tol, PnPack *pack);

/* Z-order (Morton) key of a point in a box: sorting by it keeps neighbours
 * close in memory, which the pore network's loops and solvers rely on. */
uint64_t       PnMortonKey(double x, double y, const double box[4]);
/* Reorder the disks along the Z-order curve. */
PetscErrorCode PnPackSortSpatially(PnPack *pack);

#endif
