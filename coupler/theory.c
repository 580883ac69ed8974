#include <math.h>

#include "theory.h"

/* Enough terms that the first neglected one is below 1e-12 of the leading
 * term; at T -> 0 the series converge slowly, so T is floored at 1e-8. */
static int nterms(double T)
{
  const double Tf = T > 1e-8 ? T : 1e-8;
  return 1 + (int)(sqrt(28.0 / Tf) / M_PI);
}

double DpStepPressure(double z, double T)
{
  double p = 1 - z;
  for (int n = 1, N = nterms(T); n <= N; n++) p -= 2 / (n * M_PI) * sin(n * M_PI * z) * exp(-n * n * M_PI * M_PI * T);
  return p;
}

void DpStepFluxes(double T, double *inflow, double *outflow)
{
  double in = 1, out = 1;
  for (int n = 1, N = nterms(T); n <= N; n++) {
    const double e = 2 * exp(-n * n * M_PI * M_PI * T);
    in += e;
    out += (n % 2 ? -1 : 1) * e;
  }
  *inflow  = in;
  *outflow = out;
}

double DpTerzaghiPressure(double z, double T)
{
  double p = 0;
  for (int m = 0, N = nterms(T); m <= N; m++) {
    const double M = (2 * m + 1) * M_PI / 2;
    p += 2 / M * sin(M * z) * exp(-M * M * T);
  }
  return p;
}

double DpTerzaghiDegree(double T)
{
  double u = 1;
  for (int m = 0, N = nterms(T); m <= N; m++) {
    const double M = (2 * m + 1) * M_PI / 2;
    u -= 2 / (M * M) * exp(-M * M * T);
  }
  return u;
}
