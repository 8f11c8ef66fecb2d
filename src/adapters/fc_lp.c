/* fc_lp.c: the GLPK adapter: builds the problem, runs the primal simplex (terminal output off, an
 * iteration limit, no presolve: GLPK's presolver loses digits, up to 1e-4 N in a static set's
 * support points, where the plain simplex keeps them to 1e-10; a problem it wanders in is retried scaled with the dual simplex,
 * then in exact arithmetic), and maps GLPK's status onto fc_lp's. */
#include "fc_lp.h"

#include <stdlib.h>

#include <glpk.h>

static int silent(void *info, const char *s) { (void)info; (void)s; return 1; }

static int lp_solve(const fc_lp *p, double *x, double *obj) {
  glp_term_hook(silent, NULL);
  glp_prob *lp = glp_create_prob();
  glp_set_obj_dir(lp, p->maximize ? GLP_MAX : GLP_MIN);
  glp_add_cols(lp, p->n);
  for (int j = 0; j < p->n; j++) {
    int type = p->xlo[j] == p->xhi[j] ? GLP_FX : GLP_DB;
    glp_set_col_bnds(lp, j + 1, type, p->xlo[j], p->xhi[j]);
    glp_set_obj_coef(lp, j + 1, p->c[j]);
  }
  int nz = 0;
  int *ia = malloc(sizeof(int) * (size_t)(p->m * p->n + 1)), *ja = malloc(sizeof(int) * (size_t)(p->m * p->n + 1));
  double *ar = malloc(sizeof(double) * (size_t)(p->m * p->n + 1));
  if (!ia || !ja || !ar) { free(ia); free(ja); free(ar); glp_delete_prob(lp); return FC_LP_ERROR; }
  if (p->m) glp_add_rows(lp, p->m);
  for (int i = 0; i < p->m; i++) {
    int type = p->rlo[i] == p->rhi[i] ? GLP_FX : GLP_DB;
    glp_set_row_bnds(lp, i + 1, type, p->rlo[i], p->rhi[i]);
    for (int j = 0; j < p->n; j++)
      if (p->A[i * p->n + j] != 0) { nz++; ia[nz] = i + 1; ja[nz] = j + 1; ar[nz] = p->A[i * p->n + j]; }
  }
  if (nz) glp_load_matrix(lp, nz, ia, ja, ar);
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  parm.it_lim = 50000;
  int r = glp_simplex(lp, &parm);
  if (r == GLP_EITLIM || r == GLP_ESING || r == GLP_ECOND || r == GLP_EFAIL) {
    /* a badly scaled or degenerate problem the primal simplex wanders in: scaled, from a fresh
       basis, by the dual simplex, then, if that fails too, in exact rational arithmetic */
    glp_scale_prob(lp, GLP_SF_AUTO);
    glp_adv_basis(lp, 0);
    parm.presolve = GLP_OFF;
    parm.meth = GLP_DUALP;
    r = glp_simplex(lp, &parm);
    if (r != 0 || (glp_get_status(lp) != GLP_OPT && glp_get_status(lp) != GLP_NOFEAS && glp_get_status(lp) != GLP_UNBND)) {
      glp_std_basis(lp);
      r = glp_exact(lp, &parm);
    }
  }
  int status;
  if (r == GLP_ENOPFS || r == GLP_ENODFS) status = r == GLP_ENOPFS ? FC_LP_INFEASIBLE : FC_LP_UNBOUNDED;
  else if (r != 0) status = FC_LP_ERROR;
  else {
    int s = glp_get_status(lp);
    if (s == GLP_OPT) status = FC_LP_OPTIMAL;
    else if (s == GLP_NOFEAS || s == GLP_INFEAS) status = FC_LP_INFEASIBLE;
    else if (s == GLP_UNBND) status = FC_LP_UNBOUNDED;
    else status = FC_LP_ERROR;
  }
  if (status == FC_LP_OPTIMAL) {
    *obj = glp_get_obj_val(lp);
    for (int j = 0; j < p->n; j++) x[j] = glp_get_col_prim(lp, j + 1);
  }
  free(ia); free(ja); free(ar);
  glp_delete_prob(lp);
  return status;
}

/* GLPK keeps its state in an environment that is per thread when it is built re-entrant (thread
   local storage, the default since 4.61 where the compiler has it: glp_config("TLS") says so);
   every LP here is made, solved and deleted on one thread, so LPs then run on every thread at
   once. A GLPK built without it has one environment for the process: one LP at a time. */
int fc_lp_solve(const fc_lp *p, double *x, double *obj) {
  static _Atomic int reentrant = -1;
  if (reentrant < 0) {
    int r0;
#pragma omp critical(fc_glpk)
    r0 = glp_config("TLS") != NULL;
    reentrant = r0;
  }
  if (reentrant) return lp_solve(p, x, obj);
  int r;
#pragma omp critical(fc_glpk)
  r = lp_solve(p, x, obj);
  return r;
}

void fc_lp_thread_release(void) { glp_free_env(); }
