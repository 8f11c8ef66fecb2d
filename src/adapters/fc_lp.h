/* fc_lp.h: linear programs through GLPK (the only file that includes glpk.h).
 *   optimise c . x  subject to  rlo <= A x <= rhi (rows; rlo == rhi for an equality),
 *                               xlo <= x <= xhi. */
#ifndef FC_LP_H
#define FC_LP_H

typedef struct {
  int n, m;                /* variables, rows */
  const double *c;         /* n */
  const double *A;         /* m x n, row-major */
  const double *rlo, *rhi; /* m */
  const double *xlo, *xhi; /* n */
  int maximize;
} fc_lp;

enum { FC_LP_OPTIMAL = 0, FC_LP_INFEASIBLE = 1, FC_LP_UNBOUNDED = 2, FC_LP_CUTOFF = 3, FC_LP_ERROR = -1 };
/* x (n) and *obj at the optimum */
int fc_lp_solve(const fc_lp *p, double *x, double *obj);

/* a problem kept between solves: its row and column bounds changed (an infinite end: that side
   free), then solved again from the basis of its last solve, with fc_lp_solve's fallbacks. Made,
   solved and freed on one thread. NULL when out of memory. */
typedef struct fc_lpk fc_lpk;
fc_lpk *fc_lpk_new(const fc_lp *p);
void fc_lpk_row_bounds(fc_lpk *k, int i, double lo, double hi); /* row i, from 0 */
void fc_lpk_col_bounds(fc_lpk *k, int j, double lo, double hi);
int fc_lpk_solve(fc_lpk *k, double *x, double *obj);
/* the same for a maximisation, stopped as soon as its optimum is shown to be at most floor (the dual
   simplex's objective, an upper bound of it, at or below floor; an infeasible problem's too):
   FC_LP_CUTOFF then, x and *obj not set */
int fc_lpk_solve_above(fc_lpk *k, double floor, double *x, double *obj);
/* a kept problem's objective coefficient of column j changed; then solved by the primal simplex
   from its last basis (still primal feasible, where only the objective changed) */
void fc_lpk_obj(fc_lpk *k, int j, double c);
int fc_lpk_solve_primal(fc_lpk *k, double *x, double *obj);
/* the dual values of rows 0..m-1 at the last solve's optimum (GLPK's: the objective's rate of
   change with each row's value there) */
void fc_lpk_row_duals(fc_lpk *k, int m, double *y);
/* is the last solve's optimum the only one? 1 where every nonbasic variable that is not fixed has a
   reduced cost beyond tol (no other basis reaches the optimum: any solve of the problem ends at
   this point), 0 where one is within tol of zero */
int fc_lpk_unique(fc_lpk *k, double tol);
void fc_lpk_free(fc_lpk *k);

/* free the calling thread's GLPK environment (GLPK keeps one per thread until freed): for a
   thread that ends while the program goes on (a server's worker); the next LP remakes it */
void fc_lp_thread_release(void);

#endif
