/* fc_sens.c: parameter sensitivities of steady states (see fc_sens.h). */
#include "fc_sens.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_interp.h>

static const double DEG = M_PI / 180.0;

/* what one plain parameter (an atom: a group's member, or the parameter itself) touches, saved
   before a perturbation and put back after it */
typedef struct {
  fc_pkind kind;
  int el, joint, idx;
  fc_cross cross;
  double K, kj, q0, fmax, seg, k_env, k_rot, pas[6];
} saved;

static void save(const fc_model *m, fc_pkind kind, int el, int joint, int idx, saved *s) {
  s->kind = kind;
  s->el = el;
  s->joint = joint;
  s->idx = idx;
  if (el >= 0) {
    s->K = m->el[el].K;
    if (joint >= 0) s->cross = m->el[el].cross[joint];
  }
  if (joint >= 0) {
    s->kj = m->kj[joint];
    s->q0 = m->q0[joint];
  }
  /* only what it moves: a state's sensitivities take a few microseconds */
  if (kind == FC_P_JOINT_PAS) memcpy(s->pas, m->pas[joint], sizeof s->pas);
  if (kind == FC_P_FMAX) s->fmax = m->fmax[idx];
  if (kind == FC_P_SEGMENT) s->seg = m->seg[idx];
  s->k_env = m->k_env;
  s->k_rot = m->k_rot;
}

static void reinterp(fc_cross *c) {
  if (c->form == FC_FORM_TABLE && c->interp) gsl_interp_init(c->interp, c->tab_q, c->tab_r, (size_t)c->ntab);
}

static void restore(fc_model *m, const saved *s) {
  if (s->el >= 0) {
    m->el[s->el].K = s->K;
    if (s->joint >= 0) {
      void *ip = m->el[s->el].cross[s->joint].interp;
      m->el[s->el].cross[s->joint] = s->cross;
      m->el[s->el].cross[s->joint].interp = ip;
      reinterp(&m->el[s->el].cross[s->joint]);
    }
  }
  if (s->joint >= 0) {
    m->kj[s->joint] = s->kj;
    m->q0[s->joint] = s->q0;
  }
  if (s->kind == FC_P_JOINT_PAS) memcpy(m->pas[s->joint], s->pas, sizeof s->pas);
  if (s->kind == FC_P_FMAX) m->fmax[s->idx] = s->fmax;
  if (s->kind == FC_P_SEGMENT) m->seg[s->idx] = s->seg;
  m->k_env = s->k_env;
  m->k_rot = s->k_rot;
}

/* the atom's value set to its saved value + d, or (rel: a group member, a scale) times 1 + d */
static void perturb(fc_model *m, const saved *s, double d, int rel) {
  if (s->kind == FC_P_ARM_RATIO) { /* the joint's crossing scaled so that the ratio moves by d (by 1 + d relative) */
    fc_cross *c = &m->el[s->el].cross[s->joint];
    void *ip = c->interp;
    *c = s->cross;
    c->interp = ip;
    const double R = fc_fit_par_arm_ratio(m, s->el, s->joint, s->idx);
    fc_cross_scale(c, rel ? 1 + d : (R + d) / R);
    reinterp(c);
    return;
  }
  if (rel || s->kind == FC_P_CROSS_SCALE) {
    if (s->kind == FC_P_CROSS0 || s->kind == FC_P_CROSS1 || s->kind == FC_P_CROSS_SCALE) {
      fc_cross *c = &m->el[s->el].cross[s->joint];
      fc_cross_scale(c, 1 + d);
      reinterp(c);
      return;
    }
    switch (s->kind) {
    case FC_P_ELEM_K: m->el[s->el].K = s->K * (1 + d); break;
    case FC_P_JOINT_K: m->kj[s->joint] = s->kj * (1 + d); break;
    case FC_P_JOINT_PAS: m->pas[s->joint][s->idx] = s->pas[s->idx] * (1 + d); break;
    case FC_P_FMAX: m->fmax[s->idx] = s->fmax * (1 + d); break;
    case FC_P_SEGMENT: m->seg[s->idx] = s->seg * (1 + d); break;
    case FC_P_KENV: m->k_env = s->k_env * (1 + d); break;
    case FC_P_KROT: m->k_rot = s->k_rot * (1 + d); break;
    default: break;
    }
    return;
  }
  switch (s->kind) {
  case FC_P_ELEM_K: m->el[s->el].K = s->K + d; break;
  case FC_P_CROSS0: m->el[s->el].cross[s->joint].p[0] = s->cross.p[0] + d; break;
  case FC_P_CROSS1: m->el[s->el].cross[s->joint].p[1] = s->cross.p[1] + d; break;
  case FC_P_JOINT_K: m->kj[s->joint] = s->kj + d; break;
  case FC_P_JOINT_REST: m->q0[s->joint] = s->q0 + d * DEG; break;
  case FC_P_JOINT_PAS: m->pas[s->joint][s->idx] = s->pas[s->idx] + ((s->idx == 2 || s->idx == 5) ? d * DEG : d); break;
  case FC_P_FMAX: m->fmax[s->idx] = s->fmax + d; break;
  case FC_P_SEGMENT: m->seg[s->idx] = s->seg + d; break;
  case FC_P_KENV: m->k_env = s->k_env + d; break;
  case FC_P_KROT: m->k_rot = s->k_rot + d; break;
  default: break;
  }
}

/* a parameter's atoms: itself, or a group's members (each scaled) */
typedef struct {
  int n, rel;
  saved a[FC_GROUP_MAX];
} atoms;

static void atoms_save(const fc_model *m, const fc_fitpar *p, atoms *A) {
  if (p->kind == FC_P_GROUP) {
    A->n = p->nmem;
    A->rel = 1;
    for (int i = 0; i < p->nmem; i++) save(m, p->mem_kind[i], p->mem_el[i], p->mem_joint[i], p->mem_idx[i], &A->a[i]);
  } else {
    A->n = 1;
    A->rel = 0;
    save(m, p->kind, p->el, p->joint, p->idx, &A->a[0]);
  }
}
static void atoms_perturb(fc_model *m, const atoms *A, double d) {
  for (int i = 0; i < A->n; i++) perturb(m, &A->a[i], d, A->rel);
}
static void atoms_restore(fc_model *m, const atoms *A) {
  for (int i = A->n - 1; i >= 0; i--) restore(m, &A->a[i]);
}

/* what a parameter moves, worked out once for a state. The load for the perturbed model: what
   followed the base model follows it (a rest angle, the zero-strain posture, the contact's
   stiffnesses). What the load derives from the model (fc_load_prepare: the excursions at q_ref,
   the tip and its frame there) is derived again where the atoms change it: a moved crossing's own
   excursion, and a joint's crossings where the zero-strain posture moves that joint's q_ref (the
   tip there is not read without contact); everything when a segment moves, or the zero-strain
   posture with contact (all). The evaluated form is made again for the elements whose terms that
   moves (els), and for the inputs where the drive moves (only an input element's stiffness moves
   it). */
typedef struct {
  atoms A;
  int all;               /* the load prepared again whole, the evaluated form made whole */
  unsigned qref;         /* the joints whose q_ref follows the zero-strain posture (bit j) */
  int drive;             /* the drive may move */
  int terms;             /* the gradient's difference from the moved terms alone (no contact stiffness) */
  int els[FC_MAXE], nel; /* elements whose evaluated form moves (the inputs a moved drive moves apart) */
  uint64_t elmask;       /* the same as a set (bit e) */
  int ce[FC_MAXE * FC_NJ], cj[FC_MAXE * FC_NJ], nc; /* the load's excursions derived again (element, joint) */
  unsigned jmask;                                   /* joints whose spring moves (a stiffness, a rest angle) */
} pplan;

struct fc_sens_ws {
  fc_model m;
  fc_load lp;              /* the load the perturbed models follow, put back after each */
  pplan plan[FC_FIT_MAXP]; /* what each parameter moves */
  fc_netlin nl0;           /* the unperturbed model's evaluated form */
  fc_netlin nl;            /* a perturbed model's, where everything may move */
};

fc_sens_ws *fc_sens_alloc(const fc_model *m) {
  fc_sens_ws *ws = malloc(sizeof *ws);
  if (!ws) return NULL;
  if (fc_model_copy(&ws->m, m)) {
    free(ws);
    return NULL;
  }
  return ws;
}

void fc_sens_free(fc_sens_ws *ws) {
  if (!ws) return;
  fc_model_free(&ws->m);
  free(ws);
}

static void plan_make(const fc_model *m, const fc_fitpar *p, const fc_load *ld, pplan *P) {
  /* field by field: the atoms (a crossing's table each) are too large to clear for nothing */
  atoms_save(m, p, &P->A);
  P->all = P->drive = P->nel = P->nc = 0;
  P->jmask = P->qref = 0;
  P->terms = 1;
  uint64_t el_in = 0;       /* elements whose form moves */
  uint64_t cr[FC_NJ] = {0}; /* per joint, the elements whose excursion there is derived again */
  for (int i = 0; i < P->A.n; i++) {
    const saved *s = &P->A.a[i];
    if (s->kind == FC_P_JOINT_REST && ld->q_ref[s->joint] == s->q0) {
      P->qref |= 1u << s->joint;
      if (ld->contact != FC_CONTACT_NONE) P->all = 1;
    }
    if (s->kind == FC_P_SEGMENT) P->all = 1;
    if (s->kind == FC_P_KENV || s->kind == FC_P_KROT) P->terms = 0;
    if (s->kind == FC_P_JOINT_K || s->kind == FC_P_JOINT_REST || s->kind == FC_P_JOINT_PAS) P->jmask |= 1u << s->joint;
    if (s->el >= 0) {
      el_in |= (uint64_t)1 << s->el;
      if (s->kind == FC_P_ELEM_K && m->el[s->el].from.kind == FC_END_INPUT) P->drive = 1;
      if (s->kind == FC_P_CROSS0 || s->kind == FC_P_CROSS1 || s->kind == FC_P_CROSS_SCALE || s->kind == FC_P_ARM_RATIO)
        cr[s->joint] |= (uint64_t)1 << s->el;
    }
  }
  if (P->qref)
    for (int e = 0; e < m->ne; e++)
      for (int c = 0; c < m->el[e].ncross; c++) {
        const int j = m->el[e].cross_j[c];
        if (P->qref >> j & 1) {
          cr[j] |= (uint64_t)1 << e;
          el_in |= (uint64_t)1 << e;
        }
      }
  P->elmask = el_in;
  for (int e = 0; e < m->ne; e++) {
    if (!(el_in >> e & 1)) continue;
    P->els[P->nel++] = e;
    for (int j = 0; j < FC_NJ; j++)
      if (cr[j] >> e & 1) {
        P->ce[P->nc] = e;
        P->cj[P->nc++] = j;
      }
  }
}

/* at state v with the parameter moved by d: the energy gradient (g), or the network's outputs (o);
   terms (with g): only the terms the parameter moves (the elements whose form it moves, the springs
   of the joints it is a stiffness or rest angle of), which is what a difference of two gradients
   at the same v needs; the whole gradient where everything may move. lp: a copy of ld, left as it
   was. */
static void eval_moved(fc_sens_ws *ws, fc_model *m, const pplan *P, double d, const fc_load *ld, fc_load *lp,
                       fc_netlin *base, const double *v, double *g, fc_netout *o, int terms) {
  const atoms *A = &P->A;
  atoms_perturb(m, A, d);
  for (int i = 0; i < A->n; i++) {
    const saved *s = &A->a[i];
    if (s->kind == FC_P_JOINT_REST && ld->q_rest[s->joint] == s->q0) lp->q_rest[s->joint] = m->q0[s->joint];
    if (s->kind == FC_P_JOINT_REST && (P->qref >> s->joint & 1)) lp->q_ref[s->joint] = m->q0[s->joint];
    if (s->kind == FC_P_KENV && ld->k_env == s->k_env) lp->k_env = m->k_env;
    if (s->kind == FC_P_KROT && ld->k_rot == s->k_rot) lp->k_rot = m->k_rot;
  }
  if (P->all) { /* everything the load derives may have moved: the evaluated form made whole */
    fc_load_prepare(m, lp);
    fc_drive dr;
    fc_drive_at(m, lp->in, 1, &dr);
    fc_netlin_build(m, lp, &dr, &ws->nl);
    if (g) fc_netlin_eval(&ws->nl, v, g, NULL, o, 0);
    else fc_netlin_tensions(&ws->nl, v, o); /* the tangent's outputs: tensions, excursions, contact force */
    *lp = *ld;
  } else {
    for (int c = 0; c < P->nc; c++) {
      double ex, r, dr;
      fc_cross_eval(&m->el[P->ce[c]].cross[P->cj[c]], lp->q_ref[P->cj[c]], &ex, &r, &dr);
      lp->e_ref[P->ce[c]][P->cj[c]] = ex;
    }
    /* the base model's evaluated form, with only the elements the parameter moves made again:
       the same bits as a form made whole. Put back after. */
    fc_drive dr;
    const fc_load *ld0 = base->ld;
    const fc_drive *dr0 = base->dr;
    int moved = 0;
    if (P->drive) {
      fc_drive_at(m, lp->in, 1, &dr);
      moved = memcmp(&dr, dr0, sizeof dr) != 0;
    }
    base->ld = lp;
    if (moved) base->dr = &dr;
    fc_linel keep[FC_MAXE];
    int kept[FC_MAXE], nk = 0;
    for (int i = 0; i < P->nel; i++) kept[nk++] = P->els[i];
    if (moved)
      for (int t = 0; t < m->nt; t++)
        if (!(P->elmask >> m->input_el[t] & 1)) kept[nk++] = m->input_el[t];
    for (int i = 0; i < nk; i++) {
      keep[i] = base->el[kept[i]];
      fc_netlin_build_el(base, kept[i]);
    }
    if (terms && P->terms) fc_netlin_grad_terms(base, v, kept, nk, P->jmask, g);
    else if (g) fc_netlin_eval(base, v, g, NULL, o, 0);
    else fc_netlin_tensions(base, v, o);
    for (int i = 0; i < nk; i++) base->el[kept[i]] = keep[i];
    base->ld = ld0;
    base->dr = dr0;
    for (int c = 0; c < P->nc; c++) lp->e_ref[P->ce[c]][P->cj[c]] = ld->e_ref[P->ce[c]][P->cj[c]];
    for (int j = 0; j < FC_NJ; j++) {
      lp->q_rest[j] = ld->q_rest[j];
      lp->q_ref[j] = ld->q_ref[j];
    }
    lp->k_env = ld->k_env;
    lp->k_rot = ld->k_rot;
  }
  atoms_restore(m, A);
}

int fc_sens_state(fc_sens_ws *ws, const fc_load *ld, int locked, const fc_state *st, const fc_fitpar *par, int np,
                  fc_sens *out, char *err, size_t errsz) {
  fc_model *m = &ws->m;
  const int nv = fc_nvars(m);
  if (np > FC_FIT_MAXP) {
    snprintf(err, errsz, "at most %d parameters", FC_FIT_MAXP);
    return -1;
  }
  int fixed[FC_MAXV] = {0};
  if (locked)
    for (int j = 0; j < FC_NJ; j++) fixed[j] = 1;
  /* the np parameters' rows (the rows past them are left as they were) */
  for (int k = 0; k < np; k++) {
    memset(out->dv[k], 0, sizeof out->dv[k]);
    memset(out->dT[k], 0, sizeof out->dT[k]);
    memset(out->dxin[k], 0, sizeof out->dxin[k]);
    memset(out->dtip[k], 0, sizeof out->dtip[k]);
    out->step[k] = 0;
  }
  out->np = np;
  out->nv = nv;
  double Gl[FC_FIT_MAXP * FC_MAXV], Dl[FC_FIT_MAXP * FC_MAXV];
  fc_drive dr0; /* the unperturbed model's drive and evaluated form */
  fc_drive_at(m, ld->in, 1, &dr0);
  fc_netlin *nl0 = &ws->nl0;
  fc_netlin_build(m, ld, &dr0, nl0);
  fc_load *lp = &ws->lp;
  *lp = *ld;
  pplan *plan = ws->plan;
  for (int k = 0; k < np; k++) plan_make(m, &par[k], ld, &plan[k]);
  for (int k = 0; k < np; k++) {
    const fc_fitpar *p = &par[k];
    const atoms *A = &plan[k].A;
    /* a relative step for scales and groups (the derivative is per unit of 1 + d) */
    double base = (p->kind == FC_P_CROSS_SCALE || p->kind == FC_P_GROUP) ? 1 : p->base;
    if (!A->rel && p->kind != FC_P_CROSS_SCALE) {
      /* the current value, not the base model's: the workspace may hold a fitted model */
      switch (p->kind) {
      case FC_P_ELEM_K: base = A->a[0].K; break;
      case FC_P_CROSS0: base = A->a[0].cross.p[0]; break;
      case FC_P_CROSS1: base = A->a[0].cross.p[1]; break;
      case FC_P_JOINT_K: base = A->a[0].kj; break;
      case FC_P_JOINT_PAS:
        base = (A->a[0].idx == 2 || A->a[0].idx == 5) ? A->a[0].pas[A->a[0].idx] / DEG : A->a[0].pas[A->a[0].idx];
        break;
      case FC_P_FMAX: base = A->a[0].fmax; break;
      case FC_P_SEGMENT: base = A->a[0].seg; break;
      case FC_P_KENV: base = A->a[0].k_env; break;
      case FC_P_KROT: base = A->a[0].k_rot; break;
      default: break;
      }
    }
    double h = 1e-6 * (fabs(base) > 1e-3 ? fabs(base) : 1e-3);
    if (p->kind == FC_P_JOINT_REST || (p->kind == FC_P_JOINT_PAS && (p->idx == 2 || p->idx == 5))) h = 1e-4; /* deg */
    out->step[k] = h;
    double gp[FC_MAXV], gm[FC_MAXV];
    eval_moved(ws, m, &plan[k], h, ld, lp, nl0, st->v, gp, NULL, 1);
    eval_moved(ws, m, &plan[k], -h, ld, lp, nl0, st->v, gm, NULL, 1);
    for (int i = 0; i < nv; i++) Gl[k * nv + i] = (gp[i] - gm[i]) / (2 * h);
  }
  if (fc_solve_state_sens_nl(nl0, fixed, st->v, np, Gl, Dl)) {
    snprintf(err, errsz, "the equilibrium is singular here (a node whose elements are all slack): no sensitivity");
    return -1;
  }
  // derived quantities along the tangent (dv/dp, 1) of the solution path
  for (int k = 0; k < np; k++) {
    double h = out->step[k];
    fc_netout o[2];
    for (int side = 0; side < 2; side++) {
      double sg = side ? -1 : 1, vt[FC_MAXV];
      for (int i = 0; i < nv; i++) vt[i] = st->v[i] + sg * h * Dl[k * nv + i];
      eval_moved(ws, m, &plan[k], sg * h, ld, lp, nl0, vt, NULL, &o[side], 0);
    }
    for (int i = 0; i < nv; i++) out->dv[k][i] = Dl[k * nv + i];
    for (int e = 0; e < m->ne; e++) out->dT[k][e] = (o[0].T[e] - o[1].T[e]) / (2 * h);
    for (int t = 0; t < m->nt; t++) out->dxin[k][t] = (o[0].xin[t] - o[1].xin[t]) / (2 * h);
    for (int c = 0; c < 3; c++) out->dtip[k][c] = ld->contact ? -(o[0].f_env[c] - o[1].f_env[c]) / (2 * h) : 0;
  }
  return 0;
}
