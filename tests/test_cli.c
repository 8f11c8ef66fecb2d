/* test_cli.c: the command line as a user meets it: every bad input exits with status 2, names
 * the place, and leaves no output file behind; results carry their provenance. */
#include "fc_test.h"

#include "fingercap.h"

#include <dirent.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static char tmp[256];
static const char *exe;

static int setup(void **st) {
  (void)st;
  return fc_cli_group_setup(tmp, sizeof tmp, "cli", &exe);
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

/* a tendon driven above its maximal force is flagged in the text, the JSON and (through the same
   helper) the sequence table and the rendered figure: ED pulled 12 mm against the stops carries
   about twice its 87.9 N; a 1 mm pull stays far below it and is not flagged */
static void test_over_fmax_flagged(void **unused) {
  (void)unused;
  char buf[16384];
  assert_int_equal(run("solve ED=pull:12", buf, sizeof buf), 0);
  assert_non_null(strstr(buf, "ABOVE MAXIMAL FORCE: ED "));
  assert_null(strstr(buf, "ABOVE MAXIMAL FORCE: FDP"));
  assert_int_equal(run("solve ED=pull:12 --json", buf, sizeof buf), 0);
  assert_non_null(strstr(buf, "\"over_fmax\": [\"ED\"]"));
  assert_int_equal(run("solve ED=pull:1", buf, sizeof buf), 0);
  assert_null(strstr(buf, "ABOVE MAXIMAL FORCE"));
  assert_int_equal(run("solve ED=pull:1 --json", buf, sizeof buf), 0);
  assert_non_null(strstr(buf, "\"over_fmax\": []"));
  fc_model m;
  load_builtin(&m, "human");
  double T[FC_MAXE] = {0};
  T[m.input_el[FC_ED]] = 88.0;
  T[m.input_el[FC_FDP]] = 143.0;
  assert_int_equal(fc_net_over_fmax(&m, T), 1u << FC_ED);
  fc_model_free(&m);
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
  /* friction asked of a set without friction values (the run would be the frictionless one) */
  expect_bad("solve --friction FDP=pull:3", "--friction: model human has no joint friction");
  expect_bad("sequence --friction data/sequence_three_pulls.ini", "--friction: model human has no joint friction");
  expect_bad("simulate --friction data/protocol_flex.ini", "--friction: model human has no joint friction");
}

/* with a set that has friction values, --friction runs */
static void test_friction_with_values(void **unused) {
  (void)unused;
  char buf[8192];
  assert_int_equal(run("sequence --model act --friction data/sequence_three_pulls.ini", buf, sizeof buf), 0);
  assert_non_null(strstr(buf, "friction on (stick-slip)"));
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
  /* params round trip through the command line: the same file but for the command it records */
  char p1[300], p2[300], cmd[2400];
  snprintf(p1, sizeof p1, "%s/p.ini", tmp);
  snprintf(p2, sizeof p2, "%s/p2.ini", tmp);
  snprintf(cmd, sizeof cmd, "%s params --model brook --out %s && %s params --model %s --out %s", exe, p1, exe, p1, p2);
  assert_int_equal(system(cmd), 0);
  assert_true(fc_file_has(p1, "# command: "));
  assert_true(fc_file_has(p1, "params --model brook --out "));
  snprintf(cmd, sizeof cmd,
           "grep -v '^# command: ' %s > %s.a && grep -v '^# command: ' %s > %s.b && diff -q %s.a %s.b > /dev/null", p1,
           p1, p2, p2, p1, p2);
  assert_int_equal(system(cmd), 0);
}

/* a reach with every tendon removed reaches the rest posture alone: its hulls have no measure, and
   the report says that the occupancy estimate (one cell per figure) measures the cells there, not
   the set, in each of its six figures; the full set's report says nothing of it. The force sets
   with every tendon removed say what they are too. */
static void test_reach_thin_set_report(void **unused) {
  (void)unused;
  char buf[1 << 14], args[600], rep[300];
  snprintf(args, sizeof args, "reach --samples 40 --without FDP,FDS,ED,LUM,DI,PI --out %s/thin", tmp);
  assert_int_equal(run(args, buf, sizeof buf), 0);
  snprintf(rep, sizeof rep, "%s/thin/report.md", tmp);
  assert_true(fc_file_has(rep, "| (MCP, PIP, DIP) volume | 0 deg^3 | 125 deg^3 (5 deg) |"));
  assert_true(fc_file_has(
      rep, "so the set is thinner than a cell, for: (MCP, PIP, DIP) volume, (PIP, DIP) area, (MCP, PIP) area, "
           "(ab, MCP) area, fingertip workspace volume, fingertip sagittal area; there the hull"));
  snprintf(args, sizeof args, "reach --samples 400 --out %s/full", tmp);
  assert_int_equal(run(args, buf, sizeof buf), 0);
  snprintf(rep, sizeof rep, "%s/full/report.md", tmp);
  assert_true(fc_file_has(rep, "over-counts a set thinner than a cell"));
  assert_false(fc_file_has(rep, "so the set is thinner than a cell"));
  /* the force sets with every tendon removed: the static set is empty (no tension balances the
     torques) and says so, and both the zonotope and the full model's set are without volume */
  snprintf(args, sizeof args, "forces --posture flexed --samples 10 --without FDP,FDS,ED,LUM,DI,PI --out %s/fthin",
           tmp);
  assert_int_equal(run(args, buf, sizeof buf), 0);
  snprintf(rep, sizeof rep, "%s/fthin/report.md", tmp);
  assert_true(fc_file_has(rep, "| dimension | 0 | empty (no tension of the box balances the torques) |"));
  assert_true(fc_file_has(rep, "volume 0 N^3, and the zonotope is flat too (dimension 0): neither set has a volume "
                               "here (0 tendons of the box have room to vary)"));
}

/* the public API's typed solve gives the JSON call's numbers (angles, tensions, slack, excursions,
   the tip force with contact) and the same refusals */
static void test_api_typed_solve(void **unused) {
  (void)unused;
  char err[1500];
  fingercap_ctx *c = fingercap_open("human", NULL, err, sizeof err);
  assert_non_null(c);
  const char *k[] = {"from", "FDP", "ED", "contact"}, *v[] = {"flexed", "weight:10", "weight:5", "pin"};
  for (int withc = 0; withc < 2; withc++) {
    int n = withc ? 4 : 3;
    char *json = NULL;
    assert_int_equal(fingercap_call(c, "solve", n, k, v, &json), FINGERCAP_OK);
    fingercap_state st;
    assert_int_equal(fingercap_solve(c, n, k, v, &st, err, sizeof err), FINGERCAP_OK);
    assert_true(st.converged);
    assert_string_equal(st.status, "converged");
    static const char *jn[4] = {"ab", "mcp", "pip", "dip"};
    const char *q = strstr(json, "\"q_deg\"");
    assert_non_null(q);
    for (int j = 0; j < 4; j++) {
      char key[16];
      snprintf(key, sizeof key, "\"%s\": ", jn[j]);
      const char *p = strstr(q, key);
      assert_non_null(p);
      assert_float_equal(st.q_deg[j], atof(p + strlen(key)), 1e-8);
    }
    const char *t = strstr(json, "\"tension_N\"");
    assert_non_null(t);
    assert_true(st.nelements > 6 && st.ntendons == 6);
    for (int e = 0; e < st.nelements; e++) {
      char key[40];
      snprintf(key, sizeof key, "\"%s\": ", st.element[e]);
      const char *p = strstr(t, key);
      assert_non_null(p);
      assert_float_equal(st.tension_N[e], atof(p + strlen(key)), 1e-7 * (1 + fabs(st.tension_N[e])));
      assert_true(st.slack_mm[e] >= 0);
    }
    assert_int_equal(st.contact, withc);
    if (withc)
      assert_true(sqrt(st.tip_force_N[0] * st.tip_force_N[0] + st.tip_force_N[1] * st.tip_force_N[1] +
                       st.tip_force_N[2] * st.tip_force_N[2]) > 0.1);
    fingercap_free(json);
  }
  /* refusals: an unknown tendon, a file path as a posture */
  const char *bk[] = {"XYZ"}, *bv[] = {"weight:1"};
  fingercap_state st;
  assert_int_equal(fingercap_solve(c, 1, bk, bv, &st, err, sizeof err), FINGERCAP_EBADINPUT);
  assert_non_null(strstr(err, "XYZ"));
  const char *pk[] = {"from"}, *pv[] = {"/etc/passwd"};
  assert_int_equal(fingercap_solve(c, 1, pk, pv, &st, err, sizeof err), FINGERCAP_EBADINPUT);
  assert_int_equal(fingercap_solve(c, 1, NULL, pv, &st, err, sizeof err), FINGERCAP_EINVAL);
  fingercap_close(c);
}

/* the batched solve: each row the typed solve's answer to the bit (weights as weight:W, NAN soft),
   the same on 1 and 2 threads, every row flagged converged; bad arguments refused with the row
   and tendon */
static void test_api_solve_many(void **unused) {
  (void)unused;
  char err[1500];
  fingercap_ctx *c = fingercap_open("human", NULL, err, sizeof err);
  assert_non_null(c);
  enum { N = 40, NT = 6 };
  double w[N * NT], q1[N * 4], q2[N * 4], tip[N * 3];
  int conv[N];
  for (int i = 0; i < N; i++)
    for (int t = 0; t < NT; t++) /* FDP and ED loaded, FDS now and then, the intrinsics soft */
      w[i * NT + t] = t == FC_FDP ? 1 + i : t == FC_ED ? 0.5 * (i % 7) : t == FC_FDS && i % 3 == 0 ? 2.0 : NAN;
  assert_int_equal(fingercap_solve_many(c, NULL, "flexed", N, NT, w, 1, q1, tip, conv, err, sizeof err), FINGERCAP_OK);
  assert_int_equal(fingercap_solve_many(c, NULL, "flexed", N, NT, w, 2, q2, NULL, NULL, err, sizeof err), FINGERCAP_OK);
  assert_memory_equal(q1, q2, sizeof q1);
  static const char *const tn[NT] = {"FDP", "FDS", "ED", "LUM", "DI", "PI"};
  for (int i = 0; i < N; i += 7) {
    const char *k[1 + NT], *v[1 + NT];
    char spec[NT][32];
    int n = 0;
    k[n] = "from";
    v[n++] = "flexed";
    for (int t = 0; t < NT; t++)
      if (!isnan(w[i * NT + t])) {
        snprintf(spec[t], sizeof spec[t], "weight:%.17g", w[i * NT + t]);
        k[n] = tn[t];
        v[n++] = spec[t];
      }
    fingercap_state st;
    assert_int_equal(fingercap_solve(c, n, k, v, &st, err, sizeof err), FINGERCAP_OK);
    for (int j = 0; j < 4; j++) assert_true(st.q_deg[j] == q1[i * 4 + j]);
    for (int a = 0; a < 3; a++) assert_true(st.tip_mm[a] == tip[i * 3 + a]);
    assert_true(conv[i]);
  }
  /* refusals */
  assert_int_equal(fingercap_solve_many(c, NULL, NULL, N, 5, w, 1, q1, NULL, NULL, err, sizeof err),
                   FINGERCAP_EBADINPUT);
  assert_non_null(strstr(err, "has 6 tendons"));
  w[3 * NT + FC_ED] = -1;
  assert_int_equal(fingercap_solve_many(c, NULL, NULL, N, NT, w, 1, q1, NULL, NULL, err, sizeof err),
                   FINGERCAP_EBADINPUT);
  assert_non_null(strstr(err, "row 3, tendon ED"));
  assert_int_equal(fingercap_solve_many(c, NULL, "/etc/passwd", 1, NT, w, 1, q1, NULL, NULL, err, sizeof err),
                   FINGERCAP_EBADINPUT);
  assert_int_equal(fingercap_solve_many(c, "nosuchmodel", NULL, 1, NT, w, 1, q1, NULL, NULL, err, sizeof err),
                   FINGERCAP_EBADINPUT);
  assert_int_equal(fingercap_solve_many(c, NULL, NULL, 1, NT, NULL, 1, q1, NULL, NULL, err, sizeof err),
                   FINGERCAP_EINVAL);
  fingercap_close(c);
}

/* fingercap run takes every file of analysis/, whatever its kind (analysis, design, population, fit,
   timed protocol, sequence), and writes its results (a complete folder, or a table); a file of another
   kind than a command takes is refused with the command that takes it */
static void test_run_every_example(void **unused) {
  (void)unused;
  DIR *d = opendir("../analysis");
  assert_non_null(d);
  struct dirent *e;
  int nrun = 0;
  char buf[8192];
  while ((e = readdir(d))) {
    size_t l = strlen(e->d_name);
    if (l < 5 || strcmp(e->d_name + l - 4, ".ini")) continue;
    char path[600], out[700], args[1600];
    snprintf(path, sizeof path, "../analysis/%s", e->d_name);
    snprintf(out, sizeof out, "%s/run_%.*s", tmp, (int)(l - 4), e->d_name);
    /* the default map's grid is coarser here (its 5 deg grid takes 20 s) */
    snprintf(args, sizeof args, "run %s --out %s%s", path, out, fc_file_has(path, "type = map") ? " --step 30" : "");
    if (run(args, buf, sizeof buf) != 0) fail_msg("'%s' failed: %s", args, buf);
    /* an analysis's headline numbers come before where its results are */
    static const char *const head[][2] = {{"type = forces", "strict maxima, static set exact"},
                                          {"type = reach", "  joint ranges (deg): ab "},
                                          {"type = coupling", "  DIP:PIP slope of the flexion: nominal "},
                                          {"type = map", "  largest palmar "},
                                          {"type = fit", "  RMS scaled residual: training "}};
    for (int h = 0; h < FC_N(head); h++) {
      if (!fc_file_has(path, head[h][0])) continue;
      const char *at = strstr(buf, head[h][1]), *res = strstr(buf, "results in ");
      if (!res) res = strstr(buf, "report in ");
      if (!at || !res || at > res) fail_msg("'%s': no headline '%s' before its results: %s", args, head[h][1], buf);
    }
    char mark[800];
    snprintf(mark, sizeof mark, "%s/.fingercap-output", out);
    struct stat st;
    if (!fc_exists(mark) && !(stat(out, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 100))
      fail_msg("'%s' wrote neither a complete folder nor a table", args);
    nrun++;
  }
  closedir(d);
  assert_true(nrun >= 20);
  expect_bad("design ../analysis/population_default.ini",
             "is a population file, not a design file; run it with: fingercap population");
  expect_bad("run ../postures/flexed.ini", "is a posture file, not an analysis file; run it with: fingercap forces");
  expect_bad("simulate ../analysis/design_key_pinch.ini",
             "is a design file, not a protocol file; run it with: fingercap design");
  expect_bad("validate ../analysis/flex_extend.ini", "is a timed protocol file, not an analysis file");
}

/* help from the option tables: fingercap --help lists every command; each command's --help lists each
   of its options with what it does (a description line under every option line), the defaults of its
   table's rows (forces: --samples 1000, map: --step 5), and an example; an unknown option points to the
   command's help; the manual has a section per command with the same options */
static void test_help_from_tables(void **unused) {
  (void)unused;
  static char buf[1 << 16], man[1 << 18];
  assert_int_equal(run("--help", buf, sizeof buf), 0);
  char cmds[32][32];
  int nc = 0;
  for (char *l = buf; l && *l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : NULL)
    if (!strncmp(l, "  fingercap ", 12) && l[12] != '-' && nc < 32) sscanf(l + 12, "%31s", cmds[nc++]);
  assert_true(nc >= 16);
  assert_int_equal(run("--manual", man, sizeof man), 0);
  for (int c = 0; c < nc; c++) {
    char args[128];
    snprintf(args, sizeof args, "%.31s --help", cmds[c]);
    if (run(args, buf, sizeof buf) != 0) fail_msg("'%s' failed: %s", args, buf);
    char head[128];
    snprintf(head, sizeof head, "fingercap %.31s: ", cmds[c]);
    if (strncmp(buf, head, strlen(head))) fail_msg("'%s' does not start with its summary: %.200s", args, buf);
    if (!strstr(buf, "\nexample:\n  fingercap ")) fail_msg("'%s' has no example", args);
    char sec[128];
    snprintf(sec, sizeof sec, "\n.SS %.31s\n", cmds[c]);
    const char *in_man = strstr(man, sec);
    if (!in_man) fail_msg("the manual has no section for %s", cmds[c]);
    const char *next = strstr(in_man + 1, "\n.SS ");
    int nopt = 0;
    for (char *l = buf; l && *l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : NULL) {
      if (strncmp(l, "  --", 4)) continue;
      nopt++;
      char *nl = strchr(l, '\n');
      assert_non_null(nl);
      if (strncmp(nl + 1, "      ", 6) || nl[7] == ' ' || nl[7] == '\n')
        fail_msg("'%s': option %.*s has no description", args, (int)(nl - l), l);
      /* the same option in the manual's section, as roff (--out as \-\-out) */
      char opt[64], roff[160] = ".B ";
      sscanf(l + 2, "%63s", opt);
      size_t k = 3;
      for (char *p = opt; *p && k + 3 < sizeof roff; p++) {
        if (*p == '-') roff[k++] = '\\';
        roff[k++] = *p;
      }
      roff[k] = 0;
      const char *at = strstr(in_man, roff);
      if (!at || (next && at > next)) fail_msg("the manual's %s section lacks %s", cmds[c], opt);
    }
    if (nopt < 2) fail_msg("'%s' lists %d options", args, nopt);
  }
  assert_int_equal(run("forces --help", buf, sizeof buf), 0);
  assert_non_null(strstr(buf, "  --samples N\n      tension samples of the full model's force set"));
  assert_non_null(strstr(buf, "default 1000"));
  assert_non_null(strstr(buf, "  --without T,...\n"));
  assert_int_equal(run("map --help", buf, sizeof buf), 0);
  assert_non_null(strstr(buf, "a grid step of 0.5..60 degrees; default 5"));
  expect_bad("forces --posture flexed --bogus 1", "fingercap forces --help lists the options");
}

int test_cli_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_bad_input_exit_2),         cmocka_unit_test(test_over_fmax_flagged),
      cmocka_unit_test(test_friction_with_values),     cmocka_unit_test(test_api_typed_solve),
      cmocka_unit_test(test_api_solve_many),           cmocka_unit_test(test_no_partial_output),
      cmocka_unit_test(test_outputs_carry_provenance), cmocka_unit_test(test_reach_thin_set_report),
      cmocka_unit_test(test_help_from_tables),         cmocka_unit_test(test_run_every_example),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("command line", t, setup, teardown);
}
