/* test_dyn.c: the dynamic model. The network-built right-hand side equals the dissertation's
 * explicit 35-state equations (docs/model.md appendix); the undamped model balances power; the direct
 * solver equals the long-time limit of both integrators; friction makes the order of pulls
 * matter, and without it the order does not. */
#include "fc_test.h"

/* the explicit appendix equations for the default topology, in tension form */
static void explicit_rhs(const fc_model *m, const double *q, const double *w, const double *vn, const double *F,
                         const double *T, const double *Xd, const double r[FC_MAXE][FC_NJ], double *dF, double *dT,
                         double *dv, double *dw) {
#define E_(name) fc_element_index(m, name)
#define K_(name) m->el[E_(name)].K
#define R(name, j) r[E_(name)][j]
#define FF(name) F[E_(name)]
  enum { T_ = 0, IP23, ID23, L23, EP3, ED3 };
  double w1 = w[FC_MCP], w1ab = w[FC_AB], w2 = w[FC_PIP], w3 = w[FC_DIP];
  (void)q;
  dF[E_("P")] = K_("P") * (Xd[FC_FDP] - R("P", 1) * w1 - R("P", 0) * w1ab - R("P", 2) * w2 - R("P", 3) * w3);
  dF[E_("S")] = K_("S") * (Xd[FC_FDS] - R("S", 1) * w1 - R("S", 0) * w1ab - R("S", 2) * w2);
  dF[E_("E")] = K_("E") * (Xd[FC_ED] - R("E", 1) * w1 - R("E", 0) * w1ab - vn[T_]);
  dF[E_("E2")] = K_("E2") * (vn[T_] - R("E2", 2) * w2);
  dF[E_("EP3")] = K_("EP3") * (vn[T_] - R("EP3", 2) * w2 - vn[EP3]);
  dF[E_("ED3")] = K_("ED3") * (vn[T_] - R("ED3", 2) * w2 - vn[ED3]);
  dF[E_("TP3")] = K_("TP3") * (vn[EP3] - R("TP3", 3) * w3);
  dF[E_("TD3")] = K_("TD3") * (vn[ED3] - R("TD3", 3) * w3);
  dF[E_("IP")] = K_("IP") * (Xd[FC_PI] - R("IP", 1) * w1 - R("IP", 0) * w1ab - vn[IP23]);
  dF[E_("IP2")] = K_("IP2") * (vn[IP23] - R("IP2", 2) * w2);
  dF[E_("IP3")] = K_("IP3") * (vn[IP23] - vn[EP3] - R("IP3", 2) * w2);
  dF[E_("ID")] = K_("ID") * (Xd[FC_DI] - R("ID", 1) * w1 - R("ID", 0) * w1ab - vn[ID23]);
  dF[E_("ID2")] = K_("ID2") * (vn[ID23] - R("ID2", 2) * w2);
  dF[E_("ID3")] = K_("ID3") * (vn[ID23] - R("ID3", 2) * w2 - vn[ED3]);
  dF[E_("L")] = K_("L") * (Xd[FC_LUM] - R("L", 1) * w1 - R("L", 0) * w1ab - vn[L23]);
  dF[E_("L2")] = K_("L2") * (vn[L23] - R("L2", 2) * w2);
  dF[E_("L3")] = K_("L3") * (vn[L23] - vn[ED3] - R("L3", 2) * w2);
  for (int j = 0; j < FC_NJ; j++) dT[j] = m->kj[j] * w[j];
  double mm = m->node_mass, c = m->node_damping;
  dv[T_] = (FF("E") - FF("E2") - FF("EP3") - FF("ED3") - c * vn[T_]) / mm;
  dv[IP23] = (FF("IP") - FF("IP2") - FF("IP3") - c * vn[IP23]) / mm;
  dv[ID23] = (FF("ID") - FF("ID2") - FF("ID3") - c * vn[ID23]) / mm;
  dv[L23] = (FF("L") - FF("L2") - FF("L3") - c * vn[L23]) / mm;
  dv[EP3] = (FF("EP3") + FF("IP3") - FF("TP3") - c * vn[EP3]) / mm;
  dv[ED3] = (FF("ED3") + FF("ID3") + FF("L3") - FF("TD3") - c * vn[ED3]) / mm;
  double re2 = R("E2", 2);
  dw[FC_MCP] = (R("P", 1) * FF("P") + R("S", 1) * FF("S") + R("E", 1) * FF("E") + R("IP", 1) * FF("IP") +
                R("ID", 1) * FF("ID") + R("L", 1) * FF("L") - T[FC_MCP] - m->bj[FC_MCP] * w1) /
               m->Ij[FC_MCP];
  dw[FC_AB] = (R("P", 0) * FF("P") + R("S", 0) * FF("S") + R("E", 0) * FF("E") + R("IP", 0) * FF("IP") +
               R("ID", 0) * FF("ID") + R("L", 0) * FF("L") - T[FC_AB] - m->bj[FC_AB] * w1ab) /
              m->Ij[FC_AB];
  dw[FC_PIP] = (R("P", 2) * FF("P") + R("S", 2) * FF("S") + re2 * (FF("E2") + FF("IP2") + FF("ID2") + FF("L2")) +
                R("IP3", 2) * FF("IP3") + R("ID3", 2) * FF("ID3") + R("L3", 2) * FF("L3") + R("ED3", 2) * FF("ED3") +
                R("EP3", 2) * FF("EP3") - T[FC_PIP] - m->bj[FC_PIP] * w2) /
               m->Ij[FC_PIP];
  dw[FC_DIP] =
      (R("P", 3) * FF("P") + R("TP3", 3) * (FF("TP3") + FF("TD3")) - T[FC_DIP] - m->bj[FC_DIP] * w3) / m->Ij[FC_DIP];
#undef E_
#undef K_
#undef R
#undef FF
}

static void test_rhs_equals_explicit_35_state(void **unused) {
  (void)unused;
  const char *sets[] = {"human", "brook"};
  for (int s = 0; s < 2; s++) {
    fc_model m;
    load_builtin(&m, sets[s]);
    fc_load ld;
    fc_load_init(&m, &ld);
    set_inputs(&ld, "FDP=pull:5 FDS=pull:5 ED=pull:5 LUM=pull:5 DI=pull:5 PI=pull:5");
    fc_load_prepare(&m, &ld);
    fc_sys sys;
    memset(&sys, 0, sizeof sys);
    sys.m = &m;
    sys.ld = &ld;
    sys.ramp_s = 0;
    fc_drive_at(&m, ld.in, 1, &sys.drive);
    sys.drive0 = sys.drive;
    const int nv = fc_nvars(&m);
    /* every element taut: hood nodes 3 mm, band nodes 1 mm, a posture and velocities off rest */
    double y[2 * FC_MAXV] = {0};
    double qq[4] = {0.03, 0.5, 0.47, 0.2}, xn[6] = {3, 3, 3, 3, 1, 1};
    for (int j = 0; j < 4; j++) y[j] = ld.q_ref[j] + (qq[j] - ld.q_ref[j]) * 0.02;
    for (int i = 0; i < 6; i++) {
      y[FC_NJ + i] = xn[i];
      y[nv + FC_NJ + i] = 0.1 * (i + 1) - 0.3;
    }
    for (int j = 0; j < 4; j++) y[nv + j] = 0.2 * (j + 1) - 0.5;
    double f[2 * FC_MAXV], dFn[FC_MAXE], Xd[FC_NT] = {1, -2, 0.5, 3, -1, 2};
    fc_sys_rhs(0, y, f, &sys);
    fc_sys_tension_rates(&sys, 0, y, Xd, dFn);
    fc_drive d;
    fc_drive_at(&m, ld.in, 1, &d);
    fc_netout o;
    fc_net_energy(&m, &ld, &d, y, NULL, NULL, &o);
    for (int k = 0; k < m.ne; k++) assert_true(o.delta[k] > 0);
    double T[FC_NJ], dF[FC_MAXE], dT[FC_NJ], dv[6], dw[FC_NJ];
    for (int j = 0; j < FC_NJ; j++) T[j] = m.kj[j] * (y[j] - ld.q_rest[j]);
    explicit_rhs(&m, y, y + nv, y + nv + FC_NJ, o.T, T, Xd, o.r, dF, dT, dv, dw);
    for (int k = 0; k < m.ne; k++) assert_float_equal(dFn[k], dF[k], 1e-9 * (1 + fabs(dF[k])));
    for (int i = 0; i < 6; i++) assert_float_equal(f[nv + FC_NJ + i], dv[i], 1e-9 * (1 + fabs(dv[i])));
    for (int j = 0; j < FC_NJ; j++) {
      assert_float_equal(f[nv + j], dw[j], 1e-9 * (1 + fabs(dw[j])));
      assert_float_equal(f[j], y[nv + j], 0);           /* dq/dt = w */
      assert_float_equal(m.kj[j] * f[j], dT[j], 1e-12); /* dT/dt = K_j w */
    }
    fc_model_free(&m);
  }
}

static void test_power_balance(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  /* undamped joints, lightly damped nodes (their dissipation is counted) */
  fc_load ld;
  fc_load_init(&m, &ld);
  set_inputs(&ld, "FDP=pull:2 ED=weight:3 DI=hard");
  fc_load_prepare(&m, &ld);
  fc_sys sys;
  memset(&sys, 0, sizeof sys);
  sys.m = &m;
  sys.ld = &ld;
  sys.ramp_s = 2e-3;
  fc_drive_at(&m, ld.in, 0, &sys.drive0);
  fc_drive_at(&m, ld.in, 1, &sys.drive);
  for (int j = 0; j < FC_NJ; j++) m.bj[j] = 0.01;
  const int nv = fc_nvars(&m);
  double y[2 * FC_MAXV] = {0};
  memcpy(y, ld.q_ref, sizeof ld.q_ref);
  double dt = fc_rk4_dt(&m) * 0.1, t = 0, E0, P, D, E, work = 0;
  fc_sys_energy(&sys, 0, y, &E0, &P, &D);
  double Pprev = P - D;
  long n = (long)(3e-3 / dt);
  for (long i = 0; i < n; i++) {
    fc_rk4_step(&sys, t, dt, y);
    t += dt;
    fc_sys_energy(&sys, t, y, &E, &P, &D);
    work += 0.5 * dt * (Pprev + P - D);
    Pprev = P - D;
  }
  (void)nv;
  assert_true(fabs(work) > 0.1); /* the inputs did real work */
  if (!(fabs(E - E0 - work) < 2e-3 * fabs(work))) fail_msg("stored %g, work in %g", E - E0, work);
  fc_model_free(&m);
}

typedef struct {
  const char *set, *specs, *posture;
  int contact;
} dcase;

static void test_direct_equals_long_time_limit(void **unused) {
  (void)unused;
  const dcase cases[] = {
      {"human", "FDP=weight:10 ED=weight:5", NULL, 0},
      {"human", "FDP=pull:5", NULL, 0}, /* extensors slack */
      {"human", "ED=pull:6", NULL, 0},  /* PIP on its 0 deg stop */
      {"human", "FDS=weight:15 PI=weight:5 DI=free", NULL, 0},
      {"human", "LUM=weight:6 ED=weight:4 FDP=free", NULL, 0},
      {"human", "DI=weight:20 FDP=weight:5", NULL, 0},
      {"vc1998", "DI=weight:10 ED=weight:6 FDS=weight:4", NULL, 0},
      {"brook", "FDP=weight:8 ED=weight:4", NULL, 0},
      {"brook", "FDS=pull:3 LUM=pull:1", NULL, 0},
      {"human", "FDP=weight:10 ED=free FDS=free LUM=free DI=free PI=free", "flexed", FC_CONTACT_PIN},
      {"human", "FDP=weight:8 DI=weight:5", "flexed", FC_CONTACT_WELD},
  };
  /* three cases again (free, on a stop, in contact) with double-exponential passive moments */
  for (int c = 0; c < FC_N(cases) + 3; c++) {
    const int cc = c < FC_N(cases) ? c : c == FC_N(cases) ? 0 : c == FC_N(cases) + 1 ? 2 : FC_N(cases) - 2;
    fc_model m;
    load_builtin(&m, cases[cc].set);
    if (c >= FC_N(cases)) with_passive(&m);
    fc_load ld;
    fc_load_init(&m, &ld);
    set_inputs(&ld, cases[cc].specs);
    char err[256];
    if (cases[cc].posture) {
      assert_int_equal(fc_posture_parse(&m, cases[cc].posture, ld.q_ref, err, sizeof err), 0);
      memcpy(ld.q_rest, ld.q_ref, sizeof ld.q_rest);
    }
    ld.contact = (fc_contact_kind)cases[cc].contact;
    fc_load_prepare(&m, &ld);
    fc_state st;
    assert_int_equal(fc_solve(&m, &ld, 0, &st), FC_CONVERGED);
    for (int integ = 0; integ < 2; integ++) {
      if (getenv("FC_SKIP_RK4") && integ == FC_RK4) continue;
      if (c > FC_N(cases) && integ == FC_RK4) continue; /* RK4 on the first passive case only (30 M steps a case) */
      double v[FC_MAXV], ts;
      long nr;
      int r = fc_sim_steady(&m, &ld, (fc_integrator)integ, 0, 0.03, 1e-5, 3.0, v, &ts, &nr);
      if (r) fail_msg("case %d %s: no steady state by 3 s", c, integ ? "bdf" : "rk4");
      if (getenv("FC_TEST_VERBOSE"))
        fprintf(stderr, "case %d %s: steady at %.3f s, %ld rhs\n", c, integ ? "bdf" : "rk4", ts, nr);
      double dq = 0, dT = 0;
      for (int j = 0; j < FC_NJ; j++)
        if (fabs(v[j] - st.v[j]) > dq) dq = fabs(v[j] - st.v[j]);
      fc_drive d;
      fc_drive_at(&m, ld.in, 1, &d);
      fc_netout o;
      fc_net_energy(&m, &ld, &d, v, NULL, NULL, &o);
      for (int k = 0; k < m.ne; k++)
        if (fabs(o.T[k] - st.net.T[k]) > dT) dT = fabs(o.T[k] - st.net.T[k]);
      if (dq / DEG > 0.01 || dT > 1e-3)
        fail_msg("case %d (%s %s) %s: angle diff %.3g deg, tension diff %.3g N", c, cases[cc].set, cases[cc].specs,
                 integ ? "bdf" : "rk4", dq / DEG, dT);
    }
    fc_model_free(&m);
  }
}

static void three_pulls(const fc_model *m, const int order[3], double q[FC_NJ]) {
  fc_protocol p;
  memset(&p, 0, sizeof p);
  fc_load_init(m, &p.load);
  p.nsteps = 6;
  for (int s = 0; s < 6; s++) {
    if (s) memcpy(p.in[s], p.in[s - 1], sizeof p.in[0]);
    else
      for (int t = 0; t < FC_STD_NT; t++) p.in[0][t].kind = FC_IN_SOFT;
    p.in[s][order[s % 3]].kind = FC_IN_PULL;
    p.in[s][order[s % 3]].value = 3.0 * (s / 3 + 1);
  }
  double qs[6][FC_NJ];
  assert_int_equal(fc_sequence_postures(m, &p, m->friction, qs), 0);
  memcpy(q, qs[5], sizeof(double) * FC_NJ);
}

static void test_friction_order(void **unused) {
  (void)unused;
  /* [FDS, ED, PI] in the orders ED-FDS-PI and PI-ED-FDS (docs/model.md 8) */
  const int o1[3] = {FC_ED, FC_FDS, FC_PI}, o2[3] = {FC_PI, FC_ED, FC_FDS};
  fc_model m;
  load_builtin(&m, "act");
  assert_true(m.friction);
  double a[FC_NJ], b[FC_NJ];
  three_pulls(&m, o1, a);
  three_pulls(&m, o2, b);
  double d = 0;
  for (int j = 0; j < FC_NJ; j++)
    if (fabs(a[j] - b[j]) > d) d = fabs(a[j] - b[j]);
  assert_true(d > 0.2 * DEG); /* with friction the history shows */
  m.friction = 0;
  three_pulls(&m, o1, a);
  three_pulls(&m, o2, b);
  d = 0;
  for (int j = 0; j < FC_NJ; j++)
    if (fabs(a[j] - b[j]) > d) d = fabs(a[j] - b[j]);
  assert_true(d < 1e-8); /* without it the final state is the unique minimum */
  fc_model_free(&m);
}

/* friction while ab rides the flexion-dependent ab-ad limit: LUM pulled to 18 mm drives the MCP
   past 50 deg with ab against its limit; the collateral ligaments (the row) push ab inward as the
   MCP flexes, whatever friction holds it. Every step converges, every posture keeps the limit, and
   friction leaves the finger elsewhere than without it at some step. */
static void test_friction_on_the_ab_limit(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "act");
  char err[512];
  fc_protocol p;
  assert_int_equal(fc_protocol_load(&m, "data/sequence_lum_pull.ini", &p, err, sizeof err), 0);
  double qf[8][FC_NJ], q0[8][FC_NJ];
  assert_int_equal(fc_sequence_postures(&m, &p, 1, qf), 0);
  assert_int_equal(fc_sequence_postures(&m, &p, 0, q0), 0);
  double diff = 0, above50 = 0;
  for (int s = 0; s < p.nsteps; s++) {
    assert_true(fabs(qf[s][FC_AB]) <= fc_ab_limit(&m, qf[s][FC_MCP]) + 1e-9);
    if (qf[s][FC_MCP] > above50) above50 = qf[s][FC_MCP];
    for (int j = 0; j < FC_NJ; j++)
      if (fabs(qf[s][j] - q0[s][j]) > diff) diff = fabs(qf[s][j] - q0[s][j]);
  }
  assert_true(above50 > 60 * DEG); /* the case arises: MCP well past the limit's onset */
  assert_true(diff > 0.1 * DEG);
  fc_model_free(&m);
}

/* the library holds no provenance of its own: two sequences written at once on two threads, each
   with its own command line, model and seed, record exactly theirs */
static void test_provenance_per_call(void **unused) {
  (void)unused;
  fc_model m[2];
  load_builtin(&m[0], "human");
  load_builtin(&m[1], "brook");
  char d[128];
  fc_tmpdir(d, sizeof d, "dyn", "prov");
  assert_int_equal(mkdir(d, 0755), 0);
  int rc[2] = {-1, -1};
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < 2; i++) {
    char err[512], path[300], w[2][40];
    snprintf(w[0], sizeof w[0], "run_%c", 'A' + i);
    snprintf(w[1], sizeof w[1], "--seed=%d", 11 * (i + 1));
    char *argv[3] = {(char *)"fingercap", w[0], w[1]};
    fc_prov pv;
    fc_prov_init(&pv, 3, argv);
    fc_prov_model(&pv, m[i].name, m[i].checksum, 11 * (i + 1));
    fc_protocol p;
    snprintf(path, sizeof path, "%s/%d.csv", d, i);
    FILE *f = fopen(path, "w");
    rc[i] = !f || fc_protocol_load(&m[i], "data/sequence_three_pulls.ini", &p, err, sizeof err) ||
            fc_sequence_run(&m[i], &p, 0, &pv, f, err, sizeof err);
    if (f) fclose(f);
  }
  for (int i = 0; i < 2; i++) {
    assert_int_equal(rc[i], 0);
    char path[300], want[200], other[200];
    snprintf(path, sizeof path, "%s/%d.csv", d, i);
    snprintf(want, sizeof want, "# command: fingercap run_%c --seed=%d\n", 'A' + i, 11 * (i + 1));
    snprintf(other, sizeof other, "run_%c", 'B' - i);
    assert_true(fc_file_has(path, want));
    assert_false(fc_file_has(path, other));
    snprintf(want, sizeof want, "| model %.60s | params fnv1a64:%016llx | seed %d\n", m[i].name,
             (unsigned long long)m[i].checksum, 11 * (i + 1));
    assert_true(fc_file_has(path, want));
  }
  fc_rmdir(d);
  fc_model_free(&m[0]);
  fc_model_free(&m[1]);
}

/* a simulation computes its series apart from writing it: a sample every t_sample from 0 to t_end,
   and the end state last whether or not the end is on that grid, starting from the protocol's rest
   posture at zero node displacement; the CSV holds one row per sample, the first and last as
   computed */
static void test_simulate_series_then_table(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  char err[512];
  fc_protocol p;
  assert_int_equal(fc_protocol_load(&m, "../analysis/flex_extend.ini", &p, err, sizeof err), 0);
  fc_sim_opts o;
  fc_sim_opts_default(&o);
  o.integrator = FC_RK4;
  o.t_sample = 0.01;
  o.t_end = 0.2;
  fc_series s;
  assert_int_equal(fc_simulate_series(&m, &p, &o, &s, err, sizeof err), 0);
  assert_int_equal(s.ncol, 1 + FC_NJ + m.ne + m.nn);
  assert_int_equal(s.n, 21);
  for (long i = 0; i < s.n; i++) assert_true(fabs(s.v[i * s.ncol] - 0.01 * i) < 1e-9);
  for (int j = 0; j < FC_NJ; j++) assert_true(fabs(s.v[1 + j] - p.load.q_ref[j] / DEG) < 1e-9);
  for (int n = 0; n < m.nn; n++) assert_true(fabs(s.v[1 + FC_NJ + m.ne + n]) < 1e-12);
  double moved = 0;
  for (int j = 0; j < FC_NJ; j++) moved += fabs(s.v[(s.n - 1) * s.ncol + 1 + j] - s.v[1 + j]);
  assert_true(moved > 1); /* degrees: the protocol moves the finger */
  char path[] = "/tmp/fc_series_XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w+");
  fc_prov pv = fc_test_prov("dyn", &m, 0);
  fc_series_write(&m, &p, &o, &s, &pv, f);
  rewind(f);
  char line[8192];
  long rows = 0;
  double t_last = -1, a_last = 0;
  while (fgets(line, sizeof line, f))
    if (line[0] != '#' && strncmp(line, "t_s", 3)) {
      rows++;
      assert_int_equal(sscanf(line, "%lf,%*f,%lf", &t_last, &a_last), 2);
    }
  fclose(f);
  unlink(path);
  assert_int_equal(rows, s.n);
  assert_true(fabs(t_last - 0.2) < 1e-6);
  assert_true(fabs(a_last - s.v[(s.n - 1) * s.ncol + 2]) < 1e-6); /* the MCP column */
  /* an end off the sampling grid (0.2 s by 0.03 s): the samples of the grid, then the end state,
     which is the same state as the grid's run reaches at 0.2 s */
  const double mcp_end = s.v[(s.n - 1) * s.ncol + 2];
  fc_series_free(&s);
  o.t_sample = 0.03;
  assert_int_equal(fc_simulate_series(&m, &p, &o, &s, err, sizeof err), 0);
  assert_int_equal(s.n, 8);
  for (long i = 0; i < 7; i++) assert_true(fabs(s.v[i * s.ncol] - 0.03 * i) < 1e-9);
  assert_float_equal(s.v[7 * s.ncol], 0.2, 1e-12);
  assert_float_equal(s.v[7 * s.ncol + 2], mcp_end, 1e-6);
  fc_series_free(&s);
  fc_model_free(&m);
}

int test_dyn_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_rhs_equals_explicit_35_state),
      cmocka_unit_test(test_power_balance),
      cmocka_unit_test(test_friction_order),
      cmocka_unit_test(test_friction_on_the_ab_limit),
      cmocka_unit_test(test_direct_equals_long_time_limit),
      cmocka_unit_test(test_provenance_per_call),
      cmocka_unit_test(test_simulate_series_then_table),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("dynamic model", t, NULL, NULL);
}
