/* Two fluids: pore phases, the gas pressure, entry pressures and invasion
 * bursts (DESIGN 5). The brine solve and the forces read the phases. */
#include <math.h>

#include "porenet_impl.h"

PetscErrorCode PnNetworkSetPhase(PnNetwork net, PetscInt pore, PnPhase phase)
{
  PetscFunctionBeginUser;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() before setting phases");
  PetscCheck(pore >= 0 && pore < net->npore, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "pore %" PetscInt_FMT " is not in [0, %" PetscInt_FMT ")", pore, net->npore);
  PetscCheck(phase == PN_BRINE || phase == PN_GAS, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "a pore is set brine or gas; it becomes filling by PnNetworkInvade()");
  if (net->phase[pore] == phase) PetscFunctionReturn(0);
  net->phase[pore] = phase;
  if (phase == PN_GAS) net->pressure[pore] = net->gas_pressure;
  net->volume_prev[pore] = net->pore_swept[pore];
  net->stored_prev[pore] = phase == PN_BRINE ? PnStoredByCompression(net, pore) : 0;
  net->pc_age            = PN_PC_STALE; /* the operator changed */
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetPhases(PnNetwork net, const PnPhase **phase)
{
  PetscFunctionBeginUser;
  *phase = net->phase;
  PetscFunctionReturn(0);
}

static void hold_gas_pressure(PnNetwork net, double p_gas)
{
  net->gas_pressure = p_gas;
  for (PetscInt i = 0; net->setup && i < net->npore; i++)
    if (net->phase[i] != PN_BRINE) net->pressure[i] = net->phase[i] == PN_GAS ? p_gas : PnFillingPressure(net, i);
}

PetscErrorCode PnNetworkSetGasPressure(PnNetwork net, double p_gas)
{
  PetscFunctionBeginUser;
  PetscCheck(PetscIsNormalReal(p_gas) || p_gas == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "gas pressure %g is not finite", p_gas);
  net->gas_amount = -1;
  hold_gas_pressure(net, p_gas);
  PetscFunctionReturn(0);
}

/* How much of a filling pore the gas holds: the brine gone over what the
 * flow counts in the pore; the gas volume itself is of the pore's volume
 * with the overlap correction, as for gas pores. */
static double filled_share(PnNetwork net, PetscInt i)
{
  return net->volume_prev[i] > 0 ? PetscMin(1, net->fill_volume[i] / net->volume_prev[i]) : 1;
}

PetscErrorCode PnNetworkGetGasVolume(PnNetwork net, double *volume)
{
  PetscFunctionBeginUser;
  *volume = 0;
  for (PetscInt i = 0; net->setup && i < net->npore; i++)
    *volume += net->phase[i] == PN_GAS ? net->pore_volume[i] : net->phase[i] == PN_FILLING ? net->pore_volume[i] * filled_share(net, i) : 0;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSetGasAmount(PnNetwork net, double amount)
{
  double V;

  PetscFunctionBeginUser;
  PetscCheck(amount >= 0 && PetscIsNormalReal(amount + 1), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "gas amount %g must be >= 0", amount);
  PetscCall(PnNetworkGetGasVolume(net, &V));
  PetscCheck(V > 0, PETSC_COMM_SELF, PETSC_ERR_ORDER, "the gas amount needs a gas pore of positive volume (PnNetworkSetPhase)");
  net->gas_amount = amount;
  hold_gas_pressure(net, amount / V);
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
  double   p_needed; /* gas pressure that enters: p_brine + p_entry */
  PetscInt pore;
} Candidate;

/* A binary min-heap of candidates by the gas pressure they need (ties by pore). */
typedef struct {
  Candidate *c;
  PetscInt   n;
} Heap;

static PetscBool before(const Candidate *x, const Candidate *y)
{
  return x->p_needed < y->p_needed || (x->p_needed == y->p_needed && x->pore < y->pore) ? PETSC_TRUE : PETSC_FALSE;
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

/* The throats of every pore: those of pore i are adj[ptr[i] .. ptr[i+1]). */
static PetscErrorCode pore_throats(PnNetwork net, PetscInt **ptr_out, PetscInt **adj_out)
{
  PetscInt *ptr, *adj, *fill;

  PetscFunctionBeginUser;
  PetscCall(PetscCalloc2(net->npore + 1, &ptr, 2 * net->nthroat + 1, &adj));
  PetscCall(PetscCalloc1(net->npore + 1, &fill));
  for (PetscInt t = 0; t < net->nthroat; t++) {
    ptr[net->throat[t].p + 1]++;
    if (net->throat[t].q >= 0) ptr[net->throat[t].q + 1]++;
  }
  for (PetscInt i = 0; i < net->npore; i++) ptr[i + 1] += ptr[i];
  for (PetscInt t = 0; t < net->nthroat; t++) {
    adj[ptr[net->throat[t].p] + fill[net->throat[t].p]++] = t;
    if (net->throat[t].q >= 0) adj[ptr[net->throat[t].q] + fill[net->throat[t].q]++] = t;
  }
  PetscCall(PetscFree(fill));
  *ptr_out = ptr;
  *adj_out = adj;
  PetscFunctionReturn(0);
}

/* The brine pores whose brine can leave the network: connected through
 * open throats and brine pores to a held side. Breadth first from the
 * held sides; queue has room for every pore. */
static void mark_drained_brine(PnNetwork net, const PetscInt *ptr, const PetscInt *adj, PetscBool *drained, PetscInt *queue)
{
  PetscInt head = 0, tail = 0;
  for (PetscInt i = 0; i < net->npore; i++) drained[i] = PETSC_FALSE;
  for (PetscInt h = 0; h < net->nhull; h++) {
    const PetscInt  t  = net->hull_throat[h];
    const PnThroat *th = &net->throat[t];
    if (net->throat_cond[t] > 0 && net->bc_type[-1 - th->q] == PN_BC_PRESSURE && net->phase[th->p] == PN_BRINE && !drained[th->p]) {
      drained[th->p] = PETSC_TRUE;
      queue[tail++]  = th->p;
    }
  }
  while (head < tail) {
    const PetscInt i = queue[head++];
    for (PetscInt k = ptr[i]; k < ptr[i + 1]; k++) {
      const PnThroat *th = &net->throat[adj[k]];
      const PetscInt  j  = th->q < 0 ? -1 : th->p == i ? th->q : th->p;
      if (j < 0 || net->throat_cond[adj[k]] <= 0 || net->phase[j] != PN_BRINE || drained[j]) continue;
      drained[j]    = PETSC_TRUE;
      queue[tail++] = j;
    }
  }
}

/* Push the membrane throats of gas pore g: candidates keyed by the gas
 * pressure each needs, p_brine + p_entry. */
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
    if (pe < PETSC_MAX_REAL) heap_push(h, (Candidate){net->pressure[b] + pe, b});
  }
  PetscFunctionReturn(0);
}

/* Brine dv (m^3) that pore i's bookkeeping is off by when it changes
 * phase goes, in equal shares, to its drained brine neighbours (those
 * whose brine reaches a held side) and held sides: a neighbour's next
 * transient step expels (dv > 0) or takes in (dv < 0) its share; a side's
 * share counts as having left. Without those, to the filling neighbours
 * (their brine to push out changes) and, if the brine is compressible,
 * the trapped brine neighbours (incompressible trapped brine could take
 * none). Returns false, with nothing changed, if no neighbour can take
 * it: the caller keeps dv in pore i. */
static PetscBool spread_brine(PnNetwork net, PetscInt i, double dv, const PetscInt *ptr, const PetscInt *adj, const PetscBool *drained)
{
  for (int tier = 0; tier < 2; tier++) {
    PetscInt n = 0;
    for (int pass = 0; pass < 2; pass++)
      for (PetscInt k = ptr[i]; k < ptr[i + 1]; k++) {
        const PnThroat *th = &net->throat[adj[k]];
        const PetscInt  j  = th->q < 0 ? -1 : th->p == i ? th->q : th->p;
        PetscBool       takes;
        if (net->throat_cond[adj[k]] <= 0) continue;
        if (tier == 0) takes = j < 0 ? net->bc_type[-1 - th->q] == PN_BC_PRESSURE : drained[j];
        else takes = j >= 0 && (net->phase[j] == PN_FILLING || (net->phase[j] == PN_BRINE && net->Kf < PETSC_INFINITY)) ? PETSC_TRUE : PETSC_FALSE;
        if (!takes) continue;
        if (pass == 0) n++;
        else if (j < 0) net->brine_outflow += dv / n;
        else if (net->phase[j] == PN_FILLING) net->fill_volume[j] -= dv / n;
        else net->volume_prev[j] += dv / n;
      }
    if (n) return PETSC_TRUE;
  }
  return PETSC_FALSE;
}

PetscErrorCode PnNetworkInvade(PnNetwork net, PetscInt max_entries, PetscInt *ninvaded)
{
  PetscInt  *ptr, *adj, *queue;
  PetscBool *drained;
  Heap       h = {NULL, 0};

  PetscFunctionBeginUser;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() before PnNetworkInvade()");
  *ninvaded = 0;
  PetscCall(pore_throats(net, &ptr, &adj));
  PetscCall(PetscMalloc2(net->npore, &drained, net->npore, &queue));
  mark_drained_brine(net, ptr, adj, drained, queue);
  /* The front at the present brine pressures, in order of the gas
   * pressure each pore needs; only brine that can leave is displaced
   * (trapping). An entered pore holds no gas yet, so p_gas is unchanged
   * until the solves fill it. */
  PetscCall(PetscMalloc1(2 * net->nthroat + 1, &h.c));
  for (PetscInt i = 0; i < net->npore; i++)
    if (net->phase[i] == PN_GAS) PetscCall(push_front(net, ptr, adj, i, &h));
  while (h.n && h.c[0].p_needed <= net->gas_pressure && *ninvaded < max_entries) {
    const Candidate c = heap_pop(&h);
    const PetscInt  b = c.pore;
    if (net->phase[b] != PN_BRINE || !drained[b]) continue;
    /* it keeps what compression stored in it (stored_prev) until it
     * empties, apart from the flow that fill_volume counts: a slow first
     * outflow is then no retreat */
    net->phase[b]          = PN_FILLING;
    net->fill_volume[b]    = 0;
    net->fill_capillary[b] = PetscMin(c.p_needed - net->pressure[b], PnBodyCapillaryPressure(net, b));
    net->pressure[b]       = PnFillingPressure(net, b);
    (*ninvaded)++;
    mark_drained_brine(net, ptr, adj, drained, queue); /* its brine no longer passes through it */
  }
  if (*ninvaded) net->pc_age = PN_PC_STALE;
  PetscCall(PetscFree2(ptr, adj));
  PetscCall(PetscFree2(drained, queue));
  PetscCall(PetscFree(h.c));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkAdvanceFilling(PnNetwork net, double dt)
{
  PetscBool changed = PETSC_FALSE, *drained = NULL, filling = PETSC_FALSE;
  PetscInt *ptr = NULL, *adj = NULL, *queue = NULL;
  double    V;

  PetscFunctionBeginUser;
  /* most steps have no filling pore: a look at the phases spares the
   * pass over every throat */
  for (PetscInt i = 0; i < net->npore && !filling; i++) filling = net->phase[i] == PN_FILLING ? PETSC_TRUE : PETSC_FALSE;
  for (PetscInt t = 0; filling && t < net->nthroat; t++) {
    const PnThroat *th = &net->throat[t];
    const double    g  = PnFlowConductance(net, t);
    double          q; /* brine flow from p to q */
    if (g == 0) continue;
    if (th->q < 0) {
      if (net->phase[th->p] != PN_FILLING || net->bc_type[-1 - th->q] != PN_BC_PRESSURE) continue;
      q = g * (net->pressure[th->p] - net->bc_pressure[-1 - th->q]);
    } else {
      if (net->phase[th->p] != PN_FILLING && net->phase[th->q] != PN_FILLING) continue;
      q = g * (net->pressure[th->p] - net->pressure[th->q]);
      if (net->phase[th->q] == PN_FILLING) net->fill_volume[th->q] -= q * dt;
    }
    if (net->phase[th->p] == PN_FILLING) net->fill_volume[th->p] += q * dt;
  }
  /* Emptied of the brine the flow counts in it (its volume at this step):
   * gas; the last step pushed out up to one step's flow more than it
   * held, which its neighbours take back. Brine pushed back past the
   * throat: the membrane retreats, the pore is brine again, and the brine
   * beyond its volume goes on to its neighbours. */
  for (PetscInt i = 0; filling && i < net->npore; i++) {
    double    dv, fill;
    PetscBool emptied;
    if (net->phase[i] != PN_FILLING || (net->fill_volume[i] < net->volume_prev[i] && net->fill_volume[i] >= 0)) continue;
    if (!ptr) {
      PetscCall(pore_throats(net, &ptr, &adj));
      PetscCall(PetscMalloc2(net->npore, &drained, net->npore, &queue));
    }
    emptied = net->fill_volume[i] >= net->volume_prev[i] ? PETSC_TRUE : PETSC_FALSE;
    /* emptied: what is left, its compression's share included; pushed
     * back: the brine beyond its volume (it keeps its stored share) */
    dv = emptied ? PnBrineHeld(net, i) : -net->fill_volume[i];
    fill    = net->fill_volume[i];
    net->phase[i]       = emptied ? PN_GAS : PN_BRINE;
    net->fill_volume[i] = 0;
    mark_drained_brine(net, ptr, adj, drained, queue);
    if (dv != 0 && !spread_brine(net, i, dv, ptr, adj, drained)) {
      if (emptied) {
        /* no neighbour can give back what it pushed out too much: it
         * stays filling, owing that brine, until one can */
        net->phase[i]       = PN_FILLING;
        net->fill_volume[i] = fill;
        continue;
      }
      net->volume_prev[i] += dv; /* brine again: its own next step expels the excess */
    }
    if (emptied) net->stored_prev[i] = 0;
    changed = PETSC_TRUE;
  }
  PetscCall(PetscFree2(ptr, adj));
  PetscCall(PetscFree2(drained, queue));
  if (changed) net->pc_age = PN_PC_STALE;
  if (net->gas_amount >= 0) {
    PetscCall(PnNetworkGetGasVolume(net, &V));
    net->gas_pressure = net->gas_amount / V;
  }
  hold_gas_pressure(net, net->gas_pressure);
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetBrineVolume(PnNetwork net, double *volume, double *outflow)
{
  PetscFunctionBeginUser;
  *volume = 0;
  for (PetscInt i = 0; net->setup && i < net->npore; i++) *volume += PnBrineHeld(net, i);
  *outflow = net->brine_outflow;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetThroatBond(PnNetwork net, PetscInt t, PetscBool *bonded, PetscBool *intact)
{
  PnThroatGeometry g;

  PetscFunctionBeginUser;
  PetscCheck(t >= 0 && t < net->nthroat, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "throat %" PetscInt_FMT " is not in [0, %" PetscInt_FMT ")", t, net->nthroat);
  PnNetworkThroatGeometry(net, t, &g);
  *bonded = g.bonded;
  *intact = g.intact;
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGasAtSide(PnNetwork net, PnSide side, PetscBool *reached)
{
  PetscFunctionBeginUser;
  *reached = PETSC_FALSE;
  for (PetscInt h = 0; h < net->nhull && !*reached; h++) {
    const PnThroat *th = &net->throat[net->hull_throat[h]];
    if (th->q == -1 - (PetscInt)side && net->phase[th->p] == PN_GAS) *reached = PETSC_TRUE;
  }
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
