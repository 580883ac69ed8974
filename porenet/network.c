/* The PnNetwork object: inputs, options, set-up and the update that keeps
 * pore identities across grain motion. */
#include <stdlib.h>

#include "porenet_impl.h"

const char *const PnSideNames[] = {"xmin", "xmax", "ymin", "ymax"};

PetscLogEvent PN_EVENT_TRIANGULATE, PN_EVENT_UPDATE, PN_EVENT_GEOMETRY, PN_EVENT_ASSEMBLE, PN_EVENT_SOLVE, PN_EVENT_FORCES, PN_EVENT_FACTOR_BUILD, PN_EVENT_FACTOR_FOLLOW;

static PetscErrorCode register_events(void)
{
  static PetscBool done = PETSC_FALSE;
  PetscClassId     id;

  PetscFunctionBeginUser;
  if (done) PetscFunctionReturn(0);
  PetscCall(PetscClassIdRegister("PoreNetwork", &id));
  PetscCall(PetscLogEventRegister("PnTriangulate", id, &PN_EVENT_TRIANGULATE));
  PetscCall(PetscLogEventRegister("PnUpdate", id, &PN_EVENT_UPDATE));
  PetscCall(PetscLogEventRegister("PnGeometry", id, &PN_EVENT_GEOMETRY));
  PetscCall(PetscLogEventRegister("PnAssemble", id, &PN_EVENT_ASSEMBLE));
  PetscCall(PetscLogEventRegister("PnSolve", id, &PN_EVENT_SOLVE));
  PetscCall(PetscLogEventRegister("PnForces", id, &PN_EVENT_FORCES));
  PetscCall(PetscLogEventRegister("PnFactorBuild", id, &PN_EVENT_FACTOR_BUILD));
  PetscCall(PetscLogEventRegister("PnFactorFollow", id, &PN_EVENT_FACTOR_FOLLOW));
  done = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkCreate(PnNetwork *net)
{
  PnNetwork n;

  PetscFunctionBeginUser;
  PetscCall(register_events());
  PetscCall(PetscNew(&n));
  n->mu                   = 1.0e-3; /* brine near 20 C */
  n->Kf                   = 2.2e9;
  n->h                    = 0;      /* 0: one mean grain diameter */
  n->cpar.residual_factor = 0.1;
  n->cpar.min_gap         = 0;
  n->update_tol           = 1e-2;
  n->hull_max_gap         = 1.0;
  n->hull_sliver          = 1e-2;
  n->outer_regions        = PETSC_FALSE;
  n->cap                  = (PnCapillaryParams){.surface_tension = 0.072, .contact_angle = 0};
  n->gas_amount           = -1;
  n->split_sweeps         = 4;
  PetscCall(PnEntryLawFind("young-laplace", &n->entry_law));
  n->pc_reuse_max         = PETSC_DECIDE;
  n->true_residual_check  = PETSC_TRUE;
  n->factor_tol           = 0.1;
  PetscCall(PnConductanceModelFind("aperture", &n->model));
  PetscCall(KSPCreate(PETSC_COMM_SELF, &n->ksp));
  PetscCall(KSPSetType(n->ksp, KSPCG));
  PetscCall(KSPSetNormType(n->ksp, KSP_NORM_UNPRECONDITIONED));
  /* no divergence test: a warm start after a rebuild can be far off */
  PetscCall(KSPSetTolerances(n->ksp, 1e-10, 1e-300, PETSC_MAX_REAL, 10000));
  PetscCall(KSPSetInitialGuessNonzero(n->ksp, PETSC_TRUE));
  {
    PC pc;
    PetscCall(KSPGetPC(n->ksp, &pc));
    PetscCall(PCSetType(pc, PCHYPRE)); /* BoomerAMG: GAMG needed 20x more iterations here */
  }
  *net = n;
  PetscFunctionReturn(0);
}

static PetscErrorCode free_geometry(PnNetwork net)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree4(net->pore_area, net->pore_volume, net->pore_node, net->pore_swept));
  PetscCall(PetscFree5(net->throat_gap, net->throat_length, net->throat_cond, net->throat_dir, net->throat_angle));
  PetscCall(PetscFree(net->corner_force));
  PetscCall(PetscFree(net->leak));
  net->nleak = net->nleak_max = 0;
  PetscCall(PetscFree(net->corner_dswept));
  PetscCall(PetscFree3(net->split_p, net->split_dV, net->split_work));
  net->dswept_valid = net->split_valid = PETSC_FALSE;
  PetscCall(PetscFree4(net->exterior_force, net->hull_in, net->exterior_area, net->hull_throat));
  net->nhull = 0;
  PetscFunctionReturn(0);
}

static PetscErrorCode alloc_geometry(PnNetwork net)
{
  PetscFunctionBeginUser;
  PetscCall(PetscMalloc4(net->npore + 1, &net->pore_area, net->npore + 1, &net->pore_volume, 2 * net->npore + 1, &net->pore_node, net->npore + 1, &net->pore_swept));
  PetscCall(PetscMalloc5(net->nthroat + 1, &net->throat_gap, net->nthroat + 1, &net->throat_length, net->nthroat + 1, &net->throat_cond,
                         2 * net->nthroat + 1, &net->throat_dir, net->nthroat + 1, &net->throat_angle));
  PetscCall(PetscMalloc1(2 * net->ncorner + 1, &net->corner_force));
  PetscCall(PetscMalloc4(4 * net->nthroat + 1, &net->exterior_force, net->ngrain + 1, &net->hull_in, 2 * net->nthroat + 1, &net->exterior_area, net->nthroat + 1, &net->hull_throat));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkDestroy(PnNetwork *net)
{
  PetscFunctionBeginUser;
  if (!*net) PetscFunctionReturn(0);
  PetscCall(PnNetworkFreeSolver(*net));
  PetscCall(KSPDestroy(&(*net)->ksp));
  PetscCall(PnFactorDestroy(&(*net)->factor));
  PetscCall(free_geometry(*net));
  PetscCall(PnNetworkFreeTopology(*net));
  PetscCall(PetscFree((*net)->suspect));
  PetscCall(PetscFree((*net)->pressure));
  PetscCall(PetscFree((*net)->phase));
  PetscCall(PetscFree2((*net)->fill_volume, (*net)->fill_capillary));
  PetscCall(PetscFree((*net)->pore_origin));
  PetscCall(PetscFree((*net)->volume_prev));
  PetscCall(PetscFree((*net)->stored_prev));
  PetscCall(PetscFree((*net)->grain));
  PetscCall(PetscFree((*net)->bond));
  PetscCall(PetscFree((*net)->bond_slot));
  PetscCall(PetscFree(*net));
  PetscFunctionReturn(0);
}

static PetscErrorCode check_disks(PetscInt n, const PnDisk *d)
{
  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < n; i++) {
    /* C's isfinite and isnormal are inline, and this runs on every disk
     * every coupling step. A subnormal coordinate is finite; a subnormal
     * radius would square to zero. */
    PetscCheck(isfinite(d[i].x), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "disk %" PetscInt_FMT ": x = %g is not finite", i, d[i].x);
    PetscCheck(isfinite(d[i].y), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "disk %" PetscInt_FMT ": y = %g is not finite", i, d[i].y);
    PetscCheck(isnormal(d[i].r) && d[i].r > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "disk %" PetscInt_FMT ": radius %g is not positive and finite", i, d[i].r);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetDisks(PnNetwork net, PetscInt n, const PnDisk *disks)
{
  PetscFunctionBeginUser;
  PetscCheck(!net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "disks are set before PnNetworkSetUp(); move them with PnNetworkUpdate()");
  PetscCall(check_disks(n, disks));
  PetscCall(PetscFree(net->grain));
  PetscCall(PetscMalloc1(n + 1, &net->grain));
  PetscCall(PetscArraycpy(net->grain, disks, n));
  net->ngrain = n;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetBox(PnNetwork net, const double box[4])
{
  PetscFunctionBeginUser;
  PetscCheck(box[1] > box[0] && box[3] > box[2], PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "box [%g, %g] x [%g, %g] is empty", box[0], box[1], box[2],
             box[3]);
  PetscCall(PetscArraycpy(net->box, box, 4));
  net->box_set = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetBoundary(PnNetwork net, PnSide side, PnBCType type, double pressure)
{
  PetscFunctionBeginUser;
  PetscCheck(side >= 0 && side < PN_NSIDES, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "no box side %d", (int)side);
  PetscCheck(type == PN_BC_NOFLOW || PetscIsNormalReal(pressure) || pressure == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "boundary pressure on %s is not finite", PnSideNames[side]);
  net->bc_type[side]     = type;
  net->bc_pressure[side] = type == PN_BC_PRESSURE ? pressure : 0;
  net->pc_age            = PN_PC_STALE; /* a new operator: no reuse */
  PetscFunctionReturn(0);
}

typedef struct {
  PnBond   bond;
  PetscInt input;
} InputBond;

static int compare_bonds(const void *pa, const void *pb)
{
  const PnBond *a = &((const InputBond *)pa)->bond, *b = &((const InputBond *)pb)->bond;
  if (a->a != b->a) return a->a < b->a ? -1 : 1;
  return (a->b > b->b) - (a->b < b->b);
}

/* Bonds are kept sorted by grain pair for lookup from throats; bond_slot
 * maps the caller's order onto them for PnNetworkSetBondStates(). */
PetscErrorCode PnNetworkSetBonds(PnNetwork net, PetscInt n, const PnBond *bonds)
{
  InputBond *s;

  PetscFunctionBeginUser;
  PetscCheck(!net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "bonds are set before PnNetworkSetUp(); change their state with PnNetworkSetBondStates()");
  PetscCall(PetscMalloc1(n + 1, &s));
  for (PetscInt i = 0; i < n; i++) {
    PetscCheck(bonds[i].a >= 0 && bonds[i].b >= 0 && bonds[i].a != bonds[i].b, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "bond %" PetscInt_FMT " joins grains %" PetscInt_FMT " and %" PetscInt_FMT, i, bonds[i].a, bonds[i].b);
    s[i].bond = (PnBond){PetscMin(bonds[i].a, bonds[i].b), PetscMax(bonds[i].a, bonds[i].b), bonds[i].intact ? PETSC_TRUE : PETSC_FALSE};
    s[i].input = i;
  }
  qsort(s, (size_t)n, sizeof(*s), compare_bonds);
  for (PetscInt i = 1; i < n; i++)
    if (!compare_bonds(&s[i], &s[i - 1])) {
      PetscInt a = s[i].bond.a, b = s[i].bond.b;
      PetscCall(PetscFree(s));
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "grains %" PetscInt_FMT " and %" PetscInt_FMT " are bonded twice", a, b);
    }
  PetscCall(PetscFree(net->bond));
  PetscCall(PetscFree(net->bond_slot));
  PetscCall(PetscMalloc1(n + 1, &net->bond));
  PetscCall(PetscMalloc1(n + 1, &net->bond_slot));
  for (PetscInt i = 0; i < n; i++) {
    net->bond[i]               = s[i].bond;
    net->bond_slot[s[i].input] = i;
  }
  net->nbond = n;
  PetscCall(PetscFree(s));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetBondStates(PnNetwork net, const PetscBool *intact)
{
  PetscBool changed = PETSC_FALSE;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < net->nbond; i++) {
    PnBond         *b   = &net->bond[net->bond_slot[i]];
    const PetscBool now = intact[i] ? PETSC_TRUE : PETSC_FALSE;
    if (b->intact != now) b->intact = now, changed = PETSC_TRUE;
  }
  /* a coupler hands the states over every interval; most intervals no
   * bond breaks, and the update has just refreshed the conductances */
  if (net->setup && changed) PetscCall(PnNetworkRefreshConductances(net));
  PetscFunctionReturn(0);
}

/* Fluid, thickness and model parameters reach the conductances (and h the
 * volumes, whose history scales with them) at once when set up. */
static PetscErrorCode apply_parameters(PnNetwork net)
{
  PetscFunctionBeginUser;
  net->pc_age = PN_PC_STALE;
  if (!net->setup) PetscFunctionReturn(0);
  if (net->cpar.thickness != net->h)
    for (PetscInt i = 0; i < net->npore; i++) {
      net->volume_prev[i] *= net->h / net->cpar.thickness;
      net->stored_prev[i] *= net->h / net->cpar.thickness;
      if (net->split_valid) net->split_dV[i] *= net->h / net->cpar.thickness;
    }
  net->cpar.thickness = net->h;
  net->cpar.viscosity = net->mu;
  PetscCall(PnNetworkComputeGeometry(net));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetThickness(PnNetwork net, double h)
{
  PetscFunctionBeginUser;
  PetscCheck(h > 0 && PetscIsNormalReal(h), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "thickness %g must be positive", h);
  net->h = h;
  PetscCall(apply_parameters(net));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetFluid(PnNetwork net, double viscosity, double bulk_modulus)
{
  PetscFunctionBeginUser;
  PetscCheck(viscosity > 0 && PetscIsNormalReal(viscosity), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "viscosity %g must be positive", viscosity);
  PetscCheck(bulk_modulus > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "bulk modulus %g must be positive (infinite: incompressible)", bulk_modulus);
  net->mu = viscosity;
  net->Kf = bulk_modulus;
  PetscCall(apply_parameters(net));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetFluid(PnNetwork net, double *viscosity, double *bulk_modulus)
{
  PetscFunctionBeginUser;
  if (viscosity) *viscosity = net->mu;
  if (bulk_modulus) *bulk_modulus = net->Kf;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetConductanceModel(PnNetwork net, const char *name)
{
  PetscFunctionBeginUser;
  PetscCall(PnConductanceModelFind(name, &net->model));
  PetscCall(apply_parameters(net));
  PetscFunctionReturn(0);
}

static PetscErrorCode parse_boundary(PnNetwork net, PnSide side, const char *value)
{
  PetscBool noflow;
  char     *end;
  double    p;

  PetscFunctionBeginUser;
  PetscCall(PetscStrcasecmp(value, "noflow", &noflow));
  if (noflow) PetscCall(PnNetworkSetBoundary(net, side, PN_BC_NOFLOW, 0));
  else {
    p = strtod(value, &end);
    PetscCheck(end != value && *end == '\0', PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
               "-porenet_bc_%s: expected 'noflow' or a pressure in Pa, got '%s'", PnSideNames[side], value);
    PetscCall(PnNetworkSetBoundary(net, side, PN_BC_PRESSURE, p));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetFromOptions(PnNetwork net)
{
  char      model[64], bc[64];
  double    box[4];
  PetscInt  nbox = 4;
  PetscBool set, follow;
  double    mu = net->mu, Kf = net->Kf, h = net->h;

  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(model, net->model->name, sizeof(model)));
  PetscCall(PetscArraycpy(box, net->box, 4));
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "Pore network (porenet)", NULL);
  PetscCall(PetscOptionsReal("-porenet_thickness", "Out-of-plane thickness h (m); default one mean grain diameter", NULL, h, &h, &set));
  if (set) PetscCall(PnNetworkSetThickness(net, h));
  PetscCall(PetscOptionsReal("-porenet_viscosity", "Brine viscosity mu (Pa s)", NULL, mu, &mu, NULL));
  PetscCall(PetscOptionsReal("-porenet_bulk_modulus", "Brine bulk modulus K_f (Pa); inf for incompressible", NULL, Kf, &Kf, NULL));
  PetscCall(PnNetworkSetFluid(net, mu, Kf));
  PetscCall(PetscOptionsString("-porenet_conductance", "Throat conductance model: aperture, bond-gated", NULL, model, model, sizeof(model), NULL));
  PetscCall(PnNetworkSetConductanceModel(net, model));
  PetscCall(PetscOptionsReal("-porenet_residual_aperture", "aperture conductance and young-laplace-virtual entry: virtual aperture of touching disks, a_res = beta * r_harmonic (beta)", NULL,
                             net->cpar.residual_factor, &net->cpar.residual_factor, NULL));
  PetscCheck(net->cpar.residual_factor >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-porenet_residual_aperture must be >= 0");
  PetscCall(PetscOptionsReal("-porenet_min_gap", "bond-gated conductance and young-laplace entry: smallest gap w_min (m) of an open throat", NULL, net->cpar.min_gap, &net->cpar.min_gap,
                             NULL));
  PetscCall(PetscOptionsRealArray("-porenet_box", "Domain xmin,xmax,ymin,ymax (m); default the pack's box", NULL, box, &nbox, &set));
  if (set) {
    PetscCheck(nbox == 4, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-porenet_box needs four numbers xmin,xmax,ymin,ymax, got %" PetscInt_FMT, nbox);
    PetscCall(PnNetworkSetBox(net, box));
  }
  for (int s = 0; s < PN_NSIDES; s++) {
    char key[32], help[96];
    PetscCall(PetscSNPrintf(key, sizeof(key), "-porenet_bc_%s", PnSideNames[s]));
    PetscCall(PetscSNPrintf(help, sizeof(help), "Boundary on %s: noflow, or a fixed pressure (Pa)", PnSideNames[s]));
    PetscCall(PetscOptionsString(key, help, NULL, "noflow", bc, sizeof(bc), &set));
    if (set) PetscCall(parse_boundary(net, (PnSide)s, bc));
  }
  PetscCall(PetscOptionsReal("-porenet_update_tol", "Tolerated violation of the local power test, / r_mean^2, before a repair (an inverted cell always needs one)", NULL, net->update_tol,
                             &net->update_tol, NULL));
  {
    char      law[64] = "young-laplace";
    PetscBool set;
    double    theta = net->cap.contact_angle * 180 / PETSC_PI;
    PetscCall(PetscOptionsReal("-porenet_surface_tension", "Two fluids: gas/brine surface tension gamma (N/m)", NULL, net->cap.surface_tension, &net->cap.surface_tension, NULL));
    PetscCall(PetscOptionsReal("-porenet_contact_angle", "Two fluids: contact angle through the brine (degrees)", NULL, theta, &theta, NULL));
    PetscCall(PetscOptionsString("-porenet_entry_law", "Two fluids: capillary entry-pressure law", PnEntryLawNames(), law, law, sizeof(law), &set));
    if (set) PetscCall(PnEntryLawFind(law, &net->entry_law));
    PetscCall(PnNetworkSetCapillary(net, net->cap.surface_tension, theta * PETSC_PI / 180));
  }
  PetscCall(PetscOptionsInt("-porenet_split_sweeps", "Undrained split of a coupling: point-implicit symmetric Gauss-Seidel sweeps per DEM step", NULL, net->split_sweeps, &net->split_sweeps, NULL));
  PetscCheck(net->split_sweeps >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-porenet_split_sweeps %" PetscInt_FMT " must be at least 1", net->split_sweeps);
  PetscCall(PetscOptionsBool("-porenet_outer_regions", "The hull pores also hold the fluid between the hull and the box (experimental: its share changes in jumps when the hull changes, which was measured to destabilise a coupled run)", NULL, net->outer_regions,
                             &net->outer_regions, NULL));
  PetscCall(PetscOptionsReal("-porenet_hull_max_gap", "Peel hull cells whose hull throat is wider than this many mean diameters", NULL,
                             net->hull_max_gap, &net->hull_max_gap, NULL));
  PetscCall(PetscOptionsReal("-porenet_hull_sliver", "Peel hull triangles whose third grain lies within this many mean radii of their hull edge (rows along a flat wall); 0: none", NULL,
                             net->hull_sliver, &net->hull_sliver, NULL));
  PetscCall(PetscOptionsInt("-porenet_pc_reuse", "Reuse the preconditioner for at most this many solves (rebuilt sooner when reuse stops paying, and when the pores are renumbered); -1: a factorisation until it stops paying, others 10", NULL,
                            net->pc_reuse_max, &net->pc_reuse_max, NULL));
  {
    PetscBool pc_type;
    follow = net->factor ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(PetscOptionsBool("-porenet_factor_updates",
                               "Precondition CG with a CHOLMOD factor that follows the matrix by rank updates where a conductance or a row sum moved far from it (instead of -pc_type)", NULL, follow, &follow, NULL));
    PetscCall(PetscOptionsReal("-porenet_factor_update_tol", "With -porenet_factor_updates: a term that moved by more than this fraction is updated in the factor (CG's condition number stays below (1+tol)/(1-tol))", NULL,
                               net->factor_tol, &net->factor_tol, NULL));
    PetscCheck(net->factor_tol > 0 && net->factor_tol < 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-porenet_factor_update_tol %g must lie between 0 and 1", net->factor_tol);
    PetscCall(PetscOptionsHasName(NULL, NULL, "-pc_type", &pc_type));
    PetscCheck(!(follow && pc_type), PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP, "-porenet_factor_updates chooses the preconditioner: drop -pc_type");
    PetscCheck(follow || !net->factor, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "-porenet_factor_updates cannot be turned off on a network that uses it");
  }
  PetscOptionsEnd();
  PetscCheck(net->hull_max_gap > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-porenet_hull_max_gap must be positive");
  PetscCheck(net->hull_sliver >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-porenet_hull_sliver must be >= 0");
  PetscCheck(net->pc_reuse_max >= 0 || net->pc_reuse_max == PETSC_DECIDE, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-porenet_pc_reuse %" PetscInt_FMT " must be >= 0, or -1 to decide",
             net->pc_reuse_max);
  PetscCheck(net->update_tol >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-porenet_update_tol must be >= 0");
  PetscCheck(net->cpar.min_gap >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-porenet_min_gap must be >= 0");
  PetscCall(apply_parameters(net));
  PetscCall(KSPSetFromOptions(net->ksp));
  if (follow && !net->factor) PetscCall(PnNetworkUseFactorUpdates(net)); /* the KSP has read its own options */
  {
    /* the unpreconditioned norm is CG's; other methods keep their own
     * unless -ksp_norm_type says otherwise */
    PetscBool cg, norm_set;
    PetscCall(PetscObjectTypeCompare((PetscObject)net->ksp, KSPCG, &cg));
    PetscCall(PetscOptionsHasName(NULL, NULL, "-ksp_norm_type", &norm_set));
    if (!cg && !norm_set) PetscCall(KSPSetNormType(net->ksp, KSP_NORM_DEFAULT));
  }
  {
    /* A direct solve (-ksp_type preonly) cannot start from a guess, and
     * with a stale factor it would return a wrong answer with nothing to
     * notice it: never reuse its preconditioner. */
    PetscBool preonly;
    PetscCall(PetscObjectTypeCompare((PetscObject)net->ksp, KSPPREONLY, &preonly));
    net->true_residual_check = preonly ? PETSC_FALSE : PETSC_TRUE;
    if (preonly) {
      PetscCall(KSPSetInitialGuessNonzero(net->ksp, PETSC_FALSE));
      net->pc_reuse_max       = 0;
      net->cholmod_simplicial = PETSC_FALSE;
    } else {
      /* A CHOLMOD factor reused as a Krylov method's preconditioner is
       * simplicial unless -mat_cholmod_factor says otherwise: left to
       * choose, CHOLMOD turns supernodal at about 1e4 pores, and
       * these networks' supernodes are so small that its triangular
       * solves, most of a reused factor's cost, run about twice as slowly
       * (PCApply at 2e5 pores 19.3 against 10.1 ms in porenet_bench, at
       * 5e3 lattice grains 0.71 against 0.26 ms in dempore). Its
       * factorisations, rarer, take 1.1 (2e5 pores) to about 2 (2e6,
       * factor.c's measurement) times as long. A direct solve (preonly) is all factorisation and keeps
       * CHOLMOD's choice. The option is set only while this network's
       * preconditioner is built (solve.c), so that it reaches no other
       * solver. */
      PC            pc;
      MatSolverType type = NULL;
      PetscBool     cholesky, cholmod = PETSC_FALSE, given = PETSC_FALSE;
      PetscCall(KSPGetPC(net->ksp, &pc));
      PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCCHOLESKY, &cholesky));
      if (cholesky) PetscCall(PCFactorGetMatSolverType(pc, &type));
      if (type) PetscCall(PetscStrcasecmp(type, MATSOLVERCHOLMOD, &cholmod));
      if (cholmod) PetscCall(PetscOptionsHasName(NULL, NULL, "-mat_cholmod_factor", &given));
      net->cholmod_simplicial = cholmod && !given ? PETSC_TRUE : PETSC_FALSE;
    }
  }
  PetscFunctionReturn(0);
}

/* Removes the cells marked in drop; the throats are left to rebuild
 * (PnNetworkBuildThroats). */
static PetscErrorCode remove_cells(PnNetwork net, const PetscBool *drop)
{
  PetscInt np = 0, nc = 0;

  PetscFunctionBeginUser;
  for (PetscInt p = 0; p < net->npore; p++) {
    const PetscInt s = net->cell_ptr[p], e = net->cell_ptr[p + 1];
    if (drop[p]) continue;
    net->cell_ptr[np++] = nc;
    for (PetscInt k = s; k < e; k++) net->cell_grain[nc++] = net->cell_grain[k];
  }
  net->cell_ptr[np] = nc;
  net->npore        = np;
  PetscCall(PetscFree(net->throat));
  PetscCall(PetscFree(net->corner_throat_next));
  net->nhull = 0;
  PetscFunctionReturn(0);
}

static int compare_reals(const void *a, const void *b)
{
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Whether the live cell p of hull throat th is a triangle whose third
 * grain lies within hull_sliver mean radii of the throat's line: a row of
 * grains along a flat wall, which qhull joins in cells of about no area.
 * Such a cell holds no pore space (its middle grain fills it), and the
 * slightest motion of that grain toward the wall inverts it: the update
 * then drops it, and the new matrix pattern costs a fresh factorisation. */
static PetscBool hull_sliver(const PnNetwork net, PetscInt p, const PnThroat *th)
{
  const PetscInt s = net->cell_ptr[p];
  const PnDisk  *a = &net->grain[th->a], *b = &net->grain[th->b], *c = NULL;
  if (net->cell_ptr[p + 1] - s != 3) return PETSC_FALSE;
  for (PetscInt k = s; k < s + 3; k++)
    if (net->cell_grain[k] != th->a && net->cell_grain[k] != th->b) c = &net->grain[net->cell_grain[k]];
  return PetscAbsReal(PnOrientation(a, b, c)) < net->hull_sliver * net->r_mean * PetscSqrtReal(PetscSqr(b->x - a->x) + PetscSqr(b->y - a->y)) ? PETSC_TRUE : PETSC_FALSE;
}

/* The convex hull of a random pack bridges the dents of its boundary with
 * long, thin cells whose hull throats are wider than any throat inside a
 * pack; as slots they would carry more flow than the rest of the sample.
 * Peel such cells and hull slivers, layer by layer (a cell's other throats
 * become hull throats when it goes), so the boundary of the network
 * follows the grains.
 * Returns the number of cells removed; the throats are left to rebuild. */
static PetscErrorCode peel_hull(PnNetwork net, PetscInt *removed)
{
  double     max_gap = net->hull_max_gap * 2 * net->r_mean;
  PetscBool *drop, *queued;
  PetscInt  *queue, nq = 0;

  PetscFunctionBeginUser;
  *removed = 0;
  /* A dilute pack has hull throats as wide as its others and keeps them:
   * only hull throats far wider than the typical (median) throat inside
   * are artefacts. */
  {
    double  *gap;
    PetscInt n = 0;
    PetscCall(PetscMalloc1(net->nthroat + 1, &gap));
    for (PetscInt t = 0; t < net->nthroat; t++)
      if (net->throat[t].q >= 0) {
        const PnDisk *a = &net->grain[net->throat[t].a], *b = &net->grain[net->throat[t].b];
        gap[n++]        = PetscSqrtReal(PetscSqr(a->x - b->x) + PetscSqr(a->y - b->y)) - a->r - b->r;
      }
    if (n > 0) {
      /* not PetscSortReal: its quicksort is quadratic on the many equal
       * gaps of a lattice (6 s of a 1e5-grain lattice's first build) */
      qsort(gap, (size_t)n, sizeof(*gap), compare_reals);
      max_gap = PetscMax(max_gap, 4 * gap[n / 2]);
    }
    PetscCall(PetscFree(gap));
  }
  PetscCall(PetscCalloc2(net->npore + 1, &drop, net->nthroat + 1, &queued));
  PetscCall(PetscMalloc1(net->nthroat + 1, &queue));
  for (PetscInt t = 0; t < net->nthroat; t++)
    if (net->throat[t].q < 0) {
      queue[nq++] = t;
      queued[t]   = PETSC_TRUE;
    }
  while (nq > 0) {
    const PnThroat *th = &net->throat[queue[--nq]];
    const PnDisk   *a = &net->grain[th->a], *b = &net->grain[th->b];
    /* the live cell of a hull throat: p, or q once p has been peeled */
    const PetscInt  p = drop[th->p] ? th->q : th->p;
    if (p < 0 || drop[p] || (PetscSqrtReal(PetscSqr(a->x - b->x) + PetscSqr(a->y - b->y)) - a->r - b->r <= max_gap && !hull_sliver(net, p, th))) continue;
    if (*removed + 1 >= net->npore) break; /* keep at least one cell */
    drop[p] = PETSC_TRUE;
    (*removed)++;
    for (PetscInt c = net->cell_ptr[p]; c < net->cell_ptr[p + 1]; c++) {
      const PetscInt t = net->corner_throat_next[c];
      if (net->throat[t].q >= 0 && !queued[t]) { /* now on the hull of the other cell */
        queue[nq++] = t;
        queued[t]   = PETSC_TRUE;
      }
    }
  }
  if (*removed) PetscCall(remove_cells(net, drop));
  PetscCall(PetscFree(queue));
  PetscCall(PetscFree2(drop, queued));
  PetscFunctionReturn(0);
}

static PetscErrorCode check_in_box(PnNetwork net, const PnDisk *disks)
{
  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < net->ngrain; i++) {
    const PnDisk *d = &disks[i];
    PetscCheck(d->x >= net->box[0] && d->x <= net->box[1] && d->y >= net->box[2] && d->y <= net->box[3], PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "disk %" PetscInt_FMT " at (%g, %g) has its centre outside the box [%g, %g] x [%g, %g]", i, d->x, d->y, net->box[0], net->box[1], net->box[2],
               net->box[3]);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkFinishTopology(PnNetwork net, PetscBool keep_pc, PetscInt nflips, const PetscInt *flipped_pairs)
{
  PetscFunctionBeginUser;
  if (net->pore_area && net->geometry_size[0] == net->npore && net->geometry_size[1] == net->nthroat && net->geometry_size[2] == net->ncorner) {
    /* flips change no count: the arrays serve as they are */
    net->dswept_valid = net->split_valid = PETSC_FALSE;
  } else {
    PetscCall(free_geometry(net));
    PetscCall(alloc_geometry(net));
    net->geometry_size[0] = net->npore;
    net->geometry_size[1] = net->nthroat;
    net->geometry_size[2] = net->ncorner;
  }
  PetscCall(PetscLogEventBegin(PN_EVENT_GEOMETRY, 0, 0, 0, 0));
  PetscCall(PnNetworkComputeGeometry(net));
  PetscCall(PetscLogEventEnd(PN_EVENT_GEOMETRY, 0, 0, 0, 0));
  /* the pattern follows the cells: part of the update's cost */
  PetscCall(PetscLogEventBegin(PN_EVENT_UPDATE, 0, 0, 0, 0));
  PetscCall(PnNetworkBuildMatrixPattern(net, keep_pc, nflips, flipped_pairs));
  PetscCall(PetscLogEventEnd(PN_EVENT_UPDATE, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Topology from scratch: cells, throats, geometry arrays and matrix. */
static PetscErrorCode build_topology(PnNetwork net)
{
  PetscInt removed;

  PetscFunctionBeginUser;
  PetscCall(PnNetworkFreeTopology(net));
  PetscCall(PetscLogEventBegin(PN_EVENT_TRIANGULATE, 0, 0, 0, 0));
  PetscCall(PnTriangulate(net->ngrain, net->grain, &net->npore, &net->cell_ptr, &net->cell_grain));
  PetscCall(PnNetworkBuildThroats(net));
  PetscCall(peel_hull(net, &removed));
  if (removed) PetscCall(PnNetworkBuildThroats(net));
  PetscCall(PetscLogEventEnd(PN_EVENT_TRIANGULATE, 0, 0, 0, 0));
  PetscCall(PnNetworkFinishTopology(net, PETSC_FALSE, 0, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetUpInputs(PnNetwork net)
{
  double rsum = 0;

  PetscFunctionBeginUser;
  PetscCheck(!net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "the network is set up already");
  PetscCheck(net->ngrain >= 3, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "a pore needs at least three disks; the pack has %" PetscInt_FMT, net->ngrain);
  for (PetscInt i = 0; i < net->nbond; i++)
    PetscCheck(net->bond[i].b < net->ngrain, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "bond between grains %" PetscInt_FMT " and %" PetscInt_FMT " names a grain beyond the %" PetscInt_FMT " disks", net->bond[i].a, net->bond[i].b,
               net->ngrain);
  if (!net->box_set) {
    PnPack pack = {net->ngrain, net->grain, PETSC_FALSE, {0, 0, 0, 0}};
    PetscCall(PnPackGetBox(&pack, net->box));
  }
  PetscCall(check_in_box(net, net->grain));
  for (PetscInt i = 0; i < net->ngrain; i++) rsum += net->grain[i].r;
  net->r_mean = rsum / net->ngrain;
  if (net->h <= 0) net->h = 2 * net->r_mean; /* one mean diameter */
  net->cpar.thickness = net->h;
  net->cpar.viscosity = net->mu;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkAllocState(PnNetwork net)
{
  PetscFunctionBeginUser;
  PetscCall(PetscCalloc1(net->npore + 1, &net->pressure));
  PetscCall(PetscCalloc1(net->npore + 1, &net->phase)); /* all brine */
  PetscCall(PetscCalloc2(net->npore + 1, &net->fill_volume, net->npore + 1, &net->fill_capillary));
  PetscCall(PetscMalloc1(net->npore + 1, &net->volume_prev));
  PetscCall(PetscArraycpy(net->volume_prev, net->pore_swept, net->npore));
  PetscCall(PetscCalloc1(net->npore + 1, &net->stored_prev)); /* at zero pressure */
  net->have_volume_prev = PETSC_TRUE;
  net->setup            = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetUp(PnNetwork net)
{
  PetscFunctionBeginUser;
  PetscCall(PnNetworkSetUpInputs(net));
  PetscCall(build_topology(net));
  PetscCall(PnNetworkAllocState(net));
  PetscFunctionReturn(0);
}

/* Pores are identified by their set of grains. */
typedef struct {
  PetscInt key[4]; /* m, then the three smallest grain ids */
  PetscInt pore;
} PoreKey;

static int compare_pore_keys(const void *pa, const void *pb)
{
  const PoreKey *a = pa, *b = pb;
  for (int k = 0; k < 4; k++)
    if (a->key[k] != b->key[k]) return a->key[k] < b->key[k] ? -1 : 1;
  return 0;
}

static void pore_key(const PetscInt *ptr, const PetscInt *grain, PetscInt p, PoreKey *k)
{
  const PetscInt s = ptr[p], m = ptr[p + 1] - s;
  PetscInt       lo[3] = {PETSC_MAX_INT, PETSC_MAX_INT, PETSC_MAX_INT};
  for (PetscInt i = 0; i < m; i++) {
    PetscInt g = grain[s + i];
    if (g < lo[0]) { lo[2] = lo[1]; lo[1] = lo[0]; lo[0] = g; }
    else if (g < lo[1]) { lo[2] = lo[1]; lo[1] = g; }
    else if (g < lo[2]) lo[2] = g;
  }
  k->key[0] = m;
  k->key[1] = lo[0];
  k->key[2] = lo[1];
  k->key[3] = lo[2];
  k->pore   = p;
}

/* Same grains (as sets; both lists are ccw, so a rotation of each other). */
static PetscBool same_cell(const PetscInt *a, const PetscInt *b, PetscInt m)
{
  PetscInt shift;
  for (shift = 0; shift < m && b[shift] != a[0]; shift++) {}
  if (shift == m) return PETSC_FALSE;
  for (PetscInt i = 0; i < m; i++)
    if (a[i] != b[(i + shift) % m]) return PETSC_FALSE;
  return PETSC_TRUE;
}

/* The phases and held brine of remeshed pores pick[0..n): new cells over
 * the space of old ones that held gas G and brine B (volumes, the brine as
 * at zero pressure). Taken in order of their keys, most gas-like first,
 * they are gas while G fills them, one is filling with what is left of G,
 * and the rest are brine; B is shared by the room each leaves for brine.
 * So a remeshed region keeps its brine, has its gas where the gas was, and
 * its brine takes up the region's change of volume as a brine region does.
 * Without room for brine the last pore holds it, filling. p_brine, if
 * given, replaces the pressure of the brine pores; pick is sorted. */
typedef struct {
  double   key;
  PetscInt pore;
} Pick;

static int compare_picks_gas_first(const void *pa, const void *pb)
{
  const Pick *a = pa, *b = pb;
  return (a->key < b->key) - (a->key > b->key);
}

/* Pore i filling, gas fill in it, its meniscus relaxed to the body (none
 * in a pore of no volume). */
static void set_filling(PnNetwork net, PetscInt i, double fill, PnPhase *phase, double *p, double *fill_v, double *fill_e)
{
  phase[i]  = PN_FILLING;
  fill_v[i] = fill;
  fill_e[i] = net->pore_volume[i] > 0 ? PnBodyCapillaryPressure(net, i) : 0;
  p[i]      = net->gas_pressure - fill_e[i];
}

/* Adds what pore i (of the network's present state) holds to the gas and
 * brine of the region it is remeshed into. */
static void held_by(PnNetwork net, PetscInt i, double *gas, double *brine)
{
  *brine += PnBrineHeld(net, i);
  *gas += net->phase[i] == PN_GAS ? net->volume_prev[i] : net->phase[i] == PN_FILLING ? net->fill_volume[i] : 0;
}

static void share_brine(PnNetwork net, Pick *pick, PetscInt n, double G, double B, const double *p_brine, PnPhase *phase, double *p, double *v, double *stored,
                        double *fill_v, double *fill_e)
{
  double   gas = G, space = 0; /* the room left for brine */
  PetscInt filling = -1, first_brine = -1;
  if (n == 0) return;
  qsort(pick, (size_t)n, sizeof(*pick), compare_picks_gas_first);
  for (PetscInt k = 0; k < n; k++) {
    const PetscInt i = pick[k].pore;
    const double   V = net->pore_swept[i];
    v[i] = V;
    stored[i] = fill_v[i] = fill_e[i] = 0;
    if (gas > 0 && V > 0 && gas >= V) {
      phase[i] = PN_GAS;
      p[i]     = net->gas_pressure;
      gas -= V;
    } else if (gas > 0 && V > 0) {
      set_filling(net, i, gas, phase, p, fill_v, fill_e);
      space += V - gas;
      gas     = 0;
      filling = i;
    } else {
      phase[i] = PN_BRINE;
      if (p_brine) p[i] = *p_brine;
      if (first_brine < 0) first_brine = i;
      space += PetscMax(V, 0);
    }
  }
  /* B shared by the room each pore has for brine: no pore holds less than
   * none, the region's change of volume spread over them */
  if (space > 0) {
    for (PetscInt k = 0; k < n; k++) {
      const PetscInt i = pick[k].pore;
      if (phase[i] == PN_BRINE) v[i] = B * PetscMax(net->pore_swept[i], 0) / space;
      else if (i == filling) fill_v[i] = net->pore_swept[i] - B * (net->pore_swept[i] - fill_v[i]) / space;
    }
  } else if (first_brine >= 0) {
    for (PetscInt k = 0; k < n; k++)
      if (phase[pick[k].pore] == PN_BRINE) v[pick[k].pore] = 0;
    v[first_brine] = B;
  } else if (B != 0) set_filling(net, pick[n - 1].pore, net->pore_swept[pick[n - 1].pore] - B, phase, p, fill_v, fill_e);
}

/* Pores gone with none new in their place (a thin hull cell peeled, cells
 * merged into a neighbour): their brine goes to the brine pores that share
 * a grain with them, in proportion to their volumes (to every brine pore
 * if none does). */
static PetscErrorCode brine_to_neighbours(PnNetwork net, PetscInt old_npore, const PetscInt *old_ptr, const PetscInt *old_grain, const PetscBool *used, double brine,
                                          const PnPhase *phase, double *v)
{
  PetscBool *near, *takes;
  double     volume = 0;

  PetscFunctionBeginUser;
  if (brine == 0) PetscFunctionReturn(0);
  PetscCall(PetscCalloc2(net->ngrain, &near, net->npore + 1, &takes));
  for (PetscInt q = 0; q < old_npore; q++)
    if (!used[q])
      for (PetscInt k = old_ptr[q]; k < old_ptr[q + 1]; k++) near[old_grain[k]] = PETSC_TRUE;
  for (int all = 0; all < 2 && volume == 0; all++)
    for (PetscInt i = 0; i < net->npore; i++) {
      takes[i] = PETSC_FALSE;
      if (phase[i] != PN_BRINE) continue;
      for (PetscInt k = net->cell_ptr[i]; k < net->cell_ptr[i + 1] && !takes[i]; k++) takes[i] = all || near[net->cell_grain[k]] ? PETSC_TRUE : PETSC_FALSE;
      if (takes[i]) volume += PetscMax(net->pore_volume[i], 0);
    }
  for (PetscInt i = 0; i < net->npore && volume > 0; i++)
    if (takes[i]) v[i] += brine * PetscMax(net->pore_volume[i], 0) / volume;
  PetscCall(PetscFree2(near, takes));
  PetscFunctionReturn(0);
}

/* After a rebuild: pores with the grains of an old pore inherit its state;
 * new pores take the mean of the pressures around their grains. */
static PetscErrorCode carry_state(PnNetwork net, PetscInt old_npore, const PetscInt *old_ptr, const PetscInt *old_grain, const double *old_p,
                                  const double *old_v, PnUpdateInfo *info)
{
  PoreKey  *old_keys;
  double   *grain_p, *grain_w, *grain_gas, *p, *v, *stored, *fill_v, *fill_e, *gas_share;
  PnPhase  *phase, *old_phase = net->phase;
  PetscBool *used;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(old_npore + 1, &old_keys));
  PetscCall(PetscCalloc3(net->ngrain, &grain_p, net->ngrain, &grain_w, net->ngrain, &grain_gas));
  PetscCall(PetscMalloc1(net->npore + 1, &phase));
  PetscCall(PetscCalloc1(old_npore + 1, &used));
  PetscCall(PetscMalloc1(net->npore + 1, &p));
  PetscCall(PetscMalloc1(net->npore + 1, &v));
  PetscCall(PetscCalloc1(net->npore + 1, &stored));
  PetscCall(PetscMalloc1(net->npore + 1, &gas_share));
  PetscCall(PetscCalloc2(net->npore + 1, &fill_v, net->npore + 1, &fill_e));
  for (PetscInt q = 0; q < old_npore; q++) {
    pore_key(old_ptr, old_grain, q, &old_keys[q]);
    for (PetscInt k = old_ptr[q]; k < old_ptr[q + 1]; k++) {
      grain_p[old_grain[k]] += old_p[q];
      grain_w[old_grain[k]] += 1;
      grain_gas[old_grain[k]] += old_phase[q] == PN_GAS ? 1 : 0;
    }
  }
  qsort(old_keys, (size_t)old_npore, sizeof(*old_keys), compare_pore_keys);
  PetscCall(PetscFree(net->pore_origin));
  PetscCall(PetscMalloc1(net->npore + 1, &net->pore_origin));
  info->pores_kept = info->pores_new = 0;
  for (PetscInt i = 0; i < net->npore; i++) {
    PoreKey  k, *hit;
    PetscInt m = net->cell_ptr[i + 1] - net->cell_ptr[i];
    pore_key(net->cell_ptr, net->cell_grain, i, &k);
    hit = bsearch(&k, old_keys, (size_t)old_npore, sizeof(*old_keys), compare_pore_keys);
    if (hit && same_cell(&net->cell_grain[net->cell_ptr[i]], &old_grain[old_ptr[hit->pore]], m)) {
      p[i]            = old_p[hit->pore];
      v[i]            = old_v[hit->pore];
      stored[i]       = net->stored_prev[hit->pore];
      phase[i]        = old_phase[hit->pore];
      fill_v[i]       = net->fill_volume[hit->pore];
      fill_e[i]       = net->fill_capillary[hit->pore];
      used[hit->pore] = PETSC_TRUE;
      net->pore_origin[i] = hit->pore;
      info->pores_kept++;
    } else {
      double sum = 0, w = 0, gas = 0;
      for (PetscInt c = net->cell_ptr[i]; c < net->cell_ptr[i + 1]; c++) {
        PetscInt g = net->cell_grain[c];
        if (grain_w[g] > 0) {
          sum += grain_p[g] / grain_w[g];
          gas += grain_gas[g] / grain_w[g];
          w += 1;
        }
      }
      /* the share of gas among the old pores around its grains orders
       * the new pores for the brine (below) */
      gas_share[i] = w > 0 ? gas / w : 0;
      p[i]         = w > 0 ? sum / w : 0;
      net->pore_origin[i] = -1;
      info->pores_new++;
    }
  }
  info->pores_gone = 0;
  {
    /* The new pores hold the gas and brine the gone ones held, the gas
     * those with the most gas around their grains. All new pores share
     * them, as a full retriangulation (rare: flips repair nearly every
     * update) leaves no regions to share them within. */
    double   gone_gas = 0, gone_brine = 0;
    PetscInt npick = 0;
    Pick    *pick;
    PetscCall(PetscMalloc1(info->pores_new + 1, &pick));
    for (PetscInt q = 0; q < old_npore; q++)
      if (!used[q]) {
        info->pores_gone++;
        held_by(net, q, &gone_gas, &gone_brine); /* the old state is still the network's */
      }
    for (PetscInt i = 0; i < net->npore; i++)
      if (net->pore_origin[i] < 0) pick[npick++] = (Pick){gas_share[i], i};
    /* without new pores (cells dropped) their gas needs no place: the
     * gas is one amount over all gas pores (PnNetworkSetGasAmount), so a
     * dropped cell's volume leaves the gas's */
    if (npick == 0) PetscCall(brine_to_neighbours(net, old_npore, old_ptr, old_grain, used, gone_brine, phase, v));
    else if (gone_gas > 0) share_brine(net, pick, npick, gone_gas, gone_brine, NULL, phase, p, v, stored, fill_v, fill_e);
    else {
      /* a brine region: its pores pool what it held in proportion to their volumes */
      double now = 0;
      for (PetscInt k = 0; k < npick; k++) now += net->pore_volume[pick[k].pore];
      for (PetscInt k = 0; k < npick; k++) {
        const PetscInt i = pick[k].pore;
        phase[i] = PN_BRINE;
        v[i]     = now > 0 ? gone_brine * net->pore_volume[i] / now : 0;
      }
    }
    PetscCall(PetscFree(pick));
  }
  PetscCall(PetscFree(net->pressure));
  PetscCall(PetscFree(net->volume_prev));
  PetscCall(PetscFree(net->stored_prev));
  PetscCall(PetscFree(net->phase));
  PetscCall(PetscFree2(net->fill_volume, net->fill_capillary));
  net->pressure    = p;
  net->volume_prev = v;
  net->stored_prev = stored;
  net->phase       = phase;
  net->fill_volume = fill_v;
  net->fill_capillary  = fill_e;
  PetscCall(PetscFree(old_keys));
  PetscCall(PetscFree3(grain_p, grain_w, grain_gas));
  PetscCall(PetscFree(used));
  PetscCall(PetscFree(gas_share));
  PetscFunctionReturn(0);
}

/* After flips alone the pores keep their numbers, and the cells of each
 * group of pores flipped with one another tile the same area before and
 * after. A group of brine pores pools what it held (shared in proportion
 * to the new volumes) and its brine pressure (the mean weighted by the
 * positive previous volumes), so brine is conserved within each group; a
 * group with gas or filling pores shares its gas and brine as a remeshed
 * region does (share_brine), the gas to the pores that were gas.
 * O(flips), the origin map O(pores). */
static PetscErrorCode carry_state_flips(PnNetwork net, PetscInt nflips, const PetscInt *pairs, PnUpdateInfo *info)
{
  /* of the brine pores: previous volume, the pressure's weight (the
   * previous volume where positive: a swept volume below zero, of a pore
   * closed by overlaps, would take the mean outside the pores' pressures)
   * and its product with the pressure, then the mean; stored by
   * compression; of all: new volume, gas and brine held, pores not brine,
   * the group's first place in pick and its size */
  enum { VOLUME, WEIGHT, P_MEAN, STORED, NEW_VOLUME, GAS, HELD, NONBRINE, FIRST, COUNT, NSUM };
  PetscInt *parent = net->cluster, *slot = net->sealed, *member, nmember = 0, nslot = 0;
  double   *sum;
  Pick     *pick;

  PetscFunctionBeginUser;
  for (PetscInt k = 0; k < 2 * nflips; k++) {
    parent[pairs[k]] = pairs[k];
    slot[pairs[k]]   = -1;
  }
  for (PetscInt f = 0; f < nflips; f++) {
    const PetscInt a = PnFindRoot(parent, pairs[2 * f]), b = PnFindRoot(parent, pairs[2 * f + 1]);
    if (a != b) parent[a] = b;
  }
  for (PetscInt k = 0; k < 2 * nflips; k++) parent[pairs[k]] = PnFindRoot(parent, pairs[k]);
  PetscCall(PetscMalloc3(2 * nflips + 1, &member, NSUM * (2 * nflips + 1), &sum, 2 * nflips + 1, &pick));
  for (PetscInt k = 0; k < 2 * nflips; k++) {
    const PetscInt x = pairs[k], r = parent[x];
    double        *g;
    if (r < 0) continue; /* counted already */
    if (slot[r] < 0) {
      slot[r] = nslot++;
      PetscCall(PetscArrayzero(&sum[NSUM * slot[r]], NSUM));
    }
    g = &sum[NSUM * slot[r]];
    if (net->phase[x] == PN_BRINE) {
      const double weight = PetscMax(net->volume_prev[x], 0);
      g[VOLUME] += net->volume_prev[x];
      g[WEIGHT] += weight;
      g[P_MEAN] += weight * net->pressure[x];
    }
    g[NEW_VOLUME] += net->pore_volume[x];
    g[STORED] += net->stored_prev[x];
    held_by(net, x, &g[GAS], &g[HELD]);
    g[NONBRINE] += net->phase[x] != PN_BRINE;
    g[COUNT] += 1;
    member[nmember++] = x;
    slot[x]           = slot[r]; /* a member's group, kept once it is marked */
    parent[x]         = -1;
  }
  /* the members of each group side by side in pick */
  for (PetscInt c = 0, start = 0; c < nslot; c++) {
    sum[NSUM * c + FIRST] = start;
    start += (PetscInt)sum[NSUM * c + COUNT];
    sum[NSUM * c + COUNT] = 0;
  }
  for (PetscInt m = 0; m < nmember; m++) {
    const PetscInt x = member[m];
    double        *g = &sum[NSUM * slot[x]];
    pick[(PetscInt)(g[FIRST] + g[COUNT]++)] = (Pick){net->phase[x] == PN_BRINE ? 0 : net->phase[x] == PN_FILLING ? 0.5 : 1, x};
  }
  if (!net->pore_origin) PetscCall(PetscMalloc1(net->npore + 1, &net->pore_origin));
  for (PetscInt i = 0; i < net->npore; i++) net->pore_origin[i] = i;
  for (PetscInt c = 0; c < nslot; c++) {
    double *g = &sum[NSUM * c];
    if (g[WEIGHT] > 0) g[P_MEAN] /= g[WEIGHT];
    if (g[NONBRINE] > 0)
      share_brine(net, &pick[(PetscInt)g[FIRST]], (PetscInt)g[COUNT], g[GAS], g[HELD], g[WEIGHT] > 0 ? &g[P_MEAN] : NULL, net->phase, net->pressure, net->volume_prev,
                  net->stored_prev, net->fill_volume, net->fill_capillary);
  }
  for (PetscInt m = 0; m < nmember; m++) {
    const PetscInt x = member[m];
    const double  *g = &sum[NSUM * slot[x]];
    if (g[NONBRINE] == 0) {
      net->pressure[x]    = g[WEIGHT] > 0 ? g[P_MEAN] : net->pressure[x];
      net->volume_prev[x] = g[VOLUME] * net->pore_volume[x] / g[NEW_VOLUME];
      net->stored_prev[x] = g[STORED] * net->pore_volume[x] / g[NEW_VOLUME];
    }
    net->pore_origin[x] = -1;
  }
  info->pores_kept = net->npore - nmember;
  info->pores_new = info->pores_gone = nmember;
  PetscCall(PetscFree3(member, sum, pick));
  PetscFunctionReturn(0);
}

/* Inverted hull cells dropped after flips elsewhere: the flipped groups
 * share their state first, as after flips alone, so that only the dropped
 * cells' brine moves, to the pores around them (carry_state, where every
 * other cell keeps its grains); carried in one pass with the flips, the
 * flipped pores would count as new and pool their brine over the whole
 * network. old_ptr and old_grain are scratch of the cells' size. */
static PetscErrorCode drop_cells(PnNetwork net, PetscBool *drop, const PetscInt *pairs, PnUpdateInfo *info, PetscInt *old_ptr, PetscInt *old_grain)
{
  const PetscInt old_npore = net->npore;
  PetscInt      *flip_origin = NULL;

  PetscFunctionBeginUser;
  if (info->flips) {
    /* the flipped cells' volumes, for their groups; the matrix pattern
     * waits for the cells that stay */
    PetscCall(PetscLogEventBegin(PN_EVENT_GEOMETRY, 0, 0, 0, 0));
    PetscCall(PnNetworkComputeGeometry(net));
    PetscCall(PetscLogEventEnd(PN_EVENT_GEOMETRY, 0, 0, 0, 0));
    PetscCall(carry_state_flips(net, info->flips, pairs, info));
    flip_origin      = net->pore_origin;
    net->pore_origin = NULL;
  }
  PetscCall(PetscArraycpy(old_ptr, net->cell_ptr, old_npore + 1));
  PetscCall(PetscArraycpy(old_grain, net->cell_grain, net->ncorner));
  PetscCall(remove_cells(net, drop));
  PetscCall(PetscLogEventBegin(PN_EVENT_UPDATE, 0, 0, 0, 0));
  PetscCall(PnNetworkBuildThroats(net));
  PetscCall(PetscLogEventEnd(PN_EVENT_UPDATE, 0, 0, 0, 0));
  PetscCall(PnNetworkFinishTopology(net, PETSC_FALSE, 0, NULL));
  PetscCall(carry_state(net, old_npore, old_ptr, old_grain, net->pressure, net->volume_prev, info));
  if (flip_origin) {
    info->pores_new = 0;
    for (PetscInt i = 0; i < net->npore; i++) {
      net->pore_origin[i] = net->pore_origin[i] < 0 ? -1 : flip_origin[net->pore_origin[i]];
      info->pores_new += net->pore_origin[i] < 0;
    }
    info->pores_kept = net->npore - info->pores_new;
    info->pores_gone = old_npore - info->pores_kept;
    PetscCall(PetscFree(flip_origin));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkUpdate(PnNetwork net, const PnDisk *disks, PnUpdateInfo *info)
{
  PnUpdateInfo dummy;

  PetscFunctionBeginUser;
  if (!info) info = &dummy;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() before PnNetworkUpdate()");
  PetscCheck(!net->split_valid, PETSC_COMM_SELF, PETSC_ERR_ORDER, "the undrained split has stepped since the last solve: PnNetworkCommitUndrained() before PnNetworkUpdate()");
  PetscCall(check_disks(net->ngrain, disks));
  PetscCall(check_in_box(net, disks));
  PetscCall(PetscLogEventBegin(PN_EVENT_UPDATE, 0, 0, 0, 0));
  PetscCall(PetscArraycpy(net->grain, disks, net->ngrain));
  PetscCall(PnNetworkPowerTest(net, &info->worst_power));
  info->rebuilt = info->worst_power > net->update_tol ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscInfo(NULL, "power test: worst violation %g r^2 (tolerance %g): %s\n", info->worst_power, net->update_tol, info->rebuilt ? "repair" : "keep"));
  PetscCall(PetscLogEventEnd(PN_EVENT_UPDATE, 0, 0, 0, 0));
  info->flips          = 0;
  info->retriangulated = PETSC_FALSE;
  info->dropped        = 0;
  if (!info->rebuilt) {
    net->suspect_valid = PETSC_FALSE; /* no repair follows this test */
    PetscCall(PetscFree(net->pore_origin)); /* identity */
    info->pores_kept = net->npore;
    info->pores_new = info->pores_gone = 0;
    PetscCall(PetscLogEventBegin(PN_EVENT_GEOMETRY, 0, 0, 0, 0));
    PetscCall(PnNetworkComputeGeometry(net));
    PetscCall(PetscLogEventEnd(PN_EVENT_GEOMETRY, 0, 0, 0, 0));
  } else {
    /* Flips first (local, O(n)); retriangulate only if they cannot repair
     * the cells. The previous cells are kept to carry state across. */
    PetscInt   old_npore = net->npore, *old_ptr, *old_grain, *pairs = NULL, ndrop;
    double    *old_p = net->pressure, *old_v = net->volume_prev;
    PetscBool  repaired, *drop;
    PetscCall(PetscMalloc3(old_npore + 1, &old_ptr, net->ncorner + 1, &old_grain, old_npore + 1, &drop));
    PetscCall(PetscArraycpy(old_ptr, net->cell_ptr, old_npore + 1));
    PetscCall(PetscArraycpy(old_grain, net->cell_grain, net->ncorner));
    PetscCall(PetscLogEventBegin(PN_EVENT_UPDATE, 0, 0, 0, 0));
    PetscCall(PnNetworkRepairByFlips(net, &repaired, drop, &ndrop, &info->flips, &pairs));
    PetscCall(PetscLogEventEnd(PN_EVENT_UPDATE, 0, 0, 0, 0));
    info->retriangulated = repaired || ndrop ? PETSC_FALSE : PETSC_TRUE;
    info->dropped        = ndrop;
    PetscCall(PetscInfo(NULL, "%" PetscInt_FMT " flips%s\n", info->flips, repaired ? "" : ndrop ? ", then inverted hull cells dropped" : ", then retriangulated"));
    if (repaired) {
      PetscCall(PnNetworkFinishTopology(net, PETSC_TRUE, info->flips, pairs));
      PetscCall(carry_state_flips(net, info->flips, pairs, info));
    } else if (ndrop) PetscCall(drop_cells(net, drop, pairs, info, old_ptr, old_grain));
    else {
      /* the new cells' state comes from the old cells by their grains, as
       * after a fresh triangulation */
      PetscCall(build_topology(net));
      PetscCall(carry_state(net, old_npore, old_ptr, old_grain, old_p, old_v, info));
    }
    PetscCall(PetscFree(pairs));
    PetscCall(PetscFree3(old_ptr, old_grain, drop));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetPoreOrigin(PnNetwork net, const PetscInt **origin)
{
  PetscFunctionBeginUser;
  *origin = net->pore_origin;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetSizes(PnNetwork net, PetscInt *npores, PetscInt *nthroats)
{
  PetscFunctionBeginUser;
  if (npores) *npores = net->npore;
  if (nthroats) *nthroats = net->nthroat;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetPressures(PnNetwork net, const double **p)
{
  PetscFunctionBeginUser;
  *p = net->pressure;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetPressures(PnNetwork net, const double *p)
{
  PetscFunctionBeginUser;
  PetscCall(PetscArraycpy(net->pressure, p, net->npore));
  /* the brine held follows the new pressures; the volume history stays */
  for (PetscInt i = 0; i < net->npore; i++)
    if (net->phase[i] == PN_BRINE) net->stored_prev[i] = PnStoredByCompression(net, i);
  net->dp_last_dt = 0; /* the last solve's change no longer leads to these */
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetPoreVolumes(PnNetwork net, const double **volume)
{
  PetscFunctionBeginUser;
  *volume = net->pore_volume;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetSweptVolumes(PnNetwork net, const double **volume)
{
  PetscFunctionBeginUser;
  *volume = net->pore_swept;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetPoreNodes(PnNetwork net, const double **xy)
{
  PetscFunctionBeginUser;
  *xy = net->pore_node;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetSolveInfo(PnNetwork net, PetscInt *iterations, double *residual_norm)
{
  PetscFunctionBeginUser;
  if (iterations) *iterations = net->last_iterations;
  if (residual_norm) *residual_norm = net->last_rnorm;
  PetscFunctionReturn(0);
}
