/* fc_experiment_io.c: each validation experiment written from its result: its tables, figures and
 * report section (fc_experiment.h). */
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

#define NSTD FC_NSTD
static const double DEG = M_PI / 180.0;
static const int model_color[4] = {FC_C_BLUE, FC_C_RED, FC_C_GREEN, FC_C_PURPLE};
static const int joint_color[FC_NJ] = {FC_C_GRAY, FC_C_RED, FC_C_BLUE, FC_C_GREEN};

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

fc_rc fc_experiment_write_extensor(xctx *x, const extres *e) {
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

fc_rc fc_experiment_write_coupling(xctx *x, const coupres *e) {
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

fc_rc fc_experiment_write_excursion(xctx *x, const excres *e) {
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
    if (fc_plot_begin(&p, &x->pv, 1200, 1500, 2, 4)) return FC_RC_IO; /* six tendons, and the legend's panel */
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
    }
    { /* the legend in a panel of its own, off the curves */
      const char *lt[6] = {"ab", "MCP", "PIP", "DIP", "solid: no friction", "dashed: friction"};
      int lc[6] = {joint_color[0], joint_color[1], joint_color[2], joint_color[3], FC_C_BLACK, FC_C_BLACK},
          lk[6] = {0, 0, 0, 0, 0, 3};
      fc_plot_blank_panel(&p, "");
      fc_plot_legend(&p, 6, lt, lc, lk, 2);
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

fc_rc fc_experiment_write_multi(xctx *x, const multires *e) {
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
          fc_experiment_order_name(o, on, sizeof on);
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
          fc_experiment_order_name(o, names[k], sizeof names[k]);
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
            fc_experiment_order_name(st * 3 + k, on, sizeof on);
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

/* the table, the report's section and the figures from the results (writes only) */
fc_rc fc_experiment_write_tip(xctx *x, int schemes, const tipres *res) {
  const char *const *pname = fc_experiment_tip_pname;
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
              lc[nl] = fc_experiment_tendon_color[t];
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

fc_rc fc_experiment_write_pinch(xctx *x, const pinchres *e) {
  const double *scale = fc_experiment_pinch_scale;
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
