/* test_render.c: pictures of the finger (fc_render). A tendon crosses a joint at its moment arm
 * on the side its sign says; the command draws a solved state (with provenance), the frames of a
 * sequence, and refuses a bad posture without writing. */
#include "fc_test.h"

#include "fc_render.h"

#define ERRF fc_tmp("render_err.txt")
static int run_cli(const char *args) { return fc_run_cli(args, fc_tmp("render_out.txt"), ERRF); }

/* ---- render: a tendon crosses a joint at its moment arm, on the side its sign says */
static void test_render_paths_and_cli(void **u) {
  (void)u;
  fc_model m;
  load_builtin(&m, "human");
  double q[FC_NJ] = {0, 0, 0, 0};
  fc_netout o;
  fc_render_bare(&m, q, &o);
  int kp = fc_element_index(&m, "P"), ke = fc_element_index(&m, "E");
  double pts[24][3];
  int n = fc_render_path(&m, &o, kp, pts);
  int found = 0;
  for (int i = 0; i < n; i++)
    if (fabs(pts[i][0]) < 1e-9 && fabs(pts[i][1] - 12.0) < 1e-9) found = 1; /* FDP: 12 mm palmar at the MCP */
  assert_true(found);
  found = 0;
  n = fc_render_path(&m, &o, ke, pts);
  for (int i = 0; i < n; i++)
    if (fabs(pts[i][0]) < 1e-9 && fabs(pts[i][1] + 7.77) < 1e-9) found = 1; /* ED: 7.77 mm dorsal */
  assert_true(found);
  fc_model_free(&m);
  char d[128], args[500], p[300];
  fc_tmpdir(d, sizeof d, "render", "rnd");
  assert_int_equal(mkdir(d, 0755), 0);
  snprintf(args, sizeof args, "render --from flexed --contact pin FDP=weight:10 --out %s/a.png", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/a.png", d);
  assert_true(fc_file_has(p, "fingercap params checksum"));
  snprintf(args, sizeof args, "render --frames data/sequence_three_pulls.ini --out %s/frames", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/frames/frame_003.png", d);
  assert_true(fc_exists(p));
  /* every frame records the command that drew it, and the model */
  assert_true(fc_file_has(p, "render --frames data/sequence_three_pulls.ini"));
  assert_true(fc_file_has(p, "fnv1a64:"));
  snprintf(p, sizeof p, "%s/frames/.fingercap-output", d);
  assert_true(fc_file_has(p, "command: "));
  assert_true(fc_file_has(p, "render --frames"));
  snprintf(args, sizeof args, "render --posture 0,45,45,130 --out %s/b.png", d);
  assert_int_equal(run_cli(args), 2);
  snprintf(p, sizeof p, "%s/b.png", d);
  assert_false(fc_exists(p));
  fc_rmdir(d);
}

int test_render_group(int *n) {
  const struct CMUnitTest t[] = {cmocka_unit_test(test_render_paths_and_cli)};
  *n = FC_N(t);
  return cmocka_run_group_tests_name("render", t, NULL, NULL);
}
