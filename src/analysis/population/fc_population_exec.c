/* fc_population_exec.c: running a population (fc_population_run): the rows of the run (its fingers, then
 * the Sobol and Morris designs' rows) evaluated in chunks, on threads, on ranks, written in row
 * order to files that a checkpoint records, and the summaries; and merging shards.
 *
 * Rows. Row i of the run is finger f0 + i for i < nf, then Sobol row r0 + (i - nf), then Morris
 * row m0 + (i - nf - nr). A row's parameters depend on the population and its index only, and a
 * row's outputs on its parameters only, so that any process can evaluate any row.
 *
 * Files. Rows are appended, in order, to three "part" files (fingers: the rows of fingers.csv;
 * Sobol and Morris rows: their outputs), in the checkpoint folder when there is one. Every
 * `every` fingers they are flushed to disk and the checkpoint state (its rows, the parts' byte
 * lengths, the run's key and command line) is written to a temporary file and renamed over the
 * old. A run killed at any moment leaves a state that matches a prefix of each part; --resume cuts
 * the parts back to it, reads the values back and goes on from its rows.
 *
 * Ranks. Rank 0 hands out chunks of rows: every other rank asks for two to begin with, and asks
 * for one more with each chunk's outputs it sends back (so that it always holds one in reserve);
 * rank 0 evaluates chunks itself, and between its rows answers the others (from its first thread
 * only). Outputs arrive out of order and are written in order. A rank is told to stop with an
 * empty chunk; it stops after its second. */
#include "fc_population.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "fc_ini.h"
#include "fc_io.h"

#define CHUNK 256    /* rows a chunk on one process */
#define MPI_CHUNK 16 /* rows a chunk handed to a rank */
#define TAG_READY 1
#define TAG_RESULT 2
#define TAG_WORK 3

enum { PART_FINGERS = 0, PART_SOBOL, PART_MORRIS };
static const char *const part_name[3] = {"fingers.part", "sobol.part", "morris.part"};

typedef struct {
  const fc_model *base;
  const fc_population *p;
  long f0, nf, r0, nr, m0, nm, total;
  double *pts; /* the Saltelli base points */
  /* rank 0: the parts, the values as printed, the checkpoint */
  const char *work; /* the folder of the parts */
  const char *ck;   /* the checkpoint folder (NULL: none) */
  FILE *part[3];
  long bytes[3];
  double *all, *ys, *ym; /* fingers x nout (output-major), Sobol rows x nout, Morris rows x nout */
  long done, last_ck, every;
  int ioerr;
  fc_prov pv; /* the provenance of every table (a resumed run's: the command that began it) */
  uint64_t key;
} prun;

/* ---------------------------------------------------------------- a row */

static void row_x(const prun *R, long i, double *x) {
  const fc_population *p = R->p;
  double u[FC_POP_MAXP];
  if (i < R->nf) {
    fc_population_draw(p, R->f0 + i, x);
    return;
  }
  if (i < R->nf + R->nr) fc_sample_saltelli_row(p->sobol_n, p->np, R->pts, R->r0 + i - R->nf, u);
  else fc_population_morris_row(p, R->m0 + i - R->nf - R->nr, u);
  for (int k = 0; k < p->np; k++) x[k] = fc_population_dist_quantile(&p->dist[k], u[k]);
}

typedef void (*poll_fn)(void *);

/* rows i0 .. i0 + n - 1 into y[n][nout], on threads; poll (when given) called by the first thread
   between its rows */
static void eval_chunk(const prun *R, long i0, int n, double *y, int threads, poll_fn poll, void *pc) {
  const fc_population *p = R->p;
  (void)threads; /* used by the OpenMP pragma only */
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < n; i++) {
    double x[FC_POP_MAXP];
    row_x(R, i0 + i, x);
    fc_population_eval(R->base, p, x, y + (size_t)i * p->nout);
    int first = 1;
#ifdef _OPENMP
    first = omp_get_thread_num() == 0;
#endif
    if (poll && first) poll(pc);
  }
}

/* ---------------------------------------------------------------- writing rows, checkpoints */

/* a value as the tables print it (%.10g read back): what every summary is computed from, so that
   a merge of shards or a resumed run, which read the tables back, gives the same summaries */
static double as_printed(double v) {
  if (!isfinite(v)) return v > 0 ? v : NAN; /* +inf printed "unserved" */
  char b[40];
  snprintf(b, sizeof b, "%.10g", v);
  return fc_ini_strtod(b, NULL);
}

static void fingers_header(FILE *f, const fc_prov *pv, const fc_population *p) {
  fc_prov_write(f, pv, "# ");
  fprintf(f, "# one finger a row: its parameters (%s) and outputs; empty where an analysis did not converge%s\nfinger",
          p->specimens[0] ? "the specimens' file" : "drawn from the file's distributions",
          fc_population_outputs_of(p, FC_OUT_ASSIST)
              ? "; unserved: an assist no assist within the design's limits gives"
              : "");
  for (int k = 0; k < p->np; k++) fprintf(f, ",%s", p->par[k].name);
  for (int k = 0; k < p->nout; k++) fprintf(f, ",%s", p->out[k].name);
  fprintf(f, "\n");
}

static void values_header(FILE *f, const fc_prov *pv, const fc_population *p) {
  fc_prov_write(f, pv, "# ");
  fprintf(f, "row");
  for (int k = 0; k < p->nout; k++) fprintf(f, ",%s", p->out[k].name);
  fprintf(f, "\n");
}

/* the population's key: what its every value depends on. The population file's bytes, the
   specimens' values, each output's posture and design file, and the model's checksum: a shard,
   a checkpoint or a resumed run of another population (an edited file, other specimens, a
   posture or design file changed since) is refused instead of joined */
static uint64_t pop_key(const fc_model *base, const fc_population *p) {
  uint64_t h = FC_FNV_INIT;
  if (fc_fnv_file(p->path, &h)) h = fc_fnv(h, "(unreadable)", 12);
  if (p->spec) h = fc_fnv(h, p->spec, sizeof(double) * (size_t)p->fingers * (size_t)p->np);
  for (int k = 0; k < p->nout; k++) {
    h = fc_fnv(h, p->out[k].q, sizeof p->out[k].q);
    char dp[1200]; /* the loader read the design file from this path (one too long was refused there) */
    if (p->out[k].design[0] && !fc_ini_path_beside(dp, sizeof dp, p->path, p->out[k].design) && fc_fnv_file(dp, &h))
      h = fc_fnv(h, "(unreadable)", 12);
  }
  return h ^ base->checksum;
}

/* the run's key: the population's and the slice */
static uint64_t run_key(const fc_model *base, const fc_population *p, const fc_pop_run_opts *o) {
  long v[3] = {o->shard, o->nshards, 0};
  return fc_fnv(pop_key(base, p), v, sizeof v);
}

static int write_state(prun *R) {
  for (int k = 0; k < 3; k++)
    if (R->part[k]) {
      if (fflush(R->part[k]) || fsync(fileno(R->part[k]))) return -1;
      R->bytes[k] = ftell(R->part[k]);
    }
  char path[1200], tmp[1300];
  snprintf(path, sizeof path, "%s/checkpoint.txt", R->ck);
  snprintf(tmp, sizeof tmp, "%s.tmp-%ld", path, (long)getpid());
  FILE *f = fopen(tmp, "w");
  if (!f) return -1;
  fprintf(f, "fingercap population checkpoint\nkey %016llx\nrows %ld of %ld\nbytes %ld %ld %ld\ncommand %s\n",
          (unsigned long long)R->key, R->done, R->total, R->bytes[0], R->bytes[1], R->bytes[2], R->pv.command);
  int bad = ferror(f) != 0;
  bad |= fflush(f) != 0 || fsync(fileno(f)) != 0;
  bad |= fclose(f) != 0;
  if (bad || rename(tmp, path)) {
    unlink(tmp);
    return -1;
  }
  R->last_ck = R->done;
  return 0;
}

/* rows i0 .. i0 + n - 1 done (their outputs y): appended to their parts, kept as printed */
static void deliver(prun *R, long i0, int n, const double *y) {
  const fc_population *p = R->p;
  const int no = p->nout;
  for (int i = 0; i < n; i++) {
    long r = i0 + i;
    const double *yr = y + (size_t)i * no;
    if (r < R->nf) {
      double x[FC_POP_MAXP];
      fc_population_draw(p, R->f0 + r, x);
      FILE *f = R->part[PART_FINGERS];
      fprintf(f, "%ld", R->f0 + r);
      for (int k = 0; k < p->np; k++) fc_population_csv_num(f, x[k]);
      for (int k = 0; k < no; k++) {
        fc_population_csv_num(f, yr[k]);
        R->all[(size_t)k * R->nf + r] = as_printed(yr[k]);
      }
      fprintf(f, "\n");
    } else {
      int sob = r < R->nf + R->nr;
      long j = sob ? R->r0 + r - R->nf : R->m0 + r - R->nf - R->nr;
      double *dst = sob ? R->ys + (size_t)(r - R->nf) * no : R->ym + (size_t)(r - R->nf - R->nr) * no;
      FILE *f = R->part[sob ? PART_SOBOL : PART_MORRIS];
      fprintf(f, "%ld", j);
      for (int k = 0; k < no; k++) {
        fc_population_csv_num(f, yr[k]);
        dst[k] = as_printed(yr[k]);
      }
      fprintf(f, "\n");
    }
  }
  R->done = i0 + n;
  for (int k = 0; k < 3; k++)
    if (R->part[k] && ferror(R->part[k])) R->ioerr = 1;
  /* a checkpoint every `every` fingers' worth of rows, and at the end */
  if (R->ck && !R->ioerr && (R->done - R->last_ck >= R->every || R->done == R->total) && write_state(R)) R->ioerr = 1;
  fc_progress("population", R->done, R->total);
}

/* the k-th comma field of a line as a number (NAN when empty, +inf for "unserved"); a field that is
   none of these, a decimal number the tables print, sets *bad (abc was read as 0, nan and 1e308 taken) */
static double field_num(const char *line, int k, int *bad) {
  const char *c = line;
  for (int i = 0; i < k && c; i++) {
    c = strchr(c, ',');
    if (c) c++;
  }
  if (!c || *c == ',' || *c == '\n' || *c == '\r' || !*c) return NAN;
  if (!strncmp(c, "unserved", 8) && (c[8] == ',' || c[8] == '\n' || c[8] == '\r' || !c[8])) return INFINITY;
  char *e;
  const double v = fc_ini_strtod(c, &e);
  if (e == c || (*e != ',' && *e != '\n' && *e != '\r' && *e) || !isfinite(v) || fabs(v) > 1e300) *bad = 1;
  return v;
}

/* ---------------------------------------------------------------- the checkpoint */

typedef struct {
  uint64_t key;
  long rows, total, bytes[3];
  char command[4096];
} ckstate;

static int read_state(const char *ck, ckstate *s) {
  char path[1200], line[4200];
  snprintf(path, sizeof path, "%s/checkpoint.txt", ck);
  FILE *f = fopen(path, "r");
  if (!f) return 0;
  memset(s, 0, sizeof *s);
  int have = 0;
  unsigned long long k;
  while (fgets(line, sizeof line, f)) {
    if (sscanf(line, "key %llx", &k) == 1) {
      s->key = k;
      have |= 1;
    } else if (sscanf(line, "rows %ld of %ld", &s->rows, &s->total) == 2) have |= 2;
    else if (sscanf(line, "bytes %ld %ld %ld", &s->bytes[0], &s->bytes[1], &s->bytes[2]) == 3) have |= 4;
    else if (!strncmp(line, "command ", 8)) {
      snprintf(s->command, sizeof s->command, "%.4095s", line + 8);
      s->command[strcspn(s->command, "\n")] = 0;
      have |= 8;
    }
  }
  fclose(f);
  return have == 15 ? 1 : -1;
}

static void slice(const fc_population *p, const fc_pop_run_opts *o, long *f0, long *nf, long *r0, long *nr, long *m0,
                  long *nm) {
  int s = o->nshards > 1 ? o->shard : 0, ns = o->nshards > 1 ? o->nshards : 1;
  long rows = p->sobol_n > 0 ? (long)p->sobol_n * (p->np + 2) : 0, mrows = (long)p->morris_r * (p->np + 1);
  *f0 = p->fingers * s / ns;
  *nf = p->fingers * (s + 1) / ns - *f0;
  *r0 = rows * s / ns;
  *nr = rows * (s + 1) / ns - *r0;
  *m0 = mrows * s / ns;
  *nm = mrows * (s + 1) / ns - *m0;
}

/* the rows a part holds at a checkpoint of `rows` rows */
static long part_want(int k, long rows, long nf, long nr) {
  long w = k == PART_FINGERS ? rows : k == PART_SOBOL ? rows - nf : rows - nf - nr;
  long lim = k == PART_FINGERS ? nf : k == PART_SOBOL ? nr : -1;
  if (w < 0) w = 0;
  if (lim >= 0 && w > lim) w = lim;
  return w;
}

/* part k's rows within its first `bytes` bytes: each numbered in order from `base` (at most
   `lim` of them), each value a number the tables print; the values into dst (the run's layout)
   when it is not NULL. The rows read, or -1 when the part is not what its checkpoint says. */
static long read_part(const fc_population *p, int k, const char *path, long bytes, long base, long lim, long nf,
                      double *dst) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char *line = NULL;
  size_t cap = 0;
  long n = 0, at = 0;
  ssize_t len;
  int header = 1;
  while (at < bytes && (len = getline(&line, &cap, f)) > 0) {
    at += len;
    if (at > bytes || line[len - 1] != '\n') { /* a row cut at the checkpoint's length */
      n = -1;
      break;
    }
    if (line[0] == '#') continue;
    if (header) {
      header = 0;
      continue;
    }
    char *e;
    long j = strtol(line, &e, 10);
    if (e == line || *e != ',' || j != base + n || n >= lim) {
      n = -1;
      break;
    }
    int bad = 0;
    const int first = k == PART_FINGERS ? 1 + p->np : 1;
    for (int q = 0; q < p->nout; q++) {
      double v = field_num(line, first + q, &bad);
      if (dst && k == PART_FINGERS) dst[(size_t)q * nf + n] = v;
      else if (dst) dst[(size_t)n * p->nout + q] = v;
    }
    if (bad) {
      n = -1;
      break;
    }
    n++;
  }
  free(line);
  fclose(f);
  return at == bytes ? n : -1;
}

/* a checkpoint's state and parts checked against the run it is to continue, before anything is
   changed: 0 when it is whole, -1 (with why) otherwise */
static int check_state(const char *ck, const fc_population *p, const fc_pop_run_opts *o, const ckstate *s, char *err,
                       size_t errsz) {
  long f0, nf, r0, nr, m0, nm;
  slice(p, o, &f0, &nf, &r0, &nr, &m0, &nm);
  const long total = nf + nr + nm, base[3] = {f0, r0, m0}, lim[3] = {nf, nr, nm};
  if (s->total != total || s->rows < 0 || s->rows > total) {
    snprintf(err, errsz, "%s/checkpoint.txt: damaged: rows %ld of %ld, where this run has %ld rows", ck, s->rows,
             s->total, total);
    return -1;
  }
  for (int k = 0; k < 3; k++) {
    if (!lim[k]) continue;
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", ck, part_name[k]);
    struct stat st;
    const long want = part_want(k, s->rows, nf, nr);
    if (stat(path, &st)) {
      snprintf(err, errsz, "%s: damaged: missing", path);
      return -1;
    }
    if (s->bytes[k] < 0 || (long)st.st_size < s->bytes[k]) {
      snprintf(err, errsz, "%s: damaged: %ld bytes long, where its checkpoint says %ld", path, (long)st.st_size,
               s->bytes[k]);
      return -1;
    }
    if (read_part(p, k, path, s->bytes[k], base[k], lim[k], nf, NULL) != want) {
      snprintf(err, errsz, "%s: damaged: its first %ld bytes do not hold the %ld rows its checkpoint says", path,
               s->bytes[k], want);
      return -1;
    }
  }
  return 0;
}

int fc_population_checkpoint_info(const fc_model *base, const fc_population *p, const fc_pop_run_opts *o, long *done,
                                  long *total, char *err, size_t errsz) {
  ckstate s;
  int rc = o->checkpoint ? read_state(o->checkpoint, &s) : 0;
  if (rc <= 0) {
    if (rc < 0)
      snprintf(err, errsz, "%s/checkpoint.txt: not a checkpoint of fingercap population (damaged?)", o->checkpoint);
    return rc;
  }
  if (s.key != run_key(base, p, o)) {
    snprintf(err, errsz,
             "%s: the checkpoint of another run (the population file, its model or the shard changed since: %s)",
             o->checkpoint, s.command);
    return -1;
  }
  if (check_state(o->checkpoint, p, o, &s, err, errsz)) return -1;
  *done = s.rows;
  *total = s.total;
  return 1;
}

/* cut the parts back to the checkpoint (checked whole by check_state first) and read their values back */
static int resume_parts(prun *R, const ckstate *s, char *err, size_t errsz) {
  const fc_population *p = R->p;
  for (int k = 0; k < 3; k++) {
    if (!R->part[k]) continue;
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", R->work, part_name[k]);
    fclose(R->part[k]);
    R->part[k] = NULL;
    if (truncate(path, s->bytes[k])) {
      snprintf(err, errsz, "%s: cannot cut back to the checkpoint: %s", path, strerror(errno));
      return -1;
    }
    const long base = k == PART_FINGERS ? R->f0
                      : k == PART_SOBOL ? R->r0
                                        : R->m0,
               lim = k == PART_FINGERS ? R->nf
                     : k == PART_SOBOL ? R->nr
                                       : R->nm,
               want = part_want(k, s->rows, R->nf, R->nr);
    double *dst = k == PART_FINGERS ? R->all : k == PART_SOBOL ? R->ys : R->ym;
    if (read_part(p, k, path, s->bytes[k], base, lim, R->nf, dst) != want) {
      snprintf(err, errsz, "%s: does not hold the %ld rows its checkpoint says", path, want);
      return -1;
    }
    if (!(R->part[k] = fopen(path, "a"))) {
      snprintf(err, errsz, "%s: cannot append", path);
      return -1;
    }
    R->bytes[k] = s->bytes[k];
  }
  R->done = R->last_ck = s->rows;
  return 0;
}

/* ---------------------------------------------------------------- one process */

static int run_local(prun *R, int threads, char *err, size_t errsz) {
  const int no = R->p->nout;
  double *y = malloc(sizeof(double) * CHUNK * (size_t)no);
  if (!y) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  for (long c0 = R->done; c0 < R->total && !R->ioerr;) {
    int n = (int)(R->total - c0 < CHUNK ? R->total - c0 : CHUNK);
    /* a chunk does not cross a checkpoint, so that the checkpoints fall where they would on ranks */
    long next_ck = R->ck ? R->last_ck + R->every : R->total;
    if (next_ck > c0 && c0 + n > next_ck) n = (int)(next_ck - c0);
    eval_chunk(R, c0, n, y, threads, NULL, NULL);
    deliver(R, c0, n, y);
    c0 += n;
  }
  free(y);
  return 0;
}

/* ---------------------------------------------------------------- ranks */

typedef struct {
  long i0;
  int n;
  double *y;
} chunk;

typedef struct {
  prun *R;
  const fc_comm *c;
  long next;   /* the next row to hand out */
  int *stops;  /* empty chunks sent to each rank */
  chunk *pend; /* outputs waiting for the rows before them */
  int npend, cap;
  double *msg;
  int msgcap;
} master;

static void flush_pending(master *M) {
  for (int moved = 1; moved;) {
    moved = 0;
    for (int i = 0; i < M->npend; i++)
      if (M->pend[i].i0 == M->R->done) {
        deliver(M->R, M->pend[i].i0, M->pend[i].n, M->pend[i].y);
        free(M->pend[i].y);
        M->pend[i] = M->pend[--M->npend];
        moved = 1;
        break;
      }
  }
}

static void add_pending(master *M, long i0, int n, const double *y) {
  if (M->npend == M->cap) {
    M->cap = M->cap ? 2 * M->cap : 16;
    M->pend = realloc(M->pend, sizeof(chunk) * (size_t)M->cap);
  }
  chunk *c = &M->pend[M->npend++];
  c->i0 = i0;
  c->n = n;
  c->y = malloc(sizeof(double) * (size_t)n * (size_t)M->R->p->nout + 1);
  memcpy(c->y, y, sizeof(double) * (size_t)n * (size_t)M->R->p->nout);
  flush_pending(M);
}

/* the next chunk's rows: MPI_CHUNK, not crossing a checkpoint */
static int take(master *M, long *i0) {
  prun *R = M->R;
  if (M->next >= R->total) return 0;
  /* guided: smaller chunks as the rows run out, so that the ranks finish together */
  long left = R->total - M->next, n = left / (2 * M->c->size);
  if (n > MPI_CHUNK) n = MPI_CHUNK;
  if (n < 1) n = 1;
  if (R->ck) {
    long b = (M->next / R->every + 1) * R->every; /* checkpoints at multiples of every (from the resumed row too) */
    if (M->next + n > b) n = b - M->next;
  }
  *i0 = M->next;
  M->next += n;
  return (int)n;
}

static void serve_one(master *M, int src, int tag, int n) {
  if (n + 1 > M->msgcap) {
    M->msgcap = n + 1;
    M->msg = realloc(M->msg, sizeof(double) * (size_t)M->msgcap);
  }
  M->c->recv(src, tag, M->msg, n);
  if (tag == TAG_RESULT && n >= 2) add_pending(M, (long)M->msg[0], (int)M->msg[1], M->msg + 2);
  double hdr[2] = {0, 0};
  long i0;
  int m = take(M, &i0);
  if (m) {
    hdr[0] = (double)i0;
    hdr[1] = m;
  } else M->stops[src]++;
  M->c->send(src, TAG_WORK, hdr, 2);
}

static void poll_master(void *u) {
  master *M = u;
  int src, tag, n;
  while (M->c->probe(0, &src, &tag, &n)) serve_one(M, src, tag, n);
}

static int stopped_all(const master *M) {
  for (int r = 1; r < M->c->size; r++)
    if (M->stops[r] < 2) return 0;
  return 1;
}

static int run_master(prun *R, const fc_comm *c, int threads, char *err, size_t errsz) {
  master M = {R, c, R->done, calloc((size_t)c->size, sizeof(int)), NULL, 0, 0, NULL, 0};
  double *y = malloc(sizeof(double) * MPI_CHUNK * (size_t)R->p->nout);
  if (!M.stops || !y) {
    free(M.stops);
    free(y);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  for (;;) {
    poll_master(&M);
    long i0;
    int n = take(&M, &i0);
    if (n) {
      eval_chunk(R, i0, n, y, threads, poll_master, &M);
      add_pending(&M, i0, n, y);
      continue;
    }
    if (R->done == R->total && stopped_all(&M)) break;
    int src, tag, len;
    if (c->probe(1, &src, &tag, &len)) serve_one(&M, src, tag, len);
  }
  free(M.stops);
  free(M.pend);
  free(M.msg);
  free(y);
  return 0;
}

static int run_worker(prun *R, const fc_comm *c, int threads) {
  const int no = R->p->nout;
  double *msg = malloc(sizeof(double) * (2 + MPI_CHUNK * (size_t)no)), hdr[2] = {0, 0};
  if (!msg) c->abort(1);
  c->send(0, TAG_READY, hdr, 0);
  c->send(0, TAG_READY, hdr, 0);
  for (int stops = 0; stops < 2;) {
    int src, tag, n;
    c->probe(1, &src, &tag, &n);
    c->recv(src, tag, hdr, 2);
    int m = (int)hdr[1];
    if (m <= 0) {
      stops++;
      continue;
    }
    eval_chunk(R, (long)hdr[0], m, msg + 2, threads, NULL, NULL);
    msg[0] = hdr[0];
    msg[1] = m;
    c->send(0, TAG_RESULT, msg, 2 + m * no);
  }
  free(msg);
  return 0;
}

/* ---------------------------------------------------------------- the run */

static int link_or_copy(const char *from, const char *to) {
  unlink(to);
  if (link(from, to) == 0) return 0;
  FILE *a = fopen(from, "rb");
  fc_out o;
  if (!a || fc_out_open(&o, to)) {
    if (a) fclose(a);
    return -1;
  }
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, a)) > 0) fwrite(buf, 1, n, o.f);
  fclose(a);
  return fc_out_commit(&o);
}

int fc_population_run(const fc_model *base, const fc_population *p, const char *dir, const fc_pop_run_opts *opt,
                      char *err, size_t errsz) {
  fc_pop_run_opts o0 = {0};
  const fc_pop_run_opts *o = opt ? opt : &o0;
  int threads = o->threads > 0 ? o->threads : p->threads;
  const int no = p->nout;
  prun R;
  memset(&R, 0, sizeof R);
  R.base = base;
  R.p = p;
  slice(p, o, &R.f0, &R.nf, &R.r0, &R.nr, &R.m0, &R.nm);
  R.total = R.nf + R.nr + R.nm;
  if (p->sobol_n > 0) {
    R.pts = malloc(sizeof(double) * (size_t)p->sobol_n * 2 * (size_t)p->np);
    if (!R.pts) {
      snprintf(err, errsz, "out of memory");
      return -1;
    }
    fc_sample_saltelli_points(p->sobol_n, p->np, p->seed, R.pts);
  }
  const fc_comm *c = o->comm && o->comm->size > 1 ? o->comm : NULL;
  if (c && c->rank != 0) {
    run_worker(&R, c, threads);
    free(R.pts);
    return 0;
  }

  int rc = -1;
  R.work = o->checkpoint ? o->checkpoint : dir;
  R.ck = o->checkpoint;
  R.every = o->every > 0 ? o->every : p->checkpoint;
  if (R.every < 1) R.every = 1;
  R.key = run_key(base, p, o);
  R.pv = fc_prov_of(o->prov);
  R.all = malloc(sizeof(double) * (size_t)(R.nf ? R.nf : 1) * no);
  R.ys = malloc(sizeof(double) * (size_t)(R.nr ? R.nr : 1) * no);
  R.ym = malloc(sizeof(double) * (size_t)(R.nm ? R.nm : 1) * no);
  if (!R.all || !R.ys || !R.ym) {
    snprintf(err, errsz, "out of memory");
    goto out;
  }
  ckstate st;
  int resumed = 0;
  if (o->checkpoint && fc_mkdirs(o->checkpoint, err, errsz)) goto out;
  if (o->resume) {
    int k = read_state(o->checkpoint, &st);
    if (k < 0) {
      snprintf(err, errsz, "%s/checkpoint.txt: damaged", o->checkpoint);
      goto out;
    }
    if (k > 0 && st.key != R.key) {
      snprintf(err, errsz, "%s: the checkpoint of another run (%s)", o->checkpoint, st.command);
      goto out;
    }
    if (k > 0 && check_state(o->checkpoint, p, o, &st, err, errsz)) goto out;
    if (k > 0) {
      resumed = 1;
      /* the tables are the run's that began them: its command line in their provenance */
      snprintf(R.pv.command, sizeof R.pv.command, "%s", st.command);
    }
  }
  for (int k = 0; k < 3; k++) {
    long rows = k == PART_FINGERS ? R.nf : k == PART_SOBOL ? R.nr : R.nm;
    if (!rows) continue;
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", R.work, part_name[k]);
    if (resumed) {
      if (!(R.part[k] = fopen(path, "a"))) {
        snprintf(err, errsz, "%s: the checkpoint's rows are missing", path);
        goto out;
      }
      continue;
    }
    if (!(R.part[k] = fopen(path, "w"))) {
      snprintf(err, errsz, "%s: cannot write: %s", path, strerror(errno));
      R.ioerr = 1;
      goto out;
    }
    if (k == PART_FINGERS) fingers_header(R.part[k], &R.pv, p);
    else values_header(R.part[k], &R.pv, p);
  }
  if (resumed && resume_parts(&R, &st, err, errsz)) goto out;
  if (R.ck && !resumed && write_state(&R)) {
    snprintf(err, errsz, "%s: cannot write the checkpoint", R.ck);
    R.ioerr = 1;
    goto out;
  }
  fc_progress("population", R.done, R.total); /* the bar's start, for its rate */
  if (c) rc = run_master(&R, c, threads, err, errsz);
  else rc = run_local(&R, threads, err, errsz);
  if (rc) goto out;
  rc = -1;
  for (int k = 0; k < 3; k++)
    if (R.part[k]) {
      if (fclose(R.part[k])) R.ioerr = 1;
      R.part[k] = NULL;
    }
  if (R.ioerr) {
    snprintf(err, errsz, "%s: write failed (disk full?)", R.work);
    goto out;
  }
  /* the tables from the parts */
  char from[1200], to[1200];
  snprintf(from, sizeof from, "%s/%s", R.work, part_name[PART_FINGERS]);
  if (R.nf && link_or_copy(from, fc_path(to, sizeof to, dir, "fingers.csv"))) {
    snprintf(err, errsz, "%s: cannot write", to);
    R.ioerr = 1;
    goto out;
  }
  if (o->nshards > 1) {
    static const char *const vname[3] = {NULL, "sobol_values.csv", "morris_values.csv"};
    for (int k = 1; k < 3; k++) {
      long rows = k == PART_SOBOL ? (p->sobol_n > 0) : (p->morris_r > 0);
      if (!rows) continue;
      snprintf(from, sizeof from, "%s/%s", R.work, part_name[k]);
      if ((k == PART_SOBOL ? R.nr : R.nm) == 0) {
        FILE *f = fopen(from, "w");
        if (f) {
          values_header(f, &R.pv, p);
          fclose(f);
        }
      }
      if (link_or_copy(from, fc_path(to, sizeof to, dir, vname[k]))) {
        snprintf(err, errsz, "%s: cannot write", to);
        R.ioerr = 1;
        goto out;
      }
    }
    fc_out fo;
    if (fc_out_open(&fo, fc_path(to, sizeof to, dir, "shard.txt"))) {
      snprintf(err, errsz, "%s: cannot write", to);
      R.ioerr = 1;
      goto out;
    }
    fc_prov_write(fo.f, &R.pv, "# ");
    fprintf(fo.f, "population %016llx\n", (unsigned long long)pop_key(base, p));
    fprintf(fo.f, "shard %d of %d\nfingers %ld %ld of %ld\nsobol_rows %ld %ld of %ld\nmorris_rows %ld %ld of %ld\n",
            o->shard, o->nshards, R.f0, R.f0 + R.nf, p->fingers, R.r0, R.r0 + R.nr,
            p->sobol_n > 0 ? (long)p->sobol_n * (p->np + 2) : 0, R.m0, R.m0 + R.nm, (long)p->morris_r * (p->np + 1));
    if (fc_out_commit(&fo)) {
      snprintf(err, errsz, "%s: write failed", to);
      R.ioerr = 1;
      goto out;
    }
    rc = 0;
  } else {
    fc_popsum_info info = {resumed, resumed ? st.rows : 0, o->log};
    rc = fc_population_sum_write(base, p, &R.pv, dir, R.all, R.ys, R.ym, &info, err, errsz);
  }
  if (!rc && !R.ck)
    for (int k = 0; k < 3; k++) {
      snprintf(from, sizeof from, "%s/%s", R.work, part_name[k]);
      unlink(from);
    }
out:
  for (int k = 0; k < 3; k++)
    if (R.part[k]) fclose(R.part[k]);
  free(R.pts);
  free(R.all);
  free(R.ys);
  free(R.ym);
  return rc && R.ioerr ? -4 : rc; /* -4: a write failed (a full disk) */
}

/* ---------------------------------------------------------------- merging shards */

typedef struct {
  char dir[1024];
  long f0, f1, r0, r1, m0, m1;
} shardinfo;

static int cmp_shard(const void *a, const void *b) {
  const shardinfo *x = a, *y = b;
  return (x->f0 > y->f0) - (x->f0 < y->f0);
}

typedef struct {
  const fc_population *p;
  FILE *out;
  double *dst;
  long next, lo, hi, nall; /* nall: the rows the table dst holds */
  int fingers;
} mergectx;

static int merge_row(void *u, char *line) {
  mergectx *m = u;
  long j = strtol(line, NULL, 10);
  if (j != m->next || j < m->lo || j >= m->hi || j < 0 || j >= m->nall) return -1;
  m->next++;
  int bad = 0;
  if (m->fingers) {
    for (int k = 0; k < m->p->nout; k++) m->dst[(size_t)k * m->nall + j] = field_num(line, 1 + m->p->np + k, &bad);
    if (!bad) fputs(line, m->out);
  } else
    for (int k = 0; k < m->p->nout; k++) m->dst[(size_t)j * m->p->nout + k] = field_num(line, 1 + k, &bad);
  return bad ? -1 : 0;
}

/* the data lines of a shard's table (comments and the header skipped), each handed to fn */
static int each_row(const char *path, int (*fn)(void *, char *), void *cls, char *err, size_t errsz) {
  FILE *f = fopen(path, "r");
  if (!f) {
    snprintf(err, errsz, "%s: cannot open", path);
    return -1;
  }
  char *line = NULL;
  size_t cap = 0;
  int header = 1, rc = 0;
  while (getline(&line, &cap, f) > 0) {
    if (line[0] == '#') continue;
    if (header) {
      header = 0;
      continue;
    }
    if ((rc = fn(cls, line))) break;
  }
  free(line);
  fclose(f);
  if (rc)
    snprintf(err, errsz,
             "%s: a row that is not this population's (out of order, or a value that is not a number the "
             "tables print)",
             path);
  return rc;
}

/* a design's rows from every shard, which must join end to end */
static int merge_values(const fc_population *p, shardinfo *si, int nshards, const char *file, int morris, double *dst,
                        long rows, char *err, size_t errsz) {
  mergectx m = {p, NULL, dst, 0, 0, 0, rows, 0};
  for (int i = 0; i < nshards; i++) {
    long a = morris ? si[i].m0 : si[i].r0, b = morris ? si[i].m1 : si[i].r1;
    if (a != m.next) {
      snprintf(err, errsz, "%s: the %s rows do not join", si[i].dir, morris ? "Morris" : "Sobol");
      return -1;
    }
    char fp[1200];
    snprintf(fp, sizeof fp, "%s/%s", si[i].dir, file);
    m.lo = a;
    m.hi = b;
    if (each_row(fp, merge_row, &m, err, errsz)) return -1;
    if (m.next != b) {
      snprintf(err, errsz, "%s: rows missing", fp);
      return -1;
    }
  }
  if (m.next != rows) {
    snprintf(err, errsz, "the shards end at %s row %ld of %ld: one is missing", morris ? "Morris" : "Sobol", m.next,
             rows);
    return -1;
  }
  return 0;
}

int fc_population_merge(const fc_model *base, const fc_population *p, const fc_prov *pv, const char *const *shards,
                        int nshards, const char *dir, char *err, size_t errsz) {
  shardinfo *si = calloc((size_t)nshards, sizeof *si);
  if (!si) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  const long rows = p->sobol_n > 0 ? (long)p->sobol_n * (p->np + 2) : 0, mrows = (long)p->morris_r * (p->np + 1);
  int rc = -1;
  double *all = NULL, *ys = NULL, *ym = NULL;
  for (int i = 0; i < nshards; i++) {
    char path[1200];
    snprintf(si[i].dir, sizeof si[i].dir, "%s", shards[i]);
    snprintf(path, sizeof path, "%s/shard.txt", shards[i]);
    FILE *f = fopen(path, "r");
    if (!f) {
      snprintf(err, errsz, "%s: not a shard of fingercap population --shard (no shard.txt)", shards[i]);
      goto out;
    }
    char line[512];
    long nf = -1, nr = -1, nm = -1;
    unsigned long long key = 0;
    int has_key = 0, have = 0;
    while (fgets(line, sizeof line, f)) {
      if (sscanf(line, "population %llx", &key) == 1) has_key = 1;
      if (sscanf(line, "fingers %ld %ld of %ld", &si[i].f0, &si[i].f1, &nf) == 3) have |= 1;
      if (sscanf(line, "sobol_rows %ld %ld of %ld", &si[i].r0, &si[i].r1, &nr) == 3) have |= 2;
      if (sscanf(line, "morris_rows %ld %ld of %ld", &si[i].m0, &si[i].m1, &nm) == 3) have |= 4;
    }
    fclose(f);
    /* the ranges a shard claims, checked before any row is placed by them */
    if (have != 7 || !(0 <= si[i].f0 && si[i].f0 <= si[i].f1 && si[i].f1 <= nf) ||
        !(0 <= si[i].r0 && si[i].r0 <= si[i].r1 && si[i].r1 <= nr) ||
        !(0 <= si[i].m0 && si[i].m0 <= si[i].m1 && si[i].m1 <= nm)) {
      snprintf(
          err, errsz,
          "%s/shard.txt: its fingers, Sobol or Morris rows (%ld..%ld of %ld, %ld..%ld of %ld, %ld..%ld of %ld) are "
          "not a range within the run",
          shards[i], si[i].f0, si[i].f1, nf, si[i].r0, si[i].r1, nr, si[i].m0, si[i].m1, nm);
      goto out;
    }
    if (!has_key || key != pop_key(base, p)) {
      snprintf(err, errsz,
               "%s: a shard of another population (%s): the population file, its specimens, an output's posture or "
               "design file, or the model differ from the run's",
               shards[i], has_key ? "its key differs" : "no population key in its shard.txt");
      goto out;
    }
    if (nf != p->fingers || nr != rows || nm != mrows) {
      snprintf(err, errsz,
               "%s: a shard of another population (%ld fingers, %ld Sobol and %ld Morris rows; this file has %ld, %ld "
               "and %ld)",
               shards[i], nf, nr, nm, p->fingers, rows, mrows);
      goto out;
    }
  }
  qsort(si, (size_t)nshards, sizeof *si, cmp_shard);
  for (int i = 0; i < nshards; i++) {
    long want = i ? si[i - 1].f1 : 0;
    if (si[i].f0 != want) {
      snprintf(err, errsz, "%s: the shards do not cover the fingers once each (expected one starting at finger %ld)",
               si[i].dir, want);
      goto out;
    }
  }
  if (si[nshards - 1].f1 != p->fingers) {
    snprintf(err, errsz, "the shards end at finger %ld of %ld: one is missing", si[nshards - 1].f1, p->fingers);
    goto out;
  }
  all = malloc(sizeof(double) * (size_t)p->fingers * (size_t)p->nout);
  ys = malloc(sizeof(double) * (size_t)(rows ? rows : 1) * (size_t)p->nout);
  ym = malloc(sizeof(double) * (size_t)(mrows ? mrows : 1) * (size_t)p->nout);
  char path[1200];
  fc_out fo;
  if (!all || !ys || !ym || fc_out_open(&fo, fc_path(path, sizeof path, dir, "fingers.csv"))) {
    snprintf(err, errsz, "%s: cannot write", dir);
    goto out;
  }
  fingers_header(fo.f, pv, p);
  mergectx m = {p, fo.f, all, 0, 0, 0, p->fingers, 1};
  int bad = 0;
  for (int i = 0; i < nshards && !bad; i++) {
    char fp[1200];
    snprintf(fp, sizeof fp, "%s/fingers.csv", si[i].dir);
    m.lo = si[i].f0;
    m.hi = si[i].f1;
    m.next = si[i].f0;
    bad = each_row(fp, merge_row, &m, err, errsz) || m.next != si[i].f1;
    if (bad && !err[0]) snprintf(err, errsz, "%s: rows missing", fp);
  }
  if (!bad && rows) bad = merge_values(p, si, nshards, "sobol_values.csv", 0, ys, rows, err, errsz);
  if (!bad && mrows) bad = merge_values(p, si, nshards, "morris_values.csv", 1, ym, mrows, err, errsz);
  if (bad) {
    fc_out_abort(&fo);
    goto out;
  }
  if (fc_out_commit(&fo)) {
    snprintf(err, errsz, "%s: write failed", path);
    goto out;
  }
  fc_popsum_info info = {0, 0, NULL};
  rc = fc_population_sum_write(base, p, pv, dir, all, ys, ym, &info, err, errsz);
out:
  free(all);
  free(ys);
  free(ym);
  free(si);
  return rc;
}
