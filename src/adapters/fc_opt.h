/* fc_opt.h: bound-constrained global minimisation through NLopt (the only file that includes
 * nlopt.h): controlled random search with local mutation (CRS2-LM, Kaelo & Ali 2006), seeded so
 * that a run is reproducible. */
#ifndef FC_OPT_H
#define FC_OPT_H

typedef double (*fc_opt_fn)(int n, const double *x, void *user);

/* minimise f over lo <= x <= hi from x (updated to the best point found) with at most maxeval
   evaluations; *fbest the value there. 0, or -1 (NLopt failed: message in err). */
int fc_opt_global(int n, const double *lo, const double *hi, double *x, fc_opt_fn f, void *user, int maxeval,
                  unsigned long seed, double *fbest, char *err, unsigned long errsz);

#endif
