/* fc_sets.h: the other parameter sets an answer is also given on, for its spread over the model's
 * uncertainty: named sets (by default the shipped `human` and `human-fit`) and the posterior draws
 * a fit wrote (FIT_DIR/posterior/draw_NN.ini, sets drawn from its Gauss-Newton covariance). */
#ifndef FC_SETS_H
#define FC_SETS_H

#include <stddef.h>

#include "fc_model.h"

#define FC_SETS_MAX 40
#define FC_SETS_DEFAULT "human,human-fit"

typedef struct fc_sets_s {
  int n, ndraw;        /* sets; the last ndraw of them are posterior draws */
  char posterior[512]; /* the fit folder of the draws */
  fc_model *m;         /* n models (malloc'd) */
} fc_sets;

/* open the sets of compare (names separated by commas, NULL or "" for FC_SETS_DEFAULT, "none" for
   no named set) less any with self's parameters, then posterior's draws (NULL for none): 0, or -1
   with the reason (a name that is no set, a folder without draws) */
int fc_sets_open(fc_sets *s, const fc_model *self, const char *compare, const char *posterior, char *err, size_t errsz);
void fc_sets_free(fc_sets *s);

/* the p-th quantile (0..1) of v[0..n-1] by linear interpolation; v is sorted in place */
double fc_sets_quantile(double *v, int n, double p);

#endif
