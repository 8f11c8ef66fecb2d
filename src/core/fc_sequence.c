/* fc_sequence.c: quasi-static sequences with joint friction: each step's stick-slip equilibrium (the
 * joints that stick held, the others sliding against the kinetic friction torque), the states
 * and postures of a protocol's steps, and their table. */
#include "fc_sequence.h"

#include "fc_dyn.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fc_io.h"

/* ------------------------------------------------------------------ quasi-static friction */

/* one equilibrium at drive d with stick-slip: stuck joints held where they are; slipping joints
 * feel kinetic friction against their motion (an external torque, updated to the tensions by a
 * fixed-point iteration); a stuck joint whose lock torque exceeds the static torque slips; a
 * slipping joint that would move backwards sticks. */
static int friction_equilibrium(const fc_model *m, const fc_load *ld0, const fc_drive *d, double *v, int *stuck,
                                double *tauf, fc_info *inf) {
  fc_load ld = *ld0;
  const int nv = fc_nvars(m);
  double vprev[FC_MAXV];
  memcpy(vprev, v, sizeof(double) * (size_t)nv);
  int dir[FC_NJ] = {0};
  for (int round = 0; round < 60; round++) {
    int fixed[FC_MAXV] = {0};
    for (int j = 0; j < FC_NJ; j++) fixed[j] = stuck[j];
    double vt[FC_MAXV];
    int s = 0;
    /* kinetic friction depends on the tensions: iterate to a fixed point */
    for (int fp = 0; fp < 30; fp++) {
      for (int j = 0; j < FC_NJ; j++) ld.tau_ext[j] = stuck[j] ? 0 : tauf[j];
      memcpy(vt, v, sizeof(double) * (size_t)nv);
      for (int j = 0; j < FC_NJ; j++)
        if (stuck[j]) vt[j] = vprev[j];
      s = fc_solve_at(m, &ld, d, fixed, vt, inf);
      if (s != FC_CONVERGED) return s;
      fc_netout o;
      fc_net_energy(m, &ld, d, vt, NULL, NULL, &o);
      double change = 0;
      for (int j = 0; j < FC_NJ; j++) {
        if (stuck[j]) continue;
        double tk = m->fric_c[j] + m->fric_muk[j] * fc_crossing_tension(m, &o, j);
        double nt = -dir[j] * tk;
        if (fabs(nt - tauf[j]) > change) change = fabs(nt - tauf[j]);
        tauf[j] = nt;
      }
      if (change < 1e-9) break;
    }
    memcpy(v, vt, sizeof(double) * (size_t)nv);
    /* static check of the stuck joints, backward check of the slipping ones */
    double g[FC_MAXV];
    fc_netout o;
    ld.tau_ext[0] = ld.tau_ext[1] = ld.tau_ext[2] = ld.tau_ext[3] = 0;
    fc_net_energy(m, &ld, d, v, g, NULL, &o);
    int changed = 0, worst = -1;
    double wexcess = 0;
    /* the flexion-dependent ab-ad limit, when ab rides it above the MCP angle of full range: the
       row a . q <= b, a = (sign ab, c), couples the locks of ab and MCP through its reaction
       lambda >= 0 (the collateral ligaments push ab inward and the MCP toward extension) */
    double ts[FC_NJ], L[FC_NJ], a_ab = 0, a_m = 0, lam = 0;
    int row = m->ab_coupling && v[FC_AB] != 0 && v[FC_MCP] >= m->ab_full_mcp - 1e-9 &&
              fabs(v[FC_AB]) >= fc_ab_limit(m, v[FC_MCP]) - 1e-9;
    for (int j = 0; j < FC_NJ; j++) {
      ts[j] = m->fric_c[j] + m->fric_mus[j] * fc_crossing_tension(m, &o, j);
      L[j] = g[j];
    }
    if (row) {
      a_ab = v[FC_AB] > 0 ? 1 : -1;
      a_m = (fc_ab_limit(m, m->ab_full_mcp) - m->ab_end_lim) / (m->ab_end_mcp - m->ab_full_mcp);
      if (stuck[FC_AB] && stuck[FC_MCP]) {
        /* both held: the lambda that best keeps both locks within static friction (the ends of
           the two feasible intervals are the candidates) */
        double cand[5] = {0, (ts[FC_AB] - g[FC_AB]) / a_ab, (-ts[FC_AB] - g[FC_AB]) / a_ab,
                          (ts[FC_MCP] - g[FC_MCP]) / a_m, (-ts[FC_MCP] - g[FC_MCP]) / a_m};
        double bestx = INFINITY;
        for (int c = 0; c < 5; c++) {
          if (!(cand[c] >= 0)) continue;
          double e1 = fabs(g[FC_AB] + cand[c] * a_ab) - ts[FC_AB], e2 = fabs(g[FC_MCP] + cand[c] * a_m) - ts[FC_MCP];
          double x = e1 > e2 ? e1 : e2;
          if (x < bestx - 1e-12) {
            bestx = x;
            lam = cand[c];
          }
        }
      } else if (stuck[FC_AB]) {
        /* the MCP slides against the row: its reaction from the MCP's equation */
        lam = -(g[FC_MCP] - tauf[FC_MCP]) / a_m;
        if (lam < 0) lam = 0;
      }
      if (stuck[FC_AB]) L[FC_AB] = g[FC_AB] + lam * a_ab;
      if (stuck[FC_MCP]) L[FC_MCP] = g[FC_MCP] + lam * a_m;
    }
    for (int j = 0; j < FC_NJ; j++) {
      if (stuck[j]) {
        double excess = fabs(L[j]) - ts[j]; /* the lock must apply L_j; friction can give ts */
        int at_stop = (v[j] <= m->qmin[j] + 1e-12 && L[j] > 0) || (v[j] >= m->qmax[j] - 1e-12 && L[j] < 0);
        if (excess > 1e-9 && !at_stop && excess > wexcess) {
          wexcess = excess;
          worst = j;
        }
      } else if ((v[j] - vprev[j]) * dir[j] < -1e-9) {
        if (j == FC_AB && row && fabs(v[FC_AB]) < fabs(vprev[FC_AB])) {
          /* on the flexion-dependent limit and pushed inward by it: it slides that way, kinetic
             friction against that motion */
          dir[j] = -dir[j];
          tauf[j] = -dir[j] * (m->fric_c[j] + m->fric_muk[j] * fc_crossing_tension(m, &o, j));
          changed = 1;
          continue;
        }
        stuck[j] = 1;
        v[j] = vprev[j];
        changed = 1;
      }
    }
    if (worst >= 0) {
      /* release the most overloaded joint first: releasing one changes the others' loads */
      stuck[worst] = 0;
      dir[worst] = L[worst] > 0 ? -1 : 1;
      tauf[worst] = -dir[worst] * (m->fric_c[worst] + m->fric_muk[worst] * fc_crossing_tension(m, &o, worst));
      changed = 1;
    }
    if (!changed) {
      for (int j = 0; j < FC_NJ; j++)
        if (stuck[j]) tauf[j] = L[j]; /* static friction holds the joint */
      return FC_CONVERGED;
    }
  }
  return FC_NOT_CONVERGED;
}

int fc_sequence_path_friction(const fc_model *m, const fc_load *ld, const fc_drive *da, const fc_drive *db, double *v,
                              fc_info *info, fc_seq_result *sr) {
  /* quasi-static loading in equal increments; at the end of each increment every joint ends
     either stuck or in sliding equilibrium */
  const int nsub = 20;
  double tauf[FC_NJ] = {0};
  for (int k = 1; k <= nsub; k++) {
    fc_drive d;
    fc_drive_lerp(da, db, (double)k / nsub, &d);
    for (int j = 0; j < FC_NJ; j++) sr->stuck[j] = 1; /* a quasi-static joint comes to rest after each increment */
    int s = friction_equilibrium(m, ld, &d, v, sr->stuck, tauf, info);
    if (s != FC_CONVERGED) {
      info->status = s;
      return s;
    }
    info->steps++;
  }
  memcpy(sr->tau_f, tauf, sizeof tauf);
  info->status = FC_CONVERGED;
  return FC_CONVERGED;
}

int fc_sequence_solve_friction(const fc_model *m, const fc_load *ld, int locked, fc_state *st, fc_seq_result *sr) {
  if (locked) return fc_solve(m, ld, 1, st); /* a locked posture has no motion for friction to resist */
  fc_drive d0, d1;
  fc_drive_at(m, ld->in, 0, &d0);
  fc_drive_at(m, ld->in, 1, &d1);
  memset(&st->info, 0, sizeof st->info);
  memset(st->v, 0, sizeof st->v);
  memcpy(st->v, ld->q_ref, sizeof ld->q_ref);
  double v0[FC_MAXV];
  memcpy(v0, st->v, sizeof v0);
  memset(sr, 0, sizeof *sr);
  int s = fc_sequence_path_friction(m, ld, &d0, &d1, st->v, &st->info, sr);
  fc_solve_state_finish(m, ld, &d1, NULL, v0, st);
  return s;
}

int fc_sequence_states(const fc_model *m, const fc_protocol *p, int friction, double (*vout)[FC_MAXV],
                       int (*stuck)[FC_NJ], double *resid) {
  double v[FC_MAXV] = {0};
  memcpy(v, p->load.q_ref, sizeof p->load.q_ref);
  fc_drive da, db;
  fc_drive_at(m, p->in[0], 0, &da);
  for (int s = 0; s < p->nsteps; s++) {
    fc_drive_at(m, p->in[s], 1, &db);
    fc_info inf = {0};
    fc_seq_result sr = {{0}, {0}, 0};
    int r = friction ? fc_sequence_path_friction(m, &p->load, &da, &db, v, &inf, &sr)
                     : fc_solve_path(m, &p->load, &da, &db, NULL, v, &inf);
    if (r != FC_CONVERGED) return -1 - s;
    memcpy(vout[s], v, sizeof v);
    if (stuck)
      for (int j = 0; j < FC_NJ; j++) stuck[s][j] = friction ? sr.stuck[j] : 0;
    if (resid) resid[s] = inf.residual_joint;
    fc_progress("sequence", s + 1, p->nsteps);
    da = db;
  }
  return 0;
}

int fc_sequence_postures_partial(const fc_model *m, const fc_protocol *p, int friction, double q[][FC_NJ]) {
  double(*v)[FC_MAXV] = malloc(sizeof(double[FC_MAXV]) * (size_t)(p->nsteps > 0 ? p->nsteps : 1));
  if (!v) return 1;
  int r = fc_sequence_states(m, p, friction, v, NULL, NULL);
  int ok = r == 0 ? p->nsteps : -1 - r; /* steps that converged */
  for (int s = 0; s < ok; s++) memcpy(q[s], v[s], sizeof(double) * FC_NJ);
  free(v);
  return r == 0 ? 0 : ok + 1;
}

int fc_sequence_postures(const fc_model *m, const fc_protocol *p, int friction, double q[][FC_NJ]) {
  double(*v)[FC_MAXV] = malloc(sizeof(double[FC_MAXV]) * (size_t)(p->nsteps > 0 ? p->nsteps : 1));
  if (!v) return -1;
  int r = fc_sequence_states(m, p, friction, v, NULL, NULL);
  if (r == 0)
    for (int s = 0; s < p->nsteps; s++) memcpy(q[s], v[s], sizeof(double) * FC_NJ);
  free(v);
  return r;
}
