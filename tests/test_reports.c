/* test_reports.c: issue 4. Every validation experiment's analysis file runs at reduced size and
 * its tables obey the physics they report (tension distribution monotone in the interossei's
 * share, flexors flex, order matters only through friction, tip force grows with the load, the
 * pinch slope grows with the FDS moment arm); the report builder on a tiny run links only files it
 * wrote; force maps are the same on 1 and 2 threads and agree with `forces` at a posture; the
 * design LP's known answer (a one-joint deficit = force x moment arm) and an infeasible design
 * reported as infeasible; the renderer puts a tendon at its moment arm from the joint. */
#include "fc_test.h"

#include <unistd.h>

#include "fc_design.h"
#include "fc_experiment.h"
#include "fc_io.h"
#include "fc_map.h"
#include "fc_render.h"

#define ERRF "/tmp/fc_reports_err.txt"
static int run_cli(const char *args) { return fc_run_cli(args, "/tmp/fc_reports_out.txt", ERRF); }

/* rows of a CSV (comment lines skipped, header skipped): calls row(fields, n, user) */
static int csv_rows(const char *path, void (*row)(char **fl, int n, void *u), void *u) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[4096];
  int header = 1, n = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    if (header) { header = 0; continue; }
    char *fl[64];
    int k = 0;
    char *p = line;
    while (k < 64 && p) {
      if (*p == '"') { fl[k++] = ++p; p = strchr(p, '"'); if (p) { *p++ = 0; if (*p == ',') p++; else p = NULL; } continue; }
      fl[k++] = p;
      p = strchr(p, ',');
      if (p) *p++ = 0;
    }
    if (k) { char *nl = strchr(fl[k - 1], '\n'); if (nl) *nl = 0; }
    row(fl, k, u);
    n++;
  }
  fclose(f);
  return n;
}

static void tmpdir(char *buf, size_t n, const char *tag) { snprintf(buf, n, "/tmp/fc_reports_%s_%d", tag, (int)getpid()); }
static void rmdir_r(const char *d) { char c[300]; snprintf(c, sizeof c, "rm -rf %s", d); assert_int_equal(system(c), 0); }

static void run_experiment(const char *file, const char *dir) {
  fc_job j;
  char err[1024];
  if (fc_job_load(file, &j, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(j.type, FC_JOB_EXPERIMENT);
  j.quick = 1;
  int rc = fc_validate(&j, 1, dir, 1, err, sizeof err);
  if (rc) fail_msg("%s: %s", file, err);
  char p[400];
  snprintf(p, sizeof p, "%s/report.md", dir);
  assert_true(fc_exists(p));
}

/* ---- extensor: the proximal:terminal ratio grows with the interossei's share */
typedef struct { char model[16]; double last; int n, bad; } mono;
static void ext_row(char **fl, int n, void *u) {
  mono *m = u;
  assert_true(n >= 8);
  if (strcmp(fl[0], m->model)) { snprintf(m->model, sizeof m->model, "%s", fl[0]); m->last = -1; }
  double r = atof(fl[7]);
  if (!(r >= m->last - 1e-9) || !(atof(fl[6]) > 0)) m->bad++;
  m->last = r;
  m->n++;
}
static void test_experiment_extensor(void **u) {
  (void)u;
  char d[128], p[300];
  tmpdir(d, sizeof d, "ext");
  run_experiment("../analysis/validate_1_extensor.ini", d);
  mono m = {"", -1, 0, 0};
  snprintf(p, sizeof p, "%s/extensor.csv", d);
  assert_true(csv_rows(p, ext_row, &m) >= 8); /* 4 ratios x 2 sets */
  assert_int_equal(m.bad, 0);
  snprintf(p, sizeof p, "%s/extensor.png", d);
  assert_true(fc_exists(p));
  rmdir_r(d);
}

static void test_experiment_coupling(void **u) {
  (void)u;
  char d[128], p[300];
  tmpdir(d, sizeof d, "cpl");
  run_experiment("../analysis/validate_2_coupling.ini", d);
  snprintf(p, sizeof p, "%s/coupling_human/envelope.csv", d);
  assert_true(fc_exists(p));
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "| human | 4 of 4 |"));
  rmdir_r(d);
}

/* ---- excursion: FDP flexes PIP and DIP monotonically, ED extends MCP; friction changes something */
typedef struct { double prev[2][2][FC_NT][2]; int bad, fr_diff, n; double nof[FC_NT][3][4]; } exc;
static void exc_row(char **fl, int n, void *u) {
  exc *e = u;
  assert_int_equal(n, 8);
  if (strcmp(fl[0], "human")) return;
  int fr = !strcmp(fl[1], "on"), t = fc_tendon_index(fl[2]);
  double x = atof(fl[3]), pip = atof(fl[6]), dip = atof(fl[7]), mcp = atof(fl[5]);
  int lvl = (int)lround(x / 9);
  if (isnan(pip)) return;
  if (t == FC_FDP && x > 0 && (pip < e->prev[0][fr][t][0] - 1e-6 || dip < e->prev[0][fr][t][1] - 1e-6)) e->bad++;
  if (t == FC_ED && x > 0 && mcp > e->prev[0][fr][t][0] + 1e-6) e->bad++;
  if (t == FC_FDP) { e->prev[0][fr][t][0] = pip; e->prev[0][fr][t][1] = dip; }
  if (t == FC_ED) e->prev[0][fr][t][0] = mcp;
  if (!fr) { e->nof[t][lvl][1] = mcp; e->nof[t][lvl][2] = pip; e->nof[t][lvl][3] = dip; }
  else if (lvl > 0 && (fabs(e->nof[t][lvl][2] - pip) > 0.01 || fabs(e->nof[t][lvl][1] - mcp) > 0.01)) e->fr_diff++;
  e->n++;
}
static void test_experiment_excursion(void **u) {
  (void)u;
  char d[128], p[300];
  tmpdir(d, sizeof d, "exc");
  run_experiment("../analysis/validate_3_excursion.ini", d);
  exc e;
  memset(&e, 0, sizeof e);
  for (int a = 0; a < 2; a++) for (int t = 0; t < FC_NT; t++) { e.prev[0][a][t][0] = -1e9; e.prev[0][a][t][1] = -1e9; }
  for (int a = 0; a < 2; a++) e.prev[0][a][FC_ED][0] = 1e9;
  snprintf(p, sizeof p, "%s/excursion.csv", d);
  assert_true(csv_rows(p, exc_row, &e) > 0);
  assert_true(e.n >= 30);
  assert_int_equal(e.bad, 0);
  assert_true(e.fr_diff > 0); /* friction leaves the finger elsewhere at some level */
  snprintf(p, sizeof p, "%s/excursion_brook.png", d);
  assert_true(fc_exists(p));
  rmdir_r(d);
}

/* ---- multi: without friction the final posture does not depend on the order */
typedef struct { double fin[9][4]; char ord[9][32]; int no; double spread; } mlt;
static void multi_row(char **fl, int n, void *u) {
  mlt *m = u;
  assert_int_equal(n, 8);
  if (strcmp(fl[0], "human") || strcmp(fl[1], "off") || atoi(fl[3]) != 6) return;
  /* orders of the same set share their tendons: compare each with the first of its set */
  char key[32];
  snprintf(key, sizeof key, "%s", fl[2]);
  double q[4] = {atof(fl[4]), atof(fl[5]), atof(fl[6]), atof(fl[7])};
  for (int i = 0; i < m->no; i++) {
    int same = 1;
    for (const char *t = fc_tendon_name[0]; t; t = NULL) (void)t;
    /* same set: same three names in any order */
    char a[32], b[32];
    snprintf(a, sizeof a, "%s", m->ord[i]); snprintf(b, sizeof b, "%s", key);
    for (char *tok = strtok(a, ","); tok; tok = strtok(NULL, ",")) if (!strstr(b, tok)) same = 0;
    if (same) for (int j = 0; j < 4; j++) if (fabs(q[j] - m->fin[i][j]) > m->spread) m->spread = fabs(q[j] - m->fin[i][j]);
  }
  if (m->no < 9) { memcpy(m->fin[m->no], q, sizeof q); snprintf(m->ord[m->no], sizeof m->ord[0], "%s", key); m->no++; }
}
static void test_experiment_multi(void **u) {
  (void)u;
  char d[128], p[300];
  tmpdir(d, sizeof d, "mlt");
  run_experiment("../analysis/validate_4_multi.ini", d);
  mlt m;
  memset(&m, 0, sizeof m);
  snprintf(p, sizeof p, "%s/multi.csv", d);
  assert_true(csv_rows(p, multi_row, &m) > 0);
  assert_int_equal(m.no, 6); /* 3 sets x 2 orders at reduced size */
  assert_true(m.spread < 1e-3);
  snprintf(p, sizeof p, "%s/multi_human_set3.png", d);
  assert_true(fc_exists(p));
  rmdir_r(d);
}

/* ---- tip force: grows with the hanging load (pin), each tendon */
typedef struct { double last[FC_NT]; double first[FC_NT]; int bad, n; } tipf;
static void tip_row(char **fl, int n, void *u) {
  tipf *t = u;
  assert_int_equal(n, 10);
  if (strcmp(fl[0], "human") || strcmp(fl[1], "flexed") || strcmp(fl[2], "pin")) return;
  char name[8];
  double kg;
  assert_int_equal(sscanf(fl[3], "%7s %lf", name, &kg), 2);
  int k = fc_tendon_index(name);
  double fb = sqrt(atof(fl[4]) * atof(fl[4]) + atof(fl[5]) * atof(fl[5]) + atof(fl[6]) * atof(fl[6]));
  double fd = sqrt(atof(fl[7]) * atof(fl[7]) + atof(fl[8]) * atof(fl[8]) + atof(fl[9]) * atof(fl[9]));
  if (fabs(fb - fd) > 1e-4 * (1 + fb)) t->bad++; /* the two frames hold the same vector */
  if (t->first[k] == 0) t->first[k] = fb;
  else if (!(fb > t->last[k])) t->bad++;
  t->last[k] = fb;
  t->n++;
}
static void test_experiment_tipforce(void **u) {
  (void)u;
  char d[128], p[300];
  tmpdir(d, sizeof d, "tip");
  run_experiment("../analysis/validate_5_tipforce.ini", d);
  tipf t;
  memset(&t, 0, sizeof t);
  snprintf(p, sizeof p, "%s/tipforce.csv", d);
  assert_true(csv_rows(p, tip_row, &t) > 0);
  assert_int_equal(t.n, 12); /* 6 tendons x 2 loads at reduced size */
  assert_int_equal(t.bad, 0);
  for (int k = 0; k < FC_NT; k++) assert_true(t.first[k] > 0.01);
  snprintf(p, sizeof p, "%s/tipforce_posture_hook.png", d);
  assert_true(fc_exists(p));
  rmdir_r(d);
}

static void test_experiment_schemes(void **u) {
  (void)u;
  char d[128], p[300];
  tmpdir(d, sizeof d, "sch");
  run_experiment("../analysis/validate_6_schemes.ini", d);
  snprintf(p, sizeof p, "%s/schemes.csv", d);
  assert_true(fc_file_has(p, "ED raised to 1.0 kg"));
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "### brook, hook posture"));
  rmdir_r(d);
}

/* ---- pinch: a longer FDS moment arm gives more force per newton */
typedef struct { double fmax[2][3]; } pin;
static void pinch_row(char **fl, int n, void *u) {
  pin *p = u;
  assert_int_equal(n, 4);
  int mi = !strcmp(fl[0], "brook"), sc = (int)lround((atof(fl[1]) - 0.8) / 0.2);
  double f = atof(fl[3]);
  if (f > p->fmax[mi][sc]) p->fmax[mi][sc] = f;
}
static void test_experiment_pinch(void **u) {
  (void)u;
  char d[128], p[300];
  tmpdir(d, sizeof d, "pin");
  run_experiment("../analysis/validate_7_pinch.ini", d);
  pin q;
  memset(&q, 0, sizeof q);
  snprintf(p, sizeof p, "%s/pinch.csv", d);
  assert_true(csv_rows(p, pinch_row, &q) > 0);
  for (int m = 0; m < 2; m++) {
    assert_true(q.fmax[m][0] > 0.5);
    assert_true(q.fmax[m][1] > q.fmax[m][0] && q.fmax[m][2] > q.fmax[m][1]);
  }
  rmdir_r(d);
}

/* ---- the report builder on a tiny run: sections in order, every figure it links exists */
static void test_report_builder(void **u) {
  (void)u;
  char d[128], err[1024];
  tmpdir(d, sizeof d, "rep");
  fc_job j[2];
  assert_int_equal(fc_job_load("../analysis/validate_1_extensor.ini", &j[0], err, sizeof err), 0);
  assert_int_equal(fc_job_load("../analysis/validate_7_pinch.ini", &j[1], err, sizeof err), 0);
  for (int i = 0; i < 2; i++) { j[i].quick = 1; snprintf(j[i].models, sizeof j[i].models, "human"); }
  assert_int_equal(fc_validate(j, 2, d, 0, err, sizeof err), 0);
  char p[300];
  snprintf(p, sizeof p, "%s/report.md", d);
  FILE *f = fopen(p, "r");
  assert_non_null(f);
  static char buf[1 << 18];
  size_t k = fread(buf, 1, sizeof buf - 1, f);
  buf[k] = 0;
  fclose(f);
  char *a = strstr(buf, "## Extensor tension distribution"), *b = strstr(buf, "## FDS tension against fingertip force in a pinch");
  assert_non_null(a);
  assert_non_null(b);
  assert_true(a < b);
  assert_non_null(strstr(buf, "Reduced size"));
  assert_null(strstr(buf, "`brook` (fnv1a64")); /* only the set asked for */
  int links = 0;
  for (char *s = strstr(buf, "]("); s; s = strstr(s + 2, "](")) {
    char name[200];
    if (sscanf(s + 2, "%199[^)]", name) != 1) continue;
    char fp[400];
    snprintf(fp, sizeof fp, "%s/%s", d, name);
    if (!fc_exists(fp)) fail_msg("report links %s, which was not written", name);
    links++;
  }
  assert_true(links >= 4);
  /* a second run into the same folder without force is refused */
  assert_int_equal(fc_validate(j, 2, d, 0, err, sizeof err), 2);
  rmdir_r(d);
}

static void test_validate_bad_input(void **u) {
  (void)u;
  char d[128], args[400];
  tmpdir(d, sizeof d, "bad");
  snprintf(args, sizeof args, "validate --quick --out %s ../analysis/forces_flexed.ini", d);
  assert_int_equal(run_cli(args), 2);
  assert_true(fc_file_has(ERRF, "type = experiment expected"));
  assert_false(fc_exists(d));
  snprintf(args, sizeof args, "validate --quick --out %s data/experiment_bad.ini", d);
  assert_int_equal(run_cli(args), 2);
  assert_true(fc_file_has(ERRF, "data/experiment_bad.ini:4: [analysis] experiment = tendon_glide: expected extensor"));
  assert_false(fc_exists(d));
  snprintf(args, sizeof args, "validate --quick --out %s data/experiment_bad_model.ini", d);
  assert_int_equal(run_cli(args), 2);
  assert_false(fc_exists(d));
}

/* ---- maps: thread count does not matter; a grid point equals `forces` at that posture */
static void test_map_threads_and_agreement(void **u) {
  (void)u;
  fc_model m;
  load_builtin(&m, "human");
  fc_forces_opts o;
  fc_forces_opts_default(&m, &o);
  fc_map a, b;
  char err[512];
  assert_int_equal(fc_map_run(&m, &o, 0, 40, 20, 60, 20, 0, 2.0 / 3.0, 0, 0, 1, &a, err, sizeof err), 0);
  assert_int_equal(fc_map_run(&m, &o, 0, 40, 20, 60, 20, 0, 2.0 / 3.0, 0, 0, 2, &b, err, sizeof err), 0);
  assert_int_equal(a.nm * a.np, 9);
  assert_int_equal(a.nfail, 0);
  assert_memory_equal(a.val, b.val, sizeof(double) * FC_MAP_NQ * 9);
  /* the middle point, MCP 20, PIP 40, DIP 26.67 */
  fc_forces r;
  o.q[0] = 0; o.q[1] = 20 * DEG; o.q[2] = 40 * DEG; o.q[3] = 40 * (2.0 / 3.0) * DEG;
  o.nsamples = 0;
  o.linear_only = 1;
  assert_int_equal(fc_forces_run(&m, &o, &r, err, sizeof err), 0);
  const double *v = a.val + FC_MAP_NQ * 4;
  assert_true(fabs(v[FC_MAP_VOLUME] - r.compliant.hull.volume) <= 1e-9 * r.compliant.hull.volume);
  assert_true(r.compliant.sum.strict_ok[0] && fabs(v[FC_MAP_PALMAR] - r.compliant.sum.strict[0]) < 1e-9);
  assert_true(v[FC_MAP_COND] >= 1);
  fc_forces_free(&r);
  /* written: the grid and a heat map per quantity */
  char d[128], p[300];
  tmpdir(d, sizeof d, "map");
  assert_int_equal(fc_outdir_prepare(d, 1, err, sizeof err), 0);
  assert_int_equal(fc_map_write(&m, &a, d, "t", err, sizeof err), 0);
  snprintf(p, sizeof p, "%s/map_palmar_N.png", d);
  assert_true(fc_exists(p));
  snprintf(p, sizeof p, "%s/grid.csv", d);
  assert_true(fc_file_has(p, "mcp_deg,pip_deg,dip_deg,ok,volume_N3"));
  rmdir_r(d);
  /* from the command line: bad grids exit 2 and write nothing */
  char args[400];
  snprintf(args, sizeof args, "map --mcp -40..0 --out %s", d);
  assert_int_equal(run_cli(args), 2);
  assert_true(fc_file_has(ERRF, "leaves the range of motion"));
  assert_false(fc_exists(d));
  snprintf(args, sizeof args, "map --dip sometimes --out %s", d);
  assert_int_equal(run_cli(args), 2);
  assert_true(fc_file_has(ERRF, "expected ratio:R"));
  assert_false(fc_exists(d));
  /* a grid outside the range of motion is bad input, found before any work */
  fc_map c;
  assert_int_equal(fc_map_run(&m, &o, -40, 0, 0, 20, 10, 0, 0.5, 0, 0, 1, &c, err, sizeof err), -2);
  assert_non_null(strstr(err, "leaves the range of motion"));
  fc_map_free(&c);
  fc_map_free(&a);
  fc_map_free(&b);
  fc_model_free(&m);
}

/* ---- design: every tendon removed, a push along the middle phalanx at MCP 0, PIP 30, DIP 0:
   its line passes through the PIP and DIP centres, so only the MCP needs assist, equal to the
   force times the MCP's distance from the line (L1 sin 30 deg) */
static void one_joint_design(fc_design_in *d, double lim_mcp) {
  memset(d, 0, sizeof *d);
  snprintf(d->name, sizeof d->name, "t");
  for (int t = 0; t < FC_NT; t++) d->frac[t] = 0;
  for (int j = 0; j < 3; j++) { d->w[j] = 1; d->lim[j] = INFINITY; }
  d->lim[0] = lim_mcp;
  d->between = 1;
  d->np = 1;
  snprintf(d->pname[0], sizeof d->pname[0], "0,0,30,0");
  d->q[0][2] = 30 * DEG;
  d->nf[0] = 1;
  d->f[0][0][0] = 10 * cos(30 * DEG);
  d->f[0][0][1] = 10 * sin(30 * DEG);
  snprintf(d->fdesc[0][0], sizeof d->fdesc[0][0], "along the middle phalanx");
}
static void test_design_known_answer(void **u) {
  (void)u;
  fc_model m;
  load_builtin(&m, "human");
  fc_design_in *d = calloc(1, sizeof *d);
  fc_design_out *r = calloc(1, sizeof *r);
  one_joint_design(d, INFINITY);
  char err[512];
  assert_int_equal(fc_design_run(&m, d, r, err, sizeof err), 0);
  const fc_design_force *x = &r->fr[0][0];
  double expect = 10 * m.seg[0] * sin(30 * DEG); /* 250 N mm */
  assert_false(x->alone_ok);
  assert_true(x->assist_ok);
  if (fabs(x->assist[0] - expect) > 0.2 || fabs(x->assist[1]) > 0.2 || fabs(x->assist[2]) > 0.2)
    fail_msg("assist %g %g %g N mm, expected %g 0 0", x->assist[0], x->assist[1], x->assist[2], expect);
  assert_true(fabs(r->peak[0] - fabs(x->assist[0])) < 1e-9);

  /* the same with the MCP assist limited below it: infeasible, reported as such */
  memset(r, 0, sizeof *r);
  one_joint_design(d, 100);
  assert_int_equal(fc_design_run(&m, d, r, err, sizeof err), 0);
  assert_false(r->fr[0][0].assist_ok);
  assert_false(r->feasible[0]);
  assert_true(isnan(r->fr[0][0].assist[0]));
  char dir[128], p[300];
  tmpdir(dir, sizeof dir, "des");
  assert_int_equal(fc_outdir_prepare(dir, 1, err, sizeof err), 0);
  assert_int_equal(fc_design_write(&m, d, r, dir, err, sizeof err), 0);
  snprintf(p, sizeof p, "%s/report.md", dir);
  assert_true(fc_file_has(p, "**infeasible within the limits**"));
  assert_true(fc_file_has(p, "1 required force(s) cannot be made feasible"));
  rmdir_r(dir);

  free(d); free(r);
  fc_model_free(&m);
}

/* ---- design from the command line: the worked example; an infeasible limit; bad input */
static void test_design_cli(void **u) {
  (void)u;
  char d[128], args[500], p[300];
  tmpdir(d, sizeof d, "dcli");
  snprintf(args, sizeof args, "design ../analysis/design_key_pinch.ini --out %s", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "LUM removed, DI removed, PI removed"));
  assert_true(fc_file_has(p, "## Reachable path"));
  snprintf(p, sizeof p, "%s/polytopes_worst.png", d);
  assert_true(fc_exists(p));
  snprintf(p, sizeof p, "%s/posture_03.png", d);
  assert_true(fc_exists(p));
  rmdir_r(d);
  snprintf(args, sizeof args, "design data/design_low_limits.ini --out %s", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "**infeasible within the limits**"));
  snprintf(p, sizeof p, "%s/design.csv", d);
  assert_true(fc_file_has(p, ",0,nan,nan,nan"));
  rmdir_r(d);
  snprintf(args, sizeof args, "design data/design_bad.ini --out %s", d);
  assert_int_equal(run_cli(args), 2);
  assert_true(fc_file_has(ERRF, "data/design_bad.ini:6: [tendons] LUM = 1.5: expected the fraction"));
  assert_false(fc_exists(d));
}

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
  for (int i = 0; i < n; i++) if (fabs(pts[i][0]) < 1e-9 && fabs(pts[i][1] - 12.0) < 1e-9) found = 1; /* FDP: 12 mm palmar at the MCP */
  assert_true(found);
  found = 0;
  n = fc_render_path(&m, &o, ke, pts);
  for (int i = 0; i < n; i++) if (fabs(pts[i][0]) < 1e-9 && fabs(pts[i][1] + 7.77) < 1e-9) found = 1; /* ED: 7.77 mm dorsal */
  assert_true(found);
  fc_model_free(&m);
  char d[128], args[500], p[300];
  tmpdir(d, sizeof d, "rnd");
  assert_int_equal(mkdir(d, 0755), 0);
  snprintf(args, sizeof args, "render --from flexed --contact pin FDP=weight:10 --out %s/a.png", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/a.png", d);
  assert_true(fc_file_has(p, "fingercap params checksum"));
  snprintf(args, sizeof args, "render --frames data/sequence_three_pulls.ini --out %s/frames", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/frames/frame_003.png", d);
  assert_true(fc_exists(p));
  snprintf(args, sizeof args, "render --posture 0,45,45,130 --out %s/b.png", d);
  assert_int_equal(run_cli(args), 2);
  snprintf(p, sizeof p, "%s/b.png", d);
  assert_false(fc_exists(p));
  rmdir_r(d);
}

int test_reports_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_experiment_extensor),
      cmocka_unit_test(test_experiment_coupling),
      cmocka_unit_test(test_experiment_excursion),
      cmocka_unit_test(test_experiment_multi),
      cmocka_unit_test(test_experiment_tipforce),
      cmocka_unit_test(test_experiment_schemes),
      cmocka_unit_test(test_experiment_pinch),
      cmocka_unit_test(test_report_builder),
      cmocka_unit_test(test_validate_bad_input),
      cmocka_unit_test(test_map_threads_and_agreement),
      cmocka_unit_test(test_design_known_answer),
      cmocka_unit_test(test_design_cli),
      cmocka_unit_test(test_render_paths_and_cli),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("reports", t, NULL, NULL);
}
