/* fc_population.c: fc_population.h. */
#include "fc_population.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>

#include "fc_forces.h"
#include "fc_ini.h"
#include "fc_io.h"
#include "fc_job.h"
#include "fc_posture.h"
#include "fc_reach.h"

static const double DEG = M_PI / 180.0;
#define CHUNK 256

/* ---------------------------------------------------------------- the file */

typedef struct {
  fc_ini ini; /* first: the handler's user pointer */
  fc_population *p;
  const fc_model *m;
  int seen_pop, par_has_dist[FC_POP_MAXP], par_line[FC_POP_MAXP], out_line[FC_POP_MAXOUT], out_has_kind[FC_POP_MAXOUT];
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
  if (!strcmp(sec, "population")) {
    L->seen_pop = 1;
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
  /* the model first (the postures of the outputs are checked against it) */
  {
    FILE *f = fopen(path, "r");
    if (!f) { snprintf(err, errsz, "%s: cannot open", path); return -1; }
    char line[1024];
    while (fgets(line, sizeof line, f)) {
      char key[32], val[512];
      if (sscanf(line, " %31[a-z] = %511[^\n#]", key, val) == 2 && !strcmp(key, "model")) {
        size_t l = strlen(val);
        while (l && (val[l - 1] == ' ' || val[l - 1] == '\t' || val[l - 1] == '\r')) val[--l] = 0;
        snprintf(p->model, sizeof p->model, "%s", val);
        break;
      }
    }
    fclose(f);
  }
  char msg[1200];
  if (fc_model_open(m, p->model, msg, sizeof msg)) { snprintf(err, errsz, "%s: model = %s: %s", path, p->model, msg); return -1; }
  popl *L = calloc(1, sizeof *L);
  if (!L) { fc_model_free(m); snprintf(err, errsz, "out of memory"); return -1; }
  L->p = p; L->m = m;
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

int fc_population_run(const fc_model *base, const fc_population *p, const char *dir, int threads, char *err, size_t errsz) {
  if (threads <= 0) threads = p->threads;
  const int np = p->np, no = p->nout;
  char path[1200];
  fc_out fo;
  if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "fingers.csv"))) { snprintf(err, errsz, "%s: cannot write", path); return -1; }
  fc_prov_write(fo.f, "# ");
  fprintf(fo.f, "# one finger a row: its parameters (drawn from the file's distributions, seed %ld) and outputs; empty where an analysis did not converge\nfinger", p->seed);
  for (int k = 0; k < np; k++) fprintf(fo.f, ",%s", p->par[k].name);
  for (int k = 0; k < no; k++) fprintf(fo.f, ",%s", p->out[k].name);
  fprintf(fo.f, "\n");
  /* the outputs are kept for the percentiles (one double each); the parameters are not */
  double *all = malloc(sizeof(double) * (size_t)p->fingers * (size_t)no);
  double *x = malloc(sizeof(double) * CHUNK * (size_t)np), *y = malloc(sizeof(double) * CHUNK * (size_t)no);
  if (!all || !x || !y) { free(all); free(x); free(y); fc_out_abort(&fo); snprintf(err, errsz, "out of memory"); return -1; }
  gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(g, (unsigned long)p->seed);
  for (long c0 = 0; c0 < p->fingers; c0 += CHUNK) {
    int n = (int)(p->fingers - c0 < CHUNK ? p->fingers - c0 : CHUNK);
    for (int i = 0; i < n; i++)
      for (int k = 0; k < np; k++) x[(size_t)i * np + k] = fc_dist_quantile(&p->dist[k], gsl_rng_uniform(g));
    eval_rows(base, p, n, x, y, threads);
    for (int i = 0; i < n; i++) {
      fprintf(fo.f, "%ld", c0 + i);
      for (int k = 0; k < np; k++) csv_num(fo.f, x[(size_t)i * np + k]);
      for (int k = 0; k < no; k++) { csv_num(fo.f, y[(size_t)i * no + k]); all[(size_t)k * p->fingers + c0 + i] = y[(size_t)i * no + k]; }
      fprintf(fo.f, "\n");
    }
    fc_progress("population", c0 + n, p->fingers);
  }
  gsl_rng_free(g);
  free(x); free(y);
  if (fc_out_commit(&fo)) { free(all); snprintf(err, errsz, "%s: write failed", path); return -1; }
  // percentiles and requirements
  static const double pq[5] = {0.05, 0.25, 0.5, 0.75, 0.95};
  double stats[FC_POP_MAXOUT][12];
  long nconv[FC_POP_MAXOUT], nreq[FC_POP_MAXOUT];
  double *tmp = malloc(sizeof(double) * (size_t)p->fingers);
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
  free(all);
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
  if (p->sobol_n > 0) {
    const int n = p->sobol_n;
    sobol_rows = (long)n * (np + 2);
    double *u = malloc(sizeof(double) * (size_t)sobol_rows * np), *xs = malloc(sizeof(double) * (size_t)sobol_rows * np);
    double *ys = malloc(sizeof(double) * (size_t)sobol_rows * no), *f = malloc(sizeof(double) * (size_t)sobol_rows);
    if (!u || !xs || !ys || !f) { free(u); free(xs); free(ys); free(f); snprintf(err, errsz, "out of memory"); return -1; }
    fc_saltelli_design(n, np, p->seed, u);
    for (long i = 0; i < sobol_rows; i++)
      for (int k = 0; k < np; k++) xs[(size_t)i * np + k] = fc_dist_quantile(&p->dist[k], u[(size_t)i * np + k]);
    for (long c0 = 0; c0 < sobol_rows; c0 += CHUNK) {
      int m = (int)(sobol_rows - c0 < CHUNK ? sobol_rows - c0 : CHUNK);
      eval_rows(base, p, m, xs + (size_t)c0 * np, ys + (size_t)c0 * no, threads);
      fc_progress("sobol", c0 + m, sobol_rows);
    }
    if (fc_out_open(&fo, fc_path(path, sizeof path, dir, "sobol.csv"))) { free(u); free(xs); free(ys); free(f); snprintf(err, errsz, "%s: cannot write", path); return -1; }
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
    free(u); free(xs); free(ys); free(f);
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
  (void)DEG;
  return 0;
}
