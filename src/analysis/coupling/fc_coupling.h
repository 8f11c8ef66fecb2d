/* fc_coupling.h: PIP:DIP coupling envelopes of a population of perturbed fingers (docs/model.md
 * section 4). */
#ifndef FC_COUPLING_H
#define FC_COUPLING_H

#include <stdio.h>

#include "fc_rc.h"
#include "fc_io.h"
#include "fc_sets.h"
#include "fc_solve.h"

/* how a coupling population's fingers differ from the nominal one. By default relative and
   log-normal: every moment arm (each crossing's whole curve) scaled by exp(arm_sd z) and every
   joint stiffness by exp(stiff_sd z), z standard normal, so that no arm changes sign and no
   stiffness reaches zero. arm_pm > 0 (mm) or stiff_pm > 0 (N mm/rad) instead adds U(-pm, pm) to
   each arm or stiffness (the dissertation's +-2 mm and +-40 N mm/rad), which turns over any arm
   smaller than pm: the report counts those fingers. */
typedef struct {
  double arm_pm, stiff_pm; /* absolute half-widths, mm and N mm/rad (0: relative) */
  double arm_sd, stiff_sd; /* relative: SD of the log of the scale factor */
} fc_perturb;

typedef struct {
  int nf, steps;
  double pull_fdp, pull_ed; /* the protocol, mm */
  fc_perturb pert;          /* how the fingers were drawn */
  /* the perturbed fingers in which a moment arm's sign turned over (flips: per element x joint,
     the fingers in which that crossing's did), and in which a joint stiffness was floored */
  int nflip_fingers, nclip_fingers, flips[FC_MAXE * FC_NJ];
  double *pip, *dip; /* nf x 2 branches x (steps+1), rad (NAN where a step failed) */
  int *ok;           /* nf: the finger's protocol converged */
  double bin_deg;
  int nbins;
  double *env; /* 2 branches x nbins x 6: count, min, p5, median, p95, max (deg) */
  double slope_nominal, slope_p5, slope_med, slope_p95; /* DIP:PIP, flexion branch */
  double reach_poly[2 * 512];                           /* reachable (PIP, DIP) hull of the nominal finger, deg */
  int reach_np;
  /* the nominal finger at the end of each branch (flexion, extension), by one continuation from
     rest each (the pictures') */
  int end_ok[2];
  double end_v[2][FC_MAXV];
  fc_netout end_net[2];
  /* the nominal finger's slope on other parameter sets (filled by the caller; the last set_ndraw of
     set_n are a fit's posterior draws), for the report's spread and uncertainty.csv */
  int set_n, set_ndraw;
  char set_posterior[512];
  char set_name[FC_SETS_MAX][64];
  double set_slope[FC_SETS_MAX]; /* NAN where the protocol did not complete */
} fc_coupling;

void fc_coupling_perturb_default(fc_perturb *p);
/* the perturbation in words, for reports */
void fc_coupling_perturb_text(const fc_perturb *p, char *buf, size_t n);
/* one finger drawn: f (a copy of the nominal model; the caller runs fc_model_finish after) perturbed
   from rng (a gsl_rng *). flips (FC_MAXE x FC_NJ counts) gains one where an absolute draw turned a
   crossing's arm over. Returns bit 0: some arm turned over, bit 1: a stiffness was floored at 1. */
int fc_coupling_perturb_apply(fc_model *f, void *rng, const fc_perturb *pt, int *flips);
/* the protocol on a population of perturbed fingers */
typedef struct {
  int fingers; /* finger 0 the nominal one, the others drawn by pert */
  fc_perturb pert;
  double pull_fdp, pull_ed; /* mm: FDP pulled to flex, then released while ED is pulled to extend */
  int steps;                /* steady states per branch */
  long seed;
  int threads;
  int reach_samples; /* the nominal finger's reachable (PIP, DIP) region from this many samples (0: none) */
} fc_coupling_opts;
fc_rc fc_coupling_run(const fc_model *m, const fc_coupling_opts *o, fc_coupling *c, char *err, size_t errsz);
void fc_coupling_free(fc_coupling *c);
/* a crossing's signed moment arms (a table's points, or the constant or linear form's arm at zero
   angle) in *a: their count, 0 for a form without one */
int fc_coupling_signed_arms(const fc_cross *c, const double **a);
/* the headline numbers for the terminal: the slopes over the fingers and on the other sets */
void fc_coupling_headline(FILE *f, const fc_model *m, const fc_coupling *c);
int fc_coupling_write(const fc_model *m, const fc_coupling *c, const fc_prov *pv, const char *dir, const char *name,
                      char *err, size_t errsz);

#endif
