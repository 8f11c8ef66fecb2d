/* fc_explore.h: the explorer's HTTP API and its page (fingercap explore). Every request is
 * answered on its own: a model is read once and shared read-only; a solve, a force set or a
 * reachable region works on its own state, so several tabs at once are independent.
 *
 *   GET /api/models                 the built-in sets and the parameter files of the models folder
 *   GET /api/postures               the named postures
 *   GET /api/solve?model=M&from=P&lock=0|1&contact=none|pin|weld|plane:NX,NY,NZ&friction=0|1
 *                  &kenv=K&TENDON=SPEC...
 *                                   the fields of `fingercap solve --json`, the equivalent command
 *                                   line, and the geometry to draw (joints, tip, element paths)
 *   GET /api/forces?model=M&posture=P&contact=pin|weld&set=compliant|torque_map|both&without=T,...
 *                                   the fields of `fingercap forces --json` (the tangent sets: the
 *                                   compliant zonotope, the static set's torque-map tangent; and
 *                                   the exact static maxima)
 *   GET /api/reach?model=M&samples=N    the reachable (PIP, DIP) region: the samples and their hull
 *
 * Anything else under /api/ is 404; a bad argument is 400 with {"error": ...}; the page's files
 * come from a fixed list (no path from the request reaches the file system but the three.js files,
 * whose names are checked). Models are the built-ins and the NAME.ini / NAME/params.ini files of
 * the models folder, by name only (the library's context, files set, also takes a parameter file's path). */
#ifndef FC_EXPLORE_H
#define FC_EXPLORE_H

#include <pthread.h>
#include <stddef.h>

#include "fc_http.h"
#include "fc_model.h"
#include "fc_solve.h"

#define FC_EXPLORE_MAXMODELS 32
#define FC_EXPLORE_MAXPOST 64

typedef struct {
  char web_dir[1024];    /* index.html, explore.js, style.css, node_modules/three */
  char models_dir[1024]; /* parameter files offered by name */
  char default_model[256];
  pthread_mutex_t lock; /* the model cache */
  int nm;
  char mname[FC_EXPLORE_MAXMODELS][256];
  fc_model *m[FC_EXPLORE_MAXMODELS];
  int files; /* the library's context (fingercap.h), never the HTTP server's: a model may also be a parameter
                file's path */
  /* the named postures read so far, per model (their range checked on it), under lock: a solve from a
     name does not read its file again */
  int np;
  const fc_model *post_model[FC_EXPLORE_MAXPOST];
  char post_name[FC_EXPLORE_MAXPOST][64];
  double post_q[FC_EXPLORE_MAXPOST][FC_NJ];
} fc_explore;

/* 0, or -1 with a message (the default model does not open, the page's files are missing);
   web_dir NULL serves the API only */
int fc_explore_init(fc_explore *x, const char *web_dir, const char *models_dir, const char *default_model, char *err,
                    size_t errsz);
void fc_explore_free(fc_explore *x);

/* the request handler (an fc_http_handler, cls the fc_explore) */
/* the solve call's arguments (model, from, lock, contact, friction, kenv, TENDON=SPEC) checked and
   solved: 0 with the model, load, state, the solver's status and the equivalent command line
   (malloc'd, the caller's; cmd NULL: not made, as for the typed call; status NULL: the load
   checked and made, not solved), or 400 with the message (nothing to free) */
int fc_explore_solve(fc_explore *x, int n, const char *const *k, const char *const *v, const fc_model **m, fc_load *ld,
                     fc_state *st, int *status, char **cmd, char *err, size_t errsz);
void fc_explore_handle(void *cls, const char *method, const char *path, int nargs, const char *const *keys,
                       const char *const *vals, fc_http_reply *out);

/* the page's folder: $FINGERCAP_WEB, else the build's web/ */
const char *fc_explore_web_dir(void);

#endif
