/* sweep: the solver's robustness over random loadings.
 *
 * Each case is a model (human, brook), a contact (none, pin, weld), a start posture drawn
 * uniformly inside the range of motion (the ab-ad angle inside its flexion-dependent limit, every
 * angle rounded to 1e-3 degrees so that the printed command line is the case) and every tendon's
 * input drawn at random: pull U(0,15) mm, soft, hard, weight U(0,100) N or free, each kind with
 * probability 1/5 (values printed to 1e-4 and read back, so the printed command line is the case).
 * The cases come from one seeded generator, in a fixed
 * order, so a sweep is the same on every machine.
 *
 * Every case is solved as `fingercap solve` would solve it; the sweep prints, per model and
 * contact, the share that converged and the median, 99th percentile and largest time of a solve,
 * and lists every case that did not converge with its status, residuals, iterations and the
 * command line that repeats it.
 *
 *   sweep [--cases N] [--seed S] [--min-pct P] [--max-ms T] [--slow T] [--bench] [--quiet]
 *
 * --slow T lists every converged case that took longer than T ms.
 *
 * Exit status 0 when every (model, contact) group converged in at least P % of its cases
 * (default 99.9) and, with --max-ms, no case took longer than T ms; 1 otherwise. --bench prints
 * the two benchmark lines (sweep_converged_pct, sweep_p99_ms) only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_rng.h>

#include "fc_model.h"
#include "fc_posture.h"
#include "fc_solve.h"

static const double DEG = M_PI / 180.0;

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static double round_to(double x, double q) { return q * nearbyint(x / q); }

typedef struct {
  int n, ok;
  double *ms;
} group;

int main(int argc, char **argv) {
  fc_gsl_errors_returned();
  long cases = 20000;
  unsigned long seed = 1;
  double min_pct = 99.9, max_ms = 0, slow_ms = 0;
  int bench = 0, quiet = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--bench")) bench = 1;
    else if (!strcmp(a, "--quiet")) quiet = 1;
    else if (i + 1 < argc && !strcmp(a, "--cases")) cases = atol(argv[++i]);
    else if (i + 1 < argc && !strcmp(a, "--seed")) seed = strtoul(argv[++i], NULL, 10);
    else if (i + 1 < argc && !strcmp(a, "--min-pct")) min_pct = atof(argv[++i]);
    else if (i + 1 < argc && !strcmp(a, "--max-ms")) max_ms = atof(argv[++i]);
    else if (i + 1 < argc && !strcmp(a, "--slow")) slow_ms = atof(argv[++i]);
    else {
      fprintf(stderr, "sweep: unknown argument %s\n", a);
      return 2;
    }
  }
  if (cases < 1) {
    fprintf(stderr, "sweep: --cases must be >= 1\n");
    return 2;
  }
  static const char *models[] = {"human", "brook"};
  static const char *contacts[] = {"none", "pin", "weld"};
  fc_model mod[2];
  for (int k = 0; k < 2; k++)
    if (fc_model_builtin(&mod[k], models[k])) {
      fprintf(stderr, "sweep: cannot build model %s\n", models[k]);
      return 2;
    }
  group g[2][3];
  for (int k = 0; k < 2; k++)
    for (int c = 0; c < 3; c++) {
      g[k][c].n = g[k][c].ok = 0;
      g[k][c].ms = malloc(sizeof(double) * (size_t)cases);
    }
  double *all = malloc(sizeof(double) * (size_t)cases);
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, seed);
  long failed = 0;
  double slowest = 0;
  for (long i = 0; i < cases; i++) {
    int k = (int)gsl_rng_uniform_int(r, 2), c = (int)gsl_rng_uniform_int(r, 3);
    const fc_model *m = &mod[k];
    fc_load ld;
    fc_load_init(m, &ld);
    double q[FC_NJ];
    for (int j = 0; j < FC_NJ; j++) q[j] = m->qmin[j] + gsl_rng_uniform(r) * (m->qmax[j] - m->qmin[j]);
    if (m->ab_coupling) {
      double lim = fc_ab_limit(m, q[FC_MCP]);
      q[FC_AB] = -lim + gsl_rng_uniform(r) * 2 * lim;
    }
    /* the case is its command line: every number is printed, and read back as the command line
       reads it (fingercap's parsers), so that the line repeats the case to the last bit */
    char cmd[1024], post[128];
    int o = snprintf(cmd, sizeof cmd, "fingercap solve%s%s --from ", k ? " --model " : "", k ? models[k] : "");
    if (m->ab_coupling) {
      double lim = floor(fc_ab_limit(m, round_to(q[FC_MCP] / DEG, 1e-3) * DEG) / DEG * 1e3) / 1e3;
      if (fabs(q[FC_AB] / DEG) > lim) q[FC_AB] = copysign(lim, q[FC_AB]) * DEG;
    }
    int op = 0;
    for (int j = 0; j < FC_NJ; j++) {
      double d = round_to(q[j] / DEG, 1e-3);
      while (d * DEG < m->qmin[j]) d += 1e-3; /* rounding must not leave the range */
      while (d * DEG > m->qmax[j]) d -= 1e-3;
      op += snprintf(post + op, sizeof post - (size_t)op, "%s%.3f", j ? "," : "", d);
    }
    char err[512];
    if (fc_posture_parse(m, post, ld.q_ref, err, sizeof err)) {
      fprintf(stderr, "sweep: case %ld: %s\n", i, err);
      return 2;
    }
    o += snprintf(cmd + o, sizeof cmd - (size_t)o, "%s", post);
    if (c) {
      ld.contact = c == 1 ? FC_CONTACT_PIN : FC_CONTACT_WELD;
      memcpy(ld.q_rest, ld.q_ref, sizeof ld.q_rest);
      o += snprintf(cmd + o, sizeof cmd - (size_t)o, " --contact %s", contacts[c]);
    }
    for (int t = 0; t < m->nt; t++) {
      char spec[64];
      switch (gsl_rng_uniform_int(r, 5)) {
      case 0: snprintf(spec, sizeof spec, "pull:%.4f", 15 * gsl_rng_uniform(r)); break;
      case 1: snprintf(spec, sizeof spec, "soft"); break;
      case 2: snprintf(spec, sizeof spec, "hard"); break;
      case 3: snprintf(spec, sizeof spec, "weight:%.4f", 100 * gsl_rng_uniform(r)); break;
      default: snprintf(spec, sizeof spec, "free"); break;
      }
      if (fc_input_parse(spec, &ld.in[t], err, sizeof err)) {
        fprintf(stderr, "sweep: case %ld: %s\n", i, err);
        return 2;
      }
      o += snprintf(cmd + o, sizeof cmd - (size_t)o, " %s=%s", m->tname[t], spec);
    }
    fc_load_prepare(m, &ld);
    fc_state st;
    double t0 = now_ms();
    int s = fc_solve(m, &ld, 0, &st);
    double dt = now_ms() - t0;
    group *gr = &g[k][c];
    gr->ms[gr->n++] = dt;
    all[i] = dt;
    if (dt > slowest) slowest = dt;
    if (s == FC_CONVERGED) {
      gr->ok++;
      if (slow_ms > 0 && dt > slow_ms && !bench)
        printf("SLOW %s: %.2f ms, %d iterations, %d steps\n  %s\n", models[k], dt, st.info.iterations, st.info.steps,
               cmd);
    } else {
      failed++;
      if (!bench && !quiet)
        printf("FAIL %s: %s after %d iterations, %d steps (residual %.3g N mm, %.3g N), %.2f ms\n  %s\n", models[k],
               fc_solve_status_str(s), st.info.iterations, st.info.steps, st.info.residual_joint, st.info.residual_node,
               dt, cmd);
    }
  }
  int bad = 0;
  if (!bench)
    printf("%-6s %-5s %7s %9s %9s %9s %9s\n", "model", "contact", "cases", "converged", "median_ms", "p99_ms",
           "max_ms");
  for (int k = 0; k < 2; k++)
    for (int c = 0; c < 3; c++) {
      group *gr = &g[k][c];
      if (!gr->n) continue;
      qsort(gr->ms, (size_t)gr->n, sizeof(double), cmp_double);
      double pct = 100.0 * gr->ok / gr->n;
      if (pct < min_pct) bad = 1;
      if (!bench)
        printf("%-6s %-7s %5d %8.2f%% %9.3f %9.3f %9.3f\n", models[k], contacts[c], gr->n, pct, gr->ms[gr->n / 2],
               gr->ms[(int)(0.99 * (gr->n - 1))], gr->ms[gr->n - 1]);
    }
  qsort(all, (size_t)cases, sizeof(double), cmp_double);
  double p99 = all[(long)(0.99 * (double)(cases - 1))];
  if (max_ms > 0 && slowest > max_ms) bad = 1;
  if (bench) {
    printf("bench: sweep_converged_pct %.3f (%ld cases, seed %lu; target >= 99.9 in every model and contact)\n",
           100.0 * (double)(cases - failed) / (double)cases, cases, seed);
    printf("bench: sweep_p99_ms %.3f (largest %.3f; target: no case over 50 ms)\n", p99, slowest);
  } else {
    printf("all    %-7s %5ld %8.3f%% %9.3f %9.3f %9.3f\n", "", cases, 100.0 * (double)(cases - failed) / (double)cases,
           all[cases / 2], p99, slowest);
    printf("seed %lu: %ld of %ld cases did not converge\n", seed, failed, cases);
  }
  for (int k = 0; k < 2; k++) {
    for (int c = 0; c < 3; c++) free(g[k][c].ms);
    fc_model_free(&mod[k]);
  }
  free(all);
  gsl_rng_free(r);
  return bad;
}
