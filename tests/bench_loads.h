/* bench_loads.h: the solver benchmark's workloads, shared by tests/bench.c (times) and
 * tests/bench_instr.c (instruction counts), so that both measure the same solves. */
#ifndef FC_BENCH_LOADS_H
#define FC_BENCH_LOADS_H

#include <stdio.h>

#include <gsl/gsl_rng.h>

#include "fc_fit.h"
#include "fc_solve.h"

/* n seeded random tension inputs on model m: each tendon a hanging weight 0..its maximal force */
static inline void bench_loads(const fc_model *m, unsigned long seed, int n, fc_load *loads) {
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, seed);
  for (int i = 0; i < n; i++) {
    fc_load_init(m, &loads[i]);
    for (int t = 0; t < m->nt; t++) {
      loads[i].in[t].kind = FC_IN_WEIGHT;
      loads[i].in[t].value = m->fmax[t] * gsl_rng_uniform(rng);
    }
  }
  gsl_rng_free(rng);
}

/* a path from loads[0]: each load a small step from the last (every weight moved by up to 1 % of
   its tendon's maximal force), as a slider or a continuation gives */
static inline void bench_path(const fc_model *m, unsigned long seed, int n, const fc_load *loads, fc_load *path) {
  gsl_rng *pr = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(pr, seed + 1);
  path[0] = loads[0];
  for (int i = 1; i < n; i++) {
    path[i] = path[i - 1];
    for (int t = 0; t < m->nt; t++) {
      double v = path[i].in[t].value + 0.01 * m->fmax[t] * (2 * gsl_rng_uniform(pr) - 1);
      path[i].in[t].value = v < 0 ? 0 : v > m->fmax[t] ? m->fmax[t] : v;
    }
  }
  gsl_rng_free(pr);
}

/* a neighbouring finger nb (to be freed) and the same inputs on it: a population member with five
   parameters one or two tenths off m's (two moment arms, three joint stiffnesses); 0, or -1 */
static inline int bench_neighbour(const fc_model *m, int n, const fc_load *loads, fc_model *nb, fc_load *nl) {
  static const char *names[5] = {"P.mcp", "IP.mcp", "joint.mcp.K", "joint.pip.K", "joint.dip.K"};
  static const double scale[5] = {1.1, 0.9, 0.8, 1.3, 1.2};
  fc_fitpar par[5];
  double x[5];
  char err[256];
  for (int k = 0; k < 5; k++) {
    if (fc_fit_par_resolve(m, names[k], &par[k], err, sizeof err)) {
      fprintf(stderr, "bench: %s\n", err);
      return -1;
    }
    x[k] = par[k].base * scale[k];
  }
  if (fc_fit_par_member(m, par, 5, x, nb, err, sizeof err)) {
    fprintf(stderr, "bench: %s\n", err);
    return -1;
  }
  for (int i = 0; i < n; i++) {
    fc_load_init(nb, &nl[i]);
    for (int t = 0; t < nb->nt; t++) nl[i].in[t] = loads[i].in[t];
  }
  return 0;
}

/* the six parameters whose sensitivities the benchmark times */
static const char *const bench_sens_params[6] = {"P.mcp", "P.pip",       "E2.K",
                                                 "EP3.K", "joint.pip.K", "joint.mcp.rest_deg"};

#endif
