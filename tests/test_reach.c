/* test_reach.c: reachable sets (src/analysis/reach), and the full model's force samples: the same
 * whatever the thread count (a thin set's report is the command line's test, test_cli.c). */
#include "fc_test.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fc_forces.h"
#include "fc_reach.h"

#include <gsl/gsl_rng.h>

static fc_model M;

static int setup(void **st) {
  (void)st;
  return fc_model_builtin(&M, "human") ? -1 : 0;
}
static int teardown(void **st) {
  (void)st;
  fc_model_free(&M);
  return 0;
}

static void test_reach_same_for_any_thread_count(void **unused) {
  (void)unused;
  double lo[FC_NT], hi[FC_NT];
  for (int t = 0; t < FC_STD_NT; t++) {
    lo[t] = M.fmin;
    hi[t] = M.fmax[t];
  }
  fc_reach a, b;
  char err[256];
  assert_int_equal(fc_reach_run(&M, 600, 0, lo, hi, 7, 1, &a, err, sizeof err), 0);
  assert_int_equal(fc_reach_run(&M, 600, 0, lo, hi, 7, 2, &b, err, sizeof err), 0);
  assert_int_equal(memcmp(a.q, b.q, sizeof(double) * FC_NJ * 600), 0);
  assert_int_equal(memcmp(a.in, b.in, sizeof(double) * FC_NT * 600), 0);
  assert_float_equal(a.vol_mpd_deg3, b.vol_mpd_deg3, 0);
  assert_int_equal(a.nfail, 0);
  assert_true(a.vol_mpd_deg3 > 1000);
  /* the occupancy estimate never exceeds the convex hull by more than the cells' rim */
  assert_true(a.occ_pd_deg2 <= a.area_pd_deg2 * 1.5 + 400);
  /* another seed gives another sample set */
  fc_reach c;
  assert_int_equal(fc_reach_run(&M, 600, 0, lo, hi, 8, 2, &c, err, sizeof err), 0);
  assert_int_not_equal(memcmp(a.in, c.in, sizeof(double) * FC_NT * 600), 0);
  /* the (PIP, DIP) area alone (a population's output): the same samples, states and area, and no
     other figure made */
  fc_reach d;
  assert_int_equal(fc_reach_run_figures(&M, 600, 0, lo, hi, 7, 1, FC_REACH_AREA_PD, NULL, &d, err, sizeof err), 0);
  assert_int_equal(memcmp(a.q, d.q, sizeof(double) * FC_NJ * 600), 0);
  assert_true(d.area_pd_deg2 > 0);
  assert_float_equal(d.area_pd_deg2, a.area_pd_deg2, 0);
  assert_true(d.vol_mpd_deg3 == 0 && d.area_mp_deg2 == 0 && !d.ext_ok[0]);
  fc_reach_free(&a);
  fc_reach_free(&b);
  fc_reach_free(&c);
  fc_reach_free(&d);
  /* the nonlinear force set too */
  fc_forces_opts o;
  fc_forces_opts_default(&M, &o);
  o.nsamples = 80;
  o.seed = 5;
  fc_forces f1, f2;
  o.threads = 1;
  assert_int_equal(fc_forces_run(&M, &o, &f1, err, sizeof err), 0);
  o.threads = 2;
  assert_int_equal(fc_forces_run(&M, &o, &f2, err, sizeof err), 0);
  assert_int_equal(f1.n_nonlinear, f2.n_nonlinear);
  assert_int_equal(memcmp(f1.nl_forces, f2.nl_forces, sizeof(double) * 3 * (size_t)f1.n_nonlinear), 0);
  fc_forces_free(&f1);
  fc_forces_free(&f2);
}

/* a reach whose caller has gone (the probe says so from its fourth question, asked every 256
   samples) stops there and says why: at most 3 x 256 + 64 samples solved, the rest not; without a
   probe it runs whole (the test above) */
static int probe_calls;
static int gone_after_three(void *arg) {
  (void)arg;
  return ++probe_calls > 3;
}
static void test_reach_cancelled(void **unused) {
  (void)unused;
  double lo[FC_NT], hi[FC_NT];
  for (int t = 0; t < FC_STD_NT; t++) {
    lo[t] = M.fmin;
    hi[t] = M.fmax[t];
  }
  fc_reach r;
  char err[256];
  fc_cancel_set(gone_after_three, NULL);
  const int rc = fc_reach_run(&M, 20000, 0, lo, hi, 7, 1, &r, err, sizeof err);
  fc_cancel_set(NULL, NULL);
  assert_int_not_equal(rc, 0);
  assert_non_null(strstr(err, "cancelled"));
  int solved = 0;
  for (int i = 0; i < r.n; i++) solved += r.status[i] == FC_CONVERGED;
  if (solved < 256 || solved > 3 * 256 + 64) fail_msg("%d of 20000 samples solved after the caller left", solved);
  fc_reach_free(&r);
}

int test_reach_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_reach_same_for_any_thread_count),
      cmocka_unit_test(test_reach_cancelled),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("reach", t, setup, teardown);
}
