/* fc_fit_io.c: a fit's outputs: the fitted parameter file (every command takes it with --model),
 * report.md, parameters.csv, residuals.csv, and the figures (force vectors measured and predicted
 * in the data's X-Y and X-Z planes, parity of every value, parameter shifts with error bars). */
#include "fc_fit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_io.h"
#include "fc_plot.h"

static const char *pkind_unit_of(fc_pkind k, int idx) {
  if (k == FC_P_ARM_RATIO) return "x";
  if (k == FC_P_JOINT_PAS) return idx == 0 || idx == 3 ? "N mm" : idx == 1 || idx == 4 ? "1/rad" : "deg";
  switch (k) {
  case FC_P_ELEM_K: return "N/mm";
  case FC_P_CROSS0:
  case FC_P_CROSS1:
  case FC_P_SEGMENT: return "mm";
  case FC_P_JOINT_K: return "N mm/rad";
  case FC_P_JOINT_REST: return "deg";
  case FC_P_FMAX: return "N";
  case FC_P_KENV: return "N/mm";
  case FC_P_KROT: return "N mm/rad";
  default: return "x";
  }
}

static int offset_of(const fc_fitspec *s, int row) {
  int o = 0;
  for (int r = 0; r < row; r++) o += s->row[r].nv;
  return o;
}

/* mean ACT-style errors over the tipforce rows: XY angle, XZ angle, magnitude % */
/* a standard error in a report: %.Ng, or "unbounded" where no data or prior fixes it (a report's
   words, never "inf") */
static const char *se_text(char *b, size_t n, double x, int digits) {
  if (isfinite(x)) snprintf(b, n, "%.*g", digits, x);
  else snprintf(b, n, "unbounded");
  return b;
}

static int force_summary(const fc_fitspec *s, const double *pred, const int *ok, double out[3]) {
  int n = 0;
  out[0] = out[1] = out[2] = 0;
  for (int r = 0; r < s->nrow; r++) {
    if (s->set[s->row[r].set].kind != FC_DK_TIPFORCE || !ok[r]) continue;
    double a, b, c;
    fc_fit_force_errors(s->row[r].y, pred + offset_of(s, r), &a, &b, &c);
    out[0] += a;
    out[1] += b;
    out[2] += c;
    n++;
  }
  if (n)
    for (int i = 0; i < 3; i++) out[i] /= n;
  return n;
}

static int write_params(const fc_model *fitted, const fc_fitspec *s, const fc_prov *pv, const char *dir, char *err,
                        size_t errsz) {
  char p[1100];
  fc_out o;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "params.ini"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# fitted by `fingercap fit` from %s (fnv1a64:%016llx) on the base model %s\n", s->path,
          (unsigned long long)s->checksum, s->model);
  for (int k = 0; k < s->nset; k++)
    fprintf(o.f, "# data [%s]: %s (%s, fnv1a64:%016llx)\n", s->set[k].name, s->set[k].file,
            fc_fit_dkind_name[s->set[k].kind], (unsigned long long)s->set[k].checksum);
  fprintf(o.f, "# see report.md beside this file for what it was fitted to and how well it predicts what it was not "
               "fitted to\n");
  char *txt = fc_model_print(fitted);
  if (!txt) {
    fc_out_abort(&o);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  fputs(txt, o.f);
  free(txt);
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", p);
    return -1;
  }
  return 0;
}

/* posterior/draw_NN.ini: parameter sets drawn from the fit's Gauss-Newton covariance (seeded by the
   fit's seed), each a complete set any command reads, for answers with their spread over what the
   data leave open (design --posterior DIR) */
#define POSTERIOR_DRAWS 20
static int write_posterior(const fc_model *base, const fc_fitspec *s, const fc_fit_result *r, const fc_prov *pv,
                           const char *dir, char *err, size_t errsz) {
  char sub[1100], p[1200];
  snprintf(sub, sizeof sub, "%s/posterior", dir);
  if (fc_mkdirs(sub, err, errsz)) return -1;
  double(*pp)[FC_FIT_MAXP] = malloc(sizeof(double[FC_FIT_MAXP]) * POSTERIOR_DRAWS);
  if (!pp || fc_fit_sample_params(s, r, POSTERIOR_DRAWS, s->seed, pp)) {
    free(pp);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  for (int i = 0; i < POSTERIOR_DRAWS; i++) {
    fc_model dm;
    char e2[400];
    if (fc_fit_model(base, s, pp[i], &dm, e2, sizeof e2)) continue; /* a draw the model class cannot hold is left out */
    snprintf(dm.name, sizeof dm.name, "%.24s-d%02d", s->name, i + 1);
    if (fc_model_finish(&dm, e2, sizeof e2)) {
      fc_model_free(&dm);
      continue;
    }
    char nm[32];
    snprintf(nm, sizeof nm, "draw_%02d.ini", i + 1);
    fc_out o;
    if (fc_out_open(&o, fc_path(p, sizeof p, sub, nm))) {
      fc_model_free(&dm);
      free(pp);
      snprintf(err, errsz, "%s: cannot write", p);
      return -1;
    }
    fc_prov_write(o.f, pv, "# ");
    fprintf(o.f,
            "# draw %d of %d from the Gauss-Newton covariance of the fit %s (fnv1a64:%016llx), seed %ld, clipped to "
            "the bounds;\n"
            "# ../params.ini is the fitted set, ../report.md says what the data leave open\n",
            i + 1, POSTERIOR_DRAWS, s->path, (unsigned long long)s->checksum, s->seed);
    char *txt = fc_model_print(&dm);
    fc_model_free(&dm);
    if (!txt) {
      fc_out_abort(&o);
      free(pp);
      snprintf(err, errsz, "out of memory");
      return -1;
    }
    fputs(txt, o.f);
    free(txt);
    if (fc_out_commit(&o)) {
      free(pp);
      snprintf(err, errsz, "%s: write failed", p);
      return -1;
    }
  }
  free(pp);
  return 0;
}

static int write_tables(const fc_fitspec *s, const fc_fit_result *r, const fc_prov *pv, const char *dir, char *err,
                        size_t errsz) {
  char p[1100];
  fc_out o;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "parameters.csv"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# se: Gauss-Newton standard error with the priors; se_data: from the data alone (empty: not "
               "determined); shift in prior SDs; "
               "on_kink: the optimum sits where a prediction's slope jumps (se and determined_by_data do not hold "
               "there), dS_below and dS_above: the one-sided derivatives "
               "of the data part of S there, per unit of the parameter\n");
  fprintf(o.f, "name,unit,lo,hi,prior_mean,prior_sd,base,fitted,se,se_data,shift_prior_sd,determined_by_data,at_bound,"
               "on_kink,dS_below,dS_above\n");
  for (int k = 0; k < s->npar; k++) {
    const fc_fitpar *q = &s->par[k];
    fprintf(o.f, "%s,%s,%.6g,%.6g,%.6g,%.6g,%.8g,%.8g,%.4g,%.4g,%.4g,%d,%d,", q->name, pkind_unit_of(q->kind, q->idx),
            q->lo, q->hi, q->has_prior ? q->mu : NAN, q->has_prior ? q->sd : NAN, r->p0[k], r->p[k], r->se[k],
            r->se_data[k], q->has_prior ? (r->p[k] - q->mu) / q->sd : NAN, !r->unidentified[k], r->at_bound[k]);
    fprintf(o.f, "%d,%.4g,%.4g\n", r->kink[k], r->dS_below[k], r->dS_above[k]);
  }
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", p);
    return -1;
  }
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "residuals.csv"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# one line per measured value: base model, fitted model, and the cross-validated prediction (the fit "
               "without the value's fold; for a test set's "
               "value, fold test, the fitted model's, made without it); "
               "scaled residuals are (prediction - measured) / sd; fitted_se: the fitted prediction's standard error "
               "from the parameters' Gauss-Newton covariance; empty where a solve did not converge\n");
  fprintf(
      o.f,
      "set,kind,csv_line,label,value,fold,measured,sd,base,fitted,cv,scaled_base,scaled_fitted,scaled_cv,fitted_se\n");
  for (int i = 0; i < s->nrow; i++) {
    const fc_fitrow *w = &s->row[i];
    int off = offset_of(s, i);
    for (int v = 0; v < w->nv; v++) {
      double b = r->ok0[i] ? r->pred0[off + v] : NAN, f = r->ok[i] ? r->pred[off + v] : NAN,
             c = r->ok_cv[i] ? r->pred_cv[off + v] : NAN;
      char fold[16];
      if (r->fold_of_row[i] < 0) snprintf(fold, sizeof fold, "test");
      else snprintf(fold, sizeof fold, "%d", r->fold_of_row[i]);
      fprintf(o.f, "%s,%s,%d,%s,%s,%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g,%.4g,%.4g,%.4g\n", s->set[w->set].name,
              fc_fit_dkind_name[s->set[w->set].kind], w->line, w->label, w->vname[v], fold, w->y[v], w->sd[v], b, f, c,
              (b - w->y[v]) / w->sd[v], (f - w->y[v]) / w->sd[v], (c - w->y[v]) / w->sd[v],
              r->ok[i] ? r->pred_se[off + v] : NAN);
    }
  }
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", p);
    return -1;
  }
  return 0;
}

/* ------------------------------------------------------------------ figures */

static int fig_forces(const fc_fitspec *s, const fc_fit_result *r, const fc_prov *pv, const char *dir, char *err,
                      size_t errsz) {
  int rows[64], n = 0;
  for (int i = 0; i < s->nrow && n < 64; i++)
    if (s->set[s->row[i].set].kind == FC_DK_TIPFORCE) rows[n++] = i;
  if (!n) return 0;
  fc_plot pl;
  if (fc_plot_begin(&pl, pv, 1200, 560, 2, 1)) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  static const int cols[3] = {FC_C_BLACK, FC_C_RED, FC_C_BLUE};
  for (int pane = 0; pane < 2; pane++) {
    int b = pane ? 2 : 1; /* the second axis: Y or Z */
    double lim = 0;
    for (int k = 0; k < n; k++) {
      const fc_fitrow *w = &s->row[rows[k]];
      int off = offset_of(s, rows[k]);
      double vals[6] = {w->y[0], w->y[b], r->pred[off], r->pred[off + b], r->pred_cv[off], r->pred_cv[off + b]};
      for (int v = 0; v < 6; v++)
        if (isfinite(vals[v]) && fabs(vals[v]) > lim) lim = fabs(vals[v]);
    }
    lim = lim > 0 ? 1.15 * lim : 1;
    fc_plot_panel(&pl, -lim, lim, -lim, lim, 1, "X (N)", pane ? "Z (N)" : "Y (N)",
                  pane ? "data frame X-Z" : "data frame X-Y");
    for (int k = 0; k < n; k++) {
      const fc_fitrow *w = &s->row[rows[k]];
      int off = offset_of(s, rows[k]);
      const double *v3[3] = {w->y, r->pred + off, r->pred_cv + off};
      const int *okv[3] = {NULL, r->ok, r->ok_cv};
      for (int c = 0; c < 3; c++) {
        if (okv[c] && !okv[c][rows[k]]) continue;
        fc_plot_arrow(&pl, 0, 0, v3[c][0], v3[c][b], cols[c], c ? 1.5 : 2.5);
      }
      char lab[64];
      snprintf(lab, sizeof lab, "%.12s", w->label);
      char *sp = strchr(lab, ' ');
      if (sp) *sp = 0;
      fc_plot_text(&pl, w->y[0] * 1.06, w->y[b] * 1.06, w->y[0] < 0 ? 1 : 0, lab);
    }
    if (!pane) {
      const char *txt[3] = {"measured", "fitted", "cross-validated"};
      int kind[3] = {0, 0, 0};
      fc_plot_legend(&pl, 3, txt, cols, kind, 3);
    }
  }
  char p[1100];
  return fc_plot_end(&pl, fc_path(p, sizeof p, dir, "forces.png"), err, errsz);
}

static int fig_parity(const fc_fitspec *s, const fc_fit_result *r, const fc_prov *pv, const char *dir, char *err,
                      size_t errsz) {
  int nv = r->nv;
  double *x = malloc(sizeof(double) * (size_t)nv * 6), *yf = x + nv, *yc = x + 2 * nv, *xf = x + 3 * nv,
         *xc = x + 4 * nv, *xt = x + 5 * nv;
  double *yt = malloc(sizeof(double) * (size_t)nv);
  if (!x || !yt) {
    free(x);
    free(yt);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  int nf = 0, nc = 0, nt = 0;
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < s->nrow; i++) {
    int off = offset_of(s, i);
    const int test = r->fold_of_row[i] < 0; /* a test set's row: its own marker, the fitted model's prediction */
    for (int v = 0; v < s->row[i].nv; v++) {
      /* in units of each value's uncertainty: one picture for forces, angles and lengths */
      double m = s->row[i].y[v] / s->row[i].sd[v];
      if (test) {
        if (r->ok[i]) {
          xt[nt] = m;
          yt[nt++] = r->pred[off + v] / s->row[i].sd[v];
        }
      } else {
        if (r->ok[i]) {
          xf[nf] = m;
          yf[nf++] = r->pred[off + v] / s->row[i].sd[v];
        }
        if (r->ok_cv[i]) {
          xc[nc] = m;
          yc[nc++] = r->pred_cv[off + v] / s->row[i].sd[v];
        }
      }
      double c[3] = {m, r->ok[i] ? r->pred[off + v] / s->row[i].sd[v] : m,
                     r->ok_cv[i] ? r->pred_cv[off + v] / s->row[i].sd[v] : m};
      for (int a = 0; a < 3; a++) {
        if (c[a] < lo) lo = c[a];
        if (c[a] > hi) hi = c[a];
      }
    }
  }
  double pad = 0.08 * (hi - lo + 1e-9);
  lo -= pad;
  hi += pad;
  fc_plot pl;
  if (fc_plot_begin(&pl, pv, 700, 660, 1, 1)) {
    free(x);
    free(yt);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  fc_plot_panel(&pl, lo, hi, lo, hi, 1, "measured / sd", "predicted / sd", "parity (every value, in its own sd)");
  double dx[2] = {lo, hi};
  fc_plot_line(&pl, 2, dx, dx, FC_C_GRAY, 1, 1);
  fc_plot_points(&pl, nf, xf, yf, FC_C_RED, 1.4);
  fc_plot_points(&pl, nc, xc, yc, FC_C_BLUE, 1.0);
  if (nt) fc_plot_points(&pl, nt, xt, yt, FC_C_GREEN, 1.4);
  const char *txt[3] = {"fitted", "cross-validated", "test sets (never fitted)"};
  int cols[3] = {FC_C_RED, FC_C_BLUE, FC_C_GREEN}, kind[3] = {1, 1, 1};
  fc_plot_legend(&pl, nt ? 3 : 2, txt, cols, kind, 2);
  char p[1100];
  int rc = fc_plot_end(&pl, fc_path(p, sizeof p, dir, "parity.png"), err, errsz);
  free(x);
  free(yt);
  return rc;
}

static int fig_shifts(const fc_fitspec *s, const fc_fit_result *r, const fc_prov *pv, const char *dir, char *err,
                      size_t errsz) {
  int np = s->npar;
  double lim = 3;
  double xs[FC_FIT_MAXP], ys[FC_FIT_MAXP], e[FC_FIT_MAXP];
  for (int k = 0; k < np; k++) {
    const fc_fitpar *q = &s->par[k];
    double sc = q->has_prior ? q->sd : 0.25 * (q->hi - q->lo);
    double mu = q->has_prior ? q->mu : r->p0[k];
    xs[k] = (r->p[k] - mu) / sc;
    e[k] = r->se[k] / sc;
    ys[k] = np - k;
    if (fabs(xs[k]) + e[k] > lim) lim = fabs(xs[k]) + e[k];
  }
  fc_plot pl;
  if (fc_plot_begin(&pl, pv, 1000, 140 + 34 * np, 1, 1)) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  char labs[FC_FIT_MAXP][96];
  const char *lp[FC_FIT_MAXP];
  for (int k = 0; k < np; k++) {
    snprintf(labs[k], sizeof labs[k], "%s%s", s->par[k].name, r->unidentified[k] ? " (not determined)" : "");
    lp[k] = labs[k];
  }
  fc_plot_panel_rows(&pl, -1.15 * lim, 1.15 * lim, np, lp, 0.33,
                     "shift from the prior mean (prior SDs); bars +-1 standard error; grey: not determined",
                     "fitted parameters");
  double zx[2] = {0, 0}, zy[2] = {0.3, np + 0.7};
  fc_plot_line(&pl, 2, zx, zy, FC_C_GRAY, 1, 1);
  for (int k = 0; k < np; k++) {
    double bx[2] = {xs[k] - e[k], xs[k] + e[k]}, by[2] = {ys[k], ys[k]};
    if (isfinite(e[k])) fc_plot_line(&pl, 2, bx, by, r->unidentified[k] ? FC_C_GRAY : FC_C_BLUE, 2, 0);
    fc_plot_points(&pl, 1, &xs[k], &ys[k], r->unidentified[k] ? FC_C_GRAY : FC_C_RED, 1.6);
  }
  char p[1100];
  return fc_plot_end(&pl, fc_path(p, sizeof p, dir, "shifts.png"), err, errsz);
}

/* ------------------------------------------------------------------ report */

static const char *const contact_word[4] = {"none", "pin", "weld", "plane"};

/* the loading of a proposal as `solve` arguments */
static void prop_loading(const fc_model *m, const fc_proposal *p, char *buf, size_t n) {
  size_t k = 0;
  buf[0] = 0;
  for (int t = 0; t < m->nt && k < n; t++)
    if (p->t[t] > 0) k += (size_t)snprintf(buf + k, n - k, "%s%s=weight:%.3g", k ? " " : "", m->tname[t], p->t[t]);
}

static int write_proposals(const fc_model *m, const fc_fitspec *s, const fc_fit_result *r, const fc_proposals *pr,
                           const fc_prov *pv, const char *dir, FILE *rep, char *err, size_t errsz) {
  fprintf(rep, "\n## Next experiment\n\n");
  if (s->prop_single)
    fprintf(rep,
            "Single-tendon loads only (`--single`): each tendon alone at the round weights 1, 2, 5, 10, 20, 50, 100 "
            "and 200 N up to %g N (or its maximal force), what a lab hangs.\n\n",
            pr->max_N);
  fprintf(rep,
          "Candidate models: %s (%d). Candidate loadings: at each of the %d [propose] postures, each tendon alone at "
          "%g N (or its maximal force "
          "if lower) and %d Sobol combinations of all six within 0..%g N (each weight to 0.5 N), the fingertip %s; %d "
          "scored, %d left out "
          "because a "
          "candidate model has no steady state there. Listed: the loadings where the candidates' predicted fingertip "
          "forces "
          "(base frame) disagree most, as the rms distance from their mean, no two nearly the same loading (cosine > "
          "0.98) at "
          "one posture. Measuring these tells the candidates apart best.\n\n",
          pr->by_topology
              ? "the ranked topologies' fitted sets"
              : "parameter vectors drawn from the fit's Gauss-Newton covariance (seeded, clipped to the bounds)",
          pr->nmodels, s->nprop_post, pr->max_N, s->prop_samples, pr->max_N, contact_word[pr->contact], pr->ncand,
          pr->nskip);
  /* the covariance is the smooth fit's: along a parameter on a kink of the data it does not hold */
  int nk = 0;
  for (int k = 0; k < s->npar; k++) nk += !pr->by_topology && pr->n && r->kink[k];
  if (nk) {
    fprintf(rep, "The covariance takes the fit to be smooth, and %d parameter%s on a kink of the data (above): along ",
            nk, nk == 1 ? " rests" : "s rest");
    for (int k = 0, i = 0; k < s->npar; k++)
      if (r->kink[k]) fprintf(rep, "%s`%s`", i++ ? ", " : "", s->par[k].name);
    fprintf(rep, " the samples' spread is that approximation's, not what the data leave open, so the spreads below are "
                 "indicative there.\n\n");
  }
  if (pr->by_topology) {
    fprintf(rep, "Models: ");
    for (int m = 0; m < pr->nmodels && m < 16; m++) fprintf(rep, "%s%d `%s`", m ? ", " : "", m + 1, pr->model_name[m]);
    fprintf(rep, ".\n\n");
  }
  if (pr->n == 0)
    fprintf(rep,
            "**No candidate loading tells the candidates apart**: the largest spread is %.2g N, below %s N, within the "
            "steady states' precision. The parameters they differ in "
            "do not act on the fingertip force of a tendon loading at these postures (a maximal force, for one, acts "
            "only on maximal forces): measure what they act on instead.\n",
            pr->top, FC_PROP_MIN_SPREAD_TEXT);
  else if (pr->flat)
    fprintf(rep,
            "Only %d loading%s (no two nearly the same) spread%s the candidates' forces by more than %s N; the others "
            "differ within the steady states' precision.\n\n",
            pr->n, pr->n == 1 ? "" : "s", pr->n == 1 ? "s" : "", FC_PROP_MIN_SPREAD_TEXT);
  if (pr->n)
    fprintf(rep, "| rank | posture | loading | spread (N) | mean force x, y, z (N) | range x | range y | range z "
                 "|\n|---|---|---|---|---|---|---|---|\n");
  for (int i = 0; i < pr->n; i++) {
    const fc_proposal *p = &pr->p[i];
    char ld[256];
    prop_loading(m, p, ld, sizeof ld);
    fprintf(rep, "| %d | %s | %s | %.3g | %.3g, %.3g, %.3g | %.3g..%.3g | %.3g..%.3g | %.3g..%.3g |\n", i + 1,
            p->posture, ld, p->spread, p->mean[0], p->mean[1], p->mean[2], p->lo[0], p->hi[0], p->lo[1], p->hi[1],
            p->lo[2], p->hi[2]);
  }
  fprintf(rep, "\nTable: `proposals.csv` (with each topology's prediction).\n");
  char path[1100];
  fc_out o;
  if (fc_out_open(&o, fc_path(path, sizeof path, dir, "proposals.csv"))) {
    snprintf(err, errsz, "%s: cannot write", path);
    return -1;
  }
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# contact %s; forces in the base frame; candidates: %s\n", contact_word[pr->contact],
          pr->by_topology ? "topologies" : "covariance samples");
  fprintf(o.f, "rank,posture,ab_deg,mcp_deg,pip_deg,dip_deg");
  for (int t = 0; t < m->nt; t++) fprintf(o.f, ",%s_N", m->tname[t]);
  fprintf(o.f, ",spread_N,mean_x_N,mean_y_N,mean_z_N,min_x_N,max_x_N,min_y_N,max_y_N,min_z_N,max_z_N");
  if (pr->by_topology)
    for (int m = 0; m < pr->nmodels && m < 16; m++)
      fprintf(o.f, ",%s_x_N,%s_y_N,%s_z_N", pr->model_name[m], pr->model_name[m], pr->model_name[m]);
  fprintf(o.f, "\n");
  for (int i = 0; i < pr->n; i++) {
    const fc_proposal *p = &pr->p[i];
    fprintf(o.f, "%d,%s", i + 1, p->posture);
    for (int j = 0; j < FC_NJ; j++) fprintf(o.f, ",%.6g", p->q[j] * 180 / M_PI);
    for (int t = 0; t < m->nt; t++) fprintf(o.f, ",%.6g", p->t[t]);
    fprintf(o.f, ",%.6g,%.6g,%.6g,%.6g", p->spread, p->mean[0], p->mean[1], p->mean[2]);
    for (int a = 0; a < 3; a++) fprintf(o.f, ",%.6g,%.6g", p->lo[a], p->hi[a]);
    if (pr->by_topology)
      for (int m = 0; m < pr->nmodels && m < 16; m++)
        fprintf(o.f, ",%.6g,%.6g,%.6g", p->pred[m][0], p->pred[m][1], p->pred[m][2]);
    fprintf(o.f, "\n");
  }
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", path);
    return -1;
  }
  return 0;
}

/* the cross-validated mean squared scaled residual of b less a's, paired over the conditions both
   predict: the mean of the per-condition differences (each condition's sum over its values, over
   the mean values a condition has) and its standard error; the number of conditions */
static int cv_paired(const fc_fitspec *s, const fc_fit_result *a, const fc_fit_result *b, double *mean, double *se) {
  double sum = 0, sum2 = 0;
  int n = 0, nv = 0;
  for (int i = 0, off = 0; i < s->nrow; off += s->row[i].nv, i++) {
    if (!a->ok_cv[i] || !b->ok_cv[i] || a->fold_of_row[i] < 0)
      continue; /* (a test set's rows are not cross-validated) */
    double d = 0;
    for (int v = 0; v < s->row[i].nv; v++) {
      double ea = (a->pred_cv[off + v] - s->row[i].y[v]) / s->row[i].sd[v],
             eb = (b->pred_cv[off + v] - s->row[i].y[v]) / s->row[i].sd[v];
      d += eb * eb - ea * ea;
    }
    sum += d;
    sum2 += d * d;
    n++;
    nv += s->row[i].nv;
  }
  if (n < 2) return n;
  const double per = (double)n / nv; /* a condition's sum into the mean over values */
  const double md = sum / n, sd = sqrt(fmax(0, (sum2 - n * md * md) / (n - 1)));
  *mean = md * per;
  *se = sd / sqrt((double)n) * per;
  return n;
}

int fc_fit_write(const fc_model *base, const fc_fitspec *s, const fc_fit_result *r, const fc_fit_topo *topo, int ntopo,
                 const fc_prov *pv, const fc_proposals *prop, const char *dir, char *err, size_t errsz) {
  fc_model fitted;
  if (fc_fit_model(base, s, r->p, &fitted, err, errsz)) return -1;
  int rc = write_params(&fitted, s, pv, dir, err, errsz);
  uint64_t fsum = fitted.checksum;
  fc_model_free(&fitted);
  if (rc || write_tables(s, r, pv, dir, err, errsz) || write_posterior(base, s, r, pv, dir, err, errsz)) return -1;
  if (fig_forces(s, r, pv, dir, err, errsz) || fig_parity(s, r, pv, dir, err, errsz) ||
      fig_shifts(s, r, pv, dir, err, errsz))
    return -1;
  char p[1100];
  fc_out o;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "report.md"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  FILE *f = o.f;
  fprintf(f, "# Fit `%s`\n\n```\n", s->name);
  fc_prov_write(f, pv, "");
  fprintf(f, "```\n\n");
  fprintf(f,
          "Fit file `%s` (fnv1a64:%016llx), seed %ld. Base model `%s` (fnv1a64:%016llx). Fitted parameter set: "
          "`params.ini` "
          "(fnv1a64:%016llx), usable as `--model %s/params.ini` by every command.\n\n",
          s->path, (unsigned long long)s->checksum, s->seed, base->name, (unsigned long long)base->checksum,
          (unsigned long long)fsum, fc_outdir_shown(dir));
  int ntestsets = 0;
  for (int k = 0; k < s->nset; k++) ntestsets += s->set[k].test;
  fprintf(f,
          "## What it was fitted to%s\n\n| data set | kind | file | rows | values | weight | set-up | fnv1a64 "
          "|\n|---|---|---|---|---|---|---|---|\n",
          ntestsets ? " (and tested on)" : "");
  for (int k = 0; k < s->nset; k++) {
    const fc_fitset *d = &s->set[k];
    int nr = 0, nv = 0;
    for (int i = 0; i < s->nrow; i++)
      if (s->row[i].set == k) {
        nr++;
        nv += s->row[i].nv;
      }
    char setup[200] = "";
    if (d->kind == FC_DK_TIPFORCE)
      snprintf(setup, sizeof setup, "%s contact, data frame %s of the base frame", fc_contact_name[d->contact],
               d->frame_text);
    else if (d->kind == FC_DK_MAXFORCE)
      snprintf(setup, sizeof setup, "%s definition%s",
               d->static_def ? "static (exact over slack patterns)" : "compliant (tangent zonotope)",
               d->static_def ? "" : "");
    else if (d->kind == FC_DK_ANGLES)
      snprintf(setup, sizeof setup, "free finger, change from the unloaded steady state");
    else if (d->kind == FC_DK_TENSION) snprintf(setup, sizeof setup, "posture locked");
    else if (d->kind == FC_DK_SHARED)
      snprintf(setup, sizeof setup, "static set, the force shared by every available tendon with least %s t/fmax",
               d->effort ? "largest" : "sum of");
    else snprintf(setup, sizeof setup, "tendon excursion over a joint motion");
    fprintf(f, "| %s%s | %s | `%s` | %d | %d | %g | %s | %016llx |\n", d->name,
            d->test ? " (**test set: not fitted**)" : "", fc_fit_dkind_name[d->kind], d->file, nr, nv, d->weight, setup,
            (unsigned long long)d->checksum);
  }
  fprintf(
      f,
      "\nThe fit minimises S = sum w ((prediction - measured) / sd)^2 + sum ((p - prior mean) / prior sd)^2 over the "
      "box of bounds: "
      "a global phase (NLopt CRS2-LM, %d evaluations, seeded %ld), then a local one (GSL trust-region "
      "Levenberg-Marquardt, in "
      "variables that keep every parameter inside its bounds), then a derivative-free polish from where that stops "
      "(NLopt Sbplx, a Nelder-Mead variant "
      "at ease with the kinks of the maximal forces, until a step changes S by less than 1e-4, about 1 %% of a "
      "standard error). %s "
      "Each prediction is a converged steady state (maximal forces: the best LP optimum over the network's slack "
      "patterns). Standard errors are the Gauss-Newton covariance at the optimum (data and priors); a parameter is "
      "**not "
      "determined by the data** when the data alone would pin it down less well than its prior spread (its standard "
      "error from the data rows alone, with directions the data do not see at all (singular value below 1e-10 of the "
      "largest) counted as infinite for every parameter loading on them by more than 0.1, exceeds its prior SD).\n\n",
      r->global_evals, s->seed,
      r->ift ? "Jacobians: the steady-state rows (fingertip forces, angles, tensions) by the implicit function theorem "
               "on the "
               "equilibrium (the exact Hessian with the active limits; docs/model.md section 9), the maximal forces "
               "(LP optima, "
               "piecewise linear in the parameters) and excursions by central differences of the residuals."
             : "Jacobians are central differences of the residuals (a free parameter is also a group's member, so the "
               "model's value is a product of two free parameters).");
  /* how the local phases ended: a fit is a number only where its optimiser says it stopped at one */
  fprintf(f, "Local phase: %d Levenberg-Marquardt iterations, stopped at S %.6g (%s); ", r->local_iters, r->cost_lm,
          r->lm_stop);
  if (!s->polish_evals) fprintf(f, "no polish (`polish_evals = 0`): S's minimum is not checked beyond it.");
  else if (r->polish_capped)
    fprintf(f,
            "the polish lowered S to %.6g and **stopped at its cap of %d evaluations while still lowering it**: the "
            "fitted values are where the search stopped, "
            "not a minimum it found (a larger `polish_evals` goes on).",
            r->cost, s->polish_evals);
  else if (r->cost < r->cost_lm)
    fprintf(f,
            "the polish lowered S further, to %.6g, and stopped after %d evaluations, its last step lowering it by "
            "less than 1e-4: a minimum to that tolerance.",
            r->cost, r->polish_evals);
  else
    fprintf(f,
            "the polish found S no lower by 1e-4 in %d evaluations: the least-squares phase had reached a minimum to "
            "that tolerance.",
            r->polish_evals);
  if (s->polish_evals && r->cv_polish_capped)
    fprintf(f, " In %d of the %d cross-validation folds the polish stopped at its cap.", r->cv_polish_capped, r->nfold);
  fprintf(f, "\n\n");
  char aicc[64];
  if (isfinite(r->aicc)) snprintf(aicc, sizeof aicc, "AICc %.4g", r->aicc);
  else snprintf(aicc, sizeof aicc, "AICc undefined (needs more values than free parameters + 1)");
  char cvs[160];
  if (!s->cv_kfold) snprintf(cvs, sizeof cvs, "leave one condition out, %d folds", r->nfold);
  else if (s->cv_kfold == FC_CV_SETS)
    snprintf(cvs, sizeof cvs, "leave one data set out: each set predicted by the fit to the others, %d folds",
             r->nfold);
  else if (r->nfold < s->cv_kfold)
    snprintf(cvs, sizeof cvs, "folds:%d asked of %d conditions: one condition a fold, %d folds", s->cv_kfold, r->nfold,
             r->nfold);
  else snprintf(cvs, sizeof cvs, "%d seeded folds of the conditions", r->nfold);
  fprintf(f,
          "S: %.4g at the base model, %.4g fitted (data part %.4g over %d values). RMS scaled residual: training %.3f, "
          "**cross-validated %.3f** (%s). %s with %d free parameters. %.1f s.\n\n",
          r->cost0, r->cost, r->chi2_data, r->nv_train, r->train_rms, r->cv_rms, cvs, aicc, r->np, r->seconds);
  if (r->nv_test)
    fprintf(f,
            "**Test sets (never fitted, predicted by the fitted model): RMS scaled residual %.3f over %d values** (the "
            "base model's %.3f). S, the training "
            "and cross-validated errors and the AICc above are of the fitted sets alone.\n\n",
            r->test_rms, r->nv_test, r->test_rms0);
  double e0[3], e1[3], e2[3], e3[3];
  /* the fitted rows' summaries, and the test sets' apart */
  int *okm = malloc(sizeof(int) * (size_t)s->nrow * 4), *ok0m = okm + s->nrow, *okcm = ok0m + s->nrow,
      *oktm = okcm + s->nrow;
  if (!okm) {
    fc_out_abort(&o);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  for (int i = 0; i < s->nrow; i++) {
    const int fitted = r->fold_of_row[i] >= 0;
    okm[i] = fitted && r->ok[i];
    ok0m[i] = fitted && r->ok0[i];
    okcm[i] = fitted && r->ok_cv[i];
    oktm[i] = !fitted && r->ok[i];
  }
  if (force_summary(s, r->pred0, ok0m, e0)) {
    force_summary(s, r->pred, okm, e1);
    force_summary(s, r->pred_cv, okcm, e2);
    fprintf(f,
            "Fingertip force vectors, mean over the rows (angle between measured and predicted projections; magnitude "
            "error in %% of the measured):\n\n"
            "| model | X-Y angle (deg) | X-Z angle (deg) | magnitude (%%) |\n|---|---|---|---|\n"
            "| base `%s` | %.1f | %.1f | %.1f |\n| fitted (on all rows) | %.1f | %.1f | %.1f |\n| cross-validated | "
            "%.1f | %.1f | %.1f |\n",
            base->name, e0[0], e0[1], e0[2], e1[0], e1[1], e1[2], e2[0], e2[1], e2[2]);
    if (force_summary(s, r->pred, oktm, e3))
      fprintf(f, "| test sets, fitted model | %.1f | %.1f | %.1f |\n", e3[0], e3[1], e3[2]);
    fprintf(f, "\n");
  } else if (force_summary(s, r->pred, oktm, e3))
    fprintf(f,
            "Fingertip force vectors of the test sets, fitted model, mean over the rows: X-Y angle %.1f deg, X-Z angle "
            "%.1f deg, magnitude %.1f %%.\n\n",
            e3[0], e3[1], e3[2]);
  free(okm);
  fprintf(f, "## Parameters\n\n| parameter | unit | bounds | prior | base | fitted | SE | SE from data alone | shift "
             "(prior SDs) | |\n|---|---|---|---|---|---|---|---|---|---|\n");
  int nunid = 0;
  for (int k = 0; k < s->npar; k++) {
    const fc_fitpar *q = &s->par[k];
    char pr[64] = "none";
    if (q->has_prior) snprintf(pr, sizeof pr, "%.4g +- %.3g", q->mu, q->sd);
    char sh[32] = "";
    if (q->has_prior) snprintf(sh, sizeof sh, "%+.2f", (r->p[k] - q->mu) / q->sd);
    const char *flag = r->kink[k]           ? "on a kink of the data (below)"
                       : r->unidentified[k] ? "not determined by the data"
                                            : "";
    nunid += r->unidentified[k];
    char se1[32], se2[32];
    fprintf(f, "| `%s` | %s | %.4g..%.4g | %s | %.4g | %.4g | %s | %s | %s | %s%s |\n", q->name,
            pkind_unit_of(q->kind, q->idx), q->lo, q->hi, pr, r->p0[k], r->p[k], se_text(se1, sizeof se1, r->se[k], 3),
            se_text(se2, sizeof se2, r->se_data[k], 3), sh, flag,
            r->at_bound[k] ? (r->at_bound[k] < 0 ? " at lower bound" : " at upper bound") : "");
  }
  fprintf(f, "\n![parameter shifts](shifts.png)\n\n");
  fprintf(f, "Singular values of the data Jacobian (columns in prior SDs): ");
  for (int k = 0; k < s->npar; k++) fprintf(f, "%s%.3g", k ? ", " : "", r->sv[k]);
  fprintf(f, ". ");
  if (nunid) {
    /* the direction the data see least */
    int kmin = s->npar - 1;
    fprintf(f, "%d of %d parameters are not determined by these data; the weakest direction (singular value %.3g) is",
            nunid, s->npar, r->sv[kmin]);
    for (int k = 0; k < s->npar; k++)
      if (fabs(r->sv_vec[k][kmin]) > 0.2) fprintf(f, " %+.2f `%s`", r->sv_vec[k][kmin], s->par[k].name);
    fprintf(f, ": there the fitted values are the priors' as much as the data's.\n\n");
  } else fprintf(f, "Every parameter is determined by the data.\n\n");
  int nkink = 0;
  for (int k = 0; k < s->npar; k++) nkink += r->kink[k];
  if (nkink) {
    fprintf(f,
            "**On a kink of the data.** %d parameter%s rest%s where a prediction's slope jumps: a maximal force is a "
            "linear program's optimum, piecewise linear in the parameters, "
            "and its slope changes where its limiting tendon does; a steady state's changes where an element of the "
            "extensor goes slack or taut or a joint reaches a limit. "
            "A fit pulled one way by the data and the other by the priors comes to rest exactly there. Its standard "
            "errors and the \"determined\" test above take the fit to be smooth and do not hold for %s; what the data "
            "say there is one-sided, in the derivatives of the data "
            "part of S on either side (one-sided differences over a hundredth of its prior spread, within which the "
            "polish stops):\n\n",
            nkink, nkink > 1 ? "s" : "", nkink > 1 ? "" : "s", nkink > 1 ? "them" : "it");
    for (int k = 0; k < s->npar; k++) {
      if (!r->kink[k]) continue;
      const int i = r->kink_value[k];
      int row = 0;
      while (row + 1 < s->nrow && offset_of(s, row + 1) <= i) row++;
      const fc_fitrow *w = &s->row[row];
      const double lo = r->dS_below[k], hi = r->dS_above[k], big = fmax(fabs(lo), fabs(hi));
      const char *side = "";
      if (lo < 0 && fabs(hi) <= 0.01 * big)
        side = ": the data hold it from below only (S rises if it decreases, not if it increases), and the prior sets "
               "where it rests on that side";
      else if (hi > 0 && fabs(lo) <= 0.01 * big)
        side = ": the data hold it from above only (S rises if it increases, not if it decreases), and the prior sets "
               "where it rests on that side";
      else if (lo < 0 && hi > 0) side = ": the data hold it from both sides, at a corner";
      else if (lo > 0 && hi > 0)
        side = ": the data pull it down on both sides, more steeply on one; its prior holds it";
      else if (lo < 0 && hi < 0) side = ": the data pull it up on both sides, more steeply on one; its prior holds it";
      fprintf(f,
              "- `%s`: the slope of %s %s (CSV line %d) %s jumps there; dS_data/d(%s) is %.4g per %s below and %.4g "
              "above%s.\n",
              s->par[k].name, s->set[w->set].name, w->label, w->line, w->vname[i - offset_of(s, row)], s->par[k].name,
              lo, pkind_unit_of(s->par[k].kind, s->par[k].idx), hi, side);
    }
    fprintf(f, "\n");
  }
  fprintf(f, "Correlations (fitted, with priors):\n\n| |");
  for (int k = 0; k < s->npar; k++) fprintf(f, " %d |", k + 1);
  fprintf(f, "\n|---|");
  for (int k = 0; k < s->npar; k++) fprintf(f, "---|");
  fprintf(f, "\n");
  for (int a = 0; a < s->npar; a++) {
    fprintf(f, "| %d `%s` |", a + 1, s->par[a].name);
    for (int b = 0; b < s->npar; b++) fprintf(f, " %.2f |", r->corr[a][b]);
    fprintf(f, "\n");
  }
  fprintf(f, "\n## Residuals\n\nMeasured, base model, fitted, and cross-validated (predicted by the fit made without "
             "the row's fold). The fitted value's +- is its "
             "standard error from the parameters' Gauss-Newton covariance (data and priors: what the fit leaves open "
             "about the prediction, not the measurement's "
             "uncertainty; unbounded where it depends on a direction neither the data nor the priors fix; for a "
             "parameter on a kink of the data it does not hold).\n\n"
             "| set | row (CSV line) | value | measured | sd | base | fitted | cross-validated | fold "
             "|\n|---|---|---|---|---|---|---|---|---|\n");
  for (int i = 0; i < s->nrow; i++) {
    const fc_fitrow *w = &s->row[i];
    int off = offset_of(s, i);
    for (int v = 0; v < w->nv; v++) {
      char b[32] = "not converged", c1[80] = "not converged", c2[32] = "not converged";
      if (r->ok0[i]) snprintf(b, sizeof b, "%.4g", r->pred0[off + v]);
      char pse[32];
      if (r->ok[i])
        snprintf(c1, sizeof c1, "%.4g +- %s", r->pred[off + v], se_text(pse, sizeof pse, r->pred_se[off + v], 2));
      if (r->ok_cv[i]) snprintf(c2, sizeof c2, "%.4g", r->pred_cv[off + v]);
      char fold[16];
      if (r->fold_of_row[i] < 0) snprintf(fold, sizeof fold, "test");
      else snprintf(fold, sizeof fold, "%d", r->fold_of_row[i] + 1);
      fprintf(f, "| %s | %s (%d) | %s | %.4g | %.3g | %s | %s | %s | %s |\n", s->set[w->set].name, w->label, w->line,
              w->vname[v], w->y[v], w->sd[v], b, c1, c2, fold);
    }
  }
  int any_force = 0;
  for (int i = 0; i < s->nrow; i++) any_force |= s->set[s->row[i].set].kind == FC_DK_TIPFORCE;
  if (any_force) {
    fprintf(f, "\nPer force row: angle errors (deg) in X-Y / X-Z and magnitude error (%%), fitted and "
               "cross-validated:\n\n| row | fitted | cross-validated |\n|---|---|---|\n");
    for (int i = 0; i < s->nrow; i++) {
      if (s->set[s->row[i].set].kind != FC_DK_TIPFORCE) continue;
      int off = offset_of(s, i);
      double a, b, c, a2, b2, c2;
      fc_fit_force_errors(s->row[i].y, r->pred + off, &a, &b, &c);
      fc_fit_force_errors(s->row[i].y, r->pred_cv + off, &a2, &b2, &c2);
      fprintf(f, "| %s | %.1f / %.1f / %.1f | %.1f / %.1f / %.1f |\n", s->row[i].label, a, b, c, a2, b2, c2);
    }
    fprintf(f, "\n![measured and predicted force vectors](forces.png)\n");
  }
  fprintf(f, "\n![parity](parity.png)\n\n## Cross-validation\n\n| fold | held-out rows | RMS scaled residual "
             "|\n|---|---|---|\n");
  for (int k = 0; k < r->nfold; k++) {
    fprintf(f, "| %d |", k + 1);
    for (int i = 0; i < s->nrow; i++)
      if (r->fold_of_row[i] == k) fprintf(f, " %s;", s->row[i].label);
    fprintf(f, " | %.3f |\n", r->fold_rms[k]);
  }
  fprintf(f, "\nEach fold is refitted from the base values (global and local phase) without its rows. A parameter that "
             "only the held-out "
             "rows inform goes back to its prior in that fold, so the cross-validated error is what these data can "
             "vouch for: a "
             "parameter seen by one condition alone (a tendon's own moment arms under a single-tendon load) is not "
             "validated by "
             "the others.\n\n");
  if (ntopo > 0) {
    fprintf(
        f,
        "## Topologies\n\nThe same fit (parameters, data, priors, seed) with each network, ranked by cross-validated "
        "error. "
        "Beside each, how far its cross-validated mean squared scaled residual is above the best network's, with the "
        "standard "
        "error of that difference paired over the conditions (each condition's squared residuals of the two networks "
        "differenced, the mean and its SE over the conditions both predict): a difference within about two of its SEs "
        "is "
        "one these data do not resolve.\n\n"
        "| rank | model | fnv1a64 | CV RMS | CV MSE above the best (+- SE) | training RMS | free parameters | AICc "
        "|%s\n|---|---|---|---|---|---|---|---|%s\n",
        r->nv_test ? " test sets' RMS |" : "", r->nv_test ? "---|" : "");
    int order[16];
    for (int i = 0; i < ntopo; i++) order[i] = i;
    for (int i = 0; i < ntopo; i++)
      for (int j = i + 1; j < ntopo; j++) {
        double a = topo[order[i]].ok ? topo[order[i]].r.cv_rms : INFINITY,
               b = topo[order[j]].ok ? topo[order[j]].r.cv_rms : INFINITY;
        if (b < a) {
          int t = order[i];
          order[i] = order[j];
          order[j] = t;
        }
      }
    const fc_fit_topo *best = topo[order[0]].ok ? &topo[order[0]] : NULL;
    for (int i = 0; i < ntopo; i++) {
      const fc_fit_topo *t = &topo[order[i]];
      if (!t->ok) {
        fprintf(f, "| - | `%s` | | failed: %s | | | | |%s\n", t->model, t->err, r->nv_test ? " |" : "");
        continue;
      }
      char dmse[64] = "", aicc[32];
      if (t != best && best) {
        double m, se;
        int n = cv_paired(s, &best->r, &t->r, &m, &se);
        if (n > 1) snprintf(dmse, sizeof dmse, "%.3g +- %.2g (%d conditions)", m, se, n);
      }
      if (isfinite(t->r.aicc)) snprintf(aicc, sizeof aicc, "%.4g", t->r.aicc);
      else snprintf(aicc, sizeof aicc, "undefined");
      fprintf(f, "| %d | `%s` | %016llx | %.3f | %s | %.3f | %d | %s |", i + 1, t->model,
              (unsigned long long)t->checksum, t->r.cv_rms, dmse, t->r.train_rms, t->r.np, aicc);
      if (r->nv_test) fprintf(f, " %.3f |", t->r.test_rms);
      fprintf(f, "\n");
    }
    fprintf(f, "\nAICc = chi2 + 2k + 2k(k+1)/(n-k-1) with the data's chi2 at each optimum, k free parameters and n "
               "measured values.\n\n");
  }
  fprintf(f, "Tables: `parameters.csv`, `residuals.csv`%s.\n", ntopo ? ", `topologies.csv`" : "");
  if (prop && write_proposals(base, s, r, prop, pv, dir, f, err, errsz)) {
    fc_out_abort(&o);
    return -1;
  }
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", p);
    return -1;
  }
  if (ntopo > 0) {
    if (fc_out_open(&o, fc_path(p, sizeof p, dir, "topologies.csv"))) {
      snprintf(err, errsz, "%s: cannot write", p);
      return -1;
    }
    fc_prov_write(o.f, pv, "# ");
    fprintf(o.f, "model,checksum,ok,cv_rms,train_rms,free_parameters,aicc,chi2_data,test_rms\n");
    for (int i = 0; i < ntopo; i++)
      fprintf(o.f, "%s,fnv1a64:%016llx,%d,%.6g,%.6g,%d,%.6g,%.6g,%.6g\n", topo[i].model,
              (unsigned long long)topo[i].checksum, topo[i].ok, topo[i].ok ? topo[i].r.cv_rms : NAN,
              topo[i].ok ? topo[i].r.train_rms : NAN, topo[i].r.np, topo[i].ok ? topo[i].r.aicc : NAN,
              topo[i].ok ? topo[i].r.chi2_data : NAN, topo[i].ok ? topo[i].r.test_rms : NAN);
    if (fc_out_commit(&o)) {
      snprintf(err, errsz, "%s: write failed", p);
      return -1;
    }
  }
  return 0;
}

/* the candidate models of --propose: the topologies' fits, or samples from the covariance */
static int propose(const fc_model *models, const fc_fitspec *specs, const fc_fit_topo *tr, int nt, int nwant,
                   fc_proposals *pr, char *err, size_t errsz) {
  fc_model *cand = calloc(FC_PROP_MODELS, sizeof *cand); /* large: not on the stack */
  double(*P)[FC_FIT_MAXP] = calloc(FC_PROP_MODELS, sizeof *P);
  const fc_model *cp[FC_PROP_MODELS];
  if (!cand || !P) {
    free(cand);
    free(P);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  int nc = 0, by_topo = nt >= 2;
  char names[16][64];
  if (by_topo) {
    for (int k = 0; k < nt && nc < 16; k++) {
      if (!tr[k].ok || fc_fit_model(&models[k], &specs[k], tr[k].r.p, &cand[nc], err, errsz)) continue;
      snprintf(names[nc], sizeof names[nc], "%.63s", tr[k].model);
      cp[nc] = &cand[nc];
      nc++;
    }
  } else {
    if (fc_fit_sample_params(&specs[0], &tr[0].r, specs[0].prop_models, specs[0].seed, P)) {
      free(cand);
      free(P);
      snprintf(err, errsz, "out of memory");
      return -1;
    }
    for (int k = 0; k < specs[0].prop_models; k++) {
      if (fc_fit_model(&models[0], &specs[0], P[k], &cand[nc], err, errsz)) continue; /* a sample the model rejects */
      cp[nc] = &cand[nc];
      nc++;
    }
  }
  int rc = fc_fit_propose(cp, nc, &specs[0], nwant, pr, err, errsz);
  pr->by_topology = by_topo;
  for (int k = 0; k < nc && k < 16; k++)
    if (by_topo) memcpy(pr->model_name[k], names[k], sizeof pr->model_name[k]);
  for (int k = 0; k < nc; k++) fc_model_free(&cand[k]);
  free(cand);
  free(P);
  return rc;
}

fc_rc fc_fit_job(const char *file, const char *model, const char *topos, const char *out, int force, int threads,
                 int quick, int nprop, int single, const fc_prov *prov, FILE *msg, char *err, size_t errsz) {
  fc_prov pv[1] = {fc_prov_of(prov)}; /* with the base model and the seed */
  // the topologies to rank: every one is loaded (and its names resolved) before anything runs
  char tlist[16][512];
  int nt = 0;
  if (topos) {
    /* a comma-separated list: no empty item, no model twice */
    for (const char *p = topos;;) {
      const size_t len = strcspn(p, ",");
      if (nt == 16) {
        snprintf(err, errsz, "--topologies: at most 16 models");
        return FC_RC_BADINPUT;
      }
      if (len == 0 || len >= sizeof tlist[0]) {
        snprintf(err, errsz, "--topologies %s: an empty item (or a name too long); expected M1,M2,...", topos);
        return FC_RC_BADINPUT;
      }
      memcpy(tlist[nt], p, len);
      tlist[nt][len] = 0;
      for (int i = 0; i < nt; i++)
        if (!strcmp(tlist[i], tlist[nt])) {
          snprintf(err, errsz, "--topologies %s: %s is named twice", topos, tlist[nt]);
          return FC_RC_BADINPUT;
        }
      nt++;
      if (!p[len]) break;
      p += len + 1;
    }
    if (nt < 2) {
      snprintf(err, errsz, "--topologies %s: name at least two models to rank", topos);
      return FC_RC_BADINPUT;
    }
  }
  fc_fitspec *specs = calloc((size_t)(nt ? nt : 1), sizeof *specs);
  fc_model *models = calloc((size_t)(nt ? nt : 1), sizeof *models);
  fc_fit_topo *tr = calloc((size_t)(nt ? nt : 1), sizeof *tr);
  fc_proposals *prp = calloc(1, sizeof *prp);
  if (!specs || !models || !tr || !prp) {
    free(specs);
    free(models);
    free(tr);
    free(prp);
    snprintf(err, errsz, "out of memory");
    return FC_RC_NOMEM;
  }
  int nload = nt ? nt : 1;
  fc_rc rc = FC_RC_BADINPUT;
  int loaded = 0;
  for (int k = 0; k < nload; k++) {
    if (fc_fit_load_all(file, nt ? tlist[k] : model, &specs[k], &models[k], err, errsz)) goto done_bad;
    loaded++;
    specs[k].threads = threads;
    specs[k].progress = !nt;
    if (single) specs[k].prop_single = 1;
    if (quick) {
      specs[k].quick = 1;
      specs[k].global_evals = specs[k].global_evals / 10;
      specs[k].polish_evals = specs[k].polish_evals / 10;
      if (specs[k].local_iters > 20) specs[k].local_iters = 20;
    }
  }
  char dir[700];
  if (out) snprintf(dir, sizeof dir, "%s", out);
  else snprintf(dir, sizeof dir, "outputs/fit/%s", specs[0].name);
  if (!force) {
    FILE *probe = fopen(dir, "r");
    if (probe) {
      fclose(probe);
      snprintf(err, errsz, "%s: the output folder exists; pass --force to replace it", dir);
      goto done_bad;
    }
  }
  fc_prov_model(pv, models[0].name, models[0].checksum, specs[0].seed);
  // every topology's fit (the first one's is the report's main fit)
  for (int k = 0; k < nload; k++) {
    snprintf(tr[k].model, sizeof tr[k].model, "%s", nt ? tlist[k] : models[k].name);
    tr[k].checksum = models[k].checksum;
    if (nt) fc_progress("fit topologies", k, nt);
    tr[k].ok = fc_fit_run(&models[k], &specs[k], &tr[k].r, tr[k].err, sizeof tr[k].err) == 0;
    /* an answer is finite and no worse than the start it came from (the base model): else the search
       failed, whatever it said, and nothing is written */
    if (tr[k].ok) {
      const fc_fit_result *fr = &tr[k].r;
      int bad = !isfinite(fr->cost) || !(fr->cost <= fr->cost0 * (1 + 1e-9) + 1e-12);
      for (int a = 0; a < fr->np && !bad; a++) bad = !isfinite(fr->p[a]);
      if (bad) {
        tr[k].ok = 0;
        snprintf(tr[k].err, sizeof tr[k].err,
                 "the fit ended at S = %g against %g at the base model%s: no minimum was found (bounds or data "
                 "far outside what the model can take?); nothing written",
                 fr->cost, fr->cost0, isfinite(fr->cost) ? "" : " (not a finite number)");
      }
    }
    if (!tr[k].ok && k == 0) {
      snprintf(err, errsz, "fit: %s", tr[k].err);
      rc = FC_RC_NOCONV;
      goto done;
    }
  }
  if (nt) fc_progress("fit topologies", nt, nt);
  fc_proposals *const pr = prp;
  if (nprop > 0) {
    if (nt == 1 || (nt && !tr[0].ok)) {
      snprintf(err, errsz, "--propose: the topologies' fits failed");
      rc = FC_RC_NOCONV;
      goto done;
    }
    if (propose(models, specs, tr, nt, nprop, pr, err, errsz)) {
      rc = FC_RC_NOCONV;
      goto done;
    }
  }
  fc_outdir od;
  if (fc_outdir_begin(&od, dir, force, err, errsz)) goto done_bad;
  if (fc_fit_write(&models[0], &specs[0], &tr[0].r, nt ? tr : NULL, nt, pv, nprop > 0 ? pr : NULL, od.stage, err,
                   errsz) ||
      fc_outdir_commit(&od, pv, err, errsz)) {
    fc_outdir_abort(&od);
    rc = FC_RC_IO;
    goto done;
  }
  if (msg) { /* the headline: how far the fit moved S, and the error on data it did not see */
    const fc_fit_result *r0 = &tr[0].r;
    fprintf(msg, "fit %s: %d free parameters, %d values; S %.4g at the base model, %.4g fitted\n", specs[0].name,
            r0->np, r0->nv, r0->cost0, r0->cost);
    fprintf(msg, "  RMS scaled residual: training %.3f, cross-validated %.3f (%d folds)\n", r0->train_rms, r0->cv_rms,
            r0->nfold);
    fprintf(msg, "report in %s/report.md\n", dir);
  }
  if (nprop > 0 && msg) {
    fprintf(msg, "next experiment (%s): the loadings where the candidates disagree most\n",
            pr->by_topology ? "topologies" : "covariance samples");
    for (int i = 0; i < pr->n; i++) {
      char ld[256];
      prop_loading(&models[0], &pr->p[i], ld, sizeof ld);
      fprintf(msg, "%3d  %-16s %-60s spread %.3g N\n", i + 1, pr->p[i].posture, ld, pr->p[i].spread);
    }
  }
  rc = FC_RC_OK;
  goto done;
done_bad:
  rc = FC_RC_BADINPUT;
done:
  for (int k = 0; k < nload; k++) fc_fit_result_free(&tr[k].r);
  for (int k = 0; k < loaded; k++) {
    fc_fit_spec_free(&specs[k]);
    fc_model_free(&models[k]);
  }
  free(specs);
  free(models);
  free(tr);
  free(prp);
  return rc;
}
