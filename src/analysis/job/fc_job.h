/* fc_job.h: an analysis run as a user describes it, from an analysis file (INI) or from the
 * command line: its type (forces, reach, coupling), model, posture, tension bounds, sample
 * counts, seed, threads and output folder. Validated completely before anything is written. */
#ifndef FC_JOB_H
#define FC_JOB_H

#include <stddef.h>

#include "fc_keys.h"
#include "fc_rc.h"
#include "fc_net.h"
#include "fc_coupling.h"
#include "fc_reach.h"
#include <stdio.h>
#include "fc_io.h"

typedef enum {
  FC_JOB_FORCES = 0,
  FC_JOB_REACH,
  FC_JOB_COUPLING,
  FC_JOB_EXPERIMENT,
  FC_JOB_MAP,
  FC_JOB_FIT,
  FC_JOB_POPULATION
} fc_job_type;

typedef struct {
  fc_job_type type;
  char name[64];
  char model[512];
  char out[512];
  char posture[512];
  double tlo[FC_NT], thi[FC_NT]; /* N; NAN = the model's default */
  int without[FC_NT];
  fc_contact_kind contact;
  double k_env; /* 0 = the model's */
  int passive;
  /* forces, map, coupling: the other sets of the spread ("" the shipped ones, "none"), and a fit
     folder whose posterior draws join them ("" none); fc_job_sets_opt sets both */
  char compare[256];
  char posterior[512]; /* and a fit folder whose posterior draws join them ("" none) */
  int ab_mode;         /* forces: the static set's ab-ad balance, 0 free, 1 held, 2 tol (fc_forces_opts) */
  double ab_deg;
  int samples, threads, force, json;
  long seed;
  int space_excursion;      /* reach: sample excursions instead of tensions */
  int table_hdf5;           /* reach: the samples as samples.h5 instead of samples.csv */
  double exc_max;           /* reach: excursion box 0..exc_max mm */
  int fingers;              /* coupling population */
  fc_perturb pert;          /* coupling: how the population's fingers are drawn */
  double pull_fdp, pull_ed; /* coupling protocol: FDP pull to flex, ED pull to extend (mm) */
  int steps;                /* coupling: steady states per branch */
  int have_target;          /* forces: least-effort tensions for this fingertip force */
  double target[3];         /* N, base frame */
  /* experiment (a protocol of docs/model.md section 8) */
  int experiment;   /* FC_EXP_* of fc_experiment.h */
  char models[512]; /* comma-separated sets it runs with */
  int quick;        /* reduced size (the test suite) */
  /* map: posture grid */
  double mcp_lo, mcp_hi, pip_lo, pip_hi, step_deg; /* deg */
  int dip_fixed;                                   /* 0: DIP = dip_ratio x PIP; 1: DIP = dip_deg */
  double dip_ratio, dip_deg;
  int map_static; /* 0: the compliant zonotope; 1: the static set */
  /* fit: a fit file, optionally its base model replaced (model_given) or topologies ranked */
  char fit[512];
  /* population: a population file (beside the analysis file when relative) */
  char population[1100];
  char topologies[1024];
  int model_given;
  int propose; /* fit: the next experiment's loadings to list (0: none) */
  /* where the settings came from, for the messages of checks made once the model is open: the
     analysis file and the line of each key (0: the command line), and the file of the bounds */
  char src[512], bsrc[512];
  int line_posture, line_grid, line_dip;
  int contact_given, line_contact; /* contact named (by the file, at that line, or the command line) */
  int line_tlo[FC_NT], line_thi[FC_NT];
} fc_job;

/* "FILE:LINE: " for a setting read from a file at that line, "" for one from the command line */
void fc_job_where(const char *file, int line, char *buf, size_t n);

/* the [analysis] keys and the analysis commands' options (fc_keys.h), their scopes the types
   (fc_job_scope); a command takes the rows with an option within its type's scope */
extern const fc_key fc_job_keys[];
/* the row of an API argument (the option's name without its dashes, - as _: arm_sd is --arm-sd) among
   the options of an analysis type; NULL: none */
const fc_key *fc_job_arg_row(const char *arg, fc_job_type t);
/* a [bounds] section's keys: TENDON_min_N, TENDON_max_N for every known tendon */
extern const fc_key fc_job_bounds_keys[];
unsigned fc_job_scope(fc_job_type t);
/* every setting at the type's default (the table's) */
void fc_job_default(fc_job *j, fc_job_type type);
/* read an analysis file; 0, or -1 with "file:line: field: message" */
int fc_job_load(const char *path, fc_job *j, char *err, size_t errsz);
/* "FDP,LUM" into without[] (indexed by fc_known_tendon, like tlo / thi: the job is read before
   its model is open; fc_job_run maps them onto the model's tendons by name); 0 or -1 */
int fc_job_without(const char *list, int without[FC_NT], char *err, size_t errsz);
/* "LO..HI" (blanks allowed) with LO < HI: 0, or -1 */
int fc_job_parse_range(const char *s, double *lo, double *hi);
/* a [bounds] file: FDP_min_N = ..., FDP_max_N = ... */
int fc_job_bounds(const char *path, fc_job *j, char *err, size_t errsz);

/* the job's compare or posterior setting (key) from val: 0, or -1 with what was expected */
int fc_job_sets_opt(fc_job *j, const char *key, const char *val, char *err, size_t errsz);

/* running an analysis job: every input checked first (model, posture, bounds,
 * counts), the output folder prepared only then, the analysis run and its files written. */

/* the tension box of a job on model m: [floor, maximal force] unless its bounds say otherwise, a tendon
   taken out (without) held at the floor (without[t] set); FC_RC_BADINPUT with err where a bound or a
   removed tendon names no tendon of m, or a box is empty */
fc_rc fc_job_tensions(const fc_job *j, const fc_model *m, double lo[FC_NT], double hi[FC_NT], int without[FC_NT],
                      char *err, size_t errsz);
/* FC_RC_OK, or what failed (fc_rc.h: bad input, not converged, out of memory, I/O) with err. The
   job's JSON (with json) and what it did (the folder written) go to out (NULL: nowhere); the
   library itself prints nothing. The files record prov's command line (NULL: none) with the
   job's model and seed. */
fc_rc fc_job_run(const fc_job *j, const fc_prov *prov, FILE *out, char *err, size_t errsz);

#endif
