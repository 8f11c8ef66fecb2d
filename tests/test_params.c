/* test_params.c: the parameter file format: every built-in set survives print -> load -> print
 * unchanged (values and checksum), a file can change the topology, and every bad file is
 * rejected with its file, line and field named: limits on every field (exit 2, nothing written), a key
 * or section twice, raw bytes shown escaped, a line longer than the reader's buffer. */
#include "fc_test.h"

#include <unistd.h>

static char tmpdir[256];

static int setup(void **st) {
  (void)st;
  return fc_scratch_make(tmpdir, sizeof tmpdir, "params");
}
static int teardown(void **st) {
  (void)st;
  return fc_scratch_remove(tmpdir);
}

static void test_round_trip(void **unused) {
  (void)unused;
  const char *sets[] = {"human", "brook", "vc1998", "act"};
  for (int s = 0; s < FC_N(sets); s++) {
    fc_model a, b;
    load_builtin(&a, sets[s]);
    char *t1 = fc_model_print(&a);
    char path[300], err[512];
    snprintf(path, sizeof path, "%s/%s.ini", tmpdir, sets[s]);
    fc_write_file(path, t1);
    if (fc_model_load(&b, path, err, sizeof err)) fail_msg("%s", err);
    char *t2 = fc_model_print(&b);
    assert_string_equal(t1, t2);
    assert_true(a.checksum == b.checksum);
    assert_int_equal(a.ne, b.ne);
    assert_int_equal(a.nn, b.nn);
    for (int k = 0; k < a.ne; k++) {
      assert_string_equal(a.el[k].name, b.el[k].name);
      assert_float_equal(a.el[k].K, b.el[k].K, 0);
      for (int j = 0; j < FC_NJ; j++) {
        assert_int_equal(a.el[k].cross[j].form, b.el[k].cross[j].form);
        assert_float_equal(a.el[k].cross[j].p[0], b.el[k].cross[j].p[0], 1e-12);
        assert_float_equal(a.el[k].cross[j].p[1], b.el[k].cross[j].p[1], 1e-12);
      }
    }
    for (int j = 0; j < FC_NJ; j++) {
      assert_float_equal(a.q0[j], b.q0[j], 1e-14);
      assert_float_equal(a.qmax[j], b.qmax[j], 1e-14);
    }
    free(t1);
    free(t2);
    fc_model_free(&a);
    fc_model_free(&b);
  }
  /* different sets have different checksums */
  fc_model h, v;
  load_builtin(&h, "human");
  load_builtin(&v, "vc1998");
  assert_true(h.checksum != v.checksum);
  fc_model_free(&h);
  fc_model_free(&v);
}

/* a copy carries its source's checksum without recomputing it, and that is the one a full finish
   of the copy computes; a member model (finished without its checksum) says 0 and is otherwise
   the same model: the same derived structure, the same solved state */
static void test_copy_and_member_checksums(void **unused) {
  (void)unused;
  const char *sets[] = {"human", "brook", "act"};
  for (int s = 0; s < FC_N(sets); s++) {
    fc_model a, b, c;
    char err[256];
    load_builtin(&a, sets[s]);
    assert_int_equal(fc_model_copy(&b, &a), 0);
    assert_true(b.checksum == a.checksum && a.checksum != 0);
    assert_int_equal(fc_model_finish(&b, err, sizeof err), 0);
    assert_true(b.checksum == a.checksum);
    assert_int_equal(fc_model_copy(&c, &a), 0);
    c.el[0].K *= 1.5; /* a parameter changed on a copy: finishing it gives the new set's checksum */
    assert_int_equal(fc_model_finish(&c, err, sizeof err), 0);
    assert_true(c.checksum != a.checksum);
    assert_int_equal(fc_model_finish_member(&c, err, sizeof err), 0);
    assert_true(c.checksum == 0);
    fc_model_free(&c);
    assert_int_equal(fc_model_copy(&c, &a), 0);
    assert_int_equal(fc_model_finish_member(&c, err, sizeof err), 0);
    assert_true(c.checksum == 0);
    assert_int_equal(c.convex, a.convex);
    fc_load ld;
    load_of(&a, &ld, "FDP=weight:20 ED=weight:5 DI=weight:4");
    fc_state sa, sc;
    assert_int_equal(fc_solve(&a, &ld, 0, &sa), FC_CONVERGED);
    assert_int_equal(fc_solve(&c, &ld, 0, &sc), FC_CONVERGED);
    for (int k = 0; k < fc_nvars(&a); k++) assert_true(sa.v[k] == sc.v[k]);
    /* a rest angle set outside its joint's range (a fit's or a population's value, not a file's)
       makes the model invalid, with the joint and the range named; at the range's end it is taken */
    fc_model_free(&c);
    assert_int_equal(fc_model_copy(&c, &a), 0);
    c.q0[FC_PIP] = c.qmax[FC_PIP] + 0.01;
    assert_int_equal(fc_model_finish_member(&c, err, sizeof err), -1);
    assert_non_null(strstr(err, "joint pip: rest angle"));
    assert_non_null(strstr(err, "outside the joint's range"));
    c.q0[FC_PIP] = c.qmax[FC_PIP];
    assert_int_equal(fc_model_finish_member(&c, err, sizeof err), 0);
    /* so is any value a parameter file could not hold (its set would not read back) */
    const double K0 = c.el[0].K;
    c.el[0].K = 2e6;
    assert_int_equal(fc_model_finish_member(&c, err, sizeof err), -1);
    char want[200];
    snprintf(want, sizeof want, "element %s: stiffness_N_per_mm = 2e+06: outside 1e-09..1e+06 N/mm", c.el[0].name);
    if (!strstr(err, want)) fail_msg("'%s' is not '%s'", err, want);
    c.el[0].K = K0;
    c.seg[1] = 0.7;
    assert_int_equal(fc_model_finish_member(&c, err, sizeof err), -1);
    assert_non_null(strstr(err, "segment 2 length 0.7 mm: outside 1..1000 mm"));
    c.seg[1] = 1;
    assert_int_equal(fc_model_finish_member(&c, err, sizeof err), 0);
    fc_model_free(&a);
    fc_model_free(&b);
    fc_model_free(&c);
  }
}

/* a printed set's text under a name of its own (the same length, so that lines and offsets stay):
   a changed copy that kept a built-in set's name is refused */
static void rename_set(char *text, const char *builtin) {
  char from[64];
  snprintf(from, sizeof from, "\nname = %s\n", builtin);
  char *p = strstr(text, from);
  assert_non_null(p);
  for (size_t k = 8; k < strlen(from) - 1; k++) p[k] = 'x';
}

/* replace the first occurrence of `from` in the human set's text (renamed) by `to`, write it, load it */
static int load_edited(const char *from, const char *to, char *err, size_t n, int *line_of_edit) {
  fc_model m;
  load_builtin(&m, "human");
  char *t = fc_model_print(&m);
  fc_model_free(&m);
  rename_set(t, "human");
  char *p = strstr(t, from);
  assert_non_null(p);
  size_t pre = (size_t)(p - t);
  char *out = malloc(strlen(t) + strlen(to) + 1);
  memcpy(out, t, pre);
  strcpy(out + pre, to);
  strcat(out, p + strlen(from));
  int line = 1;
  for (size_t i = 0; i < pre; i++)
    if (t[i] == '\n') line++;
  if (line_of_edit) *line_of_edit = line;
  char path[300];
  snprintf(path, sizeof path, "%s/edited.ini", tmpdir);
  fc_write_file(path, out);
  free(t);
  free(out);
  fc_model r;
  int rc = fc_model_load(&r, path, err, n);
  if (!rc) fc_model_free(&r);
  return rc;
}

static void expect_error(const char *from, const char *to, const char *must_contain, int check_line) {
  char err[512], want[64];
  int line;
  assert_int_equal(load_edited(from, to, err, sizeof err, &line), -1);
  if (!strstr(err, must_contain)) fail_msg("error '%s' does not contain '%s'", err, must_contain);
  if (check_line) {
    /* the line of the edit, or of the first key below an edited section header */
    char want2[64];
    snprintf(want, sizeof want, "edited.ini:%d:", line);
    snprintf(want2, sizeof want2, "edited.ini:%d:", line + 1);
    if (!strstr(err, want) && !(to[0] == '[' && strstr(err, want2)))
      fail_msg("error '%s' does not name line %d", err, line);
  }
}

static void test_bad_files(void **unused) {
  (void)unused;
  expect_error("rest_deg = 26", "rest_deg = abc", "expected a finite number", 1);
  expect_error("rest_deg = 26", "rest_deg = nan", "expected a finite number", 1);
  expect_error("max_deg = 110", "max_deg = 500", "outside", 1);
  expect_error("rest_deg = 26", "rest_dge = 26", "unknown key", 1);
  expect_error("[tendon LUM]", "[tendon LUMB]", "unknown tendon", 1);
  expect_error("stiffness_N_per_mm = 120", "stiffness_N_per_mm = -120", "outside", 1);
  expect_error("to = ep3", "to = ep4", "expected a tendon", 0);
  expect_error("pip = const 6.5", "pip = pulley 10 2", "geometric limit", 1);
  expect_error("pip = const 6.5", "pip = table 0:6 30:6.5 60:7", "range of motion", 1);
  expect_error("pip = const 6.5", "pip = elastic 6.5", "expected a crossing form", 1);
  expect_error("min_deg = 0\nmax_deg = 110", "min_deg = 110\nmax_deg = 0", "range min", 0);
  expect_error("[joint dip]", "[joint dop]", "unknown joint", 1);
  expect_error("nodes = t ip23 id23 L23 ep3 ed3", "nodes = t ip23 id23 L23 ep3 ed3 spare", "node spare", 0);
  /* a file that is not INI */
  char err[512];
  fc_model m;
  assert_int_equal(fc_model_load(&m, "data/bad_syntax.ini", err, sizeof err), -1);
  assert_non_null(strstr(err, "data/bad_syntax.ini:3:"));
  assert_int_equal(fc_model_load(&m, "data/does_not_exist.ini", err, sizeof err), -1);
  assert_non_null(strstr(err, "cannot open"));
  assert_int_equal(fc_model_open(&m, "humanoid", err, sizeof err), -1);
  assert_non_null(strstr(err, "not a built-in set"));
  /* a changed copy of a built-in set under its name: refused at the name's line, naming both
     checksums; the unchanged copy is taken, and is the built-in set */
  load_builtin(&m, "human");
  char *t = fc_model_print(&m);
  char path[300];
  snprintf(path, sizeof path, "%s/copy.ini", tmpdir);
  fc_write_file(path, t);
  fc_model c;
  assert_int_equal(fc_model_load(&c, path, err, sizeof err), 0);
  assert_true(c.checksum == m.checksum);
  fc_model_free(&c);
  char *k = strstr(t, "stiffness_Nmm_per_rad = 290");
  assert_non_null(k);
  memcpy(k + strlen("stiffness_Nmm_per_rad = "), "291", 3);
  fc_write_file(path, t);
  assert_int_equal(fc_model_load(&c, path, err, sizeof err), -1);
  assert_non_null(
      strstr(err, "copy.ini:3: [model] name = human: the name of a built-in set, but these are not its parameters"));
  char want[64];
  snprintf(want, sizeof want, "the built-in's fnv1a64:%016llx", (unsigned long long)m.checksum);
  assert_non_null(strstr(err, want));
  /* under a name of its own it is taken */
  rename_set(t, "human");
  fc_write_file(path, t);
  assert_int_equal(fc_model_load(&c, path, err, sizeof err), 0);
  assert_true(c.checksum != m.checksum);
  fc_model_free(&c);
  free(t);
  fc_model_free(&m);
}

static void test_topology_from_file(void **unused) {
  (void)unused;
  /* the vc1998 topology written out and read back is the built-in vc1998 */
  fc_model v, r;
  load_builtin(&v, "vc1998");
  char *t = fc_model_print(&v);
  char path[300], err[512];
  snprintf(path, sizeof path, "%s/vc.ini", tmpdir);
  fc_write_file(path, t);
  free(t);
  assert_int_equal(fc_model_load(&r, path, err, sizeof err), 0);
  assert_true(r.checksum == v.checksum);
  /* and a file can add an element: a second lumbrical slip into the radial band (a set of its own
     name: it is not vc1998 any more) */
  t = fc_model_print(&v);
  rename_set(t, "vc1998");
  fc_write_file(path, t);
  free(t);
  FILE *f = fopen(path, "a");
  fputs("\n[element L4]\nfrom = L23\nto = ed3\nstiffness_N_per_mm = 40\npip = const -2.54\n", f);
  fclose(f);
  fc_model_free(&r);
  assert_int_equal(fc_model_load(&r, path, err, sizeof err), 0);
  assert_int_equal(r.ne, 16);
  assert_true(r.checksum != v.checksum);
  fc_model_free(&r);
  fc_model_free(&v);
}

static void test_postures(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  double q[4];
  char err[512];
  assert_int_equal(fc_posture_parse(&m, "hook", q, err, sizeof err), 0);
  assert_float_equal(q[FC_MCP], -30 * DEG, 1e-12);
  assert_float_equal(q[FC_PIP], 95 * DEG, 1e-12);
  assert_int_equal(fc_posture_parse(&m, "0,45,45,10", q, err, sizeof err), 0);
  assert_float_equal(q[FC_PIP], 45 * DEG, 1e-12);
  assert_int_equal(fc_posture_parse(&m, "data/bad_posture.ini", q, err, sizeof err), -1);
  assert_non_null(strstr(err, "data/bad_posture.ini:5: pip_deg = 130: outside 0..110 deg"));
  assert_int_equal(fc_posture_parse(&m, "0,45,45", q, err, sizeof err), -1);
  assert_int_equal(fc_posture_parse(&m, "0,45,nan,10", q, err, sizeof err), -1);
  assert_int_equal(fc_posture_parse(&m, "no_such_posture", q, err, sizeof err), -1);
  /* ab beyond the flexion-dependent limit at MCP 90 */
  assert_int_equal(fc_posture_parse(&m, "10,90,0,0", q, err, sizeof err), -1);
  assert_non_null(strstr(err, "flexion-dependent"));
  fc_model_free(&m);
}

/* every field of the parameter table: a value outside its limits (or not on/off, or not whole)
   in the printed human set is refused with the file's line, the key and the unit; the value at
   its limit is taken and prints back as it was given */
static void test_field_table(void **unused) {
  (void)unused;
  fc_model m;
  load_builtin(&m, "human");
  char *txt = fc_model_print(&m);
  rename_set(txt, "human");
  char path[200], err[1200];
  snprintf(path, sizeof path, "/tmp/fc_params_table_%d.ini", (int)getpid());
  for (int k = 0; k < fc_model_nfields; k++) {
    const fc_pfield *p = &fc_model_fields[k];
    /* the key's first line in its section */
    char sec[40], *at = NULL;
    snprintf(sec, sizeof sec, "\n[%s", p->section);
    char *s0 = strstr(txt, sec);
    assert_non_null(s0);
    char key[80];
    snprintf(key, sizeof key, "\n%s = ", p->key);
    at = strstr(s0, key);
    if (!at) {
      fail_msg("%s: not printed in [%s]", p->key, p->section);
      return;
    }
    char *eol = strchr(at + 1, '\n');
    int line = 1;
    for (char *c = txt; c <= at; c++) line += *c == '\n';
    for (int pass = 0; pass < 2; pass++) {
      char val[64];
      if (p->type == FC_PF_ONOFF) snprintf(val, sizeof val, "%s", pass ? "off" : "maybe");
      else if (p->type == FC_PF_INT) snprintf(val, sizeof val, "%s", pass ? "7" : "2.5");
      else snprintf(val, sizeof val, "%.17g", pass ? p->hi : (p->hi > 0 ? p->hi * 2 + 1 : p->hi + 1));
      FILE *f = fopen(path, "w");
      fprintf(f, "%.*s\n%s = %s%s", (int)(at - txt), txt, p->key, val, eol);
      fclose(f);
      fc_model g;
      int rc = fc_model_load(&g, path, err, sizeof err);
      if (pass == 0) {
        char want[200];
        snprintf(want, sizeof want, ":%d: ", line);
        if (rc == 0 || !strstr(err, want) || !strstr(err, p->key) || (p->type == FC_PF_NUM && !strstr(err, p->unit)))
          fail_msg("%s = %s: expected a refusal at line %d naming the key and %s, got %d: %s", p->key, val, line,
                   p->unit, rc, rc ? err : "");
      } else {
        /* at the limit: taken (the set may still be refused as a whole, e.g. a rest angle outside its range) */
        if (rc == 0) {
          char *t2 = fc_model_print(&g);
          char want[200];
          if (p->type == FC_PF_NUM) snprintf(want, sizeof want, "\n%s = %.12g\n", p->key, p->hi);
          else snprintf(want, sizeof want, "\n%s = %s\n", p->key, val);
          if (!strstr(t2, want)) fail_msg("%s: printed back differently (wanted '%s')", p->key, want + 1);
          free(t2);
          fc_model_free(&g);
        } else {
          char own[120];
          snprintf(own, sizeof own, "outside %g..%g %s", p->lo, p->hi, p->unit);
          if (strstr(err, own)) fail_msg("%s = %s: the limit itself refused: %s", p->key, val, err);
        }
      }
    }
  }
  unlink(path);
  free(txt);
  fc_model_free(&m);
}

/* the command line's bad-input checks, run in this group's scratch folder */
static void expect_bad(const char *args, const char *must, const char *not_made) {
  fc_expect_bad(fc_test_exe(), tmpdir, args, must, not_made);
}
static int run(const char *args, char *buf, size_t n) {
  char out[600];
  snprintf(out, sizeof out, "%s/out.txt", tmpdir);
  return fc_run_capture(fc_test_exe(), tmpdir, args, out, buf, n);
}
static void human_with(const char *file, const char *old, const char *new_text) {
  fc_human_with(fc_test_exe(), tmpdir, file, old, new_text);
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
  /* a number is decimal: a hexadecimal float, inf or nan is refused wherever a number is read */
  expect_bad("solve FDP=weight:0x1p2", "expected weight:N", NULL);
  expect_bad("solve --from 0,45,45,0x10 FDP=weight:5", "expected four angles", NULL);
  human_with("hex.ini", "rest_deg = 26", "rest_deg = 0x1A");
  expect_bad("solve --model hex.ini FDP=weight:5", "rest_deg = 0x1A: expected a finite number", NULL);
  expect_bad("reach --samples 0x10 --out hx", "--samples 0x10", "hx");
  expect_bad("map --dip ratio:0x1p-1 --out hx", "--dip ratio:0x1p-1", "hx");
  human_with("hexpas.ini", "[joint mcp]", "[joint mcp]\npassive_double_exp = 2 5 60 2 5 0x0");
  expect_bad("solve --model hexpas.ini FDP=weight:5", "passive_double_exp", NULL);
  /* network names: a letter, then letters, digits or _ (a comma would break a table's columns) */
  human_with("elname.ini", "[element EP3]", "[element EP,3]");
  expect_bad("solve --model elname.ini FDP=weight:5", "an element name is a letter, then letters, digits or _", NULL);
  human_with("nodename.ini", "nodes = t ip23", "nodes = t.1 ip23");
  expect_bad("solve --model nodename.ini FDP=weight:5", "a node name is a letter", NULL);
  /* an output never replaces a device (as root, --out /dev/null was renamed over) */
  expect_bad("solve FDP=weight:5 --out /dev/null", "--out /dev/null: not a regular file", NULL);
  {
    struct stat st;
    assert_int_equal(stat("/dev/null", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
  }
  /* a path is refused when too long, never cut */
  {
    char longout[700] = "design ../analysis/design_key_pinch.ini --out ";
    size_t l = strlen(longout);
    memset(longout + l, 'a', 600);
    longout[l + 600] = 0;
    expect_bad(longout, "--out: longer than 511 characters", NULL);
  }
  /* the network as a graph: a muscle arising on the node it feeds, an element joining a place to itself */
  human_with("loop.ini", "from = LUM\nto = L23\n", "from = LUM\nto = L23\norigin = L23\n");
  expect_bad("solve --model loop.ini FDP=weight:5", "origin = L23: the node this element feeds", NULL);
  human_with("self.ini", "from = t\nto = middle\n", "from = middle\nto = middle\n");
  expect_bad("solve --model self.ini FDP=weight:5", "from = to = middle: an element joins two different places", NULL);
  /* a list option: no empty item, no name twice */
  expect_bad("forces --posture flexed --without LUM,,DI --out wo", "none empty", "wo");
  expect_bad("forces --posture flexed --without LUM,DI, --out wo", "none empty", "wo");
  expect_bad("forces --posture flexed --without LUM,LUM --out wo", "LUM is named twice", "wo");
  expect_bad("solve --sens '' FDP=weight:5", "none empty", NULL);
  expect_bad("solve --sens P.mcp,,P.pip FDP=weight:5", "none empty", NULL);
  expect_bad("solve --sens P.mcp,P.mcp FDP=weight:5", "P.mcp is named twice", NULL);
  /* a parameter the run does not have */
  expect_bad("solve --sens contact.k_env FDP=weight:5", "acts only in contact", NULL);
  expect_bad("solve --contact pin --sens contact.k_rot FDP=weight:5", "only with --contact weld", NULL);
  /* a weight is capped like a pull */
  expect_bad("solve FDP=weight:1e9", "weight outside 0..10000 N", NULL);
  /* a posture file with a key twice */
  char p[600];
  snprintf(p, sizeof p, "%s/post.ini", tmpdir);
  fc_write_file(p, "[posture]\nab_deg = 0\nmcp_deg = 40\npip_deg = 40\npip_deg = 50\ndip_deg = 10\n");
  expect_bad("solve --from post.ini FDP=weight:5", "post.ini:5: [posture] pip_deg = 50: pip_deg is given a second time",
             NULL);
}

/* lines are read whole up to 1000 characters, past inih's own 200-byte buffer: a 209-character
   comment ending in `mcp_deg = 80` stays a comment (before, its end was read as a key and moved
   the posture), a 300-character value reaches the reader whole (leading zeros: still 40), an
   inline comment after a value is dropped as on a short line; a longer line, and a header or
   key's name that does not fit inih's buffer, are refused with the line */
static void test_long_lines(void **unused) {
  (void)unused;
  char p[600], text[4000], ref[8192], buf[8192];
  snprintf(p, sizeof p, "%s/longpost.ini", tmpdir);
  const char *post = "[posture]\nab_deg = 0\nmcp_deg = 40\npip_deg = 40\ndip_deg = 10\n";
  fc_write_file(p, post);
  assert_int_equal(run("solve --from longpost.ini FDP=weight:5", ref, sizeof ref), 0);
  char pad[1100];
  memset(pad, 'x', sizeof pad - 1);
  pad[sizeof pad - 1] = 0;
  snprintf(text, sizeof text, "# %.200s mcp_deg = 80\n%s", pad, post);
  fc_write_file(p, text);
  assert_int_equal(run("solve --from longpost.ini FDP=weight:5", buf, sizeof buf), 0);
  assert_string_equal(buf, ref);
  snprintf(text, sizeof text, "# %.996s\n%s", pad, post); /* 998 characters */
  fc_write_file(p, text);
  assert_int_equal(run("solve --from longpost.ini FDP=weight:5", buf, sizeof buf), 0);
  assert_string_equal(buf, ref);
  char zeros[400];
  memset(zeros, '0', 300);
  zeros[300] = 0;
  snprintf(text, sizeof text, "[posture]\nab_deg = 0\nmcp_deg = %s40   ; %.250s\npip_deg = 40\ndip_deg = 10\n", zeros,
           pad);
  fc_write_file(p, text);
  assert_int_equal(run("solve --from longpost.ini FDP=weight:5", buf, sizeof buf), 0);
  assert_string_equal(buf, ref);
  snprintf(text, sizeof text, "[posture]\nab_deg = 0\nmcp_deg = %s80\npip_deg = 40\ndip_deg = 10\n", zeros);
  fc_write_file(p, text);
  assert_int_equal(run("solve --from longpost.ini FDP=weight:5", buf, sizeof buf), 0);
  assert_string_not_equal(buf, ref);                      /* the long value is read, not dropped */
  snprintf(text, sizeof text, "# %.999s\n%s", pad, post); /* 1001 characters */
  fc_write_file(p, text);
  expect_bad("solve --from longpost.ini FDP=weight:5",
             "longpost.ini:1: the line is 1001 characters long, longer than the 1000 the reader takes", NULL);
  snprintf(text, sizeof text, "[posture]\n%.300s = 4\n", pad);
  fc_write_file(p, text);
  expect_bad("solve --from longpost.ini FDP=weight:5", "longpost.ini:2: the line is 304 characters long: a section",
             NULL);
}

int test_params_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_round_trip),         cmocka_unit_test(test_copy_and_member_checksums),
      cmocka_unit_test(test_bad_files),          cmocka_unit_test(test_field_table),
      cmocka_unit_test(test_topology_from_file), cmocka_unit_test(test_postures),
      cmocka_unit_test(test_parameter_limits),   cmocka_unit_test(test_long_lines),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("parameter files and postures", t, setup, teardown);
}
