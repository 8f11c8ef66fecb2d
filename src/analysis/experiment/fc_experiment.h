/* fc_experiment.h: the dissertation's validation experiments (docs/model.md section 8) as analyses,
 * each run with one or more parameter sets (human and brook by default) so that the report shows
 * how much a conclusion depends on the moment-arm model, and the validation report that gathers
 * them (`fingercap validate`, `make validate`). */
#ifndef FC_EXPERIMENT_H
#define FC_EXPERIMENT_H

#include <stdio.h>

#include "fc_rc.h"
#include "fc_io.h"
#include "fc_job.h"
#include "fc_solve.h"

enum {
  FC_EXP_EXTENSOR = 0,
  FC_EXP_COUPLING,
  FC_EXP_EXCURSION,
  FC_EXP_MULTI,
  FC_EXP_TIPFORCE,
  FC_EXP_SCHEMES,
  FC_EXP_PINCH,
  FC_EXP_N
};
extern const char *const fc_experiment_name[FC_EXP_N];
int fc_experiment_index(const char *name);

/* run one experiment: its tables (CSV) and figures (PNG) into dir, its section of the report
   (markdown, figures linked relative to dir) into md, and one line comparing its first two
   parameter sets appended to sum (when not NULL); every file carries pv's command line with the
   model and seed of what it shows. Each experiment computes all its cases first, then writes.
   Returns FC_RC_OK, or the failure (fc_rc.h) with err. */
fc_rc fc_experiment_run(const fc_job *j, const fc_prov *pv, const char *dir, FILE *md, char *sum, size_t sumsz,
                        char *err, size_t errsz);

/* the validation report: every job (experiments only) into dir, and dir/report.md with every
   section. Inputs are all checked before anything is written. Returns 0, 2 or 3. */
fc_rc fc_experiment_validate(const fc_job *jobs, int n, const fc_prov *pv, const char *dir, int force, char *err,
                             size_t errsz);

/* ---- the experiments' parts: each computed into its result (fc_experiment.c), then written from it
   (fc_experiment_io.c). The context of one experiment's run: */
#define MAXM 4
typedef struct {
  const fc_job *j;
  fc_prov pv; /* the run's provenance, its model and seed set for each file (prov_for) */
  const char *dir;
  FILE *md;
  int nm;
  fc_model m[MAXM];  /* the sets */
  fc_model mf[MAXM]; /* the same with the ACT friction values */
  uint64_t combined; /* checksum of all sets together, for figures that show them all */
  char names[128];
  char *err;
  size_t errsz;
  char *sum; /* one line comparing the first two sets is appended here (may be NULL) */
  size_t sumsz;
} xctx;

/* per set and (DI+PI):ED ratio: the proximal and terminal slips and their ratio, the slack
   elements; the first set's state at 1:1 drawn */
typedef struct {
  const double *ratio;
  int nr;
  double res[MAXM][11][3]; /* proximal, terminal, ratio */
  char slack[MAXM][11][160];
  fc_state keep;
} extres;

/* per set, its population's coupling (fc_coupling_run) */
typedef struct {
  int nf, steps, n; /* fingers, steps per branch, sets computed */
  fc_coupling c[MAXM];
} coupres;

/* per set, friction off and on, tendon and level: the posture (NAN from a level that did not
   converge on), and the list of those that did not */
typedef struct {
  int nl;                          /* levels including 0 */
  double dx;                       /* mm per level */
  double (*q)[2][FC_NT][7][FC_NJ]; /* q[model][friction][tendon][level][joint] */
  char fails[2048];
} excres;

/* per set, friction off and on, order and level (0 = rest, then six): the posture (NAN from a
   level that did not converge on), and the list of those that did not */
typedef struct {
  int per;                     /* orders per set of tendons */
  double (*q)[2][9][7][FC_NJ]; /* q[model][friction][order][level][joint] */
  char fails[2048];
} multires;

/* per set, FDS moment-arm scale and level: the FDS tension and the normal force, and the
   least-squares line through them; the first set's last nominal state drawn */
typedef struct {
  int nl;    /* levels after the unloaded one */
  double dT; /* N per level */
  double q[FC_NJ];
  double T[MAXM][3][9], Fn[MAXM][3][9], slope[MAXM][3], icpt[MAXM][3], r2[MAXM][3];
  fc_state keep;
  int have_keep;
} pinchres;

#define MAXCASE 32
typedef struct {
  char label[48];
  int color;
  fc_input in[FC_NT];
} lcase;

/* the tip-force experiments' results: per model, posture (flexed, hook), contact (pin, weld) and
   case, the tared force (base xyz, distal xyz) and the weld's moment (base xyz, about the tip);
   the first model's pinned states drawn */
typedef struct {
  lcase cs[MAXCASE];
  int nc;
  double (*F)[2][2][MAXCASE][9];
  fc_state keep[2];
} tipres;

/* the data both halves use: each tendon's colour, the multi-tendon orders' names ("ED>FDS"), the
   tip-force postures' names, the pinch's FDS moment-arm scales */
extern const int fc_experiment_tendon_color[FC_NT];
void fc_experiment_order_name(int o, char *buf, size_t n);
extern const char *const fc_experiment_tip_pname[2];
extern const double fc_experiment_pinch_scale[3];

/* each experiment's tables, figures and report section from its result: FC_RC_OK, or FC_RC_IO with
   x->err */
fc_rc fc_experiment_write_extensor(xctx *x, const extres *e);
fc_rc fc_experiment_write_coupling(xctx *x, const coupres *e);
fc_rc fc_experiment_write_excursion(xctx *x, const excres *e);
fc_rc fc_experiment_write_multi(xctx *x, const multires *e);
fc_rc fc_experiment_write_tip(xctx *x, int schemes, const tipres *res);
fc_rc fc_experiment_write_pinch(xctx *x, const pinchres *e);

#endif
