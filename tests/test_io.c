/* test_io.c: what fingercap writes (src/core/fc_io.c, fc_json.c): a table holds no non-finite
 * number, the JSON writer escapes and nests, and a run interrupted at any moment (SIGINT or SIGKILL)
 * leaves nothing that blocks the plain rerun, while a SIGINT ignored at start-up stays ignored. */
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
  return fc_cli_group_setup(tmp, sizeof tmp, "io", &exe);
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

/* on a terminal (a pseudo-terminal by script(1)), every bar says what it is doing: a validation's parts
   on one line each under "validate: EXPERIMENT i/n" (not a bar per sequence), and a run is never silent
   after its bar's end (the writing phase says so) */
static void test_progress_bars_named(void **unused) {
  (void)unused;
  if (system("command -v script > /dev/null 2>&1")) {
    skip(); /* util-linux's script: Debian's bsdutils, always there */
  }
  char cmd[3000], p[600], cwd[600];
  assert_non_null(getcwd(cwd, sizeof cwd));
  snprintf(p, sizeof p, "%s/pty.txt", tmp);
  snprintf(cmd, sizeof cmd,
           "cd %s && script -qec \"%s validate --quick --out v2 %s/../analysis/validate_1_extensor.ini "
           "%s/../analysis/validate_2_coupling.ini\" /dev/null > %s",
           tmp, exe, cwd, cwd, p);
  assert_int_equal(system(cmd), 0);
  FILE *f = fopen(p, "rb");
  assert_non_null(f);
  static char text[1 << 16];
  size_t k = fread(text, 1, sizeof text - 1, f);
  text[k] = 0;
  fclose(f);
  int lines = 0, named = 0;
  for (char *l = strtok(text, "\n"); l; l = strtok(NULL, "\n")) {
    char *last = l, *r; /* what the line shows last: after its final carriage return */
    while ((r = strchr(last, '\r')) && r[1]) last = r + 1;
    if (!*last || *last == '\r') continue;
    lines++;
    if (!strncmp(last, "validate: ", 10) || !strncmp(last, "report in ", 10)) named++;
    else fail_msg("a progress line that does not say what it is doing: '%s'", last);
  }
  assert_true(lines >= 3 && lines <= 5); /* two experiments, the writing, the report's path */
  assert_int_equal(named, lines);
  snprintf(cmd, sizeof cmd, "cd %s && script -qec \"%s reach --samples 3000 --threads 1 --out r9\" /dev/null > %s", tmp,
           exe, p);
  assert_int_equal(system(cmd), 0);
  assert_true(fc_file_has(p, "reach: writing the tables and figures"));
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
    /* a SIGINT ignored by whatever started the tests (nohup, a background job) would be inherited, and a
       shell cannot trap a signal ignored at its start: the run starts with the default disposition */
    if (!ignore_int) signal(SIGINT, SIG_DFL);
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

/* SIGINT or SIGTERM at any moment of a long run, its writing phase included, ends it within a second,
   killed by that signal, with nothing left behind: the cleanup runs in a thread of its own, never in a
   handler (one that took malloc's lock or forked could hang for ever when the signal landed in malloc) */
static void test_signals_end_promptly(void **unused) {
  (void)unused;
  srand((unsigned)time(NULL) ^ (unsigned)getpid());
  /* FC_SIGNAL_RUNS=200 for the long form (about two minutes) */
  const int runs = getenv("FC_SIGNAL_RUNS") ? atoi(getenv("FC_SIGNAL_RUNS")) : 16;
  for (int r = 0; r < runs; r++) {
    const int sig = r % 2 ? SIGTERM : SIGINT, delay = 20 + rand() % 1100;
    char cmd[1200];
    snprintf(cmd, sizeof cmd,
             "cd %s && exec %s reach --samples 100000 --threads 1 --out s%d > /dev/null 2>&1 < /dev/null", tmp, exe, r);
    pid_t pid = fork();
    if (pid == 0) {
      setpgid(0, 0);
      signal(SIGINT, SIG_DFL);
      execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
      _exit(127);
    }
    assert_true(pid > 0);
    struct timespec ts = {delay / 1000, (long)(delay % 1000) * 1000000L};
    nanosleep(&ts, NULL);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    kill(pid, sig);
    int st = 0, done = 0;
    double waited = 0;
    while (waited < 10) {
      if (waitpid(pid, &st, WNOHANG) == pid) {
        done = 1;
        break;
      }
      struct timespec tick = {0, 5000000L};
      nanosleep(&tick, NULL);
      clock_gettime(CLOCK_MONOTONIC, &t1);
      waited = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    }
    if (!done) {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
      fail_msg("run %d: still alive %.1f s after signal %d at %d ms", r, waited, sig, delay);
    }
    if (WIFEXITED(st) && WEXITSTATUS(st) == 0) continue; /* it finished before the signal */
    if (waited > 1.0) fail_msg("run %d: %.2f s from signal %d (at %d ms) to its end", r, waited, sig, delay);
    if (!WIFSIGNALED(st) || WTERMSIG(st) != sig) fail_msg("run %d: ended with status %d, not of signal %d", r, st, sig);
    char dir[24];
    snprintf(dir, sizeof dir, "s%d", r);
    assert_nothing_left(dir);
  }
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

int test_io_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_json_writer),          cmocka_unit_test(test_tables_have_no_nonfinite),
      cmocka_unit_test(test_interrupted_runs),     cmocka_unit_test(test_ignored_sigint),
      cmocka_unit_test(test_signals_end_promptly), cmocka_unit_test(test_progress_bars_named),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("outputs: tables, JSON, interrupted runs", t, setup, teardown);
}
