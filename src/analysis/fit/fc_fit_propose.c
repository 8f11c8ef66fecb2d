/* fc_fit_propose.c: the next experiment. Candidate models (the ranked topologies' fits, or parameter
 * vectors drawn from the fitted covariance) predict the fingertip force of candidate loadings at
 * candidate postures; the loadings where they disagree most are the ones worth measuring
 * (Saxena, Lipson and Valero-Cuevas's estimation-exploration idea). */
#include "fc_fit.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "fc_forces.h"
#include "fc_reach.h"
#include "fc_sample.h"

int fc_fit_sample_params(const fc_fitspec *s, const fc_fit_result *r, int k, long seed, double (*p)[FC_FIT_MAXP]) {
  const int np = s->npar;
  gsl_matrix *C = gsl_matrix_alloc((size_t)np, (size_t)np);
  if (!C) return -1;
  for (int a = 0; a < np; a++)
    for (int b = 0; b < np; b++) gsl_matrix_set(C, (size_t)a, (size_t)b, r->corr[a][b] * r->se[a] * r->se[b]);
  /* a covariance that is only semidefinite (a parameter pinned by its bound) gets a tiny ridge */
  double ridge = 0;
  for (int a = 0; a < np; a++) ridge = fmax(ridge, gsl_matrix_get(C, (size_t)a, (size_t)a));
  ridge *= 1e-12;
  gsl_matrix *L = gsl_matrix_alloc((size_t)np, (size_t)np);
  int ok = 0;
  for (int tries = 0; tries < 8 && !ok; tries++, ridge *= 100) {
    gsl_matrix_memcpy(L, C);
    for (int a = 0; a < np; a++)
      gsl_matrix_set(L, (size_t)a, (size_t)a, gsl_matrix_get(C, (size_t)a, (size_t)a) + ridge);
    gsl_error_handler_t *h = gsl_set_error_handler_off();
    ok = gsl_linalg_cholesky_decomp1(L) == GSL_SUCCESS;
    gsl_set_error_handler(h);
  }
  gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(g, (unsigned long)seed);
  for (int i = 0; i < k; i++) {
    double z[FC_FIT_MAXP];
    for (int a = 0; a < np; a++) z[a] = gsl_ran_ugaussian(g);
    for (int a = 0; a < np; a++) {
      double v = r->p[a];
      if (ok)
        for (int b = 0; b <= a; b++) v += gsl_matrix_get(L, (size_t)a, (size_t)b) * z[b];
      else v += r->se[a] * z[a];
      if (v < s->par[a].lo) v = s->par[a].lo;
      if (v > s->par[a].hi) v = s->par[a].hi;
      p[i][a] = v;
    }
  }
  gsl_rng_free(g);
  gsl_matrix_free(L);
  gsl_matrix_free(C);
  return 0;
}

typedef struct {
  int idx;
  double spread;
} scored;
static int by_spread(const void *a, const void *b) {
  const scored *x = a, *y = b;
  if (x->spread != y->spread) return x->spread < y->spread ? 1 : -1;
  return x->idx - y->idx; /* ties in a fixed order */
}

int fc_fit_propose(const fc_model *const *models, int nmodels, const fc_fitspec *s, int nwant, fc_proposals *out,
                   char *err, size_t errsz) {
  if (nmodels < 2) {
    snprintf(err, errsz, "--propose needs at least two candidate models");
    return -1;
  }
  if (nwant > FC_PROP_MAX) nwant = FC_PROP_MAX;
  const fc_model *m = models[0];
  const int nt = m->nt;
  /* single: each tendon alone at the round weights up to its cap; else each alone at its cap and Sobol
     mixtures, every weight to 0.5 N (a weight that can be hung) */
  static const double ROUND[] = {1, 2, 5, 10, 20, 50, 100, 200};
  enum { NROUND = sizeof ROUND / sizeof *ROUND };
  int single_t[FC_NT * NROUND];
  double single_w[FC_NT * NROUND];
  int nsingle = 0;
  if (s->prop_single)
    for (int t = 0; t < nt; t++)
      for (int l = 0; l < NROUND; l++)
        if (ROUND[l] <= fmin(s->prop_max_N, m->fmax[t]) + 1e-9) {
          single_t[nsingle] = t;
          single_w[nsingle++] = ROUND[l];
        }
  const int nper = s->prop_single ? nsingle : nt + s->prop_samples;
  const int nc = nper * s->nprop_post;
  // the candidate loadings as rows of a tipforce data set (identity frame, the chosen contact)
  fc_fitspec c = *s;
  c.nset = 1;
  memset(&c.set[0], 0, sizeof c.set[0]);
  snprintf(c.set[0].name, sizeof c.set[0].name, "propose");
  c.set[0].kind = FC_DK_TIPFORCE;
  c.set[0].weight = 1;
  c.set[0].contact = s->prop_contact;
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  memcpy(c.set[0].frame, I, sizeof I);
  c.nrow = nc;
  c.row = calloc((size_t)nc, sizeof *c.row);
  double *u = malloc(sizeof(double) * FC_NT * (size_t)(s->prop_samples > 0 ? s->prop_samples : 1));
  memset(c.row, 0, sizeof *c.row * (size_t)(c.row ? nc : 0));
  double *pred = malloc(sizeof(double) * 3 * (size_t)nc * (size_t)nmodels);
  int *ok = malloc(sizeof(int) * (size_t)nc * (size_t)nmodels);
  scored *sc = malloc(sizeof(scored) * (size_t)nc);
  if (!c.row || !u || !pred || !ok || !sc) {
    free(c.row);
    free(u);
    free(pred);
    free(ok);
    free(sc);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  if (s->prop_samples > 0 && !s->prop_single) fc_sample_sobol_points(s->prop_samples, nt, s->seed, u);
  for (int ip = 0; ip < s->nprop_post; ip++)
    for (int k = 0; k < nper; k++) {
      fc_fitrow *r = &c.row[ip * nper + k];
      r->set = 0;
      memcpy(r->q, s->prop_q[ip], sizeof r->q);
      for (int t = 0; t < m->nt; t++) {
        double hi = fmin(s->prop_max_N, m->fmax[t]);
        double w;
        if (s->prop_single) w = single_t[k] == t ? single_w[k] : 0;
        else if (k < nt) w = t == k ? hi : 0;
        else w = fmin(hi, 0.5 * round(2 * u[nt * (k - nt) + t] * hi));
        r->in[t].kind = w > 0 ? FC_IN_WEIGHT : FC_IN_FREE;
        r->in[t].value = w;
      }
      r->nv = 3;
      for (int a = 0; a < 3; a++) {
        r->sd[a] = 1;
        snprintf(r->vname[a], sizeof r->vname[a], "%c_N", 'X' + a);
      }
    }
  for (int mi = 0; mi < nmodels; mi++) fc_fit_predict(models[mi], &c, pred + 3 * (size_t)nc * mi, ok + (size_t)nc * mi);
  int nsc = 0, nskip = 0;
  for (int i = 0; i < nc; i++) {
    int all = 1;
    for (int mi = 0; mi < nmodels; mi++) all &= ok[(size_t)nc * mi + i];
    if (!all) {
      nskip++;
      continue;
    }
    double mean[3] = {0, 0, 0}, v = 0;
    for (int mi = 0; mi < nmodels; mi++)
      for (int a = 0; a < 3; a++) mean[a] += pred[3 * ((size_t)nc * mi + i) + a] / nmodels;
    for (int mi = 0; mi < nmodels; mi++)
      for (int a = 0; a < 3; a++) {
        double d = pred[3 * ((size_t)nc * mi + i) + a] - mean[a];
        v += d * d / nmodels;
      }
    sc[nsc].idx = i;
    sc[nsc++].spread = sqrt(v);
  }
  qsort(sc, (size_t)nsc, sizeof *sc, by_spread);
  memset(out, 0, sizeof *out);
  out->nmodels = nmodels;
  out->ncand = nc;
  out->nskip = nskip;
  out->contact = s->prop_contact;
  out->max_N = s->prop_max_N;
  out->top = nsc ? sc[0].spread : NAN;
  for (int k = 0; k < nsc && out->n < nwant; k++) {
    /* a spread within the steady states' precision tells the candidates apart by rounding alone:
       not a proposal (parameters that do not act on a tendon loading's fingertip force) */
    if (!(sc[k].spread >= FC_PROP_MIN_SPREAD)) {
      out->flat = 1;
      break;
    }
    const fc_fitrow *r = &c.row[sc[k].idx];
    int ip = sc[k].idx / nper;
    double t[FC_NT], nt = 0;
    for (int i = 0; i < m->nt; i++) {
      t[i] = r->in[i].kind == FC_IN_WEIGHT ? r->in[i].value : 0;
      nt += t[i] * t[i];
    }
    /* not nearly the loading of one already listed at the same posture */
    int dup = 0;
    for (int j = 0; j < out->n && !dup; j++) {
      if (strcmp(out->p[j].posture, s->prop_post[ip])) continue;
      double d = 0, nj = 0;
      for (int i = 0; i < m->nt; i++) {
        d += t[i] * out->p[j].t[i];
        nj += out->p[j].t[i] * out->p[j].t[i];
      }
      if (d > 0.98 * sqrt(nt * nj)) dup = 1;
    }
    if (dup) continue;
    fc_proposal *p = &out->p[out->n++];
    snprintf(p->posture, sizeof p->posture, "%s", s->prop_post[ip]);
    memcpy(p->q, r->q, sizeof p->q);
    memcpy(p->t, t, sizeof t);
    p->spread = sc[k].spread;
    for (int a = 0; a < 3; a++) {
      p->lo[a] = INFINITY;
      p->hi[a] = -INFINITY;
      p->mean[a] = 0;
    }
    for (int mi = 0; mi < nmodels; mi++)
      for (int a = 0; a < 3; a++) {
        double f = pred[3 * ((size_t)nc * mi + sc[k].idx) + a];
        p->mean[a] += f / nmodels;
        p->lo[a] = fmin(p->lo[a], f);
        p->hi[a] = fmax(p->hi[a], f);
        if (mi < 16) p->pred[mi][a] = f;
      }
  }
  free(c.row);
  free(u);
  free(pred);
  free(ok);
  free(sc);
  return 0;
}
