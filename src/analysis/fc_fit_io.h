/* fc_fit_io.h: writing a fit's results (fc_fit.h) into a folder: params.ini (the fitted set, with
 * the fit file's and data files' checksums), report.md, parameters.csv, residuals.csv,
 * topologies.csv (with --topologies) and the figures forces.png, parity.png, shifts.png. */
#ifndef FC_FIT_IO_H
#define FC_FIT_IO_H

#include <stdio.h>

#include "fc_fit.h"
#include "fc_io.h"

/* one topology's fit, for the ranking */
typedef struct {
  char model[512];
  uint64_t checksum;
  int ok;
  char err[300];
  fc_fit_result r;
} fc_fit_topo;

/* prop: the next experiment (NULL: none): a report section and proposals.csv */
int fc_fit_write(const fc_model *base, const fc_fitspec *s, const fc_fit_result *r, const fc_fit_topo *topo, int ntopo, const fc_prov *pv,
                 const fc_proposals *prop, const char *dir, char *err, size_t errsz);

/* the whole of `fingercap fit`: load the fit file against the base model (or model, or each of
   the comma-separated topologies), fit, cross-validate, rank, and write the folder (out, or
   outputs/fit/NAME; refused when it exists unless force); with nprop > 0 also the nprop loadings
   where the candidate models disagree most. What it did (the report's path, the proposals) goes
   to msg (NULL: nowhere); the files carry pv's command line with the base model and the seed. Returns 0, 2 (bad input, nothing written) or 3 (the base fit failed),
   with a message in err. */
int fc_fit_job(const char *file, const char *model, const char *topos, const char *out, int force, int threads, int quick,
               int nprop, const fc_prov *pv, FILE *msg, char *err, size_t errsz);

#endif
