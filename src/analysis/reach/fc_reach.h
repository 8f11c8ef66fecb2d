/* fc_reach.h: reachable joint sets of the free finger (docs/model.md section 4). */
#ifndef FC_REACH_H
#define FC_REACH_H

#include <stdio.h>

#include "fc_hull.h"
#include "fc_sets.h"
#include "fc_io.h"
#include "fc_solve.h"

typedef struct {
  int n;         /* samples */
  int excursion; /* sampled space: 0 tensions (weights), 1 excursions (pulls) */
  double lo[FC_NT], hi[FC_NT];
  double *in;  /* n x 6 inputs (N or mm) */
  double *q;   /* n x 4 angles, rad */
  double *tip; /* n x 3 fingertip, mm */
  int *status; /* n solver statuses */
  double *v;   /* n x FC_MAXV whole states (FC_REACH_STATES only; else NULL) */
  int nfail;
  /* figures */
  double vol_mpd_deg3, occ_mpd_deg3;               /* convex hull of (MCP, PIP, DIP) and its 5-deg occupancy estimate */
  double area_pd_deg2, area_mp_deg2, area_am_deg2; /* 2-D hulls (PIP,DIP), (MCP,PIP), (ab,MCP) */
  double occ_pd_deg2, occ_mp_deg2, occ_am_deg2;    /* 2-deg occupancy estimates */
  double vol_tip_mm3, occ_tip_mm3, area_sag_mm2, occ_sag_mm2; /* fingertip workspace; sagittal (x, y) */
  /* the most flexed and the most extended samples (sum of MCP, PIP, DIP), solved again for their
     networks (the pictures') */
  int ext_ok[2];
  double ext_v[2][FC_MAXV];
  fc_netout ext_net[2];
} fc_reach;

/* sample with a Sobol sequence (skipping `seed` points, so seeds give different but reproducible
   sets), solve every steady state (OpenMP over samples, one state per thread); byte-identical
   results whatever the thread count. A caller gone (fc_cancel_requested, asked every 256 samples)
   stops the run: FC_RC_IO, and err says it was cancelled. */
int fc_reach_run(const fc_model *m, int n, int excursion, const double lo[FC_NT], const double hi[FC_NT], long seed,
                 int threads, fc_reach *r, char *err, size_t errsz);
/* the same with a choice of figures: FC_REACH_ALL (fc_reach_run's); FC_REACH_AREA_PD, the (PIP,
   DIP) hull's area alone (no other hull, occupancy or extreme postures: a population's reach_area
   output); FC_REACH_STATES, that area and every sample's whole state in r->v. warm (NULL: none):
   n x FC_MAXV states to start the samples' solves from (a neighbouring finger's, FC_REACH_STATES
   of it), used where the model's energy is convex (one equilibrium, whatever the start) and
   tensions are sampled; a solve from one that does not converge is done again from rest. */
enum { FC_REACH_ALL = 0, FC_REACH_AREA_PD = 1, FC_REACH_STATES = 2 };
int fc_reach_run_figures(const fc_model *m, int n, int excursion, const double lo[FC_NT], const double hi[FC_NT],
                         long seed, int threads, int figures, const double *warm, fc_reach *r, char *err, size_t errsz);
void fc_reach_free(fc_reach *r);
/* the 2-D convex hull of columns a and b of n points (stride doubles apart), both times scale: its
   area, and (poly not NULL) its vertices, at most 512, into poly (x, y pairs) and their count *np */
double fc_reach_hull2(const double *pts, int n, int stride, int a, int b, double scale, double *poly, int *np);
/* the headline numbers for the terminal: the joint ranges reached, the hulls' areas and volumes */
void fc_reach_headline(FILE *f, const fc_model *m, const fc_reach *r);
int fc_reach_write(const fc_model *m, const fc_reach *r, const fc_prov *pv, const char *dir, const char *name, int hdf5,
                   char *err, size_t errsz);

#endif
