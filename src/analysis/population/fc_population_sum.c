/* fc_population_sum.c: a population's summary tables (fc_population.h). */
#include "fc_population.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_sort.h>

#include "fc_design.h"
#include "fc_forces.h"
#include "fc_io.h"
#include "fc_plot.h"

/* the exact (Clopper-Pearson) 95 % interval of a share: k of n fingers; the population is a sample
   of n fingers, and a share of 54 % of 100 is 44..64 % */
static void share_ci(long k, long n, double *lo, double *hi) {
  *lo = k > 0 ? gsl_cdf_beta_Pinv(0.025, (double)k, (double)(n - k + 1)) : 0;
  *hi = k < n ? gsl_cdf_beta_Pinv(0.975, (double)(k + 1), (double)(n - k)) : 1;
}

/* an index for a three-decimal table: one that rounds to zero printed as 0.000, not -0.000 */
static double z3(double x) { return fabs(x) < 5e-4 ? 0 : x; }

/* the order of the values: numbers, then +inf (an assist not served, above every served finger),
   then NAN (no value) */
static int cmp_nan_last(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  int nx = isnan(x), ny = isnan(y);
  if (nx != ny) return nx - ny;
  if (nx) return 0;
  return (x > y) - (x < y);
}

long fc_population_sum_sorted(double *v, long n) {
  qsort(v, (size_t)n, sizeof *v, cmp_nan_last);
  long m = 0;
  while (m < n && !isnan(v[m])) m++;
  return m;
}

double fc_population_sum_quantile(const double *s, long m, double q) {
  if (m <= 0) return NAN;
  double h = q * (double)(m - 1);
  long lo = (long)floor(h);
  if (lo + 1 >= m || h == (double)lo) return s[lo];
  if (isinf(s[lo + 1])) return s[lo + 1]; /* between a served finger and one not served: not served */
  return s[lo] + (h - (double)lo) * (s[lo + 1] - s[lo]);
}

static const char *dist_text(const fc_dist *d, char *buf, size_t n) {
  if (d->kind == FC_DIST_UNIFORM) snprintf(buf, n, "uniform %g..%g", d->a, d->b);
  else
    snprintf(buf, n, "%s %g %g%s", d->kind == FC_DIST_NORMAL ? "normal" : "lognormal", d->a, d->b,
             isfinite(d->lo) || isfinite(d->hi) ? " (truncated)" : "");
  return buf;
}

/* a statistic in a report table: %.Ng, "not served" for +inf (an assist percentile that falls
   among the fingers no assist within the limits serves), or an empty cell where there is none
   (no finger with a value) */
static void md_num(char *b, size_t n, double v, int digits) {
  if (isfinite(v)) snprintf(b, n, "%.*g", digits, v);
  else if (v > 0) snprintf(b, n, "not served");
  else b[0] = 0;
}

/* what an output is, in words */
static void out_text(const fc_pop_out *o, char *def, size_t n) {
  switch (o->kind) {
  case FC_OUT_MAXFORCE:
    snprintf(def, n, "largest strictly %s force at %s, N (%s; 0 where it can exert none)", fc_kin_strict_name[o->dir],
             o->posture,
             o->static_def                   ? "exact static set"
             : o->contact == FC_CONTACT_WELD ? "compliant, welded"
                                             : "compliant, pinned");
    break;
  case FC_OUT_VOLUME:
    snprintf(def, n, "volume of the feasible force set at %s, N^3 (%s)", o->posture,
             o->static_def ? "exact static set" : "compliant, linear");
    break;
  case FC_OUT_COUPLING: snprintf(def, n, "DIP:PIP slope of the coupling protocol's flexion branch"); break;
  case FC_OUT_COUPLING_DIP:
    snprintf(def, n,
             "DIP angle at PIP %g deg on the coupling protocol's flexion branch, deg (empty where the branch does not "
             "reach it)",
             o->pip_deg);
    break;
  case FC_OUT_REACH_AREA:
    snprintf(def, n, "area of the reachable (PIP, DIP) set, %d tension samples, deg^2", o->samples);
    break;
  case FC_OUT_ASSIST:
    snprintf(
        def, n,
        "peak %s assist torque over design `%.180s`, N mm (unserved: no assist within its limits serves the finger)",
        o->joint == 0   ? "MCP"
        : o->joint == 1 ? "PIP"
                        : "DIP",
        o->design);
    break;
  case FC_OUT_ALONE:
    snprintf(def, n, "1 when the tendons alone deliver every force of design `%.200s`, else 0", o->design);
    break;
  }
}

typedef struct {
  long conv, meet, unserved; /* with a value (unserved among them: +inf), meeting the requirement */
  double top;                /* the largest number (an assist's: of the fingers served) */
  double mean, sd, q[9];     /* min p1 p5 p25 p50 p75 p95 p99 max */
  double ci[4][2];           /* the p1's, p5's, p95's and p99's distribution-free 95 % intervals (NAN: no such end) */
} ostat;

/* the largest k in -1..m with P(B <= k) <= a for B ~ binomial(m, p) (-1: none), by bisection on
   the increasing CDF: O(log m) evaluations, for a population of millions of fingers */
static long binom_floor(long m, double p, double a) {
  long lo = -1, hi = m; /* P(B <= lo) <= a (taken as true at -1), P(B <= hi) = 1 > a */
  while (hi - lo > 1) {
    long mid = lo + (hi - lo) / 2;
    if (gsl_cdf_binomial_P((unsigned)mid, p, (unsigned)m) <= a) lo = mid;
    else hi = mid;
  }
  return lo;
}

/* a distribution-free 95 % interval of the p-quantile from the m sorted values x: the order
   statistics x_(l) and x_(u) with l the largest and u the smallest index such that
   P(B < l) <= 0.025 and P(B >= u) <= 0.025 for B ~ binomial(m, p), so that the interval holds the
   population's quantile with probability at least 0.95 whatever the distribution. An end the
   sample is too small for (the p99's upper end needs 368 values) is NAN. */
static void quantile_ci(const double *x, long m, double p, double ci[2]) {
  ci[0] = ci[1] = NAN;
  if (m < 1) return;
  /* l: the largest with P(B <= l - 1) <= 0.025; u: the smallest with P(B >= u) <= 0.025, that is
     P(B <= u - 1) >= 0.975 */
  long l = binom_floor(m, p, 0.025) + 1;
  long u = binom_floor(m, p, 0.975 - 1e-15) + 2; /* P(B <= u - 2) < 0.975 <= P(B <= u - 1) */
  if (l >= 1) ci[0] = x[l - 1];
  if (u <= m) ci[1] = x[u - 1];
}

static const double QS[9] = {0, 0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99, 1};
static const int TAILQ[4] = {1, 2, 6, 7}; /* the tail percentiles given with intervals: p1 p5 p95 p99 */

/* a tail percentile's interval end for a table: "-" where this number of fingers cannot give it */
static void ci_text(char *c, size_t n, double x) {
  if (!isnan(x)) md_num(c, n, x, 4);
  else snprintf(c, n, "-");
}

/* ---------------------------------------------------------------- figures */

static int grid_of(int n, int *nx, int *ny) {
  *nx = n <= 1 ? 1 : n <= 4 ? 2 : n <= 9 ? 3 : 4;
  *ny = (n + *nx - 1) / *nx;
  return *nx * *ny;
}

/* a histogram of every output with its 5th, 50th and 95th percentiles and its requirement */
static int fig_distributions(const fc_population *p, const double *all, const ostat *st, const fc_prov *pv,
                             const char *dir, char *err, size_t errsz) {
  int nx, ny;
  grid_of(p->nout, &nx, &ny);
  fc_plot pl;
  if (fc_plot_begin(&pl, pv, 480 * nx, 360 * ny, nx, ny)) {
    snprintf(err, errsz, "PLplot: cannot start a plot");
    return -1;
  }
  for (int k = 0; k < p->nout; k++) {
    const ostat *s = &st[k];
    char title[200], xl[200];
    if (s->unserved)
      snprintf(title, sizeof title, "%s: %ld of %ld fingers served", p->out[k].name, s->conv - s->unserved, p->fingers);
    else snprintf(title, sizeof title, "%s: %ld of %ld fingers", p->out[k].name, s->conv, p->fingers);
    static const char *const unit[] = {"force (N)",
                                       "DIP:PIP slope",
                                       "volume (N^3)",
                                       "DIP (deg)",
                                       "area (deg^2)",
                                       "assist torque (N mm)",
                                       "served alone (1) or not (0)"};
    snprintf(xl, sizeof xl, "%s", unit[p->out[k].kind]);
    if (s->conv == s->unserved) {
      fc_plot_blank_panel(&pl, title);
      fc_plot_text(&pl, 0.5, 0.5, 0.5,
                   s->conv ? "no finger is served (see report.md)" : "no finger has a value (see report.md)");
      continue;
    }
    double lo = s->q[0], hi = s->top; /* the largest number (past it, the fingers not served) */
    if (!(hi > lo)) {
      lo -= 0.5;
      hi += 0.5;
    }
    enum { NB = 30 };
    double cnt[NB] = {0}, w = (hi - lo) / NB, cmax = 0;
    for (long j = 0; j < p->fingers; j++) {
      double v = all[(size_t)k * p->fingers + j];
      if (!isfinite(v)) continue;
      int b = (int)((v - lo) / w);
      if (b >= NB) b = NB - 1;
      if (b < 0) b = 0;
      cnt[b]++;
    }
    for (int b = 0; b < NB; b++)
      if (cnt[b] > cmax) cmax = cnt[b];
    /* headroom above the tallest bar and the percentile lines (1.1): the legend sits there, off the data */
    fc_plot_panel(&pl, lo - w, hi + w, 0, cmax * 1.6, 0, xl, "fingers", title);
    for (int b = 0; b < NB; b++) {
      if (!cnt[b]) continue;
      double bx[4] = {lo + b * w, lo + (b + 1) * w, lo + (b + 1) * w, lo + b * w}, by[4] = {0, 0, cnt[b], cnt[b]};
      fc_plot_fill(&pl, 4, bx, by, 150, 180, 215);
    }
    const double qv[3] = {s->q[2], s->q[4], s->q[6]};
    for (int q = 0; q < 3; q++) {
      double lx[2] = {qv[q], qv[q]}, ly[2] = {0, cmax * 1.1};
      fc_plot_line(&pl, 2, lx, ly, FC_C_BLACK, q == 1 ? 2 : 1, q != 1);
    }
    if (p->out[k].has_req) {
      double lx[2] = {p->out[k].req, p->out[k].req}, ly[2] = {0, cmax * 1.1};
      fc_plot_line(&pl, 2, lx, ly, FC_C_RED, 2, 0);
    }
    const char *lt[3] = {"median", "5th, 95th percentiles", "required"};
    const int lc[3] = {FC_C_BLACK, FC_C_BLACK, FC_C_RED}, lk[3] = {0, 3, 0};
    fc_plot_legend(&pl, p->out[k].has_req ? 3 : 2, lt, lc, lk, 0);
  }
  for (int k = p->nout; k < nx * ny; k++) fc_plot_blank_panel(&pl, "");
  char path[1200];
  return fc_plot_end(&pl, fc_path(path, sizeof path, dir, "distributions.png"), err, errsz);
}

/* the DIP angle's percentile bands over the PIP angles of the coupling_dip outputs: 1 drawn, 0
   not (fewer than two such outputs with values), -1 error */
static int fig_coupling_band(const fc_population *p, const ostat *st, const fc_prov *pv, const char *dir, char *err,
                             size_t errsz) {
  int idx[FC_POP_MAXOUT], n = 0;
  for (int k = 0; k < p->nout; k++)
    if (p->out[k].kind == FC_OUT_COUPLING_DIP && st[k].conv > 0) idx[n++] = k;
  if (n < 2) return 0;
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && p->out[idx[j]].pip_deg < p->out[idx[j - 1]].pip_deg; j--) {
      int t = idx[j];
      idx[j] = idx[j - 1];
      idx[j - 1] = t;
    }
  double x[2 * FC_POP_MAXOUT], y[2 * FC_POP_MAXOUT], med[FC_POP_MAXOUT], px[FC_POP_MAXOUT], ymin = 1e9, ymax = -1e9;
  for (int i = 0; i < n; i++) {
    px[i] = p->out[idx[i]].pip_deg;
    med[i] = st[idx[i]].q[4];
    if (st[idx[i]].q[1] < ymin) ymin = st[idx[i]].q[1];
    if (st[idx[i]].q[7] > ymax) ymax = st[idx[i]].q[7];
  }
  fc_plot pl;
  if (fc_plot_begin(&pl, pv, 640, 480, 1, 1)) {
    snprintf(err, errsz, "PLplot: cannot start a plot");
    return -1;
  }
  fc_plot_panel(&pl, px[0] - 5, px[n - 1] + 5, ymin - 5, ymax + 5, 0, "PIP (deg)", "DIP (deg)",
                "DIP:PIP coupling across the population");
  static const int band[3][2] = {{1, 7}, {2, 6}, {3, 5}};
  static const int shade[3] = {225, 195, 160};
  for (int b = 0; b < 3; b++) {
    for (int i = 0; i < n; i++) {
      x[i] = px[i];
      y[i] = st[idx[i]].q[band[b][0]];
      x[2 * n - 1 - i] = px[i];
      y[2 * n - 1 - i] = st[idx[i]].q[band[b][1]];
    }
    fc_plot_fill(&pl, 2 * n, x, y, shade[b], shade[b], 255);
  }
  fc_plot_line(&pl, n, px, med, FC_C_BLUE, 2, 0);
  fc_plot_text(&pl, px[0] - 4, ymax + 2, 0, "median; bands (darker inward): 1-99, 5-95, 25-75 %");
  fc_plot_text(&pl, px[0] - 4, ymax - 1, 0, "(of the fingers whose flexion reaches each PIP)");
  char path[1200];
  return fc_plot_end(&pl, fc_path(path, sizeof path, dir, "coupling_band.png"), err, errsz) ? -1 : 1;
}

/* per output: a row per parameter, S1 and ST with their intervals */
static int fig_sobol(const fc_population *p, const fc_sobol_result *sr, const int *ok, const fc_prov *pv,
                     const char *dir, char *err, size_t errsz) {
  for (int k = 0; k < p->nout; k++) {
    if (!ok[k]) continue;
    fc_plot pl;
    if (fc_plot_begin(&pl, pv, 720, 120 + 44 * p->np, 1, 1)) {
      snprintf(err, errsz, "PLplot: cannot start a plot");
      return -1;
    }
    const char *lab[FC_POP_MAXP];
    for (int j = 0; j < p->np; j++) lab[j] = p->par[j].name;
    char title[160];
    if (sr[k].n_used < p->sobol_n)
      snprintf(title, sizeof title, "Sobol indices of %s (%d of %d base samples have a value)", p->out[k].name,
               sr[k].n_used, p->sobol_n);
    else snprintf(title, sizeof title, "Sobol indices of %s", p->out[k].name);
    /* 0..1, widened to every interval (the bootstrap's can reach past either end) */
    double x0 = -0.05, x1 = 1.05;
    for (int j = 0; j < p->np; j++) {
      const double e[4] = {sr[k].s1_lo[j], sr[k].s1_hi[j], sr[k].st_lo[j], sr[k].st_hi[j]};
      for (int q = 0; q < 4; q++)
        if (isfinite(e[q])) {
          x0 = fmin(x0, e[q] - 0.05);
          x1 = fmax(x1, e[q] + 0.05);
        }
    }
    fc_plot_panel_rows(&pl, x0, x1, p->np, lab, 0.25,
                       "index (bars: first-order S1, total ST; lines: 95 % bootstrap intervals)", title);
    for (int j = 0; j < p->np; j++) {
      double yc = p->np - j;
      const double v[2] = {sr[k].s1[j], sr[k].st[j]}, lo[2] = {sr[k].s1_lo[j], sr[k].st_lo[j]},
                   hi[2] = {sr[k].s1_hi[j], sr[k].st_hi[j]};
      for (int q = 0; q < 2; q++) {
        double y0 = yc + (q ? -0.32 : 0.02), y1 = yc + (q ? -0.02 : 0.32), vv = fmax(0, v[q]);
        double bx[4] = {0, vv, vv, 0}, by[4] = {y0, y0, y1, y1};
        if (q) fc_plot_fill(&pl, 4, bx, by, 240, 160, 60);
        else fc_plot_fill(&pl, 4, bx, by, 90, 130, 200);
        double lx[2] = {lo[q], hi[q]}, ly[2] = {(y0 + y1) / 2, (y0 + y1) / 2};
        if (isfinite(lo[q]) && isfinite(hi[q])) fc_plot_line(&pl, 2, lx, ly, FC_C_BLACK, 1.5, 0);
      }
    }
    const char *lt[2] = {"S1 (first-order)", "ST (total)"};
    const int lc[2] = {FC_C_BLUE, FC_C_ORANGE}, lk[2] = {2, 2};
    fc_plot_legend(&pl, 2, lt, lc, lk, 1);
    char name[200], path[1400];
    snprintf(name, sizeof name, "sobol_%s.png", p->out[k].name);
    if (fc_plot_end(&pl, fc_path(path, sizeof path, dir, name), err, errsz)) return -1;
  }
  return 0;
}

/* per output: mu* against sigma, a point per parameter */
static int fig_morris(const fc_population *p, const fc_morris_result *mr, const int *ok, const fc_prov *pv,
                      const char *dir, char *err, size_t errsz) {
  for (int k = 0; k < p->nout; k++) {
    if (!ok[k]) continue;
    double xs[FC_POP_MAXP], ys[FC_POP_MAXP], xm = 0, ym = 0;
    int n = 0;
    for (int j = 0; j < p->np; j++)
      if (isfinite(mr[k].mu_star[j])) {
        xs[n] = mr[k].mu_star[j];
        ys[n] = mr[k].sigma[j];
        if (xs[n] > xm) xm = xs[n];
        if (ys[n] > ym) ym = ys[n];
        n++;
      }
    if (!(xm > 0)) xm = 1;
    if (!(ym > 0)) ym = 1;
    fc_plot pl;
    if (fc_plot_begin(&pl, pv, 640, 480, 1, 1)) {
      snprintf(err, errsz, "PLplot: cannot start a plot");
      return -1;
    }
    char title[160], xl[160];
    int umin = p->morris_r;
    for (int j = 0; j < p->np; j++)
      if (mr[k].used[j] < umin) umin = mr[k].used[j];
    if (umin < p->morris_r)
      snprintf(title, sizeof title, "Morris screening of %s (%d trajectories, %d+ effects valued)", p->out[k].name,
               p->morris_r, umin);
    else snprintf(title, sizeof title, "Morris screening of %s (%d trajectories)", p->out[k].name, p->morris_r);
    snprintf(xl, sizeof xl, "mu* (mean |change| as the input moves across half its distribution)");
    fc_plot_panel(&pl, 0, xm * 1.25, 0, ym * 1.25, 0, xl, "sigma (interactions, non-linearity)", title);
    fc_plot_points(&pl, n, xs, ys, FC_C_BLUE, 1.2);
    /* labels beside their points, stacked where points (nearly) coincide */
    double ly[FC_POP_MAXP];
    for (int j = 0, i = 0; j < p->np; j++) {
      if (!isfinite(mr[k].mu_star[j])) continue;
      ly[i] = ys[i] + 0.02 * ym;
      for (int q = 0; q < i; q++)
        if (fabs(xs[q] - xs[i]) < 0.15 * xm && fabs(ly[q] - ly[i]) < 0.05 * ym) {
          ly[i] = ly[q] + 0.06 * ym;
          q = -1;
        }
      fc_plot_text(&pl, xs[i] + 0.02 * xm, ly[i], 0, p->par[j].name);
      i++;
    }
    char name[200], path[1400];
    snprintf(name, sizeof name, "morris_%s.png", p->out[k].name);
    if (fc_plot_end(&pl, fc_path(path, sizeof path, dir, name), err, errsz)) return -1;
  }
  return 0;
}

/* ---------------------------------------------------------------- the tables and the report */

int fc_population_sum_write(const fc_model *base, const fc_population *p, const fc_prov *pv, const char *dir,
                            const double *all, const double *ys, const double *ym, const fc_popsum_info *info,
                            char *err, size_t errsz) {
  const int np = p->np, no = p->nout;
  char path[1200];
  fc_out fo;
  ostat st[FC_POP_MAXOUT];
  double *tmp = malloc(sizeof(double) * (size_t)p->fingers);
  if (!tmp) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  for (int k = 0; k < no; k++) {
    ostat *s = &st[k];
    memset(s, 0, sizeof *s);
    double sum = 0, s2 = 0;
    s->top = NAN;
    for (long i = 0; i < p->fingers; i++) {
      double v = all[(size_t)k * p->fingers + i];
      tmp[i] = v;
      if (isinf(v)) s->unserved++;
      if (!isfinite(v)) continue;
      sum += v;
      s2 += v * v;
      if (!(v <= s->top)) s->top = v;
      if (p->out[k].has_req && v >= p->out[k].req) s->meet++;
    }
    long m = s->conv = fc_population_sum_sorted(tmp, p->fingers);
    for (int t = 0; t < 4; t++) quantile_ci(tmp, m, QS[TAILQ[t]], s->ci[t]);
    /* the mean and SD of the numbers (an assist's: of the fingers served); the percentiles of all
       with a value */
    const long mf = m - s->unserved;
    s->mean = mf ? sum / mf : NAN;
    s->sd = mf > 1 ? sqrt(fmax(0, (s2 - sum * sum / mf) / (mf - 1))) : mf ? 0 : NAN;
    for (int q = 0; q < 9; q++) s->q[q] = fc_population_sum_quantile(tmp, m, QS[q]);
  }
  free(tmp);
  if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "percentiles.csv"))) {
    snprintf(err, errsz, "%s: cannot write", path);
    return -1;
  }
  fc_prov_write(fo.f, pv, "# ");
  const int ndes = fc_population_outputs_of(p, FC_OUT_ASSIST);
  fprintf(fo.f,
          "# every output over the fingers whose analysis converged (failed: the others, left out; percentiles by "
          "linear interpolation between order statistics%s); "
          "share_meeting: of all fingers, those reaching [require], with its exact (Clopper-Pearson) 95 %% interval "
          "share_lo..share_hi; "
          "pQ_lo..pQ_hi: the distribution-free 95 %% interval of the Qth percentile (order statistics; empty where "
          "this number of fingers cannot give that end)\n",
          ndes ? "; an assist's fingers no assist within the limits serves, unserved in fingers.csv, rank above every "
                 "served one: a percentile among them is unserved, and mean and sd are of the served"
               : "");
  fprintf(fo.f, "output,fingers,converged,failed,mean,sd,min,p1,p5,p25,p50,p75,p95,p99,max,required,share_meeting,"
                "share_lo,share_hi,p1_lo,p1_hi,p5_lo,p5_hi,p95_lo,p95_hi,p99_lo,p99_hi\n");
  for (int k = 0; k < no; k++) {
    fprintf(fo.f, "%s,%ld,%ld,%ld", p->out[k].name, p->fingers, st[k].conv, p->fingers - st[k].conv);
    fc_population_csv_num(fo.f, st[k].mean);
    fc_population_csv_num(fo.f, st[k].sd);
    for (int q = 0; q < 9; q++) fc_population_csv_num(fo.f, st[k].q[q]);
    if (p->out[k].has_req) {
      double lo, hi;
      share_ci(st[k].meet, p->fingers, &lo, &hi);
      fc_population_csv_num(fo.f, p->out[k].req);
      fc_population_csv_num(fo.f, (double)st[k].meet / (double)p->fingers);
      fc_population_csv_num(fo.f, lo);
      fc_population_csv_num(fo.f, hi);
    } else fprintf(fo.f, ",,,,");
    for (int t = 0; t < 4; t++) {
      fc_population_csv_num(fo.f, st[k].ci[t][0]);
      fc_population_csv_num(fo.f, st[k].ci[t][1]);
    }
    fprintf(fo.f, "\n");
  }
  if (fc_out_commit(&fo)) {
    snprintf(err, errsz, "%s: write failed", path);
    return -1;
  }
  if (info && info->log) { /* the headline: each output's spread over the fingers */
    fprintf(info->log, "%ld fingers of %s:\n", p->fingers, base->name);
    for (int k = 0; k < no; k++) {
      fprintf(info->log, "  %-20s p5 %.4g, median %.4g, p95 %.4g (%ld converged)", p->out[k].name, st[k].q[2],
              st[k].q[4], st[k].q[6], st[k].conv);
      if (p->out[k].has_req) {
        double lo, hi;
        share_ci(st[k].meet, p->fingers, &lo, &hi);
        fprintf(info->log, "; %.0f %% reach %g (95 %% interval %.0f..%.0f %%)", 100.0 * st[k].meet / p->fingers,
                p->out[k].req, 100 * lo, 100 * hi);
      }
      fputc('\n', info->log);
    }
  }
  // Sobol indices
  fc_sobol_result sr[FC_POP_MAXOUT];
  int sobol_ok[FC_POP_MAXOUT] = {0};
  long sobol_rows = p->sobol_n > 0 ? (long)p->sobol_n * (np + 2) : 0;
  if (sobol_rows && ys) {
    double *f = malloc(sizeof(double) * (size_t)sobol_rows);
    if (!f) {
      snprintf(err, errsz, "out of memory");
      return -1;
    }
    if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "sobol.csv"))) {
      free(f);
      snprintf(err, errsz, "%s: cannot write", path);
      return -1;
    }
    fc_prov_write(fo.f, pv, "# ");
    fprintf(fo.f,
            "# first-order (S1) and total (ST) Sobol indices of each output in each parameter: Saltelli sampling, %d "
            "base samples (%ld evaluations), Saltelli's first-order and Jansen's total estimator, %d bootstrap "
            "resamples (2.5..97.5 %% intervals); inputs independent\n",
            p->sobol_n, sobol_rows, p->sobol_boot);
    fprintf(fo.f, "output,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi,rows_used\n");
    for (int k = 0; k < no; k++) {
      for (long i = 0; i < sobol_rows; i++) f[i] = ys[(size_t)i * no + k];
      sobol_ok[k] = fc_sample_sobol_indices(p->sobol_n, np, f, p->sobol_boot, p->seed, &sr[k]) == 0;
      for (int j = 0; j < np; j++) {
        fprintf(fo.f, "%s,%s", p->out[k].name, p->par[j].name);
        if (sobol_ok[k]) {
          double v[6] = {sr[k].s1[j], sr[k].s1_lo[j], sr[k].s1_hi[j], sr[k].st[j], sr[k].st_lo[j], sr[k].st_hi[j]};
          for (int q = 0; q < 6; q++) fc_population_csv_num(fo.f, v[q]);
        } else fprintf(fo.f, ",,,,,,");
        fprintf(fo.f, ",%d\n", sr[k].n_used);
      }
    }
    free(f);
    if (fc_out_commit(&fo)) {
      snprintf(err, errsz, "%s: write failed", path);
      return -1;
    }
  }
  // Morris effects
  fc_morris_result mr[FC_POP_MAXOUT];
  int morris_ok[FC_POP_MAXOUT] = {0};
  long mrows = (long)p->morris_r * (np + 1);
  if (mrows && ym) {
    int *order = malloc(sizeof(int) * (size_t)p->morris_r * np);
    double *step = malloc(sizeof(double) * (size_t)p->morris_r * np), *f = malloc(sizeof(double) * (size_t)mrows);
    if (!order || !step || !f) {
      free(order);
      free(step);
      free(f);
      snprintf(err, errsz, "out of memory");
      return -1;
    }
    for (int t = 0; t < p->morris_r; t++) {
      int b[FC_POP_MAXP], sg[FC_POP_MAXP];
      fc_population_morris_trajectory(p, t, b, sg, order + (size_t)t * np);
      for (int j = 0; j < np; j++)
        step[(size_t)t * np + j] = sg[j]; /* the effect: the change over the step, signed as an upward move */
    }
    if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "morris.csv"))) {
      free(order);
      free(step);
      free(f);
      snprintf(err, errsz, "%s: cannot write", path);
      return -1;
    }
    fc_prov_write(fo.f, pv, "# ");
    fprintf(fo.f,
            "# Morris elementary effects of each output in each parameter: %d trajectories on %d levels (%ld "
            "evaluations); an effect is the change of the output "
            "when the parameter's quantile moves up by a half (levels/2 of its %d equally likely slices), the others "
            "held; mu_star: mean magnitude, mu: mean, sigma: standard deviation\n",
            p->morris_r, p->morris_levels, mrows, p->morris_levels);
    fprintf(fo.f, "output,parameter,mu_star,mu,sigma,effects_used\n");
    for (int k = 0; k < no; k++) {
      for (long i = 0; i < mrows; i++) f[i] = ym[(size_t)i * no + k];
      morris_ok[k] = fc_sample_morris_effects(p->morris_r, np, f, order, step, &mr[k]) == 0;
      for (int j = 0; j < np; j++) {
        fprintf(fo.f, "%s,%s", p->out[k].name, p->par[j].name);
        fc_population_csv_num(fo.f, mr[k].mu_star[j]);
        fc_population_csv_num(fo.f, mr[k].mu[j]);
        fc_population_csv_num(fo.f, mr[k].sigma[j]);
        fprintf(fo.f, ",%d\n", mr[k].used[j]);
      }
    }
    free(order);
    free(step);
    free(f);
    if (fc_out_commit(&fo)) {
      snprintf(err, errsz, "%s: write failed", path);
      return -1;
    }
  }
  // figures
  int band = fig_distributions(p, all, st, pv, dir, err, errsz) ? -1 : fig_coupling_band(p, st, pv, dir, err, errsz);
  if (band < 0 || fig_sobol(p, sr, sobol_ok, pv, dir, err, errsz) || fig_morris(p, mr, morris_ok, pv, dir, err, errsz))
    return -1;
  // the report
  if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "report.md"))) {
    snprintf(err, errsz, "%s: cannot write", path);
    return -1;
  }
  FILE *r = fo.f;
  fprintf(r, "# Population `%s`\n\n```\n", p->name);
  fc_prov_write(r, pv, "");
  fprintf(r, "```\n\nPopulation file `%s`; base model `%s` (fnv1a64:%016llx); %ld finger%s %s.", p->path, base->name,
          (unsigned long long)base->checksum, p->fingers, p->fingers == 1 ? "" : "s",
          p->specimens[0] ? "measured (the specimens' file)" : "drawn");
  if (!p->specimens[0]) fprintf(r, " Seed %ld.", p->seed);
  if (info && info->resumed)
    fprintf(r,
            " The run was interrupted and resumed from its checkpoint at row %ld; its tables are the uninterrupted "
            "run's, and their provenance names the command that began it.",
            info->resumed_at);
  fprintf(r, "\n\n");
  if (p->specimens[0]) fprintf(r, "Specimens: `%s`, a finger a row, parameters `", p->specimens);
  if (p->specimens[0]) {
    for (int k = 0; k < np; k++) fprintf(r, "%s%s", k ? "`, `" : "", p->par[k].name);
    fprintf(r, "`.\n");
  } else {
    fprintf(r, "| parameter | base | distribution |\n|---|---|---|\n");
    for (int k = 0; k < np; k++) {
      char b[160];
      fprintf(r, "| `%s` | %.6g | %s |\n", p->par[k].name, p->par[k].base, dist_text(&p->dist[k], b, sizeof b));
    }
  }
  if (p->has_corr) {
    fprintf(r, "\nRank correlations (Spearman; drawn through a Gaussian copula, so that each parameter keeps its "
               "distribution):\n\n");
    for (int i = 0; i < np; i++)
      for (int j = i + 1; j < np; j++)
        if (p->corr[i][j] != 0) fprintf(r, "- `%s`, `%s`: %g\n", p->par[i].name, p->par[j].name, p->corr[i][j]);
  }
  /* "with a value": a finger without one may have converged (a coupling branch short of the PIP
     angle asked); the reasons are listed below the table */
  fprintf(r, "\n## Outputs\n\n| output | definition | fingers with a value | mean | sd | p5 | p50 | p95 | p99 | "
             "required | share meeting it [95 %% interval] |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (int k = 0; k < no; k++) {
    const fc_pop_out *o = &p->out[k];
    char def[300], c[6][32];
    out_text(o, def, sizeof def);
    const double v[6] = {st[k].mean, st[k].sd, st[k].q[2], st[k].q[4], st[k].q[6], st[k].q[7]};
    for (int i = 0; i < 6; i++) md_num(c[i], sizeof c[i], v[i], i == 1 ? 3 : 4);
    char nu[48] = "";
    if (st[k].unserved) snprintf(nu, sizeof nu, " (%ld not served)", st[k].unserved);
    fprintf(r, "| `%s` | %s | %ld of %ld%s | %s | %s | %s | %s | %s | %s |", o->name, def, st[k].conv, p->fingers, nu,
            c[0], c[1], c[2], c[3], c[4], c[5]);
    if (o->has_req) {
      double lo, hi;
      share_ci(st[k].meet, p->fingers, &lo, &hi);
      fprintf(r, " >= %g | %.1f %% [%.1f, %.1f] |\n", o->req, 100.0 * (double)st[k].meet / (double)p->fingers, 100 * lo,
              100 * hi);
    } else fprintf(r, " | |\n");
  }
  /* the tails, with what this number of fingers leaves open about them */
  fprintf(r,
          "\nThe tail percentiles with their distribution-free 95 %% intervals (order statistics, whatever the "
          "distribution; an end marked - is one %ld finger%s cannot give: "
          "the 1st and 99th percentiles' outer ends need 368 fingers with a value, the 5th's and 95th's 72):\n\n"
          "| output | p1 [95 %% interval] | p5 [95 %% interval] | p95 [95 %% interval] | p99 [95 %% interval] "
          "|\n|---|---|---|---|---|\n",
          p->fingers, p->fingers == 1 ? "" : "s");
  for (int k = 0; k < no; k++) {
    char c[4][32], ci[4][2][32];
    for (int t = 0; t < 4; t++) {
      md_num(c[t], sizeof c[t], st[k].q[TAILQ[t]], 4);
      ci_text(ci[t][0], sizeof ci[t][0], st[k].ci[t][0]);
      ci_text(ci[t][1], sizeof ci[t][1], st[k].ci[t][1]);
    }
    fprintf(r, "| `%s` |", p->out[k].name);
    for (int t = 0; t < 4; t++) fprintf(r, " %s [%s, %s] |", c[t], ci[t][0], ci[t][1]);
    fprintf(r, "\n");
  }
  /* the fingers that can exert no force in an output's direction: 0 N, in the statistics */
  for (int k = 0; k < no; k++) {
    if (p->out[k].kind != FC_OUT_MAXFORCE) continue;
    long nz = 0;
    for (long j = 0; j < p->fingers; j++) nz += all[(size_t)k * p->fingers + j] == 0;
    if (nz)
      fprintf(r,
              "\n`%s`: %ld of %ld finger%s can exert no force strictly %s at %s (the line along it meets the force set "
              "at no force above 1 mN): their largest is 0 N, "
              "and they are in every statistic above, as the weakest.\n",
              p->out[k].name, nz, p->fingers, p->fingers == 1 ? "" : "s", fc_kin_strict_name[p->out[k].dir],
              p->out[k].posture);
  }
  /* the fingers that failed, by name: never silently left out */
  int anyfail = 0;
  for (int k = 0; k < no; k++)
    if (st[k].conv < p->fingers) anyfail = 1;
  if (anyfail) {
    fprintf(r, "\n### Fingers left out\n\nThese fingers' analyses gave no value: a solve did not converge, the drawn "
               "parameters made an invalid model (outside the limits the model takes), or a coupling branch did not "
               "reach the PIP angle asked; "
               "their values are empty in `fingers.csv` and they are left out of every statistic above (the shares "
               "meeting a requirement count them as not meeting it).\n\n");
    for (int k = 0; k < no; k++) {
      if (st[k].conv == p->fingers) continue;
      fprintf(r, "- `%s`: %ld finger%s:", p->out[k].name, p->fingers - st[k].conv,
              p->fingers - st[k].conv > 1 ? "s" : "");
      int shown = 0;
      for (long j = 0; j < p->fingers && shown < 30; j++)
        if (isnan(all[(size_t)k * p->fingers + j])) fprintf(r, "%s %ld", shown++ ? "," : "", j);
      fprintf(r, "%s\n", p->fingers - st[k].conv > 30 ? ", ... (every one in fingers.csv)" : "");
    }
    /* which of them the model refused, and why: their parameters drawn again and applied (no
       solve), the first 10000 fingers without a value at most */
    long nbad = 0, nchecked = 0, nfailed = 0;
    int shown = 0;
    char why[5][600];
    long whofail[5];
    for (long j = 0; j < p->fingers; j++) {
      int failed = 0;
      for (int k = 0; k < no && !failed; k++) failed = isnan(all[(size_t)k * p->fingers + j]);
      if (!failed) continue;
      nfailed++;
      if (nchecked == 10000) continue;
      nchecked++;
      double x[FC_POP_MAXP];
      fc_population_draw(p, j, x);
      fc_model m;
      char e[600];
      if (fc_fit_par_member(base, p->par, np, x, &m, e, sizeof e) == 0) {
        fc_model_free(&m);
        continue;
      }
      if (shown < 5) {
        snprintf(why[shown], sizeof why[shown], "%s", e);
        whofail[shown++] = j;
      }
      nbad++;
    }
    if (nbad) {
      fprintf(r, "\nOf these, %ld finger%s %s an invalid model (the first %d, with the model's reason):\n\n", nbad,
              nbad > 1 ? "s" : "", nbad > 1 ? "make" : "makes", shown);
      for (int i = 0; i < shown; i++) fprintf(r, "- finger %ld: %s\n", whofail[i], why[i]);
      if (nchecked < nfailed)
        fprintf(r, "\n(counted among the first %ld of the %ld fingers without a value)\n", nchecked, nfailed);
    }
  }
  for (int k = 0; k < no; k++)
    if (p->out[k].has_req) {
      fprintf(r,
              "\nA share's interval is the exact (Clopper-Pearson) 95 %% interval of the share in the population the "
              "%ld fingers are drawn from: what a sample of that size leaves open.\n",
              p->fingers);
      break;
    }
  fprintf(r, "\nTables: `fingers.csv` (every finger), `percentiles.csv` (with p1, p25, p75, min and max). Figure: "
             "`distributions.png`");
  if (band) fprintf(r, ", `coupling_band.png` (the DIP angle's percentile bands over PIP)");
  fprintf(r, ".\n");
  if (ndes) {
    fprintf(r, "\n## Assist the population needs\n\nThe peak assist torque per joint over the design's postures and "
               "forces, for the finger at each percentile of the "
               "population: a finger no assist within the design's limits serves needs more than any served one, so it "
               "ranks above them, and a percentile that falls among such fingers reads "
               "*not served* (the design serves fewer than that share of the population); the 95th and 99th with their "
               "distribution-free 95 %% intervals "
               "(order statistics; an end marked - is one this number of fingers cannot give: the 99th percentile's "
               "upper end needs 368 fingers, the 95th's 72). "
               "Fingers whose analysis gave no value (listed above) are left out.\n\n"
               "| output | p50 | p95 [95 %% interval] | p99 [95 %% interval] | largest served | not served even with "
               "assist |\n|---|---|---|---|---|---|\n");
    for (int k = 0; k < no; k++)
      if (p->out[k].kind == FC_OUT_ASSIST) {
        char c[4][32], ci[2][2][32];
        const double v[4] = {st[k].q[4], st[k].q[6], st[k].q[7], st[k].top};
        for (int i = 0; i < 4; i++) md_num(c[i], sizeof c[i], v[i], 4);
        for (int a = 0; a < 2; a++)
          for (int e = 0; e < 2; e++) ci_text(ci[a][e], sizeof ci[a][e], st[k].ci[2 + a][e]);
        fprintf(r, "| `%s` | %s | %s [%s, %s] | %s [%s, %s] | %s | %ld of %ld |\n", p->out[k].name, c[0], c[1],
                ci[0][0], ci[0][1], c[2], ci[1][0], ci[1][1], c[3], st[k].unserved, p->fingers);
      }
    for (int k = 0; k < no; k++)
      if (p->out[k].kind == FC_OUT_ALONE) {
        /* the fingers served alone: the output is 1 for them, so its sum over the fingers with a value */
        long served = lround(st[k].mean * (double)st[k].conv);
        double lo, hi;
        share_ci(served, p->fingers, &lo, &hi);
        fprintf(r,
                "\nThe tendons alone deliver every force of the design for %.1f %% of the fingers (`%s`; 95 %% "
                "interval %.1f..%.1f %%).\n",
                100.0 * (double)served / (double)p->fingers, p->out[k].name, 100 * lo, 100 * hi);
      }
  }
  if (sobol_rows) {
    fprintf(r,
            "\n## Global sensitivity: Sobol indices\n\nFirst-order (S1) and total (ST) Sobol indices: Saltelli "
            "sampling with %d base samples (%ld evaluations), Saltelli's first-order and Jansen's total estimator "
            "(an input the output does not depend on has S1 = ST = 0 exactly), "
            "%d bootstrap resamples for the 95 %% intervals (`sobol.csv`, `sobol_OUTPUT.png`). The inputs are "
            "independent here (the indices are of the distributions, not of any rank correlation).\n\n"
            "| output | parameter | S1 | ST | base samples used |\n|---|---|---|---|---|\n",
            p->sobol_n, sobol_rows, p->sobol_boot);
    int short_rows = 0;
    for (int k = 0; k < no; k++)
      for (int j = 0; j < np; j++) {
        if (!sobol_ok[k]) {
          fprintf(r, "| `%s` | `%s` | (too few rows with a value) | | %d of %d |\n", p->out[k].name, p->par[j].name,
                  sr[k].n_used, p->sobol_n);
          short_rows = 1;
          continue;
        }
        fprintf(r, "| `%s` | `%s` | %.3f [%.3f, %.3f] | %.3f [%.3f, %.3f] | %d of %d |\n", p->out[k].name,
                p->par[j].name, z3(sr[k].s1[j]), z3(sr[k].s1_lo[j]), z3(sr[k].s1_hi[j]), z3(sr[k].st[j]),
                z3(sr[k].st_lo[j]), z3(sr[k].st_hi[j]), sr[k].n_used, p->sobol_n);
        if (sr[k].n_used < p->sobol_n) short_rows = 1;
      }
    if (short_rows)
      fprintf(r,
              "\nA base sample is used only where the output has a value at all %d of its evaluations (A, B and one "
              "per parameter). Where fewer than the %d base samples are used, "
              "the indices are those of the fingers for which the output exists: if whether it exists depends on the "
              "parameters (a branch that stops short of the PIP angle asked), that "
              "is a sub-population, not the population drawn, and the indices can differ from the population's.\n",
              np + 2, p->sobol_n);
  }
  if (mrows) {
    fprintf(r,
            "\n## Screening: Morris elementary effects\n\n%d trajectories on %d levels (%ld evaluations; `morris.csv`, "
            "`morris_OUTPUT.png`). mu*: the mean magnitude of the change of the output when "
            "the parameter moves across half its distribution; sigma: how much that change varies (interactions, "
            "non-linearity).\n\n| output | parameter | mu* | mu | sigma | effects used |\n|---|---|---|---|---|---|\n",
            p->morris_r, p->morris_levels, mrows);
    int short_eff = 0;
    for (int k = 0; k < no; k++)
      for (int j = 0; j < np; j++) {
        if (mr[k].used[j] == 0) {
          fprintf(r, "| `%s` | `%s` | (no effect with both values) | | | 0 of %d |\n", p->out[k].name, p->par[j].name,
                  p->morris_r);
          short_eff = 1;
          continue;
        }
        fprintf(r, "| `%s` | `%s` | %.4g | %.4g | %.4g | %d of %d |\n", p->out[k].name, p->par[j].name,
                mr[k].mu_star[j], mr[k].mu[j], mr[k].sigma[j], mr[k].used[j], p->morris_r);
        if (mr[k].used[j] < p->morris_r) short_eff = 1;
      }
    if (short_eff)
      fprintf(r,
              "\nAn effect is used only where the output has a value on both sides of the step; where fewer than the "
              "%d trajectories' effects are used, the figures are those of the "
              "fingers for which the output exists.\n",
              p->morris_r);
  }
  if (fc_out_commit(&fo)) {
    snprintf(err, errsz, "%s: write failed", path);
    return -1;
  }
  return 0;
}
