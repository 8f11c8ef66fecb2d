/* fc_io.c: atomic outputs, provenance, progress. */
#define _XOPEN_SOURCE 700
#include "fc_io.h"

#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdio_ext.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fc_model.h"

static const fc_prov no_prov; /* what a NULL provenance stands for: empty fields */

void fc_prov_init(fc_prov *p, int argc, char **argv) {
  size_t o = 0;
  memset(p, 0, sizeof *p);
  for (int i = 0; i < argc && o < sizeof p->command - 1; i++)
    o += (size_t)snprintf(p->command + o, sizeof p->command - o, "%s%s", i ? " " : "", argv[i]);
}

fc_prov fc_prov_of(const fc_prov *p) { return p ? *p : no_prov; }

void fc_prov_model(fc_prov *p, const char *model_name, uint64_t checksum, long seed) {
  snprintf(p->model, sizeof p->model, "%s", model_name);
  p->checksum = checksum;
  p->seed = seed;
}

void fc_prov_write(FILE *f, const fc_prov *p, const char *prefix) {
  if (!p) p = &no_prov;
  fprintf(f, "%sfingercap %s | model %s | params fnv1a64:%016llx | seed %ld\n", prefix, FC_VERSION, p->model,
          (unsigned long long)p->checksum, p->seed);
  /* a long command line in several comment lines, broken at blanks (an INI reader takes lines of up to 198
     characters: a fit's params.ini is read back); each line starts "command" (what a comparison of
     outputs leaves out) */
  const char *c = p->command;
  int first = 1;
  do {
    size_t n = strlen(c);
    if (n > 140) {
      size_t cut = 140;
      while (cut > 40 && c[cut] != ' ') cut--;
      if (c[cut] != ' ') cut = 140;
      n = cut;
    }
    fprintf(f, "%s%s%.*s\n", prefix, first ? "command: " : "command, continued: ", (int)n, c);
    first = 0;
    c += n;
    while (*c == ' ') c++;
  } while (*c);
}

int fc_prov_chunks(const fc_prov *p, const char *keys[], const char *values[], char bufs[][512]) {
  if (!p) p = &no_prov;
  keys[0] = "Software";
  snprintf(bufs[0], 512, "fingercap %s", FC_VERSION);
  keys[1] = "fingercap model";
  snprintf(bufs[1], 512, "%s", p->model);
  keys[2] = "fingercap params checksum";
  snprintf(bufs[2], 512, "fnv1a64:%016llx", (unsigned long long)p->checksum);
  keys[3] = "fingercap seed";
  snprintf(bufs[3], 512, "%ld", p->seed);
  keys[4] = "fingercap command";
  snprintf(bufs[4], 512, "%.500s", p->command);
  for (int i = 0; i < 5; i++) values[i] = bufs[i];
  return 5;
}

/* the files and folders not yet committed, for fc_out_cleanup_all (the command line's signal
   handlers): lock-free slots, so that writers on several threads register and a signal handler
   reads them safely */
#define MAXOPEN 64
#define MAXSTAGE 8
static _Atomic(void *) open_list[MAXOPEN];   /* fc_out * */
static _Atomic(void *) stage_list[MAXSTAGE]; /* fc_outdir * */

/* a file or folder is made and listed under this lock, and the cleanup holds it while it removes
   them: nothing is made between a listing and its removal (the final cleanup, before the process
   dies of a signal, keeps it: nothing more is made at all) */
static pthread_mutex_t make_mu = PTHREAD_MUTEX_INITIALIZER;

static void slot_take(_Atomic(void *) *list, int n, void *p) {
  for (int i = 0; i < n; i++) {
    void *none = NULL;
    if (atomic_compare_exchange_strong(&list[i], &none, p)) return;
  }
}

static void slot_free(_Atomic(void *) *list, int n, void *p) {
  for (int i = 0; i < n; i++) {
    void *mine = p;
    if (atomic_compare_exchange_strong(&list[i], &mine, NULL)) return;
  }
}

int fc_out_open(fc_out *o, const char *path) {
  memset(o, 0, sizeof *o);
  snprintf(o->path, sizeof o->path, "%s", path);
  if (!strcmp(path, "-")) {
    o->f = stdout;
    return 0;
  }
  /* the result replaces a regular file or is a new one: a device, a pipe or a folder given as the output
     (--out /dev/null) is refused, never renamed over */
  struct stat st;
  if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
    errno = EEXIST;
    return -1;
  }
  snprintf(o->tmp, sizeof o->tmp, "%s.tmp%ld", path, (long)getpid());
  pthread_mutex_lock(&make_mu);
  o->f = fopen(o->tmp, "w");
  if (o->f) slot_take(open_list, MAXOPEN, o);
  pthread_mutex_unlock(&make_mu);
  if (!o->f) return -1;
  /* one thread writes a result (its writer, after the computing): no lock taken a character, and a
     larger buffer for tables of a million rows */
  __fsetlocking(o->f, FSETLOCKING_BYCALLER);
  setvbuf(o->f, NULL, _IOFBF, 1 << 16);
  return 0;
}

static void unlist(fc_out *o) { slot_free(open_list, MAXOPEN, o); }

/* a table's field that is not a finite number ("nan", "-inf", ...) */
static int nonfinite_field(const char *a, size_t n) {
  while (n && (*a == ' ' || *a == '+' || *a == '-')) {
    a++;
    n--;
  }
  while (n && a[n - 1] == ' ') n--;
  static const char *w[3] = {"nan", "inf", "infinity"};
  for (int i = 0; i < 3; i++)
    if (n == strlen(w[i]) && !strncasecmp(a, w[i], n)) return 1;
  return 0;
}

/* every table (a .csv file) writes a value that is not a finite number (a missing measurement,
   an infeasible posture, a quantity the data do not determine) as an empty field: rewritten
   here, once for every writer, before the file is put in place. Comment lines stay as written. */
static int csv_blank_nonfinite(const char *src, const char *dst) {
  FILE *in = fopen(src, "r"), *out = in ? fopen(dst, "w") : NULL;
  if (!out) {
    if (in) fclose(in);
    return -1;
  }
  char *line = NULL;
  size_t cap = 0;
  ssize_t len;
  while ((len = getline(&line, &cap, in)) > 0) {
    if (line[0] == '#') {
      fwrite(line, 1, (size_t)len, out);
      continue;
    }
    size_t a = 0;
    int quoted = 0;
    for (size_t i = 0; i <= (size_t)len; i++) {
      char c = i < (size_t)len ? line[i] : 0;
      if (c == '"') quoted = !quoted;
      if ((c == ',' && !quoted) || c == '\n' || c == 0) {
        if (!nonfinite_field(line + a, i - a)) fwrite(line + a, 1, i - a, out);
        if (c) fputc(c, out);
        a = i + 1;
        if (c == '\n' || c == 0) break;
      }
    }
  }
  free(line);
  int bad = ferror(in) || ferror(out);
  fclose(in);
  bad |= fclose(out) != 0;
  return bad ? -1 : 0;
}

int fc_out_commit(fc_out *o) {
  if (o->f == stdout) {
    fflush(stdout);
    return ferror(stdout) ? -1 : 0;
  }
  int bad = ferror(o->f);
  bad |= fclose(o->f) != 0;
  o->f = NULL;
  size_t pl = strlen(o->path);
  if (!bad && pl > 4 && !strcmp(o->path + pl - 4, ".csv")) {
    char t2[1200];
    snprintf(t2, sizeof t2, "%s.b", o->tmp);
    bad = csv_blank_nonfinite(o->tmp, t2) != 0;
    remove(o->tmp);
    if (bad) remove(t2);
    else bad = rename(t2, o->tmp) != 0;
  }
  if (!bad && rename(o->tmp, o->path) == 0) {
    unlist(o);
    return 0;
  }
  remove(o->tmp);
  unlist(o);
  return -1;
}

void fc_out_abort(fc_out *o) {
  if (!o->f || o->f == stdout) return;
  fclose(o->f);
  o->f = NULL;
  remove(o->tmp);
  unlist(o);
}

/* rm -rf from a signal handler: fork, exec and wait are async-signal-safe, a directory walk is not */
static int remove_tree(const char *path);

/* every listed file and folder removed (an ordinary thread's call: the command line's signal
   thread, an error path), with make_mu held. A writer that makes a file of its own in a stage (a
   table's second pass, a library's file) may still do so meanwhile: a stage is removed again
   until it is gone, for at most a second. */
static void cleanup_locked(void) {
  for (int i = 0; i < MAXOPEN; i++) {
    fc_out *o = atomic_exchange(&open_list[i], NULL);
    if (o && o->tmp[0]) unlink(o->tmp);
  }
  for (int i = 0; i < MAXSTAGE; i++) {
    fc_outdir *o = atomic_exchange(&stage_list[i], NULL);
    if (!o) continue;
    struct stat st;
    const struct timespec ms = {0, 1000000L};
    for (int k = 0; k < 1000 && lstat(o->stage, &st) == 0; k++)
      if (remove_tree(o->stage) != 0) nanosleep(&ms, NULL); /* a file made meanwhile: again */
  }
}

void fc_out_cleanup_all(void) {
  pthread_mutex_lock(&make_mu);
  cleanup_locked();
  pthread_mutex_unlock(&make_mu);
}

void fc_out_cleanup_final(void) {
  pthread_mutex_lock(&make_mu); /* kept: the process ends next, and nothing more is made */
  cleanup_locked();
}

static int rm_entry(const char *p, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)sb;
  (void)flag;
  (void)ftw;
  return remove(p);
}

static int remove_tree(const char *path) { return nftw(path, rm_entry, 16, FTW_DEPTH | FTW_PHYS); }

int fc_remove_tree(const char *path) { return remove_tree(path); }

int fc_mkdirs(const char *dir, char *err, size_t errsz) {
  char buf[1100];
  snprintf(buf, sizeof buf, "%s", dir);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = 0;
      mkdir(buf, 0777);
      *p = '/';
    }
  if (mkdir(buf, 0777) && errno != EEXIST) {
    snprintf(err, errsz, "%s: cannot create: %s", dir, strerror(errno));
    return -1;
  }
  struct stat st;
  if (stat(buf, &st) || !S_ISDIR(st.st_mode)) {
    snprintf(err, errsz, "%s: exists and is not a folder", dir);
    return -1;
  }
  return 0;
}

static const char MARK[] = ".fingercap-output";

/* a staging folder DIR.partial-PID left by a run that no longer exists (killed): removed */
static void remove_stale_stages(const char *dir) {
  char parent[1100], base[1100];
  const char *sl = strrchr(dir, '/');
  if (sl) {
    snprintf(parent, sizeof parent, "%.*s", (int)(sl - dir), dir);
    snprintf(base, sizeof base, "%s", sl + 1);
  } else {
    snprintf(parent, sizeof parent, ".");
    snprintf(base, sizeof base, "%s", dir);
  }
  if (!parent[0]) snprintf(parent, sizeof parent, "/");
  DIR *d = opendir(parent);
  if (!d) return;
  struct dirent *e;
  size_t bl = strlen(base);
  while ((e = readdir(d))) {
    if (strncmp(e->d_name, base, bl) || strncmp(e->d_name + bl, ".partial-", 9)) continue;
    char *end;
    long pid = strtol(e->d_name + bl + 9, &end, 10);
    if (*end || pid <= 0) continue;
    if (pid == (long)getpid() || kill((pid_t)pid, 0) == 0 || errno != ESRCH) continue;
    char p[1700];
    snprintf(p, sizeof p, "%s/%s", parent, e->d_name);
    remove_tree(p);
  }
  closedir(d);
}

int fc_outdir_begin(fc_outdir *o, const char *dir, int force, char *err, size_t errsz) {
  memset(o, 0, sizeof *o);
  size_t n = strlen(dir);
  while (n > 1 && dir[n - 1] == '/') n--; /* "out/" is "out" */
  snprintf(o->dir, sizeof o->dir, "%.*s", (int)n, dir);
  struct stat st;
  if (stat(o->dir, &st) == 0) {
    if (!S_ISDIR(st.st_mode)) {
      snprintf(err, errsz, "%s: exists and is not a folder", o->dir);
      return -1;
    }
    if (!force) {
      snprintf(err, errsz, "%s: the output folder exists; pass --force to replace it", o->dir);
      return -1;
    }
    /* --force replaces a folder fingercap wrote (its mark inside), or an empty one; never another */
    char mk[1200];
    snprintf(mk, sizeof mk, "%s/%s", o->dir, MARK);
    DIR *d = opendir(o->dir);
    int empty = 1;
    struct dirent *e;
    while (d && (e = readdir(d)))
      if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
        empty = 0;
        break;
      }
    if (d) closedir(d);
    if (!empty && access(mk, F_OK) != 0) {
      snprintf(err, errsz,
               "%s: exists and is not a fingercap output folder (no %s in it); --force replaces only fingercap's own "
               "folders: remove it or choose another --out",
               o->dir, MARK);
      return -1;
    }
    o->replace = 1;
  }
  remove_stale_stages(o->dir);
  snprintf(o->stage, sizeof o->stage, "%s.partial-%ld", o->dir, (long)getpid());
  remove_tree(o->stage);
  pthread_mutex_lock(&make_mu);
  const int bad = fc_mkdirs(o->stage, err, errsz);
  if (!bad) slot_take(stage_list, MAXSTAGE, o);
  pthread_mutex_unlock(&make_mu);
  return bad ? -1 : 0;
}

const char *fc_outdir_shown(const char *dir) {
  for (int i = 0; i < MAXSTAGE; i++) {
    fc_outdir *o = atomic_load(&stage_list[i]);
    if (o && !strcmp(o->stage, dir)) return o->dir;
  }
  return dir;
}

static void unstage(fc_outdir *o) { slot_free(stage_list, MAXSTAGE, o); }

int fc_outdir_commit(fc_outdir *o, const fc_prov *pv, char *err, size_t errsz) {
  char mk[1200];
  snprintf(mk, sizeof mk, "%s/%s", o->stage, MARK);
  FILE *f = fopen(mk, "w");
  if (f) {
    fc_prov_write(f, pv, "");
    fclose(f);
  }
  char old[1200] = "";
  if (o->replace) {
    snprintf(old, sizeof old, "%s.old-%ld", o->dir, (long)getpid());
    remove_tree(old);
    if (rename(o->dir, old)) {
      snprintf(err, errsz, "%s: cannot replace: %s", o->dir, strerror(errno));
      fc_outdir_abort(o);
      return -1;
    }
  }
  if (rename(o->stage, o->dir)) {
    snprintf(err, errsz, "%s: cannot create: %s", o->dir, strerror(errno));
    if (old[0]) rename(old, o->dir);
    fc_outdir_abort(o);
    return -1;
  }
  unstage(o);
  if (old[0]) remove_tree(old);
  return 0;
}

void fc_outdir_abort(fc_outdir *o) {
  if (!o->stage[0]) return;
  remove_tree(o->stage);
  unstage(o);
  o->stage[0] = 0;
}

const char *fc_path(char *buf, size_t n, const char *dir, const char *name) {
  snprintf(buf, n, "%s/%s", dir, name);
  return buf;
}

/* ---------------------------------------------------------------- checksums */

uint64_t fc_fnv(uint64_t h, const void *bytes, size_t n) {
  const unsigned char *b = bytes;
  for (size_t i = 0; i < n; i++) {
    h ^= b[i];
    h *= 1099511628211ULL;
  }
  return h;
}

uint64_t fc_fnv_stream(uint64_t h, FILE *f) {
  unsigned char b[4096];
  size_t n;
  rewind(f);
  while ((n = fread(b, 1, sizeof b, f)) > 0) h = fc_fnv(h, b, n);
  rewind(f);
  return h;
}

int fc_fnv_file(const char *path, uint64_t *h) {
  FILE *f = fopen(path, "rb");
  if (!f) return -1;
  *h = fc_fnv_stream(*h, f);
  fclose(f);
  return 0;
}

static atomic_int progress_on;
void fc_progress_enable(int on) { atomic_store(&progress_on, on); }

/* the bar's state, drawn by one thread at a time: a thread that finds another drawing skips its
   redraw (a bar is cosmetic), except the last one, which waits its turn */
static atomic_flag progress_busy = ATOMIC_FLAG_INIT;
static void progress_draw(const char *what, long done, long total);
static char progress_held[96]; /* the label of a hold (fc_progress_hold), "" when none */
static int progress_drawn;     /* a held line was drawn and not yet ended */

static int progress_tty(void) {
  static int tty = -1;
  if (tty < 0) tty = isatty(2);
  return tty && atomic_load(&progress_on);
}

static int progress_depth; /* holds within holds: the outermost's label stays */

void fc_progress_hold(const char *label) {
  while (atomic_flag_test_and_set(&progress_busy)) {}
  if (progress_depth++ == 0) {
    snprintf(progress_held, sizeof progress_held, "%s", label);
    if (progress_tty()) { /* the run's line at once, before any part draws on it */
      fprintf(stderr, "\r%s\033[K", progress_held);
      fflush(stderr);
      progress_drawn = 1;
    }
  }
  atomic_flag_clear(&progress_busy);
}

void fc_progress_release(void) {
  while (atomic_flag_test_and_set(&progress_busy)) {}
  if (progress_depth > 0 && --progress_depth == 0) {
    if (progress_drawn && progress_tty()) fputc('\n', stderr);
    progress_held[0] = 0;
    progress_drawn = 0;
  }
  atomic_flag_clear(&progress_busy);
}

void fc_progress_note(const char *what) {
  if (!progress_tty()) return;
  fprintf(stderr, "%s\n", what);
  fflush(stderr);
}

void fc_progress(const char *what, long done, long total) {
  if (!atomic_load(&progress_on) || total <= 0) return;
  while (atomic_flag_test_and_set(&progress_busy))
    if (done < total) return;
  progress_draw(what, done, total);
  atomic_flag_clear(&progress_busy);
}

static void progress_draw(const char *what, long done, long total) {
  static char label[32];
  static long done0, last_done;
  static struct timespec t0, last;
  if (!progress_tty()) return;
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  /* a new bar (another label, or counting from the start again): its rate from here */
  if (strncmp(label, what, sizeof label - 1) || done < last_done) {
    snprintf(label, sizeof label, "%s", what);
    done0 = done;
    t0 = now;
    last.tv_sec = 0;
  }
  last_done = done;
  double since = (double)(now.tv_sec - last.tv_sec) + 1e-9 * (double)(now.tv_nsec - last.tv_nsec);
  if (done > done0 && done < total && since < 0.1) return; /* at most ten redraws a second */
  last = now;
  double el = (double)(now.tv_sec - t0.tv_sec) + 1e-9 * (double)(now.tv_nsec - t0.tv_nsec);
  int w = 30, k = (int)(w * done / total);
  const int held = progress_held[0] != 0;
  if (held) fprintf(stderr, "\r%s: %s [", progress_held, what); /* the part's bar on the run's line */
  else fprintf(stderr, "\r%-12s [", what);
  for (int i = 0; i < w; i++) fputc(i < k ? '#' : '.', stderr);
  fprintf(stderr, "] %3d%% %ld/%ld", (int)(100 * done / total), done, total);
  if (done > done0 && el > 0 && (el > 0.5 || done >= total)) {
    double rate = (double)(done - done0) / el, eta = (double)(total - done) / rate;
    if (done < total)
      fprintf(stderr, "  %.3g/s  ETA %ld:%02ld:%02ld ", rate, (long)eta / 3600, (long)eta / 60 % 60, (long)eta % 60);
    else fprintf(stderr, "  %.3g/s  in %ld:%02ld:%02ld ", rate, (long)el / 3600, (long)el / 60 % 60, (long)el % 60);
  }
  fputs("\033[K", stderr); /* the rest of a longer line before it */
  if (done >= total && !held) fputc('\n', stderr);
  progress_drawn = held;
  fflush(stderr);
}

static _Thread_local int (*cancel_probe)(void *);
static _Thread_local void *cancel_arg;
static _Thread_local int cancel_seen;

void fc_cancel_set(int (*probe)(void *), void *arg) {
  cancel_probe = probe;
  cancel_arg = arg;
  cancel_seen = 0;
}

int fc_cancel_requested(void) {
  if (!cancel_seen && cancel_probe) cancel_seen = cancel_probe(cancel_arg) != 0;
  return cancel_seen;
}
