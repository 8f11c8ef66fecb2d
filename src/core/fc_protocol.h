/* fc_protocol.h: protocol and sequence files (fc_protocol.c): at time t (or at step N) tendon X goes to
 * condition C, from a start posture, with a contact; the drive at any time, inputs ramped between steps. */
#ifndef FC_PROTOCOL_H
#define FC_PROTOCOL_H

#include "fc_keys.h"
#include "fc_solve.h"

#define FC_MAXSTEPS 64

typedef struct {
  int nsteps;
  double t[FC_MAXSTEPS];           /* s */
  fc_input in[FC_MAXSTEPS][FC_NT]; /* complete input set from each step on */
  double ramp_s;                   /* changes ramp linearly over this time */
  double t_end;                    /* s */
  fc_load load;                    /* start posture, contact, rest angles */
  char path[512];
} fc_protocol;

/* protocol / sequence file: [protocol] start, contact, rest, ramp_s, end_s (fc_protocol_keys);
   [step N] t_s (fc_protocol_step_keys), TENDON = SPEC */
extern const fc_key fc_protocol_keys[], fc_protocol_step_keys[];
int fc_protocol_load(const fc_model *m, const char *path, fc_protocol *p, char *err, size_t errsz);
/* drive at time t (inputs ramped between steps) */
void fc_protocol_drive(const fc_model *m, const fc_protocol *p, double t, fc_drive *d);

#endif
