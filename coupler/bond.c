/* The bond-law table and bond creation at contacts. */
#include <math.h>
#include <stdint.h>

#include "bond.h"
#include "registry.h"

static const DpBondLaw *const laws[] = {&DpBondLawLinearBrittle};

PetscErrorCode DpBondLawFind(const char *name, const DpBondLaw **law)
{
  return PnRegistryFind((const void *const *)laws, sizeof(laws) / sizeof(laws[0]), "bond law", name, (const void **)law);
}

void DpBondPack(const DpBond *b, double *buf)
{
  buf[0] = b->fs;
  buf[1] = b->moment;
  buf[2] = b->broken * 4 + b->broke_mode;
}

void DpBondUnpack(const double *buf, DpBond *b)
{
  const int code = (int)buf[2];
  b->fs          = buf[0];
  b->moment      = buf[1];
  b->broken      = code / 4;
  b->broke_mode  = code % 4;
}

/* A uniform number in [0, 1) from a pair of indices (splitmix64). */
static double pair_uniform(PetscInt i, PetscInt j)
{
  uint64_t z = ((uint64_t)i << 32) ^ (uint64_t)j;
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (double)(z >> 11) / 9007199254740992.0;
}

/* Weibull of modulus m and mean 1 at the quantile u: the scale is
 * 1 / Gamma(1 + 1/m). */
static double weibull_unit_mean(double m, double u)
{
  return pow(-log1p(-u), 1 / m) / tgamma(1 + 1 / m);
}

PetscErrorCode DpBondsAtContacts(PetscInt n, const double *xy, const double *r, double gap_tol, double fraction, double lambda, double h, double weibull_m,
                                 PetscInt *ncontact, PetscInt *nbond, DpBond **bonds)
{
  double   lo[2] = {PETSC_MAX_REAL, PETSC_MAX_REAL}, hi[2] = {PETSC_MIN_REAL, PETSC_MIN_REAL}, rmax = 0, cell;
  PetscInt nx, ny, *head, *next, cap = 4 * n + 16, nb = 0, nc = 0;
  DpBond  *b;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < n; i++) {
    for (int d = 0; d < 2; d++) {
      lo[d] = PetscMin(lo[d], xy[2 * i + d]);
      hi[d] = PetscMax(hi[d], xy[2 * i + d]);
    }
    rmax = PetscMax(rmax, r[i]);
  }
  cell = 2 * rmax + gap_tol;
  nx   = n ? (PetscInt)((hi[0] - lo[0]) / cell) + 1 : 1;
  ny   = n ? (PetscInt)((hi[1] - lo[1]) / cell) + 1 : 1;
  PetscCall(PetscMalloc2(nx * ny, &head, n, &next));
  PetscCall(PetscMalloc1(cap, &b));
  for (PetscInt c = 0; c < nx * ny; c++) head[c] = -1;
  for (PetscInt i = 0; i < n; i++) {
    PetscInt c = (PetscInt)((xy[2 * i + 1] - lo[1]) / cell) * nx + (PetscInt)((xy[2 * i] - lo[0]) / cell);
    next[i]    = head[c];
    head[c]    = i;
  }
  for (PetscInt i = 0; i < n; i++) {
    PetscInt cx = (PetscInt)((xy[2 * i] - lo[0]) / cell), cy = (PetscInt)((xy[2 * i + 1] - lo[1]) / cell);
    for (PetscInt jy = PetscMax(0, cy - 1); jy <= PetscMin(ny - 1, cy + 1); jy++)
      for (PetscInt jx = PetscMax(0, cx - 1); jx <= PetscMin(nx - 1, cx + 1); jx++)
        for (PetscInt j = head[jy * nx + jx]; j >= 0; j = next[j]) {
          double dx = xy[2 * j] - xy[2 * i], dy = xy[2 * j + 1] - xy[2 * i + 1], L;
          if (j <= i) continue;
          L = sqrt(dx * dx + dy * dy);
          if (L - r[i] - r[j] > gap_tol) continue;
          nc++;
          if (pair_uniform(i, j) >= fraction) continue;
          if (nb == cap) {
            DpBond *grown;
            PetscCall(PetscMalloc1(2 * cap, &grown));
            PetscCall(PetscArraycpy(grown, b, nb));
            PetscCall(PetscFree(b));
            b = grown;
            cap *= 2;
          }
          {
            const double R = lambda * PetscMin(r[i], r[j]);
            /* the pair the other way round: a hash independent of the fraction's */
            const double strength = weibull_m > 0 ? weibull_unit_mean(weibull_m, pair_uniform(j, i)) : 1;
            b[nb++] = (DpBond){.a = (int)i, .b = (int)j, .L0 = L, .area = 2 * R * h, .inertia = h * pow(2 * R, 3) / 12, .radius = R, .strength = strength};
          }
        }
  }
  PetscCall(PetscFree2(head, next));
  *ncontact = nc;
  *nbond    = nb;
  *bonds    = b;
  PetscFunctionReturn(0);
}
