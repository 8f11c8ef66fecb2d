/* fc_sobol.h: variance-based global sensitivity (Sobol indices) by Saltelli's sampling and
 * Jansen's estimators, with bootstrap confidence intervals.
 *
 * With A and B two N x k matrices of independent samples of the k inputs (rows of a 2k-dimensional
 * Sobol sequence, each mapped through its input's inverse distribution) and AB_i the matrix A with
 * column i taken from B, and f_A, f_B, f_AB_i the model's values on their rows:
 *   V    = the variance of f over the rows of A and B together;
 *   S_i  = (V - 1/(2N) sum_j (f_B,j - f_AB_i,j)^2) / V           first-order index (Jansen 1999)
 *   ST_i = 1/(2N) sum_j (f_A,j - f_AB_i,j)^2 / V                 total index (Jansen 1999)
 * (Saltelli et al. 2010, table 2). A row where any of the k + 2 values is missing (NAN: a solve
 * that did not converge) is left out of every sum. The intervals: the estimators recomputed on
 * rows resampled with replacement (seeded), their 2.5 and 97.5 percentiles. */
#ifndef FC_SOBOL_H
#define FC_SOBOL_H

/* the design: u (N (k + 2) x k, row-major) in [0,1): N rows of A, then N of B, then N of each AB_i;
   seed shifts the Sobol sequence (Cranley-Patterson, seed 0 none) */
void fc_saltelli_design(int n, int k, long seed, double *u);

typedef struct {
  int k, n_used;                 /* inputs; rows with every value */
  double var;                    /* V */
  double s1[32], s1_lo[32], s1_hi[32];
  double st[32], st_lo[32], st_hi[32];
} fc_sobol_result;

/* indices from the values f (N (k + 2), in the design's row order); nboot resamples (0: no
   intervals); 0, or -1 when fewer than 8 rows have every value or their variance is zero */
int fc_sobol_indices(int n, int k, const double *f, int nboot, long seed, fc_sobol_result *r);

#endif
