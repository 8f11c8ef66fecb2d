/* test_map.c: force-capability maps (fc_map). The grid is the same on 1 and 2 threads, a grid
 * point equals `forces` at that posture, the files are written, and grids outside the range of
 * motion are bad input (exit 2, nothing written). */
#include "fc_test.h"

#include "fc_io.h"
#include "fc_map.h"

#define ERRF fc_tmp("map_err.txt")
static int run_cli(const char *args) { return fc_run_cli(args, fc_tmp("map_out.txt"), ERRF); }

/* ---- maps: thread count does not matter; a grid point equals `forces` at that posture */
/* a map written into a new scratch folder d (tag: its name there and the map's) */
static void write_map(const fc_model *m, const fc_map *r, const char *tag, char *d, size_t dn) {
  char err[512];
  fc_tmpdir(d, dn, "map", tag);
  assert_int_equal(fc_mkdirs(d, err, sizeof err), 0);
  fc_prov tp = fc_test_prov("map", m, 0);
  assert_int_equal(fc_map_write(m, r, NULL, &tp, d, tag, err, sizeof err), 0);
}

static void test_map_threads_and_agreement(void **u) {
  (void)u;
  fc_model m;
  load_builtin(&m, "human");
  fc_forces_opts o;
  fc_forces_opts_default(&m, &o);
  fc_map a, b;
  char err[512];
  assert_int_equal(fc_map_run(&m, &o, &(fc_map_grid){0, 40, 20, 60, 20, 0, 2.0 / 3.0, 0, 0, 1}, &a, err, sizeof err),
                   0);
  assert_int_equal(fc_map_run(&m, &o, &(fc_map_grid){0, 40, 20, 60, 20, 0, 2.0 / 3.0, 0, 0, 2}, &b, err, sizeof err),
                   0);
  assert_int_equal(a.nm * a.np, 9);
  assert_int_equal(a.nfail, 0);
  assert_memory_equal(a.val, b.val, sizeof(double) * FC_MAP_NQ * 9);
  /* the middle point, MCP 20, PIP 40, DIP 26.67 */
  fc_forces r;
  o.q[0] = 0;
  o.q[1] = 20 * DEG;
  o.q[2] = 40 * DEG;
  o.q[3] = 40 * (2.0 / 3.0) * DEG;
  o.nsamples = 0;
  o.linear_only = 1;
  assert_int_equal(fc_forces_run(&m, &o, &r, err, sizeof err), 0);
  const double *v = a.val + FC_MAP_NQ * 4;
  assert_true(fabs(v[FC_MAP_VOLUME] - r.compliant.hull.volume) <= 1e-9 * r.compliant.hull.volume);
  assert_true(r.compliant.sum.strict_ok[0] && fabs(v[FC_MAP_PALMAR] - r.compliant.sum.strict[0]) < 1e-9);
  assert_true(v[FC_MAP_COND] >= 1);
  fc_forces_free(&r);
  /* the static map: the volume and palmar maximum of the exact set of `forces` at that posture,
     the same on two threads */
  fc_map sa, sb;
  fc_forces_opts_default(&m, &o);
  assert_int_equal(fc_map_run(&m, &o, &(fc_map_grid){0, 40, 20, 60, 20, 0, 2.0 / 3.0, 0, 1, 1}, &sa, err, sizeof err),
                   0);
  assert_int_equal(fc_map_run(&m, &o, &(fc_map_grid){0, 40, 20, 60, 20, 0, 2.0 / 3.0, 0, 1, 2}, &sb, err, sizeof err),
                   0);
  assert_memory_equal(sa.val, sb.val, sizeof(double) * FC_MAP_NQ * 9);
  o.q[0] = 0;
  o.q[1] = 20 * DEG;
  o.q[2] = 40 * DEG;
  o.q[3] = 40 * (2.0 / 3.0) * DEG;
  o.nsamples = 0;
  assert_int_equal(fc_forces_run(&m, &o, &r, err, sizeof err), 0);
  assert_true(r.have_exact_set);
  v = sa.val + FC_MAP_NQ * 4;
  assert_true(fabs(v[FC_MAP_VOLUME] - r.stat_exact.hull.volume) <= 1e-9 * r.stat_exact.hull.volume);
  assert_true(fabs(v[FC_MAP_VOLUME] - r.stat.hull.volume) > 1e-3 * r.stat.hull.volume); /* not the torque map's */
  assert_true(fabs(v[FC_MAP_PALMAR] - r.exact[0]) < 1e-9);
  assert_true(v[FC_MAP_DEV] < 1e-6);
  fc_forces_free(&r);
  fc_map_free(&sa);
  fc_map_free(&sb);
  /* a straight finger (PIP = DIP = 0) has no static set (its fingertip Jacobian has rank 2): the
     static map leaves those postures empty and says so, where it used to give them the empty
     set's zero volume; the bent ones have a set */
  {
    fc_map su;
    fc_forces_opts_default(&m, &o);
    assert_int_equal(fc_map_run(&m, &o, &(fc_map_grid){0, 20, 0, 20, 20, 0, 2.0 / 3.0, 0, 1, 1}, &su, err, sizeof err),
                     0);
    assert_int_equal(su.nm * su.np, 4);
    assert_int_equal(su.nfail, 0);
    assert_int_equal(su.nundef, 2);
    for (int k = 0; k < 4; k++) {
      const double *w = su.val + FC_MAP_NQ * k;
      assert_true(su.ok[k]);
      if (k % su.np == 0) {
        for (int q = 0; q < FC_MAP_NQ; q++) assert_true(isnan(w[q]));
      } /* PIP 0 */
      else
        assert_true(w[FC_MAP_VOLUME] > 0);
    }
    char d2[128], p2[300];
    write_map(&m, &su, "static", d2, sizeof d2);
    snprintf(p2, sizeof p2, "%s/report.md", d2);
    assert_true(fc_file_has(p2, "**No static set at 2 postures**"));
    assert_true(fc_file_has(p2, "(compliant maps only)"));
    snprintf(p2, sizeof p2, "%s/map_full_volume_N3.png", d2); /* the full model at the corners: compliant maps only */
    assert_false(fc_exists(p2));
    fc_rmdir(d2);
    fc_map_free(&su);
  }
  /* written: the grid and a heat map per quantity */
  char d[128], p[300];
  write_map(&m, &a, "map", d, sizeof d);
  snprintf(p, sizeof p, "%s/map_palmar_N.png", d);
  assert_true(fc_exists(p));
  snprintf(p, sizeof p, "%s/grid.csv", d);
  assert_true(fc_file_has(p, "mcp_deg,pip_deg,dip_deg,ok,volume_N3"));
  fc_rmdir(d);
  /* from the command line: bad grids exit 2 and write nothing */
  char args[400];
  snprintf(args, sizeof args, "map --mcp -40..0 --out %s", d);
  assert_int_equal(run_cli(args), 2);
  assert_true(fc_file_has(ERRF, "leaves the range of motion"));
  assert_false(fc_exists(d));
  snprintf(args, sizeof args, "map --dip sometimes --out %s", d);
  assert_int_equal(run_cli(args), 2);
  assert_true(fc_file_has(ERRF, "expected 'ratio R' (DIP = R x PIP, 0..2) or 'fixed DEG'"));
  assert_false(fc_exists(d));
  /* a contact asked of a static map (which holds each posture) is refused, not left out */
  snprintf(args, sizeof args, "map --set static --contact weld --step 30 --out %s", d);
  assert_int_equal(run_cli(args), 2);
  assert_true(fc_file_has(ERRF, "contact weld: a static map holds each posture"));
  assert_false(fc_exists(d));
  /* the default map is the exact static set; a compliant map marks each largest force whose
     tangent deviates from the full model there by more than 10 % of it (the coarse default grid's
     palmar maximum does: its corners' deviation is several times the force) */
  snprintf(args, sizeof args, "map --step 30 --out %s", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "exact over the extensor network's slack patterns"));
  assert_false(fc_file_has(p, "deviation > 10 %"));
  /* its headline asked again on the shipped sets: the report's table and uncertainty.csv */
  assert_true(fc_file_has(p, "## The headline across parameter sets"));
  assert_true(fc_file_has(p, "| force at its posture | `human` | `human-fit` |"));
  snprintf(p, sizeof p, "%s/uncertainty.csv", d);
  assert_true(fc_file_has(p, "largest_palmar_N,human-fit,"));
  fc_rmdir(d);
  snprintf(args, sizeof args, "map --step 30 --compare none --out %s", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/uncertainty.csv", d);
  assert_false(fc_exists(p));
  fc_rmdir(d);
  snprintf(args, sizeof args, "map --step 30 --posterior data --out %s", d);
  assert_int_equal(run_cli(args), 2);
  assert_true(fc_file_has(ERRF, "posterior data: no posterior/draw_*.ini there"));
  assert_false(fc_exists(d));
  snprintf(p, sizeof p, "%s/report.md", d);
  snprintf(args, sizeof args, "map --set compliant --step 30 --out %s", d);
  assert_int_equal(run_cli(args), 0);
  assert_true(fc_file_has(p, "| largest strictly palmar force (N) | "));
  assert_true(fc_file_has(p, "**(deviation > 10 %)**"));
  assert_true(fc_file_has(p, "within the tangent's own error"));
  fc_rmdir(d);
  /* a plateau: at PIP 5 the strict palmar maximum is the same at every MCP flexion of the grid (its
     limits are at PIP and DIP), its LP answers equal to their last digits; the report names the
     first posture of the plateau in the grid's order and counts the others, whatever those digits */
  snprintf(args, sizeof args, "map --mcp -30..0 --pip 5..10 --step 5 --compare none --out %s", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "| largest strictly palmar force (N) | 8.746 | -30 / 5 / 3.333 (and 6 more within 1e-6 "
                             "of it) |"));
  assert_true(fc_file_has(p, "the first of them in the grid's order"));
  fc_rmdir(d);
  /* a grid outside the range of motion is bad input, found before any work */
  fc_map c;
  assert_int_equal(fc_map_run(&m, &o, &(fc_map_grid){-40, 0, 0, 20, 10, 0, 0.5, 0, 0, 1}, &c, err, sizeof err),
                   FC_RC_BADINPUT);
  assert_non_null(strstr(err, "leaves the range of motion"));
  fc_map_free(&c);
  fc_map_free(&a);
  fc_map_free(&b);
  fc_model_free(&m);
}

int test_map_group(int *n) {
  const struct CMUnitTest t[] = {cmocka_unit_test(test_map_threads_and_agreement)};
  *n = FC_N(t);
  return cmocka_run_group_tests_name("map", t, NULL, NULL);
}
