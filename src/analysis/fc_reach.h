/* fc_reach.h: reachable joint sets of the free finger and PIP:DIP coupling
 * envelopes of a population of perturbed fingers (section 4). */
#ifndef FC_REACH_H
#define FC_REACH_H

#include <stdio.h>

#include "fc_hull.h"
#include "fc_sets.h"
#include "fc_io.h"
#include "fc_solve.h"

/* n Sobol points in [0,1)^dim (row-major into u), shifted modulo 1 by a random vector drawn
   from the seed (Cranley-Patterson); seed 0 is the plain sequence */
void fc_sobol_points(int n, int dim, long seed, double *u);

typedef struct {
  int n;                 /* samples */
  int excursion;         /* sampled space: 0 tensions (weights), 1 excursions (pulls) */
  double lo[FC_NT], hi[FC_NT];
  double *in;            /* n x 6 inputs (N or mm) */
  double *q;             /* n x 4 angles, rad */
  double *tip;           /* n x 3 fingertip, mm */
  int *status;           /* n solver statuses */
  double *v;             /* n x FC_MAXV whole states (FC_REACH_STATES only; else NULL) */
  int nfail;
  /* figures */
  double vol_mpd_deg3, occ_mpd_deg3;        /* convex hull of (MCP, PIP, DIP) and its 5-deg occupancy estimate */
  double area_pd_deg2, area_mp_deg2, area_am_deg2;   /* 2-D hulls (PIP,DIP), (MCP,PIP), (ab,MCP) */
  double occ_pd_deg2, occ_mp_deg2, occ_am_deg2;      /* 2-deg occupancy estimates */
  double vol_tip_mm3, occ_tip_mm3, area_sag_mm2, occ_sag_mm2; /* fingertip workspace; sagittal (x, y) */
  /* the most flexed and the most extended samples (sum of MCP, PIP, DIP), solved again for their
     networks (the pictures') */
  int ext_ok[2];
  double ext_v[2][FC_MAXV];
  fc_netout ext_net[2];
} fc_reach;

/* sample with a Sobol sequence (skipping `seed` points, so seeds give different but reproducible
   sets), solve every steady state (OpenMP over samples, one state per thread); byte-identical
   results whatever the thread count */
int fc_reach_run(const fc_model *m, int n, int excursion, const double lo[FC_NT], const double hi[FC_NT], long seed,
                 int threads, fc_reach *r, char *err, size_t errsz);
/* the same with a choice of figures: FC_REACH_ALL (fc_reach_run's); FC_REACH_AREA_PD, the (PIP,
   DIP) hull's area alone (no other hull, occupancy or extreme postures: a population's reach_area
   output); FC_REACH_STATES, that area and every sample's whole state in r->v. warm (NULL: none):
   n x FC_MAXV states to start the samples' solves from (a neighbouring finger's, FC_REACH_STATES
   of it), used where the model's energy is convex (one equilibrium, whatever the start) and
   tensions are sampled; a solve from one that does not converge is done again from rest. */
enum { FC_REACH_ALL = 0, FC_REACH_AREA_PD = 1, FC_REACH_STATES = 2 };
int fc_reach_run_figures(const fc_model *m, int n, int excursion, const double lo[FC_NT], const double hi[FC_NT], long seed,
                         int threads, int figures, const double *warm, fc_reach *r, char *err, size_t errsz);
void fc_reach_free(fc_reach *r);
int fc_reach_write(const fc_model *m, const fc_reach *r, const fc_prov *pv, const char *dir, const char *name, char *err, size_t errsz);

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
  double pull_fdp, pull_ed;  /* the protocol, mm */
  fc_perturb pert;           /* how the fingers were drawn */
  /* the perturbed fingers in which a moment arm's sign turned over (flips: per element x joint,
     the fingers in which that crossing's did), and in which a joint stiffness was floored */
  int nflip_fingers, nclip_fingers, flips[FC_MAXE * FC_NJ];
  double *pip, *dip;     /* nf x 2 branches x (steps+1), rad (NAN where a step failed) */
  int *ok;               /* nf: the finger's protocol converged */
  double bin_deg;
  int nbins;
  double *env;           /* 2 branches x nbins x 6: count, min, p5, median, p95, max (deg) */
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

void fc_perturb_default(fc_perturb *p);
/* the perturbation in words, for reports */
void fc_perturb_text(const fc_perturb *p, char *buf, size_t n);
/* one finger drawn: f (a copy of the nominal model; the caller runs fc_model_finish after) perturbed
   from rng (a gsl_rng *). flips (FC_MAXE x FC_NJ counts) gains one where an absolute draw turned a
   crossing's arm over. Returns bit 0: some arm turned over, bit 1: a stiffness was floored at 1. */
int fc_perturb_apply(fc_model *f, void *rng, const fc_perturb *pt, int *flips);
int fc_coupling_run(const fc_model *m, int nfingers, const fc_perturb *pert, double pull_fdp, double pull_ed, int steps,
                    long seed, int threads, int reach_samples, fc_coupling *c, char *err, size_t errsz);
void fc_coupling_free(fc_coupling *c);
int fc_coupling_write(const fc_model *m, const fc_coupling *c, const fc_prov *pv, const char *dir, const char *name, char *err, size_t errsz);

#endif
