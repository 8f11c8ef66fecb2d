/* fc_static.c: the exact static force set over the network's slack patterns (fc_static.h):
 * pattern search by depth-first LP feasibility, and maxima as the best per-pattern LP. */
#include "fc_static.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_dense.h"
#include "fc_kin.h"
#include "fc_lp.h"

#define BIGX 1e4 /* mm: node displacements are far inside this */
#define BIGT 1e5 /* N */
#define BIGF 1e5 /* N */

/* assignment of the internal elements: 0 undecided, 1 taut, 2 slack */
typedef struct {
  const fc_model *m;
  const fc_static_set *s;
  double r[FC_MAXE][FC_NJ]; /* moment arms at q */
  double J[3][FC_NJ];
  double nJ[FC_NJ];   /* a unit vector spanning J's null space */
  double R[9];        /* the distal frame (columns: its axes in the base frame) */
  int inner[FC_MAXE]; /* each element's index among the internal ones, -1 for an input element */
  int ntot;           /* variables: t, x, T (internal), f */
} lpctx;

static int var_t(int i) { return i; }
static int var_x(const lpctx *c, int n) {
  (void)c;
  return FC_NT + n;
}
static int var_T(const lpctx *c, int k) { return FC_NT + c->m->nn + k; }
static int var_f(const lpctx *c, int a) { return FC_NT + c->m->nn + c->s->ni + a; }
static int var_z(const lpctx *c) { return FC_NT + c->m->nn + c->s->ni + 3; } /* the largest t/Fmax */
static int var_a(const lpctx *c, int j, int neg) {
  return FC_NT + c->m->nn + c->s->ni + 4 + j + 3 * neg;
} /* assist a+ / a- */
#define NXTRA 10 /* f (3), z, a+ (3), a- (3) */

typedef fc_static_goal lpgoal;

/* element el's tension's sign in node nd's balance: what arrives minus what leaves (a muscle
   originating on the node pulls it distally) */
static double node_sign(const fc_element *el, int nd) {
  double sg = 0;
  if (el->to.kind == FC_END_NODE && el->to.idx == nd) sg += 1;
  if (el->from.kind == FC_END_NODE && el->from.idx == nd) sg -= 1;
  if (el->origin == nd + 1) sg -= 1;
  return sg;
}

/* the bounds that decide an element in the kept layout, one row per element, T - K delta, and
   the bounds of its tension T: a 0 undecided, T >= 0 and T >= K delta (the row's lower bound 0);
   1 taut, T = K delta (the row fixed at 0), whose delta >= 0 follows from T >= 0 (K > 0); 2 slack,
   T = 0, whose delta <= 0 is the row's T - K delta >= 0 */
static void decision_bounds(int a, double *lo, double *hi, double *thi) {
  *thi = a == 2 ? 0 : BIGT;
  *lo = 0;
  *hi = a == 1 ? 0 : BIGT * 10;
}

#define MAXROWS (FC_MAXE * 2 + FC_MAXN + FC_NJ + 2 + FC_NT)
#define MAXCOLS (FC_NT + FC_MAXN + FC_MAXE + NXTRA)
typedef struct {
  double *A; /* rows x ntot, zeroed */
  double rlo[MAXROWS], rhi[MAXROWS], xlo[MAXCOLS], xhi[MAXCOLS], cc[MAXCOLS];
  int rows;
} lprows;

/* the LP of an assignment and a goal. kept: every element's row always there (row nn + k:
   T_k - K delta_k), a decision made by its bounds and T_k's alone (set_decision), so that one
   problem serves every assignment; else only the rows the assignment needs. 0, or -1 out of
   memory. */
static int goal_rows(const lpctx *c, const int *assign, const lpgoal *g, int kept, lprows *L) {
  const double *d = g->d;
  const int strict = g->strict;
  const fc_model *m = c->m;
  const fc_static_set *s = c->s;
  const int n = c->ntot;
  const int maxrows = m->nn + 2 * s->ni + FC_NJ + 2 + FC_NT;
  L->A = calloc((size_t)(maxrows * n), sizeof(double));
  if (!L->A) return -1;
  double *A = L->A, *rlo = L->rlo, *rhi = L->rhi, *xlo = L->xlo, *xhi = L->xhi, *cc = L->cc;
  memset(cc, 0, sizeof L->cc);
  for (int i = 0; i < FC_NT; i++) {
    xlo[i] = s->tlo[i];
    xhi[i] = s->thi[i];
  } /* zero past the model's tendons */
  for (int k = 0; k < m->nn; k++) {
    xlo[var_x(c, k)] = -BIGX;
    xhi[var_x(c, k)] = BIGX;
  }
  for (int k = 0; k < s->ni; k++) {
    xlo[var_T(c, k)] = 0;
    xhi[var_T(c, k)] = assign[k] == 2 ? 0 : BIGT;
  }
  for (int a = 0; a < 3; a++) {
    xlo[var_f(c, a)] = g->target ? g->target[a] : -BIGF;
    xhi[var_f(c, a)] = g->target ? g->target[a] : BIGF;
  }
  xlo[var_z(c)] = 0;
  xhi[var_z(c)] = g->effort == 2 ? (g->zcap > 0 ? g->zcap : 1e6) : 0;
  for (int j = 0; j < 3; j++)
    for (int ng = 0; ng < 2; ng++) {
      xlo[var_a(c, j, ng)] = 0;
      xhi[var_a(c, j, ng)] = g->assist ? (isfinite(g->lim[j]) && g->lim[j] < 1e6 ? g->lim[j] : 1e6)
                                       : 0; /* 1 kN m: no limit, and a scale GLPK keeps accurate */
      cc[var_a(c, j, ng)] = g->assist ? -(g->w[j] > 0 ? g->w[j] : 1e-9) : 0; /* maximise minus the weighted assist */
    }
  if (g->tie > 0)
    for (int i = 0; i < m->nt; i++) cc[var_t(i)] -= g->tie / m->fmax[i];
  int row = 0;
  // the internal index of each element (-1 for input elements)
  const int *inner = c->inner;
  // node balance: what arrives minus what leaves
  for (int nd = 0; nd < m->nn; nd++) {
    double *a = A + row * n;
    for (int e = 0; e < m->ne; e++) {
      const fc_element *el = &m->el[e];
      const double sg = node_sign(el, nd);
      if (sg == 0) continue;
      if (el->from.kind == FC_END_INPUT) a[var_t(el->from.idx)] += sg;
      else a[var_T(c, inner[e])] += sg;
    }
    rlo[row] = rhi[row] = 0;
    row++;
  }
  // each internal element: T = K delta (taut), T >= K delta (undecided), and the sign of delta
  for (int k = 0; k < s->ni; k++) {
    const fc_element *el = &m->el[s->el[k]];
    double K = el->K;
    /* T - K (x_from - x_to) */
    double *a = A + row * n;
    a[var_T(c, k)] = 1;
    if (el->from.kind == FC_END_NODE) a[var_x(c, el->from.idx)] -= K; /* a bone end does not move */
    if (el->to.kind == FC_END_NODE) a[var_x(c, el->to.idx)] += K;
    if (kept) {
      decision_bounds(assign[k], &rlo[row], &rhi[row], &xhi[var_T(c, k)]);
      row++;
      continue;
    }
    if (assign[k] == 1) {
      rlo[row] = rhi[row] = 0;
      row++;
    } else if (assign[k] == 0) {
      rlo[row] = 0;
      rhi[row] = BIGT * 10;
      row++;
    } else memset(a, 0, sizeof(double) * (size_t)n); /* slack: T fixed at 0 by its bounds */
    if (assign[k]) {
      double *b = A + row * n;
      if (el->from.kind == FC_END_NODE) b[var_x(c, el->from.idx)] = 1;
      if (el->to.kind == FC_END_NODE) b[var_x(c, el->to.idx)] = -1;
      if (assign[k] == 1) {
        rlo[row] = 0;
        rhi[row] = 2 * BIGX;
      } else {
        rlo[row] = -2 * BIGX;
        rhi[row] = 0;
      }
      row++;
    }
  }
  /* J^T f = tau(t, T). A feasibility LP (no force term, no goal) asks only that some f exists: tau
     on the range of J^T, one row n . tau with n spanning J's null space, f fixed at 0. A torque-free
     search has no torque row. */
  const int feas_only = !g->d && !g->target && !g->effort && !g->assist && !(g->ab_tol > 0);
  if (s->torque_free) {
    for (int a = 0; a < 3; a++) xlo[var_f(c, a)] = xhi[var_f(c, a)] = 0;
  } else if (feas_only) {
    double *a = A + row * n, rhs = 0;
    for (int j = 0; j < FC_NJ; j++) {
      for (int e = 0; e < m->ne; e++) {
        double r = c->r[e][j] * c->nJ[j];
        if (r == 0) continue;
        if (m->el[e].from.kind == FC_END_INPUT) a[var_t(m->el[e].from.idx)] += r;
        else a[var_T(c, inner[e])] += r;
      }
      rhs -= c->nJ[j] * s->tau_extra[j];
    }
    for (int a2 = 0; a2 < 3; a2++) xlo[var_f(c, a2)] = xhi[var_f(c, a2)] = 0;
    rlo[row] = rhi[row] = rhs;
    row++;
  }
  for (int j = 0; j < FC_NJ && !s->torque_free && !feas_only; j++) {
    double *a = A + row * n;
    for (int e = 0; e < m->ne; e++) {
      double r = c->r[e][j];
      if (r == 0) continue;
      if (m->el[e].from.kind == FC_END_INPUT) a[var_t(m->el[e].from.idx)] += r;
      else a[var_T(c, inner[e])] += r;
    }
    for (int q = 0; q < 3; q++) a[var_f(c, q)] = -c->J[q][j];
    /* J^T f = tau(t, T) + the passive torques when asked + the assist at MCP, PIP, DIP */
    if (j >= 1) {
      a[var_a(c, j - 1, 0)] = 1;
      a[var_a(c, j - 1, 1)] = -1;
    }
    rlo[row] = rhi[row] = -s->tau_extra[j];
    if (j == FC_AB && g->ab_tol > 0) { /* the ab-ad balance may miss by ab_tol (a frame takes it) */
      double tol = isfinite(g->ab_tol) && g->ab_tol < 1e6 ? g->ab_tol : 1e6;
      rlo[row] -= tol;
      rhi[row] += tol;
    }
    row++;
  }
  if (g->effort) {
    const double *fm = c->m->fmax;
    if (g->effort == 1 || g->zcap > 0)
      for (int i = 0; i < m->nt; i++) cc[var_t(i)] = -1 / fm[i]; /* maximise minus the effort */
    if (g->effort == 2) {
      cc[var_z(c)] = g->zcap > 0 ? 0 : -1;
      for (int i = 0; i < m->nt; i++) {
        double *a = A + row * n;
        a[var_t(i)] = 1 / fm[i];
        a[var_z(c)] = -1;
        rlo[row] = -2 * BIGT;
        rhi[row] = 0;
        row++;
      }
    }
  }
  if (d) {
    for (int a = 0; a < 3; a++) cc[var_f(c, a)] = d[a];
    if (strict) {
      /* two unit vectors orthogonal to d */
      double u1[3], u2[3], e[3] = {1, 0, 0};
      if (fabs(d[0]) > 0.6) {
        e[0] = 0;
        e[1] = 1;
      }
      double sd = e[0] * d[0] + e[1] * d[1] + e[2] * d[2];
      for (int a = 0; a < 3; a++) u1[a] = e[a] - sd * d[a];
      double nu = sqrt(u1[0] * u1[0] + u1[1] * u1[1] + u1[2] * u1[2]);
      for (int a = 0; a < 3; a++) u1[a] /= nu;
      u2[0] = d[1] * u1[2] - d[2] * u1[1];
      u2[1] = d[2] * u1[0] - d[0] * u1[2];
      u2[2] = d[0] * u1[1] - d[1] * u1[0];
      for (int q = 0; q < 2; q++) {
        double *a = A + row * n;
        for (int b = 0; b < 3; b++) a[var_f(c, b)] = q ? u2[b] : u1[b];
        rlo[row] = rhi[row] = 0;
        row++;
      }
    }
  }
  L->rows = row;
  return 0;
}

static int solve_goal(const lpctx *c, const int *assign, const lpgoal *g, double *val, double *xsol) {
  lprows L;
  if (goal_rows(c, assign, g, 0, &L)) return -1;
  fc_lp lp = {c->ntot, L.rows, L.cc, L.A, L.rlo, L.rhi, L.xlo, L.xhi, 1};
  double obj = 0;
  int st = fc_lp_solve(&lp, xsol, &obj);
  free(L.A);
  if (val) *val = obj;
  return st;
}

static int settle(int st, const lpctx *c, const int *assign, const lpgoal *g, double *obj, double *x) {
  return st != FC_LP_OPTIMAL && st != FC_LP_INFEASIBLE ? solve_goal(c, assign, g, obj, x) : st;
}

/* the goal's LP kept (goal_rows' kept layout), at the assignment given; NULL out of memory */
/* a kept LP's rows, sparse, and its bounds as they stand (the rows' values first, then the
   columns), for the bound propagation that proves a node infeasible without its LP */
typedef struct {
  int nr, nc, nz;
  int start[MAXROWS + 1], col[MAXROWS * MAXCOLS];
  double val[MAXROWS * MAXCOLS];
  double lo[MAXROWS + MAXCOLS], hi[MAXROWS + MAXCOLS];
} keptrows;

/* (R when not NULL: the rows and bounds kept there too) */
static fc_lpk *kept_goal_rows(const lpctx *c, const int *assign, const lpgoal *g, keptrows *R) {
  lprows L;
  if (goal_rows(c, assign, g, 1, &L)) return NULL;
  fc_lp lp = {c->ntot, L.rows, L.cc, L.A, L.rlo, L.rhi, L.xlo, L.xhi, 1};
  fc_lpk *k = fc_lpk_new(&lp);
  if (R) {
    R->nr = L.rows;
    R->nc = c->ntot;
    R->nz = 0;
    for (int i = 0; i < L.rows; i++) {
      R->start[i] = R->nz;
      for (int j = 0; j < c->ntot; j++)
        if (L.A[i * c->ntot + j] != 0) {
          R->col[R->nz] = j;
          R->val[R->nz++] = L.A[i * c->ntot + j];
        }
      R->lo[i] = L.rlo[i];
      R->hi[i] = L.rhi[i];
    }
    R->start[L.rows] = R->nz;
    for (int j = 0; j < c->ntot; j++) {
      R->lo[L.rows + j] = L.xlo[j];
      R->hi[L.rows + j] = L.xhi[j];
    }
  }
  free(L.A);
  return k;
}
static fc_lpk *kept_goal(const lpctx *c, const int *assign, const lpgoal *g) {
  return kept_goal_rows(c, assign, g, NULL);
}

/* does bound propagation prove the kept LP (R's bounds) infeasible? Each row's activity bounds
   (from its columns' bounds) tighten each of its columns' bounds, sweep after sweep until nothing
   moves (at most 30); infeasible where a row's activity bounds miss its own bounds, or a column's
   bounds cross, by more than 1e-6 of the magnitudes met: so far beyond GLPK's feasibility tolerance
   (1e-7) that its LP would have been found infeasible too. On the shipped sets it proves 99 % of
   the search's infeasible nodes so (7166 of 7259 over 120 random postures), and never a feasible
   one. */
static int propagate_infeasible(const keptrows *R) {
  double lo[MAXCOLS], hi[MAXCOLS];
  memcpy(lo, R->lo + R->nr, sizeof(double) * (size_t)R->nc);
  memcpy(hi, R->hi + R->nr, sizeof(double) * (size_t)R->nc);
  for (int sweep = 0; sweep < 30; sweep++) {
    int moved = 0;
    for (int i = 0; i < R->nr; i++) {
      double amin = 0, amax = 0;
      for (int q = R->start[i]; q < R->start[i + 1]; q++) {
        const double a = R->val[q], l = lo[R->col[q]], u = hi[R->col[q]];
        amin += a > 0 ? a * l : a * u;
        amax += a > 0 ? a * u : a * l;
      }
      const double rl = R->lo[i], ru = R->hi[i];
      if (!isfinite(amin) || !isfinite(amax)) continue;
      if (amin > ru + 1e-6 * (1 + fabs(ru) + fabs(amin)) || amax < rl - 1e-6 * (1 + fabs(rl) + fabs(amax))) return 1;
      for (int q = R->start[i]; q < R->start[i + 1]; q++) {
        const int j = R->col[q];
        const double a = R->val[q], l = lo[j], u = hi[j];
        const double mn = a > 0 ? a * l : a * u, mx = a > 0 ? a * u : a * l;
        const double blo = rl - (amax - mx), bhi = ru - (amin - mn); /* a x_j in [blo, bhi] */
        const double nl = a > 0 ? blo / a : bhi / a, nu = a > 0 ? bhi / a : blo / a;
        if (nl > l + 1e-9 * (1 + fabs(l))) {
          lo[j] = nl;
          moved = 1;
        }
        if (nu < u - 1e-9 * (1 + fabs(u))) {
          hi[j] = nu;
          moved = 1;
        }
        if (lo[j] > hi[j] + 1e-6 * (1 + fabs(hi[j]))) return 1;
      }
    }
    if (!moved) break;
  }
  return 0;
}

static int ctx_init(lpctx *c, const fc_model *m, const fc_static_set *s) {
  c->m = m;
  c->s = s;
  for (int e = 0; e < m->ne; e++)
    for (int j = 0; j < FC_NJ; j++) {
      double ex, dr;
      c->r[e][j] = 0;
      if (m->el[e].cross[j].form != FC_FORM_NONE) fc_cross_eval(&m->el[e].cross[j], s->q[j], &ex, &c->r[e][j], &dr);
    }
  fc_kin k;
  fc_kin_eval(m, s->q, &k);
  memcpy(c->J, k.J, sizeof c->J);
  memcpy(c->R, k.R, sizeof c->R);
  for (int e = 0; e < m->ne; e++) c->inner[e] = -1;
  for (int q = 0; q < s->ni; q++) c->inner[s->el[q]] = q;
  c->ntot = FC_NT + m->nn + s->ni + NXTRA;
  /* rank of J: det(J J^T) against its scale */
  double A[3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double v = 0;
      for (int j = 0; j < FC_NJ; j++) v += k.J[a][j] * k.J[b][j];
      A[a][b] = v;
    }
  double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  double tr = A[0][0] + A[1][1] + A[2][2];
  /* the null vector: the signed 3 x 3 minors of J, column j left out */
  double nn2 = 0;
  for (int j = 0; j < FC_NJ; j++) {
    int col[3], q = 0;
    for (int i = 0; i < FC_NJ; i++)
      if (i != j) col[q++] = i;
    double(*M)[FC_NJ] = k.J;
    double dm = M[0][col[0]] * (M[1][col[1]] * M[2][col[2]] - M[1][col[2]] * M[2][col[1]]) -
                M[0][col[1]] * (M[1][col[0]] * M[2][col[2]] - M[1][col[2]] * M[2][col[0]]) +
                M[0][col[2]] * (M[1][col[0]] * M[2][col[1]] - M[1][col[1]] * M[2][col[0]]);
    c->nJ[j] = j % 2 ? -dm : dm;
    nn2 += dm * dm;
  }
  for (int j = 0; j < FC_NJ; j++) c->nJ[j] = nn2 > 0 ? c->nJ[j] / sqrt(nn2) : 0;
  return fabs(det) > 1e-15 * tr * tr * tr ? 0 : -2;
}

/* element k decided (a: 1 taut, 2 slack) or undecided again (0) in a kept problem */
static void set_decision(fc_lpk *lp, const lpctx *c, int k, int a) {
  double lo, hi, thi;
  decision_bounds(a, &lo, &hi, &thi);
  fc_lpk_row_bounds(lp, c->m->nn + k, lo, hi);
  fc_lpk_col_bounds(lp, var_T(c, k), 0, thi);
}

/* the depth-first search over the elements' decisions (1 taut before 2 slack, element by
   element) on one kept LP, each solve from the basis of the one before. With a pattern list (s):
   the feasibility LP at every node, every feasible pattern listed in the search's order. Without
   one: one goal's best, its LP at every node, whose optimum (the undecided elements relaxed to
   T >= 0, T >= K delta) bounds every pattern below it, so that a subtree that cannot beat the best
   so far by fc_static_solve's tolerance is not searched (it holds no pattern that would replace
   the best there: the leaves met are the list's patterns in its order, less ones that could not
   be chosen). A node whose parent's solution keeps its decision has that solution, unsolved. */
/* the best pattern so far of a maximum over the patterns in their order: a later pattern replaces
   it only where it is larger by more than 1e-9 of it, so that ties within rounding keep the first
   (the order is the search's, deterministic) */
typedef struct {
  int found;
  double best;
  unsigned bp;
  double xb[FC_NT + FC_MAXN + FC_MAXE + NXTRA]; /* its LP's solution */
  int unique;                                   /* strict6_small: the best's optimum is its LP's only one */
} bestpat;
/* what a value must exceed to replace the best (-HUGE_VAL before there is one) */
static double replace_above(const bestpat *B) { return B->found ? B->best + 1e-9 * (1 + fabs(B->best)) : -HUGE_VAL; }
/* 1 where it replaced the best */
static int offer(bestpat *B, double v, unsigned p, const double *x) {
  if (B->found && !(v > replace_above(B))) return 0;
  B->best = v;
  B->bp = p;
  B->found = 1;
  memcpy(B->xb, x, sizeof B->xb);
  return 1;
}

/* a kept LP's status for a pattern's (or node's) problem, solved again on its own where the kept
   solve neither found the optimum nor proved it infeasible */
static int settle(int st, const lpctx *c, const int *assign, const lpgoal *g, double *obj, double *x);

typedef struct {
  lpctx *c;
  const lpgoal *goal;
  fc_lpk *lp;
  fc_static_set *s; /* the list's set, or NULL for the best alone */
  int assign[FC_MAXE];
  int err;
  bestpat B;
  int lps;
  keptrows *R; /* the list's search: its LP's rows and bounds, for propagate_infeasible */
  int proved;  /* nodes proved infeasible so, without an LP */
} search_t;

/* element k's decision a in the search's kept LP, and in R's bounds when kept */
static void search_decide(search_t *S, int k, int a) {
  set_decision(S->lp, S->c, k, a);
  if (!S->R) return;
  double lo, hi, thi;
  decision_bounds(a, &lo, &hi, &thi);
  S->R->lo[S->c->m->nn + k] = lo;
  S->R->hi[S->c->m->nn + k] = hi;
  S->R->hi[S->R->nr + var_T(S->c, k)] = thi;
}

/* does the LP solution x keep element k's decision a (1 taut: T = K delta, delta >= 0; 2 slack:
   T = 0, delta <= 0), within 1e-9 (far inside GLPK's own feasibility tolerance)? Then x is
   optimal for the node that decides it so: its LP is the parent's with that one more condition,
   which x meets */
static int keeps(const lpctx *c, const double *x, int k, int a) {
  const fc_element *el = &c->m->el[c->s->el[k]];
  double dl = 0;
  if (el->from.kind == FC_END_NODE) dl += x[var_x(c, el->from.idx)];
  if (el->to.kind == FC_END_NODE) dl -= x[var_x(c, el->to.idx)];
  const double T = x[var_T(c, k)], tol = 1e-9 * (1 + fabs(T));
  return a == 1 ? dl >= -1e-9 && fabs(T - el->K * dl) <= tol : T <= tol && dl <= 1e-9;
}

/* the node whose elements before k are decided (S->assign, the kept LP's); xp its LP's solution
   (objective objp) where one is known, else NULL (solved here) */
static void search(search_t *S, int k, const double *xp, double objp) {
  if (S->err) return;
  double x[FC_NT + FC_MAXN + FC_MAXE + NXTRA], obj = objp;
  /* the node's LP is its parent's with one more condition: its optimum is at most the parent's,
     objp, so that a node below a parent that cannot beat the best needs no LP of its own */
  if (!S->s && S->B.found && !(objp > replace_above(&S->B))) return;
  if (xp) memcpy(x, xp, sizeof x);
  else {
    if (S->R && propagate_infeasible(S->R)) {
      S->proved++;
      return;
    }
    S->lps++;
    /* the best's search stops a node's LP as soon as its optimum cannot beat the best */
    int st = fc_lpk_solve_above(S->lp, S->s ? -HUGE_VAL : replace_above(&S->B), x, &obj);
    if (st == FC_LP_CUTOFF) return;
    st = settle(st, S->c, S->assign, S->goal, &obj, x);
    if (st == FC_LP_INFEASIBLE) return;
    if (st != FC_LP_OPTIMAL) {
      S->err = 1;
      return;
    }
  }
  if (!S->s && S->B.found && !(obj > replace_above(&S->B))) return; /* nothing below can replace the best */
  const int ni = S->c->s->ni;
  if (k == ni) {
    unsigned p = 0;
    for (int i = 0; i < ni; i++)
      if (S->assign[i] == 2) p |= 1u << i;
    if (S->s) {
      if (S->s->npat == FC_STATIC_MAXPAT) {
        S->err = 1;
        return;
      }
      S->s->pat[S->s->npat++] = p;
      return;
    }
    offer(&S->B, obj, p, x); /* (it beats the best: the test above) */
    return;
  }
  for (int a = 1; a <= 2; a++) {
    S->assign[k] = a;
    search_decide(S, k, a);
    search(S, k + 1, keeps(S->c, x, k, a) ? x : NULL, obj);
  }
  S->assign[k] = 0;
  search_decide(S, k, 0);
}

/* a set's posture, box, torques and elements (no patterns yet); -1 past 30 elements */
static int set_init(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT],
                    const double tau_extra[FC_NJ], int torque_free, fc_static_set *s) {
  memset(s, 0, sizeof *s);
  if (tau_extra) memcpy(s->tau_extra, tau_extra, sizeof s->tau_extra);
  s->torque_free = torque_free;
  memcpy(s->q, q, sizeof s->q);
  memcpy(s->tlo, tlo, sizeof s->tlo);
  memcpy(s->thi, thi, sizeof s->thi);
  for (int t = m->nt; t < FC_NT; t++) s->tlo[t] = s->thi[t] = 0; /* no tendon there: fixed at zero */
  for (int e = 0; e < m->ne; e++)
    if (m->el[e].from.kind != FC_END_INPUT) s->el[s->ni++] = e;
  return s->ni > 30 ? -1 : 0;
}

int fc_static_prepare(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT],
                      fc_static_set *s) {
  return fc_static_prepare_tau(m, q, tlo, thi, NULL, 0, s);
}

static int best_answer(const lpctx *c, const lpgoal *g, bestpat *B, double *val, double t[FC_NT], double a[3],
                       double f[3], unsigned *pattern);

/* the strict maxima along the six distal axes over each pattern's own small LP. On a pattern the
   taut elements' tensions are K delta and the slack ones' zero, so that the node balances are
   linear in the displacements: L x = -B t. Where L is regular (every node held through taut
   elements, as in all 1877 patterns met at 120 random postures of the shipped sets) x = X t,
   each element's elongation is G t and the joint torques M t: the pattern's LP is in t and f's
   distal components g alone (9 columns; 4 torque rows and one row per element, its elongation,
   whose sign is the pattern's), where the kept layout has 33 columns and 23 rows. */
/* the distal axis (0 distal x, 1 y, 2 z) and sign of fc_kin_strict_direction's direction d */
static void strict_axis(int d, int *axis, double *sign) {
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  double e[3];
  fc_kin_strict_direction(I, d, e);
  *axis = 0;
  *sign = 1;
  for (int q = 0; q < 3; q++)
    if (e[q] != 0) {
      *axis = q;
      *sign = e[q];
    }
}
enum { SMALL_NC = FC_NT + 3, SMALL_MAXR = FC_NJ + FC_MAXE };
typedef struct {
  double A[SMALL_MAXR * SMALL_NC], rlo[SMALL_MAXR], rhi[SMALL_MAXR], xlo[SMALL_NC], xhi[SMALL_NC];
  double X[FC_MAXN][FC_NT]; /* x = X t */
  double G[FC_MAXE][FC_NT]; /* delta = G t */
  int nr;
} small_lp;

/* pattern p's small LP (no direction yet: g fixed at 0, no objective); 0, or 1 where L is singular */
static int small_make(const lpctx *c, unsigned p, small_lp *S) {
  const fc_model *m = c->m;
  const fc_static_set *s = c->s;
  const int nn = m->nn, ni = s->ni;
  const int *inner = c->inner;
  double L[FC_MAXN * FC_MAXN], B[FC_MAXN][FC_NT];
  memset(L, 0, sizeof L);
  memset(B, 0, sizeof B);
  /* goal_rows' node balance, the taut tensions K (x_from - x_to) written out */
  for (int nd = 0; nd < nn; nd++)
    for (int e = 0; e < m->ne; e++) {
      const fc_element *el = &m->el[e];
      const double sg = node_sign(el, nd);
      if (sg == 0) continue;
      if (el->from.kind == FC_END_INPUT) {
        B[nd][el->from.idx] += sg;
        continue;
      }
      if ((p >> inner[e]) & 1u) continue; /* slack: no tension */
      if (el->from.kind == FC_END_NODE) L[nd * nn + el->from.idx] += sg * el->K;
      if (el->to.kind == FC_END_NODE) L[nd * nn + el->to.idx] -= sg * el->K;
    }
  int perm[FC_MAXN];
  double scale = 0;
  for (int i = 0; i < nn * nn; i++) scale = fmax(scale, fabs(L[i]));
  if (fc_lu(L, nn, perm)) return 1;
  for (int i = 0; i < nn; i++)
    if (!(fabs(L[i * nn + i]) > 1e-12 * scale)) return 1;
  for (int i = 0; i < FC_NT; i++) {
    double b[FC_MAXN], x[FC_MAXN];
    for (int nd = 0; nd < nn; nd++) b[nd] = -B[nd][i];
    fc_lu_solve(L, nn, perm, b, x);
    for (int nd = 0; nd < nn; nd++) S->X[nd][i] = x[nd];
  }
  S->nr = FC_NJ + ni;
  memset(S->A, 0, sizeof(double) * (size_t)(S->nr * SMALL_NC));
  for (int k = 0; k < ni; k++) {
    const fc_element *el = &m->el[s->el[k]];
    for (int i = 0; i < FC_NT; i++) {
      double dl = 0;
      if (el->from.kind == FC_END_NODE) dl += S->X[el->from.idx][i];
      if (el->to.kind == FC_END_NODE) dl -= S->X[el->to.idx][i];
      S->G[k][i] = dl;
      S->A[(FC_NJ + k) * SMALL_NC + i] = dl;
    }
    const int slack = (p >> k) & 1u;
    S->rlo[FC_NJ + k] = slack ? -2 * BIGX : 0;
    S->rhi[FC_NJ + k] = slack ? 0 : fmin(2 * BIGX, BIGT / el->K);
  }
  for (int j = 0; j < FC_NJ; j++) {
    double *a = S->A + j * SMALL_NC;
    for (int e = 0; e < m->ne; e++) {
      const double r = c->r[e][j];
      if (r == 0) continue;
      if (m->el[e].from.kind == FC_END_INPUT) a[m->el[e].from.idx] += r;
      else if (!((p >> inner[e]) & 1u))
        for (int i = 0; i < FC_NT; i++) a[i] += r * m->el[e].K * S->G[inner[e]][i];
    }
    for (int q = 0; q < 3; q++) {
      double jr = 0;
      for (int b = 0; b < 3; b++) jr += c->J[b][j] * c->R[3 * b + q];
      a[FC_NT + q] = -jr;
    }
    S->rlo[j] = S->rhi[j] = -s->tau_extra[j];
  }
  for (int i = 0; i < FC_NT; i++) {
    S->xlo[i] = s->tlo[i];
    S->xhi[i] = s->thi[i];
  }
  return 0;
}

/* the goal of the strict maximum along fc_kin_strict_direction's direction k of the frame R (d:
   room for the direction, which the goal points to) */
static fc_static_goal strict_goal(const double R[9], int k, double d[3]) {
  fc_static_goal g;
  memset(&g, 0, sizeof g);
  fc_kin_strict_direction(R, k, d);
  g.d = d;
  g.strict = 1;
  return g;
}

/* direction d's bounds and objective of the force's distal components g: the direction's
   component free (to BIGF), its objective the direction's sign, the other two fixed at 0 */
static void small_dir_g(int d, double lo[3], double hi[3], double c[3]) {
  int ax;
  double sg;
  strict_axis(d, &ax, &sg);
  for (int q = 0; q < 3; q++) {
    lo[q] = q == ax ? -BIGF : 0;
    hi[q] = q == ax ? BIGF : 0;
    c[q] = q == ax ? sg : 0;
  }
}

/* the small LP along direction d (fc_kin_strict_direction's k): maximise sign g_axis, the other
   two components fixed at 0 */
static fc_lp small_dir(small_lp *S, int d, double xlo[SMALL_NC], double xhi[SMALL_NC], double cc[SMALL_NC]) {
  memcpy(xlo, S->xlo, sizeof(double) * FC_NT);
  memcpy(xhi, S->xhi, sizeof(double) * FC_NT);
  memset(cc, 0, sizeof(double) * SMALL_NC);
  small_dir_g(d, xlo + FC_NT, xhi + FC_NT, cc + FC_NT);
  fc_lp lp = {SMALL_NC, S->nr, cc, S->A, S->rlo, S->rhi, xlo, xhi, 1};
  return lp;
}

/* the full layout's point of the small LP's solution y (t, g); 0, or 1 where it breaks a bound the
   small LP leaves out (a displacement or force past BIGX or BIGF) */
static int small_point(const lpctx *c, unsigned p, const small_lp *S, const double *y, double *x) {
  const fc_model *m = c->m;
  int rc = 0;
  memset(x, 0, sizeof(double) * (size_t)c->ntot);
  memcpy(x, y, sizeof(double) * FC_NT);
  for (int nd = 0; nd < m->nn; nd++) {
    double v = 0;
    for (int i = 0; i < FC_NT; i++) v += S->X[nd][i] * y[i];
    x[var_x(c, nd)] = v;
    if (!(fabs(v) < BIGX)) rc = 1;
  }
  for (int q = 0; q < c->s->ni; q++) {
    double dl = 0;
    for (int i = 0; i < FC_NT; i++) dl += S->G[q][i] * y[i];
    x[var_T(c, q)] = (p >> q) & 1u ? 0 : m->el[c->s->el[q]].K * dl;
  }
  for (int b = 0; b < 3; b++) {
    double f = 0;
    for (int q = 0; q < 3; q++) f += c->R[3 * b + q] * y[FC_NT + q];
    x[var_f(c, b)] = f;
    if (!(fabs(f) < BIGF)) rc = 1;
  }
  return rc;
}

/* the Lagrangian bound of pattern S's maximum along direction d from the torque rows' duals pi of
   another pattern's optimum along d: every pattern's LP has the same objective and the same g
   columns, so that for any feasible (t, g) of S, s g_a = sum_i dc_i t_i + dg g_a + pi . r with dc = -M^T pi, dg
   = s + pi . (J^T R)_a (zero where g_a was basic there), r the torque rows' right-hand side, and the
   elongation rows' multipliers taken as zero (those rows dropped: a relaxation). Its largest value
   over the box bounds S's maximum. */
static double small_bound(const small_lp *S, int d, const double pi[FC_NJ]) {
  double b = 0;
  for (int j = 0; j < FC_NJ; j++) b += pi[j] * S->rlo[j];
  for (int i = 0; i < FC_NT; i++) {
    double dc = 0;
    for (int j = 0; j < FC_NJ; j++) dc -= pi[j] * S->A[j * SMALL_NC + i];
    b += fmax(dc * S->xlo[i], dc * S->xhi[i]);
  }
  int ax;
  double dg;
  strict_axis(d, &ax, &dg);
  const int g = FC_NT + ax;
  for (int j = 0; j < FC_NJ; j++) dg -= pi[j] * S->A[j * SMALL_NC + g];
  return b + fabs(dg) * BIGF;
}

/* the maxima along the directions of dirs (bit d: direction d) over the patterns in the list's
   order, offered to Bd[d] as fc_static_solve's loop would; Bd[d].unique where the best's optimum is
   its LP's only one. A pattern whose bound along d (small_bound, the least over the duals of the
   direction's optima so far) is below what would replace the best, by more than GLPK's
   tolerances could lift its LP's optimum (1e-6 of it), cannot replace it: its LP is not solved,
   and a pattern none of whose six can is not made an LP at all. The others: the pattern's small LP
   solved along its open directions one after the other, each from the basis of the one before,
   each stopped as soon as it cannot replace its direction's best. 0; 1 where a pattern's L is
   singular or a bound the small LP leaves out binds (the caller then takes fc_static_solve); -1 an
   LP error or out of memory. */
enum { MAXDUALS = 16 };
/* a reduced cost beyond this (N of force per unit of the variable) makes the optimum the only one:
   ten times GLPK's optimality tolerance, so that no solve of the LP stops at another vertex */
#define UNIQUE_DJ 1e-6
static int strict6_small(const lpctx *c, unsigned dirs, bestpat *Bd, int *lps) {
  const fc_static_set *s = c->s;
  small_lp *S = malloc(sizeof *S);
  double(*pi)[MAXDUALS][FC_NJ] = malloc(sizeof(double[6][MAXDUALS][FC_NJ]));
  int npi[6] = {0};
  if (!S || !pi) {
    free(S);
    free(pi);
    return -1;
  }
  int rc = 0;
  for (int p = 0; p < s->npat && !rc; p++) {
    if ((rc = small_make(c, s->pat[p], S))) break;
    int open[6] = {0}, nopen = 0;
    for (int d = 0; d < 6; d++) {
      if (!((dirs >> d) & 1u)) continue;
      double bnd = HUGE_VAL;
      for (int u = 0; u < npi[d]; u++) bnd = fmin(bnd, small_bound(S, d, pi[d][u]));
      open[d] = !Bd[d].found || !(bnd + 1e-6 * (1 + fabs(bnd)) < replace_above(&Bd[d]));
      nopen += open[d];
    }
    if (!nopen) continue;
    double xlo[SMALL_NC], xhi[SMALL_NC], cc[SMALL_NC];
    int first = 0;
    while (!open[first]) first++;
    fc_lp lp = small_dir(S, first, xlo, xhi, cc);
    fc_lpk *k = fc_lpk_new(&lp);
    if (!k) {
      rc = -1;
      break;
    }
    for (int d = first; d < 6 && !rc; d++) {
      if (!open[d]) continue;
      double glo[3], ghi[3], gc[3];
      small_dir_g(d, glo, ghi, gc);
      for (int q = 0; q < 3; q++) {
        fc_lpk_col_bounds(k, FC_NT + q, glo[q], ghi[q]);
        fc_lpk_obj(k, FC_NT + q, gc[q]);
      }
      double y[SMALL_NC], v, x[FC_NT + FC_MAXN + FC_MAXE + NXTRA];
      *lps += 1;
      const int st = fc_lpk_solve_above(k, replace_above(&Bd[d]), y, &v);
      if (st == FC_LP_CUTOFF || st == FC_LP_INFEASIBLE) continue;
      if (st != FC_LP_OPTIMAL || small_point(c, s->pat[p], S, y, x)) {
        rc = 1; /* the full layout decides */
        break;
      }
      if (npi[d] < MAXDUALS) fc_lpk_row_duals(k, FC_NJ, pi[d][npi[d]++]);
      if (offer(&Bd[d], v, s->pat[p], x)) Bd[d].unique = fc_lpk_unique(k, UNIQUE_DJ);
    }
    fc_lpk_free(k);
  }
  free(S);
  free(pi);
  return rc;
}

/* the best's answer as it stands: fc_static_solve's returns (1: none above 1 mN) */
static int best_take(const bestpat *B, double *val, double t[FC_NT], unsigned *pattern) {
  if (B->best <= 1e-3) return 1;
  *val = B->best;
  memcpy(t, B->xb, sizeof(double) * FC_NT);
  *pattern = B->bp;
  return 0;
}

/* direction d's answer from its best pattern B->bp. Where the optimum met is its LP's only one
   (B->unique), that point; else the pattern's small LP along d solved on its own (from GLPK's
   standard basis), so that its optimum (the vertex, where the optimum is not unique) is the one a
   single solve of it gives, whatever the patterns before; fc_static_solve's returns. Where the
   small LP cannot be made or solved, best_answer's full one. */
static int small_answer(const lpctx *c, int d, bestpat *B, double *val, double t[FC_NT], unsigned *pattern) {
  if (B->unique) return best_take(B, val, t, pattern);
  small_lp *S = malloc(sizeof *S);
  int done = 0;
  if (S && !small_make(c, B->bp, S)) {
    double xlo[SMALL_NC], xhi[SMALL_NC], cc[SMALL_NC], y[SMALL_NC], v, x[FC_NT + FC_MAXN + FC_MAXE + NXTRA];
    fc_lp lp = small_dir(S, d, xlo, xhi, cc);
    if (fc_lp_solve(&lp, y, &v) == FC_LP_OPTIMAL && !small_point(c, B->bp, S, y, x)) {
      B->best = v;
      memcpy(B->xb, x, sizeof x);
      done = 1;
    }
  }
  free(S);
  double dd[3];
  const fc_static_goal g = strict_goal(c->R, d, dd);
  if (!done) return best_answer(c, &g, B, val, t, NULL, NULL, pattern);
  return best_take(B, val, t, pattern);
}

/* the strict maxima along the directions of part h (FC_STATIC_PART0, 1) over s's patterns, each
   pattern's on its own small LP (strict6_small) in the list's order, or, where one pattern's cannot
   be made so, each direction by fc_static_solve; *lps += the small LPs solved. 0, or -1 (an LP
   error, out of memory) */
int fc_static_strict_part(const fc_model *m, const fc_static_set *s, int h, double val[6], double t[6][FC_NT],
                          unsigned pattern[6], int st[6], int *lps) {
  if (h < 0 || h > 1 || !s->pat) return -1;
  const unsigned dirs = h ? FC_STATIC_PART1 : FC_STATIC_PART0;
  lpctx c;
  if (ctx_init(&c, m, s)) return -1;
  bestpat *Bd = calloc(6, sizeof *Bd);
  if (!Bd) return -1;
  int small = strict6_small(&c, dirs, Bd, lps);
  for (int k = 0; k < 6 && small >= 0; k++) {
    if (!((dirs >> k) & 1u)) continue;
    double d[3];
    const fc_static_goal g = strict_goal(c.R, k, d);
    if (small) st[k] = fc_static_solve(m, s, &g, &val[k], t[k], NULL, NULL, &pattern[k]);
    else st[k] = Bd[k].found ? small_answer(&c, k, &Bd[k], &val[k], t[k], &pattern[k]) : 1;
    if (st[k] < 0) small = -1;
  }
  free(Bd);
  return small < 0 ? -1 : 0;
}

/* the pattern search of prepare_tau; with strict6 (val, t, pattern, st: six each) the strict
   maxima along the distal axes over its patterns too, in two parts (fc_static_strict_part) */
static int prepare(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT],
                   const double tau_extra[FC_NJ], int torque_free, fc_static_set *s, int strict6, double *val,
                   double (*t)[FC_NT], unsigned *pattern, int *st) {
  if (set_init(m, q, tlo, thi, tau_extra, torque_free, s)) return -1;
  lpctx c;
  static const int D0[FC_MAXE] = {0}; /* every element undecided */
  int rk = ctx_init(&c, m, s);
  if (rk) return rk;
  s->rank_ok = 1;
  s->pat = malloc(sizeof(unsigned) * FC_STATIC_MAXPAT);
  if (!s->pat) return -1;
  /* the search's feasibility LP (no objective), kept: each LP of the search starts from the basis
     of the one before it, a few simplex steps away */
  lpgoal none;
  memset(&none, 0, sizeof none);
  search_t S;
  memset(&S, 0, sizeof S);
  S.c = &c;
  S.goal = &none;
  S.s = s;
  S.R = malloc(sizeof *S.R);
  S.lp = S.R ? kept_goal_rows(&c, D0, &none, S.R) : NULL;
  if (!S.lp) {
    free(S.R);
    free(s->pat);
    s->pat = NULL;
    return -1;
  }
  search(&S, 0, NULL, 0);
  fc_lpk_free(S.lp);
  free(S.R);
  s->lps = S.lps;
  s->proved = S.proved;
  s->torque_free = 0; /* the search is done: the LPs over the patterns keep their torque rows */
  for (int h = 0; h < 2 && !S.err && strict6; h++)
    if (fc_static_strict_part(m, s, h, val, t, pattern, st, &s->lps_strict)) S.err = 1;
  if (S.err) {
    free(s->pat);
    s->pat = NULL;
    s->npat = 0;
    return -1;
  }
  return 0;
}

int fc_static_prepare_tau(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT],
                          const double tau_extra[FC_NJ], int torque_free, fc_static_set *s) {
  return prepare(m, q, tlo, thi, tau_extra, torque_free, s, 0, NULL, NULL, NULL, NULL);
}

int fc_static_prepare_strict(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT],
                             const double tau_extra[FC_NJ], fc_static_set *s, double val[6], double t[6][FC_NT],
                             unsigned pattern[6], int st[6]) {
  return prepare(m, q, tlo, thi, tau_extra, 0, s, 1, val, t, pattern, st);
}

void fc_static_free(fc_static_set *s) {
  free(s->pat);
  s->pat = NULL;
  s->npat = 0;
}

int fc_static_max(const fc_model *m, const fc_static_set *s, const double d[3], int strict, double *val,
                  double t[FC_NT], unsigned *pattern, double f[3]) {
  fc_static_goal g;
  memset(&g, 0, sizeof g);
  g.d = d;
  g.strict = strict;
  return fc_static_solve(m, s, &g, val, t, NULL, f, pattern);
}

/* the answer from the best pattern B (its optimum and solution from a kept LP): its LP solved
   again on its own, so that its optimum (the vertex, where the optimum is not unique) is the one a
   single solve of it gives, whatever came before (the kept LP's where that solve fails);
   fc_static_solve's returns */
static int best_answer(const lpctx *c, const lpgoal *g, bestpat *B, double *val, double t[FC_NT], double a[3],
                       double f[3], unsigned *pattern) {
  int assign[FC_MAXE];
  double x[FC_NT + FC_MAXN + FC_MAXE + NXTRA], v1;
  for (int i = 0; i < c->s->ni; i++) assign[i] = (B->bp >> i) & 1u ? 2 : 1;
  if (solve_goal(c, assign, g, &v1, x) == FC_LP_OPTIMAL) {
    B->best = v1;
    memcpy(B->xb, x, sizeof x);
  }
  if (g->strict && B->best <= 1e-3) return 1;
  *val = B->best;
  if (t) memcpy(t, B->xb, sizeof(double) * FC_NT);
  if (a)
    for (int j = 0; j < 3; j++) a[j] = B->xb[var_a(c, j, 0)] - B->xb[var_a(c, j, 1)];
  if (f)
    for (int k = 0; k < 3; k++) f[k] = B->xb[var_f(c, k)];
  if (pattern) *pattern = B->bp;
  return 0;
}

int fc_static_solve(const fc_model *m, const fc_static_set *s, const fc_static_goal *g, double *val, double t[FC_NT],
                    double a[3], double f[3], unsigned *pattern) {
  lpctx c;
  if (ctx_init(&c, m, s)) return -1;
  bestpat B = {0};
  double x[FC_NT + FC_MAXN + FC_MAXE + NXTRA];
  /* the patterns' LPs on one kept problem, each from the basis of the one before (a few simplex
     steps); the best pattern's LP is then solved again on its own, so that its optimum (the
     vertex, where the optimum is not unique) is the one a single solve of it gives, whatever the
     patterns before it */
  int assign[FC_MAXE], cur[FC_MAXE];
  for (int i = 0; i < s->ni; i++) cur[i] = s->npat ? ((s->pat[0] >> i) & 1u ? 2 : 1) : 1;
  fc_lpk *lp = s->npat ? kept_goal(&c, cur, g) : NULL;
  if (s->npat && !lp) return -1;
  for (int p = 0; p < s->npat; p++) {
    for (int i = 0; i < s->ni; i++) {
      assign[i] = (s->pat[p] >> i) & 1u ? 2 : 1;
      if (assign[i] != cur[i]) {
        set_decision(lp, &c, i, assign[i]);
        cur[i] = assign[i];
      }
    }
    double v;
    /* a maximisation stops as soon as its pattern cannot replace the best (offer would not take it) */
    int st = fc_lpk_solve_above(lp, replace_above(&B), x, &v);
    if (st == FC_LP_CUTOFF) continue;
    st = settle(st, &c, assign, g, &v, x);
    if (st == FC_LP_INFEASIBLE) continue;
    if (st != FC_LP_OPTIMAL) {
      fc_lpk_free(lp);
      return -1;
    }
    offer(&B, v, s->pat[p], x);
  }
  fc_lpk_free(lp);
  if (!B.found) return 1;
  return best_answer(&c, g, &B, val, t, a, f, pattern);
}

int fc_static_max_dirs(const fc_model *m, const fc_static_set *s, int nd, const double (*dirs)[3], double *val,
                       double (*t)[FC_NT], unsigned *pattern, double (*f)[3], int *st) {
  enum { MAXKEPT = 64 };
  if (s->npat > MAXKEPT) { /* many patterns: one direction at a time */
    for (int k = 0; k < nd; k++)
      if ((st[k] = fc_static_max(m, s, dirs[k], 0, &val[k], t[k], &pattern[k], f[k])) < 0) return -1;
    return 0;
  }
  lpctx c;
  if (ctx_init(&c, m, s)) return -1;
  fc_static_goal g;
  memset(&g, 0, sizeof g);
  fc_lpk *lp[MAXKEPT];
  int assign[MAXKEPT][FC_MAXE], rc = 0;
  for (int p = 0; p < s->npat; p++) {
    for (int i = 0; i < s->ni; i++) assign[p][i] = (s->pat[p] >> i) & 1u ? 2 : 1;
    g.d = dirs[0];
    if (!(lp[p] = kept_goal(&c, assign[p], &g))) {
      for (int q = 0; q < p; q++) fc_lpk_free(lp[q]);
      return -1;
    }
  }
  double x[FC_NT + FC_MAXN + FC_MAXE + NXTRA];
  for (int k = 0; k < nd && !rc; k++) {
    g.d = dirs[k];
    bestpat B = {0};
    /* fc_static_solve's loop over the patterns in their order, each pattern's LP kept from the
       direction before (only its objective changes: its basis stays primal feasible) */
    for (int p = 0; p < s->npat; p++) {
      for (int a = 0; a < 3; a++) fc_lpk_obj(lp[p], var_f(&c, a), dirs[k][a]);
      double v;
      int sp = settle(fc_lpk_solve_primal(lp[p], x, &v), &c, assign[p], &g, &v, x);
      if (sp == FC_LP_INFEASIBLE) continue;
      if (sp != FC_LP_OPTIMAL) {
        rc = -1;
        break;
      }
      offer(&B, v, s->pat[p], x);
    }
    if (rc) break;
    st[k] = B.found ? best_answer(&c, &g, &B, &val[k], t[k], NULL, f[k], &pattern[k]) : 1;
  }
  for (int p = 0; p < s->npat; p++) fc_lpk_free(lp[p]);
  return rc;
}

int fc_static_best(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT],
                   const double tau_extra[FC_NJ], const fc_static_goal *g, double *val, double t[FC_NT], double a[3],
                   double f[3], unsigned *pattern, int *lps) {
  fc_static_set s;
  if (set_init(m, q, tlo, thi, tau_extra, 0, &s)) return -1;
  lpctx c;
  if (ctx_init(&c, m, &s)) return -1;
  static const int D0[FC_MAXE] = {0};
  search_t S;
  memset(&S, 0, sizeof S);
  S.c = &c;
  S.goal = g;
  S.R = malloc(sizeof *S.R);
  S.lp = S.R ? kept_goal_rows(&c, D0, g, S.R) : NULL;
  if (!S.lp) {
    free(S.R);
    return -1;
  }
  search(&S, 0, NULL, 0);
  fc_lpk_free(S.lp);
  free(S.R);
  if (lps) *lps = S.lps;
  if (S.err) return -1;
  if (!S.B.found) return 1;
  return best_answer(&c, g, &S.B, val, t, a, f, pattern);
}

int fc_static_min_effort(const fc_model *m, const fc_static_set *s, const double target[3], int which, double *val,
                         double t[FC_NT], unsigned *pattern) {
  fc_static_goal g;
  memset(&g, 0, sizeof g);
  g.target = target;
  g.effort = which ? 2 : 1;
  int st = fc_static_solve(m, s, &g, val, t, NULL, NULL, pattern);
  if (st == 0) *val = -*val;
  if (st == 0 && which) {
    /* the least sum t/fmax among the tensions whose largest ratio is the minimum's */
    double v2, t2[FC_NT];
    unsigned p2 = 0;
    g.zcap = *val * (1 + 1e-9) + 1e-12;
    if (fc_static_solve(m, s, &g, &v2, t2, NULL, NULL, &p2) == 0) {
      memcpy(t, t2, sizeof t2);
      if (pattern) *pattern = p2;
    }
  }
  return st;
}

int fc_static_strict(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT], int k,
                     double *val, double t[FC_NT], unsigned *pattern) {
  fc_kin kin;
  fc_kin_eval(m, q, &kin);
  double d[3];
  const fc_static_goal g = strict_goal(kin.R, k, d);
  return fc_static_best(m, q, tlo, thi, NULL, &g, val, t, NULL, NULL, pattern, NULL);
}

void fc_static_pattern_text(const fc_model *m, const fc_static_set *s, unsigned pattern, char *buf, size_t n) {
  size_t k = 0;
  buf[0] = 0;
  for (int i = 0; i < s->ni && k < n; i++)
    if ((pattern >> i) & 1u) k += (size_t)snprintf(buf + k, n - k, "%s%s", k ? " " : "", m->el[s->el[i]].name);
  if (!k) snprintf(buf, n, "none");
}
