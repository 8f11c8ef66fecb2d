/* fc_net.c: elongations, tensions, the potential energy with its gradient and Hessian, all by
 * walking the element table (docs/model.md sections 2, 5, 7). */
#include "fc_ini.h"
#include "fc_net.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const fc_contact_name[4] = {"none", "pin", "weld", "plane"};

void fc_load_init(const fc_model *m, fc_load *ld) {
  memset(ld, 0, sizeof *ld);
  for (int t = 0; t < m->nt; t++) ld->in[t].kind = FC_IN_SOFT;
  memcpy(ld->q_ref, m->q0, sizeof ld->q_ref);
  memcpy(ld->q_rest, m->q0, sizeof ld->q_rest);
  ld->k_env = m->k_env;
  ld->k_rot = m->k_rot;
  fc_load_prepare(m, ld);
}

void fc_load_prepare(const fc_model *m, fc_load *ld) {
  for (int e = 0; e < m->ne; e++) {
    const fc_element *el = &m->el[e];
    for (int j = 0; j < FC_NJ; j++) ld->e_ref[e][j] = 0; /* no crossing, no excursion */
    for (int s = 0; s < el->ncross; s++) {
      const int j = el->cross_j[s];
      double ex, r, dr;
      fc_cross_eval(&el->cross[j], ld->q_ref[j], &ex, &r, &dr);
      ld->e_ref[e][j] = ex;
    }
  }
  fc_kin k;
  fc_kin_eval(m, ld->q_ref, &k);
  memcpy(ld->p0, k.tip, sizeof ld->p0);
  memcpy(ld->R0, k.R, sizeof ld->R0);
}

void fc_drive_at(const fc_model *m, const fc_input in[FC_NT], double lambda, fc_drive *d) {
  memset(d, 0, sizeof *d); /* the slots past the model's tendons stay zero */
  for (int t = 0; t < m->nt; t++) {
    double Kel = m->el[m->input_el[t]].K;
    d->effort[t] = 0;
    d->X[t] = 0;
    d->K[t] = Kel;
    d->F[t] = 0;
    switch (in[t].kind) {
    case FC_IN_PULL: d->X[t] = lambda * in[t].value; break;
    case FC_IN_SOFT: d->K[t] = m->K_soft; break;
    case FC_IN_HARD: break;
    case FC_IN_WEIGHT: {
      double F = in[t].value > m->fmin ? in[t].value : m->fmin;
      d->effort[t] = 1;
      d->F[t] = m->fmin + lambda * (F - m->fmin);
      break;
    }
    case FC_IN_FREE:
      d->effort[t] = 1;
      d->F[t] = m->fmin;
      break;
    }
  }
}

void fc_drive_lerp(const fc_drive *a, const fc_drive *b, double lambda, fc_drive *out) {
  fc_drive r;
  for (int t = 0; t < FC_NT; t++) { /* unused slots are zero in both */
    r.effort[t] = b->effort[t];
    /* a flow input's stiffness ramps too (soft 0.1 -> pull 100 N/mm), so a tendon that turns
       active while stretched takes up its load over the ramp, not in one jump */
    r.K[t] = (!a->effort[t] && !b->effort[t]) ? a->K[t] + lambda * (b->K[t] - a->K[t]) : b->K[t];
    r.X[t] = a->X[t] + lambda * (b->X[t] - a->X[t]);
    /* a tendon switched from a flow to an effort input starts from the 1 mN floor */
    double Fa = a->effort[t] ? a->F[t] : (b->F[t] < 1e-3 ? b->F[t] : 1e-3);
    r.F[t] = Fa + lambda * (b->F[t] - Fa);
  }
  *out = r;
}

int fc_nvars(const fc_model *m) { return FC_NJ + m->nn; }

/* w_c = tr([e_c]x M) for M = R R0^T: d tr(R0^T R)/dq_i = z_i . w */
static void skew_trace(const double M[9], double w[3]) {
  /* tr([a]x M) = a . (M_12 - M_21, M_20 - M_02, M_01 - M_10) with [a]x = [[0,-a2,a1],[a2,0,-a0],[-a1,a0,0]] */
  w[0] = M[5] - M[7];
  w[1] = M[6] - M[2];
  w[2] = M[1] - M[3];
}

/* element k of the evaluated form (fc_netlin_build's loop and fc_netlin_build_el) */
static inline __attribute__((always_inline)) void build_el(fc_netlin *nl, int k) {
  const fc_model *m = nl->m;
  const fc_load *ld = nl->ld;
  const fc_drive *dr = nl->dr;
  const fc_element *el = &m->el[k];
  fc_linel *L = &nl->el[k];
  /* delta = x_prox - x_dist - sum_j (e_j(q_j) - e_j(qref_j)); a const crossing's e_j is r q_j */
  double c = 0;
  int na = 0, nvar = 0;
  double c0 = 0; /* the sum of the terms' offsets */
  L->effort = 0;
  L->T = 0;
  memset(L->idx, 0, sizeof L->idx);
  memset(L->a, 0, sizeof L->a);
  memset(L->o, 0, sizeof L->o); /* the padding */
  for (int s = 0; s < el->ncross; s++) {
    const int j = el->cross_j[s];
    const fc_cross *cr = &el->cross[j];
    if (cr->form != FC_FORM_CONST) {
      L->vj[nvar++] = j;
      continue;
    }
    /* -(r q_j - r qref_j): exactly 0 at qref (r qref_j is e_ref, the same product) */
    if (cr->p[0] != 0) {
      L->idx[na] = j;
      L->a[na] = -cr->p[0];
      L->o[na++] = ld->e_ref[k][j];
      c0 += ld->e_ref[k][j];
    }
  }
  /* the proximal end's variable (a node, or the node a tendon's muscle originates on) and the
     distal end's */
  if (el->var_from >= 0) {
    L->idx[na] = el->var_from;
    L->a[na] = 1;
    L->o[na++] = 0;
  }
  if (el->var_to >= 0) {
    L->idx[na] = el->var_to;
    L->a[na] = -1;
    L->o[na++] = 0;
  }
  L->na = na;
  L->nvar = nvar;
  L->K = el->K;
  if (el->from.kind == FC_END_INPUT) {
    const int t = el->from.idx;
    /* an effort input's term is -F times its path (x_dist + excursion - x_origin), which is
       F times this delta; a flow input's end is its prescribed excursion on its own stiffness */
    if (dr->effort[t]) {
      L->effort = 1;
      L->T = dr->F[t];
    } else {
      c += dr->X[t];
      L->K = dr->K[t];
    }
  }
  L->c = c;
  L->c0 = c + c0;
}

void fc_netlin_build(const fc_model *m, const fc_load *ld, const fc_drive *dr, fc_netlin *nl) {
  nl->m = m;
  nl->ld = ld;
  nl->dr = dr;
  for (int k = 0; k < m->ne; k++) build_el(nl, k);
}

void fc_netlin_build_el(fc_netlin *nl, int k) { build_el(nl, k); }

/* H += K a a^T on an element's terms (na of them, a constant at each call: the loops unrolled) */
static inline __attribute__((always_inline)) void add_outer_na(double *H, int nv, const fc_linel *L, double K,
                                                               const int na) {
  _Pragma("GCC unroll 6") for (int s = 0; s < na; s++) {
    double *row = H + L->idx[s] * nv;
    const double ka = K * L->a[s];
    _Pragma("GCC unroll 6") for (int u = 0; u < na; u++) row[L->idx[u]] += ka * L->a[u];
  }
}

/* one element of constant moment arms on na variables: its energy, added to g and H, and its
   outputs (element k of out) when out is not NULL. The operations of the general loop below, in
   its order (so the same bits), with na a constant at each call, which unrolls the loops over the
   element's variables. */
static inline __attribute__((always_inline)) double lin_el(const fc_netlin *nl, int k, const double *v, double *g,
                                                           double *H, int nv, fc_netout *out, int na, uint64_t *taut,
                                                           const int tonly) {
  const fc_linel *L = &nl->el[k];
  double dl = L->c;
  _Pragma("GCC unroll 8") for (int s = 0; s < na; s++) dl += L->a[s] * v[L->idx[s]] + L->o[s];
  const int *ix = L->idx;
  const double *a = L->a;
  double T, delta, Uk = 0;
  if (L->effort) {
    T = L->T;
    delta = T; /* replaced below where it is an output */
    Uk = T * dl;
    if (g) _Pragma("GCC unroll 8") for (int s = 0; s < na; s++) g[ix[s]] += T * a[s];
    if (out) {
      delta = T / L->K;
      out->xin[nl->m->el[k].from.idx] = delta - dl;
    }
  } else {
    const double K = L->K;
    delta = dl;
    if (out && nl->m->el[k].from.kind == FC_END_INPUT)
      out->xin[nl->m->el[k].from.idx] = nl->dr->X[nl->m->el[k].from.idx];
    T = dl > 0 ? K * dl : 0;
    if (dl >= 0) {
      if (taut) *taut |= (uint64_t)1 << k;
      Uk = 0.5 * K * dl * dl;
      if (g) _Pragma("GCC unroll 8") for (int s = 0; s < na; s++) g[ix[s]] += T * a[s];
      if (H) add_outer_na(H, nv, L, K, na);
    }
  }
  if (out) out->delta[k] = delta, out->T[k] = T;
  if (out && !tonly) {
    for (int j = 0; j < FC_NJ; j++) out->r[k][j] = 0;
    /* the joints the element crosses: a joint it does not cross would add 0 T = +0 (T >= 0),
       which leaves the sum as it is */
    _Pragma("GCC unroll 8") for (int s = 0; s < na; s++) if (ix[s] < FC_NJ) {
      out->r[k][ix[s]] = -a[s];
      out->tau_tendon[ix[s]] += -a[s] * T;
    }
  }
  return Uk;
}

/* element k's terms of the energy (returned), of g and H (when not NULL) and of out, in the
   general form (the constant one is lin_el) */
static double el_general(const fc_netlin *nl, int k, const double *v, double *g, double *H, int nv, fc_netout *out,
                         uint64_t *taut) {
  const fc_model *m = nl->m;
  const fc_load *ld = nl->ld;
  const fc_drive *dr = nl->dr;
  const double *q = v;
  double U = 0;
  const fc_linel *L = &nl->el[k];
  double dl = L->c;
  for (int s = 0; s < L->na; s++) dl += L->a[s] * v[L->idx[s]] + L->o[s];
  /* the crossings whose moment arm varies: their excursion, arm and its derivative at q */
  const int *ix = L->idx;
  const double *a = L->a;
  int na = L->na;
  double ab[FC_NJ + 2], rv[FC_NJ], drv[FC_NJ];
  int ib[FC_NJ + 2];
  if (L->nvar) {
    memcpy(ab, a, sizeof(double) * (size_t)na);
    memcpy(ib, ix, sizeof(int) * (size_t)na);
    for (int s = 0; s < L->nvar; s++) {
      const int j = L->vj[s];
      double e;
      fc_cross_eval(&m->el[k].cross[j], q[j], &e, &rv[s], &drv[s]);
      dl -= e - ld->e_ref[k][j];
      if (rv[s] != 0 || drv[s] != 0) {
        ab[na] = -rv[s];
        ib[na++] = j;
      }
    }
    a = ab;
    ix = ib;
  }
  double T, delta;
  if (L->effort) {
    // effort input: the tension is prescribed, U = -F (x_dist + excursion - x_origin) = F delta
    T = L->T;
    delta = T / L->K;
    U += T * dl;
    if (out) out->xin[m->el[k].from.idx] = delta - dl;
    if (g)
      for (int s = 0; s < na; s++) g[ix[s]] += T * a[s];
    if (H)
      for (int s = 0; s < L->nvar; s++) H[L->vj[s] * nv + L->vj[s]] -= T * drv[s];
  } else {
    const double K = L->K;
    delta = dl;
    if (out && m->el[k].from.kind == FC_END_INPUT) out->xin[m->el[k].from.idx] = dr->X[m->el[k].from.idx];
    // slack elements carry no tension
    T = delta > 0 ? K * delta : 0;
    /* at delta = 0 exactly (the unstrained start) the element counts as taut in the Hessian:
       the one-sided (generalised) Hessian that lets Newton see the stiffness it is about to load */
    if (delta >= 0) {
      if (taut) *taut |= (uint64_t)1 << k;
      U += 0.5 * K * delta * delta;
      if (g)
        for (int s = 0; s < na; s++) g[ix[s]] += T * a[s];
      if (H) {
        for (int s = 0; s < na; s++) {
          double *row = H + ix[s] * nv;
          const double ka = K * a[s];
          for (int u = 0; u < na; u++) row[ix[u]] += ka * a[u];
        }
        for (int s = 0; s < L->nvar; s++) H[L->vj[s] * nv + L->vj[s]] -= T * drv[s];
      }
    }
  }
  if (out) {
    out->delta[k] = delta;
    out->T[k] = T;
    /* the moment arms: -a on the joints (an arm that is zero at q is not listed) */
    for (int j = 0; j < FC_NJ; j++) out->r[k][j] = 0;
    for (int s = 0; s < na; s++)
      if (ix[s] < FC_NJ) out->r[k][ix[s]] = -a[s];
    for (int j = 0; j < FC_NJ; j++) out->tau_tendon[j] += out->r[k][j] * T;
  }
  return U;
}

static inline __attribute__((always_inline)) double eval(const fc_netlin *nl, const double *v, double *g, double *H,
                                                         fc_netout *out, int want_kin, uint64_t *taut,
                                                         const int tonly) {
  const fc_model *m = nl->m;
  const fc_load *ld = nl->ld;
  const int nv = FC_NJ + m->nn;
  const double *q = v;
  double U = 0;
  if (g) memset(g, 0, sizeof(double) * (size_t)nv);
  if (H) memset(H, 0, sizeof(double) * (size_t)(nv * nv));
  if (out) { memset(out->tau_tendon, 0, sizeof out->tau_tendon); }

  // every element: elongation from its two ends and its crossings
  for (int k = 0; k < m->ne; k++) {
    const fc_linel *L = &nl->el[k];
    if (!L->nvar) { /* constant moment arms: the short form */
      switch (L->na) {
      case 1: U += lin_el(nl, k, v, g, H, nv, out, 1, taut, tonly); continue;
      case 2: U += lin_el(nl, k, v, g, H, nv, out, 2, taut, tonly); continue;
      case 3: U += lin_el(nl, k, v, g, H, nv, out, 3, taut, tonly); continue;
      case 4: U += lin_el(nl, k, v, g, H, nv, out, 4, taut, tonly); continue;
      case 5: U += lin_el(nl, k, v, g, H, nv, out, 5, taut, tonly); continue;
      case 6: U += lin_el(nl, k, v, g, H, nv, out, 6, taut, tonly); continue;
      default: break;
      }
    }
    U += el_general(nl, k, v, g, H, nv, out, taut);
  }

  // joint springs about their rest angles, and constant external torques
  for (int j = 0; j < FC_NJ; j++) {
    double M, dM;
    U += fc_joint_passive(m, j, q[j], ld->q_rest[j], &M, &dM) - ld->tau_ext[j] * q[j];
    if (g) g[j] += M - ld->tau_ext[j];
    if (H) H[j * nv + j] += dM;
  }

  // fingertip contact
  if (out) {
    memset(out->f_env, 0, sizeof out->f_env);
    memset(out->m_env, 0, sizeof out->m_env);
  }
  if (ld->contact != FC_CONTACT_NONE || (out && want_kin)) {
    fc_kin kk;
    fc_kin *kin = out ? &out->kin : &kk;
    fc_kin_eval(m, q, kin);
    if (ld->contact != FC_CONTACT_NONE) {
      double d[3] = {kin->tip[0] - ld->p0[0], kin->tip[1] - ld->p0[1], kin->tip[2] - ld->p0[2]};
      double fe[3] = {0, 0, 0}; /* d U / d tip */
      double kp[3][3] = {{0}};  /* d^2 U / d tip^2 */
      if (ld->contact == FC_CONTACT_PLANE) {
        double s = -(ld->n[0] * d[0] + ld->n[1] * d[1] + ld->n[2] * d[2]); /* penetration */
        if (s > 0) {
          U += 0.5 * ld->k_env * s * s;
          for (int c = 0; c < 3; c++) fe[c] = -ld->k_env * s * ld->n[c];
          for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) kp[a][b] = ld->k_env * ld->n[a] * ld->n[b];
        }
      } else {
        U += 0.5 * ld->k_env * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int c = 0; c < 3; c++) {
          fe[c] = ld->k_env * d[c];
          kp[c][c] = ld->k_env;
        }
      }
      if (out)
        for (int c = 0; c < 3; c++) out->f_env[c] = -fe[c];
      double Hp[FC_NJ][FC_NJ][3];
      int needH = H != NULL;
      if (needH) fc_kin_hess(kin, Hp);
      for (int i = 0; i < FC_NJ; i++) {
        if (g)
          for (int c = 0; c < 3; c++) g[i] += kin->J[c][i] * fe[c];
        if (needH)
          for (int j = 0; j < FC_NJ; j++) {
            double h = 0;
            for (int a = 0; a < 3; a++) {
              h += fe[a] * Hp[i][j][a];
              for (int b = 0; b < 3; b++) h += kin->J[a][i] * kp[a][b] * kin->J[b][j];
            }
            H[i * nv + j] += h;
          }
      }
      if (ld->contact == FC_CONTACT_WELD) {
        /* rotation: U = k_rot/2 (3 - tr(R0^T R)); dR/dq_i = [z_i]x R, d2R/dq_i dq_j = [z_i]x [z_j]x R (i <= j) */
        double M[9];
        for (int a = 0; a < 3; a++)
          for (int b = 0; b < 3; b++) {
            double s = 0;
            for (int c = 0; c < 3; c++) s += kin->R[3 * a + c] * ld->R0[3 * b + c];
            M[3 * a + b] = s;
          }
        double w[3];
        skew_trace(M, w);
        /* 3 - tr(R0^T R) = |R - R0|^2 / 2, summed from the differences: 3 - tr would lose its
           last bits to cancellation (k_rot eps, far above the energy changes near a minimum) */
        double dd = 0;
        for (int a = 0; a < 9; a++) dd += (kin->R[a] - ld->R0[a]) * (kin->R[a] - ld->R0[a]);
        U += 0.25 * ld->k_rot * dd;
        for (int i = 0; i < FC_NJ; i++) {
          double zi_w = kin->z[i][0] * w[0] + kin->z[i][1] * w[1] + kin->z[i][2] * w[2];
          if (g) g[i] -= 0.5 * ld->k_rot * zi_w;
        }
        if (out)
          for (int c = 0; c < 3; c++) out->m_env[c] = 0.5 * ld->k_rot * w[c];
        if (H)
          for (int i = 0; i < FC_NJ; i++)
            for (int j = i; j < FC_NJ; j++) {
              /* d^2 tr(R0^T R) / dq_i dq_j = tr([z_i]x [z_j]x M) */
              double A[9], zi[3], zj[3];
              memcpy(zi, kin->z[i], sizeof zi);
              memcpy(zj, kin->z[j], sizeof zj);
              double Si[9] = {0, -zi[2], zi[1], zi[2], 0, -zi[0], -zi[1], zi[0], 0};
              double Sj[9] = {0, -zj[2], zj[1], zj[2], 0, -zj[0], -zj[1], zj[0], 0};
              for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) {
                  double s = 0;
                  for (int c = 0; c < 3; c++) s += Si[3 * a + c] * Sj[3 * c + b];
                  A[3 * a + b] = s;
                }
              double t = 0;
              for (int a = 0; a < 3; a++)
                for (int c = 0; c < 3; c++) t += A[3 * a + c] * M[3 * c + a];
              double h = -0.5 * ld->k_rot * t;
              H[i * nv + j] += h;
              if (j != i) H[j * nv + i] += h;
            }
      }
    }
  }
  return U;
}

double fc_netlin_eval(const fc_netlin *nl, const double *v, double *g, double *H, fc_netout *out, int want_kin) {
  return eval(nl, v, g, H, out, want_kin, NULL, 0);
}

void fc_netlin_tensions(const fc_netlin *nl, const double *v, fc_netout *out) {
  eval(nl, v, NULL, NULL, out, 0, NULL, 1);
}

static void add_outer(double *H, int nv, const fc_linel *L, double K) {
  switch (L->na) {
  case 1: add_outer_na(H, nv, L, K, 1); return;
  case 2: add_outer_na(H, nv, L, K, 2); return;
  case 3: add_outer_na(H, nv, L, K, 3); return;
  case 4: add_outer_na(H, nv, L, K, 4); return;
  case 5: add_outer_na(H, nv, L, K, 5); return;
  default: add_outer_na(H, nv, L, K, L->na); return;
  }
}

double fc_netlin_grad_taut(const fc_netlin *nl, const double *v, double *g, uint64_t *taut) {
  *taut = 0;
  return eval(nl, v, g, NULL, NULL, 0, taut, 0);
}

void fc_netlin_hess_taut(const fc_netlin *nl, uint64_t taut, double *H) {
  /* fc_netlin_eval's Hessian sums in its order: the taut elements' (constant arms: no other
     term), then the joints' springs */
  const fc_model *m = nl->m;
  const int nv = FC_NJ + m->nn;
  memset(H, 0, sizeof(double) * (size_t)(nv * nv));
  for (uint64_t t = taut & (m->ne < 64 ? ((uint64_t)1 << m->ne) - 1 : ~(uint64_t)0); t; t &= t - 1) {
    const fc_linel *L = &nl->el[__builtin_ctzll(t)];
    add_outer(H, nv, L, L->K);
  }
  for (int j = 0; j < FC_NJ; j++)
    H[j * nv + j] += m->kj[j]; /* the convex path's: linear springs only (fc_model_finish) */
}
void fc_netlin_hess_change(const fc_netlin *nl, uint64_t from, uint64_t to, double *H) {
  const int nv = FC_NJ + nl->m->nn;
  for (uint64_t ch = from ^ to; ch; ch &= ch - 1) {
    const int k = __builtin_ctzll(ch);
    const fc_linel *L = &nl->el[k];
    add_outer(H, nv, L, (to >> k & 1) ? L->K : -L->K);
  }
}

void fc_netlin_grad_terms(const fc_netlin *nl, const double *v, const int *els, int nel, unsigned jmask, double *g) {
  const fc_model *m = nl->m;
  const int nv = FC_NJ + m->nn;
  memset(g, 0, sizeof(double) * (size_t)nv);
  for (int i = 0; i < nel; i++) el_general(nl, els[i], v, g, NULL, nv, NULL, NULL);
  for (int j = 0; j < FC_NJ; j++)
    if (jmask >> j & 1) {
      double M, dM;
      fc_joint_passive(m, j, v[j], nl->ld->q_rest[j], &M, &dM);
      g[j] += M - nl->ld->tau_ext[j];
    }
}

double fc_netlin_energy(const fc_netlin *nl, const double *v, double *g, double *H, fc_netout *out) {
  return fc_netlin_eval(nl, v, g, H, out, 1);
}

double fc_net_energy(const fc_model *m, const fc_load *ld, const fc_drive *dr, const double *v, double *g, double *H,
                     fc_netout *out) {
  fc_netlin nl;
  fc_netlin_build(m, ld, dr, &nl);
  return fc_netlin_energy(&nl, v, g, H, out);
}

void fc_net_slips_of(const fc_model *m, const double *T, double *proximal, double *terminal) {
  *proximal = *terminal = 0;
  for (int k = 0; k < m->ne; k++) {
    const fc_element *el = &m->el[k];
    if (el->from.kind != FC_END_NODE || el->to.kind != FC_END_BONE) continue;
    if (el->to.idx == 1) *proximal += T[k];
    if (el->to.idx == 2) *terminal += T[k];
  }
}

void fc_net_slips(const fc_model *m, const fc_netout *o, double *proximal, double *terminal) {
  fc_net_slips_of(m, o->T, proximal, terminal);
}

unsigned fc_net_over_fmax(const fc_model *m, const double *T) {
  unsigned mask = 0;
  for (int t = 0; t < m->nt; t++) {
    int k = m->input_el[t];
    if (k >= 0 && m->fmax[t] > 0 && T[k] > m->fmax[t]) mask |= 1u << t;
  }
  return mask;
}

void fc_net_over_fmax_text(const fc_model *m, const double *T, unsigned mask, char *buf, size_t n) {
  size_t o = 0;
  if (n) buf[0] = 0;
  for (int t = 0; t < m->nt && o < n; t++)
    if (mask >> t & 1u)
      o += (size_t)snprintf(buf + o, n - o, "%s%s %.1f N (%.2f x %.1f N)", o ? ", " : "", m->tname[t],
                            T[m->input_el[t]], T[m->input_el[t]] / m->fmax[t], m->fmax[t]);
}

int fc_input_parse(const char *s, fc_input *in, char *err, size_t errsz) {
  char *e;
  in->value = 0;
  if (!strcmp(s, "soft")) {
    in->kind = FC_IN_SOFT;
    return 0;
  }
  if (!strcmp(s, "hard")) {
    in->kind = FC_IN_HARD;
    return 0;
  }
  if (!strcmp(s, "free")) {
    in->kind = FC_IN_FREE;
    return 0;
  }
  if (!strncmp(s, "pull:", 5) || !strncmp(s, "weight:", 7)) {
    int pull = s[0] == 'p';
    const char *p = s + (pull ? 5 : 7);
    errno = 0;
    double v = fc_ini_strtod(p, &e);
    if (e == p || *e || errno || !isfinite(v) || (!pull && v < 0)) {
      snprintf(err, errsz, "'%s': expected %s", s,
               pull ? "pull:MM with a finite number of mm" : "weight:N with a finite tension >= 0 N");
      return -1;
    }
    if (pull && fabs(v) > 100) {
      snprintf(err, errsz, "'%s': pull outside -100..100 mm", s);
      return -1;
    }
    if (!pull && v > 1e4) {
      snprintf(err, errsz, "'%s': weight outside 0..10000 N", s);
      return -1;
    }
    in->kind = pull ? FC_IN_PULL : FC_IN_WEIGHT;
    in->value = v;
    return 0;
  }
  snprintf(err, errsz, "'%s': expected pull:MM, soft, hard, weight:N or free", s);
  return -1;
}

void fc_input_format(const fc_input *in, char *buf, size_t n) {
  switch (in->kind) {
  case FC_IN_PULL: snprintf(buf, n, "pull:%g", in->value); break;
  case FC_IN_WEIGHT: snprintf(buf, n, "weight:%g", in->value); break;
  case FC_IN_HARD: snprintf(buf, n, "hard"); break;
  case FC_IN_FREE: snprintf(buf, n, "free"); break;
  default: snprintf(buf, n, "soft");
  }
}
