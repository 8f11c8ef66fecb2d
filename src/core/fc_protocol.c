/* fc_protocol.c: protocol files (a timed sequence of tendon inputs, contact and start posture),
 * read through the INI layer with file:line errors, and the drive they prescribe at a time. */
#include "fc_protocol.h"

#include <ctype.h>
#include <stddef.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fc_ini.h"
#include "fc_keys.h"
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
  double ramp_s, t_end; /* [protocol] ramp_s, end_s */
  double t_s;           /* the step's t_s, as read */
} pload;

static int p_rest(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  pload *L = o;
  if (strcmp(v, "contact") && strcmp(v, "anatomical")) return -1;
  snprintf(L->rest, sizeof L->rest, "%s", v);
  return 0;
}

#define P_(f) offsetof(pload, f)
/* a protocol file's [protocol] keys */
const fc_key fc_protocol_keys[] = {
    {"start", NULL, FC_KEY_STR, P_(start), sizeof(((pload *)0)->start), 0, 0, NULL, NULL, NULL,
     "a posture's name, file or angles", "the posture the run starts from (default the model's rest)", 1,
     P_(start_line)},
    {"contact", NULL, FC_KEY_STR, P_(contact), sizeof(((pload *)0)->contact), 0, 0, NULL, NULL, "none",
     "none, pin, weld or plane:NX,NY,NZ", "the fingertip contact", 1, P_(contact_line)},
    {"rest", NULL, FC_KEY_CALL, 0, 0, 0, 0, NULL, p_rest, NULL, "contact or anatomical",
     "the springs' rest angles: the contact's posture or the anatomical ones", 1, 0},
    {"ramp_s", NULL, FC_KEY_NUM, P_(ramp_s), 0, 0, 1e4, NULL, NULL, "0.02", "a ramp time >= 0 s",
     "how long each step's change is ramped over", 1, 0},
    {"end_s", NULL, FC_KEY_NUM, P_(t_end), 0, 1e-12, 1e4, NULL, NULL, NULL, "an end time > 0 s",
     "when the run ends (default: settled after the last step)", 1, 0},
    {"kenv_N_per_mm", NULL, FC_KEY_NUM, P_(kenv), 0, 1e-6, 1e9, NULL, NULL, NULL, "a stiffness of 1e-6..1e9 N/mm",
     "the contact's stiffness (default the model's)", 1, 0},
    {"description", NULL, FC_KEY_IGNORE, 0, 0, 0, 0, NULL, NULL, NULL, "text", "what the protocol is for (not used)", 1,
     0},
    {"name", NULL, FC_KEY_IGNORE, 0, 0, 0, 0, NULL, NULL, NULL, "text", "the protocol's name (not used)", 1, 0},
    {NULL, NULL, FC_KEY_NUM, 0, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, 0, 0},
};
/* a [step N] section's keys beside its tendons' inputs */
const fc_key fc_protocol_step_keys[] = {
    {"t_s", NULL, FC_KEY_NUM, P_(t_s), 0, 0, 1e12, NULL, NULL, NULL, "a time >= 0 s",
     "when the step's inputs are reached (default: the previous step's time plus ten ramps)", 1, 0},
    {NULL, NULL, FC_KEY_NUM, 0, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, 0, 0},
};
#undef P_

static int perr(pload *L, const char *sec, const char *name, const char *val, const char *what) {
  return fc_ini_fail(&L->ini, sec, name, val, what);
}

static int phandler(void *u, const char *sec, const char *name, const char *val) {
  pload *L = u;
  fc_protocol *p = L->p;
  if (L->ini.err[0]) return 0;
  if (!name) return 1;
  if (!strcmp(sec, "protocol")) {
    const int r = fc_keys_read(fc_protocol_keys, 0, L, &L->ini, sec, name, val);
    return r >= 0 ? r : fc_keys_unknown(fc_protocol_keys, 0, "expected ", &L->ini, sec, name, val);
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
    if (fc_keys_find(fc_protocol_step_keys, name, 0, 0)) {
      if (!fc_keys_read(fc_protocol_step_keys, 0, L, &L->ini, sec, name, val)) return 0;
      if (s > 0 && L->t_s < p->t[s - 1]) return perr(L, sec, name, val, "step times must not decrease");
      p->t[s] = L->t_s;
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
  fc_keys_defaults(fc_protocol_keys, &L, 1);
  L.contact[0] = 0; /* none: the default, told apart from a contact the file names */
  snprintf(p->path, sizeof p->path, "%s", path);
  if (fc_ini_parse(path, &L.ini, phandler, err, errsz)) return -1;
  p->ramp_s = L.ramp_s;
  p->t_end = L.t_end;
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
      if (fc_ini_nondecimal(L.contact + 6) || sscanf(L.contact + 6, "%lf,%lf,%lf", &n[0], &n[1], &n[2]) != 3) {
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
