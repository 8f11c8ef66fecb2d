/* fc_api.c: fingercap.h over the explorer's API (fc_explore.h), without the HTTP server. */
#include "fingercap.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_explore.h"
#include "fc_model.h"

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
  if (!c) { if (err && errsz) snprintf(err, errsz, "out of memory"); return NULL; }
  if (fc_explore_init(&c->x, NULL, models_dir ? models_dir : fc_model_dir(), default_model ? default_model : "human", msg, sizeof msg)) {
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

int fingercap_call(fingercap_ctx *c, const char *call, int nargs, const char *const *keys, const char *const *values, char **json_out) {
  if (!json_out) return FINGERCAP_EINVAL;
  *json_out = NULL;
  if (!c || !call || (nargs > 0 && (!keys || !values)) || nargs < 0) return FINGERCAP_EINVAL;
  for (int i = 0; i < nargs; i++) if (!keys[i] || !values[i]) return FINGERCAP_EINVAL;
  char path[80];
  snprintf(path, sizeof path, "/api/%.60s", call);
  fc_http_reply r = {0, NULL, NULL, 0, NULL};
  fc_explore_handle(&c->x, "GET", path, nargs, keys, values, &r);
  if (!r.body) return FINGERCAP_ENOMEM;
  /* a string, NUL-terminated */
  char *s = realloc(r.body, r.len + 1);
  if (!s) { free(r.body); return FINGERCAP_ENOMEM; }
  s[r.len] = 0;
  *json_out = s;
  if (r.status == 200) return strstr(s, "\"converged\": false") && !strncmp(call, "solve", 5) ? FINGERCAP_ENOCONV : FINGERCAP_OK;
  if (r.status == 404) return FINGERCAP_ENOTFOUND;
  if (r.status == 422) return FINGERCAP_ENOCONV;
  return FINGERCAP_EBADINPUT;
}
