/* fc_state.h: a steady-state solve as a user describes it, and its result as JSON. Shared by
 * the command line (`fingercap solve`) and the explorer's /api/solve, so that the two read the
 * same inputs the same way and write the same fields. */
#ifndef FC_STATE_H
#define FC_STATE_H

#include <stdio.h>

#include "fc_fit.h"
#include "fc_json.h"
#include "fc_sens.h"
#include "fc_solve.h"

/* a solve's description: every field may be NULL / 0 (the defaults of `fingercap solve`) */
typedef struct {
  const char *from;    /* start posture: four angles, a name or a file */
  const char *lock;    /* a held posture (excludes from and contact) */
  const char *contact; /* pin, weld or plane:NX,NY,NZ */
  const char *rest;    /* with contact: "contact" (default, the springs rest where the tip is held) or "anatomical" */
  double kenv, krot;   /* > 0: the contact's stiffnesses instead of the model's */
  const char *const *specs; /* TENDON=SPEC, nspec of them */
  int nspec;
  const double *q; /* the posture of from or lock already read (rad; NULL: read it from its text) */
} fc_solve_req;

/* the load of a request on model m; 0, or -1 with a message naming the bad part */
int fc_state_req_load(const fc_model *m, const fc_solve_req *r, fc_load *ld, char *err, size_t errsz);

/* the contact of "pin", "weld" or "plane:NX,NY,NZ" into ld; 0 or -1 with message */
int fc_state_contact_parse(const char *s, fc_load *ld, char *err, size_t errsz);

/* the state as JSON (the fields of `solve --json`): provenance with the command line given,
   angles, tensions, slips, slack, moment arms, excursions, tip, contact forces, reactions, limits,
   convergence; with par and sv (np > 0) the sensitivities too */
/* the same fields into an object the writer j has open (for replies that add their own) */
void fc_state_json_fields(fc_json *j, const fc_model *m, const fc_load *ld, const fc_state *st, const char *command,
                          const fc_fitpar *par, const fc_sens *sv);
void fc_state_json(FILE *f, const fc_model *m, const fc_load *ld, const fc_state *st, const char *command,
                   const fc_fitpar *par, const fc_sens *sv);

#endif
