/* fc_reach_io.c: a reachable set written: its samples, figures and report. */
#include "fc_reach.h"

#include "fc_h5.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_qrng.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "fc_io.h"
#include "fc_num.h"
#include "fc_sets.h"
#include "fc_render.h"
#include "fc_plot.h"

static const double D = 180 / M_PI;

static void scatter_panel(fc_plot *pl, const double *x, const double *y, int n, const char *xl, const char *yl,
                          const char *title, int equal) {
  double x0, x1, y0, y1;
  fc_plot_limits(x, n, 1, &x0, &x1);
  fc_plot_limits(y, n, 1, &y0, &y1);
  fc_plot_panel(pl, x0, x1, y0, y1, equal, xl, yl, title);
  fc_plot_points(pl, n, x, y, FC_C_BLUE, 0.25);
  double *xy = malloc(sizeof(double) * 2 * (size_t)(n ? n : 1)), *poly = malloc(sizeof(double) * 2 * (size_t)(n + 2));
  for (int i = 0; i < n; i++) {
    xy[2 * i] = x[i];
    xy[2 * i + 1] = y[i];
  }
  double a;
  int np = n > 2 ? fc_hull2(xy, n, poly, &a) : 0;
  double *px = malloc(sizeof(double) * (size_t)(np + 1)), *py = malloc(sizeof(double) * (size_t)(np + 1));
  for (int i = 0; i <= np && np; i++) {
    px[i] = poly[2 * (i % np)];
    py[i] = poly[2 * (i % np) + 1];
  }
  if (np) fc_plot_line(pl, np + 1, px, py, FC_C_RED, 2, 0);
  /* no legend over the data: the titles say it (dots the steady states, red their hull) */
  free(xy);
  free(poly);
  free(px);
  free(py);
}

/* the samples as samples.h5: the CSV's columns, the same values (in double precision, not rounded
   to the CSV's digits) */
static int write_h5(const fc_model *m, const fc_reach *r, const fc_prov *pv, const char *dir, char *err, size_t errsz) {
  fc_h5_col c[FC_NT + FC_NJ + 4];
  char names[FC_NT][FC_NAMELEN + 4];
  int nc = 0;
  for (int t = 0; t < m->nt; t++) {
    snprintf(names[t], sizeof names[t], "%s_%s", m->tname[t], r->excursion ? "mm" : "N");
    c[nc++] = (fc_h5_col){names[t], r->excursion ? "mm" : "N", r->in + t, FC_NT, 1, 0};
  }
  static const char *const qn[FC_NJ] = {"ab_deg", "mcp_deg", "pip_deg", "dip_deg"};
  for (int j = 0; j < FC_NJ; j++) c[nc++] = (fc_h5_col){qn[j], "deg", r->q + j, FC_NJ, D, 0};
  static const char *const tn[3] = {"tip_x_mm", "tip_y_mm", "tip_z_mm"};
  for (int a = 0; a < 3; a++) c[nc++] = (fc_h5_col){tn[a], "mm", r->tip + a, 3, 1, 0};
  double *conv = malloc(sizeof(double) * (size_t)(r->n > 0 ? r->n : 1));
  if (!conv) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  for (int i = 0; i < r->n; i++) conv[i] = r->status[i] == FC_CONVERGED;
  c[nc++] = (fc_h5_col){"converged", "1 converged, 0 not", conv, 1, 1, 1};
  char desc[200], p[1100];
  snprintf(desc, sizeof desc, "reachable set: Sobol samples of the %s box (shifted by the seed), free finger from rest",
           r->excursion ? "excursion (pull, mm)" : "tension (hanging weight, N)");
  const int rc =
      fc_h5_write_table(fc_path(p, sizeof p, dir, "samples.h5"), "samples", desc, pv, nc, c, r->n, err, errsz);
  free(conv);
  return rc;
}

int fc_reach_write(const fc_model *m, const fc_reach *r, const fc_prov *pv, const char *dir, const char *name, int hdf5,
                   char *err, size_t errsz) {
  char p[1100];
  fc_out o;
  if (hdf5) {
    if (write_h5(m, r, pv, dir, err, errsz)) return -1;
    goto figures;
  }
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "samples.csv"))) goto bad;
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# reachable set: Sobol samples of the %s box (shifted by the seed), free finger from rest\n",
          r->excursion ? "excursion (pull, mm)" : "tension (hanging weight, N)");
  for (int t = 0; t < m->nt; t++) fprintf(o.f, "%s_%s,", m->tname[t], r->excursion ? "mm" : "N");
  fprintf(o.f, "ab_deg,mcp_deg,pip_deg,dip_deg,tip_x_mm,tip_y_mm,tip_z_mm,converged\n");
  for (int i = 0; i < r->n; i++) {
    /* the numbers without printf (fc_num: the same bytes), a million rows being common */
    for (int t = 0; t < m->nt; t++) {
      fc_num_put(o.f, "%.6f", r->in[FC_NT * i + t]);
      fputc(',', o.f);
    }
    for (int j = 0; j < FC_NJ; j++) {
      fc_num_put(o.f, "%.6f", r->q[FC_NJ * i + j] * D);
      fputc(',', o.f);
    }
    for (int a = 0; a < 3; a++) {
      fc_num_put(o.f, "%.5f", r->tip[3 * i + a]);
      fputc(',', o.f);
    }
    fputs(r->status[i] == FC_CONVERGED ? "1\n" : "0\n", o.f);
    if ((i & 16383) == 16383) fc_progress("reach: writing samples.csv", i + 1, r->n); /* a long write is not silent */
  }
  if (r->n > 16383) fc_progress("reach: writing samples.csv", r->n, r->n);
  if (fc_out_commit(&o)) goto bad;
figures:
  // plots: (PIP, DIP), (MCP, PIP), (ab, MCP), fingertip sagittal
  {
    int n = r->n;
    double *a = malloc(sizeof(double) * (size_t)n), *b = malloc(sizeof(double) * (size_t)n);
    fc_plot pl;
    fc_plot_begin(&pl, pv, 1400, 1200, 2, 2);
    static const int pairs[3][2] = {{FC_PIP, FC_DIP}, {FC_MCP, FC_PIP}, {FC_AB, FC_MCP}};
    static const char *lab[4] = {"ab-ad (deg, abduction +)", "MCP flexion (deg)", "PIP flexion (deg)",
                                 "DIP flexion (deg)"};
    for (int k = 0; k < 3; k++) {
      int c = 0;
      for (int i = 0; i < n; i++)
        if (r->status[i] == FC_CONVERGED) {
          a[c] = r->q[FC_NJ * i + pairs[k][0]] * D;
          b[c] = r->q[FC_NJ * i + pairs[k][1]] * D;
          c++;
        }
      char t[128];
      snprintf(t, sizeof t, "%s-%s: %d steady states (dots), hull (red)", fc_joint_name[pairs[k][0]],
               fc_joint_name[pairs[k][1]], c);
      scatter_panel(&pl, a, b, c, lab[pairs[k][0]], lab[pairs[k][1]], t, 0);
    }
    int c = 0;
    for (int i = 0; i < n; i++)
      if (r->status[i] == FC_CONVERGED) {
        a[c] = r->tip[3 * i];
        b[c] = r->tip[3 * i + 1];
        c++;
      }
    scatter_panel(&pl, a, b, c, "fingertip x (mm, distal)", "fingertip y (mm, palmar)",
                  "fingertip, sagittal: states (dots), hull (red)", 1);
    free(a);
    free(b);
    if (fc_plot_end(&pl, fc_path(p, sizeof p, dir, "reach.png"), err, errsz)) return -1;
  }
  for (int e = 0; e < 2 && r->ext_ok[0] && r->ext_ok[1]; e++) {
    fc_render_opts ro = {e ? "most extended sample" : "most flexed sample", NULL, 0};
    if (fc_render_png(m, &r->ext_net[e], r->ext_v[e], &ro, pv,
                      fc_path(p, sizeof p, dir, e ? "posture_extended.png" : "posture_flexed.png"), err, errsz))
      return -1;
  }
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "report.md"))) goto bad;
  fprintf(o.f, "# Reachable joint set: %s\n\n", name);
  fc_prov_write(o.f, pv, "    ");
  fprintf(o.f,
          "\n%d Sobol samples of the %s box, model `%s`, free finger starting at rest; %d did not converge and are "
          "left out of every figure.\n\n",
          r->n, r->excursion ? "excursion" : "tension", m->name, r->nfail);
  /* the six figures: the hull beside the occupancy estimate; where the estimate exceeds the hull
     of the same samples, the set is thinner than a cell and the cells' measure is no estimate of
     the set's (a set of one posture is one cell's volume) */
  const struct {
    const char *name, *unit, *cell;
    double hull, occ;
  } fig[6] = {{"(MCP, PIP, DIP) volume", "deg^3", "5 deg", r->vol_mpd_deg3, r->occ_mpd_deg3},
              {"(PIP, DIP) area", "deg^2", "2 deg", r->area_pd_deg2, r->occ_pd_deg2},
              {"(MCP, PIP) area", "deg^2", "2 deg", r->area_mp_deg2, r->occ_mp_deg2},
              {"(ab, MCP) area", "deg^2", "2 deg", r->area_am_deg2, r->occ_am_deg2},
              {"fingertip workspace volume", "mm^3", "2 mm", r->vol_tip_mm3, r->occ_tip_mm3},
              {"fingertip sagittal area", "mm^2", "1 mm", r->area_sag_mm2, r->occ_sag_mm2}};
  fprintf(o.f, "| figure | convex hull | occupancy estimate (cell) |\n|---|---|---|\n");
  for (int k = 0; k < 6; k++)
    fprintf(o.f, "| %s | %.4g %s | %.4g %s (%s) |\n", fig[k].name, fig[k].hull, fig[k].unit, fig[k].occ, fig[k].unit,
            fig[k].cell);
  fprintf(o.f, "\nThe occupancy estimate counts grid cells holding a sample: it does not fill in non-convex gaps, it "
               "under-counts where samples are sparse, and it over-counts a set thinner than a cell (it measures the "
               "cells, not the set).");
  int thin = 0;
  for (int k = 0; k < 6; k++)
    if (fig[k].occ > fig[k].hull)
      fprintf(o.f, "%s%s",
              thin++ ? ", "
                     : " Here the occupancy estimate exceeds the convex hull of the same samples, so the set is "
                       "thinner than a cell, for: ",
              fig[k].name);
  if (thin) fprintf(o.f, "; there the hull is the figure to use.");
  fprintf(o.f, "\n\n![reach](reach.png)\n");
  if (r->ext_ok[0] && r->ext_ok[1])
    fprintf(o.f, "\nThe most flexed and the most extended samples (largest and smallest MCP + PIP + DIP):\n\n![most "
                 "flexed](posture_flexed.png)\n\n![most extended](posture_extended.png)\n");
  if (fc_out_commit(&o)) goto bad;
  return 0;
bad:
  fc_out_abort(&o);
  snprintf(err, errsz, "%s: cannot write", p);
  return -1;
}

void fc_reach_headline(FILE *f, const fc_model *m, const fc_reach *r) {
  (void)m;
  double lo[FC_NJ], hi[FC_NJ];
  int nok = 0;
  for (int j = 0; j < FC_NJ; j++) {
    lo[j] = INFINITY;
    hi[j] = -INFINITY;
  }
  for (int i = 0; i < r->n; i++) {
    if (r->status[i] != FC_CONVERGED) continue;
    nok++;
    for (int j = 0; j < FC_NJ; j++) {
      const double d = r->q[4 * i + j] * 180.0 / M_PI;
      lo[j] = fmin(lo[j], d);
      hi[j] = fmax(hi[j], d);
    }
  }
  fprintf(f, "reachable set of %d %s samples (%d converged):\n", r->n, r->excursion ? "excursion" : "tension", nok);
  if (!nok) return;
  fprintf(f, "  joint ranges (deg): ab %.1f..%.1f, MCP %.1f..%.1f, PIP %.1f..%.1f, DIP %.1f..%.1f\n", lo[0], hi[0],
          lo[1], hi[1], lo[2], hi[2], lo[3], hi[3]);
  fprintf(f, "  PIP:DIP hull %.4g deg^2, MCP:PIP hull %.4g deg^2, MCP-PIP-DIP hull %.4g deg^3\n", r->area_pd_deg2,
          r->area_mp_deg2, r->vol_mpd_deg3);
  fprintf(f, "  fingertip workspace %.4g mm^3 (sagittal %.4g mm^2)\n", r->vol_tip_mm3, r->area_sag_mm2);
}
