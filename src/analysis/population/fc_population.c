/* fc_population.c: fc_population.h. */
#include "fc_population.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_linalg.h>

#include "fc_design.h"
#include "fc_forces.h"
#include "fc_ini.h"
#include "fc_keys.h"
#include "fc_io.h"
#include "fc_job.h"
#include "fc_posture.h"
#include "fc_coupling.h"
#include "fc_reach.h"

/* ---------------------------------------------------------------- the file */

typedef struct {
  fc_ini ini; /* first: the handler's user pointer */
  fc_population *p;
  const fc_model *m;
  int model_only; /* the first pass: [population] model alone (the postures need the model) */
  int par_has_dist[FC_POP_MAXP], par_line[FC_POP_MAXP], out_line[FC_POP_MAXOUT], out_has_kind[FC_POP_MAXOUT];
  int out_key_line[FC_POP_MAXOUT][16]; /* the line each output key was given on (0: not given) */
  char req_name[FC_POP_MAXOUT][64];
  double req_val[FC_POP_MAXOUT];
  int req_line[FC_POP_MAXOUT], nreq;
  char corr_a[64][64], corr_b[64][64];
  double corr_v[64];
  int corr_line[64], ncorr, spec_line;
  int fingers_line; /* where fingers = was given (0: not) */
} popl;

static int pfail(popl *L, const char *s, const char *n, const char *v, const char *what) {
  return fc_ini_fail(&L->ini, s, n, v, what);
}

static double range_mass(const fc_dist *d);

static int parse_dist(const char *v, fc_dist *d) {
  char kind[16], range[128] = "", tail;
  double a, b;
  d->lo = -INFINITY;
  d->hi = INFINITY;
  if (fc_ini_nondecimal(v)) return -1; /* a distribution's numbers are decimal */
  int n = sscanf(v, "%15s %lf %lf %127s %c", kind, &a, &b, range, &tail);
  if (!strcmp(kind, "uniform")) {
    double lo, hi;
    char r[128];
    if (sscanf(v, "uniform %127s %c", r, &tail) != 1 || fc_job_parse_range(r, &lo, &hi)) return -1;
    if (!(isfinite(lo) && isfinite(hi) && lo < hi)) return -1;
    d->kind = FC_DIST_UNIFORM;
    d->a = lo;
    d->b = hi;
    d->lo = lo;
    d->hi = hi;
    return 0;
  }
  if (n < 3 || n > 4 || !isfinite(a) || !isfinite(b) || !(b > 0)) return -1;
  if (!strcmp(kind, "normal")) d->kind = FC_DIST_NORMAL;
  else if (!strcmp(kind, "lognormal")) {
    if (!(a > 0)) return -1;
    d->kind = FC_DIST_LOGNORMAL;
  } else return -1;
  d->a = a;
  d->b = b;
  if (n == 4 && fc_job_parse_range(range, &d->lo, &d->hi)) return -1;
  if (n == 4 && !(range_mass(d) > 0)) return -2;
  return 0;
}

static int p_levels(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  double x;
  if (fc_ini_number(v, &x) || x < 2 || x > 100 || x != floor(x) || (long)x % 2) return -1;
  ((fc_population *)o)->morris_levels = (int)x;
  return 0;
}
#define P_(f) offsetof(fc_population, f)
#define PS_(f) P_(f), sizeof(((fc_population *)0)->f)
/* a population file's [population] keys (sc 1), [sobol] (2) and [morris] (4) */
const fc_key fc_population_keys[] = {
    {"name", NULL, FC_KEY_NAME, PS_(name), 0, 0, NULL, NULL, "population", NULL, "the output folder's name", 1, 0},
    {"model", NULL, FC_KEY_STR, PS_(model), 0, 0, NULL, NULL, "human", "a parameter set's name or file",
     "the base model the fingers are drawn around", 1, 0},
    {"fingers", NULL, FC_KEY_LONG, P_(fingers), 0, 1, 1e7, NULL, NULL, "100", "a whole number of fingers, 1..1e7",
     "fingers drawn", 1, 0},
    {"seed", NULL, FC_KEY_LONG, P_(seed), 0, 0, 2147483647.0, NULL, NULL, "1", "a whole number >= 0", "the random seed",
     1, 0},
    {"threads", NULL, FC_KEY_INT, P_(threads), 0, 1, 256, NULL, NULL, "1", "1..256 threads",
     "OpenMP threads (results do not depend on them)", 1, 0},
    {"checkpoint", NULL, FC_KEY_LONG, P_(checkpoint), 0, 1, 1e9, NULL, NULL, "1000",
     "the rows between checkpoints, 1..1e9", "rows between checkpoints of a long run", 1, 0},
    {"specimens", NULL, FC_KEY_STR, PS_(specimens), 0, 0, NULL, NULL, NULL,
     "a CSV file (beside the population file when relative)", "measured fingers instead of drawn ones", 1, 0},
    {"description", NULL, FC_KEY_IGNORE, 0, 0, 0, 0, NULL, NULL, NULL, "text", "what the population is for (not used)",
     1, 0},
    {"samples", NULL, FC_KEY_INT, P_(sobol_n), 0, 8, 1e6, NULL, NULL, NULL, "a whole number of base samples, 8..1e6",
     "Sobol indices' base samples", 2, 0},
    {"bootstrap", NULL, FC_KEY_INT, P_(sobol_boot), 0, 0, 10000, NULL, NULL, "200", "0..10000 resamples",
     "the indices' bootstrap resamples (0: no intervals)", 2, 0},
    {"trajectories", NULL, FC_KEY_INT, P_(morris_r), 0, 2, 1e6, NULL, NULL, NULL, "2..1e6 trajectories",
     "Morris trajectories", 4, 0},
    {"levels", NULL, FC_KEY_CALL, 0, 0, 0, 0, NULL, p_levels, NULL, "an even number of levels, 2..100",
     "Morris grid levels", 4, 0},
    {NULL, NULL, FC_KEY_NUM, 0, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, 0, 0},
};
#undef P_
#undef PS_
_Static_assert(sizeof(fc_out_kind) == sizeof(int), "a choice row writes an int");
#define O_(f) offsetof(fc_pop_out, f)
/* an [output NAME] section's keys (its posture, read against the model, by the reader itself) */
const fc_key fc_population_output_keys[] = {
    {"kind", NULL, FC_KEY_CHOICE, O_(kind), 0, 0, 0,
     "maxforce|coupling_slope|volume|coupling_dip|reach_area|assist|alone", NULL, NULL,
     "maxforce, volume, coupling_slope, coupling_dip, reach_area, assist or alone", "what the output is", 1, 0},
    {"direction", NULL, FC_KEY_CHOICE, O_(dir), 0, 0, 0, "palmar|dorsal|radial|ulnar|distal|proximal", NULL, NULL, NULL,
     "maxforce: the strict direction", 1, 0},
    {"posture", NULL, FC_KEY_STR, O_(posture), sizeof(((fc_pop_out *)0)->posture), 0, 0, NULL, NULL, "flexed",
     "a posture's name, file or angles", "maxforce, volume: the posture", 1, 0},
    {"definition", NULL, FC_KEY_CHOICE, O_(static_def), 0, 0, 0, "compliant|static", NULL, "static", NULL,
     "maxforce, volume: the force set", 1, 0},
    {"contact", NULL, FC_KEY_CHOICE, O_(contact), 0, FC_CONTACT_PIN, 0, "pin|weld", NULL, NULL, NULL,
     "compliant: the fingertip contact (default pin)", 1, 0},
    {"pip", NULL, FC_KEY_NUM, O_(pip_deg), 0, 0, 120, NULL, NULL, NULL, "the PIP angle in degrees, 0..120",
     "coupling_dip: the PIP angle the DIP angle is read at", 1, 0},
    {"samples", NULL, FC_KEY_INT, O_(samples), 0, 16, 1e5, NULL, NULL, NULL, "16..1e5 samples",
     "reach_area: Sobol samples of the tension box", 1, 0},
    {"joint", NULL, FC_KEY_CHOICE, O_(joint), 0, 0, 0, "mcp|pip|dip", NULL, NULL, NULL, "assist: the joint", 1, 0},
    {"design", NULL, FC_KEY_STR, O_(design), sizeof(((fc_pop_out *)0)->design), 0, 0, NULL, NULL, NULL, "a design file",
     "assist, alone: the design file", 1, 0},
    {NULL, NULL, FC_KEY_NUM, 0, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, 0, 0},
};
#undef O_

/* NULL when an output's key applies to it, else the outputs it applies to: a key that does not
   apply is refused rather than ignored */
static const char *out_key_applies(const fc_pop_out *o, const char *key) {
  const int force = o->kind == FC_OUT_MAXFORCE || o->kind == FC_OUT_VOLUME;
  if (!strcmp(key, "direction")) return o->kind == FC_OUT_MAXFORCE ? NULL : "maxforce outputs";
  if (!strcmp(key, "posture") || !strcmp(key, "definition")) return force ? NULL : "maxforce and volume outputs";
  if (!strcmp(key, "contact"))
    return force && !o->static_def ? NULL : "maxforce and volume outputs of definition = compliant";
  if (!strcmp(key, "pip")) return o->kind == FC_OUT_COUPLING_DIP ? NULL : "coupling_dip outputs";
  if (!strcmp(key, "samples")) return o->kind == FC_OUT_REACH_AREA ? NULL : "reach_area outputs";
  if (!strcmp(key, "joint")) return o->kind == FC_OUT_ASSIST ? NULL : "assist outputs";
  if (!strcmp(key, "design"))
    return o->kind == FC_OUT_ASSIST || o->kind == FC_OUT_ALONE ? NULL : "assist and alone outputs";
  return NULL;
}

/* key = val of a section through its table's rows of scope sc: 1 read, 0 refused or not a key there
   (recorded, the unknown key's message listing that scope's keys) */
static int by_table(popl *L, const fc_key *tab, unsigned sc, void *obj, const char *sec, const char *name,
                    const char *val) {
  const int r = fc_keys_read(tab, sc, obj, &L->ini, sec, name, val);
  return r >= 0 ? r : fc_keys_unknown(tab, sc, "", &L->ini, sec, name, val);
}

static int handler(void *u, const char *sec, const char *name, const char *val) {
  popl *L = u;
  fc_population *p = L->p;
  if (L->ini.err[0]) return 0;
  if (!name) return 1;
  if (L->model_only) {
    if (!strcmp(sec, "population") && !strcmp(name, "model") &&
        fc_ini_copy(&L->ini, p->model, sizeof p->model, sec, name, val))
      return 0;
    return 1;
  }
  if (!strcmp(sec, "population")) {
    if (!by_table(L, fc_population_keys, 1, p, sec, name, val)) return 0;
    if (!strcmp(name, "fingers")) L->fingers_line = L->ini.line;
    if (!strcmp(name, "specimens")) L->spec_line = L->ini.line;
    return 1;
  }
  if (!strncmp(sec, "param ", 6)) {
    int k = -1;
    for (int i = 0; i < p->np; i++)
      if (!strcmp(p->par[i].name, sec + 6)) k = i;
    if (k < 0) {
      if (p->np == FC_POP_MAXP) return pfail(L, sec, name, val, "at most 20 parameters");
      k = p->np++;
      memset(&p->par[k], 0, sizeof p->par[k]);
      if (fc_ini_copy(&L->ini, p->par[k].name, sizeof p->par[k].name, sec, "name", sec + 6)) return 0;
      L->par_line[k] = L->ini.line;
    }
    if (strcmp(name, "dist")) return pfail(L, sec, name, val, "unknown key (dist)");
    int pd = parse_dist(val, &p->dist[k]);
    if (pd == -2)
      return pfail(
          L, sec, name, val,
          "the range holds no probability under that distribution (too many SD from its mean for any double to tell)");
    if (pd)
      return pfail(
          L, sec, name, val,
          "expected uniform LO..HI, normal MEAN SD [LO..HI] or lognormal MEDIAN SIGMA [LO..HI] (SD, SIGMA > 0)");
    L->par_has_dist[k] = 1;
    return 1;
  }
  if (!strncmp(sec, "output ", 7)) {
    int k = -1;
    for (int i = 0; i < p->nout; i++)
      if (!strcmp(p->out[i].name, sec + 7)) k = i;
    if (k < 0) {
      if (p->nout == FC_POP_MAXOUT) return pfail(L, sec, name, val, "at most 16 outputs");
      k = p->nout++;
      memset(&p->out[k], 0, sizeof p->out[k]);
      fc_keys_defaults(fc_population_output_keys, &p->out[k], 1);
      p->out[k].contact = FC_CONTACT_PIN;
      p->out[k].dir = -1;
      if (fc_ini_copy(&L->ini, p->out[k].name, sizeof p->out[k].name, sec, "name", sec + 7)) return 0;
      L->out_line[k] = L->ini.line;
    }
    fc_pop_out *o = &p->out[k];
    if (!strcmp(name, "posture")) { /* checked against the model now */
      char msg[600];
      if (fc_posture_parse(L->m, val, o->q, msg, sizeof msg)) return pfail(L, sec, name, val, msg);
    }
    if (!by_table(L, fc_population_output_keys, 1, o, sec, name, val)) return 0;
    if (!strcmp(name, "kind")) L->out_has_kind[k] = 1;
    const fc_key *row = fc_keys_find(fc_population_output_keys, name, 0, 1);
    if (row && row - fc_population_output_keys < 16) L->out_key_line[k][row - fc_population_output_keys] = L->ini.line;
    return 1;
  }
  if (!strcmp(sec, "require")) {
    double x;
    if (fc_ini_number(val, &x)) return pfail(L, sec, name, val, "expected the value an output must reach (at least)");
    if (L->nreq == FC_POP_MAXOUT) return pfail(L, sec, name, val, "at most 16 requirements");
    snprintf(L->req_name[L->nreq], sizeof L->req_name[0], "%.63s", name);
    L->req_val[L->nreq] = x;
    L->req_line[L->nreq++] = L->ini.line;
    return 1;
  }
  if (!strcmp(sec, "correlation")) {
    char a[64], b[64], tail;
    double x;
    if (sscanf(name, " %63[^, ] , %63[^, ] %c", a, b, &tail) != 2)
      return pfail(L, sec, name, val, "expected NAME1, NAME2 = RHO (two parameters of the file)");
    if (fc_ini_number(val, &x) || !(x > -1 && x < 1))
      return pfail(L, sec, name, val, "expected a rank correlation strictly between -1 and 1");
    if (L->ncorr == 64) return pfail(L, sec, name, val, "at most 64 correlations");
    for (int i = 0; i < L->ncorr; i++) /* a pair once, in either order (the later would win silently) */
      if ((!strcmp(L->corr_a[i], a) && !strcmp(L->corr_b[i], b)) ||
          (!strcmp(L->corr_a[i], b) && !strcmp(L->corr_b[i], a))) {
        char why[200];
        snprintf(why, sizeof why, "the pair %s, %s is given a second time (first at line %d); each pair once", a, b,
                 L->corr_line[i]);
        return pfail(L, sec, name, val, why);
      }
    snprintf(L->corr_a[L->ncorr], 64, "%s", a);
    snprintf(L->corr_b[L->ncorr], 64, "%s", b);
    L->corr_v[L->ncorr] = x;
    L->corr_line[L->ncorr++] = L->ini.line;
    return 1;
  }
  if (!strcmp(sec, "morris")) return by_table(L, fc_population_keys, 4, p, sec, name, val);
  if (!strcmp(sec, "sobol")) return by_table(L, fc_population_keys, 2, p, sec, name, val);
  return pfail(L, sec, name, val,
               "unknown section (expected [population], [param NAME], [correlation], [output NAME], [require], "
               "[sobol], [morris])");
}

/* the specimens' CSV: a header of parameter names (resolved on the model), then a finger a row;
   comment lines (#) and blank lines skipped */
static int load_specimens(popl *L, const fc_model *m, char *err, size_t errsz) {
  fc_population *p = L->p;
  char path[1100], msg[1200];
  if (fc_ini_path_beside(path, sizeof path, p->path, p->specimens)) {
    snprintf(err, errsz, "%s:%d: specimens: path too long", p->path, L->spec_line);
    return -1;
  }
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errsz, "%s:%d: [population] specimens = %s: cannot open %s: %s", p->path, L->spec_line, p->specimens,
             path, strerror(errno));
    return -1;
  }
  char *line = NULL;
  size_t cap = 0, n = 0, alloc = 0;
  int ln = 0, rc = -1, header = 1;
  while (getline(&line, &cap, f) > 0) {
    ln++;
    line[strcspn(line, "\r\n")] = 0;
    char *row = ln == 1 ? fc_skip_bom(line) : line;
    if (!row[0] || row[0] == '#') continue;
    if (header) {
      header = 0;
      char *save = NULL;
      for (char *t = strtok_r(row, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        while (*t == ' ') t++;
        for (size_t k = strlen(t); k > 0 && t[k - 1] == ' '; k--) t[k - 1] = 0;
        if (p->np == FC_POP_MAXP) {
          snprintf(err, errsz, "%s:%d: at most %d parameter columns", path, ln, FC_POP_MAXP);
          goto done;
        }
        fc_fitpar *q = &p->par[p->np];
        memset(q, 0, sizeof *q);
        snprintf(q->name, sizeof q->name, "%.63s", t);
        char nm[64];
        snprintf(nm, sizeof nm, "%s", q->name);
        if (fc_fit_par_resolve(m, nm, q, msg, sizeof msg) || q->kind == FC_P_GROUP) {
          snprintf(err, errsz, "%s:%d: column %d (%s): %s", path, ln, p->np + 1, nm,
                   q->kind == FC_P_GROUP ? "groups are for fits; name each parameter" : msg);
          goto done;
        }
        for (int k = 0; k < p->np; k++)
          if (!strcmp(p->par[k].name, nm)) {
            snprintf(err, errsz, "%s:%d: column %s appears twice", path, ln, nm);
            goto done;
          }
        p->np++;
      }
      if (!p->np) {
        snprintf(err, errsz, "%s:%d: expected a header of parameter names", path, ln);
        goto done;
      }
      continue;
    }
    if (n == alloc) {
      alloc = alloc ? 2 * alloc : 64;
      double *g = realloc(p->spec, sizeof(double) * alloc * (size_t)p->np);
      if (!g) {
        snprintf(err, errsz, "out of memory");
        goto done;
      }
      p->spec = g;
    }
    char *c = row;
    for (int k = 0; k < p->np; k++) {
      char *e;
      double v = fc_ini_strtod(c, &e);
      while (*e == ' ') e++;
      if (e == c || !isfinite(v) || (k + 1 < p->np ? *e != ',' : *e != 0)) {
        snprintf(err, errsz, "%s:%d: column %d (%s): expected %s", path, ln, k + 1, p->par[k].name,
                 k + 1 < p->np ? "a number followed by a comma" : "a number ending the row");
        goto done;
      }
      p->spec[n * (size_t)p->np + k] = v;
      c = e + 1;
    }
    n++;
    if (n > 10000000) {
      snprintf(err, errsz, "%s:%d: at most 1e7 specimens", path, ln);
      goto done;
    }
  }
  if (!n) {
    snprintf(err, errsz, "%s: no specimen rows", path);
    goto done;
  }
  p->fingers = (long)n;
  rc = 0;
done:
  free(line);
  fclose(f);
  return rc;
}

/* the rank correlations: the Gaussian copula's correlation r = 2 sin(pi rho / 6) for Spearman's
   rho, its Cholesky factor (refused unless positive definite) */
static int correlations(popl *L, char *err, size_t errsz) {
  fc_population *p = L->p;
  const int np = p->np;
  for (int i = 0; i < np; i++)
    for (int j = 0; j < np; j++) p->corr[i][j] = i == j;
  for (int c = 0; c < L->ncorr; c++) {
    int a = -1, b = -1;
    for (int k = 0; k < np; k++) {
      if (!strcmp(p->par[k].name, L->corr_a[c])) a = k;
      if (!strcmp(p->par[k].name, L->corr_b[c])) b = k;
    }
    if (a < 0 || b < 0 || a == b) {
      snprintf(err, errsz,
               "%s:%d: [correlation] %s, %s: expected two different parameters of the file's [param] sections", p->path,
               L->corr_line[c], L->corr_a[c], L->corr_b[c]);
      return -1;
    }
    if (p->corr[a][b] != 0) {
      snprintf(err, errsz, "%s:%d: [correlation] %s, %s: given twice", p->path, L->corr_line[c], L->corr_a[c],
               L->corr_b[c]);
      return -1;
    }
    p->corr[a][b] = p->corr[b][a] = L->corr_v[c];
  }
  gsl_matrix *A = gsl_matrix_alloc((size_t)np, (size_t)np);
  for (int i = 0; i < np; i++)
    for (int j = 0; j < np; j++)
      gsl_matrix_set(A, (size_t)i, (size_t)j, i == j ? 1 : 2 * sin(M_PI * p->corr[i][j] / 6));
  gsl_error_handler_t *h = gsl_set_error_handler_off();
  int st = gsl_linalg_cholesky_decomp1(A);
  gsl_set_error_handler(h);
  if (st) {
    gsl_matrix_free(A);
    snprintf(err, errsz,
             "%s:%d: [correlation]: the rank correlations are not those of any joint distribution (their matrix is not "
             "positive definite)",
             p->path, L->corr_line[0]);
    return -1;
  }
  for (int i = 0; i < np; i++)
    for (int j = 0; j < np; j++) p->chol[i][j] = j <= i ? gsl_matrix_get(A, (size_t)i, (size_t)j) : 0;
  gsl_matrix_free(A);
  p->has_corr = 1;
  return 0;
}

static int load_file(const char *path, fc_population *p, fc_model *m, int need_outputs, char *err, size_t errsz);

int fc_population_load(const char *path, fc_population *p, fc_model *m, char *err, size_t errsz) {
  return load_file(path, p, m, 1, err, errsz);
}

int fc_population_load_fingers(const char *path, fc_population *p, fc_model *m, char *err, size_t errsz) {
  return load_file(path, p, m, 0, err, errsz);
}

static int load_file(const char *path, fc_population *p, fc_model *m, int need_outputs, char *err, size_t errsz) {
  memset(p, 0, sizeof *p);
  snprintf(p->path, sizeof p->path, "%s", path);
  fc_keys_defaults(fc_population_keys, p, 1 | 2 | 4);
  popl *L = calloc(1, sizeof *L);
  if (!L) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  L->p = p;
  /* the model first (the postures of the outputs are checked against it): a pass of the reader
     that takes [population] model alone, then the whole file */
  L->model_only = 1;
  if (fc_ini_parse(path, &L->ini, handler, err, errsz)) {
    free(L);
    return -1;
  }
  char msg[1200];
  if (fc_model_open(m, p->model, msg, sizeof msg)) {
    snprintf(err, errsz, "%s: model = %s: %s", path, p->model, msg);
    free(L);
    return -1;
  }
  L->model_only = 0;
  L->m = m;
  int rc = -1;
  if (fc_ini_parse(path, &L->ini, handler, err, errsz)) goto out;
  if (p->specimens[0]) {
    if (p->np) {
      snprintf(err, errsz,
               "%s:%d: [param %s]: a population of specimens takes its parameters from their file's columns; leave out "
               "[param] sections",
               path, L->par_line[0], p->par[0].name);
      goto out;
    }
    if (p->sobol_n || p->morris_r || L->ncorr) {
      snprintf(err, errsz,
               "%s:%d: [population] specimens: [sobol], [morris] and [correlation] need distributions, not measured "
               "specimens",
               path, L->spec_line);
      goto out;
    }
    const long asked = p->fingers;
    if (load_specimens(L, m, err, errsz)) goto out;
    if (L->fingers_line && asked != p->fingers) {
      snprintf(err, errsz,
               "%s:%d: [population] fingers = %ld: the specimens' file %s has %ld finger%s (leave fingers out with "
               "specimens, or give their count)",
               path, L->fingers_line, asked, p->specimens, p->fingers, p->fingers == 1 ? "" : "s");
      goto out;
    }
  }
  if (!p->np) {
    snprintf(err, errsz, "%s: no [param NAME] section: a population varies at least one parameter", path);
    goto out;
  }
  if (!p->nout && need_outputs) {
    snprintf(err, errsz, "%s: no [output NAME] section: nothing to compute", path);
    goto out;
  }
  for (int k = 0; k < p->np && !p->specimens[0]; k++) {
    if (!L->par_has_dist[k]) {
      snprintf(err, errsz, "%s:%d: [param %s]: missing dist", path, L->par_line[k], p->par[k].name);
      goto out;
    }
    char pname[64];
    snprintf(pname, sizeof pname, "%s", p->par[k].name);
    if (fc_fit_par_resolve(m, pname, &p->par[k], msg, sizeof msg) || p->par[k].kind == FC_P_GROUP) {
      snprintf(err, errsz, "%s:%d: [param %s]: %s", path, L->par_line[k], pname,
               p->par[k].kind == FC_P_GROUP ? "groups are for fits; name each parameter" : msg);
      goto out;
    }
  }
  if (L->ncorr && correlations(L, err, errsz)) goto out;
  if (p->morris_r && !p->morris_levels) p->morris_levels = 4;
  for (int k = 0; k < p->nout; k++) {
    fc_pop_out *o = &p->out[k];
    if (!L->out_has_kind[k]) {
      snprintf(err, errsz,
               "%s:%d: [output %s]: missing kind (maxforce, volume, coupling_slope, coupling_dip, reach_area, assist "
               "or alone)",
               path, L->out_line[k], o->name);
      goto out;
    }
    for (int i = 0; fc_population_output_keys[i].key && i < 16; i++) {
      const char *where = L->out_key_line[k][i] ? out_key_applies(o, fc_population_output_keys[i].key) : NULL;
      if (where) {
        snprintf(err, errsz, "%s:%d: [output %s] %s: does not apply to this output (only to %s); remove it", path,
                 L->out_key_line[k][i], o->name, fc_population_output_keys[i].key, where);
        goto out;
      }
    }
    if (o->kind == FC_OUT_MAXFORCE && o->dir < 0) {
      snprintf(err, errsz, "%s:%d: [output %s]: a maxforce output needs direction", path, L->out_line[k], o->name);
      goto out;
    }
    if ((o->kind == FC_OUT_MAXFORCE || o->kind == FC_OUT_VOLUME) && !strcmp(o->posture, "flexed")) {
      if (fc_posture_parse(m, "flexed", o->q, msg, sizeof msg)) {
        snprintf(err, errsz, "%s: %s", path, msg);
        goto out;
      }
    }
    if ((o->kind == FC_OUT_MAXFORCE || o->kind == FC_OUT_VOLUME) && o->static_def &&
        !fc_forces_static_exists(m, o->q)) {
      /* every finger's value would be empty: said once, here */
      snprintf(err, errsz,
               "%s:%d: [output %s] posture = %s: a straight finger has no static set (its fingertip Jacobian has rank "
               "2, so J^T f = tau has no solution for a general tau): give a bent posture, or definition = compliant",
               path, L->out_line[k], o->name, o->posture);
      goto out;
    }
    if (o->kind == FC_OUT_COUPLING_DIP && !(o->pip_deg > 0)) o->pip_deg = 60;
    if (o->kind == FC_OUT_REACH_AREA && !o->samples) o->samples = 256;
    if (o->kind == FC_OUT_ASSIST || o->kind == FC_OUT_ALONE) {
      if (!o->design[0]) {
        snprintf(err, errsz, "%s:%d: [output %s]: an %s output needs design = FILE (a design file)", path,
                 L->out_line[k], o->name, o->kind == FC_OUT_ASSIST ? "assist" : "alone");
        goto out;
      }
      char dp[1100];
      if (fc_ini_path_beside(dp, sizeof dp, path, o->design)) {
        snprintf(err, errsz, "%s:%d: [output %s] design: path too long", path, L->out_line[k], o->name);
        goto out;
      }
      o->des = calloc(1, sizeof *o->des);
      if (!o->des) {
        snprintf(err, errsz, "out of memory");
        goto out;
      }
      if (fc_design_load(dp, m, o->des, msg, sizeof msg)) {
        snprintf(err, errsz, "%s:%d: [output %s] design = %s: %s", path, L->out_line[k], o->name, o->design, msg);
        goto out;
      }
    }
  }
  for (int r = 0; r < L->nreq; r++) {
    int k = -1;
    for (int i = 0; i < p->nout; i++)
      if (!strcmp(p->out[i].name, L->req_name[r])) k = i;
    if (k < 0) {
      snprintf(err, errsz, "%s:%d: [require] %s: not an output of the file", path, L->req_line[r], L->req_name[r]);
      goto out;
    }
    p->out[k].has_req = 1;
    p->out[k].req = L->req_val[r];
  }
  /* a reach_area output: the base model's samples solved once, so that every finger's solves start
     from these neighbouring states instead of from rest (where the energy is convex: the same
     equilibria whatever the start) */
  for (int k = 0; k < p->nout; k++) {
    fc_pop_out *o = &p->out[k];
    if (o->kind != FC_OUT_REACH_AREA || !m->convex) continue;
    fc_reach r;
    double lo[FC_NT], hi[FC_NT];
    for (int t = 0; t < m->nt; t++) {
      lo[t] = m->fmin;
      hi[t] = m->fmax[t];
    }
    if (fc_reach_run_figures(m, o->samples, 0, lo, hi, p->seed, 1, FC_REACH_STATES, NULL, &r, err, errsz)) {
      fc_reach_free(&r);
      goto out;
    }
    o->warm = r.v;
    r.v = NULL;
    fc_reach_free(&r);
  }
  rc = 0;
out:
  if (rc) {
    fc_population_free(p);
    fc_model_free(m);
  }
  free(L);
  return rc;
}

void fc_population_csv_num(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, ",%.10g", v);
  else if (v > 0) fprintf(f, ",unserved"); /* +inf: an assist no assist within the limits gives */
  else fputc(',', f);
}

int fc_population_outputs_of(const fc_population *p, int kind) {
  int n = 0;
  for (int k = 0; k < p->nout; k++) n += (int)p->out[k].kind == kind;
  return n;
}

void fc_population_free_designs(fc_population *p) {
  for (int k = 0; k < p->nout; k++) {
    int shared = 0; /* outputs may share one design */
    for (int i = 0; i < k; i++) shared |= p->out[i].des == p->out[k].des;
    if (!shared) free(p->out[k].des);
  }
  for (int k = 0; k < p->nout; k++) p->out[k].des = NULL;
}

void fc_population_free(fc_population *p) {
  fc_population_free_designs(p);
  for (int k = 0; k < p->nout; k++) {
    free(p->out[k].warm);
    p->out[k].warm = NULL;
  }
  free(p->spec);
  p->spec = NULL;
}

/* ---------------------------------------------------------------- sampling and one finger */

/* a normal or log-normal distribution's truncation in standard units */
static void std_range(const fc_dist *d, double *za, double *zb) {
  if (d->kind == FC_DIST_NORMAL) {
    *za = (d->lo - d->a) / d->b;
    *zb = (d->hi - d->a) / d->b;
  } else {
    *za = d->lo > 0 ? (log(d->lo) - log(d->a)) / d->b : -INFINITY;
    *zb = isfinite(d->hi) ? (log(d->hi) - log(d->a)) / d->b : INFINITY;
  }
}

/* the probability of a normal or log-normal distribution's range, from the tail it lies in (the
   upper tail's complementary function where the range is above the median): 0 where the range
   is too far out for any double to tell */
static double range_mass(const fc_dist *d) {
  double za, zb;
  std_range(d, &za, &zb);
  if (za > 0) return gsl_cdf_ugaussian_Q(za) - (isfinite(zb) ? gsl_cdf_ugaussian_Q(zb) : 0);
  return (isfinite(zb) ? gsl_cdf_ugaussian_P(zb) : 1) - (isfinite(za) ? gsl_cdf_ugaussian_P(za) : 0);
}

double fc_population_dist_quantile(const fc_dist *d, double u) {
  if (d->kind == FC_DIST_UNIFORM) return d->a + u * (d->b - d->a);
  /* the truncated distribution: Phi^-1(Phi(a) + u (Phi(b) - Phi(a))) in standard units. Where
     the range lies above the median, from the complementary function Q = 1 - Phi instead, the
     same value: Phi near 1 has lost the digits that tell one value of that tail from the next
     (a range 8 SD above the mean came out as a few values, some below the range) */
  double za, zb, z;
  std_range(d, &za, &zb);
  if (za > 0) {
    double qa = gsl_cdf_ugaussian_Q(za), qb = isfinite(zb) ? gsl_cdf_ugaussian_Q(zb) : 0;
    double qu = qa + u * (qb - qa);
    if (qu <= 0) qu = DBL_MIN; /* underflowed (u next to 1, HI infinite or far): the range's far end */
    z = gsl_cdf_ugaussian_Qinv(qu);
  } else {
    double pa = isfinite(za) ? gsl_cdf_ugaussian_P(za) : 0, pb = isfinite(zb) ? gsl_cdf_ugaussian_P(zb) : 1;
    double pu = pa + u * (pb - pa);
    if (pu <= 0) pu = pb < 1e-16 ? DBL_MIN : 1e-16;
    if (pu >= 1) pu = 1 - 1e-16;
    z = gsl_cdf_ugaussian_Pinv(pu);
  }
  double x = d->kind == FC_DIST_NORMAL ? d->a + d->b * z : d->a * exp(d->b * z);
  /* the range to the last bit (the rounding of the quantile's last step) */
  if (x < d->lo) x = d->lo;
  if (x > d->hi) x = d->hi;
  return x;
}

/* the DIP angle (deg) where the flexion branch's PIP angle first reaches pip (deg), linearly
   between the protocol's steps; NAN when it never does */
static double dip_at(const fc_coupling *c, double pip_deg) {
  const double D = 180 / M_PI;
  for (int s = 0; s < c->steps; s++) {
    double a = c->pip[s] * D, b = c->pip[s + 1] * D;
    if (!isfinite(a) || !isfinite(b)) return NAN;
    if ((a - pip_deg) * (b - pip_deg) <= 0 && a != b) {
      double w = (pip_deg - a) / (b - a);
      return (c->dip[s] + w * (c->dip[s + 1] - c->dip[s])) * D;
    }
  }
  return NAN;
}

int fc_population_eval(const fc_model *base, const fc_population *p, const double *x, double *y) {
  fc_model m;
  char err[512];
  for (int k = 0; k < p->nout; k++) y[k] = NAN;
  if (fc_fit_par_member(base, p->par, p->np, x, &m, err, sizeof err)) return -1;
  fc_coupling c;
  int have_c = 0; /* the coupling protocol, run once for every output that reads it */
  for (int k = 0; k < p->nout; k++) {
    const fc_pop_out *o = &p->out[k];
    if (o->kind == FC_OUT_MAXFORCE || o->kind == FC_OUT_VOLUME) {
      fc_forces_opts fo;
      fc_forces_opts_default(&m, &fo);
      memcpy(fo.q, o->q, sizeof fo.q);
      fo.contact = o->contact;
      fo.nsamples = 0;
      fo.threads = 1;
      /* the maxima from the LPs alone; the static volume needs the whole exact set */
      fo.linear_only = !(o->kind == FC_OUT_VOLUME && o->static_def);
      fo.compliant_only = !o->static_def;
      /* a finger that can exert no force strictly in the direction there (the line along it meets
         its force set nowhere past 1 mN) has 0 N for its largest: a result, kept in the
         statistics (the weakest finger is not to be left out of its percentiles) */
      if (o->kind == FC_OUT_MAXFORCE && o->static_def) { /* one direction's LPs alone */
        double v;
        const int rc = fc_forces_exact_strict(&m, &fo, o->dir, &v);
        if (rc == 0) y[k] = v;
        else if (rc == 1) y[k] = 0;
        continue;
      }
      fc_forces r;
      if (fc_forces_run(&m, &fo, &r, err, sizeof err) == 0) {
        if (o->kind == FC_OUT_VOLUME) {
          if (!o->static_def) y[k] = r.compliant.hull.volume;
          else if (!r.stat_undefined && r.have_exact_set) y[k] = r.stat_exact.hull.volume;
        } else y[k] = r.compliant.sum.strict_ok[o->dir] ? r.compliant.sum.strict[o->dir] : 0;
      }
      fc_forces_free(&r);
    } else if (o->kind == FC_OUT_COUPLING || o->kind == FC_OUT_COUPLING_DIP) {
      const fc_perturb none = {0, 0, 0, 0}; /* the nominal finger alone */
      if (!have_c) {                        /* the coupling command's protocol, at its defaults */
        fc_job cj;
        fc_job_default(&cj, FC_JOB_COUPLING);
        have_c = fc_coupling_run(&m,
                                 &(fc_coupling_opts){.fingers = 1,
                                                     .pert = none,
                                                     .pull_fdp = cj.pull_fdp,
                                                     .pull_ed = cj.pull_ed,
                                                     .steps = cj.steps,
                                                     .seed = 1,
                                                     .threads = 1,
                                                     .reach_samples = 0},
                                 &c, err, sizeof err) == FC_RC_OK
                     ? 1
                     : -1;
      }
      if (have_c == 1 && c.ok[0] == 1) y[k] = o->kind == FC_OUT_COUPLING ? c.slope_nominal : dip_at(&c, o->pip_deg);
    } else if (o->kind == FC_OUT_REACH_AREA) {
      fc_reach r;
      double lo[FC_NT], hi[FC_NT];
      for (int t = 0; t < m.nt; t++) {
        lo[t] = m.fmin;
        hi[t] = m.fmax[t];
      }
      if (fc_reach_run_figures(&m, o->samples, 0, lo, hi, p->seed, 1, FC_REACH_AREA_PD, o->warm, &r, err, sizeof err) ==
              0 &&
          r.nfail * 10 <= r.n)
        y[k] = r.area_pd_deg2;
      fc_reach_free(&r);
    } else {
      fc_design_out *r = malloc(sizeof *r);
      if (r && fc_design_run(&m, o->des, r, err, sizeof err) == 0) {
        if (o->kind == FC_OUT_ALONE) {
          int alone = 1;
          for (int q = 0; q < o->des->np; q++)
            for (int f = 0; f < o->des->nf[q]; f++) alone &= r->fr[q][f].alone_ok;
          y[k] = alone;
        } else y[k] = r->ninfeasible == 0 ? r->peak[o->joint] : INFINITY; /* not served: above every served finger */
      }
      free(r);
    }
  }
  if (have_c) fc_coupling_free(&c);
  fc_model_free(&m);
  return 0;
}

/* the u in [0,1) of finger j's parameter k: a hash of (seed, j, k) (splitmix64), so that any
   finger can be drawn on its own (a shard draws its fingers only, the same as the whole run) */
static double unit_of(long seed, long j, int k) {
  uint64_t z = (uint64_t)seed * 0x9E3779B97F4A7C15ull ^ ((uint64_t)j + 1) * 0xBF58476D1CE4E5B9ull ^
               ((uint64_t)k + 1) * 0x94D049BB133111EBull;
  for (int r = 0; r < 2; r++) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
  }
  return (double)(z >> 11) * 0x1.0p-53;
}

void fc_population_draw(const fc_population *p, long j, double *x) {
  const int np = p->np;
  if (p->spec) {
    memcpy(x, p->spec + (size_t)j * np, sizeof(double) * (size_t)np);
    return;
  }
  double u[FC_POP_MAXP];
  for (int k = 0; k < np; k++) u[k] = unit_of(p->seed, j, k);
  if (p->has_corr) {
    /* Gaussian copula: z = L Phi^-1(u), u' = Phi(z) */
    double z[FC_POP_MAXP], w[FC_POP_MAXP];
    for (int k = 0; k < np; k++) z[k] = gsl_cdf_ugaussian_Pinv(u[k] > 0 ? u[k] : 0x1.0p-54);
    for (int i = 0; i < np; i++) {
      w[i] = 0;
      for (int k = 0; k <= i; k++) w[i] += p->chol[i][k] * z[k];
    }
    for (int k = 0; k < np; k++) u[k] = gsl_cdf_ugaussian_P(w[k]);
  }
  for (int k = 0; k < np; k++) x[k] = fc_population_dist_quantile(&p->dist[k], u[k]);
}

/* Morris trajectory t: base level index of each input (0..levels-1), its step's sign (up from the
   lower half, down from the upper), and the order the inputs are stepped in (a seeded shuffle) */
void fc_population_morris_trajectory(const fc_population *p, long t, int *base, int *sign, int *order) {
  const int np = p->np, L = p->morris_levels;
  const long salt = p->seed ^ 0x4d6f72726973l; /* "Morris": apart from the fingers' draws */
  for (int k = 0; k < np; k++) {
    base[k] = (int)(unit_of(salt, t, k) * L);
    if (base[k] >= L) base[k] = L - 1;
    sign[k] = base[k] < L / 2 ? 1 : -1;
    order[k] = k;
  }
  for (int k = np - 1; k > 0; k--) {
    int r = (int)(unit_of(salt, t, FC_POP_MAXP + k) * (k + 1));
    if (r > k) r = k;
    int tmp = order[k];
    order[k] = order[r];
    order[r] = tmp;
  }
}

void fc_population_morris_row(const fc_population *p, long m, double *u) {
  const int np = p->np, L = p->morris_levels;
  long t = m / (np + 1);
  int s = (int)(m % (np + 1)), base[FC_POP_MAXP], sign[FC_POP_MAXP], order[FC_POP_MAXP], lev[FC_POP_MAXP];
  fc_population_morris_trajectory(p, t, base, sign, order);
  for (int k = 0; k < np; k++) lev[k] = base[k];
  for (int q = 0; q < s; q++) lev[order[q]] += sign[order[q]] * L / 2;
  /* level l is the middle of the l-th of L equally likely slices of the distribution */
  for (int k = 0; k < np; k++) u[k] = (lev[k] + 0.5) / L;
}
