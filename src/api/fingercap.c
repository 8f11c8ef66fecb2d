/* fingercap.c: fingercap.h over the explorer's API (fc_explore.h), without the HTTP server. */
#include "fingercap.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_explore.h"
#include "fc_model.h"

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
  case FINGERCAP_ENOTFOUND: return "no such call (solve, forces, reach, coupling, models, postures)";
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
  return c;
}

void fingercap_close(fingercap_ctx *c) {
  if (!c) return;
  fc_explore_free(&c->x);
  free(c);
}

void fingercap_free(void *p) { free(p); }

int fingercap_call(fingercap_ctx *c, const char *call, int nargs, const char *const *keys, const char *const *values,
                   char **json_out) {
  if (!json_out) return FINGERCAP_EINVAL;
  *json_out = NULL;
  if (!c || !call || (nargs > 0 && (!keys || !values)) || nargs < 0) return FINGERCAP_EINVAL;
  for (int i = 0; i < nargs; i++)
    if (!keys[i] || !values[i]) return FINGERCAP_EINVAL;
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
  char *cmd = NULL;
  if (fc_explore_solve(&c->x, nargs, keys, values, &m, &ld, &st, &status, &cmd, msg, sizeof msg)) {
    if (err && errsz) snprintf(err, errsz, "%s", msg);
    return FINGERCAP_EBADINPUT;
  }
  free(cmd);
  const fc_netout *o = &st.net;
  out->converged = status == FC_CONVERGED;
  snprintf(out->status, sizeof out->status, "%s", fc_solve_status_str(status));
  out->iterations = st.info.iterations;
  out->residual = st.info.residual_joint > st.info.residual_node ? st.info.residual_joint : st.info.residual_node;
  for (int j = 0; j < 4; j++) out->q_deg[j] = st.v[j] * 180 / M_PI;
  for (int a = 0; a < 3; a++) out->tip_mm[a] = o->kin.tip[a];
  out->contact = ld.contact != FC_CONTACT_NONE;
  for (int a = 0; a < 3; a++) out->tip_force_N[a] = out->contact ? st.ft_base[a] : 0;
  out->ntendons = m->nt < FINGERCAP_MAX_TENDONS ? m->nt : FINGERCAP_MAX_TENDONS;
  for (int t = 0; t < out->ntendons; t++) {
    snprintf(out->tendon[t], sizeof out->tendon[t], "%s", m->tname[t]);
    out->excursion_mm[t] = o->xin[t];
  }
  out->nelements = m->ne < FINGERCAP_MAX_ELEMENTS ? m->ne : FINGERCAP_MAX_ELEMENTS;
  for (int e = 0; e < out->nelements; e++) {
    snprintf(out->element[e], sizeof out->element[e], "%s", m->el[e].name);
    out->tension_N[e] = o->T[e];
    out->slack_mm[e] = o->delta[e] < 0 ? -o->delta[e] : 0;
  }
  return out->converged ? FINGERCAP_OK : FINGERCAP_ENOCONV;
}
