/* A CHOLMOD factor that follows the network matrix by rank updates.
 *
 * Why. Reusing one factor over many steps (YADE's PFV does) costs CG
 * iterations once the matrix has moved from it, and a flip of two cells,
 * or a throat gated open, moves a few entries all the way: CG then needed
 * 5 to 10 iterations instead of 1 to 3 until the factor was rebuilt. Those
 * few entries can be put into the factor instead, by CHOLMOD's
 * update/downdate, at a cost of the order of one triangular solve.
 *
 * What is followed. The network matrix is a sum of couplings and a
 * diagonal,
 *   A = sum_{i<j} c_ij (e_i - e_j)(e_i - e_j)^T + diag(s),
 * with c_ij = -a_ij >= 0 (conductances) and s_i = the row sum >= 0
 * (storage, held sides, held pores). The factor is kept of a matrix M of
 * the same form whose every c_ij and s_i is within a factor (1 +- tol) of
 * A's: each term that moved further is updated (a rank-one change, sign by
 * sign). Then (1 - tol) A <= M <= (1 + tol) A, so CG on M^-1 A converges
 * at a rate bounded by the condition number (1 + tol) / (1 - tol)
 * whatever has changed, and M stays positive definite through every
 * downdate (updates are applied first).
 *
 * The matrix arrives divided by a scale (solve.c scales its diagonal to
 * about 1); M is kept in the units of its factorisation. */
#include "factor.h"
#include <cholmod.h>

#if defined(PETSC_USE_64BIT_INDICES)
  #error "factor.c hands PetscInt arrays to CHOLMOD's int interface"
#endif

struct _p_PnFactor {
  cholmod_common  cm;
  cholmod_factor *L;
  cholmod_dense  *X, *Y, *E; /* cholmod_solve2's reused workspace */
  PetscInt        n;
  int            *pinv;   /* pore -> row of the permuted factor */
  int            *perm;   /* the ordering kept for the next factorisation */
  double          lnz_ordered; /* nnz(L) when that ordering was computed */
  double          lnz;         /* nnz(L) now: updates add fill to the analysis's */
  PetscInt       *mi, *mj; /* M's strict upper couplings, CSR */
  double         *mc, *ms; /* c_ij and s_i of M */
  PetscInt        mcap;    /* allocated length of mj, mc */
  double          scale;   /* the scale M's factorisation was assembled with */
  /* the changed terms of one follow: pore pair (j < 0: the row sum of i) */
  PetscInt *ch_i, *ch_j, *ch_pos;
  double   *ch_delta;
  PetscInt  ch_cap;
  /* the update columns handed to CHOLMOD */
  int    *cp, *ci;
  double *cx;
};

/* The entries a triangular solve reads, which the reuse rule is charged
 * for: CHOLMOD's count stays the analysis's while updates add fill. */
static void count_entries(PnFactor f)
{
  const int *nz = (const int *)f->L->nz;
  f->lnz        = 0;
  for (size_t j = 0; j < f->L->n; j++) f->lnz += nz[j];
}

static PetscErrorCode check_cholmod(PnFactor f, const char *what)
{
  PetscFunctionBeginUser;
  PetscCheck(f->cm.status == CHOLMOD_OK, PETSC_COMM_SELF, PETSC_ERR_LIB, "CHOLMOD %s failed (status %d%s)", what, f->cm.status,
             f->cm.status == CHOLMOD_NOT_POSDEF ? ": the matrix is not positive definite" : f->cm.status == CHOLMOD_OUT_OF_MEMORY ? ": out of memory" : "");
  PetscFunctionReturn(0);
}

PetscErrorCode PnFactorCreate(PnFactor *f)
{
  PetscFunctionBeginUser;
  PetscCall(PetscNew(f));
  cholmod_start(&(*f)->cm);
  /* The factor ends as simplicial LDL', which the update routines need;
   * its triangular solves were also faster than a supernodal factor's (18
   * against 20 ms at 2e5 pores). Packed: room left in every column for
   * the updates' fill slowed every triangular solve, for the few columns
   * that grow, which CHOLMOD moves to the end of the factor instead
   * (unpacked against packed: 2e5 pores 11.2-11.4 against 9.6-9.7 ms a
   * solve; 2e6 jittered 0.326 against 0.297 us/pore, drifting 0.780
   * against 0.720 in 3.16 against 3.48 GB at the peak). It is computed
   * supernodally (dense blocks, BLAS) once the separators are large, by
   * CHOLMOD's own measure, flops per entry of L: at 2e6 pores (295) the supernodal factorisation
   * with its conversion took 5.8-7.5 s against 13.3-14.9 s simplicial; at
   * 6e5 (172) 1.9-2.1 against 2.0-2.4 s; at 2e5 (107) 0.35-0.43 against
   * 0.29-0.35 s. A converted factor keeps the supernodes' explicit zeros:
   * dropping them (final_resymbol) changed neither the solves nor the
   * peak memory at 2e6 pores. A matrix that round-off makes indefinite is
   * refused by the supernodal factorisation, where a simplicial one went
   * on with a negative pivot. */
  (*f)->cm.final_asis        = 0;
  (*f)->cm.final_super       = 0;
  (*f)->cm.final_ll          = 0;
  (*f)->cm.final_pack        = 1;
  (*f)->cm.final_monotonic   = 1;
  (*f)->cm.print             = 0;
  (*f)->cm.supernodal        = CHOLMOD_AUTO;
  (*f)->cm.supernodal_switch = 200;
  PetscFunctionReturn(0);
}

static void free_factor(PnFactor f)
{
  cholmod_free_factor(&f->L, &f->cm);
  cholmod_free_dense(&f->X, &f->cm);
  cholmod_free_dense(&f->Y, &f->cm);
  cholmod_free_dense(&f->E, &f->cm);
}

PetscErrorCode PnFactorDestroy(PnFactor *f)
{
  PetscFunctionBeginUser;
  if (!*f) PetscFunctionReturn(0);
  free_factor(*f);
  cholmod_finish(&(*f)->cm);
  PetscCall(PetscFree((*f)->pinv));
  PetscCall(PetscFree((*f)->perm));
  PetscCall(PetscFree3((*f)->mi, (*f)->mj, (*f)->mc));
  PetscCall(PetscFree((*f)->ms));
  PetscCall(PetscFree4((*f)->ch_i, (*f)->ch_j, (*f)->ch_pos, (*f)->ch_delta));
  PetscCall(PetscFree3((*f)->cp, (*f)->ci, (*f)->cx));
  PetscCall(PetscFree(*f));
  PetscFunctionReturn(0);
}

PetscErrorCode PnFactorForgetOrdering(PnFactor f)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(f->perm));
  PetscFunctionReturn(0);
}

/* CHOLMOD's view of packed, sorted compressed columns we own. */
static cholmod_sparse wrap_columns(PetscInt nrow, PetscInt ncol, const void *p, const void *i, const void *x, int stype)
{
  cholmod_sparse S = {0};
  S.nrow           = (size_t)nrow;
  S.ncol           = (size_t)ncol;
  S.nzmax          = (size_t)((const int *)p)[ncol];
  S.p              = (void *)p;
  S.i              = (void *)i;
  S.x              = (void *)x;
  S.stype          = stype;
  S.itype          = CHOLMOD_INT;
  S.xtype          = CHOLMOD_REAL;
  S.dtype          = CHOLMOD_DOUBLE;
  S.sorted         = 1;
  S.packed         = 1;
  return S;
}

/* A row's sum: round-off of the order of the diagonal's last digits
 * counts as zero (a row of conductances alone sums to that). */
static double row_sum(const PetscInt *aj, const PetscScalar *av, PetscInt lo, PetscInt hi, PetscInt row, double alpha)
{
  double sum = 0, diag = 0;
  for (PetscInt k = lo; k < hi; k++) {
    sum += PetscRealPart(av[k]);
    if (aj[k] == row) diag = PetscRealPart(av[k]);
  }
  return sum > 1e-13 * PetscAbsReal(diag) ? alpha * sum : 0;
}

PetscErrorCode PnFactorBuild(PnFactor f, Mat A, double scale)
{
  const PetscInt    *ai, *aj;
  const PetscScalar *av;
  PetscInt           n, nnz = 0;
  PetscBool          done;
  cholmod_sparse     S;

  PetscFunctionBeginUser;
  free_factor(f);
  PetscCall(MatGetSize(A, &n, NULL));
  PetscCall(MatGetRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &n, &ai, &aj, &done));
  PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "the factor needs the matrix's rows (a SeqAIJ matrix)");
  PetscCall(MatSeqAIJGetArrayRead(A, &av));
  /* A is symmetric, so its rows read as columns are A: CHOLMOD takes the
   * triangle it needs from them, without a copy. */
  S = wrap_columns(n, n, ai, aj, av, 1);
  if (n != f->n || !f->pinv) {
    PetscCall(PetscFree(f->perm));
    PetscCall(PetscFree(f->pinv));
    PetscCall(PetscMalloc1(n, &f->pinv));
  }
  /* The fill-reducing ordering of the last factorisation still fits a
   * network whose pores are the same (flips renumber none; at 2e5 pores
   * the analysis then took 0.026 s instead of 0.094) while the fill it
   * leaves stays within a tenth of a fresh ordering's: checked on the
   * symbolic analysis, before any numeric work. */
  if (f->perm && n == f->n) {
    f->cm.nmethods           = 1;
    f->cm.method[0].ordering = CHOLMOD_GIVEN;
    f->L                     = cholmod_analyze_p(&S, f->perm, NULL, 0, &f->cm);
    PetscCall(check_cholmod(f, "analysis"));
    if (f->cm.lnz > 1.1 * f->lnz_ordered) cholmod_free_factor(&f->L, &f->cm);
  }
  if (!f->L) {
    /* the ordering is kept, so the better of two (by fill) is worth its
     * cost: METIS's left 12 % less memory than AMD's at 2e6 pores */
    f->cm.nmethods           = 2;
    f->cm.method[0].ordering = CHOLMOD_AMD;
    f->cm.method[1].ordering = CHOLMOD_METIS;
    f->L                     = cholmod_analyze(&S, &f->cm);
    PetscCall(check_cholmod(f, "analysis"));
    f->lnz_ordered = f->cm.lnz;
  }
  cholmod_factorize(&S, f->L, &f->cm);
  PetscCall(check_cholmod(f, "factorisation"));
  PetscCall(PetscLogFlops(f->cm.fl));
  count_entries(f);
  if (!f->perm) PetscCall(PetscMalloc1(n, &f->perm));
  PetscCall(PetscArraycpy(f->perm, (int *)f->L->Perm, n));
  /* M: the couplings and row sums just factored */
  for (PetscInt i = 0; i < n; i++)
    for (PetscInt k = ai[i]; k < ai[i + 1]; k++)
      if (aj[k] > i) nnz++;
  if (n != f->n || nnz > f->mcap || !f->mi) {
    PetscCall(PetscFree3(f->mi, f->mj, f->mc));
    PetscCall(PetscFree(f->ms));
    f->mcap = PetscMax(nnz, 1);
    PetscCall(PetscMalloc3(n + 1, &f->mi, f->mcap, &f->mj, f->mcap, &f->mc));
    PetscCall(PetscMalloc1(n, &f->ms));
  }
  f->n = n;
  for (PetscInt k = 0; k < n; k++) f->pinv[((int *)f->L->Perm)[k]] = (int)k;
  f->mi[0] = 0;
  for (PetscInt i = 0, m = 0; i < n; i++) {
    for (PetscInt k = ai[i]; k < ai[i + 1]; k++)
      if (aj[k] > i) {
        f->mj[m]   = aj[k];
        f->mc[m++] = -PetscRealPart(av[k]);
      }
    f->mi[i + 1] = m;
    f->ms[i]     = row_sum(aj, av, ai[i], ai[i + 1], i, 1);
  }
  f->scale = scale;
  PetscCall(MatSeqAIJRestoreArrayRead(A, &av));
  PetscCall(MatRestoreRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &n, &ai, &aj, &done));
  PetscFunctionReturn(0);
}

static PetscBool moved(double now, double kept, double tol)
{
  return PetscAbsReal(now - kept) > tol * PetscMax(PetscAbsReal(now), PetscAbsReal(kept)) ? PETSC_TRUE : PETSC_FALSE;
}

static PetscErrorCode record_change(PnFactor f, PetscInt *count, PetscInt i, PetscInt j, PetscInt pos, double delta)
{
  PetscFunctionBeginUser;
  if (*count == f->ch_cap) {
    PetscInt *ni, *nj, *np;
    double   *nd;
    PetscInt  cap = PetscMax(64, 2 * f->ch_cap);
    PetscCall(PetscMalloc4(cap, &ni, cap, &nj, cap, &np, cap, &nd));
    if (*count) {
      PetscCall(PetscArraycpy(ni, f->ch_i, *count));
      PetscCall(PetscArraycpy(nj, f->ch_j, *count));
      PetscCall(PetscArraycpy(np, f->ch_pos, *count));
      PetscCall(PetscArraycpy(nd, f->ch_delta, *count));
    }
    PetscCall(PetscFree4(f->ch_i, f->ch_j, f->ch_pos, f->ch_delta));
    f->ch_i = ni, f->ch_j = nj, f->ch_pos = np, f->ch_delta = nd;
    f->ch_cap = cap;
    PetscCall(PetscFree3(f->cp, f->ci, f->cx));
    PetscCall(PetscMalloc3(cap + 1, &f->cp, 2 * cap, &f->ci, 2 * cap, &f->cx));
  }
  f->ch_i[*count]     = i;
  f->ch_j[*count]     = j;
  f->ch_pos[*count]   = pos;
  f->ch_delta[*count] = delta;
  (*count)++;
  PetscFunctionReturn(0);
}

/* One sign's terms as the columns of C, rows in the factor's order and
 * sorted: M +-= C C^T. */
static PetscErrorCode apply_terms(PnFactor f, PetscInt count, int update, PetscBool *lost)
{
  cholmod_sparse C;
  PetscInt       ncol = 0, nz = 0;

  PetscFunctionBeginUser;
  f->cp[0] = 0;
  for (PetscInt k = 0; k < count; k++) {
    const double d = f->ch_delta[k];
    double       v;
    if ((d > 0) != (update != 0) || d == 0) continue;
    v = PetscSqrtReal(PetscAbsReal(d));
    if (f->ch_j[k] < 0) {
      f->ci[nz]   = f->pinv[f->ch_i[k]];
      f->cx[nz++] = v;
    } else {
      const int a = f->pinv[f->ch_i[k]], b = f->pinv[f->ch_j[k]];
      f->ci[nz]   = PetscMin(a, b);
      f->cx[nz++] = v;
      f->ci[nz]   = PetscMax(a, b);
      f->cx[nz++] = -v;
    }
    f->cp[++ncol] = (int)nz;
  }
  if (!ncol) PetscFunctionReturn(0);
  C = wrap_columns(f->n, ncol, f->cp, f->ci, f->cx, 0);
  cholmod_updown(update, &C, f->L, &f->cm);
  PetscCall(check_cholmod(f, update ? "update" : "downdate"));
  PetscCall(PetscLogFlops(f->cm.modfl));
  if (!update) {
    /* cholmod_updown carries on through a downdate that round-off has made
     * indefinite (it reports nothing): look at D, the first entry of each
     * column of the simplicial LDL' factor; the caller factorises anew */
    const int    *Lp = f->L->p;
    const double *Lx = f->L->x;
    for (PetscInt j = 0; j < f->n; j++)
      if (!(Lx[Lp[j]] > 0 && PetscIsNormalReal(Lx[Lp[j]]))) *lost = PETSC_TRUE;
  }
  PetscFunctionReturn(0);
}

/* M's coupling pattern merged with A's: the pairs it lacked join (with
 * A's values, all brought in as changes), the pairs whose coupling is now
 * zero leave. Counts when mj is NULL. */
static PetscInt merge_pattern(PnFactor f, const PetscInt *ai, const PetscInt *aj, const PetscScalar *av, double alpha, PetscInt *mi, PetscInt *mj, double *mc)
{
  PetscInt size = 0;
  if (mi) mi[0] = 0;
  for (PetscInt i = 0; i < f->n; i++) {
    PetscInt k = ai[i], m = f->mi[i];
    while (k < ai[i + 1] || m < f->mi[i + 1]) {
      const PetscInt ja = k < ai[i + 1] ? aj[k] : PETSC_MAX_INT, jm = m < f->mi[i + 1] ? f->mj[m] : PETSC_MAX_INT;
      double         c;
      if (ja <= i) {
        k++;
        continue;
      }
      c = jm <= ja ? f->mc[m] : -alpha * PetscRealPart(av[k]);
      if (c != 0) {
        if (mj) {
          mj[size] = PetscMin(ja, jm);
          mc[size] = c;
        }
        size++;
      }
      if (ja <= jm) k++;
      if (jm <= ja) m++;
    }
    if (mi) mi[i + 1] = size;
  }
  return size;
}

static PetscErrorCode grow_pattern(PnFactor f, const PetscInt *ai, const PetscInt *aj, const PetscScalar *av, double alpha)
{
  PetscInt *mi, *mj, size = merge_pattern(f, ai, aj, av, alpha, NULL, NULL, NULL);
  double   *mc;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc3(f->n + 1, &mi, PetscMax(size, 1), &mj, PetscMax(size, 1), &mc));
  merge_pattern(f, ai, aj, av, alpha, mi, mj, mc);
  PetscCall(PetscFree3(f->mi, f->mj, f->mc));
  f->mi = mi, f->mj = mj, f->mc = mc;
  f->mcap = PetscMax(size, 1);
  PetscFunctionReturn(0);
}

PetscErrorCode PnFactorFollow(PnFactor f, Mat A, double scale, double tol, PetscInt *nchanged)
{
  const PetscInt    *ai, *aj;
  const PetscScalar *av;
  PetscInt           n, count = 0;
  PetscBool          done, new_pairs = PETSC_FALSE;
  const double       alpha = scale / f->scale;

  PetscFunctionBeginUser;
  PetscCall(MatGetSize(A, &n, NULL));
  PetscCheck(f->L && n == f->n, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "the factor is of %" PetscInt_FMT " pores, the matrix of %" PetscInt_FMT ": build it again", f->L ? f->n : 0, n);
  PetscCall(MatGetRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &n, &ai, &aj, &done));
  PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "the factor needs the matrix's rows (a SeqAIJ matrix)");
  PetscCall(MatSeqAIJGetArrayRead(A, &av));
  for (PetscInt i = 0; i < n; i++) {
    PetscInt     k = ai[i], m = f->mi[i];
    const double s = row_sum(aj, av, ai[i], ai[i + 1], i, alpha);
    if (moved(s, f->ms[i], tol)) PetscCall(record_change(f, &count, i, -1, i, s - f->ms[i]));
    /* merge the row's couplings beyond the diagonal with M's */
    while (k < ai[i + 1] || m < f->mi[i + 1]) {
      const PetscInt ja = k < ai[i + 1] ? aj[k] : PETSC_MAX_INT, jm = m < f->mi[i + 1] ? f->mj[m] : PETSC_MAX_INT;
      double         c_now, c_kept;
      PetscInt       j, pos;
      if (ja <= i) {
        k++;
        continue;
      }
      j      = PetscMin(ja, jm);
      c_now  = ja == j ? -alpha * PetscRealPart(av[k]) : 0;
      c_kept = jm == j ? f->mc[m] : 0;
      pos    = jm == j ? m : -1;
      if (moved(c_now, c_kept, tol)) {
        PetscCall(record_change(f, &count, i, j, pos, c_now - c_kept));
        if (pos < 0) new_pairs = PETSC_TRUE;
      }
      if (ja == j) k++;
      if (jm == j) m++;
    }
  }
  if (count) {
    PetscBool lost = PETSC_FALSE;
    PetscCall(apply_terms(f, count, 1, &lost));
    PetscCall(apply_terms(f, count, 0, &lost));
    if (lost) {
      free_factor(f);
      count = -1;
    }
  }
  if (count > 0) {
    count_entries(f);
    for (PetscInt c = 0; c < count; c++) {
      if (f->ch_j[c] < 0) f->ms[f->ch_pos[c]] += f->ch_delta[c];
      else if (f->ch_pos[c] >= 0) f->mc[f->ch_pos[c]] += f->ch_delta[c];
    }
    if (new_pairs) PetscCall(grow_pattern(f, ai, aj, av, alpha));
  }
  PetscCall(MatSeqAIJRestoreArrayRead(A, &av));
  PetscCall(MatRestoreRowIJ(A, 0, PETSC_FALSE, PETSC_FALSE, &n, &ai, &aj, &done));
  *nchanged = count;
  PetscFunctionReturn(0);
}

PetscErrorCode PnFactorSolve(PnFactor f, double scale, Vec x, Vec y)
{
  const PetscScalar *xa;
  PetscScalar       *ya;
  cholmod_dense      B = {0};

  PetscFunctionBeginUser;
  PetscCheck(f->L, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "the factor has not been built");
  PetscCall(VecGetArrayRead(x, &xa));
  B.nrow = B.d = B.nzmax = (size_t)f->n;
  B.ncol                 = 1;
  B.x                    = (void *)xa;
  B.xtype                = CHOLMOD_REAL;
  B.dtype                = CHOLMOD_DOUBLE;
  cholmod_solve2(CHOLMOD_A, f->L, &B, NULL, &f->X, NULL, &f->Y, &f->E, &f->cm);
  PetscCall(VecRestoreArrayRead(x, &xa));
  PetscCall(check_cholmod(f, "solve"));
  PetscCall(PetscLogFlops(4 * f->lnz + 2.0 * f->n));
  PetscCall(VecGetArray(y, &ya));
  {
    /* the present A is M times f->scale / scale */
    const double ratio = scale / f->scale, *X = f->X->x;
    for (PetscInt i = 0; i < f->n; i++) ya[i] = ratio * X[i];
  }
  PetscCall(VecRestoreArray(y, &ya));
  PetscFunctionReturn(0);
}
