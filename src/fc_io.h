/* fc_io.h: output files written atomically (a temporary file renamed into place, removed on any
 * failure, so an interrupted run never leaves a half-written table), the provenance every output
 * carries (version, command line, parameter checksum, seed), and a progress bar on stderr. */
#ifndef FC_IO_H
#define FC_IO_H

#include <stdint.h>
#include <stdio.h>

typedef struct {
  FILE *f;
  char path[1024];
  char tmp[1100];
} fc_out;

/* the run's provenance, set once by main */
void fc_prov_set(int argc, char **argv, const char *model_name, uint64_t checksum, long seed);
const char *fc_prov_command(void);
/* update the model and seed once they are known */
void fc_prov_model(const char *model_name, uint64_t checksum, long seed);
/* "# fingercap 0.1.0 | model human fnv1a64:... | seed 1 | command: ..." lines with a prefix */
void fc_prov_write(FILE *f, const char *prefix);

/* the provenance as PNG text chunks: fills keys/values (pointing into bufs), returns the count */
int fc_prov_chunks(const char *keys[], const char *values[], char bufs[][512]);

/* path "-" writes to stdout directly */
int fc_out_open(fc_out *o, const char *path);
int fc_out_commit(fc_out *o);  /* fclose + rename; -1 on any write error (the file is removed) */
void fc_out_abort(fc_out *o);  /* remove the temporary file */
/* remove every uncommitted temporary file (signal handler and error exits) */
void fc_out_cleanup_all(void);

/* an output folder: created (with parents) when missing; an existing one is refused unless
   force. 0, or -1 with message. */
int fc_outdir_prepare(const char *dir, int force, char *err, size_t errsz);
/* a file in a folder: "dir/name" into buf */
const char *fc_path(char *buf, size_t n, const char *dir, const char *name);

/* progress bar on stderr when it is a terminal; silent otherwise */
void fc_progress(const char *what, long done, long total);

#endif
