/* test_job.c: analysis files and the analysis commands' options through their one key table
 * (src/analysis/job/fc_job.c, fc_job_keys): the defaults a file gets are the command line's, each
 * row's default and range hold, a setting another type reads is refused with the types that read it,
 * and one spelling of a value is taken by the file and the command line alike. */
#include "fc_test.h"

#include "fc_job.h"

#include <unistd.h>

#define ERRF fc_tmp("job_err.txt")
static int run_cli(const char *args) { return fc_run_cli(args, "/dev/null", ERRF); }
static int err_has(const char *s) { return fc_file_has(ERRF, s); }

static char tmp[300];

static int setup(void **unused) {
  (void)unused;
  return fc_scratch_make(tmp, sizeof tmp, "job");
}
static int teardown(void **unused) {
  (void)unused;
  return fc_scratch_remove(tmp);
}

static const char *const TYPES[] = {"forces", "reach", "coupling", "experiment", "map", "fit", "population"};

/* a file that names only its type (and what the type cannot go without) holds what the command
   line's defaults hold for that type: one default, not a file's and a command's */
static void test_file_defaults_are_the_commands(void **unused) {
  (void)unused;
  char p[400], err[1200];
  snprintf(p, sizeof p, "%s/a.ini", tmp);
  for (int t = 0; t <= FC_JOB_POPULATION; t++) {
    char text[400];
    snprintf(text, sizeof text, "[analysis]\ntype = %s\n%s%s", TYPES[t], t == FC_JOB_FIT ? "fit = f.ini\n" : "",
             t == FC_JOB_POPULATION ? "population = p.ini\n" : "");
    fc_write_file(p, text);
    fc_job a, b;
    assert_int_equal(fc_job_load(p, &a, err, sizeof err), 0);
    fc_job_default(&b, (fc_job_type)t);
    assert_int_equal(a.type, t);
    assert_int_equal(a.samples, b.samples);
    assert_int_equal(a.threads, b.threads);
    assert_int_equal(a.fingers, b.fingers);
    assert_int_equal(a.steps, b.steps);
    assert_int_equal(a.map_static, b.map_static);
    assert_int_equal(a.seed, b.seed);
    assert_string_equal(a.name, b.name);
    assert_string_equal(a.model, b.model);
    assert_true(a.pert.arm_sd == b.pert.arm_sd && a.pert.stiff_sd == b.pert.stiff_sd);
    assert_true(a.pull_fdp == b.pull_fdp && a.pull_ed == b.pull_ed);
  }
  /* the map's set: static by default from a file as from the command line (a file had left it
     compliant) */
  fc_job m;
  fc_write_file(p, "[analysis]\ntype = map\n");
  assert_int_equal(fc_job_load(p, &m, err, sizeof err), 0);
  assert_int_equal(m.map_static, 1);
  assert_int_equal(m.threads, 2);
  /* a type's own default, whatever the order of the keys */
  fc_write_file(p, "[analysis]\nsamples = 7\ntype = reach\n");
  assert_int_equal(fc_job_load(p, &m, err, sizeof err), 0);
  assert_int_equal(m.samples, 7);
  fc_write_file(p, "[analysis]\ntype = reach\n");
  assert_int_equal(fc_job_load(p, &m, err, sizeof err), 0);
  assert_int_equal(m.samples, 20000);
}

/* every row: its default is a value it takes, and its range's ends are in and just past them out */
static void test_rows_hold_their_ranges(void **unused) {
  (void)unused;
  int nrows = 0;
  for (const fc_key *k = fc_job_keys; k->key || k->opt; k++, nrows++) {
    fc_job j;
    fc_job_default(&j, FC_JOB_FORCES);
    char why[600];
    if (k->def) assert_int_equal(fc_keys_apply(k, &j, k->def, why, sizeof why), 0);
    assert_true(k->help && k->help[0]); /* the help and the manual print every row */
    if (k->type != FC_KEY_NUM && k->type != FC_KEY_INT && k->type != FC_KEY_LONG) continue;
    char v[64];
    snprintf(v, sizeof v, "%.17g", k->lo);
    assert_int_equal(fc_keys_apply(k, &j, v, why, sizeof why), 0);
    snprintf(v, sizeof v, "%.17g", k->hi);
    assert_int_equal(fc_keys_apply(k, &j, v, why, sizeof why), 0);
    snprintf(v, sizeof v, "%.17g", k->hi * 1.01 + 1);
    assert_int_equal(fc_keys_apply(k, &j, v, why, sizeof why), -1);
    assert_non_null(strstr(why, "expected "));
    snprintf(v, sizeof v, "%.17g", k->lo - 1);
    assert_int_equal(fc_keys_apply(k, &j, v, why, sizeof why), -1);
    assert_int_equal(fc_keys_apply(k, &j, "nan", why, sizeof why), -1);
  }
  assert_true(nrows > 30);
  /* a forces run's samples 0 is refused in a file at its line, as on the command line (the run
     had refused it later, without the line, while the help said "0: none") */
  fc_job j;
  char p[400], err[1200];
  snprintf(p, sizeof p, "%s/s.ini", tmp);
  fc_write_file(p, "[analysis]\ntype = forces\nsamples = 0\n");
  assert_int_equal(fc_job_load(p, &j, err, sizeof err), -1);
  assert_non_null(strstr(err, "s.ini:3: [analysis] samples = 0: expected a whole number of samples, 1..1e8"));
  fc_write_file(p, "[analysis]\ntype = forces\nsamples = 1\n");
  assert_int_equal(fc_job_load(p, &j, err, sizeof err), 0);
  assert_int_equal(j.samples, 1);
}

/* a setting that the file's type does not read is refused at its line, naming the types that do */
static void test_other_types_key_refused(void **unused) {
  (void)unused;
  char p[400], err[1200];
  fc_job j;
  snprintf(p, sizeof p, "%s/o.ini", tmp);
  fc_write_file(p, "[analysis]\ntype = forces\nsteps = 30\n");
  assert_int_equal(fc_job_load(p, &j, err, sizeof err), -1);
  assert_non_null(
      strstr(err, "o.ini:3: [analysis] steps: not a setting of type = forces (it is one of coupling, experiment)"));
  fc_write_file(p, "[analysis]\ntype = reach\nstep_deg = 5\n");
  assert_int_equal(fc_job_load(p, &j, err, sizeof err), -1);
  assert_non_null(strstr(err, "(it is one of map)"));
  fc_write_file(p, "[analysis]\ntype = coupling\nsteps = 30\n");
  assert_int_equal(fc_job_load(p, &j, err, sizeof err), 0);
  assert_int_equal(j.steps, 30);
}

/* one spelling for a value: the DIP rule with a blank (the file's) or a colon (the command line's),
   a target with blanks or without */
static void test_one_spelling(void **unused) {
  (void)unused;
  const fc_key *dip = fc_keys_find(fc_job_keys, "dip", 0, 0), *opt = fc_keys_find(fc_job_keys, "--dip", 1, 0);
  assert_ptr_equal(dip, opt);
  fc_job j;
  fc_job_default(&j, FC_JOB_MAP);
  char why[600];
  assert_int_equal(fc_keys_apply(dip, &j, "ratio 0.5", why, sizeof why), 0);
  assert_true(j.dip_ratio == 0.5 && !j.dip_fixed);
  assert_int_equal(fc_keys_apply(dip, &j, "ratio:0.25", why, sizeof why), 0);
  assert_true(j.dip_ratio == 0.25);
  assert_int_equal(fc_keys_apply(dip, &j, "fixed:12", why, sizeof why), 0);
  assert_true(j.dip_fixed && j.dip_deg == 12);
  assert_int_equal(fc_keys_apply(dip, &j, "ratio 3", why, sizeof why), -1);
  assert_int_equal(fc_keys_apply(dip, &j, "ratios 1", why, sizeof why), -1);
  const fc_key *tg = fc_keys_find(fc_job_keys, "--target", 1, 0);
  assert_int_equal(fc_keys_apply(tg, &j, "1, -2, 3", why, sizeof why), 0);
  assert_true(j.target[0] == 1 && j.target[1] == -2 && j.target[2] == 3 && j.have_target);
  assert_int_equal(fc_keys_apply(tg, &j, "4,5,6", why, sizeof why), 0);
  assert_true(j.target[2] == 6);
  assert_int_equal(fc_keys_apply(tg, &j, "4,5", why, sizeof why), -1);
  assert_int_equal(fc_keys_apply(tg, &j, "4,5,6,7", why, sizeof why), -1);
  /* every file key with an option is the same row for both: one range */
  for (const fc_key *k = fc_job_keys; k->key || k->opt; k++)
    if (k->key && k->opt)
      assert_ptr_equal(fc_keys_find(fc_job_keys, k->key, 0, k->scope), fc_keys_find(fc_job_keys, k->opt, 1, k->scope));
}

/* the [bounds] keys: each known tendon's pair, refused past 10 kN, recorded with their line */
static void test_bounds_table(void **unused) {
  (void)unused;
  char p[400], err[1200];
  fc_job j;
  snprintf(p, sizeof p, "%s/b.ini", tmp);
  fc_write_file(p, "[bounds]\nEIP_max_N = 7\nFDP_min_N = 1\n");
  fc_job_default(&j, FC_JOB_FORCES);
  assert_int_equal(fc_job_bounds(p, &j, err, sizeof err), 0);
  assert_true(j.thi[7] == 7 && j.tlo[0] == 1);
  assert_int_equal(j.line_thi[7], 2);
  assert_int_equal(j.line_tlo[0], 3);
  fc_write_file(p, "[bounds]\nXYZ_max_N = 7\n");
  assert_int_equal(fc_job_bounds(p, &j, err, sizeof err), -1);
  assert_non_null(strstr(err, "b.ini:2: [bounds] XYZ_max_N = 7: unknown key (expected TENDON_min_N or TENDON_max_N)"));
}

/* every analysis command refuses bad input with exit status 2 and its message, and writes nothing */
static void test_analysis_bad_input(void **unused) {
  (void)unused;
  char dir[128], args[600];
  snprintf(dir, sizeof dir, "/tmp/fc_analysis_out_%d", (int)getpid());
  struct {
    const char *args;
    const char *msg;
  } bad[] = {
      {"forces --posture no_such_posture", "cannot open"},
      {"forces --posture 0,45,45,130", "dip = 130 deg: outside"},
      {"forces --without FPL", "unknown tendon 'FPL'"},
      {"forces --bounds data/bounds_reversed.ini", "FDS: 30..10 N is empty or reversed"},
      {"reach --samples 2", "--samples 2: expected a whole number of samples, 3..1e8"},
      {"forces --samples 0", "--samples 0: expected a whole number of samples, 1..1e8"},
      {"run data/analysis_bad_key.ini", "data/analysis_bad_key.ini:5: [analysis] sample_count = 100: unknown key"},
      {"run data/does_not_exist.ini", "cannot open"},
      {"coupling --fingers 0", "--fingers 0"},
      {"reach --space velocity", "expected tension or excursion"},
      {"forces --ab braced", "expected free (the tendons balance ab-ad), held"},
      {"forces --ab tol:90", "tol:DEG (the ab-ad joint may give up to DEG, 0 < DEG <= 40)"},
  };
  for (int i = 0; i < FC_N(bad); i++) {
    snprintf(args, sizeof args, "%s --out %s", bad[i].args, dir);
    int rc = run_cli(args);
    if (rc != 2 || !err_has(bad[i].msg)) fail_msg("'%s': exit %d, message lacks '%s'", args, rc, bad[i].msg);
    assert_false(fc_exists(dir)); /* nothing written */
  }
  /* an existing folder is not overwritten without --force */
  snprintf(args, sizeof args, "run data/analysis_small_forces.ini --out %s", dir);
  assert_int_equal(run_cli(args), 0);
  char f[300];
  snprintf(f, sizeof f, "%s/compliant/vertices.csv", dir);
  assert_true(fc_exists(f));
  snprintf(f, sizeof f, "%s/static/projections.png", dir);
  assert_true(fc_exists(f));
  assert_int_equal(run_cli(args), 2);
  assert_true(err_has("pass --force"));
  snprintf(args, sizeof args, "run data/analysis_small_forces.ini --out %s --force", dir);
  assert_int_equal(run_cli(args), 0);
  /* the PNG carries the provenance in text chunks */
  char cmd[600];
  snprintf(cmd, sizeof cmd, "grep -c 'fingercap params checksum' %s/static/projections.png > /dev/null", dir);
  assert_int_equal(system(cmd), 0);
  /* a coupling of the nominal finger alone says so, with no population percentiles of one finger */
  snprintf(args, sizeof args, "coupling --fingers 1 --steps 20 --out %s/c1", dir);
  assert_int_equal(run_cli(args), 0);
  snprintf(f, sizeof f, "%s/c1/report.md", dir);
  assert_true(fc_file_has(
      f, "The nominal finger of model `human` alone (no perturbed fingers: `--fingers 1`); it completed the protocol"));
  assert_false(fc_file_has(f, "population 5%"));
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  assert_int_equal(system(cmd), 0);
}

/* the command line's bad-input checks, run in this group's scratch folder */
static void expect_bad(const char *args, const char *must, const char *not_made) {
  fc_expect_bad(fc_test_exe(), tmp, args, must, not_made);
}

static void test_analysis_limits(void **unused) {
  (void)unused;
  char p[600];
  snprintf(p, sizeof p, "%s/a.ini", tmp);
  fc_write_file(p, "[analysis]\ntype = forces\nposture = flexed\n[bounds]\nFDP_max_N = 1e308\n");
  expect_bad("run a.ini --out res", "a.ini:5: [bounds] FDP_max_N = 1e308: expected a tension of 0..10000 N", "res");
  fc_write_file(p, "[analysis]\ntype = forces\nposture = flexed\n[bounds]\nFDP_min_N = 30\nFDP_max_N = 10\n");
  expect_bad("run a.ini --out res", "a.ini:6: bounds of FDP: 30..10 N is empty or reversed", "res");
  fc_write_file(p, "[analysis]\ntype = forces\nposture = 0,45,45,300\n");
  expect_bad("run a.ini --out res", "a.ini:3: [analysis] posture:", "res");
  fc_write_file(p, "[analysis]\ntype = map\nmcp_deg = -60..90\npip_deg = 0..100\n");
  expect_bad("run a.ini --out res", "a.ini:3: the grid MCP -60..90", "res");
  fc_write_file(p, "[analysis]\ntype = forces\ntype = reach\n");
  expect_bad("run a.ini --out res", "type is given a second time in [analysis]", "res");
  snprintf(p, sizeof p, "%s/b.ini", tmp);
  fc_write_file(p, "[bounds]\nDI_max_N = 1e308\n");
  expect_bad("forces --posture flexed --bounds b.ini --out res", "b.ini:2: [bounds] DI_max_N = 1e308", "res");
  fc_write_file(p, "[bounds]\nDI_min_N = 20\nDI_max_N = 5\n");
  expect_bad("forces --posture flexed --bounds b.ini --out res", "b.ini:3: bounds of DI: 20..5 N", "res");
  /* a design force beyond 10 kN */
  snprintf(p, sizeof p, "%s/d.ini", tmp);
  fc_write_file(p, "[design]\nname = x\n[posture 1]\nposture = flexed\nforce = palmar:1e308\n");
  expect_bad("design d.ini --out res", "d.ini:5: [posture 1] force = palmar:1e308", "res");
}

int test_job_group(int *ntests) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_file_defaults_are_the_commands),
      cmocka_unit_test(test_rows_hold_their_ranges),
      cmocka_unit_test(test_other_types_key_refused),
      cmocka_unit_test(test_one_spelling),
      cmocka_unit_test(test_bounds_table),
      cmocka_unit_test(test_analysis_bad_input),
      cmocka_unit_test(test_analysis_limits),
  };
  *ntests = FC_N(tests);
  return cmocka_run_group_tests_name("job", tests, setup, teardown);
}
