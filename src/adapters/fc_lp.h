/* fc_lp.h: linear programs through GLPK (the only file that includes glpk.h).
 *   optimise c . x  subject to  rlo <= A x <= rhi (rows; rlo == rhi for an equality),
 *                               xlo <= x <= xhi. */
#ifndef FC_LP_H
#define FC_LP_H

typedef struct {
  int n, m;          /* variables, rows */
  const double *c;   /* n */
  const double *A;   /* m x n, row-major */
  const double *rlo, *rhi; /* m */
  const double *xlo, *xhi; /* n */
  int maximize;
} fc_lp;

enum { FC_LP_OPTIMAL = 0, FC_LP_INFEASIBLE = 1, FC_LP_UNBOUNDED = 2, FC_LP_ERROR = -1 };
/* x (n) and *obj at the optimum */
int fc_lp_solve(const fc_lp *p, double *x, double *obj);

/* free the calling thread's GLPK environment (GLPK keeps one per thread until freed): for a
   thread that ends while the program goes on (a server's worker); the next LP remakes it */
void fc_lp_thread_release(void);

#endif
