/* fc_sample.h: quasi-random samples (Sobol points), and variance-based global sensitivity (Sobol
 * indices) by Saltelli's sampling, Saltelli's first-order and Jansen's total estimator, with
 * bootstrap confidence intervals.
 *
 * With A and B two N x k matrices of independent samples of the k inputs (rows of a 2k-dimensional
 * Sobol sequence, each mapped through its input's inverse distribution) and AB_i the matrix A with
 * column i taken from B, and f_A, f_B, f_AB_i the model's values on their rows:
 *   V    = the variance of f over the rows of A and B together;
 *   S_i  = 1/N sum_j (f_B,j - mean) (f_AB_i,j - f_A,j) / V         first-order index (Saltelli 2010)
 *   ST_i = 1/(2N) sum_j (f_A,j - f_AB_i,j)^2 / V                 total index (Jansen 1999)
 * (Saltelli et al. 2010, table 2; the pair SALib uses; mean: of f on A and B). The
 * first-order index of an input the output does not depend on is 0 exactly (f_AB_i = f_A), where
 * Jansen's first-order form, V - 1/(2N) sum (f_B - f_AB_i)^2, compares f_B with f_A and gives
 * every such input the same nonzero noise. A row where any of the k + 2 values is missing (NAN: a solve
 * that did not converge) is left out of every sum. The intervals: the estimators recomputed on
 * rows resampled with replacement (seeded), their 2.5 and 97.5 percentiles. */
#ifndef FC_SAMPLE_H
#define FC_SAMPLE_H

/* n Sobol points in [0,1)^dim (row-major into u), shifted modulo 1 by a random vector drawn
   from the seed (Cranley-Patterson); seed 0 is the plain sequence */
void fc_sample_sobol_points(int n, int dim, long seed, double *u);

/* the design's base points: n rows of a 2k-dimensional Sobol sequence (A's k columns, then B's),
   ab (n x 2k); seed shifts the sequence (Cranley-Patterson, seed 0 none) */
void fc_sample_saltelli_points(int n, int k, long seed, double *ab);
/* row r of the design (A, B, AB_1 .. AB_k, n rows each) from the base points: u[k] */
void fc_sample_saltelli_row(int n, int k, const double *ab, long r, double *u);

/* the design: u (N (k + 2) x k, row-major) in [0,1): N rows of A, then N of B, then N of each AB_i;
   seed shifts the Sobol sequence (Cranley-Patterson, seed 0 none) */
void fc_sample_saltelli_design(int n, int k, long seed, double *u);

typedef struct {
  int k, n_used; /* inputs; rows with every value */
  double var;    /* V */
  double s1[32], s1_lo[32], s1_hi[32];
  double st[32], st_lo[32], st_hi[32];
} fc_sobol_result;

/* indices from the values f (N (k + 2), in the design's row order); nboot resamples (0: no
   intervals); 0, or -1 when fewer than 8 rows have every value or their variance is zero */
int fc_sample_sobol_indices(int n, int k, const double *f, int nboot, long seed, fc_sobol_result *r);

/* Morris screening (Morris 1991; mu* of Campolongo et al. 2007): r trajectories of k + 1 points,
 * each point one input's step away from the one before, every input stepped once per trajectory.
 * The elementary effect of input i on trajectory t is (f after its step - f before) / step; mu* is
 * the mean of their magnitudes (the input's importance), mu their mean, sigma their standard
 * deviation (interactions and non-linearity). A trajectory whose two values around a step are
 * missing (NAN) leaves that effect out. */
typedef struct {
  int k;
  int used[32]; /* effects that went into each input's figures */
  double mu_star[32], mu[32], sigma[32];
} fc_morris_result;

/* f: r (k + 1) values, trajectory by trajectory; order[t k + q]: the input stepped at move q + 1
   of trajectory t; step[t k + i]: that step of input i (signed, in the units the effects are per).
   0, or -1 when no input has two effects */
int fc_sample_morris_effects(int r, int k, const double *f, const int *order, const double *step,
                             fc_morris_result *out);

#endif
