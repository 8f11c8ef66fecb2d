/* test_sens.c: parameter sensitivities of steady states (fc_sens) against central finite
 * differences of full solves: a free finger (brook's nonlinear moment arms), a joint held on its
 * limit, a welded and a pinned tip, a locked posture, the topology variants (a moving muscle
 * origin, bands from a bone), and the fit's Jacobian built from them. The derivatives of the
 * posture, the element tensions
 * and the fingertip force must agree to 1e-5 of their size. */
#include "fc_test.h"

#include "fc_fit.h"
#include "fc_sens.h"

typedef struct {
  const char *model;
  const char *inputs;
  const char *from; /* NULL: the model's rest posture */
  fc_contact_kind contact;
  int locked;
  const char *params[6];
} sens_case;

static void build_load(const fc_model *m, const sens_case *c, fc_load *ld) {
  fc_load_init(m, ld);
  set_inputs(ld, c->inputs);
  if (c->from) {
    double q[FC_NJ];
    char err[256];
    assert_int_equal(fc_posture_parse(m, c->from, q, err, sizeof err), 0);
    memcpy(ld->q_ref, q, sizeof q);
  }
  ld->contact = c->contact;
  if (c->contact) memcpy(ld->q_rest, ld->q_ref, sizeof ld->q_rest); /* as `solve --contact` does */
  fc_load_prepare(m, ld);
}

static double vmax(const double *a, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s = fmax(s, fabs(a[i]));
  return s;
}

/* |a - b|_inf <= 1e-5 |b|_inf (+ a floor for quantities that do not move) */
static void agree(const char *what, const char *par, const double *ift, const double *fd, int n, double floor_abs) {
  double d[FC_MAXE + FC_MAXV];
  for (int i = 0; i < n; i++) d[i] = ift[i] - fd[i];
  double err = vmax(d, n), ref = vmax(fd, n);
  if (err > 1e-5 * ref + floor_abs) {
    fprintf(stderr, "sensitivity of %s to %s: IFT and finite differences differ by %.3g (size %.3g)\n", what, par, err,
            ref);
    for (int i = 0; i < n; i++) fprintf(stderr, "  [%d] ift %.10g fd %.10g\n", i, ift[i], fd[i]);
  }
  assert_true(err <= 1e-5 * ref + floor_abs);
}

static void check_case(const sens_case *c, int expect_limit, int *moved) {
  fc_model m;
  char merr[300];
  assert_int_equal(fc_model_open(&m, c->model, merr, sizeof merr), 0);
  m.tol_joint = 1e-12; /* the reference differences need tight solves */
  m.tol_node = 1e-13;
  char err[512];
  fc_fitpar par[6];
  memset(par, 0, sizeof par);
  int np = 0;
  for (; np < 6 && c->params[np]; np++)
    assert_int_equal(fc_fit_par_resolve(&m, c->params[np], &par[np], err, sizeof err), 0);
  fc_load ld;
  build_load(&m, c, &ld);
  fc_state st;
  assert_int_equal(fc_solve(&m, &ld, c->locked, &st), FC_CONVERGED);
  if (expect_limit >= 0) assert_int_not_equal(st.info.on_limit[expect_limit], 0);
  fc_sens_ws *ws = fc_sens_alloc(&m);
  assert_non_null(ws);
  static fc_sens s;
  assert_int_equal(fc_sens_state(ws, &ld, c->locked, &st, par, np, &s, err, sizeof err), 0);
  for (int k = 0; k < np; k++) {
    double p0 = par[k].kind == FC_P_CROSS_SCALE ? 1 : par[k].base;
    double h = 1e-4 * (fabs(p0) > 1e-3 ? fabs(p0) : 1);
    fc_state sp[2];
    for (int side = 0; side < 2; side++) {
      double pv = p0 + (side ? -h : h);
      fc_model mp;
      assert_int_equal(fc_fit_par_apply(&m, &par[k], 1, &pv, &mp, err, sizeof err), 0);
      fc_load lp;
      build_load(&mp, c, &lp);
      assert_int_equal(fc_solve(&mp, &lp, c->locked, &sp[side]), FC_CONVERGED);
      fc_model_free(&mp);
    }
    double fq[FC_NJ], fT[FC_MAXE], ftip[3];
    for (int j = 0; j < FC_NJ; j++) fq[j] = (sp[0].v[j] - sp[1].v[j]) / (2 * h);
    for (int e = 0; e < m.ne; e++) fT[e] = (sp[0].net.T[e] - sp[1].net.T[e]) / (2 * h);
    for (int a = 0; a < 3; a++) ftip[a] = (sp[0].f_base[a] - sp[1].f_base[a]) / (2 * h);
    if (!c->locked) agree("the posture", par[k].name, s.dv[k], fq, FC_NJ, 1e-10);
    agree("the tensions", par[k].name, s.dT[k], fT, m.ne, 1e-8);
    if (c->contact) agree("the tip force", par[k].name, s.dtip[k], ftip, 3, 1e-8);
    if (expect_limit >= 0) assert_true(s.dv[k][expect_limit] == 0); /* a joint on its limit stays there */
    if (vmax(fT, m.ne) > 1e-4 || (!c->locked && vmax(fq, FC_NJ) > 1e-5)) (*moved)++;
  }
  fc_sens_free(ws);
  fc_model_free(&m);
}

static void test_sens_free(void **u) {
  (void)u;
  sens_case c = {"brook", "FDP=weight:8 ED=weight:3",
                 NULL,    FC_CONTACT_NONE,
                 0,       {"P.pip", "P.pip.2", "E2.K", "joint.pip.K", "joint.dip.rest_deg", "L.mcp.scale"}};
  int moved = 0;
  check_case(&c, -1, &moved);
  assert_true(moved >= 4); /* the comparison is not between zeros */
}

static void test_sens_limited(void **u) {
  (void)u;
  sens_case c = {"human", "FDP=free FDS=free LUM=free DI=free PI=free ED=weight:60",
                 NULL,    FC_CONTACT_NONE,
                 0,       {"E.mcp", "joint.mcp.K", "EP3.K", "joint.dip.rest_deg", "TP3.dip", NULL}};
  int moved = 0;
  check_case(&c, FC_PIP, &moved);
  assert_true(moved >= 3);
}

static void test_sens_contact(void **u) {
  (void)u;
  sens_case c = {"human",
                 "FDP=weight:10 ED=weight:2",
                 "0,45,45,10",
                 FC_CONTACT_WELD,
                 0,
                 {"contact.k_env", "contact.k_rot", "segment.middle", "P.dip", "joint.pip.K", "E2.K"}};
  int moved = 0;
  check_case(&c, -1, &moved);
  assert_true(moved >= 3);
  sens_case pin = {"brook",
                   "FDS=weight:10 DI=weight:3",
                   "0,40,50,20",
                   FC_CONTACT_PIN,
                   0,
                   {"contact.k_env", "segment.distal", "S.pip", "ID.mcp", NULL, NULL}};
  moved = 0;
  check_case(&pin, -1, &moved);
  assert_true(moved >= 2);
}

/* the topology variants: a muscle whose origin moves with a node (the lumbrical on FDP), and
   passive bands from a bone (the oblique retinacular ligaments) */
static void test_sens_variants(void **u) {
  (void)u;
  int moved = 0;
  sens_case lf = {"lum_from_fdp",
                  "FDP=weight:12 LUM=weight:5 ED=weight:3 DI=weight:2 PI=weight:2",
                  NULL,
                  FC_CONTACT_NONE,
                  0,
                  {"L.mcp", "P0.K", "P.pip", "L.K", NULL, NULL}};
  check_case(&lf, -1, &moved);
  assert_true(moved >= 2);
  moved = 0;
  sens_case orl = {"orl", "FDP=free FDS=free LUM=free DI=free PI=free ED=weight:20", NULL, FC_CONTACT_NONE,
                   0,     {"ORLu.K", "ORLu.pip", "ORLr.K", "TP3.dip", NULL, NULL}};
  check_case(&orl, -1, &moved);
  assert_true(moved >= 2);
}

static void test_sens_locked(void **u) {
  (void)u;
  sens_case c = {"human", "FDP=weight:10 ED=weight:5 LUM=weight:2",       "0,45,45,10", FC_CONTACT_NONE,
                 1,       {"EP3.K", "E2.pip", "TD3.K", "L.K", NULL, NULL}};
  int moved = 0;
  check_case(&c, -1, &moved);
  assert_true(moved >= 2);
}

/* the fit's Jacobian by the implicit function theorem equals central differences of full solves,
   for the shipped fits (fingertip forces under a weld; angles of free fingers, maximal forces and
   excursions, which are differenced either way), away from the base values and with a group */
static void test_sens_fit_jacobian(void **u) {
  (void)u;
  /* and act-fit with FDP's DIP:PIP arm ratio free (P.dip.per_pip), read from a copy beside the tests */
  char cwd[512], ratio[700];
  assert_non_null(getcwd(cwd, sizeof cwd));
  {
    FILE *f = fopen("../analysis/calibration/act-fit.ini", "r");
    assert_non_null(f);
    static char text[16384], out[20000];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = 0;
    char *at = strstr(text, "file = data/");
    assert_non_null(at);
    *at = 0;
    snprintf(out, sizeof out, "%sfile = %s/../analysis/calibration/data/%s\nP.dip.per_pip = 0.2..1.2\n", text, cwd,
             at + strlen("file = data/"));
    snprintf(ratio, sizeof ratio, "%s", fc_tmp("ratio_fit.ini"));
    fc_write_file(ratio, out);
  }
  const char *files[3] = {"../analysis/calibration/act-fit.ini", "../analysis/calibration/human-fit.ini", ratio};
  for (int fi = 0; fi < 3; fi++) {
    fc_fitspec s;
    fc_model b;
    char err[1000];
    assert_int_equal(fc_fit_load_all(files[fi], NULL, &s, &b, err, sizeof err), 0);
    s.threads = 2;
    int n = fc_fit_nvalues(&s) + s.npar, np = s.npar, ngrad = 0, ngroup = 0;
    for (int r = 0; r < s.nrow; r++) ngrad += fc_fit_row_has_grad(&s, r);
    for (int k = 0; k < np; k++) ngroup += s.par[k].kind == FC_P_GROUP;
    /* the ACT forces; the cadaver extension angles; with an arm ratio free, none (it ties the DIP
       crossing to the PIP one, which single-atom sensitivities do not follow: every row differenced,
       the IFT Jacobian then the differences' own) */
    assert_true(fi == 2 ? ngrad == 0 : ngrad >= (fi == 0 ? 6 : 1));
    if (fi == 2) assert_int_equal(s.par[np - 1].kind, FC_P_ARM_RATIO);
    double *J1 = malloc(sizeof(double) * (size_t)(n * np)), *J0 = malloc(sizeof(double) * (size_t)(n * np)),
           p[FC_FIT_MAXP];
    for (int k = 0; k < np; k++) {
      p[k] = s.par[k].base * (s.par[k].kind == FC_P_GROUP ? 1.1 : 1.05);
      if (p[k] > s.par[k].hi) p[k] = s.par[k].hi;
      if (p[k] < s.par[k].lo) p[k] = s.par[k].lo;
    }
    assert_int_equal(fc_fit_jacobian(&b, &s, p, 1, J1), 0);
    assert_int_equal(fc_fit_jacobian(&b, &s, p, 0, J0), 0);
    int nonzero = 0;
    for (int k = 0; k < np; k++) {
      double sc = 0;
      for (int i = 0; i < n; i++) sc = fmax(sc, fabs(J0[i * np + k]));
      for (int i = 0; i < n; i++) {
        if (fabs(J0[i * np + k]) > 1e-6 * sc) nonzero++;
        if (fabs(J1[i * np + k] - J0[i * np + k]) > 1e-5 * sc + 1e-12)
          fail_msg("%s: d residual %d / d %s: IFT %.9g, differences %.9g (column scale %.3g)", files[fi], i,
                   s.par[k].name, J1[i * np + k], J0[i * np + k], sc);
      }
    }
    assert_true(nonzero > np); /* the comparison is not between zeros */
    if (fi == 0) assert_true(ngroup >= 1);
    free(J1);
    free(J0);
    fc_fit_spec_free(&s);
    fc_model_free(&b);
  }
}

/* the command line: `solve --sens` prints the library's numbers; a bad name is refused */
static void test_sens_cli(void **u) {
  (void)u;
  const char *outf = fc_tmp("sens_out.json"), *errf = fc_tmp("sens_err.txt");
  assert_int_equal(
      fc_run_cli("solve --json --from 0,45,45,10 --contact weld FDP=weight:10 --sens P.dip,contact.k_env", outf, errf),
      0);
  assert_true(fc_file_has(outf, "\"sensitivities\""));
  assert_true(fc_file_has(outf, "\"P.dip\": {\"d_q_deg\""));
  assert_true(fc_file_has(outf, "d_tip_force_measured_N"));
  /* the number printed is the library's */
  fc_model m;
  load_builtin(&m, "human");
  fc_load ld;
  sens_case c = {"human", "FDP=weight:10", "0,45,45,10", FC_CONTACT_WELD, 0, {NULL}};
  build_load(&m, &c, &ld);
  fc_state st;
  assert_int_equal(fc_solve(&m, &ld, 0, &st), FC_CONVERGED);
  fc_fitpar par;
  memset(&par, 0, sizeof par);
  char err[256];
  assert_int_equal(fc_fit_par_resolve(&m, "P.dip", &par, err, sizeof err), 0);
  fc_sens_ws *ws = fc_sens_alloc(&m);
  static fc_sens s;
  assert_int_equal(fc_sens_state(ws, &ld, 0, &st, &par, 1, &s, err, sizeof err), 0);
  fc_sens_free(ws);
  char want[64];
  snprintf(want, sizeof want, "\"dip\": %.10g}", s.dv[0][FC_DIP] / DEG);
  assert_true(fc_file_has(outf, want));
  fc_model_free(&m);
  assert_int_equal(fc_run_cli("solve FDP=weight:10 --sens Q.dip", outf, errf), 2);
  assert_true(fc_file_has(errf, "'Q' is no element"));
  assert_int_equal(fc_run_cli("solve FDP=weight:10 --sens group.bands", outf, errf), 2);
  assert_true(fc_file_has(errf, "plain parameter names"));
}

int test_sens_group(int *ntests) {
  const struct CMUnitTest t[] = {cmocka_unit_test(test_sens_free),     cmocka_unit_test(test_sens_limited),
                                 cmocka_unit_test(test_sens_contact),  cmocka_unit_test(test_sens_locked),
                                 cmocka_unit_test(test_sens_variants), cmocka_unit_test(test_sens_fit_jacobian),
                                 cmocka_unit_test(test_sens_cli)};
  *ntests = FC_N(t);
  return cmocka_run_group_tests_name("sens", t, NULL, NULL);
}
