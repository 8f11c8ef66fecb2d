/* fc_experiment.h: the dissertation's validation experiments (docs/model.md section 8) as analyses,
 * each run with one or more parameter sets (human and brook by default) so that the report shows
 * how much a conclusion depends on the moment-arm model, and the validation report that gathers
 * them (`fingercap validate`, `make validate`). */
#ifndef FC_EXPERIMENT_H
#define FC_EXPERIMENT_H

#include <stdio.h>

#include "fc_rc.h"
#include "fc_io.h"
#include "fc_job.h"

enum {
  FC_EXP_EXTENSOR = 0,
  FC_EXP_COUPLING,
  FC_EXP_EXCURSION,
  FC_EXP_MULTI,
  FC_EXP_TIPFORCE,
  FC_EXP_SCHEMES,
  FC_EXP_PINCH,
  FC_EXP_N
};
extern const char *const fc_experiment_name[FC_EXP_N];
int fc_experiment_index(const char *name);

/* run one experiment: its tables (CSV) and figures (PNG) into dir, its section of the report
   (markdown, figures linked relative to dir) into md, and one line comparing its first two
   parameter sets appended to sum (when not NULL); every file carries pv's command line with the
   model and seed of what it shows. Each experiment computes all its cases first, then writes.
   Returns FC_RC_OK, or the failure (fc_rc.h) with err. */
fc_rc fc_experiment_run(const fc_job *j, const fc_prov *pv, const char *dir, FILE *md, char *sum, size_t sumsz,
                        char *err, size_t errsz);

/* the validation report: every job (experiments only) into dir, and dir/report.md with every
   section. Inputs are all checked before anything is written. Returns 0, 2 or 3. */
fc_rc fc_experiment_validate(const fc_job *jobs, int n, const fc_prov *pv, const char *dir, int force, char *err,
                             size_t errsz);

#endif
