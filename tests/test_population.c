/* test_population.c: the Sobol indices against functions whose indices are known (Ishigami's,
 * a linear model's), and the population run: the same tables on one thread and on two, the
 * distributions' quantiles, and a bad file refused with its line. */
#include "fc_test.h"

#include "fc_population.h"
#include "fc_sobol.h"

static double ishigami(const double *x) {
  const double a = 7, b = 0.1;
  return sin(x[0]) + a * sin(x[1]) * sin(x[1]) + b * pow(x[2], 4) * sin(x[0]);
}

/* the Ishigami function (a = 7, b = 0.1, inputs uniform on [-pi, pi]): every analytic first-order
   and total index inside its bootstrap interval, and the estimates within 0.03 of it */
static void test_sobol_ishigami(void **unused) {
  (void)unused;
  const int n = 4096, k = 3;
  double *u = malloc(sizeof(double) * (size_t)n * (k + 2) * k), *f = malloc(sizeof(double) * (size_t)n * (k + 2));
  fc_saltelli_design(n, k, 7, u);
  for (int i = 0; i < n * (k + 2); i++) {
    double x[3];
    for (int c = 0; c < 3; c++) x[c] = -M_PI + 2 * M_PI * u[(size_t)i * k + c];
    f[i] = ishigami(x);
  }
  fc_sobol_result r;
  assert_int_equal(fc_sobol_indices(n, k, f, 300, 7, &r), 0);
  const double a = 7, b = 0.1, p4 = pow(M_PI, 4), p8 = pow(M_PI, 8);
  const double V = a * a / 8 + b * p4 / 5 + b * b * p8 / 18 + 0.5;
  const double V1 = 0.5 * pow(1 + b * p4 / 5, 2), V2 = a * a / 8, V13 = 8 * b * b * p8 / 225;
  const double S[3] = {V1 / V, V2 / V, 0}, ST[3] = {(V1 + V13) / V, V2 / V, V13 / V};
  assert_float_equal(r.var, V, 0.03 * V);
  for (int i = 0; i < 3; i++) {
    if (!(S[i] >= r.s1_lo[i] - 1e-3 && S[i] <= r.s1_hi[i] + 1e-3)) fail_msg("S%d = %.4f outside [%.4f, %.4f]", i + 1, S[i], r.s1_lo[i], r.s1_hi[i]);
    if (!(ST[i] >= r.st_lo[i] - 1e-3 && ST[i] <= r.st_hi[i] + 1e-3)) fail_msg("ST%d = %.4f outside [%.4f, %.4f]", i + 1, ST[i], r.st_lo[i], r.st_hi[i]);
    assert_float_equal(r.s1[i], S[i], 0.03);
    assert_float_equal(r.st[i], ST[i], 0.03);
  }
  /* a value missing (NAN) leaves its row out, and nothing else */
  f[5] = NAN;
  assert_int_equal(fc_sobol_indices(n, k, f, 0, 7, &r), 0);
  assert_int_equal(r.n_used, n - 1);
  free(u); free(f);
}

/* f = sum a_i x_i, x_i uniform on [0, 1): S_i = ST_i = a_i^2 / sum a_j^2 */
static void test_sobol_linear(void **unused) {
  (void)unused;
  const int n = 2048, k = 4;
  const double c[4] = {1, 2, 0.5, 0};
  double *u = malloc(sizeof(double) * (size_t)n * (k + 2) * k), *f = malloc(sizeof(double) * (size_t)n * (k + 2));
  fc_saltelli_design(n, k, 1, u);
  for (int i = 0; i < n * (k + 2); i++) { f[i] = 0; for (int j = 0; j < k; j++) f[i] += c[j] * u[(size_t)i * k + j]; }
  fc_sobol_result r;
  assert_int_equal(fc_sobol_indices(n, k, f, 200, 1, &r), 0);
  double sum = 0;
  for (int j = 0; j < k; j++) sum += c[j] * c[j];
  for (int j = 0; j < k; j++) {
    double e = c[j] * c[j] / sum;
    assert_float_equal(r.s1[j], e, 0.01);
    assert_float_equal(r.st[j], e, 0.01);
    assert_true(e >= r.s1_lo[j] - 1e-3 && e <= r.s1_hi[j] + 1e-3);
  }
  assert_float_equal(r.st[3], 0, 1e-12); /* an input the model does not use */
  free(u); free(f);
}

static void test_dist_quantiles(void **unused) {
  (void)unused;
  fc_dist u = {FC_DIST_UNIFORM, 2, 6, 2, 6}, nrm = {FC_DIST_NORMAL, 10, 2, -INFINITY, INFINITY}, tr = {FC_DIST_NORMAL, 10, 2, 9, 11},
          ln = {FC_DIST_LOGNORMAL, 5, 0.3, -INFINITY, INFINITY};
  assert_float_equal(fc_dist_quantile(&u, 0.25), 3, 1e-12);
  assert_float_equal(fc_dist_quantile(&nrm, 0.5), 10, 1e-9);
  assert_float_equal(fc_dist_quantile(&nrm, 0.975), 10 + 2 * 1.959964, 1e-4);
  for (double q = 0; q < 1; q += 0.05) { double x = fc_dist_quantile(&tr, q); assert_true(x >= 9 && x <= 11); }
  assert_float_equal(fc_dist_quantile(&ln, 0.5), 5, 1e-9);
}

static const char *POP =
    "[population]\nname = t\nmodel = human\nfingers = 24\nseed = 5\n"
    "[param P.mcp]\ndist = uniform 10..14\n[param ED.fmax]\ndist = lognormal 88 0.2\n"
    "[output palmar]\nkind = maxforce\ndirection = palmar\nposture = flexed\ndefinition = static\n"
    "[output slope]\nkind = coupling_slope\n[require]\npalmar = 4\n[sobol]\nsamples = 16\nbootstrap = 20\n";

/* the same tables on one thread and on two (byte for byte, the provenance's command line apart),
   and from three shards merged; every finger converges; a bad file, a missing or repeated shard
   exits 2 naming what is wrong, and writes nothing */
static void test_population_threads_and_errors(void **unused) {
  (void)unused;
  char d[128], p[300], a1[1200], a2[1200];
  fc_tmpdir(d, sizeof d, "population", "pop");
  mkdir(d, 0777);
  snprintf(p, sizeof p, "%s/p.ini", d);
  fc_write_file(p, POP);
  snprintf(a1, sizeof a1, "population %s --out %s/t1 --threads 1", p, d);
  snprintf(a2, sizeof a2, "population %s --out %s/t2 --threads 2", p, d);
  assert_int_equal(fc_run_cli(a1, "/dev/null", "/tmp/fc_pop_err.txt"), 0);
  assert_int_equal(fc_run_cli(a2, "/dev/null", "/tmp/fc_pop_err.txt"), 0);
  static const char *files[] = {"fingers.csv", "percentiles.csv", "sobol.csv"};
  for (int i = 0; i < 3; i++) {
    char c[900];
    /* byte for byte but the provenance's command line */
    snprintf(c, sizeof c, "cmp -s <(grep -v '^# command' %s/t1/%s) <(grep -v '^# command' %s/t2/%s)", d, files[i], d, files[i]);
    char sh[1000];
    snprintf(sh, sizeof sh, "bash -c \"%s\"", c);
    if (system(sh) != 0) fail_msg("%s differs between one thread and two", files[i]);
  }
  snprintf(p, sizeof p, "%s/t1/percentiles.csv", d);
  assert_true(fc_file_has(p, "palmar,24,24,"));
  /* three shards (--shard I/3), merged in any order: the whole run's tables, byte for byte but
     the provenance */
  for (int i = 0; i < 3; i++) {
    snprintf(a1, sizeof a1, "population %s/p.ini --out %s/s%d --shard %d/3", d, d, i, i);
    assert_int_equal(fc_run_cli(a1, "/dev/null", "/tmp/fc_pop_err.txt"), 0);
  }
  snprintf(a1, sizeof a1, "merge %s/p.ini %s/s2 %s/s0 %s/s1 --out %s/m", d, d, d, d, d);
  assert_int_equal(fc_run_cli(a1, "/dev/null", "/tmp/fc_pop_err.txt"), 0);
  for (int i = 0; i < 3; i++) {
    char sh[1200];
    snprintf(sh, sizeof sh, "bash -c \"cmp -s <(grep -v '^#' %s/t1/%s) <(grep -v '^#' %s/m/%s)\"", d, files[i], d, files[i]);
    if (system(sh) != 0) fail_msg("%s: the merged shards differ from the whole run", files[i]);
  }
  /* a shard missing, or one given twice: refused */
  snprintf(a1, sizeof a1, "merge %s/p.ini %s/s0 %s/s2 --out %s/m2", d, d, d, d);
  assert_int_equal(fc_run_cli(a1, "/dev/null", "/tmp/fc_pop_err.txt"), 2);
  assert_true(fc_file_has("/tmp/fc_pop_err.txt", "do not cover the fingers once each"));
  snprintf(a1, sizeof a1, "merge %s/p.ini %s/s0 %s/s1 %s/s1 %s/s2 --out %s/m2", d, d, d, d, d, d);
  assert_int_equal(fc_run_cli(a1, "/dev/null", "/tmp/fc_pop_err.txt"), 2);
  snprintf(p, sizeof p, "%s/m2", d);
  assert_false(fc_exists(p));
  snprintf(p, sizeof p, "%s/t1/report.md", d);
  assert_true(fc_file_has(p, "## Global sensitivity"));
  /* bad files */
  static const struct { const char *body, *must; } bad[] = {
      {"[population]\nfingers = 0\n", "p.ini:2: [population] fingers = 0"},
      {"[population]\n[param P.mcp]\ndist = uniform 14..10\n[output x]\nkind = coupling_slope\n", "p.ini:3: [param P.mcp] dist"},
      {"[population]\n[param P.nope]\ndist = uniform 1..2\n[output x]\nkind = coupling_slope\n", "p.ini:3: [param P.nope]"},
      {"[population]\n[param P.mcp]\ndist = uniform 10..14\n[output x]\nkind = maxforce\n", "[output x]: a maxforce output needs direction"},
      {"[population]\n[param P.mcp]\ndist = uniform 10..14\n[output x]\nkind = coupling_slope\n[require]\ny = 3\n", "[require] y: not an output"},
  };
  for (int i = 0; i < FC_N(bad); i++) {
    snprintf(p, sizeof p, "%s/p.ini", d);
    fc_write_file(p, bad[i].body);
    snprintf(a1, sizeof a1, "population %s --out %s/bad", p, d);
    int rc = fc_run_cli(a1, "/dev/null", "/tmp/fc_pop_err.txt");
    if (rc != 2 || !fc_file_has("/tmp/fc_pop_err.txt", bad[i].must)) fail_msg("bad file %d: exit %d, expected 2 and '%s'", i, rc, bad[i].must);
    snprintf(p, sizeof p, "%s/bad", d);
    assert_false(fc_exists(p));
  }
  fc_rmdir(d);
}

int test_population_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_sobol_ishigami),
      cmocka_unit_test(test_sobol_linear),
      cmocka_unit_test(test_dist_quantiles),
      cmocka_unit_test(test_population_threads_and_errors),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("populations and global sensitivity", t, NULL, NULL);
}
