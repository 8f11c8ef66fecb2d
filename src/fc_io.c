/* fc_io.c: atomic outputs, provenance, progress. */
#include "fc_io.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fc_model.h"

static char prov_cmd[4096];
static char prov_model[64];
static uint64_t prov_sum;
static long prov_seed;

void fc_prov_set(int argc, char **argv, const char *model_name, uint64_t checksum, long seed) {
  size_t o = 0;
  prov_cmd[0] = 0;
  for (int i = 0; i < argc && o < sizeof prov_cmd - 1; i++)
    o += (size_t)snprintf(prov_cmd + o, sizeof prov_cmd - o, "%s%s", i ? " " : "", argv[i]);
  snprintf(prov_model, sizeof prov_model, "%s", model_name);
  prov_sum = checksum;
  prov_seed = seed;
}

const char *fc_prov_command(void) { return prov_cmd; }

void fc_prov_model(const char *model_name, uint64_t checksum, long seed) {
  snprintf(prov_model, sizeof prov_model, "%s", model_name);
  prov_sum = checksum;
  prov_seed = seed;
}

void fc_prov_write(FILE *f, const char *prefix) {
  fprintf(f, "%sfingercap %s | model %s | params fnv1a64:%016llx | seed %ld\n", prefix, FC_VERSION, prov_model,
          (unsigned long long)prov_sum, prov_seed);
  fprintf(f, "%scommand: %s\n", prefix, prov_cmd);
}

int fc_prov_chunks(const char *keys[], const char *values[], char bufs[][512]) {
  keys[0] = "Software"; snprintf(bufs[0], 512, "fingercap %s", FC_VERSION);
  keys[1] = "fingercap model"; snprintf(bufs[1], 512, "%s", prov_model);
  keys[2] = "fingercap params checksum"; snprintf(bufs[2], 512, "fnv1a64:%016llx", (unsigned long long)prov_sum);
  keys[3] = "fingercap seed"; snprintf(bufs[3], 512, "%ld", prov_seed);
  keys[4] = "fingercap command"; snprintf(bufs[4], 512, "%.500s", prov_cmd);
  for (int i = 0; i < 5; i++) values[i] = bufs[i];
  return 5;
}

#define MAXOPEN 64
static fc_out *open_list[MAXOPEN];

static void on_signal(int sig) {
  fc_out_cleanup_all();
  signal(sig, SIG_DFL);
  raise(sig);
}

int fc_out_open(fc_out *o, const char *path) {
  static int handlers;
  if (!handlers) { signal(SIGINT, on_signal); signal(SIGTERM, on_signal); handlers = 1; }
  memset(o, 0, sizeof *o);
  snprintf(o->path, sizeof o->path, "%s", path);
  if (!strcmp(path, "-")) { o->f = stdout; return 0; }
  snprintf(o->tmp, sizeof o->tmp, "%s.tmp%ld", path, (long)getpid());
  o->f = fopen(o->tmp, "w");
  if (!o->f) return -1;
  for (int i = 0; i < MAXOPEN; i++) if (!open_list[i]) { open_list[i] = o; break; }
  return 0;
}

static void unlist(fc_out *o) {
  for (int i = 0; i < MAXOPEN; i++) if (open_list[i] == o) open_list[i] = NULL;
}

int fc_out_commit(fc_out *o) {
  if (o->f == stdout) { fflush(stdout); return ferror(stdout) ? -1 : 0; }
  int bad = ferror(o->f);
  bad |= fclose(o->f) != 0;
  o->f = NULL;
  if (!bad && rename(o->tmp, o->path) == 0) { unlist(o); return 0; }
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

void fc_out_cleanup_all(void) {
  for (int i = 0; i < MAXOPEN; i++)
    if (open_list[i] && open_list[i]->tmp[0]) { remove(open_list[i]->tmp); open_list[i] = NULL; }
}

int fc_outdir_prepare(const char *dir, int force, char *err, size_t errsz) {
  struct stat st;
  if (stat(dir, &st) == 0) {
    if (!S_ISDIR(st.st_mode)) { snprintf(err, errsz, "%s: exists and is not a folder", dir); return -1; }
    if (!force) { snprintf(err, errsz, "%s: the output folder exists; pass --force to overwrite it", dir); return -1; }
    return 0;
  }
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", dir);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') { *p = 0; mkdir(buf, 0777); *p = '/'; }
  if (mkdir(buf, 0777) && errno != EEXIST) { snprintf(err, errsz, "%s: cannot create: %s", dir, strerror(errno)); return -1; }
  return 0;
}

const char *fc_path(char *buf, size_t n, const char *dir, const char *name) {
  snprintf(buf, n, "%s/%s", dir, name);
  return buf;
}

void fc_progress(const char *what, long done, long total) {
  static int tty = -1;
  if (tty < 0) tty = isatty(2);
  if (!tty || total <= 0) return;
  int w = 40, k = (int)(w * done / total);
  fprintf(stderr, "\r%-12s [", what);
  for (int i = 0; i < w; i++) fputc(i < k ? '#' : '.', stderr);
  fprintf(stderr, "] %3d%%", (int)(100 * done / total));
  if (done >= total) fputc('\n', stderr);
  fflush(stderr);
}
