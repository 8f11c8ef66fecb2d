/* test_robust.c: what a careless or unlucky user meets. Every number a file or the command line
 * gives is one the model can use (limits on every field, refused with file:line and what was
 * expected, exit 2, nothing written); duplicate keys and sections and misnumbered steps are
 * refused; raw bytes are shown escaped; a table holds no non-finite number; and a run interrupted
 * at any moment (SIGINT or SIGKILL) leaves nothing that blocks the plain rerun, while a SIGINT
 * ignored at start-up stays ignored. */
#include "fc_test.h"

#include "fc_io.h"
#include "fc_json.h"

#include <signal.h>
#include <sys/types.h>
#include <time.h>

static char tmp[256];
static const char *exe;

static int setup(void **st) {
  (void)st;
  return fc_cli_group_setup(tmp, sizeof tmp, "robust", &exe);
}
static int teardown(void **st) {
  (void)st;
  return fc_scratch_remove(tmp);
}

/* "fingercap ARGS" with stdout+stderr into buf; the exit status */
static int run(const char *args, char *buf, size_t n) {
  char out[300];
  snprintf(out, sizeof out, "%s/out.txt", tmp);
  return fc_run_capture(exe, tmp, args, out, buf, n);
}

/* exit 2, the message names what it must, and the output folder or file was not made */
static void expect_bad(const char *args, const char *must, const char *not_made) {
  char buf[8192];
  int rc = run(args, buf, sizeof buf);
  if (rc != 2) fail_msg("'%s': exit %d, expected 2; output: %s", args, rc, buf);
  if (!strstr(buf, must)) fail_msg("'%s': message '%s' does not contain '%s'", args, buf, must);
  if (not_made) {
    char p[600];
    snprintf(p, sizeof p, "%s/%s", tmp, not_made);
    if (fc_exists(p)) fail_msg("'%s': %s was written", args, not_made);
  }
}

/* a copy of the built-in human set with one line replaced (old -> new), as FILE in tmp */
static void human_with(const char *file, const char *old, const char *new_text) {
  char p[600], buf[8192], cmd[700];
  snprintf(cmd, sizeof cmd, "%s params --out %s/base.ini > /dev/null", exe, tmp);
  assert_int_equal(system(cmd), 0);
  snprintf(p, sizeof p, "%s/base.ini", tmp);
  static char text[1 << 17];
  FILE *f = fopen(p, "r");
  assert_non_null(f);
  size_t k = fread(text, 1, sizeof text - 1, f);
  text[k] = 0;
  fclose(f);
  char *at = strstr(text, old);
  if (!at) fail_msg("'%s' not in the printed set", old);
  snprintf(buf, sizeof buf, "%s/%s", tmp, file);
  f = fopen(buf, "w");
  assert_non_null(f);
  fwrite(text, 1, (size_t)(at - text), f);
  fputs(new_text, f);
  fputs(at + strlen(old), f);
  fclose(f);
}

static void test_parameter_limits(void **unused) {
  (void)unused;
  human_with("seg.ini", "segments_mm = 50 31 16", "segments_mm = 1e308 31 16");
  expect_bad("solve --model seg.ini FDP=weight:5", "seg.ini:", NULL);
  expect_bad("solve --model seg.ini FDP=weight:5",
             "segments_mm = 1e308 31 16: expected three bone lengths of 1..1000 mm", NULL);
  human_with("rest.ini", "rest_deg = 26", "rest_deg = 150");
  expect_bad("solve --model rest.ini FDP=weight:5", "rest_deg = 150: outside the joint's range", NULL);
  human_with("dupkey.ini", "rest_deg = 26", "rest_deg = 26\nrest_deg = 30");
  expect_bad("solve --model dupkey.ini FDP=weight:5", "rest_deg is given a second time in [joint pip]", NULL);
  human_with("dupsec.ini", "[joint dip]", "[joint mcp]\nmin_deg = 0\n[joint dip]");
  expect_bad("solve --model dupsec.ini FDP=weight:5", "[joint mcp]: appears a second time (first at line", NULL);
  human_with("indent.ini", "rest_deg = 26", "  rest_deg = 26");
  expect_bad("solve --model indent.ini FDP=weight:5", "an indented line", NULL);
  human_with("k.ini", "stiffness_N_per_mm = 120", "stiffness_N_per_mm = 1e300");
  expect_bad("solve --model k.ini FDP=weight:5", "outside 1e-09..1e+06 N/mm", NULL);
  /* raw bytes: refused, and shown escaped (no raw control character reaches the terminal) */
  human_with("bin.ini", "rest_deg = 26", "rest_deg = 2\x01\x1b[31m6");
  char buf[8192];
  assert_int_equal(run("solve --model bin.ini FDP=weight:5", buf, sizeof buf), 2);
  assert_non_null(strstr(buf, "not a text line (byte 0x01)"));
  assert_non_null(strstr(buf, "\\x01\\x1b[31m"));
  for (char *p = buf; *p; p++)
    if ((unsigned char)*p < 0x20 && *p != '\n') fail_msg("a raw control byte 0x%02x in: %s", *p, buf);
  assert_int_equal(run("solve FDP=pull:\x02\x1b", buf, sizeof buf), 2);
  for (char *p = buf; *p; p++)
    if ((unsigned char)*p < 0x20 && *p != '\n') fail_msg("a raw control byte 0x%02x in: %s", *p, buf);
  assert_non_null(strstr(buf, "\\x02\\x1b"));
  /* a weight is capped like a pull */
  expect_bad("solve FDP=weight:1e9", "weight outside 0..10000 N", NULL);
  /* a posture file with a key twice */
  char p[600];
  snprintf(p, sizeof p, "%s/post.ini", tmp);
  fc_write_file(p, "[posture]\nab_deg = 0\nmcp_deg = 40\npip_deg = 40\npip_deg = 50\ndip_deg = 10\n");
  expect_bad("solve --from post.ini FDP=weight:5", "post.ini:5: [posture] pip_deg = 50: pip_deg is given a second time",
             NULL);
}

/* a line longer than the INI reader's buffer is refused with its line, not split: before, the end
   of a 209-character comment was read as a key of its own (here `mcp_deg = 80` would have moved the
   posture); one within the buffer is read whole */
static void test_long_lines(void **unused) {
  (void)unused;
  char p[600], text[1200];
  snprintf(p, sizeof p, "%s/longpost.ini", tmp);
  char pad[400];
  memset(pad, 'x', 200);
  pad[200] = 0;
  snprintf(text, sizeof text, "# %s mcp_deg = 80\n[posture]\nab_deg = 0\nmcp_deg = 40\npip_deg = 40\ndip_deg = 10\n",
           pad);
  fc_write_file(p, text);
  expect_bad("solve --from longpost.ini FDP=weight:5", "longpost.ini:1: the line is longer than 198 characters", NULL);
  pad[190] = 0;
  snprintf(text, sizeof text, "# %s\n[posture]\nab_deg = 0\nmcp_deg = 40\npip_deg = 40\ndip_deg = 10\n", pad);
  fc_write_file(p, text);
  char buf[8192];
  assert_int_equal(run("solve --from longpost.ini FDP=weight:5", buf, sizeof buf), 0);
}

static void test_protocol_steps(void **unused) {
  (void)unused;
  char p[600];
  static const struct {
    const char *body, *must;
  } cases[] = {
      {"[protocol]\n[step 0]\nFDP = pull:3\n", "prot.ini:2: [step 0]: a step numbered out of order (expected [step 1]"},
      {"[protocol]\n[step 1]\nFDP = pull:3\n[step 100]\nFDP = pull:4\n",
       "prot.ini:4: [step 100]: a step numbered out of order (expected [step 2]"},
      {"[protocol]\n[step -1]\nFDP = pull:3\n", "prot.ini:2: [step -1]"},
      {"[protocol]\n[step 1]\nFDP = pull:3\n[step 2]\nED = pull:1\n[step 1]\nFDS = pull:2\n",
       "prot.ini:6: [step 1]: appears a second time (first at line 2)"},
      {"[protocol]\n[step 1]\nFDP = pull:3\nFDP = pull:4\n", "FDP is given a second time in [step 1]"},
      /* a section right after itself (inih would go on in the same section), or after an empty one */
      {"[protocol]\n[step 1]\nFDP = pull:3\n[step 1]\nED = pull:2\n",
       "prot.ini:4: [step 1]: appears a second time (first at line 2)"},
      {"[protocol]\n[step 1]\nFDP = pull:3\n[step 2]\n[step 1]\nED = pull:2\n",
       "prot.ini:5: [step 1]: appears a second time (first at line 2)"},
      {"[protocol]\n[protocol]\n[step 1]\nFDP = pull:3\n",
       "prot.ini:2: [protocol]: appears a second time (first at line 1)"},
      {"[protocol]\ncontact = glue\n[step 1]\nFDP = pull:3\n", "prot.ini:2: [protocol] contact = glue"},
      {"[protocol]\nstart = 0,45,45,300\n[step 1]\nFDP = pull:3\n", "prot.ini:2: [protocol] start:"},
  };
  for (int i = 0; i < FC_N(cases); i++) {
    snprintf(p, sizeof p, "%s/prot.ini", tmp);
    fc_write_file(p, cases[i].body);
    expect_bad("simulate --out series.csv prot.ini", cases[i].must, "series.csv");
    expect_bad("sequence --out series.csv prot.ini", cases[i].must, "series.csv");
  }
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

/* every field of a table is a finite number or empty: a missing value is an empty field */
static void test_tables_have_no_nonfinite(void **unused) {
  (void)unused;
  char buf[8192];
  /* an unreachable grid corner: the map's infeasible postures, and a validation experiment */
  assert_int_equal(run("map --mcp 0..90 --pip 0..20 --step 10 --out m1", buf, sizeof buf), 0);
  char p[600];
  snprintf(p, sizeof p, "%s/m1/grid.csv", tmp);
  assert_true(fc_exists(p));
  char cmd[800];
  snprintf(cmd, sizeof cmd, "grep -v '^#' %s/m1/grid.csv | grep -qiwE 'nan|inf|infinity'", tmp);
  assert_int_not_equal(system(cmd), 0);
  /* the table writer itself: a NaN and an infinity become empty fields, comments untouched */
  snprintf(p, sizeof p, "%s/t.csv", tmp);
  fc_out o;
  assert_int_equal(fc_out_open(&o, p), 0);
  fprintf(o.f, "# nan in a comment stays\na,b,c,d\n1,%g,\"x,nan\",%g\n%g,2,3,-nan\n", NAN, INFINITY, -INFINITY);
  assert_int_equal(fc_out_commit(&o), 0);
  FILE *f = fopen(p, "r");
  size_t k = fread(buf, 1, sizeof buf - 1, f);
  buf[k] = 0;
  fclose(f);
  assert_string_equal(buf, "# nan in a comment stays\na,b,c,d\n1,,\"x,nan\",\n,2,3,\n");
}

/* ------------------------------------------------------------------ interrupted runs */

/* start "fingercap ARGS" in tmp (SIGINT ignored first when ignore_int), signal it after
   delay_ms, wait; the exit status as from a shell (128 + signal when killed) */
static int run_and_signal(const char *args, int ignore_int, int delay_ms, int sig) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "cd %s && %s exec %s %s > /dev/null 2>&1 < /dev/null", tmp,
           ignore_int ? "trap '' INT;" : "", exe, args);
  pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
    _exit(127);
  }
  assert_true(pid > 0);
  struct timespec ts = {delay_ms / 1000, (long)(delay_ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
  kill(pid, sig);
  int st;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

/* nothing of the run is left in tmp: no DIR, no staging folder, no temporary file */
static void assert_nothing_left(const char *dir) {
  char cmd[800];
  snprintf(cmd, sizeof cmd, "ls -a %s | grep -qE '^%s$|partial|\\.tmp[0-9]'", tmp, dir);
  if (system(cmd) == 0) {
    snprintf(cmd, sizeof cmd, "ls -la %s >&2", tmp);
    int r = system(cmd);
    (void)r;
    fail_msg("the interrupted run left something behind (%s)", dir);
  }
}

static void test_interrupted_runs(void **unused) {
  (void)unused;
  /* a long reach, and the default map (its analysis file from the repository) */
  static const struct {
    const char *args, *dir;
  } runs[] = {
      {"reach --samples 200000 --threads 1 --out r1", "r1"},
      {NULL, "m2"},
  };
  char cwd[512], analysis[700];
  assert_non_null(getcwd(cwd, sizeof cwd));
  snprintf(analysis, sizeof analysis, "%s/../analysis/map_default.ini", cwd);
  static const int delays[] = {30, 250, 900};
  for (int r = 0; r < FC_N(runs); r++) {
    char args[1200];
    if (r == 1) snprintf(args, sizeof args, "run %s --out m2", analysis);
    else snprintf(args, sizeof args, "%s", runs[r].args);
    for (int d = 0; d < FC_N(delays); d++)
      for (int s = 0; s < 2; s++) {
        int sig = s ? SIGKILL : SIGINT;
        int rc = run_and_signal(args, 0, delays[d], sig);
        if (rc == 0) fail_msg("'%s' finished before it was interrupted at %d ms; make the run longer", args, delays[d]);
        assert_int_equal(rc, 128 + sig);
        /* SIGINT: the handler removed everything; SIGKILL: the staging folder is left, and is
           recognised and replaced by the next run */
        if (sig == SIGINT) assert_nothing_left(runs[r].dir);
        else {
          char p[600];
          snprintf(p, sizeof p, "%s/%s", tmp, runs[r].dir);
          assert_false(fc_exists(p)); /* no folder appears before it is complete */
        }
      }
    /* the plain rerun (no --force) works, and leaves one complete folder and nothing else */
    char buf[8192];
    char small[1200];
    if (r == 0) snprintf(small, sizeof small, "reach --samples 2000 --threads 1 --out r1");
    else snprintf(small, sizeof small, "%s", args);
    int rc = run(small, buf, sizeof buf);
    if (rc != 0) fail_msg("rerun '%s': exit %d: %s", small, rc, buf);
    char cmd[1400];
    snprintf(cmd, sizeof cmd, "ls -a %s | grep -qE 'partial|\\.tmp[0-9]'", tmp);
    assert_int_not_equal(system(cmd), 0);
    char p[700];
    snprintf(p, sizeof p, "%s/%s/.fingercap-output", tmp, runs[r].dir);
    assert_true(fc_exists(p));
    /* what it wrote names the folder, never the staging folder it was written in */
    snprintf(cmd, sizeof cmd, "grep -rq 'partial-' %s/%s", tmp, runs[r].dir);
    assert_int_not_equal(system(cmd), 0);
    /* and the next plain rerun is refused, the one with --force replaces it */
    assert_int_equal(run(small, buf, sizeof buf), 2);
    assert_non_null(strstr(buf, "pass --force"));
    snprintf(cmd, sizeof cmd, "%s --force", small);
    assert_int_equal(run(cmd, buf, sizeof buf), 0);
  }
  /* --force never replaces a folder fingercap did not write */
  char p[600], buf[8192];
  snprintf(p, sizeof p, "%s/mine", tmp);
  mkdir(p, 0777);
  snprintf(p, sizeof p, "%s/mine/notes.txt", tmp);
  fc_write_file(p, "my notes\n");
  assert_int_equal(run("reach --samples 100 --out mine --force", buf, sizeof buf), 2);
  assert_non_null(strstr(buf, "not a fingercap output folder"));
  assert_true(fc_exists(p));
}

/* a SIGINT ignored when fingercap starts (nohup, a background job) stays ignored: the run
   finishes and writes its results */
static void test_ignored_sigint(void **unused) {
  (void)unused;
  int rc = run_and_signal("reach --samples 20000 --threads 1 --out r3", 1, 200, SIGINT);
  assert_int_equal(rc, 0);
  char p[600];
  snprintf(p, sizeof p, "%s/r3/.fingercap-output", tmp);
  assert_true(fc_exists(p));
}

/* the JSON writer: separators and nesting, keys and strings escaped, a number that is not finite
   written as null (so that every output parses), the given number formats */
static void test_json_writer(void **unused) {
  (void)unused;
  char *buf = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&buf, &len);
  fc_json j;
  fc_json_begin(&j, f, 0);
  fc_json_obj(&j, NULL);
  fc_json_num(&j, "a", 1.5);
  fc_json_str(&j, "s\"k", "q\"\\\n\x01\x7f");
  fc_json_num(&j, "nan", NAN);
  fc_json_numf(&j, "inf", "%.3f", INFINITY);
  fc_json_arr(&j, "arr");
  fc_json_int(&j, NULL, 1);
  fc_json_arr(&j, NULL);
  fc_json_numf(&j, NULL, "%.2f", 2);
  fc_json_bool(&j, NULL, 0);
  fc_json_end(&j);
  fc_json_obj(&j, NULL);
  fc_json_end(&j);
  fc_json_null(&j, NULL);
  fc_json_end(&j);
  fc_json_end(&j);
  fclose(f);
  assert_string_equal(buf, "{\"a\": 1.5, \"s\\\"k\": \"q\\\"\\\\\\n\\u0001\\u007f\", \"nan\": null, \"inf\": null, "
                           "\"arr\": [1, [2.00, false], {}, null]}\n");
  free(buf);
  /* the readable form: the top level's members one a line */
  f = open_memstream(&buf, &len);
  fc_json_begin(&j, f, 1);
  fc_json_obj(&j, NULL);
  fc_json_int(&j, "x", 1);
  fc_json_obj(&j, "y");
  fc_json_int(&j, "z", 2);
  fc_json_int(&j, "w", 3);
  fc_json_end(&j);
  fc_json_end(&j);
  fclose(f);
  assert_string_equal(buf, "{\"x\": 1,\n \"y\": {\"z\": 2, \"w\": 3}}\n");
  free(buf);
}

int test_robust_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_parameter_limits), cmocka_unit_test(test_json_writer),
      cmocka_unit_test(test_long_lines),       cmocka_unit_test(test_protocol_steps),
      cmocka_unit_test(test_analysis_limits),  cmocka_unit_test(test_tables_have_no_nonfinite),
      cmocka_unit_test(test_interrupted_runs), cmocka_unit_test(test_ignored_sigint),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("robustness: bad input, tables, interrupted runs", t, setup, teardown);
}
