/* test_solver.c: the steady-state solver: equilibrium at the solved state, anatomy of each
 * tendon, limits and their reaction torques, locked postures, contact balance and convergence in
 * k_env, warm starts, the vc1998 topology, and that an unconverged solve is never a result. */
#include "fc_test.h"

static int solve_specs(const fc_model *m, const char *specs, fc_state *st) {
  fc_load ld;
  load_of(m, &ld, specs);
  return fc_solve(m, &ld, 0, st);
}

/* the equilibrium equations at the state, recomputed from scratch */
static void assert_equilibrium(const fc_model *m, const fc_load *ld, const fc_state *st, int locked) {
  fc_drive d;
  fc_drive_at(m, ld->in, 1, &d);
  double g[FC_MAXV];
  fc_netout o;
  fc_net_energy(m, ld, &d, st->v, g, NULL, &o);
  for (int i = FC_NJ; i < fc_nvars(m); i++) assert_true(fabs(g[i]) < 1e-7);
  for (int j = 0; j < FC_NJ; j++) {
    if (locked) {
      assert_float_equal(st->reaction[j], g[j], 1e-9);
      continue;
    }
    int coupled = j == FC_MCP && st->info.on_limit[FC_AB] == 2; /* the ab-ad limit also pushes the MCP */
    if (!st->info.on_limit[j] && !coupled) assert_true(fabs(g[j]) < 1e-6);
  }
  /* joint torque balance written out: tendons - springs + J^T f (+ weld moment) + limit = 0 */
  for (int j = 0; j < FC_NJ; j++) {
    double bal = o.tau_tendon[j] - m->kj[j] * (st->v[j] - ld->q_rest[j]) + st->reaction[j];
    for (int c = 0; c < 3; c++) bal += o.kin.J[c][j] * o.f_env[c] + o.kin.Jw[c][j] * o.m_env[c];
    assert_true(fabs(bal) < 1e-6);
  }
}

static void test_anatomy(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  fc_state st;
  double *q = st.v;
  const double *q0 = m.q0;
  /* FDP flexes MCP, PIP and DIP */
  assert_int_equal(solve_specs(&m, "FDP=pull:5", &st), FC_CONVERGED);
  assert_true(q[FC_MCP] > q0[FC_MCP] + 0.05 && q[FC_PIP] > q0[FC_PIP] + 0.05 && q[FC_DIP] > q0[FC_DIP] + 0.05);
  /* with FDP pulled, soft antagonists stretch (ED carries K_soft times its stretch) */
  assert_true(st.net.T[fc_element_index(&m, "E")] > 0);
  assert_float_equal(st.net.T[fc_element_index(&m, "E")], m.K_soft * st.net.delta[fc_element_index(&m, "E")], 1e-12);
  /* and a disconnected tendon carries only the 1 mN minimum */
  assert_int_equal(solve_specs(&m, "FDP=pull:5 ED=free LUM=free", &st), FC_CONVERGED);
  assert_float_equal(st.net.T[fc_element_index(&m, "E")], m.fmin, 1e-15);
  assert_float_equal(st.net.T[fc_element_index(&m, "L")], m.fmin, 1e-15);
  /* FDS flexes MCP and PIP, and does not cross the DIP */
  assert_int_equal(solve_specs(&m, "FDS=pull:5", &st), FC_CONVERGED);
  assert_true(q[FC_MCP] > q0[FC_MCP] + 0.05 && q[FC_PIP] > q0[FC_PIP] + 0.05);
  assert_float_equal(st.net.r[fc_element_index(&m, "S")][FC_DIP], 0, 0);
  assert_true(fabs(q[FC_DIP] - q0[FC_DIP]) < 0.5 * (q[FC_PIP] - q0[FC_PIP]));
  /* ED extends MCP, PIP and DIP */
  assert_int_equal(solve_specs(&m, "ED=pull:3", &st), FC_CONVERGED);
  assert_true(q[FC_MCP] < q0[FC_MCP] - 0.05 && q[FC_PIP] < q0[FC_PIP] - 0.02 && q[FC_DIP] < q0[FC_DIP] - 0.01);
  /* LUM, DI and PI flex the MCP and extend PIP and DIP */
  const char *intr[3] = {"LUM=weight:8", "DI=weight:8", "PI=weight:8"};
  double ab[3];
  for (int i = 0; i < 3; i++) {
    assert_int_equal(solve_specs(&m, intr[i], &st), FC_CONVERGED);
    assert_true(q[FC_MCP] > q0[FC_MCP] + 0.005);
    assert_true(q[FC_PIP] < q0[FC_PIP] - 0.005);
    assert_true(q[FC_DIP] < q0[FC_DIP] - 0.002);
    ab[i] = q[FC_AB];
  }
  /* DI abducts, PI adducts */
  assert_true(ab[1] > 0.05);
  assert_true(ab[2] < -0.05);
  fc_model_free(&m);
}

static void test_equilibrium_and_limits(void **unused) {
  (void)unused;
  const char *sets[] = {"human", "brook", "vc1998"};
  const char *cases[] = {"FDP=pull:5",
                         "ED=pull:8",
                         "FDP=weight:20 FDS=weight:10 ED=weight:3",
                         "DI=weight:40 FDP=weight:30",
                         "LUM=pull:4 ED=hard",
                         "FDS=pull:10 PI=weight:5 DI=free",
                         "ED=weight:30 FDP=free FDS=free"};
  for (int s = 0; s < FC_N(sets); s++) {
    fc_model m;
    load_builtin(&m, sets[s]);
    for (int c = 0; c < FC_N(cases); c++) {
      fc_load ld;
      fc_load_init(&m, &ld);
      set_inputs(&ld, cases[c]);
      fc_load_prepare(&m, &ld);
      fc_state st;
      int r = fc_solve(&m, &ld, 0, &st);
      if (r != FC_CONVERGED) fail_msg("%s %s: %s", sets[s], cases[c], fc_solve_status_str(r));
      assert_true(st.info.residual_joint < 1e-6 && st.info.residual_node < 1e-7);
      assert_equilibrium(&m, &ld, &st, 0);
      /* inside the range of motion */
      for (int j = 0; j < FC_NJ; j++) assert_true(st.v[j] >= m.qmin[j] - 1e-12 && st.v[j] <= m.qmax[j] + 1e-12);
      assert_true(fabs(st.v[FC_AB]) <= fc_ab_limit(&m, st.v[FC_MCP]) + 1e-9);
      /* a limit pushes only into the range */
      for (int j = 0; j < FC_NJ; j++) {
        if (st.info.on_limit[j] == -1) assert_true(st.reaction[j] >= -1e-9);
        if (st.info.on_limit[j] == 1) assert_true(st.reaction[j] <= 1e-9);
      }
    }
    fc_model_free(&m);
  }
  /* ED pulled hard extends the PIP onto its 0 deg stop, which pushes back into flexion */
  fc_model m;
  load_builtin(&m, "human");
  fc_state st;
  assert_int_equal(solve_specs(&m, "ED=pull:8", &st), FC_CONVERGED);
  assert_int_equal(st.info.on_limit[FC_PIP], -1);
  assert_float_equal(st.v[FC_PIP], 0, 1e-12);
  assert_true(st.reaction[FC_PIP] > 0.1);
  /* strong DI with the MCP flexed past 50 deg: ab rests on the flexion-dependent limit */
  assert_int_equal(solve_specs(&m, "DI=weight:60 FDP=weight:40 FDS=weight:40", &st), FC_CONVERGED);
  assert_true(st.v[FC_MCP] > 55 * DEG);
  assert_float_equal(st.v[FC_AB], fc_ab_limit(&m, st.v[FC_MCP]), 1e-9);
  assert_true(st.v[FC_AB] < 20 * DEG - 1e-3);
  assert_int_equal(st.info.on_limit[FC_AB], 2);
  fc_model_free(&m);
}

static void test_locked_reactions(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  fc_load ld;
  fc_load_init(&m, &ld);
  double q[4] = {0, 45 * DEG, 45 * DEG, 10 * DEG};
  memcpy(ld.q_ref, q, sizeof q);
  set_inputs(&ld, "ED=weight:20 DI=weight:10 PI=weight:10");
  fc_load_prepare(&m, &ld);
  fc_state st;
  assert_int_equal(fc_solve(&m, &ld, 1, &st), FC_CONVERGED);
  for (int j = 0; j < FC_NJ; j++) assert_float_equal(st.v[j], q[j], 0);
  assert_equilibrium(&m, &ld, &st, 1);
  /* the lock holds what the tendons and the springs (about the anatomical rest) do not */
  for (int j = 0; j < FC_NJ; j++)
    assert_float_equal(st.reaction[j], m.kj[j] * (q[j] - m.q0[j]) - st.net.tau_tendon[j], 1e-8);
  /* ED and the interossei all pull the hood: tension reaches both slips */
  double prox = 0, term = 0;
  const char *ps[] = {"E2", "IP2", "ID2", "L2"}, *ts[] = {"TP3", "TD3"};
  for (int i = 0; i < 4; i++) prox += st.net.T[fc_element_index(&m, ps[i])];
  for (int i = 0; i < 2; i++) term += st.net.T[fc_element_index(&m, ts[i])];
  assert_true(prox > 1 && term > 1);
  /* force balance at every node: in = out */
  for (int n = 0; n < m.nn; n++) {
    double bal = 0;
    for (int k = 0; k < m.ne; k++) {
      if (m.el[k].to.kind == FC_END_NODE && m.el[k].to.idx == n) bal += st.net.T[k];
      if (m.el[k].from.kind == FC_END_NODE && m.el[k].from.idx == n) bal -= st.net.T[k];
    }
    assert_true(fabs(bal) < 1e-8);
  }
  fc_model_free(&m);
}

/* the extensor network's stiffness classes reproduce the dissertation's reported tension
   distribution (its section 3.3.1; docs/model.md section 4.3): locked at 45/45/10 with 40 N shared
   between ED and DI = PI, the proximal-to-terminal slip ratio falls as IO:ED rises from 0.5:1 to
   5:1, and changes trend above 5:1, where ED's own lateral bands EP3 and ED3 fall slack and ED
   reaches the bones through its central slip alone. With every element into the central slip at
   120 N/mm (the earlier class rule) the ratio rose over the whole range instead. */
static double slip_ratio_at(const fc_model *m, double io, double *ep3, double *e2) {
  fc_load ld;
  fc_load_init(m, &ld);
  double q[4] = {0, 45 * DEG, 45 * DEG, 10 * DEG};
  memcpy(ld.q_ref, q, sizeof q);
  char specs[160];
  double ed = 40 / (1 + io), each = io > 0 ? (40 - ed) / 2 : 0.001;
  snprintf(specs, sizeof specs, "ED=weight:%.17g DI=weight:%.17g PI=weight:%.17g FDP=free FDS=free LUM=free", ed, each,
           each);
  set_inputs(&ld, specs);
  fc_load_prepare(m, &ld);
  fc_state st;
  assert_int_equal(fc_solve(m, &ld, 1, &st), FC_CONVERGED);
  double prox = 0, term = 0;
  const char *ps[] = {"E2", "IP2", "ID2", "L2"}, *ts[] = {"TP3", "TD3"};
  for (int i = 0; i < 4; i++) prox += st.net.T[fc_element_index(m, ps[i])];
  for (int i = 0; i < 2; i++) term += st.net.T[fc_element_index(m, ts[i])];
  if (ep3) *ep3 = st.net.T[fc_element_index(m, "EP3")] + st.net.T[fc_element_index(m, "ED3")];
  if (e2) *e2 = st.net.T[fc_element_index(m, "E2")];
  return prox / term;
}

static void test_slip_ratio_trend(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  const double io[] = {0.5, 1, 2, 3, 4, 5};
  double prev = INFINITY;
  for (int i = 0; i < FC_N(io); i++) {
    double r = slip_ratio_at(&m, io[i], NULL, NULL);
    if (!(r < prev)) fail_msg("slip ratio at %g:1 is %g, not below %g at the previous ratio", io[i], r, prev);
    prev = r;
  }
  /* below 5:1 ED's lateral bands carry part of its tension; above it they are slack and E2 carries
     all of ED's 40/(1+ratio) N: the network changes regime there */
  double bands, e2;
  slip_ratio_at(&m, 4, &bands, &e2);
  assert_true(bands > 0.1);
  slip_ratio_at(&m, 6, &bands, &e2);
  assert_true(bands < 1e-9);
  assert_float_equal(e2, 40.0 / 7, 1e-6);
  /* the trend changes: the fall steepens again above 5:1 after flattening from 0.5:1 to 4:1 */
  double r3 = slip_ratio_at(&m, 3, NULL, NULL), r4 = slip_ratio_at(&m, 4, NULL, NULL);
  double r5 = slip_ratio_at(&m, 5, NULL, NULL), r6 = slip_ratio_at(&m, 6, NULL, NULL);
  assert_true(r5 - r6 > 1.5 * (r3 - r4));
  /* the stiffness classes themselves (docs/model.md 4.3) */
  const char *k40[] = {"IP2", "ID2", "L2", "EP3", "ED3", "IP3", "ID3", "L3"}, *k120[] = {"E2", "TP3", "TD3"};
  for (int i = 0; i < FC_N(k40); i++) assert_float_equal(m.el[fc_element_index(&m, k40[i])].K, 40, 0);
  for (int i = 0; i < FC_N(k120); i++) assert_float_equal(m.el[fc_element_index(&m, k120[i])].K, 120, 0);
  fc_model_free(&m);
}

static void contact_force(const fc_model *m, fc_contact_kind c, double kenv, const char *specs, fc_state *st) {
  fc_load ld;
  fc_load_init(m, &ld);
  double q[4] = {0, 45 * DEG, 45 * DEG, 10 * DEG};
  memcpy(ld.q_ref, q, sizeof q);
  memcpy(ld.q_rest, q, sizeof q);
  ld.contact = c;
  ld.k_env = kenv;
  set_inputs(&ld, specs);
  fc_load_prepare(m, &ld);
  int r = fc_solve(m, &ld, 0, st);
  if (r != FC_CONVERGED) fail_msg("contact %d k %g: %s", c, kenv, fc_solve_status_str(r));
  assert_equilibrium(m, &ld, st, 0);
}

static void test_contact_balance_and_convergence(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  const char *specs = "FDP=weight:20 ED=free FDS=free LUM=free DI=free PI=free";
  for (int c = FC_CONTACT_PIN; c <= FC_CONTACT_WELD; c++) {
    double f[4][3], ks[4] = {50, 500, 5000, 50000};
    for (int i = 0; i < 4; i++) {
      fc_state st;
      contact_force(&m, (fc_contact_kind)c, ks[i], specs, &st);
      memcpy(f[i], st.ft_base, sizeof f[i]);
    }
    double d01 = 0, d23 = 0, mag = 0;
    for (int a = 0; a < 3; a++) {
      d01 += pow(f[1][a] - f[0][a], 2);
      d23 += pow(f[3][a] - f[2][a], 2);
      mag += f[3][a] * f[3][a];
    }
    d01 = sqrt(d01);
    d23 = sqrt(d23);
    mag = sqrt(mag);
    assert_true(mag > 1);
    assert_true(d23 < d01);
    assert_true(d23 < 0.01 * mag);
  }
  /* a plane facing the pulp (its normal along -y_d at the posture): FDP presses into it with a
     normal force only; ED pulls the tip away, it lifts off and the plane carries nothing */
  fc_kin k;
  double q[4] = {0, 45 * DEG, 45 * DEG, 10 * DEG};
  fc_kin_eval(&m, q, &k);
  const char *press[2] = {"FDP=weight:20", "ED=weight:20"};
  for (int i = 0; i < 2; i++) {
    fc_load ld;
    fc_load_init(&m, &ld);
    memcpy(ld.q_ref, q, sizeof q);
    memcpy(ld.q_rest, q, sizeof q);
    ld.contact = FC_CONTACT_PLANE;
    for (int c = 0; c < 3; c++) ld.n[c] = -k.R[3 * c + 1];
    set_inputs(&ld, press[i]);
    fc_load_prepare(&m, &ld);
    fc_state st;
    assert_int_equal(fc_solve(&m, &ld, 0, &st), FC_CONVERGED);
    assert_equilibrium(&m, &ld, &st, 0);
    /* the force is along the normal: no tangential part on a frictionless plane */
    double fn = -(st.f_base[0] * ld.n[0] + st.f_base[1] * ld.n[1] + st.f_base[2] * ld.n[2]);
    double ft = sqrt(pow(st.f_base[0] + fn * ld.n[0], 2) + pow(st.f_base[1] + fn * ld.n[1], 2) +
                     pow(st.f_base[2] + fn * ld.n[2], 2));
    assert_true(ft < 1e-9);
    if (i == 0) assert_true(fn > 1);
    else assert_float_equal(fn, 0, 0);
  }
  fc_model_free(&m);
}

static void test_warm_start_matches(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  fc_load ld;
  load_of(&m, &ld, "FDP=weight:10 ED=weight:5");
  fc_state a, b;
  assert_int_equal(fc_solve(&m, &ld, 0, &a), FC_CONVERGED);
  b = a;
  set_inputs(&ld, "FDP=weight:14 ED=weight:3 DI=weight:6");
  assert_int_equal(fc_solve_warm(&m, &ld, &b), FC_CONVERGED);
  assert_int_equal(fc_solve(&m, &ld, 0, &a), FC_CONVERGED);
  /* postures and tensions agree (a node whose elements are all slack has no unique position) */
  for (int j = 0; j < FC_NJ; j++) assert_float_equal(a.v[j], b.v[j], 1e-9);
  for (int k = 0; k < m.ne; k++) assert_float_equal(a.net.T[k], b.net.T[k], 1e-7);
  assert_true(b.info.iterations <= a.info.iterations + 2);
  fc_model_free(&m);
}

/* where the energy is convex and nothing is fixed, the solver takes a lean path (the working set
   through the Schur complement of the whole Hessian's factor, the Hessian updated by the elements
   that change, its own form of the energy). It must reach the equilibrium the general method
   reaches: the same model marked not convex is solved by the general Newton (the full energy's
   Hessian, the reduced working-set factorisation). Random loads, each tendon a weight, a pull or
   slack, each solved warm from the previous load's solution (a far start) both ways, on the human
   and vc1998 sets and the shipped variants with a moving muscle origin and with bands from a bone.
   A load neither way can solve must fail both ways (on lum_from_fdp a lumbrical that pulls harder
   than the FDP it arises on has no equilibrium: it drags the FDP distally without end). */
static void test_convex_path_matches_general(void **unused) {
  (void)unused;
  const char *sets[] = {"human", "vc1998", "lum_from_fdp", "orl"};
  for (int si = 0; si < FC_N(sets); si++) {
    fc_model m, g;
    char err[300];
    assert_int_equal(fc_model_open(&m, sets[si], err, sizeof err), 0);
    assert_int_equal(fc_model_open(&g, sets[si], err, sizeof err), 0);
    assert_true(m.convex);
    g.convex = 0;
    fc_load ld;
    fc_load_init(&m, &ld);
    fc_state a, b;
    assert_int_equal(fc_solve(&m, &ld, 0, &a), FC_CONVERGED);
    b = a;
    unsigned long z = 777;
    const int n = si == 0 ? 400 : 200;
    int pulls = 0, limits = 0, solved = 0;
    for (int i = 0; i < n; i++) {
      for (int t = 0; t < m.nt; t++) {
        z = z * 6364136223846793005ul + 1442695040888963407ul;
        const double u = (double)(z >> 11) / 9007199254740992.0;
        if (t == i % m.nt && i % 3 == 0) {
          ld.in[t].kind = FC_IN_PULL;
          ld.in[t].value = -2 + 6 * u;
          pulls++;
        } else if (t == (i + 1) % m.nt && i % 7 == 0) {
          ld.in[t].kind = FC_IN_SOFT;
          ld.in[t].value = 0;
        } else {
          ld.in[t].kind = FC_IN_WEIGHT;
          ld.in[t].value = m.fmax[t] * u;
        }
      }
      int sa = fc_solve_warm(&m, &ld, &a), sb = fc_solve_warm(&g, &ld, &b);
      if (sa != FC_CONVERGED || sb != FC_CONVERGED) { /* both from rest, then */
        sa = fc_solve(&m, &ld, 0, &a);
        sb = fc_solve(&g, &ld, 0, &b);
      }
      if (sa != FC_CONVERGED || sb != FC_CONVERGED) {
        if ((sa == FC_CONVERGED) != (sb == FC_CONVERGED))
          fail_msg("%s load %d: %s (lean) but %s (general)", sets[si], i, fc_solve_status_str(sa),
                   fc_solve_status_str(sb));
        fc_solve(&m, &ld, 0, &a); /* a start for the next load */
        b = a;
        continue;
      }
      solved++;
      for (int j = 0; j < FC_NJ; j++) {
        if (fabs(a.v[j] - b.v[j]) > 1e-9)
          fail_msg("%s load %d: %s %.12g (lean) vs %.12g (general) rad", sets[si], i, fc_joint_name[j], a.v[j], b.v[j]);
        assert_int_equal(a.info.on_limit[j], b.info.on_limit[j]);
        limits += a.info.on_limit[j] != 0;
      }
      for (int k = 0; k < m.ne; k++) assert_true(fabs(a.net.T[k] - b.net.T[k]) <= 1e-7 * (1 + fabs(b.net.T[k])));
      for (int j = 0; j < FC_NJ; j++)
        assert_true(fabs(a.reaction[j] - b.reaction[j]) <= 1e-6 * (1 + fabs(b.reaction[j])));
      /* the lean path's equilibrium, recomputed from scratch: every node's force within its
         tolerance, every joint's torque balanced or its reaction (a limit, or the ab-ad row at
         its corner pushing the MCP) */
      fc_drive d;
      fc_drive_at(&m, ld.in, 1, &d);
      double gg[FC_MAXV], tj, tn;
      fc_solve_tolerances(&m, &ld, &d, &tj, &tn);
      fc_net_energy(&m, &ld, &d, a.v, gg, NULL, NULL);
      for (int k = FC_NJ; k < fc_nvars(&m); k++) assert_true(fabs(gg[k]) <= tn);
      for (int j = 0; j < FC_NJ; j++) {
        if (a.reaction[j] == 0) assert_true(fabs(gg[j]) <= tj);
        else assert_true(a.reaction[j] == gg[j]);
      }
    }
    /* most loads solve, and they reach the limits and use the pulls the test is meant to cover */
    if (solved < 0.9 * n) fail_msg("%s: %d of %d loads solved", sets[si], solved, n);
    assert_true(pulls > n / 4);
    assert_true(limits > n);
    fc_model_free(&m);
    fc_model_free(&g);
  }
}

/* a solve may stop as soon as the new point's gradient, with the step's own multipliers, is
   within the tolerances (without the next iteration's Hessian and step). Whatever the way it
   stopped, the reported residuals are the tolerances' and the equations hold when recomputed:
   every node's force, every joint's torque off its limits; the solution solved again from itself
   takes no step and stays put */
static void test_convergence_is_certified(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  unsigned long z = 12345;
  int certified = 0;
  for (int i = 0; i < 300; i++) {
    fc_load ld;
    fc_load_init(&m, &ld);
    for (int t = 0; t < m.nt; t++) {
      z = z * 6364136223846793005ul + 1442695040888963407ul;
      ld.in[t].kind = FC_IN_WEIGHT;
      ld.in[t].value = m.fmax[t] * (double)(z >> 11) / 9007199254740992.0;
    }
    fc_load_prepare(&m, &ld);
    fc_state st;
    assert_int_equal(fc_solve(&m, &ld, 0, &st), FC_CONVERGED);
    fc_drive d;
    fc_drive_at(&m, ld.in, 1, &d);
    double tj, tn, g[FC_MAXV];
    fc_solve_tolerances(&m, &ld, &d, &tj, &tn);
    assert_true(st.info.residual_joint <= tj && st.info.residual_node <= tn);
    fc_net_energy(&m, &ld, &d, st.v, g, NULL, NULL);
    for (int k = FC_NJ; k < fc_nvars(&m); k++) assert_true(fabs(g[k]) <= tn);
    /* a joint no limit pushes has no reaction and its torques balance; one a limit pushes has
       the unbalanced torque as its reaction */
    for (int j = 0; j < FC_NJ; j++) {
      if (st.reaction[j] == 0 && !(fabs(g[j]) <= tj))
        fail_msg("load %d: the %s torque %.3e N mm is unbalanced with no reaction", i, fc_joint_name[j], g[j]);
      if (st.reaction[j] != 0) assert_true(st.reaction[j] == g[j]);
    }
    /* the last step's point was accepted on its own gradient when its residual is not that of a
       further, rounding-size step: the two cases are told apart by solving again from it */
    fc_state again = st;
    assert_int_equal(fc_solve_warm(&m, &ld, &again), FC_CONVERGED);
    assert_int_equal(again.info.iterations, 0);
    for (int k = 0; k < fc_nvars(&m); k++) assert_true(again.v[k] == st.v[k]);
    certified += st.info.residual_joint != again.info.residual_joint;
  }
  /* most of these solves end on the certificate (their residual is not the one a further step
     reports) */
  assert_true(certified > 150);
  fc_model_free(&m);
}

static void test_vc1998_topology(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "vc1998");
  assert_int_equal(m.ne, 15);
  assert_int_equal(m.nn, 5);
  assert_int_equal(fc_node_index(&m, "id23"), -1);
  int id = fc_element_index(&m, "ID");
  assert_int_equal(m.el[id].to.kind, FC_END_BONE);
  assert_int_equal(m.el[id].to.idx, 0);
  /* DI no longer reaches the PIP: pulling it alone moves the PIP only through the soft ED
     stretched by the MCP flexion, a tenth of what it does through the hood */
  fc_state st;
  assert_int_equal(solve_specs(&m, "DI=weight:20", &st), FC_CONVERGED);
  double dpip_vc = st.v[FC_PIP] - m.q0[FC_PIP];
  assert_true(st.v[FC_AB] > 0.05);
  assert_float_equal(st.net.T[fc_element_index(&m, "ID")], 20, 1e-12);
  fc_model_free(&m);
  /* in the default topology it extends them */
  load_builtin(&m, "human");
  assert_int_equal(solve_specs(&m, "DI=weight:20", &st), FC_CONVERGED);
  double dpip = st.v[FC_PIP] - m.q0[FC_PIP];
  assert_true(dpip < -0.01);
  assert_true(fabs(dpip_vc) < 0.1 * fabs(dpip));
  fc_model_free(&m);
}

static void test_unconverged_is_not_a_result(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "brook");
  m.max_iter = 1;
  fc_state st;
  int r = solve_specs(&m, "FDP=pull:10 ED=weight:5", &st);
  assert_true(r != FC_CONVERGED);
  assert_true(st.info.status != FC_CONVERGED);
  fc_model_free(&m);
}

static void test_brook_continuation(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "brook");
  assert_false(m.convex);
  fc_state st;
  assert_int_equal(solve_specs(&m, "FDP=pull:12 ED=soft", &st), FC_CONVERGED);
  assert_true(st.info.steps > 1); /* a large flexion is followed in steps */
  assert_true(st.v[FC_PIP] > 60 * DEG);
  fc_load ld;
  fc_load_init(&m, &ld);
  set_inputs(&ld, "FDP=pull:12 ED=soft");
  fc_load_prepare(&m, &ld);
  assert_equilibrium(&m, &ld, &st, 0);
  fc_model_free(&m);
}

/* the solve of a case written as fingercap's command line ("--model M --from P --contact C
   SPECS"), parsed as the command line parses it */
static int solve_line(const char *line, fc_model *m, fc_load *ld, fc_state *st) {
  char buf[512], model[32] = "human", from[64] = "", contact[16] = "", specs[400] = "";
  snprintf(buf, sizeof buf, "%s", line);
  for (char *tok = strtok(buf, " "); tok; tok = strtok(NULL, " ")) {
    if (!strcmp(tok, "--model")) snprintf(model, sizeof model, "%s", strtok(NULL, " "));
    else if (!strcmp(tok, "--from")) snprintf(from, sizeof from, "%s", strtok(NULL, " "));
    else if (!strcmp(tok, "--contact")) snprintf(contact, sizeof contact, "%s", strtok(NULL, " "));
    else {
      strcat(specs, specs[0] ? " " : "");
      strcat(specs, tok);
    }
  }
  load_builtin(m, model);
  fc_load_init(m, ld);
  char err[256];
  assert_int_equal(fc_posture_parse(m, from, ld->q_ref, err, sizeof err), 0);
  if (contact[0]) {
    ld->contact = !strcmp(contact, "weld") ? FC_CONTACT_WELD : FC_CONTACT_PIN;
    memcpy(ld->q_rest, ld->q_ref, sizeof ld->q_rest);
  }
  set_inputs(ld, specs);
  fc_load_prepare(m, ld);
  return fc_solve(m, ld, 0, st);
}

/* cases that once stopped short of convergence, each now a converged true equilibrium:
   a finger welded where it rests, unloaded (the weld's energy 3 - tr(R0^T R) lost its last bits,
   the line search saw no decrease); a brook finger pinned with a weight and two pulls (an
   uphill step after a bound was released, then zero-length steps for 1800 iterations); heavier
   brook loads that took thousands of iterations at a tiny step (the Hessian shifted by 85 N mm
   because the ab-ad limit's curvature counted); kinks at slack that made Newton hop back and
   forth (now the step must shrink the equations' residual); and free clusters of nodes */
static void test_hard_cases_converge(void **unused) {
  (void)unused;
  static const char *cases[] = {
      "--from 17.118,48.171,31.835,62.912 --contact weld FDP=free",
      "--model brook --from 2.495,80.485,1.284,49.535 --contact pin FDP=weight:61.3055 FDS=pull:13.6490 ED=pull:2.6680 "
      "LUM=hard DI=free PI=free",
      "--from 10.038,66.383,65.830,59.132 --contact weld FDP=hard FDS=pull:9.6294 ED=soft LUM=pull:12.2099 "
      "DI=weight:1.8465 PI=pull:14.4996",
      "--from -18.670,37.118,68.423,87.629 --contact weld FDP=hard FDS=pull:13.6215 ED=free LUM=pull:4.3666 DI=free "
      "PI=hard",
      "--model brook --from 5.539,80.141,14.529,21.379 --contact pin FDP=hard FDS=pull:13.9164 ED=soft LUM=hard "
      "DI=free PI=hard",
      "--model brook --from 8.990,77.964,53.318,11.024 --contact weld FDP=soft FDS=soft ED=free LUM=weight:77.9734 "
      "DI=soft PI=pull:11.7610",
      /* a cluster of nodes that nothing taut holds, pulled by a free tendon's 1 mN (it slides to
         where an element turns taut) */
      "--from -1.895,78.301,49.668,51.178 FDP=hard FDS=free ED=free LUM=free DI=hard PI=pull:4.7606",
      "--from -14.424,29.970,51.900,-5.610 FDP=pull:0.0619 FDS=hard ED=soft LUM=hard DI=free PI=weight:93.7343",
      "--model brook --from -9.692,-13.411,99.763,63.028 FDP=soft FDS=pull:10.9274 ED=weight:74.1324 LUM=hard DI=free "
      "PI=free",
      "--model brook --from 5.179,88.323,107.563,56.088 FDP=hard FDS=free ED=hard LUM=soft DI=weight:57.0193 PI=free",
  };
  for (int c = 0; c < FC_N(cases); c++) {
    fc_model m;
    fc_load ld;
    fc_state st;
    int s = solve_line(cases[c], &m, &ld, &st);
    if (s != FC_CONVERGED) fprintf(stderr, "case %d: %s\n", c, fc_solve_status_str(s));
    assert_int_equal(s, FC_CONVERGED);
    assert_true(st.info.iterations < 1000);
    assert_equilibrium(&m, &ld, &st, 0);
    if (c == 0) /* welded where it rests, nothing pulling: it stays (within 0.05 deg) */
      for (int j = 0; j < FC_NJ; j++) assert_true(fabs(st.v[j] - ld.q_ref[j]) < 0.05 * DEG);
    fc_model_free(&m);
  }
}

/* the seeded sweep of random loadings (tests/sweep.c) reduced to 2000 cases: every model and
   contact converges in at least 99.9 % of its cases (that is, all of them at this size) */
static void test_sweep_reduced(void **unused) {
  (void)unused;
  char cmd[1200];
  snprintf(cmd, sizeof cmd, "%s --cases 2000 --seed 11 --min-pct 99.9 > %s 2>&1",
           getenv("SWEEP") ? getenv("SWEEP") : "./sweep", fc_tmp("sweep.txt"));
  int rc = system(cmd);
  if (!(WIFEXITED(rc) && WEXITSTATUS(rc) == 0)) {
    snprintf(cmd, sizeof cmd, "cat %s >&2", fc_tmp("sweep.txt"));
    int r2 = system(cmd);
    (void)r2;
  }
  assert_true(WIFEXITED(rc) && WEXITSTATUS(rc) == 0);
  assert_true(fc_file_has(fc_tmp("sweep.txt"), "0 of 2000 cases did not converge"));
}

int test_solver_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_anatomy),
      cmocka_unit_test(test_equilibrium_and_limits),
      cmocka_unit_test(test_locked_reactions),
      cmocka_unit_test(test_slip_ratio_trend),
      cmocka_unit_test(test_contact_balance_and_convergence),
      cmocka_unit_test(test_warm_start_matches),
      cmocka_unit_test(test_convex_path_matches_general),
      cmocka_unit_test(test_convergence_is_certified),
      cmocka_unit_test(test_vc1998_topology),
      cmocka_unit_test(test_unconverged_is_not_a_result),
      cmocka_unit_test(test_brook_continuation),
      cmocka_unit_test(test_hard_cases_converge),
      cmocka_unit_test(test_sweep_reduced),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("steady-state solver", t, NULL, NULL);
}
