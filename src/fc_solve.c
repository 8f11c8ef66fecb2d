/* fc_solve.c: Newton with an active set on the range-of-motion constraints (box plus the
 * flexion-dependent ab-ad limit, MODEL.md 4.3/5), a modified-Cholesky Hessian where the energy is
 * not convex, Armijo backtracking for the kinks at slack, and adaptive load continuation. */
#include "fc_solve.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>

const char *fc_status_str(int s) {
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
  int joint[MAXC], side[MAXC]; /* for reporting: side -1 lower, +1 upper, 2 coupled */
} cons;

static void add_row(cons *c, const int *fixed, const double *v, int i0, double a0, int i1, double a1, double b, int joint, int side) {
  /* fixed variables move to the right-hand side */
  if (i0 >= 0 && fixed && fixed[i0]) { b -= a0 * v[i0]; i0 = -1; }
  if (i1 >= 0 && fixed && fixed[i1]) { b -= a1 * v[i1]; i1 = -1; }
  if (i0 < 0 && i1 < 0) return;
  if (i0 < 0) { i0 = i1; a0 = a1; i1 = -1; a1 = 0; }
  int k = c->n++;
  c->i[k][0] = i0; c->a[k][0] = a0; c->i[k][1] = i1; c->a[k][1] = a1; c->b[k] = b;
  c->joint[k] = joint; c->side[k] = side;
}

static void build_cons(const fc_model *m, const int *fixed, const double *v, cons *c) {
  c->n = 0;
  for (int j = 0; j < FC_NJ; j++) {
    add_row(c, fixed, v, j, -1, -1, 0, -m->qmin[j], j, -1);
    add_row(c, fixed, v, j, 1, -1, 0, m->qmax[j], j, 1);
  }
  if (m->ab_coupling) {
    /* |q_ab| <= full + s (q_mcp - full_mcp) with s < 0 beyond full_mcp: the two rows
       +-q_ab - s q_mcp <= full - s full_mcp (looser than the box below full_mcp) */
    double full = m->qmax[FC_AB] < -m->qmin[FC_AB] ? m->qmax[FC_AB] : -m->qmin[FC_AB];
    double s = (m->ab_end_lim - full) / (m->ab_end_mcp - m->ab_full_mcp);
    add_row(c, fixed, v, FC_AB, 1, FC_MCP, -s, full - s * m->ab_full_mcp, FC_AB, 2);
    add_row(c, fixed, v, FC_AB, -1, FC_MCP, -s, full - s * m->ab_full_mcp, FC_AB, 2);
  }
}

static double row_dot(const cons *c, int k, const double *x) {
  double s = c->a[k][0] * x[c->i[k][0]];
  if (c->i[k][1] >= 0) s += c->a[k][1] * x[c->i[k][1]];
  return s;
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
  }
}

int fc_solve_at(const fc_model *m, const fc_load *ld, const fc_drive *dr, const int *fixed, double *v, fc_info *info) {
  const int nv = fc_nvars(m);
  int fr[FC_MAXV], nf = 0, pos[FC_MAXV];
  for (int i = 0; i < nv; i++) { pos[i] = -1; if (!fixed || !fixed[i]) { pos[i] = nf; fr[nf++] = i; } }
  cons c;
  project(m, fixed, v);
  build_cons(m, fixed, v, &c);
  int act[MAXC];
  for (int k = 0; k < c.n; k++) act[k] = c.b[k] - row_dot(&c, k, v) <= 1e-12;

  double g[FC_MAXV], H[FC_MAXV * FC_MAXV];
  double Hr[FC_MAXV * FC_MAXV], y[FC_MAXV], Z[MAXC][FC_MAXV], d[FC_MAXV], mu[MAXC];
  double vt[FC_MAXV];
  info->status = FC_NOT_CONVERGED;
  int it;
  for (it = 0; it < m->max_iter; it++) {
    double U = fc_net_energy(m, ld, dr, v, g, H, NULL);

    // reduced Hessian, made positive definite by a diagonal shift where it is not
    double dmax = 0;
    for (int a = 0; a < nf; a++) if (fabs(H[fr[a] * nv + fr[a]]) > dmax) dmax = fabs(H[fr[a] * nv + fr[a]]);
    double tau = 1e-13 * (dmax > 1 ? dmax : 1);
    gsl_matrix_view Hv = gsl_matrix_view_array(Hr, (size_t)nf, (size_t)nf);
    for (int tries = 0;; tries++) {
      for (int a = 0; a < nf; a++)
        for (int b = 0; b < nf; b++) Hr[a * nf + b] = H[fr[a] * nv + fr[b]] + (a == b ? tau : 0);
      if (nf == 0 || gsl_linalg_cholesky_decomp1(&Hv.matrix) == GSL_SUCCESS) break;
      if (tries > 60) { info->status = FC_LINE_SEARCH; goto done; }
      tau = tau < 1e-6 * dmax ? 1e-6 * (dmax > 1 ? dmax : 1) : tau * 4;
    }
    double gr[FC_MAXV];
    for (int a = 0; a < nf; a++) gr[a] = g[fr[a]];
    gsl_vector_view yv = gsl_vector_view_array(y, (size_t)nf);
    gsl_vector_const_view gv = gsl_vector_const_view_array(gr, (size_t)nf);
    if (nf) gsl_linalg_cholesky_solve(&Hv.matrix, &gv.vector, &yv.vector);

    // step on the working set; a constraint whose multiplier is negative is released
    int w[MAXC], nw;
    for (;;) {
      nw = 0;
      for (int k = 0; k < c.n; k++) if (act[k]) w[nw++] = k;
      double S[MAXC * MAXC], rhs[MAXC];
      for (int p = 0; p < nw; p++) {
        double arow[FC_MAXV] = {0};
        int k = w[p];
        arow[pos[c.i[k][0]]] = c.a[k][0];
        if (c.i[k][1] >= 0) arow[pos[c.i[k][1]]] = c.a[k][1];
        gsl_vector_view av = gsl_vector_view_array(arow, (size_t)nf);
        gsl_vector_view zv = gsl_vector_view_array(Z[p], (size_t)nf);
        gsl_linalg_cholesky_solve(&Hv.matrix, &av.vector, &zv.vector);
      }
      for (int p = 0; p < nw; p++) {
        int k = w[p];
        double ay = c.a[k][0] * y[pos[c.i[k][0]]] + (c.i[k][1] >= 0 ? c.a[k][1] * y[pos[c.i[k][1]]] : 0);
        rhs[p] = -ay - (c.b[k] - row_dot(&c, k, v));
        for (int q2 = 0; q2 < nw; q2++) {
          double s = c.a[k][0] * Z[q2][pos[c.i[k][0]]] + (c.i[k][1] >= 0 ? c.a[k][1] * Z[q2][pos[c.i[k][1]]] : 0);
          S[p * nw + q2] = s;
        }
        S[p * nw + p] += 1e-14;
      }
      if (nw) {
        gsl_matrix_view Sv = gsl_matrix_view_array(S, (size_t)nw, (size_t)nw);
        gsl_vector_view rv = gsl_vector_view_array(rhs, (size_t)nw);
        gsl_vector_view mv = gsl_vector_view_array(mu, (size_t)nw);
        gsl_permutation *unused = NULL;
        (void)unused;
        if (gsl_linalg_cholesky_decomp1(&Sv.matrix) != GSL_SUCCESS) { info->status = FC_LINE_SEARCH; goto done; }
        gsl_linalg_cholesky_solve(&Sv.matrix, &rv.vector, &mv.vector);
      }
      int worst = -1;
      double wmu = -1e-12 * (dmax > 1 ? dmax : 1);
      for (int p = 0; p < nw; p++) if (mu[p] < wmu) { wmu = mu[p]; worst = p; }
      if (worst < 0) break;
      act[w[worst]] = 0;
    }
    for (int a = 0; a < nf; a++) {
      double s = -y[a];
      for (int p = 0; p < nw; p++) s -= Z[p][a] * mu[p];
      d[a] = s;
    }

    // equilibrium residual of every free equation: g + A^T mu
    double res[FC_MAXV];
    for (int a = 0; a < nf; a++) res[a] = gr[a];
    for (int p = 0; p < nw; p++) {
      int k = w[p];
      res[pos[c.i[k][0]]] += c.a[k][0] * mu[p];
      if (c.i[k][1] >= 0) res[pos[c.i[k][1]]] += c.a[k][1] * mu[p];
    }
    double rj = 0, rn = 0;
    for (int a = 0; a < nf; a++) {
      double r = fabs(res[a]);
      if (fr[a] < FC_NJ) { if (r > rj) rj = r; } else if (r > rn) rn = r;
    }
    info->residual_joint = rj;
    info->residual_node = rn;
    if (rj <= m->tol_joint && rn <= m->tol_node) { info->status = FC_CONVERGED; break; }

    // the largest step that keeps every inactive constraint
    double full[FC_MAXV] = {0};
    for (int a = 0; a < nf; a++) full[fr[a]] = d[a];
    /* a step larger than the model's scale (0.5 rad, 20 mm) is cut back: a safeguard where the
       Hessian is nearly singular (a node whose elements are all slack) */
    double big = 0;
    for (int i = 0; i < nv; i++) { double r = fabs(full[i]) / (i < FC_NJ ? 0.5 : 20.0); if (r > big) big = r; }
    if (big > 1) { for (int i = 0; i < nv; i++) full[i] /= big; for (int a = 0; a < nf; a++) d[a] /= big; }
    double amax = 1;
    int block = -1;
    for (int k = 0; k < c.n; k++) {
      if (act[k]) continue;
      double ad = row_dot(&c, k, full);
      if (ad > 0) {
        double t = (c.b[k] - row_dot(&c, k, v)) / ad;
        if (t < 0) t = 0;
        if (t < amax) { amax = t; block = k; }
      }
    }
    double gd = 0;
    for (int a = 0; a < nf; a++) gd += gr[a] * d[a];
    // backtracking (Armijo) on the true energy: the kinks at slack make the model piecewise
    double alpha = amax;
    int ok = 0;
    /* a predicted decrease below the rounding of U: the Newton step is taken as it is */
    int tiny = -gd <= 1e-13 * (1 + fabs(U));
    if (tiny) { for (int i = 0; i < nv; i++) vt[i] = v[i] + alpha * full[i]; ok = 1; }
    for (int ls = 0; ls < 40 && !ok; ls++) {
      for (int i = 0; i < nv; i++) vt[i] = v[i] + alpha * full[i];
      double Ut = fc_net_energy(m, ld, dr, vt, NULL, NULL, NULL);
      if (Ut <= U + 1e-4 * alpha * gd) { ok = 1; break; }
      alpha *= 0.5;
    }
    if (!ok) {
      /* near the solution the decrease is below rounding: take the step when it is that small */
      if (-gd <= 1e-11 * (1 + fabs(U))) {
        alpha = amax;
        for (int i = 0; i < nv; i++) vt[i] = v[i] + alpha * full[i];
      } else { info->status = FC_LINE_SEARCH; break; }
    }
    if (getenv("FC_DEBUG")) fprintf(stderr, "it %d U %.12g rj %.3g rn %.3g tau %.3g alpha %.3g amax %.3g nw %d gd %.3g\n", it, U, rj, rn, tau, alpha, amax, nw, gd);
    memcpy(v, vt, sizeof(double) * (size_t)nv);
    if (block >= 0 && alpha == amax) act[block] = 1;
    project(m, fixed, v);
  }
done:
  info->iterations += it + (info->status == FC_CONVERGED ? 0 : 0);
  for (int j = 0; j < FC_NJ; j++) {
    info->on_limit[j] = 0;
    if (fixed && fixed[j]) continue;
    if (v[j] <= m->qmin[j] + 1e-9) info->on_limit[j] = -1;
    else if (v[j] >= m->qmax[j] - 1e-9) info->on_limit[j] = 1;
  }
  if (m->ab_coupling && !(fixed && fixed[FC_AB]) && v[FC_MCP] > m->ab_full_mcp &&
      fabs(v[FC_AB]) >= fc_ab_limit(m, v[FC_MCP]) - 1e-9 && !info->on_limit[FC_AB])
    info->on_limit[FC_AB] = 2;
  return info->status;
}

static void finish_forces(const fc_model *m, const fc_load *ld, fc_state *st) {
  (void)m;
  for (int c = 0; c < 3; c++) { st->f_base[c] = -st->net.f_env[c]; st->m_base[c] = -st->net.m_env[c]; }
  if (ld->contact == FC_CONTACT_NONE) {
    memset(st->f_base, 0, sizeof st->f_base); memset(st->m_base, 0, sizeof st->m_base);
  }
  for (int c = 0; c < 3; c++) { st->ft_base[c] = st->f_base[c] - st->f0_base[c]; st->mt_base[c] = st->m_base[c] - st->m0_base[c]; }
  fc_kin_to_distal(&st->net.kin, st->f_base, st->f_dist);
  fc_kin_to_distal(&st->net.kin, st->m_base, st->m_dist);
  fc_kin_to_distal(&st->net.kin, st->ft_base, st->ft_dist);
  fc_kin_to_distal(&st->net.kin, st->mt_base, st->mt_dist);
}

void fc_state_finish(const fc_model *m, const fc_load *ld, const fc_drive *dr, const int *fixed, const double *v0, fc_state *st) {
  const int nv = fc_nvars(m);
  double g[FC_MAXV];
  if (v0) {
    fc_drive d0;
    fc_drive_at(m, ld->in, 0, &d0);
    fc_netout o0;
    fc_net_energy(m, ld, &d0, v0, NULL, NULL, &o0);
    for (int c = 0; c < 3; c++) {
      st->f0_base[c] = ld->contact ? -o0.f_env[c] : 0;
      st->m0_base[c] = ld->contact ? -o0.m_env[c] : 0;
    }
  }
  fc_net_energy(m, ld, dr, st->v, g, NULL, &st->net);
  (void)nv;
  for (int j = 0; j < FC_NJ; j++)
    st->reaction[j] = ((fixed && fixed[j]) || st->info.on_limit[j]) ? g[j] : 0;
  finish_forces(m, ld, st);
}

int fc_solve_path(const fc_model *m, const fc_load *ld, const fc_drive *da, const fc_drive *db, const int *fixed,
                  double *v, fc_info *inf) {
  const int nv = fc_nvars(m);
  double lam = 0, h = 1;
  int code = FC_CONVERGED;
  while (lam < 1) {
    double lt = lam + h > 1 ? 1 : lam + h;
    fc_drive dt;
    fc_drive_lerp(da, db, lt, &dt);
    double vt[FC_MAXV];
    memcpy(vt, v, sizeof(double) * (size_t)nv);
    int its0 = inf->iterations;
    int s = fc_solve_at(m, ld, &dt, fixed, vt, inf);
    double dq = 0;
    for (int j = 0; j < FC_NJ; j++) if (fabs(vt[j] - v[j]) > dq) dq = fabs(vt[j] - v[j]);
    if (s == FC_CONVERGED && (dq <= m->cont_dq_max || h <= m->cont_h_min)) {
      if (dq > m->cont_dq_max) { inf->snap = 1; inf->snap_lambda = lt; }
      memcpy(v, vt, sizeof(double) * (size_t)nv);
      lam = lt;
      inf->steps++;
      if (inf->iterations - its0 <= 6 && dq < 0.5 * m->cont_dq_max) h *= 2;
    } else {
      if (h <= m->cont_h_min) { code = s != FC_CONVERGED ? s : FC_CONT_FAILED; break; }
      h *= 0.25;
      if (h < m->cont_h_min) h = m->cont_h_min;
    }
  }
  inf->status = code;
  return code;
}

int fc_solve(const fc_model *m, const fc_load *ld, int locked, fc_state *st) {
  const int nv = fc_nvars(m);
  int fixed[FC_MAXV] = {0};
  if (locked) for (int j = 0; j < FC_NJ; j++) fixed[j] = 1;
  memset(&st->info, 0, sizeof st->info);
  double v[FC_MAXV] = {0}, v0[FC_MAXV];
  memcpy(v, ld->q_ref, sizeof ld->q_ref);
  fc_drive d0, d1;
  fc_drive_at(m, ld->in, 0, &d0);
  fc_drive_at(m, ld->in, 1, &d1);
  fc_info inf = {0};
  int st_code;

  // the unloaded state is the start; with contact it is also the tare
  int ramp = !locked && (!m->convex || ld->contact != FC_CONTACT_NONE);
  if (ld->contact != FC_CONTACT_NONE || ramp) {
    st_code = fc_solve_at(m, ld, &d0, fixed, v, &inf);
    if (st_code != FC_CONVERGED) goto out;
  } else {
    project(m, fixed, v);
  }
  memcpy(v0, v, sizeof v0);

  if (!ramp) {
    // convex energy (constant moment arms, no contact) or a locked posture: one minimum
    st_code = fc_solve_at(m, ld, &d1, fixed, v, &inf);
    inf.steps = 1;
  } else {
    st_code = fc_solve_path(m, ld, &d0, &d1, fixed, v, &inf);
    if (st_code == FC_CONVERGED) st_code = inf.status;
  }
out:
  inf.status = st_code;
  memcpy(st->v, v, sizeof(double) * (size_t)nv);
  st->info = inf;
  fc_state_finish(m, ld, &d1, fixed, v0, st);
  return st_code;
}

int fc_solve_warm(const fc_model *m, const fc_load *ld, fc_state *st) {
  fc_drive d1;
  fc_drive_at(m, ld->in, 1, &d1);
  fc_info inf = {0};
  int s = fc_solve_at(m, ld, &d1, NULL, st->v, &inf);
  inf.steps = 1;
  st->info = inf;
  fc_state_finish(m, ld, &d1, NULL, NULL, st);
  return s;
}
