/* test_io.c: what fingercap writes (src/core/fc_io.c, fc_json.c): a table holds no non-finite
 * number, the JSON writer escapes and nests, and a run interrupted at any moment (SIGINT or SIGKILL)
 * leaves nothing that blocks the plain rerun, while a SIGINT ignored at start-up stays ignored. */
#include "fc_test.h"

#include "fc_io.h"
#include "fc_json.h"
#include "fc_num.h"

#include <dirent.h>
#include <math.h>
#include <stdint.h>
#include <signal.h>
#include <sys/stat.h>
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
  /* a table of more than 16384 rows shows how far its writing is */
  snprintf(cmd, sizeof cmd, "cd %s && script -qec \"%s reach --samples 40000 --threads 2 --out r10\" /dev/null > %s",
           tmp, exe, p);
  assert_int_equal(system(cmd), 0);
  assert_true(fc_file_has(p, "reach: writing samples.csv"));
  assert_true(fc_file_has(p, "reach: writing samples.csv [##############################] 100% 40000/40000"));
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

/* the number formatter is printf's "%.*g" and "%.*f" byte for byte: random bit patterns, dyadic values,
   decimal ones, exact ties (d.5 times a power of ten: glibc rounds them to even), powers of ten
   and their neighbours, the fast path's range edges, for every precision 0..12 */
static uint64_t num_rng = 88172645463325252ULL;
static uint64_t num_rnd(void) {
  num_rng ^= num_rng << 13;
  num_rng ^= num_rng >> 7;
  num_rng ^= num_rng << 17;
  return num_rng;
}
static void test_num_matches_printf(void **unused) {
  (void)unused;
  long n = 0, bad = 0;
  char a[64], b[64];
  double edges[] = {0,           -0.0,        1,           0.5,    0.125,   0.25, 2.5,
                    123456789.5, 123456788.5, 999999999.5, 1e-10,  9.9e-11, 1e15, 999999999999999.9,
                    0.0001,      0.00001,     9.9999e-5,   123456, 1e6,     1e9,  1e10,
                    0.1,         0.2,         1.0 / 3,     -7.25,  99999.95};
  for (int i = 0; i < 150000 + (int)(sizeof edges / sizeof *edges); i++) {
    double v;
    const int kind = i % 5;
    if (i >= 150000) v = edges[i - 150000];
    else if (kind == 0) {
      uint64_t r = num_rnd();
      memcpy(&v, &r, sizeof v);
      if (!isfinite(v)) continue;
    } else if (kind == 1) v = ldexp((double)(num_rnd() >> 11), -(int)(num_rnd() % 80)) * (num_rnd() & 1 ? 1 : -1);
    else if (kind == 2) v = (double)(num_rnd() % 2000000000) / 1000.0;
    else if (kind == 3) v = pow(10.0, (double)((int)(num_rnd() % 30) - 12)) * (1 + (double)(num_rnd() % 1000) / 1000.0);
    else v = ((double)(num_rnd() % 1000000000) + 0.5) * pow(10.0, (double)((int)(num_rnd() % 20) - 10));
    for (int d = 0; d < 3; d++) {
      const double w = d == 0 ? v : nextafter(v, d == 1 ? 1e300 : -1e300);
      for (int p = 0; p <= 12; p++) {
        fc_num_g(a, sizeof a, w, p);
        snprintf(b, sizeof b, "%.*g", p ? p : 1, w);
        if (strcmp(a, b)) {
          if (bad < 10) fprintf(stderr, "    %.17g at %d: %s, printf %s\n", w, p, a, b);
          bad++;
        }
        n++;
        if (p > 9) continue;
        fc_num_f(a, sizeof a, w, p); /* and as %.Nf */
        snprintf(b, sizeof b, "%.*f", p, w);
        if (strcmp(a, b)) {
          if (bad < 10) fprintf(stderr, "    %.17g as %%.%df: %s, printf %s\n", w, p, a, b);
          bad++;
        }
        n++;
      }
    }
  }
  fprintf(stderr, "    %ld numbers compared with printf, %ld differ\n", n, bad);
  assert_int_equal(bad, 0);
  assert_int_equal(fc_num_g_format("%.9g"), 9);
  assert_int_equal(fc_num_g_format("%g"), 6);
  assert_int_equal(fc_num_g_format("%.4f"), -1);
  assert_int_equal(fc_num_g_format("%.9gx"), -1);
  char *mb = NULL;
  size_t ml = 0;
  FILE *mf = open_memstream(&mb, &ml);
  fc_num_put(mf, "%.6f", -0.0000004);
  fc_num_put(mf, " %.9g", 123456789.5);
  fc_num_put(mf, " %5.2f", 3.14159); /* another format: fprintf's */
  fclose(mf);
  assert_string_equal(mb, "-0.000000 123456790  3.14");
  free(mb);
}

/* ------------------------------------------------------------ the bad-input matrix */

/* the kinds of file fingercap reads; each needs cases in tests/data/bad_inputs.txt (the INI ones
   a valid file too, from which the INI layer's rules are checked on that kind's reader) */
static const char *const KINDS[] = {"posture",  "params", "analysis",   "bounds", "simulate",
                                    "sequence", "design", "population", "fit",    "fitcsv"};
#define MAXF 3
typedef struct {
  char kind[32], args[400], expect[300];
  int valid, nfile;
  char name[MAXF][64];
  char *text[MAXF];
} mcase;

static int matrix_failures;

static int count_entries(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return -1;
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n;
}

static char *slurp(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  if (b && fread(b, 1, (size_t)n, f) != (size_t)n) n = 0;
  if (b) b[n] = 0;
  fclose(f);
  return b;
}

static void subst(char *out, size_t n, const char *s, const char *file) {
  size_t k = 0;
  for (; *s && k + 1 < n; s++) {
    if (!strncmp(s, "FILE", 4)) {
      k += (size_t)snprintf(out + k, n - k, "%s", file);
      s += 3;
      if (k >= n) k = n - 1;
    } else out[k++] = *s;
  }
  out[k] = 0;
}

/* the case's files written into a fresh folder, fingercap run there: its exit and message */
static int run_case(const mcase *c, const char *main_text, int idx, const char *tag, char *msg, size_t msgsz,
                    int *made) {
  char dir[400], path[600], args[800], out[600];
  snprintf(dir, sizeof dir, "%s/matrix_%d_%s", tmp, idx, tag);
  fc_rmdir(dir);
  assert_int_equal(mkdir(dir, 0755), 0);
  const char *fname = "bad.ini";
  for (int f = 0; f < c->nfile; f++) {
    snprintf(path, sizeof path, "%s/%s", dir, f ? c->name[f] : fname);
    fc_write_file(path, f ? c->text[f] : main_text);
  }
  subst(args, sizeof args, c->args, fname);
  snprintf(out, sizeof out, "%s.out", dir);
  int rc = fc_run_capture(exe, dir, args, out, msg, msgsz);
  *made = count_entries(dir) - c->nfile;
  return rc;
}

static void expect_refused(const mcase *c, const char *text, int idx, const char *tag, const char *expect) {
  char msg[8192], want[400];
  int made;
  int rc = run_case(c, text, idx, tag, msg, sizeof msg, &made);
  subst(want, sizeof want, expect, "bad.ini");
  if (rc != 2 || !strstr(msg, want)) {
    fprintf(stderr, "matrix case %d (%s, %s) '%s': exit %d, expected 2 with \"%s\"; said: %s\n", idx, c->kind, tag,
            c->args, rc, want, msg);
    matrix_failures++;
  } else if (made != 0) {
    fprintf(stderr, "matrix case %d (%s, %s) '%s': refused, but wrote %d files\n", idx, c->kind, tag, c->args, made);
    matrix_failures++;
  }
}

/* the rules every INI reader applies, on a valid file of the kind */
static void derived_cases(const mcase *c, int idx) {
  const char *t = c->text[0];
  size_t n = strlen(t);
  char *v = malloc(n + 2000);
  assert_non_null(v);
  /* the first section header, repeated right after itself */
  const char *h = t[0] == '[' ? t : strstr(t, "\n[");
  assert_non_null(h);
  if (*h == '\n') h++;
  const char *he = strchr(h, '\n');
  int hline = 1;
  for (const char *q = t; q < h; q++) hline += *q == '\n';
  snprintf(v, n + 2000, "%.*s%.*s%s", (int)(he + 1 - t), t, (int)(he + 1 - h), h, he + 1);
  char want[300];
  snprintf(want, sizeof want, "FILE:%d: [", hline + 1);
  expect_refused(c, v, idx, "repeated", want);
  expect_refused(c, v, idx, "repeated", "appears a second time");
  /* a 1001-character line */
  snprintf(v, n + 2000, "# %0999d\n%s", 0, t);
  expect_refused(c, v, idx, "long", "FILE:1: the line is 1001 characters long");
  /* a key the kind does not have, in its first section */
  snprintf(v, n + 2000, "%.*sno_such_key = 1\n%s", (int)(he + 1 - t), t, he + 1);
  snprintf(want, sizeof want, "FILE:%d:", hline + 1);
  expect_refused(c, v, idx, "unknown", want);
  expect_refused(c, v, idx, "unknown", "no_such_key");
  /* a hexadecimal number for the first decimal value */
  int line = 1;
  for (const char *q = t; *q; line++) {
    const char *e = strchr(q, '\n');
    if (!e) break;
    const char *eq = memchr(q, '=', (size_t)(e - q));
    if (eq && q[0] != '#' && q[0] != ';') {
      const char *w = eq + 1;
      while (*w == ' ') w++;
      char *end;
      strtod(w, &end);
      if (end > w && (*end == '\n' || *end == ' ' || *end == '#')) {
        snprintf(v, n + 2000, "%.*s0x1p2%s", (int)(w - t), t, end);
        snprintf(want, sizeof want, "FILE:%d:", line);
        expect_refused(c, v, idx, "hex", want);
        break;
      }
    }
    q = e + 1;
  }
  free(v);
}

/* a full disk (a file-size limit of 0 or 8 kB, SIGXFSZ ignored: every write past it fails as on a
   full disk): every command exits 4 (I/O) and names the write, and leaves nothing (no staged
   folder, no population checkpoint: its parts would keep the disk full) */
static void test_full_disk(void **unused) {
  (void)unused;
  static const struct {
    const char *args;
    int kb;
  } runs[] = {
      {"solve FDP=weight:5 --out s.csv", 0},
      {"params --out p.ini", 0},
      {"sequence ../../tests/data/sequence_three_pulls.ini --out q", 0},
      {"simulate ../../analysis/flex_extend.ini --out sim", 8},
      {"design ../../analysis/design_key_pinch.ini --out d", 0},
      {"reach --samples 2000 --out r", 8},
      {"reach --samples 20000 --table hdf5 --out rh", 100},
      {"map --out m", 8},
      {"forces --posture flexed --out f", 8},
      {"coupling --out c", 8},
      {"population ../../analysis/population_default.ini --out pop", 8},
  };
  char dir[400], repo[4096];
  assert_non_null(realpath("..", repo));
  snprintf(dir, sizeof dir, "%s/full_disk", tmp);
  for (size_t i = 0; i < sizeof runs / sizeof *runs; i++) {
    fc_rmdir(dir);
    assert_int_equal(mkdir(dir, 0755), 0);
    char args[600], sh[6000], out[500];
    snprintf(args, sizeof args, "%s", runs[i].args);
    for (char *r; (r = strstr(args, "../../"));) { /* the repository's files by absolute path */
      char rest[600];
      snprintf(rest, sizeof rest, "%s", r + 6);
      snprintf(r, sizeof args - (size_t)(r - args), "%s/%s", repo, rest);
    }
    snprintf(out, sizeof out, "%s.out", dir);
    /* the messages through a pipe (a file would be cut by the limit too); the exit status fingercap's */
    snprintf(sh, sizeof sh,
             "bash -o pipefail -c 'cd %s && (trap \"\" XFSZ; ulimit -f %d; exec %s %s) 2>&1 < /dev/null | cat > %s'",
             dir, runs[i].kb, exe, args, out);
    int rc = system(sh);
    const int status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    char *msg = slurp(out);
    if (status != 4) fail_msg("'%s' on a full disk: exit %d, expected 4 (I/O); said: %s", runs[i].args, status, msg);
    if (!msg || !(strstr(msg, "write failed") || strstr(msg, "cannot write")))
      fail_msg("'%s' on a full disk: the message does not name the write: %s", runs[i].args, msg ? msg : "");
    free(msg);
    if (count_entries(dir) != 0) {
      snprintf(sh, sizeof sh, "ls -la %s >&2", dir);
      rc = system(sh);
      fail_msg("'%s' on a full disk left files behind (above)", runs[i].args);
    }
  }
  fc_rmdir(dir);
}

/* every case of tests/data/bad_inputs.txt: a bad file refused (exit 2, its message, nothing written),
   a valid one accepted, and on each valid INI file the INI layer's rules */
static void test_bad_input_matrix(void **unused) {
  (void)unused;
  char *all = slurp("data/bad_inputs.txt");
  if (!all) fail_msg("tests/data/bad_inputs.txt: cannot read (run from tests/)");
  static mcase cs[128];
  int nc = 0;
  char *save = NULL;
  mcase *c = NULL;
  size_t cap[MAXF] = {0}, len[MAXF] = {0};
  for (char *l = strtok_r(all, "\n", &save); l; l = strtok_r(NULL, "\n", &save)) {
    if (!strncmp(l, "@@ ", 3)) {
      assert_non_null(c);
      assert_true(c->nfile < MAXF);
      snprintf(c->name[c->nfile], sizeof c->name[0], "%s", l + 3);
      c->text[c->nfile] = calloc(1, cap[c->nfile] = 1 << 14);
      len[c->nfile] = 0;
      c->nfile++;
      continue;
    }
    if (!strncmp(l, "@ ", 2)) {
      assert_true(nc < 128);
      c = &cs[nc++];
      memset(c, 0, sizeof *c);
      char *p = l + 2, *bar1 = strchr(p, '|'), *bar2 = bar1 ? strchr(bar1 + 1, '|') : NULL;
      if (!bar1) fail_msg("bad_inputs.txt: '%s': expected @ KIND | ARGS | FRAGMENT", l);
      *bar1 = 0;
      if (bar2) *bar2 = 0;
      if (!strncmp(p, "valid ", 6)) {
        c->valid = 1;
        p += 6;
      }
      sscanf(p, "%31s", c->kind);
      snprintf(c->args, sizeof c->args, "%s", bar1 + 1);
      if (bar2) snprintf(c->expect, sizeof c->expect, "%s", bar2 + 2);
      if (!c->valid && !bar2) fail_msg("bad_inputs.txt: a bad %s case without its FRAGMENT", c->kind);
      c->text[0] = calloc(1, cap[0] = 1 << 16);
      len[0] = 0;
      c->nfile = 1;
      continue;
    }
    if (!c) continue; /* the comments above the first case */
    const int f = c->nfile - 1;
    if (!strncmp(l, "<< ", 3)) {
      char path[600];
      char *old = strstr(l, " :: "), *new_text = old ? strstr(old + 4, " :: ") : NULL;
      if (old) *old = 0;
      if (new_text) *new_text = 0;
      snprintf(path, sizeof path, "../%s", l + 3);
      char *b = slurp(path);
      if (!b) fail_msg("bad_inputs.txt: << %s: cannot read", l + 3);
      if (old && new_text) {
        char *at = strstr(b, old + 4);
        if (!at) fail_msg("bad_inputs.txt: << %s: '%s' is not in it", l + 3, old + 4);
        const size_t ol = strlen(old + 4), nl = strlen(new_text + 4), bl = strlen(b);
        char *r = malloc(bl + nl + 1);
        assert_non_null(r);
        snprintf(r, bl + nl + 1, "%.*s%s%s", (int)(at - b), b, new_text + 4, at + ol);
        free(b);
        b = r;
      }
      free(c->text[f]);
      c->text[f] = b;
      len[f] = strlen(b);
      cap[f] = len[f] + 1;
      continue;
    }
    size_t k = strlen(l);
    if (len[f] + k + 2 > cap[f]) fail_msg("bad_inputs.txt: a case's file is too long");
    memcpy(c->text[f] + len[f], l, k);
    len[f] += k;
    c->text[f][len[f]++] = '\n';
  }
  free(all);
  for (size_t k = 0; k < sizeof KINDS / sizeof *KINDS; k++) {
    int bad = 0, valid = 0;
    for (int i = 0; i < nc; i++)
      if (!strcmp(cs[i].kind, KINDS[k])) *(cs[i].valid ? &valid : &bad) += 1;
    if (bad < 2) fail_msg("bad_inputs.txt: the %s kind has %d bad cases (at least 2)", KINDS[k], bad);
    if (!valid && strcmp(KINDS[k], "fitcsv")) fail_msg("bad_inputs.txt: the %s kind has no valid file", KINDS[k]);
  }
  int ran = 0;
  for (int i = 0; i < nc; i++) {
    c = &cs[i];
    int known = 0;
    for (size_t k = 0; k < sizeof KINDS / sizeof *KINDS; k++) known |= !strcmp(c->kind, KINDS[k]);
    if (!known) fail_msg("bad_inputs.txt: case %d: %s is not a kind of KINDS", i, c->kind);
    if (c->valid) {
      char msg[8192];
      int made;
      int rc = run_case(c, c->text[0], i, "valid", msg, sizeof msg, &made);
      if (rc != 0) {
        fprintf(stderr, "matrix case %d: the valid %s file was refused (exit %d): %s\n", i, c->kind, rc, msg);
        matrix_failures++;
      }
      derived_cases(c, i);
      ran += 5;
    } else {
      expect_refused(c, c->text[0], i, "bad", c->expect);
      ran++;
    }
    for (int f = 0; f < c->nfile; f++) free(c->text[f]);
  }
  fprintf(stderr, "    %d cases from %d blocks\n", ran, nc);
  if (matrix_failures) fail_msg("%d of the bad-input matrix's cases failed (above)", matrix_failures);
}

int test_io_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_json_writer),
      cmocka_unit_test(test_tables_have_no_nonfinite),
      cmocka_unit_test(test_interrupted_runs),
      cmocka_unit_test(test_ignored_sigint),
      cmocka_unit_test(test_signals_end_promptly),
      cmocka_unit_test(test_progress_bars_named),
      cmocka_unit_test(test_num_matches_printf),
      cmocka_unit_test(test_bad_input_matrix),
      cmocka_unit_test(test_full_disk),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("outputs: tables, JSON, interrupted runs", t, setup, teardown);
}
