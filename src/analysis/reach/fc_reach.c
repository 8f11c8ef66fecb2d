/* fc_reach.c: reachable sets (Sobol samples of the tension or excursion box, a steady state at
 * each, convex hulls and occupancy estimates) and PIP:DIP coupling envelopes (a seeded population
 * of perturbed fingers, each traced through the flexion-extension protocol of docs/model.md 8). */
#include "fc_reach.h"

#include "fc_io.h"
#include "fc_rc.h"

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
#include "fc_sample.h"
#include "fc_sets.h"
#include "fc_render.h"
#include "fc_plot.h"

static const double D = 180 / M_PI;

/* distinct occupied cells of a grid (cell size h) times the cell measure */
static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return (x > y) - (x < y);
}
/* the cells of side h that the points occupy, times the cell's size. Postures at a range-of-motion
   limit (most often a multiple of the cell side) sit on a cell boundary, where rounding by an ulp
   would pick the cell below or above: a point within 1e-7 cells of a boundary counts in the cell
   above it, whatever the last bit */
static double occupancy(const double *pts, int n, int stride, const int *cols, int dim, double h) {
  uint64_t *key = malloc(sizeof(uint64_t) * (size_t)(n ? n : 1));
  for (int i = 0; i < n; i++) {
    uint64_t k = 0;
    for (int d = 0; d < dim; d++)
      k = k * 100003u + (uint64_t)(int64_t)(floor(pts[(size_t)stride * i + cols[d]] / h + 1e-7) + 50000);
    key[i] = k;
  }
  qsort(key, (size_t)n, sizeof *key, cmp_u64);
  int u = n ? 1 : 0;
  for (int i = 1; i < n; i++)
    if (key[i] != key[i - 1]) u++;
  free(key);
  return u * pow(h, dim);
}

double fc_reach_hull2(const double *pts, int n, int stride, int a, int b, double scale, double *poly, int *np) {
  double *xy = malloc(sizeof(double) * 2 * (size_t)(n ? n : 1)), *pl = malloc(sizeof(double) * 2 * (size_t)(n + 1));
  for (int i = 0; i < n; i++) {
    xy[2 * i] = pts[(size_t)stride * i + a] * scale;
    xy[2 * i + 1] = pts[(size_t)stride * i + b] * scale;
  }
  double area = 0;
  int k = n > 2 ? fc_hull2(xy, n, pl, &area) : 0;
  if (poly) {
    int kk = k < 512 ? k : 512;
    memcpy(poly, pl, sizeof(double) * 2 * (size_t)kk);
    *np = kk;
  }
  free(xy);
  free(pl);
  return area;
}

int fc_reach_run(const fc_model *m, int n, int excursion, const double lo[FC_NT], const double hi[FC_NT], long seed,
                 int threads, fc_reach *r, char *err, size_t errsz) {
  return fc_reach_run_figures(m, n, excursion, lo, hi, seed, threads, FC_REACH_ALL, NULL, r, err, errsz);
}

int fc_reach_run_figures(const fc_model *m, int n, int excursion, const double lo[FC_NT], const double hi[FC_NT],
                         long seed, int threads, int figures, const double *warm, fc_reach *r, char *err,
                         size_t errsz) {
  (void)threads; /* used by the OpenMP pragmas only */
  memset(r, 0, sizeof *r);
  r->n = n;
  r->excursion = excursion;
  memcpy(r->lo, lo, sizeof r->lo);
  memcpy(r->hi, hi, sizeof r->hi);
  r->in = malloc(sizeof(double) * FC_NT * (size_t)n);
  r->q = malloc(sizeof(double) * FC_NJ * (size_t)n);
  r->tip = malloc(sizeof(double) * 3 * (size_t)n);
  r->status = malloc(sizeof(int) * (size_t)n);
  if (figures == FC_REACH_STATES) r->v = malloc(sizeof(double) * FC_MAXV * (size_t)n);
  if (!r->in || !r->q || !r->tip || !r->status || (figures == FC_REACH_STATES && !r->v)) {
    snprintf(err, errsz, "out of memory for %d samples", n);
    return -1;
  }
  fc_sample_sobol_points(n, FC_NT, seed, r->in);
  for (int i = 0; i < n; i++)
    for (int t = 0; t < m->nt; t++) r->in[FC_NT * i + t] = lo[t] + r->in[FC_NT * i + t] * (hi[t] - lo[t]);
  long done = 0;
  /* the caller gone (fc_cancel_requested: asked on the calling thread, whose probe it is, every
     256 samples it takes): the rest skipped */
  int stop = fc_cancel_requested();
#pragma omp parallel num_threads(threads > 0 ? threads : 1)
  {
    fc_load ld, ld0;
    fc_state st;
    fc_load_init(m, &ld0); /* the rest state's load, prepared once: a sample sets its inputs only */
#pragma omp for schedule(dynamic, 64)
    for (int i = 0; i < n; i++) {
      int stopped;
#pragma omp atomic read
      stopped = stop;
      if (stopped) {
        r->status[i] = FC_NOT_CONVERGED;
        continue;
      }
      if ((i & 255) == 0 && fc_cancel_requested()) {
#pragma omp atomic write
        stop = 1;
      }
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
  if (stop || fc_cancel_requested()) {
    snprintf(err, errsz, "cancelled: whoever asked for the reachable set has gone");
    return FC_RC_IO;
  }
  /* figures from the converged samples only (a failed one is counted and reported) */
  int nok = 0;
  double *q = malloc(sizeof(double) * FC_NJ * (size_t)n), *tp = malloc(sizeof(double) * 3 * (size_t)n);
  for (int i = 0; i < n; i++) {
    if (r->status[i] != FC_CONVERGED) {
      r->nfail++;
      continue;
    }
    memcpy(q + FC_NJ * nok, r->q + FC_NJ * i, sizeof(double) * FC_NJ);
    memcpy(tp + 3 * nok, r->tip + 3 * i, sizeof(double) * 3);
    nok++;
  }
  if (figures != FC_REACH_ALL) { /* the (PIP, DIP) area alone */
    r->area_pd_deg2 = fc_reach_hull2(q, nok, FC_NJ, FC_PIP, FC_DIP, D, NULL, NULL);
    free(q);
    free(tp);
    return 0;
  }
  double *mpd = calloc((size_t)(nok ? nok : 1) * 3, sizeof(double));
  for (int i = 0; i < nok; i++)
    for (int k = 0; k < 3; k++) mpd[3 * i + k] = q[FC_NJ * i + 1 + k] * D;
  fc_hull h;
  if (nok && fc_hull3(mpd, nok, &h, err, errsz) == 0) {
    r->vol_mpd_deg3 = h.volume;
    fc_hull_free(&h);
  }
  if (nok && fc_hull3(tp, nok, &h, err, errsz) == 0) {
    r->vol_tip_mm3 = h.volume;
    fc_hull_free(&h);
  }
  const int c3[3] = {0, 1, 2}, cxy[2] = {0, 1};
  r->occ_mpd_deg3 = occupancy(mpd, nok, 3, c3, 3, 5.0);
  r->occ_tip_mm3 = occupancy(tp, nok, 3, c3, 3, 2.0);
  r->area_pd_deg2 = fc_reach_hull2(q, nok, FC_NJ, FC_PIP, FC_DIP, D, NULL, NULL);
  r->area_mp_deg2 = fc_reach_hull2(q, nok, FC_NJ, FC_MCP, FC_PIP, D, NULL, NULL);
  r->area_am_deg2 = fc_reach_hull2(q, nok, FC_NJ, FC_AB, FC_MCP, D, NULL, NULL);
  r->area_sag_mm2 = fc_reach_hull2(tp, nok, 3, 0, 1, 1, NULL, NULL);
  for (int i = 0; i < nok; i++)
    for (int k = 0; k < FC_NJ; k++) q[FC_NJ * i + k] *= D;
  r->occ_pd_deg2 = occupancy(q, nok, FC_NJ, (const int[]){FC_PIP, FC_DIP}, 2, 2.0);
  r->occ_mp_deg2 = occupancy(q, nok, FC_NJ, (const int[]){FC_MCP, FC_PIP}, 2, 2.0);
  r->occ_am_deg2 = occupancy(q, nok, FC_NJ, (const int[]){FC_AB, FC_MCP}, 2, 2.0);
  r->occ_sag_mm2 = occupancy(tp, nok, 3, cxy, 2, 1.0);
  free(mpd);
  free(q);
  free(tp);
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
    for (int t = 0; t < m->nt; t++) {
      ld.in[t].kind = r->excursion ? FC_IN_PULL : FC_IN_WEIGHT;
      ld.in[t].value = r->in[FC_NT * ext[e] + t];
    }
    fc_state st;
    if (fc_solve(m, &ld, 0, &st) != FC_CONVERGED) continue;
    r->ext_ok[e] = 1;
    memcpy(r->ext_v[e], st.v, sizeof r->ext_v[e]);
    r->ext_net[e] = st.net;
  }
  return 0;
}

void fc_reach_free(fc_reach *r) {
  free(r->in);
  free(r->q);
  free(r->tip);
  free(r->status);
  free(r->v);
  memset(r, 0, sizeof *r);
}
