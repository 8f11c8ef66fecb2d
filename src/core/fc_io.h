/* fc_io.h: output files written atomically (a temporary file renamed into place, removed on any
 * failure, so an interrupted run never leaves a half-written table), the provenance every output
 * carries (version, command line, parameter checksum, seed), and a progress bar on stderr. */
#ifndef FC_IO_H
#define FC_IO_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef struct {
  FILE *f;
  char path[1024];
  char tmp[1100];
} fc_out;

/* the provenance of a run: what every output records so that it can be regenerated. The command
   line fills it; a job sets its model and seed once they are known, and hands it to every writer
   (no global state: two runs in one process carry their own). */
typedef struct fc_prov {
  char command[4096]; /* the command line, words separated by spaces */
  char model[64];     /* the model's name ("" before it is known) */
  uint64_t checksum;  /* the parameters' FNV-1a 64 checksum */
  long seed;
} fc_prov;
/* a provenance for the command line argv[0..argc) with no model yet */
void fc_prov_init(fc_prov *p, int argc, char **argv);
/* a job's own copy of the provenance it was given (NULL: empty fields), to set its model and
   seed in */
fc_prov fc_prov_of(const fc_prov *p);
/* the model and seed, once known */
void fc_prov_model(fc_prov *p, const char *model_name, uint64_t checksum, long seed);
/* "# fingercap 0.1.0 | model human | params fnv1a64:... | seed 1" and "# command: ..." lines,
   each with a prefix (p NULL: the same lines, empty) */
void fc_prov_write(FILE *f, const fc_prov *p, const char *prefix);
/* the provenance as PNG text chunks: fills keys/values (pointing into bufs), returns the count */
int fc_prov_chunks(const fc_prov *p, const char *keys[], const char *values[], char bufs[][512]);

/* path "-" writes to stdout directly */
int fc_out_open(fc_out *o, const char *path);
int fc_out_commit(fc_out *o); /* fclose + rename; -1 on any write error (the file is removed) */
void fc_out_abort(fc_out *o); /* remove the temporary file */
/* remove every uncommitted temporary file and staging folder, for the command line's signal thread (it
   is not async-signal-safe: no signal handler may call it; the library installs none) and its error exits */
void fc_out_cleanup_all(void);
/* the same before the process dies of a signal: nothing is made after it (fc_out_open and
   fc_outdir_begin wait for ever) */
void fc_out_cleanup_final(void);

/* an output folder that appears only when complete: its files are written into a staging folder
   DIR.partial-PID beside it (stage), renamed to DIR by fc_outdir_commit. An existing DIR is
   refused unless force, and force replaces only a folder fingercap wrote (it holds the mark
   file .fingercap-output, with the run's provenance) or an empty one. A staging folder whose
   run no longer exists (killed) is removed by the next run. 0, or -1 with a message. */
typedef struct {
  char dir[1024];
  char stage[1100];
  int replace;
} fc_outdir;
int fc_outdir_begin(fc_outdir *o, const char *dir, int force, char *err, size_t errsz);
int fc_outdir_commit(fc_outdir *o, const fc_prov *pv, char *err, size_t errsz); /* the mark file records pv */
void fc_outdir_abort(fc_outdir *o);                                             /* remove the staging folder */
/* the folder a writer should name in what it writes: DIR for its staging folder, else dir */
const char *fc_outdir_shown(const char *dir);
/* a folder and its parents (a sub-folder of a staging folder); 0, or -1 with a message */
int fc_mkdirs(const char *dir, char *err, size_t errsz);
/* a file in a folder: "dir/name" into buf */
const char *fc_path(char *buf, size_t n, const char *dir, const char *name);

/* FNV-1a 64, the checksum every provenance names: n bytes hashed on from h (FC_FNV_INIT to
   begin); an open file's bytes from its start (rewound after); a file's by its path, into *h
   (0, or -1 when it cannot be opened, *h as it was) */
#define FC_FNV_INIT 1469598103934665603ULL
uint64_t fc_fnv(uint64_t h, const void *bytes, size_t n);
uint64_t fc_fnv_stream(uint64_t h, FILE *f);
int fc_fnv_file(const char *path, uint64_t *h);

/* a text line's start past a UTF-8 byte order mark, which spreadsheets write at a file's start
   (a CSV saved as "CSV UTF-8"); the line itself where it has none */
static inline char *fc_skip_bom(char *s) {
  return (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF ? s + 3 : s;
}

/* progress bar on stderr when it is a terminal; silent otherwise */
void fc_progress(const char *what, long done, long total);
/* progress bars on (the command line turns them on; a library caller's process stays quiet) */
void fc_progress_enable(int on);
/* one bar for a run of many parts: until fc_progress_release, every bar is drawn on one line under
   this label ("validate: extensor 3/7"), the part's own bar beside it, and none ends its line (the
   release does); a hold within a hold keeps the outer label */
void fc_progress_hold(const char *label);
void fc_progress_release(void);
/* what a long run does after its bar reached its end ("reach: writing the tables and figures"), on a
   line of its own, so that it is never silent at 100 % */
void fc_progress_note(const char *what);

/* a long computation cancelled when whoever asked for it has gone: a probe set for the calling
   thread (the explorer's server: has the client closed its connection?), which loops ask between
   their items; 1 (and from then on) when the work is to stop, 0 without a probe */
void fc_cancel_set(int (*probe)(void *), void *arg);
int fc_cancel_requested(void);
/* remove a folder and everything in it (0, or -1) */
int fc_remove_tree(const char *path);

#endif
