/* fc_map_io.c: a map written: grid.csv, a heat map per quantity and the report (fc_map.h). */
#include "fc_map.h"
#include "fc_kin.h"
#include "fc_solve.h"

#include "fc_sets.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_io.h"
#include "fc_plot.h"
#include "fc_render.h"

static const double DEG = M_PI / 180.0;

static const char *const qtitle[FC_MAP_NQ] = {"force-set volume (N^3)",
                                              "largest strictly palmar force (N)",
                                              "largest strictly distal force (N)",
                                              "largest strictly dorsal force (N)",
                                              "condition number of the force map",
                                              "full model at the box corners: hull volume (N^3)",
                                              "largest deviation of the linear map from the full model (N)"};
static const char *const qshort[FC_MAP_NQ] = {"set volume (N^3)",
                                              "max strictly palmar (N)",
                                              "max strictly distal (N)",
                                              "max strictly dorsal (N)",
                                              "condition of the map",
                                              "full model, corner hull volume (N^3)",
                                              "linear vs full model, corners (N)"};

/* the colour bar's title: the quantity's unit */
static const char *qunit(int q) {
  static const char *const u[FC_MAP_NQ] = {"N^3", "N", "N", "N", "", "N^3", "N"};
  return u[q];
}

static int mapped(const fc_map *r, int q) { return !(q == FC_MAP_FULLVOL && r->use_static); }

/* the grid point of quantity q's largest value (over the ok points when need_ok), -1 for none:
   the first in the grid's order (MCP, then PIP) of the points within 1e-6 of the largest, so that
   a plateau (the same maximum at several postures, as an LP's optimum is where MCP flexion leaves
   it unchanged) names one posture whatever the last digits of the LPs' answers; *ties (when not
   NULL) the other points within 1e-6 of it */
static int map_best(const fc_map *r, int q, int need_ok, int *ties) {
  const int n = r->nm * r->np;
  double hi = -INFINITY;
  for (int k = 0; k < n; k++) {
    const double v = r->val[(size_t)FC_MAP_NQ * k + q];
    if (isfinite(v) && (!need_ok || r->ok[k]) && v > hi) hi = v;
  }
  int best = -1, nt = 0;
  for (int k = 0; k < n && isfinite(hi); k++) {
    const double v = r->val[(size_t)FC_MAP_NQ * k + q];
    if (!isfinite(v) || (need_ok && !r->ok[k]) || !(v >= hi - 1e-6 * fabs(hi))) continue;
    if (best < 0) best = k;
    else nt++;
  }
  if (ties) *ties = nt;
  return best;
}

/* a static map's headline postures asked again on other parameter sets: the table of the report's
   section and uncertainty.csv (the same tendon scenario: the others up to each set's maxima) */
static int map_sets(const fc_model *m, const fc_map *r, const int *best, const fc_sets *S, const fc_prov *pv,
                    const char *dir, FILE *md, char *err, size_t errsz) {
  static const int qs[3] = {FC_MAP_PALMAR, FC_MAP_DISTAL, FC_MAP_DORSAL}, dirs[3] = {0, 4, 1};
  static const char *const qn[3] = {"palmar", "distal", "dorsal"};
  double val[3][FC_SETS_MAX + 1];
  int have[3] = {0, 0, 0};
  for (int i = 0; i < 3; i++) {
    const int k = best[qs[i]];
    if (k < 0) continue;
    have[i] = 1;
    val[i][0] = r->val[(size_t)FC_MAP_NQ * k + qs[i]];
    for (int s = 0; s < S->n; s++) {
      fc_forces_opts o = r->opt;
      o.q[FC_AB] = 0;
      o.q[FC_MCP] = (r->mcp0 + (k / r->np) * r->step) * DEG;
      o.q[FC_PIP] = (r->pip0 + (k % r->np) * r->step) * DEG;
      o.q[FC_DIP] = r->dip[k] * DEG;
      for (int t = 0; t < m->nt; t++)
        if (o.thi[t] > o.tlo[t] && o.thi[t] == m->fmax[t]) o.thi[t] = S->m[s].fmax[t];
      double v = 0;
      val[i][s + 1] = S->m[s].nt == m->nt && fc_forces_exact_strict(&S->m[s], &o, dirs[i], &v) == 0 ? v : 0;
    }
  }
  const int ns = S->n - S->ndraw;
  fprintf(md,
          "## The headline across parameter sets\n\nEach largest force above, asked again at its posture on other "
          "parameter sets (by default `human` "
          "and `human-fit`; the same tendons removed, the others up to each set's maximal forces), exact static set, N "
          "(0: none)%s%s%s. "
          "Every value: `uncertainty.csv`. (Each set's own largest over the grid can sit elsewhere: map it with "
          "`--model`.)\n\n| force at its posture | `%s` |",
          S->ndraw ? "; and over the posterior draws of `" : "", S->ndraw ? S->posterior : "", S->ndraw ? "`" : "",
          m->name);
  for (int s = 0; s < ns; s++) fprintf(md, " `%s` |", S->m[s].name);
  if (S->ndraw) fprintf(md, " %d draws p05 / p50 / p95 |", S->ndraw);
  fprintf(md, "\n|---|---|");
  for (int s = 0; s < ns + (S->ndraw > 0); s++) fprintf(md, "---|");
  fprintf(md, "\n");
  char p[1200];
  fc_out o;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "uncertainty.csv"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# the map's largest forces asked again at their postures on each parameter set and posterior draw (0: "
               "none); p05, p50, p95 over the draws\noutput,model,value\n");
  for (int i = 0; i < 3; i++) {
    if (!have[i]) continue;
    const int k = best[qs[i]];
    fprintf(md, "| %s at %g / %g / %.4g | %.4g |", qn[i], r->mcp0 + (k / r->np) * r->step,
            r->pip0 + (k % r->np) * r->step, r->dip[k], val[i][0]);
    fprintf(o.f, "largest_%s_N,%s,%.6g\n", qn[i], m->name, val[i][0]);
    for (int s = 0; s < S->n; s++) fprintf(o.f, "largest_%s_N,%s,%.6g\n", qn[i], S->m[s].name, val[i][s + 1]);
    for (int s = 0; s < ns; s++) fprintf(md, " %.4g |", val[i][s + 1]);
    if (S->ndraw) {
      double w[FC_SETS_MAX];
      for (int s = ns; s < S->n; s++) w[s - ns] = val[i][s + 1];
      const double a = fc_sets_quantile(w, S->ndraw, 0.05), b = fc_sets_quantile(w, S->ndraw, 0.5),
                   c = fc_sets_quantile(w, S->ndraw, 0.95);
      fprintf(md, " %.4g / %.4g / %.4g |", a, b, c);
      fprintf(o.f, "largest_%s_N,p05,%.6g\nlargest_%s_N,p50,%.6g\nlargest_%s_N,p95,%.6g\n", qn[i], a, qn[i], b, qn[i],
              c);
    }
    fprintf(md, "\n");
  }
  fprintf(md, "\n");
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  return 0;
}

int fc_map_write(const fc_model *m, const fc_map *r, const fc_sets *sets, const fc_prov *pv, const char *dir,
                 const char *name, char *err, size_t errsz) {
  char p[1100];
  fc_out o;
  int n = r->nm * r->np;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "grid.csv"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# force capability per posture, %s set; ab 0; DIP %s; strict maxima empty where infeasible\n",
          r->use_static ? "static" : "compliant", r->dip_fixed ? "fixed" : "from the coupling rule");
  fprintf(o.f, "mcp_deg,pip_deg,dip_deg,ok");
  for (int q = 0; q < FC_MAP_NQ; q++) fprintf(o.f, ",%s", fc_map_qname[q]);
  fprintf(o.f, "\n");
  for (int k = 0; k < n; k++) {
    fprintf(o.f, "%g,%g,%g,%d", r->mcp0 + (k / r->np) * r->step, r->pip0 + (k % r->np) * r->step, r->dip[k], r->ok[k]);
    for (int q = 0; q < FC_MAP_NQ; q++) fprintf(o.f, ",%.6g", r->val[(size_t)FC_MAP_NQ * k + q]);
    fprintf(o.f, "\n");
  }
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", p);
    return -1;
  }
  /* heat maps: MCP across, PIP up */
  int best[FC_MAP_NQ], ties[FC_MAP_NQ] = {0};
  double *z = malloc(sizeof(double) * (size_t)n);
  for (int q = 0; q < FC_MAP_NQ; q++) {
    double lo = INFINITY, hi = -INFINITY;
    best[q] = -1;
    if (!mapped(r, q)) continue;
    for (int k = 0; k < n; k++) {
      double v = r->val[(size_t)FC_MAP_NQ * k + q];
      if (q == FC_MAP_COND && isfinite(v)) v = log10(v);
      z[k] = isfinite(v) ? v : NAN;
      if (!isfinite(v)) continue;
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
    best[q] = map_best(r, q, 0, &ties[q]);
    if (!(hi >= lo)) {
      lo = 0;
      hi = 1;
    }
    if (hi == lo) hi = lo + 1;
    fc_plot pl;
    if (fc_plot_begin(&pl, pv, 900, 760, 1, 1)) {
      free(z);
      snprintf(err, errsz, "out of memory");
      return -1;
    }
    double x0 = r->mcp0 - 0.5 * r->step, x1 = r->mcp0 + (r->nm - 0.5) * r->step;
    double y0 = r->pip0 - 0.5 * r->step, y1 = r->pip0 + (r->np - 0.5) * r->step;
    char title[160];
    snprintf(title, sizeof title, "%s%s, %s (white: none)", q == FC_MAP_COND ? "log10 " : "", qshort[q],
             r->use_static ? "static" : "compliant");
    double W = x1 - x0;
    fc_plot_panel_cbar(&pl, x0, x1, y0, y1, 0, "MCP flexion (deg)", "PIP flexion (deg)", title);
    fc_plot_heatmap(&pl, r->nm, r->np, z, r->mcp0, r->step, r->pip0, r->step, lo, hi);
    double lev[6];
    for (int l = 0; l < 6; l++) lev[l] = lo + (hi - lo) * (l + 1) / 7.0;
    /* contours: a blank cell takes the mean of its valid neighbours, so that it draws no ring */
    double *zc = malloc(sizeof(double) * (size_t)n);
    for (int k = 0; k < n; k++) {
      zc[k] = z[k];
      if (!isnan(z[k])) continue;
      int a = k / r->np, b = k % r->np, c = 0;
      double s = 0;
      for (int da = -1; da <= 1; da++)
        for (int db = -1; db <= 1; db++) {
          int aa = a + da, bb = b + db;
          if (aa < 0 || bb < 0 || aa >= r->nm || bb >= r->np || isnan(z[aa * r->np + bb])) continue;
          s += z[aa * r->np + bb];
          c++;
        }
      zc[k] = c ? s / c : lo;
    }
    fc_plot_contours(&pl, r->nm, r->np, zc, r->mcp0, r->step, r->pip0, r->step, lev, 6, FC_C_BLACK);
    free(zc);
    if (best[q] >= 0) {
      double bx[1] = {r->mcp0 + (best[q] / r->np) * r->step}, by[1] = {r->pip0 + (best[q] % r->np) * r->step};
      fc_plot_points(&pl, 1, bx, by, FC_C_RED, 2.0);
      char lab[96];
      if (ties[q]) snprintf(lab, sizeof lab, "max %.3g at %g/%g (the same at %d more)", hi, bx[0], by[0], ties[q]);
      else snprintf(lab, sizeof lab, "max %.3g at %g/%g", hi, bx[0], by[0]);
      int right = bx[0] > 0.5 * (x0 + x1);
      fc_plot_text(&pl, bx[0] + (right ? -1 : 1) * 0.02 * W,
                   by[0] + (by[0] > 0.5 * (y0 + y1) ? -0.05 : 0.03) * (y1 - y0), right ? 1 : 0, lab);
    }
    fc_plot_frame(&pl); /* the axes' box over the cells */
    fc_plot_colorbar_right(&pl, lo, hi, q == FC_MAP_COND ? "log10" : qunit(q));
    char file[64];
    snprintf(file, sizeof file, "map_%s.png", fc_map_qname[q]);
    if (fc_plot_end(&pl, fc_path(p, sizeof p, dir, file), err, errsz)) {
      free(z);
      return -1;
    }
  }
  free(z);
  /* the posture of the largest palmar force, drawn */
  if (best[FC_MAP_PALMAR] >= 0) {
    int k = best[FC_MAP_PALMAR];
    double q[FC_NJ] = {0, (r->mcp0 + (k / r->np) * r->step) * DEG, (r->pip0 + (k % r->np) * r->step) * DEG,
                       r->dip[k] * DEG};
    /* the network at the optimum's tensions (solved locked, as the static definition holds the
       posture), and the force it makes: the picture shows what the number is */
    fc_netout no;
    double fvec[3], *fp = NULL;
    char ttl[160];
    snprintf(ttl, sizeof ttl, "largest palmar force over the grid, %.3g N", r->val[k * FC_MAP_NQ + FC_MAP_PALMAR]);
    fc_forces_opts o = r->opt;
    memcpy(o.q, q, sizeof o.q);
    o.linear_only = 1;
    o.exact_static = 0;
    o.nsamples = 0;
    o.threads = 1;
    fc_forces fr;
    int drawn = 0;
    char e2[600];
    if (r->use_static && fc_forces_run(m, &o, &fr, e2, sizeof e2) == 0 && fr.exact_ok[0]) {
      fc_load ld;
      fc_load_init(m, &ld);
      memcpy(ld.q_ref, q, sizeof ld.q_ref);
      for (int t = 0; t < m->nt; t++) ld.in[t] = (fc_input){FC_IN_WEIGHT, fr.exact_t[0][t]};
      fc_load_prepare(m, &ld);
      fc_state st;
      if (fc_solve(m, &ld, 1, &st) == FC_CONVERGED) {
        no = st.net;
        double dir3[3];
        fc_kin_strict_direction(st.net.kin.R, 0, dir3);
        for (int c = 0; c < 3; c++) fvec[c] = fr.exact[0] * dir3[c];
        fp = fvec;
        drawn = 1;
      }
    }
    if (r->use_static) fc_forces_free(&fr);
    if (!drawn) { /* the compliant map's value is the zonotope's: the posture alone */
      fc_render_bare(m, q, &no);
      snprintf(ttl, sizeof ttl, "largest palmar force over the grid (%.3g N): the posture",
               r->val[k * FC_MAP_NQ + FC_MAP_PALMAR]);
    }
    fc_render_opts ro = {ttl, fp, 0};
    if (fc_render_png(m, &no, q, &ro, pv, fc_path(p, sizeof p, dir, "best_palmar_posture.png"), err, errsz)) return -1;
  }
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "report.md"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  fprintf(o.f, "# Force capability map `%s`\n\n```\n", name);
  fc_prov_write(o.f, pv, "");
  fprintf(o.f,
          "```\n\nModel `%s`. Grid: MCP %g..%g, PIP %g..%g by %g deg (%d x %d postures), ab 0, DIP %s. At each posture "
          "the %s "
          "force set of `fingercap forces` (tension box [1 mN, maximal force] unless bounds were given; compliant: the "
          "tangent "
          "of the pinned steady state at uniform 10 N, whose deviation from the full model at the box corners "
          "`fingercap forces` reports for one posture and the map does not recompute), its volume, the largest "
          "strictly palmar, distal and dorsal forces (LPs; "
          "white where the direction's line misses the set) and the condition number (largest / smallest singular "
          "value) of "
          "its 3x6 force map.\n\n",
          m->name, r->mcp0, r->mcp0 + (r->nm - 1) * r->step, r->pip0, r->pip0 + (r->np - 1) * r->step, r->step, r->nm,
          r->np, r->dip_fixed ? "fixed" : "= ratio x PIP (the coupling rule)", r->use_static ? "static" : "compliant");
  if (r->dip_fixed) fprintf(o.f, "DIP fixed at %g deg.\n\n", r->dip_deg);
  else fprintf(o.f, "DIP = %.3f x PIP, clipped to the DIP range.\n\n", r->dip_ratio);
  if (r->nfail) fprintf(o.f, "**%d postures failed** (left blank); the first: %s\n\n", r->nfail, r->first_fail);
  if (r->nundef)
    fprintf(o.f,
            "**No static set at %d postures** (white in the maps, empty in `grid.csv`; the first: %s): there the "
            "finger is straight and its "
            "fingertip Jacobian has rank 2, so J^T f = tau has no solution for a general tau. The compliant map has a "
            "set there.\n\n",
            r->nundef, r->first_undef);
  if (!r->use_static)
    fprintf(
        o.f,
        "How good the linear map is: at every posture the full model is solved at the 64 corners of the tension box "
        "(%d of %d solves did not converge and are left out); the hull of those forces and the largest distance of a "
        "corner from the zonotope's vertex are mapped too. Where the deviation is large, read the zonotope's figures "
        "as "
        "the tangent's, not the finger's (run `fingercap forces` there for the nonlinear set).\n\n",
        r->ncorner_fail, 64 * (r->nm * r->np - r->nfail));
  else
    fprintf(o.f, "The static set is **exact over the extensor network's slack patterns** at every posture that has "
                 "one: its volume is that of its "
                 "convex hull (the maxima along 138 directions, each the best LP over the patterns the box reaches, "
                 "refined until no "
                 "facet has a support point beyond it), its strict maxima the best LP over the patterns; the condition "
                 "number is the "
                 "torque map's of uniform 10 N (one pattern's linear map). The network is re-solved with the tensions "
                 "of every support "
                 "point; the largest gap (as a force) is mapped.\n\n");
  /* a compliant map's figures are the tangent's: beside each force its corner deviation there, and a
     mark where that exceeds 10 % of the value (the answer is then within its own error) */
  int marked = 0, anyties = 0;
  fprintf(o.f, "| quantity | largest | at MCP / PIP / DIP (deg) |%s\n|---|---|---|%s\n",
          r->use_static ? "" : " tangent's corner deviation there (N) |", r->use_static ? "" : "---|");
  for (int q = 0; q < FC_MAP_NQ; q++) {
    if (!mapped(r, q)) {
      fprintf(o.f, "| %s | (compliant maps only) | |%s\n", qtitle[q], r->use_static ? "" : " |");
      continue;
    }
    if (best[q] < 0) {
      fprintf(o.f, "| %s | infeasible everywhere | |%s\n", qtitle[q], r->use_static ? "" : " |");
      continue;
    }
    const int k = best[q];
    double val = r->val[(size_t)FC_MAP_NQ * k + q], dev = r->val[(size_t)FC_MAP_NQ * k + FC_MAP_DEV];
    int force = q == FC_MAP_PALMAR || q == FC_MAP_DISTAL || q == FC_MAP_DORSAL;
    int bad = !r->use_static && force && isfinite(dev) && dev > 0.1 * fabs(val);
    marked += bad;
    char tie[80] = "";
    if (ties[q]) snprintf(tie, sizeof tie, " (and %d more within 1e-6 of it)", ties[q]);
    anyties += ties[q] > 0;
    fprintf(o.f, "| %s | %.4g%s | %g / %g / %.4g%s |", qtitle[q], val, bad ? " **(deviation > 10 %)**" : "",
            r->mcp0 + (k / r->np) * r->step, r->pip0 + (k % r->np) * r->step, r->dip[k], tie);
    if (!r->use_static) {
      if (force && isfinite(dev)) fprintf(o.f, " %.3g |", dev);
      else fprintf(o.f, " |");
    }
    fprintf(o.f, "\n");
  }
  fprintf(o.f, "\n");
  if (anyties)
    fprintf(o.f, "Where the largest value is the same to 1e-6 of it at several postures (a plateau: the maximum "
                 "does not change with one of the angles there), the first of them in the grid's order (MCP, then "
                 "PIP, from the smallest) is named, and the others are counted.\n\n");
  if (marked)
    fprintf(o.f,
            "**%d of these largest forces are within the tangent's own error** (its deviation from the full model at "
            "the box corners "
            "there exceeds 10 %% of the value): read them as the zonotope's, not the finger's; `set = static` (the "
            "default) maps "
            "the exact static set.\n\n",
            marked);
  if (sets && sets->n > 0 && r->use_static && map_sets(m, r, best, sets, pv, dir, o.f, err, errsz)) {
    fc_out_abort(&o);
    return -1;
  }
  for (int q = 0; q < FC_MAP_NQ; q++)
    if (mapped(r, q)) fprintf(o.f, "![%s](map_%s.png)\n\n", qtitle[q], fc_map_qname[q]);
  if (best[FC_MAP_PALMAR] >= 0) fprintf(o.f, "![the posture of the largest palmar force](best_palmar_posture.png)\n\n");
  fprintf(o.f, "Every posture: `grid.csv`.\n");
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", p);
    return -1;
  }
  return 0;
}

void fc_map_headline(FILE *f, const fc_model *m, const fc_map *r) {
  const int n = r->nm * r->np;
  fprintf(f, "%s force set over %d postures (MCP %g..%g, PIP %g..%g by %g deg; %s) of %s:\n",
          r->use_static ? "static" : "compliant", n, r->mcp0, r->mcp0 + (r->nm - 1) * r->step, r->pip0,
          r->pip0 + (r->np - 1) * r->step, r->step, r->dip_fixed ? "DIP fixed" : "DIP from PIP", m->name);
  static const int qs[3] = {FC_MAP_PALMAR, FC_MAP_DORSAL, FC_MAP_DISTAL};
  static const char *const qn[3] = {"palmar", "dorsal", "distal"};
  for (int k = 0; k < 3; k++) {
    const int best = map_best(r, qs[k], 1, NULL);
    if (best < 0) fprintf(f, "  largest %-7s none over the grid\n", qn[k]);
    else
      fprintf(f, "  largest %-7s %8.4g N at MCP %g, PIP %g, DIP %.4g deg\n", qn[k], r->val[best * FC_MAP_NQ + qs[k]],
              r->mcp0 + (best / r->np) * r->step, r->pip0 + (best % r->np) * r->step, r->dip[best]);
  }
  if (r->nfail) fprintf(f, "  %d postures failed (report.md)\n", r->nfail);
}
