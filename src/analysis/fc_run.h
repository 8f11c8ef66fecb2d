/* fc_run.h: running an analysis job: every input checked first (model, posture, bounds,
 * counts), the output folder prepared only then, the analysis run and its files written. */
#ifndef FC_RUN_H
#define FC_RUN_H

#include <stdio.h>

#include "fc_io.h"
#include "fc_job.h"

/* returns an exit status: 0 done, 2 bad input (message in err), 3 the computation failed. The
   job's JSON (with json) and what it did (the folder written) go to out (NULL: nowhere); the
   library itself prints nothing. The files record prov's command line (NULL: none) with the
   job's model and seed. */
int fc_job_run(const fc_job *j, const fc_prov *prov, FILE *out, char *err, size_t errsz);

#endif
