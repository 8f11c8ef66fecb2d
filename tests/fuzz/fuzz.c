/* fuzz.c: one harness for every parser of fingercap, for AFL++ in persistent mode (built with
 * afl-clang-fast by `make fuzz`), or, built with any compiler, a replay of one input from stdin
 * (`fuzz TARGET < FILE`), which is how a crash AFL++ finds is reproduced and debugged.
 *
 *   fuzz params | posture | analysis | bounds | protocol | design | fit | fitcsv | population |
 *   specimens | checkpoint | shards | options | spec | request | wsframe | http
 *
 * The file parsers read paths, so each input is written to a scratch folder's file first (in
 * /dev/shm when there is one) and parsed from there; the folder holds the calibration data
 * (data/ *.csv, copied from analysis/calibration/data at set-up), so that a fit file's data sets
 * reach the CSV reader. `spec` takes the input as the command line's
 * values: a tendon spec (pull:MM, weight:N, ...), a posture (four angles or a name), a crossing
 * form, a range LO..HI and a tendon list, split at its first newlines. `fitcsv` takes the input
 * as a fit's measurement table (the data file of a fixed fit file, fingertip forces). `request`
 * takes it as the explorer's request: PATH?KEY=VALUE&... (split and decoded as the server's
 * WebSocket splits a message), handled by the explorer's API with the repository's page.
 * `wsframe` takes it as the bytes a client sends on the explorer's WebSocket, sent on a socket
 * pair to a session (wslay's framing) whose text messages the API answers.
 *
 * `fitcsv` takes a first line "# KIND" (tipforce, angles, tension, maxforce, excursion, shared)
 * choosing the fit file's data set kind, and the measurement table after it. `specimens` takes
 * the measured fingers' CSV of a fixed population file; `checkpoint` and `shards` take files
 * ("=== NAME" lines start each: checkpoint.txt and the parts; s0/shard.txt, s0/fingers.csv, ...)
 * of a fixed population's checkpoint (checked as --resume checks it) or shards (merged);
 * `options` takes an analysis command line, a word a line, parsed against the analysis keys'
 * options; `http` takes the bytes of an HTTP request sent to the explorer's server (started at
 * set-up on a free local port).
 *
 * Every set-up (the explorer, the server, the data) is done before the fork server starts, so a
 * set-up that fails stops afl-fuzz at once instead of passing a run that tested nothing.
 *
 * A parser either accepts its input or refuses it with a message; it must never crash, hang,
 * read or write out of bounds (the sanitizers check the replay build), or leak. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <arpa/inet.h>
#include <pthread.h>
#include <netinet/in.h>
#include <stdint.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/time.h>

#include "fc_design.h"
#include "fc_dyn.h"
#include "fc_fit.h"
#include "fc_explore.h"
#include "fc_job.h"
#include "fc_model.h"
#include "fc_net.h"
#include "fc_population.h"
#include "fc_posture.h"
#include "fc_io.h"
#include "fc_opts.h"

#ifndef __AFL_FUZZ_TESTCASE_LEN
/* without AFL++: one input from stdin */
static unsigned char stdin_buf[1 << 20];
static ssize_t stdin_len = -1; /* -1: not read yet (the loop runs once) */
#define __AFL_FUZZ_INIT() ((void)0)
#define __AFL_FUZZ_TESTCASE_BUF stdin_buf
#define __AFL_FUZZ_TESTCASE_LEN stdin_len
#define __AFL_LOOP(n) (stdin_len < 0 ? (stdin_len = (ssize_t)fread(stdin_buf, 1, sizeof stdin_buf, stdin), 1) : 0)
#define __AFL_INIT() ((void)0)
#else
__AFL_FUZZ_INIT();
#endif

static char dir[256], path[320], fitini[6][320];
static fc_model human;
static fc_explore ex; /* request, wsframe, http */

/* wsframe's client: the input sent, its side shut, and what the session answers read and dropped */
typedef struct {
  int fd;
  const unsigned char *b;
  size_t n;
} client_arg;
static void *client_run(void *u) {
  client_arg *c = u;
  for (size_t at = 0; at < c->n;) {
    ssize_t w = send(c->fd, c->b + at, c->n - at, MSG_NOSIGNAL);
    if (w <= 0) break;
    at += (size_t)w;
  }
  shutdown(c->fd, SHUT_WR);
  char sink[4096];
  while (recv(c->fd, sink, sizeof sink, 0) > 0) {}
  return NULL;
}
static fc_http *server;
static int port;
static fc_population pop; /* checkpoint, shards */
static fc_model popm;

/* the population the checkpoint and shards targets read their files against (its seeds are its
   runs': tests/fuzz/corpus/checkpoint, shards) */
static const char *POP = "[population]\nname = fz\nmodel = human\nfingers = 6\nseed = 9\ncheckpoint = 2\n"
                         "[param P.mcp]\ndist = uniform 10..14\n[param ED.fmax]\ndist = lognormal 88 0.2\n"
                         "[output dip40]\nkind = coupling_dip\npip = 40\n[sobol]\nsamples = 8\nbootstrap = 0\n";

static void write_file(const char *p, const void *buf, size_t len) {
  FILE *f = fopen(p, "wb");
  if (!f) {
    perror(p);
    exit(2);
  }
  fwrite(buf, 1, len, f);
  fclose(f);
}
static void write_input(const unsigned char *buf, size_t len) { write_file(path, buf, len); }

/* the input's "=== NAME" parts as files under base (NAME without "..": a relative path of at
   most one folder); the folders made, each named once into names (at most max) */
static int split_files(const unsigned char *buf, size_t len, const char *base, char names[][64], int max) {
  fc_remove_tree(base); /* no shell: a fork per input would cost most of the run */
  if (mkdir(base, 0755)) {
    perror(base);
    exit(2);
  }
  int nd = 0;
  size_t at = 0;
  while (at < len) {
    const unsigned char *nl = memchr(buf + at, '\n', len - at);
    size_t end = nl ? (size_t)(nl - buf) : len;
    if (end - at > 4 && !memcmp(buf + at, "=== ", 4) && end - at < 60) {
      char name[64];
      memcpy(name, buf + at + 4, end - at - 4);
      name[end - at - 4] = 0;
      size_t from = end + 1 < len ? end + 1 : len, to = from;
      while (to < len && !(to + 4 <= len && !memcmp(buf + to, "=== ", 4) && (to == 0 || buf[to - 1] == '\n'))) to++;
      int ok = name[0] && !strstr(name, "..") && name[0] != '/';
      for (char *c = name; *c && ok; c++) ok = *c > ' ' && *c < 127;
      char *slash = strchr(name, '/');
      if (ok && slash && strchr(slash + 1, '/')) ok = 0;
      if (ok) {
        char p[600];
        if (slash) {
          *slash = 0;
          snprintf(p, sizeof p, "%s/%s", base, name);
          mkdir(p, 0755);
          int seen = 0;
          for (int i = 0; i < nd; i++) seen |= !strcmp(names[i], name);
          if (!seen && nd < max) snprintf(names[nd++], 64, "%s", name);
          *slash = '/';
        }
        snprintf(p, sizeof p, "%s/%s", base, name);
        write_file(p, buf + from, to - from);
      }
      at = to;
      continue;
    }
    at = end + 1;
  }
  return nd;
}

static int no_report(const char *fmt, const char *a, const char *b) {
  (void)fmt;
  (void)a;
  (void)b;
  return 2;
}

/* the bytes sent to the server; what it answers read until it closes or 50 ms pass (a kept-alive
   connection is not closed by the server) */
static void http_send(const unsigned char *buf, size_t len) {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return;
  struct sockaddr_in a;
  memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_port = htons((uint16_t)port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  struct timeval tv = {0, 50000};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
  if (connect(fd, (struct sockaddr *)&a, sizeof a) == 0) {
    size_t at = 0;
    while (at < len) {
      ssize_t k = send(fd, buf + at, len - at, MSG_NOSIGNAL);
      if (k <= 0) break;
      at += (size_t)k;
    }
    shutdown(fd, SHUT_WR);
    char r[4096];
    while (recv(fd, r, sizeof r, 0) > 0) {}
  }
  close(fd);
}

/* FUZZ_SAY=1: what the reader said of the input (to see how deep a seed goes) */
static void said(const char *t, int rc, const char *err) {
  if (getenv("FUZZ_SAY")) fprintf(stderr, "fuzz %s: %s%s\n", t, rc ? "refused: " : "accepted", rc ? err : "");
}

static void one(const char *target, const unsigned char *buf, size_t len) {
  char err[2048] = "";
  if (!strcmp(target, "spec")) {
    char s[4096];
    if (len >= sizeof s) len = sizeof s - 1;
    memcpy(s, buf, len);
    s[len] = 0;
    char *part[5] = {s, "", "", "", ""};
    for (int i = 1; i < 5; i++) {
      char *nl = strchr(part[i - 1], '\n');
      if (!nl) break;
      *nl = 0;
      part[i] = nl + 1;
    }
    fc_input in;
    fc_input_parse(part[0], &in, err, sizeof err);
    double q[FC_NJ];
    fc_posture_parse(&human, part[1], q, err, sizeof err);
    fc_cross c;
    memset(&c, 0, sizeof c);
    fc_cross_parse(&c, part[2], err, sizeof err);
    double lo, hi;
    fc_job_parse_range(part[3], &lo, &hi);
    int without[FC_NT] = {0};
    fc_job_without(part[4], without, err, sizeof err);
    return;
  }
  if (!strcmp(target, "options")) {
    char s[4096], *argv[64];
    if (len >= sizeof s) len = sizeof s - 1;
    memcpy(s, buf, len);
    s[len] = 0;
    int argc = 0, type = len && buf[0] < 8 ? buf[0] % 4 : 0; /* a first byte below 8: the analysis type */
    argv[argc++] = "fingercap";
    for (char *w = strtok(s + (len && buf[0] < 8), "\n"); w && argc < 63; w = strtok(NULL, "\n")) argv[argc++] = w;
    argv[argc] = NULL;
    static fc_job j;
    fc_job_default(&j, (fc_job_type)type);
    static fc_opt opts[128];
    if (fc_opts_from_keys(fc_job_keys, 1u << j.type, opts, 128) < 0) return;
    for (int i = 0; opts[i].name; i++)
      if (opts[i].kind == FC_OPT_KEY) opts[i].dst = &j;
    static const fc_cmd cmd = {"fuzz", "[OPTION]...", "the options", "words", ""};
    const char *pos[8];
    int npos = 0;
    said(target, fc_opts_parse(&cmd, argc, argv, 1, opts, pos, 8, &npos, &j, no_report), "refused");
    return;
  }
  if (!strcmp(target, "http")) {
    http_send(buf, len);
    return;
  }
  if (!strcmp(target, "request") || !strcmp(target, "wsframe")) {
    if (target[0] == 'r') {
      char s[8192];
      if (len >= sizeof s) len = sizeof s - 1;
      memcpy(s, buf, len);
      s[len] = 0;
      const char *keys[FC_HTTP_MAXARGS], *vals[FC_HTTP_MAXARGS];
      char *q = strchr(s, '?');
      if (q) *q++ = 0;
      int n = fc_http_split_query(q, keys, vals, FC_HTTP_MAXARGS);
      fc_http_reply r = {0, NULL, NULL, 0, NULL};
      if (n >= 0) fc_explore_handle(&ex, "GET", s, n, keys, vals, &r);
      free(r.body);
      return;
    }
    /* the bytes, sent as a client would on one end of a socket pair (then its side shut), to a
       session on the other end: wslay's framing and the explorer's answers, as the server runs them */
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM, 0, sv)) return;
    client_arg c = {sv[0], buf, len};
    pthread_t th;
    if (pthread_create(&th, NULL, client_run, &c) == 0) {
      fc_ws_session(sv[1], NULL, 0, fc_explore_handle, &ex, 5.0);
      shutdown(sv[1], SHUT_RDWR); /* the client's reading ends */
      pthread_join(th, NULL);
    }
    close(sv[0]);
    close(sv[1]);
    return;
  }
  if (!strcmp(target, "checkpoint")) {
    char ck[400], names[4][64];
    snprintf(ck, sizeof ck, "%s/run.checkpoint", dir);
    split_files(buf, len, ck, names, 4);
    fc_pop_run_opts o = {0};
    o.checkpoint = ck;
    o.nshards = 1; /* as the job sets it: one shard */
    long done, total;
    int rc = fc_population_checkpoint_info(&popm, &pop, &o, &done, &total, err, sizeof err);
    said(target, rc < 0, rc == 0 ? "no checkpoint" : err);
    return;
  }
  if (!strcmp(target, "shards")) {
    char base[400], names[8][64], out[400];
    snprintf(base, sizeof base, "%s/shards", dir);
    snprintf(out, sizeof out, "%s/merged", dir);
    int n = split_files(buf, len, base, names, 8);
    char sp[8][600];
    const char *shards[8];
    for (int i = 0; i < n; i++) {
      snprintf(sp[i], sizeof sp[i], "%.400s/%.63s", base, names[i]);
      shards[i] = sp[i];
    }
    fc_prov pv = fc_prov_of(NULL);
    mkdir(out, 0755);
    said(target, fc_population_merge(&popm, &pop, &pv, shards, n, out, err, sizeof err), err);
    fc_remove_tree(out);
    return;
  }
  if (!strcmp(target, "specimens")) {
    char sp[400], ini[400];
    snprintf(sp, sizeof sp, "%s/specimens.csv", dir);
    snprintf(ini, sizeof ini, "%s/specimens.ini", dir);
    write_file(sp, buf, len);
    static fc_population pp;
    fc_model m;
    int rc = fc_population_load(ini, &pp, &m, err, sizeof err);
    said(target, rc, err);
    if (rc == 0) {
      fc_population_free(&pp);
      fc_model_free(&m);
    }
    return;
  }
  if (!strcmp(target, "fitcsv")) {
    /* "# KIND" first: the data set's kind */
    static const char *const kinds[6] = {"tipforce", "angles", "tension", "maxforce", "excursion", "shared"};
    int k = 0;
    for (int i = 0; i < 6; i++)
      if (len > 2 + strlen(kinds[i]) && !memcmp(buf + 2, kinds[i], strlen(kinds[i]))) k = i;
    write_input(buf, len);
    static fc_fitspec s;
    fc_model m;
    int rc = fc_fit_load_all(fitini[k], NULL, &s, &m, err, sizeof err);
    said(target, rc, err);
    if (rc == 0) {
      fc_fit_spec_free(&s);
      fc_model_free(&m);
    }
    return;
  }
  write_input(buf, len);
  if (!strcmp(target, "params")) {
    fc_model m;
    if (fc_model_load(&m, path, err, sizeof err) == 0) fc_model_free(&m);
  } else if (!strcmp(target, "posture")) {
    double q[FC_NJ];
    fc_posture_parse(&human, path, q, err, sizeof err);
  } else if (!strcmp(target, "analysis")) {
    static fc_job j;
    fc_job_load(path, &j, err, sizeof err);
  } else if (!strcmp(target, "bounds")) {
    static fc_job j;
    fc_job_default(&j, FC_JOB_FORCES);
    fc_job_bounds(path, &j, err, sizeof err);
  } else if (!strcmp(target, "protocol")) {
    static fc_protocol p;
    fc_protocol_load(&human, path, &p, err, sizeof err);
  } else if (!strcmp(target, "design")) {
    static fc_design_in d;
    fc_design_load(path, &human, &d, err, sizeof err);
  } else if (!strcmp(target, "population")) {
    static fc_population pp;
    fc_model m;
    if (fc_population_load(path, &pp, &m, err, sizeof err) == 0) {
      fc_population_free(&pp);
      fc_model_free(&m);
    }
  } else if (!strcmp(target, "fit")) {
    static fc_fitspec s;
    fc_model m;
    int rc = fc_fit_load_all(path, NULL, &s, &m, err, sizeof err);
    said(target, rc, err);
    if (rc == 0) {
      fc_fit_spec_free(&s);
      fc_model_free(&m);
    }
  }
}

static const char *const TARGETS = "params posture analysis bounds protocol design fit fitcsv population specimens "
                                   "checkpoint shards options spec request wsframe http";

/* what a target needs before its first input; exit 2 (before the fork server) when it cannot */
static void set_up(const char *t) {
  char cmd[1200], err[2048];
  const char *shm = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  snprintf(dir, sizeof dir, "%s/fc_fuzz_%s_%ld", shm, t, (long)getpid());
  snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s/data && cp analysis/calibration/data/*.csv %s/data/", dir, dir,
           dir);
  if (system(cmd)) {
    fprintf(stderr, "fuzz: cannot set up %s (run from the repository's top folder)\n", dir);
    exit(2);
  }
  snprintf(path, sizeof path, "%s/in.%s", dir, strcmp(t, "fitcsv") ? "ini" : "csv");
  if (!strcmp(t, "fitcsv")) { /* a fit file per kind whose one data set is the input */
    static const char *const sets[6] = {"kind = tipforce\nposture = flexed\ncontact = weld\nframe = -x,+z,-y\n",
                                        "kind = angles\nstart = rest\n",
                                        "kind = tension\nposture = flexed\nfrom = FDP\nto = d\n",
                                        "kind = maxforce\nposture = flexed\ndefinition = static\n",
                                        "kind = excursion\nfrom = 0,0,0,0\nto = 0,90,110,90\n",
                                        "kind = shared\nposture = flexed\n"};
    for (int k = 0; k < 6; k++) {
      snprintf(fitini[k], sizeof fitini[k], "%s/fit%d.ini", dir, k);
      char text[600];
      int n = snprintf(text, sizeof text,
                       "[fit]\nname = fz\nmodel = human\n[data d]\nfile = in.csv\n%s[free]\nP.mcp = 5..20\n", sets[k]);
      write_file(fitini[k], text, (size_t)n);
    }
  }
  if (!strcmp(t, "specimens")) {
    char ini[400];
    snprintf(ini, sizeof ini, "%s/specimens.ini", dir);
    const char *text = "[population]\nname = sp\nmodel = human\nspecimens = specimens.csv\n"
                       "[output dip40]\nkind = coupling_dip\npip = 40\n";
    write_file(ini, text, strlen(text));
  }
  if (!strcmp(t, "checkpoint") || !strcmp(t, "shards")) {
    char ini[400];
    snprintf(ini, sizeof ini, "%s/pop.ini", dir);
    write_file(ini, POP, strlen(POP));
    if (fc_population_load(ini, &pop, &popm, err, sizeof err)) {
      fprintf(stderr, "fuzz: %s\n", err);
      exit(2);
    }
  }
  if (!strcmp(t, "request") || !strcmp(t, "wsframe") || !strcmp(t, "http")) {
    if (fc_explore_init(&ex, fc_explore_web_dir(), fc_model_dir(), "human", err, sizeof err)) {
      fprintf(stderr, "fuzz: %s (make web-deps first)\n", err);
      exit(2);
    }
  }
  if (!strcmp(t, "http")) {
    if (!(server = fc_http_start("127.0.0.1", 0, fc_explore_handle, &ex, err, sizeof err))) {
      fprintf(stderr, "fuzz: %s\n", err);
      exit(2);
    }
    port = fc_http_port(server);
  }
}

int main(int argc, char **argv) {
  fc_gsl_errors_returned();
  int known = argc == 2;
  if (known) {
    char list[400];
    snprintf(list, sizeof list, " %s ", TARGETS);
    char want[80];
    snprintf(want, sizeof want, " %.60s ", argv[1]);
    known = strstr(list, want) != NULL;
  }
  if (!known) {
    fprintf(stderr, "usage: fuzz TARGET [< input], TARGET one of: %s\n", TARGETS);
    return 2;
  }
  if (fc_model_builtin(&human, "human")) return 2;
  set_up(argv[1]);
#ifdef __AFL_HAVE_MANUAL_CONTROL
  __AFL_INIT();
#endif
  const unsigned char *buf = __AFL_FUZZ_TESTCASE_BUF;
  long ran = 0;
  while (__AFL_LOOP(10000)) {
    size_t len = (size_t)__AFL_FUZZ_TESTCASE_LEN;
    one(argv[1], buf, len);
    ran++;
  }
  if (!ran) { /* a harness that runs no input must not pass */
    fprintf(stderr, "fuzz %s: no input ran\n", argv[1]);
    return 3;
  }
  if (server) fc_http_stop(server);
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd)) return 1;
  fc_model_free(&human);
  return 0;
}
