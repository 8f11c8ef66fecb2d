/* fc_population.h: a population of fingers around a parameter set, and what its variability does
 * to the analyses (fingercap population POP.ini).
 *
 * A population file names a base model, a number of fingers, a seed, and distributions over named
 * parameters (the names of the fit: P.mcp, joint.pip.K, FDP.fmax, segment.middle, ...):
 *
 *   [population]  name, model, fingers, seed, threads
 *   [param NAME]  dist = uniform LO..HI | normal MEAN SD [LO..HI] | lognormal MEDIAN SIGMA [LO..HI]
 *                 (SIGMA of the logarithm; a range truncates the distribution)
 *   [output NAME] kind = maxforce, direction = palmar|dorsal|radial|ulnar|distal|proximal,
 *                 posture = P, definition = static (exact) | compliant, contact = pin|weld
 *                 kind = coupling_slope   (the DIP:PIP slope of the coupling protocol's flexion)
 *   [require]     OUTPUT = VALUE          (the share of fingers whose output is at least VALUE)
 *   [sobol]       samples = N, bootstrap = B   (first-order and total indices of every output)
 *
 * Finger j's parameters are a hash of (seed, j) through each distribution's inverse, so any finger
 * can be drawn alone (a shard draws the whole run's fingers); fingers are evaluated in parallel
 * within chunks and written in finger order, so the results are the same byte for byte whatever
 * the thread count or the sharding. A finger whose analysis does not converge has an empty value
 * and is counted. */
#ifndef FC_POPULATION_H
#define FC_POPULATION_H

#include <stddef.h>

#include "fc_fit.h"
#include "fc_sobol.h"

#define FC_POP_MAXP 20
#define FC_POP_MAXOUT 16

typedef enum { FC_DIST_UNIFORM = 0, FC_DIST_NORMAL, FC_DIST_LOGNORMAL } fc_dist_kind;
typedef enum { FC_OUT_MAXFORCE = 0, FC_OUT_COUPLING } fc_out_kind;

typedef struct {
  fc_dist_kind kind;
  double a, b;      /* uniform: lo, hi; normal: mean, sd; lognormal: median, sigma of the log */
  double lo, hi;    /* truncation (-inf, inf: none) */
} fc_dist;

typedef struct {
  char name[64];
  fc_out_kind kind;
  int dir;                 /* maxforce: fc_strict_name index */
  char posture[128];
  double q[4];
  int static_def;          /* 1 exact static set, 0 compliant */
  int contact;             /* compliant: FC_CONTACT_PIN or WELD */
  int has_req;
  double req;              /* at least this much */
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
} fc_population;

/* read a population file, resolving its names on the base model (opened into m, to be freed);
   0, or -1 with file:line: field: what was expected */
int fc_population_load(const char *path, fc_population *p, fc_model *m, char *err, size_t errsz);

/* the value of u in [0,1) under the distribution (its inverse cumulative distribution) */
double fc_dist_quantile(const fc_dist *d, double u);

/* every output of one finger (the base model with values x[np] applied) into y (NAN where it
   failed); 0, or -1 when the parameters make an invalid model */
int fc_population_eval(const fc_model *base, const fc_population *p, const double *x, double *y);

/* run it and write fingers.csv, percentiles.csv, sobol.csv (with [sobol]) and report.md into dir
   (a folder being written, as fc_outdir gives); threads > 0 overrides the file's. With nshards > 1,
   only shard `shard` (0-based): its slice of the fingers and of the Sobol rows into fingers.csv,
   sobol_values.csv and shard.txt, for fc_population_merge. Finger j's parameters depend on the
   seed and j only, so a shard draws exactly the whole run's fingers. 0, or -1 with message */
int fc_population_run(const fc_model *base, const fc_population *p, const char *dir, int threads, int shard, int nshards, char *err, size_t errsz);

/* join the shards' folders (any order; together every finger and Sobol row exactly once) into dir:
   the whole run's fingers.csv, percentiles.csv, sobol.csv and report.md, the same values to the
   last digit. 0, or -1 with message (a missing, repeated or foreign shard) */
int fc_population_merge(const fc_model *base, const fc_population *p, const char *const *shards, int nshards, const char *dir, char *err, size_t errsz);

#endif
