/* Gas injection (the seed's subtask 4.3, DESIGN 5): the bonded sample,
 * brine-saturated and drained at the top, the side walls held at sigma_h
 * and the top at sigma_v, gas injected at a pore near a chosen point (by
 * default the bottom centre). The gas cluster connected to the injector is
 * one ideal gas at p_g (isothermal), fed at a constant standard volumetric
 * rate (-gas_rate, at -gas_reference_pressure), or held at -gas_pressure.
 * Every coupling interval, after the network follows the grains and the
 * bonds, the membrane enters the front pores the gas pressure overcomes
 * (one porenet burst); the brine solve then moves the brine that leaves
 * the pores being filled, so the gas advances no faster than the brine
 * drains, and p_g follows the gas volume; both pressures load the grains. The run ends
 * when the gas reaches a drained side (breakthrough) or after
 * -coupler_steps.
 *
 * Mode of invasion, measured at the end: broken bonds per invaded pore,
 * mean grain displacement (less the sample's mean translation) over the
 * mean diameter, and the fraction of the
 * throats inside the gas region that a broken bond opened (fracturing)
 * rather than ones never bonded, entered at the aperture they had
 * (capillary invasion). And the largest change of the brine in the
 * network plus what has left it, over the gas volume (mass balance). */
#include <math.h>
#include <string.h>

#include "scene_util.h"

typedef struct {
  PetscBool rate_mode;
  double    rate, p_ref, p_hold, at[2];
  double    cavity; /* injector radius in mean grain diameters (0: one pore) */
  double    amount; /* isothermal gas amount as p V (Pa m^3) */
  PetscInt  entered, injector;
  double    injector_xy[2]; /* the injector pore's node at the last interval */
  PetscInt  burst_cap, capped; /* pores one burst may enter (0: all eligible), bursts that hit it */
  PetscBool drained_all;       /* every side holds the brine at 0, not only the top */
  PetscInt  broken0; /* bonds broken before the gas */
  double    brine0, brine_error; /* brine in + out of the network at the start; largest change since, over the gas volume */
  double   *xy0;     /* grain centres when the gas started */
  PetscBool breakthrough;
  FILE     *series;
} GasInjection;

extern const DpScene DpSceneGasInjection;

static PetscErrorCode set_from_options(DpCoupler dp, void *ctx)
{
  GasInjection *s        = (GasInjection *)ctx;
  PetscInt      two      = 2;
  char          mode[16] = "rate";

  PetscFunctionBeginUser;
  s->rate      = 1e-12;
  s->p_ref     = 1e5;
  s->p_hold    = 2 * dp->sigma_v;
  s->at[0]     = 0.5;
  s->at[1]     = 0.1;
  PetscOptionsBegin(dp->comm, NULL, "Scene gas-injection", NULL);
  PetscCall(PetscOptionsString("-gas_mode", "Gas control: rate (ideal gas fed at -gas_rate) or pressure (held at -gas_pressure)", NULL, mode, mode, sizeof(mode), NULL));
  PetscCall(PetscOptionsReal("-gas_rate", "Injection rate, standard volume per second at -gas_reference_pressure (m^3/s)", NULL, s->rate, &s->rate, NULL));
  PetscCall(PetscOptionsReal("-gas_reference_pressure", "Pressure of the standard volume (Pa)", NULL, s->p_ref, &s->p_ref, NULL));
  PetscCall(PetscOptionsReal("-gas_pressure", "Pressure mode: the gas pressure (Pa); default 2 sigma_v", NULL, s->p_hold, &s->p_hold, NULL));
  PetscCall(PetscOptionsInt("-gas_burst_cap", "Pores one invasion burst (one per coupling) may enter, in order of the gas pressure each needs; 0: every eligible pore", NULL, s->burst_cap,
                            &s->burst_cap, NULL));
  PetscCall(PetscOptionsBool("-gas_drained_all", "Every side of the sample holds the brine at 0 (default: only the top); breakthrough at any side", NULL, s->drained_all, &s->drained_all,
                             NULL));
  PetscCall(PetscOptionsRealArray("-gas_injector", "Injector position as fractions of the sample's width and height", NULL, s->at, &two, NULL));
  PetscCall(PetscOptionsReal("-gas_injector_radius", "Injector: every pore within this many mean grain diameters of the position starts as gas, a borehole; 0: the nearest pore", NULL,
                             s->cavity, &s->cavity, NULL));
  PetscOptionsEnd();
  PetscCheck(s->cavity >= 0, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-gas_injector_radius %g must be >= 0", s->cavity);
  PetscCheck(!strcmp(mode, "rate") || !strcmp(mode, "pressure"), dp->comm, PETSC_ERR_ARG_WRONG, "-gas_mode %s: expected rate or pressure", mode);
  s->rate_mode = !strcmp(mode, "rate") ? PETSC_TRUE : PETSC_FALSE;
  PetscCheck(s->rate > 0 && s->p_ref > 0, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-gas_rate and -gas_reference_pressure must be positive");
  PetscCheck(s->burst_cap >= 0, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-gas_burst_cap %" PetscInt_FMT " must be >= 0", s->burst_cap);
  PetscCheck(dp->scene != &DpSceneGasInjection || !dp->undrained_split, dp->comm, PETSC_ERR_SUP, "-coupler_undrained_split is single-fluid: the membrane's advance moves brine through the transient solves");
  PetscCheck(s->at[0] >= 0 && s->at[0] <= 1 && s->at[1] >= 0 && s->at[1] <= 1, dp->comm, PETSC_ERR_ARG_OUTOFRANGE, "-gas_injector %g,%g: fractions in [0, 1]", s->at[0], s->at[1]);
  PetscFunctionReturn(0);
}

/* The borehole's radius (m); 0 without one. */
static double borehole_radius(const DpCoupler dp, const GasInjection *s)
{
  return s->cavity * (dp->rmin + dp->rmax);
}

static PetscErrorCode set_gas_pressure(DpCoupler dp, GasInjection *s)
{
  PetscFunctionBeginUser;
  if (s->rate_mode) PetscCall(PnNetworkSetGasAmount(dp->net, s->amount));
  else PetscCall(PnNetworkSetGasPressure(dp->net, s->p_hold));
  PetscFunctionReturn(0);
}

/* Throats inside the gas region that the gas can pass, by how they
 * opened: a broken bond (fracturing) or never bonded (entered at the
 * aperture they had, capillary invasion). */
static PetscErrorCode count_gas_throats(DpCoupler dp, const PetscBool *invaded, PetscInt *broken, PetscInt *unbonded)
{
  PetscInt nthroat;

  PetscFunctionBeginUser;
  *broken = *unbonded = 0;
  PetscCall(PnNetworkGetSizes(dp->net, NULL, &nthroat));
  for (PetscInt t = 0; t < nthroat; t++) {
    PetscInt  p, q;
    PetscBool bonded, intact;
    PetscCall(PnNetworkGetThroatPores(dp->net, t, &p, &q));
    if (q < 0 || !invaded[p] || !invaded[q]) continue;
    PetscCall(PnNetworkGetThroatBond(dp->net, t, &bonded, &intact));
    if (!bonded) (*unbonded)++;
    else if (!intact) (*broken)++;
  }
  PetscFunctionReturn(0);
}

/* Sides held at sigma_h, the top at sigma_v, the base fixed. */
static const DpWallControl confined[PN_NSIDES] = {DP_WALL_STRESS, DP_WALL_STRESS, DP_WALL_FIXED, DP_WALL_STRESS};

static PetscErrorCode start(DpCoupler dp, void *ctx)
{
  GasInjection *s = (GasInjection *)ctx;

  PetscFunctionBeginUser;
  DpSetCell(dp, confined, PN_SIDE_YMAX);
  /* The brine leaves where it is held: toward the drained top its pressure
   * gradient lowers the effective stress ahead of the gas, which steers a
   * fracture there whatever the stresses; drained all round, it has no
   * preferred side. */
  for (int side = 0; side < PN_NSIDES && s->drained_all; side++) dp->bc_type[side] = PN_BC_PRESSURE;
  dp->scene_step0 = dp->step;
  PetscCall(DpCouplerFlowStart(dp, 0));
  if (dp->rank == 0) {
    const double *node;
    PetscInt      npore;
    double        best = PETSC_MAX_REAL, x, y;
    PetscInt      borehole = 1;
    char          path[PETSC_MAX_PATH_LEN];
    PetscCall(DpOutputPath(dp, "gas_series.csv", path));
    x = dp->walls.pos[PN_SIDE_XMIN] + s->at[0] * (dp->walls.pos[PN_SIDE_XMAX] - dp->walls.pos[PN_SIDE_XMIN]);
    y = dp->walls.pos[PN_SIDE_YMIN] + s->at[1] * (dp->walls.pos[PN_SIDE_YMAX] - dp->walls.pos[PN_SIDE_YMIN]);
    PetscCall(PnNetworkGetSizes(dp->net, &npore, NULL));
    PetscCall(PnNetworkGetPoreNodes(dp->net, &node));
    for (PetscInt i = 0; i < npore; i++) {
      const double d = PetscSqr(node[2 * i] - x) + PetscSqr(node[2 * i + 1] - y);
      if (d < best) best = d, s->injector = i;
    }
    PetscCall(PnNetworkSetPhase(dp->net, s->injector, PN_GAS));
    for (PetscInt i = 0; i < npore && s->cavity > 0; i++)
      if (i != s->injector && PetscSqr(node[2 * i] - x) + PetscSqr(node[2 * i + 1] - y) <= PetscSqr(borehole_radius(dp, s))) {
        PetscCall(PnNetworkSetPhase(dp->net, i, PN_GAS));
        borehole++;
      }
    s->injector_xy[0] = node[2 * s->injector];
    s->injector_xy[1] = node[2 * s->injector + 1];
    for (int side = 0; side < PN_NSIDES; side++) {
      PetscBool touches;
      if (side != PN_SIDE_YMAX && !s->drained_all) continue;
      PetscCall(PnNetworkGasAtSide(dp->net, (PnSide)side, &touches));
      PetscCheck(!touches, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-gas_injector %g,%g%s: the injector's gas touches the drained %s side; move it inside", s->at[0], s->at[1],
                 s->cavity > 0 ? " with -gas_injector_radius" : "", PnSideNames[side]);
    }
    s->amount = 0; /* the injector starts at the brine's pressure, 0 */
    PetscCall(set_gas_pressure(dp, s));
    s->broken0 = dp->nbroken;
    {
      double W, O;
      PetscCall(PnNetworkGetBrineVolume(dp->net, &W, &O));
      s->brine0 = W + O;
    }
    PetscCall(PetscMalloc1(2 * dp->ngrain, &s->xy0));
    for (PetscInt i = 0; i < dp->ngrain; i++) s->xy0[2 * i] = dp->disk[i].x, s->xy0[2 * i + 1] = dp->disk[i].y;
    s->series = fopen(path, "w");
    PetscCheck(s->series, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", path);
    fprintf(s->series, "t,p_gas,gas_pores,filling_pores,gas_volume,broken_bonds,entered,brine_change\n");
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "gas-injection: injector pore %" PetscInt_FMT " at (%.4g, %.4g) mm (%" PetscInt_FMT " gas pores within %.4g mm); %s\n", s->injector,
                          1e3 * node[2 * s->injector], 1e3 * node[2 * s->injector + 1], borehole, 1e3 * borehole_radius(dp, s),
                          s->rate_mode ? "constant rate" : "constant pressure"));
  }
  PetscFunctionReturn(0);
}

/* The burst of this interval; breakthrough when a gas pore reaches the
 * drained top. */
static PetscErrorCode before_solve(DpCoupler dp, void *ctx)
{
  GasInjection *s = (GasInjection *)ctx;
  PetscInt      n;

  PetscFunctionBeginUser;
  /* The injector moves with its grains: a pore renumbered by a rebuild is
   * followed through its origin; if its cell was remeshed, the gas pore
   * nearest where it was takes over (setting a remeshed brine pore gas
   * would delete the brine it holds; only without any gas pore is one
   * set gas). */
  {
    const PetscInt *origin;
    const PnPhase  *phase;
    const double   *node;
    PetscInt        npore, nearest = -1, nearest_gas = -1;
    double          d_any = PETSC_MAX_REAL, d_gas = PETSC_MAX_REAL;
    PetscCall(PnNetworkGetPoreOrigin(dp->net, &origin));
    PetscCall(PnNetworkGetSizes(dp->net, &npore, NULL));
    PetscCall(PnNetworkGetPhases(dp->net, &phase));
    PetscCall(PnNetworkGetPoreNodes(dp->net, &node));
    if (origin) {
      PetscInt found = -1;
      for (PetscInt i = 0; i < npore && found < 0; i++)
        if (origin[i] == s->injector) found = i;
      s->injector = found;
    }
    if (s->injector < 0 || phase[s->injector] != PN_GAS) {
      for (PetscInt i = 0; i < npore; i++) {
        const double d = PetscSqr(node[2 * i] - s->injector_xy[0]) + PetscSqr(node[2 * i + 1] - s->injector_xy[1]);
        if (d < d_any) d_any = d, nearest = i;
        if (phase[i] == PN_GAS && d < d_gas) d_gas = d, nearest_gas = i;
      }
      s->injector = nearest_gas >= 0 ? nearest_gas : nearest;
      if (nearest_gas < 0) PetscCall(PnNetworkSetPhase(dp->net, s->injector, PN_GAS));
    }
    s->injector_xy[0] = node[2 * s->injector];
    s->injector_xy[1] = node[2 * s->injector + 1];
  }
  s->amount += s->p_ref * s->rate * dp->interval * dp->dt;
  PetscCall(set_gas_pressure(dp, s));
  PetscCall(PnNetworkInvade(dp->net, s->burst_cap ? s->burst_cap : PETSC_MAX_INT, &n));
  s->entered += n;
  if (s->burst_cap && n == s->burst_cap) s->capped++;
  for (int side = 0; side < PN_NSIDES && !s->breakthrough; side++)
    if (side == PN_SIDE_YMAX || s->drained_all) PetscCall(PnNetworkGasAtSide(dp->net, (PnSide)side, &s->breakthrough));
  if (s->breakthrough) dp->stop = PETSC_TRUE;
  PetscFunctionReturn(0);
}

static PetscErrorCode report(DpCoupler dp, void *ctx)
{
  GasInjection *s = (GasInjection *)ctx;

  PetscFunctionBeginUser;
  if (dp->rank == 0) {
    const PnPhase *phase;
    const double  *p;
    PetscInt       npore, ngas = 0, nfill = 0;
    double         V;
    double         W, O;
    PetscCall(PnNetworkGetGasVolume(dp->net, &V));
    PetscCall(PnNetworkGetBrineVolume(dp->net, &W, &O));
    s->brine_error = PetscMax(s->brine_error, PetscAbsReal(W + O - s->brine0) / V);
    PetscCall(PnNetworkGetPhases(dp->net, &phase));
    PetscCall(PnNetworkGetSizes(dp->net, &npore, NULL));
    PetscCall(PnNetworkGetPressures(dp->net, &p));
    for (PetscInt i = 0; i < npore; i++) ngas += phase[i] == PN_GAS, nfill += phase[i] == PN_FILLING;
    fprintf(s->series, "%.9g,%.9g,%" PetscInt_FMT ",%" PetscInt_FMT ",%.9g,%" PetscInt_FMT ",%" PetscInt_FMT ",%.9g\n", DpCouplerSceneTime(dp), p[s->injector], ngas, nfill, V, dp->nbroken,
            s->entered, W + O - s->brine0);
    fflush(s->series);
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "  gas: p_g %.5g Pa, %" PetscInt_FMT " gas pores, %" PetscInt_FMT " filling, %" PetscInt_FMT " entered, %" PetscInt_FMT " bursts capped%s\n", p[s->injector], ngas,
                          nfill, s->entered, s->capped, s->breakthrough ? ", BREAKTHROUGH at a drained side" : ""));
  }
  PetscFunctionReturn(0);
}

static PetscInt root_of(PetscInt *parent, PetscInt i)
{
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

/* Branches: the separate gas paths that cross a circle of radius R0 around
 * the injector, i.e. the connected parts of the gas beyond it. */
static PetscErrorCode count_branches(DpCoupler dp, const GasInjection *s, double R0, PetscInt *branches)
{
  const PnPhase *phase;
  const double  *node;
  PetscInt       npore, nthroat, *parent;
  const double  *c;

  PetscFunctionBeginUser;
  PetscCall(PnNetworkGetPhases(dp->net, &phase));
  PetscCall(PnNetworkGetSizes(dp->net, &npore, &nthroat));
  PetscCall(PnNetworkGetPoreNodes(dp->net, &node));
  c = &node[2 * s->injector];
  PetscCall(PetscMalloc1(npore, &parent));
  for (PetscInt i = 0; i < npore; i++) parent[i] = i;
#define BEYOND(i) (phase[i] == PN_GAS && PetscSqr(node[2 * (i)] - c[0]) + PetscSqr(node[2 * (i) + 1] - c[1]) >= R0 * R0)
  for (PetscInt t = 0; t < nthroat; t++) {
    PetscInt p, q;
    PetscCall(PnNetworkGetThroatPores(dp->net, t, &p, &q));
    if (q >= 0 && BEYOND(p) && BEYOND(q)) parent[root_of(parent, p)] = root_of(parent, q);
  }
  *branches = 0;
  for (PetscInt i = 0; i < npore; i++)
    if (BEYOND(i) && root_of(parent, i) == i) (*branches)++;
#undef BEYOND
  PetscCall(PetscFree(parent));
  PetscFunctionReturn(0);
}

/* Shape of the invaded region: principal axes of the second moment of the
 * invaded pores' centres (a borehole's own pores left out); and its
 * branches. */
static PetscErrorCode finish(DpCoupler dp, void *ctx)
{
  GasInjection *s = (GasInjection *)ctx;

  PetscFunctionBeginUser;
  if (dp->rank == 0) {
    const PnPhase *phase;
    const double  *node;
    PetscInt       npore, n = 0, invaded_pores, branches = 0, broken = dp->nbroken - s->broken0, through_broken, through_unbonded;
    double         mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0, l1, l2, angle, moved = 0;
    PetscBool     *invaded;
    PetscCall(PnNetworkGetPhases(dp->net, &phase));
    PetscCall(PnNetworkGetSizes(dp->net, &npore, NULL));
    PetscCall(PnNetworkGetPoreNodes(dp->net, &node));
    PetscCall(PetscMalloc1(npore, &invaded));
    /* the gas the injection put there: beyond a borehole, whose pores
     * started as gas */
    for (PetscInt i = 0; i < npore; i++) {
      const double r2 = PetscSqr(node[2 * i] - node[2 * s->injector]) + PetscSqr(node[2 * i + 1] - node[2 * s->injector + 1]);
      invaded[i]      = phase[i] == PN_GAS && (s->cavity == 0 || r2 > PetscSqr(borehole_radius(dp, s))) ? PETSC_TRUE : PETSC_FALSE;
      if (invaded[i]) mx += node[2 * i], my += node[2 * i + 1], n++;
    }
    invaded_pores = s->cavity > 0 ? n : n - 1; /* without a borehole, less the injector pore */
    mx /= PetscMax(n, 1);
    my /= PetscMax(n, 1);
    for (PetscInt i = 0; i < npore; i++)
      if (invaded[i]) {
        const double dx = node[2 * i] - mx, dy = node[2 * i + 1] - my;
        sxx += dx * dx, syy += dy * dy, sxy += dx * dy;
      }
    l1    = 0.5 * (sxx + syy) + sqrt(0.25 * PetscSqr(sxx - syy) + sxy * sxy);
    l2    = 0.5 * (sxx + syy) - sqrt(0.25 * PetscSqr(sxx - syy) + sxy * sxy);
    angle = 90 - fabs(atan2(2 * sxy, sxx - syy) * 0.5 * 180 / M_PI); /* of the major axis from vertical */
    PetscCall(count_branches(dp, s, borehole_radius(dp, s) + 3 * (dp->rmin + dp->rmax), &branches)); /* beyond the borehole */
    PetscCall(count_gas_throats(dp, invaded, &through_broken, &through_unbonded));
    PetscCall(PetscFree(invaded));
    {
      /* less the sample's mean translation (two servo walls let it drift) */
      double ux = 0, uy = 0;
      for (PetscInt i = 0; i < dp->ngrain; i++) ux += dp->disk[i].x - s->xy0[2 * i], uy += dp->disk[i].y - s->xy0[2 * i + 1];
      ux /= dp->ngrain, uy /= dp->ngrain;
      for (PetscInt i = 0; i < dp->ngrain; i++) moved += hypot(dp->disk[i].x - s->xy0[2 * i] - ux, dp->disk[i].y - s->xy0[2 * i + 1] - uy);
      moved /= dp->ngrain * (dp->rmin + dp->rmax);
    }
    fclose(s->series);
    s->series = NULL;
    PetscCall(PetscFree(s->xy0));
    PetscCall(PetscPrintf(PETSC_COMM_SELF,
                          "axis_angle_deg=%.4g aspect_ratio=%.4g branches=%" PetscInt_FMT " broken_bonds=%" PetscInt_FMT " invaded_pores=%" PetscInt_FMT
                          " breakthrough=%d entered=%" PetscInt_FMT " bonds_per_pore=%.4g displacement_over_d=%.4g bond_opened_fraction=%.4g brine_balance=%.3g capped_bursts=%" PetscInt_FMT "\n",
                          angle, l2 > 0 ? sqrt(l1 / l2) : INFINITY, branches, broken, invaded_pores, s->breakthrough ? 1 : 0, s->entered,
                          invaded_pores > 0 ? (double)broken / invaded_pores : 0.0, moved,
                          through_broken + through_unbonded ? (double)through_broken / (through_broken + through_unbonded) : 0.0, s->brine_error, s->capped));
  }
  PetscFunctionReturn(0);
}

/* The state is plain but for the grain centres at the start and the
 * series file, which is cut back to where it stood at the checkpoint. */
static PetscErrorCode checkpoint(DpCoupler dp, void *ctx, hid_t g)
{
  GasInjection *s = (GasInjection *)ctx;

  PetscFunctionBeginUser;
  PetscCall(DpCheckpointWriteBlob(g, "state", s, sizeof(*s)));
  PetscCall(DpCheckpointWriteBlob(g, "xy0", s->xy0, 2 * sizeof(double) * (size_t)dp->ngrain));
  PetscCall(DpSeriesCheckpoint(g, "series_bytes", s->series));
  PetscFunctionReturn(0);
}

static PetscErrorCode restore(DpCoupler dp, void *ctx, hid_t g)
{
  GasInjection *s = (GasInjection *)ctx;
  GasInjection  saved;
  char          path[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  PetscCall(DpCheckpointReadBlob(g, "state", &saved, sizeof(saved)));
  PetscCheck(saved.rate_mode == s->rate_mode && saved.rate == s->rate && saved.p_hold == s->p_hold && saved.p_ref == s->p_ref && saved.burst_cap == s->burst_cap &&
               saved.drained_all == s->drained_all && saved.at[0] == s->at[0] && saved.at[1] == s->at[1] && saved.cavity == s->cavity,
             PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP,
             "-dempore_restart: the checkpoint's gas options (-gas_mode, -gas_rate, -gas_pressure, -gas_reference_pressure, -gas_burst_cap, -gas_drained_all, -gas_injector, "
             "-gas_injector_radius) differ from these");
  *s = saved;
  PetscCall(PetscMalloc1(2 * dp->ngrain, &s->xy0));
  PetscCall(DpCheckpointReadBlob(g, "xy0", s->xy0, 2 * sizeof(double) * (size_t)dp->ngrain));
  PetscCall(DpOutputPath(dp, "gas_series.csv", path));
  PetscCall(DpSeriesRestore(g, "series_bytes", path, &s->series));
  PetscFunctionReturn(0);
}

const DpScene DpSceneGasInjection = {"gas-injection", "gas injected into the brine-saturated bonded sample: fracturing or capillary invasion", sizeof(GasInjection),
                                     set_from_options, start, report, finish, before_solve, checkpoint, restore};
