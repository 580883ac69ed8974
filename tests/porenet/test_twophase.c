/* Two fluids in porenet: a single throat opens at its Young-Laplace entry
 * pressure, an intact bond never lets gas through, and on rigid random
 * networks the invasion follows invasion percolation, checked against a
 * separate sequential implementation written here; a checkpointed
 * network continues exactly as the one that wrote it. */
#include <math.h>

#include "testutil.h"
#include "porenet_impl.h"

static const double gamma_gb = 0.072;

static PnNetwork two_pores(double r, double gap, PetscBool bonded, PetscInt *gas_pore, PetscInt *throat)
{
  const double x = r + 0.5 * gap;
  PnDisk       disk[4] = {{-x, 0, r}, {x, 0, r}, {0, 3 * r, r}, {0, -3 * r, r}};
  PnBond       bond    = {0, 1, PETSC_TRUE};
  PnNetwork    net;
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, 4, disk));
  if (bonded) OK(PnNetworkSetBonds(net, 1, &bond));
  for (int s = 0; s < PN_NSIDES; s++) OK(PnNetworkSetBoundary(net, (PnSide)s, PN_BC_PRESSURE, 0));
  OK(PnNetworkSetUp(net));
  assert_int_equal(net->npore, 2);
  for (PetscInt p = 0; p < 2; p++)
    for (PetscInt k = net->cell_ptr[p]; k < net->cell_ptr[p + 1]; k++)
      if (net->cell_grain[k] == 2) *gas_pore = p;
  for (PetscInt t = 0; t < net->nthroat; t++)
    if (net->throat[t].q >= 0) *throat = t;
  OK(PnNetworkSetPhase(net, *gas_pore, PN_GAS));
  return net;
}

/* A random pack of n disks as a network with every side held at p_sides,
 * under the given entry law (NULL: the default). */
static PnNetwork random_network(PetscInt n, unsigned long seed, double p_sides, const char *law)
{
  PnPack    pack;
  PnNetwork net;
  OK(PnPackRandom(n, 0.5e-4, 1e-4, 0.72, seed, 0.02, &pack));
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, pack.n, pack.disk));
  OK(PnNetworkSetBox(net, pack.box));
  for (int s = 0; s < PN_NSIDES; s++) OK(PnNetworkSetBoundary(net, (PnSide)s, PN_BC_PRESSURE, p_sides));
  if (law) OK(PnEntryLawFind(law, &net->entry_law));
  OK(PnNetworkSetUp(net));
  OK(PnPackFree(&pack));
  return net;
}

/* Raise p_gas in steps of 1e-4 from 0.9 p_e; return p_gas when the brine
 * pore was invaded (or 0 if not by p_max). */
static double opening_pressure(PnNetwork net, double p_e, double p_max)
{
  for (double pg = 0.9 * p_e; pg <= p_max; pg *= 1.0001) {
    PetscInt n;
    OK(PnNetworkSetGasPressure(net, pg));
    OK(PnNetworkInvade(net, PETSC_MAX_INT, &n));
    if (n) return pg;
  }
  return 0;
}

static void single_throat_opens_at_entry_pressure(void **state)
{
  const double r = 1e-4, gap = 2e-5, p_e = 2 * gamma_gb / gap;
  PetscInt     gas, t;
  double       pe, pg;
  PnNetwork    net = two_pores(r, gap, PETSC_FALSE, &gas, &t);
  (void)state;
  OK(PnNetworkGetEntryPressure(net, t, &pe));
  assert_true(fabs(pe / p_e - 1) < 1e-12);
  pg = opening_pressure(net, p_e, 2 * p_e);
  print_message("throat of gap %g m: opened at p_gas %.6g Pa, 2 gamma / w = %.6g Pa (%.2e)\n", gap, pg, p_e, pg / p_e - 1);
  assert_true(pg >= p_e && pg / p_e - 1 < 1e-4 + 1e-12);
  OK(PnNetworkDestroy(&net));
}

static void intact_bond_never_lets_gas_through(void **state)
{
  const double r = 1e-4, gap = 2e-5, p_e = 2 * gamma_gb / gap;
  PetscInt     gas, t;
  PetscBool    broken = PETSC_FALSE;
  PnNetwork    net    = two_pores(r, gap, PETSC_TRUE, &gas, &t);
  (void)state;
  assert_true(opening_pressure(net, p_e, 1e3 * p_e) == 0);
  OK(PnNetworkSetBondStates(net, &broken));
  assert_true(opening_pressure(net, p_e, 2 * p_e) >= p_e);
  OK(PnNetworkDestroy(&net));
}

/* Touching and overlapping grains never let gas through (w <= 0). */
static void closed_throats_never_open(void **state)
{
  const double r = 1e-4;
  (void)state;
  for (int k = 0; k < 2; k++) {
    PetscInt  gas, t;
    double    pe;
    PnNetwork net = two_pores(r, k ? 0.0 : -1e-6, PETSC_FALSE, &gas, &t);
    OK(PnNetworkGetEntryPressure(net, t, &pe));
    assert_true(pe == PETSC_MAX_REAL);
    assert_true(opening_pressure(net, 1e4, 1e7) == 0);
    OK(PnNetworkDestroy(&net));
  }
}

/* young-laplace-virtual: touching or overlapping unbonded grains let gas
 * through at their virtual aperture beta r_harmonic (they are connected out
 * of plane), a wider gap at its own width; an intact bond still seals. */
static void virtual_aperture_opens_touching_grains(void **state)
{
  const double r = 1e-4, beta = 0.1;
  (void)state;
  for (int k = 0; k < 4; k++) {
    const double gap    = k == 0 ? -1e-6 : k == 1 ? 0 : 2e-5;
    const double p_e    = 2 * gamma_gb / PetscMax(gap, beta * r);
    PetscBool    broken = PETSC_FALSE;
    PetscInt     gas, t;
    double       pe, pg;
    PnNetwork    net = two_pores(r, gap, k == 3, &gas, &t);
    OK(PnEntryLawFind("young-laplace-virtual", &net->entry_law));
    net->cpar.residual_factor = beta;
    if (k == 3) {
      assert_true(opening_pressure(net, p_e, 1e3 * p_e) == 0);
      OK(PnNetworkSetBondStates(net, &broken));
    }
    OK(PnNetworkGetEntryPressure(net, t, &pe));
    assert_true(fabs(pe / p_e - 1) < 1e-12);
    pg = opening_pressure(net, p_e, 2 * p_e);
    print_message("virtual aperture, gap %g m%s: opened at p_gas %.6g Pa, 2 gamma / max(w, beta r) = %.6g Pa (%.2e)\n", gap, k == 3 ? ", bond broken" : "", pg, p_e, pg / p_e - 1);
    assert_true(pg >= p_e && pg / p_e - 1 < 1e-4 + 1e-12);
    OK(PnNetworkDestroy(&net));
  }
}

/* The membrane carries normal force only: gas at a uniform pressure, with
 * the sides held at it, loads no grain (the arcs close around each). */
static void uniform_gas_loads_no_grain(void **state)
{
  PnNetwork net;
  double   *f, worst = 0;
  (void)state;
  net = random_network(500, 6, 5e4, NULL);
  OK(PnNetworkSetGasPressure(net, 5e4));
  for (PetscInt i = 0; i < net->npore; i++) OK(PnNetworkSetPhase(net, i, PN_GAS));
  OK(PnNetworkSolveSteady(net));
  OK(PetscMalloc1(2 * net->ngrain, &f));
  OK(PnNetworkComputeForces(net, f));
  for (PetscInt i = 0; i < net->ngrain; i++) worst = PetscMax(worst, hypot(f[2 * i], f[2 * i + 1]));
  print_message("uniform gas pressure: largest net force on a grain %.2g of p h r\n", worst / (5e4 * net->h * 1e-4));
  assert_true(worst < 1e-12 * 5e4 * net->h * 1e-4);
  OK(PetscFree(f));
  OK(PnNetworkDestroy(&net));
}

/* Brine pores connected to a held side through open throats and brine
 * pores, by relaxation until nothing changes (the slow, obvious way). */
static void reference_drained(PnNetwork net, const PnPhase *phase, PetscBool *drained)
{
  PetscBool changed = PETSC_TRUE;
  for (PetscInt i = 0; i < net->npore; i++) drained[i] = PETSC_FALSE;
  while (changed) {
    changed = PETSC_FALSE;
    for (PetscInt t = 0; t < net->nthroat; t++) {
      const PnThroat *th = &net->throat[t];
      if (net->throat_cond[t] <= 0 || phase[th->p] != PN_BRINE) continue;
      if (th->q < 0 ? net->bc_type[-1 - th->q] == PN_BC_PRESSURE && !drained[th->p] : phase[th->q] == PN_BRINE && drained[th->p] != drained[th->q]) {
        drained[th->p] = drained[th->q < 0 ? th->p : th->q] = PETSC_TRUE;
        changed                                             = PETSC_TRUE;
      }
    }
  }
}

/* The reference: one pore at a time, always through the throat of least
 * entry pressure on the gas front whose brine pore still drains to a held
 * side (trapping); the invasion pressure is the running maximum. */
static PetscInt reference_ip(PnNetwork net, PetscInt injector, const double *pe, double *p_at)
{
  PnPhase   *phase;
  PetscBool *drained;
  PetscInt   count = 0;
  double     P     = 0;
  OK(PetscMalloc2(net->npore, &phase, net->npore, &drained));
  for (PetscInt i = 0; i < net->npore; i++) phase[i] = PN_BRINE, p_at[i] = -1;
  phase[injector] = PN_GAS;
  for (;;) {
    PetscInt best = -1;
    double   min  = PETSC_MAX_REAL;
    reference_drained(net, phase, drained);
    for (PetscInt t = 0; t < net->nthroat; t++) {
      const PnThroat *th = &net->throat[t];
      PetscInt        b;
      if (th->q < 0 || phase[th->p] == phase[th->q] || pe[t] >= min) continue;
      b = phase[th->p] == PN_BRINE ? th->p : th->q;
      if (drained[b]) {
        min  = pe[t];
        best = b;
      }
    }
    if (best < 0 || min == PETSC_MAX_REAL) break;
    P            = PetscMax(P, min);
    phase[best]  = PN_GAS;
    p_at[best]   = P;
    count++;
  }
  OK(PetscFree2(phase, drained));
  return count;
}

static PetscInt count_phase(PnNetwork net, PnPhase phase)
{
  PetscInt n = 0;
  for (PetscInt i = 0; i < net->npore; i++) n += net->phase[i] == phase;
  return n;
}

/* Transient steps of dt, and after each step that began and ended with no
 * pore filling, and one more (the brine then at rest in the present
 * phases), a burst of at most max_entries pores, until a burst enters
 * nothing. */
static PetscErrorCode invade_to_rest(PnNetwork net, PetscInt max_entries, double dt)
{
  for (int k = 0; k < 100000; k++) {
    const PetscInt filling = count_phase(net, PN_FILLING);
    PetscInt       n;
    PetscCall(PnNetworkSolveTransient(net, dt));
    if (filling || count_phase(net, PN_FILLING)) continue; /* a burst sees the brine at rest */
    PetscCall(PnNetworkSolveTransient(net, dt));          /* ... after the last emptied pore's neighbours took back its overshoot */
    PetscCall(PnNetworkInvade(net, max_entries, &n));
    if (!n) return 0;
  }
  return PETSC_ERR_NOT_CONVERGED;
}

/* Both laws: the slot law (contacts closed) and the virtual one (every
 * unbonded throat open, the networks fully connected). */
static void invasion_percolation_order(void **state)
{
  (void)state;
  for (unsigned long seed = 1; seed <= 4; seed++) {
    const char *law = seed <= 3 ? "young-laplace" : "young-laplace-virtual";
    PnNetwork net;
    double   *pe, *p_ref, *p_at, *levels, worst = 0;
    PetscInt  injector = 0, nref, nnet = 0;
    double    best = PETSC_MAX_REAL;
    net = random_network(300, seed, 0, law);
    {
      /* the menisci are driven by 1e-6 of p_gas, below CG's tolerance
       * against the gas pores' held rows: factor instead, with
       * incompressible brine (trapped pores then have held rows, not
       * vanishing storage) */
      PC pc;
      OK(KSPSetType(net->ksp, KSPPREONLY));
      OK(KSPSetInitialGuessNonzero(net->ksp, PETSC_FALSE));
      OK(KSPGetPC(net->ksp, &pc));
      OK(PCSetType(pc, PCLU));
      net->true_residual_check = PETSC_FALSE;
      OK(PnNetworkSetFluid(net, 1e-3, PETSC_INFINITY));
    }
    for (PetscInt i = 0; i < net->npore; i++) {
      const double dx = net->pore_node[2 * i] - 0.5 * (net->box[0] + net->box[1]), dy = net->pore_node[2 * i + 1] - 0.5 * (net->box[2] + net->box[3]);
      if (dx * dx + dy * dy < best) best = dx * dx + dy * dy, injector = i;
    }
    OK(PetscMalloc4(net->nthroat, &pe, net->npore, &p_ref, net->npore, &p_at, net->nthroat, &levels));
    for (PetscInt t = 0; t < net->nthroat; t++) OK(PnNetworkGetEntryPressure(net, t, &pe[t]));
    nref = reference_ip(net, injector, pe, p_ref);
    /* porenet: the gas pressure raised through the throats' entry
     * pressures in turn, bursts until nothing more goes at each level
     * (rigid grains, brine at 0) */
    for (PetscInt i = 0; i < net->npore; i++) p_at[i] = -1;
    OK(PnNetworkSetPhase(net, injector, PN_GAS));
    OK(PetscArraycpy(levels, pe, net->nthroat));
    OK(PetscSortReal(net->nthroat, levels));
    for (PetscInt l = 0; l < net->nthroat && levels[l] < PETSC_MAX_REAL; l++) {
      const double pg = levels[l];
      if (l && levels[l] == levels[l - 1]) continue;
      OK(PnNetworkSetGasPressure(net, pg * (1 + 1e-6))); /* at p_entry exactly the meniscus sits still */
      OK(invade_to_rest(net, 1, 1e6)); /* one pore at a time: the quasi-static limit */
      for (PetscInt i = 0; i < net->npore; i++)
        if (net->phase[i] == PN_GAS && p_at[i] < 0 && i != injector) p_at[i] = pg, nnet++;
    }
    for (PetscInt i = 0; i < net->npore; i++) {
      if (i == injector) continue;
      assert_true((p_ref[i] < 0) == (p_at[i] < 0)); /* the same pores invaded, the same trapped */
      if (p_ref[i] > 0) {
        worst = PetscMax(worst, fabs(p_at[i] / p_ref[i] - 1));
      }
    }
    print_message("%s, seed %lu: %" PetscInt_FMT " pores, %" PetscInt_FMT " invaded by both, %" PetscInt_FMT " trapped; invasion pressures equal to %.1e\n", law, seed, net->npore, nref,
                  net->npore - 1 - nref, worst);
    assert_int_equal(nref, nnet);
    assert_true(worst < 1e-12);
    OK(PetscFree4(pe, p_ref, p_at, levels));
    OK(PnNetworkDestroy(&net));
  }
}

/* Rate control: an ideal gas amount spreads over the gas pores and the gas
 * already in filling pores, p_g V_gas = amount after every step; filling
 * at a constant amount stops where the gas pressure falls below what the
 * menisci need, so at rest no throat to a brine pore that could drain
 * is below p_g. */
static void ideal_gas_fills_what_it_holds(void **state)
{
  PnNetwork net;
  PetscInt  entered = 0, gas;
  double    V, amount, worst = 0, least_front = PETSC_MAX_REAL;
  PetscBool *drained;
  (void)state;
  net = random_network(500, 5, 0, NULL);
  OK(PnNetworkSetPhase(net, net->npore / 2, PN_GAS));
  amount = 4e4 * 20 * net->pore_volume[net->npore / 2]; /* 40 kPa in about 20 pores */
  OK(PnNetworkSetGasAmount(net, amount));
  for (int k = 0; k < 2000; k++) {
    PetscInt n;
    OK(PnNetworkInvade(net, PETSC_MAX_INT, &n));
    OK(PnNetworkSolveTransient(net, 1e-3));
    OK(PnNetworkGetGasVolume(net, &V));
    entered += n;
    worst = PetscMax(worst, fabs(net->gas_pressure * V / amount - 1));
  }
  gas = count_phase(net, PN_GAS);
  OK(PetscMalloc1(net->npore, &drained));
  reference_drained(net, net->phase, drained);
  for (PetscInt t = 0; t < net->nthroat; t++) {
    const PnThroat *th = &net->throat[t];
    double          pe;
    if (th->q < 0 || (net->phase[th->p] == PN_GAS) == (net->phase[th->q] == PN_GAS) || !drained[net->phase[th->p] == PN_GAS ? th->q : th->p]) continue;
    OK(PnNetworkGetEntryPressure(net, t, &pe));
    least_front = PetscMin(least_front, pe);
  }
  print_message("ideal gas: %" PetscInt_FMT " pores entered, %" PetscInt_FMT " gas, %" PetscInt_FMT " filling; |p_g V_gas / amount - 1| <= %.1e; p_g %.5g Pa, least entry pressure on the front %.5g Pa\n",
                entered, gas, count_phase(net, PN_FILLING), worst, net->gas_pressure, least_front);
  assert_true(gas > 3);
  assert_true(worst < 1e-12);
  assert_true(least_front >= net->gas_pressure * (1 - 1e-3));
  OK(PetscFree(drained));
  OK(PnNetworkDestroy(&net));
}

/* Brine mass while the membrane advances: over a step in which no filling
 * pore empties, the gas gained is the brine that left the filling pores,
 * which leaves through the held sides less what compression keeps:
 * outflow dt + sum V / K_f dp = gain in gas volume, to the solver's
 * tolerance. Then over many steps in which pores empty (and the last step
 * of each pushes out more than it held): the brine in the network plus
 * what has left stays what it was. */
static void invasion_conserves_brine(void **state)
{
  PnNetwork    net;
  double       out = 0, stored = 0, *p_old, V0, V1, W0, O0, W, O, worst = 0;
  PetscInt     n, emptied = 0;
  const double dt = 1e-7, K = 2.2e9;
  (void)state;
  net = random_network(500, 4, 0, NULL); /* brine of K_f = 2.2 GPa */
  OK(PetscMalloc1(net->npore, &p_old));
  OK(PnNetworkSetPhase(net, net->npore / 2, PN_GAS));
  OK(PnNetworkSetGasPressure(net, 3e4));
  OK(PnNetworkGetBrineVolume(net, &W0, &O0));
  OK(PnNetworkInvade(net, PETSC_MAX_INT, &n));
  assert_true(n > 0);
  OK(PnNetworkGetGasVolume(net, &V0));
  OK(PetscArraycpy(p_old, net->pressure, net->npore));
  OK(PnNetworkSolveTransient(net, dt));
  assert_int_equal(count_phase(net, PN_FILLING), n); /* none emptied in the step */
  OK(PnNetworkGetGasVolume(net, &V1));
  for (int s = 0; s < PN_NSIDES; s++) {
    double q;
    OK(PnNetworkGetBoundaryInflow(net, (PnSide)s, &q));
    out -= q * dt;
  }
  for (PetscInt i = 0; i < net->npore; i++)
    if (net->phase[i] == PN_BRINE) stored += net->pore_volume[i] / K * (net->pressure[i] - p_old[i]);
  print_message("%" PetscInt_FMT " pores filling: gas gained %.6g m^3, brine out through the sides %.6g, stored by compression %.3g (imbalance %.2e)\n", n, V1 - V0, out, stored,
                fabs(out + stored - (V1 - V0)) / (V1 - V0));
  assert_true(V1 > V0);
  assert_true(fabs(out + stored - (V1 - V0)) < 1e-6 * (V1 - V0));
  OK(KSPSetTolerances(net->ksp, 1e-12, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT)); /* the balance holds to the solver's tolerance */
  for (int k = 0; k < 400; k++) {
    const PetscInt gas = count_phase(net, PN_GAS);
    OK(PnNetworkInvade(net, PETSC_MAX_INT, &n));
    OK(PnNetworkSolveTransient(net, 1e-5));
    emptied += count_phase(net, PN_GAS) - gas;
    OK(PnNetworkGetBrineVolume(net, &W, &O));
    OK(PnNetworkGetGasVolume(net, &V1));
    worst = PetscMax(worst, fabs(W + O - W0 - O0) / V1);
  }
  print_message("400 steps of 1e-5 s, %" PetscInt_FMT " pores emptied: brine in the network plus out of it changed by at most %.2e of the gas volume\n", emptied, worst);
  assert_true(emptied > 10);
  assert_true(worst < 1e-6);
  OK(PetscFree(p_old));
  OK(PnNetworkDestroy(&net));
}

/* The disks of a network stirred at step k: every disk on its own small
 * circle (a fifth of the smallest radius), so cells flip as they go. */
static void stirred_disks(const PnDisk *d0, PetscInt n, int k, PnDisk *d)
{
  for (PetscInt i = 0; i < n; i++) {
    const double a = 0.3 * k + i, s = 0.2 * 0.5e-4 * sin(0.05 * k);
    d[i] = (PnDisk){d0[i].x + s * cos(a), d0[i].y + s * sin(a), d0[i].r};
  }
}

/* One step of an invading, moving network. */
static void invade_step(PnNetwork net, const PnDisk *d0, int k, PnDisk *d)
{
  PetscInt n;
  stirred_disks(d0, net->ngrain, k, d);
  OK(PnNetworkUpdate(net, d, NULL));
  OK(PnNetworkInvade(net, PETSC_MAX_INT, &n));
  OK(PnNetworkSolveTransient(net, 1e-4));
}

/* A network of 500 disks with gas at 5e4 Pa in its middle pore; d0 the
 * disks as set up, d room for moved ones (the caller frees both). */
static PnNetwork gas_network(PnDisk **d0, PnDisk **d)
{
  PnNetwork net = random_network(500, 4, 0, NULL);
  OK(PetscMalloc2(net->ngrain, d0, net->ngrain, d));
  OK(PetscArraycpy(*d0, net->grain, net->ngrain));
  OK(PnNetworkSetPhase(net, net->npore / 2, PN_GAS));
  OK(PnNetworkSetGasPressure(net, 5e4));
  return net;
}

/* Remeshing keeps the brine: while the disks stir and cells flip, with
 * gas and filling pores among the flipped ones, the brine in the network
 * plus what has left it stays what it was, to the solver's tolerance (the
 * stirring squeezes trapped brine to pressures of order K_f, so the
 * storage term's form matters too). */
static void remeshing_conserves_brine(void **state)
{
  PnDisk   *d0, *d;
  PnNetwork net = gas_network(&d0, &d);
  double    W0, O0, W, O, V, worst = 0;
  PetscInt  flips = 0, mixed = 0;
  (void)state;
  OK(KSPSetTolerances(net->ksp, 1e-12, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
  OK(PnNetworkGetBrineVolume(net, &W0, &O0));
  for (int k = 1; k <= 60; k++) {
    PnUpdateInfo info;
    PetscInt     n;
    stirred_disks(d0, net->ngrain, k, d);
    OK(PnNetworkUpdate(net, d, &info));
    flips += info.flips;
    if (info.pores_new && count_phase(net, PN_BRINE) < net->npore) mixed++;
    OK(PnNetworkInvade(net, PETSC_MAX_INT, &n));
    OK(PnNetworkSolveTransient(net, 1e-4));
    OK(PnNetworkGetBrineVolume(net, &W, &O));
    OK(PnNetworkGetGasVolume(net, &V));
    worst = PetscMax(worst, PetscAbsReal(W + O - W0 - O0) / V);
  }
  print_message("60 stirred steps, %" PetscInt_FMT " flips, %" PetscInt_FMT " pores gas or filling: brine in + out changed by at most %.2e of the gas volume\n", flips,
                net->npore - count_phase(net, PN_BRINE), worst);
  assert_true(flips > 0 && mixed > 0);
  assert_true(worst < 1e-6); /* as for invasion without motion, above */
  OK(PetscFree2(d0, d));
  OK(PnNetworkDestroy(&net));
}

/* A rebuild of the cells keeps the brine too: disks jumping around gas and
 * filling pores, five times, by a fifth of a radius (too far for flips
 * alone: inverted hull cells are dropped) and by a whole radius (the pack
 * is triangulated again); the brine held plus what has left changes by
 * round-off in each update. */
static void retriangulation_conserves_brine(void **state)
{
  PnDisk   *d0, *d;
  PnNetwork net     = gas_network(&d0, &d);
  PetscInt  retriangulated = 0, dropped = 0;
  double    worst   = 0;
  (void)state;
  for (int k = 1; k <= 10; k++) invade_step(net, d0, k, d);
  for (int jump = 1; jump <= 5; jump++) {
    const double size = jump % 2 ? 0.2 : 1.0;
    PnUpdateInfo info;
    PetscInt     n;
    double       W0, O0, W, O;
    for (PetscInt i = 0; i < net->ngrain; i++) {
      const double a = 2.4 * i + jump;
      d[i]           = (PnDisk){d0[i].x + size * d0[i].r * cos(a), d0[i].y + size * d0[i].r * sin(a), d0[i].r};
      d[i].x         = PetscMin(net->box[1], PetscMax(net->box[0], d[i].x));
      d[i].y         = PetscMin(net->box[3], PetscMax(net->box[2], d[i].y));
    }
    OK(PnNetworkGetBrineVolume(net, &W0, &O0));
    OK(PnNetworkUpdate(net, d, &info));
    OK(PnNetworkGetBrineVolume(net, &W, &O));
    retriangulated += info.retriangulated;
    dropped += info.dropped;
    worst = PetscMax(worst, PetscAbsReal(W + O - W0 - O0) / (W0 + O0));
    OK(PnNetworkInvade(net, PETSC_MAX_INT, &n));
    OK(PnNetworkSolveTransient(net, 1e-4));
  }
  print_message("5 jumps of r/5 and r: %" PetscInt_FMT " retriangulated, %" PetscInt_FMT " hull cells dropped, %" PetscInt_FMT " pores gas or filling: brine held changed by at most %.2e of itself\n",
                retriangulated, dropped, net->npore - count_phase(net, PN_BRINE), worst);
  assert_true(retriangulated > 0 && dropped > 0);
  assert_true(worst < 1e-12);
  OK(PetscFree2(d0, d));
  OK(PnNetworkDestroy(&net));
}

/* A network restored from a checkpoint continues exactly as the one that
 * wrote it: same pores in the same order, the same pressures and phases
 * to the last bit, while the disks move and the gas invades. */
static void checkpoint_continues_identically(void **state)
{
  PnDisk   *d0, *d;
  PnNetwork net = gas_network(&d0, &d), copy;
  hid_t     fapl, file, g;
  PetscInt  flips = 0;
  (void)state;
  for (int k = 1; k <= 20; k++) invade_step(net, d0, k, d);
  fapl = H5Pcreate(H5P_FILE_ACCESS);
  assert_true(H5Pset_fapl_core(fapl, 1 << 20, 0) >= 0); /* in memory */
  file = H5Fcreate("checkpoint.h5", H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  g    = H5Gcreate2(file, "network", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  OK(PnNetworkCheckpoint(net, g));
  OK(PnNetworkCreate(&copy));
  OK(PnNetworkSetUpFromCheckpoint(copy, g));
  H5Gclose(g);
  H5Fclose(file);
  H5Pclose(fapl);
  for (int k = 21; k <= 60; k++) {
    PnUpdateInfo info;
    invade_step(net, d0, k, d);
    OK(PnNetworkUpdate(copy, d, &info));
    flips += info.flips;
    {
      PetscInt n;
      OK(PnNetworkInvade(copy, PETSC_MAX_INT, &n));
      OK(PnNetworkSolveTransient(copy, 1e-4));
    }
    assert_int_equal(copy->npore, net->npore);
    assert_memory_equal(copy->cell_grain, net->cell_grain, sizeof(PetscInt) * (size_t)net->ncorner);
    assert_memory_equal(copy->pressure, net->pressure, sizeof(double) * (size_t)net->npore);
    assert_memory_equal(copy->phase, net->phase, sizeof(PnPhase) * (size_t)net->npore);
    assert_true(copy->gas_pressure == net->gas_pressure && copy->brine_outflow == net->brine_outflow);
  }
  print_message("40 steps after the checkpoint (%" PetscInt_FMT " flips, %" PetscInt_FMT " pores gas or filling): pressures and phases identical\n", flips,
                net->npore - count_phase(net, PN_BRINE));
  assert_true(flips > 0);
  assert_true(count_phase(net, PN_BRINE) < net->npore - 5);
  OK(PetscFree2(d0, d));
  OK(PnNetworkDestroy(&copy));
  OK(PnNetworkDestroy(&net));
}

int main(int argc, char **argv)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(single_throat_opens_at_entry_pressure),
    cmocka_unit_test(intact_bond_never_lets_gas_through),
    cmocka_unit_test(closed_throats_never_open),
    cmocka_unit_test(virtual_aperture_opens_touching_grains),
    cmocka_unit_test(uniform_gas_loads_no_grain),
    cmocka_unit_test(invasion_percolation_order),
    cmocka_unit_test(ideal_gas_fills_what_it_holds),
    cmocka_unit_test(invasion_conserves_brine),
    cmocka_unit_test(remeshing_conserves_brine),
    cmocka_unit_test(retriangulation_conserves_brine),
    cmocka_unit_test(checkpoint_continues_identically),
  };
  return RUN(tests);
}
