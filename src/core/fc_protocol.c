/* fc_protocol.c: protocol files (a timed sequence of tendon inputs, contact and start posture),
 * read through the INI layer with file:line errors, and the drive they prescribe at a time. */
#include "fc_dyn.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fc_ini.h"
#include "fc_posture.h"

/* ------------------------------------------------------------------ protocol files */

typedef struct {
  fc_ini ini; /* first: the handler's user pointer is this struct */
  const fc_model *m;
  fc_protocol *p;
  int step_has_t[FC_MAXSTEPS];
  int cur;              /* the step being read */
  char cur_section[64]; /* its section name */
  char contact[64], start[256], rest[32];
  int contact_line, start_line;
  double kenv;
} pload;

static int perr(pload *L, const char *sec, const char *name, const char *val, const char *what) {
  return fc_ini_fail(&L->ini, sec, name, val, what);
}

static int pnum(const char *v, double *x) { return fc_ini_number(v, x) != 0; }

static int phandler(void *u, const char *sec, const char *name, const char *val) {
  pload *L = u;
  fc_protocol *p = L->p;
  if (L->ini.err[0]) return 0;
  if (!name) return 1;
  double x;
  if (!strcmp(sec, "protocol")) {
    if (!strcmp(name, "start")) {
      snprintf(L->start, sizeof L->start, "%s", val);
      L->start_line = L->ini.line;
    } else if (!strcmp(name, "contact")) {
      snprintf(L->contact, sizeof L->contact, "%s", val);
      L->contact_line = L->ini.line;
    } else if (!strcmp(name, "rest")) {
      if (strcmp(val, "contact") && strcmp(val, "anatomical"))
        return perr(L, sec, name, val, "expected contact or anatomical");
      snprintf(L->rest, sizeof L->rest, "%s", val);
    } else if (!strcmp(name, "ramp_s")) {
      if (pnum(val, &x) || x < 0 || x > 1e4) return perr(L, sec, name, val, "expected a ramp time >= 0 s");
      p->ramp_s = x;
    } else if (!strcmp(name, "end_s")) {
      if (pnum(val, &x) || x <= 0 || x > 1e4) return perr(L, sec, name, val, "expected an end time > 0 s");
      p->t_end = x;
    } else if (!strcmp(name, "kenv_N_per_mm")) {
      if (pnum(val, &x) || !(x >= 1e-6 && x <= 1e9))
        return perr(L, sec, name, val, "expected a stiffness of 1e-6..1e9 N/mm");
      L->kenv = x;
    } else if (!strcmp(name, "description") || !strcmp(name, "name")) return 1;
    else
      return perr(L, sec, name, val,
                  "unknown key (expected start, contact, rest, ramp_s, end_s, kenv_N_per_mm, description)");
    return 1;
  }
  if (!strncmp(sec, "step ", 5)) {
    /* a new step section starts a new step, carrying the previous inputs forward */
    if (L->cur < 0 || strcmp(L->cur_section, sec)) {
      /* steps are numbered 1, 2, 3, ... in the order they are applied */
      char *e;
      long n = strtol(sec + 5, &e, 10);
      if (e == sec + 5 || *e || n != p->nsteps + 1) {
        char msg[160];
        snprintf(msg, sizeof msg,
                 "a step numbered out of order (expected [step %d]: steps are numbered 1, 2, 3, ... in order)",
                 p->nsteps + 1);
        return fc_ini_fail_section(&L->ini, sec, msg);
      }
      if (p->nsteps >= FC_MAXSTEPS) return perr(L, sec, name, val, "too many steps");
      L->cur = p->nsteps++;
      snprintf(L->cur_section, sizeof L->cur_section, "%s", sec);
      if (L->cur > 0) memcpy(p->in[L->cur], p->in[L->cur - 1], sizeof p->in[0]);
      else
        for (int t = 0; t < FC_NT; t++) p->in[0][t].kind = FC_IN_SOFT, p->in[0][t].value = 0;
    }
    int s = L->cur;
    if (!strcmp(name, "t_s")) {
      if (pnum(val, &x) || x < 0) return perr(L, sec, name, val, "expected a time >= 0 s");
      if (s > 0 && x < p->t[s - 1]) return perr(L, sec, name, val, "step times must not decrease");
      p->t[s] = x;
      L->step_has_t[s] = 1;
      return 1;
    }
    int t = fc_tendon_index(L->m, name);
    if (t < 0) {
      char names[160], msg[220];
      fc_tendon_list(L->m, names, sizeof names);
      snprintf(msg, sizeof msg, "unknown key (expected t_s or a tendon of the model: %s)", names);
      return perr(L, sec, name, val, msg);
    }
    char msg[200];
    if (fc_input_parse(val, &p->in[s][t], msg, sizeof msg)) return perr(L, sec, name, val, msg);
    return 1;
  }
  return perr(L, sec, name, val, "unknown section (expected [protocol] or [step N])");
}

int fc_protocol_load(const fc_model *m, const char *path, fc_protocol *p, char *err, size_t errsz) {
  pload L;
  memset(&L, 0, sizeof L);
  memset(p, 0, sizeof *p);
  L.m = m;
  L.p = p;
  L.cur = -1;
  p->ramp_s = 0.02;
  snprintf(p->path, sizeof p->path, "%s", path);
  if (fc_ini_parse(path, &L.ini, phandler, err, errsz)) return -1;
  if (p->nsteps == 0) {
    snprintf(err, errsz, "%s: no [step] sections (expected at least one step with TENDON = SPEC)", path);
    return -1;
  }
  /* steps without a time follow the previous one by a ramp plus settling time */
  for (int s = 0; s < p->nsteps; s++)
    if (!L.step_has_t[s]) p->t[s] = s == 0 ? 0 : p->t[s - 1] + (p->ramp_s > 0 ? 10 * p->ramp_s : 0.2);
  fc_load_init(m, &p->load);
  memcpy(p->load.in, p->in[p->nsteps - 1], sizeof p->load.in);
  if (L.start[0]) {
    char msg[600];
    if (fc_posture_parse(m, L.start, p->load.q_ref, msg, sizeof msg)) {
      snprintf(err, errsz, "%s:%d: [protocol] start: %s", path, L.start_line, msg);
      return -1;
    }
  }
  if (L.contact[0] && strcmp(L.contact, "none")) {
    if (!strcmp(L.contact, "pin")) p->load.contact = FC_CONTACT_PIN;
    else if (!strcmp(L.contact, "weld")) p->load.contact = FC_CONTACT_WELD;
    else if (!strncmp(L.contact, "plane:", 6)) {
      double n[3];
      if (sscanf(L.contact + 6, "%lf,%lf,%lf", &n[0], &n[1], &n[2]) != 3) {
        snprintf(err, errsz, "%s:%d: [protocol] contact = %s: expected plane:NX,NY,NZ", path, L.contact_line,
                 L.contact);
        return -1;
      }
      double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (!(nn > 0)) {
        snprintf(err, errsz, "%s:%d: [protocol] contact = %s: zero normal", path, L.contact_line, L.contact);
        return -1;
      }
      for (int i = 0; i < 3; i++) p->load.n[i] = n[i] / nn;
      p->load.contact = FC_CONTACT_PLANE;
    } else {
      snprintf(err, errsz, "%s:%d: [protocol] contact = %s: expected none, pin, weld or plane:NX,NY,NZ", path,
               L.contact_line, L.contact);
      return -1;
    }
    if (strcmp(L.rest, "anatomical")) memcpy(p->load.q_rest, p->load.q_ref, sizeof p->load.q_rest);
  }
  if (L.kenv > 0) p->load.k_env = L.kenv;
  fc_load_prepare(m, &p->load);
  if (p->t_end <= 0) p->t_end = p->t[p->nsteps - 1] + (p->ramp_s > 0 ? 10 * p->ramp_s : 0) + 0.2;
  return 0;
}

void fc_protocol_drive(const fc_model *m, const fc_protocol *p, double t, fc_drive *d) {
  int s = 0;
  while (s + 1 < p->nsteps && p->t[s + 1] <= t) s++;
  fc_drive a, b;
  if (s == 0) fc_drive_at(m, p->in[0], 0, &a);
  else fc_drive_at(m, p->in[s - 1], 1, &a);
  fc_drive_at(m, p->in[s], 1, &b);
  double lam = t < p->t[s] ? 0 : (p->ramp_s > 0 ? (t - p->t[s]) / p->ramp_s : 1);
  if (lam > 1) lam = 1;
  fc_drive_lerp(&a, &b, lam, d);
}
