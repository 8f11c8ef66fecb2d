/* test_forces.c: the force sets at a posture (src/analysis/forces, static). Every LP optimum equals
 * the hull's support value; static vertices satisfy the equality; the linear map matches the full
 * model on a small box; a known linear map of a box gives the known volume and flat sets their
 * dimension; removing a tendon never grows a set; infeasible strict directions and targets are
 * reported as such; the ab-ad balance and the other parameter sets' spread. */
#include "fc_test.h"

#include "fc_hull.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fc_forces.h"
#include "fc_coupling.h"
#include "fc_reach.h"

#include <gsl/gsl_rng.h>

static fc_model M;
static fc_forces R;

static int setup(void **st) {
  (void)st;
  if (fc_model_builtin(&M, "human")) return -1;
  fc_forces_opts o;
  fc_forces_opts_default(&M, &o);
  o.nsamples = 50;
  char err[256];
  return fc_forces_run(&M, &o, &R, err, sizeof err) ? -1 : 0;
}
static int teardown(void **st) {
  (void)st;
  fc_forces_free(&R);
  fc_model_free(&M);
  return 0;
}

static void test_lp_equals_hull_support(void **unused) {
  (void)unused;
  static double d[226][3];
  int nd = fc_forces_directions(d, 200);
  assert_int_equal(nd, 226);
  for (int mode = 0; mode < 2; mode++) {
    const fc_fset *s = mode ? &R.stat : &R.compliant;
    assert_int_equal(s->hull.dim, 3);
    double scale = 0;
    for (int i = 0; i < s->hull.nv; i++)
      for (int c = 0; c < 3; c++) scale = fmax(scale, fabs(s->hull.v[3 * i + c]));
    for (int k = 0; k < nd; k++) {
      double v, t[FC_NT];
      assert_int_equal(fc_forces_fmap_support(&s->map, d[k], &v, t), 0);
      double h = fc_hull_support(&s->hull, d[k]);
      if (fabs(v - h) > 1e-6 * scale) fail_msg("mode %d direction %d: LP %.12g, hull %.12g", mode, k, v, h);
      /* the optimal tensions lie in the box */
      for (int i = 0; i < FC_STD_NT; i++) assert_true(t[i] >= s->map.tlo[i] - 1e-9 && t[i] <= s->map.thi[i] + 1e-9);
    }
  }
}

static void test_static_vertices_satisfy_the_equality(void **unused) {
  (void)unused;
  const fc_fset *s = &R.stat;
  assert_true(s->nverts >= 4);
  double En = 0;
  for (int i = 0; i < FC_STD_NT; i++) En += fabs(s->map.E[i]) * s->map.thi[i];
  for (int v = 0; v < s->nverts; v++) {
    const double *t = s->vtens + FC_NT * v;
    double r = -s->map.e;
    for (int i = 0; i < FC_STD_NT; i++) {
      r += s->map.E[i] * t[i];
      assert_true(t[i] >= s->map.tlo[i] - 1e-9 && t[i] <= s->map.thi[i] + 1e-9);
    }
    assert_true(fabs(r) < 1e-9 * (1 + En));
    /* and J^T f equals the torque: f is a force the posture can hold exactly */
    double tau[FC_NJ] = {0}, jf[FC_NJ] = {0};
    for (int j = 0; j < FC_NJ; j++)
      for (int i = 0; i < FC_STD_NT; i++) tau[j] += R.M[j][i] * t[i];
    for (int j = 0; j < FC_NJ; j++)
      for (int c = 0; c < 3; c++) jf[j] += R.J[c][j] * s->verts[3 * v + c];
    for (int j = 0; j < FC_NJ; j++) assert_true(fabs(jf[j] - tau[j]) < 1e-6 * (1 + fabs(tau[j])));
  }
}

static void test_small_box_linear_matches_full_model(void **unused) {
  (void)unused;
  fc_forces_opts o;
  fc_forces_opts_default(&M, &o);
  for (int t = 0; t < FC_STD_NT; t++) {
    o.tlo[t] = 9.5;
    o.thi[t] = 10.5;
  }
  o.nsamples = 0;
  fc_forces r;
  char err[256];
  assert_int_equal(fc_forces_run(&M, &o, &r, err, sizeof err), 0);
  double fmag = 0;
  for (int v = 0; v < r.compliant.nverts; v++)
    fmag = fmax(fmag, sqrt(pow(r.compliant.verts[3 * v], 2) + pow(r.compliant.verts[3 * v + 1], 2) +
                           pow(r.compliant.verts[3 * v + 2], 2)));
  assert_true(fmag > 1);
  if (!(r.compliant.check_dev < 0.01 * fmag))
    fail_msg("largest corner deviation %g N of forces up to %g N", r.compliant.check_dev, fmag);
  fc_forces_free(&r);
}

static void test_known_map_volume_and_flat_sets(void **unused) {
  (void)unused;
  fc_fmap fm;
  memset(&fm, 0, sizeof fm);
  fm.nt = FC_STD_NT;
  for (int i = 0; i < FC_STD_NT; i++) {
    fm.tlo[i] = 0;
    fm.thi[i] = 0;
  }
  fm.F[0][0] = 1;
  fm.F[1][1] = 1;
  fm.F[2][2] = 1;
  fm.thi[0] = 2;
  fm.thi[1] = 3;
  fm.thi[2] = 4;
  double *fv, *tv;
  int n = fc_forces_fmap_vertices(&fm, &fv, &tv);
  fc_hull h;
  char err[128];
  assert_int_equal(fc_hull3(fv, n, &h, err, sizeof err), 0);
  assert_int_equal(h.dim, 3);
  assert_float_equal(h.volume, 24, 1e-9);
  assert_float_equal(h.area, 2 * (6 + 8 + 12), 1e-9);
  fc_hull_free(&h);
  free(fv);
  free(tv);
  /* a fourth generator along (1,1,1) on [0,1]: the zonotope grows by the box's projected area */
  fm.F[0][3] = fm.F[1][3] = fm.F[2][3] = 1;
  fm.thi[3] = 1;
  n = fc_forces_fmap_vertices(&fm, &fv, &tv);
  assert_int_equal(fc_hull3(fv, n, &h, err, sizeof err), 0);
  assert_float_equal(h.volume, 24 + (3 * 4 + 2 * 4 + 2 * 3), 1e-9); /* |det| of each generator triple */
  fc_hull_free(&h);
  free(fv);
  free(tv);
  /* two generators only: a flat set, its dimension and area, not a crash */
  fm.thi[2] = 0;
  fm.thi[3] = 0;
  n = fc_forces_fmap_vertices(&fm, &fv, &tv);
  assert_int_equal(fc_hull3(fv, n, &h, err, sizeof err), 0);
  assert_int_equal(h.dim, 2);
  assert_float_equal(h.area, 6, 1e-9);
  assert_float_equal(h.volume, 0, 0);
  fc_hull_free(&h);
  free(fv);
  free(tv);
  fm.thi[1] = 0;
  n = fc_forces_fmap_vertices(&fm, &fv, &tv);
  assert_int_equal(fc_hull3(fv, n, &h, err, sizeof err), 0);
  assert_int_equal(h.dim, 1);
  assert_float_equal(h.length, 2, 1e-12);
  fc_hull_free(&h);
  free(fv);
  free(tv);
  /* LPs on the known map: a strict direction the set cannot reach, and least-effort tensions */
  fm.thi[0] = 2;
  fm.thi[1] = 3;
  fm.thi[2] = 4;
  fm.thi[3] = 0;
  double v, t[FC_NT], fmax[FC_NT] = {2, 3, 4, 1, 1, 1};
  double neg[3] = {-1, 0, 0}, pos[3] = {1, 0, 0};
  assert_int_equal(fc_forces_fmap_strict(&fm, neg, &v, t), 1);
  assert_int_equal(fc_forces_fmap_strict(&fm, pos, &v, t), 0);
  assert_float_equal(v, 2, 1e-9);
  double target[3] = {1, 1.5, 2};
  assert_int_equal(fc_forces_fmap_min_effort(&fm, target, fmax, 0, &v, t), 0);
  assert_float_equal(v, 1.5, 1e-9);
  assert_int_equal(fc_forces_fmap_min_effort(&fm, target, fmax, 1, &v, t), 0);
  assert_float_equal(v, 0.5, 1e-9);
  double far[3] = {5, 0, 0};
  assert_int_equal(fc_forces_fmap_min_effort(&fm, far, fmax, 0, &v, t), 1);
  /* a min-max optimum that is not unique: t2 = 0.8 sets the largest ratio, and t1 + t4 = 0.6 may
     be shared any way below it; of those, the least sum t/Fmax puts it all on t4 (Fmax 2) */
  fc_fmap g;
  memset(&g, 0, sizeof g);
  g.nt = 4;
  g.F[0][0] = g.F[1][1] = g.F[2][2] = g.F[0][3] = 1;
  for (int i = 0; i < 4; i++) {
    g.tlo[i] = 0;
    g.thi[i] = 1;
  }
  double fmax2[FC_NT] = {1, 1, 1, 2, 1, 1}, tg[3] = {0.6, 0.8, 0};
  assert_int_equal(fc_forces_fmap_min_effort(&g, tg, fmax2, 1, &v, t), 0);
  assert_float_equal(v, 0.8, 1e-9);
  assert_float_equal(t[1], 0.8, 1e-9);
  assert_float_equal(t[0], 0, 1e-9);
  assert_float_equal(t[3], 0.6, 1e-9);
  /* and the other way round: with t1 the cheaper, all of it on t1 */
  fmax2[0] = 4;
  assert_int_equal(fc_forces_fmap_min_effort(&g, tg, fmax2, 1, &v, t), 0);
  assert_float_equal(t[0], 0.6, 1e-9);
  assert_float_equal(t[3], 0, 1e-9);
}

/* least-effort tensions on the human set's maps at the default posture, compliant and static (exact
   over the slack patterns): the min-max tensions' largest ratio is the minimum reported, their sum
   t/Fmax is never below the min-sum optimum, and where that optimum's own largest ratio is the
   minimum (so it is one of the min-max optima), it is the one given */
static void test_min_max_tensions_least_sum(void **unused) {
  (void)unused;
  const double targets[6][3] = {{0, 2, 0}, {1, 2, 0}, {-1, 1, 1}, {0, -3, 0}, {0, 1, 0.5}, {-2, 1, 0}};
  int equal_cases = 0, solved = 0;
  for (int k = 0; k < 6; k++)
    for (int mode = 0; mode < 2; mode++) {
      double vs, vm, ts[FC_NT], tm[FC_NT];
      int a = mode ? fc_forces_static_min_effort(&M, &R, targets[k], 0, &vs, ts)
                   : fc_forces_fmap_min_effort(&R.compliant.map, targets[k], M.fmax, 0, &vs, ts);
      int b = mode ? fc_forces_static_min_effort(&M, &R, targets[k], 1, &vm, tm)
                   : fc_forces_fmap_min_effort(&R.compliant.map, targets[k], M.fmax, 1, &vm, tm);
      assert_int_equal(a, b);
      if (a) continue;
      solved++;
      double smax = 0, ssum = 0, mmax = 0, msum = 0;
      for (int t = 0; t < M.nt; t++) {
        smax = fmax(smax, ts[t] / M.fmax[t]);
        ssum += ts[t] / M.fmax[t];
        mmax = fmax(mmax, tm[t] / M.fmax[t]);
        msum += tm[t] / M.fmax[t];
      }
      assert_float_equal(ssum, vs, 1e-9 * (1 + vs));
      assert_float_equal(mmax, vm, 1e-7 * (1 + vm));
      assert_true(msum >= vs - 1e-9 * (1 + vs));
      if (smax <= vm * (1 + 1e-7)) {
        equal_cases++;
        assert_float_equal(msum, vs, 1e-6 * (1 + vs));
      }
    }
  assert_true(solved >= 10);
  assert_true(equal_cases >= 2);
}

static void test_removing_a_tendon_never_grows(void **unused) {
  (void)unused;
  const int drop[3] = {FC_LUM, FC_DI, FC_ED};
  for (int k = 0; k < 3; k++) {
    fc_forces_opts o;
    fc_forces_opts_default(&M, &o);
    o.nsamples = 0;
    o.tlo[drop[k]] = o.thi[drop[k]] = M.fmin;
    fc_forces r;
    char err[256];
    assert_int_equal(fc_forces_run(&M, &o, &r, err, sizeof err), 0);
    if (!(r.compliant.hull.volume <= R.compliant.hull.volume * (1 + 1e-9)))
      fail_msg("without %s compliant %g > %g", fc_std_tendon[drop[k]], r.compliant.hull.volume,
               R.compliant.hull.volume);
    double sv = r.stat.hull.dim == 3 ? r.stat.hull.volume : 0;
    if (!(sv <= R.stat.hull.volume * (1 + 1e-9)))
      fail_msg("without %s static %g > %g", fc_std_tendon[drop[k]], sv, R.stat.hull.volume);
    /* and every support value shrinks or stays */
    static double d[226][3];
    int nd = fc_forces_directions(d, 200);
    for (int i = 0; i < nd; i++) {
      double a, b, t[FC_NT];
      assert_int_equal(fc_forces_fmap_support(&r.compliant.map, d[i], &a, t), 0);
      assert_int_equal(fc_forces_fmap_support(&R.compliant.map, d[i], &b, t), 0);
      assert_true(a <= b + 1e-9);
    }
    fc_forces_free(&r);
  }
}

#define ERRF fc_tmp("analysis_err.txt")
static int run_cli(const char *args) { return fc_run_cli(args, "/dev/null", ERRF); }

/* the intrinsic-minus finger (LUM, DI, PI paralysed) at 0,30,60,20: with the ab-ad joint free the
   static set has no strictly palmar force, and the report and JSON say why (nothing balances the
   extrinsic flexors' MCP adduction moment) and how to ask the answerable question; with the ab-ad
   joint held by a brace the palmar maximum exists, and loosening the hold (an ab-ad tolerance of
   2 deg against the joint spring) shrinks it */
static void test_forces_ab_held_and_why(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  fc_forces_opts o;
  fc_forces_opts_default(&m, &o);
  const double q[4] = {0, 30 * M_PI / 180, 60 * M_PI / 180, 20 * M_PI / 180};
  memcpy(o.q, q, sizeof q);
  const int without[3] = {FC_LUM, FC_DI, FC_PI};
  for (int i = 0; i < 3; i++) o.thi[without[i]] = o.tlo[without[i]];
  o.linear_only = 1;
  o.nsamples = 0;
  double palmar[3];
  char why[400] = "", err[400];
  for (int mode = 0; mode < 3; mode++) {
    o.ab_mode = mode == 0 ? 0 : mode == 1 ? 1 : 2;
    o.ab_deg = 2;
    fc_forces r;
    assert_int_equal(fc_forces_run(&m, &o, &r, err, sizeof err), 0);
    palmar[mode] = r.exact_ok[0] ? r.exact[0] : 0;
    if (mode == 0) snprintf(why, sizeof why, "%s", r.exact_why[0]);
    /* held: a radial force loads the ab-ad joint alone, which the brace holds: no finger maximum */
    if (mode == 1) {
      assert_false(r.exact_ok[2]);
      assert_non_null(strstr(r.exact_why[2], "unbounded"));
    }
    fc_forces_free(&r);
  }
  assert_true(palmar[0] == 0);
  assert_non_null(strstr(why, "MCP ab-ad balance fails"));
  assert_non_null(strstr(why, "adduction"));
  assert_non_null(strstr(why, "--ab held"));
  assert_true(palmar[1] > 1);
  assert_true(palmar[2] > 0 && palmar[2] < palmar[1]);
  /* the held answer is quoted in the free answer's reason */
  char want[64];
  snprintf(want, sizeof want, "pushes %.4g N this way", palmar[1]);
  assert_non_null(strstr(why, want));
  fc_model_free(&m);
  /* from the command line: the reason in the report and the JSON, the maximum with --ab held */
  char dir[128], args[400], p[300];
  snprintf(dir, sizeof dir, "/tmp/fc_forces_ab_%d", (int)getpid());
  snprintf(args, sizeof args, "forces --posture 0,30,60,20 --without LUM,DI,PI --samples 1 --out %s", dir);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/report.md", dir);
  assert_true(fc_file_has(p, "| palmar | none: the MCP ab-ad balance fails"));
  /* and why the set is flat: three tendons and one balance equation span a plane */
  assert_true(fc_file_has(p, "the static set is 2-dimensional: 3 tendons can vary"));
  snprintf(p, sizeof p, "%s/summary.json", dir);
  assert_true(fc_file_has(p, "\"why_none\""));
  fc_rmdir(dir);
  snprintf(args, sizeof args, "forces --posture 0,30,60,20 --without LUM,DI,PI --ab held --samples 1 --out %s", dir);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/report.md", dir);
  assert_true(fc_file_has(p, "**MCP ab-ad held**"));
  snprintf(want, sizeof want, "| palmar | %.4g |", palmar[1]);
  assert_true(fc_file_has(p, want));
  fc_rmdir(dir);
}

/* forces puts its headline beside the same question on the shipped sets: uncertainty.csv has every
   set's strict maxima, and human-fit's palmar there is what forces --model human-fit reports */
static void test_forces_across_sets(void **unused) {
  (void)unused;
  char dir[128], args[400], p[300];
  snprintf(dir, sizeof dir, "/tmp/fc_forces_sets_%d", (int)getpid());
  snprintf(args, sizeof args, "forces --posture flexed --samples 1 --out %s", dir);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/uncertainty.csv", dir);
  assert_true(fc_file_has(p, "max_strict_palmar_N,human,"));
  FILE *f = fopen(p, "r");
  assert_non_null(f);
  char line[512];
  double fit = -1;
  while (fgets(line, sizeof line, f)) sscanf(line, "max_strict_palmar_N,human-fit,%lf", &fit);
  fclose(f);
  assert_true(fit > 0);
  fc_rmdir(dir);
  fc_model m;
  char err[600];
  assert_int_equal(fc_model_open(&m, "human-fit", err, sizeof err), 0);
  fc_forces_opts o;
  fc_forces_opts_default(&m, &o);
  double v;
  assert_int_equal(fc_forces_exact_strict(&m, &o, 0, &v), 0);
  assert_true(fabs(v - fit) <= 1e-5 * v);
  /* and the literature set's is far below it: the spread is the model's, not rounding */
  fc_model h;
  load_builtin(&h, "human");
  fc_forces_opts oh;
  fc_forces_opts_default(&h, &oh);
  double vh;
  assert_int_equal(fc_forces_exact_strict(&h, &oh, 0, &vh), 0);
  assert_true(vh < 0.5 * v);
  fc_model_free(&m);
  fc_model_free(&h);
  /* with the shipped fit's posterior draws: each draw's value and their percentiles */
  snprintf(args, sizeof args,
           "forces --posture flexed --samples 1 --compare none --posterior ../analysis/models/human-fit --out %s", dir);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/uncertainty.csv", dir);
  assert_true(fc_file_has(p, "max_strict_palmar_N,human-fit-d01,"));
  assert_true(fc_file_has(p, "max_strict_palmar_N,p50,"));
  assert_false(fc_file_has(p, "max_strict_palmar_N,human-fit,"));
  fc_rmdir(dir);
  /* coupling: the nominal finger's slope on each set */
  snprintf(args, sizeof args, "coupling --fingers 2 --steps 10 --samples 50 --compare human-fit --out %s", dir);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/uncertainty.csv", dir);
  assert_true(fc_file_has(p, "slope_nominal,human,"));
  assert_true(fc_file_has(p, "slope_nominal,human-fit,"));
  snprintf(p, sizeof p, "%s/report.md", dir);
  assert_true(fc_file_has(p, "The nominal finger's DIP:PIP slope on other parameter sets"));
  fc_rmdir(dir);
}

/* the same answers whatever the threads: fc_forces_run runs its linear sets beside the slack-pattern
   search and the exact maxima in two halves on two threads; every number it gives (both sets'
   maps, hulls and LP figures, the exact maxima, their tensions, patterns and reasons) equals the
   one-thread run's bit for bit, at postures of the three sets, with the ab-ad balance exact, held
   and within a tolerance, and at a straight finger (no static set) */
static void set_equal(const fc_fset *a, const fc_fset *b) {
  assert_memory_equal(&a->map, &b->map, sizeof a->map);
  assert_memory_equal(&a->sum, &b->sum, sizeof a->sum);
  assert_int_equal(a->hull.dim, b->hull.dim);
  assert_true(a->hull.volume == b->hull.volume);
  assert_int_equal(a->hull.nv, b->hull.nv);
  if (a->hull.nv) assert_memory_equal(a->hull.v, b->hull.v, sizeof(double) * 3 * (size_t)a->hull.nv);
  assert_int_equal(a->nverts, b->nverts);
  if (a->nverts) assert_memory_equal(a->vtens, b->vtens, sizeof(double) * FC_NT * (size_t)a->nverts);
  assert_true(a->check_dev == b->check_dev);
}
static void test_forces_threads_do_not_change_it(void **unused) {
  (void)unused;
  static const char *const sets[3] = {"human", "brook", "vc1998"};
  static const double qd[4][4] = {{0, 45, 45, 10}, {5, 20, 70, 30}, {-5, 60, 20, 5}, {0, 0, 0, 0}};
  int compared = 0, exact = 0;
  for (int si = 0; si < 3; si++) {
    fc_model m;
    load_builtin(&m, sets[si]);
    for (int pi = 0; pi < 4; pi++)
      for (int ab = 0; ab < 3; ab++) {
        fc_forces r[2];
        for (int th = 0; th < 2; th++) {
          fc_forces_opts o;
          fc_forces_opts_default(&m, &o);
          for (int j = 0; j < FC_NJ; j++) o.q[j] = qd[pi][j] * M_PI / 180;
          o.linear_only = 1;
          o.nsamples = 0;
          o.ab_mode = ab;
          o.ab_deg = 2;
          o.threads = th ? 2 : 1;
          char err[400];
          if (fc_forces_run(&m, &o, &r[th], err, sizeof err)) fail_msg("%s posture %d: %s", sets[si], pi, err);
        }
        assert_int_equal(r[0].stat_undefined, r[1].stat_undefined);
        set_equal(&r[0].compliant, &r[1].compliant);
        if (!r[0].stat_undefined) set_equal(&r[0].stat, &r[1].stat);
        assert_memory_equal(r[0].M, r[1].M, sizeof r[0].M);
        assert_int_equal(r[0].exact_npat, r[1].exact_npat);
        assert_memory_equal(r[0].exact_ok, r[1].exact_ok, sizeof r[0].exact_ok);
        assert_memory_equal(r[0].exact, r[1].exact, sizeof r[0].exact);
        assert_memory_equal(r[0].exact_t, r[1].exact_t, sizeof r[0].exact_t);
        for (int k = 0; k < 6; k++) {
          assert_string_equal(r[0].exact_slack[k], r[1].exact_slack[k]);
          assert_string_equal(r[0].exact_why[k], r[1].exact_why[k]);
          exact += r[0].exact_ok[k];
        }
        compared++;
        fc_forces_free(&r[0]);
        fc_forces_free(&r[1]);
      }
    fc_model_free(&m);
  }
  assert_int_equal(compared, 36);
  assert_true(exact > 100); /* most of the 216 maxima exist: the comparison is of answers */
}

/* the compliant zonotope from its generators (fc_zonotope3) is the general hull of its corners
   (CGAL, exact predicates) on every posture of the default map's grid (MCP -30..90, PIP 0..110
   by 5 deg, DIP 2/3 of PIP), both contacts, the full finger and one without its intrinsics: the
   same vertices, facets and volume to 1e-9 N (in fact to the bit, as both put the polytope in one
   canonical form); and a degenerate set (parallel generators) is passed to the general hull */
static void test_zonotope_is_the_hull(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  int n = 0, same_bits = 0;
  double worst = 0;
  char err[400];
  for (int without = 0; without < 2; without++)
    for (int ct = 0; ct < 2; ct++)
      for (int mcp = -30; mcp <= 90; mcp += 5)
        for (int pip = 0; pip <= 110; pip += 5) {
          fc_forces_opts o;
          fc_forces_opts_default(&m, &o);
          const double q[4] = {0, mcp * M_PI / 180, pip * M_PI / 180, pip * (2.0 / 3.0) * M_PI / 180};
          memcpy(o.q, q, sizeof q);
          o.contact = ct ? FC_CONTACT_WELD : FC_CONTACT_PIN;
          if (without) o.thi[FC_LUM] = o.thi[FC_DI] = o.thi[FC_PI] = o.tlo[FC_LUM];
          o.linear_only = 1;
          o.compliant_only = 1;
          o.nsamples = 0;
          fc_forces r;
          assert_int_equal(fc_forces_run(&m, &o, &r, err, sizeof err), 0);
          const fc_fset *z = &r.compliant;
          fc_hull h;
          assert_int_equal(fc_hull3(z->verts, z->nverts, &h, err, sizeof err), 0);
          if (h.dim != z->hull.dim || h.nv != z->hull.nv || h.nf != z->hull.nf)
            fail_msg("MCP %d PIP %d contact %d without %d: the zonotope has dim %d, %d vertices, %d triangles; the "
                     "hull %d, %d, %d",
                     mcp, pip, ct, without, z->hull.dim, z->hull.nv, z->hull.nf, h.dim, h.nv, h.nf);
          double d = fabs(h.volume - z->hull.volume);
          for (int i = 0; i < 3 * h.nv; i++) d = fmax(d, fabs(h.v[i] - z->hull.v[i]));
          int tri = 0;
          for (int i = 0; i < 3 * h.nf; i++) tri += h.f[i] != z->hull.f[i];
          if (tri) d = fmax(d, 1);
          worst = fmax(worst, d);
          same_bits += d == 0;
          n++;
          fc_hull_free(&h);
          fc_forces_free(&r);
        }
  fprintf(stderr, "    %d sets: %d identical to the bit, largest difference %.3g N\n", n, same_bits, worst);
  if (worst > 1e-9) fail_msg("the zonotope differs from the hull by %.3g", worst);
  /* parallel generators: the general hull's answer */
  double g[3][3] = {{1, 0, 0}, {2, 0, 0}, {0, 1, 0}}, c[8 * 3];
  for (int k = 0; k < 8; k++)
    for (int a = 0; a < 3; a++) {
      c[3 * k + a] = 0;
      for (int i = 0; i < 3; i++) c[3 * k + a] += (k >> i & 1) * g[i][a];
    }
  fc_hull z, h;
  assert_int_equal(fc_zonotope3(c, 3, (const double(*)[3])g, &z, err, sizeof err), 0);
  assert_int_equal(fc_hull3(c, 8, &h, err, sizeof err), 0);
  assert_int_equal(z.dim, 2);
  assert_int_equal(z.dim, h.dim);
  assert_float_equal(z.area, h.area, 1e-12);
  fc_hull_free(&z);
  fc_hull_free(&h);
}

int test_forces_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_lp_equals_hull_support),
      cmocka_unit_test(test_static_vertices_satisfy_the_equality),
      cmocka_unit_test(test_small_box_linear_matches_full_model),
      cmocka_unit_test(test_known_map_volume_and_flat_sets),
      cmocka_unit_test(test_min_max_tensions_least_sum),
      cmocka_unit_test(test_removing_a_tendon_never_grows),
      cmocka_unit_test(test_forces_ab_held_and_why),
      cmocka_unit_test(test_forces_across_sets),
      cmocka_unit_test(test_zonotope_is_the_hull),
      cmocka_unit_test(test_forces_threads_do_not_change_it),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("forces", t, setup, teardown);
}
