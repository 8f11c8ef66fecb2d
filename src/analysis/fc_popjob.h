/* fc_popjob.h: a population run as a whole job: read the file, stage the output folder, keep the
 * checkpoint beside it, run (on this process, or as a rank of a distributed run), commit; the
 * same for `fingercap population`, `fingercap design --population`, `fingercap merge` and an
 * analysis file's `[analysis] type = population`. */
#ifndef FC_POPJOB_H
#define FC_POPJOB_H

#include <stddef.h>

#include "fc_comm.h"
#include "fc_io.h"

typedef struct {
  const char *out;          /* output folder (NULL: outputs/population/NAME[.shardIofN]) */
  int force;                /* replace an output folder, discard a checkpoint */
  int threads;              /* > 0 overrides the file's */
  int shard, nshards;       /* --shard I/N (nshards 0 or 1: the whole run) */
  int resume;               /* continue the checkpoint beside the output folder (none: start) */
  long every;               /* rows between checkpoints (0: the file's, 1000 by default) */
  const char *design;       /* a design file: the population's outputs are its assist torques */
  const fc_comm *comm;      /* ranks (NULL: this process alone) */
  const fc_prov *prov;      /* the command line recorded in the outputs (NULL: none) */
} fc_popjob_opts;

/* 0 done (the folder into shown), 2 bad input (message), 3 the run failed (message). On a
   rank other than 0 nothing is written and nothing is printed. */
int fc_population_job(const char *file, const fc_popjob_opts *o, char *shown, size_t shownsz, char *err, size_t errsz);
/* the shards' folders joined into the whole run's tables: 0, 2 (message) */
int fc_population_merge_job(const char *file, const char *const *shards, int nshards, const char *out, int force, const fc_prov *prov, char *shown,
                            size_t shownsz, char *err, size_t errsz);

#endif
