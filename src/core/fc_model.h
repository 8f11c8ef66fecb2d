/* fc_model.h: the finger model as data (docs/model.md sections 2-4): joints, input tendons, nodes
 * and the table of elastic elements with their joint crossings. A model is built once (built-in
 * set or parameter file), validated, and then only read: every solver takes `const fc_model *`.
 * Units inside: mm, N, s, rad (stiffness N/mm, joint stiffness N mm/rad, mass N s^2/mm). */
#ifndef FC_MODEL_H
#define FC_MODEL_H

#include <stddef.h>
#include <stdint.h>

#define FC_VERSION "0.1.0"

#define FC_NJ 4    /* joints: ab, mcp, pip, dip */
#define FC_NT 8    /* input tendons at most (a model has nt: six by default, seven with EDC and EIP) */
#define FC_MAXN 12 /* nodes at most */
#define FC_MAXE 40 /* elements at most */
#define FC_MAXV (FC_NJ + FC_MAXN)
#define FC_MAXTAB 64 /* points of a `table` crossing */
#define FC_NAMELEN 16

enum { FC_AB = 0, FC_MCP, FC_PIP, FC_DIP };
enum { FC_FDP = 0, FC_FDS, FC_ED, FC_LUM, FC_DI, FC_PI };

extern const char *const fc_joint_name[FC_NJ];   /* "ab","mcp","pip","dip" */
#define FC_NSTD 6                                /* the built-in sets' tendons */
extern const char *const fc_std_tendon[FC_NSTD]; /* "FDP","FDS","ED","LUM","DI","PI" */
/* the tendon names an analysis or bounds file may use before a model is open (the six, then EDC
   and EIP): jobs index their per-tendon settings by this list */
extern const char *const fc_known_tendon[FC_NT];
int fc_known_tendon_index(const char *name);
extern const char *const fc_bone_name[3]; /* "proximal","middle","distal" */

/* crossing forms of docs/model.md section 3 */
typedef enum {
  FC_FORM_NONE = 0,
  FC_FORM_CONST,  /* p0 = r */
  FC_FORM_LINEAR, /* p0 = b, p1 = h: e = (b + h q) q */
  FC_FORM_PULLEY, /* p0 = d, p1 = a */
  FC_FORM_BROOK,  /* p0 = d, p1 = y */
  FC_FORM_TABLE   /* monotone cubic (Steffen) through (angle, r) points */
} fc_form;

typedef struct {
  fc_form form;
  double p[2];
  int ntab;
  double tab_q[FC_MAXTAB]; /* rad, increasing */
  double tab_r[FC_MAXTAB]; /* mm */
  void *interp;            /* gsl_interp *, owned by the model, built by fc_model_finish */
} fc_cross;

/* an element end: an input tendon's excursion, a node, or a bone (x = 0: an insertion, or the
   fixed origin of a passive band such as the oblique retinacular ligament) */
typedef enum { FC_END_INPUT = 0, FC_END_NODE, FC_END_BONE } fc_end_kind;
typedef struct {
  fc_end_kind kind;
  int idx; /* tendon, node or bone index */
} fc_end;

typedef struct {
  char name[FC_NAMELEN];
  fc_end from, to;
  double K; /* N/mm */
  fc_cross cross[FC_NJ];
  /* an input element only: 1 + the node its muscle originates on (the origin moves with that
     node: a lumbrical on the FDP tendon), 0 for a fixed origin */
  int origin;
  /* derived by fc_model_finish, for the energy's inner loops: the joints it crosses (form not
     none), in increasing order */
  int ncross, cross_j[FC_NJ];
  /* derived too: the variable of the proximal end (a node, or the node a tendon's muscle
     originates on) and of the distal end, -1 for none */
  int var_from, var_to;
} fc_element;

typedef struct fc_model {
  char name[32];
  double seg[3]; /* proximal, middle, distal segment lengths, mm */
  /* joints */
  double q0[FC_NJ]; /* rest angles, rad */
  double kj[FC_NJ]; /* N mm/rad */
  /* passive joint moment beyond the linear spring (docs/model.md 4, "Passive joint moments"): the
     double exponential A (exp(B (q - qa)) - 1) - C (exp(D (qb - q)) - 1) added to kj (q - q_rest),
     offset so that the whole moment vanishes at the rest angle. pas[j] = {A N mm, B 1/rad, qa rad,
     C N mm, D 1/rad, qb rad}; A = C = 0 (the default) is the linear spring alone. */
  double pas[FC_NJ][6];
  double bj[FC_NJ];                           /* N mm s/rad */
  double Ij[FC_NJ];                           /* N s^2 mm (inertia) */
  double qmin[FC_NJ], qmax[FC_NJ];            /* rad */
  int ab_coupling;                            /* flexion-dependent ab-ad range (docs/model.md 4.3) */
  double ab_full_mcp, ab_end_mcp, ab_end_lim; /* rad: full range below ab_full_mcp, +-ab_end_lim at ab_end_mcp */
  /* friction (docs/model.md section 6) */
  int friction;                                           /* default on/off for this set */
  double fric_c[FC_NJ], fric_mus[FC_NJ], fric_muk[FC_NJ]; /* N mm, mm, mm */
  /* tendons */
  int nt;                        /* input tendons */
  char tname[FC_NT][FC_NAMELEN]; /* their names, in the order of the [tendon] sections */
  double fmax[FC_NT];            /* N */
  double fmin;                   /* N, effort-input floor */
  double K_soft;                 /* N/mm, soft attachment */
  /* nodes */
  int nn;
  char node_name[FC_MAXN][FC_NAMELEN];
  double node_mass;    /* N s^2/mm */
  double node_damping; /* N s/mm */
  /* elements */
  int ne;
  fc_element el[FC_MAXE];
  /* contact defaults */
  double k_env;  /* N/mm */
  double k_rot;  /* N mm/rad */
  double k_stop; /* N mm/rad, the dynamic model's range-of-motion stops (penalty springs) */
  /* solver options */
  double tol_joint; /* N mm */
  double tol_node;  /* N */
  int max_iter;
  double cont_dq_max; /* rad, largest posture change accepted in one continuation step */
  double cont_h_min;  /* smallest continuation step */
  /* derived by fc_model_finish */
  int input_el[FC_NT]; /* element fed by each input tendon */
  int convex;          /* every crossing `const`: energy convex, minimum unique without contact */
  uint64_t checksum;   /* FNV-1a of the canonical parameter text */
} fc_model;

/* built-in sets: "human", "brook", "vc1998", "act". Returns 0 or -1 (unknown name). */
int fc_model_builtin(fc_model *m, const char *name);
/* load a parameter file (INI). Returns 0, or -1 with "file:line: field: message" in err. */
int fc_model_load(fc_model *m, const char *path, char *err, size_t errsz);
/* a built-in name, a shipped set's name (NAME/params.ini or NAME.ini in fc_model_dir()), or a
   file path */
int fc_model_open(fc_model *m, const char *name_or_path, char *err, size_t errsz);
/* the folder of shipped parameter sets: $FINGERCAP_MODELS, else the source tree's analysis/models */
const char *fc_model_dir(void);
/* derive constants and validate (ranges, forms valid over the range of motion). 0 or -1. */
int fc_model_finish(fc_model *m, char *err, size_t errsz);
/* the same without the parameter checksum (left 0: printing the set for it costs more than a
   coupling protocol's solves), for a model made, evaluated and freed inside one analysis (a
   population's member), whose checksum nothing records */
int fc_model_finish_member(fc_model *m, char *err, size_t errsz);

/* the parameter file's scalar fields, one table that drives reading (units, limits), printing
   and the error messages: the [model] and [solver] keys, and the per-joint, per-tendon and
   per-element ones. The structured keys (segments_mm, nodes, an element's ends and crossings)
   are read and printed by their own code. The file's value times scale is the model's. */
typedef enum { FC_PF_NUM = 0, FC_PF_INT, FC_PF_ONOFF } fc_pf_type;
typedef struct {
  const char *section; /* "model", "solver", or per item "joint", "tendon", "element" */
  const char *key;
  fc_pf_type type;
  size_t off;       /* offsetof the field (a double, or an int) in fc_model; per item the first's */
  size_t stride;    /* per item: bytes from one item's field to the next's */
  double scale;     /* the model's unit per the file's */
  double print_mul; /* printed as the model's value times this (0: divided by scale) */
  double lo, hi;    /* in the file's unit */
  const char *unit;
  const char *par; /* its short name as a model parameter of fits, populations and --sens, where it is one
                      ("K": joint.pip.K is joint.pip.stiffness_Nmm_per_rad; a [model] key's whole name,
                      "contact.k_env"); NULL where none. Both spellings name the same parameter. */
} fc_pfield;
extern const fc_pfield fc_model_fields[];
extern const int fc_model_nfields;
/* GSL's default error handler aborts the process; fingercap checks the status of every GSL call
   instead, so a program calls this once before using it (the command line's main, the tests'
   mains, fingercap_open): GSL's handler turned off for the process. Not done behind a caller's
   back by any other function. */
void fc_gsl_errors_returned(void);
/* deep copy (tables get their own interpolators), with src's checksum: a caller that then changes
   a parameter runs fc_model_finish on the copy */
int fc_model_copy(fc_model *dst, const fc_model *src);
void fc_model_free(fc_model *m); /* frees interpolators; the struct itself is the caller's */
/* the complete set in the file format; returns a malloc'd string */
char *fc_model_print(const fc_model *m);

/* joint j's passive spring at angle q resting at qr: its energy (N mm), and *M its moment (N mm,
   the torque it resists with: positive resists flexion) and *dM that moment's slope (N mm/rad).
   The linear spring kj (q - qr) plus, where the joint has one, the double exponential of pas[j]
   less its value at qr (so the moment vanishes at the rest angle). Convex in q. */
double fc_joint_passive_dexp(const fc_model *m, int j, double q, double qr, double *M, double *dM);
static inline double fc_joint_passive(const fc_model *m, int j, double q, double qr, double *M, double *dM) {
  const double K = m->kj[j], d = q - qr;
  if (m->pas[j][0] != 0 || m->pas[j][3] != 0) return fc_joint_passive_dexp(m, j, q, qr, M, dM);
  *M = K * d; /* the linear spring alone (inline: the energy's and the sensitivities' inner loops) */
  *dM = K;
  return 0.5 * K * d * d;
}
/* the passive torque joint j applies at q, about the model's rest angle q0 (N mm, + flexes): the
   static sets' and designs' "passive joint torques" */
double fc_joint_passive_torque(const fc_model *m, int j, double q);
/* 1 where joint j has the double exponential (A or C nonzero) */
int fc_joint_nonlinear(const fc_model *m, int j);
/* parse "A B qa_deg C D qb_deg" into pas (rad inside): 0, or -1 with the reason */
int fc_passive_parse(const char *s, double pas[6], char *err, size_t errsz);

/* excursion e(q) (mm), moment arm r = de/dq (mm) and dr/dq (mm/rad) of one crossing */
void fc_cross_eval(const fc_cross *c, double q, double *e, double *r, double *dr);
/* scale a crossing's moment arm (and excursion) by s at every angle; for a table the caller
   runs fc_model_finish again to rebuild its interpolator */
void fc_cross_scale(fc_cross *c, double s);
/* the `act` set's illustrative joint friction (docs/model.md 4.3) switched on in m; the caller runs
   fc_model_finish again for the checksum */
void fc_model_act_friction(fc_model *m);
/* 1 where some joint has a friction value (Coulomb torque or a tension-proportional term): without
   one, friction on changes nothing */
int fc_model_has_friction(const fc_model *m);
/* parse "const 12.0", "linear b h", "pulley d a", "brook d y", "table deg:r deg:r ..." */
int fc_cross_parse(fc_cross *c, const char *s, char *err, size_t errsz);
/* print in the same syntax */
void fc_cross_format(const fc_cross *c, char *buf, size_t n);

int fc_node_index(const fc_model *m, const char *name);
int fc_element_index(const fc_model *m, const char *name);
int fc_tendon_index(const fc_model *m, const char *name);
/* "FDP,LUM" (commas or blanks) into flags[t] = 1 for the model's tendons: 0, or -1 with message */
int fc_tendon_set(const fc_model *m, const char *list, int flags[], char *err, size_t errsz);
/* "FDP FDS ED LUM DI PI": the model's tendon names, for messages */
void fc_tendon_list(const fc_model *m, char *buf, size_t n);
int fc_joint_index(const char *name);

/* the range of motion as linear rows a . q <= b over the four joints: the box (lower, upper per
 * joint) and, with the coupling on, the two rows of the flexion-dependent ab-ad limit. Returns
 * the number of rows (at most FC_MAXROM). */
#define FC_MAXROM 10
int fc_rom_rows(const fc_model *m, double a[][FC_NJ], double b[]);
/* the same rows with their (at most two) nonzero entries: a[k][e] on joint idx[k][e], -1 for none
   (the second entry) */
int fc_rom_rows_sparse(const fc_model *m, int idx[][2], double a[][2], double b[]);
/* flexion-dependent ab-ad limit (rad, symmetric) at an MCP angle */
double fc_ab_limit(const fc_model *m, double q_mcp);

#endif
