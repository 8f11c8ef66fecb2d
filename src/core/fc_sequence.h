/* fc_sequence.h: loading sequences as successive quasi-static equilibria, with stick-slip joint friction
 * (docs/model.md 6): fc_sequence.c computes, fc_sequence_io.c writes the table. */
#ifndef FC_SEQUENCE_H
#define FC_SEQUENCE_H

#include <stdio.h>

#include "fc_io.h"
#include "fc_protocol.h"
#include "fc_solve.h"

/* quasi-static sequences: continuation between drives; friction as stick-slip (docs/model.md 6) */
typedef struct {
  int stuck[FC_NJ];
  double tau_f[FC_NJ]; /* friction torque acting at the end, N mm */
  int iterations;
} fc_seq_result;
int fc_sequence_path_friction(const fc_model *m, const fc_load *ld, const fc_drive *da, const fc_drive *db, double *v,
                              fc_info *info, fc_seq_result *sr);
/* a single solve with friction: loading from the initial state with stick-slip */
int fc_sequence_solve_friction(const fc_model *m, const fc_load *ld, int locked, fc_state *st, fc_seq_result *sr);
/* run every step of a sequence file; one CSV row per step */
int fc_sequence_run(const fc_model *m, const fc_protocol *p, int friction, const fc_prov *pv, FILE *out, char *err,
                    size_t errsz);
/* the same, returning the state vector after each step (v[step], q then nodes) and which joints
   stuck (friction); 0, or -1 - step where a step failed */
int fc_sequence_states(const fc_model *m, const fc_protocol *p, int friction, double (*v)[FC_MAXV], int (*stuck)[FC_NJ],
                       double *resid);
/* the same, returning the posture after each step (q[step][joint], rad) */
int fc_sequence_postures(const fc_model *m, const fc_protocol *p, int friction, double q[][FC_NJ]);
/* the same, keeping the steps before a failure: 0 all converged, or the number (1-based) of the
   first step that did not */
int fc_sequence_postures_partial(const fc_model *m, const fc_protocol *p, int friction, double q[][FC_NJ]);

#endif
