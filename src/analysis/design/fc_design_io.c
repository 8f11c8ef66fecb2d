/* fc_design_io.c: a design written: its figures, report and tables, and its spread over the other
 * parameter sets (fc_design.h). */
#include "fc_design.h"

#include <ctype.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_ini.h"
#include "fc_keys.h"
#include "fc_sets.h"
#include "fc_io.h"
#include "fc_lp.h"
#include "fc_plot.h"
#include "fc_posture.h"
#include "fc_render.h"

static const double DEG = M_PI / 180.0;

/* an assist counts as needed above 0.5 N mm (the LPs' optima are exact; below that is rounding) */
#define NEED_NMM 0.5

int fc_design_sets_sentence(const fc_design_in *d, const fc_design_sets *u, char *buf, size_t n) {
  static const char *const jn[3] = {"MCP", "PIP", "DIP"};
  const int ns = u->n - u->ndraw;
  size_t k = 0;
  int holds = 1;
  char body[2048] = "";
  for (int j = 0; j < 3; j++) {
    int yes = 0;
    for (int s = 0; s < ns; s++) yes += u->out[s]->peak[j] > NEED_NMM;
    if (yes != 0 && yes != ns) {
      holds = 0;
      k += (size_t)snprintf(body + k, k < sizeof body ? sizeof body - k : 0, "%s%s assist is needed with",
                            k ? "; " : "", jn[j]);
      for (int s = 0, first = 1; s < ns; s++)
        if (u->out[s]->peak[j] > NEED_NMM) {
          k += (size_t)snprintf(body + k, k < sizeof body ? sizeof body - k : 0, "%s `%s` (%.1f N mm)",
                                first ? "" : ",", u->name[s], u->out[s]->peak[j]);
          first = 0;
        }
      k += (size_t)snprintf(body + k, k < sizeof body ? sizeof body - k : 0, " and not with");
      for (int s = 0, first = 1; s < ns; s++)
        if (!(u->out[s]->peak[j] > NEED_NMM)) {
          k += (size_t)snprintf(body + k, k < sizeof body ? sizeof body - k : 0, "%s `%s`", first ? "" : ",",
                                u->name[s]);
          first = 0;
        }
    }
  }
  int flips = 0;
  for (int p = 0; p < d->np; p++)
    for (int i = 0; i < d->nf[p]; i++) {
      int ok = 0;
      for (int s = 0; s < ns; s++) ok += u->out[s]->fr[p][i].alone_ok;
      if (ok != 0 && ok != ns) flips++;
    }
  if (flips) {
    holds = 0;
    k += (size_t)snprintf(body + k, k < sizeof body ? sizeof body - k : 0,
                          "%s%d required force%s the finger delivers alone with some sets and not with others",
                          k ? "; " : "", flips, flips == 1 ? "" : "s");
  }
  size_t o = 0;
  if (ns > 1) {
    if (holds) {
      o += (size_t)snprintf(buf + o, n - o, "**The conclusion holds** across the %d parameter sets:", ns);
      for (int j = 0; j < 3; j++)
        o += (size_t)snprintf(buf + o, o < n ? n - o : 0, "%s %s %s", j ? "," : "", jn[j],
                              u->out[0]->peak[j] > NEED_NMM ? "assisted" : "unassisted");
      o += (size_t)snprintf(buf + o, o < n ? n - o : 0,
                            " with every set, and every required force's feasibility alone is the same.");
    } else
      o += (size_t)snprintf(buf + o, n - o,
                            "**The conclusion does not hold** across the %d parameter sets: %s. Treat the assist as "
                            "uncertain until the finger is measured (a fit to the user's own data).",
                            ns, body);
  }
  if (u->ndraw > 0 && o < n) {
    int dh = 1;
    char part[1024];
    size_t q = 0;
    for (int j = 0; j < 3; j++) {
      int yes = 0;
      double v[FC_DES_MAXSETS];
      for (int s = ns; s < u->n; s++) {
        yes += u->out[s]->peak[j] > NEED_NMM;
        v[s - ns] = u->out[s]->peak[j];
      }
      if (yes != 0 && yes != u->ndraw) dh = 0;
      const double p05 = fc_sets_quantile(v, u->ndraw, 0.05), p50 = fc_sets_quantile(v, u->ndraw, 0.5),
                   p95 = fc_sets_quantile(v, u->ndraw, 0.95);
      q += (size_t)snprintf(part + q, q < sizeof part ? sizeof part - q : 0,
                            "%s%s assist needed in %d of %d (%.1f / %.1f / %.1f N mm at p05 / p50 / p95)",
                            j ? "; " : "", jn[j], yes, u->ndraw, p05, p50, p95);
    }
    o += (size_t)snprintf(buf + o, o < n ? n - o : 0, "%s%s over the %d draws of the posterior of `%s`: %s.",
                          o ? " " : "", dh ? "**It holds**" : "**It does not hold**", u->ndraw, u->posterior, part);
    holds = holds && dh;
  }
  return holds;
}

int fc_design_sets_write(const fc_design_in *d, const fc_design_sets *u, const fc_prov *pv, const char *dir, char *err,
                         size_t errsz) {
  char p[1200];
  fc_out o;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "uncertainty.csv"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  FILE *f = o.f;
  fc_prov_write(f, pv, "# ");
  fprintf(f, "# the design on each parameter set (model) and posterior draw, then the spread: min and max over the "
             "named sets, p05, p50 and p95 over the draws\n# sets:");
  for (int s = 0; s < u->n; s++) fprintf(f, " %s fnv1a64:%016llx", u->name[s], u->checksum[s]);
  fprintf(f, "\noutput,model,value\n");
  static const char *const jn[3] = {"mcp", "pip", "dip"};
  int nout = 3 + 2 * FC_DES_MAXP * FC_DES_MAXF;
  for (int q = 0; q < nout; q++) {
    char name[96];
    double v[FC_DES_MAXSETS];
    if (q < 3) {
      snprintf(name, sizeof name, "peak_assist_%s_Nmm", jn[q]);
      for (int s = 0; s < u->n; s++) v[s] = u->out[s]->peak[q];
    } else {
      int r = q - 3, cap = r % 2, pi = r / 2 / FC_DES_MAXF, fi = r / 2 % FC_DES_MAXF;
      if (pi >= d->np || fi >= d->nf[pi]) continue;
      snprintf(name, sizeof name, "posture%d_force%d_%s", pi + 1, fi + 1, cap ? "capacity_N" : "margin_N");
      for (int s = 0; s < u->n; s++) {
        const fc_design_force *x = &u->out[s]->fr[pi][fi];
        v[s] = cap ? x->capacity : x->margin;
      }
    }
    double lo = INFINITY, hi = -INFINITY;
    const int ns = u->n - u->ndraw;
    for (int s = 0; s < u->n; s++) {
      fprintf(f, "%s,%s,%.6g\n", name, u->name[s], v[s]);
      if (s < ns) {
        lo = fmin(lo, v[s]);
        hi = fmax(hi, v[s]);
      }
    }
    if (ns > 1) fprintf(f, "%s,min,%.6g\n%s,max,%.6g\n", name, lo, name, hi);
    if (u->ndraw > 0) {
      double w[FC_DES_MAXSETS];
      for (int s = ns; s < u->n; s++) w[s - ns] = v[s];
      fprintf(f, "%s,p05,%.6g\n%s,p50,%.6g\n%s,p95,%.6g\n", name, fc_sets_quantile(w, u->ndraw, 0.05), name,
              fc_sets_quantile(w, u->ndraw, 0.5), name, fc_sets_quantile(w, u->ndraw, 0.95));
    }
  }
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  return 0;
}

int fc_design_write(const fc_model *m, const fc_design_in *d, const fc_design_out *r, const fc_design_figs *g,
                    const struct fc_design_sets *u, const fc_prov *pv, const char *dir, char *err, size_t errsz) {
  char p[1100];
  fc_out o;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "design.csv"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "posture,name,force,fx_N,fy_N,fz_N,alone_feasible,capacity_N,margin_N,assist_feasible,assist_mcp_Nmm,"
               "assist_pip_Nmm,assist_dip_Nmm,ab_frame_Nmm");
  for (int t = 0; t < m->nt; t++) fprintf(o.f, ",T_%s_N", m->tname[t]);
  fprintf(o.f, "\n");
  for (int k = 0; k < d->np; k++)
    for (int i = 0; i < d->nf[k]; i++) {
      const fc_design_force *x = &r->fr[k][i];
      fprintf(o.f, "%d,%s,\"%s\",%.6g,%.6g,%.6g,%d,%.6g,%.6g,%d,%.6g,%.6g,%.6g,%.6g", k + 1, d->pname[k],
              d->fdesc[k][i], d->f[k][i][0], d->f[k][i][1], d->f[k][i][2], x->alone_ok, x->capacity, x->margin,
              x->assist_ok, x->assist[0], x->assist[1], x->assist[2], x->assist_ok ? x->ab_frame : NAN);
      for (int t = 0; t < m->nt; t++) fprintf(o.f, ",%.6g", x->assist_ok ? x->t[t] : NAN);
      fprintf(o.f, "\n");
    }
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", p);
    return -1;
  }
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "path.csv"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f,
          "point,ab_deg,mcp_deg,pip_deg,dip_deg,held,hold_mcp_Nmm,hold_pip_Nmm,hold_dip_Nmm,full_model_error_deg\n");
  for (int i = 0; i < r->npath; i++)
    fprintf(o.f, "%d,%.4f,%.4f,%.4f,%.4f,%d,%.6g,%.6g,%.6g,%.6g\n", i, r->pq[i][0] / DEG, r->pq[i][1] / DEG,
            r->pq[i][2] / DEG, r->pq[i][3] / DEG, r->phold[i], r->pa[i][0], r->pa[i][1], r->pa[i][2], r->pdev[i]);
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", p);
    return -1;
  }
  /* assist per posture: a bar per joint (the postures are discrete: no line joins them), and where the
     design was run on other parameter sets the range over them as a whisker */
  fc_plot pl;
  if (fc_plot_begin(&pl, pv, 900, 600, 1, 1)) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  const int nsets = u ? u->n : 0;
  double amax = 1;
  for (int k = 0; k < d->np; k++)
    for (int j = 0; j < 3; j++) {
      if (r->need[k][j] > amax) amax = r->need[k][j];
      for (int s2 = 0; s2 < nsets; s2++)
        if (u->out[s2]->need[k][j] > amax) amax = u->out[s2]->need[k][j];
    }
  char ttl[160];
  if (nsets > 1) snprintf(ttl, sizeof ttl, "Smallest assist per joint (bars: %s; dots: the other sets)", m->name);
  else snprintf(ttl, sizeof ttl, "Smallest assist per joint at each posture (%s)", m->name);
  fc_plot_panel(&pl, 0.5, d->np + 0.5, 0, 1.3 * amax, 0, "posture in the sequence", "assist torque |tau| (N mm)", ttl);
  static const int jc[3] = {FC_C_RED, FC_C_BLUE, FC_C_GREEN};
  static const int rgb[3][3] = {{220, 60, 50}, {40, 80, 200}, {40, 150, 60}};
  for (int k = 0; k < d->np; k++)
    for (int j = 0; j < 3; j++) {
      const double xc = k + 1 + (j - 1) * 0.25, hw = 0.1, v = r->need[k][j];
      if (v > 0) {
        const double bx[4] = {xc - hw, xc + hw, xc + hw, xc - hw}, by[4] = {0, 0, v, v};
        fc_plot_fill(&pl, 4, bx, by, rgb[j][0], rgb[j][1], rgb[j][2]);
      } else { /* none needed: a mark on the axis, so a zero reads as a zero */
        const double bx[2] = {xc - hw, xc + hw}, by[2] = {0, 0};
        fc_plot_line(&pl, 2, bx, by, jc[j], 3, 0);
      }
      for (int s2 = 1; s2 < nsets; s2++) { /* the other parameter sets' values: a dot each */
        const double px[1] = {xc}, py[1] = {u->out[s2]->need[k][j]};
        fc_plot_points(&pl, 1, px, py, FC_C_BLACK, 1.3);
      }
    }
  for (int k = 0; k < d->np; k++)
    if (!r->feasible[k]) fc_plot_text(&pl, k + 1, 1.2 * amax, 0.5, "a force infeasible");
  const char *lt[4] = {"MCP", "PIP", "DIP", "other parameter sets"};
  int lc[4] = {FC_C_RED, FC_C_BLUE, FC_C_GREEN, FC_C_BLACK}, lk[4] = {2, 2, 2, 1};
  {
    double bx[3 * FC_DES_MAXP], by[3 * FC_DES_MAXP];
    int nb = 0;
    for (int k = 0; k < d->np; k++)
      for (int j = 0; j < 3; j++) {
        bx[nb] = k + 1 + (j - 1) * 0.25;
        by[nb++] = r->need[k][j];
      }
    fc_plot_legend(&pl, nsets > 1 ? 4 : 3, lt, lc, lk,
                   fc_plot_best_corner(bx, by, nb, 0.5, d->np + 0.5, 0, 1.3 * amax, NULL));
  }
  if (fc_plot_end(&pl, fc_path(p, sizeof p, dir, "assist.png"), err, errsz)) return -1;
  /* force sets with and without assist at the worst posture, x-y and x-z */
  if (fc_plot_begin(&pl, pv, 1200, 560, 2, 1)) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  for (int pv = 0; pv < 2; pv++) {
    int b = pv ? 2 : 1;
    enum { ND = FC_DES_ND };
    const double *with = g->with[pv], *without = g->without[pv];
    double poly[2 * ND], area;
    const int nw = g->nwith[pv], nwo = g->nwithout[pv];
    double all[2 * (2 * ND) + 16];
    int na = 0;
    for (int i = 0; i < nw; i++) {
      all[na++] = with[2 * i];
      all[na++] = with[2 * i + 1];
    }
    for (int i = 0; i < nwo; i++) {
      all[na++] = without[2 * i];
      all[na++] = without[2 * i + 1];
    }
    for (int i = 0; i < d->nf[r->worst]; i++) {
      all[na++] = d->f[r->worst][i][0];
      all[na++] = d->f[r->worst][i][b];
    }
    double x0, x1, y0, y1;
    fc_plot_limits(all, na / 2, 2, &x0, &x1);
    fc_plot_limits(all + 1, na / 2, 2, &y0, &y1);
    /* a direction the tendons barely limit (the frame holding ab-ad carries a radial load) reaches
       kilonewtons: the panel keeps to the scale of the required forces, and says where the set goes */
    double req = 0;
    for (int i = 0; i < d->nf[r->worst]; i++)
      for (int c = 0; c < 3; c++) req = fmax(req, fabs(d->f[r->worst][i][c]));
    const double cap = fmax(100, 4 * req);
    char clip[160] = "";
    if (x0 < -cap || x1 > cap || y0 < -cap || y1 > cap)
      snprintf(clip, sizeof clip, " (to +-%.0f N of %.2g)", cap, fmax(fmax(-x0, x1), fmax(-y0, y1)));
    x0 = fmax(x0, -cap);
    x1 = fmin(x1, cap);
    y0 = fmax(y0, -cap);
    y1 = fmin(y1, cap);
    char title[128];
    snprintf(title, sizeof title, "posture %d (%s), x-%c%s", r->worst + 1, d->pname[r->worst], pv ? 'z' : 'y', clip);
    fc_plot_panel(&pl, x0, x1, y0, y1, 0, "fx, distal (N)", pv ? "fz, radial (N)" : "fy, palmar (N)", title);
    if (nw >= 3) {
      int nh = fc_hull2(with, nw, poly, &area);
      double px[2 * ND + 1], py[2 * ND + 1];
      for (int i = 0; i < nh; i++) {
        px[i] = poly[2 * i];
        py[i] = poly[2 * i + 1];
      }
      fc_plot_fill(&pl, nh, px, py, 190, 215, 245);
      px[nh] = px[0];
      py[nh] = py[0];
      fc_plot_line(&pl, nh + 1, px, py, FC_C_BLUE, 1, 0);
    }
    if (nwo >= 3) {
      int nh = fc_hull2(without, nwo, poly, &area);
      double px[ND + 1], py[ND + 1];
      for (int i = 0; i < nh; i++) {
        px[i] = poly[2 * i];
        py[i] = poly[2 * i + 1];
      }
      fc_plot_fill(&pl, nh, px, py, 250, 200, 170);
      px[nh] = px[0];
      py[nh] = py[0];
      fc_plot_line(&pl, nh + 1, px, py, FC_C_RED, 1, 0);
    } else if (nwo >= 1) {
      double px[ND], py[ND];
      for (int i = 0; i < nwo; i++) {
        px[i] = without[2 * i];
        py[i] = without[2 * i + 1];
      }
      fc_plot_line(&pl, nwo, px, py, FC_C_RED, 2, 0);
    }
    for (int i = 0; i < d->nf[r->worst]; i++)
      fc_plot_arrow(&pl, 0, 0, d->f[r->worst][i][0], d->f[r->worst][i][b], FC_C_BLACK, 1.5);
    if (pv == 0) {
      const char *t2[3] = {"tendons alone", "with the peak assist", "required force"};
      int c2[3] = {FC_C_RED, FC_C_BLUE, FC_C_BLACK}, k2[3] = {2, 2, 0};
      fc_plot_legend(&pl, 3, t2, c2, k2, fc_plot_best_corner(all, all + 1, 0, x0, x1, y0, y1, NULL));
    }
  }
  if (fc_plot_end(&pl, fc_path(p, sizeof p, dir, "polytopes_worst.png"), err, errsz)) return -1;
  /* every posture drawn with its first required force */
  for (int k = 0; k < d->np; k++) {
    const int tensed = g->tensed[k];
    char title[160], file[64];
    snprintf(title, sizeof title, "posture %d, %s%s", k + 1, d->pname[k], tensed ? ", assisted tensions" : "");
    fc_render_opts ro = {title, d->f[k][0], 0};
    snprintf(file, sizeof file, "posture_%02d.png", k + 1);
    if (fc_render_png(m, &g->net[k], d->q[k], &ro, pv, fc_path(p, sizeof p, dir, file), err, errsz)) return -1;
  }
  /* report */
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "report.md"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  FILE *f = o.f;
  fprintf(f, "# Exoskeleton design report `%s`\n\n```\n", d->name);
  fc_prov_write(f, pv, "");
  fprintf(f,
          "```\n\nModel `%s`. Static force definition (docs/model.md 7: the posture held, J^T f = tau(t), tau from the "
          "extensor "
          "network solved at the locked posture; passive joint torques %s). Tendon scenario:",
          m->name, d->passive ? "included" : "left out");
  for (int t = 0; t < m->nt; t++)
    fprintf(f, " %s %s%s", m->tname[t],
            d->frac[t] == 0   ? "removed"
            : d->frac[t] == 1 ? "full"
                              : "",
            t + 1 < m->nt ? "," : ".");
  for (int t = 0; t < m->nt; t++)
    if (d->frac[t] > 0 && d->frac[t] < 1)
      fprintf(f, " %s at %.0f%% of %g N.", m->tname[t], 100 * d->frac[t], m->fmax[t]);
  fprintf(f, " Assist: weights %g, %g, %g (MCP, PIP, DIP) on |tau|; limits", d->w[0], d->w[1], d->w[2]);
  for (int j = 0; j < 3; j++) {
    if (isfinite(d->lim[j])) fprintf(f, " %g", d->lim[j]);
    else fprintf(f, " none");
    fprintf(f, "%s", j < 2 ? "," : " N mm.\n\n");
  }
  if (u && u->n > 1) {
    char sent[4096];
    fc_design_sets_sentence(d, u, sent, sizeof sent);
    const int ns = u->n - u->ndraw;
    fprintf(f, "## Does the answer hold across the model's uncertainty?\n\n%s\n\n| set |", sent);
    for (int s = 0; s < ns; s++) fprintf(f, " `%s` |", u->name[s]);
    fprintf(f, "\n|---|");
    for (int s = 0; s < ns; s++) fprintf(f, "---|");
    static const char *const jn[3] = {"MCP", "PIP", "DIP"};
    for (int j = 0; j < 3; j++) {
      fprintf(f, "\n| peak %s assist (N mm) |", jn[j]);
      for (int s = 0; s < ns; s++) fprintf(f, " %.1f |", u->out[s]->peak[j]);
    }
    fprintf(f, "\n| forces not feasible with any assist in the limits |");
    for (int s = 0; s < ns; s++) fprintf(f, " %d |", u->out[s]->ninfeasible);
    if (u->ndraw)
      fprintf(f,
              "\n\nThe %d posterior draws (`%s/posterior/`, parameter sets drawn from that fit's Gauss-Newton "
              "covariance) are in `uncertainty.csv`, each and as p05, p50, p95.",
              u->ndraw, u->posterior);
    fprintf(f,
            "\n\nThe same design file on each set (the first is this report's model; `human` is the literature set, "
            "`human-fit` "
            "the set fitted to the shipped human data, see its report). Every value per set and the spread: "
            "`uncertainty.csv`. "
            "The rest of this report is for `%s`.\n\n",
            m->name);
  }
  int nex = 0;
  for (int k = 0; k < d->np; k++) nex += r->exact[k];
  fprintf(f,
          "For each required force: whether the tendons alone deliver it (LP over the tension box), the largest force "
          "the finger can push along that direction (strict maximum) and the margin (positive) or deficit (negative), "
          "and the smallest assistive torques (N mm, positive flexing) that make it feasible: an LP with the assist as "
          "extra variables minimising their weighted magnitudes. ");
  if (nex == d->np)
    fprintf(
        f,
        "Every LP is **exact over the extensor network's slack patterns** (the network is linear on each; the answer "
        "is the best over every pattern the tension box reaches, searched without the torque balance that the assist "
        "relaxes):");
  else
    fprintf(f,
            "The LPs are exact over the network's slack patterns at %d of %d postures; the others (a straight finger, "
            "where "
            "the pattern search needs a rank-3 Jacobian) use the torque map of uniform 10 N:",
            nex, d->np);
  for (int k = 0; k < d->np; k++)
    if (r->exact[k]) fprintf(f, " posture %d, %d patterns%s", k + 1, r->npat[k], k + 1 < d->np ? ";" : ".");
  fprintf(f, " The exoskeleton assists MCP, PIP and DIP flexion; ");
  if (d->ab_held)
    fprintf(f, "its frame holds ab-ad (`ab = held`), so the ab-ad equation is not a constraint. A capacity is then the "
               "finger's with a frame "
               "of any strength: along a direction the flexion joints barely resist (radial, ulnar) only their torques "
               "limit it, and it "
               "can come out in kilonewtons, carried as ab-ad torque by the frame (the last column gives that torque "
               "at the required force).\n\n");
  else
    fprintf(f,
            "ab-ad is free (`ab = free`): the tendons must balance it, within the torque their 1 mN floors make there "
            "(about 0.02 N mm, the model's resolution), so a force needing more ab-ad torque than they give stays "
            "infeasible whatever the assist.\n\n");
  fprintf(f,
          "| # | posture | force | alone | capacity (N) | margin (N) | assist MCP | PIP | DIP | ab-ad %s (N mm) "
          "|\n|---|---|---|---|---|---|---|---|---|---|\n",
          d->ab_held ? "on the frame" : "residual");
  for (int k = 0; k < d->np; k++)
    for (int i = 0; i < d->nf[k]; i++) {
      const fc_design_force *x = &r->fr[k][i];
      if (x->capacity >= 1000) /* above what a finger pushes: the frame carries it, the tendons barely limit it */
        fprintf(f, "| %d | %s | %s | %s | > 1000: the frame carries it | | ", k + 1, d->pname[k], d->fdesc[k][i],
                x->alone_ok ? "yes" : "no");
      else
        fprintf(f, "| %d | %s | %s | %s | %.2f | %+.2f |", k + 1, d->pname[k], d->fdesc[k][i],
                x->alone_ok ? "yes" : "no", x->capacity, x->margin);
      if (x->assist_ok)
        fprintf(f, " %.1f | %.1f | %.1f | %.3g |\n", x->assist[0], x->assist[1], x->assist[2], x->ab_frame);
      else
        fprintf(f, " **infeasible %s** | | | |\n",
                x->ab_bound ? "at any assist: the tendons cannot balance ab-ad" : "within the limits");
    }
  fprintf(f, "\nPeak assist over the sequence (N mm): MCP %.1f, PIP %.1f, DIP %.1f.", r->peak[0], r->peak[1],
          r->peak[2]);
  if (r->ninfeasible)
    fprintf(f, " **%d required force(s) cannot be made feasible**; the peak is over the others.", r->ninfeasible);
  fprintf(f, "\n\n![assist along the sequence](assist.png)\n\n");
  fprintf(
      f,
      "Force sets at posture %d (%s, the largest weighted assist), tendons alone (static set) and with the peak assist "
      "(|tau_j| up to the peak at each joint), projected on the x-y and x-z planes of the base frame; arrows: the "
      "required forces.\n\n![force sets with and without assist](polytopes_worst.png)\n\n",
      r->worst + 1, d->pname[r->worst]);
  fprintf(
      f,
      "## Reachable path\n\nEach posture and the %d points between it and the next (on the straight line in joint "
      "angles) must be held as a free-finger steady "
      "state by the available tendons plus assist (LP, exact over the slack patterns: tau(t) + assist = K (q - "
      "q_rest), "
      "assist within the limits); the full model is then solved from rest with those tensions as hanging loads and the "
      "assist as joint torques, and the largest joint error of the posture it reaches is shown (the free finger's "
      "network strains from rest, not from the held posture, and the LP's optimum is one of many tension sets).\n\n",
      d->between);
  fprintf(f, "| point | ab / MCP / PIP / DIP (deg) | held | hold assist MCP / PIP / DIP (N mm) | full model error "
             "(deg) |\n|---|---|---|---|---|\n");
  for (int i = 0; i < r->npath; i++)
    fprintf(f, "| %d | %.1f / %.1f / %.1f / %.1f | %s | %.1f / %.1f / %.1f | %.3g |\n", i, r->pq[i][0] / DEG,
            r->pq[i][1] / DEG, r->pq[i][2] / DEG, r->pq[i][3] / DEG, r->phold[i] ? "yes" : "**no**", r->pa[i][0],
            r->pa[i][1], r->pa[i][2], r->pdev[i]);
  fprintf(f, "\nPath %s.\n\n", r->path_ok ? "reachable: every point held" : "**not reachable within the limits**");
  fprintf(f, "## Postures\n\nEach posture with its first required force (the arrow) and, where that force is feasible, "
             "the tendon tensions of the assisted solution (the network solved at the locked posture).\n\n");
  for (int k = 0; k < d->np; k++) fprintf(f, "![posture %d, %s](posture_%02d.png)\n\n", k + 1, d->pname[k], k + 1);
  fprintf(f, "Tables: `design.csv`, `path.csv`.\n");
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", p);
    return -1;
  }
  return 0;
}
