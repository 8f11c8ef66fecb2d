/* bench_instr.c: the solver's workloads of tests/bench.c, for counting their instructions
 * (tests/bench_instr.sh runs each under valgrind's callgrind, collecting inside the function that
 * solves only): a count of instructions is the same from run to run on a shared machine, where
 * times of the same binary differ by up to 1.7x.
 *   bench_instr cold        fc_solve from rest, the bench's 1000 seeded random tension loads (a)
 *   bench_instr far         fc_solve_warm from the previous load's solution (b)
 *   bench_instr path        fc_solve_warm along a path of 1 % steps of every weight (b2)
 *   bench_instr neighbour   fc_solve_warm on a neighbouring finger from the human solution (b3)
 *   bench_instr sens        fc_sens_state, six parameters, on the first 200 loads' solutions
 * Prints "solves N" and the mean Newton iterations (sens: "states N"). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "fc_fit.h"
#include "fc_sens.h"
#include "fc_solve.h"

enum { N = 1000 };

int main(int argc, char **argv) {
  const char *mode = argc > 1 ? argv[1] : "cold";
  fc_gsl_errors_returned();
  fc_model m;
  fc_model_builtin(&m, "human");
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 1); /* the bench's seed and draws */
  static fc_load loads[N], other[N];
  static fc_state st[N];
  for (int i = 0; i < N; i++) {
    fc_load_init(&m, &loads[i]);
    for (int t = 0; t < m.nt; t++) { loads[i].in[t].kind = FC_IN_WEIGHT; loads[i].in[t].value = m.fmax[t] * gsl_rng_uniform(rng); }
  }
  gsl_rng_free(rng);
  long iters = 0;
  char err[256];
  if (!strcmp(mode, "cold")) {
    for (int i = 0; i < N; i++) { fc_solve(&m, &loads[i], 0, &st[i]); iters += st[i].info.iterations; }
    printf("solves %d, %.2f iterations\n", N, (double)iters / N);
    return 0;
  }
  /* the other modes start from solutions: made outside fc_solve_warm, so not counted */
  for (int i = 0; i < N; i++) fc_solve(&m, &loads[i], 0, &st[i]);
  if (!strcmp(mode, "far")) {
    fc_state w = st[0];
    for (int i = 0; i < N; i++) { fc_solve_warm(&m, &loads[i], &w); iters += w.info.iterations; }
  } else if (!strcmp(mode, "path")) {
    gsl_rng *pr = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(pr, 2); /* the bench's path: its seed + 1 */
    other[0] = loads[0];
    for (int i = 1; i < N; i++) {
      other[i] = other[i - 1];
      for (int t = 0; t < m.nt; t++) {
        double v = other[i].in[t].value + 0.01 * m.fmax[t] * (2 * gsl_rng_uniform(pr) - 1);
        other[i].in[t].value = v < 0 ? 0 : v > m.fmax[t] ? m.fmax[t] : v;
      }
    }
    gsl_rng_free(pr);
    fc_state w = st[0];
    for (int i = 0; i < N; i++) { fc_solve_warm(&m, &other[i], &w); iters += w.info.iterations; }
  } else if (!strcmp(mode, "neighbour")) {
    static const char *names[5] = {"P.mcp", "IP.mcp", "joint.mcp.K", "joint.pip.K", "joint.dip.K"};
    static const double scale[5] = {1.1, 0.9, 0.8, 1.3, 1.2}; /* the bench's neighbour */
    fc_fitpar par[5];
    double x[5];
    for (int k = 0; k < 5; k++) {
      if (fc_fitpar_resolve(&m, names[k], &par[k], err, sizeof err)) { fprintf(stderr, "bench_instr: %s\n", err); return 1; }
      x[k] = par[k].base * scale[k];
    }
    fc_model nb;
    if (fc_fitpar_member(&m, par, 5, x, &nb, err, sizeof err)) { fprintf(stderr, "bench_instr: %s\n", err); return 1; }
    for (int i = 0; i < N; i++) {
      fc_load_init(&nb, &other[i]);
      for (int t = 0; t < nb.nt; t++) other[i].in[t] = loads[i].in[t];
    }
    for (int i = 0; i < N; i++) { fc_state w = st[i]; fc_solve_warm(&nb, &other[i], &w); iters += w.info.iterations; }
    fc_model_free(&nb);
  } else if (!strcmp(mode, "sens")) {
    const char *pn[6] = {"P.mcp", "P.pip", "E2.K", "EP3.K", "joint.pip.K", "joint.mcp.rest_deg"}; /* the bench's */
    fc_fitpar par[6];
    memset(par, 0, sizeof par);
    for (int k = 0; k < 6; k++) if (fc_fitpar_resolve(&m, pn[k], &par[k], err, sizeof err)) { fprintf(stderr, "bench_instr: %s\n", err); return 1; }
    fc_sens_ws *ws = fc_sens_alloc(&m);
    static fc_sens sv;
    for (int i = 0; i < 200; i++) fc_sens_state(ws, &loads[i], 0, &st[i], par, 6, &sv, err, sizeof err);
    fc_sens_free(ws);
    printf("states 200\n");
    return 0;
  } else {
    fprintf(stderr, "bench_instr: mode '%s': expected cold, far, path, neighbour or sens\n", mode);
    return 2;
  }
  printf("solves %d, %.2f iterations\n", N, (double)iters / N);
  return 0;
}
