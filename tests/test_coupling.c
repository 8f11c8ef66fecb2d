/* test_coupling.c: PIP:DIP coupling envelopes (src/analysis/coupling): the nominal finger and a
 * population of perturbed ones. */
#include "fc_test.h"

#include "fc_io.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fc_coupling.h"

#include <gsl/gsl_rng.h>

static fc_model M;

static int setup(void **st) {
  (void)st;
  return fc_model_builtin(&M, "human") ? -1 : 0;
}
/* the protocol on 12 fingers drawn by pert (30 steps a branch, seed 3, two threads, the nominal
   finger's reach from 300 samples) */
static int run12(fc_perturb pert, fc_coupling *c, char *err, size_t errsz) {
  const fc_coupling_opts o = {.fingers = 12,
                              .pert = pert,
                              .pull_fdp = 12,
                              .pull_ed = 6,
                              .steps = 30,
                              .seed = 3,
                              .threads = 2,
                              .reach_samples = 300};
  return fc_coupling_run(&M, &o, c, err, errsz);
}

static int teardown(void **st) {
  (void)st;
  fc_model_free(&M);
  return 0;
}

static void test_coupling_nominal_and_population(void **unused) {
  (void)unused;
  fc_coupling c;
  char err[256];
  const fc_perturb abs2 = {2, 40, 0, 0};
  assert_int_equal(run12(abs2, &c, err, sizeof err), 0);
  /* the nominal finger flexes PIP and DIP together: a positive DIP:PIP slope */
  assert_true(c.slope_nominal > 0.2);
  assert_true(c.slope_p5 <= c.slope_med && c.slope_med <= c.slope_p95);
  int any = 0;
  for (int b = 0; b < c.nbins; b++) {
    const double *e = c.env + (size_t)b * 6;
    if (e[0] == 0) continue;
    any++;
    assert_true(e[1] <= e[2] + 1e-12 && e[2] <= e[3] + 1e-12 && e[3] <= e[4] + 1e-12 && e[4] <= e[5] + 1e-12);
  }
  assert_true(any > 5);
  /* the end states are the nominal trace's last: the same equilibria as one continuation from
     the start to each branch's end */
  assert_true(c.end_ok[0] && c.end_ok[1]);
  assert_float_equal(c.end_v[0][FC_PIP], c.pip[30], 0);
  assert_float_equal(c.end_v[1][FC_DIP], c.dip[61], 0);
  {
    fc_load ld;
    fc_load_init(&M, &ld);
    fc_drive da, db, dc;
    fc_input in[FC_NT];
    memcpy(in, ld.in, sizeof in);
    in[fc_tendon_index(&M, "FDP")] = (fc_input){FC_IN_PULL, 12};
    fc_drive_at(&M, ld.in, 0, &da);
    fc_drive_at(&M, in, 1, &db);
    in[fc_tendon_index(&M, "FDP")] = (fc_input){FC_IN_SOFT, 0};
    in[fc_tendon_index(&M, "ED")] = (fc_input){FC_IN_PULL, 6};
    fc_drive_at(&M, in, 1, &dc);
    double v[FC_MAXV] = {0};
    memcpy(v, ld.q_ref, sizeof ld.q_ref);
    fc_info inf = {0};
    assert_int_equal(fc_solve_path(&M, &ld, &da, &db, NULL, v, &inf), FC_CONVERGED);
    for (int j = 0; j < FC_NJ; j++) assert_float_equal(v[j], c.end_v[0][j], 1e-7);
    assert_int_equal(fc_solve_path(&M, &ld, &db, &dc, NULL, v, &inf), FC_CONVERGED);
    for (int j = 0; j < FC_NJ; j++) assert_float_equal(v[j], c.end_v[1][j], 1e-7);
  }
  /* +-2 mm turns some of the model's arms over (the smallest, E at the ab, is 0.5 mm), and only
     arms within 2 mm of zero; no stiffness (120 N mm/rad at least) comes near the floor at +-40 */
  assert_true(c.nflip_fingers > 0 && c.nflip_fingers <= 11);
  assert_int_equal(c.nclip_fingers, 0);
  int nfl = 0;
  for (int e = 0; e < M.ne; e++)
    for (int j = 0; j < FC_NJ; j++) {
      if (!c.flips[e * FC_NJ + j]) continue;
      nfl++;
      assert_int_equal(M.el[e].cross[j].form, FC_FORM_CONST);
      assert_true(fabs(M.el[e].cross[j].p[0]) < 2);
    }
  assert_true(nfl > 0);
  fc_coupling_free(&c);
  /* a half-width below the smallest arm turns none over; one far above the stiffnesses floors some */
  const fc_perturb small = {0.45, 1e4, 0, 0};
  assert_int_equal(run12(small, &c, err, sizeof err), 0);
  assert_int_equal(c.nflip_fingers, 0);
  assert_true(c.nclip_fingers > 0);
  fc_coupling_free(&c);
  /* the default draw is relative and log-normal: in 400 fingers every crossing keeps the sign of
     its arm at every angle of the range and every stiffness stays positive, the log of each arm's
     scale has the SD asked for, and the population's coupling has a spread around the nominal */
  fc_perturb def;
  fc_coupling_perturb_default(&def);
  gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(g, 7);
  double s1 = 0, s2 = 0;
  int ns = 0, turned = 0;
  for (int f = 0; f < 400; f++) {
    fc_model P;
    assert_int_equal(fc_model_copy(&P, &M), 0);
    int flips[FC_MAXE * FC_NJ] = {0};
    assert_int_equal(fc_coupling_perturb_apply(&P, g, &def, flips), 0);
    char e2[256];
    assert_int_equal(fc_model_finish(&P, e2, sizeof e2), 0);
    for (int e = 0; e < M.ne; e++)
      for (int j = 0; j < FC_NJ; j++) {
        if (M.el[e].cross[j].form == FC_FORM_NONE) continue;
        for (int a = 0; a <= 8; a++) {
          double q = M.qmin[j] + (M.qmax[j] - M.qmin[j]) * a / 8, ex, r0, r1, dr;
          fc_cross_eval(&M.el[e].cross[j], q, &ex, &r0, &dr);
          fc_cross_eval(&P.el[e].cross[j], q, &ex, &r1, &dr);
          if (r0 * r1 < 0) turned++;
          if (a == 4 && fabs(r0) > 1e-9) {
            double l = log(r1 / r0);
            s1 += l;
            s2 += l * l;
            ns++;
          }
        }
      }
    for (int j = 0; j < FC_NJ; j++) assert_true(P.kj[j] > 0);
    fc_model_free(&P);
  }
  gsl_rng_free(g);
  assert_int_equal(turned, 0);
  double sd = sqrt(s2 / ns - (s1 / ns) * (s1 / ns));
  assert_true(fabs(sd - def.arm_sd) < 0.02);
  assert_int_equal(run12(def, &c, err, sizeof err), 0);
  assert_int_equal(c.nflip_fingers, 0);
  assert_true(c.slope_p5 < c.slope_nominal && c.slope_nominal < c.slope_p95);
  fc_coupling_free(&c);
}

/* a coupling whose caller has gone (the probe says so from its third question) stops between
   fingers and says why, rather than tracing the rest; without a probe it runs whole */
static int probe_calls;
static int gone_after_two(void *arg) {
  (void)arg;
  return ++probe_calls > 2;
}
static void test_coupling_cancelled(void **unused) {
  (void)unused;
  fc_coupling c;
  char err[400];
  const fc_coupling_opts o = {.fingers = 40,
                              .pert = {0},
                              .pull_fdp = 12,
                              .pull_ed = 6,
                              .steps = 30,
                              .seed = 3,
                              .threads = 1,
                              .reach_samples = 0};
  probe_calls = 0;
  fc_cancel_set(gone_after_two, NULL);
  int rc = fc_coupling_run(&M, &o, &c, err, sizeof err);
  fc_cancel_set(NULL, NULL);
  assert_int_not_equal(rc, 0);
  assert_non_null(strstr(err, "cancelled"));
  int traced = 0;
  for (int i = 0; i < c.nf; i++) traced += c.ok[i] == 1;
  assert_true(traced <= 2);
  fc_coupling_free(&c);
}

int test_coupling_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_coupling_nominal_and_population),
      cmocka_unit_test(test_coupling_cancelled),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("coupling", t, setup, teardown);
}
