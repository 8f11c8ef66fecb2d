/* fc_forces.h: feasible fingertip force sets at a posture ((docs/model.md section 7),
 * in the two definitions:
 *   compliant: the finger on a pin (or weld) through a stiff spring, joints free: the force is the
 *     steady state's, an affine function of the tensions near the posture (the tangent of the
 *     tared force at uniform 10 N); the tension box maps onto a zonotope; the full model at the
 *     box corners and at Sobol samples gives the true (nonlinear) set;
 *   static (Valero-Cuevas 1998): the posture held, J^T f = tau(t) with tau from the extensor
 *     network solved at the locked posture; since J^T is 4x3, tau must lie in its range: one
 *     equality on the tensions.
 * Both are an affine map f = F t + f0 of the tension box, with 0 or 1 equality rows E t = e. */
#ifndef FC_FORCES_H
#define FC_FORCES_H

#include "fc_hull.h"
#include "fc_sets.h"
#include "fc_static.h"
#include "fc_solve.h"
#include <stdio.h>
#include "fc_io.h"
#include "fc_json.h"

typedef struct {
  int nt;             /* the model's tendons (the columns past them are zero) */
  double F[3][FC_NT]; /* N per N, base frame */
  double f0[3];       /* N */
  int nE;             /* 0 or 1 */
  double E[FC_NT], e;
  double tlo[FC_NT], thi[FC_NT];
} fc_fmap;

typedef struct {
  double q[FC_NJ];               /* posture, rad */
  double tlo[FC_NT], thi[FC_NT]; /* tension bounds, N (a removed tendon: lo = hi = floor) */
  fc_contact_kind contact;       /* compliant mode: pin or weld */
  double k_env;
  int passive;  /* static mode: include the passive joint torques */
  double t_lin; /* tension of the linearisation point, N */
  int nsamples; /* nonlinear set: Sobol samples (0: corners only) */
  long seed;    /* shifts the Sobol samples (0: the plain sequence) */
  int threads;
  int have_target; /* least-effort tensions for this force (base frame, N) */
  double target[3];
  int linear_only;    /* skip the full model at the corners and samples (maps, designs) */
  int exact_static;   /* the whole static set exact even with linear_only (static maps) */
  int compliant_only; /* skip the static set (maps of the compliant set) */
  int static_only;    /* with linear_only: skip the compliant set (a call that asks for the torque map alone) */
  int no_exact;       /* skip the exact static strict maxima over the slack patterns (the tangent sets alone) */
  /* the static set's MCP ab-ad balance: 0 free (the tendons balance it exactly, the classical
     definition), 1 held (a brace or frame takes any ab-ad moment), 2 within ab_deg of the posture
     (the ab-ad joint spring takes up to K_ab ab_deg of imbalance) */
  int ab_mode;
  double ab_deg;
} fc_forces_opts;

/* the ab-ad moment (N mm) the static LPs let the tendons miss by under o's ab_mode (INFINITY held) */
double fc_forces_ab_tol(const fc_model *m, const fc_forces_opts *o);
/* parse "free", "held" or "tol:DEG" into o's ab_mode and ab_deg: 0, or -1 */
int fc_forces_ab_parse(const char *s, fc_forces_opts *o);

/* the LP figures every output shows, computed once per set */
typedef struct {
  int strict_ok[6];                     /* 0: the finger exerts no force strictly that way (above 1 mN) */
  double strict[6], strict_t[6][FC_NT]; /* palmar dorsal radial ulnar distal proximal (distal frame) */
  int support_ok[6];
  double support[6], support_t[6][FC_NT]; /* +x -x +y -y +z -z (base frame) */
} fc_forces_summary;

typedef struct {
  fc_fmap map;
  fc_hull hull;
  fc_forces_summary sum;
  int nverts;       /* polytope vertices before hulling */
  double *verts;    /* nverts x 3 forces, N */
  double *vtens;    /* nverts x 6 tensions, N */
  double check_dev; /* largest deviation of the map from the full model at its vertices (N) */
} fc_fset;

typedef struct {
  fc_forces_opts opt;
  fc_fset compliant, stat;
  double M[FC_NJ][FC_NT];  /* locked-network torque map, N mm per N */
  double tau_off[FC_NJ];   /* tau(t) = M t + tau_off (passive torques in it when asked), N mm */
  double J[3][FC_NJ];      /* tip Jacobian at the posture, mm/rad */
  double R[9];             /* distal frame at the posture */
  double q_reached[FC_NJ]; /* compliant: posture reached at the linearisation point */
  fc_state lin_state;      /* compliant: the contact steady state there (tensions for pictures) */
  fc_hull nonlinear;       /* hull of the full model's forces (corners + samples) */
  int n_nonlinear;
  double *nl_forces;     /* n_nonlinear x 3 */
  double lin_step_check; /* |G(h) - G(10 h)|, the finite-difference check of G (N/N) */
  int stat_undefined;    /* the static set does not exist here: J has rank 2 (a straight finger) */
  /* the static set's strict maxima made exact over the network's slack patterns (fc_static.h):
     the largest per-pattern LP optimum, its tensions and the pattern (slack elements) bounding it */
  int exact_npat; /* slack patterns the tension box reaches */
  int exact_ok[6];
  double exact[6], exact_t[6][FC_NT];
  char exact_slack[6][160];
  /* where a strict maximum does not exist: which balance fails and how to ask what is answerable */
  char exact_why[6][400];
  /* the whole static set exact (not in maps, which set linear_only): the hull of its maxima along
     exact_ndir directions, each the best over every slack pattern; stat_exact.verts / vtens are
     those support points and their tensions, exact_vpat their patterns, stat_exact.sum the
     strict and axis maxima, stat_exact.check_dev the largest gap between a support point and the
     network re-solved with its tensions (N). ss: the pattern search, kept for more LPs. */
  /* the headline (the exact static strict maxima) on other parameter sets, side by side: the
     model's uncertainty in the answer (set 0 is the analysis's own model); filled by the caller */
  int nsets, set_ndraw; /* the last set_ndraw of the nsets are a fit's posterior draws */
  char set_posterior[512];
  char set_name[FC_SETS_MAX + 1][64];
  int set_ok[FC_SETS_MAX + 1][6];
  double set_val[FC_SETS_MAX + 1][6];
  int have_exact_set;
  fc_fset stat_exact;
  unsigned *exact_vpat;
  int exact_ndir;
  fc_static_set ss;
} fc_forces;

/* the static definition's ingredients at a posture: tau(t) = M t + tau_off from the extensor
   network solved locked there (exact in the slack pattern of uniform t_lin), and the tip Jacobian */
typedef struct {
  double q[FC_NJ];
  double M[FC_NJ][FC_NT];        /* N mm per N */
  double tau_off[FC_NJ];         /* N mm (passive joint torques in it when asked) */
  double J[3][FC_NJ];            /* mm/rad */
  double R[9];                   /* distal frame */
  double tlo[FC_NT], thi[FC_NT]; /* the tension box it is used with, N */
} fc_tmap;
int fc_forces_torque_map(const fc_model *m, const double q[FC_NJ], double t_lin, int passive, fc_tmap *tm, char *err,
                         size_t errsz);

/* the tendons' joint torques with the network locked at q and tensions t as hanging weights (the
   network's own state): 0, or -1 when it does not converge */
int fc_forces_locked_torque(const fc_model *m, const double q[FC_NJ], const double t[FC_NT], double tau[FC_NJ]);

/* the static set's strict maximum along direction k alone, exact over the slack patterns (what
   fc_forces_run gives as exact[k], for one direction and without the rest of the analysis):
   0 with *val, 1 none (no force strictly along it: the finger can exert none there), -2 no static
   set (a straight finger), -1 error */
int fc_forces_exact_strict(const fc_model *m, const fc_forces_opts *o, int k, double *val);

/* the whole analysis at one posture; 0, or -1 with message */
int fc_forces_run(const fc_model *m, const fc_forces_opts *o, fc_forces *r, char *err, size_t errsz);
void fc_forces_free(fc_forces *r);
void fc_forces_opts_default(const fc_model *m, fc_forces_opts *o);
/* the compliant definition's steady state: the tip in contact at o->q, tensions t as hanging
   weights, joint springs resting at the posture; 0 or -1 (not converged) */
int fc_forces_contact_state(const fc_model *m, const fc_forces_opts *o, const double t[FC_NT], fc_state *st);

/* LPs over the tension box (GLPK); each returns 0 optimal, 1 infeasible, -1 error */
/* max d . f */
int fc_forces_fmap_support(const fc_fmap *fm, const double d[3], double *val, double t[FC_NT]);
/* max d . f with f parallel to d (u1 . f = u2 . f = 0); infeasible when the line misses the set,
   reaches it only on the other side of zero, or only below 1 mN */
int fc_forces_fmap_strict(const fc_fmap *fm, const double d[3], double *val, double t[FC_NT]);
/* tensions giving f = target with least effort: minimise sum t_i/Fmax_i (which = 0) or the
   largest t_i/Fmax_i (which = 1; *val that minimum, and t, of the tensions that reach it, the
   ones of least sum t_i/Fmax_i: the minimum alone leaves the others free below it) */
int fc_forces_fmap_min_effort(const fc_fmap *fm, const double target[3], const double fmax[FC_NT], int which,
                              double *val, double t[FC_NT]);
/* vertices of the image of the box (with the equality row, where the box's edges cross it) */
int fc_forces_fmap_vertices(const fc_fmap *fm, double **forces, double **tensions);

/* the static set's LPs, exact where the analysis has the whole set (have_exact_set), else over the
   torque map: max d . f (0 optimal, 1 infeasible, -1 error; *pattern -1 from the torque map) */
int fc_forces_static_support(const fc_model *m, const fc_forces *r, const double d[3], double *val, double t[FC_NT],
                             long *pattern);
int fc_forces_static_min_effort(const fc_model *m, const fc_forces *r, const double target[3], int which, double *val,
                                double t[FC_NT]);
/* the static set as shown: the exact one when computed, else the torque map's */
const fc_fset *fc_forces_static_shown(const fc_forces *r);
/* 1 where the static set exists at posture q: the fingertip Jacobian has rank 3 (J^T f = tau
   solvable for a general tau); 0 at a straight finger, whose Jacobian has rank 2 */
int fc_forces_static_exists(const fc_model *m, const double q[FC_NJ]);

/* the directions of the issue: 26 axis and diagonal directions, a Fibonacci sphere of n */
int fc_forces_directions(double (*d)[3], int n_fib);

/* writing a force-polytope analysis (tables, mesh, plots, JSON, report). */

/* the headline numbers on the terminal: the exact static strict maxima (or why none), each beside the
   compliant tangent's and its corner deviation, marked where that exceeds 10 % of the value */
void fc_forces_headline(FILE *f, const fc_model *m, const fc_forces *r);
void fc_forces_json(FILE *f, const fc_model *m, const fc_forces *r);
/* the same fields into an object the writer j has open */
void fc_forces_json_fields(fc_json *j, const fc_model *m, const fc_forces *r);
/* everything into dir (which must exist): compliant/, static/, summary.json, report.md */
int fc_forces_write(const fc_model *m, const fc_forces *r, const fc_prov *pv, const char *dir, const char *name,
                    char *err, size_t errsz);

#endif
