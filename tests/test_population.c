/* test_population.c: the Sobol indices against functions whose indices are known (Ishigami's,
 * a linear model's), and the population run: the same tables on one thread and on two, the
 * distributions' quantiles, and a bad file refused with its line. */
#include "fc_test.h"

#include "fc_design.h"
#include "fc_fit.h"
#include "fc_forces.h"
#include "fc_population.h"
#include "fc_reach.h"
#include "fc_sample.h"
#include "fc_solve.h"

#include <time.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>

/* a scratch folder of the test (d) holding one file (p) with the text */
static void scratch_with(char *d, size_t dn, char *p, size_t pn, const char *tag, const char *file, const char *text) {
  fc_tmpdir(d, dn, "population", tag);
  mkdir(d, 0777);
  snprintf(p, pn, "%s/%s", d, file);
  fc_write_file(p, text);
}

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
  fc_sample_saltelli_design(n, k, 7, u);
  for (int i = 0; i < n * (k + 2); i++) {
    double x[3];
    for (int c = 0; c < 3; c++) x[c] = -M_PI + 2 * M_PI * u[(size_t)i * k + c];
    f[i] = ishigami(x);
  }
  fc_sobol_result r;
  assert_int_equal(fc_sample_sobol_indices(n, k, f, 300, 7, &r), 0);
  const double a = 7, b = 0.1, p4 = pow(M_PI, 4), p8 = pow(M_PI, 8);
  const double V = a * a / 8 + b * p4 / 5 + b * b * p8 / 18 + 0.5;
  const double V1 = 0.5 * pow(1 + b * p4 / 5, 2), V2 = a * a / 8, V13 = 8 * b * b * p8 / 225;
  const double S[3] = {V1 / V, V2 / V, 0}, ST[3] = {(V1 + V13) / V, V2 / V, V13 / V};
  assert_float_equal(r.var, V, 0.03 * V);
  for (int i = 0; i < 3; i++) {
    if (!(S[i] >= r.s1_lo[i] - 1e-3 && S[i] <= r.s1_hi[i] + 1e-3))
      fail_msg("S%d = %.4f outside [%.4f, %.4f]", i + 1, S[i], r.s1_lo[i], r.s1_hi[i]);
    if (!(ST[i] >= r.st_lo[i] - 1e-3 && ST[i] <= r.st_hi[i] + 1e-3))
      fail_msg("ST%d = %.4f outside [%.4f, %.4f]", i + 1, ST[i], r.st_lo[i], r.st_hi[i]);
    assert_float_equal(r.s1[i], S[i], 0.03);
    assert_float_equal(r.st[i], ST[i], 0.03);
  }
  /* a value missing (NAN) leaves its row out, and nothing else */
  f[5] = NAN;
  assert_int_equal(fc_sample_sobol_indices(n, k, f, 0, 7, &r), 0);
  assert_int_equal(r.n_used, n - 1);
  free(u);
  free(f);
}

/* f = sum a_i x_i, x_i uniform on [0, 1): S_i = ST_i = a_i^2 / sum a_j^2, an unused input's exactly 0 */
static void test_sobol_linear(void **unused) {
  (void)unused;
  const int n = 2048, k = 4;
  const double c[4] = {1, 2, 0.5, 0};
  double *u = malloc(sizeof(double) * (size_t)n * (k + 2) * k), *f = malloc(sizeof(double) * (size_t)n * (k + 2));
  fc_sample_saltelli_design(n, k, 1, u);
  for (int i = 0; i < n * (k + 2); i++) {
    f[i] = 0;
    for (int j = 0; j < k; j++) f[i] += c[j] * u[(size_t)i * k + j];
  }
  fc_sobol_result r;
  assert_int_equal(fc_sample_sobol_indices(n, k, f, 200, 1, &r), 0);
  double sum = 0;
  for (int j = 0; j < k; j++) sum += c[j] * c[j];
  for (int j = 0; j < k; j++) {
    double e = c[j] * c[j] / sum;
    assert_float_equal(r.s1[j], e, 0.01);
    assert_float_equal(r.st[j], e, 0.01);
    assert_true(e >= r.s1_lo[j] - 1e-3 && e <= r.s1_hi[j] + 1e-3);
  }
  /* an input the model does not use: both indices and their intervals 0 (Jansen's first-order form
     gave it the noise of f_B against f_A, the same for every such input) */
  assert_float_equal(r.st[3], 0, 1e-12);
  assert_float_equal(r.s1[3], 0, 1e-12);
  assert_float_equal(r.s1_lo[3], 0, 1e-12);
  assert_float_equal(r.s1_hi[3], 0, 1e-12);
  free(u);
  free(f);
}

static void test_dist_quantiles(void **unused) {
  (void)unused;
  fc_dist u = {FC_DIST_UNIFORM, 2, 6, 2, 6}, nrm = {FC_DIST_NORMAL, 10, 2, -INFINITY, INFINITY},
          tr = {FC_DIST_NORMAL, 10, 2, 9, 11}, ln = {FC_DIST_LOGNORMAL, 5, 0.3, -INFINITY, INFINITY};
  assert_float_equal(fc_population_dist_quantile(&u, 0.25), 3, 1e-12);
  assert_float_equal(fc_population_dist_quantile(&nrm, 0.5), 10, 1e-9);
  assert_float_equal(fc_population_dist_quantile(&nrm, 0.975), 10 + 2 * 1.959964, 1e-4);
  for (double q = 0; q < 1; q += 0.05) {
    double x = fc_population_dist_quantile(&tr, q);
    assert_true(x >= 9 && x <= 11);
  }
  assert_float_equal(fc_population_dist_quantile(&ln, 0.5), 5, 1e-9);
  /* a range far in a tail: every draw inside it, as many values as draws, and their mean the
     truncated distribution's (a standard normal cut at a: phi(a) / Q(a) above a, -phi(b) / Phi(b)
     below b). Phi near 1 had lost the digits of the upper tail: a range 8 SD above the mean
     came out as six values, some below the range. */
  const struct {
    fc_dist d;
    double mean;
  } tails[] = {
      {{FC_DIST_NORMAL, 12, 1, 20, 30}, 12 + gsl_ran_ugaussian_pdf(8) / gsl_cdf_ugaussian_Q(8)},
      {{FC_DIST_NORMAL, 12, 1, -INFINITY, 3}, 12 - gsl_ran_ugaussian_pdf(-9) / gsl_cdf_ugaussian_P(-9)},
      {{FC_DIST_NORMAL, 0, 1, 30, INFINITY}, gsl_ran_ugaussian_pdf(30) / gsl_cdf_ugaussian_Q(30)},
  };
  for (int t = 0; t < FC_N(tails); t++) {
    const int n = 4000;
    double sum = 0, prev = -INFINITY;
    for (int i = 0; i < n; i++) {
      double x = fc_population_dist_quantile(&tails[t].d, (i + 0.5) / n); /* the quantile's midpoints, increasing */
      if (!(x >= tails[t].d.lo && x <= tails[t].d.hi && x > prev))
        fail_msg("tail %d: draw %d = %.17g after %.17g", t, i, x, prev);
      prev = x;
      sum += x;
    }
    assert_float_equal(sum / n, tails[t].mean, 2e-3 * (1 + fabs(tails[t].mean)));
  }
}

static const char *POP =
    "[population]\nname = t\nmodel = human\nfingers = 24\nseed = 5\n"
    "[param P.mcp]\ndist = uniform 10..14\n[param ED.fmax]\ndist = lognormal 88 0.2\n"
    "[output palmar]\nkind = maxforce\ndirection = palmar\nposture = flexed\ndefinition = static\n"
    "[output slope]\nkind = coupling_slope\n[require]\npalmar = 4\n[sobol]\nsamples = 16\nbootstrap = 20\n";

/* the same tables on one thread and on two (byte for byte, the provenance's command line apart),
   and from three shards merged; every finger converges; a bad file, a missing, repeated or
   foreign shard exits 2 naming what is wrong, and writes nothing */
static void test_population_threads_and_errors(void **unused) {
  (void)unused;
  char d[128], p[300], a1[1200], a2[1200];
  scratch_with(d, sizeof d, p, sizeof p, "pop", "p.ini", POP);
  snprintf(a1, sizeof a1, "population %s --out %s/t1 --threads 1", p, d);
  snprintf(a2, sizeof a2, "population %s --out %s/t2 --threads 2", p, d);
  assert_int_equal(fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt")), 0);
  assert_int_equal(fc_run_cli(a2, "/dev/null", fc_tmp("pop_err.txt")), 0);
  /* quiet when stderr is not a terminal; a progress bar with the rate and the time left when it is */
  {
    FILE *e = fopen(fc_tmp("pop_err.txt"), "r");
    assert_non_null(e);
    assert_int_equal(fgetc(e), EOF);
    fclose(e);
    char sh[5000];
    const char *exe = fc_test_exe();
    assert_non_null(exe);
    snprintf(sh, sizeof sh, "script -qec '%s population %s --out %s/tty' /dev/null > %s/tty.txt 2>&1", exe, p, d, d);
    if (system("command -v script > /dev/null") == 0) {
      assert_int_equal(system(sh), 0);
      char tt[300];
      snprintf(tt, sizeof tt, "%s/tty.txt", d);
      if (!fc_file_has(tt, "population   [") || !fc_file_has(tt, "/s  in "))
        fail_msg("no progress bar with its rate on a terminal (%s)", tt);
    }
  }
  static const char *files[] = {"fingers.csv", "percentiles.csv", "sobol.csv"};
  for (int i = 0; i < 3; i++) {
    char c[900];
    /* byte for byte but the provenance's command line */
    snprintf(c, sizeof c, "cmp -s <(grep -v '^# command' %s/t1/%s) <(grep -v '^# command' %s/t2/%s)", d, files[i], d,
             files[i]);
    char sh[1000];
    snprintf(sh, sizeof sh, "bash -c \"%s\"", c);
    if (system(sh) != 0) fail_msg("%s differs between one thread and two", files[i]);
  }
  snprintf(p, sizeof p, "%s/t1/percentiles.csv", d);
  assert_true(fc_file_has(p, "palmar,24,24,"));
  {
    /* the share meeting palmar >= 4 N and its exact 95 % interval: k of the 24 fingers, with the
       binomial tails the interval is defined by, P(X >= k | lo) = P(X <= k | hi) = 0.025 */
    FILE *g = fopen(p, "r");
    assert_non_null(g);
    char line[2048];
    double share = NAN, lo = NAN, hi = NAN;
    while (fgets(line, sizeof line, g))
      if (!strncmp(line, "palmar,", 7)) {
        char *f[40];
        int nf = 0;
        for (char *t = line, *e; t && nf < 40; t = e ? e + 1 : NULL) { /* every field, the empty ones too */
          e = strpbrk(t, ",\n");
          if (e) *e = 0;
          f[nf++] = t;
          if (!e) break;
        }
        assert_int_equal(nf, 28); /* the 27 columns and what follows the newline */
        share = atof(f[16]);
        lo = atof(f[17]);
        hi = atof(f[18]);
        /* the tail percentiles' intervals: order statistics of the 24 values around the percentile
           (p1 and p99 with no outer end at 24 fingers, p5 and p95 neither, below 72) */
        const double p5 = atof(f[8]), p95 = atof(f[12]);
        assert_true(!*f[19] && *f[20] && !*f[21] && *f[22] && *f[23] && !*f[24] && *f[25] && !*f[26]);
        assert_true(atof(f[22]) >= p5 && atof(f[23]) <= p95);
        assert_true(atof(f[20]) <= atof(f[22]) && atof(f[25]) >= atof(f[23]));
      }
    fclose(g);
    const int n = 24, k = (int)lround(share * n);
    assert_float_equal(share * n, k, 1e-9);
    double up = 0, down = 0;
    for (int j = 0; j <= n; j++) {
      double c = exp(lgamma(n + 1.0) - lgamma(j + 1.0) - lgamma(n - j + 1.0));
      if (j >= k) up += c * pow(lo, j) * pow(1 - lo, n - j);
      if (j <= k) down += c * pow(hi, j) * pow(1 - hi, n - j);
    }
    if (k > 0) assert_float_equal(up, 0.025, 1e-6);
    else assert_float_equal(lo, 0, 0);
    if (k < n) assert_float_equal(down, 0.025, 1e-6);
    else assert_float_equal(hi, 1, 0);
    assert_true(lo < share && share < hi);
    snprintf(p, sizeof p, "%s/t1/report.md", d);
    assert_true(fc_file_has(p, "Clopper-Pearson"));
    snprintf(p, sizeof p, "%s/t1/percentiles.csv", d);
  }
  /* three shards (--shard I/3), merged in any order: the whole run's tables, byte for byte but
     the provenance */
  for (int i = 0; i < 3; i++) {
    snprintf(a1, sizeof a1, "population %s/p.ini --out %s/s%d --shard %d/3", d, d, i, i);
    assert_int_equal(fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt")), 0);
  }
  snprintf(a1, sizeof a1, "merge %s/p.ini %s/s2 %s/s0 %s/s1 --out %s/m", d, d, d, d, d);
  assert_int_equal(fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt")), 0);
  for (int i = 0; i < 3; i++) {
    char sh[1200];
    snprintf(sh, sizeof sh, "bash -c \"cmp -s <(grep -v '^#' %s/t1/%s) <(grep -v '^#' %s/m/%s)\"", d, files[i], d,
             files[i]);
    if (system(sh) != 0) fail_msg("%s: the merged shards differ from the whole run", files[i]);
  }
  /* a shard missing, or one given twice: refused */
  snprintf(a1, sizeof a1, "merge %s/p.ini %s/s0 %s/s2 --out %s/m2", d, d, d, d);
  assert_int_equal(fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt")), 2);
  assert_true(fc_file_has(fc_tmp("pop_err.txt"), "do not cover the fingers once each"));
  snprintf(a1, sizeof a1, "merge %s/p.ini %s/s0 %s/s1 %s/s1 %s/s2 --out %s/m2", d, d, d, d, d, d);
  assert_int_equal(fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt")), 2);
  snprintf(p, sizeof p, "%s/m2", d);
  assert_false(fc_exists(p));
  /* a shard of another population (the same file but for its seed: the same fingers, sections
     and rows, other draws) in place of the second: refused, not joined */
  {
    char other[2000];
    snprintf(other, sizeof other, "%s", POP);
    char *sd = strstr(other, "seed = 5");
    assert_non_null(sd);
    sd[7] = '6';
    snprintf(p, sizeof p, "%s/q.ini", d);
    fc_write_file(p, other);
    snprintf(a1, sizeof a1, "population %s/q.ini --out %s/x1 --shard 1/3", d, d);
    assert_int_equal(fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt")), 0);
    snprintf(a1, sizeof a1, "merge %s/p.ini %s/s0 %s/x1 %s/s2 --out %s/m2", d, d, d, d, d);
    assert_int_equal(fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt")), 2);
    assert_true(fc_file_has(fc_tmp("pop_err.txt"), "x1: a shard of another population"));
    snprintf(p, sizeof p, "%s/m2", d);
    assert_false(fc_exists(p));
  }
  /* shards whose shard.txt claims fingers past the run's (0..N+20, then N+20..N: they join end to
     end and end at N) are refused before a row is placed by them (a heap write past the table had
     followed), and nothing is written */
  {
    char sh[2000];
    snprintf(sh, sizeof sh,
             "set -e; cd %s; rm -rf c0 c1; cp -r s0 c0; cp -r s1 c1; n=$(sed -n 's/^fingers [0-9]* [0-9]* of //p' "
             "s0/shard.txt); sed -i \"s/^fingers .*/fingers 0 $((n + 20)) of $n/\" c0/shard.txt; "
             "sed -i \"s/^fingers .*/fingers $((n + 20)) $n of $n/\" c1/shard.txt",
             d);
    assert_int_equal(system(sh), 0);
    snprintf(a1, sizeof a1, "merge %s/p.ini %s/c0 %s/c1 --out %s/m3", d, d, d, d);
    assert_int_equal(fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt")), 2);
    assert_true(fc_file_has(fc_tmp("pop_err.txt"), "c0/shard.txt: its fingers, Sobol or Morris rows"));
    assert_true(fc_file_has(fc_tmp("pop_err.txt"), "are not a range within the run"));
    snprintf(p, sizeof p, "%s/m3", d);
    assert_false(fc_exists(p));
  }
  /* a shard whose table holds a value that is not a number the tables print (abc, nan, 1e308): refused,
     never read as 0 or joined */
  static const char *const junk[] = {"abc", "nan", "1e308", "0x1p3"};
  for (int i = 0; i < FC_N(junk); i++) {
    char sh[2000];
    snprintf(sh, sizeof sh,
             "set -e; cd %s; rm -rf c0; cp -r s0 c0; awk -F, -v OFS=, 'BEGIN { done = 0 } /^#/ || NR == 1 || "
             "/^finger/ { print; next } !done { $NF = \"%s\"; done = 1 } { print }' s0/fingers.csv > c0/fingers.csv",
             d, junk[i]);
    assert_int_equal(system(sh), 0);
    snprintf(a1, sizeof a1, "merge %s/p.ini %s/c0 %s/s1 %s/s2 --out %s/m4", d, d, d, d, d);
    assert_int_equal(fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt")), 2);
    if (!fc_file_has(fc_tmp("pop_err.txt"), "not a number the tables print"))
      fail_msg("merge read %s from a shard's table", junk[i]);
    snprintf(p, sizeof p, "%s/m4", d);
    assert_false(fc_exists(p));
  }
  snprintf(p, sizeof p, "%s/t1/report.md", d);
  assert_true(fc_file_has(p, "## Global sensitivity"));
  /* bad files */
  static const struct {
    const char *body, *must;
  } bad[] = {
      {"[population]\nfingers = 0\n", "p.ini:2: [population] fingers = 0"},
      {"[population]\n[param P.mcp]\ndist = uniform 14..10\n[output x]\nkind = coupling_slope\n",
       "p.ini:3: [param P.mcp] dist"},
      {"[population]\n[param P.mcp]\ndist = normal 12 1 60..70\n[output x]\nkind = coupling_slope\n",
       "p.ini:3: [param P.mcp] dist = normal 12 1 60..70: the range holds no probability"},
      {"[population]\n[param P.mcp]\ndist = uniform 10..14\n[output x]\nkind = volume\nposture = 0,0,0,0\n",
       "p.ini:5: [output x] posture = 0,0,0,0: a straight finger has no static set"},
      {"[population]\n[param P.nope]\ndist = uniform 1..2\n[output x]\nkind = coupling_slope\n",
       "p.ini:3: [param P.nope]"},
      {"[population]\n[param P.mcp]\ndist = uniform 10..14\n[output x]\nkind = maxforce\n",
       "[output x]: a maxforce output needs direction"},
      {"[population]\n[param P.mcp]\ndist = uniform 10..14\n[output x]\nkind = coupling_slope\n[require]\ny = 3\n",
       "[require] y: not an output"},
  };
  for (int i = 0; i < FC_N(bad); i++) {
    snprintf(p, sizeof p, "%s/p.ini", d);
    fc_write_file(p, bad[i].body);
    snprintf(a1, sizeof a1, "population %s --out %s/bad", p, d);
    int rc = fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt"));
    if (rc != 2 || !fc_file_has(fc_tmp("pop_err.txt"), bad[i].must))
      fail_msg("bad file %d: exit %d, expected 2 and '%s'", i, rc, bad[i].must);
    snprintf(p, sizeof p, "%s/bad", d);
    assert_false(fc_exists(p));
  }
  fc_rmdir(d);
}

/* a reach_area output's solves start from the base model's states at the same samples (a
   neighbouring finger's), where the energy is convex: every finger's area is the one a reach from
   rest gives (to the solver's tolerance), the solves take fewer iterations, one thread and two give
   the same table; a model whose energy is not convex keeps its solves from rest */
static void test_reach_area_from_neighbour(void **unused) {
  (void)unused;
  static const char *REACH = "[population]\nname = r\nmodel = %s\nfingers = 6\nseed = 3\n"
                             "[param P.mcp]\ndist = uniform 10..14\n[param joint.pip.K]\ndist = lognormal 290 "
                             "0.3\n[param ED.fmax]\ndist = normal 88 10 60..110\n"
                             "[output reach]\nkind = reach_area\nsamples = 64\n";
  char d[128], p[300], text[600];
  snprintf(text, sizeof text, REACH, "human");
  scratch_with(d, sizeof d, p, sizeof p, "reach", "p.ini", text);
  fc_population pop;
  fc_model base;
  char err[512];
  assert_int_equal(fc_population_load(p, &pop, &base, err, sizeof err), 0);
  assert_non_null(pop.out[0].warm);
  long it_warm = 0, it_cold = 0;
  for (long j = 0; j < pop.fingers; j++) {
    double x[FC_POP_MAXP], y[FC_POP_MAXOUT];
    fc_population_draw(&pop, j, x);
    assert_int_equal(fc_population_eval(&base, &pop, x, y), 0);
    fc_model m;
    assert_int_equal(fc_fit_par_member(&base, pop.par, pop.np, x, &m, err, sizeof err), 0);
    double lo[FC_NT] = {0}, hi[FC_NT] = {0};
    for (int t = 0; t < m.nt; t++) {
      lo[t] = m.fmin;
      hi[t] = m.fmax[t];
    }
    fc_reach r;
    assert_int_equal(fc_reach_run_figures(&m, 64, 0, lo, hi, pop.seed, 1, FC_REACH_AREA_PD, NULL, &r, err, sizeof err),
                     0);
    assert_int_equal(r.nfail, 0);
    assert_true(r.area_pd_deg2 > 100);
    if (fabs(y[0] - r.area_pd_deg2) > 1e-8 * r.area_pd_deg2)
      fail_msg("finger %ld: area %.12g from the neighbour's states, %.12g from rest", j, y[0], r.area_pd_deg2);
    fc_reach rw; /* the output is the reach from those states, bit for bit */
    assert_int_equal(
        fc_reach_run_figures(&m, 64, 0, lo, hi, pop.seed, 1, FC_REACH_AREA_PD, pop.out[0].warm, &rw, err, sizeof err),
        0);
    assert_memory_equal(&rw.area_pd_deg2, &y[0], sizeof(double));
    fc_reach_free(&rw);
    /* the iterations of each sample's solve, from rest and from the base model's state */
    for (int i = 0; i < 64; i++) {
      fc_load ld;
      fc_load_init(&m, &ld);
      for (int t = 0; t < m.nt; t++) {
        ld.in[t].kind = FC_IN_WEIGHT;
        ld.in[t].value = r.in[FC_NT * i + t];
      }
      fc_state st;
      assert_int_equal(fc_solve(&m, &ld, 0, &st), FC_CONVERGED);
      it_cold += st.info.iterations;
      memcpy(st.v, pop.out[0].warm + (size_t)FC_MAXV * i, sizeof st.v);
      assert_int_equal(fc_solve_warm(&m, &ld, &st), FC_CONVERGED);
      it_warm += st.info.iterations;
    }
    fc_reach_free(&r);
    fc_model_free(&m);
  }
  if (!(it_warm < 0.6 * it_cold))
    fail_msg("iterations from the neighbour's states %ld, from rest %ld", it_warm, it_cold);
  fc_population_free(&pop);
  fc_model_free(&base);
  char a1[700], a2[700], sh[1200];
  snprintf(a1, sizeof a1, "population %s --out %s/t1 --threads 1", p, d);
  snprintf(a2, sizeof a2, "population %s --out %s/t2 --threads 2", p, d);
  assert_int_equal(fc_run_cli(a1, "/dev/null", fc_tmp("pop_err.txt")), 0);
  assert_int_equal(fc_run_cli(a2, "/dev/null", fc_tmp("pop_err.txt")), 0);
  snprintf(sh, sizeof sh,
           "bash -c \"cmp -s <(grep -v '^# command' %s/t1/fingers.csv) <(grep -v '^# command' %s/t2/fingers.csv)\"", d,
           d);
  if (system(sh) != 0) fail_msg("fingers.csv differs between one thread and two");
  /* brook's moment arms vary with the angles: no neighbour's states, solves from rest */
  snprintf(text, sizeof text, REACH, "brook");
  fc_write_file(p, text);
  assert_int_equal(fc_population_load(p, &pop, &base, err, sizeof err), 0);
  assert_null(pop.out[0].warm);
  fc_population_free(&pop);
  fc_model_free(&base);
  fc_rmdir(d);
}

/* Morris: on f = sum a_i u_i every elementary effect is a_i / 2 (a step is half the unit
   interval), so mu* = |a_i| / 2 and sigma = 0; on f = u0 u1 the effects of u0 and u1 vary
   (sigma > 0) and the unused inputs have none */
static void test_morris(void **unused) {
  (void)unused;
  static fc_population p;
  memset(&p, 0, sizeof p);
  p.np = 4;
  p.morris_r = 24;
  p.morris_levels = 4;
  p.seed = 3;
  const int r = p.morris_r, k = p.np;
  const double a[4] = {2, -1, 0.5, 0};
  double *f = malloc(sizeof(double) * (size_t)r * (k + 1)), *g = malloc(sizeof(double) * (size_t)r * (k + 1)),
         step[24 * 4];
  int order[24 * 4];
  for (long m = 0; m < (long)r * (k + 1); m++) {
    double u[4];
    fc_population_morris_row(&p, m, u);
    for (int c = 0; c < 4; c++) assert_true(u[c] > 0 && u[c] < 1);
    f[m] = 0;
    for (int c = 0; c < 4; c++) f[m] += a[c] * u[c];
    g[m] = u[0] * u[1];
  }
  for (int t = 0; t < r; t++) {
    int b[4], sg[4];
    fc_population_morris_trajectory(&p, t, b, sg, order + t * k);
    for (int c = 0; c < k; c++) step[t * k + c] = sg[c];
    /* every input stepped once */
    int seen = 0;
    for (int q = 0; q < k; q++) seen |= 1 << order[t * k + q];
    assert_int_equal(seen, 15);
  }
  fc_morris_result mr;
  assert_int_equal(fc_sample_morris_effects(r, k, f, order, step, &mr), 0);
  for (int c = 0; c < 4; c++) {
    assert_float_equal(mr.mu_star[c], fabs(a[c]) / 2, 1e-12);
    assert_float_equal(mr.mu[c], a[c] / 2, 1e-12);
    assert_float_equal(mr.sigma[c], 0, 1e-12);
    assert_int_equal(mr.used[c], r);
  }
  assert_int_equal(fc_sample_morris_effects(r, k, g, order, step, &mr), 0);
  assert_true(mr.sigma[0] > 0.01 && mr.sigma[1] > 0.01 && mr.mu_star[0] > 0.1);
  assert_float_equal(mr.mu_star[2], 0, 1e-15);
  assert_float_equal(mr.mu_star[3], 0, 1e-15);
  free(f);
  free(g);
}

/* Spearman's rank correlation of two columns */
static double spearman(const double *x, const double *y, int n) {
  double *rx = malloc(sizeof(double) * n), *ry = malloc(sizeof(double) * n);
  for (int i = 0; i < n; i++) {
    int cx = 0, cy = 0;
    for (int j = 0; j < n; j++) {
      cx += x[j] < x[i];
      cy += y[j] < y[i];
    }
    rx[i] = cx;
    ry[i] = cy;
  }
  double m = (n - 1) / 2.0, sxy = 0, sxx = 0, syy = 0;
  for (int i = 0; i < n; i++) {
    sxy += (rx[i] - m) * (ry[i] - m);
    sxx += (rx[i] - m) * (rx[i] - m);
    syy += (ry[i] - m) * (ry[i] - m);
  }
  free(rx);
  free(ry);
  return sxy / sqrt(sxx * syy);
}

/* rank correlations through the Gaussian copula: the drawn fingers' Spearman correlation is the
   one asked for, each parameter keeps its distribution; a matrix no distribution has is refused
   with its line */
static void test_correlation(void **unused) {
  (void)unused;
  char d[128], p[300], err[1200];
  scratch_with(d, sizeof d, p, sizeof p, "corr", "c.ini",
               "[population]\nfingers = 3000\n[param P.mcp]\ndist = uniform 10..14\n[param IP.mcp]\ndist = normal 4 "
               "0.4\n[param ED.fmax]\ndist = lognormal 88 0.2\n"
               "[correlation]\nP.mcp, IP.mcp = 0.6\nIP.mcp, ED.fmax = -0.3\n[output x]\nkind = coupling_slope\n");
  static fc_population pop;
  fc_model m;
  assert_int_equal(fc_population_load(p, &pop, &m, err, sizeof err), 0);
  const int n = 3000;
  double *x = malloc(sizeof(double) * 3 * n), c0[3000], c1[3000], c2[3000], mean0 = 0;
  for (int j = 0; j < n; j++) {
    fc_population_draw(&pop, j, x + 3 * j);
    c0[j] = x[3 * j];
    c1[j] = x[3 * j + 1];
    c2[j] = x[3 * j + 2];
    assert_true(c0[j] >= 10 && c0[j] <= 14);
    mean0 += c0[j] / n;
  }
  assert_float_equal(spearman(c0, c1, n), 0.6, 0.04);
  assert_float_equal(spearman(c1, c2, n), -0.3, 0.04);
  assert_float_equal(spearman(c0, c2, n), 0, 0.08); /* implied through IP.mcp, about -0.18 */
  assert_float_equal(mean0, 12, 0.06);              /* the marginal kept: uniform */
  free(x);
  fc_population_free(&pop);
  fc_model_free(&m);
  fc_write_file(p, "[population]\n[param P.mcp]\ndist = uniform 10..14\n[param IP.mcp]\ndist = uniform 3..5\n[param "
                   "ED.fmax]\ndist = uniform 80..90\n"
                   "[correlation]\nP.mcp, IP.mcp = 0.9\nP.mcp, ED.fmax = 0.9\nIP.mcp, ED.fmax = -0.9\n[output x]\nkind "
                   "= coupling_slope\n");
  assert_int_equal(fc_population_load(p, &pop, &m, err, sizeof err), -1);
  if (!strstr(err, "c.ini:9: [correlation]") || !strstr(err, "positive definite")) fail_msg("%s", err);
  fc_write_file(p, "[population]\n[param P.mcp]\ndist = uniform 10..14\n[correlation]\nP.mcp, Q.mcp = 0.5\n[output "
                   "x]\nkind = coupling_slope\n");
  assert_int_equal(fc_population_load(p, &pop, &m, err, sizeof err), -1);
  if (!strstr(err, "c.ini:5: [correlation] P.mcp, Q.mcp")) fail_msg("%s", err);
  fc_rmdir(d);
}

/* a population of measured specimens: the table holds their values; a specimen at the base
   model's value gives the plain design's assist torque to the last digit (design --population
   and design agree); a bad specimens file names its line and column */
static void test_specimens_and_design(void **unused) {
  (void)unused;
  char d[128], p[300], a[1600], err[1200];
  fc_tmpdir(d, sizeof d, "population", "spec");
  mkdir(d, 0777);
  fc_model m;
  load_builtin(&m, "human");
  fc_fitpar fp;
  assert_int_equal(fc_fit_par_resolve(&m, "P.mcp", &fp, err, sizeof err), 0);
  fc_model_free(&m);
  char csv[400];
  snprintf(csv, sizeof csv, "# measured\nP.mcp, ED.fmax\n%.17g, 87.9\n11.0, 80\n13.5, 95\n", fp.base);
  snprintf(p, sizeof p, "%s/s.csv", d);
  fc_write_file(p, csv);
  snprintf(p, sizeof p, "%s/s.ini", d);
  fc_write_file(p, "[population]\nname = s\nspecimens = s.csv\n[output slope]\nkind = coupling_slope\n[output "
                   "vol]\nkind = volume\ndefinition = compliant\nposture = flexed\n");
  /* the base finger's compliant force set volume: the population's first finger and forces --json */
  snprintf(a, sizeof a, "population %s --out %s/pv", p, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  {
    char fj[300], pv[300], buf[1 << 16];
    snprintf(fj, sizeof fj, "%s/f.json", d);
    assert_int_equal(fc_run_cli("forces --posture flexed --json", fj, fc_tmp("pop_err.txt")), 0);
    snprintf(pv, sizeof pv, "%s/pv/fingers.csv", d);
    FILE *g = fopen(fj, "r");
    assert_non_null(g);
    size_t nb = fread(buf, 1, sizeof buf - 1, g);
    buf[nb] = 0;
    fclose(g);
    const char *c = strstr(buf, "\"compliant\"");
    assert_non_null(c);
    c = strstr(c, "\"volume_N3\":");
    assert_non_null(c);
    double vj = atof(c + 12), vp = NAN;
    g = fopen(pv, "r");
    assert_non_null(g);
    char ln[1000];
    while (fgets(ln, sizeof ln, g))
      if (!strncmp(ln, "0,", 2)) {
        char *q = strrchr(ln, ',');
        vp = atof(q + 1);
      }
    fclose(g);
    assert_true(vj > 1000);
    assert_float_equal(vp, vj, 1e-6 * vj);
  }
  snprintf(a, sizeof a, "design ../analysis/design_key_pinch.ini --population %s --out %s/dp", p, d);
  if (fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt"))) fail_msg("design --population failed");
  snprintf(a, sizeof a, "design ../analysis/design_key_pinch.ini --out %s/d1", d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  {
    /* a population file of fingers alone (no [output]: the design's outputs replace the file's)
       serves design --population; population itself still needs an output */
    char p2[300];
    snprintf(p2, sizeof p2, "%s/fingers_only.ini", d);
    fc_write_file(p2, "[population]\nname = f\nspecimens = s.csv\n");
    snprintf(a, sizeof a, "design ../analysis/design_key_pinch.ini --population %s --out %s/dpf", p2, d);
    if (fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")))
      fail_msg("design --population with a file of fingers alone failed");
    snprintf(a, sizeof a, "population %s --out %s/pf", p2, d);
    assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 2);
    assert_true(fc_file_has(fc_tmp("pop_err.txt"), "no [output NAME] section"));
  }
  /* the plain design's peak PIP assist: the largest assist_pip_Nmm of design.csv */
  char dcsv[300], fcsv[300];
  snprintf(dcsv, sizeof dcsv, "%s/d1/design.csv", d);
  FILE *f = fopen(dcsv, "r");
  assert_non_null(f);
  char line[2000];
  double peak = 0;
  int col = -1;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    char *save = NULL, *t = strtok_r(line, ",", &save);
    for (int c = 0; t; c++, t = strtok_r(NULL, ",", &save)) {
      if (col < 0 && !strcmp(t, "assist_pip_Nmm")) col = c;
      else if (c == col && col >= 0) peak = fmax(peak, atof(t));
    }
  }
  fclose(f);
  assert_true(col > 0 && peak > 10);
  /* the population's first finger is the base model */
  snprintf(fcsv, sizeof fcsv, "%s/dp/fingers.csv", d);
  f = fopen(fcsv, "r");
  assert_non_null(f);
  double v[7] = {0}, pip[3] = {0};
  int row = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#' || !strncmp(line, "finger", 6)) continue;
    double w[7];
    assert_int_equal(sscanf(line, "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &w[0], &w[1], &w[2], &w[3], &w[4], &w[5], &w[6]), 7);
    if (row == 0) memcpy(v, w, sizeof v);
    if (row < 3) pip[row] = w[4];
    row++;
  }
  fclose(f);
  assert_int_equal(row, 3);
  {
    /* the p95's and p99's distribution-free intervals from three fingers: both lower ends the
       second order statistic (P(B <= 1) <= 0.025 < P(B <= 2) for B ~ binomial(3, 0.95) and
       binomial(3, 0.99)), and no upper end (that needs 72 and 368 fingers) */
    double s[3] = {pip[0], pip[1], pip[2]};
    for (int i = 0; i < 3; i++)
      for (int j = i + 1; j < 3; j++)
        if (s[j] < s[i]) {
          double t = s[i];
          s[i] = s[j];
          s[j] = t;
        }
    char want[100], rp[300];
    snprintf(want, sizeof want, " [%.4g, -] |", s[1]);
    snprintf(rp, sizeof rp, "%s/dp/report.md", d);
    FILE *g = fopen(rp, "r");
    assert_non_null(g);
    int seen = 0;
    while (fgets(line, sizeof line, g))
      if (!strncmp(line, "| `assist_pip` |", 16) && strstr(line, want) && strstr(strstr(line, want) + 1, want))
        seen = 1;
    fclose(g);
    if (!seen) fail_msg("no assist_pip row with two intervals '%s' in %s", want, rp);
  }
  assert_float_equal(v[1], fp.base, 1e-9);
  assert_float_equal(v[2], 87.9, 1e-12);
  assert_float_equal(v[4], peak, 1e-4 * peak); /* finger, P.mcp, ED.fmax, assist_mcp, assist_pip */
  assert_float_equal(v[3], 0, 1e-9);           /* the key pinch needs no MCP assist */
  snprintf(p, sizeof p, "%s/dp/report.md", d);
  assert_true(fc_file_has(p, "## Assist the population needs"));
  snprintf(p, sizeof p, "%s/dp/percentiles.csv", d);
  assert_true(fc_file_has(p, "assist_pip,3,3,0,"));
  /* bad specimens */
  snprintf(p, sizeof p, "%s/s.csv", d);
  fc_write_file(p, "P.mcp, ED.fmax\n12, 88\n12, x\n");
  snprintf(a, sizeof a, "population %s/s.ini --out %s/bad", d, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 2);
  assert_true(fc_file_has(fc_tmp("pop_err.txt"), "s.csv:3: column 2 (ED.fmax)"));
  fc_write_file(p, "P.nope\n12\n");
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 2);
  assert_true(fc_file_has(fc_tmp("pop_err.txt"), "s.csv:1: column 1 (P.nope)"));
  snprintf(p, sizeof p, "%s/bad", d);
  assert_false(fc_exists(p));
  /* a count of fingers the specimens' file does not have (it used to be taken over silently) */
  snprintf(p, sizeof p, "%s/s.csv", d);
  fc_write_file(p, "P.mcp, ED.fmax\n12, 88\n");
  snprintf(p, sizeof p, "%s/s.ini", d);
  fc_write_file(p, "[population]\nname = s\nfingers = 5\nspecimens = s.csv\n[output slope]\nkind = coupling_slope\n");
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 2);
  assert_true(
      fc_file_has(fc_tmp("pop_err.txt"), "s.ini:3: [population] fingers = 5: the specimens' file s.csv has 1 finger"));
  snprintf(p, sizeof p, "%s/bad", d);
  assert_false(fc_exists(p));
  /* a spreadsheet's CSV: a UTF-8 byte order mark, CRLF line ends, a space after a name; the
     same fingers as the plain file */
  snprintf(p, sizeof p, "%s/s.ini", d);
  fc_write_file(p, "[population]\nname = s\nspecimens = s.csv\n[output slope]\nkind = coupling_slope\n");
  snprintf(p, sizeof p, "%s/s.csv", d);
  fc_write_file(p, "P.mcp,ED.fmax\n12,88\n13.5,95\n");
  snprintf(a, sizeof a, "population %s/s.ini --out %s/plain", d, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  fc_write_file(p, "\xef\xbb\xbfP.mcp ,ED.fmax\r\n12,88\r\n13.5,95\r\n");
  snprintf(a, sizeof a, "population %s/s.ini --out %s/excel", d, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  {
    char c1[300], c2[300], cmd[800];
    snprintf(c1, sizeof c1, "%s/plain/fingers.csv", d);
    snprintf(c2, sizeof c2, "%s/excel/fingers.csv", d);
    assert_true(fc_file_has(c2, "finger,P.mcp,ED.fmax,slope\n0,12,88,"));
    assert_true(fc_file_has(c2, "\n1,13.5,95,"));
    snprintf(cmd, sizeof cmd, "cmp -s <(grep -v '^#' %s) <(grep -v '^#' %s)", c1, c2);
    char sh[900];
    snprintf(sh, sizeof sh, "bash -c \"%s\"", cmd);
    assert_int_equal(system(sh), 0);
  }
  fc_rmdir(d);
}

static const char *POPK =
    "[population]\nname = k\nmodel = human\nfingers = 36\nseed = 9\nthreads = 2\ncheckpoint = 2\n"
    "[param P.mcp]\ndist = uniform 10..14\n[param ED.fmax]\ndist = lognormal 88 0.2\n"
    "[output palmar]\nkind = maxforce\ndirection = palmar\nposture = flexed\n[output dip40]\nkind = coupling_dip\npip "
    "= 40\n"
    "[output slope]\nkind = coupling_slope\n[morris]\ntrajectories = 6\n[sobol]\nsamples = 8\nbootstrap = 10\n";

static int same_tables(const char *d1, const char *d2) {
  static const char *files[] = {"fingers.csv", "percentiles.csv", "sobol.csv", "morris.csv"};
  for (int i = 0; i < 4; i++) {
    char sh[1200];
    snprintf(sh, sizeof sh, "bash -c \"cmp -s <(grep -v '^# command' %s/%s) <(grep -v '^# command' %s/%s)\"", d1,
             files[i], d2, files[i]);
    if (system(sh) != 0) {
      fprintf(stderr, "%s differs between %s and %s\n", files[i], d1, d2);
      return 0;
    }
  }
  return 1;
}

/* a run killed with SIGKILL at three random moments and resumed each time gives the uninterrupted
   run's tables byte for byte; a checkpoint is kept, not silently discarded, when --resume is
   forgotten */
static void test_resume_after_kill(void **unused) {
  (void)unused;
  char d[128], p[300], a[1600];
  scratch_with(d, sizeof d, p, sizeof p, "kill", "k.ini", POPK);
  const char *exe = getenv("FINGERCAP") ? getenv("FINGERCAP") : "../fingercap";
  snprintf(a, sizeof a, "population %s --out %s/ref", p, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  /* how long the whole run takes, to kill it within that */
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  snprintf(a, sizeof a, "population %s --out %s/timing", p, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  double whole = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  srand((unsigned)time(NULL) ^ (unsigned)getpid());
  int kills = 0;
  for (int i = 0; i < 3; i++) {
    /* the i-th kill somewhere in the i-th third of what is left */
    double at = whole * (0.15 + 0.25 * i + 0.2 * rand() / (double)RAND_MAX);
    char sh[2400];
    snprintf(sh, sizeof sh,
             /* the shell's own stderr closed: its "Killed" report of the job would read as a crash */
             "exec 2> /dev/null; %s population %s --out %s/run --resume > /dev/null 2> %s & pid=$!; sleep %.3f; "
             "kill -9 $pid 2> /dev/null "
             "&& { wait $pid; exit 9; }; wait $pid",
             exe, p, d, fc_tmp("pop_err.txt"), at * (i ? 0.5 : 1));
    int rc = system(sh);
    if (WIFEXITED(rc) && WEXITSTATUS(rc) == 9) kills++;
  }
  if (!kills) fail_msg("the run ended before every kill (whole run %.2f s)", whole);
  char ck[300];
  snprintf(ck, sizeof ck, "%s/run.checkpoint/checkpoint.txt", d);
  snprintf(a, sizeof a, "%s/run", d);
  if (!fc_exists(a)) {
    /* killed: without --resume the checkpoint is kept and the run refused */
    assert_true(fc_exists(ck));
    snprintf(a, sizeof a, "population %s --out %s/run", p, d);
    assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 2);
    assert_true(fc_file_has(fc_tmp("pop_err.txt"), "pass --resume to continue it"));
    snprintf(a, sizeof a, "population %s --out %s/run --resume", p, d);
    assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  }
  assert_false(fc_exists(ck)); /* gone with the finished run */
  snprintf(a, sizeof a, "%s/run", d);
  char r[300];
  snprintf(r, sizeof r, "%s/ref", d);
  if (!same_tables(r, a)) fail_msg("the resumed run (%d kills) differs from the uninterrupted one", kills);
  fc_rmdir(d);
}

/* a damaged checkpoint (its state, its parts' lengths, a row's number, a value) is refused with
   exit 2 and the part it found damaged, before --resume changes anything in it; the whole one
   resumes to the uninterrupted run's tables */
static void test_resume_damaged_checkpoint(void **unused) {
  (void)unused;
  char d[128], p[300], a[1600], sh[3000];
  scratch_with(d, sizeof d, p, sizeof p, "damaged", "k.ini", POPK);
  const char *exe = getenv("FINGERCAP") ? getenv("FINGERCAP") : "../fingercap";
  snprintf(a, sizeof a, "population %s --out %s/ref", p, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  /* killed as soon as its first checkpoint with rows is on disk */
  snprintf(sh, sizeof sh,
           "exec 2> /dev/null; %s population %s --out %s/run --threads 1 > /dev/null & pid=$!; "
           "for i in $(seq 4000); do grep -qs 'rows [1-9]' %s/run.checkpoint/checkpoint.txt && break; sleep 0.001; "
           "done; kill -9 $pid; wait $pid; cp -a %s/run.checkpoint %s/whole",
           exe, p, d, d, d, d);
  assert_int_equal(system(sh), 0);
  snprintf(a, sizeof a, "%s/whole/checkpoint.txt", d);
  if (!fc_file_has(a, "rows ")) fail_msg("no checkpoint was left to damage");
  static const struct {
    const char *damage, *says;
  } cases[] = {
      {"sed -i 's/^rows [0-9]* of/rows 9999 of/' C/checkpoint.txt", "checkpoint.txt: damaged: rows 9999 of 86"},
      {"sed -i 's/^rows [0-9]* of [0-9]*/rows 1 of 5/' C/checkpoint.txt", "where this run has 86 rows"},
      {"truncate -s 300 C/fingers.part", "fingers.part: damaged: 300 bytes long, where its checkpoint says"},
      {"rm C/sobol.part", "sobol.part: damaged: missing"},
      {"sed -i 's/^1,/7,/' C/fingers.part", "fingers.part: damaged: its first"},
      {"sed -i 's/^bytes \\([0-9]*\\)/bytes 430/' C/checkpoint.txt", "do not hold the"},
      {"sed -i 's/^\\(0,[^,]*,[^,]*,\\)[0-9]/\\1x/' C/fingers.part", "fingers.part: damaged"},
      {"sed -i 's/^bytes \\([0-9]*\\) [0-9]*/bytes \\1 -5/' C/checkpoint.txt", "-5"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char damage[600];
    snprintf(damage, sizeof damage, "%s", cases[i].damage);
    char *c = strstr(damage, "C/");
    char cmdline[900];
    snprintf(cmdline, sizeof cmdline, "%.*s%s/run.checkpoint/%s", (int)(c - damage), damage, d, c + 2);
    snprintf(sh, sizeof sh,
             "rm -rf %s/run.checkpoint && cp -a %s/whole %s/run.checkpoint && %s && cp -a "
             "%s/run.checkpoint %s/before",
             d, d, d, cmdline, d, d);
    assert_int_equal(system(sh), 0);
    snprintf(a, sizeof a, "population %s --out %s/run --threads 1 --resume", p, d);
    int rc = fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt"));
    if (rc != 2 || !fc_file_has(fc_tmp("pop_err.txt"), cases[i].says))
      fail_msg("damage '%s': exit %d, expected 2 and \"%s\" on stderr", cases[i].damage, rc, cases[i].says);
    snprintf(sh, sizeof sh, "diff -r %s/before %s/run.checkpoint > /dev/null && rm -rf %s/before", d, d, d);
    if (system(sh) != 0) fail_msg("damage '%s': --resume changed the checkpoint it refused", cases[i].damage);
    snprintf(a, sizeof a, "%s/run", d);
    assert_false(fc_exists(a));
  }
  snprintf(sh, sizeof sh, "rm -rf %s/run.checkpoint && cp -a %s/whole %s/run.checkpoint", d, d, d);
  assert_int_equal(system(sh), 0);
  snprintf(a, sizeof a, "population %s --out %s/run --threads 1 --resume", p, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  char r[300];
  snprintf(r, sizeof r, "%s/ref", d);
  snprintf(a, sizeof a, "%s/run", d);
  if (!same_tables(r, a)) fail_msg("the resumed run differs from the uninterrupted one");
  fc_rmdir(d);
}

/* two MPI ranks (and three, on two threads) give the one process's tables byte for byte */
static void test_mpi_ranks(void **unused) {
  (void)unused;
  const char *fx = fc_test_exe();
  char probe[4200];
  snprintf(probe, sizeof probe, "%s --version | grep -q 'mpi yes'", fx ? fx : "false");
  if (getenv("FC_SKIP_MPI") || system("command -v mpirun > /dev/null 2>&1") != 0 || system(probe) != 0) {
    fprintf(stderr, "    (skipped: this fingercap is built without MPI (the sanitizer build, or make MPI=0), or there "
                    "is no mpirun)\n");
    return;
  }
  char d[128], p[300], a[1600];
  scratch_with(d, sizeof d, p, sizeof p, "mpi", "k.ini", POPK);
  snprintf(a, sizeof a, "population %s --out %s/one --threads 1", p, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  const char *exe = fc_test_exe();
  assert_non_null(exe);
  static const char *runs[] = {"-np 2 %s population %s --out %s/two --threads 1",
                               "-np 3 %s population %s --out %s/three --threads 2 --checkpoint 3"};
  static const char *outs[] = {"two", "three"};
  for (int i = 0; i < 2; i++) {
    char args[1200], sh[1800];
    snprintf(args, sizeof args, runs[i], exe, p, d);
    snprintf(sh, sizeof sh,
             "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none "
             "mpirun --oversubscribe %s > %s 2>&1",
             args, fc_tmp("pop_mpi.txt"));
    if (system(sh) != 0) fail_msg("mpirun %s failed (see %s)", args, fc_tmp("pop_mpi.txt"));
    char o1[300], o2[300];
    snprintf(o1, sizeof o1, "%s/one", d);
    snprintf(o2, sizeof o2, "%s/%s", d, outs[i]);
    if (!same_tables(o1, o2)) fail_msg("%s ranks differ from one process", outs[i]);
  }
  fc_rmdir(d);
}

/* members whose model is invalid (a middle phalanx below the 1 mm the model takes) are reported
   (empty values, the failed count, their numbers in the report) and left out of the statistics */
static void test_failed_members(void **unused) {
  (void)unused;
  char d[128], p[300], a[1600];
  scratch_with(d, sizeof d, p, sizeof p, "fail", "f.ini",
               "[population]\nname = f\nfingers = 12\nseed = 4\n[param segment.middle]\ndist = uniform "
               "-10..30\n[output slope]\nkind = coupling_slope\n"
               "[sobol]\nsamples = 16\nbootstrap = 10\n[morris]\ntrajectories = 6\n");
  snprintf(a, sizeof a, "population %s --out %s/o", p, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  snprintf(p, sizeof p, "%s/o/fingers.csv", d);
  FILE *f = fopen(p, "r");
  assert_non_null(f);
  char line[600];
  int empty = 0, rows = 0;
  double x;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#' || !strncmp(line, "finger", 6)) continue;
    rows++;
    char *c = strrchr(line, ',');
    if (sscanf(strchr(line, ',') + 1, "%lf", &x) == 1 && x < 1) {
      empty++;
      assert_true(c[1] == '\n');
    }
  }
  fclose(f);
  assert_int_equal(rows, 12);
  assert_true(empty > 0 && empty < 12);
  char want[100];
  snprintf(want, sizeof want, "slope,12,%d,%d,", 12 - empty, empty);
  snprintf(p, sizeof p, "%s/o/percentiles.csv", d);
  if (!fc_file_has(p, want)) fail_msg("percentiles.csv does not hold '%s'", want);
  snprintf(p, sizeof p, "%s/o/report.md", d);
  assert_true(fc_file_has(p, "### Fingers left out"));
  /* which of them the model refused, and its reason */
  snprintf(want, sizeof want, "Of these, %d finger%s make", empty, empty > 1 ? "s" : "");
  if (!fc_file_has(p, want)) fail_msg("report.md does not hold '%s'", want);
  assert_true(fc_file_has(p, ": segment 2 length "));
  assert_true(fc_file_has(p, " mm: outside 1..1000 mm"));
  /* the sensitivity tables say how many base samples and effects they rest on, and that fewer than
     drawn make them the indices of the fingers the output exists for */
  snprintf(p, sizeof p, "%s/o/sobol.csv", d);
  f = fopen(p, "r");
  assert_non_null(f);
  int used = -1;
  while (fgets(line, sizeof line, f))
    if (!strncmp(line, "slope,segment.middle,", 21)) used = atoi(strrchr(line, ',') + 1);
  fclose(f);
  assert_true(used >= 0 && used < 16);
  snprintf(p, sizeof p, "%s/o/report.md", d);
  snprintf(want, sizeof want, "| %d of 16 |", used);
  if (!fc_file_has(p, want)) fail_msg("report.md's Sobol table does not hold '%s'", want);
  assert_true(fc_file_has(p, "the indices are those of the fingers for which the output exists"));
  assert_true(fc_file_has(p, " of 6 |"));
  fc_rmdir(d);
}

/* the rows of a run's fingers.csv (in dir), each finger with its own model: its parameters (named,
   in the table's order) applied to base */
typedef struct {
  FILE *f;
  const fc_model *base;
  fc_fitpar par[FC_POP_MAXP];
  int np;
  char line[600];
} finger_rows;

static void finger_rows_open(finger_rows *it, const char *dir, const fc_model *base, const char *const *names, int np) {
  char p[300], err[300];
  memset(it, 0, sizeof *it);
  it->base = base;
  it->np = np;
  for (int k = 0; k < np; k++) assert_int_equal(fc_fit_par_resolve(base, names[k], &it->par[k], err, sizeof err), 0);
  snprintf(p, sizeof p, "%s/fingers.csv", dir);
  it->f = fopen(p, "r");
  assert_non_null(it->f);
}

/* the next finger: its model in *m (to be freed) and *rest the fields after its parameters; 1, or
   0 at the end of the table (closed then) */
static int finger_rows_next(finger_rows *it, fc_model *m, const char **rest) {
  while (fgets(it->line, sizeof it->line, it->f)) {
    if (it->line[0] == '#' || !strncmp(it->line, "finger", 6)) continue;
    double x[FC_POP_MAXP];
    char *c = strchr(it->line, ','), err[300];
    for (int k = 0; k < it->np; k++) {
      assert_non_null(c);
      x[k] = strtod(c + 1, &c);
    }
    assert_true(c && *c == ',');
    *rest = c + 1;
    assert_int_equal(fc_fit_par_apply(it->base, it->par, it->np, x, m, err, sizeof err), 0);
    return 1;
  }
  fclose(it->f);
  return 0;
}

/* a finger that can exert no force strictly in an output's direction has 0 N for its largest: a
   value, in the statistics, counted in the report, not a finger left out. Near the straight
   posture (0,0,9,4) the compliant set's strict dorsal maximum exists for some extensor arms at the
   PIP and not for others; each finger's value is checked against its own model's forces analysis */
static void test_no_force_direction(void **unused) {
  (void)unused;
  char d[128], p[300], a[1600];
  scratch_with(d, sizeof d, p, sizeof p, "nodir", "n.ini",
               "[population]\nname = n\nfingers = 16\nseed = 1\n[param P.mcp]\ndist = normal 12 1.2 9..15\n"
               "[param E2.pip]\ndist = uniform -4..-1.5\n"
               "[output dorsal]\nkind = maxforce\ndirection = dorsal\nposture = 0,0,9,4\ndefinition = compliant\n");
  snprintf(a, sizeof a, "population %s --out %s/o", p, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  fc_model base;
  fc_model_builtin(&base, "human");
  char err[300];
  static const char *const names[2] = {"P.mcp", "E2.pip"};
  finger_rows it;
  snprintf(p, sizeof p, "%s/o", d);
  finger_rows_open(&it, p, &base, names, 2);
  int rows = 0, none = 0;
  fc_model m;
  const char *rest;
  while (finger_rows_next(&it, &m, &rest)) {
    double v;
    assert_int_equal(sscanf(rest, "%lf", &v), 1); /* every finger has a value */
    rows++;
    fc_forces_opts fo;
    fc_forces_opts_default(&m, &fo);
    fo.q[FC_AB] = 0;
    fo.q[FC_MCP] = 0;
    fo.q[FC_PIP] = 9 * M_PI / 180;
    fo.q[FC_DIP] = 4 * M_PI / 180; /* 0,0,9,4 */
    fo.contact = FC_CONTACT_PIN;
    fo.nsamples = 0;
    fo.threads = 1;
    fo.linear_only = 1;
    fo.compliant_only = 1;
    fc_forces r;
    assert_int_equal(fc_forces_run(&m, &fo, &r, err, sizeof err), 0);
    if (!r.compliant.sum.strict_ok[1]) {
      assert_true(v == 0);
      none++;
    } else if (!(v > 1e-3 && fabs(v - r.compliant.sum.strict[1]) <= 1e-6 * v))
      fail_msg("finger %d: %.12g against %.12g", rows, v, r.compliant.sum.strict[1]);
    fc_forces_free(&r);
    fc_model_free(&m);
  }
  fc_model_free(&base);
  assert_int_equal(rows, 16);
  assert_true(none > 0 && none < 16); /* both kinds of finger */
  snprintf(p, sizeof p, "%s/o/report.md", d);
  char want[200];
  snprintf(want, sizeof want, "`dorsal`: %d of 16 fingers can exert no force strictly dorsal at 0,0,9,4", none);
  if (!fc_file_has(p, want)) fail_msg("report.md does not hold '%s'", want);
  assert_true(fc_file_has(p, "| 16 of 16 |"));
  assert_false(fc_file_has(p, "### Fingers left out"));
  fc_rmdir(d);
}

/* an assist no assist within the design's limits gives is "unserved": a value that ranks above
   every served finger (so the population's 95th percentile finger of a design that serves fewer
   than 95 % reads "not served", not the 95th percentile of those it serves), kept apart from the
   fingers whose analysis failed. Each finger checked against the design run on its own model;
   the shards merged give the single run's tables */
static void test_unserved_assist(void **unused) {
  (void)unused;
  char d[128], p[300], a[1600], err[600];
  fc_tmpdir(d, sizeof d, "population", "unserved");
  mkdir(d, 0777);
  /* the key pinch design with every assist limited */
  FILE *in = fopen("../analysis/design_key_pinch.ini", "r");
  assert_non_null(in);
  snprintf(p, sizeof p, "%s/dk.ini", d);
  FILE *out = fopen(p, "w");
  assert_non_null(out);
  char line[600];
  while (fgets(line, sizeof line, in)) fputs(!strncmp(line, "limit_Nmm", 9) ? "limit_Nmm = 60, 100, 60\n" : line, out);
  fclose(in);
  fclose(out);
  const char *pop = "[population]\nname = u\nfingers = 24\nseed = 3\n[param P.pip]\ndist = normal 6.5 1 4..9\n"
                    "[output a_pip]\nkind = assist\ndesign = dk.ini\njoint = pip\n[sobol]\nsamples = 8\nbootstrap = "
                    "10\n[morris]\ntrajectories = 4\n";
  snprintf(p, sizeof p, "%s/u.ini", d);
  fc_write_file(p, pop);
  snprintf(a, sizeof a, "population %s --out %s/o", p, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  fc_model base;
  fc_model_builtin(&base, "human");
  fc_design_in *des = calloc(1, sizeof *des);
  fc_design_out *dr = malloc(sizeof *dr);
  snprintf(p, sizeof p, "%s/dk.ini", d);
  assert_int_equal(fc_design_load(p, &base, des, err, sizeof err), 0);
  static const char *const names[1] = {"P.pip"};
  finger_rows it;
  snprintf(p, sizeof p, "%s/o", d);
  finger_rows_open(&it, p, &base, names, 1);
  double v[24];
  int rows = 0, unserved = 0;
  fc_model m;
  const char *rest;
  while (finger_rows_next(&it, &m, &rest)) {
    char cell[64];
    assert_int_equal(sscanf(rest, "%63s", cell), 1); /* every finger has a result */
    assert_int_equal(fc_design_run(&m, des, dr, err, sizeof err), 0);
    if (!strcmp(cell, "unserved")) {
      assert_true(dr->ninfeasible > 0);
      v[rows] = INFINITY;
      unserved++;
    } else {
      assert_int_equal(dr->ninfeasible, 0);
      v[rows] = atof(cell);
      assert_float_equal(v[rows], dr->peak[1], 1e-8 * (1 + dr->peak[1]));
    }
    rows++;
    fc_model_free(&m);
  }
  assert_int_equal(rows, 24);
  assert_true(unserved > 2 && unserved < 20); /* both kinds, and more than 5 % unserved */
  /* the percentiles rank the unserved above every served finger: p50 from the sorted values,
     p95 unserved; the report says so, and counts them apart from the failed (none) */
  double sv[24];
  memcpy(sv, v, sizeof sv);
  for (int i = 1; i < 24; i++)
    for (int j = i; j > 0 && sv[j] < sv[j - 1]; j--) {
      double t = sv[j];
      sv[j] = sv[j - 1];
      sv[j - 1] = t;
    }
  const double p50 = isinf(sv[12]) ? INFINITY : sv[11] + 0.5 * (sv[12] - sv[11]);
  snprintf(p, sizeof p, "%s/o/percentiles.csv", d);
  FILE *f = fopen(p, "r");
  assert_non_null(f);
  int seen = 0;
  while (fgets(line, sizeof line, f)) {
    if (strncmp(line, "a_pip,", 6)) continue;
    char *c = line;
    for (int k = 0; k < 10; k++) c = strchr(c, ',') + 1; /* p50 */
    if (isinf(p50)) assert_true(!strncmp(c, "unserved,", 9));
    else assert_float_equal(atof(c), p50, 1e-8 * (1 + p50));
    c = strchr(strchr(c, ',') + 1, ',') + 1; /* p95 */
    assert_true(!strncmp(c, "unserved,", 9));
    assert_true(!strncmp(line, "a_pip,24,24,0,", 14)); /* no finger failed */
    seen = 1;
  }
  fclose(f);
  assert_true(seen);
  snprintf(p, sizeof p, "%s/o/report.md", d);
  char want[120];
  snprintf(want, sizeof want, "| 24 of 24 (%d not served) |", unserved);
  if (!fc_file_has(p, want)) fail_msg("report.md does not hold '%s'", want);
  assert_false(fc_file_has(p, "### Fingers left out"));
  /* shards merged: the single run's tables, "unserved" read back */
  snprintf(p, sizeof p, "%s/u.ini", d);
  for (int i = 0; i < 2; i++) {
    snprintf(a, sizeof a, "population %s --shard %d/2 --out %s/s%d", p, i, d, i);
    assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  }
  snprintf(a, sizeof a, "merge %s %s/s0 %s/s1 --out %s/m", p, d, d, d);
  assert_int_equal(fc_run_cli(a, "/dev/null", fc_tmp("pop_err.txt")), 0);
  char o1[300], o2[300];
  snprintf(o1, sizeof o1, "%s/o", d);
  snprintf(o2, sizeof o2, "%s/m", d);
  assert_true(same_tables(o1, o2));
  free(des);
  free(dr);
  fc_model_free(&base);
  fc_rmdir(d);
}

int test_population_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_sobol_ishigami),
      cmocka_unit_test(test_sobol_linear),
      cmocka_unit_test(test_dist_quantiles),
      cmocka_unit_test(test_population_threads_and_errors),
      cmocka_unit_test(test_reach_area_from_neighbour),
      cmocka_unit_test(test_morris),
      cmocka_unit_test(test_correlation),
      cmocka_unit_test(test_specimens_and_design),
      cmocka_unit_test(test_resume_after_kill),
      cmocka_unit_test(test_resume_damaged_checkpoint),
      cmocka_unit_test(test_mpi_ranks),
      cmocka_unit_test(test_failed_members),
      cmocka_unit_test(test_no_force_direction),
      cmocka_unit_test(test_unserved_assist),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("populations and global sensitivity", t, NULL, NULL);
}
