/* fc_sample.c: fc_sample.h. */
#include "fc_sample.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_qrng.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>

/* Sobol points with a seeded random shift (Cranley-Patterson): reproducible, seed-dependent */
void fc_sample_sobol_points(int n, int dim, long seed, double *u) {
  gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)dim);
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, (unsigned long)seed);
  double shift[64]; /* GSL's Sobol sequence has at most 40 dimensions */
  for (int k = 0; k < dim; k++) shift[k] = seed ? gsl_rng_uniform(r) : 0;
  for (int i = 0; i < n; i++) {
    gsl_qrng_get(q, u + (size_t)dim * i);
    for (int k = 0; k < dim; k++) {
      double v = u[(size_t)dim * i + k] + shift[k];
      u[(size_t)dim * i + k] = v - floor(v);
    }
  }
  gsl_rng_free(r);
  gsl_qrng_free(q);
}

void fc_sample_saltelli_points(int n, int k, long seed, double *ab) {
  /* skip the sequence's first point (all zeros) */
  double *tmp = malloc(sizeof(double) * (size_t)(n + 1) * 2 * (size_t)k);
  fc_sample_sobol_points(n + 1, 2 * k, seed, tmp);
  memcpy(ab, tmp + 2 * k, sizeof(double) * (size_t)n * 2 * (size_t)k);
  free(tmp);
}

void fc_sample_saltelli_row(int n, int k, const double *ab, long r, double *u) {
  long blk = r / n, j = r % n;
  const double *a = ab + (size_t)j * 2 * k, *b = a + k;
  for (int c = 0; c < k; c++) u[c] = blk == 0 ? a[c] : blk == 1 ? b[c] : (c == blk - 2 ? b[c] : a[c]);
}

void fc_sample_saltelli_design(int n, int k, long seed, double *u) {
  double *ab = malloc(sizeof(double) * (size_t)n * 2 * (size_t)k);
  fc_sample_saltelli_points(n, k, seed, ab);
  for (long r = 0; r < (long)n * (k + 2); r++) fc_sample_saltelli_row(n, k, ab, r, u + (size_t)r * k);
  free(ab);
}

int fc_sample_morris_effects(int r, int k, const double *f, const int *order, const double *step,
                             fc_morris_result *out) {
  memset(out, 0, sizeof *out);
  out->k = k;
  for (int i = 0; i < k; i++) {
    double s = 0, sa = 0, s2 = 0;
    int m = 0;
    for (int t = 0; t < r; t++) {
      /* the trajectory's move that changed input i: its step s (1..k) */
      int st = -1;
      for (int q = 0; q < k; q++)
        if (order[(size_t)t * k + q] == i) st = q + 1;
      if (st < 0) continue;
      double y0 = f[(size_t)t * (k + 1) + st - 1], y1 = f[(size_t)t * (k + 1) + st];
      if (!isfinite(y0) || !isfinite(y1)) continue;
      double ee = (y1 - y0) / step[(size_t)t * k + i];
      s += ee;
      sa += fabs(ee);
      s2 += ee * ee;
      m++;
    }
    out->used[i] = m;
    if (!m) {
      out->mu[i] = out->mu_star[i] = out->sigma[i] = NAN;
      continue;
    }
    out->mu[i] = s / m;
    out->mu_star[i] = sa / m;
    out->sigma[i] = m > 1 ? sqrt(fmax(0, (s2 - s * s / m) / (m - 1))) : 0;
  }
  for (int i = 0; i < k; i++)
    if (out->used[i] >= 2) return 0;
  return -1;
}

/* the estimators on the rows idx[0..m) */
static int estimate(int n, int k, const double *f, const int *idx, int m, double *var, double *s1, double *st) {
  double mean = 0;
  for (int t = 0; t < m; t++) mean += f[idx[t]] + f[n + idx[t]];
  mean /= 2.0 * m;
  double v = 0;
  for (int t = 0; t < m; t++) {
    double a = f[idx[t]] - mean, b = f[n + idx[t]] - mean;
    v += a * a + b * b;
  }
  v /= 2.0 * m - 1;
  if (!(v > 0)) return -1;
  *var = v;
  for (int i = 0; i < k; i++) {
    double sb = 0, sa = 0;
    for (int t = 0; t < m; t++) {
      int j = idx[t];
      double fab = f[(size_t)(2 + i) * n + j];
      sb += (f[n + j] - mean) * (fab - f[j]);
      sa += (f[j] - fab) * (f[j] - fab);
    }
    s1[i] = sb / m / v;
    st[i] = sa / (2.0 * m) / v;
  }
  return 0;
}

int fc_sample_sobol_indices(int n, int k, const double *f, int nboot, long seed, fc_sobol_result *r) {
  memset(r, 0, sizeof *r);
  r->k = k;
  int *idx = malloc(sizeof(int) * (size_t)n), m = 0;
  for (int j = 0; j < n; j++) {
    int ok = isfinite(f[j]) && isfinite(f[n + j]);
    for (int i = 0; i < k && ok; i++) ok = isfinite(f[(size_t)(2 + i) * n + j]);
    if (ok) idx[m++] = j;
  }
  r->n_used = m;
  if (m < 8 || k > 32 || estimate(n, k, f, idx, m, &r->var, r->s1, r->st)) {
    free(idx);
    return -1;
  }
  for (int i = 0; i < k; i++) {
    r->s1_lo[i] = r->s1_hi[i] = r->s1[i];
    r->st_lo[i] = r->st_hi[i] = r->st[i];
  }
  if (nboot > 0) {
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, (unsigned long)seed + 1);
    int *bi = malloc(sizeof(int) * (size_t)m);
    double *bs1 = malloc(sizeof(double) * (size_t)nboot * k), *bst = malloc(sizeof(double) * (size_t)nboot * k);
    int nb = 0;
    for (int b = 0; b < nboot; b++) {
      for (int t = 0; t < m; t++) bi[t] = idx[gsl_rng_uniform_int(g, (unsigned long)m)];
      double v, s1[32], st[32];
      if (estimate(n, k, f, bi, m, &v, s1, st)) continue;
      for (int i = 0; i < k; i++) {
        bs1[(size_t)i * nboot + nb] = s1[i];
        bst[(size_t)i * nboot + nb] = st[i];
      }
      nb++;
    }
    for (int i = 0; i < k && nb > 1; i++) {
      double *a = bs1 + (size_t)i * nboot, *c = bst + (size_t)i * nboot;
      gsl_sort(a, 1, (size_t)nb);
      gsl_sort(c, 1, (size_t)nb);
      int lo = (int)floor(0.025 * (nb - 1)), hi = (int)ceil(0.975 * (nb - 1));
      r->s1_lo[i] = a[lo];
      r->s1_hi[i] = a[hi];
      r->st_lo[i] = c[lo];
      r->st_hi[i] = c[hi];
    }
    free(bi);
    free(bs1);
    free(bst);
    gsl_rng_free(g);
  }
  free(idx);
  return 0;
}
