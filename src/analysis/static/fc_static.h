/* fc_static.h: the static feasible force set made exact over the extensor network's slack
 * patterns. With the posture held at the reference, an element from a node has elongation
 * x_from - x_to and tension K max(., 0): the tensions are a piecewise-linear function of the
 * input tensions, linear on each slack pattern. For one pattern every condition is linear in
 * (t, x, T, f): node balance, T = K delta with delta >= 0 (taut) or T = 0 with delta <= 0
 * (slack), J^T f = sum_k r_k T_k. The set is the union over the patterns the tension box can
 * reach; a maximum over it is the largest of the per-pattern LP optima. The patterns are found by
 * a depth-first search that prunes with the relaxation T >= 0, T >= K delta of the undecided
 * elements; a node that bound propagation over its LP's rows proves infeasible (most of the
 * infeasible ones) needs no LP. */
#ifndef FC_STATIC_H
#define FC_STATIC_H

#include "fc_model.h"

#define FC_STATIC_MAXPAT 4096

typedef struct {
  double q[FC_NJ];
  double tlo[FC_NT], thi[FC_NT];
  int ni;          /* elements from a node (the ones that can go slack) */
  int el[FC_MAXE]; /* their indices */
  int npat;
  unsigned *pat;           /* feasible patterns: bit i set = internal element el[i] slack */
  int lps;                 /* LPs solved to find them */
  int proved;              /* the search's nodes proved infeasible by bound propagation, no LP */
  int lps_strict;          /* fc_static_prepare_strict: its six maxima's LPs over the patterns */
  int rank_ok;             /* J has rank 3 (the set exists) */
  double tau_extra[FC_NJ]; /* torques added to the tendons' (the passive joint torques), N mm */
  int torque_free;         /* during the search only: patterns reachable whatever the torque balance */
} fc_static_set;

/* the feasible patterns at a posture for a tension box: 0, -1 (out of memory or LP error), -2
   (J has rank 2: no static set at this posture) */
int fc_static_prepare(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT],
                      fc_static_set *s);
/* the same with torques added to the tendons' at every point (J^T f = tau(t) + tau_extra: the
   passive joint torques of the posture; tau_extra NULL for none). torque_free: keep every pattern
   the box reaches whatever the torque balance, for LPs that relax it (assist torques, an ab-ad
   tolerance) */
int fc_static_prepare_tau(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT],
                          const double tau_extra[FC_NJ], int torque_free, fc_static_set *s);
/* fc_static_prepare_tau's set (torque_free 0) and the six strict maxima along the distal axes
   (fc_kin_strict_direction's k: palmar, dorsal, radial, ulnar, distal, proximal) over it with
   ab_tol 0: fc_static_solve's answers with strict 1 (the same patterns chosen, the values to 1e-9
   of them, the tensions to 1e-6 N), from far fewer and smaller LPs. On each pattern the node
   displacements are linear in the tensions, so that its LP needs only the tensions and the
   force's three distal components; a pattern whose Lagrangian bound (from the duals of the
   direction's optima so far) cannot replace the direction's best is not solved; the best pattern's
   LP is then solved again on its own where its optimum may not be the only one (a reduced cost
   near zero). st[k] its status (0 optimal, 1 none above 1 mN); val, t and
   pattern where 0. The returns of fc_static_prepare. */
int fc_static_prepare_strict(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT],
                             const double tau_extra[FC_NJ], fc_static_set *s, double val[6], double t[6][FC_NT],
                             unsigned pattern[6], int st[6]);
/* part h (0 or 1) of fc_static_prepare_strict's six maxima, over a set made by
   fc_static_prepare_tau: val, t, pattern and st of the part's directions (bit k of
   FC_STATIC_PART0 or 1: direction k), the same as fc_static_prepare_strict's; *lps += its LPs. The
   two parts read s only, so that they can run on two threads at once: the distal maximum (whose
   bounds left out no pattern at 0/45/45/10 and at most one at four other postures) with the
   dorsal one, and the other four, as many LPs at 0/45/45/10 (29 and 29). 0, or -1 (an LP
   error) */
#define FC_STATIC_PART0 ((1u << 1) | (1u << 4))
#define FC_STATIC_PART1 ((1u << 0) | (1u << 2) | (1u << 3) | (1u << 5))
int fc_static_strict_part(const fc_model *m, const fc_static_set *s, int h, double val[6], double t[6][FC_NT],
                          unsigned pattern[6], int st[6], int *lps);
void fc_static_free(fc_static_set *s);

/* one LP family over the set, the best over the patterns: maximise d . f (strict: f parallel to
   d; d NULL: no force term), with f fixed at target when given, minus the effort (1: sum t/fmax,
   2: the largest t/fmax), minus sum_j w_j |a_j| for assist torques a at MCP, PIP, DIP (|a_j| <=
   lim_j) when assist, minus tie * sum t/fmax; the ab-ad balance within ab_tol (N mm, 0 exact).
   With effort 2 and zcap > 0: the largest t/fmax at most zcap, and minus sum t/fmax the objective
   (the least sum among a min-max optimum's tensions, zcap being that optimum).
   0 optimal (*val the objective; t, a, f, *pattern when not NULL), 1 infeasible, -1 error. */
typedef struct {
  const double *d;
  int strict;
  const double *target;
  int effort;
  int assist;
  double w[3], lim[3];
  double ab_tol;
  double tie;
  double zcap;
} fc_static_goal;
int fc_static_solve(const fc_model *m, const fc_static_set *s, const fc_static_goal *g, double *val, double t[FC_NT],
                    double a[3], double f[3], unsigned *pattern);

/* fc_static_solve's answer for one goal at a posture (fc_static_prepare_tau's with torque_free 0,
   then fc_static_solve) without the list of patterns: a branch and bound over the same search,
   whose LPs bound what is below them. Far fewer LPs where one goal is wanted at a posture; *lps
   (when not NULL) the LPs solved. The same returns as fc_static_solve, and -1 where the posture
   has no static set (J of rank 2) too. */
int fc_static_best(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT],
                   const double tau_extra[FC_NJ], const fc_static_goal *g, double *val, double t[FC_NT], double a[3],
                   double f[3], unsigned *pattern, int *lps);

/* tensions giving the fingertip force target (base frame) with the least effort over the set:
   which 0 minimises sum t_i/fmax_i, 1 the largest t_i/fmax_i. The largest ratio's minimum leaves
   the other tensions free below it: of those, t is the one with the least sum t_i/fmax_i (a second
   LP, the largest ratio held within 1e-9 of its minimum). 0 optimal (*val the effort), 1
   infeasible, -1 error. */
int fc_static_min_effort(const fc_model *m, const fc_static_set *s, const double target[3], int which, double *val,
                         double t[FC_NT], unsigned *pattern);

/* max d . f over the set; strict != 0 also asks f parallel to d. 0 optimal, 1 infeasible (for
   strict: no force along d above 1 mN), -1 error. t (tensions) and *pattern where the optimum
   lies (when not NULL), f the force (base frame, when not NULL). */
int fc_static_max(const fc_model *m, const fc_static_set *s, const double d[3], int strict, double *val,
                  double t[FC_NT], unsigned *pattern, double f[3]);

/* fc_static_max (not strict) along each of nd directions: val, t, pattern, f and the status st of
   direction k as fc_static_max gives them. Each pattern's LP is kept across the directions, only
   its objective changed, and solved again by the primal simplex from its last basis: a few steps
   each where fc_static_max walks its one LP through every pattern. 0, or -1 (an LP error) */
int fc_static_max_dirs(const fc_model *m, const fc_static_set *s, int nd, const double (*dirs)[3], double *val,
                       double (*t)[FC_NT], unsigned *pattern, double (*f)[3], int *st);

/* one call: the strict maximum in distal-frame direction k (palmar, dorsal, radial, ulnar,
   distal, proximal) at q over [tlo, thi] */
int fc_static_strict(const fc_model *m, const double q[FC_NJ], const double tlo[FC_NT], const double thi[FC_NT], int k,
                     double *val, double t[FC_NT], unsigned *pattern);

/* the names of the slack elements of a pattern, "EP3 ED3" (or "none") */
void fc_static_pattern_text(const fc_model *m, const fc_static_set *s, unsigned pattern, char *buf, size_t n);

#endif
