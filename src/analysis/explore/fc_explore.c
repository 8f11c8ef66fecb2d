/* fc_explore.c: the explorer's API (fc_explore.h). */
#include "fc_explore.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdio_ext.h>
#include <stdlib.h>
#include <string.h>

#include "fc_job.h"
#include "fc_paths.h"
#include <sys/stat.h>

#include "fc_dyn.h"
#include "fc_forces.h"
#include "fc_hull.h"
#include "fc_ini.h"
#include "fc_lp.h"
#include "fc_posture.h"
#include "fc_coupling.h"
#include "fc_reach.h"
#include "fc_render.h"
#include "fc_state.h"

static const double DEG = M_PI / 180.0;
static const char *const BUILTIN[] = {"human", "brook", "vc1998", "act"};

const char *fc_explore_web_dir(void) {
  const char *e = getenv("FINGERCAP_WEB");
  return e && *e ? e : fc_paths_data_dir("web");
}

/* ---------------------------------------------------------------- models */

/* a name the models folder offers: letters, digits, '_', '-' and '.', no path */
static int plain_name(const char *s) {
  if (!*s || strlen(s) > 200 || s[0] == '.') return 0;
  for (const char *p = s; *p; p++)
    if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-' && *p != '.') return 0;
  return strstr(s, "..") == NULL;
}

static int is_builtin(const char *s) {
  for (size_t i = 0; i < sizeof BUILTIN / sizeof *BUILTIN; i++)
    if (!strcmp(s, BUILTIN[i])) return 1;
  return 0;
}

/* the file of a model of the models folder: NAME.ini or NAME/params.ini; 0 or -1 */
static int model_file(const fc_explore *x, const char *name, char *path, size_t n) {
  struct stat st;
  snprintf(path, n, "%s/%s.ini", x->models_dir, name);
  if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) return 0;
  snprintf(path, n, "%s/%s/params.ini", x->models_dir, name);
  if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) return 0;
  return -1;
}

/* the model of that name, read once and kept (read-only afterwards) */
static const fc_model *get_model(fc_explore *x, const char *name, char *err, size_t errsz) {
  if (!name || !*name) name = x->default_model;
  const fc_model *found = NULL;
  pthread_mutex_lock(&x->lock);
  for (int i = 0; i < x->nm; i++)
    if (!strcmp(x->mname[i], name)) found = x->m[i];
  pthread_mutex_unlock(&x->lock);
  if (found) return found;
  fc_model *m = calloc(1, sizeof *m);
  if (!m) {
    snprintf(err, errsz, "out of memory");
    return NULL;
  }
  char path[1400], msg[1024];
  int rc;
  if (is_builtin(name)) rc = fc_model_builtin(m, name);
  else if ((!strcmp(name, x->default_model) || x->files) && !plain_name(name))
    rc = fc_model_open(m, name, msg, sizeof msg) ? -2 : 0;
  else if (x->files && model_file(x, name, path, sizeof path)) /* the library: a file by name, here or as named */
    rc = fc_model_open(m, name, msg, sizeof msg) ? -2 : 0;
  else if (!plain_name(name)) {
    snprintf(err, errsz, "model '%.200s': expected a built-in set or a model name of the models folder (no path)",
             name);
    free(m);
    return NULL;
  } else if (model_file(x, name, path, sizeof path)) {
    snprintf(err, errsz, "model '%.200s': no such model (see /api/models)", name);
    free(m);
    return NULL;
  } else rc = fc_model_load(m, path, msg, sizeof msg) ? -2 : 0;
  if (rc) {
    snprintf(err, errsz, "model '%.200s': %s", name, rc == -2 ? msg : "cannot build");
    free(m);
    return NULL;
  }
  pthread_mutex_lock(&x->lock);
  for (int i = 0; i < x->nm; i++)
    if (!strcmp(x->mname[i], name)) {
      found = x->m[i];
      break;
    } /* another request was quicker */
  if (!found && x->nm < FC_EXPLORE_MAXMODELS) {
    snprintf(x->mname[x->nm], sizeof x->mname[0], "%s", name);
    x->m[x->nm++] = m;
    found = m;
    m = NULL;
  }
  pthread_mutex_unlock(&x->lock);
  if (m) {
    fc_model_free(m);
    free(m);
  }
  if (!found) snprintf(err, errsz, "too many models open (at most %d)", FC_EXPLORE_MAXMODELS);
  return found;
}

int fc_explore_init(fc_explore *x, const char *web_dir, const char *models_dir, const char *default_model, char *err,
                    size_t errsz) {
  memset(x, 0, sizeof *x);
  pthread_mutex_init(&x->lock, NULL);
  snprintf(x->web_dir, sizeof x->web_dir, "%s", web_dir ? web_dir : "");
  snprintf(x->models_dir, sizeof x->models_dir, "%s", models_dir);
  snprintf(x->default_model, sizeof x->default_model, "%s", default_model);
  if (web_dir) { /* the page (NULL: the API only, as the library serves it) */
    char p[1200];
    snprintf(p, sizeof p, "%s/index.html", web_dir);
    struct stat st;
    if (stat(p, &st)) {
      snprintf(err, errsz, "%s: the explorer's page is missing (FINGERCAP_WEB names its folder)", p);
      return -1;
    }
    snprintf(p, sizeof p, "%s/node_modules/three/build/three.module.js", web_dir);
    if (stat(p, &st)) {
      snprintf(err, errsz, "%s: three.js is not installed (make deps installs it)", p);
      return -1;
    }
  }
  char msg[1200];
  if (!get_model(x, default_model, msg, sizeof msg)) {
    snprintf(err, errsz, "%s", msg);
    return -1;
  }
  return 0;
}

void fc_explore_free(fc_explore *x) {
  for (int i = 0; i < x->nm; i++) {
    fc_model_free(x->m[i]);
    free(x->m[i]);
  }
  x->nm = 0;
  pthread_mutex_destroy(&x->lock);
}

/* ---------------------------------------------------------------- replies */

typedef struct {
  char *buf;
  size_t len;
  FILE *f;
} mem;

static FILE *mem_open(mem *b) {
  b->buf = NULL;
  b->len = 0;
  b->f = open_memstream(&b->buf, &b->len);
  if (b->f) __fsetlocking(b->f, FSETLOCKING_BYCALLER); /* one thread writes it: no lock a character */
  return b->f;
}

/* a JSON reply begun: the memory stream, the writer on it, the top-level object open */
static void reply_open(mem *b, fc_json *j, int lines) {
  fc_json_begin(j, mem_open(b), lines);
  fc_json_obj(j, NULL);
}

static void mem_reply(mem *b, fc_http_reply *out, int status) {
  fclose(b->f);
  out->status = status;
  out->ctype = "application/json";
  out->body = b->buf;
  out->len = b->len;
}

static const char *arg(int n, const char *const *k, const char *const *v, const char *key) {
  for (int i = 0; i < n; i++)
    if (!strcmp(k[i], key)) return v[i];
  return NULL;
}

/* every argument must be one the call knows (or a tendon of the model, where tendons is set) */
static int check_args(int n, const char *const *k, const char *const *known, const fc_model *tendons, char *err,
                      size_t errsz) {
  for (int i = 0; i < n; i++) {
    int ok = 0;
    for (int j = 0; known[j]; j++)
      if (!strcmp(k[i], known[j])) ok = 1;
    if (!ok && tendons && fc_tendon_index(tendons, k[i]) >= 0) ok = 1;
    for (int j = 0; j < i && ok; j++)
      if (!strcmp(k[i], k[j])) {
        snprintf(err, errsz, "argument %.60s given twice", k[i]);
        return -1;
      }
    if (!ok) {
      char esc[200];
      fc_ini_escape(k[i], esc, sizeof esc);
      snprintf(err, errsz, "unknown argument '%.100s'", esc);
      return -1;
    }
  }
  return 0;
}

static int onoff(const char *v, int *out) {
  if (!v) {
    *out = 0;
    return 0;
  }
  if (!strcmp(v, "1") || !strcmp(v, "on") || !strcmp(v, "true")) {
    *out = 1;
    return 0;
  }
  if (!strcmp(v, "0") || !strcmp(v, "off") || !strcmp(v, "false") || !*v) {
    *out = 0;
    return 0;
  }
  return -1;
}

/* a vector of three in %.9g */
static void vec9(fc_json *j, const char *key, const double *v) {
  fc_json_arr(j, key);
  for (int c = 0; c < 3; c++) fc_json_numf(j, NULL, "%.9g", v[c]);
  fc_json_end(j);
}

/* the command line argument as the shell reads it: quoted when it holds anything but plain characters */
static void shell_word(FILE *f, const char *s) {
  int plain = *s != 0;
  for (const char *p = s; *p; p++)
    if (!isalnum((unsigned char)*p) && !strchr(",.:=_-/+", *p)) plain = 0;
  if (plain) {
    fputs(s, f);
    return;
  }
  fputc('\'', f);
  for (const char *p = s; *p; p++) {
    if (*p == '\'') fputs("'\\''", f);
    else fputc(*p, f);
  }
  fputc('\'', f);
}

/* the call's model, every argument checked against the call's (and, with tendons, the model's
   tendon names); NULL with the 400 reply made */
static const fc_model *api_model(fc_explore *x, int n, const char *const *k, const char *const *v,
                                 const char *const *known, int tendons, fc_http_reply *out) {
  char err[1400];
  const fc_model *m = get_model(x, arg(n, k, v, "model"), err, sizeof err);
  if (!m) {
    fc_http_error(out, 400, err);
    return NULL;
  }
  if (check_args(n, k, known, tendons ? m : NULL, err, sizeof err)) {
    fc_http_error(out, 400, err);
    return NULL;
  }
  return m;
}

/* the equivalent command line, begun: "fingercap SUB [--model M]" into a memory stream */
static FILE *cmd_open(char **buf, size_t *len, const char *sub, const char *model) {
  FILE *cf = open_memstream(buf, len);
  fprintf(cf, "fingercap %s", sub);
  if (model && *model && strcmp(model, "human")) {
    fprintf(cf, " --model ");
    shell_word(cf, model);
  }
  return cf;
}

/* a posture the explorer takes: a shipped posture's name (letters, digits, _ and -) or four angles
   ab,mcp,pip,dip; never a file (a name with '/', a '.' or ".ini" would be opened as a path from the
   server's working folder) */
static int posture_arg_ok(const char *s) {
  if (!*s) return 0;
  int comma = 0;
  for (const char *p = s; *p; p++) comma += *p == ',';
  if (comma == 3) {
    for (const char *p = s; *p; p++)
      if (!isdigit((unsigned char)*p) && !strchr(",.+-eE ", *p)) return 0;
    return 1;
  }
  for (const char *p = s; *p; p++)
    if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-') return 0;
  return 1;
}

/* ---------------------------------------------------------------- /api/models, /api/postures */

/* one parameter set's entry of /api/models: its name, kind, checksum, tendons, ranges and rest angles */
static void model_entry(fc_json *j, const char *key, const char *name, const char *kind, const fc_model *m) {
  char sum[40];
  snprintf(sum, sizeof sum, "fnv1a64:%016llx", (unsigned long long)m->checksum);
  fc_json_obj(j, key);
  fc_json_str(j, "name", name);
  fc_json_str(j, "kind", kind);
  fc_json_str(j, "checksum", sum);
  fc_json_arr(j, "tendons");
  for (int t = 0; t < m->nt; t++) {
    fc_json_obj(j, NULL);
    fc_json_str(j, "name", m->tname[t]);
    fc_json_numf(j, "max_force_N", "%.6g", m->fmax[t]);
    fc_json_end(j);
  }
  fc_json_end(j);
  fc_json_obj(j, "range_deg");
  for (int q = 0; q < FC_NJ; q++) {
    fc_json_arr(j, fc_joint_name[q]);
    fc_json_numf(j, NULL, "%.6g", m->qmin[q] / DEG);
    fc_json_numf(j, NULL, "%.6g", m->qmax[q] / DEG);
    fc_json_end(j);
  }
  fc_json_end(j);
  fc_json_obj(j, "rest_deg");
  for (int q = 0; q < FC_NJ; q++) fc_json_numf(j, fc_joint_name[q], "%.6g", m->q0[q] / DEG);
  fc_json_end(j);
  fc_json_end(j);
}

static void api_models(fc_explore *x, fc_http_reply *out) {
  mem b;
  fc_json js, *j = &js;
  reply_open(&b, j, 0);
  fc_json_str(j, "default", x->default_model);
  fc_json_arr(j, "models");
  char names[64][256];
  int n = 0;
  for (size_t i = 0; i < sizeof BUILTIN / sizeof *BUILTIN; i++) snprintf(names[n++], sizeof names[0], "%s", BUILTIN[i]);
  if (!is_builtin(x->default_model)) snprintf(names[n++], sizeof names[0], "%s", x->default_model);
  DIR *d = opendir(x->models_dir);
  struct dirent *e;
  char found[64][256];
  int nf = 0;
  while (d && (e = readdir(d)) && nf < 64) {
    char nm[256], p[1400];
    snprintf(nm, sizeof nm, "%s", e->d_name);
    size_t l = strlen(nm);
    if (l > 4 && !strcmp(nm + l - 4, ".ini")) nm[l - 4] = 0;
    if (!plain_name(nm) || is_builtin(nm) || !strcmp(nm, x->default_model) || model_file(x, nm, p, sizeof p)) continue;
    int dup = 0;
    for (int i = 0; i < nf; i++)
      if (!strcmp(found[i], nm)) dup = 1;
    if (!dup) snprintf(found[nf++], sizeof found[0], "%s", nm);
  }
  if (d) closedir(d);
  /* the folder's in name order, so the list is the same on every machine */
  for (int i = 1; i < nf; i++)
    for (int j = i; j > 0 && strcmp(found[j - 1], found[j]) > 0; j--) {
      char t[256];
      memcpy(t, found[j], 256);
      memcpy(found[j], found[j - 1], 256);
      memcpy(found[j - 1], t, 256);
    }
  for (int i = 0; i < nf && n < 64; i++) memcpy(names[n++], found[i], sizeof names[0]);
  for (int i = 0; i < n; i++) {
    char err[1200];
    const fc_model *m = get_model(x, names[i], err, sizeof err);
    if (!m) continue; /* a file that does not load is not offered */
    model_entry(j, NULL, names[i], is_builtin(names[i]) ? "built-in" : "file", m);
  }
  fc_json_end(j);
  fc_json_end(j);
  mem_reply(&b, out, 200);
}

/* /api/model?model=M: one set's entry (the library's context: M may be a parameter file's path) */
static void api_model_one(fc_explore *x, int n, const char *const *k, const char *const *v, fc_http_reply *out) {
  static const char *const known[] = {"model", NULL};
  const fc_model *m = api_model(x, n, k, v, known, 0, out);
  if (!m) return;
  const char *name = arg(n, k, v, "model");
  if (!name || !*name) name = x->default_model;
  mem b;
  fc_json js, *j = &js;
  reply_open(&b, j, 0);
  model_entry(j, "model", name, is_builtin(name) ? "built-in" : "file", m);
  fc_json_end(j);
  mem_reply(&b, out, 200);
}

static void api_postures(fc_explore *x, fc_http_reply *out) {
  char err[1200];
  const fc_model *m = get_model(x, x->default_model, err, sizeof err);
  mem b;
  fc_json js, *j = &js;
  reply_open(&b, j, 0);
  fc_json_arr(j, "postures");
  DIR *d = opendir(fc_posture_dir());
  struct dirent *e;
  char names[64][256];
  int n = 0;
  while (d && (e = readdir(d)) && n < 64) {
    size_t l = strlen(e->d_name);
    if (l < 5 || strcmp(e->d_name + l - 4, ".ini") || !plain_name(e->d_name)) continue;
    snprintf(names[n], sizeof names[0], "%.*s", (int)(l - 4), e->d_name);
    n++;
  }
  if (d) closedir(d);
  for (int i = 1; i < n; i++)
    for (int j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
      char t[256];
      memcpy(t, names[j], 256);
      memcpy(names[j], names[j - 1], 256);
      memcpy(names[j - 1], t, 256);
    }
  for (int i = 0; i < n && m; i++) {
    double q[FC_NJ];
    char msg[1200];
    if (fc_posture_parse(m, names[i], q, msg, sizeof msg)) continue;
    fc_json_obj(j, NULL);
    fc_json_str(j, "name", names[i]);
    fc_json_obj(j, "deg");
    for (int a = 0; a < FC_NJ; a++) fc_json_numf(j, fc_joint_name[a], "%.6g", q[a] / DEG);
    fc_json_end(j);
    fc_json_end(j);
  }
  fc_json_end(j);
  fc_json_end(j);
  mem_reply(&b, out, 200);
}

/* ---------------------------------------------------------------- /api/solve */

int fc_explore_solve(fc_explore *x, int n, const char *const *k, const char *const *v, const fc_model **mout,
                     fc_load *ld, fc_state *st, int *status, char **cmdout, char *err, size_t errsz) {
  static const char *const known[] = {"model", "from", "lock", "contact", "friction", "kenv", NULL};
  if (cmdout) *cmdout = NULL;
  const fc_model *m = get_model(x, arg(n, k, v, "model"), err, errsz);
  if (!m) return 400;
  if (check_args(n, k, known, m, err, errsz)) return 400;
  *mout = m;
  int lock, friction;
  if (onoff(arg(n, k, v, "lock"), &lock)) {
    snprintf(err, errsz, "lock: expected 0 or 1");
    return 400;
  }
  if (onoff(arg(n, k, v, "friction"), &friction)) {
    snprintf(err, errsz, "friction: expected 0 or 1");
    return 400;
  }
  if (friction && !fc_model_has_friction(m)) {
    snprintf(err, errsz,
             "friction: model %s has no joint friction (every joint's values are 0), so the result would be the "
             "frictionless one; choose a set with friction (act)",
             m->name);
    return 400;
  }
  const char *from = arg(n, k, v, "from"), *contact = arg(n, k, v, "contact"), *kenv_s = arg(n, k, v, "kenv");
  if (contact && (!*contact || !strcmp(contact, "none"))) contact = NULL;
  if (lock && contact) {
    snprintf(err, errsz, "lock holds the posture; it does not combine with contact");
    return 400;
  }
  if (from && !*from) from = NULL;
  if (from && !posture_arg_ok(from)) {
    snprintf(err, errsz, "from: a named posture or four angles ab,mcp,pip,dip (no file paths)");
    return 400;
  }
  double kenv = -1;
  if (kenv_s && (fc_ini_number(kenv_s, &kenv) || !(kenv >= 1e-6 && kenv <= 1e9))) {
    snprintf(err, errsz, "kenv: expected a stiffness in N/mm, 1e-6..1e9");
    return 400;
  }
  char specs[FC_NT][64];
  const char *sp[FC_NT];
  int ns = 0;
  for (int t = 0; t < m->nt; t++) {
    const char *s = arg(n, k, v, m->tname[t]);
    if (!s) continue;
    /* TENDON=SPEC (the spec cut at 48 characters), built without printf: it is on every solve */
    size_t a = strlen(m->tname[t]), b = strnlen(s, 48);
    if (a + 1 + b >= sizeof specs[0]) a = sizeof specs[0] - 2 - b;
    memcpy(specs[ns], m->tname[t], a);
    specs[ns][a] = '=';
    memcpy(specs[ns] + a + 1, s, b);
    specs[ns][a + 1 + b] = 0;
    sp[ns] = specs[ns];
    ns++;
  }
  fc_solve_req rq = {
      lock ? NULL : from, lock ? (from ? from : "flexed") : NULL, contact, "contact", kenv, -1, sp, ns, NULL};
  /* a named posture: read once per model (the file is the shipped one; a name is never a path here) */
  const char *pname = rq.lock ? rq.lock : rq.from;
  double qn[FC_NJ];
  if (pname && !strchr(pname, ',') && strlen(pname) < 64) {
    int found = 0;
    pthread_mutex_lock(&x->lock);
    for (int i = 0; i < x->np && !found; i++)
      if (x->post_model[i] == m && !strcmp(x->post_name[i], pname)) {
        memcpy(qn, x->post_q[i], sizeof qn);
        found = 1;
      }
    pthread_mutex_unlock(&x->lock);
    if (!found) {
      if (fc_posture_parse(m, pname, qn, err, errsz)) return 400;
      pthread_mutex_lock(&x->lock);
      if (x->np < FC_EXPLORE_MAXPOST) {
        x->post_model[x->np] = m;
        snprintf(x->post_name[x->np], sizeof x->post_name[0], "%s", pname);
        memcpy(x->post_q[x->np++], qn, sizeof qn);
      }
      pthread_mutex_unlock(&x->lock);
    }
    rq.q = qn;
  }
  if (fc_state_req_load(m, &rq, ld, err, errsz)) return 400;
  if (!cmdout) goto solve; /* the typed call: no command line to show */
  /* the equivalent command line */
  char *cmd = NULL;
  size_t cl = 0;
  FILE *cf = cmd_open(&cmd, &cl, "solve", arg(n, k, v, "model"));
  if (rq.lock) {
    fprintf(cf, " --lock ");
    shell_word(cf, rq.lock);
  }
  if (rq.from) {
    fprintf(cf, " --from ");
    shell_word(cf, rq.from);
  }
  if (contact) {
    fprintf(cf, " --contact ");
    shell_word(cf, contact);
  }
  if (kenv > 0) fprintf(cf, " --kenv %g", kenv);
  if (friction) fprintf(cf, " --friction");
  for (int i = 0; i < ns; i++) {
    fputc(' ', cf);
    shell_word(cf, sp[i]);
  }
  fprintf(cf, " --json");
  fclose(cf);
  *cmdout = cmd;
solve:
  if (!status) return 0; /* the load alone (the batched solve makes its own from it) */
  if (friction || m->friction) {
    fc_seq_result sr;
    *status = fc_sequence_solve_friction(m, ld, lock, st, &sr);
  } else {
    *status = fc_solve(m, ld, lock, st);
  }
  return 0;
}

static void api_solve(fc_explore *x, int n, const char *const *k, const char *const *v, fc_http_reply *out) {
  char err[1400];
  const fc_model *m = NULL;
  fc_load ld;
  fc_state st;
  int s;
  char *cmd;
  /* geometry=0: the state's fields alone, without what the page draws (joint centres, axes, every
     element's path: most of the answer's bytes) */
  const char *kk[FC_HTTP_MAXARGS], *vv[FC_HTTP_MAXARGS];
  int nn = 0, geometry = 1;
  if (n > FC_HTTP_MAXARGS) { /* a library caller's: none left out unread */
    char m[80];
    snprintf(m, sizeof m, "too many arguments (at most %d)", FC_HTTP_MAXARGS);
    fc_http_error(out, 400, m);
    return;
  }
  for (int i = 0; i < n; i++)
    if (strcmp(k[i], "geometry")) kk[nn] = k[i], vv[nn++] = v[i];
  const char *g = arg(n, k, v, "geometry");
  if (g && onoff(g, &geometry)) {
    fc_http_error(out, 400, "geometry: expected 1 (the page's drawing data, the default) or 0 (the state alone)");
    return;
  }
  if (!g) geometry = 1;
  if (fc_explore_solve(x, nn, kk, vv, &m, &ld, &st, &s, &cmd, err, sizeof err)) {
    fc_http_error(out, 400, err);
    return;
  }
  mem b;
  fc_json js, *j = &js;
  reply_open(&b, j, 1);
  if (s != FC_CONVERGED) {
    fc_json_bool(j, "converged", 0);
    fc_json_str(j, "status", fc_solve_status_str(s));
    fc_json_int(j, "iterations", st.info.iterations);
    fc_json_numf(j, "residual", "%.6g",
                 st.info.residual_joint > st.info.residual_node ? st.info.residual_joint : st.info.residual_node);
    fc_json_str(j, "command", cmd);
    fc_json_end(j);
    free(cmd);
    mem_reply(&b, out, 200);
    return;
  }
  /* the fields of solve --json, then what the page draws */
  fc_state_json_fields(j, m, &ld, &st, cmd, NULL, NULL);
  free(cmd);
  if (!geometry) {
    fc_json_end(j);
    mem_reply(&b, out, 200);
    return;
  }
  const fc_netout *o = &st.net;
  fc_json_obj(j, "geometry");
  fc_json_arr(j, "joints_mm");
  for (int a = 0; a < FC_NJ; a++) vec9(j, NULL, o->kin.o[a]);
  fc_json_end(j);
  fc_json_arr(j, "axes");
  for (int a = 0; a < FC_NJ; a++) vec9(j, NULL, o->kin.z[a]);
  fc_json_end(j);
  vec9(j, "tip_mm", o->kin.tip);
  fc_json_arr(j, "distal_frame");
  for (int i = 0; i < 9; i++) fc_json_numf(j, NULL, "%.9g", o->kin.R[i]);
  fc_json_end(j);
  if (ld.contact) vec9(j, "force_base_N", st.f_base);
  else fc_json_null(j, "force_base_N");
  fc_json_arr(j, "elements");
  double paths[FC_MAXE][24][3];
  int npath[FC_MAXE];
  fc_render_paths(m, o, paths, npath);
  for (int e = 0; e < m->ne; e++) {
    double(*pts)[3] = paths[e];
    int np = npath[e];
    fc_json_obj(j, NULL);
    fc_json_str(j, "name", m->el[e].name);
    const char *tendon = NULL; /* the tendon whose input this element is, for the page's labels */
    for (int t = 0; t < m->nt; t++)
      if (m->input_el[t] == e) tendon = m->tname[t];
    if (tendon) fc_json_str(j, "tendon", tendon);
    else fc_json_null(j, "tendon");
    fc_json_numf(j, "tension_N", "%.9g", o->T[e]);
    fc_json_bool(j, "slack", o->delta[e] < 0);
    fc_json_arr(j, "path_mm");
    for (int i = 0; i < np; i++) vec9(j, NULL, pts[i]);
    fc_json_end(j);
    fc_json_end(j);
  }
  fc_json_end(j);
  fc_json_end(j);
  fc_json_end(j);
  mem_reply(&b, out, 200);
}

/* ---------------------------------------------------------------- /api/forces */

static void api_forces(fc_explore *x, int n, const char *const *k, const char *const *v, fc_http_reply *out) {
  /* the forces command's [bounds] keys too (TENDON_min_N, TENDON_max_N: fc_job_bounds_keys) */
  static const char *known[9 + 2 * FC_NT] = {"model",   "posture", "contact", "set",
                                             "without", "kenv",    "exact",   "threads"};
  for (int i = 0; fc_job_bounds_keys[i].key; i++) known[8 + i] = fc_job_bounds_keys[i].key;
  const fc_model *m = api_model(x, n, k, v, known, 0, out);
  if (!m) return;
  char err[1400];
  const char *post = arg(n, k, v, "posture"), *contact = arg(n, k, v, "contact"), *set = arg(n, k, v, "set"),
             *wo = arg(n, k, v, "without");
  if (!post || !*post) {
    fc_http_error(out, 400, "posture: needed (a named posture or four angles ab,mcp,pip,dip)");
    return;
  }
  if (!posture_arg_ok(post)) {
    fc_http_error(out, 400, "posture: a named posture or four angles ab,mcp,pip,dip (no file paths)");
    return;
  }
  fc_forces_opts o;
  fc_forces_opts_default(m, &o);
  if (fc_posture_parse(m, post, o.q, err, sizeof err)) {
    fc_http_error(out, 400, err);
    return;
  }
  /* contact and without: the forces command's rows (fc_job_keys), their spellings and messages */
  fc_job job;
  fc_job_default(&job, FC_JOB_FORCES);
  /* threads: the call's two independent parts (the linear sets beside the slack-pattern search,
     then one part of the exact maxima each) on two threads by default; the answers do not depend on it */
  job.threads = 2;
  static const char *const rowarg[4][1] = {{"contact"}, {"without"}, {"kenv"}, {"threads"}};
  const char *kenv = arg(n, k, v, "kenv"), *th = arg(n, k, v, "threads");
  const char *given[4] = {contact && *contact ? contact : NULL, wo && *wo ? wo : NULL, kenv && *kenv ? kenv : NULL,
                          th && *th ? th : NULL};
  for (int i = 0; i < 4; i++) {
    if (!given[i]) continue;
    char why[600];
    const fc_key *row = fc_job_arg_row(rowarg[i][0], FC_JOB_FORCES);
    if (!row || fc_keys_apply(row, &job, given[i], why, sizeof why)) {
      char msg[800];
      snprintf(msg, sizeof msg, "%s: %s", rowarg[i][0], row ? why : "unknown");
      fc_http_error(out, 400, msg);
      return;
    }
  }
  for (int i = 0; i < n; i++) { /* tension bounds, each through its row (its range and message) */
    char why[600];
    const int r = fc_keys_set(fc_job_bounds_keys, &job, k[i], v[i], why, sizeof why);
    if (r == 0) {
      char msg[800];
      snprintf(msg, sizeof msg, "%s: %s", k[i], why);
      fc_http_error(out, 400, msg);
      return;
    }
  }
  o.contact = job.contact;
  if (job.k_env > 0) o.k_env = job.k_env;
  int without[FC_NT];
  if (fc_job_tensions(&job, m, o.tlo, o.thi, without, err, sizeof err)) { /* as fingercap forces takes them out */
    char msg[1500];
    snprintf(msg, sizeof msg, "without: %s", err);
    fc_http_error(out, 400, msg);
    return;
  }
  if (set && strcmp(set, "compliant") && strcmp(set, "torque_map") && strcmp(set, "both")) {
    fc_http_error(out, 400,
                  "set: expected compliant, torque_map or both (the explorer's static set is the torque map's tangent; "
                  "fingercap forces gives the exact one)");
    return;
  }
  const char *ex = arg(n, k, v, "exact");
  if (ex && strcmp(ex, "0") && strcmp(ex, "1")) {
    fc_http_error(out, 400,
                  "exact: expected 1 (the exact static strict maxima too, the default) or 0 (the sets alone)");
    return;
  }
  o.linear_only =
      1; /* the tangent sets: what follows a slider; `fingercap forces` gives the nonlinear and exact ones */
  /* what was asked, no more: set = compliant, torque_map or both; exact = 0 leaves out the
     static maxima over the slack patterns (most of a default call's time) */
  o.compliant_only = set && !strcmp(set, "compliant");
  o.static_only = set && !strcmp(set, "torque_map");
  o.no_exact = (ex && !strcmp(ex, "0")) || o.compliant_only;
  o.nsamples = 0;
  o.threads = job.threads;
  fc_forces r;
  if (fc_forces_run(m, &o, &r, err, sizeof err)) {
    fc_forces_free(&r);
    fc_lp_thread_release();
    fc_http_error(out, 422, err);
    return;
  }
  mem b;
  fc_json js, *j = &js;
  reply_open(&b, j, 1);
  fc_forces_json_fields(j, m, &r);
  char cmd[1200];
  char *c = NULL;
  size_t cl = 0;
  FILE *cf = cmd_open(&c, &cl, "forces", arg(n, k, v, "model"));
  fprintf(cf, " --posture ");
  shell_word(cf, post);
  fprintf(cf, " --contact %s", o.contact == FC_CONTACT_WELD ? "weld" : "pin");
  if (given[2]) fprintf(cf, " --kenv %g", o.k_env);
  if (given[1]) {
    fprintf(cf, " --without ");
    shell_word(cf, given[1]);
  }
  int nb = 0;
  for (int i = 0; i < n; i++) nb += fc_keys_find(fc_job_bounds_keys, k[i], 0, 0) != NULL;
  if (nb) fprintf(cf, " --bounds BOUNDS.ini"); /* a [bounds] file with the page's TENDON_min_N / TENDON_max_N */
  fprintf(cf, " --json");
  fclose(cf);
  snprintf(cmd, sizeof cmd, "%s", c);
  free(c);
  fc_json_str(j, "definition",
              "the tangent sets at the posture: the compliant zonotope and the torque map's static set, with the exact "
              "static set's strict maxima (fingercap forces adds the full model's corners and samples and the whole "
              "exact set)");
  fc_json_str(j, "command", cmd);
  fc_json_end(j);
  fc_forces_free(&r);
  fc_lp_thread_release(); /* this worker thread's GLPK environment: the thread may end with the server */
  mem_reply(&b, out, 200);
}

/* ---------------------------------------------------------------- /api/reach */

static void api_reach(fc_explore *x, int n, const char *const *k, const char *const *v, fc_http_reply *out) {
  static const char *const known[] = {"model", "samples", NULL};
  const fc_model *m = api_model(x, n, k, v, known, 0, out);
  if (!m) return;
  char err[1400];
  double ns = 1000;
  const char *s = arg(n, k, v, "samples");
  if (s && (fc_ini_number(s, &ns) || ns != floor(ns) || ns < 16 || ns > 20000)) {
    fc_http_error(out, 400, "samples: expected a whole number 16..20000");
    return;
  }
  double lo[FC_NT] = {0}, hi[FC_NT] = {0};
  for (int t = 0; t < m->nt; t++) {
    lo[t] = m->fmin;
    hi[t] = m->fmax[t];
  }
  fc_reach r;
  if (fc_reach_run(m, (int)ns, 0, lo, hi, 1, 1, &r, err, sizeof err)) {
    fc_reach_free(&r);
    fc_http_error(out, 422, err);
    return;
  }
  double *xy = malloc(sizeof(double) * 2 * (size_t)r.n), *poly = malloc(sizeof(double) * 2 * (size_t)(r.n + 1));
  int np = 0;
  for (int i = 0; i < r.n; i++)
    if (r.status[i] == FC_CONVERGED) {
      xy[2 * np] = r.q[4 * i + FC_PIP] / DEG;
      xy[2 * np + 1] = r.q[4 * i + FC_DIP] / DEG;
      np++;
    }
  double area = 0;
  int nh = np >= 3 ? fc_hull2(xy, np, poly, &area) : 0;
  mem b;
  fc_json js, *j = &js;
  reply_open(&b, j, 1);
  fc_json_str(j, "model", m->name);
  fc_json_int(j, "samples", r.n);
  fc_json_int(j, "converged", np);
  fc_json_str(j, "space", "tension (every tendon a weight between 1 mN and its maximal force; Sobol, seed 1)");
  fc_json_arr(j, "pip_dip_deg");
  for (int i = 0; i < np; i++) {
    fc_json_arr(j, NULL);
    fc_json_numf(j, NULL, "%.4f", xy[2 * i]);
    fc_json_numf(j, NULL, "%.4f", xy[2 * i + 1]);
    fc_json_end(j);
  }
  fc_json_end(j);
  fc_json_arr(j, "hull_deg");
  for (int i = 0; i < nh; i++) {
    fc_json_arr(j, NULL);
    fc_json_numf(j, NULL, "%.4f", poly[2 * i]);
    fc_json_numf(j, NULL, "%.4f", poly[2 * i + 1]);
    fc_json_end(j);
  }
  fc_json_end(j);
  char *c = NULL;
  size_t cl = 0;
  FILE *cf = cmd_open(&c, &cl, "reach", arg(n, k, v, "model"));
  fprintf(cf, " --samples %d", r.n);
  fclose(cf);
  fc_json_numf(j, "area_deg2", "%.6g", area);
  fc_json_str(j, "command", c);
  fc_json_end(j);
  free(c);
  free(xy);
  free(poly);
  fc_reach_free(&r);
  mem_reply(&b, out, 200);
}

/* ---------------------------------------------------------------- /api/coupling */

static void api_coupling(fc_explore *x, int n, const char *const *k, const char *const *v, fc_http_reply *out) {
  static const char *const known[] = {"model",  "fingers",  "seed",  "arm_pm", "stiff_pm",
                                      "arm_sd", "stiff_sd", "steps", NULL};
  const fc_model *m = api_model(x, n, k, v, known, 0, out);
  if (!m) return;
  /* the arguments are the coupling command's options (fc_job_keys: --arm-sd is arm_sd here), with their
     ranges and defaults; the explorer's own: at most 2000 fingers, 20 by default (an answer within seconds) */
  fc_job job;
  fc_job_default(&job, FC_JOB_COUPLING);
  job.fingers = 20;
  for (int i = 0; i < n; i++) {
    if (!strcmp(k[i], "model")) continue;
    char why[600];
    const fc_key *row = fc_job_arg_row(k[i], FC_JOB_COUPLING);
    if (!row) continue; /* not one of the known arguments: check_args refused it */
    if (fc_keys_apply(row, &job, v[i], why, sizeof why)) {
      char msg[700];
      snprintf(msg, sizeof msg, "%s: %s", k[i], why);
      fc_http_error(out, 400, msg);
      return;
    }
  }
  if (job.fingers > 2000) {
    fc_http_error(out, 400, "fingers: expected a whole number 1..2000 (the explorer's limit)");
    return;
  }
  /* the work of one request: fingers x steps steady states, at most 2000 x 60 (seconds of one thread;
     a larger study is `fingercap coupling`, whose limits are the machine's) */
  if ((double)job.fingers * job.steps > 120000) {
    char msg[300];
    snprintf(msg, sizeof msg,
             "fingers x steps = %d x %d: at most 120000 steady states a request (the explorer's work limit; run "
             "fingercap coupling for more)",
             job.fingers, job.steps);
    fc_http_error(out, 400, msg);
    return;
  }
  const fc_perturb pt = job.pert;
  const double nf = job.fingers, seed = (double)job.seed, steps = job.steps;
  fc_coupling c;
  char err[1400];
  if (fc_coupling_run(m,
                      &(fc_coupling_opts){.fingers = (int)nf,
                                          .pert = pt,
                                          .pull_fdp = job.pull_fdp,
                                          .pull_ed = job.pull_ed,
                                          .steps = (int)steps,
                                          .seed = (long)seed,
                                          .threads = 1,
                                          .reach_samples = 0},
                      &c, err, sizeof err)) {
    fc_coupling_free(&c);
    fc_http_error(out, 422, err);
    return;
  }
  mem b;
  int ok = 0;
  for (int i = 0; i < c.nf; i++) ok += c.ok[i] == 1;
  fc_json js, *j = &js;
  reply_open(&b, j, 1);
  fc_json_str(j, "model", m->name);
  fc_json_int(j, "fingers", c.nf);
  fc_json_int(j, "converged", ok);
  fc_json_numf(j, "slope_nominal", "%.9g", c.slope_nominal);
  fc_json_numf(j, "slope_p5", "%.9g", c.slope_p5);
  fc_json_numf(j, "slope_median", "%.9g", c.slope_med);
  fc_json_numf(j, "slope_p95", "%.9g", c.slope_p95);
  fc_json_int(j, "fingers_arm_sign_turned", c.nflip_fingers);
  fc_json_int(j, "fingers_stiffness_floored", c.nclip_fingers);
  fc_json_numf(j, "bin_deg", "%g", c.bin_deg);
  fc_json_arr(j, "envelope_flexion");
  for (int bin = 0; bin < c.nbins; bin++) {
    const double *e = &c.env[6 * bin]; /* the flexion branch: count, min, p5, median, p95, max of DIP at this PIP bin */
    if (!(e[0] > 0)) continue;
    fc_json_arr(j, NULL);
    fc_json_numf(j, NULL, "%.4g", (bin + 0.5) * c.bin_deg);
    fc_json_numf(j, NULL, "%.0f", e[0]);
    for (int q = 1; q < 6; q++) fc_json_numf(j, NULL, "%.6g", e[q]);
    fc_json_end(j);
  }
  fc_json_end(j);
  char *cmd = NULL;
  size_t cl = 0;
  FILE *cf = cmd_open(&cmd, &cl, "coupling", arg(n, k, v, "model"));
  fprintf(cf, " --fingers %d --seed %ld", c.nf, (long)seed);
  if (pt.arm_pm > 0) fprintf(cf, " --arm-pm %g", pt.arm_pm);
  else fprintf(cf, " --arm-sd %g", pt.arm_sd);
  if (pt.stiff_pm > 0) fprintf(cf, " --stiff-pm %g", pt.stiff_pm);
  else fprintf(cf, " --stiff-sd %g", pt.stiff_sd);
  fprintf(cf, " --steps %d --json", (int)steps);
  fclose(cf);
  static const char *const cols[] = {"pip_deg",        "count",       "dip_min_deg", "dip_p5_deg",
                                     "dip_median_deg", "dip_p95_deg", "dip_max_deg"};
  fc_json_arr(j, "envelope_columns");
  for (int q = 0; q < 7; q++) fc_json_str(j, NULL, cols[q]);
  fc_json_end(j);
  fc_json_str(j, "command", cmd);
  fc_json_end(j);
  free(cmd);
  fc_coupling_free(&c);
  mem_reply(&b, out, 200);
}

/* ---------------------------------------------------------------- the page's files */

static const char *ctype_of(const char *path) {
  const char *e = strrchr(path, '.');
  if (!e) return "application/octet-stream";
  if (!strcmp(e, ".html")) return "text/html; charset=utf-8";
  if (!strcmp(e, ".js")) return "text/javascript; charset=utf-8";
  if (!strcmp(e, ".css")) return "text/css; charset=utf-8";
  if (!strcmp(e, ".json")) return "application/json";
  return "application/octet-stream";
}

static void send_file(const char *path, fc_http_reply *out) {
  FILE *f = fopen(path, "rb");
  if (!f) {
    fc_http_error(out, 404, "not found");
    return;
  }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  if (n < 0 || n > 16 * 1024 * 1024) {
    fclose(f);
    fc_http_error(out, 500, "file too large");
    return;
  }
  out->body = malloc((size_t)n + 1);
  out->len = out->body ? fread(out->body, 1, (size_t)n, f) : 0;
  fclose(f);
  out->status = 200;
  out->ctype = ctype_of(path);
  out->cache = "no-cache";
}

/* /vendor/three.module.js and /vendor/addons/DIR/FILE.js: three.js's own files, by checked name */
static int vendor_path(const fc_explore *x, const char *url, char *p, size_t n) {
  if (!strcmp(url, "/vendor/three.module.js")) {
    snprintf(p, n, "%s/node_modules/three/build/three.module.js", x->web_dir);
    return 0;
  }
  const char *pre = "/vendor/addons/";
  if (strncmp(url, pre, strlen(pre))) return -1;
  const char *rel = url + strlen(pre);
  size_t l = strlen(rel);
  if (l < 4 || l > 120 || strcmp(rel + l - 3, ".js") || strstr(rel, "..") || rel[0] == '/') return -1;
  for (const char *c = rel; *c; c++)
    if (!isalnum((unsigned char)*c) && !strchr("_-./", *c)) return -1;
  snprintf(p, n, "%s/node_modules/three/examples/jsm/%s", x->web_dir, rel);
  return 0;
}

void fc_explore_handle(void *cls, const char *method, const char *path, int nargs, const char *const *keys,
                       const char *const *vals, fc_http_reply *out) {
  (void)method;
  fc_explore *x = cls;
  if (!strncmp(path, "/api/", 5)) {
    if (!strcmp(path, "/api/solve")) api_solve(x, nargs, keys, vals, out);
    else if (!strcmp(path, "/api/forces")) api_forces(x, nargs, keys, vals, out);
    else if (!strcmp(path, "/api/reach")) api_reach(x, nargs, keys, vals, out);
    else if (!strcmp(path, "/api/coupling")) api_coupling(x, nargs, keys, vals, out);
    else if (!strcmp(path, "/api/models")) api_models(x, out);
    else if (!strcmp(path, "/api/model")) api_model_one(x, nargs, keys, vals, out);
    else if (!strcmp(path, "/api/postures")) api_postures(x, out);
    else {
      char esc[300], msg[400];
      fc_ini_escape(path, esc, sizeof esc);
      snprintf(msg, sizeof msg,
               "no such call %.200s (the API: /api/solve, /api/forces, /api/reach, /api/coupling, /api/models, "
               "/api/postures)",
               esc);
      fc_http_error(out, 404, msg);
    }
    return;
  }
  if (!x->web_dir[0]) {
    fc_http_error(out, 404, "not found (no page: the API only)");
    return;
  }
  static const char *const page[] = {"/index.html", "/explore.js", "/style.css"};
  char p[1400];
  if (!strcmp(path, "/")) path = "/index.html";
  for (size_t i = 0; i < sizeof page / sizeof *page; i++)
    if (!strcmp(path, page[i])) {
      snprintf(p, sizeof p, "%s%s", x->web_dir, page[i]);
      send_file(p, out);
      return;
    }
  if (!vendor_path(x, path, p, sizeof p)) {
    send_file(p, out);
    return;
  }
  fc_http_error(out, 404, "not found");
}
