/* fc_experiment.c: the validation experiments of docs/model.md section 8 and their report. */
#include "fc_experiment.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_fit.h>
#include <unistd.h>

#include "fc_dyn.h"
#include "fc_io.h"
#include "fc_plot.h"
#include "fc_posture.h"
#include "fc_coupling.h"
#include "fc_reach.h"
#include "fc_render.h"

static const double DEG = M_PI / 180.0;
static const double G = 9.81; /* m/s^2: kg to N */

const char *const fc_experiment_name[FC_EXP_N] = {"extensor", "coupling", "excursion", "multi",
                                                  "tipforce", "schemes",  "pinch"};

int fc_experiment_index(const char *name) {
  for (int k = 0; k < FC_EXP_N; k++)
    if (!strcmp(name, fc_experiment_name[k])) return k;
  return -1;
}

/* the protocols are the dissertation's, for the six tendons FDP FDS ED LUM DI PI */
#define NSTD FC_NSTD
const int fc_experiment_tendon_color[FC_NT] = {FC_C_RED, FC_C_ORANGE, FC_C_BLUE, FC_C_GREEN, FC_C_PURPLE, FC_C_CYAN};

/* ------------------------------------------------------------------ helpers */

static int open_models(xctx *x) {
  char buf[512];
  snprintf(buf, sizeof buf, "%s", x->j->models);
  x->nm = 0;
  x->combined = 1469598103934665603ULL;
  x->names[0] = 0;
  for (char *tok = strtok(buf, ", "); tok && x->nm < MAXM; tok = strtok(NULL, ", ")) {
    fc_model *m = &x->m[x->nm];
    if (fc_model_open(m, tok, x->err, x->errsz)) return -1;
    if (fc_model_copy(&x->mf[x->nm], m)) {
      snprintf(x->err, x->errsz, "out of memory");
      fc_model_free(m);
      return -1;
    }
    fc_model_act_friction(&x->mf[x->nm]);
    if (fc_model_finish(&x->mf[x->nm], x->err, x->errsz)) {
      fc_model_free(m);
      fc_model_free(&x->mf[x->nm]);
      return -1;
    }
    x->combined = (x->combined ^ m->checksum) * 1099511628211ULL;
    size_t l = strlen(x->names);
    snprintf(x->names + l, sizeof x->names - l, "%s%s", l ? "+" : "", m->name);
    x->nm++;
  }
  return 0;
}

static void close_models(xctx *x) {
  for (int i = 0; i < x->nm; i++) {
    fc_model_free(&x->m[i]);
    fc_model_free(&x->mf[i]);
  }
  x->nm = 0;
}

static void set_posture(const double deg[FC_NJ], double q[FC_NJ]) {
  for (int j = 0; j < FC_NJ; j++) q[j] = deg[j] * DEG;
}

/* a free-finger protocol from the rest posture with nsteps steps, every tendon soft */
static void rest_protocol(const fc_model *m, fc_protocol *p, int nsteps) {
  memset(p, 0, sizeof *p);
  fc_load_init(m, &p->load);
  fc_load_prepare(m, &p->load);
  p->nsteps = nsteps;
  for (int s = 0; s < nsteps; s++) {
    p->t[s] = s;
    for (int t = 0; t < NSTD; t++) p->in[s][t].kind = FC_IN_SOFT;
  }
  snprintf(p->path, sizeof p->path, "(built in)");
}

/* ------------------------------------------------------------------ 1. extensor tension distribution */

static fc_rc extensor_compute(xctx *x, extres *e) {
  static const double full[] = {0, 0.5, 1, 2, 3, 4, 5, 6, 8, 10, 12}, quick[] = {0, 1, 4, 12};
  const double *ratio = e->ratio = x->j->quick ? quick : full;
  int nr = e->nr = x->j->quick ? 4 : 11;
  static const double post[FC_NJ] = {0, 45, 45, 10};
  double(*res)[11][3] = e->res;
  char(*slack)[11][160] = e->slack;
  for (int i = 0; i < x->nm; i++)
    for (int r = 0; r < nr; r++) {
      const fc_model *m = &x->m[i];
      fc_load ld;
      fc_load_init(m, &ld);
      set_posture(post, ld.q_ref);
      double ed = 40.0 / (1 + ratio[r]), io = 0.5 * (40.0 - ed);
      ld.in[FC_FDP].kind = ld.in[FC_FDS].kind = ld.in[FC_LUM].kind = FC_IN_FREE;
      ld.in[FC_ED] = (fc_input){FC_IN_WEIGHT, ed};
      ld.in[FC_DI] = ld.in[FC_PI] = ratio[r] > 0 ? (fc_input){FC_IN_WEIGHT, io} : (fc_input){FC_IN_FREE, 0};
      fc_load_prepare(m, &ld);
      fc_state st;
      int s = fc_solve(m, &ld, 1, &st);
      if (s != FC_CONVERGED) {
        snprintf(x->err, x->errsz, "extensor: %s, ratio %g: %s", m->name, ratio[r], fc_solve_status_str(s));
        return FC_RC_NOCONV;
      }
      fc_net_slips(m, &st.net, &res[i][r][0], &res[i][r][1]);
      slack[i][r][0] = 0;
      for (int k = 0; k < m->ne; k++)
        if (st.net.delta[k] < 0) {
          size_t l = strlen(slack[i][r]);
          snprintf(slack[i][r] + l, sizeof slack[i][r] - l, "%s%s", l ? " " : "", m->el[k].name);
        }
      res[i][r][2] = res[i][r][1] > 0 ? res[i][r][0] / res[i][r][1] : NAN;
      if (i == 0 && ratio[r] == 1) e->keep = st;
    }
  return 0;
}

static fc_rc x_extensor(xctx *x) {
  extres *e = malloc(sizeof *e);
  if (!e) return FC_RC_NOMEM;
  fc_rc rc = extensor_compute(x, e);
  if (!rc) rc = fc_experiment_write_extensor(x, e);
  free(e);
  return rc;
}

/* ------------------------------------------------------------------ 2. PIP:DIP coupling */

static fc_rc coupling_compute(xctx *x, coupres *e) {
  const fc_job *j = x->j;
  e->nf = j->quick ? (j->fingers < 4 ? j->fingers : 4) : j->fingers;
  e->steps = j->quick ? 12 : j->steps;
  int rs = j->quick ? 200 : (j->samples > 0 ? j->samples : 2000);
  for (e->n = 0; e->n < x->nm; e->n++)
    if (fc_coupling_run(&x->m[e->n],
                        &(fc_coupling_opts){.fingers = e->nf,
                                            .pert = j->pert,
                                            .pull_fdp = j->pull_fdp,
                                            .pull_ed = j->pull_ed,
                                            .steps = e->steps,
                                            .seed = j->seed,
                                            .threads = j->threads,
                                            .reach_samples = rs},
                        &e->c[e->n], x->err, x->errsz)) {
      fc_coupling_free(&e->c[e->n]);
      return FC_RC_NOCONV;
    }
  return 0;
}

static fc_rc x_coupling(xctx *x) {
  coupres *e = calloc(1, sizeof *e);
  if (!e) return FC_RC_NOMEM;
  fc_rc rc = coupling_compute(x, e);
  if (!rc) rc = fc_experiment_write_coupling(x, e);
  for (int i = 0; i < e->n; i++) fc_coupling_free(&e->c[i]);
  free(e);
  return rc;
}

/* ------------------------------------------------------------------ 3. single-tendon excursion */

static fc_rc excursion_compute(xctx *x, excres *e) {
  int nl = e->nl = x->j->quick ? 3 : 7;
  double dx = e->dx = x->j->quick ? 9 : 3;
  double(*q)[2][FC_NT][7][FC_NJ] = e->q = calloc((size_t)x->nm, sizeof *q);
  char *fails = e->fails;
  fails[0] = 0;
  if (!q) return FC_RC_NOMEM;
  for (int i = 0; i < x->nm; i++)
    for (int fr = 0; fr < 2; fr++)
      for (int t = 0; t < NSTD; t++) {
        const fc_model *m = fr ? &x->mf[i] : &x->m[i];
        fc_protocol p;
        rest_protocol(m, &p, nl - 1);
        for (int s = 0; s < nl - 1; s++) p.in[s][t] = (fc_input){FC_IN_PULL, dx * (s + 1)};
        memcpy(q[i][fr][t][0], p.load.q_ref, sizeof q[i][fr][t][0]);
        int r = fc_sequence_postures_partial(m, &p, fr, q[i][fr][t] + 1);
        if (r) {
          /* reported, not hidden: the levels from the failed one on are left out */
          size_t l = strlen(fails);
          snprintf(fails + l, sizeof e->fails - l, "%s%s, %s pulled to %g mm, friction %s", l ? "; " : "", m->name,
                   fc_std_tendon[t], dx * r, fr ? "on" : "off");
          for (int k = r; k < nl; k++)
            for (int jj = 0; jj < FC_NJ; jj++) q[i][fr][t][k][jj] = NAN;
        }
      }
  return 0;
}

static fc_rc x_excursion(xctx *x) {
  excres *e = calloc(1, sizeof *e);
  if (!e) return FC_RC_NOMEM;
  fc_rc rc = excursion_compute(x, e);
  if (!rc) rc = fc_experiment_write_excursion(x, e);
  free(e->q);
  free(e);
  return rc;
}

/* ------------------------------------------------------------------ 4. multi-tendon sequences */

static const int ORDERS[9][3] = {{FC_ED, FC_FDS, FC_PI},  {FC_FDS, FC_ED, FC_PI},  {FC_PI, FC_ED, FC_FDS},
                                 {FC_FDS, FC_LUM, FC_PI}, {FC_LUM, FC_FDS, FC_PI}, {FC_PI, FC_FDS, FC_LUM},
                                 {FC_ED, FC_FDP, FC_DI},  {FC_DI, FC_ED, FC_FDP},  {FC_FDP, FC_DI, FC_ED}};

void fc_experiment_order_name(int o, char *buf, size_t n) {
  snprintf(buf, n, "%s,%s,%s", fc_std_tendon[ORDERS[o][0]], fc_std_tendon[ORDERS[o][1]], fc_std_tendon[ORDERS[o][2]]);
}

static fc_rc multi_compute(xctx *x, multires *e) {
  int nset = 3, per = e->per = x->j->quick ? 2 : 3;
  double(*q)[2][9][7][FC_NJ] = e->q = calloc((size_t)x->nm, sizeof *q);
  char *fails = e->fails;
  fails[0] = 0;
  if (!q) return FC_RC_NOMEM;
  for (int i = 0; i < x->nm; i++)
    for (int fr = 0; fr < 2; fr++)
      for (int st = 0; st < nset; st++)
        for (int k = 0; k < per; k++) {
          int o = st * 3 + k;
          const fc_model *m = fr ? &x->mf[i] : &x->m[i];
          fc_protocol p;
          rest_protocol(m, &p, 6);
          double pull[FC_NT] = {0};
          for (int s = 0; s < 6; s++) {
            pull[ORDERS[o][s % 3]] += 3;
            for (int c = 0; c < 3; c++) {
              int t = ORDERS[o][c];
              p.in[s][t] = pull[t] > 0 ? (fc_input){FC_IN_PULL, pull[t]} : (fc_input){FC_IN_SOFT, 0};
            }
          }
          memcpy(q[i][fr][o][0], p.load.q_ref, sizeof q[i][fr][o][0]);
          int r = fc_sequence_postures_partial(m, &p, fr, q[i][fr][o] + 1);
          if (r) {
            char on[32];
            fc_experiment_order_name(o, on, sizeof on);
            size_t l = strlen(fails);
            snprintf(fails + l, sizeof e->fails - l, "%s%s, order %s, level %d, friction %s", l ? "; " : "", m->name,
                     on, r, fr ? "on" : "off");
            for (int k = r; k < 7; k++)
              for (int jj = 0; jj < FC_NJ; jj++) q[i][fr][o][k][jj] = NAN;
          }
        }
  return 0;
}

static fc_rc x_multi(xctx *x) {
  multires *e = calloc(1, sizeof *e);
  if (!e) return FC_RC_NOMEM;
  fc_rc rc = multi_compute(x, e);
  if (!rc) rc = fc_experiment_write_multi(x, e);
  free(e->q);
  free(e);
  return rc;
}

/* ------------------------------------------------------------------ 5, 6. fingertip force */

static int tip_cases(xctx *x, int schemes, lcase *c) {
  int n = 0;
  if (!schemes) {
    for (int t = 0; t < NSTD; t++) {
      double lo = t == FC_LUM ? 0.2 : 1.0,
             hi = t == FC_LUM  ? 0.6
                  : t == FC_ED ? 2.5
                               : 3.0,
             st = t == FC_LUM ? 0.1 : 0.5;
      if (x->j->quick) st = hi - lo;
      for (double kg = lo; kg <= hi + 1e-9; kg += st) {
        lcase *k = &c[n++];
        snprintf(k->label, sizeof k->label, "%s %.1f kg", fc_std_tendon[t], kg);
        k->color = fc_experiment_tendon_color[t];
        for (int u = 0; u < NSTD; u++) k->in[u] = (fc_input){FC_IN_FREE, 0};
        k->in[t] = (fc_input){FC_IN_WEIGHT, kg * G};
      }
    }
  } else {
    static const char *nm[4] = {"ED, DI, PI 0.5 kg", "ED raised to 1.0 kg", "DI raised to 1.0 kg",
                                "PI raised to 1.0 kg"};
    static const int col[4] = {FC_C_BLACK, FC_C_BLUE, FC_C_PURPLE, FC_C_CYAN};
    for (int s = 0; s < 4; s++) {
      lcase *k = &c[n++];
      snprintf(k->label, sizeof k->label, "%s", nm[s]);
      k->color = col[s];
      for (int u = 0; u < NSTD; u++) k->in[u] = (fc_input){FC_IN_FREE, 0};
      k->in[FC_ED] = (fc_input){FC_IN_WEIGHT, (s == 1 ? 1.0 : 0.5) * G};
      k->in[FC_DI] = (fc_input){FC_IN_WEIGHT, (s == 2 ? 1.0 : 0.5) * G};
      k->in[FC_PI] = (fc_input){FC_IN_WEIGHT, (s == 3 ? 1.0 : 0.5) * G};
    }
  }
  return n;
}

static const double tip_post[2][FC_NJ] = {{0, 45, 45, 10}, {0, -30, 95, 10}};
const char *const fc_experiment_tip_pname[2] = {"flexed", "hook"};

/* every case solved (computes only): 0, or 3 with the message */
static fc_rc tip_compute(xctx *x, int schemes, tipres *res) {
  const double(*post)[FC_NJ] = tip_post;
  const char *const *pname = fc_experiment_tip_pname;
  const char *tag = schemes ? "schemes" : "tipforce";
  lcase *cs = res->cs;
  int nc = res->nc = tip_cases(x, schemes, cs);
  double(*F)[2][2][MAXCASE][9] = res->F = calloc((size_t)x->nm, sizeof *F);
  if (!F) return FC_RC_NOMEM;
  fc_state *keep = res->keep;
  for (int i = 0; i < x->nm; i++)
    for (int pp = 0; pp < 2; pp++)
      for (int ct = 0; ct < 2; ct++)
        for (int c = 0; c < nc; c++) {
          const fc_model *m = &x->m[i];
          fc_load ld;
          fc_load_init(m, &ld);
          set_posture(post[pp], ld.q_ref);
          memcpy(ld.q_rest, ld.q_ref, sizeof ld.q_rest);
          ld.contact = ct ? FC_CONTACT_WELD : FC_CONTACT_PIN;
          memcpy(ld.in, cs[c].in, sizeof ld.in);
          fc_load_prepare(m, &ld);
          fc_state st;
          int s = fc_solve(m, &ld, 0, &st);
          if (s != FC_CONVERGED) {
            snprintf(x->err, x->errsz, "%s: %s, %s posture, %s, %s: %s", tag, m->name, pname[pp],
                     fc_contact_name[ld.contact], cs[c].label, fc_solve_status_str(s));
            free(F);
            res->F = NULL;
            return FC_RC_NOCONV;
          }
          memcpy(F[i][pp][ct][c], st.ft_base, sizeof st.ft_base);
          memcpy(F[i][pp][ct][c] + 3, st.ft_dist, sizeof st.ft_dist);
          for (int a3 = 0; a3 < 3; a3++) F[i][pp][ct][c][6 + a3] = ct ? st.mt_base[a3] : NAN;
          if (i == 0 && ct == 0 && c == (schemes ? 0 : 2)) keep[pp] = st;
        }
  return 0;
}

static fc_rc x_tipforce(xctx *x, int schemes) {
  tipres res;
  int rc = tip_compute(x, schemes, &res);
  if (!rc) rc = fc_experiment_write_tip(x, schemes, &res);
  free(res.F);
  return rc;
}

/* ------------------------------------------------------------------ 7. FDS tension vs fingertip force in a pinch */

const double fc_experiment_pinch_scale[3] = {0.8, 1.0, 1.2}; /* of every FDS moment arm */

static fc_rc pinch_compute(xctx *x, pinchres *e) {
  const double *scale = fc_experiment_pinch_scale;
  int nl = e->nl = x->j->quick ? 3 : 8;
  double dT = e->dT = x->j->quick ? 10 : 5;
  double *q = e->q;
  char msg[512];
  if (fc_posture_parse(&x->m[0], x->j->posture, q, msg, sizeof msg)) {
    snprintf(x->err, x->errsz, "%s", msg);
    return FC_RC_BADINPUT;
  }
  double(*T)[3][9] = e->T, (*Fn)[3][9] = e->Fn, (*slope)[3] = e->slope, (*icpt)[3] = e->icpt, (*r2)[3] = e->r2;
  e->have_keep = 0;
  for (int i = 0; i < x->nm; i++)
    for (int sc = 0; sc < 3; sc++) {
      fc_model m;
      if (fc_model_copy(&m, &x->m[i])) return FC_RC_NOMEM;
      int fds = m.input_el[FC_FDS];
      for (int jj = 0; jj < FC_NJ; jj++)
        if (m.el[fds].cross[jj].form != FC_FORM_NONE) fc_cross_scale(&m.el[fds].cross[jj], scale[sc]);
      if (fc_model_finish(&m, x->err, x->errsz)) {
        fc_model_free(&m);
        return FC_RC_NOCONV;
      }
      fc_kin k;
      fc_kin_eval(&m, q, &k);
      double nrm[3] = {-k.R[1], -k.R[4], -k.R[7]}; /* minus the distal frame's palmar axis: the surface under the pad */
      T[i][sc][0] = 0;
      Fn[i][sc][0] = 0;
      for (int l = 1; l <= nl; l++) {
        fc_load ld;
        fc_load_init(&m, &ld);
        memcpy(ld.q_ref, q, sizeof e->q);
        memcpy(ld.q_rest, q, sizeof e->q);
        ld.contact = FC_CONTACT_PLANE;
        memcpy(ld.n, nrm, sizeof nrm);
        for (int t = 0; t < NSTD; t++) ld.in[t] = (fc_input){FC_IN_FREE, 0};
        ld.in[FC_FDS] = (fc_input){FC_IN_WEIGHT, dT * l};
        fc_load_prepare(&m, &ld);
        fc_state st;
        int s = fc_solve(&m, &ld, 0, &st);
        if (s != FC_CONVERGED) {
          snprintf(x->err, x->errsz, "pinch: %s, FDS moment arms x%.1f, FDS %g N: %s", m.name, scale[sc], dT * l,
                   fc_solve_status_str(s));
          fc_model_free(&m);
          return FC_RC_NOCONV;
        }
        T[i][sc][l] = dT * l;
        Fn[i][sc][l] = -(st.ft_base[0] * nrm[0] + st.ft_base[1] * nrm[1] + st.ft_base[2] * nrm[2]);
        if (i == 0 && sc == 1 && l == nl) {
          e->keep = st;
          e->have_keep = 1;
        }
      }
      double c0, c1, cov00, cov01, cov11, ss;
      gsl_fit_linear(T[i][sc], 1, Fn[i][sc], 1, (size_t)nl + 1, &c0, &c1, &cov00, &cov01, &cov11, &ss);
      double mean = 0, tot = 0;
      for (int l = 0; l <= nl; l++) mean += Fn[i][sc][l] / (nl + 1);
      for (int l = 0; l <= nl; l++) tot += (Fn[i][sc][l] - mean) * (Fn[i][sc][l] - mean);
      slope[i][sc] = c1;
      icpt[i][sc] = c0;
      r2[i][sc] = tot > 0 ? 1 - ss / tot : 1;
      fc_model_free(&m);
    }
  return 0;
}

static fc_rc x_pinch(xctx *x) {
  pinchres *e = malloc(sizeof *e);
  if (!e) return FC_RC_NOMEM;
  fc_rc rc = pinch_compute(x, e);
  if (!rc) rc = fc_experiment_write_pinch(x, e);
  free(e);
  return rc;
}

/* ------------------------------------------------------------------ driver */

fc_rc fc_experiment_run(const fc_job *j, const fc_prov *pv, const char *dir, FILE *md, char *sum, size_t sumsz,
                        char *err, size_t errsz) {
  xctx x;
  memset(&x, 0, sizeof x);
  x.j = j;
  x.dir = dir;
  x.md = md;
  x.err = err;
  x.errsz = errsz;
  x.pv = fc_prov_of(pv);
  x.sum = sum;
  x.sumsz = sumsz;
  if (open_models(&x)) return FC_RC_BADINPUT;
  fc_rc rc;
  switch (j->experiment) {
  case FC_EXP_EXTENSOR: rc = x_extensor(&x); break;
  case FC_EXP_COUPLING: rc = x_coupling(&x); break;
  case FC_EXP_EXCURSION: rc = x_excursion(&x); break;
  case FC_EXP_MULTI: rc = x_multi(&x); break;
  case FC_EXP_TIPFORCE: rc = x_tipforce(&x, 0); break;
  case FC_EXP_SCHEMES: rc = x_tipforce(&x, 1); break;
  default: rc = x_pinch(&x); break;
  }
  close_models(&x);
  return rc;
}

fc_rc fc_experiment_validate(const fc_job *jobs, int n, const fc_prov *pv, const char *dir, int force, char *err,
                             size_t errsz) {
  /* every input first: the sets open, the postures parse */
  for (int i = 0; i < n; i++) {
    if (jobs[i].type != FC_JOB_EXPERIMENT) {
      snprintf(err, errsz, "%s: not an experiment (type = experiment expected)", jobs[i].name);
      return FC_RC_BADINPUT;
    }
    xctx x;
    memset(&x, 0, sizeof x);
    x.j = &jobs[i];
    x.err = err;
    x.errsz = errsz;
    if (open_models(&x)) return FC_RC_BADINPUT;
    /* the protocols load the six tendons by their roles */
    for (int k = 0; k < x.nm; k++) {
      int std = x.m[k].nt == NSTD;
      for (int t = 0; std && t < NSTD; t++) std = !strcmp(x.m[k].tname[t], fc_std_tendon[t]);
      if (!std) {
        snprintf(err, errsz,
                 "%s: model %s: the validation protocols are defined for the six tendons FDP FDS ED LUM DI PI in that "
                 "order (this set has %d)",
                 jobs[i].name, x.m[k].name, x.m[k].nt);
        close_models(&x);
        return FC_RC_BADINPUT;
      }
    }
    double q[FC_NJ];
    char msg[512];
    int bad = jobs[i].experiment == FC_EXP_PINCH && fc_posture_parse(&x.m[0], jobs[i].posture, q, msg, sizeof msg);
    close_models(&x);
    if (bad) {
      snprintf(err, errsz, "%s: %s", jobs[i].name, msg);
      return FC_RC_BADINPUT;
    }
  }
  fc_outdir od;
  if (fc_outdir_begin(&od, dir, force, err, errsz)) return FC_RC_BADINPUT;
  const char *sd = od.stage; /* written there, renamed to dir when complete */
  char path[1200];
  fc_out o;
  if (fc_out_open(&o, fc_path(path, sizeof path, sd, "report.md"))) {
    snprintf(err, errsz, "%s: cannot write", path);
    fc_outdir_abort(&od);
    return FC_RC_IO;
  }
  fprintf(o.f, "# The validation experiments as a sensitivity study of the moment-arm model\n\n"
               "No measurement is shown in this report: each experiment of the validation set is run with two "
               "moment-arm models (by default `human`, constant arms, and `brook`, angle-dependent), so that one "
               "sees how much each conclusion depends on that choice. The model against measured data is in the "
               "fitted sets' reports (`analysis/models/human-fit/report.md`, `act-fit/report.md`), judged by "
               "cross-validated error.\n\n");
  fprintf(o.f,
          "The experiment protocols of the dissertation's validation set (docs/model.md section 8), each run with "
          "every parameter "
          "set named (by default `human`, constant moment arms, and `brook`, angle-dependent), so that one can see how "
          "much "
          "each conclusion depends on the moment-arm model.%s\n\n",
          jobs[0].quick ? " **Reduced size (quick): not the full protocols.**" : "");
  fprintf(o.f,
          "```\nfingercap %s | seed %ld | parameter sets and their checksums in each section; figures showing "
          "several sets carry a combined checksum\ncommand: %s\n```\n\nContents:",
          FC_VERSION, jobs[0].seed, pv->command);
  for (int i = 0; i < n; i++)
    fprintf(o.f, "%s`%s` (%s)", i ? "; " : " ", jobs[i].name, fc_experiment_name[jobs[i].experiment]);
  fprintf(o.f, ".\n\n");
  char sum[8192] = "";
  for (int i = 0; i < n; i++) {
    char lbl[96];
    snprintf(lbl, sizeof lbl, "validate: %s %d/%d", fc_experiment_name[jobs[i].experiment], i + 1, n);
    fc_progress_hold(lbl); /* the experiment's sequences on this one line */
    fc_rc rc = fc_experiment_run(&jobs[i], pv, sd, o.f, sum, sizeof sum, err, errsz);
    fc_progress_release();
    if (rc) {
      fc_out_abort(&o);
      fc_outdir_abort(&od);
      return rc;
    }
  }
  fc_progress_note("validate: writing the report");
  if (sum[0])
    fprintf(o.f,
            "## How much the moment-arm model matters\n\nThe first two parameter sets of each experiment against each "
            "other:\n\n%s\n",
            sum);
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", path);
    fc_outdir_abort(&od);
    return FC_RC_IO;
  }
  return fc_outdir_commit(&od, pv, err, errsz) ? FC_RC_IO : FC_RC_OK;
}
