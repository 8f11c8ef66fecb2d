/* test_design.c: the exoskeleton design (fc_design). The LP's known answer (a one-joint deficit
 * equal to force times moment arm), an assist limit below it reported infeasible (not as a
 * number), the worked example from the command line, and a bad design file. */
#include "fc_test.h"

#include "fc_design.h"
#include "fc_kin.h"
#include "fc_static.h"
#include "fc_io.h"

#define ERRF fc_tmp("design_err.txt")
static int run_cli(const char *args) { return fc_run_cli(args, fc_tmp("design_out.txt"), ERRF); }

/* ---- design: every tendon removed, a push along the middle phalanx at MCP 0, PIP 30, DIP 0:
   its line passes through the PIP and DIP centres, so only the MCP needs assist, equal to the
   force times the MCP's distance from the line (L1 sin 30 deg) */
static void one_joint_design(fc_design_in *d, double lim_mcp) {
  memset(d, 0, sizeof *d);
  snprintf(d->name, sizeof d->name, "t");
  for (int t = 0; t < FC_STD_NT; t++) d->frac[t] = 0;
  for (int j = 0; j < 3; j++) {
    d->w[j] = 1;
    d->lim[j] = INFINITY;
  }
  d->lim[0] = lim_mcp;
  d->between = 1;
  d->np = 1;
  snprintf(d->pname[0], sizeof d->pname[0], "0,0,30,0");
  d->q[0][2] = 30 * DEG;
  d->nf[0] = 1;
  d->f[0][0][0] = 10 * cos(30 * DEG);
  d->f[0][0][1] = 10 * sin(30 * DEG);
  snprintf(d->fdesc[0][0], sizeof d->fdesc[0][0], "along the middle phalanx");
}
static void test_design_known_answer(void **u) {
  (void)u;
  fc_model m;
  load_builtin(&m, "human");
  fc_design_in *d = calloc(1, sizeof *d);
  fc_design_out *r = calloc(1, sizeof *r);
  one_joint_design(d, INFINITY);
  char err[512];
  assert_int_equal(fc_design_run(&m, d, r, err, sizeof err), 0);
  const fc_design_force *x = &r->fr[0][0];
  double expect = 10 * m.seg[0] * sin(30 * DEG); /* 250 N mm */
  assert_false(x->alone_ok);
  assert_true(x->assist_ok);
  if (fabs(x->assist[0] - expect) > 0.2 || fabs(x->assist[1]) > 0.2 || fabs(x->assist[2]) > 0.2)
    fail_msg("assist %g %g %g N mm, expected %g 0 0", x->assist[0], x->assist[1], x->assist[2], expect);
  assert_true(fabs(r->peak[0] - fabs(x->assist[0])) < 1e-9);

  /* the same with the MCP assist limited below it: infeasible, reported as such */
  memset(r, 0, sizeof *r);
  one_joint_design(d, 100);
  assert_int_equal(fc_design_run(&m, d, r, err, sizeof err), 0);
  assert_false(r->fr[0][0].assist_ok);
  assert_false(r->feasible[0]);
  assert_true(isnan(r->fr[0][0].assist[0]));
  char dir[128], p[300];
  fc_tmpdir(dir, sizeof dir, "design", "des");
  assert_int_equal(fc_mkdirs(dir, err, sizeof err), 0);
  static fc_design_figs g;
  assert_int_equal(fc_design_figures(&m, d, r, &g, err, sizeof err), 0);
  fc_prov tp = fc_test_prov("design", &m, 0);
  assert_int_equal(fc_design_write(&m, d, r, &g, NULL, &tp, dir, err, sizeof err), 0);
  snprintf(p, sizeof p, "%s/report.md", dir);
  assert_true(fc_file_has(p, "**infeasible within the limits**"));
  assert_true(fc_file_has(p, "1 required force(s) cannot be made feasible"));
  fc_rmdir(dir);

  free(d);
  free(r);
  fc_model_free(&m);
}

/* ---- design from the command line: the worked example; an infeasible limit; bad input */
/* ---- the design's LPs are exact over the slack patterns: the capacity equals the exact static
   set's strict maximum along the force, and the assist with the LP's tensions is a network
   state (J^T f = tau(t) + assist at MCP, PIP, DIP, the network solved locked with those tensions) */
static void test_design_exact(void **u) {
  (void)u;
  fc_model m;
  load_builtin(&m, "human");
  fc_design_in *d = calloc(1, sizeof *d);
  fc_design_out *r = calloc(1, sizeof *r);
  snprintf(d->name, sizeof d->name, "x");
  for (int t = 0; t < FC_STD_NT; t++) d->frac[t] = 1;
  d->frac[FC_LUM] = d->frac[FC_DI] = d->frac[FC_PI] = 0;
  for (int j = 0; j < 3; j++) {
    d->w[j] = 1;
    d->lim[j] = INFINITY;
  }
  d->ab_held = 1;
  d->np = 1;
  snprintf(d->pname[0], sizeof d->pname[0], "0,45,45,10");
  double q[FC_NJ] = {0, 45 * DEG, 45 * DEG, 10 * DEG};
  memcpy(d->q[0], q, sizeof q);
  fc_kin k;
  fc_kin_eval(&m, q, &k);
  double pal[3];
  fc_kin_strict_direction(k.R, 0, pal);
  d->nf[0] = 1;
  for (int c = 0; c < 3; c++) d->f[0][0][c] = 20 * pal[c];
  char err[512];
  assert_int_equal(fc_design_run(&m, d, r, err, sizeof err), 0);
  assert_true(r->exact[0]);
  const fc_design_force *x = &r->fr[0][0];
  assert_true(x->assist_ok);
  /* the capacity is the exact strict palmar maximum of the same tension box (ab-ad on the frame:
     the ab-ad row free, so compare with a set whose ab-ad torque is balanced by anything) */
  double lo[FC_NT], hi[FC_NT];
  for (int t = 0; t < FC_STD_NT; t++) {
    lo[t] = m.fmin;
    hi[t] = d->frac[t] > 0 ? m.fmax[t] : m.fmin;
  }
  fc_static_set ss;
  assert_int_equal(fc_static_prepare_tau(&m, q, lo, hi, NULL, 1, &ss), 0);
  fc_static_goal g;
  memset(&g, 0, sizeof g);
  g.d = pal;
  g.strict = 1;
  g.ab_tol = INFINITY;
  double cap;
  assert_int_equal(fc_static_solve(&m, &ss, &g, &cap, NULL, NULL, NULL, NULL), 0);
  fc_static_free(&ss);
  if (fabs(cap - x->capacity) > 1e-6 * (1 + cap))
    fail_msg("capacity %.9g, exact strict maximum %.9g", x->capacity, cap);
  assert_true(x->capacity < 20); /* the finger alone falls short: assist is needed */
  /* the LP's tensions and assist hold the force as the network's own state */
  fc_load ld;
  fc_load_init(&m, &ld);
  memcpy(ld.q_ref, q, sizeof ld.q_ref);
  for (int t = 0; t < FC_STD_NT; t++) ld.in[t] = (fc_input){FC_IN_WEIGHT, x->t[t]};
  fc_load_prepare(&m, &ld);
  fc_state st;
  assert_int_equal(fc_solve(&m, &ld, 1, &st), FC_CONVERGED);
  for (int j = 1; j < FC_NJ; j++) {
    double jf = 0;
    for (int c = 0; c < 3; c++) jf += k.J[c][j] * d->f[0][0][c];
    double rhs = st.net.tau_tendon[j] + x->assist[j - 1];
    if (fabs(jf - rhs) > 1e-6 * (1 + fabs(jf))) fail_msg("joint %d: J^T f %.9g, tendons + assist %.9g", j, jf, rhs);
  }
  free(d);
  free(r);
  fc_model_free(&m);
}

static void test_design_cli(void **u) {
  (void)u;
  char d[128], args[500], p[300];
  fc_tmpdir(d, sizeof d, "design", "dcli");
  snprintf(args, sizeof args, "design ../analysis/design_key_pinch.ini --out %s", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "LUM removed, DI removed, PI removed"));
  assert_true(fc_file_has(p, "## Reachable path"));
  /* the same design on the shipped sets side by side: the report says whether its conclusion
     holds, and uncertainty.csv has every set's value and the spread of each output */
  assert_true(fc_file_has(p, "## Does the answer hold across the model's uncertainty?"));
  assert_true(fc_file_has(p, "| set | `human` | `human-fit` |"));
  snprintf(p, sizeof p, "%s/uncertainty.csv", d);
  assert_true(fc_file_has(p, "output,model,value"));
  assert_true(fc_file_has(p, "peak_assist_pip_Nmm,human-fit,"));
  assert_true(fc_file_has(p, "peak_assist_pip_Nmm,max,"));
  snprintf(p, sizeof p, "%s/polytopes_worst.png", d);
  assert_true(fc_exists(p));
  snprintf(p, sizeof p, "%s/posture_03.png", d);
  assert_true(fc_exists(p));
  fc_rmdir(d);
  /* --compare none: the model alone, no comparison written */
  snprintf(args, sizeof args, "design ../analysis/design_key_pinch.ini --compare none --out %s", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/uncertainty.csv", d);
  assert_false(fc_exists(p));
  fc_rmdir(d);
  snprintf(args, sizeof args, "design ../analysis/design_key_pinch.ini --compare nosuchset --out %s", d);
  assert_int_equal(run_cli(args), 2);
  assert_false(fc_exists(d));
  snprintf(args, sizeof args, "design data/design_low_limits.ini --out %s", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "**infeasible within the limits**"));
  snprintf(p, sizeof p, "%s/design.csv", d);
  assert_true(fc_file_has(p, ",0,,,,"));
  fc_rmdir(d);
  snprintf(args, sizeof args, "design data/design_bad.ini --out %s", d);
  assert_int_equal(run_cli(args), 2);
  assert_true(fc_file_has(ERRF, "data/design_bad.ini:6: [tendons] LUM = 1.5: expected the fraction"));
  assert_false(fc_exists(d));
}

/* the robustness sentence: a joint assisted with one set and not another, or a force feasible alone
   with one and not another, is a conclusion that does not hold; the same answer with every set is
   one that does */
static void test_design_sets_sentence(void **u) {
  (void)u;
  fc_design_in d;
  memset(&d, 0, sizeof d);
  d.np = 1;
  d.nf[0] = 1;
  static fc_design_out a, b;
  memset(&a, 0, sizeof a);
  memset(&b, 0, sizeof b);
  a.peak[1] = 83.4;
  b.peak[1] = 70;
  a.fr[0][0].alone_ok = b.fr[0][0].alone_ok = 0;
  fc_design_sets s;
  memset(&s, 0, sizeof s);
  s.n = 2;
  snprintf(s.name[0], sizeof s.name[0], "human");
  snprintf(s.name[1], sizeof s.name[1], "human-fit");
  s.out[0] = &a;
  s.out[1] = &b;
  char buf[2048];
  assert_int_equal(fc_design_sets_sentence(&d, &s, buf, sizeof buf), 1);
  assert_non_null(strstr(buf, "**The conclusion holds**"));
  assert_non_null(strstr(buf, "PIP assisted"));
  b.peak[1] = 0;
  assert_int_equal(fc_design_sets_sentence(&d, &s, buf, sizeof buf), 0);
  assert_non_null(strstr(buf, "PIP assist is needed with `human` (83.4 N mm) and not with `human-fit`"));
  b.peak[1] = 70;
  b.fr[0][0].alone_ok = 1;
  assert_int_equal(fc_design_sets_sentence(&d, &s, buf, sizeof buf), 0);
  assert_non_null(strstr(buf, "1 required force the finger delivers alone with some sets and not with others"));
}

int test_design_group(int *n) {
  const struct CMUnitTest t[] = {cmocka_unit_test(test_design_known_answer), cmocka_unit_test(test_design_exact),
                                 cmocka_unit_test(test_design_cli), cmocka_unit_test(test_design_sets_sentence)};
  *n = FC_N(t);
  return cmocka_run_group_tests_name("design", t, NULL, NULL);
}
