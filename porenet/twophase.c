/* Two fluids: pore phases, the gas pressure, entry pressures and invasion
 * bursts (DESIGN 5). The brine solve and the forces read the phases. */
#include "porenet_impl.h"

PetscErrorCode PnNetworkSetPhase(PnNetwork net, PetscInt pore, PnPhase phase)
{
  PetscFunctionBeginUser;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() before setting phases");
  PetscCheck(pore >= 0 && pore < net->npore, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "pore %" PetscInt_FMT " is not in [0, %" PetscInt_FMT ")", pore, net->npore);
  if (net->phase[pore] == phase) PetscFunctionReturn(0);
  net->phase[pore] = phase;
  if (phase == PN_GAS) net->pressure[pore] = net->gas_pressure;
  net->volume_prev[pore] = net->pore_swept[pore];
  net->pc_age            = net->pc_reuse_max; /* the operator changed */
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetPhases(PnNetwork net, const PnPhase **phase)
{
  PetscFunctionBeginUser;
  *phase = net->phase;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetGasPressure(PnNetwork net, double p_gas)
{
  PetscFunctionBeginUser;
  PetscCheck(PetscIsNormalReal(p_gas) || p_gas == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "gas pressure %g is not finite", p_gas);
  net->gas_pressure = p_gas;
  for (PetscInt i = 0; net->setup && i < net->npore; i++)
    if (net->phase[i] == PN_GAS) net->pressure[i] = p_gas;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetCapillary(PnNetwork net, double surface_tension, double contact_angle)
{
  PetscFunctionBeginUser;
  PetscCheck(surface_tension >= 0 && PetscIsNormalReal(surface_tension + 1), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "surface tension %g must be >= 0", surface_tension);
  PetscCheck(contact_angle >= 0 && contact_angle <= PETSC_PI, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "contact angle %g rad must be in [0, pi]", contact_angle);
  net->cap.surface_tension = surface_tension;
  net->cap.contact_angle   = contact_angle;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetEntryPressure(PnNetwork net, PetscInt t, double *p_entry)
{
  PnThroatGeometry g;

  PetscFunctionBeginUser;
  PetscCheck(t >= 0 && t < net->nthroat, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "throat %" PetscInt_FMT " is not in [0, %" PetscInt_FMT ")", t, net->nthroat);
  PnNetworkThroatGeometry(net, t, &g);
  /* The membrane passes only where the cement is gone (or never was)
   * (DESIGN 5); how wide the throat is, is the law's. */
  if (g.bonded && g.intact) *p_entry = PETSC_MAX_REAL;
  else *p_entry = net->entry_law->entry_pressure(&net->cap, &net->cpar, &g);
  PetscFunctionReturn(0);
}

typedef struct {
  double   p_entry;
  PetscInt pore;
} Candidate;

/* A binary min-heap of candidates by entry pressure (ties by pore). */
typedef struct {
  Candidate *c;
  PetscInt   n;
} Heap;

static PetscBool before(const Candidate *x, const Candidate *y)
{
  return x->p_entry < y->p_entry || (x->p_entry == y->p_entry && x->pore < y->pore) ? PETSC_TRUE : PETSC_FALSE;
}

static void heap_push(Heap *h, Candidate x)
{
  PetscInt i = h->n++;
  while (i > 0 && before(&x, &h->c[(i - 1) / 2])) {
    h->c[i] = h->c[(i - 1) / 2];
    i       = (i - 1) / 2;
  }
  h->c[i] = x;
}

static Candidate heap_pop(Heap *h)
{
  Candidate top = h->c[0], last = h->c[--h->n];
  PetscInt  i   = 0;
  for (;;) {
    PetscInt k = 2 * i + 1;
    if (k >= h->n) break;
    if (k + 1 < h->n && before(&h->c[k + 1], &h->c[k])) k++;
    if (!before(&h->c[k], &last)) break;
    h->c[i] = h->c[k];
    i       = k;
  }
  if (h->n) h->c[i] = last;
  return top;
}

/* Where an invaded pore's brine can go: brine neighbours through open
 * throats, and held sides (it then leaves the network). */
static PetscInt recipients(PnNetwork net, const PetscInt *ptr, const PetscInt *adj, PetscInt pore, PetscInt *nbrine)
{
  PetscInt n = 0, held = 0;
  for (PetscInt k = ptr[pore]; k < ptr[pore + 1]; k++) {
    const PnThroat *th = &net->throat[adj[k]];
    if (net->throat_cond[adj[k]] <= 0) continue;
    if (th->q < 0) held += net->bc_type[-1 - th->q] == PN_BC_PRESSURE ? 1 : 0;
    else if (net->phase[th->p == pore ? th->q : th->p] == PN_BRINE) n++;
  }
  *nbrine = n;
  return n + held;
}

/* Push the membrane throats of gas pore g that the gas pressure overcomes. */
static PetscErrorCode push_front(PnNetwork net, const PetscInt *ptr, const PetscInt *adj, PetscInt g, Heap *h)
{
  PetscFunctionBeginUser;
  for (PetscInt k = ptr[g]; k < ptr[g + 1]; k++) {
    const PnThroat *th = &net->throat[adj[k]];
    PetscInt        b;
    double          pe;
    if (th->q < 0) continue;
    b = th->p == g ? th->q : th->p;
    if (net->phase[b] != PN_BRINE) continue;
    PetscCall(PnNetworkGetEntryPressure(net, adj[k], &pe));
    if (pe < PETSC_MAX_REAL && net->gas_pressure - net->pressure[b] >= pe) heap_push(h, (Candidate){pe, b});
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkInvade(PnNetwork net, PetscInt *ninvaded)
{
  PetscInt *ptr, *adj, *fill;
  Heap      h = {NULL, 0};

  PetscFunctionBeginUser;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() before PnNetworkInvade()");
  *ninvaded = 0;
  /* pore -> throats */
  PetscCall(PetscCalloc3(net->npore + 1, &ptr, 2 * net->nthroat + 1, &adj, net->npore + 1, &fill));
  for (PetscInt t = 0; t < net->nthroat; t++) {
    ptr[net->throat[t].p + 1]++;
    if (net->throat[t].q >= 0) ptr[net->throat[t].q + 1]++;
  }
  for (PetscInt i = 0; i < net->npore; i++) ptr[i + 1] += ptr[i];
  for (PetscInt t = 0; t < net->nthroat; t++) {
    adj[ptr[net->throat[t].p] + fill[net->throat[t].p]++] = t;
    if (net->throat[t].q >= 0) adj[ptr[net->throat[t].q] + fill[net->throat[t].q]++] = t;
  }
  /* Invasion percolation at the present pressures: always through the
   * easiest throat of the front the gas overcomes, the front growing with
   * each invaded pore. Each pore's brine goes in equal shares to the brine
   * neighbours it has then (their previous volume grows by the share, so
   * their next transient step expels it, solve.c) or out through a held
   * side; a pore with nowhere for its brine to go is trapped and stays. */
  PetscCall(PetscMalloc1(2 * net->nthroat + 1, &h.c));
  for (PetscInt i = 0; i < net->npore; i++)
    if (net->phase[i] == PN_GAS) PetscCall(push_front(net, ptr, adj, i, &h));
  while (h.n) {
    const Candidate c = heap_pop(&h);
    const PetscInt  b = c.pore;
    PetscInt        nbrine;
    if (net->phase[b] != PN_BRINE || recipients(net, ptr, adj, b, &nbrine) == 0) continue;
    for (PetscInt k = ptr[b]; k < ptr[b + 1] && nbrine; k++) {
      const PnThroat *th = &net->throat[adj[k]];
      const PetscInt  j  = th->q < 0 ? -1 : th->p == b ? th->q : th->p;
      if (j >= 0 && net->throat_cond[adj[k]] > 0 && net->phase[j] == PN_BRINE) net->volume_prev[j] += net->pore_volume[b] / nbrine;
    }
    net->phase[b]       = PN_GAS;
    net->pressure[b]    = net->gas_pressure;
    net->volume_prev[b] = net->pore_swept[b];
    (*ninvaded)++;
    PetscCall(push_front(net, ptr, adj, b, &h));
  }
  if (*ninvaded) net->pc_age = net->pc_reuse_max;
  PetscCall(PetscFree3(ptr, adj, fill));
  PetscCall(PetscFree(h.c));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGasAtSide(PnNetwork net, PnSide side, PetscBool *reached)
{
  PetscFunctionBeginUser;
  *reached = PETSC_FALSE;
  for (PetscInt t = 0; t < net->nthroat && !*reached; t++)
    if (net->throat[t].q == -1 - (PetscInt)side && net->phase[net->throat[t].p] == PN_GAS) *reached = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetThroatPores(PnNetwork net, PetscInt t, PetscInt *p, PetscInt *q)
{
  PetscFunctionBeginUser;
  PetscCheck(t >= 0 && t < net->nthroat, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "throat %" PetscInt_FMT " is not in [0, %" PetscInt_FMT ")", t, net->nthroat);
  *p = net->throat[t].p;
  *q = net->throat[t].q;
  PetscFunctionReturn(0);
}
