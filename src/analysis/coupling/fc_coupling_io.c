/* fc_coupling_io.c: a coupling envelope written: curves, envelope, report and figures. */
#include "fc_coupling.h"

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

int fc_coupling_write(const fc_model *m, const fc_coupling *c, const fc_prov *pv, const char *dir, const char *name,
                      char *err, size_t errsz) {
  char p[1100];
  fc_out o;
  const int per = 2 * (c->steps + 1);
  static const char *bn[2] = {"flexion", "extension"};
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "curves.csv"))) goto bad;
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# PIP:DIP curves; finger 0 is the nominal finger; flexion: FDP pulled, others soft; extension: FDP "
               "released, ED pulled\nfinger,branch,step,pip_deg,dip_deg\n");
  for (int i = 0; i < c->nf; i++) {
    if ((i & 255) == 255) fc_progress("coupling: writing curves.csv", i, c->nf); /* a long write is not silent */
    if (!c->ok[i]) continue;
    for (int br = 0; br < 2; br++)
      for (int s = 0; s <= c->steps; s++) {
        fprintf(o.f, "%d,%s,%d,", i, bn[br], s); /* the numbers without printf (fc_num: the same bytes) */
        fc_num_put(o.f, "%.5f", c->pip[(size_t)i * per + br * (c->steps + 1) + s] * D);
        fputc(',', o.f);
        fc_num_put(o.f, "%.5f", c->dip[(size_t)i * per + br * (c->steps + 1) + s] * D);
        fputc('\n', o.f);
      }
  }
  if (c->nf > 255) fc_progress("coupling: writing curves.csv", c->nf, c->nf);
  if (fc_out_commit(&o)) goto bad;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "envelope.csv"))) goto bad;
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f,
          "# DIP across the population per %.0f-deg PIP bin (curves linearly interpolated at the bin "
          "centre)\nbranch,pip_deg,fingers,dip_min_deg,dip_p5_deg,dip_median_deg,dip_p95_deg,dip_max_deg\n",
          c->bin_deg);
  for (int br = 0; br < 2; br++)
    for (int b = 0; b < c->nbins; b++) {
      const double *e = c->env + (size_t)(br * c->nbins + b) * 6;
      if (e[0] == 0) continue;
      fprintf(o.f, "%s,%.1f,%.0f,%.4f,%.4f,%.4f,%.4f,%.4f\n", bn[br], (b + 0.5) * c->bin_deg, e[0], e[1], e[2], e[3],
              e[4], e[5]);
    }
  if (fc_out_commit(&o)) goto bad;
  // band plot: 5-95% band, min/max dashed, nominal curve, reachable region
  {
    fc_plot pl;
    fc_plot_begin(&pl, pv, 1800, 650, 3, 1); /* the two branches, and the legend beside them (off the data) */
    double *x = malloc(sizeof(double) * (size_t)(2 * c->nbins + 2)),
           *y = malloc(sizeof(double) * (size_t)(2 * c->nbins + 2));
    for (int br = 0; br < 2; br++) {
      char t[128];
      snprintf(t, sizeof t, "PIP:DIP, %s branch, %d fingers", bn[br], c->nf);
      double ymin = -10, ymax = 90;
      fc_plot_panel(&pl, 0, 110, ymin, ymax, 0, "PIP flexion (deg)", "DIP flexion (deg)", t);
      if (c->reach_np > 2) {
        for (int i = 0; i <= c->reach_np; i++) {
          x[i] = c->reach_poly[2 * (i % c->reach_np)];
          y[i] = c->reach_poly[2 * (i % c->reach_np) + 1];
        }
        fc_plot_fill(&pl, c->reach_np, x, y, 225, 235, 250);
        fc_plot_line(&pl, c->reach_np + 1, x, y, FC_C_CYAN, 1, 1);
      }
      int k = 0;
      for (int b = 0; b < c->nbins; b++) {
        const double *e = c->env + (size_t)(br * c->nbins + b) * 6;
        if (e[0] > 0) {
          x[k] = (b + 0.5) * c->bin_deg;
          y[k] = e[2];
          k++;
        }
      }
      int k2 = k;
      for (int b = c->nbins - 1; b >= 0; b--) {
        const double *e = c->env + (size_t)(br * c->nbins + b) * 6;
        if (e[0] > 0) {
          x[k2] = (b + 0.5) * c->bin_deg;
          y[k2] = e[4];
          k2++;
        }
      }
      if (k > 1) fc_plot_fill(&pl, k2, x, y, 250, 200, 160);
      for (int col = 1; col <= 5; col += 4) {
        int kk = 0;
        for (int b = 0; b < c->nbins; b++) {
          const double *e = c->env + (size_t)(br * c->nbins + b) * 6;
          if (e[0] > 0) {
            x[kk] = (b + 0.5) * c->bin_deg;
            y[kk] = e[col];
            kk++;
          }
        }
        fc_plot_line(&pl, kk, x, y, FC_C_ORANGE, 1, 1);
      }
      double *px = malloc(sizeof(double) * (size_t)(c->steps + 1)),
             *py = malloc(sizeof(double) * (size_t)(c->steps + 1));
      for (int s = 0; s <= c->steps; s++) {
        px[s] = c->pip[br * (c->steps + 1) + s] * D;
        py[s] = c->dip[br * (c->steps + 1) + s] * D;
      }
      fc_plot_line(&pl, c->steps + 1, px, py, FC_C_BLACK, 2.5, 0);
      free(px);
      free(py);
      const char *lt[4] = {"nominal finger", "population 5-95%", "population min/max", "reachable (tension sampling)"};
      const int lc[4] = {FC_C_BLACK, FC_C_ORANGE, FC_C_ORANGE, FC_C_CYAN}, lk[4] = {0, 2, 0, 0};
      if (br == 1) {
        fc_plot_blank_panel(&pl, "");
        fc_plot_legend(&pl, 4, lt, lc, lk, 2);
      }
    }
    free(x);
    free(y);
    if (fc_plot_end(&pl, fc_path(p, sizeof p, dir, "coupling.png"), err, errsz)) return -1;
  }
  int drawn = c->end_ok[0] && c->end_ok[1];
  for (int e = 0; e < 2 && drawn; e++) {
    fc_render_opts ro = {e ? "end of extension (ED pulled)" : "end of flexion (FDP pulled)", NULL, 0};
    if (fc_render_png(m, &c->end_net[e], c->end_v[e], &ro, pv,
                      fc_path(p, sizeof p, dir, e ? "posture_extended.png" : "posture_flexed.png"), err, errsz))
      return -1;
  }
  int nok = 0;
  for (int i = 0; i < c->nf; i++) nok += c->ok[i];
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "report.md"))) goto bad;
  fprintf(o.f, "# PIP:DIP coupling envelope: %s\n\n", name);
  fc_prov_write(o.f, pv, "    ");
  if (c->nf == 1)
    fprintf(o.f,
            "\nThe nominal finger of model `%s` alone (no perturbed fingers: `--fingers 1`); %s the protocol (FDP "
            "pulled %g mm, then released while ED is pulled %g mm, %d steps each).\n\n",
            m->name, nok ? "it completed" : "it did not complete", c->pull_fdp, c->pull_ed, c->steps);
  else {
    char how[400];
    fc_coupling_perturb_text(&c->pert, how, sizeof how);
    fprintf(o.f,
            "\n%d virtual fingers of model `%s` (finger 0 nominal; the others with %s, seeded); %d completed the "
            "protocol (FDP pulled %g mm, then released while ED is pulled %g mm, %d steps each).\n\n",
            c->nf, m->name, how, nok, c->pull_fdp, c->pull_ed, c->steps);
  }
  if (c->nflip_fingers) {
    /* a perturbation larger than a moment arm turns it over: the element then turns its joint
       the other way (a terminal slip that flexes the DIP) */
    fprintf(o.f,
            "In %d of the %d perturbed fingers the draw turned at least one moment arm over (the element then turns "
            "its joint the other way): ",
            c->nflip_fingers, c->nf - 1);
    int listed = 0;
    for (int e = 0; e < m->ne; e++)
      for (int j = 0; j < FC_NJ; j++)
        if (c->flips[e * FC_NJ + j])
          fprintf(o.f, "%s%s at the %s in %d", listed++ ? ", " : "", m->el[e].name, fc_joint_name[j],
                  c->flips[e * FC_NJ + j]);
    /* the smallest signed arm of the model: a half-width below it keeps every sign */
    double amin = INFINITY;
    int ea = -1, ja = -1;
    for (int e = 0; e < m->ne; e++)
      for (int j = 0; j < FC_NJ; j++) {
        const double *a;
        for (int k = fc_coupling_signed_arms(&m->el[e].cross[j], &a) - 1; k >= 0; k--)
          if (a[k] != 0 && fabs(a[k]) < amin) {
            amin = fabs(a[k]);
            ea = e;
            ja = j;
          }
      }
    fprintf(o.f, ". Their curves are in the envelope");
    if (ea >= 0)
      fprintf(o.f, "; an `--arm-pm` below %g mm (the smallest arm, %s at the %s) keeps every sign", amin,
              m->el[ea].name, fc_joint_name[ja]);
    fprintf(o.f, ".\n\n");
  }
  if (c->nclip_fingers)
    fprintf(o.f, "In %d of the perturbed fingers a joint stiffness drawn below 1 N mm/rad was held at 1 N mm/rad.\n\n",
            c->nclip_fingers);
  if (c->nf == 1) fprintf(o.f, "DIP:PIP slope of the flexion branch (least squares): %.3f.\n\n", c->slope_nominal);
  else
    fprintf(o.f,
            "DIP:PIP slope of the flexion branch (least squares): nominal %.3f; population 5%% %.3f, median %.3f, 95%% "
            "%.3f.\n\n",
            c->slope_nominal, c->slope_p5, c->slope_med, c->slope_p95);
  if (c->set_n > 0) {
    const int ns = c->set_n - c->set_ndraw;
    fprintf(o.f,
            "The nominal finger's DIP:PIP slope on other parameter sets (by default `human` and `human-fit`%s%s%s; the "
            "same protocol): `%s` %.3f",
            c->set_ndraw ? "; and the posterior draws of `" : "", c->set_ndraw ? c->set_posterior : "",
            c->set_ndraw ? "`" : "", m->name, c->slope_nominal);
    for (int s = 0; s < ns; s++) fprintf(o.f, ", `%s` %.3f", c->set_name[s], c->set_slope[s]);
    if (c->set_ndraw) {
      double w[FC_SETS_MAX];
      int nw = 0;
      for (int s = ns; s < c->set_n; s++)
        if (isfinite(c->set_slope[s])) w[nw++] = c->set_slope[s];
      fprintf(o.f, "; %d draws p05 %.3f, p50 %.3f, p95 %.3f", nw, fc_sets_quantile(w, nw, 0.05),
              fc_sets_quantile(w, nw, 0.5), fc_sets_quantile(w, nw, 0.95));
    }
    fprintf(o.f, " (every value: `uncertainty.csv`). The population above perturbs `%s` alone.\n\n", m->name);
    fc_out u;
    char up[1200];
    if (fc_out_open(&u, fc_path(up, sizeof up, dir, "uncertainty.csv"))) goto bad;
    fc_prov_write(u.f, pv, "# ");
    fprintf(u.f, "# the nominal finger's DIP:PIP slope (flexion branch) per parameter set and posterior draw (nan: the "
                 "protocol did not complete)\noutput,model,value\n");
    fprintf(u.f, "slope_nominal,%s,%.6g\n", m->name, c->slope_nominal);
    for (int s = 0; s < c->set_n; s++) fprintf(u.f, "slope_nominal,%s,%.6g\n", c->set_name[s], c->set_slope[s]);
    if (fc_out_commit(&u)) goto bad;
  }
  fprintf(o.f, "![coupling](coupling.png)\n\nTables: curves.csv (every finger), envelope.csv (per %.0f-deg PIP bin).\n",
          c->bin_deg);
  if (drawn)
    fprintf(o.f, "\nThe nominal finger at the end of each branch:\n\n![end of flexion](posture_flexed.png)\n\n![end of "
                 "extension](posture_extended.png)\n");
  if (fc_out_commit(&o)) goto bad;
  return 0;
bad:
  fc_out_abort(&o);
  snprintf(err, errsz, "%s: cannot write", p);
  return -1;
}

void fc_coupling_headline(FILE *f, const fc_model *m, const fc_coupling *c) {
  int nok = 0;
  for (int i = 0; i < c->nf; i++) nok += c->ok[i] == 1;
  fprintf(f, "PIP:DIP coupling (FDP %.3g mm, then ED %.3g mm), %d perturbed fingers of %s (%d completed):\n",
          c->pull_fdp, c->pull_ed, c->nf, m->name, nok);
  fprintf(f, "  DIP:PIP slope of the flexion: nominal %.3f; fingers p5 %.3f, median %.3f, p95 %.3f\n", c->slope_nominal,
          c->slope_p5, c->slope_med, c->slope_p95);
  if (c->set_n) {
    fprintf(f, "  nominal slope on other parameter sets:");
    const int ns = c->set_n - c->set_ndraw;
    for (int s = 0; s < ns; s++) fprintf(f, "%s %s %.3f", s ? ";" : "", c->set_name[s], c->set_slope[s]);
    if (c->set_ndraw) fprintf(f, "; %d posterior draws (uncertainty.csv)", c->set_ndraw);
    fputc('\n', f);
  }
  if (c->nflip_fingers || c->nclip_fingers)
    fprintf(f, "  %d fingers had a moment arm turn sign, %d a joint stiffness floored (report.md)\n", c->nflip_fingers,
            c->nclip_fingers);
}
