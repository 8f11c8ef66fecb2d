/* fc_dense.h: Cholesky and LU factorisations of the solver's small dense systems (n up to a few
 * tens), inline. GSL's general routines do the same through its BLAS level-2 calls, whose
 * per-call overhead was a third of a steady-state solve at these sizes (perf, make bench); the
 * algorithms here are the textbook ones (Golub and Van Loan, algorithms 4.2.1 and 3.4.1), with the
 * same failure rules as GSL's: Cholesky fails on a pivot that is not positive, LU on a zero pivot. */
#ifndef FC_DENSE_H
#define FC_DENSE_H

#include <math.h>

/* A (n x n, row-major, symmetric) = L L^T in place: L below the diagonal, and on it the
   reciprocals 1 / L_jj (the solves multiply by them: a division's latency, on the solves'
   dependency chain, is several multiplications'); 0, or -1 when A is not positive definite */
static inline int fc_chol(double *A, int n) {
  for (int j = 0; j < n; j++) {
    double s = A[j * n + j];
    for (int k = 0; k < j; k++) s -= A[j * n + k] * A[j * n + k];
    if (!(s > 0)) return -1;
    const double inv = 1 / sqrt(s);
    A[j * n + j] = inv;
    for (int i = j + 1; i < n; i++) {
      double t = A[i * n + j];
      for (int k = 0; k < j; k++) t -= A[i * n + k] * A[j * n + k];
      A[i * n + j] = t * inv;
    }
  }
  return 0;
}

/* solve L L^T x = b in place (b becomes x) with fc_chol's factor */
static inline void fc_chol_solve(const double *L, int n, double *b) {
  for (int i = 0; i < n; i++) {
    double s = b[i];
    for (int k = 0; k < i; k++) s -= L[i * n + k] * b[k];
    b[i] = s * L[i * n + i];
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = b[i];
    for (int k = i + 1; k < n; k++) s -= L[k * n + i] * b[k];
    b[i] = s * L[i * n + i];
  }
}

/* P A = L U in place with partial pivoting (unit L below the diagonal, U on and above; perm[i] the
   row of A in row i); 0, or -1 on a zero pivot (singular) */
static inline int fc_lu(double *A, int n, int *perm) {
  for (int i = 0; i < n; i++) perm[i] = i;
  for (int j = 0; j < n; j++) {
    int p = j;
    double big = fabs(A[j * n + j]);
    for (int i = j + 1; i < n; i++) if (fabs(A[i * n + j]) > big) { big = fabs(A[i * n + j]); p = i; }
    if (big == 0) return -1;
    if (p != j) {
      for (int k = 0; k < n; k++) { double t = A[j * n + k]; A[j * n + k] = A[p * n + k]; A[p * n + k] = t; }
      int t = perm[j]; perm[j] = perm[p]; perm[p] = t;
    }
    const double inv = 1 / A[j * n + j];
    for (int i = j + 1; i < n; i++) {
      double l = A[i * n + j] * inv;
      A[i * n + j] = l;
      if (l != 0)
        for (int k = j + 1; k < n; k++) A[i * n + k] -= l * A[j * n + k];
    }
  }
  return 0;
}

/* x from P A x = b with fc_lu's factors */
static inline void fc_lu_solve(const double *LU, int n, const int *perm, const double *b, double *x) {
  for (int i = 0; i < n; i++) {
    double s = b[perm[i]];
    for (int k = 0; k < i; k++) s -= LU[i * n + k] * x[k];
    x[i] = s;
  }
  for (int i = n - 1; i >= 0; i--) {
    double s = x[i];
    for (int k = i + 1; k < n; k++) s -= LU[i * n + k] * x[k];
    x[i] = s / LU[i * n + i];
  }
}

#endif
