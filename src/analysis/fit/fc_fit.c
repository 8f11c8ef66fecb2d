/* fc_fit.c: the fit (fc_fit.h): weighted, prior-regularised least squares over the box of bounds,
 * a global phase (NLopt CRS2-LM, seeded) and a local phase (GSL's trust-region Levenberg-Marquardt
 * in the variables u with p = c + h sin u, which keeps p inside its bounds), the Gauss-Newton
 * covariance and the data's identifiability from the Jacobian at the optimum, and
 * cross-validation by refitting without each fold. Jacobians: the steady-state rows by the
 * implicit function theorem (fc_fit_predict_grad), LP maxima and excursions by central
 * differences of the residuals (all by differences when a plain parameter is also a group's). */
#include "fc_fit.h"

#ifdef _OPENMP
#include <omp.h>
#else
static int omp_get_thread_num(void) { return 0; } /* a build without OpenMP: one thread */
#endif

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_rng.h>

#include "fc_opt.h"
#include "fc_io.h"
#include "fc_sens.h"

#define FAIL_RES 100.0 /* scaled residual of a row whose prediction failed */

typedef struct {
  const fc_model *base;
  const fc_fitspec *s;
  const int *active; /* per row: in the training set */
  int nv, np, nres;
  int *off; /* value offset of each row */
  double *pred;
  int *ok;
  int evals;
  /* local phase */
  double c[FC_FIT_MAXP], h[FC_FIT_MAXP];
  int ift; /* Jacobians by the implicit function theorem where the rows allow */
} fitctx;

static double sqr(double x) { return x * x; }

/* the residual vector: nv data values (0 for rows out of the training set), then np prior rows */
static int residuals(fitctx *c, const double *p, double *res) {
  const fc_fitspec *s = c->s;
  fc_model m;
  char err[300];
  c->evals++;
  if (fc_fit_par_apply(c->base, s->par, c->np, p, &m, err, sizeof err)) {
    for (int i = 0; i < c->nres; i++) res[i] = 1e3;
    return -1;
  }
  fc_fit_predict(&m, s, c->pred, c->ok);
  fc_model_free(&m);
  for (int r = 0; r < s->nrow; r++) {
    const fc_fitrow *row = &s->row[r];
    double w = sqrt(s->set[row->set].weight);
    for (int v = 0; v < row->nv; v++) {
      int i = c->off[r] + v;
      if (c->active && !c->active[r]) res[i] = 0;
      else if (!c->ok[r]) res[i] = FAIL_RES;
      else res[i] = w * (c->pred[i] - row->y[v]) / row->sd[v];
    }
  }
  for (int k = 0; k < c->np; k++) res[c->nv + k] = s->par[k].has_prior ? (p[k] - s->par[k].mu) / s->par[k].sd : 0;
  return 0;
}

static double cost_of(fitctx *c, const double *p, double *res) {
  residuals(c, p, res);
  double S = 0;
  for (int i = 0; i < c->nres; i++) S += res[i] * res[i];
  return S;
}

typedef struct {
  fitctx *c;
  double *res;
} gwrap;
static double global_fn(int n, const double *x, void *u) {
  (void)n;
  gwrap *g = u;
  return cost_of(g->c, x, g->res);
}

/* the difference step of parameter k at p: [a, b] around p[k], one-sided at a bound */
static void fd_step(const fc_fitpar *pk, double pk_val, double *a, double *b) {
  double h = 1e-5 * fmax(fabs(pk_val), 1e-2 * (pk->hi - pk->lo));
  *a = pk_val - h;
  *b = pk_val + h;
  if (*a < pk->lo) *a = pk_val;
  if (*b > pk->hi) *b = pk_val;
}

/* central differences of the residuals in p (one-sided at a bound): J (nres x np, row-major) */
static void jacobian_fd(fitctx *c, const double *p, double *J) {
  const int n = c->nres, np = c->np;
  double *rp = malloc(sizeof(double) * (size_t)n * 2), *rm = rp + n;
  double q[FC_FIT_MAXP];
  for (int k = 0; k < np; k++) {
    double a, b;
    fd_step(&c->s->par[k], p[k], &a, &b);
    memcpy(q, p, sizeof(double) * (size_t)np);
    q[k] = b;
    residuals(c, q, rp);
    q[k] = a;
    residuals(c, q, rm);
    for (int i = 0; i < n; i++) J[i * np + k] = (rp[i] - rm[i]) / (b - a);
  }
  free(rp);
}

/* a plain free parameter that is also a group's member makes the model's value a product of two
   free parameters: the derivatives are then taken by differences */
static int ift_usable(const fc_fitspec *s) {
  for (int k = 0; k < s->npar; k++) {
    const fc_fitpar *a = &s->par[k];
    if (a->kind == FC_P_GROUP) continue;
    for (int g = 0; g < s->npar; g++) {
      const fc_fitpar *b = &s->par[g];
      if (b->kind != FC_P_GROUP) continue;
      for (int i = 0; i < b->nmem; i++)
        if (b->mem_el[i] == a->el && b->mem_joint[i] == a->joint && b->mem_idx[i] == a->idx &&
            (b->mem_kind[i] == a->kind || (a->el >= 0 && a->joint >= 0 && b->mem_el[i] >= 0)))
          return 0;
    }
  }
  return 1;
}

/* the steady-state rows by the implicit function theorem, the others (LP maxima, excursions) by
   central differences of their own predictions */
static int jacobian_ift(fitctx *c, const double *p, double *J) {
  const fc_fitspec *s = c->s;
  const int np = c->np, n = c->nres;
  fc_model m;
  char err[300];
  if (fc_fit_par_apply(c->base, s->par, np, p, &m, err, sizeof err)) return -1;
  memset(J, 0, sizeof(double) * (size_t)n * (size_t)np);
  int nfd = 0, bad = 0;
  for (int r = 0; r < s->nrow; r++)
    if (!fc_fit_row_has_grad(s, r) && !(c->active && !c->active[r])) nfd++;
  /* one sensitivity workspace (a mutable copy of the model) per thread */
  const int nth = s->threads > 0 ? s->threads : 1;
  fc_sens_ws *ws[256] = {0};
  for (int i = 0; i < nth && i < 256; i++)
    if (!(ws[i] = fc_sens_alloc(&m))) bad++;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nth) reduction(+ : bad)
  for (int r = 0; r < s->nrow; r++) {
    if (bad || !fc_fit_row_has_grad(s, r) || (c->active && !c->active[r])) continue;
    const fc_fitrow *row = &s->row[r];
    double out[FC_ROW_MAXV], d[FC_ROW_MAXV * FC_FIT_MAXP];
    int rc = fc_fit_predict_grad(&m, ws[omp_get_thread_num()], s, r, p, out, d);
    if (rc == 1) {
      bad++;
      continue;
    }
    if (rc < 0) continue; /* no steady state: the residual is the constant FAIL_RES */
    double w = sqrt(s->set[row->set].weight);
    for (int v = 0; v < row->nv; v++)
      for (int k = 0; k < np; k++) J[(c->off[r] + v) * np + k] = w * d[v * np + k] / row->sd[v];
  }
  for (int i = 0; i < nth && i < 256; i++) fc_sens_free(ws[i]);
  fc_model_free(&m);
  if (bad) return -1;
  if (nfd) {
    /* the other rows: a spec of just them, differenced */
    fc_fitspec sub = *s;
    sub.row = malloc(sizeof(fc_fitrow) * (size_t)nfd);
    int *map = malloc(sizeof(int) * (size_t)nfd), *sub_off = malloc(sizeof(int) * (size_t)nfd), nv = 0;
    if (!sub.row || !map || !sub_off) {
      free(sub.row);
      free(map);
      free(sub_off);
      return -1;
    }
    sub.nrow = 0;
    for (int r = 0; r < s->nrow; r++)
      if (!fc_fit_row_has_grad(s, r) && !(c->active && !c->active[r])) {
        map[sub.nrow] = r;
        sub_off[sub.nrow] = nv;
        nv += s->row[r].nv;
        sub.row[sub.nrow++] = s->row[r];
      }
    double *pp = malloc(sizeof(double) * (size_t)nv * 2);
    int *okp = malloc(sizeof(int) * (size_t)nfd * 2);
    double q[FC_FIT_MAXP];
    int fail = !pp || !okp;
    for (int k = 0; k < np && !fail; k++) {
      double a, b;
      fd_step(&s->par[k], p[k], &a, &b);
      memcpy(q, p, sizeof(double) * (size_t)np);
      for (int side = 0; side < 2 && !fail; side++) {
        q[k] = side ? a : b;
        fc_model mm;
        if (fc_fit_par_apply(c->base, s->par, np, q, &mm, err, sizeof err)) {
          fail = 1;
          break;
        }
        fc_fit_predict(&mm, &sub, pp + side * nv, okp + side * nfd);
        fc_model_free(&mm);
      }
      for (int i = 0; i < sub.nrow && !fail; i++) {
        const fc_fitrow *row = &sub.row[i];
        double w = sqrt(s->set[row->set].weight);
        for (int v = 0; v < row->nv; v++) {
          double rp = okp[i] ? w * (pp[sub_off[i] + v] - row->y[v]) / row->sd[v] : FAIL_RES;
          double rm = okp[nfd + i] ? w * (pp[nv + sub_off[i] + v] - row->y[v]) / row->sd[v] : FAIL_RES;
          J[(c->off[map[i]] + v) * np + k] = (rp - rm) / (b - a);
        }
      }
    }
    free(pp);
    free(okp);
    free(sub.row);
    free(map);
    free(sub_off);
    if (fail) return -1;
  }
  for (int k = 0; k < np; k++) J[(c->nv + k) * np + k] = s->par[k].has_prior ? 1 / s->par[k].sd : 0;
  return 0;
}

static void jacobian(fitctx *c, const double *p, double *J) {
  if (c->ift && jacobian_ift(c, p, J) == 0) return;
  jacobian_fd(c, p, J);
}

int fc_fit_jacobian(const fc_model *base, const fc_fitspec *s, const double *p, int ift, double *J) {
  fitctx c;
  memset(&c, 0, sizeof c);
  c.base = base;
  c.s = s;
  c.np = s->npar;
  c.nv = fc_fit_nvalues(s);
  c.nres = c.nv + c.np;
  c.off = malloc(sizeof(int) * (size_t)s->nrow);
  c.pred = malloc(sizeof(double) * (size_t)c.nv);
  c.ok = malloc(sizeof(int) * (size_t)s->nrow);
  if (!c.off || !c.pred || !c.ok) {
    free(c.off);
    free(c.pred);
    free(c.ok);
    return -1;
  }
  for (int i = 0, o = 0; i < s->nrow; i++) {
    c.off[i] = o;
    o += s->row[i].nv;
  }
  int rc = 0;
  if (ift) {
    c.ift = ift_usable(s);
    rc = c.ift ? jacobian_ift(&c, p, J) : -1;
  } else jacobian_fd(&c, p, J);
  free(c.off);
  free(c.pred);
  free(c.ok);
  return rc;
}

/* ------------------------------------------------------------------ local phase (GSL) */

static void u_to_p(const fitctx *c, const gsl_vector *u, double *p) {
  for (int k = 0; k < c->np; k++) p[k] = c->c[k] + c->h[k] * sin(gsl_vector_get(u, (size_t)k));
}

static int lm_f(const gsl_vector *u, void *data, gsl_vector *f) {
  fitctx *c = data;
  double p[FC_FIT_MAXP];
  u_to_p(c, u, p);
  residuals(c, p, f->data);
  return GSL_SUCCESS;
}

static int lm_df(const gsl_vector *u, void *data, gsl_matrix *Jm) {
  fitctx *c = data;
  double p[FC_FIT_MAXP];
  u_to_p(c, u, p);
  double *J = malloc(sizeof(double) * (size_t)(c->nres * c->np));
  jacobian(c, p, J);
  for (int i = 0; i < c->nres; i++)
    for (int k = 0; k < c->np; k++)
      gsl_matrix_set(Jm, (size_t)i, (size_t)k, J[i * c->np + k] * c->h[k] * cos(gsl_vector_get(u, (size_t)k)));
  free(J);
  return GSL_SUCCESS;
}

static int local_phase(fitctx *c, double *p, int maxiter, int *iters, const char **why) {
  const int np = c->np, n = c->nres;
  gsl_vector *u = gsl_vector_alloc((size_t)np);
  for (int k = 0; k < np; k++) {
    const fc_fitpar *pk = &c->s->par[k];
    c->c[k] = 0.5 * (pk->lo + pk->hi);
    c->h[k] = 0.5 * (pk->hi - pk->lo);
    double z = (p[k] - c->c[k]) / c->h[k];
    /* off the bound a little: sin has no slope at +-pi/2 */
    if (z > 1 - 1e-9) z = 1 - 1e-9;
    if (z < -1 + 1e-9) z = -1 + 1e-9;
    gsl_vector_set(u, (size_t)k, asin(z));
  }
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = lm_f;
  fdf.df = lm_df;
  fdf.fvv = NULL;
  fdf.n = (size_t)n;
  fdf.p = (size_t)np;
  fdf.params = c;
  gsl_multifit_nlinear_parameters prm = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace *w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &prm, (size_t)n, (size_t)np);
  int info = 0, rc = 0;
  *why = "could not start";
  if (!w || gsl_multifit_nlinear_init(u, &fdf, w)) rc = -1;
  else {
    int st = gsl_multifit_nlinear_driver((size_t)maxiter, 1e-10, 1e-10, 1e-12, NULL, NULL, &info, w);
    /* the iteration cap or a stalled step still leaves the best point found; why, for the report */
    *why = st == GSL_SUCCESS
               ? (info == 1 ? "the step fell below 1e-10 of the parameters" : "the gradient fell below 1e-10")
           : st == GSL_EMAXITER ? "its iteration cap reached"
           : st == GSL_ENOPROG  ? "no step it tried lowered S"
                                : "a numerical failure";
    *iters = (int)gsl_multifit_nlinear_niter(w);
    u_to_p(c, gsl_multifit_nlinear_position(w), p);
  }
  if (w) gsl_multifit_nlinear_free(w);
  gsl_vector_free(u);
  return rc;
}

/* what the local phases did (the whole fit's, for the report) */
typedef struct {
  int gevals, liters, pevals, capped;
  const char *lm_stop, *polish_stop;
  double cost_lm;
} optinfo;

/* global then local from the base values; p gets the optimum. The least-squares phase (GSL's
   Levenberg-Marquardt on the Jacobian) is fast on smooth residuals, but the maximal forces are
   LP optima, piecewise linear in the parameters, and on their kinks its model of S is wrong:
   it can stall well short of a minimum (the human fit's stopped at S 15.00 after 20 iterations
   and at 14.99 after 200, where single-parameter moves lower S to 14.90). A derivative-free
   polish from where it stopped (NLopt's Sbplx, at ease with kinks) goes on until a step
   changes S by less than 1e-4 (a move of about 1 % of a standard error: Delta S = (Delta p / SE)^2), or its
   evaluation cap, which the report then states. */
static int optimise(fitctx *c, double *p, optinfo *oi, char *err, size_t errsz) {
  const fc_fitspec *s = c->s;
  memset(oi, 0, sizeof *oi);
  oi->polish_stop = "not run";
  double *res = malloc(sizeof(double) * (size_t)c->nres);
  for (int k = 0; k < c->np; k++) p[k] = s->par[k].base;
  double S0 = cost_of(c, p, res);
  int ev0 = c->evals;
  if (s->global_evals > 0) {
    double lo[FC_FIT_MAXP], hi[FC_FIT_MAXP], x[FC_FIT_MAXP], fx;
    for (int k = 0; k < c->np; k++) {
      lo[k] = s->par[k].lo;
      hi[k] = s->par[k].hi;
      x[k] = p[k];
    }
    gwrap g = {c, res};
    if (fc_opt_global(c->np, lo, hi, x, global_fn, &g, s->global_evals, (unsigned long)s->seed, &fx, err, errsz)) {
      free(res);
      return -1;
    }
    /* CRS2 keeps the base point in its population only by chance: never worse than the start */
    if (fx < S0) memcpy(p, x, sizeof(double) * (size_t)c->np);
  }
  oi->gevals = c->evals - ev0;
  if (local_phase(c, p, s->local_iters, &oi->liters, &oi->lm_stop)) {
    free(res);
    snprintf(err, errsz, "the local least-squares phase could not start");
    return -1;
  }
  oi->cost_lm = cost_of(c, p, res);
  if (s->polish_evals > 0) {
    double lo[FC_FIT_MAXP], hi[FC_FIT_MAXP], step[FC_FIT_MAXP], x[FC_FIT_MAXP], fx;
    for (int k = 0; k < c->np; k++) {
      const fc_fitpar *pk = &s->par[k];
      lo[k] = pk->lo;
      hi[k] = pk->hi;
      x[k] = p[k];
      step[k] = 0.01 * (pk->has_prior ? pk->sd : 0.25 * (pk->hi - pk->lo)); /* a hundredth of its prior spread */
      if (step[k] > 0.5 * (hi[k] - lo[k])) step[k] = 0.5 * (hi[k] - lo[k]);
    }
    gwrap g = {c, res};
    if (fc_opt_local(c->np, lo, hi, step, x, global_fn, &g, s->polish_evals, 1e-4, &fx, &oi->pevals, &oi->polish_stop,
                     err, errsz)) {
      free(res);
      return -1;
    }
    oi->capped = !strcmp(oi->polish_stop, "maxeval");
    if (fx < oi->cost_lm) memcpy(p, x, sizeof(double) * (size_t)c->np);
  }
  free(res);
  return 0;
}

/* ------------------------------------------------------------------ covariance, identifiability */

/* pseudo-inverse of A^T A (A: n x np) into C, through the SVD of A; singular values into sv and
   right vectors into V (columns); returns the numerical rank */
static int svd_normal(const double *A, int n, int np, double *C, double *sv, double (*V)[FC_FIT_MAXP]) {
  int rows = n > np ? n : np;
  gsl_matrix *U = gsl_matrix_calloc((size_t)rows, (size_t)np), *Vm = gsl_matrix_alloc((size_t)np, (size_t)np);
  gsl_vector *S = gsl_vector_alloc((size_t)np), *wk = gsl_vector_alloc((size_t)np);
  for (int i = 0; i < n; i++)
    for (int k = 0; k < np; k++) gsl_matrix_set(U, (size_t)i, (size_t)k, A[i * np + k]);
  gsl_linalg_SV_decomp(U, Vm, S, wk);
  double smax = gsl_vector_get(S, 0);
  int rank = 0;
  for (int k = 0; k < np; k++) {
    sv[k] = gsl_vector_get(S, (size_t)k);
    for (int a = 0; a < np; a++) V[a][k] = gsl_matrix_get(Vm, (size_t)a, (size_t)k);
    if (sv[k] > 1e-10 * smax && sv[k] > 0) rank++;
  }
  for (int a = 0; a < np; a++)
    for (int b = 0; b < np; b++) {
      double v = 0;
      int inf = 0;
      for (int k = 0; k < np; k++) {
        if (sv[k] > 1e-10 * smax && sv[k] > 0) v += V[a][k] * V[b][k] / (sv[k] * sv[k]);
        else if (a == b && fabs(V[a][k]) > 0.1) inf = 1; /* loads on a direction the data do not see */
      }
      C[a * np + b] = inf ? INFINITY : v;
    }
  gsl_matrix_free(U);
  gsl_matrix_free(Vm);
  gsl_vector_free(S);
  gsl_vector_free(wk);
  return rank;
}

/* the kinks the optimum sits on. Maximal forces are LP optima, piecewise linear in the parameters:
   where a limiting tendon changes, a prediction's slope jumps, and a fit pulled one way by the
   data and the other by the priors comes to rest exactly there. Its central-difference column is
   then an average of two slopes (or, with the kink just outside the step, one of them), and the
   standard errors, which assume a smooth fit, do not hold. Each parameter's one-sided differences
   of the data part of S (over a hundredth of its prior spread) tell: a jump of the slope of a value
   by more than a tenth, and of more than 1e-3 scaled units per prior spread, is a kink; the two
   one-sided derivatives of S_data say which side the data hold. */
static void kinks(fitctx *c, fc_fit_result *r, const double *r0) {
  const int np = c->np, nv = c->nv;
  double *rb = malloc(sizeof(double) * (size_t)c->nres * 2), *ra = rb + c->nres;
  if (!rb) return;
  for (int k = 0; k < np; k++) {
    const fc_fitpar *pk = &c->s->par[k];
    double a, b, q[FC_FIT_MAXP];
    r->kink[k] = 0;
    r->kink_value[k] = -1;
    r->dS_below[k] = r->dS_above[k] = NAN;
    const double sc = pk->has_prior ? pk->sd : 0.25 * (pk->hi - pk->lo);
    /* a hundredth of the prior spread each way: the polish stops within about that of a kink
       (a change of S of 1e-4), and a smooth prediction's slope changes by far less than a tenth
       over it */
    fd_step(pk, r->p[k], &a, &b);
    if (r->p[k] - a < 0.01 * sc) a = r->p[k] - 0.01 * sc;
    if (b - r->p[k] < 0.01 * sc) b = r->p[k] + 0.01 * sc;
    if (!(a < r->p[k]) || !(b > r->p[k]) || a < pk->lo || b > pk->hi) continue; /* at a bound: one side only */
    memcpy(q, r->p, sizeof(double) * (size_t)np);
    q[k] = b;
    residuals(c, q, rb);
    q[k] = a;
    residuals(c, q, ra);
    double gb = 0, ga = 0, worst = 0;
    for (int i = 0; i < nv; i++) {
      const double sf = (rb[i] - r0[i]) / (b - r->p[k]), sb = (r0[i] - ra[i]) / (r->p[k] - a);
      gb += 2 * r0[i] * sb;
      ga += 2 * r0[i] * sf;
      const double jump = fabs(sf - sb), big = fmax(fabs(sf), fabs(sb));
      if (jump > 0.1 * big && big * sc > 1e-3 && jump * sc > worst) {
        worst = jump * sc;
        r->kink[k] = 1;
        r->kink_value[k] = i;
      }
    }
    r->dS_below[k] = gb;
    r->dS_above[k] = ga;
  }
  free(rb);
}

static void analyse(fitctx *c, fc_fit_result *r, const double *res) {
  const int np = c->np, nv = c->nv, n = c->nres;
  /* one Jacobian of every row (a test set's rows give its predictions' standard errors); the
     fit's is it with the rows outside the fit zeroed, as their residuals are */
  double *Ja = malloc(sizeof(double) * (size_t)(n * np)), *J = Ja;
  const int *keep = c->active;
  c->active = NULL;
  jacobian(c, r->p, Ja);
  c->active = keep;
  if (keep) {
    J = malloc(sizeof(double) * (size_t)(n * np));
    memcpy(J, Ja, sizeof(double) * (size_t)(n * np));
    for (int row = 0; row < c->s->nrow; row++)
      if (!keep[row])
        for (int v = 0; v < c->s->row[row].nv; v++)
          memset(J + (size_t)(c->off[row] + v) * np, 0, sizeof(double) * (size_t)np);
  }
  double C[FC_FIT_MAXP * FC_FIT_MAXP], sv[FC_FIT_MAXP], V[FC_FIT_MAXP][FC_FIT_MAXP];
  // with the priors: the posterior covariance
  svd_normal(J, n, np, C, sv, V);
  for (int k = 0; k < np; k++) r->se[k] = sqrt(C[k * np + k]);
  for (int a = 0; a < np; a++)
    for (int b = 0; b < np; b++) r->corr[a][b] = C[a * np + b] / (r->se[a] * r->se[b]);
  /* each fitted prediction's standard error from the parameters' covariance: sqrt(J_i C J_i^T)
     in the value's unit (J's rows are scaled by sqrt(w) / sd), every row's, the test sets' too */
  {
    for (int row = 0, i = 0; row < c->s->nrow; row++) {
      const fc_fitrow *w = &c->s->row[row];
      const double sw = sqrt(c->s->set[w->set].weight);
      for (int v = 0; v < w->nv; v++, i++) {
        double var = 0;
        int inf = 0;
        for (int a = 0; a < np && Ja; a++) {
          if (Ja[i * np + a] == 0) continue;
          for (int b = 0; b < np; b++) {
            if (Ja[i * np + b] == 0) continue;
            if (!isfinite(C[a * np + b])) inf = 1;
            else var += Ja[i * np + a] * C[a * np + b] * Ja[i * np + b];
          }
        }
        r->pred_se[i] = !Ja ? NAN : inf ? INFINITY : sqrt(fmax(0, var)) * w->sd[v] / sw;
      }
    }
  }
  // the data alone, columns in units of each parameter's prior spread
  double *Jd = calloc((size_t)(nv * np) + 1, sizeof(double));
  for (int i = 0; i < nv; i++)
    for (int k = 0; k < np; k++) {
      const fc_fitpar *pk = &c->s->par[k];
      double sc = pk->has_prior ? pk->sd : 0.25 * (pk->hi - pk->lo);
      Jd[i * np + k] = J[i * np + k] * sc;
    }
  double Cd[FC_FIT_MAXP * FC_FIT_MAXP];
  svd_normal(Jd, nv, np, Cd, r->sv, r->sv_vec);
  for (int k = 0; k < np; k++) {
    const fc_fitpar *pk = &c->s->par[k];
    double sc = pk->has_prior ? pk->sd : 0.25 * (pk->hi - pk->lo);
    double sd_scaled = sqrt(Cd[k * np + k]); /* in prior spreads */
    r->se_data[k] = sd_scaled * sc;
    /* the data determine a parameter when they alone pin it down better than its prior spread */
    r->unidentified[k] = !(sd_scaled < 1);
    r->at_bound[k] = r->p[k] <= pk->lo + 1e-6 * (pk->hi - pk->lo)   ? -1
                     : r->p[k] >= pk->hi - 1e-6 * (pk->hi - pk->lo) ? 1
                                                                    : 0;
  }
  free(Jd);
  if (J != Ja) free(J);
  free(Ja);
  kinks(c, r, res);
}

/* ------------------------------------------------------------------ the run */

static double rms_rows(const fc_fitspec *s, const int *off, const double *pred, const int *ok, const int *sel) {
  double S = 0;
  int n = 0;
  for (int r = 0; r < s->nrow; r++) {
    if (sel && !sel[r]) continue;
    for (int v = 0; v < s->row[r].nv; v++) {
      double e = ok[r] ? (pred[off[r] + v] - s->row[r].y[v]) / s->row[r].sd[v] : FAIL_RES;
      S += e * e;
      n++;
    }
  }
  return n ? sqrt(S / n) : NAN;
}

int fc_fit_model(const fc_model *base, const fc_fitspec *s, const double *p, fc_model *out, char *err, size_t errsz) {
  if (fc_fit_par_apply(base, s->par, s->npar, p, out, err, errsz)) return -1;
  snprintf(out->name, sizeof out->name, "%.31s", s->name);
  /* the checksum follows the name: finish again */
  if (fc_model_finish(out, err, errsz)) {
    fc_model_free(out);
    return -1;
  }
  return 0;
}

int fc_fit_run(const fc_model *base, const fc_fitspec *s, fc_fit_result *r, char *err, size_t errsz) {
  memset(r, 0, sizeof *r);
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  const int nv = fc_fit_nvalues(s), np = s->npar;
  fitctx c = {0};
  c.base = base;
  c.s = s;
  c.nv = nv;
  c.np = np;
  c.nres = nv + np;
  c.ift = ift_usable(s);
  r->ift = c.ift;
  c.off = malloc(sizeof(int) * (size_t)s->nrow);
  c.pred = malloc(sizeof(double) * (size_t)nv);
  c.ok = malloc(sizeof(int) * (size_t)s->nrow);
  r->np = np;
  r->nv = nv;
  r->pred0 = malloc(sizeof(double) * (size_t)nv);
  r->pred = malloc(sizeof(double) * (size_t)nv);
  r->pred_cv = malloc(sizeof(double) * (size_t)nv);
  r->pred_se = malloc(sizeof(double) * (size_t)nv);
  r->ok0 = malloc(sizeof(int) * (size_t)s->nrow);
  r->ok = malloc(sizeof(int) * (size_t)s->nrow);
  r->ok_cv = malloc(sizeof(int) * (size_t)s->nrow);
  r->fold_of_row = malloc(sizeof(int) * (size_t)s->nrow);
  double *res = malloc(sizeof(double) * (size_t)c.nres);
  int *active = malloc(sizeof(int) * (size_t)s->nrow);
  if (!c.off || !c.pred || !c.ok || !r->pred0 || !r->pred || !r->pred_cv || !r->pred_se || !r->ok0 || !r->ok ||
      !r->ok_cv || !r->fold_of_row || !res || !active) {
    snprintf(err, errsz, "out of memory");
    goto fail;
  }
  for (int i = 0, o = 0; i < s->nrow; i++) {
    c.off[i] = o;
    o += s->row[i].nv;
  }
  /* the rows fitted: all but the test sets' (use = test), which only the fitted model predicts */
  int *train = malloc(sizeof(int) * (size_t)s->nrow), *tmask = malloc(sizeof(int) * (size_t)s->nrow);
  if (!train || !tmask) {
    free(train);
    free(tmask);
    snprintf(err, errsz, "out of memory");
    goto fail;
  }
  int ntrain = 0, ntest_rows = 0;
  for (int i = 0; i < s->nrow; i++) {
    train[i] = !s->set[s->row[i].set].test;
    tmask[i] = !train[i];
    ntrain += train[i];
    ntest_rows += tmask[i];
    if (train[i]) r->nv_train += s->row[i].nv;
    else r->nv_test += s->row[i].nv;
  }
  const int *fitrows = ntest_rows ? train : NULL; /* NULL: every row, as without test sets */
  c.active = fitrows;
  // the base model's predictions and cost
  for (int k = 0; k < np; k++) r->p0[k] = s->par[k].base;
  r->cost0 = cost_of(&c, r->p0, res);
  memcpy(r->pred0, c.pred, sizeof(double) * (size_t)nv);
  memcpy(r->ok0, c.ok, sizeof(int) * (size_t)s->nrow);
  /* the cross-validation folds, over the fitted rows (a test row is in none: -1): each condition
     (row) a fold, each fitted data set, or K seeded folds of the conditions */
  if (ntrain < 2) {
    snprintf(err, errsz, "cross-validation needs at least two conditions (rows) to fit");
    free(train);
    free(tmask);
    goto fail;
  }
  {
    int *tr = malloc(sizeof(int) * (size_t)ntrain), q = 0;
    int setidx[8], nfitset = 0;
    for (int k = 0; k < s->nset; k++) setidx[k] = s->set[k].test ? -1 : nfitset++;
    for (int i = 0; i < s->nrow; i++) {
      r->fold_of_row[i] = -1;
      if (train[i]) tr[q++] = i;
    }
    if (s->cv_kfold == 0) {
      r->nfold = ntrain;
      for (int t = 0; t < ntrain; t++) r->fold_of_row[tr[t]] = t;
    } else if (s->cv_kfold == FC_CV_SETS) {
      r->nfold = nfitset;
      for (int t = 0; t < ntrain; t++) r->fold_of_row[tr[t]] = setidx[s->row[tr[t]].set];
    } else {
      r->nfold = s->cv_kfold < ntrain ? s->cv_kfold : ntrain;
      int *perm = malloc(sizeof(int) * (size_t)ntrain);
      for (int t = 0; t < ntrain; t++) perm[t] = t;
      gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
      gsl_rng_set(g, (unsigned long)s->seed);
      for (int t = ntrain - 1; t > 0; t--) {
        int j = (int)gsl_rng_uniform_int(g, (unsigned long)(t + 1));
        int x = perm[t];
        perm[t] = perm[j];
        perm[j] = x;
      }
      gsl_rng_free(g);
      for (int t = 0; t < ntrain; t++) r->fold_of_row[tr[perm[t]]] = t % r->nfold;
      free(perm);
    }
    free(tr);
    if (r->nfold > 64) r->nfold = 64; /* fold_rms has room for 64; more conditions share folds */
    for (int i = 0; i < s->nrow; i++)
      if (r->fold_of_row[i] >= 0) r->fold_of_row[i] %= r->nfold;
  }
  const long nstage = 1 + r->nfold;
  // the fit on every fitted row
  if (s->progress) fc_progress("fit", 0, nstage);
  optinfo oi;
  if (optimise(&c, r->p, &oi, err, errsz)) {
    free(train);
    free(tmask);
    goto fail;
  }
  if (s->progress) fc_progress("fit", 1, nstage);
  r->global_evals = oi.gevals;
  r->local_iters = oi.liters;
  r->lm_stop = oi.lm_stop;
  r->cost_lm = oi.cost_lm;
  r->polish_evals = oi.pevals;
  r->polish_stop = oi.polish_stop;
  r->polish_capped = oi.capped;
  r->cost = cost_of(&c, r->p, res);
  memcpy(r->pred, c.pred, sizeof(double) * (size_t)nv);
  memcpy(r->ok, c.ok, sizeof(int) * (size_t)s->nrow);
  r->chi2_data = 0;
  for (int i = 0; i < nv; i++) r->chi2_data += sqr(res[i]);
  analyse(&c, r, res); /* res: the residuals at the optimum, just computed */
  r->train_rms = rms_rows(s, c.off, r->pred, r->ok, fitrows);
  /* the test sets: predicted by the fitted model, never fitted (their "cross-validated"
     prediction is that one: made without them) */
  r->test_rms = r->test_rms0 = NAN;
  if (ntest_rows) {
    r->test_rms = rms_rows(s, c.off, r->pred, r->ok, tmask);
    r->test_rms0 = rms_rows(s, c.off, r->pred0, r->ok0, tmask);
    for (int i = 0; i < s->nrow; i++) {
      if (!tmask[i]) continue;
      r->ok_cv[i] = r->ok[i];
      for (int v = 0; v < s->row[i].nv; v++) r->pred_cv[c.off[i] + v] = r->pred[c.off[i] + v];
    }
  }
  // cross-validation
  for (int f = 0; f < r->nfold; f++) {
    for (int i = 0; i < s->nrow; i++) active[i] = train[i] && r->fold_of_row[i] != f;
    c.active = active;
    double pf[FC_FIT_MAXP];
    optinfo fi;
    if (optimise(&c, pf, &fi, err, errsz)) {
      free(train);
      free(tmask);
      goto fail;
    }
    r->cv_polish_capped += fi.capped;
    if (s->progress) fc_progress("fit", 2 + f, nstage);
    residuals(&c, pf, res);
    int *sel = malloc(sizeof(int) * (size_t)s->nrow);
    for (int i = 0; i < s->nrow; i++) {
      sel[i] = r->fold_of_row[i] == f;
      if (!sel[i]) continue;
      r->ok_cv[i] = c.ok[i];
      for (int v = 0; v < s->row[i].nv; v++) r->pred_cv[c.off[i] + v] = c.pred[c.off[i] + v];
    }
    r->fold_rms[f] = rms_rows(s, c.off, r->pred_cv, r->ok_cv, sel);
    free(sel);
  }
  c.active = NULL;
  r->cv_rms = rms_rows(s, c.off, r->pred_cv, r->ok_cv, fitrows);
  {
    double k = np, n = r->nv_train;
    r->aicc = r->chi2_data + 2 * k + (n - k - 1 > 0 ? 2 * k * (k + 1) / (n - k - 1) : INFINITY);
  }
  free(train);
  free(tmask);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  r->seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  free(c.off);
  free(c.pred);
  free(c.ok);
  free(res);
  free(active);
  return 0;
fail:
  free(c.off);
  free(c.pred);
  free(c.ok);
  free(res);
  free(active);
  fc_fit_result_free(r);
  return -1;
}

void fc_fit_result_free(fc_fit_result *r) {
  free(r->pred0);
  free(r->pred);
  free(r->pred_cv);
  free(r->pred_se);
  free(r->ok0);
  free(r->ok);
  free(r->ok_cv);
  free(r->fold_of_row);
  r->pred0 = r->pred = r->pred_cv = r->pred_se = NULL;
  r->ok0 = r->ok = r->ok_cv = r->fold_of_row = NULL;
}
