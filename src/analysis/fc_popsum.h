/* fc_popsum.h: a population's summaries, from every finger's and design row's outputs as the
 * tables print them: percentiles.csv (percentiles, the converged and failed counts, the share
 * meeting each requirement), sobol.csv, morris.csv, the figures (distributions.png,
 * sobol_OUTPUT.png, morris_OUTPUT.png) and report.md (which names the fingers that failed). */
#ifndef FC_POPSUM_H
#define FC_POPSUM_H

#include "fc_population.h"

typedef struct {
  int resumed;      /* the run was resumed from a checkpoint */
  long resumed_at;  /* at this row */
} fc_popsum_info;

/* all: fingers x nout (output-major: all[k * fingers + j]); ys: Sobol rows x nout (NULL without);
   ym: Morris rows x nout (NULL without). 0, or -1 with message */
int fc_popsum_write(const fc_model *base, const fc_population *p, const fc_prov *pv, const char *dir, const double *all, const double *ys, const double *ym,
                    const fc_popsum_info *info, char *err, size_t errsz);

/* the percentiles of the finite values v[n] (sorted in place; NAN last): q in [0,1], linear
   interpolation between order statistics; returns the count of finite values */
long fc_popsum_sorted(double *v, long n);
double fc_popsum_quantile(const double *sorted, long m, double q);

#endif
