/* test_forms.c: every crossing form of docs/model.md section 3: the moment arm is the exact derivative
 * of the excursion, dr/dq the derivative of the moment arm, the brook series joins the closed form,
 * and forms invalid over the range of motion are rejected. */
#include "fc_test.h"

static void check_form(const fc_cross *c, double lo, double hi) {
  for (int k = 0; k <= 80; k++) {
    double q = lo + (hi - lo) * k / 80.0, h = 1e-6;
    double e, r, dr, ep, rp, drp, em, rm, drm;
    fc_cross_eval(c, q, &e, &r, &dr);
    fc_cross_eval(c, q + h, &ep, &rp, &drp);
    fc_cross_eval(c, q - h, &em, &rm, &drm);
    double fd_r = (ep - em) / (2 * h), fd_dr = (rp - rm) / (2 * h);
    if (fabs(fd_r - r) > 1e-6 * (1 + fabs(r)) || fabs(fd_dr - dr) > 1e-4 * (1 + fabs(dr))) {
      char b[256];
      fc_cross_format(c, b, sizeof b);
      fail_msg("%s at q=%g: r %g vs fd %g, dr %g vs fd %g", b, q, r, fd_r, dr, fd_dr);
    }
  }
}

static void test_const_linear_pulley(void **st) {
  (void)st;
  fc_cross c;
  char err[128];
  const char *forms[] = {"const 12.0", "linear -2.54 0.47", "linear 12.53 -2.17", "pulley 5 8"};
  for (int i = 0; i < FC_N(forms); i++) {
    assert_int_equal(fc_cross_parse(&c, forms[i], err, sizeof err), 0);
    check_form(&c, -0.6, 1.9);
  }
  /* parameters enter as written: linear -2.54 +0.47 is r = -2.54 + 0.94 q */
  assert_int_equal(fc_cross_parse(&c, "linear -2.54 +0.47", err, sizeof err), 0);
  double e, r, dr;
  fc_cross_eval(&c, 1.0, &e, &r, &dr);
  assert_float_equal(r, -2.54 + 0.94, 1e-12);
  assert_float_equal(e, (-2.54 + 0.47) * 1.0, 1e-12);
}

static void test_brook_series_joins(void **st) {
  (void)st;
  fc_cross c;
  char err[128];
  assert_int_equal(fc_cross_parse(&c, "brook 8.32 8.32", err, sizeof err), 0);
  check_form(&c, -0.6, 1.6);
  check_form(&c, -0.06, 0.06); /* across the series / closed-form switch at |q| = 0.05 */
  /* at the switch both branches agree to rounding */
  double e1, r1, d1, e2, r2, d2;
  fc_cross_eval(&c, 0.05 - 1e-12, &e1, &r1, &d1);
  fc_cross_eval(&c, 0.05 + 1e-12, &e2, &r2, &d2);
  assert_float_equal(r1, r2, 1e-9);
  assert_float_equal(e1, e2, 1e-9);
  assert_float_equal(d1, d2, 1e-7);
  /* r(0) = d: the curved bowstring adds nothing at the straight joint */
  fc_cross_eval(&c, 0, &e1, &r1, &d1);
  assert_float_equal(r1, 8.32, 1e-15);
  assert_float_equal(e1, 0, 1e-15);
  /* the moment arm grows with flexion (y > 0), as a bowstringing flexor's does */
  fc_cross_eval(&c, 1.5, &e2, &r2, &d2);
  assert_true(r2 > r1 + 1);
}

static void test_table_monotone_cubic(void **st) {
  (void)st;
  /* a model with a table crossing covering the MCP range: MyoHand FDP moment arms */
  fc_model m;
  load_builtin(&m, "human");
  char err[256];
  fc_cross *c = &m.el[fc_element_index(&m, "P")].cross[FC_MCP];
  assert_int_equal(
      fc_cross_parse(c, "table -30:9.6 0:9.6 15:9.3 30:10.5 45:12.0 60:13.3 75:14.2 90:14.4", err, sizeof err), 0);
  assert_int_equal(fc_model_finish(&m, err, sizeof err), 0);
  check_form(c, m.qmin[FC_MCP] + 1e-4, m.qmax[FC_MCP] - 1e-4); /* a difference across the table's end is one-sided */
  /* through the points, and monotone between monotone points (Steffen) */
  double e, r, dr;
  fc_cross_eval(c, 45 * DEG, &e, &r, &dr);
  assert_float_equal(r, 12.0, 1e-12);
  double prev = -1;
  for (double a = 30; a <= 90; a += 0.5) {
    fc_cross_eval(c, a * DEG, &e, &r, &dr);
    assert_true(r >= prev - 1e-12);
    prev = r;
  }
  fc_model_free(&m);
}

static void test_invalid_forms_rejected(void **st) {
  (void)st;
  fc_model m;
  load_builtin(&m, "human");
  char err[256];
  /* a pulley past its geometric limit inside the PIP range: a cos(q/2) > d sin(q/2) fails */
  fc_cross *c = &m.el[fc_element_index(&m, "P")].cross[FC_PIP];
  assert_int_equal(fc_cross_parse(c, "pulley 10 2", err, sizeof err), 0);
  assert_int_equal(fc_model_finish(&m, err, sizeof err), -1);
  assert_non_null(strstr(err, "element P, joint pip"));
  /* a table not covering the range */
  assert_int_equal(fc_cross_parse(c, "table 0:6 30:6.5 60:7", err, sizeof err), 0);
  assert_int_equal(fc_model_finish(&m, err, sizeof err), -1);
  assert_non_null(strstr(err, "range of motion"));
  /* syntax */
  assert_int_equal(fc_cross_parse(c, "const", err, sizeof err), -1);
  assert_int_equal(fc_cross_parse(c, "bend 1 2", err, sizeof err), -1);
  assert_int_equal(fc_cross_parse(c, "const nan", err, sizeof err), -1);
  assert_int_equal(fc_cross_parse(c, "table 0:1 0:2 5:3", err, sizeof err), -1);
  fc_model_free(&m);
}

int test_forms_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_const_linear_pulley),
      cmocka_unit_test(test_brook_series_joins),
      cmocka_unit_test(test_table_monotone_cubic),
      cmocka_unit_test(test_invalid_forms_rejected),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("crossing forms", t, NULL, NULL);
}
