/* fc_lp.c: the GLPK adapter: builds the problem, runs the primal simplex (terminal output off, an
 * iteration limit, no presolve: GLPK's presolver loses digits, up to 1e-4 N in a static set's
 * support points, where the plain simplex keeps them to 1e-10; a problem it wanders in is retried
 * scaled with the dual simplex,
 * then in exact arithmetic), and maps GLPK's status onto fc_lp's. A kept problem (fc_lpk) is solved
 * again after its bounds change from the basis of its last solve, by the dual simplex (a change of
 * bounds leaves an optimal basis dual feasible; GLPK falls back to the primal where it is not): a
 * sequence of nearby problems (a search over assignments) takes a few simplex steps each instead of
 * a solve from scratch. */
#include "fc_lp.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#include <glpk.h>

static int silent(void *info, const char *s) {
  (void)info;
  (void)s;
  return 1;
}

/* GLPK's bound type for lo <= v <= hi (infinite ends: one-sided or free) */
static int bnd_type(double lo, double hi) {
  if (lo == hi) return GLP_FX;
  if (isinf(lo) && isinf(hi)) return GLP_FR;
  if (isinf(lo)) return GLP_UP;
  if (isinf(hi)) return GLP_LO;
  return GLP_DB;
}

static glp_prob *build(const fc_lp *p) {
  glp_term_hook(silent, NULL);
  glp_prob *lp = glp_create_prob();
  glp_set_obj_dir(lp, p->maximize ? GLP_MAX : GLP_MIN);
  glp_add_cols(lp, p->n);
  for (int j = 0; j < p->n; j++) {
    glp_set_col_bnds(lp, j + 1, bnd_type(p->xlo[j], p->xhi[j]), p->xlo[j], p->xhi[j]);
    glp_set_obj_coef(lp, j + 1, p->c[j]);
  }
  int nz = 0;
  int *ia = malloc(sizeof(int) * (size_t)(p->m * p->n + 1)), *ja = malloc(sizeof(int) * (size_t)(p->m * p->n + 1));
  double *ar = malloc(sizeof(double) * (size_t)(p->m * p->n + 1));
  if (!ia || !ja || !ar) {
    free(ia);
    free(ja);
    free(ar);
    glp_delete_prob(lp);
    return NULL;
  }
  if (p->m) glp_add_rows(lp, p->m);
  for (int i = 0; i < p->m; i++) {
    glp_set_row_bnds(lp, i + 1, bnd_type(p->rlo[i], p->rhi[i]), p->rlo[i], p->rhi[i]);
    for (int j = 0; j < p->n; j++)
      if (p->A[i * p->n + j] != 0) {
        nz++;
        ia[nz] = i + 1;
        ja[nz] = j + 1;
        ar[nz] = p->A[i * p->n + j];
      }
  }
  if (nz) glp_load_matrix(lp, nz, ia, ja, ar);
  free(ia);
  free(ja);
  free(ar);
  return lp;
}

/* the primal simplex (dual: the dual one, then the primal if it fails) from the problem's current
   basis; x (n) and *obj at the optimum. The dual simplex of a kept problem starts a few steps from
   the optimum: Dantzig's pricing there, whose set-up is nothing (the steepest edge's reference
   weights cost more to make than the steps they save; the same optima, 10 % fewer instructions in a
   population's maxima). floor (a maximisation's dual simplex, -HUGE_VAL for none): stop as soon as
   the dual objective, an upper bound of the optimum, is at or below it (FC_LP_CUTOFF) */
static int run(glp_prob *lp, int n, double *x, double *obj, int dual, double floor) {
  glp_term_hook(silent, NULL);
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  parm.it_lim = 50000;
  if (dual) {
    parm.meth = GLP_DUALP;
    parm.pricing = GLP_PT_STD;
    if (floor > -HUGE_VAL) parm.obj_ll = floor;
  }
  int r = glp_simplex(lp, &parm);
  if (r == GLP_EOBJLL) return FC_LP_CUTOFF;
  if (r == GLP_EITLIM || r == GLP_ESING || r == GLP_ECOND || r == GLP_EFAIL || r == GLP_EBADB) {
    /* a badly scaled or degenerate problem the primal simplex wanders in: scaled, from a fresh
       basis, by the dual simplex, then, if that fails too, in exact rational arithmetic */
    glp_scale_prob(lp, GLP_SF_AUTO);
    glp_adv_basis(lp, 0);
    parm.presolve = GLP_OFF;
    parm.meth = GLP_DUALP;
    parm.obj_ll = -DBL_MAX; /* to the optimum */
    r = glp_simplex(lp, &parm);
    if (r != 0 ||
        (glp_get_status(lp) != GLP_OPT && glp_get_status(lp) != GLP_NOFEAS && glp_get_status(lp) != GLP_UNBND)) {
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
    for (int j = 0; j < n; j++) x[j] = glp_get_col_prim(lp, j + 1);
  }
  return status;
}

static int lp_solve(const fc_lp *p, double *x, double *obj) {
  glp_prob *lp = build(p);
  if (!lp) return FC_LP_ERROR;
  int status = run(lp, p->n, x, obj, 0, -HUGE_VAL);
  glp_delete_prob(lp);
  return status;
}

/* GLPK keeps its state in an environment that is per thread when it is built re-entrant (thread
   local storage, the default since 4.61 where the compiler has it: glp_config("TLS") says so);
   every LP here is made, solved and deleted on one thread, so LPs then run on every thread at
   once. A GLPK built without it has one environment for the process: one LP at a time. */
static int reentrant_glpk(void) {
  static _Atomic int reentrant = -1;
  if (reentrant < 0) {
    int r0;
#pragma omp critical(fc_glpk)
    r0 = glp_config("TLS") != NULL;
    reentrant = r0;
  }
  return reentrant;
}

/* a GLPK call on a GLPK without thread-local environments: one at a time (any call may use the
   process's one environment) */
#define GLPK_SERIAL(stmt)                                                                                              \
  do {                                                                                                                 \
    if (reentrant_glpk()) {                                                                                            \
      stmt;                                                                                                            \
    } else {                                                                                                           \
      _Pragma("omp critical(fc_glpk)") { stmt; }                                                                       \
    }                                                                                                                  \
  } while (0)

int fc_lp_solve(const fc_lp *p, double *x, double *obj) {
  int r;
  GLPK_SERIAL(r = lp_solve(p, x, obj));
  return r;
}

void fc_lp_thread_release(void) { glp_free_env(); }

/* a kept problem: made, solved and freed on one thread (its GLPK environment's) */
struct fc_lpk {
  glp_prob *lp;
  int n;
};

fc_lpk *fc_lpk_new(const fc_lp *p) {
  fc_lpk *k = malloc(sizeof *k);
  if (!k) return NULL;
  k->n = p->n;
  GLPK_SERIAL(k->lp = build(p));
  if (!k->lp) {
    free(k);
    return NULL;
  }
  return k;
}

void fc_lpk_row_bounds(fc_lpk *k, int i, double lo, double hi) {
  GLPK_SERIAL(glp_set_row_bnds(k->lp, i + 1, bnd_type(lo, hi), lo, hi));
}
void fc_lpk_col_bounds(fc_lpk *k, int j, double lo, double hi) {
  GLPK_SERIAL(glp_set_col_bnds(k->lp, j + 1, bnd_type(lo, hi), lo, hi));
}

int fc_lpk_solve(fc_lpk *k, double *x, double *obj) { return fc_lpk_solve_above(k, -HUGE_VAL, x, obj); }

void fc_lpk_obj(fc_lpk *k, int j, double c) { GLPK_SERIAL(glp_set_obj_coef(k->lp, j + 1, c)); }

int fc_lpk_solve_primal(fc_lpk *k, double *x, double *obj) {
  int r;
  GLPK_SERIAL(r = run(k->lp, k->n, x, obj, 0, -HUGE_VAL));
  return r;
}

int fc_lpk_solve_above(fc_lpk *k, double floor, double *x, double *obj) {
  int r;
  GLPK_SERIAL(r = run(k->lp, k->n, x, obj, 1, floor));
  return r;
}

void fc_lpk_row_duals(fc_lpk *k, int m, double *y) {
  GLPK_SERIAL(for (int i = 0; i < m; i++) y[i] = glp_get_row_dual(k->lp, i + 1));
}

/* a nonbasic variable that is not fixed, with a reduced cost within tol of zero: the optimum may
   not be the only one (a dual degenerate basis) */
static int dual_degenerate(glp_prob *lp, double tol) {
  for (int i = 1; i <= glp_get_num_rows(lp); i++) {
    const int st = glp_get_row_stat(lp, i);
    if (st != GLP_BS && st != GLP_NS && !(fabs(glp_get_row_dual(lp, i)) > tol)) return 1;
  }
  for (int j = 1; j <= glp_get_num_cols(lp); j++) {
    const int st = glp_get_col_stat(lp, j);
    if (st != GLP_BS && st != GLP_NS && !(fabs(glp_get_col_dual(lp, j)) > tol)) return 1;
  }
  return 0;
}

int fc_lpk_unique(fc_lpk *k, double tol) {
  int r;
  GLPK_SERIAL(r = !dual_degenerate(k->lp, tol));
  return r;
}

void fc_lpk_free(fc_lpk *k) {
  if (!k) return;
  GLPK_SERIAL(glp_delete_prob(k->lp));
  free(k);
}
