/* test_cli.c: the command line as a user meets it: every bad input exits with status 2, names
 * the place, and leaves no output file behind; results carry their provenance. */
#include "fc_test.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char tmp[256];
static const char *exe;

static int setup(void **st) {
  (void)st;
  if (!(exe = fc_test_exe())) return -1;
  return fc_scratch_make(tmp, sizeof tmp, "cli");
}
static int teardown(void **st) {
  (void)st;
  return fc_scratch_remove(tmp);
}

/* run "fingercap ARGS", capture stdout+stderr into buf; returns the exit status */
static int run(const char *args, char *buf, size_t n) {
  char out[300];
  snprintf(out, sizeof out, "%s/out.txt", tmp);
  return fc_run_capture(exe, NULL, args, out, buf, n);
}


static void expect_bad(const char *args, const char *must) {
  char buf[8192];
  int rc = run(args, buf, sizeof buf);
  if (rc != 2) fail_msg("'%s': exit %d, expected 2; output: %s", args, rc, buf);
  if (!strstr(buf, must)) fail_msg("'%s': message '%s' does not contain '%s'", args, buf, must);
}

static void test_bad_input_exit_2(void **unused) {
  (void)unused;
  expect_bad("solve FPL=pull:1", "unknown tendon 'FPL'");
  expect_bad("solve FDP=pull:abc", "expected pull:MM");
  expect_bad("solve FDP=weight:-3", "tension >= 0");
  expect_bad("solve FDP=pull:nan", "finite");
  expect_bad("solve FDP", "expected TENDON=SPEC");
  expect_bad("solve --bogus FDP=pull:1", "unknown option --bogus");
  expect_bad("solve --model data/does_not_exist.ini", "cannot open");
  expect_bad("solve --model data/bad_syntax.ini", "data/bad_syntax.ini:3:");
  expect_bad("solve --lock 0,45,45,200", "dip = 200 deg: outside -10..90 deg");
  expect_bad("solve --from data/bad_posture.ini", "data/bad_posture.ini:5: pip_deg = 130");
  expect_bad("solve --lock no_such_posture", "cannot open");
  expect_bad("solve --contact glue", "expected weld, pin or plane");
  expect_bad("solve --contact plane:0,0,0", "must not be zero");
  expect_bad("solve --kenv -5 --contact pin", "--kenv -5");
  expect_bad("frobnicate", "unknown command");
  expect_bad("simulate --integrator euler data/protocol_flex.ini", "expected rk4 or bdf");
  expect_bad("params --model humanoid", "not a built-in set");
}

static void test_no_partial_output(void **unused) {
  (void)unused;
  char args[600], out[300];
  snprintf(out, sizeof out, "%s/series.csv", tmp);
  snprintf(args, sizeof args, "simulate --out %s data/bad_protocol.ini", out);
  expect_bad(args, "data/bad_protocol.ini:5: [step 1] FPL = pull:3: unknown key");
  assert_false(fc_exists(out));
  snprintf(args, sizeof args, "sequence --out %s data/bad_protocol.ini", out);
  expect_bad(args, "bad_protocol.ini:5:");
  assert_false(fc_exists(out));
  snprintf(args, sizeof args, "simulate --out %s --model data/bad_syntax.ini data/protocol_flex.ini", out);
  expect_bad(args, "bad_syntax.ini:3:");
  assert_false(fc_exists(out));
  /* no temporary files left either */
  char cmd[400];
  snprintf(cmd, sizeof cmd, "ls %s | grep -c tmp > /dev/null", tmp);
  assert_int_not_equal(system(cmd), 0);
}

static void test_outputs_carry_provenance(void **unused) {
  (void)unused;
  char buf[1 << 16], args[600], out[300];
  assert_int_equal(run("solve --json FDP=pull:5 ED=soft", buf, sizeof buf), 0);
  assert_non_null(strstr(buf, "\"converged\": true"));
  assert_non_null(strstr(buf, "\"q_deg\": {\"ab\""));
  assert_non_null(strstr(buf, "\"tension_N\": {\"P\""));
  assert_non_null(strstr(buf, "\"params_checksum\": \"fnv1a64:"));
  assert_non_null(strstr(buf, "\"command\": \""));
  snprintf(out, sizeof out, "%s/series.csv", tmp);
  snprintf(args, sizeof args, "sequence --out %s data/sequence_three_pulls.ini", out);
  assert_int_equal(run(args, buf, sizeof buf), 0);
  FILE *f = fopen(out, "r");
  assert_non_null(f);
  size_t k = fread(buf, 1, sizeof buf - 1, f);
  buf[k] = 0;
  fclose(f);
  assert_non_null(strstr(buf, "# fingercap " FC_VERSION " | model human | params fnv1a64:"));
  assert_non_null(strstr(buf, "| seed 0"));
  assert_non_null(strstr(buf, "# command: "));
  assert_non_null(strstr(buf, "step,FDP,FDS,ED,LUM,DI,PI,ab_deg,mcp_deg,pip_deg,dip_deg"));
  /* params round trip through the command line */
  char p1[300], cmd[2000];
  snprintf(p1, sizeof p1, "%s/p.ini", tmp);
  snprintf(cmd, sizeof cmd, "%s params --model brook > %s && %s params --model %s | diff -q - %s > /dev/null", exe, p1, exe, p1, p1);
  assert_int_equal(system(cmd), 0);
}

int test_cli_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_bad_input_exit_2),
      cmocka_unit_test(test_no_partial_output),
      cmocka_unit_test(test_outputs_carry_provenance),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("command line", t, setup, teardown);
}
