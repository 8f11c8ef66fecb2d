/* fc_fit.h: calibration. A fit file names a base model, measurement files, the free parameters
 * (bounds and priors), per-file weights, a cross-validation scheme and a seed; the fit minimises
 *   S(p) = sum_rows w_set ((pred_i(p) - y_i) / sd_i)^2 + sum_params ((p_k - mu_k) / s_k)^2
 * over the box of bounds: a seeded global phase (NLopt's CRS2 with local mutation), then a local
 * Gauss-Newton / Levenberg-Marquardt phase (GSL's nonlinear least squares), the covariance from
 * the Jacobian at the optimum, and the cross-validated error (each fold refitted without its rows).
 * Compute only: fc_fit_io writes the files. */
#ifndef FC_FIT_H
#define FC_FIT_H

#include <stddef.h>
#include <stdint.h>

#include "fc_keys.h"
#include "fc_rc.h"
#include "fc_net.h"
#include <stdio.h>
#include "fc_io.h"

typedef struct fc_sens_ws fc_sens_ws;

/* ------------------------------------------------------------------ free parameters */

typedef enum {
  FC_P_ELEM_K = 0,  /* element stiffness, N/mm */
  FC_P_CROSS0,      /* a crossing's first coefficient (const r, linear b, pulley d, brook d), mm */
  FC_P_CROSS1,      /* its second (linear h, pulley a, brook y), mm */
  FC_P_CROSS_SCALE, /* a multiplier of the crossing's moment arm at every angle (any form) */
  FC_P_JOINT_K,     /* joint stiffness, N mm/rad */
  FC_P_JOINT_REST,  /* joint rest angle (the value in deg) */
  FC_P_ARM_RATIO,   /* ELEMENT.JOINT.per_JOINT2: the element's arm at JOINT over its arm at JOINT2 (each at the rest
                       angle; idx JOINT2), set by scaling the JOINT crossing after every other parameter */
  FC_P_JOINT_PAS,   /* a coefficient of the joint's double-exponential passive moment (idx 0..5: A N mm, B 1/rad,
                       qa deg, C N mm, D 1/rad, qb deg) */
  FC_P_FMAX,        /* tendon maximal force, N */
  FC_P_SEGMENT,     /* segment length, mm */
  FC_P_KENV,        /* contact stiffness, N/mm */
  FC_P_KROT,        /* weld rotational stiffness, N mm/rad */
  FC_P_GROUP        /* a multiplier of several of the above (base 1) */
} fc_pkind;

#define FC_FIT_MAXP 32
#define FC_GROUP_MAX 16

typedef struct {
  char name[64]; /* as the user writes it: "P.mcp", "EP3.K", "joint.pip.K", "group.bands" */
  fc_pkind kind;
  int el, joint, idx; /* element, joint, tendon or segment index, as the kind needs */
  int nmem;           /* group: member parameters (kinds other than group) */
  char mem_name[FC_GROUP_MAX][64];
  fc_pkind mem_kind[FC_GROUP_MAX];
  int mem_el[FC_GROUP_MAX], mem_joint[FC_GROUP_MAX], mem_idx[FC_GROUP_MAX];
  double base;   /* value in the base model (1 for multipliers) */
  double lo, hi; /* bounds */
  int has_prior;
  double mu, sd; /* prior */
  int line;      /* where the fit file declares it */
} fc_fitpar;

/* an element's moment arm at joint j over its arm at joint j2, each at the joint's rest angle (NAN
   where the second is 0) */
double fc_fit_par_arm_ratio(const fc_model *m, int el, int j, int j2);
/* resolve a parameter name against a model: fills kind, indices and base; 0, or -1 with a
   message saying what names are possible */
int fc_fit_par_resolve(const fc_model *m, const char *name, fc_fitpar *p, char *err, size_t errsz);
/* the model with parameter values p[np] applied to a copy of base (direct values first, then
   multipliers); dst is finished (validated). 0, or -1 with message. dst must be freed. */
int fc_fit_par_apply(const fc_model *base, const fc_fitpar *par, int np, const double *p, fc_model *dst, char *err,
                     size_t errsz);
/* the same for a population's member: its checksum is not computed (fc_model_finish_member) */
int fc_fit_par_member(const fc_model *base, const fc_fitpar *par, int np, const double *p, fc_model *dst, char *err,
                      size_t errsz);

/* ------------------------------------------------------------------ measurements */

typedef enum {
  FC_DK_TIPFORCE = 0, /* fingertip force vector under a loading at a posture, in a data frame */
  FC_DK_ANGLES,       /* joint angles (changes) reached by a free finger under a loading */
  FC_DK_TENSION,      /* element or slip tensions (or their ratio) under a locked loading */
  FC_DK_MAXFORCE,     /* maximal strict-direction force at a posture */
  FC_DK_EXCURSION,    /* a tendon's excursion over a joint motion */
  FC_DK_SHARED        /* a tendon's tension per newton of fingertip force when every available tendon shares a
                         strict-direction force with least effort (static set, posture held) */
} fc_dkind;
#define FC_NDKIND 6
extern const char *const fc_fit_dkind_name[FC_NDKIND];

/* cv = sets: each data set a fold (a prediction of a kind of measurement none of the others is) */
#define FC_CV_SETS (-1)

#define FC_ROW_MAXV 4
typedef struct {
  int set;            /* index of its data set */
  int line;           /* line in the CSV */
  char label[48];     /* "FDP 3 kg", "palmar", ... */
  int group;          /* cross-validation group (a condition) */
  double q[FC_NJ];    /* posture (tipforce, tension, maxforce) or start posture (angles, excursion), rad */
  double q_to[FC_NJ]; /* excursion: end posture, rad */
  fc_input in[FC_NT]; /* the loading */
  int nv;             /* values in this row */
  double y[FC_ROW_MAXV], sd[FC_ROW_MAXV];
  char vname[FC_ROW_MAXV][24]; /* "X_N", "mcp_extension_deg", ... */
  double vsign[FC_ROW_MAXV];   /* angles: +1 flexion column, -1 extension column */
  int vjoint[FC_ROW_MAXV];     /* angles: the joint of each value */
  int dir;           /* maxforce, shared: strict direction 0..5 (palmar dorsal radial ulnar distal proximal) */
  int tendon;        /* excursion, shared: the tendon */
  double force;      /* shared: the fingertip force's magnitude, N */
  char quantity[32]; /* tension: an element name, "proximal", "terminal" or "A/B" */
} fc_fitrow;

typedef struct {
  char name[48];
  char file[512];
  uint64_t checksum; /* FNV-1a of the file's bytes */
  fc_dkind kind;
  double weight;
  fc_contact_kind contact;
  double frame[9]; /* data vector = frame * base-frame vector (a rotation, row-major) */
  char frame_text[64];
  int static_def;     /* maxforce: 1 static (posture held), 0 compliant */
  int without[FC_NT]; /* maxforce, shared: tendons held at the floor */
  int effort;         /* shared: 0 least sum t/fmax, 1 least largest t/fmax */
  int line;           /* where the fit file declares it */
  int test;           /* use = test: never fitted, predicted by the fitted model (an external test set) */
  int use_line;       /* the line of its use key (0: none) */
} fc_fitset;

/* ------------------------------------------------------------------ the fit */

typedef struct {
  char name[64];
  char path[512];    /* the fit file */
  uint64_t checksum; /* of the fit file */
  char model[512];   /* base model (built-in name or file) */
  long seed;
  int global_evals; /* evaluations of the global phase (0: local only) */
  int local_iters;  /* iterations of the local phase */
  int polish_evals; /* evaluations of the derivative-free polish after it (0: none) */
  int cv_kfold;     /* 0: leave one condition out; K: K folds over the conditions; FC_CV_SETS: leave one data set out */
  int cv_line;      /* the fit file's line of cv (0: not given) */
  double prior_spread; /* default prior sd, a fraction of |base| */
  int npar;
  fc_fitpar par[FC_FIT_MAXP];
  int nset;
  fc_fitset set[8];
  int nrow;
  fc_fitrow *row; /* malloc'd */
  int threads;
  int quick;    /* reduced effort (tests) */
  int progress; /* a progress bar over the fit and its folds (on a terminal) */
  /* the next experiment (fit --propose): [propose] postures, the largest tendon load, loadings
     scored per posture, contact, and parameter samples drawn from the fitted covariance */
  int nprop_post;
  double prop_q[16][FC_NJ];
  char prop_post[16][48];
  double prop_max_N;
  int prop_samples;
  int prop_contact; /* -1: the first tipforce set's, else weld */
  int prop_models;
  int prop_single; /* single-tendon loads only, at round weights (1, 2, 5, 10, 20, 50, 100, 200 N): what a lab hangs */
} fc_fitspec;

/* read a fit file and its data files, open its base model (or model, when not NULL) into m and
   resolve every name against it: 0, or -1 with "file:line: field: message" (m is then not open) */
int fc_fit_load_all(const char *path, const char *model, fc_fitspec *s, fc_model *m, char *err, size_t errsz);
void fc_fit_spec_free(fc_fitspec *s);

/* predictions of every row for the model m: pred[nv per row, packed in row order]; ok[r] = 0
   where a solve did not converge or a maximum is infeasible. Returns the count of failures. */
int fc_fit_predict(const fc_model *m, const fc_fitspec *s, double *pred, int *ok);
/* rows whose prediction is a steady state (tipforce, angles, tension) have derivatives by the
   implicit function theorem: fc_fit_predict_grad gives row's values out[nv] and d[nv x np]
   (per unit of each free parameter at the values p the model m was made with; ws a workspace of
   m from fc_sens_alloc, one per thread). 0, 1 (no
   derivative there: a singular equilibrium or another kind), -1 (no steady state). */
int fc_fit_row_has_grad(const fc_fitspec *s, int row);
int fc_fit_predict_grad(const fc_model *m, fc_sens_ws *ws, const fc_fitspec *s, int row, const double *p, double *out,
                        double *d);
/* the Jacobian of the scaled residuals (data values, then one prior row per parameter) at p:
   ift != 0 takes the steady-state rows' derivatives from fc_fit_predict_grad and central
   differences for the rest (LP maxima, excursions); ift == 0 central differences for all */
int fc_fit_jacobian(const fc_model *base, const fc_fitspec *s, const double *p, int ift, double *J);
/* number of residual values (data only) */
int fc_fit_nvalues(const fc_fitspec *s);

typedef struct {
  int np, nv;
  double p0[FC_FIT_MAXP];      /* start (base values) */
  double p[FC_FIT_MAXP];       /* fitted */
  double se[FC_FIT_MAXP];      /* standard errors (Gauss-Newton covariance, data and priors) */
  double se_data[FC_FIT_MAXP]; /* from the data rows alone (inf where the data cannot determine it) */
  double corr[FC_FIT_MAXP][FC_FIT_MAXP];
  double sv[FC_FIT_MAXP];                  /* singular values of the data Jacobian (columns scaled by the prior sd) */
  double sv_vec[FC_FIT_MAXP][FC_FIT_MAXP]; /* right singular vectors (columns) */
  int unidentified[FC_FIT_MAXP];           /* the data cannot determine it */
  int at_bound[FC_FIT_MAXP];
  /* the optimum on a kink of the data (a maximal force's limiting tendon changes there): the
     value whose slope jumps most (index into the packed values, -1: none), and the one-sided
     derivatives of the data part of S (per unit of the parameter) below and above it */
  int kink[FC_FIT_MAXP], kink_value[FC_FIT_MAXP];
  double dS_below[FC_FIT_MAXP], dS_above[FC_FIT_MAXP];
  double cost0, cost; /* S at the start and at the optimum */
  double chi2_data;   /* data part at the optimum */
  int global_evals, local_iters;
  const char *lm_stop; /* why the least-squares phase stopped */
  double cost_lm;      /* S where it stopped */
  int polish_evals;    /* the polish's evaluations, and why it stopped */
  const char *polish_stop;
  int polish_capped;    /* it stopped at its evaluation cap */
  int cv_polish_capped; /* folds whose polish did */
  int ift;              /* the local phase's Jacobians by the implicit function theorem (steady-state rows) */
  double *pred0, *pred; /* nv: base model and fitted predictions */
  /* nv: each fitted prediction's standard error from the parameters' covariance (inf: it loads on a
     direction neither data nor priors fix) */
  double *pred_se;
  int *ok0, *ok; /* per row */
  /* cross-validation */
  int nfold;
  int *fold_of_row; /* nrow */
  double *pred_cv;  /* nv: each row predicted by the fit without its fold */
  int *ok_cv;
  double fold_rms[64];        /* rms scaled residual of each fold's held-out rows */
  double cv_rms, train_rms;   /* rms scaled residual over all held-out / training values */
  int nv_train, nv_test;      /* values fitted, and of the test sets (use = test) */
  double test_rms, test_rms0; /* rms scaled residual of the test sets' values: fitted and base model */
  double aicc;
  double seconds;
} fc_fit_result;

/* the whole fit (global, local, covariance, cross-validation). 0, or -1 with message. */
int fc_fit_run(const fc_model *base, const fc_fitspec *s, fc_fit_result *r, char *err, size_t errsz);
void fc_fit_result_free(fc_fit_result *r);
/* the fitted model (base with r->p applied) */
int fc_fit_model(const fc_model *base, const fc_fitspec *s, const double *p, fc_model *out, char *err, size_t errsz);

/* ------------------------------------------------------------------ the next experiment */

#define FC_PROP_MAX 64
#define FC_PROP_MODELS 64
typedef struct {
  char posture[48];
  double q[FC_NJ];
  double t[FC_NT];              /* tendon loads, N (0: free) */
  double spread;                /* rms distance of the candidate models' forces from their mean, N */
  double mean[3], lo[3], hi[3]; /* base frame, N: mean and the candidates' range per axis */
  double pred[16][3];           /* by topology: each model's force */
} fc_proposal;

/* the smallest spread a proposal needs (N): below it the candidates' forces differ by the steady
   states' rounding alone */
#define FC_PROP_MIN_SPREAD 1e-6
#define FC_PROP_MIN_SPREAD_TEXT "1e-6"

typedef struct {
  int n; /* proposals listed, largest spread first */
  fc_proposal p[FC_PROP_MAX];
  int nmodels;     /* candidate models */
  int by_topology; /* 1: the ranked topologies' fits; 0: samples from the fitted covariance */
  char model_name[16][64];
  int ncand, nskip; /* loadings scored; left out because a candidate had no steady state */
  double top;       /* the largest spread scored (N); loadings below FC_PROP_MIN_SPREAD are not listed */
  int flat;         /* 1: fewer listed than asked, the rest below FC_PROP_MIN_SPREAD */
  int contact;
  double max_N;
} fc_proposals;

/* the parameter vectors of k models drawn from the fit's Gauss-Newton covariance (seeded, each
   clipped to the bounds): p[k][np] */
int fc_fit_sample_params(const fc_fitspec *s, const fc_fit_result *r, int k, long seed, double (*p)[FC_FIT_MAXP]);
/* the loadings (single tendons at the largest load, then Sobol combinations within it, at each
   [propose] posture) where the candidate models' fingertip forces disagree most; the nwant
   largest, no two nearly the same loading at one posture. 0, or -1 with message. */
int fc_fit_propose(const fc_model *const *models, int nmodels, const fc_fitspec *s, int nwant, fc_proposals *out,
                   char *err, size_t errsz);

/* ACT-style force errors of a tipforce row: angle between measured and predicted projections on
   the data's X-Y and X-Z planes (deg) and the magnitude error in % of the measured magnitude */
void fc_fit_force_errors(const double *y, const double *pred, double *ang_xy, double *ang_xz, double *mag_pct);

/* writing a fit's results (fc_fit.h) into a folder: params.ini (the fitted set, with
 * the fit file's and data files' checksums), report.md, parameters.csv, residuals.csv,
 * topologies.csv (with --topologies) and the figures forces.png, parity.png, shifts.png. */

/* one topology's fit, for the ranking */
typedef struct {
  char model[512];
  uint64_t checksum;
  int ok;
  char err[300];
  fc_fit_result r;
} fc_fit_topo;

/* prop: the next experiment (NULL: none): a report section and proposals.csv */
int fc_fit_write(const fc_model *base, const fc_fitspec *s, const fc_fit_result *r, const fc_fit_topo *topo, int ntopo,
                 const fc_prov *pv, const fc_proposals *prop, const char *dir, char *err, size_t errsz);

/* the whole of `fingercap fit`: load the fit file against the base model (or model, or each of
   the comma-separated topologies), fit, cross-validate, rank, and write the folder (out, or
   outputs/fit/NAME; refused when it exists unless force); with nprop > 0 also the nprop loadings
   where the candidate models disagree most (single: single-tendon loads at round weights only). What
   it did (the report's path, the proposals) goes to msg (NULL: nowhere); the files carry pv's command
   line with the base model and the seed.
   Returns FC_RC_OK, or what failed (fc_rc.h; bad input: nothing written; not converged:
   the base fit failed) with a message in err. */
fc_rc fc_fit_job(const char *file, const char *model, const char *topos, const char *out, int force, int threads,
                 int quick, int nprop, int single, const fc_prov *pv, FILE *msg, char *err, size_t errsz);

/* a fit file's [fit] (scope 1) and [propose] (2) keys, and a [data NAME] section's (fc_keys.h) */
extern const fc_key fc_fit_keys[], fc_fit_data_keys[];

#endif
