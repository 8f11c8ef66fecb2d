/* fc_solve.c: Newton with an active set on the range-of-motion constraints (box plus the
 * flexion-dependent ab-ad limit, docs/model.md 4.3/5), a modified-Cholesky Hessian where the energy is
 * not convex, Armijo backtracking for the kinks at slack, and adaptive load continuation. */
#include "fc_solve.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_dense.h"

const char *fc_solve_status_str(int s) {
  switch (s) {
  case FC_CONVERGED: return "converged";
  case FC_NOT_CONVERGED: return "not converged (iteration limit)";
  case FC_LINE_SEARCH: return "not converged (line search found no descent)";
  case FC_CONT_FAILED: return "not converged (continuation could not follow the loading)";
  default: return "unknown status";
  }
}

/* linear constraints a . v <= b with at most two nonzeros (joint limits and the ab-ad coupling) */
#define MAXC 10
typedef struct {
  int n;
  int i[MAXC][2];
  double a[MAXC][2], b[MAXC];
} cons;

static void add_row(cons *c, const int *fixed, const double *v, int i0, double a0, int i1, double a1, double b) {
  /* fixed variables move to the right-hand side */
  if (i0 >= 0 && fixed && fixed[i0]) {
    b -= a0 * v[i0];
    i0 = -1;
  }
  if (i1 >= 0 && fixed && fixed[i1]) {
    b -= a1 * v[i1];
    i1 = -1;
  }
  if (i0 < 0 && i1 < 0) return;
  if (i0 < 0) {
    i0 = i1;
    a0 = a1;
    i1 = -1;
    a1 = 0;
  }
  int k = c->n++;
  c->i[k][0] = i0;
  c->a[k][0] = a0;
  c->i[k][1] = i1;
  c->a[k][1] = a1;
  c->b[k] = b;
}

static void build_cons(const fc_model *m, const int *fixed, const double *v, cons *c) {
  int idx[FC_MAXROM][2];
  double a[FC_MAXROM][2], B[FC_MAXROM];
  int n = fc_rom_rows_sparse(m, idx, a, B);
  c->n = 0;
  for (int k = 0; k < n; k++) add_row(c, fixed, v, idx[k][0], a[k][0], idx[k][1], a[k][1], B[k]);
}

static double row_dot(const cons *c, int k, const double *x) {
  double s = c->a[k][0] * x[c->i[k][0]];
  if (c->i[k][1] >= 0) s += c->a[k][1] * x[c->i[k][1]];
  return s;
}

/* the flexion-dependent ab-ad limit's row holds v: ab on the limit at an MCP angle where it
   applies (from the angle the narrowing starts at); the row then pushes the MCP too */
static int on_ab_row(const fc_model *m, const int *fixed, const double *v) {
  return m->ab_coupling && !(fixed && fixed[FC_AB]) && v[FC_MCP] >= m->ab_full_mcp - 1e-9 &&
         fabs(v[FC_AB]) >= fc_ab_limit(m, v[FC_MCP]) - 1e-9;
}

/* put v inside the feasible set: the box, then the ab-ad limit at that MCP angle */
static void project(const fc_model *m, const int *fixed, double *v) {
  for (int j = 0; j < FC_NJ; j++) {
    if (fixed && fixed[j]) continue;
    if (v[j] < m->qmin[j]) v[j] = m->qmin[j];
    if (v[j] > m->qmax[j]) v[j] = m->qmax[j];
  }
  if (m->ab_coupling && !(fixed && fixed[FC_AB])) {
    double lim = fc_ab_limit(m, v[FC_MCP]);
    if (v[FC_AB] > lim) v[FC_AB] = lim;
    if (v[FC_AB] < -lim) v[FC_AB] = -lim;
  } else if (m->ab_coupling && !(fixed && fixed[FC_MCP])) {
    /* ab held (a stuck joint): the MCP may flex only as far as the limit allows at that ab */
    double full = fc_ab_limit(m, m->ab_full_mcp), a = fabs(v[FC_AB]);
    if (a > fc_ab_limit(m, v[FC_MCP]) && full > m->ab_end_lim) {
      double q = m->ab_full_mcp + (full - a) / (full - m->ab_end_lim) * (m->ab_end_mcp - m->ab_full_mcp);
      if (v[FC_MCP] > q) v[FC_MCP] = q;
    }
  }
}

/* is H + tau I positive definite on the directions the working set leaves free? A variable an
   active bound holds is out; an active two-variable row (the ab-ad limit) enters as a penalty
   rho a a^T, which makes the test one on the row's null space (the curvature across the limit,
   often negative where the loads push into it, does not matter). The Cholesky factorisation is
   the test; work holds nf * nf doubles, x the free variables it is made on (for ws_step). */
typedef struct {
  int ns;           /* the free variables of a working set (no active bound holds them) */
  int sub[FC_MAXV]; /* the t-th of them */
  int at[FC_MAXV];  /* a variable's place among them, -1 for one held */
} wsfree;

static int pd_on_working_set(const cons *c, const int *act, const int *pos, int nf, const double *Hf, double tau,
                             double dmax, double *work, wsfree *x) {
  unsigned held = 0;
  int ns = 0, *sub = x->sub, *at = x->at;
  for (int k = 0; k < c->n; k++)
    if (act[k] && c->i[k][1] < 0) held |= 1u << pos[c->i[k][0]];
  for (int a = 0; a < nf; a++) {
    if (held >> a & 1) at[a] = -1;
    else {
      at[a] = ns;
      sub[ns++] = a;
    }
  }
  x->ns = ns;
  if (!ns) return 1;
  if (ns == nf) { /* nothing held: the free variables' Hessian as it is */
    memcpy(work, Hf, sizeof(double) * (size_t)(nf * nf));
    for (int a = 0; a < nf; a++) work[a * nf + a] += tau;
  } else
    for (int a = 0; a < ns; a++) { /* the lower triangle: all the factorisation reads */
      const double *row = Hf + sub[a] * nf;
      for (int b = 0; b <= a; b++) work[a * ns + b] = row[sub[b]];
      work[a * ns + a] += tau;
    }
  for (int k = 0; k < c->n; k++) {
    if (!act[k] || c->i[k][1] < 0) continue;
    int s0 = at[pos[c->i[k][0]]], s1 = at[pos[c->i[k][1]]];
    double a0 = c->a[k][0], a1 = c->a[k][1], rho = 1e3 * (dmax > 1 ? dmax : 1) / (a0 * a0 + a1 * a1);
    if (s0 >= 0) work[s0 * ns + s0] += rho * a0 * a0;
    if (s1 >= 0) work[s1 * ns + s1] += rho * a1 * a1;
    if (s0 >= 0 && s1 >= 0) { /* the lower triangle's entry */
      if (s0 > s1) work[s0 * ns + s1] += rho * a0 * a1;
      else work[s1 * ns + s0] += rho * a0 * a1;
    }
  }
  return fc_chol(work, ns) == 0;
}

/* the step on the working set from the factor L that pd_on_working_set made on it, instead of
   the KKT system's LU: a variable an active bound holds moves to its bound (the rounding left);
   the others solve (Hs + rho A^T A) d + A^T mu = -g + rho A^T r on the working two-variable rows A
   (the ab-ad limit; the penalty is the test's, and adding rho A^T times A d = r leaves the KKT
   solution as it is), whose multipliers come from their small Schur complement; the bounds'
   multipliers from the held rows. The KKT system's step and multipliers to rounding. x: the
   free variables the factor is made on. 0, or -1 for the KKT system to sort out (a variable held
   twice, more than two rows, dependent rows). */
static int ws_step(const cons *c, const int *w, int nw, const int *pos, int nf, const double *Hf, double tau,
                   double dmax, const double *gr, const double *v, const double *L, const wsfree *x, double *d,
                   double *mu) {
  int pr[2], np = 0, hl[FC_MAXV], nh = 0;
  unsigned seen = 0;
  for (int p = 0; p < nw; p++) {
    int k = w[p];
    if (c->i[k][1] >= 0) {
      if (np == 2) return -1;
      pr[np++] = p;
      continue;
    }
    int a = pos[c->i[k][0]];
    if (seen >> a & 1) return -1;
    seen |= 1u << a;
    hl[nh++] = a;
  }
  const int ns = x->ns, *sub = x->sub, *at = x->at;
  for (int a = 0; a < nf; a++) d[a] = 0;
  for (int p = 0; p < nw; p++) {
    int k = w[p];
    if (c->i[k][1] < 0) d[pos[c->i[k][0]]] = (c->b[k] - row_dot(c, k, v)) / c->a[k][0];
  }
  double f[FC_MAXV], A[2][FC_MAXV], rr[2], Z[2][FC_MAXV];
  for (int t = 0; t < ns; t++) {
    const double *row = Hf + sub[t] * nf;
    double r = -gr[sub[t]];
    for (int h = 0; h < nh; h++) r -= row[hl[h]] * d[hl[h]];
    f[t] = r;
  }
  for (int q = 0; q < np; q++) {
    int k = w[pr[q]];
    for (int t = 0; t < ns; t++) A[q][t] = 0;
    rr[q] = c->b[k] - row_dot(c, k, v);
    for (int e = 0; e < 2; e++) {
      int a = pos[c->i[k][e]];
      if (at[a] < 0) rr[q] -= c->a[k][e] * d[a];
      else A[q][at[a]] += c->a[k][e];
    }
    double rho = 1e3 * (dmax > 1 ? dmax : 1) / (c->a[k][0] * c->a[k][0] + c->a[k][1] * c->a[k][1]);
    for (int t = 0; t < ns; t++) f[t] += rho * A[q][t] * rr[q];
  }
  if (ns) fc_chol_solve(L, ns, f); /* f is z0 = M^-1 f from here */
  double muP[2] = {0, 0};
  if (np) {
    double S[2][2], y[2];
    for (int q = 0; q < np; q++) {
      memcpy(Z[q], A[q], sizeof(double) * (size_t)ns);
      if (ns) fc_chol_solve(L, ns, Z[q]);
    }
    for (int q = 0; q < np; q++) {
      y[q] = -rr[q];
      for (int t = 0; t < ns; t++) y[q] += A[q][t] * f[t];
      for (int u = 0; u < np; u++) {
        S[q][u] = 0;
        for (int t = 0; t < ns; t++) S[q][u] += A[q][t] * Z[u][t];
      }
    }
    if (np == 1) {
      if (!(S[0][0] > 0)) return -1;
      muP[0] = y[0] / S[0][0];
    } else {
      double det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
      if (!(fabs(det) > 1e-12 * fabs(S[0][0] * S[1][1]))) return -1;
      muP[0] = (y[0] * S[1][1] - S[0][1] * y[1]) / det;
      muP[1] = (S[0][0] * y[1] - S[1][0] * y[0]) / det;
    }
    for (int q = 0; q < np; q++)
      for (int t = 0; t < ns; t++) f[t] -= Z[q][t] * muP[q];
  }
  for (int t = 0; t < ns; t++) d[sub[t]] = f[t];
  for (int q = 0; q < np; q++) mu[pr[q]] = muP[q];
  for (int p = 0; p < nw; p++) {
    int k = w[p];
    if (c->i[k][1] >= 0) continue;
    int a = pos[c->i[k][0]];
    const double *row = Hf + a * nf;
    double r = gr[a] + tau * d[a];
    for (int b = 0; b < nf; b++) r += row[b] * d[b];
    for (int q = 0; q < np; q++) {
      int kq = w[pr[q]];
      for (int e = 0; e < 2; e++)
        if (pos[c->i[kq][e]] == a) r += c->a[kq][e] * muP[q];
    }
    mu[p] = -r / c->a[k][0];
  }
  return 0;
}

/* the equations' residual for the step length near a solution: the gradient on the free
   variables less its least-squares combination of the active rows' normals (g - A^T mu with mu
   the multipliers that fit g best), each equation in units of its tolerance; extra is one more
   row taken as active (the bound a step stops at), -1 for none */
static double pg_merit(const cons *c, const int *act, int extra, const int *pos, const int *fr, int nf, const double *g,
                       double tol_j, double tol_n) {
  double r[FC_MAXV], A[MAXC][FC_MAXV], M[MAXC * MAXC], y[MAXC];
  int nw = 0;
  for (int a = 0; a < nf; a++) r[a] = g[fr[a]];
  for (int k = 0; k < c->n; k++) {
    if (!act[k] && k != extra) continue;
    for (int a = 0; a < nf; a++) A[nw][a] = 0;
    A[nw][pos[c->i[k][0]]] = c->a[k][0];
    if (c->i[k][1] >= 0) A[nw][pos[c->i[k][1]]] = c->a[k][1];
    nw++;
  }
  if (nw) {
    for (int p = 0; p < nw; p++) {
      y[p] = 0;
      for (int a = 0; a < nf; a++) y[p] += A[p][a] * r[a];
      for (int q = 0; q < nw; q++) {
        double s = 0;
        for (int a = 0; a < nf; a++) s += A[p][a] * A[q][a];
        M[p * nw + q] = s;
      }
    }
    /* dependent rows (both ab-ad limits at a straight MCP): the residual is left as it is */
    if (fc_chol(M, nw) == 0) {
      fc_chol_solve(M, nw, y);
      for (int p = 0; p < nw; p++)
        for (int a = 0; a < nf; a++) r[a] -= A[p][a] * y[p];
    }
  }
  double m = 0;
  for (int a = 0; a < nf; a++) {
    double x = r[a] / (fr[a] < FC_NJ ? tol_j : tol_n);
    m += x * x;
  }
  return m;
}

/* the equilibrium residual g + A^T mu on the free equations, its largest joint (N mm) and node (N)
   entry: with mu >= 0 on rows the point keeps, the point's KKT certificate to that residual */
static inline __attribute__((always_inline)) void kkt_residual(const cons *c, const int *w, int nw, const double *mu,
                                                               const int *pos, const int *fr, int nf, const double *g,
                                                               double *rj, double *rn) {
  /* pos and fr NULL: every variable free, in order */
  double res[FC_MAXV];
  for (int a = 0; a < nf; a++) res[a] = g[fr ? fr[a] : a];
  for (int p = 0; p < nw; p++) {
    int k = w[p], i0 = c->i[k][0], i1 = c->i[k][1];
    res[pos ? pos[i0] : i0] += c->a[k][0] * mu[p];
    if (i1 >= 0) res[pos ? pos[i1] : i1] += c->a[k][1] * mu[p];
  }
  double mj = 0, mn = 0;
  if (!fr) {
    for (int a = 0; a < FC_NJ; a++)
      if (fabs(res[a]) > mj) mj = fabs(res[a]);
    for (int a = FC_NJ; a < nf; a++)
      if (fabs(res[a]) > mn) mn = fabs(res[a]);
  } else
    for (int a = 0; a < nf; a++) {
      double r = fabs(res[a]);
      if (fr[a] < FC_NJ) {
        if (r > mj) mj = r;
      } else if (r > mn) mn = r;
    }
  *rj = mj;
  *rn = mn;
}

void fc_solve_tolerances(const fc_model *m, const fc_load *ld, const fc_drive *dr, double *tol_j, double *tol_n) {
  /* the rounding floor of the equations, from the stiffest terms in play: a contact torque is
     J^T k_env (p - p0) with p ~ L, so its last bits are k_env L^2 eps; the weld's rotational
     torque has bits of k_rot eps; an element's tension K (x_p - x_d - excursion) has bits of
     K eps times the lengths it is made of (L), and its torque those times a moment arm (at most
     L / 5) */
  double L = m->seg[0] + m->seg[1] + m->seg[2];
  double Kmax = 0, Tmax = 0;
  for (int e = 0; e < m->ne; e++)
    if (m->el[e].K > Kmax) Kmax = m->el[e].K;
  for (int t = 0; t < m->nt; t++) {
    if (!dr->effort[t] && dr->K[t] > Kmax) Kmax = dr->K[t];
    double T = dr->effort[t] ? dr->F[t] : dr->K[t] * fabs(dr->X[t]);
    if (T > Tmax) Tmax = T;
  }
  double fj = Kmax * L * L / 5, fn = Kmax * L;
  if (ld->contact != FC_CONTACT_NONE) {
    fj += ld->k_env * L * L;
    fn += ld->k_env * L;
  }
  if (ld->contact == FC_CONTACT_WELD) fj += ld->k_rot;
  /* the floor with a margin of 100 (a sum of tens of terms), on top of the set's absolute
     tolerances; and 1e-11 of the largest input tension (with its torque over a 20 mm arm),
     a relative tolerance for heavy loads */
  *tol_j = m->tol_joint + 100 * DBL_EPSILON * fj + 1e-11 * Tmax * 20;
  *tol_n = m->tol_node + 100 * DBL_EPSILON * fn + 1e-11 * Tmax;
}

/* which joints end on a limit (fc_info's on_limit) */
static void limits_info(const fc_model *m, const int *fixed, const double *v, fc_info *info) {
  for (int j = 0; j < FC_NJ; j++) {
    info->on_limit[j] = 0;
    if (fixed && fixed[j]) continue;
    if (v[j] <= m->qmin[j] + 1e-9) info->on_limit[j] = -1;
    else if (v[j] >= m->qmax[j] - 1e-9) info->on_limit[j] = 1;
  }
  /* ab on the narrowing limit (past its corner; at the corner ab is on its box limit too) */
  if (on_ab_row(m, fixed, v) && v[FC_MCP] > m->ab_full_mcp && !info->on_limit[FC_AB]) info->on_limit[FC_AB] = 2;
}

/* the convex energy (constant moment arms, no contact) in the form its solve evaluates it at every
   iterate: an effort input's term F delta is linear in v, so it is a constant u0 and a constant
   part of the gradient g0 (with the springs' rest angles and the external torques); only the
   other elements are walked, each elongation c + a . v with its offsets folded into c. The same
   energy as fc_netlin_eval's, summed in another order: its last bits differ. */
typedef struct {
  const fc_netlin *nl;
  int ne, w; /* elements walked (not effort inputs), and terms each (fc_linel's padding) */
  int k[FC_MAXE];
  double g0[FC_MAXV]; /* the gradient's constant part: effort inputs, springs' rest, torques */
  double u0;          /* the energy at v = 0 */
  double hk[FC_NJ];   /* the springs' stiffnesses, halved */
  /* for the solve's free clusters: the elements (not effort inputs) with one node end, which hold
     that node (hold), and those between two nodes (link, ends e0 and e1) */
  uint64_t hold[FC_MAXN], link;
  int e0[FC_MAXE], e1[FC_MAXE];
} cvx;

static void cvx_build(const fc_netlin *nl, cvx *x) {
  const fc_model *m = nl->m;
  const int nv = FC_NJ + m->nn;
  memset(x->g0, 0, sizeof(double) * (size_t)nv);
  memset(x->hold, 0, sizeof x->hold);
  x->nl = nl;
  x->ne = 0;
  x->w = 1;
  x->u0 = 0;
  x->link = 0;
  for (int k = 0; k < m->ne; k++) {
    const fc_linel *L = &nl->el[k];
    if (L->effort) {
      x->u0 += L->T * L->c0;
      for (int s = 0; s < L->na; s++) x->g0[L->idx[s]] += L->T * L->a[s];
      continue;
    }
    x->k[x->ne++] = k;
    if (L->na > x->w) x->w = L->na;
    /* its node ends: the variables of its proximal and distal ends (fc_netlin_build's) */
    const int a0 = m->el[k].var_from - FC_NJ, a1 = m->el[k].var_to - FC_NJ;
    if (a0 >= 0 && a1 >= 0) {
      x->e0[k] = a0;
      x->e1[k] = a1;
      x->link |= (uint64_t)1 << k;
    } else if (a0 >= 0 || a1 >= 0) x->hold[a0 >= 0 ? a0 : a1] |= (uint64_t)1 << k;
  }
  /* a spring's kj/2 (q - qrest)^2 - tau q is kj/2 q^2 + (-kj qrest - tau) q + kj/2 qrest^2 */
  for (int j = 0; j < FC_NJ; j++) {
    const double qr = nl->ld->q_rest[j];
    x->hk[j] = 0.5 * m->kj[j];
    x->g0[j] -= m->kj[j] * qr + nl->ld->tau_ext[j];
    x->u0 += x->hk[j] * qr * qr;
  }
}

/* U at v, its gradient g (when not NULL), and the taut set (bit k: element k at delta >= 0), as
   fc_netlin_grad_taut's; W: the terms of every element, a constant at each call */
static inline __attribute__((always_inline)) double cvx_energy_w(const cvx *x, int nv, const double *v, double *g,
                                                                 uint64_t *taut, const int W) {
  double U = x->u0;
  uint64_t t = 0;
  for (int i = 0; i < nv; i++) U += x->g0[i] * v[i];
  for (int j = 0; j < FC_NJ; j++) U += x->hk[j] * v[j] * v[j];
  if (g) {
    memcpy(g, x->g0, sizeof(double) * (size_t)nv);
    for (int j = 0; j < FC_NJ; j++) g[j] += 2 * x->hk[j] * v[j];
  }
  for (int e = 0; e < x->ne; e++) {
    const int k = x->k[e];
    const fc_linel *L = &x->nl->el[k];
    const int *ix = L->idx;
    const double *a = L->a;
    double dl = L->c0;
    _Pragma("GCC unroll 6") for (int s = 0; s < W; s++) dl += a[s] * v[ix[s]];
    if (dl >= 0) {
      t |= (uint64_t)1 << k;
      const double T = L->K * dl;
      U += 0.5 * T * dl;
      if (g) _Pragma("GCC unroll 6") for (int s = 0; s < W; s++) g[ix[s]] += T * a[s];
    }
  }
  *taut = t;
  return U;
}

static double cvx_energy(const cvx *x, int nv, const double *v, double *g, uint64_t *taut) {
  switch (x->w) {
  case 1: return cvx_energy_w(x, nv, v, g, taut, 1);
  case 2: return cvx_energy_w(x, nv, v, g, taut, 2);
  case 3: return cvx_energy_w(x, nv, v, g, taut, 3);
  case 4: return cvx_energy_w(x, nv, v, g, taut, 4);
  case 5: return cvx_energy_w(x, nv, v, g, taut, 5);
  default: return cvx_energy_w(x, nv, v, g, taut, FC_NJ + 2);
  }
}

/* solve_at's method where the energy is convex and no variable is fixed (constant moment arms, no
   contact, nothing locked: the solves of a population, a fit, a map and the explorer), in the lean
   form that case allows:
   - the Hessian is a function of the taut set alone, and is updated by the rank-one terms of the
     elements that turned taut or slack, not summed again;
   - a free cluster of nodes (solve_at's slide) is found from the taut elements that hold each
     node to a bone or an input (a node's row of H sums to the stiffness of those), without sums
     over H;
   - the curvature test is not needed: H is positive semidefinite and the shift makes it definite
     on the working set.
   What this form does not do, it hands over to solve_at from the iterate: a cluster that a force
   pulls (the slide), a factorisation that fails, a working set ws_step leaves to the KKT system,
   and the neighbourhood of the solution where solve_at changes its merit. Then -1, with v the
   (feasible) iterate and the iterations made counted in *used; else the status. */
static inline __attribute__((always_inline)) int solve_convex_nv(const fc_netlin *nl, double *v, fc_info *info,
                                                                 int *used, const int nv) {
  const fc_model *m = nl->m;
  const int nn = nv - FC_NJ;
  cons c;
  project(m, NULL, v);
  build_cons(m, NULL, v, &c);
  unsigned act = 0; /* the working set, a bit a row */
  for (int k = 0; k < c.n; k++)
    if (c.b[k] - row_dot(&c, k, v) <= 1e-12) act |= 1u << k;
  double tol_j, tol_n;
  fc_solve_tolerances(m, nl->ld, nl->dr, &tol_j, &tol_n);
  double gbuf[2][FC_MAXV], H[FC_MAXV * FC_MAXV], M[FC_MAXV * FC_MAXV], Z[MAXC][FC_NJ], d[FC_MAXV], mu[MAXC],
      vt[FC_MAXV];
  unsigned zc = 0; /* the rows whose column of Z is made with the current factor */
  int have_m = 0;  /* M is the factor of the current H */
  cvx cx;
  cvx_build(nl, &cx);
  double *g = gbuf[0], *gt = gbuf[1];
  double U = 0, dmax = 0;
  int have_next = 0;
  uint64_t taut = 0, taut_t = 0, hmask = ~(uint64_t)0; /* H's taut set; at first none (no set has every bit) */
  unsigned clus[FC_MAXN];
  int ncl = 0, code = -1, it;
  for (it = 0; it < m->max_iter; it++) {
    if (!have_next) U = cvx_energy(&cx, nv, v, g, &taut);
    have_next = 0;
    if (taut != hmask) {
      if (hmask == ~(uint64_t)0) fc_netlin_hess_taut(nl, taut, H);
      else fc_netlin_hess_change(nl, hmask, taut, H);
      have_m = 0;
      hmask = taut;
      dmax = 0;
      for (int i = 0; i < nv; i++)
        if (fabs(H[i * nv + i]) > dmax) dmax = fabs(H[i * nv + i]);
      /* the free clusters: components, through taut links, of nodes nothing taut holds, with no
         node held (a link out of one would put its other end in it) */
      unsigned zm = 0, adj[FC_MAXN] = {0}, seen = 0;
      for (int a = 0; a < nn; a++)
        if (!(taut & cx.hold[a])) zm |= 1u << a;
      ncl = 0;
      if (zm) {
        for (uint64_t lk = taut & cx.link; lk; lk &= lk - 1) {
          const int k = __builtin_ctzll(lk);
          adj[cx.e0[k]] |= 1u << cx.e1[k];
          adj[cx.e1[k]] |= 1u << cx.e0[k];
        }
        for (int a0 = 0; a0 < nn; a0++) {
          if (!(zm >> a0 & 1) || (seen >> a0 & 1)) continue;
          unsigned mk = 1u << a0, prev;
          do {
            prev = mk;
            for (unsigned r = mk; r; r &= r - 1) mk |= adj[__builtin_ctz(r)];
          } while (mk != prev);
          seen |= mk;
          if (!(mk & ~zm)) clus[ncl++] = mk;
        }
      }
    }
    for (int ci = 0; ci < ncl; ci++) {
      double gs = 0;
      for (unsigned r = clus[ci]; r; r &= r - 1) gs += g[FC_NJ + __builtin_ctz(r)];
      if (fabs(gs) > tol_n) goto handover; /* pulled: solve_at slides it */
    }
    /* the step on the working set: the Newton step d0 = -M^-1 g of the whole shifted Hessian
       M = H + tau I = L D L^T (positive definite, H being semidefinite), whose factor is made once
       for each H, and the working rows A (a bound, the ab-ad limit) through their Schur
       complement S = A M^-1 A^T = W^T D^-1 W, W = L^-1 A^T: A d = r (the rows' gaps),
       d = d0 - M^-1 A^T mu = -L^-T D^-1 (y + W mu) with y = L^-1 g, and
       S mu = A d0 - r = -W^T D^-1 y - r (one solve with L and one with L^T a step). M is factored
       with the joints last: the rows are on joints only (fc_rom_rows_sparse's), so a column of W
       is the joints' block of L solved, four numbers, kept with the factor for each row. A row
       whose multiplier is negative is released and only the small system is solved again. The
       KKT system's step and multipliers to rounding. */
    if (!have_m) {
      const double tau = 1e-13 * (dmax > 1 ? dmax : 1);
      /* the nodes' rows, then the joints', each as two contiguous blocks */
      for (int a = 0; a < nv; a++) {
        const double *row = H + (a < nn ? FC_NJ + a : a - nn) * nv;
        double *mrow = M + a * nv;
        memcpy(mrow, row + FC_NJ, sizeof(double) * (size_t)nn);
        memcpy(mrow + nn, row, sizeof(double) * FC_NJ);
        mrow[a] += tau;
      }
      if (fc_ldl(M, nv)) goto handover;
      have_m = 1;
      zc = 0;
    }
    double dinv[FC_NJ]; /* D^-1 on the joints */
    for (int r = 0; r < FC_NJ; r++) dinv[r] = M[(nn + r) * nv + nn + r];
    double y[FC_MAXV]; /* L^-1 g, in M's order */
    for (int a = 0; a < nn; a++) y[a] = g[FC_NJ + a];
    for (int r = 0; r < FC_NJ; r++) y[nn + r] = g[r];
    fc_ldl_fwd(M, nv, y);
    int w[MAXC], nw;
    for (;;) {
      nw = 0;
      for (unsigned r = act; r; r &= r - 1) w[nw++] = __builtin_ctz(r);
      if (!nw) break;
      double S[MAXC * MAXC], rhs[MAXC];
      for (int p = 0; p < nw; p++) {
        const int k = w[p];
        if (!(zc >> k & 1)) { /* L_JJ z = the row's joint entries */
          double *z = Z[k];
          for (int r = 0; r < FC_NJ; r++) z[r] = 0;
          z[c.i[k][0]] += c.a[k][0];
          if (c.i[k][1] >= 0) z[c.i[k][1]] += c.a[k][1];
          for (int r = 0; r < FC_NJ; r++) {
            const double *Lr = M + (nn + r) * nv + nn;
            double sum = z[r];
            for (int q = 0; q < r; q++) sum -= Lr[q] * z[q];
            z[r] = sum;
          }
          zc |= 1u << k;
        }
        /* A d0 = -W^T y */
        const double *zp = Z[k], *yj = y + nn;
        double zd[FC_NJ]; /* D^-1 w_p on the joints */
        for (int r = 0; r < FC_NJ; r++) zd[r] = zp[r] * dinv[r];
        rhs[p] = -(zd[0] * yj[0] + zd[1] * yj[1] + zd[2] * yj[2] + zd[3] * yj[3]) - (c.b[k] - row_dot(&c, k, v));
        for (int q = 0; q <= p; q++) {
          const double *zq = Z[w[q]];
          S[p * nw + q] = zd[0] * zq[0] + zd[1] * zq[1] + zd[2] * zq[2] + zd[3] * zq[3];
        }
      }
      if (fc_chol(S, nw)) goto handover; /* dependent rows: the KKT system's */
      memcpy(mu, rhs,
             sizeof(double) * (size_t)(nw > 0 ? nw : 0)); /* nw >= 1 here; the bound tells the sanitized build so */
      fc_chol_solve(S, nw, mu);
      int worst = -1;
      double wmu = -1e-12 * (dmax > 1 ? dmax : 1);
      for (int p = 0; p < nw; p++)
        if (mu[p] < wmu) {
          wmu = mu[p];
          worst = p;
        }
      if (worst < 0) break;
      act &= ~(1u << w[worst]);
    }
    /* d = -L^-T (y + W mu) */
    for (int p = 0; p < nw; p++) {
      const double *z = Z[w[p]];
      for (int r = 0; r < FC_NJ; r++) y[nn + r] += mu[p] * z[r];
    }
    for (int a = 0; a < nv; a++) y[a] *= M[a * nv + a];
    fc_ldl_bwd(M, nv, y);
    for (int a = 0; a < nn; a++) d[FC_NJ + a] = -y[a];
    for (int r = 0; r < FC_NJ; r++) d[r] = -y[nn + r];
    /* a bound's variable moves onto it exactly (A d = r holds to rounding only) */
    for (int p = 0; p < nw; p++) {
      const int k = w[p];
      if (c.i[k][1] < 0) d[c.i[k][0]] = (c.b[k] - row_dot(&c, k, v)) / c.a[k][0];
    }
    double rj, rn;
    kkt_residual(&c, w, nw, mu, NULL, NULL, nv, g, &rj, &rn);
    info->residual_joint = rj;
    info->residual_node = rn;
    if (rj <= tol_j && rn <= tol_n) {
      code = FC_CONVERGED;
      break;
    }
    if (rj <= 1e6 * tol_j && rn <= 1e6 * tol_n) goto handover; /* near: solve_at's merit */
    /* the largest step that keeps every inactive constraint, its node part cut back to 20 mm
       (solve_at's safeguard) */
    double dn = 0;
    for (int i = FC_NJ; i < nv; i++)
      if (fabs(d[i]) > dn) dn = fabs(d[i]);
    if (dn > 20.0) {
      const double big = dn / 20.0;
      for (int i = 0; i < nv; i++) d[i] /= big;
    }
    double amax = 1, gd = 0;
    int block = -1;
    for (int k = 0; k < c.n; k++) {
      if (act >> k & 1) continue;
      double ad = row_dot(&c, k, d);
      if (ad > 0) {
        double t = (c.b[k] - row_dot(&c, k, v)) / ad;
        if (t < 0) t = 0;
        if (t < amax) {
          amax = t;
          block = k;
        }
      }
    }
    for (int a = 0; a < nv; a++) gd += g[a] * d[a];
    /* Armijo backtracking on the energy; the first trial's gradient for the next iteration */
    double alpha = amax, Ut = 0;
    int ok = 0, first = 0, have_gt = 0;
    for (int ls = 0; ls < 40; ls++) {
      for (int i = 0; i < nv; i++) vt[i] = v[i] + alpha * d[i];
      const int whole = ls == 0 && alpha == 1;
      /* the first trial (the whole step, or the step to the limit it meets) projected as the
         accepted point will be: its gradient is then the next iteration's as it is */
      if (ls == 0) project(m, NULL, vt);
      Ut = cvx_energy(&cx, nv, vt, ls == 0 ? gt : NULL, &taut_t);
      if (Ut <= U + 1e-4 * alpha * gd) {
        ok = 1;
        have_gt = whole;
        first = ls == 0;
        break;
      }
      alpha *= 0.5;
    }
    if (!ok) {
      code = FC_LINE_SEARCH;
      break;
    }
    memcpy(v, vt, sizeof(double) * (size_t)nv);
    if (block >= 0 && alpha == amax) act |= 1u << block;
    if (!first) project(m, NULL, v); /* (the first trial is projected already) */
    if (have_gt) {                   /* converged at the new point: solve_at's certificate */
      double rj2, rn2;
      kkt_residual(&c, w, nw, mu, NULL, NULL, nv, gt, &rj2, &rn2);
      if (rj2 <= tol_j && rn2 <= tol_n) {
        info->residual_joint = rj2;
        info->residual_node = rn2;
        code = FC_CONVERGED;
        it++;
        break;
      }
    }
    if (first) {
      double *t = g;
      g = gt;
      gt = t;
      taut = taut_t;
      U = Ut;
      have_next = 1;
    }
  }
  if (code < 0) code = FC_NOT_CONVERGED;
  info->status = code;
  info->iterations += it;
  limits_info(m, NULL, v, info);
  return code;
handover:
#ifdef FC_SOLVE_DEBUG
  fprintf(stderr, "convex path: handed over at iteration %d\n", it);
#endif
  *used = it;
  info->iterations += it;
  return -1;
}

/* solve_convex_nv with the number of variables a constant (the loops over them unrolled), for
   every number a model can have */
static int solve_convex(const fc_netlin *nl, double *v, fc_info *info, int *used) {
  _Static_assert(FC_MAXV == 16, "an instance for every number of variables");
  switch (FC_NJ + nl->m->nn) {
  case 4: return solve_convex_nv(nl, v, info, used, 4);
  case 5: return solve_convex_nv(nl, v, info, used, 5);
  case 6: return solve_convex_nv(nl, v, info, used, 6);
  case 7: return solve_convex_nv(nl, v, info, used, 7);
  case 8: return solve_convex_nv(nl, v, info, used, 8);
  case 9: return solve_convex_nv(nl, v, info, used, 9);
  case 10: return solve_convex_nv(nl, v, info, used, 10);
  case 11: return solve_convex_nv(nl, v, info, used, 11);
  case 12: return solve_convex_nv(nl, v, info, used, 12);
  case 13: return solve_convex_nv(nl, v, info, used, 13);
  case 14: return solve_convex_nv(nl, v, info, used, 14);
  case 15: return solve_convex_nv(nl, v, info, used, 15);
  case 16: return solve_convex_nv(nl, v, info, used, 16);
  default: *used = 0; return -1;
  }
}

/* fc_solve_at on the network's evaluated form nl (its model, load and drive) */
static int solve_at(const fc_netlin *nlp, const int *fixed, double *v, fc_info *info) {
  const fc_model *m = nlp->m;
  const fc_load *ld = nlp->ld;
  const fc_drive *dr = nlp->dr;
  const int nv = fc_nvars(m);
  const int convex = m->convex && ld->contact == FC_CONTACT_NONE; /* the energy: one minimum */
  int fr[FC_MAXV], nf = 0, pos[FC_MAXV];
  for (int i = 0; i < nv; i++) {
    pos[i] = -1;
    if (!fixed || !fixed[i]) {
      pos[i] = nf;
      fr[nf++] = i;
    }
  }
  int used = 0; /* iterations the convex path made before it handed over */
  if (convex && nf == nv) {
    int code = solve_convex(nlp, v, info, &used);
    if (code >= 0) return code;
  }
  cons c;
  project(m, fixed, v);
  build_cons(m, fixed, v, &c);
  int act[MAXC];
  for (int k = 0; k < c.n; k++) act[k] = c.b[k] - row_dot(&c, k, v) <= 1e-12;

  double tol_j, tol_n;
  fc_solve_tolerances(m, ld, dr, &tol_j, &tol_n);
  /* the energy's gradient and Hessian at v, and at a trial point vt: two buffers, swapped when
     the trial is taken as it was evaluated (the next iteration then has them at no cost) */
  double gbuf[2][FC_MAXV], Hbuf[2][FC_MAXV * FC_MAXV];
  double *g = gbuf[0], *H = Hbuf[0], *gt = gbuf[1], *Ht = Hbuf[1];
  double Hr[FC_MAXV * FC_MAXV], d[FC_MAXV], mu[MAXC];
  wsfree hx; /* Hr's free variables */
  double vt[FC_MAXV];
  double U = 0;
  int have_next = 0; /* U, g and H are already the energy's at v */
  /* where the energy is convex its Hessian is a function of the taut set alone: H is summed again
     only when the set at the iterate (taut) is not the one it holds (hmask; at first none: no set
     has the bits past the model's elements) */
  uint64_t taut = 0, taut_t = 0, hmask = ~(uint64_t)0;
  unsigned clus[FC_MAXN]; /* the free clusters of the current H */
  int ncl = 0;
  double dmax = 0; /* the largest diagonal entry of the free variables' H */
  info->status = FC_NOT_CONVERGED;
  int it;
  for (it = 0; it < m->max_iter - used; it++) {
    if (!have_next) U = convex ? fc_netlin_grad_taut(nlp, v, g, &taut) : fc_netlin_energy(nlp, v, g, H, NULL);
    have_next = 0;
    /* H is new at this iterate (every iterate where the energy is not convex); what depends on it
       alone (the free clusters below, the scale of its diagonal) is worked out again only then */
    const int hnew = !convex || taut != hmask;
    if (convex && hnew) {
      fc_netlin_hess_taut(nlp, taut, H);
      hmask = taut;
    }

    /* a free cluster of nodes: taut elements may join them to each other, but nothing taut holds
       the cluster to a bone, an input or a joint (moving it rigidly is a null direction of H),
       while a force pulls it (a free tendon's floor tension): the energy is linear along that
       motion until an element turns taut, so the cluster slides there, just past that kink, in
       one step. Newton cannot: the shifted Hessian makes the step huge and the line search creeps. */
    int slid = 0;
    if (hnew) {
      /* H times a cluster's rigid motion is zero (the test below): in a node's own row, that is
         the sum of its node entries, zero only where none of its taut elements ends on a bone or
         an input. Those nodes (zm) are the only ones a sliding cluster can be made of. */
      const int nn = nv - FC_NJ;
      double hmax = 0; /* the Hessian's scale, its largest diagonal entry */
      for (int i = 0; i < nv; i++)
        if (fabs(H[i * nv + i]) > hmax) hmax = fabs(H[i * nv + i]);
      const double hz = 1e-12 * (hmax > 1 ? hmax : 1);
      unsigned zm = 0;
      for (int a = 0; a < nn; a++) {
        double h = 0;
        for (int b = 0; b < nn; b++) h += H[(FC_NJ + a) * nv + FC_NJ + b];
        if (!(fabs(h) > hz)) zm |= 1u << a;
      }
      /* the clusters: components of the graph whose edges are the Hessian's nonzero node-node
         entries (taut elements between nodes), as bit masks, in the order of their first node;
         kept (ncl) where no node of one is held to a bone or an input and the joints' rows too
         see no force from its rigid motion */
      unsigned adj[FC_MAXN] = {0}, seen = 0;
      ncl = 0;
      if (zm)
        for (int a = 0; a < nn; a++) {
          const double *row = H + (FC_NJ + a) * nv + FC_NJ;
          for (int b = a + 1; b < nn; b++)
            if (row[b] != 0) {
              adj[a] |= 1u << b;
              adj[b] |= 1u << a;
            }
        }
      for (int a0 = 0; a0 < nn; a0++) {
        if (!(zm >> a0 & 1) || (seen >> a0 & 1)) continue;
        unsigned mk = 1u << a0, prev;
        do {
          prev = mk;
          for (int b = 0; b < nn; b++)
            if (mk >> b & 1) mk |= adj[b];
        } while (mk != prev);
        seen |= mk;
        if (mk & ~zm) continue; /* a node of it is held to a bone or an input */
        int rigid = 1;          /* the joints' rows */
        for (int j = 0; j < FC_NJ && rigid; j++) {
          double h = 0;
          for (int a = 0; a < nn; a++)
            if (mk >> a & 1) h += H[j * nv + FC_NJ + a];
          if (fabs(h) > hz) rigid = 0;
        }
        if (rigid) clus[ncl++] = mk;
      }
      /* the scale of the free variables' Hessian */
      dmax = 0;
      for (int a = 0; a < nf; a++)
        if (fabs(H[fr[a] * nv + fr[a]]) > dmax) dmax = fabs(H[fr[a] * nv + fr[a]]);
    }
    for (int ci = 0; ci < ncl; ci++) {
      const int nn = nv - FC_NJ;
      const unsigned mk = clus[ci];
      int held = 0;
      double gs = 0;
      for (int a = 0; a < nn; a++)
        if (mk >> a & 1) {
          gs += g[FC_NJ + a];
          if (fixed && fixed[FC_NJ + a]) held = 1;
        }
      if (held || fabs(gs) <= tol_n) continue;
      fc_netout o;
      fc_netlin_energy(nlp, v, NULL, NULL, &o);
      const double dir = gs > 0 ? -1 : 1; /* downhill */
      double t = INFINITY;
      for (int e = 0; e < m->ne; e++) {
        const fc_element *el = &m->el[e];
        if (el->from.kind == FC_END_INPUT && dr->effort[el->from.idx]) continue; /* a prescribed tension */
        /* d delta / d (rigid motion): +1 for a proximal end (or a moving origin) in the cluster, -1 for a distal one */
        double sg = 0;
        if ((el->from.kind == FC_END_NODE && (mk >> el->from.idx & 1)) || (el->origin && (mk >> (el->origin - 1) & 1)))
          sg += 1;
        if (el->to.kind == FC_END_NODE && (mk >> el->to.idx & 1)) sg -= 1;
        if (sg * dir > 0 && o.delta[e] < 0 && -o.delta[e] / fabs(sg) < t) t = -o.delta[e] / fabs(sg);
      }
      if (!(t < 1e3)) continue; /* nothing would stop it: left to Newton, reported if it fails */
      for (int a = 0; a < nn; a++)
        if (mk >> a & 1) v[FC_NJ + a] += dir * (t * (1 + 1e-9) + 1e-12);
      slid = 1;
    }
    if (slid) continue;

    // the Hessian on the directions the working set leaves free (a variable held by an active
    // bound is out), made positive definite by a diagonal shift where it is not: the Cholesky
    // factorisation is the test. Curvature along a held direction does not matter there.
    double tau = 1e-13 * (dmax > 1 ? dmax : 1);
    double grb[FC_MAXV],
        Hfb[FC_MAXV * FC_MAXV]; /* g and H on the free variables: g and H themselves when none is fixed */
    const double *gr = g, *Hf = H;
    if (nf < nv) {
      for (int a = 0; a < nf; a++)
        for (int b = 0; b < nf; b++) Hfb[a * nf + b] = H[fr[a] * nv + fr[b]];
      for (int a = 0; a < nf; a++) grb[a] = g[fr[a]];
      gr = grb;
      Hf = Hfb;
    }
    int act_in[MAXC];
    memcpy(act_in, act, sizeof act_in);
    int w[MAXC], nw, shifts = 0;
    int hr_act; /* Hr is the positive definite factor on the working set act (at this tau) */
  shifted:
    memcpy(act, act_in, sizeof act_in);
    for (int tries = 0; !pd_on_working_set(&c, act, pos, nf, Hf, tau, dmax, Hr, &hx); tries++) {
      if (tries > 60) {
        info->status = FC_LINE_SEARCH;
        goto done;
      }
      tau = tau < 1e-6 * dmax ? 1e-6 * (dmax > 1 ? dmax : 1) : tau * 4;
    }
    hr_act = 1;

    // step on the working set: the KKT system [Hs A^T; A 0] [d; mu] = [-g; r] solved by LU, so
    // that the step keeps every working constraint to rounding; a constraint whose multiplier is
    // negative is released and the system solved again
    for (int pass = 0;; pass++) {
      nw = 0;
      for (int k = 0; k < c.n; k++)
        if (act[k]) w[nw++] = k;
      const int nk = nf + nw;
      if (nw == 0 && pass == 0) {
        /* no working constraint: the system is the shifted Hessian, whose Cholesky factor the
           test above has just made (on every free variable, none being held) */
        for (int a = 0; a < nf; a++) d[a] = -gr[a];
        fc_chol_solve(Hr, nf, d);
        break;
      }
      /* the reduced system, with the test's factor on the first pass (made on this working set)
         and a new one after a release (if it is positive definite; else the KKT system below) */
      if (pass > 0) hr_act = pd_on_working_set(&c, act, pos, nf, Hf, tau, dmax, Hr, &hx);
      if (hr_act && ws_step(&c, w, nw, pos, nf, Hf, tau, dmax, gr, v, Hr, &hx, d, mu) == 0) {
        int worst = -1;
        double wmu = -1e-12 * (dmax > 1 ? dmax : 1);
        for (int p = 0; p < nw; p++)
          if (mu[p] < wmu) {
            wmu = mu[p];
            worst = p;
          }
        if (worst < 0) break;
        act[w[worst]] = 0;
        hr_act = 0;
        continue;
      }
      double KK[(FC_MAXV + MAXC) * (FC_MAXV + MAXC)], rhs[FC_MAXV + MAXC], sol[FC_MAXV + MAXC];
      int perm_data[FC_MAXV + MAXC];
      memset(KK, 0, sizeof(double) * (size_t)(nk * nk));
      for (int a = 0; a < nf; a++) {
        for (int b = 0; b < nf; b++) KK[a * nk + b] = Hf[a * nf + b];
        KK[a * nk + a] += tau;
        rhs[a] = -gr[a];
      }
      for (int p = 0; p < nw; p++) {
        int k = w[p];
        for (int e = 0; e < 2; e++) {
          if (c.i[k][e] < 0) continue;
          int col = pos[c.i[k][e]];
          KK[(nf + p) * nk + col] = c.a[k][e];
          KK[col * nk + nf + p] = c.a[k][e];
        }
        rhs[nf + p] = c.b[k] - row_dot(&c, k, v);
      }
      if (fc_lu(KK, nk, perm_data)) {
        /* dependent working constraints: drop the newest and try again */
        if (nw == 0) {
          info->status = FC_LINE_SEARCH;
          goto done;
        }
        act[w[nw - 1]] = 0;
        hr_act = 0;
        continue;
      }
      fc_lu_solve(KK, nk, perm_data, rhs, sol);
      for (int a = 0; a < nf; a++) d[a] = sol[a];
      for (int p = 0; p < nw; p++) mu[p] = sol[nf + p];
      int worst = -1;
      double wmu = -1e-12 * (dmax > 1 ? dmax : 1);
      for (int p = 0; p < nw; p++)
        if (mu[p] < wmu) {
          wmu = mu[p];
          worst = p;
        }
      if (worst < 0) break;
      act[w[worst]] = 0;
      hr_act = 0;
    }

    // equilibrium residual of every free equation: g + A^T mu
    double rj, rn;
    kkt_residual(&c, w, nw, mu, pos, fr, nf, g, &rj, &rn);
    info->residual_joint = rj;
    info->residual_node = rn;
#ifdef FC_SOLVE_DEBUG
    fprintf(stderr, "it %d U %.17g rj %.3e rn %.3e tol %.2e %.2e nw %d tau %.3e\n", it, U, rj, rn, tol_j, tol_n, nw,
            tau);
#endif
    if (rj <= tol_j && rn <= tol_n) {
      info->status = FC_CONVERGED;
      break;
    }

    /* the step must see positive curvature: the shift made the Hessian positive definite on the
       variables the bounds active at the start leave free, but a bound released above, or the
       two-variable ab-ad row, can leave a direction of negative curvature (an uphill step, then
       a zero-length one at the bound it runs into, for ever). A larger shift, and the step turns
       towards steepest descent. */
    {
      double dHd = 0, dd = 0;
      int released = memcmp(act, act_in, sizeof(int) * (size_t)c.n) != 0;
      if (!released) {
        /* (H + tau) d + A^T mu = -g with A d = r (the working rows' gaps): the curvature is
           -g . d - mu . r, no product with H needed */
        for (int a = 0; a < nf; a++) {
          dd += d[a] * d[a];
          dHd -= gr[a] * d[a];
        }
        for (int p = 0; p < nw; p++) dHd -= mu[p] * (c.b[w[p]] - row_dot(&c, w[p], v));
      } else
        for (int a = 0; a < nf; a++) {
          dd += d[a] * d[a];
          double hd = tau * d[a];
          for (int b = 0; b < nf; b++) hd += Hf[a * nf + b] * d[b];
          dHd += d[a] * hd;
        }
      /* (the factor the step was made with, where it is the final working set's, is that test's) */
      if ((released && !hr_act && !pd_on_working_set(&c, act, pos, nf, Hf, tau, dmax, Hr, &hx)) ||
          (dd > 0 && !(dHd > 0))) {
        if (++shifts > 40) {
          info->status = FC_LINE_SEARCH;
          break;
        }
        tau = tau < 1e-6 * dmax ? 1e-6 * (dmax > 1 ? dmax : 1) : tau * 4;
        goto shifted;
      }
    }

    // the largest step that keeps every inactive constraint
    double full[FC_MAXV] = {0};
    for (int a = 0; a < nf; a++) full[fr[a]] = d[a];
    /* a step larger than the model's scale (0.5 rad, 20 mm) is cut back: a safeguard where the
       Hessian is nearly singular (a node whose elements are all slack). Not for the joints where
       the energy is convex (constant moment arms, no contact): their springs keep the Hessian
       regular along them, the range of motion bounds the step, and a single minimum leaves no
       other equilibrium to jump to; the step runs to the first limit it meets in one iteration
       instead of in 0.5 rad pieces */
    double big = 0;
    for (int i = convex ? FC_NJ : 0; i < nv; i++) {
      double r = fabs(full[i]) / (i < FC_NJ ? 0.5 : 20.0);
      if (r > big) big = r;
    }
    if (big > 1) {
      for (int i = 0; i < nv; i++) full[i] /= big;
      for (int a = 0; a < nf; a++) d[a] /= big;
    }
    double amax = 1;
    int block = -1;
    for (int k = 0; k < c.n; k++) {
      if (act[k]) continue;
      double ad = row_dot(&c, k, full);
      if (ad > 0) {
        double t = (c.b[k] - row_dot(&c, k, v)) / ad;
        if (t < 0) t = 0;
        if (t < amax) {
          amax = t;
          block = k;
        }
      }
    }
    double gd = 0;
    for (int a = 0; a < nf; a++) gd += gr[a] * d[a];
    /* the step length. Far from the solution: backtracking (Armijo) on the true energy, which
       the kinks at slack make piecewise. Near it (every residual within 1e6 tolerances) the
       energy's change falls below its own rounding (a 3000 N mm energy has bits of 1e-13, a
       Newton step there changes it by less) and the piecewise Hessian can send Newton back and
       forth across a kink: there the step must shrink the equations' residual instead (the
       gradient on the working set, in units of the tolerances), the merit of Newton's method
       for equations, which rounding does not hide and a cycle cannot keep. */
    double alpha = amax;
    int ok = 0;
    int near = rj <= 1e6 * tol_j && rn <= 1e6 * tol_n;
    int have_gt = 0; /* gt is the gradient at the accepted vt */
    int first = 0;   /* the accepted vt is the first trial, whose g and H are in gt and Ht */
    double Ut = 0;
    if (near) {
      double m0 = pg_merit(&c, act, -1, pos, fr, nf, g, tol_j, tol_n);
      for (int ls = 0; ls < 30; ls++) {
        for (int i = 0; i < nv; i++) vt[i] = v[i] + alpha * full[i];
        project(m, fixed, vt);
        /* the first trial, usually the one taken: its Hessian too, for the next iteration */
        Ut = convex ? fc_netlin_grad_taut(nlp, vt, gt, &taut_t)
                    : fc_netlin_energy(nlp, vt, gt, ls == 0 ? Ht : NULL, NULL);
        double mt = pg_merit(&c, act, alpha == amax ? block : -1, pos, fr, nf, gt, tol_j, tol_n);
        if (mt <= (1 - 1e-4 * alpha) * m0) {
          ok = have_gt = 1;
          first = ls == 0;
          break;
        }
        alpha *= 0.5;
      }
      if (!ok) alpha = amax;
    }
    for (int ls = 0; ls < 40 && !ok; ls++) {
      for (int i = 0; i < nv; i++) vt[i] = v[i] + alpha * full[i];
      /* the whole Newton step: its gradient too, for the test below */
      const int whole = ls == 0 && alpha == 1;
      if (whole) project(m, fixed, vt);
      Ut = convex ? fc_netlin_grad_taut(nlp, vt, ls == 0 ? gt : NULL, &taut_t)
                  : fc_netlin_energy(nlp, vt, ls == 0 ? gt : NULL, ls == 0 ? Ht : NULL, NULL);
      if (Ut <= U + 1e-4 * alpha * gd) {
        ok = 1;
        have_gt = whole;
        first = ls == 0;
        break;
      }
      alpha *= 0.5;
    }
    if (!ok) {
      info->status = FC_LINE_SEARCH;
      break;
    }
#ifdef FC_SOLVE_DEBUG
    fprintf(stderr, "   amax %.3e block %d alpha %.3e gd %.3e near %d\n", amax, block, alpha, gd, near);
#endif
    memcpy(v, vt, sizeof(double) * (size_t)nv);
    if (block >= 0 && alpha == amax) act[block] = 1;
    project(m, fixed, v);
    /* converged at the new point already? Its gradient with this step's multipliers (all >= 0,
       on rows the step keeps; a limit the step stopped at enters with 0) is a KKT certificate:
       within the tolerances it is the solution, and the next iteration's Hessian, factorisation
       and step (which would find a step of rounding size) are not needed */
    if (have_gt) {
      double rj2, rn2;
      kkt_residual(&c, w, nw, mu, pos, fr, nf, gt, &rj2, &rn2);
      if (rj2 <= tol_j && rn2 <= tol_n) {
        info->residual_joint = rj2;
        info->residual_node = rn2;
        info->status = FC_CONVERGED;
        it++;
        break;
      }
    }
    /* the next iteration's energy, gradient and Hessian are the first trial's, if that was taken
       and the projection left it as it was */
    if (first && !memcmp(v, vt, sizeof(double) * (size_t)nv)) {
      double *t = g;
      g = gt;
      gt = t;
      if (convex) taut = taut_t; /* its Hessian made at the next iteration's start, if the set moved */
      else {
        t = H;
        H = Ht;
        Ht = t;
      }
      U = Ut;
      have_next = 1;
    }
  }
done:
  info->iterations += it;
  limits_info(m, fixed, v, info);
  return info->status;
}

int fc_solve_at(const fc_model *m, const fc_load *ld, const fc_drive *dr, const int *fixed, double *v, fc_info *info) {
  fc_netlin nl; /* the network in the form its energy is evaluated from, once for the solve */
  fc_netlin_build(m, ld, dr, &nl);
  return solve_at(&nl, fixed, v, info);
}

int fc_solve_state_sens(const fc_model *m, const fc_load *ld, const fc_drive *dr, const int *fixed, const double *v,
                        int np, const double *G, double *D) {
  fc_netlin nl;
  fc_netlin_build(m, ld, dr, &nl);
  return fc_solve_state_sens_nl(&nl, fixed, v, np, G, D);
}

int fc_solve_state_sens_nl(const fc_netlin *nl, const int *fixed, const double *v, int np, const double *G, double *D) {
  const fc_model *m = nl->m;
  const int nv = fc_nvars(m);
  int fr[FC_MAXV], nf = 0, pos[FC_MAXV];
  double H[FC_MAXV * FC_MAXV];
  fc_netlin_energy(nl, v, NULL, H, NULL);
  /* a node every element of which is slack has no equation: it is held (its elements carry no
     tension whichever way it moves) */
  int hold[FC_MAXV] = {0};
  for (int i = 0; i < nv; i++) {
    hold[i] = fixed ? fixed[i] : 0;
    if (i < FC_NJ || hold[i]) continue;
    int any = 0;
    for (int b = 0; b < nv; b++)
      if (H[i * nv + b] != 0) any = 1;
    hold[i] = !any;
  }
  /* a joint on a bound stays on it (D = 0 exactly); the two-variable ab-ad limit, when active,
     is a row of the KKT system */
  cons c;
  build_cons(m, hold, v, &c);
  for (int k = 0; k < c.n; k++)
    if (c.i[k][1] < 0 && c.b[k] - row_dot(&c, k, v) <= 1e-9) hold[c.i[k][0]] = 1;
  build_cons(m, hold, v, &c);
  nf = 0;
  for (int i = 0; i < nv; i++) {
    pos[i] = -1;
    if (!hold[i]) {
      pos[i] = nf;
      fr[nf++] = i;
    }
  }
  int w[MAXC], nw = 0;
  for (int k = 0; k < c.n; k++)
    if (c.b[k] - row_dot(&c, k, v) <= 1e-9) w[nw++] = k;
  const int nk = nf + nw;
  double KK[(FC_MAXV + MAXC) * (FC_MAXV + MAXC)];
  memset(KK, 0, sizeof(double) * (size_t)(nk * nk));
  for (int a = 0; a < nf; a++)
    for (int b = 0; b < nf; b++) KK[a * nk + b] = H[fr[a] * nv + fr[b]];
  for (int p = 0; p < nw; p++)
    for (int e = 0; e < 2; e++) {
      int k = w[p];
      if (c.i[k][e] < 0) continue;
      int col = pos[c.i[k][e]];
      KK[(nf + p) * nk + col] = c.a[k][e];
      KK[col * nk + nf + p] = c.a[k][e];
    }
  int perm[FC_MAXV + MAXC];
  if (fc_lu(KK, nk, perm)) return -1;
  /* a (nearly) zero pivot: the equilibrium does not determine the state (the solver's tiny shift
     is not used here, so the answer is the system's, not the regularisation's) */
  double dmax = 0;
  for (int a = 0; a < nk; a++)
    if (fabs(KK[a * nk + a]) > dmax) dmax = fabs(KK[a * nk + a]);
  for (int a = 0; a < nk; a++)
    if (fabs(KK[a * nk + a]) <= 1e-14 * dmax) return -1;
  for (int k = 0; k < np; k++) {
    double rhs[FC_MAXV + MAXC] = {0}, sol[FC_MAXV + MAXC];
    for (int a = 0; a < nf; a++) rhs[a] = -G[k * nv + fr[a]];
    fc_lu_solve(KK, nk, perm, rhs, sol);
    for (int i = 0; i < nv; i++) D[k * nv + i] = pos[i] >= 0 ? sol[pos[i]] : 0;
  }
  return 0;
}

static void finish_forces(const fc_load *ld, fc_state *st) {
  for (int c = 0; c < 3; c++) {
    st->f_base[c] = -st->net.f_env[c];
    st->m_base[c] = -st->net.m_env[c];
  }
  if (ld->contact == FC_CONTACT_NONE) {
    memset(st->f_base, 0, sizeof st->f_base);
    memset(st->m_base, 0, sizeof st->m_base);
  }
  for (int c = 0; c < 3; c++) {
    st->ft_base[c] = st->f_base[c] - st->f0_base[c];
    st->mt_base[c] = st->m_base[c] - st->m0_base[c];
  }
  fc_kin_to_distal(&st->net.kin, st->f_base, st->f_dist);
  fc_kin_to_distal(&st->net.kin, st->m_base, st->m_dist);
  fc_kin_to_distal(&st->net.kin, st->ft_base, st->ft_dist);
  fc_kin_to_distal(&st->net.kin, st->mt_base, st->mt_dist);
}

/* fc_solve_state_finish with the network's evaluated form at the final drive */
static void state_finish(const fc_netlin *nl, const int *fixed, const double *v0, fc_state *st) {
  const fc_model *m = nl->m;
  const fc_load *ld = nl->ld;
  double g[FC_MAXV];
  if (v0) memcpy(st->v0, v0, sizeof st->v0);
  if (v0 && !ld->contact)
    for (int c = 0; c < 3; c++) st->f0_base[c] = st->m0_base[c] = 0; /* no contact, no tare */
  else if (v0) {
    fc_drive d0;
    fc_drive_at(m, ld->in, 0, &d0);
    fc_netout o0;
    fc_net_energy(m, ld, &d0, v0, NULL, NULL, &o0);
    for (int c = 0; c < 3; c++) {
      st->f0_base[c] = ld->contact ? -o0.f_env[c] : 0;
      st->m0_base[c] = ld->contact ? -o0.m_env[c] : 0;
    }
  }
  fc_netlin_energy(nl, st->v, g, NULL, &st->net);
  /* the flexion-dependent ab-ad limit pushes the MCP too: where ab rests on it (on_limit 2), and at
     its corner (ab on its box limit at the angle the narrowing starts, the row held there) */
  const int coupled = on_ab_row(m, fixed, st->v);
  for (int j = 0; j < FC_NJ; j++)
    st->reaction[j] = ((fixed && fixed[j]) || st->info.on_limit[j] || (j == FC_MCP && coupled)) ? g[j] : 0;
  finish_forces(ld, st);
}

void fc_solve_state_finish(const fc_model *m, const fc_load *ld, const fc_drive *dr, const int *fixed, const double *v0,
                           fc_state *st) {
  fc_netlin nl;
  fc_netlin_build(m, ld, dr, &nl);
  state_finish(&nl, fixed, v0, st);
}

int fc_solve_path(const fc_model *m, const fc_load *ld, const fc_drive *da, const fc_drive *db, const int *fixed,
                  double *v, fc_info *inf) {
  const int nv = fc_nvars(m);
  double lam = 0, h = 1;
  int code = FC_CONVERGED, tries = 0;
  while (lam < 1) {
    double lt = lam + h > 1 ? 1 : lam + h;
    fc_drive dt;
    fc_drive_lerp(da, db, lt, &dt);
    double vt[FC_MAXV];
    memcpy(vt, v, sizeof(double) * (size_t)nv);
    int its0 = inf->iterations;
    int s = fc_solve_at(m, ld, &dt, fixed, vt, inf);
    double dq = 0;
    for (int j = 0; j < FC_NJ; j++)
      if (fabs(vt[j] - v[j]) > dq) dq = fabs(vt[j] - v[j]);
    /* a step that still moves the posture by more than the limit at 1e-3 of the load is a jump
       between branches (snap-through): taken, and reported */
    const double h_snap = 1e-3;
    if (s == FC_CONVERGED && (dq <= m->cont_dq_max || h <= h_snap)) {
      if (dq > m->cont_dq_max) {
        inf->snap = 1;
        inf->snap_lambda = lt;
      }
      memcpy(v, vt, sizeof(double) * (size_t)nv);
      lam = lt;
      inf->steps++;
      if (inf->iterations - its0 <= 6 && dq < 0.5 * m->cont_dq_max) h *= 2;
    } else {
      if (h <= m->cont_h_min || ++tries > 4000) {
        code = s != FC_CONVERGED ? s : FC_CONT_FAILED;
        break;
      }
      h *= s == FC_CONVERGED ? 0.5 : 0.25;
      if (s == FC_CONVERGED && h < h_snap) h = h_snap;
      if (h < m->cont_h_min) h = m->cont_h_min;
    }
  }
  inf->status = code;
  return code;
}

int fc_solve(const fc_model *m, const fc_load *ld, int locked, fc_state *st) {
  const int nv = fc_nvars(m);
  int fixed[FC_MAXV] = {0};
  if (locked)
    for (int j = 0; j < FC_NJ; j++) fixed[j] = 1;
  memset(&st->info, 0, sizeof st->info);
  double v[FC_MAXV] = {0}, v0[FC_MAXV];
  memcpy(v, ld->q_ref, sizeof ld->q_ref);
  fc_drive d0, d1; /* the drive unloaded (made where it is used) and loaded */
  fc_drive_at(m, ld->in, 1, &d1);
  fc_info inf = {0};
  int st_code;
  fc_netlin nl1; /* at the target drive: the last solve's and the state's */
  fc_netlin_build(m, ld, &d1, &nl1);

  // the unloaded state is the start; with contact it is also the tare
  int ramp = !locked && (!m->convex || ld->contact != FC_CONTACT_NONE);
  if (ld->contact != FC_CONTACT_NONE || ramp) {
    fc_drive_at(m, ld->in, 0, &d0);
    st_code = fc_solve_at(m, ld, &d0, fixed, v, &inf);
    if (st_code != FC_CONVERGED) goto out;
  } else {
    project(m, fixed, v);
  }
  memcpy(v0, v, sizeof v0);

  if (!ramp) {
    // convex energy (constant moment arms, no contact) or a locked posture: one minimum
    st_code = solve_at(&nl1, fixed, v, &inf);
    inf.steps = 1;
  } else {
    st_code = fc_solve_path(m, ld, &d0, &d1, fixed, v, &inf);
    if (st_code == FC_CONVERGED) st_code = inf.status;
  }
out:
  inf.status = st_code;
  memcpy(st->v, v, sizeof(double) * (size_t)nv);
  st->info = inf;
  state_finish(&nl1, fixed, v0, st);
  return st_code;
}

int fc_solve_warm(const fc_model *m, const fc_load *ld, fc_state *st) {
  fc_drive d1;
  fc_drive_at(m, ld->in, 1, &d1);
  fc_info inf = {0};
  fc_netlin nl;
  fc_netlin_build(m, ld, &d1, &nl);
  int s = solve_at(&nl, NULL, st->v, &inf);
  inf.steps = 1;
  st->info = inf;
  state_finish(&nl, NULL, NULL, st);
  return s;
}
