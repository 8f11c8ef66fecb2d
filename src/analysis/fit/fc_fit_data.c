/* fc_fit_data.c: the fit file (INI) and its measurement files (CSV), and the model's prediction
 * of every measurement row. The CSV convention: '#' lines are comments (source, set-up, frame),
 * the first other line names the columns with their units, one row per condition.
 *   tipforce   loading, X_N Y_N Z_N [X_sd_N Y_sd_N Z_sd_N]       (posture, contact, frame)
 *   angles     loading, JOINT_flexion_deg | JOINT_extension_deg [..._sd_deg]  (changes from the unloaded start)
 *   tension    loading, quantity, value [sd]                   (locked posture)
 *   maxforce   direction, max_force_N [sd_N]                   (posture, definition, without)
 *   excursion  tendon, excursion_mm [sd_mm]                    (motion from, to)
 * A loading is `tendon` with `load_kg`, `load_N` or `load_fraction_of_max`, or one column
 * TENDON_N per loaded tendon (the others free). A posture is the set's `posture` key or the
 * columns ab_deg, mcp_deg, pip_deg, dip_deg. Missing uncertainty columns take the set's sd key. */
#include "fc_fit.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_forces.h"
#include "fc_ini.h"
#include "fc_keys.h"
#include "fc_io.h"
#include "fc_job.h"
#include "fc_sens.h"
#include "fc_kin.h"
#include "fc_posture.h"
#include "fc_solve.h"
#include "fc_static.h"

/* the elements a tendon runs through to its bone when it does not branch: its input element,
   then through each node that only passes it on (one element arriving, one leaving; a muscle
   that originates there does not change the tendon's path) to the next, ending on a bone. Returns
   their count (path may be NULL), or -1 where the
   tendon ends in the network. */
static int tendon_path(const fc_model *m, int t, int *path) {
  int e = m->input_el[t], n = 0;
  while (n < FC_MAXE) {
    if (path) path[n] = e;
    n++;
    const fc_element *el = &m->el[e];
    if (el->to.kind == FC_END_BONE) return n;
    int nd = el->to.idx, next = -1, count = 0;
    for (int k = 0; k < m->ne; k++) {
      if (m->el[k].from.kind == FC_END_NODE && m->el[k].from.idx == nd) {
        next = k;
        count++;
      }
      if (m->el[k].to.kind == FC_END_NODE && m->el[k].to.idx == nd && k != e) count += 2; /* something joins here */
    }
    if (count != 1) return -1;
    e = next;
  }
  return -1;
}

static const double DEG = M_PI / 180.0;
static const double G_ACC = 9.81;

const char *const fc_fit_dkind_name[FC_NDKIND] = {"tipforce", "angles", "tension", "maxforce", "excursion", "shared"};

/* ------------------------------------------------------------------ the fit file */

#define MAXALIAS 8
typedef struct {
  char posture[256], start[256], from[256], to[256], frame[64], without[128], skip[256], alias[256];
  double sd; /* default uncertainty (NAN: none) */
  int line_posture, line_frame, line_from, line_to, line_alias, line_skip;
} setkeys;

typedef struct {
  fc_ini ini; /* first: the handler's user pointer */
  fc_fitspec *s;
  setkeys keys[8];
  int key_line[8][24]; /* the line each data set's key was given on (0: not given) */
  char par_spec[FC_FIT_MAXP][256];
  char group_members[FC_FIT_MAXP][512];
  char group_name[FC_FIT_MAXP][48];
  int group_line[FC_FIT_MAXP];
  int ngroup;
  int seen_fit;
  char prop_postures[1024];
  int prop_line;
} fitloader;

static int ffail(fitloader *L, const char *sec, const char *name, const char *val, const char *what) {
  return fc_ini_fail(&L->ini, sec, name, val, what);
}

static int whole(const char *v, long lo, long hi, long *out) {
  double x;
  if (fc_ini_number(v, &x) || x != floor(x) || x < lo || x > hi) return -1;
  *out = (long)x;
  return 0;
}

static int p_fit_name(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_fitspec *s = o;
  if (!*v || strlen(v) >= sizeof s->name || strpbrk(v, "/ \t")) return -1;
  snprintf(s->name, sizeof s->name, "%s", v);
  return 0;
}
static int p_cv(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_fitspec *s = o;
  long k;
  if (!strcmp(v, "conditions")) s->cv_kfold = 0;
  else if (!strcmp(v, "sets")) s->cv_kfold = FC_CV_SETS;
  else if (!strncmp(v, "folds:", 6) && !whole(v + 6, 2, 64, &k)) s->cv_kfold = (int)k;
  else return -1;
  return 0;
}

#define S_(f) offsetof(fc_fitspec, f)
/* a fit file's [fit] keys (scope 1) and [propose] keys (scope 2, its postures read by the loader) */
const fc_key fc_fit_keys[] = {
    {"name", NULL, FC_KEY_CALL, 0, 0, 0, 0, NULL, p_fit_name, NULL, "a name without blanks or '/'",
     "the fit's name (its output folder)", 1, 0},
    {"model", NULL, FC_KEY_STR, S_(model), sizeof(((fc_fitspec *)0)->model), 0, 0, NULL, NULL, "human",
     "a parameter set's name or file", "the base model", 1, 0},
    {"seed", NULL, FC_KEY_LONG, S_(seed), 0, 0, 2147483647.0, NULL, NULL, "1", "a whole number 0..2^31-1",
     "the random seed of the global phase", 1, 0},
    {"cv", NULL, FC_KEY_CALL, 0, 0, 0, 0, NULL, p_cv, NULL,
     "conditions (leave one condition out), sets (leave one data set out) or folds:K with K 2..64",
     "how the cross-validated error is made", 1, S_(cv_line)},
    {"global_evals", NULL, FC_KEY_INT, S_(global_evals), 0, 0, 1e6, NULL, NULL, NULL, "0..1e6 evaluations",
     "evaluations of the global phase (0: local only; default by the free parameters)", 1, 0},
    {"local_iters", NULL, FC_KEY_INT, S_(local_iters), 0, 1, 10000, NULL, NULL, "100", "1..10000 iterations",
     "iterations of the local phase", 1, 0},
    {"polish_evals", NULL, FC_KEY_INT, S_(polish_evals), 0, 0, 1e6, NULL, NULL, NULL,
     "0..1e6 evaluations (0: no polish)", "evaluations of the derivative-free polish", 1, 0},
    {"prior_spread", NULL, FC_KEY_NUM, S_(prior_spread), 0, 1e-300, 100, NULL, NULL, "0.25",
     "a fraction of the base value, 0 < s <= 100", "the default prior SD", 1, 0},
    {"description", NULL, FC_KEY_IGNORE, 0, 0, 0, 0, NULL, NULL, NULL, "text", "what the fit is for (not used)", 1, 0},
    {"max_N", NULL, FC_KEY_NUM, S_(prop_max_N), 0, 1e-300, 1000, NULL, NULL, "30",
     "the largest tendon load, 0 < N <= 1000", "the next experiment's largest tendon load", 2, 0},
    {"samples", NULL, FC_KEY_INT, S_(prop_samples), 0, 0, 100000, NULL, NULL, "128", "0..100000 loadings per posture",
     "loadings scored per posture", 2, 0},
    {"models", NULL, FC_KEY_INT, S_(prop_models), 0, 2, FC_PROP_MODELS, NULL, NULL, "24", "2..64 parameter samples",
     "parameter samples from the fitted covariance", 2, 0},
    {"contact", NULL, FC_KEY_CHOICE, S_(prop_contact), 0, FC_CONTACT_PIN, 0, "pin|weld", NULL, NULL, NULL,
     "the next experiment's contact (default the first tipforce set's, else weld)", 2, 0},
    {"single", NULL, FC_KEY_ONOFF, S_(prop_single), 0, 0, 0, NULL, NULL, "off", NULL,
     "single-tendon loads at round weights only (1, 2, 5, ... N), what a lab hangs", 2, 0},
    {NULL, NULL, FC_KEY_NUM, 0, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, 0, 0},
};
#undef S_
_Static_assert(sizeof(fc_dkind) == sizeof(int) && sizeof(fc_contact_kind) == sizeof(int), "a choice row writes an int");
#define D_(f) offsetof(fc_fitset, f)
#define K_(f) offsetof(setkeys, f)
#define KS_(f) K_(f), sizeof(((setkeys *)0)->f)
/* a [data NAME] section's keys: on the data set (scope 1), and the texts resolved once the file is
   read (scope 2, into the loader's setkeys) */
const fc_key fc_fit_data_keys[] = {
    {"file", NULL, FC_KEY_STR, D_(file), sizeof(((fc_fitset *)0)->file), 0, 0, NULL, NULL, NULL,
     "a CSV file (beside the fit file when relative)", "the measurements", 1, 0},
    {"kind", NULL, FC_KEY_CHOICE, D_(kind), 0, 0, 0, "tipforce|angles|tension|maxforce|excursion|shared", NULL, NULL,
     "tipforce, angles, tension, maxforce, excursion or shared", "what the rows measure", 1, 0},
    {"use", NULL, FC_KEY_CHOICE, D_(test), 0, 0, 0, "fit|test", NULL, "fit",
     "fit (the default) or test (never fitted: predicted by the fitted model)", "fitted, or an external test set", 1,
     D_(use_line)},
    {"weight", NULL, FC_KEY_NUM, D_(weight), 0, 1e-300, 1e6, NULL, NULL, "1", "a weight 0 < w <= 1e6",
     "the set's weight in the objective", 1, 0},
    {"contact", NULL, FC_KEY_CHOICE, D_(contact), 0, FC_CONTACT_PIN, 0, "pin|weld", NULL, NULL, NULL,
     "tipforce: the fingertip contact (default pin)", 1, 0},
    {"definition", NULL, FC_KEY_CHOICE, D_(static_def), 0, 0, 0, "compliant|static", NULL, "static",
     "static or compliant", "maxforce: the force set", 1, 0},
    {"effort", NULL, FC_KEY_CHOICE, D_(effort), 0, 0, 0, "sum|max", NULL, "sum",
     "sum (least sum of t/fmax) or max (least largest t/fmax)", "shared: how the load is shared", 1, 0},
    {"posture", NULL, FC_KEY_STR, KS_(posture), 0, 0, NULL, NULL, NULL, "a posture's name, file or angles",
     "the posture the rows are taken at", 2, K_(line_posture)},
    {"start", NULL, FC_KEY_STR, KS_(start), 0, 0, NULL, NULL, NULL, "a posture's name, file or angles",
     "angles: the posture the finger starts from", 2, K_(line_posture)},
    {"from", NULL, FC_KEY_STR, KS_(from), 0, 0, NULL, NULL, NULL, "a node or tendon",
     "tension: where the measured element starts", 2, K_(line_from)},
    {"to", NULL, FC_KEY_STR, KS_(to), 0, 0, NULL, NULL, NULL, "a node or bone", "tension: where it ends", 2,
     K_(line_to)},
    {"frame", NULL, FC_KEY_STR, KS_(frame), 0, 0, NULL, NULL, NULL, "the measured axes in the base frame (+x,+y,+z)",
     "the data's frame", 2, K_(line_frame)},
    {"without", NULL, FC_KEY_STR, KS_(without), 0, 0, NULL, NULL, NULL, "tendon names", "tendons taken out", 2, 0},
    {"skip", NULL, FC_KEY_STR, KS_(skip), 0, 0, NULL, NULL, NULL, "columns", "columns not read", 2, K_(line_skip)},
    {"alias", NULL, FC_KEY_STR, KS_(alias), 0, 0, NULL, NULL, NULL, "COLUMN=NAME pairs",
     "the data's names for the model's", 2, K_(line_alias)},
    {"sd", NULL, FC_KEY_NUM, K_(sd), 0, 1e-300, 1e300, NULL, NULL, NULL, "an uncertainty > 0 in the data's unit",
     "the rows' default uncertainty", 2, 0},
    {NULL, NULL, FC_KEY_NUM, 0, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, 0, 0},
};
#undef D_
#undef K_
#undef KS_

/* NULL when a data set's key applies to its kind, else the sets it applies to: a key that does not
   apply is refused rather than ignored */
static const char *set_key_applies(const fc_fitset *d, const char *key) {
  if (!strcmp(key, "contact"))
    return d->kind == FC_DK_TIPFORCE || (d->kind == FC_DK_MAXFORCE && !d->static_def)
               ? NULL
               : "tipforce sets and maxforce sets of definition = compliant";
  if (!strcmp(key, "definition")) return d->kind == FC_DK_MAXFORCE ? NULL : "maxforce sets";
  if (!strcmp(key, "effort")) return d->kind == FC_DK_SHARED ? NULL : "shared sets";
  if (!strcmp(key, "start")) return d->kind == FC_DK_ANGLES ? NULL : "angles sets";
  if (!strcmp(key, "posture"))
    return d->kind != FC_DK_ANGLES ? NULL : "sets other than angles (an angles set starts from start =)";
  if (!strcmp(key, "from") || !strcmp(key, "to"))
    return d->kind == FC_DK_TENSION || d->kind == FC_DK_EXCURSION ? NULL : "tension and excursion sets";
  return NULL;
}

static int fit_handler(void *user, const char *sec, const char *name, const char *raw) {
  fitloader *L = user;
  /* an inline comment: '#' after a blank ends the value */
  char val[1024];
  snprintf(val, sizeof val, "%s", raw ? raw : "");
  for (char *h = val; (h = strchr(h, '#')); h++)
    if (h == val || isspace((unsigned char)h[-1])) {
      *h = 0;
      break;
    }
  for (size_t n = strlen(val); n && isspace((unsigned char)val[n - 1]);) val[--n] = 0;
  fc_fitspec *s = L->s;
  if (L->ini.err[0]) return 0;
  if (!name) return 1;
  if (!strcmp(sec, "fit")) {
    L->seen_fit = 1;
    int r = fc_keys_read(fc_fit_keys, 1, s, &L->ini, sec, name, val);
    return r >= 0 ? r : fc_keys_unknown(fc_fit_keys, 1, "", &L->ini, sec, name, val);
  }
  if (!strncmp(sec, "data ", 5)) {
    int k;
    for (k = 0; k < s->nset; k++)
      if (!strcmp(s->set[k].name, sec + 5)) break;
    if (k == s->nset) {
      if (s->nset == 8) return ffail(L, sec, name, val, "at most 8 data sets");
      k = s->nset++;
      memset(&s->set[k], 0, sizeof s->set[k]);
      snprintf(s->set[k].name, sizeof s->set[k].name, "%s", sec + 5);
      fc_keys_defaults(fc_fit_data_keys, &s->set[k], 1);
      s->set[k].kind = (fc_dkind)-1;
      s->set[k].contact = FC_CONTACT_PIN;
      s->set[k].line = L->ini.line;
      memset(&L->keys[k], 0, sizeof L->keys[k]);
      L->keys[k].sd = NAN;
      static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
      memcpy(s->set[k].frame, I, sizeof I);
      snprintf(s->set[k].frame_text, sizeof s->set[k].frame_text, "+x,+y,+z");
    }
    fc_fitset *d = &s->set[k];
    setkeys *K = &L->keys[k];
    int r = fc_keys_read(fc_fit_data_keys, 1, d, &L->ini, sec, name, val);
    if (r < 0) r = fc_keys_read(fc_fit_data_keys, 2, K, &L->ini, sec, name, val);
    const fc_key *row = fc_keys_find(fc_fit_data_keys, name, 0, 0);
    if (r > 0 && row && row - fc_fit_data_keys < 24) L->key_line[k][row - fc_fit_data_keys] = L->ini.line;
    return r >= 0 ? r : fc_keys_unknown(fc_fit_data_keys, 3, "", &L->ini, sec, name, val);
  }
  if (!strcmp(sec, "free")) {
    if (s->npar == FC_FIT_MAXP) return ffail(L, sec, name, val, "at most 32 free parameters");
    int k = s->npar++;
    memset(&s->par[k], 0, sizeof s->par[k]);
    if (fc_ini_copy(&L->ini, s->par[k].name, sizeof s->par[k].name, sec, name, name)) return 0;
    if (fc_ini_copy(&L->ini, L->par_spec[k], sizeof L->par_spec[k], sec, name, val)) return 0;
    s->par[k].line = L->ini.line;
    return 1;
  }
  if (!strcmp(sec, "propose")) {
    if (!strcmp(name, "postures")) { /* resolved on the model once the file is read */
      if (fc_ini_copy(&L->ini, L->prop_postures, sizeof L->prop_postures, sec, name, val)) return 0;
      L->prop_line = L->ini.line;
      return 1;
    }
    int r = fc_keys_read(fc_fit_keys, 2, s, &L->ini, sec, name, val);
    return r >= 0 ? r : fc_keys_unknown(fc_fit_keys, 2, "postures, ", &L->ini, sec, name, val);
  }
  if (!strncmp(sec, "group ", 6)) {
    if (strcmp(name, "members")) return ffail(L, sec, name, val, "unknown key (members = NAME, NAME, ...)");
    if (L->ngroup == FC_FIT_MAXP) return ffail(L, sec, name, val, "too many groups");
    snprintf(L->group_name[L->ngroup], sizeof L->group_name[0], "%s", sec + 6);
    if (fc_ini_copy(&L->ini, L->group_members[L->ngroup], sizeof L->group_members[0], sec, name, val)) return 0;
    L->group_line[L->ngroup++] = L->ini.line;
    return 1;
  }
  return ffail(L, sec, name, val, "unknown section (expected [fit], [data NAME], [free], [group NAME], [propose])");
}

/* "LO..HI" then optionally "| prior MEAN +- SD" or "| prior none" */
static int parse_free(const char *spec, fc_fitpar *p, double spread, char *what, size_t n) {
  char buf[256], *bar;
  snprintf(buf, sizeof buf, "%s", spec);
  bar = strchr(buf, '|');
  if (bar) *bar = 0;
  if (fc_job_parse_range(buf, &p->lo, &p->hi)) {
    snprintf(what, n, "expected LO..HI with LO < HI, then optionally | prior MEAN +- SD or | prior none");
    return -1;
  }
  p->has_prior = 1;
  p->mu = p->base;
  p->sd = fabs(p->base) * spread;
  if (p->sd == 0) p->sd = (p->hi - p->lo) / 4;
  if (bar) {
    char *s = bar + 1;
    while (isspace((unsigned char)*s)) s++;
    if (strncmp(s, "prior", 5)) {
      snprintf(what, n, "after '|' expected prior MEAN +- SD or prior none");
      return -1;
    }
    s += 5;
    while (isspace((unsigned char)*s)) s++;
    if (!strcmp(s, "none")) p->has_prior = 0;
    else {
      char *pm = strstr(s, "+-");
      if (!pm) {
        snprintf(what, n, "expected prior MEAN +- SD");
        return -1;
      }
      *pm = 0;
      if (fc_ini_number(s, &p->mu) || fc_ini_number(pm + 2, &p->sd) || !(p->sd > 0)) {
        snprintf(what, n, "expected prior MEAN +- SD with SD > 0");
        return -1;
      }
    }
  }
  if (!(p->base >= p->lo && p->base <= p->hi)) {
    snprintf(what, n, "the base value %g lies outside the bounds %g..%g", p->base, p->lo, p->hi);
    return -1;
  }
  return 0;
}

/* the frame of the data: a signed axis permutation "-x,+z,-y" (data X, Y, Z in base axes) or
   nine numbers (row-major); must be orthogonal */
static int parse_frame(const char *s, double R[9]) {
  memset(R, 0, sizeof(double) * 9);
  double v[9];
  int nnum = 0;
  char buf[64];
  snprintf(buf, sizeof buf, "%s", s);
  int perm = 1;
  char *save = NULL;
  int row = 0;
  for (char *tok = strtok_r(buf, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save)) {
    if ((tok[0] == '+' || tok[0] == '-') && (tok[1] == 'x' || tok[1] == 'y' || tok[1] == 'z') && !tok[2]) {
      if (row >= 3) return -1;
      R[3 * row + (tok[1] - 'x')] = tok[0] == '-' ? -1 : 1;
      row++;
    } else {
      perm = 0;
      if (nnum >= 9 || fc_ini_number(tok, &v[nnum])) return -1;
      nnum++;
    }
  }
  if (perm && row != 3) return -1;
  if (!perm) {
    if (nnum != 9 || row) return -1;
    memcpy(R, v, sizeof v);
  }
  // orthogonal: R R^T = I
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double d = 0;
      for (int c = 0; c < 3; c++) d += R[3 * a + c] * R[3 * b + c];
      if (fabs(d - (a == b)) > 1e-6) return -1;
    }
  /* orthogonal is what is needed: a signed axis permutation may be a reflection (the ACT
     transducer's X = -x, Y = +z, Z = -y is left-handed), and it maps vectors all the same */
  return 0;
}

/* ------------------------------------------------------------------ CSV */

#define MAXCOL 24
typedef struct {
  int ncol;
  char col[MAXCOL][40];
} csvhead;

static int split(char *line, char **cells, int max) {
  int n = 0;
  char *s = line;
  for (;;) {
    while (*s == ' ' || *s == '\t') s++;
    if (n == max) return -1;
    cells[n++] = s;
    char *c = strchr(s, ',');
    char *end = c ? c : s + strlen(s);
    char *t = end;
    while (t > s && isspace((unsigned char)t[-1])) t--;
    *t = 0;
    if (!c) break;
    s = c + 1;
  }
  return n;
}

static int col_index(const csvhead *h, const char *name) {
  for (int i = 0; i < h->ncol; i++)
    if (!strcmp(h->col[i], name)) return i;
  return -1;
}

/* a printable copy of untrusted text, for messages */
typedef struct {
  char name[16];
  int tendon;
  double fmax;
} alias_t;

static int parse_alias(const fc_model *m, const char *s, alias_t *a, int *na) {
  char buf[256];
  snprintf(buf, sizeof buf, "%s", s);
  *na = 0;
  char *save = NULL;
  for (char *tok = strtok_r(buf, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save)) {
    char *c1 = strchr(tok, ':');
    if (!c1 || *na == MAXALIAS) return -1;
    *c1 = 0;
    char *c2 = strchr(c1 + 1, ':');
    if (c2) *c2 = 0;
    /* a data tendon that the model has as its own (EDC in a set with EDC and EIP apart) needs no
       alias: the entry is left out and the model's tendon is used */
    if (fc_tendon_index(m, tok) >= 0) continue;
    int t = fc_tendon_index(m, c1 + 1);
    if (t < 0 || strlen(tok) >= 16) return -1;
    snprintf(a[*na].name, sizeof a[*na].name, "%s", tok);
    a[*na].tendon = t;
    a[*na].fmax = NAN;
    if (c2 && (fc_ini_number(c2 + 1, &a[*na].fmax) || !(a[*na].fmax > 0))) return -1;
    (*na)++;
  }
  return 0;
}

static int in_list(const char *list, const char *name) {
  char buf[256];
  snprintf(buf, sizeof buf, "%s", list);
  char *save = NULL;
  for (char *tok = strtok_r(buf, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save))
    if (!strcmp(tok, name)) return 1;
  return 0;
}

/* a strict direction's index (palmar dorsal radial ulnar distal proximal; the data's medial and
   lateral, for an index finger, ulnar and radial), -1 for none */
static int strict_of(const char *c) {
  for (int i = 0; i < 6; i++)
    if (!strcmp(c, fc_kin_strict_name[i])) return i;
  return !strcmp(c, "medial") ? 3 : !strcmp(c, "lateral") ? 2 : -1;
}

/* read one data set's rows, appended to s->row */
static int read_set(const fc_model *m, fc_fitspec *s, int k, const setkeys *K, char *err, size_t errsz) {
  fc_fitset *d = &s->set[k];
  char path[1024], msg[600];
  if (fc_ini_path_beside(path, sizeof path, s->path, d->file)) {
    snprintf(err, errsz, "%s:%d: [data %s] file: path too long", s->path, d->line, d->name);
    return -1;
  }
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errsz, "%s:%d: [data %s] file = %s: cannot open %s: %s", s->path, d->line, d->name, d->file, path,
             strerror(errno));
    return -1;
  }
  d->checksum = fc_fnv_stream(FC_FNV_INIT, f);
  alias_t al[MAXALIAS];
  int nal = 0;
  if (K->alias[0] && parse_alias(m, K->alias, al, &nal)) {
    fclose(f);
    snprintf(err, errsz, "%s:%d: [data %s] alias = %s: expected NAME:TENDON[:MAX_N], ... (e.g. EDC:ED:48.7)", s->path,
             K->line_alias, d->name, K->alias);
    return -1;
  }
  double qset[FC_NJ], qfrom[FC_NJ], qto[FC_NJ];
  int have_qset = 0;
  const char *pspec = d->kind == FC_DK_ANGLES ? K->start : K->posture;
  if (pspec[0]) {
    if (fc_posture_parse(m, pspec, qset, msg, sizeof msg)) {
      fclose(f);
      snprintf(err, errsz, "%s:%d: [data %s] %s = %s: %s", s->path, K->line_posture, d->name,
               d->kind == FC_DK_ANGLES ? "start" : "posture", pspec, msg);
      return -1;
    }
    have_qset = 1;
  } else if (d->kind == FC_DK_ANGLES) {
    memcpy(qset, m->q0, sizeof qset);
    have_qset = 1;
  }
  if (d->kind == FC_DK_EXCURSION) {
    if (!K->from[0] || !K->to[0]) {
      fclose(f);
      snprintf(err, errsz, "%s:%d: [data %s]: an excursion set needs from = POSTURE and to = POSTURE", s->path, d->line,
               d->name);
      return -1;
    }
    if (fc_posture_parse(m, K->from, qfrom, msg, sizeof msg)) {
      fclose(f);
      snprintf(err, errsz, "%s:%d: [data %s] from = %s: %s", s->path, K->line_from, d->name, K->from, msg);
      return -1;
    }
    if (fc_posture_parse(m, K->to, qto, msg, sizeof msg)) {
      fclose(f);
      snprintf(err, errsz, "%s:%d: [data %s] to = %s: %s", s->path, K->line_to, d->name, K->to, msg);
      return -1;
    }
  }
  char line[2048], skipped[512] = ""; /* the skip items' rows met, for a skip that names none */
  int ln = 0, have_head = 0, rc = -1;
  csvhead h = {0};
  while (fgets(line, sizeof line, f)) {
    ln++;
    size_t L = strlen(line);
    if (L == sizeof line - 1 && line[L - 1] != '\n') {
      snprintf(err, errsz, "%s:%d: line longer than %zu characters", path, ln, sizeof line - 2);
      goto out;
    }
    while (L && (line[L - 1] == '\n' || line[L - 1] == '\r')) line[--L] = 0;
    char *p = ln == 1 ? fc_skip_bom(line) : line;
    while (isspace((unsigned char)*p)) p++;
    if (!*p || *p == '#') continue;
    for (char *c = p; *c; c++)
      if ((unsigned char)*c < 32 && *c != '\t') {
        char pr[200];
        fc_ini_escape(p, pr, sizeof pr);
        snprintf(err, errsz, "%s:%d: non-printable character in '%s'", path, ln, pr);
        goto out;
      }
    char *cells[MAXCOL];
    int nc = split(p, cells, MAXCOL);
    if (nc < 0) {
      snprintf(err, errsz, "%s:%d: more than %d columns", path, ln, MAXCOL);
      goto out;
    }
    if (!have_head) {
      h.ncol = nc;
      for (int i = 0; i < nc; i++) {
        if (strlen(cells[i]) >= sizeof h.col[0] || !cells[i][0]) {
          snprintf(err, errsz, "%s:%d: column %d: empty or too long a name", path, ln, i + 1);
          goto out;
        }
        snprintf(h.col[i], sizeof h.col[i], "%s", cells[i]);
        for (int j = 0; j < i; j++)
          if (!strcmp(h.col[j], h.col[i])) {
            snprintf(err, errsz, "%s:%d: column %s named twice", path, ln, h.col[i]);
            goto out;
          }
      }
      have_head = 1;
      // the columns each kind needs
      const char *need = NULL;
      if (d->kind == FC_DK_TIPFORCE) {
        if (col_index(&h, "X_N") < 0) need = "X_N";
        else if (col_index(&h, "Y_N") < 0) need = "Y_N";
        else if (col_index(&h, "Z_N") < 0) need = "Z_N";
      }
      if (d->kind == FC_DK_MAXFORCE) {
        if (col_index(&h, "direction") < 0) need = "direction";
        else if (col_index(&h, "max_force_N") < 0) need = "max_force_N";
      }
      if (d->kind == FC_DK_EXCURSION) {
        if (col_index(&h, "tendon") < 0) need = "tendon";
        else if (col_index(&h, "excursion_mm") < 0) need = "excursion_mm";
      }
      if (d->kind == FC_DK_TENSION) {
        if (col_index(&h, "quantity") < 0) need = "quantity";
        else if (col_index(&h, "value") < 0) need = "value";
      }
      if (d->kind == FC_DK_SHARED) {
        if (col_index(&h, "tendon") < 0) need = "tendon";
        else if (col_index(&h, "direction") < 0) need = "direction";
        else if (col_index(&h, "tension_per_N") < 0) need = "tension_per_N";
      }
      if (need) {
        snprintf(err, errsz, "%s:%d: missing column %s (a %s file needs it)", path, ln, need,
                 fc_fit_dkind_name[d->kind]);
        goto out;
      }
      continue;
    }
    if (nc != h.ncol) {
      snprintf(err, errsz, "%s:%d: %d cells, the header names %d columns", path, ln, nc, h.ncol);
      goto out;
    }
    int ci = col_index(&h, "tendon");
    if (ci < 0) ci = col_index(&h, "direction");
    if (ci < 0) ci = col_index(&h, "quantity");
    if (K->skip[0] && ci < 0) {
      snprintf(err, errsz, "%s:%d: [data %s] skip = %s: %s has no tendon, direction or quantity column to skip by",
               s->path, K->line_skip, d->name, K->skip, path);
      goto out;
    }
    if (K->skip[0] && in_list(K->skip, cells[ci])) {
      if (strlen(skipped) + strlen(cells[ci]) + 2 < sizeof skipped) {
        strcat(skipped, cells[ci]);
        strcat(skipped, ",");
      }
      continue;
    }
    fc_fitrow *rows = realloc(s->row, sizeof *rows * (size_t)(s->nrow + 1));
    if (!rows) {
      snprintf(err, errsz, "out of memory");
      goto out;
    }
    s->row = rows;
    fc_fitrow *r = &s->row[s->nrow];
    memset(r, 0, sizeof *r);
    r->set = k;
    r->line = ln;
    r->group = s->nrow;
    r->tendon = -1;
    for (int t = 0; t < m->nt; t++) r->in[t].kind = FC_IN_FREE;
      // a number cell, with its place in messages
#define CELL_NUM(idx, dst, what)                                                                                       \
  do {                                                                                                                 \
    if (fc_ini_number(cells[idx], &(dst))) {                                                                           \
      char pr_[120];                                                                                                   \
      fc_ini_escape(cells[idx], pr_, sizeof pr_);                                                                      \
      snprintf(err, errsz, "%s:%d: %s = '%s': expected %s", path, ln, h.col[idx], pr_, what);                          \
      goto out;                                                                                                        \
    }                                                                                                                  \
  } while (0)
    // posture: columns or the set's
    int pc[FC_NJ], npc = 0;
    for (int j = 0; j < FC_NJ; j++) {
      char nm[16];
      snprintf(nm, sizeof nm, "%s_deg", fc_joint_name[j]);
      pc[j] = col_index(&h, nm);
      npc += pc[j] >= 0;
    }
    if (npc == FC_NJ) {
      for (int j = 0; j < FC_NJ; j++) {
        double a;
        CELL_NUM(pc[j], a, "an angle in degrees");
        r->q[j] = a * DEG;
      }
      char where[1100];
      snprintf(where, sizeof where, "%s:%d", path, ln);
      char ps[128];
      snprintf(ps, sizeof ps, "%g,%g,%g,%g", r->q[0] / DEG, r->q[1] / DEG, r->q[2] / DEG, r->q[3] / DEG);
      if (fc_posture_parse(m, ps, r->q, msg, sizeof msg)) {
        snprintf(err, errsz, "%s: posture: %s", where, msg);
        goto out;
      }
    } else if (npc) {
      snprintf(err, errsz, "%s:%d: a posture needs all four columns ab_deg, mcp_deg, pip_deg, dip_deg", path, ln);
      goto out;
    } else if (have_qset) memcpy(r->q, qset, sizeof r->q);
    else if (d->kind != FC_DK_EXCURSION) {
      snprintf(err, errsz, "%s:%d: [data %s]: no posture (give posture = POSTURE or the *_deg columns)", s->path,
               d->line, d->name);
      goto out;
    }
    // loading
    int tc = col_index(&h, "tendon");
    if (d->kind != FC_DK_MAXFORCE && d->kind != FC_DK_EXCURSION && d->kind != FC_DK_SHARED) {
      int any = 0;
      for (int t = 0; t < m->nt; t++) {
        char nm[16];
        snprintf(nm, sizeof nm, "%s_N", m->tname[t]);
        int c = col_index(&h, nm);
        if (c < 0) continue;
        double F;
        CELL_NUM(c, F, "a tension in N");
        if (!(F >= 0 && F <= 10 * m->fmax[t])) {
          snprintf(err, errsz, "%s:%d: %s = %g: outside 0..%g N (ten times the maximal force)", path, ln, nm, F,
                   10 * m->fmax[t]);
          goto out;
        }
        r->in[t].kind = FC_IN_WEIGHT;
        r->in[t].value = F;
        any = 1;
      }
      if (tc >= 0) {
        int t = fc_tendon_index(m, cells[tc]);
        double fmax_alias = NAN;
        for (int a = 0; a < nal; a++)
          if (!strcmp(al[a].name, cells[tc])) {
            t = al[a].tendon;
            fmax_alias = al[a].fmax;
          }
        if (t < 0) {
          char pr[64];
          fc_ini_escape(cells[tc], pr, sizeof pr);
          snprintf(err, errsz, "%s:%d: tendon = '%s': expected FDP FDS ED LUM DI PI (or a name given in alias =)", path,
                   ln, pr);
          goto out;
        }
        int ck = col_index(&h, "load_kg"), cn = col_index(&h, "load_N"), cf = col_index(&h, "load_fraction_of_max");
        double F = NAN, v;
        if (ck >= 0) {
          CELL_NUM(ck, v, "a mass in kg");
          F = v * G_ACC;
        } else if (cn >= 0) {
          CELL_NUM(cn, v, "a tension in N");
          F = v;
        } else if (cf >= 0) {
          CELL_NUM(cf, v, "a fraction 0..1");
          if (!(v >= 0 && v <= 1)) {
            snprintf(err, errsz, "%s:%d: load_fraction_of_max = %g: expected 0..1", path, ln, v);
            goto out;
          }
          F = v * (isnan(fmax_alias) ? m->fmax[t] : fmax_alias);
        } else {
          snprintf(err, errsz, "%s:%d: missing column load_kg, load_N or load_fraction_of_max for the tendon's load",
                   path, ln);
          goto out;
        }
        if (!(F >= 0 && F <= 10 * m->fmax[t])) {
          snprintf(err, errsz, "%s:%d: load %g N on %s: outside 0..%g N", path, ln, F, m->tname[t], 10 * m->fmax[t]);
          goto out;
        }
        r->in[t].kind = FC_IN_WEIGHT;
        r->in[t].value = F;
        any = 1;
        snprintf(r->label, sizeof r->label, "%s %.3g N", cells[tc], F);
      }
      if (!any) {
        snprintf(err, errsz,
                 "%s:%d: no loading (a tendon with load_kg/load_N/load_fraction_of_max, or TENDON_N columns)", path,
                 ln);
        goto out;
      }
      if (!r->label[0]) {
        size_t q = 0;
        for (int t = 0; t < FC_NT && q < sizeof r->label; t++)
          if (r->in[t].kind == FC_IN_WEIGHT)
            q += (size_t)snprintf(r->label + q, sizeof r->label - q, "%s%s %.3g", q ? " " : "", m->tname[t],
                                  r->in[t].value);
      }
    }
    // the values and their uncertainties
    const char *names[FC_ROW_MAXV] = {0};
    char jn[FC_NJ][2][32];
    int nvn = 0;
    if (d->kind == FC_DK_TIPFORCE) {
      names[0] = "X_N";
      names[1] = "Y_N";
      names[2] = "Z_N";
      nvn = 3;
    } else if (d->kind == FC_DK_MAXFORCE) {
      names[0] = "max_force_N";
      nvn = 1;
    } else if (d->kind == FC_DK_EXCURSION) {
      names[0] = "excursion_mm";
      nvn = 1;
    } else if (d->kind == FC_DK_TENSION) {
      names[0] = "value";
      nvn = 1;
    } else if (d->kind == FC_DK_SHARED) {
      names[0] = "tension_per_N";
      nvn = 1;
    } else {
      for (int j = 0; j < FC_NJ; j++) {
        snprintf(jn[j][0], sizeof jn[j][0], "%s_flexion_deg", fc_joint_name[j]);
        snprintf(jn[j][1], sizeof jn[j][1], "%s_extension_deg", fc_joint_name[j]);
        for (int e = 0; e < 2; e++)
          if (col_index(&h, jn[j][e]) >= 0 && nvn < FC_ROW_MAXV) {
            names[nvn] = jn[j][e];
            r->vjoint[nvn] = j;
            r->vsign[nvn] = e ? -1 : 1;
            nvn++;
          }
      }
      if (!nvn) {
        snprintf(err, errsz, "%s:%d: an angles file needs JOINT_flexion_deg or JOINT_extension_deg columns", path, ln);
        goto out;
      }
    }
    for (int v = 0; v < nvn; v++) {
      int c = col_index(&h, names[v]);
      CELL_NUM(c, r->y[v], "a number");
      snprintf(r->vname[v], sizeof r->vname[v], "%s", names[v]);
      // uncertainty: NAME with _sd before the unit, "sd_UNIT", "sd", or the set's sd
      char sdn[48];
      const char *us = strrchr(names[v], '_');
      int sc = -1;
      if (us) {
        snprintf(sdn, sizeof sdn, "%.*s_sd%s", (int)(us - names[v]), names[v], us);
        sc = col_index(&h, sdn);
      }
      if (sc < 0 && nvn == 1) {
        sc = col_index(&h, "sd_N");
        if (sc < 0) sc = col_index(&h, "sd_mm");
        if (sc < 0) sc = col_index(&h, "sd");
      }
      if (sc >= 0) CELL_NUM(sc, r->sd[v], "an uncertainty > 0");
      else if (!isnan(K->sd)) r->sd[v] = K->sd;
      else {
        snprintf(err, errsz, "%s:%d: no uncertainty for %s (a column %s, or sd = in [data %s] of %s)", path, ln,
                 names[v], us ? sdn : "sd", d->name, s->path);
        goto out;
      }
      if (!(r->sd[v] > 0)) {
        snprintf(err, errsz, "%s:%d: uncertainty of %s = %g: must be > 0", path, ln, names[v], r->sd[v]);
        goto out;
      }
    }
    r->nv = nvn;
    if (d->kind == FC_DK_MAXFORCE || d->kind == FC_DK_SHARED) {
      int dc = col_index(&h, "direction");
      r->dir = strict_of(cells[dc]);
      if (r->dir < 0) {
        char pr[64];
        fc_ini_escape(cells[dc], pr, sizeof pr);
        snprintf(err, errsz, "%s:%d: direction = '%s': expected palmar, dorsal, radial, ulnar, distal or proximal",
                 path, ln, pr);
        goto out;
      }
      snprintf(r->label, sizeof r->label, "%s", fc_kin_strict_name[r->dir]);
    }
    if (d->kind == FC_DK_EXCURSION) {
      int t = fc_tendon_index(m, cells[tc]);
      if (t < 0) {
        char pr[64];
        fc_ini_escape(cells[tc], pr, sizeof pr);
        snprintf(err, errsz, "%s:%d: tendon = '%s': expected FDP FDS ED LUM DI PI", path, ln, pr);
        goto out;
      }
      if (tendon_path(m, t, NULL) < 0) {
        snprintf(err, errsz,
                 "%s:%d: tendon %s: its element %s ends in the extensor network; excursion data are taken only for "
                 "tendons that run to a bone without branching",
                 path, ln, cells[tc], m->el[m->input_el[t]].name);
        goto out;
      }
      r->tendon = t;
      memcpy(r->q, qfrom, sizeof r->q);
      memcpy(r->q_to, qto, sizeof r->q_to);
      snprintf(r->label, sizeof r->label, "%s", cells[tc]);
    }
    if (d->kind == FC_DK_SHARED) {
      int t = fc_tendon_index(m, cells[tc]);
      if (t < 0) {
        char pr[64];
        fc_ini_escape(cells[tc], pr, sizeof pr);
        snprintf(err, errsz, "%s:%d: tendon = '%s': expected a tendon of model %s", path, ln, pr, m->name);
        goto out;
      }
      if (d->without[t]) {
        snprintf(err, errsz, "%s:%d: tendon %s: the set's without = removes it", path, ln, cells[tc]);
        goto out;
      }
      r->tendon = t;
      r->force = 10;
      int fcol = col_index(&h, "force_N");
      if (fcol >= 0) {
        CELL_NUM(fcol, r->force, "a force in N");
        if (!(r->force > 0 && r->force <= 1e3)) {
          snprintf(err, errsz, "%s:%d: force_N = %g: expected 0 < N <= 1000", path, ln, r->force);
          goto out;
        }
      }
      snprintf(r->label, sizeof r->label, "%s %s %.3g N", cells[tc], fc_kin_strict_name[r->dir], r->force);
    }
    if (d->kind == FC_DK_TENSION) {
      int qc = col_index(&h, "quantity");
      snprintf(r->quantity, sizeof r->quantity, "%s", cells[qc]);
      char a[32], b[32] = "";
      char *sl = strchr(r->quantity, '/');
      if (sl) {
        snprintf(a, sizeof a, "%.*s", (int)(sl - r->quantity), r->quantity);
        snprintf(b, sizeof b, "%s", sl + 1);
      } else snprintf(a, sizeof a, "%s", r->quantity);
      for (int e = 0; e < (b[0] ? 2 : 1); e++) {
        const char *nm = e ? b : a;
        if (strcmp(nm, "proximal") && strcmp(nm, "terminal") && fc_element_index(m, nm) < 0) {
          char pr[64];
          fc_ini_escape(nm, pr, sizeof pr);
          snprintf(err, errsz, "%s:%d: quantity = '%s': expected an element of model %s, proximal, terminal, or A/B",
                   path, ln, pr, m->name);
          goto out;
        }
      }
      char lb[128];
      snprintf(lb, sizeof lb, "%s %s", r->quantity, r->label);
      snprintf(r->label, sizeof r->label, "%.47s", lb);
    }
#undef CELL_NUM
    s->nrow++;
  }
  if (!have_head) {
    snprintf(err, errsz, "%s: no header line (every line is a comment or blank)", path);
    goto out;
  }
  if (K->skip[0]) { /* every item of skip names a row: a misspelt one would skip nothing, silently */
    char buf[256], *save = NULL;
    snprintf(buf, sizeof buf, "%s", K->skip);
    for (char *tok = strtok_r(buf, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save)) {
      char want[80];
      snprintf(want, sizeof want, ",%.70s,", tok);
      char have[520];
      snprintf(have, sizeof have, ",%s", skipped);
      if (!strstr(have, want)) {
        snprintf(err, errsz, "%s:%d: [data %s] skip = %s: %s names no row of %s", s->path, K->line_skip, d->name,
                 K->skip, tok, path);
        goto out;
      }
    }
  }
  rc = 0;
out:
  fclose(f);
  return rc;
}

static void fit_defaults(fc_fitspec *s, const char *path) {
  memset(s, 0, sizeof *s);
  snprintf(s->path, sizeof s->path, "%s", path);
  fc_keys_defaults(fc_fit_keys, s, 1 | 2);
  s->global_evals = -1; /* by the free parameters (fc_fit.c) */
  s->polish_evals = -1;
  s->threads = 1;
  s->prop_contact = -1; /* the first tipforce set's, else weld */
}

int fc_fit_load_all(const char *path, const char *model, fc_fitspec *s, fc_model *m, char *err, size_t errsz) {
  fitloader *L = calloc(1, sizeof *L);
  if (!L) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  fit_defaults(s, path);
  L->s = s;
  int rc = -1;
  if (fc_ini_parse(path, &L->ini, fit_handler, err, errsz)) goto out;
  if (!L->seen_fit || !s->name[0]) {
    snprintf(err, errsz, "%s: missing [fit] name = NAME", path);
    goto out;
  }
  if (model) snprintf(s->model, sizeof s->model, "%s", model);
  {
    uint64_t h = FC_FNV_INIT;
    if (fc_fnv_file(path, &h) == 0) s->checksum = h;
  }
  if (!s->nset) {
    snprintf(err, errsz, "%s: no [data NAME] section: a fit needs measurements", path);
    goto out;
  }
  {
    int nfit = 0;
    for (int k = 0; k < s->nset; k++) nfit += !s->set[k].test;
    if (!nfit) {
      snprintf(err, errsz, "%s:%d: [data %s] use = test: every data set is a test set; a fit needs one to fit", path,
               s->set[s->nset - 1].use_line, s->set[s->nset - 1].name);
      goto out;
    }
    if (s->cv_kfold == FC_CV_SETS && nfit < 2) {
      snprintf(err, errsz, "%s:%d: [fit] cv = sets: leaving one data set out needs at least two (there is one%s)", path,
               s->cv_line, nfit < s->nset ? " to fit; test sets are not fitted" : "");
      goto out;
    }
  }
  if (!s->npar) {
    snprintf(err, errsz, "%s: no [free] parameters", path);
    goto out;
  }
  {
    char msg[700];
    if (fc_model_open(m, s->model, msg, sizeof msg)) {
      snprintf(err, errsz, "%s: model = %s: %s", path, s->model, msg);
      goto out;
    }
  }
  // parameters: groups' members, names, bounds and priors
  for (int k = 0; k < s->npar; k++) {
    fc_fitpar *p = &s->par[k];
    char what[300], name[64];
    snprintf(name, sizeof name, "%s", p->name);
    for (int i = 0; i < k; i++)
      if (!strcmp(s->par[i].name, name)) {
        snprintf(err, errsz, "%s:%d: [free] %s: freed twice", path, p->line, name);
        goto bad_model;
      }
    if (!strncmp(name, "group.", 6)) {
      int g;
      for (g = 0; g < L->ngroup; g++)
        if (!strcmp(L->group_name[g], name + 6)) break;
      if (g < L->ngroup) {
        char buf[512];
        snprintf(buf, sizeof buf, "%s", L->group_members[g]);
        char *save = NULL;
        for (char *tok = strtok_r(buf, ", ", &save); tok; tok = strtok_r(NULL, ", ", &save)) {
          if (p->nmem == FC_GROUP_MAX) {
            snprintf(err, errsz, "%s:%d: [group %s] members: at most %d", path, L->group_line[g], L->group_name[g],
                     FC_GROUP_MAX);
            goto bad_model;
          }
          snprintf(p->mem_name[p->nmem++], sizeof p->mem_name[0], "%s", tok);
        }
      }
    }
    if (fc_fit_par_resolve(m, name, p, what, sizeof what)) {
      snprintf(err, errsz, "%s:%d: [free] %s: %s", path, p->line, name, what);
      goto bad_model;
    }
    if (parse_free(L->par_spec[k], p, s->prior_spread, what, sizeof what)) {
      snprintf(err, errsz, "%s:%d: [free] %s = %s: %s", path, p->line, name, L->par_spec[k], what);
      goto bad_model;
    }
  }
  // a group nobody frees is a mistake worth naming
  for (int g = 0; g < L->ngroup; g++) {
    int used = 0;
    for (int k = 0; k < s->npar; k++)
      if (!strncmp(s->par[k].name, "group.", 6) && !strcmp(s->par[k].name + 6, L->group_name[g])) used = 1;
    if (!used) {
      snprintf(err, errsz, "%s:%d: [group %s]: not freed in [free] (add group.%s = LO..HI)", path, L->group_line[g],
               L->group_name[g], L->group_name[g]);
      goto bad_model;
    }
  }
  // the data sets
  for (int k = 0; k < s->nset; k++) {
    fc_fitset *d = &s->set[k];
    if ((int)d->kind < 0) {
      snprintf(err, errsz,
               "%s:%d: [data %s]: missing kind = tipforce | angles | tension | maxforce | excursion | shared", path,
               d->line, d->name);
      goto bad_model;
    }
    if (!d->file[0]) {
      snprintf(err, errsz, "%s:%d: [data %s]: missing file = CSV", path, d->line, d->name);
      goto bad_model;
    }
    for (int i = 0; fc_fit_data_keys[i].key && i < 24; i++) {
      const char *where = L->key_line[k][i] ? set_key_applies(d, fc_fit_data_keys[i].key) : NULL;
      if (where) {
        snprintf(err, errsz, "%s:%d: [data %s] %s: does not apply to a %s set (only to %s); remove it", path,
                 L->key_line[k][i], d->name, fc_fit_data_keys[i].key, fc_fit_dkind_name[d->kind], where);
        goto bad_model;
      }
    }
    if (L->keys[k].frame[0]) {
      if (parse_frame(L->keys[k].frame, d->frame)) {
        snprintf(err, errsz,
                 "%s:%d: [data %s] frame = %s: not a rotation (expected a signed axis permutation such as -x,+z,-y, or "
                 "nine numbers of an orthogonal matrix, row-major)",
                 path, L->keys[k].line_frame, d->name, L->keys[k].frame);
        goto bad_model;
      }
      snprintf(d->frame_text, sizeof d->frame_text, "%s", L->keys[k].frame);
    }
    if (L->keys[k].without[0]) {
      char msg[200];
      if (fc_tendon_set(m, L->keys[k].without, d->without, msg, sizeof msg)) {
        snprintf(err, errsz, "%s: [data %s] without = %s: %s", path, d->name, L->keys[k].without, msg);
        goto bad_model;
      }
    }
    if (read_set(m, s, k, &L->keys[k], err, errsz)) goto bad_model;
  }
  if (!s->nrow) {
    snprintf(err, errsz, "%s: the data files hold no rows", path);
    goto bad_model;
  }
  if (s->cv_kfold > 0) { /* K folds of the fitted conditions: no more folds than conditions */
    int nfit = 0;
    for (int i = 0; i < s->nrow; i++) nfit += !s->set[s->row[i].set].test;
    if (s->cv_kfold > nfit) {
      snprintf(err, errsz,
               "%s:%d: [fit] cv = folds:%d: the fit has %d conditions (rows) to fit, so at most folds:%d (or cv = "
               "conditions)",
               path, s->cv_line, s->cv_kfold, nfit, nfit);
      goto bad_model;
    }
  }
  if (s->global_evals < 0) s->global_evals = 60 * s->npar;
  if (s->polish_evals < 0) s->polish_evals = 200 * s->npar;
  // the next experiment's postures: named, or the distinct postures of the force data
  if (L->prop_postures[0]) {
    char buf[1024], *save = NULL;
    snprintf(buf, sizeof buf, "%s", L->prop_postures);
    for (char *tok = strtok_r(buf, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
      char msg[300];
      if (s->nprop_post == 16) {
        snprintf(err, errsz, "%s:%d: [propose] postures: at most 16", path, L->prop_line);
        goto bad_model;
      }
      if (fc_posture_parse(m, tok, s->prop_q[s->nprop_post], msg, sizeof msg)) {
        snprintf(err, errsz, "%s:%d: [propose] postures = %s: %s", path, L->prop_line, tok, msg);
        goto bad_model;
      }
      snprintf(s->prop_post[s->nprop_post++], sizeof s->prop_post[0], "%.47s", tok);
    }
  } else {
    for (int r = 0; r < s->nrow && s->nprop_post < 16; r++) {
      fc_dkind k = s->set[s->row[r].set].kind;
      if (k != FC_DK_TIPFORCE && k != FC_DK_MAXFORCE) continue;
      int seen = 0;
      for (int i = 0; i < s->nprop_post; i++)
        if (!memcmp(s->prop_q[i], s->row[r].q, sizeof s->prop_q[i])) seen = 1;
      if (seen) continue;
      memcpy(s->prop_q[s->nprop_post], s->row[r].q, sizeof s->prop_q[0]);
      snprintf(s->prop_post[s->nprop_post++], sizeof s->prop_post[0], "%.0f,%.0f,%.0f,%.0f", s->row[r].q[0] / DEG,
               s->row[r].q[1] / DEG, s->row[r].q[2] / DEG, s->row[r].q[3] / DEG);
    }
    if (!s->nprop_post) {
      fc_posture_parse(m, "flexed", s->prop_q[0], err, errsz);
      snprintf(s->prop_post[s->nprop_post++], sizeof s->prop_post[0], "flexed");
    }
  }
  if (s->prop_contact < 0) {
    s->prop_contact = FC_CONTACT_WELD;
    for (int k = 0; k < s->nset; k++)
      if (s->set[k].kind == FC_DK_TIPFORCE) {
        s->prop_contact = s->set[k].contact;
        break;
      }
  }
  rc = 0;
  goto out;
bad_model:
  fc_model_free(m);
out:
  free(L);
  if (rc) {
    free(s->row);
    s->row = NULL;
    s->nrow = 0;
  }
  return rc;
}

void fc_fit_spec_free(fc_fitspec *s) {
  free(s->row);
  s->row = NULL;
  s->nrow = 0;
}

int fc_fit_nvalues(const fc_fitspec *s) {
  int n = 0;
  for (int r = 0; r < s->nrow; r++) n += s->row[r].nv;
  return n;
}

/* ------------------------------------------------------------------ predictions */

static double quantity_of(const fc_model *m, const fc_netout *o, const char *q) {
  double prox, term;
  fc_net_slips(m, o, &prox, &term);
  if (!strcmp(q, "proximal")) return prox;
  if (!strcmp(q, "terminal")) return term;
  int e = fc_element_index(m, q);
  return e >= 0 ? o->T[e] : NAN;
}

/* the load of a steady-state row: tipforce in contact at its posture (joint springs resting
   there); angles from its start (loaded: the row's inputs; unloaded: the defaults); tension at
   its posture (solved locked) */
static void row_load(const fc_model *m, const fc_fitspec *s, const fc_fitrow *r, int loaded, fc_load *ld) {
  const fc_fitset *d = &s->set[r->set];
  fc_load_init(m, ld);
  memcpy(ld->q_ref, r->q, sizeof ld->q_ref);
  if (d->kind == FC_DK_TIPFORCE) {
    memcpy(ld->q_rest, r->q, sizeof ld->q_rest);
    ld->contact = d->contact;
  }
  if (loaded) memcpy(ld->in, r->in, sizeof ld->in);
  fc_load_prepare(m, ld);
}

static int predict_row(const fc_model *m, const fc_fitspec *s, const fc_fitrow *r, double *out) {
  const fc_fitset *d = &s->set[r->set];
  fc_load ld;
  fc_state st;
  switch (d->kind) {
  case FC_DK_TIPFORCE: {
    row_load(m, s, r, 1, &ld);
    if (fc_solve(m, &ld, 0, &st) != FC_CONVERGED) return -1;
    for (int a = 0; a < 3; a++)
      out[a] =
          d->frame[3 * a] * st.ft_base[0] + d->frame[3 * a + 1] * st.ft_base[1] + d->frame[3 * a + 2] * st.ft_base[2];
    return 0;
  }
  case FC_DK_ANGLES: {
    /* the change from the unloaded finger's steady state reached from the same start */
    row_load(m, s, r, 0, &ld);
    fc_state s0;
    if (fc_solve(m, &ld, 0, &s0) != FC_CONVERGED) return -1;
    row_load(m, s, r, 1, &ld);
    if (fc_solve(m, &ld, 0, &st) != FC_CONVERGED) return -1;
    for (int v = 0; v < r->nv; v++) out[v] = r->vsign[v] * (st.v[r->vjoint[v]] - s0.v[r->vjoint[v]]) / DEG;
    return 0;
  }
  case FC_DK_TENSION: {
    row_load(m, s, r, 1, &ld);
    if (fc_solve(m, &ld, 1, &st) != FC_CONVERGED) return -1;
    const char *sl = strchr(r->quantity, '/');
    if (sl) {
      char a[32];
      snprintf(a, sizeof a, "%.*s", (int)(sl - r->quantity), r->quantity);
      double num = quantity_of(m, &st.net, a), den = quantity_of(m, &st.net, sl + 1);
      if (!(fabs(den) > 1e-9)) return -1;
      out[0] = num / den;
    } else out[0] = quantity_of(m, &st.net, r->quantity);
    return 0;
  }
  case FC_DK_MAXFORCE: {
    /* the compliant definition (static rows are predicted by predict_static, one pattern search a posture) */
    double tlo[FC_NT], thi[FC_NT];
    for (int t = 0; t < m->nt; t++) {
      tlo[t] = m->fmin;
      thi[t] = d->without[t] ? m->fmin : m->fmax[t];
    }
    fc_forces_opts o;
    fc_forces_opts_default(m, &o);
    memcpy(o.q, r->q, sizeof o.q);
    memcpy(o.tlo, tlo, sizeof tlo);
    memcpy(o.thi, thi, sizeof thi);
    o.contact = d->contact;
    o.linear_only = 1;
    o.compliant_only = 1;
    fc_forces fr;
    char e[256];
    int rc = fc_forces_run(m, &o, &fr, e, sizeof e);
    /* no force strictly that way: the model's largest is 0 N (a prediction, not a failure) */
    if (rc == 0) out[0] = fr.compliant.sum.strict_ok[r->dir] ? fr.compliant.sum.strict[r->dir] : 0;
    fc_forces_free(&fr);
    return rc == 0 ? 0 : -1;
  }
  case FC_DK_SHARED: return -1; /* predict_static's */
  case FC_DK_EXCURSION: {
    int path[FC_MAXE];
    int np = tendon_path(m, r->tendon, path);
    double x = 0;
    for (int k = 0; k < np; k++) {
      const fc_element *el = &m->el[path[k]];
      for (int j = 0; j < FC_NJ; j++) {
        if (el->cross[j].form == FC_FORM_NONE) continue;
        double e0, e1, rr, dd;
        fc_cross_eval(&el->cross[j], r->q[j], &e0, &rr, &dd);
        fc_cross_eval(&el->cross[j], r->q_to[j], &e1, &rr, &dd);
        x += e1 - e0;
      }
    }
    out[0] = x;
    return 0;
  }
  }
  return -1;
}

/* ---- predictions with their parameter derivatives, by the implicit function theorem */

int fc_fit_row_has_grad(const fc_fitspec *s, int row) {
  /* an arm ratio ties one crossing to another that other parameters move: the sensitivities of
     single atoms do not see that, so every row is differenced */
  for (int p = 0; p < s->npar; p++)
    if (s->par[p].kind == FC_P_ARM_RATIO) return 0;
  fc_dkind k = s->set[s->row[row].set].kind;
  return k == FC_DK_TIPFORCE || k == FC_DK_ANGLES || k == FC_DK_TENSION;
}

/* d quantity / dp from element tension derivatives dT (the same rule as quantity_of) */
static double dquantity(const fc_model *m, const double *dT, const char *q) {
  double prox, term;
  fc_net_slips_of(m, dT, &prox, &term);
  if (!strcmp(q, "proximal")) return prox;
  if (!strcmp(q, "terminal")) return term;
  int e = fc_element_index(m, q);
  return e >= 0 ? dT[e] : NAN;
}

int fc_fit_predict_grad(const fc_model *m, fc_sens_ws *ws, const fc_fitspec *s, int row, const double *p, double *out,
                        double *d) {
  const fc_fitrow *r = &s->row[row];
  const fc_fitset *ds = &s->set[r->set];
  const int np = s->npar;
  double conv[FC_FIT_MAXP];
  for (int k = 0; k < np; k++)
    conv[k] = (s->par[k].kind == FC_P_CROSS_SCALE || s->par[k].kind == FC_P_GROUP) ? 1 / p[k] : 1;
  fc_sens *S1 = malloc(sizeof *S1), *S0 = malloc(sizeof *S0);
  int rc = -1;
  char err[200];
  if (!ws || !S1 || !S0) goto done;
  fc_load ld, l0;
  fc_state st, s0;
  switch (ds->kind) {
  case FC_DK_TIPFORCE: {
    row_load(m, s, r, 1, &ld);
    if (fc_solve(m, &ld, 0, &st) != FC_CONVERGED) goto done;
    /* the tare: the unloaded state, every input at the floor (the load's own start) */
    l0 = ld;
    for (int t = 0; t < m->nt; t++) l0.in[t] = (fc_input){FC_IN_FREE, 0};
    if (fc_solve(m, &l0, 0, &s0) != FC_CONVERGED) goto done;
    for (int a = 0; a < 3; a++)
      if (fabs(s0.f_base[a] - st.f0_base[a]) > 1e-7 * (1 + fabs(st.f0_base[a]))) {
        rc = 1;
        goto done;
      }
    if (fc_sens_state(ws, &ld, 0, &st, s->par, np, S1, err, sizeof err) ||
        fc_sens_state(ws, &l0, 0, &s0, s->par, np, S0, err, sizeof err)) {
      rc = 1;
      goto done;
    }
    for (int a = 0; a < 3; a++) {
      out[a] = ds->frame[3 * a] * st.ft_base[0] + ds->frame[3 * a + 1] * st.ft_base[1] +
               ds->frame[3 * a + 2] * st.ft_base[2];
      for (int k = 0; k < np; k++) {
        double v = 0;
        for (int b = 0; b < 3; b++) v += ds->frame[3 * a + b] * (S1->dtip[k][b] - S0->dtip[k][b]);
        d[a * np + k] = v * conv[k];
      }
    }
    rc = 0;
    break;
  }
  case FC_DK_ANGLES: {
    row_load(m, s, r, 0, &l0);
    if (fc_solve(m, &l0, 0, &s0) != FC_CONVERGED) goto done;
    row_load(m, s, r, 1, &ld);
    if (fc_solve(m, &ld, 0, &st) != FC_CONVERGED) goto done;
    if (fc_sens_state(ws, &ld, 0, &st, s->par, np, S1, err, sizeof err) ||
        fc_sens_state(ws, &l0, 0, &s0, s->par, np, S0, err, sizeof err)) {
      rc = 1;
      goto done;
    }
    for (int v = 0; v < r->nv; v++) {
      int j = r->vjoint[v];
      out[v] = r->vsign[v] * (st.v[j] - s0.v[j]) / DEG;
      for (int k = 0; k < np; k++) d[v * np + k] = r->vsign[v] * (S1->dv[k][j] - S0->dv[k][j]) / DEG * conv[k];
    }
    rc = 0;
    break;
  }
  case FC_DK_TENSION: {
    row_load(m, s, r, 1, &ld);
    if (fc_solve(m, &ld, 1, &st) != FC_CONVERGED) goto done;
    if (fc_sens_state(ws, &ld, 1, &st, s->par, np, S1, err, sizeof err)) {
      rc = 1;
      goto done;
    }
    const char *sl = strchr(r->quantity, '/');
    if (sl) {
      char a[32];
      snprintf(a, sizeof a, "%.*s", (int)(sl - r->quantity), r->quantity);
      double num = quantity_of(m, &st.net, a), den = quantity_of(m, &st.net, sl + 1);
      if (!(fabs(den) > 1e-9)) goto done;
      out[0] = num / den;
      for (int k = 0; k < np; k++) {
        double dn = dquantity(m, S1->dT[k], a), dd = dquantity(m, S1->dT[k], sl + 1);
        d[k] = (dn * den - num * dd) / (den * den) * conv[k];
      }
    } else {
      out[0] = quantity_of(m, &st.net, r->quantity);
      for (int k = 0; k < np; k++) d[k] = dquantity(m, S1->dT[k], r->quantity) * conv[k];
    }
    rc = 0;
    break;
  }
  default: rc = 1;
  }
done:
  free(S1);
  free(S0);
  return rc;
}

/* static maxima: one pattern search per set and posture serves all its directions */
static void predict_static(const fc_model *m, const fc_fitspec *s, const int *offs, double *pred, int *ok) {
  fc_static_set ss;
  int have = 0, hset = -1;
  for (int r = 0; r < s->nrow; r++) {
    const fc_fitrow *w = &s->row[r];
    const fc_fitset *d = &s->set[w->set];
    if (!(d->kind == FC_DK_MAXFORCE && d->static_def) && d->kind != FC_DK_SHARED) continue;
    if (!have || hset != w->set || memcmp(ss.q, w->q, sizeof ss.q)) {
      if (have) fc_static_free(&ss);
      double tlo[FC_NT], thi[FC_NT];
      for (int t = 0; t < m->nt; t++) {
        tlo[t] = m->fmin;
        thi[t] = d->without[t] ? m->fmin : m->fmax[t];
      }
      have = fc_static_prepare(m, w->q, tlo, thi, &ss) == 0;
      if (!have) {
        fc_static_free(&ss);
        ok[r] = 0;
        continue;
      }
      hset = w->set;
    }
    fc_kin k;
    fc_kin_eval(m, w->q, &k);
    double dir[3], v;
    fc_kin_strict_direction(k.R, w->dir, dir);
    if (d->kind == FC_DK_SHARED) {
      /* the force shared with least effort over the set: the tendon's tension per newton; a force
         the set cannot make has no such sharing (the row fails and the report says so) */
      double target[3] = {w->force * dir[0], w->force * dir[1], w->force * dir[2]}, t[FC_NT];
      const int st = fc_static_min_effort(m, &ss, target, d->effort, &v, t, NULL);
      ok[r] = st == 0;
      pred[offs[r]] = st == 0 ? t[w->tendon] / w->force : NAN;
      continue;
    }
    const int st = fc_static_max(m, &ss, dir, 1, &v, NULL, NULL, NULL);
    ok[r] = st >= 0; /* 1: no force strictly that way, the largest 0 N */
    pred[offs[r]] = st == 0 ? v : st == 1 ? 0 : NAN;
  }
  if (have) fc_static_free(&ss);
}

int fc_fit_predict(const fc_model *m, const fc_fitspec *s, double *pred, int *ok) {
  int off[1024], nfail = 0, o = 0;
  int *offs = s->nrow <= 1024 ? off : malloc(sizeof(int) * (size_t)s->nrow);
  for (int r = 0; r < s->nrow; r++) {
    offs[r] = o;
    o += s->row[r].nv;
  }
  predict_static(m, s, offs, pred, ok);
#pragma omp parallel for schedule(dynamic, 1) num_threads(s->threads > 0 ? s->threads : 1)
  for (int r = 0; r < s->nrow; r++) {
    const fc_fitset *d = &s->set[s->row[r].set];
    if ((d->kind == FC_DK_MAXFORCE && d->static_def) || d->kind == FC_DK_SHARED) continue;
    ok[r] = predict_row(m, s, &s->row[r], pred + offs[r]) == 0;
  }
  for (int r = 0; r < s->nrow; r++)
    if (!ok[r]) {
      for (int v = 0; v < s->row[r].nv; v++) pred[offs[r] + v] = NAN;
      nfail++;
    }
  if (offs != off) free(offs);
  return nfail;
}

void fc_fit_force_errors(const double *y, const double *p, double *ang_xy, double *ang_xz, double *mag_pct) {
  double a1 = atan2(y[1], y[0]), a2 = atan2(p[1], p[0]);
  double d = fabs(a1 - a2);
  if (d > M_PI) d = 2 * M_PI - d;
  *ang_xy = d / DEG;
  a1 = atan2(y[2], y[0]);
  a2 = atan2(p[2], p[0]);
  d = fabs(a1 - a2);
  if (d > M_PI) d = 2 * M_PI - d;
  *ang_xz = d / DEG;
  double my = sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]), mp = sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  *mag_pct = my > 0 ? 100 * fabs(mp - my) / my : NAN;
}
