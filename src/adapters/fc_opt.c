/* fc_opt.c: the NLopt adapter (fc_opt.h). NLopt's random numbers are global state: one global
 * minimisation at a time. */
#include "fc_opt.h"

#include <stdio.h>

#include <nlopt.h>

typedef struct { fc_opt_fn f; void *user; } wrap;

static double call(unsigned n, const double *x, double *grad, void *u) {
  (void)grad; /* a derivative-free algorithm */
  wrap *w = u;
  return w->f((int)n, x, w->user);
}

int fc_opt_global(int n, const double *lo, const double *hi, double *x, fc_opt_fn f, void *user, int maxeval,
                  unsigned long seed, double *fbest, char *err, unsigned long errsz) {
  int rc = 0;
#pragma omp critical(fc_nlopt)
  {
    nlopt_srand(seed);
    nlopt_opt o = nlopt_create(NLOPT_GN_CRS2_LM, (unsigned)n);
    wrap w = {f, user};
    if (!o) { snprintf(err, errsz, "NLopt: could not create the optimiser"); rc = -1; }
    else {
      nlopt_set_lower_bounds(o, lo);
      nlopt_set_upper_bounds(o, hi);
      nlopt_set_min_objective(o, call, &w);
      nlopt_set_maxeval(o, maxeval);
      nlopt_set_ftol_rel(o, 1e-10);
      double fx = 0;
      nlopt_result r = nlopt_optimize(o, x, &fx);
      if (r < 0) { snprintf(err, errsz, "NLopt CRS2-LM failed (code %d)", (int)r); rc = -1; }
      *fbest = fx;
      nlopt_destroy(o);
    }
  }
  return rc;
}
