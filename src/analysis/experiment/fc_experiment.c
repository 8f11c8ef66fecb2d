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
static const int tendon_color[FC_NT] = {FC_C_RED, FC_C_ORANGE, FC_C_BLUE, FC_C_GREEN, FC_C_PURPLE, FC_C_CYAN};
static const int joint_color[FC_NJ] = {FC_C_GRAY, FC_C_RED, FC_C_BLUE, FC_C_GREEN};
static const int model_color[4] = {FC_C_BLUE, FC_C_RED, FC_C_GREEN, FC_C_PURPLE};

#define MAXM 4
typedef struct {
  const fc_job *j;
  fc_prov pv; /* the run's provenance, its model and seed set for each file (prov_for) */
  const char *dir;
  FILE *md;
  int nm;
  fc_model m[MAXM];  /* the sets */
  fc_model mf[MAXM]; /* the same with the ACT friction values */
  uint64_t combined; /* checksum of all sets together, for figures that show them all */
  char names[128];
  char *err;
  size_t errsz;
  char *sum; /* one line comparing the first two sets is appended here (may be NULL) */
  size_t sumsz;
} xctx;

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

/* provenance of a file about one set, or (i < 0) about all of them */
static void prov_for(xctx *x, int i) {
  if (i >= 0) fc_prov_model(&x->pv, x->m[i].name, x->m[i].checksum, x->j->seed);
  else fc_prov_model(&x->pv, x->names, x->combined, x->j->seed);
}

static int csv_open(xctx *x, fc_out *o, const char *file, int i) {
  char p[1100];
  prov_for(x, i);
  if (fc_out_open(o, fc_path(p, sizeof p, x->dir, file))) {
    snprintf(x->err, x->errsz, "%s: cannot write", p);
    return -1;
  }
  fc_prov_write(o->f, &x->pv, "# ");
  return 0;
}

static int csv_close(xctx *x, fc_out *o) {
  if (fc_out_commit(o)) {
    snprintf(x->err, x->errsz, "%s: write failed", o->path);
    return -1;
  }
  return 0;
}

static int plot_end(xctx *x, fc_plot *p, const char *file, int i) {
  char path[1100];
  prov_for(x, i);
  return fc_plot_end(p, fc_path(path, sizeof path, x->dir, file), x->err, x->errsz);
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

static void render_state(xctx *x, const fc_model *m, const fc_state *st, const double *force, const char *title,
                         const char *file) {
  fc_plot p;
  char path[1100];
  fc_render_opts ro = {title, force, 0};
  fc_prov_model(&x->pv, m->name, m->checksum, x->j->seed);
  if (fc_plot_begin(&p, &x->pv, 800, 980, 1, 2)) return;
  fc_render_panels(&p, m, &st->net, st->v, &ro);
  char e2[256];
  fc_plot_end(&p, fc_path(path, sizeof path, x->dir, file), e2, sizeof e2);
}

/* the experiment's line of the cross-set summary */
static void summary(xctx *x, const char *fmt, ...) {
  if (!x->sum || x->nm < 2) return;
  size_t l = strlen(x->sum);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(x->sum + l, x->sumsz - l, fmt, ap);
  va_end(ap);
}

static void md_models(xctx *x) {
  fprintf(x->md, "Parameter sets:");
  for (int i = 0; i < x->nm; i++)
    fprintf(x->md, " `%s` (fnv1a64:%016llx)%s", x->m[i].name, (unsigned long long)x->m[i].checksum,
            i + 1 < x->nm ? "," : "");
  fprintf(x->md, ".\n\n");
}

/* ------------------------------------------------------------------ 1. extensor tension distribution */

/* per set and (DI+PI):ED ratio: the proximal and terminal slips and their ratio, the slack
   elements; the first set's state at 1:1 drawn */
typedef struct {
  const double *ratio;
  int nr;
  double res[MAXM][11][3]; /* proximal, terminal, ratio */
  char slack[MAXM][11][160];
  fc_state keep;
} extres;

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

static fc_rc extensor_write(xctx *x, const extres *e) {
  const double *ratio = e->ratio;
  const int nr = e->nr;
  const double(*res)[11][3] = e->res;
  const char(*slack)[11][160] = e->slack;
  fc_out o;
  if (csv_open(x, &o, "extensor.csv", -1)) return FC_RC_IO;
  fprintf(o.f, "# locked at ab 0, MCP 45, PIP 45, DIP 10 deg; ED = 40/(1+ratio) N, DI = PI = the rest halved (1 mN "
               "floor at 0:1); FDP, FDS, LUM free\n");
  fprintf(o.f, "model,io_ed_ratio,ED_N,DI_N,PI_N,proximal_slip_N,terminal_slip_N,proximal_over_terminal\n");
  for (int i = 0; i < x->nm; i++)
    for (int r = 0; r < nr; r++) {
      double ed = 40.0 / (1 + ratio[r]), io = ratio[r] > 0 ? 0.5 * (40 - ed) : x->m[i].fmin;
      fprintf(o.f, "%s,%g,%.6g,%.6g,%.6g,%.6f,%.6f,%.6f\n", x->m[i].name, ratio[r], ed, io, io, res[i][r][0],
              res[i][r][1], res[i][r][2]);
    }
  if (csv_close(x, &o)) return FC_RC_IO;
  /* figure */
  fc_plot p;
  if (fc_plot_begin(&p, &x->pv, 900, 650, 1, 1)) return FC_RC_IO;
  double ymax = 0;
  for (int i = 0; i < x->nm; i++)
    for (int r = 0; r < nr; r++)
      if (res[i][r][2] > ymax) ymax = res[i][r][2];
  fc_plot_panel(&p, -0.3, ratio[nr - 1] + 0.5, 0, 1.1 * ymax + 0.1, 0, "(DI+PI) : ED tension ratio",
                "proximal slip / terminal slip", "Extensor tension distribution (locked 0/45/45/10 deg, 40 N in all)");
  const char *lt[MAXM];
  int lc[MAXM], lk[MAXM];
  for (int i = 0; i < x->nm; i++) {
    double xs[11], ys[11];
    for (int r = 0; r < nr; r++) {
      xs[r] = ratio[r];
      ys[r] = res[i][r][2];
    }
    fc_plot_line(&p, nr, xs, ys, model_color[i], 2, 0);
    fc_plot_points(&p, nr, xs, ys, model_color[i], 0.8);
    lt[i] = x->m[i].name;
    lc[i] = model_color[i];
    lk[i] = 0;
  }
  fc_plot_legend(&p, x->nm, lt, lc, lk, 3);
  if (plot_end(x, &p, "extensor.png", -1)) return FC_RC_IO;
  render_state(x, &x->m[0], &e->keep, NULL, "extensor 1:1", "extensor_posture.png");
  /* section */
  FILE *f = x->md;
  fprintf(f, "## Extensor tension distribution\n\n");
  fprintf(f, "Posture locked at ab 0, MCP 45, PIP 45, DIP 10 deg; DI = PI; 40 N in all (ED = 40/(1+ratio), DI = PI = "
             "the rest halved; "
             "at 0:1 DI and PI are at the 1 mN floor); FDP, FDS and LUM free. Proximal slip = the elements inserting "
             "on the middle "
             "phalanx (E2 + IP2 + ID2 + L2), terminal slip = those on the distal phalanx (TP3 + TD3). ");
  md_models(x);
  fprintf(f, "| (DI+PI):ED |");
  for (int i = 0; i < x->nm; i++)
    fprintf(f, " %s proximal (N) | %s terminal (N) | %s ratio |", x->m[i].name, x->m[i].name, x->m[i].name);
  fprintf(f, "\n|---|");
  for (int i = 0; i < x->nm; i++) fprintf(f, "---|---|---|");
  fprintf(f, "\n");
  for (int r = 0; r < nr; r++) {
    fprintf(f, "| %g:1 |", ratio[r]);
    for (int i = 0; i < x->nm; i++) fprintf(f, " %.3f | %.3f | %.3f |", res[i][r][0], res[i][r][1], res[i][r][2]);
    fprintf(f, "\n");
  }
  if (x->nm > 1) {
    double dmax = 0;
    for (int i = 1; i < x->nm; i++)
      for (int r = 0; r < nr; r++)
        if (fabs(res[i][r][2] - res[0][r][2]) > dmax) dmax = fabs(res[i][r][2] - res[0][r][2]);
    fprintf(f, "\nLargest difference of the ratio between the sets: %.3g. ", dmax);
    summary(
        x,
        "- **Extensor distribution**: the proximal:terminal ratio differs by at most %.3g between `%s` and `%s`%s.\n",
        dmax, x->m[0].name, x->m[1].name,
        dmax < 1e-9 ? " (none can: the posture is locked at its reference, so no moment arm enters)" : "");
    if (dmax < 1e-9)
      fprintf(
          f,
          "The sets agree exactly, as they must: the posture is locked at the run's reference posture, so no joint "
          "excursion enters the elongations and the split follows from the network's topology and stiffnesses alone, "
          "which the sets share; the moment-arm model cannot matter here.");
    fprintf(f, "\n");
  }
  fprintf(f, "\nSlack elements (the distribution is piecewise linear in the ratio: its slope changes where one goes "
             "slack):\n\n| (DI+PI):ED |");
  for (int i = 0; i < x->nm; i++) fprintf(f, " %s |", x->m[i].name);
  fprintf(f, "\n|---|");
  for (int i = 0; i < x->nm; i++) fprintf(f, "---|");
  fprintf(f, "\n");
  for (int r = 0; r < nr; r++) {
    fprintf(f, "| %g:1 |", ratio[r]);
    for (int i = 0; i < x->nm; i++) fprintf(f, " %s |", slack[i][r][0] ? slack[i][r] : "none");
    fprintf(f, "\n");
  }
  fprintf(
      f,
      "\n![extensor tension distribution](extensor.png)\n\n![the locked posture at 1:1, %s](extensor_posture.png)\n\n"
      "Table: `extensor.csv`.\n\n",
      x->m[0].name);
  return 0;
}

static fc_rc x_extensor(xctx *x) {
  extres *e = malloc(sizeof *e);
  if (!e) return FC_RC_NOMEM;
  fc_rc rc = extensor_compute(x, e);
  if (!rc) rc = extensor_write(x, e);
  free(e);
  return rc;
}

/* ------------------------------------------------------------------ 2. PIP:DIP coupling */

/* per set, its population's coupling (fc_coupling_run) */
typedef struct {
  int nf, steps, n; /* fingers, steps per branch, sets computed */
  fc_coupling c[MAXM];
} coupres;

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

static fc_rc coupling_write(xctx *x, const coupres *e) {
  const fc_job *j = x->j;
  const int nf = e->nf, steps = e->steps;
  double slope[MAXM][4];
  int nok[MAXM];
  for (int i = 0; i < x->nm; i++) {
    const fc_coupling *c = &e->c[i];
    char sub[1100];
    snprintf(sub, sizeof sub, "%s/coupling_%s", x->dir, x->m[i].name);
    prov_for(x, i);
    if (fc_mkdirs(sub, x->err, x->errsz) || fc_coupling_write(&x->m[i], c, &x->pv, sub, "coupling", x->err, x->errsz))
      return FC_RC_IO;
    slope[i][0] = c->slope_nominal;
    slope[i][1] = c->slope_p5;
    slope[i][2] = c->slope_med;
    slope[i][3] = c->slope_p95;
    nok[i] = 0;
    for (int k = 0; k < c->nf; k++) nok[i] += c->ok[k] == 1;
  }
  FILE *f = x->md;
  fprintf(f, "## PIP:DIP coupling\n\n");
  char how[400];
  fc_coupling_perturb_text(&j->pert, how, sizeof how);
  fprintf(f,
          "From rest, FDP pulled to %g mm (flexion), then released while ED is pulled to %g mm (extension), the others "
          "soft, %d "
          "steady states per branch; a population of %d fingers (finger 0 nominal) with %s (seed %ld). Slope = "
          "least-squares "
          "DIP:PIP on the flexion branch. ",
          j->pull_fdp, j->pull_ed, steps, nf, how, j->seed);
  md_models(x);
  fprintf(
      f, "| set | fingers completed | DIP:PIP nominal | population 5%% | median | 95%% |\n|---|---|---|---|---|---|\n");
  for (int i = 0; i < x->nm; i++)
    fprintf(f, "| %s | %d of %d | %.3f | %.3f | %.3f | %.3f |\n", x->m[i].name, nok[i], nf, slope[i][0], slope[i][1],
            slope[i][2], slope[i][3]);
  fprintf(f, "\n");
  /* the perturbation can turn a small moment arm over (the set's report lists which) */
  for (int i = 0; i < x->nm; i++)
    if (e->c[i].nflip_fingers)
      fprintf(f,
              "`%s`: in %d of the %d perturbed fingers the draw turned at least one moment arm over, so that its "
              "element turns the joint the other way (which crossings: `coupling_%s/report.md`).\n\n",
              x->m[i].name, e->c[i].nflip_fingers, nf - 1, x->m[i].name);
  if (x->nm > 1)
    summary(x,
            "- **PIP:DIP coupling**: nominal DIP:PIP slope %.3f (`%s`) against %.3f (`%s`); population 5-95%% "
            "%.2f-%.2f against %.2f-%.2f.\n",
            slope[0][0], x->m[0].name, slope[1][0], x->m[1].name, slope[0][1], slope[0][3], slope[1][1], slope[1][3]);
  for (int i = 0; i < x->nm; i++) {
    fprintf(f, "![coupling, %s](coupling_%s/coupling.png)\n\n", x->m[i].name, x->m[i].name);
    char pf[1100];
    snprintf(pf, sizeof pf, "%s/coupling_%s/posture_extended.png", x->dir, x->m[i].name);
    if (access(pf, F_OK) == 0)
      fprintf(f,
              "![%s, end of flexion](coupling_%s/posture_flexed.png) ![%s, end of "
              "extension](coupling_%s/posture_extended.png)\n\n",
              x->m[i].name, x->m[i].name, x->m[i].name, x->m[i].name);
  }
  fprintf(f, "Curves and envelopes: `coupling_SET/curves.csv`, `coupling_SET/envelope.csv`.\n\n");
  return 0;
}

static fc_rc x_coupling(xctx *x) {
  coupres *e = calloc(1, sizeof *e);
  if (!e) return FC_RC_NOMEM;
  fc_rc rc = coupling_compute(x, e);
  if (!rc) rc = coupling_write(x, e);
  for (int i = 0; i < e->n; i++) fc_coupling_free(&e->c[i]);
  free(e);
  return rc;
}

/* ------------------------------------------------------------------ 3. single-tendon excursion */

/* per set, friction off and on, tendon and level: the posture (NAN from a level that did not
   converge on), and the list of those that did not */
typedef struct {
  int nl;                          /* levels including 0 */
  double dx;                       /* mm per level */
  double (*q)[2][FC_NT][7][FC_NJ]; /* q[model][friction][tendon][level][joint] */
  char fails[2048];
} excres;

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

static fc_rc excursion_write(xctx *x, const excres *e) {
  const int nl = e->nl;
  const double dx = e->dx;
  double(*q)[2][FC_NT][7][FC_NJ] = e->q;
  const char *fails = e->fails;
  fc_out o;
  if (csv_open(x, &o, "excursion.csv", -1)) return FC_RC_IO;
  fprintf(o.f,
          "# from rest (0/27/26/10 deg), one tendon pulled in %g mm steps, the others soft; friction on = the act "
          "set's illustrative values (f_c 1 N mm, mu_s 0.6 mm, mu_k 0.4 mm), quasi-static stick-slip\n",
          dx);
  fprintf(o.f, "model,friction,tendon,excursion_mm,ab_deg,mcp_deg,pip_deg,dip_deg\n");
  for (int i = 0; i < x->nm; i++)
    for (int fr = 0; fr < 2; fr++)
      for (int t = 0; t < NSTD; t++)
        for (int l = 0; l < nl; l++)
          fprintf(o.f, "%s,%s,%s,%g,%.5f,%.5f,%.5f,%.5f\n", x->m[i].name, fr ? "on" : "off", fc_std_tendon[t], dx * l,
                  q[i][fr][t][l][0] / DEG, q[i][fr][t][l][1] / DEG, q[i][fr][t][l][2] / DEG, q[i][fr][t][l][3] / DEG);
  if (csv_close(x, &o)) return FC_RC_IO;
  FILE *f = x->md;
  fprintf(f, "## Single-tendon excursion\n\n");
  fprintf(
      f,
      "From rest, each tendon in turn pulled 0 to %g mm in %g mm steps (`pull`), the others `soft`, without friction "
      "and with "
      "the `act` friction values (f_c 1 N mm, mu_s 0.6 mm, mu_k 0.4 mm at every joint: illustrative, not fitted) as a "
      "quasi-static stick-slip sequence. One figure per set, one panel per tendon; solid lines without friction, "
      "dashed "
      "with. ",
      dx * (nl - 1), dx);
  md_models(x);
  for (int i = 0; i < x->nm; i++) {
    fc_plot p;
    if (fc_plot_begin(&p, &x->pv, 1200, 1150, 2, 3)) return FC_RC_IO;
    for (int t = 0; t < NSTD; t++) {
      double lo = 1e9, hi = -1e9;
      for (int fr = 0; fr < 2; fr++)
        for (int l = 0; l < nl; l++)
          for (int jj = 0; jj < FC_NJ; jj++) {
            double v = q[i][fr][t][l][jj] / DEG;
            if (isnan(v)) continue;
            if (v < lo) lo = v;
            if (v > hi) hi = v;
          }
      char title[96];
      snprintf(title, sizeof title, "%s: %s pulled", x->m[i].name, fc_std_tendon[t]);
      fc_plot_panel(&p, 0, dx * (nl - 1), lo - 5, hi + 5, 0, "excursion (mm)", "angle (deg)", title);
      for (int fr = 0; fr < 2; fr++)
        for (int jj = 0; jj < FC_NJ; jj++) {
          double xs[7], ys[7];
          int nv = 0;
          for (int l = 0; l < nl && !isnan(q[i][fr][t][l][jj]); l++, nv++) {
            xs[l] = dx * l;
            ys[l] = q[i][fr][t][l][jj] / DEG;
          }
          fc_plot_line(&p, nv, xs, ys, joint_color[jj], 2, fr);
          if (!fr) fc_plot_points(&p, nv, xs, ys, joint_color[jj], 0.6);
        }
      if (t == 0) {
        const char *lt[6] = {"ab", "MCP", "PIP", "DIP", "solid: no friction", "dashed: friction"};
        int lc[6] = {joint_color[0], joint_color[1], joint_color[2], joint_color[3], FC_C_BLACK, FC_C_BLACK},
            lk[6] = {0, 0, 0, 0, 0, 3};
        fc_plot_legend(&p, 6, lt, lc, lk, 2);
      }
    }
    char file[96];
    snprintf(file, sizeof file, "excursion_%s.png", x->m[i].name);
    if (plot_end(x, &p, file, i)) return FC_RC_IO;
    fprintf(f, "![single-tendon excursion, %s](%s)\n\n", x->m[i].name, file);
  }
  fprintf(f, "Angles at the largest excursion (deg, ab/MCP/PIP/DIP), without | with friction:\n\n| tendon |");
  for (int i = 0; i < x->nm; i++) fprintf(f, " %s | %s friction |", x->m[i].name, x->m[i].name);
  fprintf(f, "\n|---|");
  for (int i = 0; i < x->nm; i++) fprintf(f, "---|---|");
  fprintf(f, "\n");
  for (int t = 0; t < NSTD; t++) {
    fprintf(f, "| %s |", fc_std_tendon[t]);
    for (int i = 0; i < x->nm; i++)
      for (int fr = 0; fr < 2; fr++) {
        const double *a = q[i][fr][t][nl - 1];
        fprintf(f, " %.1f / %.1f / %.1f / %.1f |", a[0] / DEG, a[1] / DEG, a[2] / DEG, a[3] / DEG);
      }
    fprintf(f, "\n");
  }
  if (fails[0])
    fprintf(f,
            "\n**Did not converge** (those levels and the ones after are left out of the tables and figures, and are "
            "empty in the CSV): %s. "
            "The quasi-static stick-slip solver can cycle when the ab joint rides the flexion-dependent ab-ad limit.\n",
            fails);
  if (x->nm > 1) {
    double dm = 0;
    int tm = 0, jm = 0;
    for (int t = 0; t < NSTD; t++)
      for (int l = 0; l < nl; l++)
        for (int jj = 0; jj < FC_NJ; jj++) {
          double dd = fabs(q[0][0][t][l][jj] - q[1][0][t][l][jj]) / DEG;
          if (dd > dm) {
            dm = dd;
            tm = t;
            jm = jj;
          }
        }
    summary(
        x,
        "- **Single-tendon excursion** (no friction): the sets' joint angles differ by up to %.1f deg (%s under %s).\n",
        dm, fc_joint_name[jm], fc_std_tendon[tm]);
  }
  fprintf(f, "\nEvery level: `excursion.csv`.\n\n");
  return 0;
}

static fc_rc x_excursion(xctx *x) {
  excres *e = calloc(1, sizeof *e);
  if (!e) return FC_RC_NOMEM;
  fc_rc rc = excursion_compute(x, e);
  if (!rc) rc = excursion_write(x, e);
  free(e->q);
  free(e);
  return rc;
}

/* ------------------------------------------------------------------ 4. multi-tendon sequences */

static const int ORDERS[9][3] = {{FC_ED, FC_FDS, FC_PI},  {FC_FDS, FC_ED, FC_PI},  {FC_PI, FC_ED, FC_FDS},
                                 {FC_FDS, FC_LUM, FC_PI}, {FC_LUM, FC_FDS, FC_PI}, {FC_PI, FC_FDS, FC_LUM},
                                 {FC_ED, FC_FDP, FC_DI},  {FC_DI, FC_ED, FC_FDP},  {FC_FDP, FC_DI, FC_ED}};

static void order_name(int o, char *buf, size_t n) {
  snprintf(buf, n, "%s,%s,%s", fc_std_tendon[ORDERS[o][0]], fc_std_tendon[ORDERS[o][1]], fc_std_tendon[ORDERS[o][2]]);
}

/* per set, friction off and on, order and level (0 = rest, then six): the posture (NAN from a
   level that did not converge on), and the list of those that did not */
typedef struct {
  int per;                     /* orders per set of tendons */
  double (*q)[2][9][7][FC_NJ]; /* q[model][friction][order][level][joint] */
  char fails[2048];
} multires;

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
            order_name(o, on, sizeof on);
            size_t l = strlen(fails);
            snprintf(fails + l, sizeof e->fails - l, "%s%s, order %s, level %d, friction %s", l ? "; " : "", m->name,
                     on, r, fr ? "on" : "off");
            for (int k = r; k < 7; k++)
              for (int jj = 0; jj < FC_NJ; jj++) q[i][fr][o][k][jj] = NAN;
          }
        }
  return 0;
}

static fc_rc multi_write(xctx *x, const multires *e) {
  const int nset = 3, per = e->per;
  double(*q)[2][9][7][FC_NJ] = e->q;
  const char *fails = e->fails;
  fc_out out;
  if (csv_open(x, &out, "multi.csv", -1)) return FC_RC_IO;
  fprintf(out.f, "# from rest; each tendon of the order pulled 3 mm in turn, the sequence twice (six levels); a tendon "
                 "of the set not yet pulled is soft, as are the other three\n");
  fprintf(out.f, "model,friction,order,level,ab_deg,mcp_deg,pip_deg,dip_deg\n");
  for (int i = 0; i < x->nm; i++)
    for (int fr = 0; fr < 2; fr++)
      for (int st = 0; st < nset; st++)
        for (int k = 0; k < per; k++) {
          int o = st * 3 + k;
          char on[32];
          order_name(o, on, sizeof on);
          for (int l = 0; l < 7; l++)
            fprintf(out.f, "%s,%s,\"%s\",%d,%.5f,%.5f,%.5f,%.5f\n", x->m[i].name, fr ? "on" : "off", on, l,
                    q[i][fr][o][l][0] / DEG, q[i][fr][o][l][1] / DEG, q[i][fr][o][l][2] / DEG, q[i][fr][o][l][3] / DEG);
        }
  if (csv_close(x, &out)) return FC_RC_IO;
  FILE *f = x->md;
  fprintf(f, "## Multi-tendon excursion sequences\n\n");
  fprintf(
      f,
      "From rest, each tendon of the order pulled 3 mm in turn and the sequence done twice (six levels, 6 mm each at "
      "the "
      "end); every tendon not (yet) pulled is `soft`. Without friction the "
      "final posture cannot depend on the order (the energy has one minimum); with the `act` friction values it may. "
      "Figures: one per set of tendons, a panel per joint, a colour per order; solid without friction, dashed with. ");
  md_models(x);
  static const int ocol[3] = {FC_C_RED, FC_C_BLUE, FC_C_GREEN};
  for (int i = 0; i < x->nm; i++)
    for (int st = 0; st < nset; st++) {
      fc_plot p;
      if (fc_plot_begin(&p, &x->pv, 1300, 480, 3, 1)) return FC_RC_IO;
      for (int jj = 1; jj < FC_NJ; jj++) {
        double lo = 1e9, hi = -1e9;
        for (int fr = 0; fr < 2; fr++)
          for (int k = 0; k < per; k++)
            for (int l = 0; l < 7; l++) {
              double v = q[i][fr][st * 3 + k][l][jj] / DEG;
              if (isnan(v)) continue;
              if (v < lo) lo = v;
              if (v > hi) hi = v;
            }
        char title[96];
        snprintf(title, sizeof title, "%s: %s", x->m[i].name, fc_joint_name[jj]);
        fc_plot_panel(&p, 0, 6, lo - 3, hi + 3, 0, "level", "angle (deg)", title);
        const char *lt[5];
        char names[3][32];
        int lc[5], lk[5];
        for (int k = 0; k < per; k++) {
          int o = st * 3 + k;
          for (int fr = 0; fr < 2; fr++) {
            double xs[7], ys[7];
            int nv = 0;
            for (int l = 0; l < 7 && !isnan(q[i][fr][o][l][jj]); l++, nv++) {
              xs[l] = l;
              ys[l] = q[i][fr][o][l][jj] / DEG;
            }
            fc_plot_line(&p, nv, xs, ys, ocol[k], 2, fr);
            if (!fr) fc_plot_points(&p, nv, xs, ys, ocol[k], 0.6);
          }
          order_name(o, names[k], sizeof names[k]);
          lt[k] = names[k];
          lc[k] = ocol[k];
          lk[k] = 0;
        }
        lt[per] = "no friction";
        lc[per] = FC_C_BLACK;
        lk[per] = 0;
        lt[per + 1] = "friction";
        lc[per + 1] = FC_C_BLACK;
        lk[per + 1] = 3;
        if (jj == 1) fc_plot_legend(&p, per + 2, lt, lc, lk, 1);
      }
      char file[96];
      snprintf(file, sizeof file, "multi_%s_set%d.png", x->m[i].name, st + 1);
      if (plot_end(x, &p, file, i)) return FC_RC_IO;
      fprintf(f,
              "### %s, set %d\n\n| order | friction | level | ab | MCP | PIP | DIP |\n|---|---|---|---|---|---|---|\n",
              x->m[i].name, st + 1);
      for (int k = 0; k < per; k++)
        for (int fr = 0; fr < 2; fr++)
          for (int l = 0; l < 7; l++) {
            char on[32];
            order_name(st * 3 + k, on, sizeof on);
            const double *a = q[i][fr][st * 3 + k][l];
            fprintf(f, "| %s | %s | %d | %.2f | %.2f | %.2f | %.2f |\n", on, fr ? "on" : "off", l, a[0] / DEG,
                    a[1] / DEG, a[2] / DEG, a[3] / DEG);
          }
      /* how much the order changes the final posture */
      double spread[2] = {0, 0};
      for (int fr = 0; fr < 2; fr++)
        for (int a = 0; a < per; a++)
          for (int b = a + 1; b < per; b++)
            for (int jj = 0; jj < FC_NJ; jj++) {
              double d = fabs(q[i][fr][st * 3 + a][6][jj] - q[i][fr][st * 3 + b][6][jj]) / DEG;
              if (d > spread[fr]) spread[fr] = d;
            }
      fprintf(f,
              "\nLargest difference of the final posture between orders: %.4f deg without friction, %.4f deg with.\n\n"
              "![set %d, %s](%s)\n\n",
              spread[0], spread[1], st + 1, x->m[i].name, file);
    }
  if (fails[0])
    fprintf(f,
            "**Did not converge** (left out from that level on; empty in the CSV): %s. The quasi-static stick-slip "
            "solver can cycle when the ab joint rides the flexion-dependent ab-ad limit.\n\n",
            fails);
  if (x->nm > 1) {
    double dm = 0;
    for (int o = 0; o < 9; o++)
      if (o % 3 < per)
        for (int jj = 0; jj < FC_NJ; jj++) {
          double dd = fabs(q[0][0][o][6][jj] - q[1][0][o][6][jj]) / DEG;
          if (dd > dm) dm = dd;
        }
    summary(x, "- **Multi-tendon sequences** (no friction): the sets' final postures differ by up to %.1f deg.\n", dm);
  }
  fprintf(f, "Every level: `multi.csv`.\n\n");
  return 0;
}

static fc_rc x_multi(xctx *x) {
  multires *e = calloc(1, sizeof *e);
  if (!e) return FC_RC_NOMEM;
  fc_rc rc = multi_compute(x, e);
  if (!rc) rc = multi_write(x, e);
  free(e->q);
  free(e);
  return rc;
}

/* ------------------------------------------------------------------ 5, 6. fingertip force */

#define MAXCASE 32
typedef struct {
  char label[48];
  int color;
  fc_input in[FC_NT];
} lcase;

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
        k->color = tendon_color[t];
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

/* the tip-force experiments' results: per model, posture (flexed, hook), contact (pin, weld) and
   case, the tared force (base xyz, distal xyz) and the weld's moment (base xyz, about the tip);
   the first model's pinned states drawn */
typedef struct {
  lcase cs[MAXCASE];
  int nc;
  double (*F)[2][2][MAXCASE][9];
  fc_state keep[2];
} tipres;

static const double tip_post[2][FC_NJ] = {{0, 45, 45, 10}, {0, -30, 95, 10}};
static const char *const tip_pname[2] = {"flexed", "hook"};

/* every case solved (computes only): 0, or 3 with the message */
static fc_rc tip_compute(xctx *x, int schemes, tipres *res) {
  const double(*post)[FC_NJ] = tip_post;
  const char *const *pname = tip_pname;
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

/* the table, the report's section and the figures from the results (writes only) */
static fc_rc tip_write(xctx *x, int schemes, const tipres *res) {
  const char *const *pname = tip_pname;
  const char *tag = schemes ? "schemes" : "tipforce";
  const lcase *cs = res->cs;
  const int nc = res->nc;
  double(*F)[2][2][MAXCASE][9] = res->F;
  const fc_state *keep = res->keep;
  fc_out o;
  char file[96];
  snprintf(file, sizeof file, "%s.csv", tag);
  if (csv_open(x, &o, file, -1)) { return FC_RC_IO; }
  fprintf(o.f, "# tared fingertip force the finger exerts on the environment (N); weld: also its moment about the tip "
               "(N mm, base frame; out-of-plane parts depend on k_env:k_rot); joint springs resting at the contact "
               "posture; k_env and k_rot of each set\n");
  fprintf(o.f, "model,posture,contact,load,fx_base_N,fy_base_N,fz_base_N,fx_distal_N,fy_distal_N,fz_distal_N,mx_base_"
               "Nmm,my_base_Nmm,mz_base_Nmm\n");
  for (int i = 0; i < x->nm; i++)
    for (int pp = 0; pp < 2; pp++)
      for (int ct = 0; ct < 2; ct++)
        for (int c = 0; c < nc; c++) {
          const double *v = F[i][pp][ct][c];
          fprintf(o.f, "%s,%s,%s,\"%s\",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6g,%.6g,%.6g\n", x->m[i].name, pname[pp],
                  ct ? "weld" : "pin", cs[c].label, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]);
        }
  if (csv_close(x, &o)) { return FC_RC_IO; }
  FILE *f = x->md;
  if (!schemes) {
    fprintf(f, "## Fingertip force, single-tendon hanging loads\n\n");
    fprintf(
        f,
        "Postures flexed (ab 0, MCP 45, PIP 45, DIP 10 deg) and extended hook (ab 0, MCP -30, PIP 95, DIP 10); "
        "fingertip "
        "pinned (a 3-D spring, k_env = %g N/mm), and welded for comparison (k_rot = %g N mm/rad) as on the ACT test "
        "bench; "
        "one tendon loaded by a hanging mass (g = 9.81 m/s^2), the others free (1 mN); joint springs resting at the "
        "posture; tared force the finger exerts on the environment, in the base frame (x distal, y palmar, z radial) "
        "and "
        "the distal-phalanx frame. ",
        x->m[0].k_env, x->m[0].k_rot);
  } else {
    fprintf(f, "## Fingertip force, extensor-mechanism loading schemes\n\n");
    fprintf(f, "The same postures and contacts; ED, DI and PI all 0.5 kg, then each in turn raised to 1.0 kg (four "
               "schemes); FDP, FDS "
               "and LUM free. ");
  }
  md_models(x);
  for (int i = 0; i < x->nm; i++)
    for (int pp = 0; pp < 2; pp++) {
      fprintf(f,
              "### %s, %s posture\n\n| load | pin: base x, y, z (N) | pin: distal x, y, z (N) | weld: base x, y, z (N) "
              "| weld: distal x, y, z (N) |\n|---|---|---|---|---|\n",
              x->m[i].name, pname[pp]);
      for (int c = 0; c < nc; c++) {
        const double *a = F[i][pp][0][c], *b = F[i][pp][1][c];
        fprintf(f, "| %s | %.2f, %.2f, %.2f | %.2f, %.2f, %.2f | %.2f, %.2f, %.2f | %.2f, %.2f, %.2f |\n", cs[c].label,
                a[0], a[1], a[2], a[3], a[4], a[5], b[0], b[1], b[2], b[3], b[4], b[5]);
      }
      /* force-vector figure: x-y and x-z of the base frame; pin as arrows, weld as dots */
      fc_plot p;
      if (fc_plot_begin(&p, &x->pv, 1200, 560, 2, 1)) { return FC_RC_IO; }
      for (int pl = 0; pl < 2; pl++) {
        int b = pl ? 2 : 1;
        double xs[2 * MAXCASE + 1], ys[2 * MAXCASE + 1];
        int n = 0;
        xs[n] = 0;
        ys[n++] = 0;
        for (int ct = 0; ct < 2; ct++)
          for (int c = 0; c < nc; c++) {
            xs[n] = F[i][pp][ct][c][0];
            ys[n++] = F[i][pp][ct][c][b];
          }
        double x0, x1, y0, y1;
        fc_plot_limits(xs, n, 1, &x0, &x1);
        fc_plot_limits(ys, n, 1, &y0, &y1);
        /* room above the data for the legend (x-y panel) */
        if (pl == 0) y1 += 0.5 * (y1 - y0);
        char title[128];
        snprintf(title, sizeof title, "%s %s, x-%c: arrows pin, dots weld", x->m[i].name, pname[pp], pl ? 'z' : 'y');
        fc_plot_panel(&p, x0, x1, y0, y1, 0, "fx, distal (N)", pl ? "fz, radial (N)" : "fy, palmar (N)", title);
        for (int c = 0; c < nc; c++) {
          fc_plot_arrow(&p, 0, 0, F[i][pp][0][c][0], F[i][pp][0][c][b], cs[c].color, 1.5);
          double px[1] = {F[i][pp][1][c][0]}, py[1] = {F[i][pp][1][c][b]};
          fc_plot_points(&p, 1, px, py, cs[c].color, 0.9);
        }
        if (pl == 0) {
          const char *lt[FC_NT + 4];
          int lc[FC_NT + 4], lk[FC_NT + 4], nl = 0;
          if (!schemes)
            for (int t = 0; t < NSTD; t++) {
              lt[nl] = fc_std_tendon[t];
              lc[nl] = tendon_color[t];
              lk[nl++] = 0;
            }
          else
            for (int c = 0; c < nc; c++) {
              lt[nl] = cs[c].label;
              lc[nl] = cs[c].color;
              lk[nl++] = 0;
            }
          int cr, cl;
          /* the emptier of the two top corners */
          double mid = 0.5 * (x0 + x1);
          cr = cl = 0;
          for (int k = 0; k < n; k++)
            if (ys[k] > y0 + 0.6 * (y1 - y0)) {
              if (xs[k] > mid) cr++;
              else cl++;
            }
          fc_plot_legend(&p, nl, lt, lc, lk, cr <= cl ? 0 : 2);
        }
      }
      snprintf(file, sizeof file, "%s_%s_%s.png", tag, x->m[i].name, pname[pp]);
      if (plot_end(x, &p, file, i)) { return FC_RC_IO; }
      fprintf(f, "\n![%s %s %s](%s)\n\n", tag, x->m[i].name, pname[pp], file);
    }
  for (int pp = 0; pp < 2; pp++) {
    snprintf(file, sizeof file, "%s_posture_%s.png", tag, pname[pp]);
    char title[96];
    snprintf(title, sizeof title, "%s, %.60s pinned", pname[pp], schemes ? cs[0].label : cs[2].label);
    render_state(x, &x->m[0], &keep[pp], keep[pp].f_base, title, file);
    fprintf(f, "![%s posture, %s, pinned](%s)\n\n", pname[pp], x->m[0].name, file);
  }
  if (x->nm > 1) {
    double rmin = INFINITY, rmax = 0, amax = 0;
    for (int pp = 0; pp < 2; pp++)
      for (int c = 0; c < nc; c++) {
        const double *a = F[0][pp][0][c], *b = F[1][pp][0][c];
        double na = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), nb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
        if (na < 1e-6 || nb < 1e-6) continue;
        double r = nb / na, cs = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (na * nb);
        if (r < rmin) rmin = r;
        if (r > rmax) rmax = r;
        double ang = acos(cs > 1 ? 1 : cs < -1 ? -1 : cs) / DEG;
        if (ang > amax) amax = ang;
      }
    summary(x,
            "- **Tip force, %s** (pinned): |f| of `%s` is %.2f to %.2f times that of `%s`; the directions differ by up "
            "to %.0f deg.\n",
            schemes ? "extensor schemes" : "single tendons", x->m[1].name, rmin, rmax, x->m[0].name, amax);
  }
  fprintf(f, "Every case: `%s.csv`.\n\n", tag);
  return 0;
}

static fc_rc x_tipforce(xctx *x, int schemes) {
  tipres res;
  int rc = tip_compute(x, schemes, &res);
  if (!rc) rc = tip_write(x, schemes, &res);
  free(res.F);
  return rc;
}

/* ------------------------------------------------------------------ 7. FDS tension vs fingertip force in a pinch */

static const double pinch_scale[3] = {0.8, 1.0, 1.2}; /* of every FDS moment arm */

/* per set, FDS moment-arm scale and level: the FDS tension and the normal force, and the
   least-squares line through them; the first set's last nominal state drawn */
typedef struct {
  int nl;    /* levels after the unloaded one */
  double dT; /* N per level */
  double q[FC_NJ];
  double T[MAXM][3][9], Fn[MAXM][3][9], slope[MAXM][3], icpt[MAXM][3], r2[MAXM][3];
  fc_state keep;
  int have_keep;
} pinchres;

static fc_rc pinch_compute(xctx *x, pinchres *e) {
  const double *scale = pinch_scale;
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

static fc_rc pinch_write(xctx *x, const pinchres *e) {
  const double *scale = pinch_scale;
  const int nl = e->nl;
  const double dT = e->dT;
  const double *q = e->q;
  const double(*T)[3][9] = e->T, (*Fn)[3][9] = e->Fn, (*slope)[3] = e->slope, (*icpt)[3] = e->icpt, (*r2)[3] = e->r2;
  const int have_keep = e->have_keep;
  fc_out o;
  if (csv_open(x, &o, "pinch.csv", -1)) return FC_RC_IO;
  fprintf(
      o.f,
      "# posture %s; fingertip on a frictionless plane under the pad (normal = minus the distal frame's palmar axis); "
      "FDS a hanging load, the others free; normal force = tared force on the plane along its inward normal\n",
      x->j->posture);
  fprintf(o.f, "model,fds_arm_scale,fds_tension_N,normal_force_N\n");
  for (int i = 0; i < x->nm; i++)
    for (int sc = 0; sc < 3; sc++)
      for (int l = 0; l <= nl; l++)
        fprintf(o.f, "%s,%.1f,%g,%.6f\n", x->m[i].name, scale[sc], T[i][sc][l], Fn[i][sc][l]);
  if (csv_close(x, &o)) return FC_RC_IO;
  fc_plot p;
  if (fc_plot_begin(&p, &x->pv, 900, 650, 1, 1)) return FC_RC_IO;
  double fmax = 0;
  for (int i = 0; i < x->nm; i++)
    for (int sc = 0; sc < 3; sc++)
      for (int l = 0; l <= nl; l++)
        if (Fn[i][sc][l] > fmax) fmax = Fn[i][sc][l];
  fc_plot_panel(&p, 0, dT * nl * 1.05, 0, 1.1 * fmax + 0.1, 0, "FDS tension (N)", "fingertip normal force (N)",
                "FDS tension against pinch force");
  const char *lt[3 * MAXM];
  char names[3 * MAXM][48];
  int lc[3 * MAXM], lk[3 * MAXM], nl2 = 0;
  static const int scol[3] = {FC_C_BLUE, FC_C_BLACK, FC_C_RED};
  for (int i = 0; i < x->nm; i++)
    for (int sc = 0; sc < 3; sc++) {
      fc_plot_line(&p, nl + 1, T[i][sc], Fn[i][sc], scol[sc], 2, i > 0);
      fc_plot_points(&p, nl + 1, T[i][sc], Fn[i][sc], scol[sc], 0.6);
      snprintf(names[nl2], sizeof names[nl2], "%s, FDS arms x%.1f", x->m[i].name, scale[sc]);
      lt[nl2] = names[nl2];
      lc[nl2] = scol[sc];
      lk[nl2++] = i > 0 ? 3 : 0;
    }
  fc_plot_legend(&p, nl2, lt, lc, lk, 2);
  if (plot_end(x, &p, "pinch.png", -1)) return FC_RC_IO;
  if (have_keep) render_state(x, &x->m[0], &e->keep, e->keep.f_base, "pinch", "pinch_posture.png");
  FILE *f = x->md;
  fprintf(f, "## FDS tension against fingertip force in a pinch\n\n");
  fprintf(f,
          "Posture `%s` (ab %.0f, MCP %.0f, PIP %.0f, DIP %.0f deg); the fingertip on a frictionless plane under the "
          "pad (its "
          "normal is minus the distal phalanx's palmar axis), joint springs resting at the posture; FDS a hanging load "
          "of 0 to "
          "%g N, the other tendons free; every FDS moment arm scaled by 0.8, 1.0 and 1.2. Slope = least-squares normal "
          "force "
          "per newton of FDS tension (through every level, the unloaded state included). ",
          x->j->posture, q[0] / DEG, q[1] / DEG, q[2] / DEG, q[3] / DEG, dT * nl);
  md_models(x);
  fprintf(f, "| set | FDS arms | slope (N/N) | intercept (N) | r^2 |\n|---|---|---|---|---|\n");
  for (int i = 0; i < x->nm; i++)
    for (int sc = 0; sc < 3; sc++)
      fprintf(f, "| %s | x%.1f | %.4f | %.3f | %.5f |\n", x->m[i].name, scale[sc], slope[i][sc], icpt[i][sc],
              r2[i][sc]);
  fprintf(f, "\n![FDS tension against pinch force](pinch.png)\n\n");
  if (x->nm > 1)
    summary(x,
            "- **FDS pinch**: slope %.3f N/N (`%s`) against %.3f (`%s`) at nominal FDS arms; scaling the arms by "
            "0.8-1.2 moves it %.3f-%.3f and %.3f-%.3f.\n",
            slope[0][1], x->m[0].name, slope[1][1], x->m[1].name, slope[0][0], slope[0][2], slope[1][0], slope[1][2]);
  if (have_keep) fprintf(f, "![the pinch at %g N, %s](pinch_posture.png)\n\n", dT * nl, x->m[0].name);
  fprintf(f, "Every level: `pinch.csv`.\n\n");
  return 0;
}

static fc_rc x_pinch(xctx *x) {
  pinchres *e = malloc(sizeof *e);
  if (!e) return FC_RC_NOMEM;
  fc_rc rc = pinch_compute(x, e);
  if (!rc) rc = pinch_write(x, e);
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
  fprintf(o.f, "# fingercap validation report\n\n");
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
    fc_rc rc = fc_experiment_run(&jobs[i], pv, sd, o.f, sum, sizeof sum, err, errsz);
    if (rc) {
      fc_out_abort(&o);
      fc_outdir_abort(&od);
      return rc;
    }
    fc_progress("validation", i + 1, n);
  }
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
