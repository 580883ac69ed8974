/* Analytical 1D solutions the scenes are verified against (DESIGN §7).
 * Lengths are scaled by the column length H and times by T = c t / H^2. */
#ifndef DP_THEORY_H
#define DP_THEORY_H

/* Pressure step p(0) = 1, p(1) = 0 from p = 0 at T = 0:
 * p(z, T) = 1 - z - sum_n (2 / (n pi)) sin(n pi z) exp(-n^2 pi^2 T). */
double DpStepPressure(double z, double T);
/* The scaled flux -dp/dz at the inlet (z = 0) and at the outlet (z = 1). */
void   DpStepFluxes(double T, double *inflow, double *outflow);

/* Terzaghi: drained at z = 0, sealed at z = 1, unit load at T = 0:
 * p(z, T) = sum_m (2 / M) sin(M z) exp(-M^2 T), M = (2m + 1) pi / 2, and
 * the degree of consolidation U(T) = 1 - sum_m (2 / M^2) exp(-M^2 T). */
double DpTerzaghiPressure(double z, double T);
double DpTerzaghiDegree(double T);
#endif
