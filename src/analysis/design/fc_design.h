/* fc_design.h: the exoskeleton design report. A sequence of postures, the
 * fingertip force each must deliver, a tendon scenario (tendons removed or weakened to a fraction
 * of their maximal force); per posture whether the finger alone can deliver the force (an LP over
 * the static definition, J^T f = M t + tau_off, tensions in their box), the margin or deficit, and
 * the smallest assistive joint torques at MCP, PIP and DIP (an LP with the assist torques as extra
 * variables, minimising their weighted sum of magnitudes, optional per-joint limits); across the
 * sequence the peak assist per joint and the reachable-path check: every posture and the
 * postures between them held as a free-finger steady state by the available tendons plus assist
 * (an LP against the joint springs), verified by solving the full model with those tensions and
 * torques. */
#ifndef FC_DESIGN_H
#define FC_DESIGN_H

#include <stddef.h>
#include <stdio.h>

#include "fc_keys.h"
#include "fc_rc.h"
#include "fc_forces.h"
#include "fc_sets.h"
#include "fc_io.h"

#define FC_DES_MAXP 16
#define FC_DES_MAXF 4

typedef struct fc_design_in {
  char name[64];
  char model[512];
  char out[512];
  double frac[FC_NT]; /* tendon scenario: fraction of the maximal force (1 all, 0 removed) */
  double w[3];        /* weights of |assist| at MCP, PIP, DIP */
  double lim[3];      /* |assist| limits, N mm (INFINITY: none) */
  int passive;        /* include the passive joint torques in the force LPs */
  int between;        /* postures checked between consecutive ones (path check) */
  int ab_held;        /* the exoskeleton's frame holds ab-ad (else the tendons must balance it) */
  int np;
  char pname[FC_DES_MAXP][128];
  double q[FC_DES_MAXP][FC_NJ]; /* rad */
  int nf[FC_DES_MAXP];
  double f[FC_DES_MAXP][FC_DES_MAXF][3]; /* required forces, base frame, N */
  char fdesc[FC_DES_MAXP][FC_DES_MAXF][64];
  int force;
} fc_design_in;

typedef struct {
  int alone_ok;     /* the finger alone delivers it */
  double capacity;  /* largest force along the required direction (N; 0 when none) */
  double margin;    /* capacity - required magnitude (negative: deficit) */
  int assist_ok;    /* feasible with assist within the limits */
  int ab_bound;     /* infeasible even with unlimited assist: the ab-ad equation */
  double assist[3]; /* MCP, PIP, DIP, N mm (+ flexes) */
  double t[FC_NT];  /* tensions of that solution */
  double ab_frame;  /* ab-ad torque left to the frame (ab held) or the residual within the resolution, N mm */
} fc_design_force;

typedef struct {
  fc_design_force fr[FC_DES_MAXP][FC_DES_MAXF];
  double need[FC_DES_MAXP][3]; /* per posture, the largest |assist| over its forces */
  int feasible[FC_DES_MAXP];   /* every force of the posture feasible with assist */
  double peak[3];              /* over every feasible force of the sequence */
  int ninfeasible;             /* forces that no assist within the limits makes feasible */
  int worst;                   /* posture with the largest weighted assist (or the first infeasible) */
  /* path: postures and the ones between */
  int npath;
  double pq[FC_DES_MAXP * 8][FC_NJ];
  int phold[FC_DES_MAXP * 8];    /* held (LP feasible) */
  double pa[FC_DES_MAXP * 8][3]; /* hold assist, N mm */
  double pdev[FC_DES_MAXP *
              8]; /* full model's posture from rest under those inputs: largest joint error, deg (NAN: not solved) */
  int path_ok;
  fc_tmap at[FC_DES_MAXP]; /* torque maps at each posture, with the scenario's tension box */
  int exact[FC_DES_MAXP];  /* the posture's LPs exact over the network's slack patterns (else the torque map's) */
  int npat[FC_DES_MAXP];   /* slack patterns the box reaches there */
} fc_design_out;

/* read a design file; with m NULL only its model's name (d->model), to open that model and read
   the file again with it (the postures and tendons are the model's) */
/* a design file's [design] keys (fc_keys.h) */
extern const fc_key fc_design_keys[];
int fc_design_load(const char *path, const fc_model *m_for_postures, fc_design_in *d, char *err, size_t errsz);
/* the smallest weighted assist for force f at a posture with torque map M, tau_off and Jacobian J:
   returns 0 feasible (assist and tensions filled), 1 infeasible, -1 error; lim may hold INFINITY.
   With lim all zero it is the finger-alone feasibility. The ab-ad equation holds within ab_tol
   (N mm; INFINITY when the exoskeleton's frame holds ab-ad). */
int fc_design_assist_lp(const double M[FC_NJ][FC_NT], const double tau_off[FC_NJ], const double J[3][FC_NJ],
                        const double f[3], const double tlo[FC_NT], const double thi[FC_NT], const double fmax[FC_NT],
                        const double w[3], const double lim[3], double ab_tol, double assist[3], double t[FC_NT]);
/* the resolution of the ab-ad equation: the torque the 1 mN floors of every tendon can make there */
double fc_design_ab_tol(const fc_model *m, const fc_tmap *tm);
int fc_design_run(const fc_model *m, const fc_design_in *d, fc_design_out *r, char *err, size_t errsz);
/* what the figures draw, computed (not written): the force sets with and without the peak
   assist at the worst posture (support points along FC_DES_ND directions in the x-y and x-z
   planes), and each posture's network under its first force's assisted tensions */
#define FC_DES_ND 72
typedef struct {
  int nwith[2], nwithout[2];
  double with[2][2 * FC_DES_ND], without[2][2 * FC_DES_ND]; /* (fx, fy) or (fx, fz) pairs, N */
  int tensed[FC_DES_MAXP];                                  /* net[k] under assisted tensions (else bare) */
  fc_netout net[FC_DES_MAXP];
} fc_design_figs;
int fc_design_figures(const fc_model *m, const fc_design_in *d, const fc_design_out *r, fc_design_figs *g, char *err,
                      size_t errsz);
/* the tables, figures and report from the results (writes only) */
struct fc_design_sets;
/* u (NULL for none): the same design on other parameter sets, for the report's first section */
int fc_design_write(const fc_model *m, const fc_design_in *d, const fc_design_out *r, const fc_design_figs *g,
                    const struct fc_design_sets *u, const fc_prov *pv, const char *dir, char *err, size_t errsz);

/* the same design on other parameter sets, side by side: the model's uncertainty in the answer.
   set 0 is the report's own model; the others (the shipped sets `human` and `human-fit` by default)
   are run with the same file. */
#define FC_DES_MAXSETS (FC_SETS_MAX + 1) /* the report's model and the sets of fc_sets */
typedef struct fc_design_sets {
  int n;               /* entries: the named sets first, then the posterior's draws */
  int ndraw;           /* of which draws (the last ndraw) */
  char posterior[512]; /* the fit folder the draws come from */
  char name[FC_DES_MAXSETS][64];
  unsigned long long checksum[FC_DES_MAXSETS];
  const fc_design_out *out[FC_DES_MAXSETS];
} fc_design_sets;
/* the conclusion's robustness in one sentence (assist needed at a joint or not; each force's
   margin sign) into buf: 1 when it holds across the sets, 0 when it does not */
int fc_design_sets_sentence(const fc_design_in *d, const fc_design_sets *u, char *buf, size_t n);
/* uncertainty.csv: output, model, value rows for every set, then the spread (min, max) over them */
int fc_design_sets_write(const fc_design_in *d, const fc_design_sets *u, const fc_prov *pv, const char *dir, char *err,
                         size_t errsz);

/* a design file run whole (fc_design_job.c): read with its model (model: another), computed on it and on the
   other parameter sets (compare, posterior: fc_sets_open's), written into out (NULL: outputs/design/NAME; the
   folder's name into dir) with its figures and report; the spread's sentence and the report's path on log
   (NULL: nothing). FC_RC_OK, or a status with err. */
fc_rc fc_design_job(const char *file, const char *model, const char *compare, const char *posterior, const char *out,
                    int force, const fc_prov *pv, FILE *log, char *dir, size_t dirsz, char *err, size_t errsz);

#endif
