/* fc_opt.c: the NLopt adapter (fc_opt.h). NLopt's random numbers are global state: one global
 * minimisation at a time. */
#include "fc_opt.h"

#include <stdio.h>

#include <nlopt.h>

typedef struct {
  fc_opt_fn f;
  void *user;
  int n;
} wrap; /* n: the evaluations made */

static double call(unsigned n, const double *x, double *grad, void *u) {
  (void)grad; /* a derivative-free algorithm */
  wrap *w = u;
  w->n++;
  return w->f((int)n, x, w->user);
}

int fc_opt_global(int n, const double *lo, const double *hi, double *x, fc_opt_fn f, void *user, int maxeval,
                  unsigned long seed, double *fbest, char *err, unsigned long errsz) {
  int rc = 0;
#pragma omp critical(fc_nlopt)
  {
    nlopt_srand(seed);
    nlopt_opt o = nlopt_create(NLOPT_GN_CRS2_LM, (unsigned)n);
    wrap w = {f, user, 0};
    if (!o) {
      snprintf(err, errsz, "NLopt: could not create the optimiser");
      rc = -1;
    } else {
      nlopt_set_lower_bounds(o, lo);
      nlopt_set_upper_bounds(o, hi);
      nlopt_set_min_objective(o, call, &w);
      nlopt_set_maxeval(o, maxeval);
      nlopt_set_ftol_rel(o, 1e-10);
      double fx = 0;
      nlopt_result r = nlopt_optimize(o, x, &fx);
      if (r < 0) {
        snprintf(err, errsz, "NLopt CRS2-LM failed (code %d)", (int)r);
        rc = -1;
      }
      *fbest = fx;
      nlopt_destroy(o);
    }
  }
  return rc;
}

static const char *reason(nlopt_result r) {
  switch (r) {
  case NLOPT_SUCCESS: return "success";
  case NLOPT_STOPVAL_REACHED: return "stopval";
  case NLOPT_FTOL_REACHED: return "ftol";
  case NLOPT_XTOL_REACHED: return "xtol";
  case NLOPT_MAXEVAL_REACHED: return "maxeval";
  case NLOPT_MAXTIME_REACHED: return "maxtime";
  default: return "failure";
  }
}

int fc_opt_local(int n, const double *lo, const double *hi, const double *step, double *x, fc_opt_fn f, void *user,
                 int maxeval, double ftol_abs, double *fbest, int *evals, const char **why, char *err,
                 unsigned long errsz) {
  int rc = 0;
  nlopt_opt o = nlopt_create(NLOPT_LN_SBPLX, (unsigned)n);
  wrap w = {f, user, 0};
  *why = "failure";
  if (!o) {
    snprintf(err, errsz, "NLopt: could not create the optimiser");
    return -1;
  }
  nlopt_set_lower_bounds(o, lo);
  nlopt_set_upper_bounds(o, hi);
  nlopt_set_min_objective(o, call, &w);
  nlopt_set_initial_step(o, step);
  nlopt_set_maxeval(o, maxeval);
  nlopt_set_ftol_abs(o, ftol_abs);
  double fx = 0;
  nlopt_result r = nlopt_optimize(o, x, &fx);
  *why = reason(r);
  if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED) {
    snprintf(err, errsz, "NLopt Sbplx failed (code %d)", (int)r);
    rc = -1;
  }
  *fbest = fx;
  *evals = w.n;
  nlopt_destroy(o);
  return rc;
}
