/* test_fit.c: calibration (fc_fit) and the exact static set (fc_static). The static set's optimum
 * is a real network state (the network solved with the LP's tensions gives the LP's force); a fit
 * to data generated from a known perturbed model recovers it within two standard errors and flags
 * the parameter the data cannot see; data generated from each of three networks rank their own
 * network first; bad fit files exit 2 naming file and line and write nothing. */
#include "fc_test.h"

#include <limits.h>

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "fc_fit.h"
#include "fc_forces.h"
#include "fc_io.h"
#include "fc_kin.h"
#include "fc_lp.h"
#include "fc_static.h"

#define ERRF fc_tmp("fit_err.txt")
static int run_cli(const char *args) { return fc_run_cli(args, fc_tmp("fit_out.txt"), ERRF); }

/* f with J^T f = tau (least squares; exact when tau is in the range of J^T), and the residual */
static double force_of_torque(const double J[3][FC_NJ], const double tau[FC_NJ], double f[3]) {
  double A[3][3], b[3];
  for (int a = 0; a < 3; a++) {
    b[a] = 0;
    for (int j = 0; j < FC_NJ; j++) b[a] += J[a][j] * tau[j];
    for (int c = 0; c < 3; c++) {
      A[a][c] = 0;
      for (int j = 0; j < FC_NJ; j++) A[a][c] += J[a][j] * J[c][j];
    }
  }
  /* Cramer's rule */
  double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  for (int k = 0; k < 3; k++) {
    double M[3][3];
    memcpy(M, A, sizeof M);
    for (int a = 0; a < 3; a++) M[a][k] = b[a];
    f[k] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
            M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) /
           det;
  }
  double r = 0;
  for (int j = 0; j < FC_NJ; j++) {
    double s = -tau[j];
    for (int a = 0; a < 3; a++) s += J[a][j] * f[a];
    r = fmax(r, fabs(s));
  }
  return r;
}

/* ---- the exact static set: every optimum is the network's own state */
static void test_static_exact_vertices(void **u) {
  (void)u;
  const char *sets[2] = {"human", "brook"};
  for (int si = 0; si < 2; si++) {
    fc_model m;
    load_builtin(&m, sets[si]);
    double q[FC_NJ] = {0, 45 * DEG, 45 * DEG, 10 * DEG}, lo[FC_NT], hi[FC_NT];
    for (int t = 0; t < FC_STD_NT; t++) {
      lo[t] = m.fmin;
      hi[t] = m.fmax[t];
    }
    fc_static_set s;
    assert_int_equal(fc_static_prepare(&m, q, lo, hi, &s), 0);
    assert_true(s.npat >= 2); /* slack patterns matter: more than the all-taut one */
    fc_kin k;
    fc_kin_eval(&m, q, &k);
    double dirs[32][3];
    int nd = fc_forces_directions(dirs, 0); /* the 26 axis and diagonal directions */
    for (int d = 0; d < nd + 6; d++) {
      double dir[3], val, t[FC_NT], f[3];
      unsigned pat;
      int strict = d >= nd;
      if (strict) fc_kin_strict_direction(k.R, d - nd, dir);
      else memcpy(dir, dirs[d], sizeof dir);
      int rc = fc_static_max(&m, &s, dir, strict, &val, t, &pat, f);
      if (strict && rc == 1) continue;
      assert_int_equal(rc, 0);
      // the network locked at q under these tensions (hanging weights): its torque, as a force
      fc_load ld;
      fc_load_init(&m, &ld);
      memcpy(ld.q_ref, q, sizeof ld.q_ref);
      for (int i = 0; i < FC_STD_NT; i++) {
        ld.in[i].kind = FC_IN_WEIGHT;
        ld.in[i].value = t[i];
      }
      fc_load_prepare(&m, &ld);
      fc_state st;
      assert_int_equal(fc_solve(&m, &ld, 1, &st), FC_CONVERGED);
      double fn[3];
      double res = force_of_torque(k.J, st.net.tau_tendon, fn);
      assert_true(res < 1e-6 * (1 + fabs(val)) * 100); /* tau(t) lies in the range of J^T: a static force exists */
      for (int a = 0; a < 3; a++) assert_true(fabs(fn[a] - f[a]) < 1e-6);
      assert_true(fabs(dir[0] * f[0] + dir[1] * f[1] + dir[2] * f[2] - val) < 1e-9 * (1 + fabs(val)));
      // the slack elements of the pattern are slack in the network's solution, the others taut
      for (int i = 0; i < s.ni; i++) {
        double T = st.net.T[s.el[i]];
        if ((pat >> i) & 1u) assert_true(T < 1e-6);
        else assert_true(st.net.delta[s.el[i]] > -1e-9);
      }
    }
    fc_static_free(&s);
    // the linear torque map of uniform 10 N is not the network: the exact palmar maximum differs
    double v;
    assert_int_equal(fc_static_strict(&m, q, lo, hi, 0, &v, NULL, NULL), 0);
    fc_forces_opts o;
    fc_forces_opts_default(&m, &o);
    o.linear_only = 1;
    fc_forces r;
    char err[300];
    assert_int_equal(fc_forces_run(&m, &o, &r, err, sizeof err), 0);
    assert_true(fabs(v - r.stat.sum.strict[0]) > 1e-3);
    fc_forces_free(&r);
    fc_model_free(&m);
  }
}

/* case i of a sweep of static sets: a finger of m0 whose four parameters par are a few tenths off
   m0's, a random posture (ab 0 every third case), the box [fmin, fmax] (the third tendon's shut at
   fmin every fourth) and the passive torques every second case */
static void static_case(gsl_rng *r, const fc_model *m0, const fc_fitpar par[4], int i, fc_model *m, double q[FC_NJ],
                        double lo[FC_NT], double hi[FC_NT], double tau[FC_NJ]) {
  double x[4];
  char err[256];
  for (int k = 0; k < 4; k++) x[k] = par[k].base * (0.7 + 0.6 * gsl_rng_uniform(r));
  assert_int_equal(fc_fit_par_member(m0, par, 4, x, m, err, sizeof err), 0);
  for (int j = 0; j < FC_NJ; j++) q[j] = m->qmin[j] + (m->qmax[j] - m->qmin[j]) * gsl_rng_uniform(r);
  if (i % 3 == 0) q[FC_AB] = 0;
  for (int t = 0; t < FC_NT; t++) {
    lo[t] = t < m->nt ? m->fmin : 0;
    hi[t] = t < m->nt ? (i % 4 == 1 && t == 2 ? m->fmin : m->fmax[t]) : 0;
  }
  for (int j = 0; j < FC_NJ; j++) tau[j] = i % 2 ? -m->kj[j] * (q[j] - m->q0[j]) : 0;
}

/* ---- one goal's branch and bound gives the pattern search's answer bit for bit: the same
   maximum, tensions, force and pattern (ties keep the search's first) or the same status, over
   fingers a few tenths off the set's, random postures, the strict and plain directions, with and
   without the passive torques and with a tendon removed; and it solves fewer LPs than the search
   and the patterns' maxima together */
static void test_static_best_is_the_search_maximum(void **u) {
  (void)u;
  const char *sets[2] = {"human", "brook"};
  static const char *names[4] = {"P.mcp", "IP.mcp", "joint.mcp.K", "joint.pip.K"};
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, 7);
  long lps_search = 0, lps_bb = 0;
  int optimal = 0, infeasible = 0, tied = 0;
  for (int si = 0; si < 2; si++) {
    fc_model m0;
    load_builtin(&m0, sets[si]);
    fc_fitpar par[4];
    char err[256];
    for (int k = 0; k < 4; k++) assert_int_equal(fc_fit_par_resolve(&m0, names[k], &par[k], err, sizeof err), 0);
    for (int i = 0; i < 10; i++) {
      fc_model m;
      double q[FC_NJ], lo[FC_NT], hi[FC_NT], tau[FC_NJ];
      static_case(r, &m0, par, i, &m, q, lo, hi, tau);
      fc_static_set s;
      assert_int_equal(fc_static_prepare_tau(&m, q, lo, hi, tau, 0, &s), 0);
      fc_kin kin;
      fc_kin_eval(&m, q, &kin);
      for (int k = 0; k < 6; k++)
        for (int strict = 0; strict < 2; strict++) {
          double d[3], v1 = 0, v2 = 0, t1[FC_NT] = {0}, t2[FC_NT] = {0}, f1[3] = {0}, f2[3] = {0};
          unsigned p1 = 0, p2 = 0;
          fc_kin_strict_direction(kin.R, k, d);
          int rc1 = fc_static_max(&m, &s, d, strict, &v1, t1, &p1, f1);
          fc_static_goal g;
          memset(&g, 0, sizeof g);
          g.d = d;
          g.strict = strict;
          int lps = 0;
          int rc2 = fc_static_best(&m, q, lo, hi, tau, &g, &v2, t2, NULL, f2, &p2, &lps);
          assert_int_equal(rc1, rc2);
          assert_true(rc1 == 0 || rc1 == 1);
          if (rc1 == 0) {
            if (memcmp(&v1, &v2, sizeof v1) || memcmp(t1, t2, sizeof t1) || memcmp(f1, f2, sizeof f1) || p1 != p2)
              fail_msg("%s finger %d direction %d strict %d: %.17g (pattern %#x) by the search, %.17g (%#x) by the "
                       "branch and bound",
                       sets[si], i, k, strict, v1, p1, v2, p2);
            /* the patterns giving the same maximum (within the tolerance that keeps the first): none
               before the chosen one in the search's order, and counted where one comes after it */
            int before = 1, tie_after = 0;
            for (int pp = 0; pp < s.npat; pp++) {
              if (s.pat[pp] == p1) {
                before = 0;
                continue;
              }
              fc_static_set one = s;
              one.pat = &s.pat[pp];
              one.npat = 1;
              double v;
              if (fc_static_solve(&m, &one, &g, &v, NULL, NULL, NULL, NULL) == 0 &&
                  fabs(v - v1) <= 1e-9 * (1 + fabs(v1))) {
                if (before)
                  fail_msg("%s finger %d direction %d: pattern %#x, before the chosen %#x, ties with it", sets[si], i,
                           k, s.pat[pp], p1);
                tie_after = 1;
              }
            }
            tied += tie_after;
            optimal++;
          } else infeasible++;
          lps_search += s.lps + s.npat + 1;
          lps_bb += lps + 1;
        }
      fc_static_free(&s);
      fc_model_free(&m);
    }
    fc_model_free(&m0);
  }
  gsl_rng_free(r);
  assert_true(optimal > 100 && infeasible > 0 &&
              tied > 0); /* every branch met: maxima, strict ones that do not exist, ties */
  assert_true(lps_bb < 0.7 * lps_search);
}

/* ---- the maxima along many directions with each pattern's LP kept across them equal the maxima
   one direction at a time, bit for bit (value, tensions, force, pattern, status) */
static void test_static_max_dirs_is_one_at_a_time(void **u) {
  (void)u;
  const char *sets[2] = {"human", "brook"};
  const double post[2][FC_NJ] = {{0, 45 * DEG, 45 * DEG, 10 * DEG}, {0.1, 20 * DEG, 70 * DEG, 30 * DEG}};
  double dirs[138][3];
  const int nd = fc_forces_directions(dirs, 100);
  int optimal = 0;
  for (int si = 0; si < 2; si++)
    for (int pi = 0; pi < 2; pi++) {
      fc_model m;
      load_builtin(&m, sets[si]);
      double lo[FC_NT] = {0}, hi[FC_NT] = {0};
      for (int t = 0; t < m.nt; t++) {
        lo[t] = m.fmin;
        hi[t] = m.fmax[t];
      }
      fc_static_set s;
      assert_int_equal(fc_static_prepare(&m, post[pi], lo, hi, &s), 0);
      static double v2[138], t2[138][FC_NT], f2[138][3];
      static unsigned p2[138];
      int st2[138];
      memset(t2, 0, sizeof t2);
      memset(f2, 0, sizeof f2);
      assert_int_equal(fc_static_max_dirs(&m, &s, nd, (const double(*)[3])dirs, v2, t2, p2, f2, st2), 0);
      for (int k = 0; k < nd; k++) {
        double v1 = 0, t1[FC_NT] = {0}, f1[3] = {0};
        unsigned p1 = 0;
        int st1 = fc_static_max(&m, &s, dirs[k], 0, &v1, t1, &p1, f1);
        assert_int_equal(st1, st2[k]);
        if (st1) continue;
        if (memcmp(&v1, &v2[k], sizeof v1) || memcmp(t1, t2[k], sizeof t1) || memcmp(f1, f2[k], sizeof f1) ||
            p1 != p2[k])
          fail_msg("%s posture %d direction %d: %.17g (%#x) one at a time, %.17g (%#x) kept per pattern", sets[si], pi,
                   k, v1, p1, v2[k], p2[k]);
        optimal++;
      }
      fc_static_free(&s);
      fc_model_free(&m);
    }
  assert_true(optimal > 400);
}

/* ---- the six strict maxima from the pattern search's own patterns on their small LPs
   (fc_static_prepare_strict) are fc_static_solve's over the same set: the same patterns listed,
   the same status and maximising pattern in every direction, the same maximum to 1e-9 of it and
   the same tensions to 1e-6 N, over fingers a few tenths off each shipped set's, random postures,
   with and without the passive torques and with a tendon's box shut; and the Lagrangian bounds
   leave out most of the patterns' LPs */
static void test_static_prepare_strict_is_the_solve(void **u) {
  (void)u;
  const char *sets[3] = {"human", "brook", "vc1998"};
  static const char *names[4] = {"P.mcp", "IP.mcp", "joint.mcp.K", "joint.pip.K"};
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, 11);
  long pairs = 0, lps = 0;
  int optimal = 0, none = 0;
  for (int si = 0; si < 3; si++) {
    fc_model m0;
    load_builtin(&m0, sets[si]);
    fc_fitpar par[4];
    char err[256];
    for (int k = 0; k < 4; k++) assert_int_equal(fc_fit_par_resolve(&m0, names[k], &par[k], err, sizeof err), 0);
    for (int i = 0; i < 12; i++) {
      fc_model m;
      double q[FC_NJ], lo[FC_NT], hi[FC_NT], tau[FC_NJ];
      static_case(r, &m0, par, i, &m, q, lo, hi, tau);
      fc_static_set s1, s2;
      double v2[6], t2[6][FC_NT];
      unsigned p2[6];
      int st2[6];
      const int rc1 = fc_static_prepare_tau(&m, q, lo, hi, tau, 0, &s1);
      const int rc2 = fc_static_prepare_strict(&m, q, lo, hi, tau, &s2, v2, t2, p2, st2);
      assert_int_equal(rc1, rc2);
      if (rc1) { /* a straight finger: no static set */
        fc_model_free(&m);
        continue;
      }
      assert_int_equal(s1.npat, s2.npat);
      assert_memory_equal(s1.pat, s2.pat, sizeof(unsigned) * (size_t)s1.npat);
      fc_kin kin;
      fc_kin_eval(&m, q, &kin);
      for (int k = 0; k < 6; k++) {
        double d[3], v1 = 0, t1[FC_NT] = {0};
        unsigned p1 = 0;
        fc_kin_strict_direction(kin.R, k, d);
        fc_static_goal g;
        memset(&g, 0, sizeof g);
        g.d = d;
        g.strict = 1;
        const int st1 = fc_static_solve(&m, &s1, &g, &v1, t1, NULL, NULL, &p1);
        assert_int_equal(st1, st2[k]);
        if (st1) {
          none++;
          continue;
        }
        double dt = 0;
        for (int t = 0; t < FC_NT; t++) dt = fmax(dt, fabs(t1[t] - t2[k][t]));
        if (p1 != p2[k] || !(fabs(v1 - v2[k]) <= 1e-9 * (1 + fabs(v1))) || !(dt <= 1e-6))
          fail_msg("%s finger %d direction %d: %.17g N (pattern %#x) by the solve, %.17g N (%#x) by the small LPs, "
                   "tensions %.3g N apart",
                   sets[si], i, k, v1, p1, v2[k], p2[k], dt);
        optimal++;
      }
      pairs += 6L * s1.npat;
      lps += s2.lps_strict;
      fc_static_free(&s1);
      fc_static_free(&s2);
      fc_model_free(&m);
    }
    fc_model_free(&m0);
  }
  gsl_rng_free(r);
  assert_true(optimal > 120 && none > 0);
  assert_true(lps < 0.7 * pairs); /* the bounds leave out a third of the pattern-direction LPs at least */
}

/* ---- the pattern search (one kept LP, each solve from the basis of the one before) finds
   exactly the feasible patterns: every one of the 2^ni slack patterns decided on its own */
static void test_static_search_finds_every_pattern(void **u) {
  (void)u;
  const char *sets[2] = {"human", "brook"};
  const double post[2][FC_NJ] = {{0, 45 * DEG, 45 * DEG, 10 * DEG}, {0, -20 * DEG, 80 * DEG, 40 * DEG}};
  for (int si = 0; si < 2; si++)
    for (int pi = 0; pi < 2; pi++) {
      fc_model m;
      load_builtin(&m, sets[si]);
      double lo[FC_NT], hi[FC_NT];
      for (int t = 0; t < FC_STD_NT; t++) {
        lo[t] = m.fmin;
        hi[t] = m.fmax[t];
      }
      fc_static_set s;
      assert_int_equal(fc_static_prepare(&m, post[pi], lo, hi, &s), 0);
      assert_true(s.ni <= 12);
      fc_static_goal none; /* feasibility alone */
      memset(&none, 0, sizeof none);
      int nfeas = 0;
      for (unsigned p = 0; p < 1u << s.ni; p++) {
        fc_static_set one = s;
        one.pat = &p;
        one.npat = 1;
        double v, t[FC_NT];
        int rc = fc_static_solve(&m, &one, &none, &v, t, NULL, NULL, NULL);
        assert_true(rc == 0 || rc == 1);
        int listed = 0;
        for (int k = 0; k < s.npat; k++) listed |= s.pat[k] == p;
        if (listed != (rc == 0))
          fail_msg("%s posture %d: pattern %#x feasible on its own %d, found by the search %d", sets[si], pi, p,
                   rc == 0, listed);
        nfeas += rc == 0;
      }
      assert_int_equal(nfeas, s.npat);
      assert_true(s.lps < 1 << s.ni); /* the search solves fewer LPs than there are patterns */
      fc_static_free(&s);
      fc_model_free(&m);
    }
}

/* ---- a kept LP solved again after its bounds change gives the optimum of the changed problem
   solved from scratch; solved with a floor, it stops (FC_LP_CUTOFF) exactly where that optimum is
   below the floor, or the problem infeasible, and is solved to the same optimum where it is above */
static void test_kept_lp_equals_fresh(void **u) {
  (void)u;
  gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r, 5);
  enum { N = 8, M = 6 };
  double A[M * N], c[N], rlo[M], rhi[M], xlo[N], xhi[N];
  for (int i = 0; i < M * N; i++) A[i] = gsl_rng_uniform(r) < 0.6 ? 2 * gsl_rng_uniform(r) - 1 : 0;
  for (int j = 0; j < N; j++) {
    c[j] = 2 * gsl_rng_uniform(r) - 1;
    xlo[j] = -1;
    xhi[j] = 1;
  }
  for (int i = 0; i < M; i++) {
    rlo[i] = -0.5;
    rhi[i] = 0.5;
  }
  fc_lp lp = {N, M, c, A, rlo, rhi, xlo, xhi, 1};
  fc_lpk *k = fc_lpk_new(&lp);
  assert_non_null(k);
  int kinds[4] = {0};
  for (int step = 0; step < 300; step++) {
    /* a row or a column rebounded: tighter, looser, fixed, one-sided or free */
    int row = gsl_rng_uniform(r) < 0.5, i = (int)gsl_rng_uniform_int(r, row ? M : N),
        how = (int)gsl_rng_uniform_int(r, 5);
    double a = 2 * gsl_rng_uniform(r) - 1, b = a + gsl_rng_uniform(r),
           lo = how == 2   ? a
                : how == 3 ? -HUGE_VAL
                           : a,
           hi = how == 2   ? a
                : how == 4 ? HUGE_VAL
                           : b;
    if (row) {
      rlo[i] = lo;
      rhi[i] = hi;
      fc_lpk_row_bounds(k, i, lo, hi);
    } else {
      if (!isfinite(lo)) lo = -5;
      if (!isfinite(hi)) hi = 5;
      xlo[i] = lo;
      xhi[i] = hi;
      fc_lpk_col_bounds(k, i, lo, hi);
    }
    double x1[N], x2[N], o1 = 0, o2 = 0;
    int s2 = fc_lp_solve(&lp, x2, &o2), s1;
    if (step % 3 == 0) s1 = fc_lpk_solve(k, x1, &o1);
    else {
      /* a floor 0.05 above or below the optimum (any floor where there is none) */
      const double floor = s2 == FC_LP_OPTIMAL ? o2 + (step % 3 == 1 ? 0.05 : -0.05) : 2 * gsl_rng_uniform(r) - 1;
      s1 = fc_lpk_solve_above(k, floor, x1, &o1);
      if (s1 == FC_LP_CUTOFF) {
        assert_true(s2 == FC_LP_INFEASIBLE || (s2 == FC_LP_OPTIMAL && o2 <= floor));
        kinds[3]++;
        continue;
      }
      assert_true(s2 != FC_LP_OPTIMAL || o2 > floor);
    }
    assert_int_equal(s1, s2);
    if (s1 == FC_LP_OPTIMAL) {
      assert_true(fabs(o1 - o2) < 1e-9 * (1 + fabs(o2)));
      for (int q = 0; q < M; q++) { /* the kept solution is feasible */
        double rv = 0;
        for (int j = 0; j < N; j++) rv += A[q * N + j] * x1[j];
        assert_true(rv >= rlo[q] - 1e-9 && rv <= rhi[q] + 1e-9);
      }
      for (int j = 0; j < N; j++) assert_true(x1[j] >= xlo[j] - 1e-9 && x1[j] <= xhi[j] + 1e-9);
    }
    kinds[s1 == FC_LP_OPTIMAL ? 0 : s1 == FC_LP_INFEASIBLE ? 1 : 2]++;
  }
  assert_true(kinds[0] > 20 && kinds[1] > 20 &&
              kinds[3] > 20); /* optimal and infeasible problems met, and stopped ones */
  fc_lpk_free(k);
  gsl_rng_free(r);
}

/* ---- synthetic data: rows of a CSV template predicted by a model, plus seeded noise */
static void write_synthetic(const char *dir, const char *name, const fc_model *truth, double noise_sd,
                            unsigned long seed) {
  char p[600], fit[600], err[1200];
  // the template: two postures, each single-tendon load, forces 0 for now
  snprintf(p, sizeof p, "%s/%s.csv", dir, name);
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  static const char *post[2] = {"0,45,45,10", "0,-30,95,10"};
  static const char *ten[6] = {"FDP", "FDS", "ED", "LUM", "DI", "PI"};
  static const double kg[6] = {3, 3, 2.5, 0.6, 3, 3};
  fprintf(f, "# synthetic\ntendon,load_kg,ab_deg,mcp_deg,pip_deg,dip_deg,X_N,Y_N,Z_N,X_sd_N,Y_sd_N,Z_sd_N\n");
  for (int a = 0; a < 2; a++)
    for (int t = 0; t < 6; t++)
      fprintf(f, "%s,%g,%s,0,0,0,%g,%g,%g\n", ten[t], kg[t], post[a], noise_sd, noise_sd, noise_sd);
  fclose(f);
  snprintf(fit, sizeof fit, "%s/gen.ini", dir);
  f = fopen(fit, "w");
  fprintf(f, "[fit]\nname = gen\n[data d]\nfile = %s.csv\nkind = tipforce\ncontact = weld\n[free]\nE.mcp = -14..-3\n",
          name);
  fclose(f);
  fc_fitspec s;
  fc_model m;
  assert_int_equal(fc_fit_load_all(fit, NULL, &s, &m, err, sizeof err), 0);
  int nv = fc_fit_nvalues(&s);
  double *pred = malloc(sizeof(double) * (size_t)nv);
  int *ok = malloc(sizeof(int) * (size_t)s.nrow);
  assert_int_equal(fc_fit_predict(truth, &s, pred, ok), 0);
  gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(g, seed);
  f = fopen(p, "w");
  fprintf(f, "# synthetic: generated by the test suite from a known model, noise sd %g N\n", noise_sd);
  fprintf(f, "tendon,load_kg,ab_deg,mcp_deg,pip_deg,dip_deg,X_N,Y_N,Z_N,X_sd_N,Y_sd_N,Z_sd_N\n");
  for (int r = 0, o = 0; r < s.nrow; r++, o += 3) {
    fprintf(f, "%s,%g,%s", ten[r % 6], kg[r % 6], post[r / 6]);
    for (int c = 0; c < 3; c++) fprintf(f, ",%.9g", pred[o + c] + gsl_ran_gaussian(g, noise_sd));
    fprintf(f, ",%g,%g,%g\n", noise_sd, noise_sd, noise_sd);
  }
  fclose(f);
  gsl_rng_free(g);
  free(pred);
  free(ok);
  fc_fit_spec_free(&s);
  fc_model_free(&m);
}

static void set_param(fc_model *m, const char *name, double value) {
  fc_fitpar p = {0};
  char err[300];
  assert_int_equal(fc_fit_par_resolve(m, name, &p, err, sizeof err), 0);
  fc_model out;
  assert_int_equal(fc_fit_par_apply(m, &p, 1, &value, &out, err, sizeof err), 0);
  fc_model_free(m);
  *m = out;
}

/* a synthetic fit's start: a scratch folder of its own (d, n bytes) and the human set to make the
   truth from */
static void synthetic_start(char *d, size_t n, const char *name, fc_model *truth) {
  char err[256];
  fc_tmpdir(d, n, "fit", name);
  assert_int_equal(fc_mkdirs(d, err, sizeof err), 0);
  load_builtin(truth, "human");
}

/* a fit file written from text, loaded and run (every step must succeed) */
/* a scratch folder of the test (d) holding one data file with the text */
static void scratch_with_csv(char *d, size_t dn, const char *tag, const char *name, const char *text) {
  char err[300], csv[300];
  fc_tmpdir(d, dn, "fit", tag);
  assert_int_equal(fc_mkdirs(d, err, sizeof err), 0);
  snprintf(csv, sizeof csv, "%s/%s", d, name);
  fc_write_file(csv, text);
}

static void fit_from_text(const char *path, const char *text, fc_fitspec *s, fc_model *base, fc_fit_result *r) {
  char err[1200];
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
  assert_int_equal(fc_fit_load_all(path, NULL, s, base, err, sizeof err), 0);
  assert_int_equal(fc_fit_run(base, s, r, err, sizeof err), 0);
}

/* ---- recovery: moment arms +-20 %, lateral bands x2, noise at the ACT file's SDs */
static void test_fit_synthetic_recovery(void **u) {
  (void)u;
  char d[128], fit[300], err[1200];
  fc_model truth;
  synthetic_start(d, sizeof d, "recover", &truth);
  const char *names[4] = {"P.mcp", "S.pip", "ID.mcp", "group.bands"};
  double tv[4] = {12 * 1.2, 5.85 * 0.8, 2.0 * 1.2, 2.0};
  set_param(&truth, "P.mcp", tv[0]);
  set_param(&truth, "S.pip", tv[1]);
  set_param(&truth, "ID.mcp", tv[2]);
  for (int i = 0; i < truth.ne; i++) /* the lateral bands, twice as stiff */
    if (!strcmp(truth.el[i].name, "EP3") || !strcmp(truth.el[i].name, "ED3") || !strcmp(truth.el[i].name, "IP3") ||
        !strcmp(truth.el[i].name, "ID3") || !strcmp(truth.el[i].name, "L3"))
      truth.el[i].K *= 2;
  assert_int_equal(fc_model_finish(&truth, err, sizeof err), 0);
  write_synthetic(d, "data", &truth, 0.4, 7);
  snprintf(fit, sizeof fit, "%s/recover.ini", d);
  fc_fitspec s;
  fc_model base;
  fc_fit_result r;
  fit_from_text(fit,
                "[fit]\nname = recover\nmodel = human\nseed = 3\ncv = folds:3\nglobal_evals = 150\nlocal_iters = 40\n"
                "[data d]\nfile = data.csv\nkind = tipforce\ncontact = weld\n"
                "[group bands]\nmembers = EP3.K, ED3.K, IP3.K, ID3.K, L3.K\n"
                "[free]\nP.mcp = 6..20 | prior none\nS.pip = 2..10 | prior none\nID.mcp = -2..6 | prior "
                "none\ngroup.bands = 0.3..5 | prior none\n"
                "LUM.fmax = 5..30\n",
                &s, &base, &r);
  for (int k = 0; k < 4; k++) {
    assert_string_equal(s.par[k].name, names[k]);
    assert_false(r.unidentified[k]);
    /* moment arms are seen directly; the bands' stiffness only through how the network shares load */
    double rel = k == 3 ? 0.5 : 0.25;
    if (!(r.se[k] > 0 && r.se[k] < rel * fabs(tv[k])))
      fail_msg("%s: SE %g of a true %g: not determined", names[k], r.se[k], tv[k]);
    if (fabs(r.p[k] - tv[k]) > 2 * r.se[k]) fail_msg("%s: fitted %g, true %g, SE %g", names[k], r.p[k], tv[k], r.se[k]);
  }
  /* a maximal force cannot show in tip forces under hanging loads: flagged, and left at its prior */
  assert_true(r.unidentified[4]);
  assert_true(fabs(r.p[4] - 12.6) < 1e-3);
  assert_true(r.cost < r.cost0);
  assert_true(r.cv_rms >= r.train_rms * 0.5 && r.cv_rms < 3); /* near the noise: about 1 */
  // the writer: the files, the fitted set loads with --model, its provenance names the fit file
  fc_prov tp = fc_test_prov("fit", &base, s.seed);
  assert_int_equal(fc_fit_write(&base, &s, &r, NULL, 0, &tp, NULL, d, err, sizeof err), 0);
  char p[400];
  static const char *files[] = {"params.ini", "report.md",  "parameters.csv", "residuals.csv",
                                "forces.png", "parity.png", "shifts.png"};
  for (int i = 0; i < FC_N(files); i++) {
    snprintf(p, sizeof p, "%s/%s", d, files[i]);
    assert_true(fc_exists(p));
  }
  snprintf(p, sizeof p, "%s/params.ini", d);
  fc_model fitted;
  assert_int_equal(fc_model_load(&fitted, p, err, sizeof err), 0);
  assert_string_equal(fitted.name, "recover");
  assert_true(fabs(fitted.el[fc_element_index(&fitted, "P")].cross[FC_MCP].p[0] - r.p[0]) < 1e-6);
  assert_true(fc_file_has(p, "recover.ini (fnv1a64:"));
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "not determined by the data"));
  assert_true(fc_file_has(p, "cross-validated"));
  assert_true(fc_file_has(p, "(3 seeded folds of the conditions)"));
  /* more folds asked than there are conditions (the fit then makes one a fold): the report says so */
  s.cv_kfold = 64;
  assert_int_equal(fc_fit_write(&base, &s, &r, NULL, 0, &tp, NULL, d, err, sizeof err), 0);
  assert_true(fc_file_has(p, "(folds:64 asked of 3 conditions: one condition a fold, 3 folds)"));
  s.cv_kfold = 3;
  fc_model_free(&fitted);
  fc_fit_result_free(&r);
  fc_fit_spec_free(&s);
  fc_model_free(&base);
  fc_model_free(&truth);
  fc_rmdir(d);
}

/* ---- the shared-load kind: a tendon's tension per newton of fingertip force when every tendon
   shares a strict force with least effort (static set). From synthetic data of a known finger
   (FDS's PIP arm at 0.8 of the human's) the fit recovers the arm (forces of 1 N, within both
   sets' strict maxima there); a file without the kind's column is refused by name */
static void test_fit_shared_load(void **u) {
  (void)u;
  char d[128], fit[300], csv[300], err[1200];
  fc_model truth;
  synthetic_start(d, sizeof d, "shared", &truth);
  const double tv = 5.85 * 0.8;
  set_param(&truth, "S.pip", tv);
  assert_int_equal(fc_model_finish(&truth, err, sizeof err), 0);
  static const char *const ten[4] = {"FDP", "FDS", "DI", "ED"}, *const dir[3] = {"palmar", "distal", "ulnar"};
  const char *head =
      "# synthetic: generated by the test suite from a known model\ntendon,direction,force_N,tension_per_N,sd\n";
  snprintf(csv, sizeof csv, "%s/shared.csv", d);
  FILE *f = fopen(csv, "w");
  fputs(head, f);
  for (int i = 0; i < 12; i++) fprintf(f, "%s,%s,1,1,0.02\n", ten[i % 4], dir[i / 4]);
  fclose(f);
  snprintf(fit, sizeof fit, "%s/shared.ini", d);
  const char *text = "[fit]\nname = shared\nmodel = human\nseed = 2\nglobal_evals = 60\nlocal_iters = 30\n"
                     "[data sh]\nfile = shared.csv\nkind = shared\nposture = vc_45_45_10\neffort = sum\n"
                     "[free]\nS.pip = 2..10 | prior none\n";
  fc_write_file(fit, text);
  fc_fitspec s;
  fc_model base;
  assert_int_equal(fc_fit_load_all(fit, NULL, &s, &base, err, sizeof err), 0);
  assert_int_equal(s.nrow, 12);
  double pred[12], pb[12];
  int ok[12];
  assert_int_equal(fc_fit_predict(&truth, &s, pred, ok), 0);
  assert_int_equal(fc_fit_predict(&base, &s, pb, ok), 0);
  double moved = 0;
  for (int i = 0; i < 12; i++) {
    assert_true(pred[i] >= 0);
    moved = fmax(moved, fabs(pred[i] - pb[i]));
  }
  assert_true(moved > 0.05); /* the data see the arm */
  fc_fit_spec_free(&s);
  fc_model_free(&base);
  f = fopen(csv, "w");
  fputs(head, f);
  for (int i = 0; i < 12; i++) fprintf(f, "%s,%s,1,%.9g,0.02\n", ten[i % 4], dir[i / 4], pred[i]);
  fclose(f);
  fc_fit_result r;
  fit_from_text(fit, text, &s, &base, &r);
  if (!(fabs(r.p[0] - tv) < 0.05 && r.se[0] > 0 && r.se[0] < 0.2))
    fail_msg("S.pip fitted %g +- %g, true %g", r.p[0], r.se[0], tv);
  fc_fit_result_free(&r);
  fc_fit_spec_free(&s);
  fc_model_free(&base);
  /* a bad column is named */
  f = fopen(csv, "w");
  fputs("tendon,direction,value\nFDS,palmar,1\n", f);
  fclose(f);
  fc_write_file(fit, text);
  assert_int_not_equal(fc_fit_load_all(fit, NULL, &s, &base, err, sizeof err), 0);
  assert_non_null(strstr(err, "missing column tension_per_N (a shared file needs it)"));
  fc_model_free(&truth);
  fc_rmdir(d);
}

/* FDP's DIP:PIP arm ratio as a parameter: its base value is the ratio of the arms at the rest
   angles, and set with the PIP arm free it holds the DIP arm at that ratio of the fitted PIP arm
   whatever the order the fit file names them in; names it cannot be are refused */
static void test_fit_arm_ratio(void **u) {
  (void)u;
  fc_model m;
  load_builtin(&m, "human");
  char err[400];
  fc_fitpar par[2];
  memset(par, 0, sizeof par);
  assert_int_equal(fc_fit_par_resolve(&m, "P.dip.per_pip", &par[0], err, sizeof err), 0);
  assert_float_equal(par[0].base, 3.64 / 6.5, 1e-12);
  assert_int_equal(fc_fit_par_resolve(&m, "P.pip", &par[1], err, sizeof err), 0);
  const double v[2] = {0.45, 7.0};
  fc_model out;
  assert_int_equal(fc_fit_par_apply(&m, par, 2, v, &out, err, sizeof err), 0);
  const int P = fc_element_index(&out, "P");
  assert_float_equal(out.el[P].cross[FC_PIP].p[0], 7.0, 1e-12);
  assert_float_equal(out.el[P].cross[FC_DIP].p[0], 0.45 * 7.0, 1e-12);
  fc_model_free(&out);
  fc_fitpar bad;
  memset(&bad, 0, sizeof bad);
  assert_int_equal(fc_fit_par_resolve(&m, "P.dip.per_dip", &bad, err, sizeof err), -1);
  assert_non_null(strstr(err, "needs another joint P crosses"));
  assert_int_equal(fc_fit_par_resolve(&m, "E.mcp.per_pip", &bad, err, sizeof err), -1);
  fc_model_free(&m);
}

/* one name space: a parameter named as the parameter file spells it (SECTION.ITEM.KEY) is the same
   parameter as its short name, and a value set through it lands where the file would put it (read back
   through the printed file); a misspelt key is refused naming the file's spelling */
static void test_fit_par_file_spelling(void **u) {
  (void)u;
  fc_model m;
  load_builtin(&m, "human");
  char err[400];
  static const char *const pair[][2] = {{"joint.pip.stiffness_Nmm_per_rad", "joint.pip.K"},
                                        {"joint.mcp.rest_deg", "joint.mcp.rest_deg"},
                                        {"tendon.FDP.max_force_N", "FDP.fmax"},
                                        {"FDS.max_force_N", "FDS.fmax"},
                                        {"element.EP3.stiffness_N_per_mm", "EP3.K"},
                                        {"element.P.mcp", "P.mcp"},
                                        {"model.contact_stiffness_N_per_mm", "contact.k_env"},
                                        {"model.weld_rot_stiffness_Nmm_per_rad", "contact.k_rot"}};
  static const char *const printed[] = {"stiffness_Nmm_per_rad = 12.5",
                                        "rest_deg = 12.5",
                                        "max_force_N = 12.5",
                                        "max_force_N = 12.5",
                                        "stiffness_N_per_mm = 12.5",
                                        NULL,
                                        "contact_stiffness_N_per_mm = 12.5",
                                        "weld_rot_stiffness_Nmm_per_rad = 12.5"};
  for (int i = 0; i < 8; i++) {
    fc_fitpar a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    assert_int_equal(fc_fit_par_resolve(&m, pair[i][0], &a, err, sizeof err), 0);
    assert_int_equal(fc_fit_par_resolve(&m, pair[i][1], &b, err, sizeof err), 0);
    assert_int_equal(a.kind, b.kind);
    assert_int_equal(a.el, b.el);
    assert_int_equal(a.joint, b.joint);
    assert_int_equal(a.idx, b.idx);
    assert_float_equal(a.base, b.base, 0);
    assert_string_equal(a.name, pair[i][0]); /* reported as written */
    if (!printed[i]) continue;
    const double v = 12.5;
    fc_model out;
    assert_int_equal(fc_fit_par_apply(&m, &a, 1, &v, &out, err, sizeof err), 0);
    char *txt = fc_model_print(&out);
    assert_non_null(strstr(txt, printed[i]));
    free(txt);
    fc_model_free(&out);
  }
  fc_fitpar bad;
  memset(&bad, 0, sizeof bad);
  assert_int_equal(fc_fit_par_resolve(&m, "joint.pip.stiffness", &bad, err, sizeof err), -1);
  assert_non_null(strstr(err, "stiffness_Nmm_per_rad"));
  assert_int_equal(fc_fit_par_resolve(&m, "tendon.XYZ.max_force_N", &bad, err, sizeof err), -1);
  assert_non_null(strstr(err, "tendon.XYZ.max_force_N"));
  fc_model_free(&m);
}

/* two synthetic tipforce sets of one truth (the human set with FDP's MCP arm at 14 mm), da.csv and
   db.csv, with their own noise, in a scratch folder of their own */
static void two_synthetic_sets(char *d, size_t n, const char *name, fc_model *truth) {
  char err[300];
  synthetic_start(d, n, name, truth);
  set_param(truth, "P.mcp", 14);
  assert_int_equal(fc_model_finish(truth, err, sizeof err), 0);
  write_synthetic(d, "da", truth, 0.4, 11);
  write_synthetic(d, "db", truth, 0.4, 12);
}

/* cv = sets: each data set is one fold, and its rows are predicted by the fit to the other sets
   alone: the same predictions as a fit file holding the other set only, fitted and asked for them */
static void test_fit_cv_sets(void **u) {
  (void)u;
  char d[128], fit[300], err[1200];
  fc_model truth;
  two_synthetic_sets(d, sizeof d, "cvsets", &truth);
  const char *head = "[fit]\nname = cvs\nmodel = human\nseed = 2\ncv = sets\nglobal_evals = 20\nlocal_iters = 15\n";
  const char *tail = "[free]\nP.mcp = 6..20\nE.mcp = -14..-3\n";
  snprintf(fit, sizeof fit, "%s/both.ini", d);
  FILE *f = fopen(fit, "w");
  fprintf(f,
          "%s[data a]\nfile = da.csv\nkind = tipforce\ncontact = weld\n[data b]\nfile = db.csv\nkind = "
          "tipforce\ncontact = weld\n%s",
          head, tail);
  fclose(f);
  fc_fitspec s;
  fc_model base;
  assert_int_equal(fc_fit_load_all(fit, NULL, &s, &base, err, sizeof err), 0);
  fc_fit_result r;
  assert_int_equal(fc_fit_run(&base, &s, &r, err, sizeof err), 0);
  assert_int_equal(r.nfold, 2);
  for (int i = 0; i < s.nrow; i++) assert_int_equal(r.fold_of_row[i], s.row[i].set);
  for (int k = 0; k < s.npar; k++) assert_int_equal(r.kink[k], 0); /* fingertip forces: smooth in the moment arms */
  /* set a predicted by a fit to set b alone */
  char fb[300];
  snprintf(fb, sizeof fb, "%s/b_only.ini", d);
  f = fopen(fb, "w");
  fprintf(f, "%s[data b]\nfile = db.csv\nkind = tipforce\ncontact = weld\n%s", head, tail);
  fclose(f);
  fc_fitspec sb;
  fc_model bb;
  assert_int_equal(fc_fit_load_all(fb, NULL, &sb, &bb, err, sizeof err), -1); /* one set: cv = sets is refused */
  assert_non_null(strstr(err, "b_only.ini:5: [fit] cv = sets: leaving one data set out needs at least two"));
  f = fopen(fb, "w");
  fprintf(f,
          "[fit]\nname = cvs\nmodel = human\nseed = 2\nglobal_evals = 20\nlocal_iters = 15\n[data b]\nfile = "
          "db.csv\nkind = tipforce\ncontact = weld\n%s",
          tail);
  fclose(f);
  assert_int_equal(fc_fit_load_all(fb, NULL, &sb, &bb, err, sizeof err), 0);
  fc_fit_result rb;
  assert_int_equal(fc_fit_run(&bb, &sb, &rb, err, sizeof err), 0);
  fc_model mb;
  assert_int_equal(fc_fit_model(&bb, &sb, rb.p, &mb, err, sizeof err), 0);
  const int nv = fc_fit_nvalues(&s);
  double *pred = malloc(sizeof(double) * (size_t)nv);
  int *ok = malloc(sizeof(int) * (size_t)s.nrow);
  assert_int_equal(fc_fit_predict(&mb, &s, pred, ok), 0);
  int checked = 0;
  for (int i = 0, o = 0; i < s.nrow; o += s.row[i].nv, i++) {
    if (s.row[i].set != 0) continue;
    assert_true(ok[i] && r.ok_cv[i]);
    for (int v = 0; v < s.row[i].nv; v++) {
      assert_float_equal(r.pred_cv[o + v], pred[o + v], 1e-6 * (1 + fabs(pred[o + v])));
      checked++;
    }
  }
  assert_int_equal(checked, 36);
  char p[400];
  fc_prov tp = fc_test_prov("fit", &base, s.seed);
  assert_int_equal(fc_fit_write(&base, &s, &r, NULL, 0, &tp, NULL, d, err, sizeof err), 0);
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "(leave one data set out: each set predicted by the fit to the others, 2 folds)"));
  free(pred);
  free(ok);
  fc_model_free(&mb);
  fc_fit_result_free(&rb);
  fc_fit_spec_free(&sb);
  fc_model_free(&bb);
  fc_fit_result_free(&r);
  fc_fit_spec_free(&s);
  fc_model_free(&base);
  fc_model_free(&truth);
  fc_rmdir(d);
}

/* ---- a test set (use = test): never fitted, predicted by the fitted model. The fit is the one
   of the other set alone (the same parameters), the test set's predictions are that model's, the
   report and tables say which set is which and give the test set's error apart, and its rows are
   in no cross-validation fold. A fit of test sets alone, and cv = sets with one set to fit, are
   refused at the file's line. */
static void test_fit_test_set(void **u) {
  (void)u;
  char d[128], fit[300], err[1200], text[900];
  fc_model truth;
  two_synthetic_sets(d, sizeof d, "testset", &truth);
  const char *head = "[fit]\nname = tset\nmodel = human\nseed = 2\nglobal_evals = 20\nlocal_iters = 15\n";
  const char *tail = "[free]\nP.mcp = 6..20\nE.mcp = -14..-3\n";
  fc_fitspec s, sa;
  fc_model base, ba;
  fc_fit_result r, ra;
  snprintf(fit, sizeof fit, "%s/with_test.ini", d);
  snprintf(text, sizeof text,
           "%s[data a]\nfile = da.csv\nkind = tipforce\ncontact = weld\n[data b]\nfile = db.csv\nkind = "
           "tipforce\ncontact = weld\nuse = test\n%s",
           head, tail);
  fit_from_text(fit, text, &s, &base, &r);
  snprintf(fit, sizeof fit, "%s/a_only.ini", d);
  snprintf(text, sizeof text, "%s[data a]\nfile = da.csv\nkind = tipforce\ncontact = weld\n%s", head, tail);
  fit_from_text(fit, text, &sa, &ba, &ra);
  for (int k = 0; k < s.npar; k++) assert_float_equal(r.p[k], ra.p[k], 1e-9 * (1 + fabs(ra.p[k])));
  assert_float_equal(r.cv_rms, ra.cv_rms, 1e-9);
  assert_int_equal(r.nfold, ra.nfold);
  assert_int_equal(r.nv_train, ra.nv);
  assert_int_equal(r.nv_test, 36);
  /* the test rows: in no fold, predicted by the fitted model, their error apart */
  double S = 0;
  int n = 0;
  for (int i = 0, o = 0; i < s.nrow; o += s.row[i].nv, i++) {
    if (s.row[i].set != 1) {
      assert_true(r.fold_of_row[i] >= 0);
      continue;
    }
    assert_int_equal(r.fold_of_row[i], -1);
    assert_true(r.ok[i] && r.ok_cv[i]);
    for (int v = 0; v < s.row[i].nv; v++) {
      assert_true(r.pred_cv[o + v] == r.pred[o + v]);
      const double e = (r.pred[o + v] - s.row[i].y[v]) / s.row[i].sd[v];
      S += e * e;
      n++;
    }
  }
  assert_int_equal(n, 36);
  assert_float_equal(r.test_rms, sqrt(S / n), 1e-12);
  /* every fitted prediction's standard error, the test rows' too: sqrt(J_i C J_i^T) with C from
     the standard errors and correlations, in the value's unit */
  {
    const int nvv = fc_fit_nvalues(&s), np = s.npar;
    double *J = malloc(sizeof(double) * (size_t)(nvv + np) * (size_t)np);
    assert_int_equal(fc_fit_jacobian(&base, &s, r.p, 1, J), 0);
    int checked = 0;
    for (int i = 0, o = 0; i < s.nrow; o += s.row[i].nv, i++)
      for (int v = 0; v < s.row[i].nv; v++) {
        double var = 0;
        for (int a = 0; a < np; a++)
          for (int b = 0; b < np; b++)
            var += J[(o + v) * np + a] * r.corr[a][b] * r.se[a] * r.se[b] * J[(o + v) * np + b];
        const double want = sqrt(var) * s.row[i].sd[v];
        assert_float_equal(r.pred_se[o + v], want, 1e-6 * want + 1e-12);
        checked += want > 1e-3; /* the values that move with the moment arms fitted */
      }
    assert_true(checked >= 12); /* FDP's rows and ED's, in both sets: the tendons whose MCP arms are fitted */
    free(J);
  }
  fc_model mf;
  assert_int_equal(fc_fit_model(&ba, &sa, ra.p, &mf, err, sizeof err), 0);
  double *pred = malloc(sizeof(double) * (size_t)fc_fit_nvalues(&s));
  int *ok = malloc(sizeof(int) * (size_t)s.nrow);
  fc_fit_predict(&mf, &s, pred, ok);
  for (int i = 0, o = 0; i < s.nrow; o += s.row[i].nv, i++)
    if (s.row[i].set == 1)
      for (int v = 0; v < s.row[i].nv; v++)
        assert_float_equal(r.pred[o + v], pred[o + v], 1e-6 * (1 + fabs(pred[o + v])));
  free(pred);
  free(ok);
  fc_model_free(&mf);
  fc_prov tp = fc_test_prov("fit", &base, s.seed);
  assert_int_equal(fc_fit_write(&base, &s, &r, NULL, 0, &tp, NULL, d, err, sizeof err), 0);
  char p[400];
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "| b (**test set: not fitted**) | tipforce |"));
  char want[200];
  snprintf(want, sizeof want,
           "**Test sets (never fitted, predicted by the fitted model): RMS scaled residual %.3f over 36 values**",
           r.test_rms);
  if (!fc_file_has(p, want)) fail_msg("report.md does not hold '%s'", want);
  assert_true(fc_file_has(p, "| test sets, fitted model |"));
  assert_true(fc_file_has(p, " | test |\n"));
  snprintf(p, sizeof p, "%s/residuals.csv", d);
  assert_true(fc_file_has(p, ",X_N,test,"));
  /* ranked as a topology, each network's test-set RMS stands beside its cross-validated error */
  {
    static fc_fit_topo topo[1];
    snprintf(topo[0].model, sizeof topo[0].model, "human");
    topo[0].checksum = base.checksum;
    topo[0].ok = 1;
    topo[0].r = r;
    assert_int_equal(fc_fit_write(&base, &s, &r, topo, 1, &tp, NULL, d, err, sizeof err), 0);
    snprintf(p, sizeof p, "%s/report.md", d);
    assert_true(fc_file_has(p, "| AICc | test sets' RMS |"));
    snprintf(want, sizeof want, " | %.3f |\n", r.test_rms);
    if (!fc_file_has(p, want)) fail_msg("report.md does not hold '%s'", want);
    snprintf(p, sizeof p, "%s/topologies.csv", d);
    snprintf(want, sizeof want, ",%.6g\n", r.test_rms);
    if (!fc_file_has(p, want)) fail_msg("topologies.csv does not hold '%s'", want);
  }
  fc_fit_result_free(&r);
  fc_fit_spec_free(&s);
  fc_model_free(&base);
  fc_fit_result_free(&ra);
  fc_fit_spec_free(&sa);
  fc_model_free(&ba);
  /* refused: test sets alone; cv = sets with one set to fit */
  snprintf(fit, sizeof fit, "%s/bad.ini", d);
  FILE *f = fopen(fit, "w");
  fprintf(f, "%s[data b]\nfile = db.csv\nkind = tipforce\ncontact = weld\nuse = test\n%s", head, tail);
  fclose(f);
  assert_int_equal(fc_fit_load_all(fit, NULL, &s, &base, err, sizeof err), -1);
  if (!strstr(err, "bad.ini:11: [data b] use = test: every data set is a test set")) fail_msg("%s", err);
  f = fopen(fit, "w");
  fprintf(f,
          "[fit]\nname = tset\ncv = sets\n[data a]\nfile = da.csv\nkind = tipforce\ncontact = weld\n[data b]\nfile = "
          "db.csv\nkind = tipforce\ncontact = weld\nuse = test\n%s",
          tail);
  fclose(f);
  assert_int_equal(fc_fit_load_all(fit, NULL, &s, &base, err, sizeof err), -1);
  if (!strstr(err, "bad.ini:3: [fit] cv = sets: leaving one data set out needs at least two (there is one to fit; test "
                   "sets are not fitted)"))
    fail_msg("%s", err);
  f = fopen(fit, "w");
  fprintf(f, "%s[data b]\nfile = db.csv\nkind = tipforce\nuse = later\n%s", head, tail);
  fclose(f);
  assert_int_equal(fc_fit_load_all(fit, NULL, &s, &base, err, sizeof err), -1);
  if (!strstr(err, "bad.ini:10: [data b] use = later: expected fit (the default) or test")) fail_msg("%s", err);
  fc_model_free(&truth);
  fc_rmdir(d);
}

/* ---- a fit on a kink of the data. The human set's largest strictly palmar force at 0/45/45/10
   (static definition) rises with ED's strength up to about 247.5 N, where ED stops limiting it,
   and stays there (12.0 N, far below the measured 27.9 N); the dorsal maximum goes on rising
   through 7.5 N there. So with a weak prior the palmar row pushes ED.fmax up to its kink and the
   dorsal row pushes back beyond it: the optimum is the kink, a corner of S. The fit must say so
   (one-sided derivatives of S of opposite signs, the palmar value named), the palmar prediction
   must be flat just above the fitted value and lower just below it, and the report must give
   how each local phase ended (the least-squares phase held to one iteration, the polish going
   on to a minimum; without the polish, that it was not checked). */
static void test_fit_on_a_kink(void **u) {
  (void)u;
  char d[128], fit[300], err[1200];
  scratch_with_csv(d, sizeof d, "kink", "vc.csv", "direction,max_force_N,sd_N\npalmar,27.9,4.1\ndorsal,7.5,1.5\n");
  for (int polish = 1; polish >= 0; polish--) {
    char text[600];
    snprintf(fit, sizeof fit, "%s/kink.ini", d);
    snprintf(text, sizeof text,
             "[fit]\nname = kink\nmodel = human\nseed = 1\ncv = conditions\nprior_spread = 2\nglobal_evals = "
             "0\nlocal_iters = 1\npolish_evals = %d\n"
             "[data vc]\nfile = vc.csv\nkind = maxforce\nposture = 0,45,45,10\ndefinition = static\n[free]\nED.fmax = "
             "30..300\n",
             polish ? 400 : 0);
    fc_fitspec s;
    fc_model base;
    fc_fit_result r;
    fit_from_text(fit, text, &s, &base, &r);
    fc_prov tp = fc_test_prov("fit", &base, s.seed);
    assert_int_equal(fc_fit_write(&base, &s, &r, NULL, 0, &tp, NULL, d, err, sizeof err), 0);
    char rp[300];
    snprintf(rp, sizeof rp, "%s/report.md", d);
    assert_true(fc_file_has(rp, "Local phase: 1 Levenberg-Marquardt iterations, stopped at S"));
    if (!polish) {
      assert_true(fc_file_has(rp, "no polish (`polish_evals = 0`)"));
      assert_true(r.cost == r.cost_lm);
    } else {
      assert_true(fc_file_has(rp, "(its iteration cap reached)"));
      assert_true(fc_file_has(rp, "a minimum to that tolerance"));
      assert_false(r.polish_capped);
      assert_true(r.cost < r.cost_lm);
      /* on the kink */
      assert_int_equal(r.kink[0], 1);
      assert_true(r.dS_below[0] < -1e-3 && r.dS_above[0] > 1e-3);
      assert_true(r.p[0] > 150 && r.p[0] < 300); /* well above the base 87.9 */
      assert_true(fc_file_has(rp, "on a kink of the data (below)"));
      assert_true(fc_file_has(rp, "the slope of vc palmar (CSV line 2) max_force_N jumps there"));
      assert_true(fc_file_has(rp, "the data hold it from both sides, at a corner"));
      snprintf(rp, sizeof rp, "%s/parameters.csv", d);
      assert_true(fc_file_has(rp, "on_kink,dS_below,dS_above"));
      /* the dorsal maximum: flat above the fitted strength, lower below it */
      const int nv = fc_fit_nvalues(&s);
      double pr[3][8];
      int ok[8];
      const double at[3] = {r.p[0] * (1 - 1e-3), r.p[0], r.p[0] * (1 + 1e-3)};
      for (int t = 0; t < 3; t++) {
        fc_model m;
        assert_int_equal(fc_fit_par_apply(&base, s.par, 1, &at[t], &m, err, sizeof err), 0);
        assert_int_equal(fc_fit_predict(&m, &s, pr[t], ok), 0);
        fc_model_free(&m);
      }
      assert_int_equal(nv, 2);
      assert_int_equal(r.kink_value[0], 0); /* the palmar row */
      assert_float_equal(pr[2][0], pr[1][0], 1e-9 * pr[1][0]);
      assert_true(pr[0][0] < pr[1][0] - 1e-4 * pr[1][0]);
      assert_true(pr[1][0] < 27.9);
      /* the dorsal maximum is smooth there, above its measurement */
      const double below = pr[1][1] - pr[0][1], above = pr[2][1] - pr[1][1];
      assert_true(below > 0 && fabs(below - above) < 1e-3 * below && pr[1][1] > 7.5);
      /* the next experiment: a maximal force acts on no tendon loading's fingertip force, so the
         candidates drawn along it differ by rounding alone, and nothing is proposed */
      char cmd[600];
      snprintf(cmd, sizeof cmd, "fit %s --propose 2 --out %s/p", fit, d);
      assert_int_equal(fc_run_cli(cmd, "/dev/null", fc_tmp("fit_err.txt")), 0);
      snprintf(rp, sizeof rp, "%s/p/report.md", d);
      assert_true(fc_file_has(rp, "**No candidate loading tells the candidates apart**: the largest spread is "));
      assert_false(fc_file_has(rp, "| rank | posture |"));
      /* proposals drawn from the covariance say that it does not hold along a parameter on a kink */
      fc_proposals *pp = calloc(1, sizeof *pp);
      pp->n = 1;
      pp->nmodels = 24;
      pp->ncand = 1;
      pp->top = 1;
      snprintf(pp->p[0].posture, sizeof pp->p[0].posture, "flexed");
      pp->p[0].t[0] = 10;
      pp->p[0].spread = 1;
      assert_int_equal(fc_fit_write(&base, &s, &r, NULL, 0, &tp, pp, d, err, sizeof err), 0);
      snprintf(rp, sizeof rp, "%s/report.md", d);
      assert_true(
          fc_file_has(rp, "and 1 parameter rests on a kink of the data (above): along `ED.fmax` the samples' spread"));
      free(pp);
    }
    fc_fit_result_free(&r);
    fc_fit_spec_free(&s);
    fc_model_free(&base);
  }
  fc_rmdir(d);
}

/* ---- the topology variants' physics: a lumbrical drawing its force from FDP, and oblique
   retinacular ligaments coupling PIP extension to DIP extension */
static double tension_of(const fc_model *m, const fc_state *st, const char *el) {
  int e = fc_element_index(m, el);
  assert_true(e >= 0);
  return st->net.T[e];
}

static void test_topology_variants(void **u) {
  (void)u;
  char err[300];
  fc_model lf, orl, hu;
  assert_int_equal(fc_model_open(&lf, "lum_from_fdp", err, sizeof err), 0);
  assert_int_equal(fc_model_open(&orl, "orl", err, sizeof err), 0);
  load_builtin(&hu, "human");
  fc_load ld;
  fc_state st;
  // the FDP tendon above the origin carries FDP's tension, below it FDP's minus LUM's
  fc_load_init(&lf, &ld);
  set_inputs(&ld, "FDP=weight:10 LUM=weight:4 ED=weight:3");
  fc_load_prepare(&lf, &ld);
  assert_int_equal(fc_solve(&lf, &ld, 0, &st), FC_CONVERGED);
  assert_float_equal(tension_of(&lf, &st, "P0"), 10, 1e-9);
  assert_float_equal(tension_of(&lf, &st, "L"), 4, 1e-9);
  assert_float_equal(tension_of(&lf, &st, "P"), 6, 1e-7);
  // pulling FDP moves the lumbrical's origin: with LUM held (hard) the lumbrical stretches
  fc_load_init(&lf, &ld);
  set_inputs(&ld, "FDP=pull:3 LUM=hard FDS=free ED=free DI=free PI=free");
  memcpy(ld.q_ref, (double[FC_NJ]){0, 45 * DEG, 45 * DEG, 10 * DEG}, sizeof ld.q_ref);
  fc_load_prepare(&lf, &ld);
  assert_int_equal(fc_solve(&lf, &ld, 1, &st), FC_CONVERGED);
  assert_true(tension_of(&lf, &st, "L") > 1); /* a detached lumbrical (human) would stay at rest */
  fc_load_init(&hu, &ld);
  set_inputs(&ld, "FDP=pull:3 LUM=hard FDS=free ED=free DI=free PI=free");
  memcpy(ld.q_ref, (double[FC_NJ]){0, 45 * DEG, 45 * DEG, 10 * DEG}, sizeof ld.q_ref);
  fc_load_prepare(&hu, &ld);
  assert_int_equal(fc_solve(&hu, &ld, 1, &st), FC_CONVERGED);
  assert_true(tension_of(&hu, &st, "L") < 1e-6);
  // a lumbrical pulling harder than FDP has no steady state: reported, never a false answer
  fc_load_init(&lf, &ld);
  set_inputs(&ld, "FDP=weight:2 LUM=weight:6");
  fc_load_prepare(&lf, &ld);
  assert_int_not_equal(fc_solve(&lf, &ld, 0, &st), FC_CONVERGED);
  // the ORL: extending the PIP tightens it, and it extends the DIP further than without it
  fc_state sh, so;
  const char *ext = "FDP=free FDS=free LUM=free DI=free PI=free ED=weight:20";
  fc_load_init(&hu, &ld);
  set_inputs(&ld, ext);
  fc_load_prepare(&hu, &ld);
  assert_int_equal(fc_solve(&hu, &ld, 0, &sh), FC_CONVERGED);
  fc_load_init(&orl, &ld);
  set_inputs(&ld, ext);
  fc_load_prepare(&orl, &ld);
  assert_int_equal(fc_solve(&orl, &ld, 0, &so), FC_CONVERGED);
  assert_true(so.v[FC_PIP] < 26 * DEG); /* the PIP extended from its rest */
  assert_true(tension_of(&orl, &so, "ORLu") > 0.05 && tension_of(&orl, &so, "ORLr") > 0.05);
  assert_true(so.v[FC_DIP] < sh.v[FC_DIP] - 0.2 * DEG);
  // flexing the PIP slackens it
  const char *flex = "FDS=weight:10";
  fc_load_init(&orl, &ld);
  set_inputs(&ld, flex);
  fc_load_prepare(&orl, &ld);
  assert_int_equal(fc_solve(&orl, &ld, 0, &so), FC_CONVERGED);
  assert_true(so.v[FC_PIP] > 30 * DEG);
  assert_true(so.net.delta[fc_element_index(&orl, "ORLu")] < 0);
  fc_model_free(&lf);
  fc_model_free(&orl);
  fc_model_free(&hu);
}

/* ---- the whole static set exact: every hull vertex is the network's own state, no facet has a
   support point beyond it, and network states sampled at random all lie inside it */
static void locked_torque(const fc_model *m, const double q[FC_NJ], const double t[FC_NT], double tau[FC_NJ]) {
  assert_int_equal(fc_forces_locked_torque(m, q, t, tau), 0);
}

static void test_static_exact_polytope(void **u) {
  (void)u;
  const char *sets[2] = {"human", "brook"};
  for (int si = 0; si < 2; si++) {
    fc_model m;
    load_builtin(&m, sets[si]);
    fc_forces_opts o;
    fc_forces_opts_default(&m, &o);
    double q[FC_NJ] = {0, 45 * DEG, 45 * DEG, 10 * DEG};
    memcpy(o.q, q, sizeof q);
    o.nsamples = 0;
    fc_forces r;
    char err[300];
    assert_int_equal(fc_forces_run(&m, &o, &r, err, sizeof err), 0);
    assert_true(r.have_exact_set);
    const fc_fset *es = &r.stat_exact;
    const fc_hull *h = &es->hull;
    assert_int_equal(h->dim, 3);
    /* every support point: the network solved with its tensions gives its force (1e-6 N) */
    assert_true(es->check_dev < 1e-6);
    /* every hull vertex is one of those points, with tensions inside the box */
    for (int i = 0; i < h->nv; i++) {
      int found = 0;
      for (int k = 0; k < es->nverts && !found; k++) {
        double d = 0;
        for (int c = 0; c < 3; c++) d += fabs(h->v[3 * i + c] - es->verts[3 * k + c]);
        if (d < 1e-9) {
          found = 1;
          for (int t = 0; t < FC_STD_NT; t++)
            assert_true(es->vtens[FC_NT * k + t] >= o.tlo[t] - 1e-9 && es->vtens[FC_NT * k + t] <= o.thi[t] + 1e-9);
        }
      }
      assert_true(found);
    }
    /* complete: along each facet's outward normal the exact maximum is the facet itself */
    double scale = 0;
    for (int i = 0; i < 3 * h->nv; i++) scale = fmax(scale, fabs(h->v[i]));
    for (int fi = 0; fi < h->nf; fi++) {
      const double *a = h->v + 3 * h->f[3 * fi], *b = h->v + 3 * h->f[3 * fi + 1], *c = h->v + 3 * h->f[3 * fi + 2];
      double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      double nn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
      double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
      if (!(len > 1e-9 * scale * scale)) continue; /* a sliver of a coplanar face: no normal of its own */
      for (int k = 0; k < 3; k++) nn[k] /= len;
      double v, t[FC_NT];
      long pat;
      assert_int_equal(fc_forces_static_support(&m, &r, nn, &v, t, &pat), 0);
      if (!(v <= nn[0] * a[0] + nn[1] * a[1] + nn[2] * a[2] + 1e-6 * scale))
        fail_msg("%s facet %d of %d: support %.9g beyond the facet %.9g (scale %g)", sets[si], fi, h->nf, v,
                 nn[0] * a[0] + nn[1] * a[1] + nn[2] * a[2], scale);
    }
    /* brute force: random tensions with one tendon's tension found by bisection so that the
       torque lies in the range of J^T (the static equality); each such network state's force
       lies inside the exact hull */
    fc_kin k;
    fc_kin_eval(&m, q, &k);
    double JJ[3][3], nvec[FC_NJ];
    (void)JJ;
    /* the null vector of J^T (J n = 0) by the cross products of J's rows in 4-D: least squares */
    {
      gsl_matrix *A = gsl_matrix_alloc(FC_NJ, FC_NJ), *V = gsl_matrix_alloc(FC_NJ, FC_NJ);
      gsl_vector *S = gsl_vector_alloc(FC_NJ), *w = gsl_vector_alloc(FC_NJ);
      gsl_matrix_set_zero(A);
      for (int a = 0; a < 3; a++)
        for (int j = 0; j < FC_NJ; j++) gsl_matrix_set(A, (size_t)a, (size_t)j, k.J[a][j]);
      gsl_linalg_SV_decomp(A, V, S, w);
      for (int j = 0; j < FC_NJ; j++) nvec[j] = gsl_matrix_get(V, (size_t)j, FC_NJ - 1);
      gsl_matrix_free(A);
      gsl_matrix_free(V);
      gsl_vector_free(S);
      gsl_vector_free(w);
    }
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 7);
    int inside = 0, tried = 0;
    double far_out = 0;
    for (int s = 0; s < 300; s++) {
      double t[FC_NT];
      /* box corners (the set's boundary comes from the box's edges), one tendon then moved */
      for (int i = 0; i < FC_STD_NT; i++) t[i] = gsl_rng_uniform(g) < 0.5 ? o.tlo[i] : o.thi[i];
      int adj = (int)gsl_rng_uniform_int(g, FC_NT);
      double lo = o.tlo[adj], hi = o.thi[adj], tau[FC_NJ], glo, ghi;
      t[adj] = lo;
      locked_torque(&m, q, t, tau);
      glo = 0;
      for (int j = 0; j < FC_NJ; j++) glo += nvec[j] * tau[j];
      t[adj] = hi;
      locked_torque(&m, q, t, tau);
      ghi = 0;
      for (int j = 0; j < FC_NJ; j++) ghi += nvec[j] * tau[j];
      if ((glo > 0) == (ghi > 0)) continue;
      for (int it = 0; it < 60; it++) {
        t[adj] = 0.5 * (lo + hi);
        locked_torque(&m, q, t, tau);
        double gm = 0;
        for (int j = 0; j < FC_NJ; j++) gm += nvec[j] * tau[j];
        if ((gm > 0) == (glo > 0)) lo = t[adj];
        else hi = t[adj];
      }
      double f[3];
      double res = force_of_torque(k.J, tau, f);
      assert_true(res < 1e-6 * (1 + fabs(tau[0]) + fabs(tau[1]) + fabs(tau[2]) + fabs(tau[3])));
      tried++;
      double worst = -1e300;
      for (int fi = 0; fi < h->nf; fi++) {
        const double *a = h->v + 3 * h->f[3 * fi], *b = h->v + 3 * h->f[3 * fi + 1], *c = h->v + 3 * h->f[3 * fi + 2];
        double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double nn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
        double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
        if (!(len > 1e-9 * scale * scale)) continue;
        double dd = (nn[0] * (f[0] - a[0]) + nn[1] * (f[1] - a[1]) + nn[2] * (f[2] - a[2])) / len;
        if (dd > worst) worst = dd;
      }
      if (worst <= 1e-6) inside++;
      far_out = fmax(far_out, worst);
    }
    gsl_rng_free(g);
    if (tried < 30 || inside != tried)
      fail_msg("%s: %d of %d sampled static states inside the exact hull (worst %.3g N outside)", sets[si], inside,
               tried, far_out);
    fc_forces_free(&r);
    fc_model_free(&m);
  }
}

/* ---- seven tendons (EDC and EIP apart): the tendon list is data, and the set runs through the
   commands; with EIP = 0.8625 EDC the two make exactly the lumped ED's torques */
static void test_seven_tendons(void **u) {
  (void)u;
  char err[600];
  fc_model s7, hu;
  assert_int_equal(fc_model_open(&s7, "edc_eip", err, sizeof err), 0);
  load_builtin(&hu, "human");
  assert_int_equal(s7.nt, 7);
  assert_int_equal(fc_tendon_index(&s7, "EIP"), 6);
  assert_int_equal(fc_tendon_index(&s7, "ED"), -1);
  /* the same steady state as the lumped ED, free and welded */
  for (int c = 0; c < 2; c++) {
    fc_load l7, lh;
    fc_state a, b;
    fc_load_init(&s7, &l7);
    fc_load_init(&hu, &lh);
    l7.in[fc_tendon_index(&s7, "EDC")] = (fc_input){FC_IN_WEIGHT, 10};
    l7.in[fc_tendon_index(&s7, "EIP")] = (fc_input){FC_IN_WEIGHT, 8.625};
    l7.in[FC_FDP] = lh.in[FC_FDP] = (fc_input){FC_IN_WEIGHT, 6};
    lh.in[FC_ED] = (fc_input){FC_IN_WEIGHT, 18.625};
    if (c) {
      double q[FC_NJ] = {0, 45 * DEG, 45 * DEG, 10 * DEG};
      memcpy(l7.q_ref, q, sizeof q);
      memcpy(l7.q_rest, q, sizeof q);
      l7.contact = FC_CONTACT_WELD;
      memcpy(lh.q_ref, q, sizeof q);
      memcpy(lh.q_rest, q, sizeof q);
      lh.contact = FC_CONTACT_WELD;
    }
    fc_load_prepare(&s7, &l7);
    fc_load_prepare(&hu, &lh);
    assert_int_equal(fc_solve(&s7, &l7, 0, &a), FC_CONVERGED);
    assert_int_equal(fc_solve(&hu, &lh, 0, &b), FC_CONVERGED);
    for (int j = 0; j < FC_NJ; j++) assert_float_equal(a.v[j], b.v[j], 1e-9);
    /* the measured force (the tare differs: seven 1 mN floors against six) */
    for (int k = 0; k < 3; k++) assert_float_equal(a.f_base[k], b.f_base[k], 1e-7);
  }
  /* the force sets: a box of seven tensions (2^7 corners), the static set exact */
  fc_forces_opts o;
  fc_forces_opts_default(&s7, &o);
  double q[FC_NJ] = {0, 45 * DEG, 45 * DEG, 10 * DEG};
  memcpy(o.q, q, sizeof q);
  o.nsamples = 0;
  fc_forces r;
  assert_int_equal(fc_forces_run(&s7, &o, &r, err, sizeof err), 0);
  assert_int_equal(r.compliant.nverts, 128);
  assert_true(r.have_exact_set && r.stat_exact.hull.dim == 3 && r.stat_exact.check_dev < 1e-6);
  /* EIP held at its floor: a smaller set, never a larger one */
  fc_forces r2;
  o.thi[6] = o.tlo[6] = s7.fmin;
  assert_int_equal(fc_forces_run(&s7, &o, &r2, err, sizeof err), 0);
  assert_true(r2.stat_exact.hull.volume < r.stat_exact.hull.volume);
  assert_true(r2.compliant.hull.volume < r.compliant.hull.volume);
  fc_forces_free(&r);
  fc_forces_free(&r2);
  fc_model_free(&s7);
  fc_model_free(&hu);
  /* the commands */
  char d[128], cmd[900], p[300];
  fc_tmpdir(d, sizeof d, "fit", "seven");
  assert_int_equal(run_cli("solve --model edc_eip EIP=weight:5 FDP=weight:3 --json"), 0);
  assert_true(fc_file_has(fc_tmp("fit_out.txt"), "\"EIP\": "));
  snprintf(cmd, sizeof cmd, "forces --model edc_eip --posture flexed --samples 20 --out %s/f", d);
  assert_int_equal(run_cli(cmd), 0);
  snprintf(p, sizeof p, "%s/f/static/directions.csv", d);
  assert_true(fc_file_has(p, "EDC_N,LUM_N,DI_N,PI_N,EIP_N"));
  snprintf(cmd, sizeof cmd, "reach --model edc_eip --samples 200 --without EIP --out %s/r", d);
  assert_int_equal(run_cli(cmd), 0);
  snprintf(cmd, sizeof cmd, "coupling --model edc_eip --fingers 3 --samples 100 --out %s/c", d);
  assert_int_equal(run_cli(cmd), 0);
  snprintf(cmd, sizeof cmd, "forces --posture flexed --without EIP --out %s/bad", d);
  assert_int_equal(run_cli(cmd), 2);
  assert_true(fc_file_has(ERRF, "EIP (in the bounds or without) is not a tendon of model human"));
  snprintf(p, sizeof p, "%s/bad", d);
  assert_false(fc_exists(p));
  /* the validation protocols are the six lumped tendons': refused, naming why */
  snprintf(p, sizeof p, "%s/v.ini", d);
  FILE *f = fopen(p, "w");
  fprintf(f, "[analysis]\ntype = experiment\nexperiment = extensor\nmodels = edc_eip\n");
  fclose(f);
  snprintf(cmd, sizeof cmd, "validate --quick --out %s/v %s", d, p);
  assert_int_equal(run_cli(cmd), 2);
  assert_true(fc_file_has(ERRF, "defined for the six tendons FDP FDS ED LUM DI PI"));
  /* a fit: the cadaver extension data load EDC and EIP apart, no alias needed */
  snprintf(p, sizeof p, "%s/fit.ini", d);
  fc_fitspec s;
  fc_model b;
  char cwd[512];
  assert_non_null(getcwd(cwd, sizeof cwd));
  f = fopen(p, "w");
  fprintf(f,
          "[fit]\nname = s7\nmodel = edc_eip\n[data ext]\nfile = "
          "%s/../analysis/calibration/data/nimbarte2008_extensor_loading.csv\n"
          "kind = angles\nalias = EDC:ED:48.7, EIP:ED:39.2\nsd = 3\n[free]\nE.mcp = -14..-3\nEI.mcp = "
          "-14..-3\njoint.mcp.K = 20..1500\n",
          cwd);
  fclose(f);
  assert_int_equal(fc_fit_load_all(p, NULL, &s, &b, err, sizeof err), 0);
  assert_int_equal(s.nrow, 2);
  assert_int_equal(s.row[0].in[fc_tendon_index(&b, "EDC")].kind, FC_IN_WEIGHT);
  assert_int_equal(s.row[1].in[fc_tendon_index(&b, "EIP")].kind, FC_IN_WEIGHT);
  assert_float_equal(s.row[1].in[fc_tendon_index(&b, "EIP")].value, 3.92, 1e-9); /* 10 % of the set's own 39.2 N */
  fc_fit_spec_free(&s);
  fc_model_free(&b);
  snprintf(cmd, sizeof cmd, "fit %s --quick --out %s/fit", p, d);
  assert_int_equal(run_cli(cmd), 0);
  /* the report names the folder the set is in (not the staging folder it was written in) */
  char rep[300], use[400];
  snprintf(rep, sizeof rep, "%s/fit/report.md", d);
  snprintf(use, sizeof use, "usable as `--model %s/fit/params.ini`", d);
  assert_true(fc_file_has(rep, use));
  fc_rmdir(d);
}

/* ---- topology selection: data from each of three networks rank their own first */
static void test_fit_topology_selection(void **u) {
  (void)u;
  const char *variants[3] = {"human", "vc1998", "interossei_bands"};
  char d[128], fit[300], err[1200];
  fc_tmpdir(d, sizeof d, "fit", "topo");
  for (int g = 0; g < 3; g++) {
    assert_int_equal(fc_mkdirs(d, err, sizeof err), 0);
    fc_model truth;
    assert_int_equal(fc_model_open(&truth, variants[g], err, sizeof err), 0);
    write_synthetic(d, "data", &truth, 0.2, 11 + g);
    fc_model_free(&truth);
    snprintf(fit, sizeof fit, "%s/topo.ini", d);
    FILE *f = fopen(fit, "w");
    fprintf(f, "[fit]\nname = topo\nseed = 2\ncv = folds:3\nglobal_evals = 40\nlocal_iters = 15\n"
               "[data d]\nfile = data.csv\nkind = tipforce\ncontact = weld\n[free]\nE.mcp = -12..-4\nP.mcp = 8..16\n");
    fclose(f);
    double cv[3];
    static fc_fit_topo topo[3];
    fc_fitspec s0;
    fc_model base0;
    for (int v = 0; v < 3; v++) {
      fc_fitspec s;
      fc_model base;
      assert_int_equal(fc_fit_load_all(fit, variants[v], &s, &base, err, sizeof err), 0);
      fc_fit_result r;
      assert_int_equal(fc_fit_run(&base, &s, &r, err, sizeof err), 0);
      cv[v] = r.cv_rms;
      memset(&topo[v], 0, sizeof topo[v]);
      snprintf(topo[v].model, sizeof topo[v].model, "%s", variants[v]);
      topo[v].checksum = base.checksum;
      topo[v].ok = 1;
      topo[v].r = r;
      if (v == 0) {
        s0 = s;
        base0 = base;
        continue;
      }
      fc_fit_spec_free(&s);
      fc_model_free(&base);
    }
    for (int v = 0; v < 3; v++)
      if (v != g && !(cv[g] < cv[v]))
        fail_msg("data from %s: CV %g, but %s has %g", variants[g], cv[g], variants[v], cv[v]);
    if (g == 2) {
      /* the report's ranking: beside each network but the best, its CV mean squared residual above
         the best's, which with every condition predicted is cv^2 - cv_best^2, and a paired SE */
      fc_prov tp = fc_test_prov("fit", &base0, s0.seed);
      assert_int_equal(fc_fit_write(&base0, &s0, &topo[0].r, topo, 3, &tp, NULL, d, err, sizeof err), 0);
      char rp[300], want[200];
      snprintf(rp, sizeof rp, "%s/report.md", d);
      for (int v = 0; v < 2; v++) {
        snprintf(want, sizeof want, "| `%s` | %016llx | %.3f | %.3g +- ", variants[v],
                 (unsigned long long)topo[v].checksum, cv[v], cv[v] * cv[v] - cv[2] * cv[2]);
        if (!fc_file_has(rp, want)) fail_msg("no ranking row '%s' in %s", want, rp);
      }
      snprintf(want, sizeof want, "| 1 | `%s` | %016llx | %.3f |  |", variants[2], (unsigned long long)topo[2].checksum,
               cv[2]);
      if (!fc_file_has(rp, want)) fail_msg("no best row '%s' in %s", want, rp);
    }
    for (int v = 0; v < 3; v++) fc_fit_result_free(&topo[v].r);
    fc_fit_spec_free(&s0);
    fc_model_free(&base0);
  }
  fc_rmdir(d);
}

/* ---- bad fit files: exit 2, file:line, nothing written */
static void test_fit_bad_files(void **u) {
  (void)u;
  char d[128], out[200], fit[300], cmd[800];
  fc_tmpdir(d, sizeof d, "fit", "bad");
  char err[300];
  assert_int_equal(fc_mkdirs(d, err, sizeof err), 0);
  snprintf(out, sizeof out, "%s/out", d);
  FILE *f;
  char csv[300];
  snprintf(csv, sizeof csv, "%s/d.csv", d);
  f = fopen(csv, "w");
  fprintf(f, "# x\ntendon,load_kg,X_N,Y_N,Z_N\nFDP,3,1,2,3\n");
  fclose(f);
  snprintf(csv, sizeof csv, "%s/nox.csv", d);
  f = fopen(csv, "w");
  fprintf(f, "tendon,load_kg,Y_N,Z_N\nFDP,3,2,3\n");
  fclose(f);
  snprintf(csv, sizeof csv, "%s/badpost.csv", d);
  f = fopen(csv, "w");
  fprintf(f, "tendon,load_kg,ab_deg,mcp_deg,pip_deg,dip_deg,X_N,Y_N,Z_N\nFDP,3,0,45,130,10,1,2,3\n");
  fclose(f);
  /* a spreadsheet's CSV (a UTF-8 byte order mark, CRLF line ends): read as the plain file is, so
     its first error is the plain file's, on the data row */
  snprintf(csv, sizeof csv, "%s/bom.csv", d);
  f = fopen(csv, "w");
  fprintf(f, "\xef\xbb\xbftendon,load_kg,X_N,Y_N,Z_N\r\nFDP,3,1,2,3\r\n");
  fclose(f);
  struct {
    const char *body;
    const char *expect;
  } cases[] = {
      {"[fit]\nname = b\n[data a]\nfile = bom.csv\nkind = tipforce\nposture = flexed\n[free]\nP.mcp = 5..20\n",
       "bom.csv:2: no uncertainty for X_N"},
      {"[fit]\nname = b\n[data a]\nfile = d.csv\nkind = tipforce\nposture = flexed\nsd = 1\n[free]\nNOPE.mcp = 1..2\n",
       "bad.ini:9: [free] NOPE.mcp"},
      {"[fit]\nname = b\n[data a]\nfile = d.csv\nkind = tipforce\nposture = flexed\nsd = 1\n[free]\nP.mcp = 20..5\n",
       "bad.ini:9: [free] P.mcp = 20..5"},
      {"[fit]\nname = b\n[data a]\nfile = nox.csv\nkind = tipforce\nposture = flexed\nsd = 1\n[free]\nP.mcp = 5..20\n",
       "nox.csv:1: missing column X_N"},
      {"[fit]\nname = b\n[data a]\nfile = d.csv\nkind = tipforce\nposture = flexed\nframe = 1 0 0 0 2 0 0 0 1\nsd = "
       "1\n[free]\nP.mcp = 5..20\n",
       "bad.ini:7: [data a] frame"},
      {"[fit]\nname = b\n[data a]\nfile = badpost.csv\nkind = tipforce\nsd = 1\n[free]\nP.mcp = 5..20\n",
       "badpost.csv:2: posture"},
      {"[fit]\nname = b\n[data a]\nfile = d.csv\nkind = tipforce\nposture = flexed\n[free]\nP.mcp = 5..20\n",
       "d.csv:3: no uncertainty for X_N"},
      {"[fit]\nname = b\nname = c\n",
       "bad.ini:3: [fit] name = c: name is given a second time in [fit] (first at line 2)"},
  };
  for (int i = 0; i < FC_N(cases); i++) {
    snprintf(fit, sizeof fit, "%s/bad.ini", d);
    f = fopen(fit, "w");
    fputs(cases[i].body, f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "fit %s --out %s", fit, out);
    int rc = run_cli(cmd);
    if (rc != 2 || !fc_file_has(ERRF, cases[i].expect)) {
      char buf[600] = "";
      FILE *e = fopen(ERRF, "r");
      if (e) {
        size_t k = fread(buf, 1, sizeof buf - 1, e);
        buf[k] = 0;
        fclose(e);
      }
      fail_msg("case %d: exit %d, expected 2 and '%s', got: %s", i, rc, cases[i].expect, buf);
    }
    assert_false(fc_exists(out));
  }
  fc_rmdir(d);
}

/* ---- the next experiment: two models that differ only in DI's MCP moment arm disagree only
   where DI pulls, so the single-tendon loading proposed first is DI's, and no other alone */
static void test_fit_propose(void **u) {
  (void)u;
  char d[128], err[600], fit[300];
  fc_tmpdir(d, sizeof d, "fit", "prop");
  assert_int_equal(fc_mkdirs(d, err, sizeof err), 0);
  fc_model truth;
  load_builtin(&truth, "human");
  write_synthetic(d, "data", &truth, 0.2, 5);
  fc_model_free(&truth);
  snprintf(fit, sizeof fit, "%s/p.ini", d);
  FILE *f = fopen(fit, "w");
  fprintf(f, "[fit]\nname = p\n[data d]\nfile = data.csv\nkind = tipforce\ncontact = weld\n[free]\nID.mcp = 1..4\n"
             "[propose]\npostures = flexed 0,30,60,20\nsamples = 0\nmax_N = 20\n");
  fclose(f);
  fc_fitspec s;
  fc_model base;
  assert_int_equal(fc_fit_load_all(fit, NULL, &s, &base, err, sizeof err), 0);
  assert_int_equal(s.nprop_post, 2);
  double p1 = 3.0;
  fc_model other;
  assert_int_equal(fc_fit_par_apply(&base, s.par, 1, &p1, &other, err, sizeof err), 0);
  const fc_model *cand[2] = {&base, &other};
  static fc_proposals pr;
  assert_int_equal(fc_fit_propose(cand, 2, &s, 12, &pr, err, sizeof err), 0);
  assert_int_equal(pr.ncand, 12); /* six single tendons at two postures */
  assert_true(pr.n >= 1);
  assert_true(pr.p[0].t[FC_DI] == 20);
  for (int t = 0; t < FC_STD_NT; t++)
    if (t != FC_DI) assert_true(pr.p[0].t[t] == 0);
  assert_true(pr.p[0].spread > 0.05);
  /* every other single-tendon loading predicts the same force in both models */
  for (int i = 0; i < pr.n; i++)
    if (pr.p[i].t[FC_DI] == 0) assert_true(pr.p[i].spread < 1e-6);
  /* single: single-tendon loads at round weights only (1, 2, 5, 10, 20 N under max_N = 20); DI's still first */
  s.prop_single = 1;
  assert_int_equal(fc_fit_propose(cand, 2, &s, 12, &pr, err, sizeof err), 0);
  assert_int_equal(pr.ncand, 2 * (5 * 5 + 4)); /* LUM's maximal force, 12.6 N, leaves out its 20 N */
  assert_true(pr.n >= 1 && pr.p[0].t[FC_DI] > 0);
  for (int i = 0; i < pr.n; i++) {
    int loaded = 0;
    for (int t = 0; t < FC_STD_NT; t++) {
      const double w = pr.p[i].t[t];
      if (w == 0) continue;
      loaded++;
      assert_true(w == 1 || w == 2 || w == 5 || w == 10 || w == 20);
    }
    assert_int_equal(loaded, 1);
  }
  /* mixtures: every weight a multiple of 0.5 N */
  s.prop_single = 0;
  s.prop_samples = 16;
  assert_int_equal(fc_fit_propose(cand, 2, &s, 12, &pr, err, sizeof err), 0);
  for (int i = 0; i < pr.n; i++)
    for (int t = 0; t < FC_STD_NT; t++) assert_float_equal(2 * pr.p[i].t[t], round(2 * pr.p[i].t[t]), 1e-12);
  fc_model_free(&other);
  fc_model_free(&base);
  fc_fit_spec_free(&s);
  /* a bad [propose] key names its line */
  f = fopen(fit, "w");
  fprintf(f, "[fit]\nname = p\n[data d]\nfile = data.csv\nkind = tipforce\ncontact = weld\n[free]\nID.mcp = "
             "1..4\n[propose]\npostures = flexed 0,30,160,20\n");
  fclose(f);
  assert_int_equal(fc_fit_load_all(fit, NULL, &s, &base, err, sizeof err), -1);
  assert_non_null(strstr(err, "p.ini:10: [propose] postures = 0,30,160,20"));
  fc_rmdir(d);
}

/* ---- a fit that ends at a non-finite S, or worse than the base model it started from, failed: exit 3, nothing
   written (a prior mean of 1e308 made S infinite, and the fit wrote its folder with inf and nan cells) */
static void test_fit_nonfinite_refused(void **u) {
  (void)u;
  char d[128], cmd[1600], cwd[600];
  fc_tmpdir(d, sizeof d, "fit", "inf");
  char err[300];
  assert_int_equal(fc_mkdirs(d, err, sizeof err), 0);
  assert_non_null(getcwd(cwd, sizeof cwd));
  snprintf(cmd, sizeof cmd,
           "sed -e 's|^file = data/|file = %s/../analysis/calibration/data/|' -e 's/^P.mcp = .*/P.mcp = 4..20 | prior "
           "1e308 +- 1/' ../analysis/calibration/act-fit.ini > %s/f.ini",
           cwd, d);
  assert_int_equal(system(cmd), 0);
  snprintf(cmd, sizeof cmd, "fit %s/f.ini --quick --out %s/out", d, d);
  assert_int_equal(run_cli(cmd), 3);
  assert_true(fc_file_has(ERRF, "not a finite number"));
  char p[300];
  snprintf(p, sizeof p, "%s/out", d);
  assert_false(fc_exists(p));
  fc_rmdir(d);
}

/* ---- the shipped ACT fit runs from the command line (reduced) and its set is usable */
static void test_fit_cli_act(void **u) {
  (void)u;
  char d[128], cmd[600], p[300];
  fc_tmpdir(d, sizeof d, "fit", "cli");
  snprintf(cmd, sizeof cmd, "fit ../analysis/calibration/act-fit.ini --quick --threads 2 --propose 3 --out %s", d);
  assert_int_equal(run_cli(cmd), 0);
  snprintf(p, sizeof p, "%s/proposals.csv", d);
  assert_true(fc_file_has(p, "rank,posture,ab_deg"));
  assert_true(fc_file_has(p, "\n3,"));
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "## Next experiment"));
  assert_true(fc_file_has(p, "drawn from the fit's Gauss-Newton covariance"));
  snprintf(p, sizeof p, "%s/forces.png", d);
  assert_true(fc_file_has(p, "act-fit.ini --quick"));
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(
      fc_file_has(p, "| base `human` | 17.8 | 19.3 | 24.9 |")); /* the literature set's errors on the ACT data */
  snprintf(cmd, sizeof cmd, "solve --model %s/params.ini --from flexed --contact weld FDP=weight:29.43 --json", d);
  assert_int_equal(run_cli(cmd), 0);
  /* the posterior's draws: complete sets that differ from the fitted one, and a design over them
     reports the spread of its answer (each draw's value, and p05, p50, p95) */
  snprintf(p, sizeof p, "%s/posterior/draw_01.ini", d);
  fc_model d1, fm;
  char e2[600];
  assert_int_equal(fc_model_load(&d1, p, e2, sizeof e2), 0);
  snprintf(p, sizeof p, "%s/params.ini", d);
  assert_int_equal(fc_model_load(&fm, p, e2, sizeof e2), 0);
  assert_true(d1.checksum != fm.checksum);
  fc_model_free(&d1);
  fc_model_free(&fm);
  char dd[200];
  snprintf(dd, sizeof dd, "%s_design", d);
  snprintf(cmd, sizeof cmd, "design ../analysis/design_key_pinch.ini --compare none --posterior %s --out %s", d, dd);
  assert_int_equal(run_cli(cmd), 0);
  snprintf(p, sizeof p, "%s/uncertainty.csv", dd);
  assert_true(fc_file_has(p, "peak_assist_pip_Nmm,p05,"));
  assert_true(fc_file_has(p, "peak_assist_pip_Nmm,p95,"));
  assert_true(fc_file_has(p, "peak_assist_pip_Nmm,act-fit-d01,"));
  snprintf(p, sizeof p, "%s/report.md", dd);
  assert_true(fc_file_has(p, "over the 20 draws of the posterior of"));
  fc_rmdir(dd);
  snprintf(cmd, sizeof cmd, "design ../analysis/design_key_pinch.ini --posterior %s/nothing --out %s", d, dd);
  assert_int_equal(run_cli(cmd), 2);
  assert_false(fc_exists(dd));
  /* a second run without --force is refused */
  snprintf(cmd, sizeof cmd, "fit ../analysis/calibration/act-fit.ini --quick --out %s", d);
  assert_int_equal(run_cli(cmd), 2);
  /* the same fit as an analysis file (type = fit) gives the same fitted set */
  char a[300], d2[200];
  snprintf(d2, sizeof d2, "%s_run", d);
  snprintf(a, sizeof a, "%s/fit.ini", d);
  FILE *f = fopen(a, "w");
  /* a relative fit file is beside the analysis file: this one is elsewhere, so named whole */
  char actfit[PATH_MAX];
  assert_non_null(realpath("../analysis/calibration/act-fit.ini", actfit));
  fprintf(f, "[analysis]\ntype = fit\nfit = %s\nquick = on\nthreads = 2\nout = %s\n", actfit, d2);
  fclose(f);
  snprintf(cmd, sizeof cmd, "run %s", a);
  assert_int_equal(run_cli(cmd), 0);
  snprintf(cmd, sizeof cmd, "cmp -s <(grep -v '^#' %s/params.ini) <(grep -v '^#' %s/params.ini)", d, d2);
  char sh[900];
  snprintf(sh, sizeof sh, "bash -c \"%s\"", cmd);
  assert_int_equal(system(sh), 0);
  /* type = fit without its fit file is refused, naming the file */
  f = fopen(a, "w");
  fprintf(f, "[analysis]\ntype = fit\n");
  fclose(f);
  snprintf(cmd, sizeof cmd, "run %s", a);
  assert_int_equal(run_cli(cmd), 2);
  assert_true(fc_file_has(ERRF, "type = fit needs fit = FIT.ini"));
  fc_rmdir(d);
  fc_rmdir(d2);
}

/* a maximal force the model cannot exert at all (no force strictly in that direction): its
   prediction is 0 N, a value with a residual that says how far the measurement is from it, not a
   failed row. The flexed posture without ED has no strict palmar force in either definition, and
   keeps its distal one (the forces analysis's own figures) */
static void test_fit_no_force_prediction(void **u) {
  (void)u;
  char d[128], fit[300], err[1200];
  scratch_with_csv(d, sizeof d, "noforce", "f.csv", "direction,max_force_N,sd_N\npalmar,10,2\ndistal,20,5\n");
  snprintf(fit, sizeof fit, "%s/nf.ini", d);
  fc_write_file(fit, "[fit]\nname = nf\nmodel = human\n"
                     "[data s]\nfile = f.csv\nkind = maxforce\nposture = flexed\nwithout = ED\ndefinition = static\n"
                     "[data c]\nfile = f.csv\nkind = maxforce\nposture = flexed\nwithout = ED\ndefinition = "
                     "compliant\n[free]\nP.mcp = 4..20\n");
  fc_fitspec s;
  fc_model base;
  assert_int_equal(fc_fit_load_all(fit, NULL, &s, &base, err, sizeof err), 0);
  assert_int_equal(s.nrow, 4);
  double pred[4];
  int ok[4];
  assert_int_equal(fc_fit_predict(&base, &s, pred, ok), 0); /* no row fails */
  for (int r = 0; r < 4; r++) {
    const int stat = s.set[s.row[r].set].static_def;
    fc_forces_opts fo;
    fc_forces_opts_default(&base, &fo);
    memcpy(fo.q, s.row[r].q, sizeof fo.q);
    fo.thi[2] = fo.tlo[2]; /* ED at its floor: removed */
    fo.contact = s.set[s.row[r].set].contact;
    fo.nsamples = 0;
    fo.threads = 1;
    fo.linear_only = 1;
    fo.compliant_only = !stat;
    fc_forces fr;
    assert_int_equal(fc_forces_run(&base, &fo, &fr, err, sizeof err), 0);
    const int dir = s.row[r].dir, have = stat ? fr.exact_ok[dir] : fr.compliant.sum.strict_ok[dir];
    const double v = stat ? fr.exact[dir] : fr.compliant.sum.strict[dir];
    fc_forces_free(&fr);
    assert_true(ok[r]);
    if (dir == 0) {
      assert_false(have);
      assert_true(pred[r] == 0);
    } /* palmar: none, 0 N */
    else {
      assert_true(have && v > 20);
      assert_float_equal(pred[r], v, 1e-9 * v);
    }
  }
  fc_fit_spec_free(&s);
  fc_model_free(&base);
  fc_rmdir(d);
}

int test_fit_group(int *ntests) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_static_exact_vertices),
      cmocka_unit_test(test_static_search_finds_every_pattern),
      cmocka_unit_test(test_static_best_is_the_search_maximum),
      cmocka_unit_test(test_static_max_dirs_is_one_at_a_time),
      cmocka_unit_test(test_static_prepare_strict_is_the_solve),
      cmocka_unit_test(test_kept_lp_equals_fresh),
      cmocka_unit_test(test_fit_synthetic_recovery),
      cmocka_unit_test(test_fit_shared_load),
      cmocka_unit_test(test_fit_arm_ratio),
      cmocka_unit_test(test_fit_par_file_spelling),
      cmocka_unit_test(test_fit_nonfinite_refused),
      cmocka_unit_test(test_fit_cv_sets),
      cmocka_unit_test(test_fit_on_a_kink),
      cmocka_unit_test(test_fit_test_set),
      cmocka_unit_test(test_fit_no_force_prediction),
      cmocka_unit_test(test_static_exact_polytope),
      cmocka_unit_test(test_topology_variants),
      cmocka_unit_test(test_seven_tendons),
      cmocka_unit_test(test_fit_topology_selection),
      cmocka_unit_test(test_fit_bad_files),
      cmocka_unit_test(test_fit_propose),
      cmocka_unit_test(test_fit_cli_act),
  };
  *ntests = FC_N(tests);
  return cmocka_run_group_tests_name("fit", tests, NULL, NULL);
}
