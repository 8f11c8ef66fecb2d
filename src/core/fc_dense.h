/* fc_dense.h: Cholesky and LU factorisations of the solver's small dense systems (n up to a few
 * tens), inline. GSL's general routines do the same through its BLAS level-2 calls, whose
 * per-call overhead was a third of a steady-state solve at these sizes (perf, make bench); the
 * algorithms here are the textbook ones (Golub and Van Loan, algorithms 4.2.1 and 3.4.1), with the
 * same failure rules as GSL's: Cholesky fails on a pivot that is not positive, LU on a zero pivot. */
#ifndef FC_DENSE_H
#define FC_DENSE_H

#include <math.h>

/* the file is macro bodies and their instances, aligned by hand: clang-format would reflow the
   instances differently on each pass */
/* clang-format off */

/* the bodies' loops unrolled where their size is a constant (the instances below); the dispatchers'
   fallbacks, whose size is known at run time only, are compiled after FC_UNROLL is made empty */
#define FC_UNROLL _Pragma("GCC unroll 16")

/* The Cholesky factorisation and its solves are written once, as bodies over a size N, and
   instantiated for every size up to 12 with N a constant (larger sizes take the body with n): the
   compiler unrolls the short loops completely (their trip counts of 0 to 9 cost more in loop
   control than in arithmetic). The operations and their order are the same at every size, so the
   results are the same bits as the general loop's. */

/* A (n x n, row-major, symmetric) = L L^T in place: L below the diagonal, and on it the
   reciprocals 1 / L_jj (the solves multiply by them: a division's latency, on the solves'
   dependency chain, is several multiplications'); 0, or -1 when A is not positive definite */
#define FC_CHOL_BODY(N)                                                          \
  FC_UNROLL for (int j = 0; j < (N); j++) {                       \
    double s = A[j * (N) + j];                                                   \
    FC_UNROLL for (int k = 0; k < j; k++) s -= A[j * (N) + k] * A[j * (N) + k]; \
    if (!(s > 0)) return -1;                                                     \
    const double inv = 1 / sqrt(s);                                              \
    A[j * (N) + j] = inv;                                                        \
    FC_UNROLL for (int i = j + 1; i < (N); i++) {                 \
      double t = A[i * (N) + j];                                                 \
      FC_UNROLL for (int k = 0; k < j; k++) t -= A[i * (N) + k] * A[j * (N) + k]; \
      A[i * (N) + j] = t * inv;                                                  \
    }                                                                            \
  }                                                                              \
  return 0;

/* A = L D L^T in place, the square-root-free form (Golub and Van Loan, algorithm 4.1.2): L, unit
   lower triangular, below the diagonal, and on it the reciprocals 1 / D_jj; 0, or -1 when A is not
   positive definite (a pivot that is not positive). A column's critical path holds one division
   where fc_chol's holds a square root and a division: at the solver's sizes the factorisation is
   that path. DD: a scratch of N doubles. */
#define FC_LDL_BODY(N, DD)                                                       \
  FC_UNROLL for (int j = 0; j < (N); j++) {                       \
    double w_[FC_LDL_MAXN]; /* L_jk D_k */                                       \
    double s = A[j * (N) + j];                                                   \
    FC_UNROLL for (int k = 0; k < j; k++) { w_[k] = A[j * (N) + k] * DD[k]; s -= A[j * (N) + k] * w_[k]; } \
    if (!(s > 0)) return -1;                                                     \
    DD[j] = s;                                                                   \
    const double inv = 1 / s;                                                    \
    A[j * (N) + j] = inv;                                                        \
    FC_UNROLL for (int i = j + 1; i < (N); i++) {                 \
      double t = A[i * (N) + j];                                                 \
      FC_UNROLL for (int k = 0; k < j; k++) t -= A[i * (N) + k] * w_[k]; \
      A[i * (N) + j] = t * inv;                                                  \
    }                                                                            \
  }                                                                              \
  return 0;
#define FC_LDL_MAXN 16
/* L y = b and L^T x = y in place with fc_ldl's unit factor (D^-1, on its diagonal, is applied
   between them by the caller) */
#define FC_LDL_FWD_BODY(N)                                                       \
  FC_UNROLL for (int i = 0; i < (N); i++) {                       \
    double s = b[i];                                                             \
    FC_UNROLL for (int k = 0; k < i; k++) s -= L[i * (N) + k] * b[k]; \
    b[i] = s;                                                                    \
  }
#define FC_LDL_BWD_BODY(N)                                                       \
  FC_UNROLL for (int i = (N) - 1; i >= 0; i--) {                  \
    double s = b[i];                                                             \
    FC_UNROLL for (int k = i + 1; k < (N); k++) s -= L[k * (N) + i] * b[k]; \
    b[i] = s;                                                                    \
  }

/* solve L y = b in place (b becomes y), then L^T x = y: the two halves of L L^T x = b with
   fc_chol's factor */
#define FC_CHOL_FWD_BODY(N)                                                      \
  FC_UNROLL for (int i = 0; i < (N); i++) {                       \
    double s = b[i];                                                             \
    FC_UNROLL for (int k = 0; k < i; k++) s -= L[i * (N) + k] * b[k]; \
    b[i] = s * L[i * (N) + i];                                                   \
  }
#define FC_CHOL_BWD_BODY(N)                                                      \
  FC_UNROLL for (int i = (N) - 1; i >= 0; i--) {                  \
    double s = b[i];                                                             \
    FC_UNROLL for (int k = i + 1; k < (N); k++) s -= L[k * (N) + i] * b[k]; \
    b[i] = s * L[i * (N) + i];                                                   \
  }

#define FC_DENSE_SIZED(N)                                                                        \
  static inline int fc_chol_##N(double *A) { FC_CHOL_BODY(N) }                                  \
  static inline void fc_chol_fwd_##N(const double *L, double *b) { FC_CHOL_FWD_BODY(N) }         \
  static inline void fc_chol_bwd_##N(const double *L, double *b) { FC_CHOL_BWD_BODY(N) }         \
  static inline int fc_ldl_##N(double *A) { double dd[N]; FC_LDL_BODY(N, dd) }                  \
  static inline void fc_ldl_fwd_##N(const double *L, double *b) { FC_LDL_FWD_BODY(N) }           \
  static inline void fc_ldl_bwd_##N(const double *L, double *b) { FC_LDL_BWD_BODY(N) }
FC_DENSE_SIZED(1) FC_DENSE_SIZED(2) FC_DENSE_SIZED(3) FC_DENSE_SIZED(4) FC_DENSE_SIZED(5) FC_DENSE_SIZED(6)
FC_DENSE_SIZED(7) FC_DENSE_SIZED(8) FC_DENSE_SIZED(9) FC_DENSE_SIZED(10) FC_DENSE_SIZED(11) FC_DENSE_SIZED(12)

#undef FC_UNROLL
#define FC_UNROLL

/* a factorisation dispatched to its size's instance, else DEFAULT (the body with n) */
#define FC_FACTOR(NAME, DEFAULT)                                                                 \
  static inline int fc_##NAME(double *A, int n) {                                                \
    switch (n) {                                                                                 \
    case 1: return fc_##NAME##_1(A); case 2: return fc_##NAME##_2(A); case 3: return fc_##NAME##_3(A); \
    case 4: return fc_##NAME##_4(A); case 5: return fc_##NAME##_5(A); case 6: return fc_##NAME##_6(A); \
    case 7: return fc_##NAME##_7(A); case 8: return fc_##NAME##_8(A); case 9: return fc_##NAME##_9(A); \
    case 10: return fc_##NAME##_10(A); case 11: return fc_##NAME##_11(A); case 12: return fc_##NAME##_12(A); \
    default: { DEFAULT }                                                                         \
    }                                                                                            \
  }
FC_FACTOR(chol, FC_CHOL_BODY(n))
/* (n up to FC_LDL_MAXN: a larger n fails) */
FC_FACTOR(ldl, if (n > FC_LDL_MAXN) return -1; double dd[FC_LDL_MAXN]; FC_LDL_BODY(n, dd))

/* the halves of a solve with fc_chol's factor, fc_chol_fwd (L y = b) and fc_chol_bwd (L^T x = y),
   and with fc_ldl's (fc_ldl_fwd, fc_ldl_bwd: unit L), in place, each dispatched to its size's
   instance */
#define FC_SOLVE_HALF(NAME, BODY)                                                                 \
  static inline void fc_##NAME(const double *L, int n, double *b) {                        \
    switch (n) {                                                                                 \
    case 1: fc_##NAME##_1(L, b); return; case 2: fc_##NAME##_2(L, b); return;         \
    case 3: fc_##NAME##_3(L, b); return; case 4: fc_##NAME##_4(L, b); return;         \
    case 5: fc_##NAME##_5(L, b); return; case 6: fc_##NAME##_6(L, b); return;         \
    case 7: fc_##NAME##_7(L, b); return; case 8: fc_##NAME##_8(L, b); return;         \
    case 9: fc_##NAME##_9(L, b); return; case 10: fc_##NAME##_10(L, b); return;       \
    case 11: fc_##NAME##_11(L, b); return; case 12: fc_##NAME##_12(L, b); return;     \
    default: { BODY(n) }                                                                         \
    }                                                                                            \
  }
FC_SOLVE_HALF(chol_fwd, FC_CHOL_FWD_BODY)
FC_SOLVE_HALF(chol_bwd, FC_CHOL_BWD_BODY)
FC_SOLVE_HALF(ldl_fwd, FC_LDL_FWD_BODY)
FC_SOLVE_HALF(ldl_bwd, FC_LDL_BWD_BODY)

/* solve L L^T x = b in place (b becomes x) */
static inline void fc_chol_solve(const double *L, int n, double *b) {
  fc_chol_fwd(L, n, b);
  fc_chol_bwd(L, n, b);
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

#undef FC_UNROLL

/* clang-format on */

#endif
