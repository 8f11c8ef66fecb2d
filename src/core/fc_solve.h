/* fc_solve.h: the steady-state solver of docs/model.md section 5. The steady state is the minimum of
 * the potential energy (fc_net.h) over the joint angles and node displacements, inside the range
 * of motion (a box plus the flexion-dependent ab-ad limit, a linear inequality), found by Newton's
 * method with the exact gradient and Hessian, an active set for the limits and a line search for
 * the kinks at slack. The minimum is the one the loading reaches: the inputs are ramped from the
 * run's initial state by adaptive continuation, each step's solution the next one's start. */
#ifndef FC_SOLVE_H
#define FC_SOLVE_H

#include "fc_net.h"

typedef enum {
  FC_CONVERGED = 0,
  FC_NOT_CONVERGED = -1, /* iteration cap reached without meeting the tolerances */
  FC_LINE_SEARCH = -2,   /* no descent found */
  FC_CONT_FAILED = -3    /* continuation could not follow the loading */
} fc_status;
const char *fc_solve_status_str(int status);

typedef struct {
  int status;
  int iterations;        /* Newton iterations, all continuation steps together */
  int steps;             /* continuation steps accepted */
  double residual_joint; /* largest joint-equation residual, N mm */
  double residual_node;  /* largest node-equation residual, N */
  int snap;              /* a jump between branches during the ramp */
  double snap_lambda;    /* where (fraction of the load) */
  int on_limit[FC_NJ];   /* -1 lower, +1 upper, 2 on the flexion-dependent ab-ad limit */
} fc_info;

typedef struct {
  double v[FC_MAXV];             /* q (rad), then node displacements (mm) */
  fc_netout net;                 /* tensions, moment arms, kinematics at v */
  double reaction[FC_NJ];        /* torque the lock or a limit applies to each joint, N mm */
  double f_base[3], f_dist[3];   /* force the finger exerts on the environment, N, measured */
  double m_base[3], m_dist[3];   /* weld: moment the finger exerts, N mm, about the tip */
  double ft_base[3], ft_dist[3]; /* tared: minus the unloaded state's force */
  double mt_base[3], mt_dist[3];
  double f0_base[3], m0_base[3]; /* the unloaded state's force and moment */
  double v0[FC_MAXV];            /* the unloaded state (the start of the loading, the tare) */
  fc_info info;
} fc_state;

/* the convergence tolerances at a drive: the set's tol_joint / tol_node plus the rounding floor
 * of the equations, taken from the stiffest terms actually in play (the contact spring over the
 * finger's length, the weld's rotational stiffness, the stiffest element over the lengths its
 * elongation is made of) and 1e-11 of the largest input tension. N mm and N. */
void fc_solve_tolerances(const fc_model *m, const fc_load *ld, const fc_drive *dr, double *tol_j, double *tol_n);

/* Newton at one fixed drive, from v (updated in place). fixed[i] != 0 holds variable i.
 * Returns the status; info gets iterations and residuals. */
int fc_solve_at(const fc_model *m, const fc_load *ld, const fc_drive *dr, const int *fixed, double *v, fc_info *info);

/* continuation from drive da (v holds its solution) to drive db, adaptive steps, each step's
 * solution the next one's start; a jump between branches is flagged in info */
int fc_solve_path(const fc_model *m, const fc_load *ld, const fc_drive *da, const fc_drive *db, const int *fixed,
                  double *v, fc_info *info);

/* the run: initial state at ld->q_ref, loading ramped to ld->in. locked != 0 holds q at q_ref
 * (the network alone is solved and reaction torques reported). */
int fc_solve(const fc_model *m, const fc_load *ld, int locked, fc_state *st);

/* warm start: Newton for the full load directly from a previous state's v (a path through
 * nearby loads); st->v holds the start on entry. */
int fc_solve_warm(const fc_model *m, const fc_load *ld, fc_state *st);

/* the implicit function theorem at a converged state v: with G[k][nv] the partial derivatives of
 * the energy gradient with respect to parameter k at fixed v (k < np), the state's derivatives
 * D[k][nv] = dv/dp_k solve [H A^T; A 0] [D_k; dmu] = [-G_k; 0] with H the exact Hessian on the free
 * variables and A the range-of-motion constraints active at v (a fixed variable has D = 0; a
 * joint on a limit stays on it). Valid where no element sits exactly at its slack length.
 * Returns 0, or -1 when the system is singular (a node whose elements are all slack). */
int fc_solve_state_sens(const fc_model *m, const fc_load *ld, const fc_drive *dr, const int *fixed, const double *v,
                        int np, const double *G, double *D);
/* the same on the network's evaluated form (its model, load and drive) */
int fc_solve_state_sens_nl(const fc_netlin *nl, const int *fixed, const double *v, int np, const double *G, double *D);

/* fill st->net, reactions and forces from st->v (and the tare from v0 when not NULL) */
void fc_solve_state_finish(const fc_model *m, const fc_load *ld, const fc_drive *dr, const int *fixed, const double *v0,
                           fc_state *st);

#endif
