/* fc_opt.h: bound-constrained global and local minimisation through NLopt (the only file that includes
 * nlopt.h): controlled random search with local mutation (CRS2-LM, Kaelo & Ali 2006), seeded so
 * that a run is reproducible. */
#ifndef FC_OPT_H
#define FC_OPT_H

typedef double (*fc_opt_fn)(int n, const double *x, void *user);

/* minimise f over lo <= x <= hi from x (updated to the best point found) with at most maxeval
   evaluations; *fbest the value there. 0, or -1 (NLopt failed: message in err). */
int fc_opt_global(int n, const double *lo, const double *hi, double *x, fc_opt_fn f, void *user, int maxeval,
                  unsigned long seed, double *fbest, char *err, unsigned long errsz);

/* minimise f over lo <= x <= hi from x by NLopt's Sbplx (Rowan's subplex: Nelder-Mead on a
   sequence of subspaces; local, derivative-free, at ease with kinks and discontinuities), first
   steps step[i]; it stops when a step changes f by less than ftol_abs or after maxeval
   evaluations. x gets the best point, *fbest its value, *evals the evaluations, *why the
   reason ("ftol", "xtol", "maxeval", ...). Deterministic. 0, or -1 (message in err). */
int fc_opt_local(int n, const double *lo, const double *hi, const double *step, double *x, fc_opt_fn f, void *user,
                 int maxeval, double ftol_abs, double *fbest, int *evals, const char **why, char *err,
                 unsigned long errsz);

#endif
