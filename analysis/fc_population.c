/* fc_population.c: fc_population.h. */
#include "fc_population.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_sort.h>

#include "fc_forces.h"
#include "fc_ini.h"
#include "fc_io.h"
#include "fc_job.h"
#include "fc_posture.h"
#include "fc_reach.h"

#define CHUNK 256

/* ---------------------------------------------------------------- the file */

typedef struct {
  fc_ini ini; /* first: the handler's user pointer */
  fc_population *p;
  const fc_model *m;
  int model_only; /* the first pass: [population] model alone (the postures need the model) */
  int par_has_dist[FC_POP_MAXP], par_line[FC_POP_MAXP], out_line[FC_POP_MAXOUT], out_has_kind[FC_POP_MAXOUT];
  char req_name[FC_POP_MAXOUT][64];
  double req_val[FC_POP_MAXOUT];
  int req_line[FC_POP_MAXOUT], nreq;
} popl;

static int pfail(popl *L, const char *s, const char *n, const char *v, const char *what) { return fc_ini_fail(&L->ini, s, n, v, what); }

static int whole(const char *v, double lo, double hi, long *out) {
  double x;
  if (fc_parse_number(v, &x) || x != floor(x) || x < lo || x > hi) return -1;
  *out = (long)x;
  return 0;
}

static int parse_dist(const char *v, fc_dist *d) {
  char kind[16], range[128] = "", tail;
  double a, b;
  d->lo = -INFINITY; d->hi = INFINITY;
  int n = sscanf(v, "%15s %lf %lf %127s %c", kind, &a, &b, range, &tail);
  if (!strcmp(kind, "uniform")) {
    double lo, hi;
    char r[128];
    if (sscanf(v, "uniform %127s %c", r, &tail) != 1 || fc_parse_range(r, &lo, &hi)) return -1;
    if (!(isfinite(lo) && isfinite(hi) && lo < hi)) return -1;
    d->kind = FC_DIST_UNIFORM; d->a = lo; d->b = hi; d->lo = lo; d->hi = hi;
    return 0;
  }
  if (n < 3 || n > 4 || !isfinite(a) || !isfinite(b) || !(b > 0)) return -1;
  if (!strcmp(kind, "normal")) d->kind = FC_DIST_NORMAL;
  else if (!strcmp(kind, "lognormal")) { if (!(a > 0)) return -1; d->kind = FC_DIST_LOGNORMAL; }
  else return -1;
  d->a = a; d->b = b;
  if (n == 4 && fc_parse_range(range, &d->lo, &d->hi)) return -1;
  return 0;
}

static int handler(void *u, const char *sec, const char *name, const char *val) {
  popl *L = u;
  fc_population *p = L->p;
  if (L->ini.err[0]) return 0;
  if (!name) return 1;
  long n;
  if (L->model_only) {
    if (!strcmp(sec, "population") && !strcmp(name, "model") && fc_ini_copy(&L->ini, p->model, sizeof p->model, sec, name, val)) return 0;
    return 1;
  }
  if (!strcmp(sec, "population")) {
    if (!strcmp(name, "name")) {
      for (const char *c = val; *c; c++) if (!(*c == '_' || *c == '-' || (*c >= '0' && *c <= '9') || (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z'))) return pfail(L, sec, name, val, "expected letters, digits, _ or -");
      if (fc_ini_copy(&L->ini, p->name, sizeof p->name, sec, name, val)) return 0;
    } else if (!strcmp(name, "model")) { if (fc_ini_copy(&L->ini, p->model, sizeof p->model, sec, name, val)) return 0; }
    else if (!strcmp(name, "fingers")) { if (whole(val, 1, 1e7, &n)) return pfail(L, sec, name, val, "expected a whole number of fingers, 1..1e7"); p->fingers = n; }
    else if (!strcmp(name, "seed")) { if (whole(val, 0, 2147483647.0, &n)) return pfail(L, sec, name, val, "expected a whole number >= 0"); p->seed = n; }
    else if (!strcmp(name, "threads")) { if (whole(val, 1, 256, &n)) return pfail(L, sec, name, val, "expected 1..256 threads"); p->threads = (int)n; }
    else if (!strcmp(name, "description")) return 1;
    else return pfail(L, sec, name, val, "unknown key (name, model, fingers, seed, threads, description)");
    return 1;
  }
  if (!strncmp(sec, "param ", 6)) {
    int k = -1;
    for (int i = 0; i < p->np; i++) if (!strcmp(p->par[i].name, sec + 6)) k = i;
    if (k < 0) {
      if (p->np == FC_POP_MAXP) return pfail(L, sec, name, val, "at most 20 parameters");
      k = p->np++;
      memset(&p->par[k], 0, sizeof p->par[k]);
      if (fc_ini_copy(&L->ini, p->par[k].name, sizeof p->par[k].name, sec, "name", sec + 6)) return 0;
      L->par_line[k] = L->ini.line;
    }
    if (strcmp(name, "dist")) return pfail(L, sec, name, val, "unknown key (dist)");
    if (parse_dist(val, &p->dist[k])) return pfail(L, sec, name, val, "expected uniform LO..HI, normal MEAN SD [LO..HI] or lognormal MEDIAN SIGMA [LO..HI] (SD, SIGMA > 0)");
    L->par_has_dist[k] = 1;
    return 1;
  }
  if (!strncmp(sec, "output ", 7)) {
    int k = -1;
    for (int i = 0; i < p->nout; i++) if (!strcmp(p->out[i].name, sec + 7)) k = i;
    if (k < 0) {
      if (p->nout == FC_POP_MAXOUT) return pfail(L, sec, name, val, "at most 16 outputs");
      k = p->nout++;
      memset(&p->out[k], 0, sizeof p->out[k]);
      p->out[k].static_def = 1; p->out[k].contact = FC_CONTACT_PIN; p->out[k].dir = -1;
      snprintf(p->out[k].posture, sizeof p->out[k].posture, "flexed");
      if (fc_ini_copy(&L->ini, p->out[k].name, sizeof p->out[k].name, sec, "name", sec + 7)) return 0;
      L->out_line[k] = L->ini.line;
    }
    fc_pop_out *o = &p->out[k];
    if (!strcmp(name, "kind")) {
      if (!strcmp(val, "maxforce")) o->kind = FC_OUT_MAXFORCE;
      else if (!strcmp(val, "coupling_slope")) o->kind = FC_OUT_COUPLING;
      else return pfail(L, sec, name, val, "expected maxforce or coupling_slope");
      L->out_has_kind[k] = 1;
    } else if (!strcmp(name, "direction")) {
      o->dir = -1;
      for (int d = 0; d < 6; d++) if (!strcmp(val, fc_strict_name[d])) o->dir = d;
      if (o->dir < 0) return pfail(L, sec, name, val, "expected palmar, dorsal, radial, ulnar, distal or proximal");
    } else if (!strcmp(name, "posture")) {
      char msg[600];
      if (fc_posture_parse(L->m, val, o->q, msg, sizeof msg)) return pfail(L, sec, name, val, msg);
      if (fc_ini_copy(&L->ini, o->posture, sizeof o->posture, sec, name, val)) return 0;
    } else if (!strcmp(name, "definition")) {
      if (strcmp(val, "static") && strcmp(val, "compliant")) return pfail(L, sec, name, val, "expected static or compliant");
      o->static_def = !strcmp(val, "static");
    } else if (!strcmp(name, "contact")) {
      if (!strcmp(val, "pin")) o->contact = FC_CONTACT_PIN; else if (!strcmp(val, "weld")) o->contact = FC_CONTACT_WELD;
      else return pfail(L, sec, name, val, "expected pin or weld");
    } else return pfail(L, sec, name, val, "unknown key (kind, direction, posture, definition, contact)");
    return 1;
  }
  if (!strcmp(sec, "require")) {
    double x;
    if (fc_parse_number(val, &x)) return pfail(L, sec, name, val, "expected the value an output must reach (at least)");
    if (L->nreq == FC_POP_MAXOUT) return pfail(L, sec, name, val, "at most 16 requirements");
    snprintf(L->req_name[L->nreq], sizeof L->req_name[0], "%.63s", name);
    L->req_val[L->nreq] = x;
    L->req_line[L->nreq++] = L->ini.line;
    return 1;
  }
  if (!strcmp(sec, "sobol")) {
    if (!strcmp(name, "samples")) { if (whole(val, 8, 1e6, &n)) return pfail(L, sec, name, val, "expected a whole number of base samples, 8..1e6"); p->sobol_n = (int)n; }
    else if (!strcmp(name, "bootstrap")) { if (whole(val, 0, 10000, &n)) return pfail(L, sec, name, val, "expected 0..10000 resamples"); p->sobol_boot = (int)n; }
    else return pfail(L, sec, name, val, "unknown key (samples, bootstrap)");
    return 1;
  }
  return pfail(L, sec, name, val, "unknown section (expected [population], [param NAME], [output NAME], [require], [sobol])");
}

int fc_population_load(const char *path, fc_population *p, fc_model *m, char *err, size_t errsz) {
  memset(p, 0, sizeof *p);
  snprintf(p->path, sizeof p->path, "%s", path);
  snprintf(p->name, sizeof p->name, "population");
  snprintf(p->model, sizeof p->model, "human");
  p->fingers = 100; p->seed = 1; p->threads = 1; p->sobol_boot = 200;
  popl *L = calloc(1, sizeof *L);
  if (!L) { snprintf(err, errsz, "out of memory"); return -1; }
  L->p = p;
  /* the model first (the postures of the outputs are checked against it): a pass of the reader
     that takes [population] model alone, then the whole file */
  L->model_only = 1;
  if (fc_ini_parse(path, &L->ini, handler, err, errsz)) { free(L); return -1; }
  char msg[1200];
  if (fc_model_open(m, p->model, msg, sizeof msg)) { snprintf(err, errsz, "%s: model = %s: %s", path, p->model, msg); free(L); return -1; }
  L->model_only = 0;
  L->m = m;
  int rc = -1;
  if (fc_ini_parse(path, &L->ini, handler, err, errsz)) goto out;
  if (!p->np) { snprintf(err, errsz, "%s: no [param NAME] section: a population varies at least one parameter", path); goto out; }
  if (!p->nout) { snprintf(err, errsz, "%s: no [output NAME] section: nothing to compute", path); goto out; }
  for (int k = 0; k < p->np; k++) {
    if (!L->par_has_dist[k]) { snprintf(err, errsz, "%s:%d: [param %s]: missing dist", path, L->par_line[k], p->par[k].name); goto out; }
    char pname[64];
    snprintf(pname, sizeof pname, "%s", p->par[k].name);
    if (fc_fitpar_resolve(m, pname, &p->par[k], msg, sizeof msg) || p->par[k].kind == FC_P_GROUP) {
      snprintf(err, errsz, "%s:%d: [param %s]: %s", path, L->par_line[k], pname, p->par[k].kind == FC_P_GROUP ? "groups are for fits; name each parameter" : msg);
      goto out;
    }
  }
  for (int k = 0; k < p->nout; k++) {
    fc_pop_out *o = &p->out[k];
    if (!L->out_has_kind[k]) { snprintf(err, errsz, "%s:%d: [output %s]: missing kind (maxforce or coupling_slope)", path, L->out_line[k], o->name); goto out; }
    if (o->kind == FC_OUT_MAXFORCE && o->dir < 0) { snprintf(err, errsz, "%s:%d: [output %s]: a maxforce output needs direction", path, L->out_line[k], o->name); goto out; }
    if (o->kind == FC_OUT_MAXFORCE && !strcmp(o->posture, "flexed")) {
      if (fc_posture_parse(m, "flexed", o->q, msg, sizeof msg)) { snprintf(err, errsz, "%s: %s", path, msg); goto out; }
    }
  }
  for (int r = 0; r < L->nreq; r++) {
    int k = -1;
    for (int i = 0; i < p->nout; i++) if (!strcmp(p->out[i].name, L->req_name[r])) k = i;
    if (k < 0) { snprintf(err, errsz, "%s:%d: [require] %s: not an output of the file", path, L->req_line[r], L->req_name[r]); goto out; }
    p->out[k].has_req = 1; p->out[k].req = L->req_val[r];
  }
  rc = 0;
out:
  if (rc) fc_model_free(m);
  free(L);
  return rc;
}

/* ---------------------------------------------------------------- sampling and one finger */

double fc_dist_quantile(const fc_dist *d, double u) {
  if (d->kind == FC_DIST_UNIFORM) return d->a + u * (d->b - d->a);
  /* the truncated distribution: Phi^-1(Phi(a) + u (Phi(b) - Phi(a))) in standard units */
  double za, zb;
  if (d->kind == FC_DIST_NORMAL) { za = (d->lo - d->a) / d->b; zb = (d->hi - d->a) / d->b; }
  else { za = d->lo > 0 ? (log(d->lo) - log(d->a)) / d->b : -INFINITY; zb = isfinite(d->hi) ? (log(d->hi) - log(d->a)) / d->b : INFINITY; }
  double pa = isfinite(za) ? gsl_cdf_ugaussian_P(za) : (za < 0 ? 0 : 1), pb = isfinite(zb) ? gsl_cdf_ugaussian_P(zb) : (zb < 0 ? 0 : 1);
  double pu = pa + u * (pb - pa);
  if (pu <= 0) pu = 1e-16;
  if (pu >= 1) pu = 1 - 1e-16;
  double z = gsl_cdf_ugaussian_Pinv(pu);
  return d->kind == FC_DIST_NORMAL ? d->a + d->b * z : d->a * exp(d->b * z);
}

int fc_population_eval(const fc_model *base, const fc_population *p, const double *x, double *y) {
  fc_model m;
  char err[512];
  for (int k = 0; k < p->nout; k++) y[k] = NAN;
  if (fc_fitpar_apply(base, p->par, p->np, x, &m, err, sizeof err)) return -1;
  for (int k = 0; k < p->nout; k++) {
    const fc_pop_out *o = &p->out[k];
    if (o->kind == FC_OUT_MAXFORCE) {
      fc_forces_opts fo;
      fc_forces_opts_default(&m, &fo);
      memcpy(fo.q, o->q, sizeof fo.q);
      fo.contact = o->contact;
      fo.linear_only = 1; fo.nsamples = 0; fo.threads = 1;
      fo.compliant_only = !o->static_def;
      fc_forces r;
      if (fc_forces_run(&m, &fo, &r, err, sizeof err) == 0) {
        if (o->static_def) { if (!r.stat_undefined && r.exact_ok[o->dir]) y[k] = r.exact[o->dir]; }
        else if (r.compliant.sum.strict_ok[o->dir]) y[k] = r.compliant.sum.strict[o->dir];
      }
      fc_forces_free(&r);
    } else {
      fc_coupling c;
      if (fc_coupling_run(&m, 1, 0, 0, 12, 6, 60, 1, 1, 0, &c, err, sizeof err) == 0 && c.ok[0] == 1) y[k] = c.slope_nominal;
      fc_coupling_free(&c);
    }
  }
  fc_model_free(&m);
  return 0;
}

/* evaluate rows x[n][np] into y[n][nout] on threads (each row on its own; the same whatever the
   thread count) */
static void eval_rows(const fc_model *base, const fc_population *p, int n, const double *x, double *y, int threads) {
  (void)threads; /* used by the OpenMP pragma only */
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < n; i++) {
    fc_population_eval(base, p, x + (size_t)i * p->np, y + (size_t)i * p->nout);
  }
}

/* ---------------------------------------------------------------- the run */

static void csv_num(FILE *f, double v) { if (isfinite(v)) fprintf(f, ",%.10g", v); else fprintf(f, ","); }

static const char *dist_text(const fc_dist *d, char *buf, size_t n) {
  if (d->kind == FC_DIST_UNIFORM) snprintf(buf, n, "uniform %g..%g", d->a, d->b);
  else snprintf(buf, n, "%s %g %g%s", d->kind == FC_DIST_NORMAL ? "normal" : "lognormal", d->a, d->b, isfinite(d->lo) || isfinite(d->hi) ? " (truncated)" : "");
  return buf;
}

/* the u in [0,1) of finger j's parameter k: a hash of (seed, j, k) (splitmix64), so that any
   finger can be drawn on its own (a shard draws its fingers only, the same as the whole run) */
static double unit_of(long seed, long j, int k) {
  uint64_t z = (uint64_t)seed * 0x9E3779B97F4A7C15ull ^ ((uint64_t)j + 1) * 0xBF58476D1CE4E5B9ull ^ ((uint64_t)k + 1) * 0x94D049BB133111EBull;
  for (int r = 0; r < 2; r++) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
  }
  return (double)(z >> 11) * 0x1.0p-53;
}

/* a value as the tables print it (%.10g read back): what every summary is computed from, so that
   a merge of shards, which reads the tables, gives the whole run's summaries to the last digit */
static double as_printed(double v) {
  if (!isfinite(v)) return NAN;
  char b[40];
  snprintf(b, sizeof b, "%.10g", v);
  return strtod(b, NULL);
}

static void fingers_header(FILE *f, const fc_population *p) {
  fc_prov_write(f, "# ");
  fprintf(f, "# one finger a row: its parameters (drawn from the file's distributions, seed %ld) and outputs; empty where an analysis did not converge\nfinger", p->seed);
  for (int k = 0; k < p->np; k++) fprintf(f, ",%s", p->par[k].name);
  for (int k = 0; k < p->nout; k++) fprintf(f, ",%s", p->out[k].name);
  fprintf(f, "\n");
}

/* fingers f0..f1-1 into fingers.csv, their outputs (as printed) into all[k * nall + j] */
static int run_fingers(const fc_model *base, const fc_population *p, const char *dir, long f0, long f1, int threads, double *all, long nall,
                       char *err, size_t errsz) {
  const int np = p->np, no = p->nout;
  char path[1200];
  fc_out fo;
  if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "fingers.csv"))) { snprintf(err, errsz, "%s: cannot write", path); return -1; }
  fingers_header(fo.f, p);
  double *x = malloc(sizeof(double) * CHUNK * (size_t)np), *y = malloc(sizeof(double) * CHUNK * (size_t)no);
  if (!x || !y) { free(x); free(y); fc_out_abort(&fo); snprintf(err, errsz, "out of memory"); return -1; }
  for (long c0 = f0; c0 < f1; c0 += CHUNK) {
    int n = (int)(f1 - c0 < CHUNK ? f1 - c0 : CHUNK);
    for (int i = 0; i < n; i++)
      for (int k = 0; k < np; k++) x[(size_t)i * np + k] = fc_dist_quantile(&p->dist[k], unit_of(p->seed, c0 + i, k));
    eval_rows(base, p, n, x, y, threads);
    for (int i = 0; i < n; i++) {
      fprintf(fo.f, "%ld", c0 + i);
      for (int k = 0; k < np; k++) csv_num(fo.f, x[(size_t)i * np + k]);
      for (int k = 0; k < no; k++) { csv_num(fo.f, y[(size_t)i * no + k]); all[(size_t)k * nall + (c0 + i - f0)] = as_printed(y[(size_t)i * no + k]); }
      fprintf(fo.f, "\n");
    }
    fc_progress("population", c0 + n - f0, f1 - f0);
  }
  free(x); free(y);
  if (fc_out_commit(&fo)) { snprintf(err, errsz, "%s: write failed", path); return -1; }
  return 0;
}

/* the Sobol design's rows r0..r1-1 evaluated: ys[(r - r0) * nout + k] (as printed) */
static int run_sobol_rows(const fc_model *base, const fc_population *p, long r0, long r1, int threads, double *ys, char *err, size_t errsz) {
  const int np = p->np, no = p->nout, n = p->sobol_n;
  const long rows = (long)n * (np + 2);
  double *u = malloc(sizeof(double) * (size_t)rows * np), *xs = malloc(sizeof(double) * (size_t)(r1 - r0 > 0 ? r1 - r0 : 1) * np);
  if (!u || !xs) { free(u); free(xs); snprintf(err, errsz, "out of memory"); return -1; }
  fc_saltelli_design(n, np, p->seed, u);
  for (long i = r0; i < r1; i++)
    for (int k = 0; k < np; k++) xs[(size_t)(i - r0) * np + k] = fc_dist_quantile(&p->dist[k], u[(size_t)i * np + k]);
  for (long c0 = r0; c0 < r1; c0 += CHUNK) {
    int m = (int)(r1 - c0 < CHUNK ? r1 - c0 : CHUNK);
    eval_rows(base, p, m, xs + (size_t)(c0 - r0) * np, ys + (size_t)(c0 - r0) * no, threads);
    fc_progress("sobol", c0 + m - r0, r1 - r0);
  }
  for (long i = 0; i < (r1 - r0) * no; i++) ys[i] = as_printed(ys[i]);
  free(u); free(xs);
  return 0;
}

static int write_summary(const fc_model *base, const fc_population *p, const char *dir, const double *all, const double *ys, char *err, size_t errsz);

int fc_population_run(const fc_model *base, const fc_population *p, const char *dir, int threads, int shard, int nshards, char *err, size_t errsz) {
  if (threads <= 0) threads = p->threads;
  if (nshards < 1) nshards = 1;
  const int no = p->nout;
  const long f0 = p->fingers * shard / nshards, f1 = p->fingers * (shard + 1) / nshards;
  const long rows = p->sobol_n > 0 ? (long)p->sobol_n * (p->np + 2) : 0, r0 = rows * shard / nshards, r1 = rows * (shard + 1) / nshards;
  double *all = malloc(sizeof(double) * (size_t)(f1 - f0 > 0 ? f1 - f0 : 1) * (size_t)no);
  double *ys = rows ? malloc(sizeof(double) * (size_t)(r1 - r0 > 0 ? r1 - r0 : 1) * (size_t)no) : NULL;
  if (!all || (rows && !ys)) { free(all); free(ys); snprintf(err, errsz, "out of memory"); return -1; }
  int rc = run_fingers(base, p, dir, f0, f1, threads, all, f1 - f0, err, errsz);
  if (!rc && rows) rc = run_sobol_rows(base, p, r0, r1, threads, ys, err, errsz);
  if (!rc && nshards > 1) {
    /* a shard: its fingers, its Sobol rows' values and what it is; fingercap merge makes the rest */
    char path[1200];
    fc_out fo;
    if (rows) {
      if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "sobol_values.csv"))) { snprintf(err, errsz, "%s: cannot write", path); rc = -1; }
      else {
        fc_prov_write(fo.f, "# ");
        fprintf(fo.f, "row");
        for (int k = 0; k < no; k++) fprintf(fo.f, ",%s", p->out[k].name);
        fprintf(fo.f, "\n");
        for (long i = r0; i < r1; i++) {
          fprintf(fo.f, "%ld", i);
          for (int k = 0; k < no; k++) csv_num(fo.f, ys[(size_t)(i - r0) * no + k]);
          fprintf(fo.f, "\n");
        }
        if (fc_out_commit(&fo)) { snprintf(err, errsz, "%s: write failed", path); rc = -1; }
      }
    }
    if (!rc && fc_out_open(&fo, fc_path(path, sizeof path, dir, "shard.txt")) == 0) {
      fc_prov_write(fo.f, "# ");
      fprintf(fo.f, "shard %d of %d\nfingers %ld %ld of %ld\nsobol_rows %ld %ld of %ld\n", shard, nshards, f0, f1, p->fingers, r0, r1, rows);
      if (fc_out_commit(&fo)) { snprintf(err, errsz, "%s: write failed", path); rc = -1; }
    }
  } else if (!rc) rc = write_summary(base, p, dir, all, ys, err, errsz);
  free(all); free(ys);
  return rc;
}

/* percentiles.csv, sobol.csv and report.md from every finger's outputs all[k * fingers + j] and
   the Sobol rows' values ys (NULL without [sobol]) */
static int write_summary(const fc_model *base, const fc_population *p, const char *dir, const double *all, const double *ys, char *err, size_t errsz) {
  const int np = p->np, no = p->nout;
  char path[1200];
  fc_out fo;
  // percentiles and requirements
  static const double pq[5] = {0.05, 0.25, 0.5, 0.75, 0.95};
  double stats[FC_POP_MAXOUT][12];
  long nconv[FC_POP_MAXOUT], nreq[FC_POP_MAXOUT];
  double *tmp = malloc(sizeof(double) * (size_t)p->fingers);
  if (!tmp) { snprintf(err, errsz, "out of memory"); return -1; }
  for (int k = 0; k < no; k++) {
    long m = 0;
    double s = 0, s2 = 0;
    nreq[k] = 0;
    for (long i = 0; i < p->fingers; i++) {
      double v = all[(size_t)k * p->fingers + i];
      if (!isfinite(v)) continue;
      tmp[m++] = v; s += v; s2 += v * v;
      if (p->out[k].has_req && v >= p->out[k].req) nreq[k]++;
    }
    nconv[k] = m;
    for (int q = 0; q < 12; q++) stats[k][q] = NAN;
    if (m) {
      gsl_sort(tmp, 1, (size_t)m);
      stats[k][0] = s / m;
      stats[k][1] = m > 1 ? sqrt(fmax(0, (s2 - s * s / m) / (m - 1))) : 0;
      stats[k][2] = tmp[0];
      for (int q = 0; q < 5; q++) {
        double h = pq[q] * (m - 1);
        long lo = (long)floor(h);
        stats[k][3 + q] = lo + 1 < m ? tmp[lo] + (h - lo) * (tmp[lo + 1] - tmp[lo]) : tmp[lo];
      }
      stats[k][8] = tmp[m - 1];
    }
  }
  free(tmp);
  if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "percentiles.csv"))) { snprintf(err, errsz, "%s: cannot write", path); return -1; }
  fc_prov_write(fo.f, "# ");
  fprintf(fo.f, "# every output over the fingers whose analysis converged (percentiles by linear interpolation); share_meeting: of all fingers, those reaching [require]\n");
  fprintf(fo.f, "output,fingers,converged,mean,sd,min,p5,p25,p50,p75,p95,max,required,share_meeting\n");
  for (int k = 0; k < no; k++) {
    fprintf(fo.f, "%s,%ld,%ld", p->out[k].name, p->fingers, nconv[k]);
    for (int q = 0; q < 9; q++) csv_num(fo.f, stats[k][q]);
    if (p->out[k].has_req) { csv_num(fo.f, p->out[k].req); csv_num(fo.f, (double)nreq[k] / (double)p->fingers); }
    else fprintf(fo.f, ",,");
    fprintf(fo.f, "\n");
  }
  if (fc_out_commit(&fo)) { snprintf(err, errsz, "%s: write failed", path); return -1; }
  // Sobol indices
  fc_sobol_result sr[FC_POP_MAXOUT];
  int sobol_ok[FC_POP_MAXOUT] = {0};
  long sobol_rows = 0;
  if (p->sobol_n > 0 && ys) {
    const int n = p->sobol_n;
    sobol_rows = (long)n * (np + 2);
    double *f = malloc(sizeof(double) * (size_t)sobol_rows);
    if (!f) { snprintf(err, errsz, "out of memory"); return -1; }
    if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "sobol.csv"))) { free(f); snprintf(err, errsz, "%s: cannot write", path); return -1; }
    fc_prov_write(fo.f, "# ");
    fprintf(fo.f, "# first-order (S1) and total (ST) Sobol indices of each output in each parameter: Saltelli sampling, %d base samples (%ld evaluations), Jansen estimators, %d bootstrap resamples (2.5..97.5 %% intervals)\n",
            n, sobol_rows, p->sobol_boot);
    fprintf(fo.f, "output,parameter,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi,rows_used\n");
    for (int k = 0; k < no; k++) {
      for (long i = 0; i < sobol_rows; i++) f[i] = ys[(size_t)i * no + k];
      sobol_ok[k] = fc_sobol_indices(n, np, f, p->sobol_boot, p->seed, &sr[k]) == 0;
      for (int j = 0; j < np; j++) {
        fprintf(fo.f, "%s,%s", p->out[k].name, p->par[j].name);
        if (sobol_ok[k]) {
          double v[6] = {sr[k].s1[j], sr[k].s1_lo[j], sr[k].s1_hi[j], sr[k].st[j], sr[k].st_lo[j], sr[k].st_hi[j]};
          for (int q = 0; q < 6; q++) csv_num(fo.f, v[q]);
        } else fprintf(fo.f, ",,,,,,");
        fprintf(fo.f, ",%d\n", sr[k].n_used);
      }
    }
    free(f);
    if (fc_out_commit(&fo)) { snprintf(err, errsz, "%s: write failed", path); return -1; }
  }
  // the report
  if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "report.md"))) { snprintf(err, errsz, "%s: cannot write", path); return -1; }
  FILE *r = fo.f;
  fprintf(r, "# Population `%s`\n\n```\n", p->name);
  fc_prov_write(r, "");
  fprintf(r, "```\n\nPopulation file `%s`; base model `%s` (fnv1a64:%016llx); %ld fingers drawn with seed %ld.\n\n", p->path, base->name,
          (unsigned long long)base->checksum, p->fingers, p->seed);
  fprintf(r, "| parameter | base | distribution |\n|---|---|---|\n");
  for (int k = 0; k < np; k++) { char b[160]; fprintf(r, "| `%s` | %.6g | %s |\n", p->par[k].name, p->par[k].base, dist_text(&p->dist[k], b, sizeof b)); }
  fprintf(r, "\n## Outputs\n\n| output | definition | converged | mean | sd | p5 | p50 | p95 | required | share meeting it |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (int k = 0; k < no; k++) {
    const fc_pop_out *o = &p->out[k];
    char def[200];
    if (o->kind == FC_OUT_MAXFORCE)
      snprintf(def, sizeof def, "largest strictly %s force at %s (%s)", fc_strict_name[o->dir], o->posture,
               o->static_def ? "exact static set" : o->contact == FC_CONTACT_WELD ? "compliant, welded" : "compliant, pinned");
    else snprintf(def, sizeof def, "DIP:PIP slope of the coupling protocol's flexion branch");
    fprintf(r, "| `%s` | %s | %ld of %ld | %.4g | %.3g | %.4g | %.4g | %.4g |", o->name, def, nconv[k], p->fingers, stats[k][0], stats[k][1], stats[k][4], stats[k][5], stats[k][7]);
    if (o->has_req) fprintf(r, " >= %g | %.1f %% |\n", o->req, 100.0 * (double)nreq[k] / (double)p->fingers);
    else fprintf(r, " | |\n");
  }
  fprintf(r, "\nTables: `fingers.csv` (every finger), `percentiles.csv`.\n");
  if (p->sobol_n > 0) {
    fprintf(r, "\n## Global sensitivity\n\nFirst-order (S1) and total (ST) Sobol indices: Saltelli sampling with %d base samples (%ld evaluations), Jansen estimators, "
               "%d bootstrap resamples for the 95 %% intervals (`sobol.csv`).\n\n| output | parameter | S1 | ST |\n|---|---|---|---|\n",
            p->sobol_n, sobol_rows, p->sobol_boot);
    for (int k = 0; k < no; k++)
      for (int j = 0; j < np; j++) {
        if (!sobol_ok[k]) { fprintf(r, "| `%s` | `%s` | (too few converged rows) | |\n", p->out[k].name, p->par[j].name); continue; }
        fprintf(r, "| `%s` | `%s` | %.3f [%.3f, %.3f] | %.3f [%.3f, %.3f] |\n", p->out[k].name, p->par[j].name, sr[k].s1[j], sr[k].s1_lo[j], sr[k].s1_hi[j], sr[k].st[j],
                sr[k].st_lo[j], sr[k].st_hi[j]);
      }
  }
  if (fc_out_commit(&fo)) { snprintf(err, errsz, "%s: write failed", path); return -1; }
  return 0;
}

/* ---------------------------------------------------------------- merging shards */

typedef struct {
  char dir[1024];
  long f0, f1, r0, r1;
} shardinfo;

static int cmp_shard(const void *a, const void *b) {
  const shardinfo *x = a, *y = b;
  return (x->f0 > y->f0) - (x->f0 < y->f0);
}

/* the data lines of a shard's table (comments and the header skipped), each handed to fn */
static int each_row(const char *path, int (*fn)(void *, char *), void *cls, char *err, size_t errsz) {
  FILE *f = fopen(path, "r");
  if (!f) { snprintf(err, errsz, "%s: cannot open", path); return -1; }
  char *line = NULL;
  size_t cap = 0;
  int header = 1, rc = 0;
  while (getline(&line, &cap, f) > 0) {
    if (line[0] == '#') continue;
    if (header) { header = 0; continue; }
    if ((rc = fn(cls, line))) break;
  }
  free(line);
  fclose(f);
  if (rc) snprintf(err, errsz, "%s: a row that is not this population's", path);
  return rc;
}

typedef struct {
  const fc_population *p;
  FILE *out;
  double *all, *ys;
  long next, lo, hi, nall;
} mergectx;

/* the k-th comma field of a line as a number (NAN when empty) */
static double field_num(const char *line, int k) {
  const char *c = line;
  for (int i = 0; i < k && c; i++) { c = strchr(c, ','); if (c) c++; }
  if (!c || *c == ',' || *c == '\n' || !*c) return NAN;
  return strtod(c, NULL);
}

static int finger_row(void *u, char *line) {
  mergectx *m = u;
  long j = strtol(line, NULL, 10);
  if (j != m->next || j < m->lo || j >= m->hi) return -1;
  m->next++;
  fputs(line, m->out);
  for (int k = 0; k < m->p->nout; k++) m->all[(size_t)k * m->nall + j] = field_num(line, 1 + m->p->np + k);
  return 0;
}

static int sobol_row(void *u, char *line) {
  mergectx *m = u;
  long r = strtol(line, NULL, 10);
  if (r != m->next || r < m->lo || r >= m->hi) return -1;
  m->next++;
  for (int k = 0; k < m->p->nout; k++) m->ys[(size_t)r * m->p->nout + k] = field_num(line, 1 + k);
  return 0;
}

int fc_population_merge(const fc_model *base, const fc_population *p, const char *const *shards, int nshards, const char *dir, char *err, size_t errsz) {
  shardinfo *si = calloc((size_t)nshards, sizeof *si);
  if (!si) { snprintf(err, errsz, "out of memory"); return -1; }
  const long rows = p->sobol_n > 0 ? (long)p->sobol_n * (p->np + 2) : 0;
  int rc = -1;
  for (int i = 0; i < nshards; i++) {
    char path[1200];
    snprintf(si[i].dir, sizeof si[i].dir, "%s", shards[i]);
    snprintf(path, sizeof path, "%s/shard.txt", shards[i]);
    FILE *f = fopen(path, "r");
    if (!f) { snprintf(err, errsz, "%s: not a shard of fingercap population --shard (no shard.txt)", shards[i]); goto out; }
    char line[512];
    long nf = -1, nr = -1;
    while (fgets(line, sizeof line, f)) {
      sscanf(line, "fingers %ld %ld of %ld", &si[i].f0, &si[i].f1, &nf);
      sscanf(line, "sobol_rows %ld %ld of %ld", &si[i].r0, &si[i].r1, &nr);
    }
    fclose(f);
    if (nf != p->fingers || nr != rows) { snprintf(err, errsz, "%s: a shard of another population (%ld fingers, %ld Sobol rows; this file has %ld and %ld)", shards[i], nf, nr, p->fingers, rows); goto out; }
  }
  qsort(si, (size_t)nshards, sizeof *si, cmp_shard);
  for (int i = 0; i < nshards; i++) {
    long want = i ? si[i - 1].f1 : 0;
    if (si[i].f0 != want) { snprintf(err, errsz, "%s: the shards do not cover the fingers once each (expected one starting at finger %ld)", si[i].dir, want); goto out; }
  }
  if (si[nshards - 1].f1 != p->fingers) { snprintf(err, errsz, "the shards end at finger %ld of %ld: one is missing", si[nshards - 1].f1, p->fingers); goto out; }
  {
    double *all = malloc(sizeof(double) * (size_t)p->fingers * (size_t)p->nout), *ys = rows ? malloc(sizeof(double) * (size_t)rows * (size_t)p->nout) : NULL;
    char path[1200];
    fc_out fo;
    if (!all || (rows && !ys) || fc_out_open(&fo, fc_path(path, sizeof path, dir, "fingers.csv"))) { free(all); free(ys); snprintf(err, errsz, "%s: cannot write", dir); goto out; }
    fingers_header(fo.f, p);
    mergectx m = {p, fo.f, all, ys, 0, 0, 0, p->fingers};
    int bad = 0;
    for (int i = 0; i < nshards && !bad; i++) {
      char fp[1200];
      snprintf(fp, sizeof fp, "%s/fingers.csv", si[i].dir);
      m.lo = si[i].f0; m.hi = si[i].f1; m.next = si[i].f0;
      bad = each_row(fp, finger_row, &m, err, errsz) || m.next != si[i].f1;
      if (bad && !err[0]) snprintf(err, errsz, "%s: rows missing", fp);
    }
    if (!bad && rows) {
      /* the Sobol rows: the shards' slices, in order of their first row */
      for (int i = 0; i < nshards && !bad; i++) {
        char fp[1200];
        snprintf(fp, sizeof fp, "%s/sobol_values.csv", si[i].dir);
        m.lo = si[i].r0; m.hi = si[i].r1; m.next = si[i].r0;
        bad = each_row(fp, sobol_row, &m, err, errsz) || m.next != si[i].r1;
        if (i && si[i].r0 != si[i - 1].r1) { snprintf(err, errsz, "%s: the Sobol rows do not join", si[i].dir); bad = 1; }
      }
    }
    if (bad || fc_out_commit(&fo)) { if (bad) fc_out_abort(&fo); free(all); free(ys); if (!err[0]) snprintf(err, errsz, "%s: write failed", path); goto out; }
    rc = write_summary(base, p, dir, all, ys, err, errsz);
    free(all); free(ys);
  }
out:
  free(si);
  return rc;
}
