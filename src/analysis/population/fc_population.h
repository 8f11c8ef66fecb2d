/* fc_population.h: a population of fingers around a parameter set, and what its variability does
 * to the analyses (fingercap population POP.ini; the file's form is in docs/population.md).
 *
 * A population file names a base model, a number of fingers, a seed, and distributions over named
 * parameters (the names of the fit: P.mcp, joint.pip.K, FDP.fmax, segment.middle, ...), or a CSV
 * of measured specimens:
 *
 *   [population]  name, model, fingers, seed, threads, checkpoint (fingers between checkpoints),
 *                 specimens = FILE.csv (a header of parameter names, a finger a row)
 *   [param NAME]  dist = uniform LO..HI | normal MEAN SD [LO..HI] | lognormal MEDIAN SIGMA [LO..HI]
 *                 (SIGMA of the logarithm; a range truncates the distribution)
 *   [correlation] NAME1, NAME2 = RHO      (Spearman rank correlation, through a Gaussian copula)
 *   [output NAME] kind = maxforce | volume | coupling_slope | coupling_dip | reach_area |
 *                        assist | alone (see docs/population.md for each kind's keys)
 *   [require]     OUTPUT = VALUE          (the share of fingers whose output is at least VALUE)
 *   [sobol]       samples = N, bootstrap = B   (first-order and total indices of every output)
 *   [morris]      trajectories = R, levels = P (elementary effects: mu*, mu, sigma)
 *
 * Finger j's parameters are a hash of (seed, j) through each distribution's inverse, so any finger
 * can be drawn alone (a shard, a rank or a resumed run draws the whole run's fingers); fingers are
 * evaluated in parallel and written in finger order, so the results are the same byte for byte
 * whatever the thread count, the ranks or the sharding. A finger whose analysis does not converge
 * has an empty value, is left out of the statistics and is counted and named in the report. */
#ifndef FC_POPULATION_H
#define FC_POPULATION_H

#include <stddef.h>
#include <stdio.h>

#include "fc_keys.h"
#include "fc_rc.h"
#include "fc_comm.h"
#include "fc_io.h"
#include "fc_fit.h"
#include "fc_sample.h"

#define FC_POP_MAXP 20
#define FC_POP_MAXOUT 16

typedef enum { FC_DIST_UNIFORM = 0, FC_DIST_NORMAL, FC_DIST_LOGNORMAL } fc_dist_kind;
typedef enum {
  FC_OUT_MAXFORCE = 0,
  FC_OUT_COUPLING,
  FC_OUT_VOLUME,
  FC_OUT_COUPLING_DIP,
  FC_OUT_REACH_AREA,
  FC_OUT_ASSIST,
  FC_OUT_ALONE
} fc_out_kind;

struct fc_design_in;

typedef struct {
  fc_dist_kind kind;
  double a, b;   /* uniform: lo, hi; normal: mean, sd; lognormal: median, sigma of the log */
  double lo, hi; /* truncation (-inf, inf: none) */
} fc_dist;

typedef struct {
  char name[64];
  fc_out_kind kind;
  int dir; /* maxforce: fc_kin_strict_name index */
  char posture[128];
  double q[4];
  int static_def;           /* 1 exact static set, 0 compliant */
  int contact;              /* compliant: FC_CONTACT_PIN or WELD */
  double pip_deg;           /* coupling_dip: the PIP angle the DIP angle is read at */
  int samples;              /* reach_area: Sobol samples of the tension box */
  double *warm;             /* reach_area: the base model's state at each sample (owned; NULL where
                              its energy is not convex): every finger's solves start from them */
  int joint;                /* assist: 0 MCP, 1 PIP, 2 DIP */
  char design[1024];        /* assist, alone: the design file */
  struct fc_design_in *des; /* read at load, on the base model (owned) */
  int has_req;
  double req; /* at least this much */
} fc_pop_out;

typedef struct {
  char path[1024], name[64], model[512];
  long fingers, seed;
  int threads;
  int np;
  fc_fitpar par[FC_POP_MAXP];
  fc_dist dist[FC_POP_MAXP];
  int nout;
  fc_pop_out out[FC_POP_MAXOUT];
  int sobol_n, sobol_boot;
  int morris_r, morris_levels; /* [morris]: trajectories (0: none), grid levels */
  int has_corr;
  double corr[FC_POP_MAXP][FC_POP_MAXP]; /* Spearman rank correlations asked for */
  double chol[FC_POP_MAXP][FC_POP_MAXP]; /* the Gaussian copula's Cholesky factor (lower) */
  long checkpoint;                       /* fingers between checkpoints */
  char specimens[1024];                  /* a CSV of measured fingers ("" none) */
  double *spec;                          /* fingers x np values from it (owned) */
} fc_population;

/* read a population file, resolving its names on the base model (opened into m, to be freed);
   0, or -1 with file:line: field: what was expected */
int fc_population_load(const char *path, fc_population *p, fc_model *m, char *err, size_t errsz);
/* the same for a file whose fingers alone are wanted (design --population, whose outputs are the
   design's): no [output] section needed, and those given are read and checked as ever */
int fc_population_load_fingers(const char *path, fc_population *p, fc_model *m, char *err, size_t errsz);

/* what fc_population_load allocated */
void fc_population_free(fc_population *p);

/* finger j's parameters (np values): the specimens' row j, or the distributions at the hash of
   (seed, j), rank-correlated when asked */
void fc_population_draw(const fc_population *p, long j, double *x);

/* ",%.10g" of v, ",unserved" for +inf (an assist no assist within the limits gives), or ","
   alone for NAN (no value) (the
   population's tables and their parts) */
void fc_population_csv_num(FILE *f, double v);

/* how many of the population's outputs are of that kind (FC_OUT_...) */
int fc_population_outputs_of(const fc_population *p, int kind);

/* the outputs' design files, freed (outputs may share one) */
void fc_population_free_designs(fc_population *p);

/* Morris trajectory t: each input's base level (0..levels-1), its step's sign (+1, -1: a step of
   levels/2 levels, half the unit interval), and the order the inputs are stepped in */
void fc_population_morris_trajectory(const fc_population *p, long t, int *base, int *sign, int *order);
/* Morris design: row m (of trajectories x (np + 1)) in the unit cube, u[np] */
void fc_population_morris_row(const fc_population *p, long m, double *u);

/* the value of u in [0,1) under the distribution (its inverse cumulative distribution) */
double fc_population_dist_quantile(const fc_dist *d, double u);

/* every output of one finger (the base model with values x[np] applied) into y (NAN where it
   failed); 0, or -1 when the parameters make an invalid model */
int fc_population_eval(const fc_model *base, const fc_population *p, const double *x, double *y);

typedef struct {
  int threads;            /* > 0 overrides the file's */
  int shard, nshards;     /* the shard-th of nshards slices (0 and 1: the whole run) */
  const char *checkpoint; /* a folder kept between runs, holding the checkpoint (NULL: none) */
  int resume;             /* continue from the checkpoint in it */
  long every;             /* fingers between checkpoints (0: the file's) */
  const fc_comm *comm;    /* ranks sharing the work (NULL: this process alone) */
  const fc_prov *prov;    /* the provenance of the tables (rank 0; NULL on the others) */
  FILE *log;              /* the headline numbers, a line per output (NULL: none) */
} fc_pop_run_opts;

/* run it and write fingers.csv, percentiles.csv, sobol.csv / morris.csv (with [sobol] /
   [morris]), figures and report.md into dir (a folder being written, as fc_outdir gives).
   With nshards > 1, only the shard's slice of the fingers and of the design rows, into
   fingers.csv, sobol_values.csv, morris_values.csv and shard.txt, for fc_population_merge.
   With a checkpoint folder, the rows done are kept there (appended, and a checkpoint state
   written atomically every `every` fingers), and resume continues from it: the tables are then
   the uninterrupted run's, byte for byte (their provenance the run that began them). With comm,
   rank 0 (dir given) hands out chunks of rows to every rank on request and writes them in order;
   the other ranks (dir NULL) evaluate what they are given. 0, or -1 with message (-4 when a write
   failed: a full disk) */
int fc_population_run(const fc_model *base, const fc_population *p, const char *dir, const fc_pop_run_opts *o,
                      char *err, size_t errsz);

/* the checkpoint in folder ck: 1 with the fingers and rows done (*done of *total) when it is
   this population's, 0 when there is none, -1 (with message) when it belongs to another run */
int fc_population_checkpoint_info(const fc_model *base, const fc_population *p, const fc_pop_run_opts *o, long *done,
                                  long *total, char *err, size_t errsz);

/* join the shards' folders (any order; together every finger and Sobol row exactly once) into dir:
   the whole run's fingers.csv, percentiles.csv, sobol.csv and report.md, the same values to the
   last digit. 0, or -1 with message (a missing, repeated or foreign shard) */
int fc_population_merge(const fc_model *base, const fc_population *p, const fc_prov *pv, const char *const *shards,
                        int nshards, const char *dir, char *err, size_t errsz);

/* a population run as a whole job: read the file, stage the output folder, keep the
 * checkpoint beside it, run (on this process, or as a rank of a distributed run), commit; the
 * same for `fingercap population`, `fingercap design --population`, `fingercap merge` and an
 * analysis file's `[analysis] type = population`. */

typedef struct {
  const char *out;     /* output folder (NULL: outputs/population/NAME[.shardIofN]) */
  int force;           /* replace an output folder, discard a checkpoint */
  int threads;         /* > 0 overrides the file's */
  int shard, nshards;  /* --shard I/N (nshards 0 or 1: the whole run) */
  int resume;          /* continue the checkpoint beside the output folder (none: start) */
  long every;          /* rows between checkpoints (0: the file's, 1000 by default) */
  const char *design;  /* a design file: the population's outputs are its assist torques */
  const fc_comm *comm; /* ranks (NULL: this process alone) */
  const fc_prov *prov; /* the command line recorded in the outputs (NULL: none) */
  FILE *log;           /* the headline numbers on the terminal (NULL: none) */
} fc_popjob_opts;

/* FC_RC_OK (the folder into shown), or what failed (fc_rc.h) with its message. On a rank other than
   0 nothing is written and nothing is printed. */
fc_rc fc_population_job(const char *file, const fc_popjob_opts *o, char *shown, size_t shownsz, char *err,
                        size_t errsz);
/* the shards' folders joined into the whole run's tables: FC_RC_OK, or FC_RC_BADINPUT with the message */
fc_rc fc_population_merge_job(const char *file, const char *const *shards, int nshards, const char *out, int force,
                              const fc_prov *prov, char *shown, size_t shownsz, char *err, size_t errsz);

/* a population's summaries, from every finger's and design row's outputs as the
 * tables print them: percentiles.csv (percentiles, the converged and failed counts, the share
 * meeting each requirement), sobol.csv, morris.csv, the figures (distributions.png,
 * sobol_OUTPUT.png, morris_OUTPUT.png) and report.md (which names the fingers that failed). */

typedef struct {
  int resumed;     /* the run was resumed from a checkpoint */
  long resumed_at; /* at this row */
  FILE *log;       /* the headline: each output's p5, median and p95, and the share meeting its requirement
                      (NULL: none) */
} fc_popsum_info;

/* all: fingers x nout (output-major: all[k * fingers + j]); ys: Sobol rows x nout (NULL without);
   ym: Morris rows x nout (NULL without). 0, or -1 with message */
int fc_population_sum_write(const fc_model *base, const fc_population *p, const fc_prov *pv, const char *dir,
                            const double *all, const double *ys, const double *ym, const fc_popsum_info *info,
                            char *err, size_t errsz);

/* the percentiles of the finite values v[n] (sorted in place; NAN last): q in [0,1], linear
   interpolation between order statistics; returns the count of finite values */
long fc_population_sum_sorted(double *v, long n);
double fc_population_sum_quantile(const double *sorted, long m, double q);

/* a population file's [population] (scope 1), [sobol] (2) and [morris] (4) keys, and an [output
   NAME] section's (fc_keys.h) */
extern const fc_key fc_population_keys[], fc_population_output_keys[];

#endif
