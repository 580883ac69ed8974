/* Snapshots as in the seed's Figures 7, 8 and 10: grains black, NW phase
 * red, wetting phase white, moved grains' present outlines blue. */
#include "pqs.h"

#include <errno.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <string.h>

PetscErrorCode PqsWritePNG(PqsSolver s, const char *path)
{
  const PqsGrid *g;
  const double  *phi, *psi;
  const PnDisk  *disk, *disk0;
  PetscInt       n, scale, w, h;
  unsigned char *img;
  FILE          *f;
  png_structp    png;
  png_infop      info;

  PetscFunctionBeginUser;
  PetscCall(PqsSolverGetGrid(s, &g));
  PetscCall(PqsSolverGetFields(s, &phi, &psi));
  PetscCall(PqsSolverGetDisks(s, &n, &disk, &disk0));
  /* small grids are enlarged so that a figure stays legible */
  scale = PetscMax(1, 600 / PetscMax(g->nx, g->ny));
  w     = g->nx * scale;
  h     = g->ny * scale;
  PetscCall(PetscMalloc1(3 * w * h, &img));
  for (PetscInt py = 0; py < h; py++)
    for (PetscInt px = 0; px < w; px++) {
      const PetscInt k   = PqsIdx(g, px / scale, (h - 1 - py) / scale);
      unsigned char *rgb = img + 3 * (py * w + px);
      if (psi[k] >= 0) rgb[0] = rgb[1] = rgb[2] = 0;
      else if (phi[k] < 0) rgb[0] = 220, rgb[1] = 30, rgb[2] = 30;
      else rgb[0] = rgb[1] = rgb[2] = 255;
    }
  for (PetscInt d = 0; d < n; d++) {
    const double ps = g->dx / scale, half = 1.0 * ps;
    if (disk[d].x == disk0[d].x && disk[d].y == disk0[d].y) continue;
    for (PetscInt py = 0; py < h; py++)
      for (PetscInt px = 0; px < w; px++) {
        const double x = g->x0 + (px + 0.5) * ps, y = g->y0 + (h - py - 0.5) * ps;
        const double e = sqrt((x - disk[d].x) * (x - disk[d].x) + (y - disk[d].y) * (y - disk[d].y)) - disk[d].r;
        if (fabs(e) <= half) {
          unsigned char *rgb = img + 3 * (py * w + px);
          rgb[0] = 40, rgb[1] = 80, rgb[2] = 255;
        }
      }
  }
  f = fopen(path, "wb");
  if (!f) {
    PetscCall(PetscFree(img));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot write snapshot: %s", path, strerror(errno));
  }
  png  = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
  info = png ? png_create_info_struct(png) : NULL;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    fclose(f);
    PetscCall(PetscFree(img));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "%s: libpng failed to write the snapshot", path);
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (PetscInt py = 0; py < h; py++) png_write_row(png, img + 3 * py * w);
  png_write_end(png, NULL);
  png_destroy_write_struct(&png, &info);
  PetscCall(PetscFree(img));
  PetscCheck(fclose(f) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "%s: write failed", path);
  PetscFunctionReturn(0);
}
