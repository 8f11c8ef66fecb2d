/* test_experiment.c: the validation experiments (fc_experiment). Every experiment's analysis file
 * runs at reduced size and its tables obey the physics they report: the tension distribution
 * grows with the interossei's share, flexors flex and extensors extend, order matters only through
 * friction, tip force grows with the load and is one vector in both frames, the pinch slope grows
 * with the FDS moment arm; the report builder on a tiny run links only files it wrote; bad
 * experiment files exit 2 and write nothing. */
#include "fc_test.h"

#include "fc_experiment.h"

#define ERRF fc_tmp("experiment_err.txt")
static int run_cli(const char *args) { return fc_run_cli(args, fc_tmp("experiment_out.txt"), ERRF); }

/* rows of a CSV (comment lines skipped, header skipped): calls row(fields, n, user) */
static int csv_rows(const char *path, void (*row)(char **fl, int n, void *u), void *u) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[4096];
  int header = 1, n = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    if (header) {
      header = 0;
      continue;
    }
    char *fl[64];
    int k = 0;
    char *p = line;
    while (k < 64 && p) {
      if (*p == '"') {
        fl[k++] = ++p;
        p = strchr(p, '"');
        if (p) {
          *p++ = 0;
          if (*p == ',') p++;
          else p = NULL;
        }
        continue;
      }
      fl[k++] = p;
      p = strchr(p, ',');
      if (p) *p++ = 0;
    }
    if (k) {
      char *nl = strchr(fl[k - 1], '\n');
      if (nl) *nl = 0;
    }
    row(fl, k, u);
    n++;
  }
  fclose(f);
  return n;
}

static void run_experiment(const char *file, const char *dir) {
  fc_job j;
  char err[1024];
  if (fc_job_load(file, &j, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(j.type, FC_JOB_EXPERIMENT);
  j.quick = 1;
  fc_prov tp = fc_test_prov("experiment", NULL, 0);
  int rc = fc_experiment_validate(&j, 1, &tp, dir, 1, err, sizeof err);
  if (rc) fail_msg("%s: %s", file, err);
  char p[400];
  snprintf(p, sizeof p, "%s/report.md", dir);
  assert_true(fc_exists(p));
}

/* run an experiment file at reduced size into a scratch folder d and read one of its tables */
static int run_table(const char *file, const char *tag, const char *table, char *d, size_t dn,
                     void (*row)(char **fl, int n, void *u), void *u) {
  fc_tmpdir(d, dn, "experiment", tag);
  run_experiment(file, d);
  char p[400];
  snprintf(p, sizeof p, "%s/%s", d, table);
  return csv_rows(p, row, u);
}

/* ---- extensor: every newton put in leaves through one of the slips (the posture is locked, the
   nodes massless: the tensions into the network equal those onto the bones); with ED alone the
   split follows the stiffnesses: E2 against the two lateral chains EP3-TP3 and ED3-TD3 in series */
typedef struct {
  double split0;
  int n, bad, have0;
} ext;
static void ext_row(char **fl, int n, void *u) {
  ext *e = u;
  assert_true(n >= 8);
  /* ED, DI, PI and LUM's 1 mN floor enter the network (FDP and FDS insert on bones directly) */
  double ratio = atof(fl[1]), in = atof(fl[2]) + atof(fl[3]) + atof(fl[4]) + 0.001;
  double prox = atof(fl[5]), term = atof(fl[6]);
  if (fabs(prox + term - in) > 1e-4) e->bad++;
  if (ratio == 0 && !strcmp(fl[0], "human")) {
    e->split0 = atof(fl[7]);
    e->have0 = 1;
  }
  e->n++;
}
static void test_experiment_extensor(void **u) {
  (void)u;
  char d[128], p[300];
  ext e = {0, 0, 0, 0};
  assert_true(run_table("../analysis/validate_1_extensor.ini", "ext", "extensor.csv", d, sizeof d, ext_row, &e) >=
              8); /* 4 ratios x 2 sets */
  assert_int_equal(e.bad, 0);
  fc_model m;
  load_builtin(&m, "human");
  double K[6];
  const char *nm[6] = {"E2", "EP3", "TP3", "ED3", "TD3", "E"};
  for (int k = 0; k < 6; k++) {
    int i = fc_element_index(&m, nm[k]);
    assert_true(i >= 0);
    K[k] = m.el[i].K;
  }
  double chains = 1 / (1 / K[1] + 1 / K[2]) + 1 / (1 / K[3] + 1 / K[4]);
  assert_true(e.have0);
  assert_true(fabs(e.split0 - K[0] / chains) < 1e-3);
  fc_model_free(&m);
  snprintf(p, sizeof p, "%s/extensor.png", d);
  assert_true(fc_exists(p));
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "slack"));
  fc_rmdir(d);
}

static void test_experiment_coupling(void **u) {
  (void)u;
  char d[128], p[300];
  fc_tmpdir(d, sizeof d, "experiment", "cpl");
  run_experiment("../analysis/validate_2_coupling.ini", d);
  snprintf(p, sizeof p, "%s/coupling_human/envelope.csv", d);
  assert_true(fc_exists(p));
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "| human | 4 of 4 |"));
  fc_rmdir(d);
}

/* ---- excursion: FDP flexes PIP and DIP monotonically, ED extends MCP; friction changes something */
typedef struct {
  double prev[2][2][FC_NT][2];
  int bad, fr_diff, n;
  double nof[FC_NT][3][4];
} exc;
static void exc_row(char **fl, int n, void *u) {
  exc *e = u;
  assert_int_equal(n, 8);
  if (strcmp(fl[0], "human")) return;
  int fr = !strcmp(fl[1], "on"), t = fc_known_tendon_index(fl[2]);
  double x = atof(fl[3]), pip = atof(fl[6]), dip = atof(fl[7]), mcp = atof(fl[5]);
  int lvl = (int)lround(x / 9);
  if (isnan(pip)) return;
  if (t == FC_FDP && x > 0 && (pip < e->prev[0][fr][t][0] - 1e-6 || dip < e->prev[0][fr][t][1] - 1e-6)) e->bad++;
  if (t == FC_ED && x > 0 && mcp > e->prev[0][fr][t][0] + 1e-6) e->bad++;
  if (t == FC_FDP) {
    e->prev[0][fr][t][0] = pip;
    e->prev[0][fr][t][1] = dip;
  }
  if (t == FC_ED) e->prev[0][fr][t][0] = mcp;
  if (!fr) {
    e->nof[t][lvl][1] = mcp;
    e->nof[t][lvl][2] = pip;
    e->nof[t][lvl][3] = dip;
  } else if (lvl > 0 && (fabs(e->nof[t][lvl][2] - pip) > 0.01 || fabs(e->nof[t][lvl][1] - mcp) > 0.01)) e->fr_diff++;
  e->n++;
}
static void test_experiment_excursion(void **u) {
  (void)u;
  char d[128], p[300];
  exc e;
  memset(&e, 0, sizeof e);
  for (int a = 0; a < 2; a++)
    for (int t = 0; t < FC_STD_NT; t++) {
      e.prev[0][a][t][0] = -1e9;
      e.prev[0][a][t][1] = -1e9;
    }
  for (int a = 0; a < 2; a++) e.prev[0][a][FC_ED][0] = 1e9;
  assert_true(run_table("../analysis/validate_3_excursion.ini", "exc", "excursion.csv", d, sizeof d, exc_row, &e) > 0);
  assert_true(e.n >= 30);
  assert_int_equal(e.bad, 0);
  assert_true(e.fr_diff > 0); /* friction leaves the finger elsewhere at some level */
  snprintf(p, sizeof p, "%s/excursion_brook.png", d);
  assert_true(fc_exists(p));
  fc_rmdir(d);
}

/* ---- multi: without friction the final posture does not depend on the order */
typedef struct {
  double fin[9][4];
  char ord[9][32];
  int no;
  double spread;
} mlt;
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
    /* same set: same three names in any order */
    char a[32], b[32];
    snprintf(a, sizeof a, "%s", m->ord[i]);
    snprintf(b, sizeof b, "%s", key);
    for (char *tok = strtok(a, ","); tok; tok = strtok(NULL, ","))
      if (!strstr(b, tok)) same = 0;
    if (same)
      for (int j = 0; j < 4; j++)
        if (fabs(q[j] - m->fin[i][j]) > m->spread) m->spread = fabs(q[j] - m->fin[i][j]);
  }
  if (m->no < 9) {
    memcpy(m->fin[m->no], q, sizeof q);
    snprintf(m->ord[m->no], sizeof m->ord[0], "%s", key);
    m->no++;
  }
}
static void test_experiment_multi(void **u) {
  (void)u;
  char d[128], p[300];
  mlt m;
  memset(&m, 0, sizeof m);
  assert_true(run_table("../analysis/validate_4_multi.ini", "mlt", "multi.csv", d, sizeof d, multi_row, &m) > 0);
  assert_int_equal(m.no, 6); /* 3 sets x 2 orders at reduced size */
  assert_true(m.spread < 1e-3);
  snprintf(p, sizeof p, "%s/multi_human_set3.png", d);
  assert_true(fc_exists(p));
  fc_rmdir(d);
}

/* ---- tip force: grows with the hanging load (pin), each tendon */
typedef struct {
  double last[FC_NT];
  double first[FC_NT];
  int bad, n;
} tipf;
static void tip_row(char **fl, int n, void *u) {
  tipf *t = u;
  assert_int_equal(n, 13);
  if (strcmp(fl[0], "human") || strcmp(fl[1], "flexed") || strcmp(fl[2], "pin")) return;
  char name[8];
  double kg;
  assert_int_equal(sscanf(fl[3], "%7s %lf", name, &kg), 2);
  int k = fc_known_tendon_index(name);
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
  tipf t;
  memset(&t, 0, sizeof t);
  assert_true(run_table("../analysis/validate_5_tipforce.ini", "tip", "tipforce.csv", d, sizeof d, tip_row, &t) > 0);
  assert_int_equal(t.n, 12); /* 6 tendons x 2 loads at reduced size */
  assert_int_equal(t.bad, 0);
  for (int k = 0; k < FC_STD_NT; k++) assert_true(t.first[k] > 0.01);
  snprintf(p, sizeof p, "%s/tipforce_posture_hook.png", d);
  assert_true(fc_exists(p));
  fc_rmdir(d);
}

static void test_experiment_schemes(void **u) {
  (void)u;
  char d[128], p[300];
  fc_tmpdir(d, sizeof d, "experiment", "sch");
  run_experiment("../analysis/validate_6_schemes.ini", d);
  snprintf(p, sizeof p, "%s/schemes.csv", d);
  assert_true(fc_file_has(p, "ED raised to 1.0 kg"));
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "### brook, hook posture"));
  fc_rmdir(d);
}

/* ---- pinch: a longer FDS moment arm gives more force per newton */
typedef struct {
  double fmax[2][3];
} pin;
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
  pin q;
  memset(&q, 0, sizeof q);
  assert_true(run_table("../analysis/validate_7_pinch.ini", "pin", "pinch.csv", d, sizeof d, pinch_row, &q) > 0);
  for (int m = 0; m < 2; m++) {
    assert_true(q.fmax[m][0] > 0.5);
    assert_true(q.fmax[m][1] > q.fmax[m][0] && q.fmax[m][2] > q.fmax[m][1]);
  }
  /* two sets: the report compares them */
  snprintf(p, sizeof p, "%s/report.md", d);
  assert_true(fc_file_has(p, "## How much the moment-arm model matters"));
  assert_true(fc_file_has(p, "- **FDS pinch**: slope"));
  fc_rmdir(d);
}

/* ---- the report builder on a tiny run: sections in order, every figure it links exists */
static void test_report_builder(void **u) {
  (void)u;
  char d[128], err[1024];
  fc_tmpdir(d, sizeof d, "experiment", "rep");
  fc_job j[2];
  assert_int_equal(fc_job_load("../analysis/validate_1_extensor.ini", &j[0], err, sizeof err), 0);
  assert_int_equal(fc_job_load("../analysis/validate_7_pinch.ini", &j[1], err, sizeof err), 0);
  for (int i = 0; i < 2; i++) {
    j[i].quick = 1;
    snprintf(j[i].models, sizeof j[i].models, "human");
  }
  fc_prov tp = fc_test_prov("experiment", NULL, 0);
  assert_int_equal(fc_experiment_validate(j, 2, &tp, d, 0, err, sizeof err), 0);
  char p[300];
  snprintf(p, sizeof p, "%s/report.md", d);
  FILE *f = fopen(p, "r");
  assert_non_null(f);
  static char buf[1 << 18];
  size_t k = fread(buf, 1, sizeof buf - 1, f);
  buf[k] = 0;
  fclose(f);
  char *a = strstr(buf, "## Extensor tension distribution"),
       *b = strstr(buf, "## FDS tension against fingertip force in a pinch");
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
  assert_null(strstr(buf, "## How much the moment-arm model matters")); /* one set: nothing to compare */
  /* a second run into the same folder without force is refused */
  assert_int_equal(fc_experiment_validate(j, 2, &tp, d, 0, err, sizeof err), FC_RC_BADINPUT);
  fc_rmdir(d);
}

static void test_validate_bad_input(void **u) {
  (void)u;
  char d[128], args[400];
  fc_tmpdir(d, sizeof d, "experiment", "bad");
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

int test_experiment_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_experiment_extensor),  cmocka_unit_test(test_experiment_coupling),
      cmocka_unit_test(test_experiment_excursion), cmocka_unit_test(test_experiment_multi),
      cmocka_unit_test(test_experiment_tipforce),  cmocka_unit_test(test_experiment_schemes),
      cmocka_unit_test(test_experiment_pinch),     cmocka_unit_test(test_report_builder),
      cmocka_unit_test(test_validate_bad_input),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("experiments", t, NULL, NULL);
}
