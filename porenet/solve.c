/* Brine pressure: assembly into a fixed CSR pattern filled in place, the KSP
 * solve, and what follows from the pressures (boundary flow, grain forces,
 * permeability).
 *
 * Pore i, backward Euler over dt (transient) or the dt -> infinity limit
 * (steady):
 *   (V_i/K_f)(p_i - p_i^n)/dt + sum_j g_ij (p_i - p_j) + sum_b g_ib (p_i - p_b)
 *       = -(V_i - V_i^n)/dt
 * The matrix is a weighted graph Laplacian plus a non-negative diagonal:
 * symmetric positive (semi)definite, so CG with algebraic multigrid. */
#include "porenet_impl.h"

typedef struct {
  PetscInt col, throat, end; /* end: 0 -> value at (p, q), 1 -> (q, p) */
} RowEntry;

/* A row holds a pore's few neighbours (three in a triangle): insertion
 * sort, where qsort's calls cost more than the sorting. */
static void sort_row(RowEntry *r, PetscInt m)
{
  for (PetscInt k = 1; k < m; k++) {
    const RowEntry e = r[k];
    PetscInt       j = k;
    for (; j > 0 && r[j - 1].col > e.col; j--) r[j] = r[j - 1];
    r[j] = e;
  }
}

/* The CSR arrays a matrix was created on, freed with the matrix (a
 * preconditioner may hold the previous one after the network has moved
 * on to a new pattern). */
typedef struct {
  PetscInt    *i, *j;
  PetscScalar *a;
} CsrArrays;

static PetscErrorCode csr_arrays_destroy(void *ctx)
{
  CsrArrays *csr = ctx;

  PetscFunctionBeginUser;
  PetscCall(PetscFree3(csr->i, csr->j, csr->a));
  PetscCall(PetscFree(csr));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkFreeSolver(PnNetwork net)
{
  PetscFunctionBeginUser;
  PetscCall(MatDestroy(&net->A));
  PetscCall(MatDestroy(&net->P));
  PetscCall(VecDestroy(&net->x));
  PetscCall(VecDestroy(&net->rhs));
  PetscCall(VecDestroy(&net->r));
  PetscCall(VecDestroy(&net->guess));
  PetscCall(VecDestroy(&net->dp_last));
  PetscCall(PetscFree(net->diag_pos));
  PetscCall(PetscFree(net->throat_pos));
  PetscCall(PetscFree(net->cluster));
  PetscCall(PetscFree(net->sealed));
  PetscFunctionReturn(0);
}

/* Row i of the pattern from the throats of its cell (every throat of a
 * pore is an edge of its cell), written at ja[0..): the columns sorted,
 * the diagonal among them, two throats between the same pores sharing
 * one entry; the diagonal's and the throats' positions recorded from
 * base. ent has room for the cell's throats. Returns the row's length. */
static PetscInt fill_row(PnNetwork net, PetscInt i, RowEntry *ent, PetscInt base, PetscInt *ja)
{
  const PetscInt s = net->cell_ptr[i], m = net->cell_ptr[i + 1] - s;
  PetscInt       nent = 0, len = 0;
  PetscBool      diag_out = PETSC_FALSE;
  for (PetscInt k = 0; k < m; k++) {
    const PetscInt  t  = net->corner_throat_next[s + k];
    const PnThroat *th = &net->throat[t];
    if (th->q >= 0) ent[nent++] = th->p == i ? (RowEntry){th->q, t, 0} : (RowEntry){th->p, t, 1};
  }
  sort_row(ent, nent);
  for (PetscInt k = 0; k <= nent; k++) {
    if (!diag_out && (k == nent || ent[k].col > i)) {
      net->diag_pos[i] = base + len;
      ja[len++]        = i;
      diag_out         = PETSC_TRUE;
    }
    if (k == nent) break;
    if (!(k > 0 && ent[k].col == ent[k - 1].col)) ja[len++] = ent[k].col;
    net->throat_pos[2 * ent[k].throat + ent[k].end] = base + len - 1;
  }
  return len;
}

/* Flips keep every pore's number and cell size and, away from the hull,
 * its number of neighbours: only the rows of the flipped pores and of
 * their neighbours change, and they are written again where they are
 * (O(1) a flip, where building the pattern costs 12 ms at 2e5 pores). The
 * matrix object stays, so this serves only where no PETSc preconditioner
 * holds the pattern (the followed factor reads it again every step).
 * Returns false, having changed nothing the full build does not set, if a
 * row's length changed. */
static PetscErrorCode patch_pattern(PnNetwork net, PetscInt nflips, const PetscInt *pairs, PetscBool *patched)
{
  const PetscInt *ia;
  PetscInt       *ja, *cols;
  PetscContainer  owner;
  CsrArrays      *csr;
  RowEntry       *ent;

  PetscFunctionBeginUser;
  *patched = PETSC_FALSE;
  PetscCall(PetscObjectQuery((PetscObject)net->A, "porenet_csr", (PetscObject *)&owner));
  PetscCheck(owner, PETSC_COMM_SELF, PETSC_ERR_PLIB, "the matrix is not on the pattern's own arrays");
  PetscCall(PetscContainerGetPointer(owner, (void **)&csr));
  ia = csr->i;
  ja = csr->j;
  PetscCall(PetscMalloc2(net->cell_size_max, &ent, net->cell_size_max + 1, &cols));
  *patched = PETSC_TRUE;
  for (PetscInt k = 0; k < 2 * nflips && *patched; k++) {
    const PetscInt p = pairs[k], s = net->cell_ptr[p], m = net->cell_ptr[p + 1] - s;
    for (PetscInt c = -1; c < m && *patched; c++) {
      /* the pore itself, then its neighbours across its throats */
      PetscInt i = p, len;
      if (c >= 0) {
        const PnThroat *th = &net->throat[net->corner_throat_next[s + c]];
        i                  = th->p == p ? th->q : th->p;
        if (i < 0) continue;
      }
      len = fill_row(net, i, ent, ia[i], cols);
      if (len != ia[i + 1] - ia[i]) {
        *patched = PETSC_FALSE;
        PetscCall(PetscInfo(NULL, "pore %" PetscInt_FMT " has %" PetscInt_FMT " neighbours after the flips, %" PetscInt_FMT " before: the pattern is built again\n", i, len - 1, ia[i + 1] - ia[i] - 1));
      } else PetscCall(PetscArraycpy(&ja[ia[i]], cols, len));
    }
  }
  PetscCall(PetscFree2(ent, cols));
  /* the values are filled again before the next solve, which moves the
   * matrix's state */
  PetscFunctionReturn(0);
}

/* The pattern holds every interior throat, open or not: a closed throat
 * contributes an exact zero, so gating never changes the pattern and the
 * values can be refilled in place every step.
 * keep_pc: the pores are the same (flips renumber nothing), so the current
 * preconditioner, built from the previous matrix, stays a good one for the
 * new pattern until its age or the iteration count says otherwise. pairs
 * (2 per flip, nflips of them), if given, name the pores of the flips that
 * are all that changed the cells since the last pattern. */
PetscErrorCode PnNetworkBuildMatrixPattern(PnNetwork net, PetscBool keep_pc, PetscInt nflips, const PetscInt *pairs)
{
  const PetscInt n = net->npore;
  PetscInt      *ia, *ja, nnz = 0;
  CsrArrays     *csr;
  RowEntry      *ent;

  PetscFunctionBeginUser;
  if (!keep_pc && net->factor) PetscCall(PnFactorForgetOrdering(net->factor)); /* renumbered pores */
  if (keep_pc && pairs && net->factor && net->A && net->pattern_patchable && net->throat_pos_size == 2 * net->nthroat) {
    /* whether the factor is stale or not: it is built from the matrix */
    PetscBool patched;
    PetscCall(patch_pattern(net, nflips, pairs, &patched));
    if (patched) PetscFunctionReturn(0);
  }
  keep_pc = keep_pc && net->P && net->pc_age < PnPreconditionerReuseLimit(net) ? PETSC_TRUE : PETSC_FALSE;
  if (keep_pc) {
    PetscInt m;
    PetscCall(MatGetSize(net->P, &m, NULL));
    if (m != n) keep_pc = PETSC_FALSE;
  }
  if (keep_pc) {
    /* The same pores: the preconditioner, the vectors, the pressure
     * history and the per-pore scratch all still fit; only the matrix's
     * pattern is new. */
    PetscCall(MatDestroy(&net->A));
    if (net->throat_pos_size != 2 * net->nthroat) PetscCall(PetscFree(net->throat_pos));
  } else {
    PetscCall(PnNetworkFreeSolver(net));
    /* another number of pores: the KSP must forget the old operator.
     * KSPReset keeps its type and tolerances but drops viewers such as
     * -ksp_view, so the options are read again. */
    PetscCall(KSPReset(net->ksp));
    PetscCall(KSPSetFromOptions(net->ksp));
  }
  /* a row holds its diagonal and at most one entry per corner of its cell */
  PetscCall(PetscNew(&csr));
  PetscCall(PetscCalloc3(n + 1, &csr->i, n + net->ncorner, &csr->j, n + net->ncorner, &csr->a));
  ia = csr->i;
  ja = csr->j;
  if (!net->diag_pos) {
    PetscCall(PetscMalloc1(n, &net->diag_pos));
    PetscCall(PetscMalloc1(n, &net->cluster));
    PetscCall(PetscMalloc1(n, &net->sealed));
  }
  if (!net->throat_pos) {
    PetscCall(PetscMalloc1(2 * net->nthroat, &net->throat_pos));
    net->throat_pos_size = 2 * net->nthroat;
  }
  for (PetscInt t = 0; t < 2 * net->nthroat; t++) net->throat_pos[t] = -1;
  net->cell_size_max = 0;
  for (PetscInt i = 0; i < n; i++) net->cell_size_max = PetscMax(net->cell_size_max, net->cell_ptr[i + 1] - net->cell_ptr[i]);
  PetscCall(PetscMalloc1(net->cell_size_max, &ent));
  ia[0] = 0;
  for (PetscInt i = 0; i < n; i++) {
    nnz += fill_row(net, i, ent, nnz, &ja[nnz]);
    ia[i + 1] = nnz;
  }
  PetscCall(PetscFree(ent));
  /* The matrix is made on these arrays, not a copy: at 2e5 pores, copying
   * them in through PETSc's preallocation took most of the 35 ms this
   * pattern cost after every step that flipped a cell. */
  PetscCall(MatCreateSeqAIJWithArrays(PETSC_COMM_SELF, n, n, ia, ja, csr->a, &net->A));
  {
    PetscContainer owner;
    PetscCall(PetscContainerCreate(PETSC_COMM_SELF, &owner));
    PetscCall(PetscContainerSetPointer(owner, csr));
    PetscCall(PetscContainerSetUserDestroy(owner, csr_arrays_destroy));
    PetscCall(PetscObjectCompose((PetscObject)net->A, "porenet_csr", (PetscObject)owner));
    PetscCall(PetscContainerDestroy(&owner));
  }
  {
    /* PETSc's only copy of the columns is the inodes it may find at
     * assembly (runs of rows with the same columns, which a pore network
     * all but never has): a patch would leave them stale */
    PetscInt inodes;
    PetscCall(MatInodeGetInodeSizes(net->A, &inodes, NULL, NULL));
    net->pattern_patchable = inodes == 0 ? PETSC_TRUE : PETSC_FALSE;
  }
  PetscCall(MatSetOption(net->A, MAT_NEW_NONZERO_LOCATION_ERR, PETSC_TRUE));
  PetscCall(MatSetOption(net->A, MAT_SYMMETRIC, PETSC_TRUE));
  PetscCall(MatSetOption(net->A, MAT_SPD, PETSC_TRUE));
  {
    /* The in-place fill relies on PETSc storing exactly this CSR, and
     * PETSc (a build without debugging) trusts it to be sorted, without
     * repeats and with its diagonal: checked here, O(nnz). */
    const PetscInt *ai, *aj;
    PetscInt        nr;
    PetscBool       done;
    PetscCall(MatGetRowIJ(net->A, 0, PETSC_FALSE, PETSC_FALSE, &nr, &ai, &aj, &done));
    PetscCheck(done && nr == n && ai == ia && aj == ja, PETSC_COMM_SELF, PETSC_ERR_PLIB, "matrix storage differs from the built pattern");
    PetscCall(MatRestoreRowIJ(net->A, 0, PETSC_FALSE, PETSC_FALSE, &nr, &ai, &aj, &done));
    for (PetscInt i = 0; i < n; i++) {
      for (PetscInt k = ia[i] + 1; k < ia[i + 1]; k++) PetscCheck(ja[k - 1] < ja[k], PETSC_COMM_SELF, PETSC_ERR_PLIB, "row %" PetscInt_FMT " of the matrix pattern is not sorted", i);
      PetscCheck(ja[net->diag_pos[i]] == i, PETSC_COMM_SELF, PETSC_ERR_PLIB, "row %" PetscInt_FMT " of the matrix pattern has no diagonal", i);
    }
  }
  net->nnz = nnz;
  if (!net->x) {
    PetscCall(MatCreateVecs(net->A, &net->x, &net->rhs));
    PetscCall(VecDuplicate(net->x, &net->r));
    PetscCall(VecDuplicate(net->x, &net->guess));
  }
  if (!net->dp_last) {
    PetscCall(VecDuplicate(net->x, &net->dp_last));
    net->dp_last_dt = 0;
  }
  if (!keep_pc) net->pc_age = PN_PC_STALE;
  PetscFunctionReturn(0);
}

/* Marks pores of clusters (connected through open throats) that reach no
 * open fixed-pressure boundary: sealed[i] = 1. Returns their number. */
static PetscInt find_sealed_pores(PnNetwork net, PetscInt *sealed)
{
  PetscInt *parent = net->cluster, count = 0;
  for (PetscInt i = 0; i < net->npore; i++) {
    parent[i] = i;
    sealed[i] = 1;
  }
  for (PetscInt t = 0; t < net->nthroat; t++) {
    const PnThroat *th = &net->throat[t];
    if (th->q >= 0 && PnFlowConductance(net, t) > 0) {
      PetscInt a = PnFindRoot(parent, th->p), b = PnFindRoot(parent, th->q);
      if (a != b) parent[a] = b;
    }
  }
  for (PetscInt h = 0; h < net->nhull; h++) {
    const PetscInt  t  = net->hull_throat[h];
    const PnThroat *th = &net->throat[t];
    if (net->bc_type[-1 - th->q] == PN_BC_PRESSURE && PnFlowConductance(net, t) > 0) sealed[PnFindRoot(parent, th->p)] = 0;
  }
  for (PetscInt i = 0; i < net->npore; i++)
    if (net->phase[i] == PN_FILLING) sealed[PnFindRoot(parent, i)] = 0; /* a held pore fixes its cluster's level */
  for (PetscInt i = 0; i < net->npore; i++) {
    sealed[i] = net->phase[i] == PN_BRINE ? sealed[PnFindRoot(parent, i)] : 0; /* gas and filling pores are held */
    count += sealed[i];
  }
  return count;
}

/* A transient step of compressible brine. PETSC_INFINITY is finite
 * (PETSC_MAX_REAL / 4): test against it, not isinf. */
static PetscBool compressible_step(const PnNetwork net, double dt)
{
  return dt > 0 && net->Kf < PETSC_INFINITY ? PETSC_TRUE : PETSC_FALSE;
}

/* A brine pore that no open throat reaches and whose swept volume (its
 * cell less the grain area in it) is not positive holds no brine in the
 * measure the volume balance uses: overlapping grains cover its cell. Its
 * swept volume still changes with the overlaps, and K_f dV / V of that over
 * the capacity its lenses leave (1e-12 m^3 for 2e-15 a coupling in a
 * weakly bonded sample) was a spring too stiff for the coupling: its
 * pressure alternated between +-1e8 Pa and grew until a grain went through
 * a wall. Such a dry pocket keeps its pressure and its brine (nothing can
 * flow in or out) until a throat opens; while it stays sealed its record
 * of brine stays what it was when it went dry, so a cell that opens again
 * stays held too, as a void brine cannot reach. Returns their number. */
PetscInt PnNetworkFindDryPockets(PnNetwork net, PetscInt *pocket)
{
  PetscInt candidates = 0, count = 0;
  for (PetscInt i = 0; i < net->npore; i++) {
    pocket[i] = net->phase[i] == PN_BRINE && (net->pore_swept[i] <= 0 || net->volume_prev[i] <= 0);
    candidates += pocket[i];
  }
  if (!candidates) return 0; /* as in most steps: no pass over the throats */
  for (PetscInt t = 0; t < net->nthroat; t++) {
    const PnThroat *th = &net->throat[t];
    if (PnFlowConductance(net, t) <= 0) continue;
    if (th->q >= 0) pocket[th->p] = pocket[th->q] = 0;
    else if (net->bc_type[-1 - th->q] == PN_BC_PRESSURE) pocket[th->p] = 0;
  }
  for (PetscInt i = 0; i < net->npore; i++) count += pocket[i];
  return count;
}

/* dt <= 0: steady (or incompressible) system. */
static PetscErrorCode assemble(PnNetwork net, double dt, PetscInt *nsealed)
{
  PetscScalar    *a, *b;
  PetscInt       *sealed       = net->sealed;
  const PetscBool compressible = compressible_step(net, dt);

  PetscFunctionBeginUser;
  PetscCall(MatSeqAIJGetArray(net->A, &a));
  PetscCall(VecGetArray(net->rhs, &b));
  PetscCall(PetscArrayzero(a, net->nnz));
  PetscCall(PetscArrayzero(b, net->npore));
  for (PetscInt t = 0; t < net->nthroat; t++) {
    const PnThroat *th = &net->throat[t];
    const double    g  = PnFlowConductance(net, t);
    if (g == 0) continue;
    if (th->q >= 0 && (net->phase[th->p] == PN_FILLING) != (net->phase[th->q] == PN_FILLING)) {
      /* a filling pore is held: its pressure enters its brine neighbour's
       * right-hand side, as a held side's does */
      const PetscInt f = net->phase[th->p] == PN_FILLING ? th->p : th->q, j = f == th->p ? th->q : th->p;
      a[net->diag_pos[j]] += g;
      b[j] += g * PnFillingPressure(net, f);
    } else if (net->phase[th->p] == PN_FILLING) continue; /* between held pores */
    else if (th->q >= 0) {
      a[net->diag_pos[th->p]] += g;
      a[net->diag_pos[th->q]] += g;
      a[net->throat_pos[2 * t]] -= g;
      a[net->throat_pos[2 * t + 1]] -= g;
    } else if (net->bc_type[-1 - th->q] == PN_BC_PRESSURE) {
      a[net->diag_pos[th->p]] += g;
      b[th->p] += g * net->bc_pressure[-1 - th->q];
    }
  }
  /* The brine a pore holds after the step, V + V p / K_f, less what it
   * held, volume_prev + stored_prev, is what flowed in: brine mass is
   * conserved also while V changes (storage written as V^(n+1) dp / K_f
   * is off by dV p / K_f). */
  if (dt > 0 && net->have_volume_prev)
    for (PetscInt i = 0; i < net->npore; i++)
      if (net->phase[i] == PN_BRINE) b[i] -= (net->pore_swept[i] - net->volume_prev[i]) / dt;
  *nsealed = 0;
  if (compressible) {
    if (net->have_volume_prev) *nsealed = PnNetworkFindDryPockets(net, sealed);
    for (PetscInt i = 0; i < net->npore; i++) {
      const double c = net->phase[i] == PN_BRINE ? net->pore_volume[i] * (1 / net->Kf) / dt : 0;
      a[net->diag_pos[i]] += c;
      if (net->phase[i] == PN_BRINE) b[i] += net->stored_prev[i] / dt;
    }
  } else {
    *nsealed = find_sealed_pores(net, sealed);
    if (*nsealed && dt > 0 && net->have_volume_prev) {
      /* An incompressible sealed cluster whose volume changes has no
       * solution. Checked per cluster (one growing must not hide another
       * shrinking), against round-off of its own volume. */
      double  *change, *volume;
      PetscInt worst = -1;
      PetscCall(PetscCalloc2(net->npore, &change, net->npore, &volume));
      for (PetscInt i = 0; i < net->npore; i++)
        if (sealed[i]) {
          const PetscInt root = PnFindRoot(net->cluster, i);
          change[root] += net->pore_swept[i] - net->volume_prev[i];
          volume[root] += net->pore_volume[i];
        }
      for (PetscInt i = 0; i < net->npore; i++)
        if (volume[i] > 0 && PetscAbsReal(change[i]) > 1e-12 * volume[i] && (worst < 0 || PetscAbsReal(change[i]) > PetscAbsReal(change[worst]))) worst = i;
      if (worst >= 0) {
        const double rate = change[worst] / dt, vol = volume[worst];
        PetscCall(PetscFree2(change, volume));
        PetscCall(MatSeqAIJRestoreArray(net->A, &a));
        PetscCall(VecRestoreArray(net->rhs, &b));
        SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_INCOMP,
                "a cluster of incompressible brine (%g m^3) is sealed from every fixed-pressure side while its volume changes by %g m^3/s: "
                "no pressure satisfies that; give a finite -porenet_bulk_modulus",
                vol, rate);
      }
      PetscCall(PetscFree2(change, volume));
    }
  }
  {
    /* Conductances in SI are 1e-10 to 1e-25: scale to a unit diagonal so
     * that absolute thresholds inside solvers (zero pivots of a direct
     * factorisation, AMG strength) see O(1) numbers. */
    double dmax = 0;
    for (PetscInt i = 0; i < net->npore; i++) dmax = PetscMax(dmax, PetscRealPart(a[net->diag_pos[i]]));
    net->matrix_scale = dmax > 0 ? dmax : 1;
    if (dmax > 0) {
      const double inv = 1 / dmax; /* a division per entry was a seventh of the assembly */
      for (PetscInt k = 0; k < net->nnz; k++) a[k] *= inv;
      for (PetscInt i = 0; i < net->npore; i++) b[i] *= inv;
    }
  }
  if (*nsealed) {
    /* A sealed incompressible cluster has no equation for its level, a dry
     * pocket no brine to change: hold them (identity rows). No other row
     * couples to them, so symmetry is kept. */
    for (PetscInt t = 0; t < net->nthroat; t++)
      if (net->throat[t].q >= 0 && sealed[net->throat[t].p]) a[net->throat_pos[2 * t]] = a[net->throat_pos[2 * t + 1]] = 0;
    for (PetscInt i = 0; i < net->npore; i++)
      if (sealed[i]) {
        a[net->diag_pos[i]] = 1;
        b[i]                = net->pressure[i];
      }
  }
  /* Gas pores (no brine throat reaches them) hold the gas pressure,
   * filling pores the gas pressure less their meniscus's. */
  for (PetscInt i = 0; i < net->npore; i++)
    if (net->phase[i] != PN_BRINE) {
      a[net->diag_pos[i]] = 1;
      b[i]                = net->phase[i] == PN_GAS ? net->gas_pressure : PnFillingPressure(net, i);
    }
  PetscCall(MatSeqAIJRestoreArray(net->A, &a));
  PetscCall(VecRestoreArray(net->rhs, &b));
  PetscFunctionReturn(0);
}

/* The first guess: the last pressures or, after a transient solve, their
 * linear extrapolation over dt, when at the last solve the extrapolation
 * of the change before it had come within half of that solve's change
 * (judged where the change is formed, at no cost of its own: a residual
 * of each guess here cost two matrix products a solve). The margin keeps
 * a step in a boundary pressure or a burst of invasion, which the
 * extrapolation misses by about all of it, from being extrapolated into
 * the solve after it. After a reset of the history (dp_last_dt = 0) the
 * first two solves start from the last pressures. A better guess saves
 * iterations only: the answer meets the same tolerance either way. */
static PetscErrorCode initial_guess(PnNetwork net, double dt)
{
  PetscScalar *g;

  PetscFunctionBeginUser;
  PetscCall(VecGetArray(net->guess, &g));
  PetscCall(PetscArraycpy(g, net->pressure, net->npore));
  PetscCall(VecRestoreArray(net->guess, &g));
  if (dt > 0 && net->dp_last_dt > 0 && net->extrapolate) PetscCall(VecAXPY(net->guess, dt / net->dp_last_dt, net->dp_last));
  PetscFunctionReturn(0);
}

/* A preconditioner built for another time step (or for the steady system)
 * has the wrong storage diagonal: reused, it costs more iterations than a
 * fresh one (25 against 1 at 2e5 pores, steady to dt = 1e-6 s). */
static PetscBool preconditioner_fits_dt(PnNetwork net, double dt)
{
  if (dt <= 0 || net->pc_dt <= 0) return dt <= 0 && net->pc_dt <= 0 ? PETSC_TRUE : PETSC_FALSE;
  return dt < 2 * net->pc_dt && net->pc_dt < 2 * dt ? PETSC_TRUE : PETSC_FALSE;
}

static PetscErrorCode solve(PnNetwork net, double dt)
{
  PetscInt           nsealed = 0, its;
  PetscLogDouble     flops_setup = 0, flops_solve = 0;
  KSPConvergedReason reason;
  const PetscBool    compressible = compressible_step(net, dt);
  PetscBool          fresh, pockets;
  PetscScalar       *x;

  PetscFunctionBeginUser;
  if (net->npore == 0) PetscFunctionReturn(0);
  PetscCall(PetscLogEventBegin(PN_EVENT_ASSEMBLE, 0, 0, 0, 0));
  PetscCall(assemble(net, dt, &nsealed));
  PetscCall(PetscLogEventEnd(PN_EVENT_ASSEMBLE, 0, 0, 0, 0));
  if (nsealed) PetscCall(PetscInfo(NULL, "%" PetscInt_FMT " pores %s keep their pressure\n", nsealed, compressible ? "sealed and dry" : "sealed from every fixed-pressure side"));
  PetscCall(PetscLogEventBegin(PN_EVENT_SOLVE, 0, 0, 0, 0));
  PetscCall(initial_guess(net, dt));
  fresh = net->pc_age >= PnPreconditionerReuseLimit(net) || !preconditioner_fits_dt(net, dt) ? PETSC_TRUE : PETSC_FALSE;
  for (;;) {
    if (fresh) {
      /* the preconditioner is built from the matrix being solved */
      PetscCall(PetscObjectReference((PetscObject)net->A));
      PetscCall(MatDestroy(&net->P));
      net->P = net->A;
    }
    PetscCall(KSPSetOperators(net->ksp, net->A, net->P));
    PetscCall(KSPSetReusePreconditioner(net->ksp, fresh ? PETSC_FALSE : PETSC_TRUE));
    PetscCall(PetscGetFlops(&flops_setup));
    if (net->cholmod_simplicial && fresh) PetscCall(PetscOptionsSetValue(NULL, "-mat_cholmod_factor", "simplicial"));
    PetscCall(KSPSetUp(net->ksp)); /* a fresh preconditioner is built here */
    if (net->cholmod_simplicial && fresh) PetscCall(PetscOptionsClearValue(NULL, "-mat_cholmod_factor"));
    if (net->factor && fresh) {
      PetscCall(PetscLogEventBegin(PN_EVENT_FACTOR_BUILD, 0, 0, 0, 0));
      PetscCall(PnFactorBuild(net->factor, net->A, net->matrix_scale));
      PetscCall(PetscLogEventEnd(PN_EVENT_FACTOR_BUILD, 0, 0, 0, 0));
      net->factor_changes = 0;
    }
    PetscCall(PetscGetFlops(&flops_solve));
    flops_setup = flops_solve - flops_setup;
    if (net->factor && !fresh) {
      /* the factor's updates are part of what reusing it costs */
      PetscCall(PetscLogEventBegin(PN_EVENT_FACTOR_FOLLOW, 0, 0, 0, 0));
      PetscCall(PnFactorFollow(net->factor, net->A, net->matrix_scale, net->factor_tol, &net->factor_changes));
      PetscCall(PetscLogEventEnd(PN_EVENT_FACTOR_FOLLOW, 0, 0, 0, 0));
      if (net->factor_changes < 0) {
        fresh = PETSC_TRUE;
        continue;
      }
    }
    PetscCall(VecCopy(net->guess, net->x));
    PetscCall(KSPSolve(net->ksp, net->rhs, net->x));
    PetscCall(KSPGetConvergedReason(net->ksp, &reason));
    PetscCall(KSPGetIterationNumber(net->ksp, &its));
    /* CG tests a recursively updated residual, which drifts from the true
     * one when the matrix is ill-conditioned; what callers rely on (mass
     * balance) is the true residual, so check it and continue from the
     * current answer while that still makes progress (it cannot go below
     * the round-off of A x). */
    if (reason > 0 && net->true_residual_check) {
      PetscReal rtol, rnorm, bnorm, last = PETSC_MAX_REAL;
      PetscCall(KSPGetTolerances(net->ksp, &rtol, NULL, NULL, NULL));
      PetscCall(VecNorm(net->rhs, NORM_2, &bnorm));
      for (int restart = 0; restart < 5; restart++) {
        PetscInt more;
        PetscCall(MatResidual(net->A, net->rhs, net->x, net->r));
        PetscCall(VecNorm(net->r, NORM_2, &rnorm));
        if (rnorm <= rtol * bnorm || rnorm > 0.5 * last) break;
        last = rnorm;
        PetscCall(KSPSolve(net->ksp, net->rhs, net->x));
        PetscCall(KSPGetConvergedReason(net->ksp, &reason));
        PetscCall(KSPGetIterationNumber(net->ksp, &more));
        its += more;
        if (reason < 0) break;
      }
    }
    /* A stale preconditioner is the likeliest cause of a failure: retry once
     * with a fresh one before calling the solve diverged. */
    if (reason < 0 && !fresh) {
      fresh = PETSC_TRUE;
      continue;
    }
    break;
  }
  PetscCall(KSPGetResidualNorm(net->ksp, &net->last_rnorm));
  {
    PetscLogDouble now;
    PetscCall(PetscGetFlops(&now));
    flops_solve = now - flops_solve;
  }
  PetscCall(PetscLogEventEnd(PN_EVENT_SOLVE, 0, 0, 0, 0));
  PetscCheck(reason > 0, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
             "pressure solve (%" PetscInt_FMT " pores) did not converge: %s after %" PetscInt_FMT " iterations, residual norm %g; "
             "try other -ksp_type/-pc_type or check for NaN in the input",
             net->npore, KSPConvergedReasons[reason], its, (double)net->last_rnorm);
  net->last_iterations = its;
  /* When reuse stops paying. A preconditioner whose set-up PETSc counts
   * in flops (a factorisation) is rebuilt once a solve has cost more than
   * the average step of its cycle so far, set-up included: the average
   * falls while the solves cost less than it and, once they cost more
   * (they grow as the matrix moves from the factor), it only rises. That
   * is the cycle of least cost per step, judged on the last solve, with
   * no clock, so a run repeats exactly (a followed 2e5-pore factor counts
   * the flops of 26 of its triangular solves). A factor one step stale
   * already costs CG two iterations more than a fresh one, and about as
   * many for many steps after: solves that stay a constant excess above
   * the first are not what a rebuild buys back, so the rule that rebuilt
   * once the excess reached the set-up (ski rental) rebuilt far too often.
   * One that is not counted (hypre's) is rebuilt when the iterations
   * exceed twice their first count plus four. */
  if (fresh) {
    net->pc_age            = 0;
    net->pc_dt             = dt;
    net->pc_iterations_ref = its;
    net->pc_setup_flops    = flops_setup;
    net->pc_cycle_flops    = flops_setup + flops_solve;
  } else if (net->pc_setup_flops > 0) {
    net->pc_cycle_flops += flops_solve;
    if (flops_solve * (net->pc_age + 1) > net->pc_cycle_flops) {
      PetscCall(PetscInfo(NULL, "preconditioner rebuilt after %" PetscInt_FMT " solves: the last cost %g flops, more than their average %g with the set-up's %g\n", net->pc_age + 1, flops_solve,
                          net->pc_cycle_flops / (net->pc_age + 1), net->pc_setup_flops));
      net->pc_age = PN_PC_STALE;
    }
  } else if (its > 2 * net->pc_iterations_ref + 4) net->pc_age = PN_PC_STALE;
  net->pc_age++;
  PetscCall(VecGetArray(net->x, &x));
  /* a dry pocket keeps its pressure exactly, not to the solver's tolerance */
  pockets = nsealed && compressible ? PETSC_TRUE : PETSC_FALSE;
  for (PetscInt i = 0; pockets && i < net->npore; i++)
    if (net->sealed[i]) x[i] = net->pressure[i];
  /* A filling pore's brine is held by its menisci: the change of its
   * volume is the gas's. */
  if (dt > 0 && net->have_volume_prev)
    for (PetscInt i = 0; i < net->npore; i++)
      if (net->phase[i] == PN_FILLING) net->fill_volume[i] += net->pore_swept[i] - net->volume_prev[i];
  {
    /* how far this solve's two possible guesses were from its answer */
    const double s      = dt > 0 && net->dp_last_dt > 0 ? dt / net->dp_last_dt : 0;
    double       missed = 0, missed_extrapolated = 0;
    PetscScalar *dp;
    PetscCall(VecGetArray(net->dp_last, &dp));
    for (PetscInt i = 0; i < net->npore; i++) {
      const double change = x[i] - net->pressure[i], miss = change - s * dp[i];
      missed += change * change;
      missed_extrapolated += miss * miss;
      dp[i] = change;
    }
    PetscCall(VecRestoreArray(net->dp_last, &dp));
    net->extrapolate = s > 0 && missed_extrapolated < 0.25 * missed ? PETSC_TRUE : PETSC_FALSE;
    net->dp_last_dt  = dt > 0 ? dt : 0;
  }
  PetscCall(PetscArraycpy(net->pressure, x, net->npore));
  PetscCall(VecRestoreArray(net->x, &x));
  /* a dry pocket keeps its record of brine: none flowed in or out */
  for (PetscInt i = 0; i < net->npore; i++) {
    if (pockets && net->sealed[i]) continue;
    net->volume_prev[i] = net->pore_swept[i];
    if (net->phase[i] != PN_FILLING) net->stored_prev[i] = net->phase[i] == PN_BRINE ? PnStoredByCompression(net, i) : 0; /* a filling pore keeps its share */
  }
  net->have_volume_prev = PETSC_TRUE;
  net->split_valid      = PETSC_FALSE; /* the undrained split starts again from these */
  PetscFunctionReturn(0);
}

void PnNetworkBoundaryInflows(PnNetwork net, const double *pressure, double q[PN_NSIDES])
{
  for (int s = 0; s < PN_NSIDES; s++) q[s] = 0;
  for (PetscInt h = 0; h < net->nhull; h++) {
    const PetscInt  t    = net->hull_throat[h];
    const PnThroat *th   = &net->throat[t];
    const PnSide    side = (PnSide)(-1 - th->q);
    if (net->bc_type[side] == PN_BC_PRESSURE) q[side] += PnFlowConductance(net, t) * (net->bc_pressure[side] - pressure[th->p]);
  }
}

PetscErrorCode PnNetworkSolveSteady(PnNetwork net)
{
  PetscFunctionBeginUser;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() before solving");
  PetscCall(solve(net, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkSolveTransient(PnNetwork net, double dt)
{
  PetscFunctionBeginUser;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() before solving");
  PetscCheck(dt > 0 && PetscIsNormalReal(dt), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "time step %g must be positive and finite", dt);
  PetscCall(solve(net, dt));
  {
    double q[PN_NSIDES];
    PnNetworkBoundaryInflows(net, net->pressure, q);
    for (int s = 0; s < PN_NSIDES; s++) net->brine_outflow -= q[s] * dt;
  }
  PetscCall(PnNetworkAdvanceFilling(net, dt));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkGetBoundaryInflow(PnNetwork net, PnSide side, double *inflow)
{
  double q[PN_NSIDES];

  PetscFunctionBeginUser;
  PetscCheck(side >= 0 && side < PN_NSIDES, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "no box side %d", (int)side);
  PnNetworkBoundaryInflows(net, net->pressure, q);
  *inflow = q[side];
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkComputeForces(PnNetwork net, double *f)
{
  return PnNetworkComputeForcesFrom(net, net->pressure, f);
}

PetscErrorCode PnNetworkComputeForcesFrom(PnNetwork net, const double *pressure, double *f)
{
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(PN_EVENT_FORCES, 0, 0, 0, 0));
  PetscCall(PetscArrayzero(f, 2 * net->ngrain));
  for (PetscInt p = 0; p < net->npore; p++) {
    const double ph = pressure[p] * net->h;
    for (PetscInt k = net->cell_ptr[p]; k < net->cell_ptr[p + 1]; k++) {
      const PetscInt g = net->cell_grain[k];
      f[2 * g] += ph * net->corner_force[2 * k];
      f[2 * g + 1] += ph * net->corner_force[2 * k + 1];
    }
  }
  /* A grain's segment past the opposite edge (corner_leak) lies in the
   * pore across it: there its arc sees that pore's pressure, or the held
   * side's beyond the hull, not its own cell's. */
  for (PetscInt k = 0; k < net->nleak; k++) {
    const PnLeak  *l  = &net->leak[k];
    const PetscInt to = PnLeakRecipient(net, l), g = net->cell_grain[l->corner];
    const double   p  = pressure[l->pore], dph = (p - (to >= 0 ? pressure[to] : net->bc_type[-1 - to] == PN_BC_PRESSURE ? net->bc_pressure[-1 - to] : p)) * net->h;
    f[2 * g] += dph * l->arc[0];
    f[2 * g + 1] += dph * l->arc[1];
  }
  for (PetscInt h = 0; h < net->nhull; h++) {
    const PetscInt  t    = net->hull_throat[h];
    const PnThroat *th   = &net->throat[t];
    const PnSide    side = (PnSide)(-1 - th->q);
    const double    ph   = (net->bc_type[side] == PN_BC_PRESSURE ? net->bc_pressure[side] : pressure[th->p]) * net->h;
    f[2 * th->a] += ph * net->exterior_force[4 * t];
    f[2 * th->a + 1] += ph * net->exterior_force[4 * t + 1];
    f[2 * th->b] += ph * net->exterior_force[4 * t + 2];
    f[2 * th->b + 1] += ph * net->exterior_force[4 * t + 3];
  }
  PetscCall(PetscLogEventEnd(PN_EVENT_FORCES, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Solves into the network's own arrays, so the state of a running
 * simulation (pressures, volume history, boundaries) is saved and put back. */
PetscErrorCode PnNetworkPermeability(PnNetwork net, double *kx, double *ky)
{
  PnBCType     saved_type[PN_NSIDES];
  double       saved_p[PN_NSIDES], *saved_pressure, *saved_volume, *saved_stored;
  PetscBool    saved_have = net->have_volume_prev;
  const double w = net->box[1] - net->box[0], hgt = net->box[3] - net->box[2];

  PetscFunctionBeginUser;
  PetscCheck(net->setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "call PnNetworkSetUp() before PnNetworkPermeability()");
  PetscCheck(net->npore > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "the pack has no pores: no permeability");
  PetscCall(PetscArraycpy(saved_type, net->bc_type, PN_NSIDES));
  PetscCall(PetscArraycpy(saved_p, net->bc_pressure, PN_NSIDES));
  PetscCall(PetscMalloc3(net->npore, &saved_pressure, net->npore, &saved_volume, net->npore, &saved_stored));
  PetscCall(PetscArraycpy(saved_pressure, net->pressure, net->npore));
  PetscCall(PetscArraycpy(saved_volume, net->volume_prev, net->npore));
  PetscCall(PetscArraycpy(saved_stored, net->stored_prev, net->npore));
  for (int dir = 0; dir < 2; dir++) {
    const PnSide in = dir ? PN_SIDE_YMIN : PN_SIDE_XMIN, out = dir ? PN_SIDE_YMAX : PN_SIDE_XMAX;
    double       q;
    for (int s = 0; s < PN_NSIDES; s++) PetscCall(PnNetworkSetBoundary(net, (PnSide)s, (s == (int)in || s == (int)out) ? PN_BC_PRESSURE : PN_BC_NOFLOW, s == (int)in ? 1.0 : 0.0));
    PetscCall(PetscArrayzero(net->pressure, net->npore));
    PetscCall(PnNetworkSolveSteady(net));
    PetscCall(PnNetworkGetBoundaryInflow(net, in, &q));
    /* Darcy over the box: Q = (k / mu) (h * width) * dp / length, dp = 1 Pa */
    if (dir) *ky = q * net->mu * hgt / (net->h * w);
    else *kx = q * net->mu * w / (net->h * hgt);
  }
  for (int s = 0; s < PN_NSIDES; s++) PetscCall(PnNetworkSetBoundary(net, (PnSide)s, saved_type[s], saved_p[s]));
  PetscCall(PetscArraycpy(net->pressure, saved_pressure, net->npore));
  PetscCall(PetscArraycpy(net->volume_prev, saved_volume, net->npore));
  PetscCall(PetscArraycpy(net->stored_prev, saved_stored, net->npore));
  net->have_volume_prev = saved_have;
  PetscCall(PetscFree3(saved_pressure, saved_volume, saved_stored));
  PetscFunctionReturn(0);
}

static PetscErrorCode apply_factor(PC pc, Vec x, Vec y)
{
  PnNetwork net;

  PetscFunctionBeginUser;
  PetscCall(PCShellGetContext(pc, &net));
  PetscCall(PnFactorSolve(net->factor, net->matrix_scale, x, y));
  PetscFunctionReturn(0);
}

PetscErrorCode PnNetworkUseFactorUpdates(PnNetwork net)
{
  PC pc;

  PetscFunctionBeginUser;
  PetscCall(PnFactorCreate(&net->factor));
  PetscCall(KSPGetPC(net->ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(PCShellSetContext(pc, net));
  PetscCall(PCShellSetApply(pc, apply_factor));
  PetscCall(PCShellSetName(pc, "porenet: CHOLMOD factor followed by rank updates"));
  net->pc_age = PN_PC_STALE;
  PetscFunctionReturn(0);
}
