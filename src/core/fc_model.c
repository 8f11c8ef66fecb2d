/* fc_model.c: the crossing forms of docs/model.md section 3 (excursion, moment arm as its exact
 * derivative, and the moment arm's derivative for the Hessian), the built-in parameter sets of
 * section 4 (human, brook, vc1998, act), validation over the range of motion, and the canonical
 * text form of a set with its checksum. */
#include "fc_ini.h"
#include "fc_model.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>

#include "fc_io.h"

const char *const fc_joint_name[FC_NJ] = {"ab", "mcp", "pip", "dip"};
const char *const fc_std_tendon[FC_NSTD] = {"FDP", "FDS", "ED", "LUM", "DI", "PI"};
const char *const fc_known_tendon[FC_NT] = {"FDP", "FDS", "ED", "LUM", "DI", "PI", "EDC", "EIP"};

int fc_known_tendon_index(const char *name) {
  for (int i = 0; i < FC_NT; i++)
    if (!strcmp(fc_known_tendon[i], name)) return i;
  return -1;
}

int fc_tendon_set(const fc_model *m, const char *list, int flags[], char *err, size_t errsz) {
  char buf[256], names[160];
  snprintf(buf, sizeof buf, "%s", list);
  for (char *tok = strtok(buf, ", "); tok; tok = strtok(NULL, ", ")) {
    int t = fc_tendon_index(m, tok);
    if (t < 0) {
      fc_tendon_list(m, names, sizeof names);
      snprintf(err, errsz, "unknown tendon '%s' (model %s has %s)", tok, m->name, names);
      return -1;
    }
    flags[t] = 1;
  }
  return 0;
}

void fc_tendon_list(const fc_model *m, char *buf, size_t n) {
  size_t k = 0;
  buf[0] = 0;
  for (int t = 0; t < m->nt && k < n; t++) k += (size_t)snprintf(buf + k, n - k, "%s%s", t ? " " : "", m->tname[t]);
}
const char *const fc_bone_name[3] = {"proximal", "middle", "distal"};

static const double DEG = M_PI / 180.0;

/* ---------------------------------------------------------------- crossings */

/* Brook et al. 1995 curved bowstring, e = d q + 2y(1 - (q/2)/tan(q/2)); series below |q| < 0.05 */
static void brook_eval(double d, double y, double q, double *e, double *r, double *dr) {
  if (fabs(q) < 0.05) {
    double q2 = q * q;
    *e = d * q + y * q2 * (1.0 / 6 + q2 * (1.0 / 360 + q2 * (1.0 / 15120 + q2 / 604800)));
    *r = d + y * q * (1.0 / 3 + q2 * (1.0 / 90 + q2 * (1.0 / 2520 + q2 / 75600)));
    *dr = y * (1.0 / 3 + q2 * (1.0 / 30 + q2 * (1.0 / 504 + q2 / 10800)));
    return;
  }
  double s = sin(q / 2), c = cos(q / 2), s2 = s * s;
  *e = d * q + 2 * y * (1 - (q / 2) * c / s);
  *r = d + y * (q - sin(q)) / (2 * s2);
  /* d/dq of (q - sin q)/(2 s^2): ((1 - cos q) 2 s^2 - (q - sin q) 2 s c) / (4 s^4) */
  double num = (1 - cos(q)) * 2 * s2 - (q - sin(q)) * 2 * s * c;
  *dr = y * num / (4 * s2 * s2);
}

void fc_cross_eval(const fc_cross *c, double q, double *e, double *r, double *dr) {
  switch (c->form) {
  case FC_FORM_CONST:
    *e = c->p[0] * q;
    *r = c->p[0];
    *dr = 0;
    return;
  case FC_FORM_LINEAR:
    *e = (c->p[0] + c->p[1] * q) * q;
    *r = c->p[0] + 2 * c->p[1] * q;
    *dr = 2 * c->p[1];
    return;
  case FC_FORM_PULLEY: {
    double d = c->p[0], a = c->p[1], s = sin(q / 2), co = cos(q / 2);
    *e = 2 * a * (1 - co) + 2 * d * s;
    *r = a * s + d * co;
    *dr = 0.5 * a * co - 0.5 * d * s;
    return;
  }
  case FC_FORM_BROOK: brook_eval(c->p[0], c->p[1], q, e, r, dr); return;
  case FC_FORM_TABLE: {
    const gsl_interp *ip = c->interp;
    double lo = c->tab_q[0], hi = c->tab_q[c->ntab - 1];
    double qc = q < lo ? lo : (q > hi ? hi : q);
    /* inside the table: the Steffen cubic and its integral; outside (never within the validated
       range of motion) the end value is held */
    *r = gsl_interp_eval(ip, c->tab_q, c->tab_r, qc, NULL);
    *dr = (q == qc) ? gsl_interp_eval_deriv(ip, c->tab_q, c->tab_r, qc, NULL) : 0;
    *e = gsl_interp_eval_integ(ip, c->tab_q, c->tab_r, lo, qc, NULL) + (q - qc) * *r;
    return;
  }
  default:
    *e = 0;
    *r = 0;
    *dr = 0;
  }
}

void fc_model_act_friction(fc_model *m) {
  m->friction = 1;
  for (int j = 0; j < FC_NJ; j++) {
    m->fric_c[j] = 1.0;
    m->fric_mus[j] = 0.6;
    m->fric_muk[j] = 0.4;
  }
}

int fc_model_has_friction(const fc_model *m) {
  for (int j = 0; j < FC_NJ; j++)
    if (m->fric_c[j] != 0 || m->fric_mus[j] != 0 || m->fric_muk[j] != 0) return 1;
  return 0;
}

void fc_cross_scale(fc_cross *c, double s) {
  /* every form's excursion is linear in its parameters (brook: d q + 2 y (...)), so scaling them
     scales e, r and dr/dq exactly */
  c->p[0] *= s;
  c->p[1] *= s;
  for (int i = 0; i < c->ntab; i++) c->tab_r[i] *= s;
}

static void set_err(char *err, size_t n, const char *fmt, ...) {
  if (!err || !n) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, n, fmt, ap);
  va_end(ap);
}

static int parse_num(const char *s, double *v, const char **end) {
  char *e;
  errno = 0;
  *v = fc_ini_strtod(s, &e);
  if (e == s || errno == ERANGE || !isfinite(*v)) return -1;
  *end = e;
  return 0;
}

int fc_cross_parse(fc_cross *c, const char *s, char *err, size_t errsz) {
  memset(c, 0, sizeof *c);
  while (isspace((unsigned char)*s)) s++;
  char kw[16] = {0};
  int k = 0;
  while (*s && !isspace((unsigned char)*s) && k < 15) kw[k++] = *s++;
  int np;
  if (!strcmp(kw, "const")) {
    c->form = FC_FORM_CONST;
    np = 1;
  } else if (!strcmp(kw, "linear")) {
    c->form = FC_FORM_LINEAR;
    np = 2;
  } else if (!strcmp(kw, "pulley")) {
    c->form = FC_FORM_PULLEY;
    np = 2;
  } else if (!strcmp(kw, "brook")) {
    c->form = FC_FORM_BROOK;
    np = 2;
  } else if (!strcmp(kw, "table")) {
    c->form = FC_FORM_TABLE;
    np = -1;
  } else if (!strcmp(kw, "none")) {
    c->form = FC_FORM_NONE;
    np = 0;
  } else {
    set_err(err, errsz,
            "'%s': expected a crossing form: const R | linear B H | pulley D A | brook D Y | table DEG:R ...", kw);
    return -1;
  }
  if (np >= 0) {
    for (int i = 0; i < np; i++) {
      const char *e;
      if (parse_num(s, &c->p[i], &e)) {
        set_err(err, errsz, "'%s' form needs %d finite numbers (mm)", kw, np);
        return -1;
      }
      s = e;
    }
  } else {
    while (1) {
      while (isspace((unsigned char)*s) || *s == ',') s++;
      if (!*s) break;
      if (c->ntab >= FC_MAXTAB) {
        set_err(err, errsz, "table has more than %d points", FC_MAXTAB);
        return -1;
      }
      double a, r;
      const char *e;
      if (parse_num(s, &a, &e) || *e != ':' || parse_num(e + 1, &r, &e)) {
        set_err(err, errsz, "table point %d: expected ANGLE_DEG:MOMENT_ARM_MM", c->ntab + 1);
        return -1;
      }
      if (c->ntab > 0 && a * DEG <= c->tab_q[c->ntab - 1]) {
        set_err(err, errsz, "table angles must increase (point %d at %g deg)", c->ntab + 1, a);
        return -1;
      }
      c->tab_q[c->ntab] = a * DEG;
      c->tab_r[c->ntab] = r;
      c->ntab++;
      s = e;
    }
    if (c->ntab < 3) {
      set_err(err, errsz, "table needs at least 3 points");
      return -1;
    }
  }
  while (isspace((unsigned char)*s)) s++;
  if (*s) {
    set_err(err, errsz, "unexpected '%s' after the %s form", s, kw);
    return -1;
  }
  return 0;
}

void fc_cross_format(const fc_cross *c, char *buf, size_t n) {
  switch (c->form) {
  case FC_FORM_CONST: snprintf(buf, n, "const %.12g", c->p[0]); break;
  case FC_FORM_LINEAR: snprintf(buf, n, "linear %.12g %.12g", c->p[0], c->p[1]); break;
  case FC_FORM_PULLEY: snprintf(buf, n, "pulley %.12g %.12g", c->p[0], c->p[1]); break;
  case FC_FORM_BROOK: snprintf(buf, n, "brook %.12g %.12g", c->p[0], c->p[1]); break;
  case FC_FORM_TABLE: {
    size_t o = (size_t)snprintf(buf, n, "table");
    for (int i = 0; i < c->ntab && o < n; i++)
      o += (size_t)snprintf(buf + o, n - o, " %.12g:%.12g", c->tab_q[i] / DEG, c->tab_r[i]);
    break;
  }
  default: snprintf(buf, n, "none");
  }
}

/* ---------------------------------------------------------------- passive joint moments */

double fc_joint_passive_torque(const fc_model *m, int j, double q) {
  double M, dM;
  fc_joint_passive(m, j, q, m->q0[j], &M, &dM);
  return -M;
}

int fc_joint_nonlinear(const fc_model *m, int j) { return m->pas[j][0] != 0 || m->pas[j][3] != 0; }

/* the double exponential's moment and slope at q (not offset) */
static void dexp_moment(const double *p, double q, double *M, double *dM) {
  const double e1 = p[0] != 0 ? exp(p[1] * (q - p[2])) : 1, e2 = p[3] != 0 ? exp(p[4] * (p[5] - q)) : 1;
  *M = p[0] * (e1 - 1) - p[3] * (e2 - 1);
  *dM = p[0] * p[1] * e1 + p[3] * p[4] * e2;
}
/* its energy, the integral of the moment, 0 at qa and qb for each term */
static double dexp_energy(const double *p, double q) {
  double U = 0;
  if (p[0] != 0) U += p[0] / p[1] * (exp(p[1] * (q - p[2])) - 1) - p[0] * (q - p[2]);
  if (p[3] != 0) U += p[3] / p[4] * (exp(p[4] * (p[5] - q)) - 1) + p[3] * (q - p[5]);
  return U;
}

double fc_joint_passive_dexp(const fc_model *m, int j, double q, double qr, double *M, double *dM) {
  const double K = m->kj[j], d = q - qr;
  *M = K * d;
  *dM = K;
  double U = 0.5 * K * d * d;
  double Mq, dMq, Mr, dMr;
  dexp_moment(m->pas[j], q, &Mq, &dMq);
  dexp_moment(m->pas[j], qr, &Mr, &dMr);
  *M += Mq - Mr;
  *dM += dMq;
  return U + dexp_energy(m->pas[j], q) - dexp_energy(m->pas[j], qr) - Mr * d;
}

int fc_passive_parse(const char *s, double pas[6], char *err, size_t errsz) {
  double v[6];
  char tail;
  if (fc_ini_nondecimal(s) ||
      sscanf(s, "%lf %lf %lf %lf %lf %lf %c", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &tail) != 6) {
    snprintf(err, errsz,
             "expected six numbers: A_Nmm B_per_rad qa_deg C_Nmm D_per_rad qb_deg (the moment A (exp(B (q - qa)) - 1) "
             "- C (exp(D (qb - q)) - 1))");
    return -1;
  }
  for (int k = 0; k < 6; k++)
    if (!isfinite(v[k])) {
      snprintf(err, errsz, "every number finite");
      return -1;
    }
  if (!(v[0] >= 0 && v[0] <= 1e4 && v[3] >= 0 && v[3] <= 1e4)) {
    snprintf(err, errsz, "A and C within 0..1e4 N mm");
    return -1;
  }
  if (!(v[1] > 0 && v[1] <= 100 && v[4] > 0 && v[4] <= 100)) {
    snprintf(err, errsz, "B and D within 0 < x <= 100 per rad");
    return -1;
  }
  if (!(fabs(v[2]) <= 180 && fabs(v[5]) <= 180)) {
    snprintf(err, errsz, "qa and qb within -180..180 deg");
    return -1;
  }
  for (int k = 0; k < 6; k++) pas[k] = (k == 2 || k == 5) ? v[k] * DEG : v[k];
  return 0;
}

/* ---------------------------------------------------------------- built-in sets */

static fc_cross K_(double r) {
  fc_cross c = {0};
  c.form = FC_FORM_CONST;
  c.p[0] = r;
  return c;
}
static fc_cross L_(double b, double h) {
  fc_cross c = {0};
  c.form = FC_FORM_LINEAR;
  c.p[0] = b;
  c.p[1] = h;
  return c;
}
static fc_cross B_(double d, double y) {
  fc_cross c = {0};
  c.form = FC_FORM_BROOK;
  c.p[0] = d;
  c.p[1] = y;
  return c;
}
static const fc_cross N_ = {0};

static void add_el(fc_model *m, const char *name, fc_end from, fc_end to, double K, fc_cross ab, fc_cross mcp,
                   fc_cross pip, fc_cross dip) {
  fc_element *e = &m->el[m->ne++];
  memset(e, 0, sizeof *e);
  snprintf(e->name, sizeof e->name, "%s", name);
  e->from = from;
  e->to = to;
  e->K = K;
  e->cross[FC_AB] = ab;
  e->cross[FC_MCP] = mcp;
  e->cross[FC_PIP] = pip;
  e->cross[FC_DIP] = dip;
}

static fc_end IN(int t) {
  fc_end e = {FC_END_INPUT, t};
  return e;
}
static fc_end ND(int n) {
  fc_end e = {FC_END_NODE, n};
  return e;
}
static fc_end BN(int b) {
  fc_end e = {FC_END_BONE, b};
  return e;
}

/* values shared by all sets (docs/model.md 4.3) */
static void shared_values(fc_model *m) {
  const double q0[4] = {0, 27, 26, 10}, k[4] = {580, 580, 290, 120}, b[4] = {3.1, 3.1, 3.3, 0.9};
  const double lo[4] = {-20, -30, 0, -10}, hi[4] = {20, 90, 110, 90};
  const double fmax[6] = {143.5, 127.8, 87.9, 12.6, 145.6, 56.0};
  for (int j = 0; j < FC_NJ; j++) {
    m->q0[j] = q0[j] * DEG;
    m->kj[j] = k[j];
    m->bj[j] = b[j];
    m->Ij[j] = 0.029e-6; /* 0.029 g mm^2 = 2.9e-8 N s^2 mm */
    m->qmin[j] = lo[j] * DEG;
    m->qmax[j] = hi[j] * DEG;
    m->fric_c[j] = 0;
    m->fric_mus[j] = 0;
    m->fric_muk[j] = 0;
  }
  m->ab_coupling = 1;
  m->ab_full_mcp = 50 * DEG;
  m->ab_end_mcp = 90 * DEG;
  m->ab_end_lim = 5 * DEG;
  m->friction = 0;
  m->nt = FC_NSTD;
  for (int t = 0; t < m->nt; t++) {
    snprintf(m->tname[t], FC_NAMELEN, "%s", fc_std_tendon[t]);
    m->fmax[t] = fmax[t];
  }
  m->fmin = 1e-3;
  m->K_soft = 0.1;
  m->node_mass = 1e-9;    /* 1.0 mg */
  m->node_damping = 6e-4; /* N s/mm */
  m->k_env = 50;
  m->k_rot = 5e4;
  m->k_stop = 1e8;
  m->tol_joint = 1e-8;
  m->tol_node = 1e-9;
  m->max_iter = 100;
  m->cont_dq_max = 5 * DEG;
  m->cont_h_min = 1e-6;
}

enum { N_T = 0, N_IP23, N_ID23, N_L23, N_EP3, N_ED3 };

/* the network of docs/model.md section 2 with the values of one set */
typedef struct {
  fc_cross p[4], s[4], e[2], id[2], ip[2], l[2];
  fc_cross central, radial, ulnar, terminal;
} set_arms;

static void build_network(fc_model *m, const set_arms *a, int di_into_hood) {
  static const char *nodes[6] = {"t", "ip23", "id23", "L23", "ep3", "ed3"};
  m->nn = 6;
  for (int i = 0; i < 6; i++) snprintf(m->node_name[i], FC_NAMELEN, "%s", nodes[i]);
  m->ne = 0;
  const double KI = 100, KC = 120, KB = 40;
  add_el(m, "P", IN(FC_FDP), BN(2), KI, a->p[0], a->p[1], a->p[2], a->p[3]);
  add_el(m, "S", IN(FC_FDS), BN(1), KI, a->s[0], a->s[1], a->s[2], N_);
  add_el(m, "E", IN(FC_ED), ND(N_T), KI, a->e[0], a->e[1], N_, N_);
  add_el(m, "E2", ND(N_T), BN(1), KC, N_, N_, a->central, N_);
  add_el(m, "EP3", ND(N_T), ND(N_EP3), KB, N_, N_, a->ulnar, N_);
  add_el(m, "ED3", ND(N_T), ND(N_ED3), KB, N_, N_, a->radial, N_);
  add_el(m, "TP3", ND(N_EP3), BN(2), KC, N_, N_, N_, a->terminal);
  add_el(m, "TD3", ND(N_ED3), BN(2), KC, N_, N_, N_, a->terminal);
  add_el(m, "IP", IN(FC_PI), ND(N_IP23), KI, a->ip[0], a->ip[1], N_, N_);
  add_el(m, "IP2", ND(N_IP23), BN(1), KB, N_, N_, a->central, N_);
  add_el(m, "IP3", ND(N_IP23), ND(N_EP3), KB, N_, N_, a->ulnar, N_);
  if (di_into_hood) {
    add_el(m, "ID", IN(FC_DI), ND(N_ID23), KI, a->id[0], a->id[1], N_, N_);
    add_el(m, "ID2", ND(N_ID23), BN(1), KB, N_, N_, a->central, N_);
    add_el(m, "ID3", ND(N_ID23), ND(N_ED3), KB, N_, N_, a->radial, N_);
  }
  add_el(m, "L", IN(FC_LUM), ND(N_L23), KI, a->l[0], a->l[1], N_, N_);
  add_el(m, "L2", ND(N_L23), BN(1), KB, N_, N_, a->central, N_);
  add_el(m, "L3", ND(N_L23), ND(N_ED3), KB, N_, N_, a->radial, N_);
  if (!di_into_hood) {
    /* vc1998: DI inserts on the base of the proximal phalanx; node id23 removed */
    add_el(m, "ID", IN(FC_DI), BN(0), KI, a->id[0], a->id[1], N_, N_);
    /* renumber nodes: drop id23 (index 2) */
    for (int e = 0; e < m->ne; e++) {
      fc_end *ends[2] = {&m->el[e].from, &m->el[e].to};
      for (int k = 0; k < 2; k++)
        if (ends[k]->kind == FC_END_NODE && ends[k]->idx > N_ID23) ends[k]->idx--;
    }
    for (int i = N_ID23; i < 5; i++) memcpy(m->node_name[i], m->node_name[i + 1], FC_NAMELEN);
    m->nn = 5;
  }
}

static void human_arms(set_arms *a) {
  memset(a, 0, sizeof *a);
  a->p[0] = K_(-2.90);
  a->p[1] = K_(12.00);
  a->p[2] = K_(6.50);
  a->p[3] = K_(3.64);
  a->s[0] = K_(-1.45);
  a->s[1] = K_(13.20);
  a->s[2] = K_(5.85);
  a->e[0] = K_(0.5);
  a->e[1] = K_(-7.77);
  a->l[0] = K_(3.84);
  a->l[1] = K_(7.00);
  a->id[0] = K_(6.77);
  a->id[1] = K_(2.00);
  a->ip[0] = K_(-4.08);
  a->ip[1] = K_(4.00);
  a->central = K_(-2.75);
  a->ulnar = K_(-1.70);
  a->radial = K_(-2.54);
  a->terminal = K_(-1.50);
}

static void brook_arms(set_arms *a) {
  memset(a, 0, sizeof *a);
  a->p[0] = K_(-2.90);
  a->p[1] = B_(8.32, 8.32);
  a->p[2] = B_(5.76, 7.50);
  a->p[3] = B_(2.97, 3.96);
  a->s[0] = K_(-1.45);
  a->s[1] = B_(9.56, 8.14);
  a->s[2] = B_(4.13, 6.73);
  a->e[0] = K_(0.5);
  a->e[1] = K_(-8.30);
  a->id[0] = K_(5.63);
  a->id[1] = L_(5.62, -1.29);
  a->ip[0] = K_(-5.77);
  a->ip[1] = K_(4.00);
  a->l[0] = K_(4.96);
  a->l[1] = L_(12.53, -2.17);
  a->central = K_(-2.92);
  a->radial = L_(-2.54, 0.47);
  a->ulnar = L_(-1.70, -0.57);
  a->terminal = K_(-1.88);
}

int fc_model_builtin(fc_model *m, const char *name) {
  set_arms a;
  memset(m, 0, sizeof *m);
  shared_values(m);
  if (!strcmp(name, "human") || !strcmp(name, "act") || !strcmp(name, "vc1998")) {
    m->seg[0] = 50;
    m->seg[1] = 31;
    m->seg[2] = 16;
    human_arms(&a);
    build_network(m, &a, strcmp(name, "vc1998") != 0);
    if (!strcmp(name, "act")) { fc_model_act_friction(m); }
  } else if (!strcmp(name, "brook")) {
    m->seg[0] = 50.8;
    m->seg[1] = 25.4;
    m->seg[2] = 19.05;
    brook_arms(&a);
    build_network(m, &a, 1);
  } else {
    return -1;
  }
  snprintf(m->name, sizeof m->name, "%s", name);
  char err[256];
  if (fc_model_finish(m, err, sizeof err)) {
    fprintf(stderr, "fingercap: built-in set %s: %s\n", name, err);
    abort();
  }
  return 0;
}

/* ---------------------------------------------------------------- lookups */

int fc_node_index(const fc_model *m, const char *name) {
  for (int i = 0; i < m->nn; i++)
    if (!strcmp(m->node_name[i], name)) return i;
  return -1;
}
int fc_element_index(const fc_model *m, const char *name) {
  for (int i = 0; i < m->ne; i++)
    if (!strcmp(m->el[i].name, name)) return i;
  return -1;
}
int fc_tendon_index(const fc_model *m, const char *name) {
  for (int i = 0; i < m->nt; i++)
    if (!strcmp(m->tname[i], name)) return i;
  return -1;
}
int fc_joint_index(const char *name) {
  for (int i = 0; i < FC_NJ; i++)
    if (!strcmp(fc_joint_name[i], name)) return i;
  return -1;
}

double fc_ab_limit(const fc_model *m, double q_mcp) {
  double full = m->qmax[FC_AB] < -m->qmin[FC_AB] ? m->qmax[FC_AB] : -m->qmin[FC_AB];
  if (!m->ab_coupling || q_mcp <= m->ab_full_mcp) return full;
  double s = (q_mcp - m->ab_full_mcp) / (m->ab_end_mcp - m->ab_full_mcp);
  return full + s * (m->ab_end_lim - full);
}

int fc_rom_rows_sparse(const fc_model *m, int idx[][2], double a[][2], double b[]) {
  int n = 0;
  for (int j = 0; j < FC_NJ; j++)
    for (int s = -1; s <= 1; s += 2) {
      idx[n][0] = j;
      a[n][0] = s;
      idx[n][1] = -1;
      a[n][1] = 0;
      b[n] = s < 0 ? -m->qmin[j] : m->qmax[j];
      n++;
    }
  if (m->ab_coupling) {
    /* |q_ab| <= full + s (q_mcp - full_mcp) with s < 0: the rows +-q_ab - s q_mcp <= full - s
       full_mcp, looser than the box below full_mcp */
    double full = m->qmax[FC_AB] < -m->qmin[FC_AB] ? m->qmax[FC_AB] : -m->qmin[FC_AB];
    double s = (m->ab_end_lim - full) / (m->ab_end_mcp - m->ab_full_mcp);
    for (int sg = 1; sg >= -1; sg -= 2) {
      idx[n][0] = FC_AB;
      a[n][0] = sg;
      idx[n][1] = s != 0 ? FC_MCP : -1;
      a[n][1] = s != 0 ? -s : 0;
      b[n] = full - s * m->ab_full_mcp;
      n++;
    }
  }
  return n;
}

int fc_rom_rows(const fc_model *m, double a[][FC_NJ], double b[]) {
  int idx[FC_MAXROM][2];
  double as[FC_MAXROM][2];
  int n = fc_rom_rows_sparse(m, idx, as, b);
  for (int k = 0; k < n; k++) {
    memset(a[k], 0, sizeof(double) * FC_NJ);
    for (int e = 0; e < 2; e++)
      if (idx[k][e] >= 0) a[k][idx[k][e]] = as[k][e];
  }
  return n;
}

/* ---------------------------------------------------------------- finish, validate */

static void free_interps(fc_model *m) {
  for (int e = 0; e < m->ne; e++)
    for (int j = 0; j < FC_NJ; j++)
      if (m->el[e].cross[j].interp) {
        gsl_interp_free(m->el[e].cross[j].interp);
        m->el[e].cross[j].interp = NULL;
      }
}

void fc_gsl_errors_returned(void) { gsl_set_error_handler_off(); }

static int finish(fc_model *m, int checksum, char *err, size_t errsz);
int fc_model_finish(fc_model *m, char *err, size_t errsz) { return finish(m, 1, err, errsz); }
int fc_model_finish_member(fc_model *m, char *err, size_t errsz) { return finish(m, 0, err, errsz); }

static int finish(fc_model *m, int checksum, char *err, size_t errsz) {
  /* joints */
  for (int j = 0; j < FC_NJ; j++) {
    if (!(m->qmin[j] < m->qmax[j])) {
      set_err(err, errsz, "joint %s: range min %g >= max %g deg", fc_joint_name[j], m->qmin[j] / DEG, m->qmax[j] / DEG);
      return -1;
    }
    /* the rest posture inside the range of motion (a parameter file says so at its line; this
       is for the values a fit or a population sets) */
    if (m->q0[j] < m->qmin[j] - 1e-12 || m->q0[j] > m->qmax[j] + 1e-12) {
      set_err(err, errsz, "joint %s: rest angle %g deg outside the joint's range %g..%g deg", fc_joint_name[j],
              m->q0[j] / DEG, m->qmin[j] / DEG, m->qmax[j] / DEG);
      return -1;
    }
    if (!(m->kj[j] > 0)) {
      set_err(err, errsz, "joint %s: stiffness must be > 0 N mm/rad", fc_joint_name[j]);
      return -1;
    }
    {
      const double *p = m->pas[j];
      if (!(p[0] >= 0 && p[0] <= 1e4 && p[3] >= 0 && p[3] <= 1e4 && (p[0] == 0 || (p[1] > 0 && p[1] <= 100)) &&
            (p[3] == 0 || (p[4] > 0 && p[4] <= 100)) && fabs(p[2]) <= M_PI && fabs(p[5]) <= M_PI)) {
        set_err(err, errsz,
                "joint %s: passive_double_exp needs A, C within 0..1e4 N mm, B, D within 0 < x <= 100 per rad, qa, qb "
                "within -180..180 deg",
                fc_joint_name[j]);
        return -1;
      }
    }
    if (!(m->bj[j] >= 0) || !(m->Ij[j] > 0)) {
      set_err(err, errsz, "joint %s: damping must be >= 0 and inertia > 0", fc_joint_name[j]);
      return -1;
    }
    if (!(m->fric_c[j] >= 0 && m->fric_mus[j] >= 0 && m->fric_muk[j] >= 0 &&
          m->fric_muk[j] <= m->fric_mus[j] + 1e-15)) {
      set_err(err, errsz, "joint %s: friction values must be >= 0 with mu_k <= mu_s", fc_joint_name[j]);
      return -1;
    }
  }
  if (m->ab_coupling && !(m->ab_full_mcp < m->ab_end_mcp && m->ab_end_lim >= 0)) {
    set_err(err, errsz, "ab coupling: need full-range MCP angle < end MCP angle and end limit >= 0");
    return -1;
  }
  /* a model is one a parameter file can hold: every value within the range the file's reader
     takes, whoever set it (a fit, a population, a program), so that the set it is written as
     reads back */
  for (int j = 0; j < 3; j++)
    if (!(m->seg[j] >= 1 && m->seg[j] <= 1000)) {
      set_err(err, errsz, "segment %d length %g mm: outside 1..1000 mm", j + 1, m->seg[j]);
      return -1;
    }
  for (int k = 0; k < fc_model_nfields; k++) {
    const fc_pfield *p = &fc_model_fields[k];
    if (p->type == FC_PF_ONOFF) continue;
    const int item = !strcmp(p->section, "joint")     ? 1
                     : !strcmp(p->section, "tendon")  ? 2
                     : !strcmp(p->section, "element") ? 3
                                                      : 0;
    const int n = item == 1 ? FC_NJ : item == 2 ? m->nt : item == 3 ? m->ne : 1;
    const double tol = 1e-12 * fmax(1, fmax(fabs(p->lo), fabs(p->hi)));
    for (int i = 0; i < n; i++) {
      const char *at = (const char *)m + p->off + (size_t)i * p->stride;
      const double x = p->type == FC_PF_INT ? (double)*(const int *)at : *(const double *)at / p->scale;
      if (x >= p->lo - tol && x <= p->hi + tol) continue;
      const char *who = item == 1 ? fc_joint_name[i] : item == 2 ? m->tname[i] : item == 3 ? m->el[i].name : "";
      set_err(err, errsz, "%s%s%s: %s = %g: outside %g..%g %s", p->section, *who ? " " : "", who, p->key, x, p->lo,
              p->hi, p->unit);
      return -1;
    }
  }
  for (int t = 0; t < m->nt; t++)
    if (!(m->fmax[t] > 0)) {
      set_err(err, errsz, "tendon %s: max force must be > 0 N", m->tname[t]);
      return -1;
    }
  if (!(m->fmin > 0) || !(m->K_soft > 0) || !(m->node_mass > 0) || !(m->node_damping >= 0) || !(m->k_env > 0) ||
      !(m->k_rot > 0) || !(m->k_stop > 0)) {
    set_err(err, errsz, "model: min tension, soft stiffness, node mass, contact stiffnesses must be > 0");
    return -1;
  }
  if (!(m->tol_joint > 0) || !(m->tol_node > 0) || m->max_iter < 1 || !(m->cont_dq_max > 0) ||
      !(m->cont_h_min > 0 && m->cont_h_min < 1)) {
    set_err(err, errsz, "solver: tolerances must be > 0, max_iter >= 1, 0 < continuation min step < 1");
    return -1;
  }
  /* network */
  for (int e = 0; e < m->ne; e++) {
    fc_element *el = &m->el[e];
    el->ncross = 0;
    for (int j = 0; j < FC_NJ; j++)
      if (el->cross[j].form != FC_FORM_NONE) el->cross_j[el->ncross++] = j;
    el->var_from = el->from.kind == FC_END_NODE ? FC_NJ + el->from.idx : el->origin ? FC_NJ + el->origin - 1 : -1;
    el->var_to = el->to.kind == FC_END_NODE ? FC_NJ + el->to.idx : -1;
  }
  for (int t = 0; t < m->nt; t++) m->input_el[t] = -1;
  m->convex = 1;
  /* the convex solver path's Hessian is a function of the taut set alone: not with a nonlinear
     joint spring (whose energy is convex still, but its curvature moves with q) */
  for (int j = 0; j < FC_NJ; j++)
    if (fc_joint_nonlinear(m, j)) m->convex = 0;
  free_interps(m);
  for (int e = 0; e < m->ne; e++) {
    fc_element *el = &m->el[e];
    if (!(el->K > 0)) {
      set_err(err, errsz, "element %s: stiffness must be > 0 N/mm", el->name);
      return -1;
    }
    if (el->from.kind == FC_END_BONE && el->to.kind == FC_END_BONE) {
      set_err(err, errsz, "element %s: joins two bones (one end must be a node)", el->name);
      return -1;
    }
    if (el->origin && (el->from.kind != FC_END_INPUT || el->origin > m->nn)) {
      set_err(err, errsz, "element %s: a moving origin needs a tendon input and a node", el->name);
      return -1;
    }
    if (el->to.kind == FC_END_INPUT) {
      set_err(err, errsz, "element %s: 'to' must be a node or a bone, not a tendon", el->name);
      return -1;
    }
    if (el->from.kind == FC_END_NODE && el->to.kind == FC_END_NODE && el->from.idx == el->to.idx) {
      set_err(err, errsz, "element %s: joins node %s to itself", el->name, m->node_name[el->from.idx]);
      return -1;
    }
    if (el->from.kind == FC_END_INPUT) {
      if (m->input_el[el->from.idx] >= 0) {
        set_err(err, errsz, "element %s: tendon %s already feeds element %s", el->name, m->tname[el->from.idx],
                m->el[m->input_el[el->from.idx]].name);
        return -1;
      }
      m->input_el[el->from.idx] = e;
    }
    for (int j = 0; j < FC_NJ; j++) {
      fc_cross *c = &el->cross[j];
      if (c->form != FC_FORM_NONE && c->form != FC_FORM_CONST) m->convex = 0;
      if (c->form == FC_FORM_TABLE) {
        if (c->tab_q[0] > m->qmin[j] + 1e-12 || c->tab_q[c->ntab - 1] < m->qmax[j] - 1e-12) {
          set_err(err, errsz, "element %s, joint %s: table covers %g..%g deg, not the range of motion %g..%g deg",
                  el->name, fc_joint_name[j], c->tab_q[0] / DEG, c->tab_q[c->ntab - 1] / DEG, m->qmin[j] / DEG,
                  m->qmax[j] / DEG);
          return -1;
        }
        gsl_interp *ip = gsl_interp_alloc(gsl_interp_steffen, (size_t)c->ntab);
        if (!ip || gsl_interp_init(ip, c->tab_q, c->tab_r, (size_t)c->ntab)) {
          if (ip) gsl_interp_free(ip);
          set_err(err, errsz, "element %s, joint %s: table could not be interpolated", el->name, fc_joint_name[j]);
          return -1;
        }
        c->interp = ip;
      }
      if (c->form == FC_FORM_PULLEY) {
        /* bowstring geometry holds while a cos(q/2) > d sin(q/2) over the whole range */
        for (int k = 0; k <= 200; k++) {
          double q = m->qmin[j] + (m->qmax[j] - m->qmin[j]) * k / 200.0;
          if (!(c->p[1] * cos(q / 2) > c->p[0] * sin(q / 2))) {
            set_err(err, errsz,
                    "element %s, joint %s: pulley d=%g a=%g is past its geometric limit at %.1f deg (need a cos(q/2) > "
                    "d sin(q/2) over %g..%g deg)",
                    el->name, fc_joint_name[j], c->p[0], c->p[1], q / DEG, m->qmin[j] / DEG, m->qmax[j] / DEG);
            return -1;
          }
        }
      }
      if (c->form == FC_FORM_BROOK && (m->qmin[j] <= -2 * M_PI + 0.1 || m->qmax[j] >= 2 * M_PI - 0.1)) {
        set_err(err, errsz, "element %s, joint %s: brook form undefined at |q| = 360 deg", el->name, fc_joint_name[j]);
        return -1;
      }
    }
  }
  for (int t = 0; t < m->nt; t++)
    if (m->input_el[t] < 0) {
      set_err(err, errsz, "tendon %s feeds no element (need one element with from = %s)", m->tname[t], m->tname[t]);
      return -1;
    }
  /* every node must be reached from an input and lead on to something (no dangling mass) */
  for (int n = 0; n < m->nn; n++) {
    int in = 0, out = 0;
    for (int e = 0; e < m->ne; e++) {
      if (m->el[e].to.kind == FC_END_NODE && m->el[e].to.idx == n) in++;
      if (m->el[e].from.kind == FC_END_NODE && m->el[e].from.idx == n) out++;
      if (m->el[e].origin == n + 1) out++;
    }
    if (!in || !out) {
      set_err(err, errsz, "node %s: needs at least one element arriving and one leaving (has %d, %d)", m->node_name[n],
              in, out);
      return -1;
    }
  }
  /* checksum of the canonical text (printing it is most of the work here) */
  m->checksum = 0;
  if (!checksum) return 0;
  char *txt = fc_model_print(m);
  if (!txt) {
    set_err(err, errsz, "out of memory");
    return -1;
  }
  const char *body = strchr(txt, '\n');
  body = body ? body + 1 : txt;
  m->checksum = fc_fnv(FC_FNV_INIT, body, strlen(body));
  free(txt);
  return 0;
}

int fc_model_copy(fc_model *dst, const fc_model *src) {
  memcpy(dst, src, sizeof *dst);
  for (int e = 0; e < dst->ne; e++)
    for (int j = 0; j < FC_NJ; j++) dst->el[e].cross[j].interp = NULL;
  char err[256];
  /* the same parameters, so the same checksum: src's, not printed and hashed again */
  if (finish(dst, 0, err, sizeof err)) return -1;
  dst->checksum = src->checksum;
  return 0;
}

void fc_model_free(fc_model *m) {
  if (m) free_interps(m);
}

/* ---------------------------------------------------------------- canonical text */

typedef struct {
  char *s;
  size_t n, cap;
} sbuf;
static void sb_printf(sbuf *b, const char *fmt, ...) {
  va_list ap;
  for (;;) {
    va_start(ap, fmt);
    int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
    va_end(ap);
    if (k < 0) return;
    if (b->s && b->n + (size_t)k < b->cap) {
      b->n += (size_t)k;
      return;
    }
    size_t nc = (b->cap ? b->cap * 2 : 4096) + (size_t)k;
    char *ns = realloc(b->s, nc);
    if (!ns) return;
    b->s = ns;
    b->cap = nc;
  }
}

static const char *end_name(const fc_model *m, fc_end e) {
  switch (e.kind) {
  case FC_END_INPUT: return m->tname[e.idx];
  case FC_END_NODE: return m->node_name[e.idx];
  default: return fc_bone_name[e.idx];
  }
}

/* the table's fields of section kind, item i, one a line */
static void print_fields(sbuf *b, const fc_model *m, const char *kind, int item) {
  for (int k = 0; k < fc_model_nfields; k++) {
    const fc_pfield *p = &fc_model_fields[k];
    if (strcmp(p->section, kind)) continue;
    const char *base = (const char *)m + p->off + (size_t)item * p->stride;
    if (p->type == FC_PF_ONOFF) sb_printf(b, "%s = %s\n", p->key, *(const int *)base ? "on" : "off");
    else if (p->type == FC_PF_INT) sb_printf(b, "%s = %d\n", p->key, *(const int *)base);
    else {
      double v = *(const double *)base;
      sb_printf(b, "%s = %.12g\n", p->key, p->print_mul != 0 ? v * p->print_mul : v / p->scale);
    }
  }
}

char *fc_model_print(const fc_model *m) {
  sbuf b = {0};
  sb_printf(&b, "# fingercap %s parameter set '%s' (units in key names; angles in degrees)\n", FC_VERSION, m->name);
  sb_printf(&b, "[model]\nname = %s\n", m->name);
  sb_printf(&b, "segments_mm = %.12g %.12g %.12g\n", m->seg[0], m->seg[1], m->seg[2]);
  print_fields(&b, m, "model", 0);
  sb_printf(&b, "nodes =");
  for (int n = 0; n < m->nn; n++) sb_printf(&b, " %s", m->node_name[n]);
  sb_printf(&b, "\n\n[solver]\n");
  print_fields(&b, m, "solver", 0);
  for (int j = 0; j < FC_NJ; j++) {
    sb_printf(&b, "\n[joint %s]\n", fc_joint_name[j]);
    print_fields(&b, m, "joint", j);
    /* printed only where the joint has it (a linear set's text, and so its checksum, unchanged) */
    if (fc_joint_nonlinear(m, j))
      sb_printf(&b, "passive_double_exp = %.12g %.12g %.12g %.12g %.12g %.12g\n", m->pas[j][0], m->pas[j][1],
                m->pas[j][2] / DEG, m->pas[j][3], m->pas[j][4], m->pas[j][5] / DEG);
  }
  for (int t = 0; t < m->nt; t++) {
    sb_printf(&b, "\n[tendon %s]\n", m->tname[t]);
    print_fields(&b, m, "tendon", t);
  }
  for (int e = 0; e < m->ne; e++) {
    const fc_element *el = &m->el[e];
    sb_printf(&b, "\n[element %s]\nfrom = %s\nto = %s\n", el->name, end_name(m, el->from), end_name(m, el->to));
    print_fields(&b, m, "element", e);
    if (el->origin) sb_printf(&b, "origin = %s\n", m->node_name[el->origin - 1]);
    for (int j = 0; j < FC_NJ; j++) {
      if (el->cross[j].form == FC_FORM_NONE) continue;
      char buf[FC_MAXTAB * 48];
      fc_cross_format(&el->cross[j], buf, sizeof buf);
      sb_printf(&b, "%s = %s\n", fc_joint_name[j], buf);
    }
  }
  return b.s;
}
