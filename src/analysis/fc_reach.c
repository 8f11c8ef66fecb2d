/* fc_reach.c: reachable sets (Sobol samples of the tension or excursion box, a steady state at
 * each, convex hulls and occupancy estimates) and PIP:DIP coupling envelopes (a seeded population
 * of perturbed fingers, each traced through the flexion-extension protocol of docs/model.md 8). */
#include "fc_reach.h"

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
#include "fc_sets.h"
#include "fc_render.h"
#include "fc_plot.h"

static const double D = 180 / M_PI;

/* Sobol points with a seeded random shift (Cranley-Patterson): reproducible, seed-dependent */
void fc_sobol_points(int n, int dim, long seed, double *u) {
  gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)dim);
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, (unsigned long)seed);
  double shift[64]; /* GSL's Sobol sequence has at most 40 dimensions */
  for (int k = 0; k < dim; k++) shift[k] = seed ? gsl_rng_uniform(r) : 0;
  for (int i = 0; i < n; i++) {
    gsl_qrng_get(q, u + (size_t)dim * i);
    for (int k = 0; k < dim; k++) { double v = u[(size_t)dim * i + k] + shift[k]; u[(size_t)dim * i + k] = v - floor(v); }
  }
  gsl_rng_free(r);
  gsl_qrng_free(q);
}

/* distinct occupied cells of a grid (cell size h) times the cell measure */
static int cmp_u64(const void *a, const void *b) { uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b; return (x > y) - (x < y); }
/* the cells of side h that the points occupy, times the cell's size. Postures at a range-of-motion
   limit (most often a multiple of the cell side) sit on a cell boundary, where rounding by an ulp
   would pick the cell below or above: a point within 1e-7 cells of a boundary counts in the cell
   above it, whatever the last bit */
static double occupancy(const double *pts, int n, int stride, const int *cols, int dim, double h) {
  uint64_t *key = malloc(sizeof(uint64_t) * (size_t)(n ? n : 1));
  for (int i = 0; i < n; i++) {
    uint64_t k = 0;
    for (int d = 0; d < dim; d++) k = k * 100003u + (uint64_t)(int64_t)(floor(pts[(size_t)stride * i + cols[d]] / h + 1e-7) + 50000);
    key[i] = k;
  }
  qsort(key, (size_t)n, sizeof *key, cmp_u64);
  int u = n ? 1 : 0;
  for (int i = 1; i < n; i++) if (key[i] != key[i - 1]) u++;
  free(key);
  return u * pow(h, dim);
}

static double hull2_of(const double *pts, int n, int stride, int a, int b, double scale, double *poly, int *np) {
  double *xy = malloc(sizeof(double) * 2 * (size_t)(n ? n : 1)), *pl = malloc(sizeof(double) * 2 * (size_t)(n + 1));
  for (int i = 0; i < n; i++) { xy[2 * i] = pts[(size_t)stride * i + a] * scale; xy[2 * i + 1] = pts[(size_t)stride * i + b] * scale; }
  double area = 0;
  int k = n > 2 ? fc_hull2(xy, n, pl, &area) : 0;
  if (poly) { int kk = k < 512 ? k : 512; memcpy(poly, pl, sizeof(double) * 2 * (size_t)kk); *np = kk; }
  free(xy); free(pl);
  return area;
}

int fc_reach_run(const fc_model *m, int n, int excursion, const double lo[FC_NT], const double hi[FC_NT], long seed,
                 int threads, fc_reach *r, char *err, size_t errsz) {
  return fc_reach_run_figures(m, n, excursion, lo, hi, seed, threads, FC_REACH_ALL, NULL, r, err, errsz);
}

int fc_reach_run_figures(const fc_model *m, int n, int excursion, const double lo[FC_NT], const double hi[FC_NT], long seed,
                         int threads, int figures, const double *warm, fc_reach *r, char *err, size_t errsz) {
  (void)threads; /* used by the OpenMP pragmas only */
  memset(r, 0, sizeof *r);
  r->n = n; r->excursion = excursion;
  memcpy(r->lo, lo, sizeof r->lo); memcpy(r->hi, hi, sizeof r->hi);
  r->in = malloc(sizeof(double) * FC_NT * (size_t)n);
  r->q = malloc(sizeof(double) * FC_NJ * (size_t)n);
  r->tip = malloc(sizeof(double) * 3 * (size_t)n);
  r->status = malloc(sizeof(int) * (size_t)n);
  if (figures == FC_REACH_STATES) r->v = malloc(sizeof(double) * FC_MAXV * (size_t)n);
  if (!r->in || !r->q || !r->tip || !r->status || (figures == FC_REACH_STATES && !r->v)) { snprintf(err, errsz, "out of memory for %d samples", n); return -1; }
  fc_sobol_points(n, FC_NT, seed, r->in);
  for (int i = 0; i < n; i++)
    for (int t = 0; t < m->nt; t++) r->in[FC_NT * i + t] = lo[t] + r->in[FC_NT * i + t] * (hi[t] - lo[t]);
  long done = 0;
#pragma omp parallel num_threads(threads > 0 ? threads : 1)
  {
    fc_load ld, ld0;
    fc_state st;
    fc_load_init(m, &ld0); /* the rest state's load, prepared once: a sample sets its inputs only */
#pragma omp for schedule(dynamic, 64)
    for (int i = 0; i < n; i++) {
      ld = ld0;
      for (int t = 0; t < m->nt; t++) {
        ld.in[t].kind = excursion ? FC_IN_PULL : FC_IN_WEIGHT;
        ld.in[t].value = r->in[FC_NT * i + t];
      }
      /* a start given (a neighbouring finger's state) where the energy is convex, so that the
         equilibrium is the one minimum whatever the start; from rest if that does not converge */
      r->status[i] = FC_NOT_CONVERGED;
      if (warm && m->convex && !excursion) {
        memcpy(st.v, warm + (size_t)FC_MAXV * i, sizeof st.v);
        r->status[i] = fc_solve_warm(m, &ld, &st);
      }
      if (r->status[i] != FC_CONVERGED) r->status[i] = fc_solve(m, &ld, 0, &st);
      if (r->v) memcpy(r->v + (size_t)FC_MAXV * i, st.v, sizeof st.v);
      memcpy(r->q + FC_NJ * i, st.v, sizeof(double) * FC_NJ);
      memcpy(r->tip + 3 * i, st.net.kin.tip, sizeof(double) * 3);
      long d;
#pragma omp atomic capture
      d = ++done;
      if ((d & 1023) == 0) {
#pragma omp critical
        fc_progress("reach", d, n);
      }
    }
  }
  fc_progress("reach", n, n);
  /* figures from the converged samples only (a failed one is counted and reported) */
  int nok = 0;
  double *q = malloc(sizeof(double) * FC_NJ * (size_t)n), *tp = malloc(sizeof(double) * 3 * (size_t)n);
  for (int i = 0; i < n; i++) {
    if (r->status[i] != FC_CONVERGED) { r->nfail++; continue; }
    memcpy(q + FC_NJ * nok, r->q + FC_NJ * i, sizeof(double) * FC_NJ);
    memcpy(tp + 3 * nok, r->tip + 3 * i, sizeof(double) * 3);
    nok++;
  }
  if (figures != FC_REACH_ALL) { /* the (PIP, DIP) area alone */
    r->area_pd_deg2 = hull2_of(q, nok, FC_NJ, FC_PIP, FC_DIP, D, NULL, NULL);
    free(q); free(tp);
    return 0;
  }
  double *mpd = calloc((size_t)(nok ? nok : 1) * 3, sizeof(double));
  for (int i = 0; i < nok; i++) for (int k = 0; k < 3; k++) mpd[3 * i + k] = q[FC_NJ * i + 1 + k] * D;
  fc_hull h;
  if (nok && fc_hull3(mpd, nok, &h, err, errsz) == 0) { r->vol_mpd_deg3 = h.volume; fc_hull_free(&h); }
  if (nok && fc_hull3(tp, nok, &h, err, errsz) == 0) { r->vol_tip_mm3 = h.volume; fc_hull_free(&h); }
  const int c3[3] = {0, 1, 2}, cxy[2] = {0, 1};
  r->occ_mpd_deg3 = occupancy(mpd, nok, 3, c3, 3, 5.0);
  r->occ_tip_mm3 = occupancy(tp, nok, 3, c3, 3, 2.0);
  r->area_pd_deg2 = hull2_of(q, nok, FC_NJ, FC_PIP, FC_DIP, D, NULL, NULL);
  r->area_mp_deg2 = hull2_of(q, nok, FC_NJ, FC_MCP, FC_PIP, D, NULL, NULL);
  r->area_am_deg2 = hull2_of(q, nok, FC_NJ, FC_AB, FC_MCP, D, NULL, NULL);
  r->area_sag_mm2 = hull2_of(tp, nok, 3, 0, 1, 1, NULL, NULL);
  for (int i = 0; i < nok; i++) for (int k = 0; k < FC_NJ; k++) q[FC_NJ * i + k] *= D;
  r->occ_pd_deg2 = occupancy(q, nok, FC_NJ, (const int[]){FC_PIP, FC_DIP}, 2, 2.0);
  r->occ_mp_deg2 = occupancy(q, nok, FC_NJ, (const int[]){FC_MCP, FC_PIP}, 2, 2.0);
  r->occ_am_deg2 = occupancy(q, nok, FC_NJ, (const int[]){FC_AB, FC_MCP}, 2, 2.0);
  r->occ_sag_mm2 = occupancy(tp, nok, 3, cxy, 2, 1.0);
  free(mpd); free(q); free(tp);
  /* the most flexed and the most extended samples (sum of MCP, PIP, DIP), solved again for the
     networks the pictures draw */
  int ext[2] = {-1, -1};
  for (int i = 0; i < r->n; i++) {
    if (r->status[i] != FC_CONVERGED) continue;
    double s = r->q[FC_NJ * i + 1] + r->q[FC_NJ * i + 2] + r->q[FC_NJ * i + 3];
    if (ext[0] < 0 || s > r->q[FC_NJ * ext[0] + 1] + r->q[FC_NJ * ext[0] + 2] + r->q[FC_NJ * ext[0] + 3]) ext[0] = i;
    if (ext[1] < 0 || s < r->q[FC_NJ * ext[1] + 1] + r->q[FC_NJ * ext[1] + 2] + r->q[FC_NJ * ext[1] + 3]) ext[1] = i;
  }
  for (int e = 0; e < 2 && ext[0] >= 0; e++) {
    fc_load ld;
    fc_load_init(m, &ld);
    for (int t = 0; t < m->nt; t++) { ld.in[t].kind = r->excursion ? FC_IN_PULL : FC_IN_WEIGHT; ld.in[t].value = r->in[FC_NT * ext[e] + t]; }
    fc_state st;
    if (fc_solve(m, &ld, 0, &st) != FC_CONVERGED) continue;
    r->ext_ok[e] = 1;
    memcpy(r->ext_v[e], st.v, sizeof r->ext_v[e]);
    r->ext_net[e] = st.net;
  }
  return 0;
}

void fc_reach_free(fc_reach *r) {
  free(r->in); free(r->q); free(r->tip); free(r->status); free(r->v);
  memset(r, 0, sizeof *r);
}

static void scatter_panel(fc_plot *pl, const double *x, const double *y, int n, const char *xl, const char *yl, const char *title, int equal) {
  double x0, x1, y0, y1;
  fc_plot_limits(x, n, 1, &x0, &x1);
  fc_plot_limits(y, n, 1, &y0, &y1);
  fc_plot_panel(pl, x0, x1, y0, y1, equal, xl, yl, title);
  fc_plot_points(pl, n, x, y, FC_C_BLUE, 0.25);
  double *xy = malloc(sizeof(double) * 2 * (size_t)(n ? n : 1)), *poly = malloc(sizeof(double) * 2 * (size_t)(n + 2));
  for (int i = 0; i < n; i++) { xy[2 * i] = x[i]; xy[2 * i + 1] = y[i]; }
  double a;
  int np = n > 2 ? fc_hull2(xy, n, poly, &a) : 0;
  double *px = malloc(sizeof(double) * (size_t)(np + 1)), *py = malloc(sizeof(double) * (size_t)(np + 1));
  for (int i = 0; i <= np && np; i++) { px[i] = poly[2 * (i % np)]; py[i] = poly[2 * (i % np) + 1]; }
  if (np) fc_plot_line(pl, np + 1, px, py, FC_C_RED, 2, 0);
  const char *lt[2] = {"steady states", "convex hull"};
  const int lc[2] = {FC_C_BLUE, FC_C_RED}, lk[2] = {1, 0};
  fc_plot_legend(pl, 2, lt, lc, lk, fc_plot_best_corner(x, y, n, x0, x1, y0, y1, NULL));
  free(xy); free(poly); free(px); free(py);
}

int fc_reach_write(const fc_model *m, const fc_reach *r, const fc_prov *pv, const char *dir, const char *name, char *err, size_t errsz) {
  char p[1100];
  fc_out o;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "samples.csv"))) goto bad;
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# reachable set: Sobol samples of the %s box (shifted by the seed), free finger from rest\n", r->excursion ? "excursion (pull, mm)" : "tension (hanging weight, N)");
  for (int t = 0; t < m->nt; t++) fprintf(o.f, "%s_%s,", m->tname[t], r->excursion ? "mm" : "N");
  fprintf(o.f, "ab_deg,mcp_deg,pip_deg,dip_deg,tip_x_mm,tip_y_mm,tip_z_mm,converged\n");
  for (int i = 0; i < r->n; i++) {
    for (int t = 0; t < m->nt; t++) fprintf(o.f, "%.6f,", r->in[FC_NT * i + t]);
    for (int j = 0; j < FC_NJ; j++) fprintf(o.f, "%.6f,", r->q[FC_NJ * i + j] * D);
    fprintf(o.f, "%.5f,%.5f,%.5f,%d\n", r->tip[3 * i], r->tip[3 * i + 1], r->tip[3 * i + 2], r->status[i] == FC_CONVERGED);
  }
  if (fc_out_commit(&o)) goto bad;
  // plots: (PIP, DIP), (MCP, PIP), (ab, MCP), fingertip sagittal
  {
    int n = r->n;
    double *a = malloc(sizeof(double) * (size_t)n), *b = malloc(sizeof(double) * (size_t)n);
    fc_plot pl;
    fc_plot_begin(&pl, pv, 1400, 1200, 2, 2);
    static const int pairs[3][2] = {{FC_PIP, FC_DIP}, {FC_MCP, FC_PIP}, {FC_AB, FC_MCP}};
    static const char *lab[4] = {"ab-ad (deg, abduction +)", "MCP flexion (deg)", "PIP flexion (deg)", "DIP flexion (deg)"};
    for (int k = 0; k < 3; k++) {
      int c = 0;
      for (int i = 0; i < n; i++) if (r->status[i] == FC_CONVERGED) { a[c] = r->q[FC_NJ * i + pairs[k][0]] * D; b[c] = r->q[FC_NJ * i + pairs[k][1]] * D; c++; }
      char t[128];
      snprintf(t, sizeof t, "reachable %s-%s (%d steady states)", fc_joint_name[pairs[k][0]], fc_joint_name[pairs[k][1]], c);
      scatter_panel(&pl, a, b, c, lab[pairs[k][0]], lab[pairs[k][1]], t, 0);
    }
    int c = 0;
    for (int i = 0; i < n; i++) if (r->status[i] == FC_CONVERGED) { a[c] = r->tip[3 * i]; b[c] = r->tip[3 * i + 1]; c++; }
    scatter_panel(&pl, a, b, c, "fingertip x (mm, distal)", "fingertip y (mm, palmar)", "fingertip workspace, sagittal", 1);
    free(a); free(b);
    if (fc_plot_end(&pl, fc_path(p, sizeof p, dir, "reach.png"), err, errsz)) return -1;
  }
  for (int e = 0; e < 2 && r->ext_ok[0] && r->ext_ok[1]; e++) {
    fc_render_opts ro = {e ? "most extended sample" : "most flexed sample", NULL, 0};
    if (fc_render_png(m, &r->ext_net[e], r->ext_v[e], &ro, pv, fc_path(p, sizeof p, dir, e ? "posture_extended.png" : "posture_flexed.png"), err, errsz)) return -1;
  }
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "report.md"))) goto bad;
  fprintf(o.f, "# Reachable joint set: %s\n\n", name);
  fc_prov_write(o.f, pv, "    ");
  fprintf(o.f, "\n%d Sobol samples of the %s box, model `%s`, free finger starting at rest; %d did not converge and are left out of every figure.\n\n",
          r->n, r->excursion ? "excursion" : "tension", m->name, r->nfail);
  /* the six figures: the hull beside the occupancy estimate; where the estimate exceeds the hull
     of the same samples, the set is thinner than a cell and the cells' measure is no estimate of
     the set's (a set of one posture is one cell's volume) */
  const struct { const char *name, *unit, *cell; double hull, occ; } fig[6] = {
    {"(MCP, PIP, DIP) volume", "deg^3", "5 deg", r->vol_mpd_deg3, r->occ_mpd_deg3}, {"(PIP, DIP) area", "deg^2", "2 deg", r->area_pd_deg2, r->occ_pd_deg2},
    {"(MCP, PIP) area", "deg^2", "2 deg", r->area_mp_deg2, r->occ_mp_deg2},         {"(ab, MCP) area", "deg^2", "2 deg", r->area_am_deg2, r->occ_am_deg2},
    {"fingertip workspace volume", "mm^3", "2 mm", r->vol_tip_mm3, r->occ_tip_mm3}, {"fingertip sagittal area", "mm^2", "1 mm", r->area_sag_mm2, r->occ_sag_mm2}};
  fprintf(o.f, "| figure | convex hull | occupancy estimate (cell) |\n|---|---|---|\n");
  for (int k = 0; k < 6; k++) fprintf(o.f, "| %s | %.4g %s | %.4g %s (%s) |\n", fig[k].name, fig[k].hull, fig[k].unit, fig[k].occ, fig[k].unit, fig[k].cell);
  fprintf(o.f, "\nThe occupancy estimate counts grid cells holding a sample: it does not fill in non-convex gaps, it under-counts where samples are sparse, and it over-counts a set thinner than a cell (it measures the cells, not the set).");
  int thin = 0;
  for (int k = 0; k < 6; k++)
    if (fig[k].occ > fig[k].hull) fprintf(o.f, "%s%s", thin++ ? ", " : " Here the occupancy estimate exceeds the convex hull of the same samples, so the set is thinner than a cell, for: ", fig[k].name);
  if (thin) fprintf(o.f, "; there the hull is the figure to use.");
  fprintf(o.f, "\n\n![reach](reach.png)\n");
  if (r->ext_ok[0] && r->ext_ok[1]) fprintf(o.f, "\nThe most flexed and the most extended samples (largest and smallest MCP + PIP + DIP):\n\n![most flexed](posture_flexed.png)\n\n![most extended](posture_extended.png)\n");
  if (fc_out_commit(&o)) goto bad;
  return 0;
bad:
  fc_out_abort(&o);
  snprintf(err, errsz, "%s: cannot write", p);
  return -1;
}

/* ------------------------------------------------------------------ coupling */

/* one finger's protocol: FDP pulled from 0 to pull_fdp (others soft), then FDP released while ED
   is pulled to pull_ed, as successive steady states; (PIP, DIP) at every step */
/* the protocol's three drives: rest (all soft), FDP pulled, ED pulled with FDP released */
static void protocol_drives(const fc_model *m, double pull_fdp, double pull_ed, fc_drive *da, fc_drive *db, fc_drive *dc) {
  fc_input a[FC_NT], b[FC_NT], c[FC_NT];
  for (int t = 0; t < m->nt; t++) a[t] = b[t] = c[t] = (fc_input){FC_IN_SOFT, 0};
  /* by name: FDP, and the extensor (ED, or EDC and EIP together where the set has them apart) */
  int fdp = fc_tendon_index(m, "FDP"), ed = fc_tendon_index(m, "ED"), edc = fc_tendon_index(m, "EDC"), eip = fc_tendon_index(m, "EIP");
  if (fdp >= 0) b[fdp] = (fc_input){FC_IN_PULL, pull_fdp};
  if (ed >= 0) c[ed] = (fc_input){FC_IN_PULL, pull_ed};
  if (edc >= 0) c[edc] = (fc_input){FC_IN_PULL, pull_ed};
  if (eip >= 0) c[eip] = (fc_input){FC_IN_PULL, pull_ed};
  fc_drive_at(m, a, 1, da);
  fc_drive_at(m, b, 1, db);
  fc_drive_at(m, c, 1, dc);
}

/* the protocol's two branches in steps, each step a continuation from the last; vend[2] (when
   not NULL) gets the state at each branch's end */
static int trace(const fc_model *m, double pull_fdp, double pull_ed, int steps, double *pip, double *dip, double (*vend)[FC_MAXV]) {
  fc_load ld;
  fc_load_init(m, &ld);
  fc_drive da, db, dc;
  protocol_drives(m, pull_fdp, pull_ed, &da, &db, &dc);
  double v[FC_MAXV] = {0};
  memcpy(v, ld.q_ref, sizeof ld.q_ref);
  for (int br = 0; br < 2; br++) {
    fc_drive prev = br ? db : da;
    for (int s = 0; s <= steps; s++) {
      fc_drive d;
      fc_drive_lerp(br ? &db : &da, br ? &dc : &db, (double)s / steps, &d);
      fc_info inf = {0};
      if (s > 0 && fc_solve_path(m, &ld, &prev, &d, NULL, v, &inf) != FC_CONVERGED) return -1;
      prev = d;
      pip[br * (steps + 1) + s] = v[FC_PIP];
      dip[br * (steps + 1) + s] = v[FC_DIP];
    }
    if (vend) memcpy(vend[br], v, sizeof vend[br]);
  }
  return 0;
}

/* a crossing's signed moment arms: const r, linear b (the arm at zero angle), a table's points;
   none for the pulley and Brook forms, whose first parameter is a distance. Their count, *a the first. */
static int signed_arms(const fc_cross *c, const double **a) {
  if (c->form == FC_FORM_TABLE) { *a = c->tab_r; return c->ntab; }
  if (c->form == FC_FORM_CONST || c->form == FC_FORM_LINEAR) { *a = c->p; return 1; }
  return 0;
}

/* every moment arm (the first parameter of each crossing: r, b, d) by U(-pm, pm), and every joint
   stiffness by U(-spm, spm), floored at 1 N mm/rad. Counted into flips (ne x FC_NJ): the
   crossings whose signed arm (r; b, the arm at zero angle; a table's points) the draw turned
   over. Returns 1 where it turned one over, plus 2 where the floor held a stiffness. */
void fc_perturb_default(fc_perturb *p) {
  p->arm_pm = 0;
  p->stiff_pm = 0;
  p->arm_sd = 0.2;    /* about +-20 % (1 SD) on every moment arm */
  p->stiff_sd = 0.14; /* about the dissertation's +-40 N mm/rad on the PIP's 290 */
}

void fc_perturb_text(const fc_perturb *p, char *buf, size_t n) {
  char a[160], s[160];
  if (p->arm_pm > 0)
    snprintf(a, sizeof a,
             "every moment arm perturbed by U(-%g, %g) mm (absolute: an arm smaller than that can turn over)",
             p->arm_pm, p->arm_pm);
  else
    snprintf(a, sizeof a, "every moment arm scaled by exp(%g z) (log-normal, z standard normal: no arm changes sign)",
             p->arm_sd);
  if (p->stiff_pm > 0)
    snprintf(s, sizeof s, "every joint stiffness perturbed by U(-%g, %g) N mm/rad", p->stiff_pm, p->stiff_pm);
  else snprintf(s, sizeof s, "every joint stiffness scaled by exp(%g z)", p->stiff_sd);
  snprintf(buf, n, "%s and %s", a, s);
}

int fc_perturb_apply(fc_model *f, void *rng_, const fc_perturb *pt, int *flips) {
  gsl_rng *rng = rng_;
  int what = 0;
  const double pm = pt->arm_pm, spm = pt->stiff_pm;
  for (int e = 0; e < f->ne; e++)
    for (int j = 0; j < FC_NJ; j++) {
      fc_cross *c = &f->el[e].cross[j];
      if (c->form == FC_FORM_NONE) continue;
      if (!(pm > 0)) { /* relative: the whole curve scaled, every sign kept */
        if (pt->arm_sd > 0) fc_cross_scale(c, exp(pt->arm_sd * gsl_ran_gaussian(rng, 1)));
        continue;
      }
      double d = pm * (2 * gsl_rng_uniform(rng) - 1);
      /* an arm and its perturbed value of opposite signs: the element now turns the joint the other way */
      const double *a;
      int fl = 0;
      for (int k = signed_arms(c, &a) - 1; k >= 0; k--) fl |= (a[k] > 0 && a[k] + d < 0) || (a[k] < 0 && a[k] + d > 0);
      if (c->form == FC_FORM_TABLE) for (int k = 0; k < c->ntab; k++) c->tab_r[k] += d;
      else c->p[0] += d;
      if (fl) { flips[e * FC_NJ + j]++; what |= 1; }
    }
  for (int j = 0; j < FC_NJ; j++) {
    if (!(spm > 0)) {
      if (pt->stiff_sd > 0) f->kj[j] *= exp(pt->stiff_sd * gsl_ran_gaussian(rng, 1));
      continue;
    }
    f->kj[j] += spm * (2 * gsl_rng_uniform(rng) - 1);
    if (f->kj[j] < 1) { f->kj[j] = 1; what |= 2; }
  }
  return what;
}

int fc_coupling_run(const fc_model *m, int nf, const fc_perturb *pert, double pull_fdp, double pull_ed, int steps,
                    long seed, int threads, int reach_samples, fc_coupling *c, char *err, size_t errsz) {
  memset(c, 0, sizeof *c);
  if (fc_tendon_index(m, "FDP") < 0 || (fc_tendon_index(m, "ED") < 0 && fc_tendon_index(m, "EDC") < 0)) {
    snprintf(err, errsz, "the coupling protocol pulls FDP, then the extensor (ED, or EDC and EIP): model %s lacks them", m->name);
    return -2;
  }
  c->nf = nf; c->steps = steps; c->bin_deg = 2;
  c->pull_fdp = pull_fdp; c->pull_ed = pull_ed;
  const int per = 2 * (steps + 1);
  c->pip = malloc(sizeof(double) * (size_t)(nf * per));
  c->dip = malloc(sizeof(double) * (size_t)(nf * per));
  c->ok = calloc((size_t)nf, sizeof(int));
  fc_model *pop = malloc(sizeof(fc_model) * (size_t)nf);
  if (!c->pip || !c->dip || !c->ok || !pop) { free(pop); snprintf(err, errsz, "out of memory"); return -1; }
  // the population is drawn in order from one seeded generator: finger 0 is the nominal finger
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, (unsigned long)seed);
  c->pert = *pert;
  for (int i = 0; i < nf; i++) {
    fc_model_copy(&pop[i], m);
    if (i > 0) {
      const int what = fc_perturb_apply(&pop[i], rng, pert, c->flips);
      c->nflip_fingers += what & 1;
      c->nclip_fingers += what >> 1 & 1;
      char e2[256];
      if (fc_model_finish(&pop[i], e2, sizeof e2)) c->ok[i] = -1;
    }
  }
  gsl_rng_free(rng);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : 1)
  for (int i = 0; i < nf; i++) {
    if (c->ok[i] < 0) { c->ok[i] = 0; continue; }
    c->ok[i] = trace(&pop[i], pull_fdp, pull_ed, steps, c->pip + (size_t)i * per, c->dip + (size_t)i * per, i ? NULL : c->end_v) == 0;
  }
  for (int i = 0; i < nf; i++) fc_model_free(&pop[i]);
  free(pop);
  if (!c->ok[0]) { snprintf(err, errsz, "the nominal finger's flexion-extension protocol did not converge"); return -1; }
  // envelope per PIP bin: every crossing of a bin centre by a finger's curve, linearly interpolated
  double pmax = 0;
  for (int i = 0; i < nf * per; i++) if (c->ok[i / per] && c->pip[i] * D > pmax) pmax = c->pip[i] * D;
  c->nbins = (int)(pmax / c->bin_deg) + 1;
  c->env = calloc((size_t)(2 * c->nbins * 6), sizeof(double));
  double *vals = malloc(sizeof(double) * (size_t)(nf * 4 + 4));
  for (int br = 0; br < 2; br++)
    for (int b = 0; b < c->nbins; b++) {
      double x = (b + 0.5) * c->bin_deg;
      int nv = 0;
      for (int i = 0; i < nf; i++) {
        if (!c->ok[i]) continue;
        const double *pp = c->pip + (size_t)i * per + br * (steps + 1), *dd = c->dip + (size_t)i * per + br * (steps + 1);
        for (int s = 0; s < steps; s++) {
          double x0 = pp[s] * D, x1 = pp[s + 1] * D;
          if ((x0 - x) * (x1 - x) <= 0 && x0 != x1) { double w = (x - x0) / (x1 - x0); if (nv < nf * 4) vals[nv++] = (dd[s] + w * (dd[s + 1] - dd[s])) * D; break; }
        }
      }
      double *e = c->env + (size_t)(br * c->nbins + b) * 6;
      e[0] = nv;
      if (!nv) { for (int k = 1; k < 6; k++) e[k] = NAN; continue; }
      gsl_sort(vals, 1, (size_t)nv);
      e[1] = vals[0]; e[2] = gsl_stats_quantile_from_sorted_data(vals, 1, (size_t)nv, 0.05);
      e[3] = gsl_stats_quantile_from_sorted_data(vals, 1, (size_t)nv, 0.5);
      e[4] = gsl_stats_quantile_from_sorted_data(vals, 1, (size_t)nv, 0.95); e[5] = vals[nv - 1];
    }
  // DIP:PIP slope of the flexion branch (least squares), nominal and across the population
  double *sl = malloc(sizeof(double) * (size_t)nf);
  int ns = 0;
  for (int i = 0; i < nf; i++) {
    if (!c->ok[i]) continue;
    const double *pp = c->pip + (size_t)i * per, *dd = c->dip + (size_t)i * per;
    double cov = 0, var = 0, mp = gsl_stats_mean(pp, 1, (size_t)(steps + 1)), md = gsl_stats_mean(dd, 1, (size_t)(steps + 1));
    for (int s = 0; s <= steps; s++) { cov += (pp[s] - mp) * (dd[s] - md); var += (pp[s] - mp) * (pp[s] - mp); }
    double slope = var > 0 ? cov / var : NAN;
    if (i == 0) c->slope_nominal = slope;
    if (isfinite(slope)) sl[ns++] = slope;
  }
  gsl_sort(sl, 1, (size_t)ns);
  c->slope_p5 = gsl_stats_quantile_from_sorted_data(sl, 1, (size_t)ns, 0.05);
  c->slope_med = gsl_stats_quantile_from_sorted_data(sl, 1, (size_t)ns, 0.5);
  c->slope_p95 = gsl_stats_quantile_from_sorted_data(sl, 1, (size_t)ns, 0.95);
  free(sl); free(vals);
  /* the nominal finger at the end of each branch: its trace's last states */
  {
    fc_load ld;
    fc_load_init(m, &ld);
    fc_drive da, db, dc;
    protocol_drives(m, c->pull_fdp, c->pull_ed, &da, &db, &dc);
    fc_net_energy(m, &ld, &db, c->end_v[0], NULL, NULL, &c->end_net[0]);
    fc_net_energy(m, &ld, &dc, c->end_v[1], NULL, NULL, &c->end_net[1]);
    c->end_ok[0] = c->end_ok[1] = 1; /* the nominal finger's trace converged (checked above) */
  }
  // the nominal finger's reachable (PIP, DIP) region from tension sampling
  if (reach_samples > 0) {
    fc_reach r;
    double lo[FC_NT], hi[FC_NT];
    for (int t = 0; t < m->nt; t++) { lo[t] = m->fmin; hi[t] = m->fmax[t]; }
    if (fc_reach_run(m, reach_samples, 0, lo, hi, seed, threads, &r, err, errsz) == 0) {
      double *q = malloc(sizeof(double) * FC_NJ * (size_t)r.n);
      int k = 0;
      for (int i = 0; i < r.n; i++) if (r.status[i] == FC_CONVERGED) memcpy(q + FC_NJ * k++, r.q + FC_NJ * i, sizeof(double) * FC_NJ);
      hull2_of(q, k, FC_NJ, FC_PIP, FC_DIP, D, c->reach_poly, &c->reach_np);
      free(q);
    }
    fc_reach_free(&r);
  }
  return 0;
}

void fc_coupling_free(fc_coupling *c) {
  free(c->pip); free(c->dip); free(c->ok); free(c->env);
  memset(c, 0, sizeof *c);
}

int fc_coupling_write(const fc_model *m, const fc_coupling *c, const fc_prov *pv, const char *dir, const char *name, char *err, size_t errsz) {
  char p[1100];
  fc_out o;
  const int per = 2 * (c->steps + 1);
  static const char *bn[2] = {"flexion", "extension"};
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "curves.csv"))) goto bad;
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# PIP:DIP curves; finger 0 is the nominal finger; flexion: FDP pulled, others soft; extension: FDP released, ED pulled\nfinger,branch,step,pip_deg,dip_deg\n");
  for (int i = 0; i < c->nf; i++) {
    if (!c->ok[i]) continue;
    for (int br = 0; br < 2; br++)
      for (int s = 0; s <= c->steps; s++)
        fprintf(o.f, "%d,%s,%d,%.5f,%.5f\n", i, bn[br], s, c->pip[(size_t)i * per + br * (c->steps + 1) + s] * D, c->dip[(size_t)i * per + br * (c->steps + 1) + s] * D);
  }
  if (fc_out_commit(&o)) goto bad;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "envelope.csv"))) goto bad;
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# DIP across the population per %.0f-deg PIP bin (curves linearly interpolated at the bin centre)\nbranch,pip_deg,fingers,dip_min_deg,dip_p5_deg,dip_median_deg,dip_p95_deg,dip_max_deg\n", c->bin_deg);
  for (int br = 0; br < 2; br++)
    for (int b = 0; b < c->nbins; b++) {
      const double *e = c->env + (size_t)(br * c->nbins + b) * 6;
      if (e[0] == 0) continue;
      fprintf(o.f, "%s,%.1f,%.0f,%.4f,%.4f,%.4f,%.4f,%.4f\n", bn[br], (b + 0.5) * c->bin_deg, e[0], e[1], e[2], e[3], e[4], e[5]);
    }
  if (fc_out_commit(&o)) goto bad;
  // band plot: 5-95% band, min/max dashed, nominal curve, reachable region
  {
    fc_plot pl;
    fc_plot_begin(&pl, pv, 1400, 650, 2, 1);
    double *x = malloc(sizeof(double) * (size_t)(2 * c->nbins + 2)), *y = malloc(sizeof(double) * (size_t)(2 * c->nbins + 2));
    /* one legend, in the panel and corner the curves leave most free */
    int leg_panel = 0, leg_corner = 0, leg_count = 1 << 30;
    for (int br = 0; br < 2; br++) {
      int k3 = 0, cnt;
      double *cx = malloc(sizeof(double) * (size_t)(c->steps + 1 + 2 * c->nbins)), *cy = malloc(sizeof(double) * (size_t)(c->steps + 1 + 2 * c->nbins));
      for (int s = 0; s <= c->steps; s++) { cx[k3] = c->pip[br * (c->steps + 1) + s] * D; cy[k3] = c->dip[br * (c->steps + 1) + s] * D; k3++; }
      for (int b = 0; b < c->nbins; b++) {
        const double *e = c->env + (size_t)(br * c->nbins + b) * 6;
        if (e[0] > 0) { cx[k3] = (b + 0.5) * c->bin_deg; cy[k3] = e[1]; k3++; cx[k3] = (b + 0.5) * c->bin_deg; cy[k3] = e[5]; k3++; }
      }
      int corner = fc_plot_best_corner(cx, cy, k3, 0, 110, -10, 90, &cnt);
      if (cnt < leg_count) { leg_count = cnt; leg_panel = br; leg_corner = corner; }
      free(cx); free(cy);
    }
    for (int br = 0; br < 2; br++) {
      char t[128];
      snprintf(t, sizeof t, "PIP:DIP, %s branch, %d fingers", bn[br], c->nf);
      double ymin = -10, ymax = 90;
      fc_plot_panel(&pl, 0, 110, ymin, ymax, 0, "PIP flexion (deg)", "DIP flexion (deg)", t);
      if (c->reach_np > 2) {
        for (int i = 0; i <= c->reach_np; i++) { x[i] = c->reach_poly[2 * (i % c->reach_np)]; y[i] = c->reach_poly[2 * (i % c->reach_np) + 1]; }
        fc_plot_fill(&pl, c->reach_np, x, y, 225, 235, 250);
        fc_plot_line(&pl, c->reach_np + 1, x, y, FC_C_CYAN, 1, 1);
      }
      int k = 0;
      for (int b = 0; b < c->nbins; b++) { const double *e = c->env + (size_t)(br * c->nbins + b) * 6; if (e[0] > 0) { x[k] = (b + 0.5) * c->bin_deg; y[k] = e[2]; k++; } }
      int k2 = k;
      for (int b = c->nbins - 1; b >= 0; b--) { const double *e = c->env + (size_t)(br * c->nbins + b) * 6; if (e[0] > 0) { x[k2] = (b + 0.5) * c->bin_deg; y[k2] = e[4]; k2++; } }
      if (k > 1) fc_plot_fill(&pl, k2, x, y, 250, 200, 160);
      for (int col = 1; col <= 5; col += 4) {
        int kk = 0;
        for (int b = 0; b < c->nbins; b++) { const double *e = c->env + (size_t)(br * c->nbins + b) * 6; if (e[0] > 0) { x[kk] = (b + 0.5) * c->bin_deg; y[kk] = e[col]; kk++; } }
        fc_plot_line(&pl, kk, x, y, FC_C_ORANGE, 1, 1);
      }
      double *px = malloc(sizeof(double) * (size_t)(c->steps + 1)), *py = malloc(sizeof(double) * (size_t)(c->steps + 1));
      for (int s = 0; s <= c->steps; s++) { px[s] = c->pip[br * (c->steps + 1) + s] * D; py[s] = c->dip[br * (c->steps + 1) + s] * D; }
      fc_plot_line(&pl, c->steps + 1, px, py, FC_C_BLACK, 2.5, 0);
      free(px); free(py);
      const char *lt[4] = {"nominal finger", "population 5-95%", "population min/max", "reachable (tension sampling)"};
      const int lc[4] = {FC_C_BLACK, FC_C_ORANGE, FC_C_ORANGE, FC_C_CYAN}, lk[4] = {0, 2, 0, 0};
      if (br == leg_panel) fc_plot_legend(&pl, 4, lt, lc, lk, leg_corner);
    }
    free(x); free(y);
    if (fc_plot_end(&pl, fc_path(p, sizeof p, dir, "coupling.png"), err, errsz)) return -1;
  }
  int drawn = c->end_ok[0] && c->end_ok[1];
  for (int e = 0; e < 2 && drawn; e++) {
    fc_render_opts ro = {e ? "end of extension (ED pulled)" : "end of flexion (FDP pulled)", NULL, 0};
    if (fc_render_png(m, &c->end_net[e], c->end_v[e], &ro, pv, fc_path(p, sizeof p, dir, e ? "posture_extended.png" : "posture_flexed.png"), err, errsz)) return -1;
  }
  int nok = 0;
  for (int i = 0; i < c->nf; i++) nok += c->ok[i];
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "report.md"))) goto bad;
  fprintf(o.f, "# PIP:DIP coupling envelope: %s\n\n", name);
  fc_prov_write(o.f, pv, "    ");
  if (c->nf == 1)
    fprintf(o.f, "\nThe nominal finger of model `%s` alone (no perturbed fingers: `--fingers 1`); %s the protocol (FDP pulled %g mm, then released while ED is pulled %g mm, %d steps each).\n\n",
            m->name, nok ? "it completed" : "it did not complete", c->pull_fdp, c->pull_ed, c->steps);
  else {
    char how[400];
    fc_perturb_text(&c->pert, how, sizeof how);
    fprintf(o.f,
            "\n%d virtual fingers of model `%s` (finger 0 nominal; the others with %s, seeded); %d completed the "
            "protocol (FDP pulled %g mm, then released while ED is pulled %g mm, %d steps each).\n\n",
            c->nf, m->name, how, nok, c->pull_fdp, c->pull_ed, c->steps);
  }
  if (c->nflip_fingers) {
    /* a perturbation larger than a moment arm turns it over: the element then turns its joint
       the other way (a terminal slip that flexes the DIP) */
    fprintf(o.f, "In %d of the %d perturbed fingers the draw turned at least one moment arm over (the element then turns its joint the other way): ", c->nflip_fingers, c->nf - 1);
    int listed = 0;
    for (int e = 0; e < m->ne; e++)
      for (int j = 0; j < FC_NJ; j++)
        if (c->flips[e * FC_NJ + j]) fprintf(o.f, "%s%s at the %s in %d", listed++ ? ", " : "", m->el[e].name, fc_joint_name[j], c->flips[e * FC_NJ + j]);
    /* the smallest signed arm of the model: a half-width below it keeps every sign */
    double amin = INFINITY;
    int ea = -1, ja = -1;
    for (int e = 0; e < m->ne; e++)
      for (int j = 0; j < FC_NJ; j++) {
        const double *a;
        for (int k = signed_arms(&m->el[e].cross[j], &a) - 1; k >= 0; k--)
          if (a[k] != 0 && fabs(a[k]) < amin) { amin = fabs(a[k]); ea = e; ja = j; }
      }
    fprintf(o.f, ". Their curves are in the envelope");
    if (ea >= 0) fprintf(o.f, "; an `--arm-pm` below %g mm (the smallest arm, %s at the %s) keeps every sign", amin, m->el[ea].name, fc_joint_name[ja]);
    fprintf(o.f, ".\n\n");
  }
  if (c->nclip_fingers) fprintf(o.f, "In %d of the perturbed fingers a joint stiffness drawn below 1 N mm/rad was held at 1 N mm/rad.\n\n", c->nclip_fingers);
  if (c->nf == 1) fprintf(o.f, "DIP:PIP slope of the flexion branch (least squares): %.3f.\n\n", c->slope_nominal);
  else fprintf(o.f, "DIP:PIP slope of the flexion branch (least squares): nominal %.3f; population 5%% %.3f, median %.3f, 95%% %.3f.\n\n", c->slope_nominal, c->slope_p5, c->slope_med, c->slope_p95);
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
      fprintf(o.f, "; %d draws p05 %.3f, p50 %.3f, p95 %.3f", nw, fc_quantile(w, nw, 0.05), fc_quantile(w, nw, 0.5),
              fc_quantile(w, nw, 0.95));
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
  fprintf(o.f, "![coupling](coupling.png)\n\nTables: curves.csv (every finger), envelope.csv (per %.0f-deg PIP bin).\n", c->bin_deg);
  if (drawn) fprintf(o.f, "\nThe nominal finger at the end of each branch:\n\n![end of flexion](posture_flexed.png)\n\n![end of extension](posture_extended.png)\n");
  if (fc_out_commit(&o)) goto bad;
  return 0;
bad:
  fc_out_abort(&o);
  snprintf(err, errsz, "%s: cannot write", p);
  return -1;
}
