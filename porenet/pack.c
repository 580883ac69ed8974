
#define _GNU_SOURCE
#include "pack.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#define PN_PACK_LINE_MAX 4096

static int next_token(char **s, double *value)
{
  char *end;
  while (**s == ' ' || **s == '\t' || **s == '\r') (*s)++;
  if (**s == '\0' || **s == '\n') return 0;
  errno = 0;
  *value = strtod(*s, &end);
  if (end == *s || errno == ERANGE) return -1;
  if (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n') return -1;
  *s = end;
  return 1;
}

/* Reads up to max numbers; returns how many, or -1 on a malformed token. */
static int parse_numbers(char *s, double *v, int max, int *extra)
{
  int    n = 0, rc;
  double dummy;
  *extra = 0;
  while ((rc = next_token(&s, n < max ? &v[n] : &dummy)) == 1) {
    if (n < max) n++;
    else *extra = 1;
  }
  return rc < 0 ? -1 : n;
}

static PetscErrorCode read_pack(const char *path, PnPack *pack)
{
  FILE    *f;
  char    *line = NULL;
  size_t   linecap = 0;
  ssize_t  len;
  PetscInt cap = 1024, lineno = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscMemzero(pack, sizeof(*pack)));
  f = fopen(path, "r");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open pack file: %s", path, strerror(errno));
  PetscCall(PetscMalloc1(cap, &pack->disk));
  while ((len = getline(&line, &linecap, f)) >= 0) {
    char  *s = line;
    double v[4];
    int    n, extra;
    lineno++;
    if (len > PN_PACK_LINE_MAX || memchr(line, '\0', (size_t)len)) {
      fclose(f);
      free(line);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s:%" PetscInt_FMT ": not a text line (binary data or over %d characters)", path,
              lineno, PN_PACK_LINE_MAX);
    }
    while (*s == ' ' || *s == '\t' || *s == '\r') s++;
    if (*s == '\0' || *s == '\n' || *s == '#') continue;
    if (!strncmp(s, "box", 3) && (s[3] == ' ' || s[3] == '\t')) {
      n = parse_numbers(s + 3, v, 4, &extra);
      if (n != 4 || extra || !isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]) || !isfinite(v[3]) || !(v[1] > v[0]) || !(v[3] > v[2])) {
        fclose(f);
        SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
                "%s:%" PetscInt_FMT ": expected 'box xmin xmax ymin ymax' with finite numbers, xmin < xmax and ymin < ymax", path, lineno);
      }
      if (pack->has_box) {
        fclose(f);
        SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s:%" PetscInt_FMT ": second 'box' line", path, lineno);
      }
      pack->has_box = PETSC_TRUE;
      PetscCall(PetscArraycpy(pack->box, v, 4));
      continue;
    }
    n = parse_numbers(s, v, 3, &extra);
    if (n != 3 || extra) {
      fclose(f);
      free(line);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s:%" PetscInt_FMT ": expected three numbers 'x y r' (or a 'box' line or a '#' comment)",
              path, lineno);
    }
    if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2])) {
      fclose(f);
      free(line);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s:%" PetscInt_FMT ": non-finite value (NaN or Inf)", path, lineno);
    }
    if (!(v[2] > 0)) {
      fclose(f);
      free(line);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s:%" PetscInt_FMT ": radius %g is not positive", path, lineno, v[2]);
    }
    if (pack->n == cap) {
      cap *= 2;
      PetscCall(PetscRealloc(cap * sizeof(PnDisk), &pack->disk));
    }
    pack->disk[pack->n].x = v[0];
    pack->disk[pack->n].y = v[1];
    pack->disk[pack->n].r = v[2];
    pack->n++;
  }
  if (ferror(f)) {
    fclose(f);
    free(line);
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "%s: read error", path);
  }
  fclose(f);
  free(line);
  PetscFunctionReturn(0);
}

/* On a bad file nothing read so far is kept. */
PetscErrorCode PnPackRead(const char *path, PnPack *pack)
{
  PetscErrorCode ierr;

  PetscFunctionBeginUser;
  ierr = read_pack(path, pack);
  if (ierr) {
    PetscCall(PnPackFree(pack));
    return ierr;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PnPackWrite(const char *path, const PnPack *pack, const char *comment)
{
  FILE *f;

  PetscFunctionBeginUser;
  f = fopen(path, "w");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot write pack file: %s", path, strerror(errno));
  fprintf(f, "# disk pack: x y r (m), %" PetscInt_FMT " disks\n", pack->n);
  if (comment) fprintf(f, "# %s\n", comment);
  if (pack->has_box) fprintf(f, "box %.17g %.17g %.17g %.17g\n", pack->box[0], pack->box[1], pack->box[2], pack->box[3]);
  for (PetscInt i = 0; i < pack->n; i++) fprintf(f, "%.17g %.17g %.17g\n", pack->disk[i].x, pack->disk[i].y, pack->disk[i].r);
  PetscCheck(fclose(f) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "%s: write failed: %s", path, strerror(errno));
  PetscFunctionReturn(0);
}

PetscErrorCode PnPackFree(PnPack *pack)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(pack->disk));
  pack->n = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode PnPackGetBox(const PnPack *pack, double box[4])
{
  PetscFunctionBeginUser;
  if (pack->has_box) {
    PetscCall(PetscArraycpy(box, pack->box, 4));
    PetscFunctionReturn(0);
  }
  PetscCheck(pack->n > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "an empty pack has no bounding box; give a 'box' line");
  box[0] = box[2] = INFINITY;
  box[1] = box[3] = -INFINITY;
  for (PetscInt i = 0; i < pack->n; i++) {
    const PnDisk *d = &pack->disk[i];
    box[0]          = PetscMin(box[0], d->x - d->r);
    box[1]          = PetscMax(box[1], d->x + d->r);
    box[2]          = PetscMin(box[2], d->y - d->r);
    box[3]          = PetscMax(box[3], d->y + d->r);
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode lattice(double radius, double gap, PetscInt rows, PetscInt cols, PetscBool triangular, PnPack *pack)
{
  const double s  = 2 * radius + gap; /* centre spacing along a row */
  const double dy = triangular ? s * sqrt(3.0) / 2 : s;

  PetscFunctionBeginUser;
  PetscCheck(radius > 0 && isfinite(radius), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "lattice radius must be positive, got %g", radius);
  PetscCheck(gap > -2 * radius && isfinite(gap), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "lattice gap %g must exceed -2 r", gap);
  PetscCheck(rows > 0 && cols > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "lattice needs rows, cols > 0");
  PetscCall(PetscMemzero(pack, sizeof(*pack)));
  pack->n = rows * cols;
  PetscCall(PetscMalloc1(pack->n, &pack->disk));
  for (PetscInt j = 0; j < rows; j++)
    for (PetscInt i = 0; i < cols; i++) {
      PnDisk *d = &pack->disk[j * cols + i];
      d->x      = radius + i * s + ((triangular && (j % 2)) ? s / 2 : 0);
      d->y      = radius + j * dy;
      d->r      = radius;
    }
  PetscFunctionReturn(0);
}

PetscErrorCode PnPackTriangular(double radius, double gap, PetscInt rows, PetscInt cols, PnPack *pack)
{
  return lattice(radius, gap, rows, cols, PETSC_TRUE, pack);
}

PetscErrorCode PnPackSquare(double radius, double gap, PetscInt rows, PetscInt cols, PnPack *pack)
{
  return lattice(radius, gap, rows, cols, PETSC_FALSE, pack);
}

/* One Gauss-Seidel sweep over overlapping pairs: both disks of a pair move
 * apart by half their overlap at once (a projected descent on the total
 * squared overlap), walls clamp. Returns the worst overlap seen. */
static double relax_sweep(PnPack *pack, double Lx, double Ly, PetscInt ncx, PetscInt ncy, PetscInt *head, PetscInt *next, PetscInt sweep)
{
  const double cellx = Lx / ncx, celly = Ly / ncy;
  const PetscInt nc = ncx * ncy;
  double       worst = 0;
  for (PetscInt c = 0; c < nc; c++) head[c] = -1;
  for (PetscInt i = 0; i < pack->n; i++) {
    PetscInt cx = PetscMin(ncx - 1, (PetscInt)(pack->disk[i].x / cellx)), cy = PetscMin(ncy - 1, (PetscInt)(pack->disk[i].y / celly));
    next[i]             = head[cy * ncx + cx];
    head[cy * ncx + cx] = i;
  }
  /* A Gauss-Seidel sweep in one fixed order pushes disks along it and leaves
   * an anisotropic pack (k_y / k_x = 2.7 at phi = 0.8, 1e5 disks); cycling
   * through row- and column-major, forward and backward, does not. */
  for (PetscInt k = 0; k < nc; k++) {
    const PetscInt kk = (sweep & 2) ? nc - 1 - k : k;
    const PetscInt cy = (sweep & 1) ? kk % ncy : kk / ncx, cx = (sweep & 1) ? kk / ncy : kk % ncx;
      for (PetscInt i = head[cy * ncx + cx]; i >= 0; i = next[i])
        for (PetscInt ny = PetscMax(0, cy - 1); ny <= PetscMin(ncy - 1, cy + 1); ny++)
          for (PetscInt nx = PetscMax(0, cx - 1); nx <= PetscMin(ncx - 1, cx + 1); nx++)
            for (PetscInt j = head[ny * ncx + nx]; j >= 0; j = next[j]) {
              PnDisk *a = &pack->disk[i], *b = &pack->disk[j];
              double  ra = a->r, rb = b->r, ex, ey, d, overlap;
              if (j <= i) continue;
              ex      = b->x - a->x;
              ey      = b->y - a->y;
              d       = sqrt(ex * ex + ey * ey);
              overlap = ra + rb - d;
              if (overlap <= 0) continue;
              worst = PetscMax(worst, overlap);
              if (d == 0) { ex = 1; ey = 0; d = 1; } /* coincident centres: any direction separates them */
              a->x = PetscMin(Lx - ra, PetscMax(ra, a->x - 0.5 * overlap * ex / d));
              a->y = PetscMin(Ly - ra, PetscMax(ra, a->y - 0.5 * overlap * ey / d));
              b->x = PetscMin(Lx - rb, PetscMax(rb, b->x + 0.5 * overlap * ex / d));
              b->y = PetscMin(Ly - rb, PetscMax(rb, b->y + 0.5 * overlap * ey / d));
            }
  }
  return worst;
}

PetscErrorCode PnPackRandom(PetscInt n, double rmin, double rmax, double phi, unsigned long seed, double relax_tol, PnPack *pack)
{
  return PnPackRandomRect(n, rmin, rmax, phi, 1.0, seed, relax_tol, pack);
}

PetscErrorCode PnPackRandomRect(PetscInt n, double rmin, double rmax, double phi, double aspect, unsigned long seed, double relax_tol, PnPack *pack)
{
  gsl_rng  *rng;
  double    area = 0, Lx, Ly, worst = 0;
  PetscInt  ncx, ncy, *head, *next, sweep;
  const int max_sweeps = 20000;

  PetscFunctionBeginUser;
  PetscCheck(n > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "random pack needs n > 0");
  PetscCheck(rmin > 0 && rmax >= rmin, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "random pack needs 0 < rmin <= rmax");
  PetscCheck(phi > 0 && phi < 0.84, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "packing fraction %g must be in (0, 0.84)", phi);
  PetscCheck(aspect > 0 && PetscIsNormalReal(aspect), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "box aspect ratio %g must be positive", aspect);
  PetscCall(PetscMemzero(pack, sizeof(*pack)));
  pack->n = n;
  PetscCall(PetscMalloc1(n, &pack->disk));
  rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  for (PetscInt i = 0; i < n; i++) {
    pack->disk[i].r = rmin + (rmax - rmin) * gsl_rng_uniform(rng);
    area += M_PI * pack->disk[i].r * pack->disk[i].r;
  }
  Lx = sqrt(area / (phi * aspect));
  Ly = aspect * Lx;
  PetscCheck(Lx > 2 * rmax && Ly > 2 * rmax, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "random pack: a %g x %g box cannot hold a disk of radius %g", Lx, Ly, rmax);
  for (PetscInt i = 0; i < n; i++) {
    const double r  = pack->disk[i].r;
    pack->disk[i].x = r + (Lx - 2 * r) * gsl_rng_uniform(rng);
    pack->disk[i].y = r + (Ly - 2 * r) * gsl_rng_uniform(rng);
  }
  gsl_rng_free(rng);
  pack->has_box = PETSC_TRUE;
  pack->box[0] = pack->box[2] = 0;
  pack->box[1] = Lx;
  pack->box[3] = Ly;

  ncx = PetscMax(1, (PetscInt)(Lx / (2 * rmax)));
  ncy = PetscMax(1, (PetscInt)(Ly / (2 * rmax)));
  PetscCall(PetscMalloc2(ncx * ncy, &head, n, &next));
  for (sweep = 0; sweep < max_sweeps; sweep++)
    if ((worst = relax_sweep(pack, Lx, Ly, ncx, ncy, head, next, sweep)) <= relax_tol * rmin) break;
  /* An affine expansion by 1 / (1 - eps) with eps = worst / (2 rmin) removes
   * every remaining overlap exactly and keeps the radii. */
  if (sweep < max_sweeps && worst > 0) {
    const double grow = 1.0 / (1.0 - worst / (2 * rmin));
    for (PetscInt i = 0; i < n; i++) {
      pack->disk[i].x *= grow;
      pack->disk[i].y *= grow;
    }
    pack->box[1] = Lx * grow;
    pack->box[3] = Ly * grow;
  }
  PetscCall(PetscFree2(head, next));
  PetscCall(PetscInfo(NULL, "random pack: %" PetscInt_FMT " disks relaxed in %" PetscInt_FMT " sweeps\n", n, sweep));
  PetscCall(PnPackSortSpatially(pack));
  PetscCheck(sweep < max_sweeps, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
             "random pack: overlaps did not relax below %g rmin in %d sweeps (phi %g too close to jamming?)", relax_tol, max_sweeps, phi);
  PetscFunctionReturn(0);
}

static uint64_t spread_bits(uint64_t v)
{
  v &= 0xffffffffu;
  v = (v | (v << 16)) & 0x0000ffff0000ffffULL;
  v = (v | (v << 8)) & 0x00ff00ff00ff00ffULL;
  v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | (v << 2)) & 0x3333333333333333ULL;
  v = (v | (v << 1)) & 0x5555555555555555ULL;
  return v;
}

uint64_t PnMortonKey(double x, double y, const double box[4])
{
  const double scale = 4294967295.0;
  double       u = (x - box[0]) / (box[1] - box[0]), v = (y - box[2]) / (box[3] - box[2]);
  u = PetscMin(1.0, PetscMax(0.0, u));
  v = PetscMin(1.0, PetscMax(0.0, v));
  return spread_bits((uint64_t)(u * scale)) | (spread_bits((uint64_t)(v * scale)) << 1);
}

typedef struct {
  uint64_t key;
  PnDisk   disk;
} KeyedDisk;

static int compare_keyed(const void *pa, const void *pb)
{
  const KeyedDisk *a = pa, *b = pb;
  return (a->key > b->key) - (a->key < b->key);
}

PetscErrorCode PnPackSortSpatially(PnPack *pack)
{
  KeyedDisk *k;
  double     box[4];

  PetscFunctionBeginUser;
  if (pack->n < 2) PetscFunctionReturn(0);
  PetscCall(PnPackGetBox(pack, box));
  PetscCall(PetscMalloc1(pack->n, &k));
  for (PetscInt i = 0; i < pack->n; i++) k[i] = (KeyedDisk){PnMortonKey(pack->disk[i].x, pack->disk[i].y, box), pack->disk[i]};
  qsort(k, (size_t)pack->n, sizeof(*k), compare_keyed);
  for (PetscInt i = 0; i < pack->n; i++) pack->disk[i] = k[i].disk;
  PetscCall(PetscFree(k));
  PetscFunctionReturn(0);
}
