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

#include "fc_fit.h"
#include "fc_sens.h"
#include "fc_solve.h"

#include "bench_loads.h"

enum { N = 1000 };

int main(int argc, char **argv) {
  const char *mode = argc > 1 ? argv[1] : "cold";
  fc_gsl_errors_returned();
  fc_model m;
  fc_model_builtin(&m, "human");
  static fc_load loads[N], other[N];
  static fc_state st[N];
  bench_loads(&m, 1, N, loads); /* the bench's seed */
  long iters = 0;
  char err[256];
  if (!strcmp(mode, "cold")) {
    for (int i = 0; i < N; i++) {
      fc_solve(&m, &loads[i], 0, &st[i]);
      iters += st[i].info.iterations;
    }
    printf("solves %d, %.2f iterations\n", N, (double)iters / N);
    return 0;
  }
  /* the other modes start from solutions: made outside fc_solve_warm, so not counted */
  for (int i = 0; i < N; i++) fc_solve(&m, &loads[i], 0, &st[i]);
  if (!strcmp(mode, "far")) {
    fc_state w = st[0];
    for (int i = 0; i < N; i++) {
      fc_solve_warm(&m, &loads[i], &w);
      iters += w.info.iterations;
    }
  } else if (!strcmp(mode, "path")) {
    bench_path(&m, 1, N, loads, other);
    fc_state w = st[0];
    for (int i = 0; i < N; i++) {
      fc_solve_warm(&m, &other[i], &w);
      iters += w.info.iterations;
    }
  } else if (!strcmp(mode, "neighbour")) {
    fc_model nb;
    if (bench_neighbour(&m, N, loads, &nb, other)) return 1;
    for (int i = 0; i < N; i++) {
      fc_state w = st[i];
      fc_solve_warm(&nb, &other[i], &w);
      iters += w.info.iterations;
    }
    fc_model_free(&nb);
  } else if (!strcmp(mode, "sens")) {
    fc_fitpar par[6];
    memset(par, 0, sizeof par);
    for (int k = 0; k < 6; k++)
      if (fc_fit_par_resolve(&m, bench_sens_params[k], &par[k], err, sizeof err)) {
        fprintf(stderr, "bench_instr: %s\n", err);
        return 1;
      }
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
