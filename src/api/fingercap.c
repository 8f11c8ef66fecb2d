/* fingercap.c: fingercap.h over the explorer's API (fc_explore.h), without the HTTP server. */
#include "fingercap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <dirent.h>

#include "fc_design.h"
#include "fc_explore.h"
#include "fc_fit.h"
#include "fc_io.h"
#include "fc_job.h"
#include "fc_json.h"
#include "fc_keys.h"
#include "fc_model.h"
#include "fc_population.h"

/* the typed state holds every tendon and element a model can have, by their names' length */
_Static_assert(FC_NT <= FINGERCAP_MAX_TENDONS && FC_MAXE <= FINGERCAP_MAX_ELEMENTS && FC_NAMELEN <= 16,
               "fingercap_state too small for the model's limits");

struct fingercap_ctx {
  fc_explore x;
};

const char *fingercap_version(void) { return FC_VERSION; }

const char *fingercap_strerror(int code) {
  switch (code) {
  case FINGERCAP_OK: return "success";
  case FINGERCAP_EBADINPUT: return "bad input (the answer's \"error\" says which argument and why)";
  case FINGERCAP_ENOCONV: return "the computation did not converge";
  case FINGERCAP_ENOTFOUND:
    return "no such call (solve, forces, reach, coupling, models, postures, model, map, design, fit, population)";
  case FINGERCAP_ENOMEM: return "out of memory";
  case FINGERCAP_EINVAL: return "a required argument is NULL";
  default: return "unknown return code";
  }
}

fingercap_ctx *fingercap_open(const char *default_model, const char *models_dir, char *err, unsigned long errsz) {
  fc_gsl_errors_returned(); /* fingercap checks every GSL status: GSL must not abort the caller */
  fingercap_ctx *c = calloc(1, sizeof *c);
  char msg[1400];
  if (!c) {
    if (err && errsz) snprintf(err, errsz, "out of memory");
    return NULL;
  }
  if (fc_explore_init(&c->x, NULL, models_dir ? models_dir : fc_model_dir(), default_model ? default_model : "human",
                      msg, sizeof msg)) {
    if (err && errsz) snprintf(err, errsz, "%s", msg);
    fc_explore_free(&c->x);
    free(c);
    return NULL;
  }
  c->x.files = 1; /* the library's caller may name parameter files by path */
  return c;
}

void fingercap_close(fingercap_ctx *c) {
  if (!c) return;
  fc_explore_free(&c->x);
  free(c);
}

void fingercap_free(void *p) { free(p); }

/* ------------------------------------------------------------------ the calls that write a folder */

static const char *arg(int n, const char *const *k, const char *const *v, const char *key) {
  for (int i = 0; i < n; i++)
    if (!strcmp(k[i], key)) return v[i];
  return NULL;
}

static int onoff(const char *v) { return v && (!strcmp(v, "1") || !strcmp(v, "on") || !strcmp(v, "true")); }

/* a whole number argument in lo..hi (absent: def); 0, or -1 with err */
static int whole(const char *name, const char *v, long lo, long hi, long def, long *out, char *err, size_t errsz) {
  double x;
  *out = def;
  if (!v) return 0;
  if (fc_ini_number(v, &x) || x != (double)(long)x || x < lo || x > hi) {
    snprintf(err, errsz, "%s: expected a whole number %ld..%ld", name, lo, hi);
    return -1;
  }
  *out = (long)x;
  return 0;
}

/* the answer of a call that wrote the folder dir: its name, its files (name order) and what it said */
/* a JSON answer begun in memory: its top-level object open on j; NULL when out of memory */
static FILE *answer_open(char **buf, size_t *len, fc_json *j, int lines) {
  *buf = NULL;
  *len = 0;
  FILE *f = open_memstream(buf, len);
  if (!f) return NULL;
  fc_json_begin(j, f, lines);
  fc_json_obj(j, NULL);
  return f;
}

static char *folder_reply(const char *call, const char *dir, const char *said) {
  char *buf;
  size_t len;
  fc_json j;
  FILE *f = answer_open(&buf, &len, &j, 1);
  if (!f) return NULL;
  fc_json_str(&j, "fingercap", FC_VERSION);
  fc_json_str(&j, "call", call);
  fc_json_str(&j, "out", dir);
  fc_json_arr(&j, "files");
  struct dirent **names = NULL;
  int nn = scandir(dir, &names, NULL, alphasort);
  for (int i = 0; i < nn; i++) {
    if (names[i]->d_name[0] != '.') fc_json_str(&j, NULL, names[i]->d_name);
    free(names[i]);
  }
  free(names);
  fc_json_end(&j);
  fc_json_str(&j, "said", said ? said : "");
  fc_json_end(&j);
  fclose(f);
  return buf;
}

static char *error_reply(const char *msg) {
  char *buf;
  size_t len;
  fc_json j;
  FILE *f = answer_open(&buf, &len, &j, 0);
  if (!f) return NULL;
  fc_json_str(&j, "error", msg);
  fc_json_end(&j);
  fclose(f);
  return buf;
}

static int code_of(fc_rc rc) {
  switch (rc) {
  case FC_RC_OK: return FINGERCAP_OK;
  case FC_RC_BADINPUT: return FINGERCAP_EBADINPUT;
  case FC_RC_NOCONV: return FINGERCAP_ENOCONV;
  case FC_RC_NOMEM:
  case FC_RC_IO: return FINGERCAP_ENOMEM;
  }
  return FINGERCAP_ENOCONV;
}

/* every argument one the call knows */
static int known_args(const char *call, int n, const char *const *k, const char *const *known, char *err,
                      size_t errsz) {
  for (int i = 0; i < n; i++) {
    int ok = 0;
    for (int j = 0; known[j]; j++) ok |= !strcmp(k[i], known[j]);
    if (!ok) {
      char esc[200];
      fc_ini_escape(k[i], esc, sizeof esc);
      snprintf(err, errsz, "%s: unknown argument '%.100s'", call, esc);
      return -1;
    }
  }
  return 0;
}

/* map: the map command's options (fc_job_keys: --without is without, --kenv kenv), into out */
static fc_rc call_map(int n, const char *const *k, const char *const *v, const fc_prov *pv, FILE *said, char *dir,
                      size_t dirsz, char *err, size_t errsz) {
  fc_job j;
  fc_job_default(&j, FC_JOB_MAP);
  for (int i = 0; i < n; i++) {
    if (!strcmp(k[i], "out")) continue;
    char why[800];
    const fc_key *row = fc_job_arg_row(k[i], FC_JOB_MAP);
    if (!row || !strcmp(k[i], "json")) {
      char esc[200];
      fc_ini_escape(k[i], esc, sizeof esc);
      snprintf(err, errsz, "map: unknown argument '%.100s' (the options of fingercap map, without their dashes)", esc);
      return FC_RC_BADINPUT;
    }
    if (row->type == FC_KEY_ONOFF) {
      *(int *)((char *)&j + row->off) = onoff(v[i]);
      continue;
    }
    if (fc_keys_apply(row, &j, v[i], why, sizeof why)) {
      snprintf(err, errsz, "map: %s: %s", k[i], why);
      return FC_RC_BADINPUT;
    }
    if (row->line_off) *(int *)((char *)&j + row->line_off) = 0;
  }
  snprintf(j.out, sizeof j.out, "%s", arg(n, k, v, "out"));
  snprintf(dir, dirsz, "%s", j.out);
  return fc_job_run(&j, pv, said, err, errsz);
}

/* design, fit, population and map: their runs whole, into the folder out (needed: a library call writes
   where its caller says), answered with the folder's files */
static int job_call(const char *call, int n, const char *const *k, const char *const *v, char **json_out) {
  static const char *const kd[] = {"file", "out", "force", "model", "compare", "posterior", NULL};
  static const char *const kf[] = {"file",    "out",   "force",   "model",  "topologies",
                                   "threads", "quick", "propose", "single", NULL};
  static const char *const kp[] = {"file", "out", "force", "threads", NULL};
  char err[2000] = "", dir[1200] = "";
  const char *file = arg(n, k, v, "file"), *out = arg(n, k, v, "out");
  const int is_map = !strcmp(call, "map");
  const char *const *known = !strcmp(call, "design") ? kd : !strcmp(call, "fit") ? kf : kp;
  fc_rc rc = FC_RC_BADINPUT;
  if (!is_map && known_args(call, n, k, known, err, sizeof err)) goto reply;
  if (!out || !*out) {
    snprintf(err, sizeof err, "%s: out (the output folder) is needed", call);
    goto reply;
  }
  if (!is_map && (!file || !*file)) {
    snprintf(err, sizeof err, "%s: file (the %s file) is needed", call, call);
    goto reply;
  }
  /* the provenance: the call as a command line of its own */
  char *argv[2 + 2 * 16] = {(char *)"libfingercap", (char *)call};
  char words[16][600];
  int argc = 2;
  for (int i = 0; i < n && i < 16; i++) {
    snprintf(words[i], sizeof words[i], "%.200s=%.390s", k[i], v[i]);
    argv[argc++] = words[i];
  }
  fc_prov pv;
  fc_prov_init(&pv, argc, argv);
  char *said = NULL;
  size_t sl = 0;
  FILE *sf = open_memstream(&said, &sl);
  const int force = onoff(arg(n, k, v, "force"));
  long threads = 0, nprop = 0;
  if (!strcmp(call, "design")) {
    rc = fc_design_job(file, arg(n, k, v, "model"), arg(n, k, v, "compare"), arg(n, k, v, "posterior"), out, force, &pv,
                       sf, dir, sizeof dir, err, sizeof err);
  } else if (!strcmp(call, "fit")) {
    if (whole("threads", arg(n, k, v, "threads"), 1, 256, 1, &threads, err, sizeof err) ||
        whole("propose", arg(n, k, v, "propose"), 0, 64, 0, &nprop, err, sizeof err))
      rc = FC_RC_BADINPUT;
    else
      rc =
          fc_fit_job(file, arg(n, k, v, "model"), arg(n, k, v, "topologies"), out, force, (int)threads,
                     onoff(arg(n, k, v, "quick")), (int)nprop, onoff(arg(n, k, v, "single")), &pv, sf, err, sizeof err);
    snprintf(dir, sizeof dir, "%s", out);
  } else if (!strcmp(call, "population")) {
    if (whole("threads", arg(n, k, v, "threads"), 0, 256, 0, &threads, err, sizeof err)) rc = FC_RC_BADINPUT;
    else {
      fc_popjob_opts o = {0};
      o.out = out;
      o.force = force;
      o.threads = (int)threads;
      o.prov = &pv;
      rc = fc_population_job(file, &o, dir, sizeof dir, err, sizeof err);
    }
  } else {
    rc = call_map(n, k, v, &pv, sf, dir, sizeof dir, err, sizeof err);
  }
  fclose(sf);
  fc_out_cleanup_all(); /* a failed run's staging folder */
  if (!rc) {
    *json_out = folder_reply(call, dir, said);
    free(said);
    return *json_out ? FINGERCAP_OK : FINGERCAP_ENOMEM;
  }
  free(said);
reply:
  *json_out = error_reply(err[0] ? err : "failed");
  return *json_out ? code_of(rc) : FINGERCAP_ENOMEM;
}

int fingercap_call(fingercap_ctx *c, const char *call, int nargs, const char *const *keys, const char *const *values,
                   char **json_out) {
  if (!json_out) return FINGERCAP_EINVAL;
  *json_out = NULL;
  if (!c || !call || (nargs > 0 && (!keys || !values)) || nargs < 0) return FINGERCAP_EINVAL;
  for (int i = 0; i < nargs; i++)
    if (!keys[i] || !values[i]) return FINGERCAP_EINVAL;
  if (!strcmp(call, "design") || !strcmp(call, "fit") || !strcmp(call, "population") || !strcmp(call, "map"))
    return job_call(call, nargs, keys, values, json_out);
  char path[80];
  snprintf(path, sizeof path, "/api/%.60s", call);
  fc_http_reply r = {0, NULL, NULL, 0, NULL};
  fc_explore_handle(&c->x, "GET", path, nargs, keys, values, &r);
  if (!r.body) return FINGERCAP_ENOMEM;
  /* a string, NUL-terminated */
  char *s = realloc(r.body, r.len + 1);
  if (!s) {
    free(r.body);
    return FINGERCAP_ENOMEM;
  }
  s[r.len] = 0;
  *json_out = s;
  if (r.status == 200)
    return strstr(s, "\"converged\": false") && !strncmp(call, "solve", 5) ? FINGERCAP_ENOCONV : FINGERCAP_OK;
  if (r.status == 404) return FINGERCAP_ENOTFOUND;
  if (r.status == 422) return FINGERCAP_ENOCONV;
  return FINGERCAP_EBADINPUT;
}

/* src into dst (n bytes, cut to fit): the names of every solve, without printf's machinery */
static void copy_text(char *dst, size_t n, const char *src) {
  size_t k = strlen(src);
  if (k >= n) k = n - 1;
  memcpy(dst, src, k);
  dst[k] = 0;
}

int fingercap_solve(fingercap_ctx *c, int nargs, const char *const *keys, const char *const *values,
                    fingercap_state *out, char *err, unsigned long errsz) {
  if (!c || !out || nargs < 0 || (nargs > 0 && (!keys || !values))) return FINGERCAP_EINVAL;
  for (int i = 0; i < nargs; i++)
    if (!keys[i] || !values[i]) return FINGERCAP_EINVAL;
  memset(out, 0, sizeof *out);
  char msg[1400];
  const fc_model *m = NULL;
  fc_load ld;
  fc_state st;
  int status;
  if (fc_explore_solve(&c->x, nargs, keys, values, &m, &ld, &st, &status, NULL, msg, sizeof msg)) {
    if (err && errsz) snprintf(err, errsz, "%s", msg);
    return FINGERCAP_EBADINPUT;
  }
  const fc_netout *o = &st.net;
  out->converged = status == FC_CONVERGED;
  copy_text(out->status, sizeof out->status, fc_solve_status_str(status));
  out->iterations = st.info.iterations;
  out->residual = st.info.residual_joint > st.info.residual_node ? st.info.residual_joint : st.info.residual_node;
  for (int j = 0; j < 4; j++) out->q_deg[j] = st.v[j] * 180 / M_PI;
  for (int a = 0; a < 3; a++) out->tip_mm[a] = o->kin.tip[a];
  out->contact = ld.contact != FC_CONTACT_NONE;
  for (int a = 0; a < 3; a++) out->tip_force_N[a] = out->contact ? st.ft_base[a] : 0;
  out->ntendons = m->nt < FINGERCAP_MAX_TENDONS ? m->nt : FINGERCAP_MAX_TENDONS;
  for (int t = 0; t < out->ntendons; t++) {
    copy_text(out->tendon[t], sizeof out->tendon[t], m->tname[t]);
    out->excursion_mm[t] = o->xin[t];
  }
  out->nelements = m->ne < FINGERCAP_MAX_ELEMENTS ? m->ne : FINGERCAP_MAX_ELEMENTS;
  for (int e = 0; e < out->nelements; e++) {
    copy_text(out->element[e], sizeof out->element[e], m->el[e].name);
    out->tension_N[e] = o->T[e];
    out->slack_mm[e] = o->delta[e] < 0 ? -o->delta[e] : 0;
  }
  return out->converged ? FINGERCAP_OK : FINGERCAP_ENOCONV;
}

int fingercap_solve_many(fingercap_ctx *c, const char *model, const char *from, int n, int nt, const double *weights_N,
                         int threads, double *q_deg, double *tip_mm, int *converged, char *err, unsigned long errsz) {
  if (!c || n < 0 || nt < 0 || (n > 0 && !weights_N) || threads < 0 || threads > 256) return FINGERCAP_EINVAL;
  /* the model and the start through the solve call's checks, the load made but not solved */
  const char *k[2], *v[2];
  int na = 0;
  if (model) {
    k[na] = "model";
    v[na++] = model;
  }
  if (from) {
    k[na] = "from";
    v[na++] = from;
  }
  char msg[1400];
  const fc_model *m = NULL;
  fc_load base;
  if (fc_explore_solve(&c->x, na, k, v, &m, &base, NULL, NULL, NULL, msg, sizeof msg)) {
    if (err && errsz) snprintf(err, errsz, "%s", msg);
    return FINGERCAP_EBADINPUT;
  }
  if (nt != m->nt) {
    if (err && errsz) snprintf(err, errsz, "nt = %d: model %s has %d tendons", nt, m->name, m->nt);
    return FINGERCAP_EBADINPUT;
  }
  for (long i = 0; i < (long)n * nt; i++) {
    const double w = weights_N[i];
    if (!isnan(w) && !(w >= 0 && w <= 1e5)) {
      if (err && errsz)
        snprintf(err, errsz, "row %ld, tendon %s: %g N: expected a weight 0..1e5 N, or NAN (soft)", i / (nt ? nt : 1),
                 m->tname[i % nt], w);
      return FINGERCAP_EBADINPUT;
    }
  }
  int bad = 0;
  (void)threads; /* used by the OpenMP pragma only */
#pragma omp parallel for schedule(dynamic, 16) num_threads(threads > 0 ? threads : 1) reduction(+ : bad)
  for (int i = 0; i < n; i++) {
    fc_load ld = base;
    for (int t = 0; t < nt; t++) {
      const double w = weights_N[(size_t)i * nt + t];
      if (!isnan(w)) ld.in[t] = (fc_input){FC_IN_WEIGHT, w};
    }
    fc_load_prepare(m, &ld);
    fc_state st;
    const int s = fc_solve(m, &ld, 0, &st);
    if (q_deg)
      for (int j = 0; j < 4; j++) q_deg[(size_t)i * 4 + j] = st.v[j] * 180 / M_PI;
    if (tip_mm)
      for (int a = 0; a < 3; a++) tip_mm[(size_t)i * 3 + a] = st.net.kin.tip[a];
    if (converged) converged[i] = s == FC_CONVERGED;
    bad += s != FC_CONVERGED;
  }
  return bad ? FINGERCAP_ENOCONV : FINGERCAP_OK;
}
