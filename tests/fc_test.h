/* fc_test.h: what the test files share: cmocka, the library, and small helpers. */
#ifndef FC_TEST_H
#define FC_TEST_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "fc_dyn.h"
#include "fc_model.h"
#include "fc_posture.h"
#include "fc_solve.h"

#define DEG (M_PI / 180.0)
#define FC_STD_NT FC_NSTD /* the tests' sets have the six standard tendons */

/* each test file exports one group runner: returns failures, sets *ntests */
int test_forms_group(int *ntests);
int test_energy_group(int *ntests);
int test_solver_group(int *ntests);
int test_dyn_group(int *ntests);
int test_params_group(int *ntests);
int test_cli_group(int *ntests);
int test_forces_group(int *ntests);
int test_reach_group(int *ntests);
int test_coupling_group(int *ntests);
int test_experiment_group(int *ntests);
int test_map_group(int *ntests);
int test_design_group(int *ntests);
int test_render_group(int *ntests);
int test_fit_group(int *ntests);
int test_sens_group(int *ntests);
int test_protocol_group(int *ntests);
int test_io_group(int *ntests);
int test_population_group(int *ntests);
int test_http_group(int *ntests);
int test_job_group(int *ntests);

#define FC_N(a) ((int)(sizeof(a) / sizeof((a)[0])))

/* the provenance a test's writers record: the test's name as its command line, and the model */
static inline fc_prov fc_test_prov(const char *test, const fc_model *m, long seed) {
  char *argv[2] = {(char *)"tests/run_tests", (char *)test};
  fc_prov p;
  fc_prov_init(&p, 2, argv);
  if (m) fc_prov_model(&p, m->name, m->checksum, seed);
  return p;
}

static inline void load_builtin(fc_model *m, const char *name) { assert_int_equal(fc_model_builtin(m, name), 0); }

/* m given double-exponential passive moments at MCP, PIP and DIP (illustrative test values, not
   literature ones: steep toward both ends of each range, stiffer in flexion at the PIP) */
static inline void with_passive(fc_model *m) {
  static const double p[3][6] = {{20, 4, 60, 15, 4, 0}, {30, 5, 80, 10, 6, 10}, {8, 5, 60, 6, 5, 0}};
  for (int j = 1; j < FC_NJ; j++)
    for (int k = 0; k < 6; k++) m->pas[j][k] = (k == 2 || k == 5) ? p[j - 1][k] * DEG : p[j - 1][k];
  char err[256];
  if (fc_model_finish(m, err, sizeof err)) fail_msg("%s", err);
}

/* a load with the given specs ("FDP=pull:5 ED=soft ...") */
static inline void set_inputs(fc_load *ld, const char *specs) {
  char buf[512];
  snprintf(buf, sizeof buf, "%s", specs);
  for (char *tok = strtok(buf, " "); tok; tok = strtok(NULL, " ")) {
    char *eq = strchr(tok, '=');
    assert_non_null(eq);
    *eq = 0;
    int t = fc_known_tendon_index(tok);
    assert_true(t >= 0);
    char err[128];
    assert_int_equal(fc_input_parse(eq + 1, &ld->in[t], err, sizeof err), 0);
  }
}

/* a load of m with the inputs of specs ("FDP=weight:20 ED=pull:3"), prepared */
static inline void load_of(const fc_model *m, fc_load *ld, const char *specs) {
  fc_load_init(m, ld);
  set_inputs(ld, specs);
  fc_load_prepare(m, ld);
}

/* run "fingercap ARGS" (the binary in $FINGERCAP, else ../fingercap) with stdout to outf and
   stderr to errf; returns the exit status */
static inline int fc_run_cli(const char *args, const char *outf, const char *errf) {
  char cmd[2048];
  const char *exe = getenv("FINGERCAP") ? getenv("FINGERCAP") : "../fingercap";
  snprintf(cmd, sizeof cmd, "%s %s > %s 2> %s < /dev/null", exe, args, outf, errf);
  int rc = system(cmd);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/* the file (text, or binary such as a PNG's text chunks) contains s */
static inline int fc_file_has(const char *path, const char *s) {
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  static char buf[1 << 21];
  size_t k = fread(buf, 1, sizeof buf, f), n = strlen(s);
  fclose(f);
  for (size_t i = 0; i + n <= k; i++)
    if (!memcmp(buf + i, s, n)) return 1;
  return 0;
}

static inline int fc_exists(const char *p) {
  struct stat st;
  return stat(p, &st) == 0;
}

/* a scratch folder of its own for a test group ("/tmp/fc_test_NAME_XXXXXX" made in buf), and its
   removal; 0 or -1 (what cmocka's setup and teardown return) */
static inline int fc_scratch_make(char *buf, size_t n, const char *name) {
  snprintf(buf, n, "/tmp/fc_test_%s_XXXXXX", name);
  return mkdtemp(buf) ? 0 : -1;
}
/* a command-line test group's start: the program's absolute path (the runs may start in the
   scratch folder) and the scratch folder; 0 or -1 */
static inline const char *fc_test_exe(void);
static inline int fc_cli_group_setup(char *tmp, size_t n, const char *name, const char **exe) {
  if (!(*exe = fc_test_exe())) return -1;
  return fc_scratch_make(tmp, n, name);
}
static inline int fc_scratch_remove(const char *dir) {
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  return system(cmd) == 0 ? 0 : -1;
}

/* "EXE ARGS" run in the folder cwd (NULL: here) with stdout and stderr into the file out, and read
   back into buf (n bytes); the exit status */
static inline int fc_run_capture(const char *exe, const char *cwd, const char *args, const char *out, char *buf,
                                 size_t n) {
  char cmd[8192];
  snprintf(cmd, sizeof cmd, "%s%s%s%s %s > %s 2>&1 < /dev/null", cwd ? "cd " : "", cwd ? cwd : "", cwd ? " && " : "",
           exe, args, out);
  int rc = system(cmd);
  FILE *f = fopen(out, "r");
  size_t k = f ? fread(buf, 1, n - 1, f) : 0;
  buf[k] = 0;
  if (f) fclose(f);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/* the fingercap the tests run ($FINGERCAP, else ../fingercap), as an absolute path (a run may start
   in a scratch folder); NULL when it is not there */
static inline const char *fc_test_exe(void) {
  static char abs_exe[4096];
  const char *e = getenv("FINGERCAP") ? getenv("FINGERCAP") : "../fingercap";
  return realpath(e, abs_exe) ? abs_exe : NULL;
}

/* "EXE ARGS" run in the folder dir: exit 2, the message names what it must, and the output folder or
   file not_made (in dir; NULL: none) was not made */
static inline void fc_expect_bad(const char *exe, const char *dir, const char *args, const char *must,
                                 const char *not_made) {
  char buf[8192], out[600];
  snprintf(out, sizeof out, "%s/out.txt", dir);
  int rc = fc_run_capture(exe, dir, args, out, buf, sizeof buf);
  if (rc != 2) fail_msg("'%s': exit %d, expected 2; output: %s", args, rc, buf);
  if (!strstr(buf, must)) fail_msg("'%s': message '%s' does not contain '%s'", args, buf, must);
  if (not_made) {
    char p[600];
    snprintf(p, sizeof p, "%s/%s", dir, not_made);
    struct stat st;
    if (stat(p, &st) == 0) fail_msg("'%s': %s was written", args, not_made);
  }
}

/* a copy of the built-in human set (as EXE prints it) with one line replaced (old -> new), as FILE in dir */
static inline void fc_human_with(const char *exe, const char *dir, const char *file, const char *old,
                                 const char *new_text) {
  char p[600], buf[8192], cmd[700];
  snprintf(cmd, sizeof cmd, "%s params --out %s/base.ini > /dev/null", exe, dir);
  assert_int_equal(system(cmd), 0);
  snprintf(p, sizeof p, "%s/base.ini", dir);
  static char text[1 << 17];
  FILE *f = fopen(p, "r");
  assert_non_null(f);
  size_t k = fread(text, 1, sizeof text - 1, f);
  text[k] = 0;
  fclose(f);
  char *at = strstr(text, old);
  if (!at) fail_msg("'%s' not in the printed set", old);
  snprintf(buf, sizeof buf, "%s/%s", dir, file);
  f = fopen(buf, "w");
  assert_non_null(f);
  fwrite(text, 1, (size_t)(at - text), f);
  fputs(new_text, f);
  fputs(at + strlen(old), f);
  fclose(f);
}

/* a file with that text */
static inline void fc_write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

/* a scratch folder name of this test process ("/tmp/fc_GROUP_TAG_PID"), and its removal */
static inline void fc_tmpdir(char *buf, size_t n, const char *group, const char *tag) {
  snprintf(buf, n, "/tmp/fc_%s_%s_%d", group, tag, (int)getpid());
}
/* a scratch file's path of this process (two test runs at once do not share their message files);
   a ring of eight, so that a call's arguments can name several */
static inline const char *fc_tmp(const char *name) {
  static char b[8][200];
  static int i;
  i = (i + 1) % 8;
  snprintf(b[i], sizeof b[i], "/tmp/fc_%d_%s", (int)getpid(), name);
  return b[i];
}
static inline void fc_rmdir(const char *d) {
  char c[600];
  snprintf(c, sizeof c, "rm -rf %s", d);
  assert_int_equal(system(c), 0);
}

#endif
