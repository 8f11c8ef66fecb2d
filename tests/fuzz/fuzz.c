/* fuzz.c: one harness for every parser of fingercap, for AFL++ in persistent mode (built with
 * afl-clang-fast by `make fuzz`), or, built with any compiler, a replay of one input from stdin
 * (`fuzz TARGET < FILE`), which is how a crash AFL++ finds is reproduced and debugged.
 *
 *   fuzz params | posture | analysis | bounds | protocol | design | fit | fitcsv | population |
 *   spec | request | wsframe
 *
 * The file parsers read paths, so each input is written to a scratch file first (in /dev/shm
 * when there is one) and parsed from there. `spec` takes the input as the command line's
 * values: a tendon spec (pull:MM, weight:N, ...), a posture (four angles or a name), a crossing
 * form, a range LO..HI and a tendon list, split at its first newlines. `fitcsv` takes the input
 * as a fit's measurement table (the data file of a fixed fit file, fingertip forces). `request`
 * takes it as the explorer's request: PATH?KEY=VALUE&... (split and decoded as the server's
 * WebSocket splits a message), handled by the explorer's API with the repository's page.
 * `wsframe` takes it as the bytes a client sends on the explorer's WebSocket: frames decoded one
 * after another as the server decodes them, each whole text message answered by the API.
 *
 * A parser either accepts its input or refuses it with a message; it must never crash, hang,
 * read or write out of bounds (the sanitizers check the replay build), or leak. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fc_design.h"
#include "fc_dyn.h"
#include "fc_fit.h"
#include "fc_explore.h"
#include "fc_job.h"
#include "fc_model.h"
#include "fc_net.h"
#include "fc_population.h"
#include "fc_posture.h"

#ifndef __AFL_FUZZ_TESTCASE_LEN
/* without AFL++: one input from stdin */
static unsigned char stdin_buf[1 << 20];
static ssize_t stdin_len;
#define __AFL_FUZZ_INIT() ((void)0)
#define __AFL_FUZZ_TESTCASE_BUF stdin_buf
#define __AFL_FUZZ_TESTCASE_LEN stdin_len
#define __AFL_LOOP(n) (stdin_len < 0 ? (stdin_len = (ssize_t)fread(stdin_buf, 1, sizeof stdin_buf, stdin), 1) : 0)
#define __AFL_INIT() ((void)0)
#else
__AFL_FUZZ_INIT();
#endif

static char path[256], fitini[300];
static fc_model human;

static void write_input(const unsigned char *buf, size_t len) {
  FILE *f = fopen(path, "wb");
  if (!f) {
    perror(path);
    exit(2);
  }
  fwrite(buf, 1, len, f);
  fclose(f);
}

static void one(const char *target, const unsigned char *buf, size_t len) {
  char err[2048];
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
  if (!strcmp(target, "request") || !strcmp(target, "wsframe")) {
    static fc_explore x;
    static int ready;
    if (!ready) {
      if (fc_explore_init(&x, fc_explore_web_dir(), fc_model_dir(), "human", err, sizeof err)) {
        fprintf(stderr, "fuzz: %s\n", err);
        exit(2);
      }
      ready = 1;
    }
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
      if (n >= 0) fc_explore_handle(&x, "GET", s, n, keys, vals, &r);
      free(r.body);
      return;
    }
    /* the frames, as ws_run takes them (a copy: the payload is unmasked in place) */
    unsigned char *b = malloc(len ? len : 1);
    char *msg = malloc(FC_WS_MAXMSG + 1);
    size_t at = 0, mlen = 0;
    if (b && msg) {
      memcpy(b, buf, len);
      fc_ws_frame_info f;
      long used;
      while ((used = fc_ws_frame(b + at, len - at, FC_WS_MAXMSG, &f)) > 0) {
        at += (size_t)used;
        if (f.op == 8) break;
        if (f.op != 0 && f.op != 1) continue;
        if (mlen + f.len > FC_WS_MAXMSG) break;
        memcpy(msg + mlen, f.payload, f.len);
        mlen += f.len;
        if (!f.fin) continue;
        msg[mlen] = 0;
        if (memchr(msg, 0, mlen)) break; /* the server closes the session */
        mlen = 0;
        char *rep;
        size_t rl;
        fc_ws_call(fc_explore_handle, &x, msg, &rep, &rl);
        free(rep);
      }
    }
    free(b);
    free(msg);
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
  } else if (!strcmp(target, "fit") || !strcmp(target, "fitcsv")) {
    static fc_fitspec s;
    fc_model m;
    const char *fit = path;
    if (!strcmp(target, "fitcsv")) fit = fitini;
    if (fc_fit_load_all(fit, NULL, &s, &m, err, sizeof err) == 0) {
      fc_fit_spec_free(&s);
      fc_model_free(&m);
    }
  } else {
    fprintf(
        stderr,
        "fuzz: unknown target %s (params posture analysis bounds protocol design fit fitcsv population spec request)\n",
        target);
    exit(2);
  }
}

int main(int argc, char **argv) {
  fc_gsl_errors_returned();
  if (argc != 2) {
    fprintf(
        stderr,
        "usage: fuzz params|posture|analysis|bounds|protocol|design|fit|fitcsv|population|spec|request [< input]\n");
    return 2;
  }
  if (fc_model_builtin(&human, "human")) return 2;
  const char *shm = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  snprintf(path, sizeof path, "%s/fc_fuzz_%s_%ld.%s", shm, argv[1], (long)getpid(),
           strcmp(argv[1], "fitcsv") ? "ini" : "csv");
  if (!strcmp(argv[1], "fitcsv")) { /* a fixed fit file whose one data set is the input */
    snprintf(fitini, sizeof fitini, "%s.ini", path);
    FILE *f = fopen(fitini, "w");
    if (!f) {
      perror(fitini);
      return 2;
    }
    fprintf(f,
            "[fit]\nname = fz\nmodel = human\n[data d]\nfile = %s\nkind = tipforce\nposture = flexed\ncontact = weld\n"
            "frame = -x,+z,-y\n[free]\nP.mcp = 5..20\n",
            strrchr(path, '/') + 1);
    fclose(f);
  }
#ifdef __AFL_HAVE_MANUAL_CONTROL
  __AFL_INIT();
#endif
  const unsigned char *buf = __AFL_FUZZ_TESTCASE_BUF;
  while (__AFL_LOOP(10000)) {
    size_t len = (size_t)__AFL_FUZZ_TESTCASE_LEN;
    one(argv[1], buf, len);
  }
  unlink(path);
  if (fitini[0]) unlink(fitini);
  fc_model_free(&human);
  return 0;
}
