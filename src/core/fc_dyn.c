/* fc_dyn.c: the dynamic model's right-hand side and Jacobian (built from the same energy
 * gradient and Hessian as the steady-state solver), RK4 and GSL odeiv2 msbdf integration,
 * joint friction and stops, protocols, and quasi-static stick-slip sequences. */
#include "fc_dyn.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "fc_ini.h"
#include "fc_io.h"
#include "fc_posture.h"

static const double DEG = M_PI / 180.0;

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

static int pnum(const char *v, double *x) { return fc_parse_number(v, x) != 0; }

static int phandler(void *u, const char *sec, const char *name, const char *val) {
  pload *L = u;
  fc_protocol *p = L->p;
  if (L->ini.err[0]) return 0;
  if (!name) return 1;
  double x;
  if (!strcmp(sec, "protocol")) {
    if (!strcmp(name, "start")) { snprintf(L->start, sizeof L->start, "%s", val); L->start_line = L->ini.line; }
    else if (!strcmp(name, "contact")) { snprintf(L->contact, sizeof L->contact, "%s", val); L->contact_line = L->ini.line; }
    else if (!strcmp(name, "rest")) {
      if (strcmp(val, "contact") && strcmp(val, "anatomical")) return perr(L, sec, name, val, "expected contact or anatomical");
      snprintf(L->rest, sizeof L->rest, "%s", val);
    } else if (!strcmp(name, "ramp_s")) { if (pnum(val, &x) || x < 0 || x > 1e4) return perr(L, sec, name, val, "expected a ramp time >= 0 s"); p->ramp_s = x; }
    else if (!strcmp(name, "end_s")) { if (pnum(val, &x) || x <= 0 || x > 1e4) return perr(L, sec, name, val, "expected an end time > 0 s"); p->t_end = x; }
    else if (!strcmp(name, "kenv_N_per_mm")) { if (pnum(val, &x) || !(x >= 1e-6 && x <= 1e9)) return perr(L, sec, name, val, "expected a stiffness of 1e-6..1e9 N/mm"); L->kenv = x; }
    else if (!strcmp(name, "description") || !strcmp(name, "name")) return 1;
    else return perr(L, sec, name, val, "unknown key (expected start, contact, rest, ramp_s, end_s, kenv_N_per_mm, description)");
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
        snprintf(msg, sizeof msg, "a step numbered out of order (expected [step %d]: steps are numbered 1, 2, 3, ... in order)", p->nsteps + 1);
        return fc_ini_fail_section(&L->ini, sec, msg);
      }
      if (p->nsteps >= FC_MAXSTEPS) return perr(L, sec, name, val, "too many steps");
      L->cur = p->nsteps++;
      snprintf(L->cur_section, sizeof L->cur_section, "%s", sec);
      if (L->cur > 0) memcpy(p->in[L->cur], p->in[L->cur - 1], sizeof p->in[0]);
      else for (int t = 0; t < FC_NT; t++) p->in[0][t].kind = FC_IN_SOFT, p->in[0][t].value = 0;
    }
    int s = L->cur;
    if (!strcmp(name, "t_s")) {
      if (pnum(val, &x) || x < 0) return perr(L, sec, name, val, "expected a time >= 0 s");
      if (s > 0 && x < p->t[s - 1]) return perr(L, sec, name, val, "step times must not decrease");
      p->t[s] = x; L->step_has_t[s] = 1;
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
  L.m = m; L.p = p; L.cur = -1;
  p->ramp_s = 0.02;
  snprintf(p->path, sizeof p->path, "%s", path);
  if (fc_ini_parse(path, &L.ini, phandler, err, errsz)) return -1;
  if (p->nsteps == 0) { snprintf(err, errsz, "%s: no [step] sections (expected at least one step with TENDON = SPEC)", path); return -1; }
  /* steps without a time follow the previous one by a ramp plus settling time */
  for (int s = 0; s < p->nsteps; s++)
    if (!L.step_has_t[s]) p->t[s] = s == 0 ? 0 : p->t[s - 1] + (p->ramp_s > 0 ? 10 * p->ramp_s : 0.2);
  fc_load_init(m, &p->load);
  memcpy(p->load.in, p->in[p->nsteps - 1], sizeof p->load.in);
  if (L.start[0]) {
    char msg[600];
    if (fc_posture_parse(m, L.start, p->load.q_ref, msg, sizeof msg)) { snprintf(err, errsz, "%s:%d: [protocol] start: %s", path, L.start_line, msg); return -1; }
  }
  if (L.contact[0] && strcmp(L.contact, "none")) {
    if (!strcmp(L.contact, "pin")) p->load.contact = FC_CONTACT_PIN;
    else if (!strcmp(L.contact, "weld")) p->load.contact = FC_CONTACT_WELD;
    else if (!strncmp(L.contact, "plane:", 6)) {
      double n[3];
      if (sscanf(L.contact + 6, "%lf,%lf,%lf", &n[0], &n[1], &n[2]) != 3) { snprintf(err, errsz, "%s:%d: [protocol] contact = %s: expected plane:NX,NY,NZ", path, L.contact_line, L.contact); return -1; }
      double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      if (!(nn > 0)) { snprintf(err, errsz, "%s:%d: [protocol] contact = %s: zero normal", path, L.contact_line, L.contact); return -1; }
      for (int i = 0; i < 3; i++) p->load.n[i] = n[i] / nn;
      p->load.contact = FC_CONTACT_PLANE;
    } else { snprintf(err, errsz, "%s:%d: [protocol] contact = %s: expected none, pin, weld or plane:NX,NY,NZ", path, L.contact_line, L.contact); return -1; }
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

/* ------------------------------------------------------------------ the ODE */

void fc_sim_opts_default(fc_sim_opts *o) {
  memset(o, 0, sizeof *o);
  o->integrator = FC_RK4;
  o->t_sample = 1e-3;
  o->atol = 1e-10;
  o->rtol = 1e-8;
}

int fc_sys_dim(const fc_model *m) { return 2 * fc_nvars(m); }

static void sys_drive(const fc_sys *s, double t, fc_drive *d) {
  if (s->p) { fc_protocol_drive(s->m, s->p, t, d); return; }
  double lam = s->ramp_s > 0 ? t / s->ramp_s : 1;
  if (lam > 1) lam = 1;
  if (lam < 0) lam = 0;
  fc_drive_lerp(&s->drive0, &s->drive, lam, d);
}

/* the range-of-motion stops of the dynamic model: a stiff one-sided spring k_stop on every
 * violated row of the range of motion (the same rows the solver holds exactly), so the coupled
 * ab-ad limit pushes the MCP as well; its long-time limit is the solver's within
 * (reaction / k_stop + s0 / 2). Adds the generalised force to tau and, when J is not NULL, its Jacobian
 * -k_stop a a^T to J (row-major, stride n, joint block at the origin). */
static void stop_forces(const fc_model *m, const double *q, double *tau, double *J, int n) {
  double A[FC_MAXROM][FC_NJ], B[FC_MAXROM];
  int nr = fc_rom_rows(m, A, B);
  for (int k = 0; k < nr; k++) {
    double s = -B[k];
    for (int j = 0; j < FC_NJ; j++) s += A[k][j] * q[j];
    if (s <= 0) continue;
    /* smoothed onset over the first s0 of penetration (force k s^2 / 2 s0, then k (s - s0/2)):
       the stiffness then rises continuously, which a stiff integrator needs to step across it */
    const double s0 = 1e-5;
    double F = s < s0 ? 0.5 * m->k_stop * s * s / s0 : m->k_stop * (s - 0.5 * s0);
    double dF = s < s0 ? m->k_stop * s / s0 : m->k_stop;
    for (int j = 0; j < FC_NJ; j++) {
      if (tau) tau[j] -= F * A[k][j];
      if (J) for (int i = 0; i < FC_NJ; i++) J[j * n + i] -= dF * A[k][j] * A[k][i];
    }
  }
}

/* sum of the tensions of the elements crossing joint j (docs/model.md 6) */
static double crossing_tension(const fc_model *m, const fc_netout *o, int j) {
  double s = 0;
  for (int k = 0; k < m->ne; k++) if (m->el[k].cross[j].form != FC_FORM_NONE) s += o->T[k];
  return s;
}

int fc_sys_rhs(double t, const double *y, double *f, void *vs) {
  fc_sys *s = vs;
  const fc_model *m = s->m;
  const int nv = fc_nvars(m);
  fc_drive d;
  sys_drive(s, t, &d);
  double g[FC_MAXV];
  fc_netout o, *po = s->friction ? &o : NULL;
  fc_net_energy(m, s->ld, &d, y, g, NULL, po);
  s->nrhs++;
  const double *w = y + nv;
  for (int i = 0; i < nv; i++) f[i] = w[i];
  for (int j = 0; j < FC_NJ; j++) {
    double net = -g[j]; /* tendon, spring and contact torque */
    double a = net - m->bj[j] * w[j];
    if (s->friction) {
      double Ft = crossing_tension(m, &o, j);
      double ts = m->fric_c[j] + m->fric_mus[j] * Ft, tk = m->fric_c[j] + m->fric_muk[j] * Ft;
      const double weps = 1e-7;
      if (fabs(w[j]) < weps) {
        if (fabs(net) <= ts) { a = -m->bj[j] * w[j]; f[j] = 0; } /* stuck: static friction balances the net torque */
        else a = net - (net > 0 ? tk : -tk) - m->bj[j] * w[j];
      } else {
        a -= w[j] > 0 ? tk : -tk;
      }
    }
    f[nv + j] = a / m->Ij[j];
  }
  double ts[FC_NJ] = {0};
  stop_forces(m, y, ts, NULL, 0);
  for (int j = 0; j < FC_NJ; j++) f[nv + j] += ts[j] / m->Ij[j];
  for (int n = 0; n < m->nn; n++) {
    int i = FC_NJ + n;
    f[nv + i] = (-g[i] - m->node_damping * w[i]) / m->node_mass;
  }
  return GSL_SUCCESS;
}

int fc_sys_jac(double t, const double *y, double *J, double *dfdt, void *vs) {
  fc_sys *s = vs;
  const fc_model *m = s->m;
  const int nv = fc_nvars(m), n = 2 * nv;
  fc_drive d;
  sys_drive(s, t, &d);
  double g[FC_MAXV], H[FC_MAXV * FC_MAXV];
  fc_net_energy(m, s->ld, &d, y, g, H, NULL);
  memset(J, 0, sizeof(double) * (size_t)(n * n));
  for (int i = 0; i < nv; i++) J[i * n + nv + i] = 1;
  double Hs[FC_NJ * FC_NJ] = {0};
  stop_forces(m, y, NULL, Hs, FC_NJ); /* Hs = -k_stop a a^T of the violated rows */
  for (int i = 0; i < nv; i++) {
    double inv = i < FC_NJ ? 1 / m->Ij[i] : 1 / m->node_mass;
    double c = i < FC_NJ ? m->bj[i] : m->node_damping;
    for (int k = 0; k < nv; k++) J[(nv + i) * n + k] = -H[i * nv + k] * inv;
    if (i < FC_NJ) for (int k = 0; k < FC_NJ; k++) J[(nv + i) * n + k] += Hs[i * FC_NJ + k] * inv;
    J[(nv + i) * n + nv + i] = -c * inv;
  }
  /* df/dt: the drive is piecewise linear in time; a one-sided difference of the gradient */
  double ht = 1e-9, g2[FC_MAXV];
  fc_drive d2;
  sys_drive(s, t + ht, &d2);
  fc_net_energy(m, s->ld, &d2, y, g2, NULL, NULL);
  for (int i = 0; i < nv; i++) {
    dfdt[i] = 0;
    double inv = i < FC_NJ ? 1 / m->Ij[i] : 1 / m->node_mass;
    dfdt[nv + i] = -(g2[i] - g[i]) / ht * inv;
  }
  return GSL_SUCCESS;
}

void fc_sys_energy(const fc_sys *s, double t, const double *y, double *E, double *Pin, double *Pdiss) {
  const fc_model *m = s->m;
  const int nv = fc_nvars(m);
  fc_drive d, d2;
  sys_drive(s, t, &d);
  fc_netout o;
  fc_net_energy(m, s->ld, &d, y, NULL, NULL, &o);
  const double *w = y + nv;
  double el = 0, kin = 0, P = 0, D = 0;
  for (int k = 0; k < m->ne; k++) {
    /* stored energy of every element, effort inputs included (their spring is F/K long) */
    double K = m->el[k].K;
    if (m->el[k].from.kind == FC_END_INPUT && !d.effort[m->el[k].from.idx]) K = d.K[m->el[k].from.idx];
    el += o.T[k] * o.T[k] / (2 * K);
  }
  for (int j = 0; j < FC_NJ; j++) { double dq = y[j] - s->ld->q_rest[j]; el += 0.5 * m->kj[j] * dq * dq; }
  for (int j = 0; j < FC_NJ; j++) { kin += 0.5 * m->Ij[j] * w[j] * w[j]; D += m->bj[j] * w[j] * w[j]; }
  for (int i = 0; i < m->nn; i++) { kin += 0.5 * m->node_mass * w[FC_NJ + i] * w[FC_NJ + i]; D += m->node_damping * w[FC_NJ + i] * w[FC_NJ + i]; }
  /* input power: flow inputs T X'; effort inputs F times the rate of their path length */
  double ht = 1e-7;
  sys_drive(s, t + ht, &d2);
  for (int tn = 0; tn < m->nt; tn++) {
    int k = m->input_el[tn];
    if (!d.effort[tn]) { P += o.T[k] * (d2.X[tn] - d.X[tn]) / ht; continue; }
    /* d/dt (x_dist + excursion) = xdot_dist + sum r w */
    double rate = 0;
    if (m->el[k].to.kind == FC_END_NODE) rate += w[FC_NJ + m->el[k].to.idx];
    if (m->el[k].origin) rate -= w[FC_NJ + m->el[k].origin - 1];
    for (int j = 0; j < FC_NJ; j++) rate += o.r[k][j] * w[j];
    /* x_in = x_dist + excursion + F/K: the source also stretches its own element as F ramps */
    rate += (d2.F[tn] - d.F[tn]) / ht / m->el[k].K;
    P += d.F[tn] * rate;
  }
  *E = el + kin;
  *Pin = P;
  *Pdiss = D;
}

void fc_sys_tension_rates(const fc_sys *s, double t, const double *y, const double Xdot[FC_NT], double *dFdt) {
  const fc_model *m = s->m;
  const int nv = fc_nvars(m);
  fc_drive d;
  sys_drive(s, t, &d);
  fc_netout o;
  fc_net_energy(m, s->ld, &d, y, NULL, NULL, &o);
  const double *w = y + nv;
  for (int k = 0; k < m->ne; k++) {
    const fc_element *el = &m->el[k];
    double rate = 0, K = el->K;
    if (el->from.kind == FC_END_INPUT) {
      rate += Xdot[el->from.idx];
      K = d.K[el->from.idx];
      if (el->origin) rate += w[FC_NJ + el->origin - 1];
    } else if (el->from.kind == FC_END_NODE) rate += w[FC_NJ + el->from.idx];
    if (el->to.kind == FC_END_NODE) rate -= w[FC_NJ + el->to.idx];
    for (int j = 0; j < FC_NJ; j++) rate -= o.r[k][j] * w[j];
    dFdt[k] = o.delta[k] > 0 ? K * rate : 0;
  }
}

double fc_rk4_dt(const fc_model *m) {
  /* fastest rates: damping b/I and c/m (real eigenvalues), and stiffness sqrt(K_eff / I) */
  double rate = 0;
  for (int j = 0; j < FC_NJ; j++) {
    double K = m->kj[j];
    for (int k = 0; k < m->ne; k++) {
      double r = fabs(m->el[k].cross[j].p[0]) + fabs(m->el[k].cross[j].p[1]) * 2;
      if (m->el[k].cross[j].form == FC_FORM_TABLE) { r = 0; for (int i = 0; i < m->el[k].cross[j].ntab; i++) if (fabs(m->el[k].cross[j].tab_r[i]) > r) r = fabs(m->el[k].cross[j].tab_r[i]); }
      K += m->el[k].K * r * r;
    }
    K += m->k_env * 100 * 100 + m->k_stop;
    /* an overdamped joint's fast root is b/I; an underdamped one's modulus sqrt(K/I) */
    double rj = fmax(m->bj[j] / m->Ij[j], 2 * sqrt(K / m->Ij[j]));
    if (rj > rate) rate = rj;
  }
  double Kn = 0;
  for (int k = 0; k < m->ne; k++) Kn += m->el[k].K;
  double rn = m->node_damping / m->node_mass + 2 * sqrt(Kn / m->node_mass);
  if (rn > rate) rate = rn;
  return 2.5 / rate;
}

void fc_rk4_step(fc_sys *s, double t, double dt, double *y) {
  const int n = fc_sys_dim(s->m);
  double k1[2 * FC_MAXV], k2[2 * FC_MAXV], k3[2 * FC_MAXV], k4[2 * FC_MAXV], yt[2 * FC_MAXV];
  fc_sys_rhs(t, y, k1, s);
  for (int i = 0; i < n; i++) yt[i] = y[i] + 0.5 * dt * k1[i];
  fc_sys_rhs(t + 0.5 * dt, yt, k2, s);
  for (int i = 0; i < n; i++) yt[i] = y[i] + 0.5 * dt * k2[i];
  fc_sys_rhs(t + 0.5 * dt, yt, k3, s);
  for (int i = 0; i < n; i++) yt[i] = y[i] + dt * k3[i];
  fc_sys_rhs(t + dt, yt, k4, s);
  const int nv = fc_nvars(s->m);
  double w0[FC_NJ];
  for (int j = 0; j < FC_NJ; j++) w0[j] = y[nv + j];
  for (int i = 0; i < n; i++) y[i] += dt / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  if (s->friction)
    for (int j = 0; j < FC_NJ; j++) /* a joint whose velocity passes through zero stops there */
      if ((w0[j] > 0 && y[nv + j] < 0) || (w0[j] < 0 && y[nv + j] > 0)) y[nv + j] = 0;
}

static int gsl_rhs(double t, const double y[], double f[], void *p) { return fc_sys_rhs(t, y, f, p); }
static int gsl_jac(double t, const double y[], double *dfdy, double dfdt[], void *p) { return fc_sys_jac(t, y, dfdy, dfdt, p); }

typedef struct {
  gsl_odeiv2_system sys;
  gsl_odeiv2_driver *drv; /* msbdf needs its driver for the control of its internal iteration */
  double h;
} bdf;

static int bdf_init(bdf *b, fc_sys *s, double atol, double rtol) {
  size_t n = (size_t)fc_sys_dim(s->m);
  b->sys.function = gsl_rhs; b->sys.jacobian = gsl_jac; b->sys.dimension = n; b->sys.params = s;
  b->h = 1e-9;
  b->drv = gsl_odeiv2_driver_alloc_y_new(&b->sys, gsl_odeiv2_step_msbdf, b->h, atol, rtol);
  return b->drv ? 0 : -1;
}
static void bdf_free(bdf *b) {
  if (b->drv) gsl_odeiv2_driver_free(b->drv);
  b->drv = NULL;
}
/* one adaptive step toward t1 (GSL's status: 0 or its error code) */
static int bdf_advance(bdf *b, double *t, double t1, double *y) {
  return gsl_odeiv2_evolve_apply(b->drv->e, b->drv->c, b->drv->s, &b->sys, t, t1, &b->h, y);
}

static void init_state(const fc_model *m, const fc_load *ld, double *y) {
  const int nv = fc_nvars(m);
  memset(y, 0, sizeof(double) * (size_t)(2 * nv));
  memcpy(y, ld->q_ref, sizeof ld->q_ref);
}

int fc_sim_steady(const fc_model *m, const fc_load *ld, fc_integrator integ, double dt, double ramp_s, double wtol,
                  double t_max, double *v, double *t_stop, long *nrhs) {
  fc_sys s;
  memset(&s, 0, sizeof s);
  s.m = m; s.ld = ld; s.ramp_s = ramp_s;
  fc_drive_at(m, ld->in, 0, &s.drive0);
  fc_drive_at(m, ld->in, 1, &s.drive);
  const int nv = fc_nvars(m);
  double y[2 * FC_MAXV];
  init_state(m, ld, y);
  if (dt <= 0) dt = fc_rk4_dt(m);
  double t = 0;
  int ret = -1;
  /* a minimum time before the test, so that the start (at rest) does not count as steady */
  double t_min = ramp_s + 1e-3;
  bdf b;
  memset(&b, 0, sizeof b);
  if (integ == FC_BDF && bdf_init(&b, &s, 1e-9, 1e-7)) { bdf_free(&b); return -2; }
  while (t < t_max) {
    if (integ == FC_RK4) { fc_rk4_step(&s, t, dt, y); t += dt; }
    else if (bdf_advance(&b, &t, t_max, y)) break;
    if (t > t_min) {
      int steady = 1;
      for (int j = 0; j < FC_NJ; j++) if (fabs(y[nv + j]) >= wtol) { steady = 0; break; }
      if (steady) { ret = 0; break; }
    }
  }
  if (integ == FC_BDF) bdf_free(&b);
  memcpy(v, y, sizeof(double) * (size_t)nv);
  if (t_stop) *t_stop = t;
  if (nrhs) *nrhs = s.nrhs;
  return ret;
}

int fc_simulate(const fc_model *m, const fc_protocol *p, const fc_sim_opts *o, FILE *out, char *err, size_t errsz) {
  fc_sys s;
  memset(&s, 0, sizeof s);
  s.m = m; s.ld = &p->load; s.p = p; s.friction = o->friction;
  if (o->friction && o->integrator == FC_BDF) { snprintf(err, errsz, "friction is integrated with --integrator rk4 (the stick-slip switch is not smooth)"); return -1; }
  const int nv = fc_nvars(m);
  double y[2 * FC_MAXV];
  init_state(m, &p->load, y);
  double dt = o->dt > 0 ? o->dt : fc_rk4_dt(m);
  double t_end = o->t_end > 0 ? o->t_end : p->t_end;
  fc_prov_write(out, "# ");
  fprintf(out, "# simulate %s, integrator %s, %s, friction %s; protocol %s\n", m->name, o->integrator == FC_RK4 ? "rk4" : "bdf (gsl msbdf, analytic Jacobian)",
          o->integrator == FC_RK4 ? "fixed step" : "adaptive", o->friction ? "on" : "off", p->path);
  if (o->integrator == FC_RK4) fprintf(out, "# rk4 step %.4g s\n", dt);
  fprintf(out, "t_s");
  for (int j = 0; j < FC_NJ; j++) fprintf(out, ",%s_deg", fc_joint_name[j]);
  for (int k = 0; k < m->ne; k++) fprintf(out, ",T_%s_N", m->el[k].name);
  for (int n = 0; n < m->nn; n++) fprintf(out, ",x_%s_mm", m->node_name[n]);
  fputc('\n', out);
  bdf b;
  memset(&b, 0, sizeof b);
  if (o->integrator == FC_BDF && bdf_init(&b, &s, o->atol, o->rtol)) { bdf_free(&b); snprintf(err, errsz, "out of memory"); return -1; }
  double t = 0, t_next = 0;
  long nout = 0, ntot = (long)(t_end / o->t_sample) + 1;
  int ret = 0;
  while (1) {
    if (t >= t_next - 1e-15) {
      fc_drive d;
      sys_drive(&s, t, &d);
      fc_netout no;
      fc_net_energy(m, &p->load, &d, y, NULL, NULL, &no);
      fprintf(out, "%.6f", t);
      for (int j = 0; j < FC_NJ; j++) fprintf(out, ",%.6f", y[j] / DEG);
      for (int k = 0; k < m->ne; k++) fprintf(out, ",%.6f", no.T[k]);
      for (int n = 0; n < m->nn; n++) fprintf(out, ",%.6f", y[FC_NJ + n]);
      fputc('\n', out);
      t_next += o->t_sample;
      fc_progress("simulate", ++nout, ntot);
    }
    if (t >= t_end - 1e-15) break;
    double t1 = t_next < t_end ? t_next : t_end;
    /* the drive has kinks where a step starts and where its ramp ends: integrate up to each
       exactly and restart the multistep history there */
    int at_break = 0;
    for (int k = 0; k < p->nsteps; k++) {
      double bk[2] = {p->t[k], p->t[k] + p->ramp_s};
      for (int e = 0; e < 2; e++)
        if (bk[e] > t + 1e-15 && bk[e] <= t1) { t1 = bk[e]; at_break = 1; }
    }
    if (o->integrator == FC_RK4) {
      while (t < t1 - 1e-15) { double h = dt < t1 - t ? dt : t1 - t; fc_rk4_step(&s, t, h, y); t += h; }
    } else {
      while (t < t1 - 1e-15) {
        int r = bdf_advance(&b, &t, t1, y);
        if (r) { snprintf(err, errsz, "BDF integration failed at t = %g s (GSL: %s, step %.3g s)", t, gsl_strerror(r), b.h); ret = -1; goto done; }
      }
      if (at_break) { gsl_odeiv2_driver_reset(b.drv); b.h = 1e-9; }
    }
    for (int i = 0; i < 2 * nv; i++) if (!isfinite(y[i])) { snprintf(err, errsz, "the state became non-finite at t = %g s (time step too large?)", t); ret = -1; goto done; }
  }
done:
  if (o->integrator == FC_BDF) bdf_free(&b);
  return ret;
}

/* ------------------------------------------------------------------ quasi-static friction */

/* one equilibrium at drive d with stick-slip: stuck joints held where they are; slipping joints
 * feel kinetic friction against their motion (an external torque, updated to the tensions by a
 * fixed-point iteration); a stuck joint whose lock torque exceeds the static torque slips; a
 * slipping joint that would move backwards sticks. */
static int friction_equilibrium(const fc_model *m, const fc_load *ld0, const fc_drive *d, double *v, int *stuck, double *tauf, fc_info *inf) {
  fc_load ld = *ld0;
  const int nv = fc_nvars(m);
  double vprev[FC_MAXV];
  memcpy(vprev, v, sizeof(double) * (size_t)nv);
  int dir[FC_NJ] = {0};
  for (int round = 0; round < 60; round++) {
    int fixed[FC_MAXV] = {0};
    for (int j = 0; j < FC_NJ; j++) fixed[j] = stuck[j];
    double vt[FC_MAXV];
    int s = 0;
    /* kinetic friction depends on the tensions: iterate to a fixed point */
    for (int fp = 0; fp < 30; fp++) {
      for (int j = 0; j < FC_NJ; j++) ld.tau_ext[j] = stuck[j] ? 0 : tauf[j];
      memcpy(vt, v, sizeof(double) * (size_t)nv);
      for (int j = 0; j < FC_NJ; j++) if (stuck[j]) vt[j] = vprev[j];
      s = fc_solve_at(m, &ld, d, fixed, vt, inf);
      if (s != FC_CONVERGED) return s;
      fc_netout o;
      fc_net_energy(m, &ld, d, vt, NULL, NULL, &o);
      double change = 0;
      for (int j = 0; j < FC_NJ; j++) {
        if (stuck[j]) continue;
        double tk = m->fric_c[j] + m->fric_muk[j] * crossing_tension(m, &o, j);
        double nt = -dir[j] * tk;
        if (fabs(nt - tauf[j]) > change) change = fabs(nt - tauf[j]);
        tauf[j] = nt;
      }
      if (change < 1e-9) break;
    }
    memcpy(v, vt, sizeof(double) * (size_t)nv);
    /* static check of the stuck joints, backward check of the slipping ones */
    double g[FC_MAXV];
    fc_netout o;
    ld.tau_ext[0] = ld.tau_ext[1] = ld.tau_ext[2] = ld.tau_ext[3] = 0;
    fc_net_energy(m, &ld, d, v, g, NULL, &o);
    int changed = 0, worst = -1;
    double wexcess = 0;
    /* the flexion-dependent ab-ad limit, when ab rides it above the MCP angle of full range: the
       row a . q <= b, a = (sign ab, c), couples the locks of ab and MCP through its reaction
       lambda >= 0 (the collateral ligaments push ab inward and the MCP toward extension) */
    double ts[FC_NJ], L[FC_NJ], a_ab = 0, a_m = 0, lam = 0;
    int row = m->ab_coupling && v[FC_AB] != 0 && v[FC_MCP] >= m->ab_full_mcp - 1e-9 && fabs(v[FC_AB]) >= fc_ab_limit(m, v[FC_MCP]) - 1e-9;
    for (int j = 0; j < FC_NJ; j++) { ts[j] = m->fric_c[j] + m->fric_mus[j] * crossing_tension(m, &o, j); L[j] = g[j]; }
    if (row) {
      a_ab = v[FC_AB] > 0 ? 1 : -1;
      a_m = (fc_ab_limit(m, m->ab_full_mcp) - m->ab_end_lim) / (m->ab_end_mcp - m->ab_full_mcp);
      if (stuck[FC_AB] && stuck[FC_MCP]) {
        /* both held: the lambda that best keeps both locks within static friction (the ends of
           the two feasible intervals are the candidates) */
        double cand[5] = {0, (ts[FC_AB] - g[FC_AB]) / a_ab, (-ts[FC_AB] - g[FC_AB]) / a_ab, (ts[FC_MCP] - g[FC_MCP]) / a_m, (-ts[FC_MCP] - g[FC_MCP]) / a_m};
        double bestx = INFINITY;
        for (int c = 0; c < 5; c++) {
          if (!(cand[c] >= 0)) continue;
          double e1 = fabs(g[FC_AB] + cand[c] * a_ab) - ts[FC_AB], e2 = fabs(g[FC_MCP] + cand[c] * a_m) - ts[FC_MCP];
          double x = e1 > e2 ? e1 : e2;
          if (x < bestx - 1e-12) { bestx = x; lam = cand[c]; }
        }
      } else if (stuck[FC_AB]) {
        /* the MCP slides against the row: its reaction from the MCP's equation */
        lam = -(g[FC_MCP] - tauf[FC_MCP]) / a_m;
        if (lam < 0) lam = 0;
      }
      if (stuck[FC_AB]) L[FC_AB] = g[FC_AB] + lam * a_ab;
      if (stuck[FC_MCP]) L[FC_MCP] = g[FC_MCP] + lam * a_m;
    }
    for (int j = 0; j < FC_NJ; j++) {
      if (stuck[j]) {
        double excess = fabs(L[j]) - ts[j]; /* the lock must apply L_j; friction can give ts */
        int at_stop = (v[j] <= m->qmin[j] + 1e-12 && L[j] > 0) || (v[j] >= m->qmax[j] - 1e-12 && L[j] < 0);
        if (excess > 1e-9 && !at_stop && excess > wexcess) { wexcess = excess; worst = j; }
      } else if ((v[j] - vprev[j]) * dir[j] < -1e-9) {
        if (j == FC_AB && row && fabs(v[FC_AB]) < fabs(vprev[FC_AB])) {
          /* on the flexion-dependent limit and pushed inward by it: it slides that way, kinetic
             friction against that motion */
          dir[j] = -dir[j];
          tauf[j] = -dir[j] * (m->fric_c[j] + m->fric_muk[j] * crossing_tension(m, &o, j));
          changed = 1;
          continue;
        }
        stuck[j] = 1; v[j] = vprev[j]; changed = 1;
      }
    }
    if (worst >= 0) {
      /* release the most overloaded joint first: releasing one changes the others' loads */
      stuck[worst] = 0; dir[worst] = L[worst] > 0 ? -1 : 1;
      tauf[worst] = -dir[worst] * (m->fric_c[worst] + m->fric_muk[worst] * crossing_tension(m, &o, worst));
      changed = 1;
    }
    if (!changed) {
      for (int j = 0; j < FC_NJ; j++) if (stuck[j]) tauf[j] = L[j]; /* static friction holds the joint */
      return FC_CONVERGED;
    }
  }
  return FC_NOT_CONVERGED;
}

int fc_solve_path_friction(const fc_model *m, const fc_load *ld, const fc_drive *da, const fc_drive *db, double *v,
                           fc_info *info, fc_seq_result *sr) {
  /* quasi-static loading in equal increments; at the end of each increment every joint ends
     either stuck or in sliding equilibrium */
  const int nsub = 20;
  double tauf[FC_NJ] = {0};
  for (int k = 1; k <= nsub; k++) {
    fc_drive d;
    fc_drive_lerp(da, db, (double)k / nsub, &d);
    for (int j = 0; j < FC_NJ; j++) sr->stuck[j] = 1; /* a quasi-static joint comes to rest after each increment */
    int s = friction_equilibrium(m, ld, &d, v, sr->stuck, tauf, info);
    if (s != FC_CONVERGED) { info->status = s; return s; }
    info->steps++;
  }
  memcpy(sr->tau_f, tauf, sizeof tauf);
  info->status = FC_CONVERGED;
  return FC_CONVERGED;
}

int fc_seq_solve_friction(const fc_model *m, const fc_load *ld, int locked, fc_state *st, fc_seq_result *sr) {
  if (locked) return fc_solve(m, ld, 1, st); /* a locked posture has no motion for friction to resist */
  fc_drive d0, d1;
  fc_drive_at(m, ld->in, 0, &d0);
  fc_drive_at(m, ld->in, 1, &d1);
  memset(&st->info, 0, sizeof st->info);
  memset(st->v, 0, sizeof st->v);
  memcpy(st->v, ld->q_ref, sizeof ld->q_ref);
  double v0[FC_MAXV];
  memcpy(v0, st->v, sizeof v0);
  memset(sr, 0, sizeof *sr);
  int s = fc_solve_path_friction(m, ld, &d0, &d1, st->v, &st->info, sr);
  fc_state_finish(m, ld, &d1, NULL, v0, st);
  return s;
}

int fc_sequence_states(const fc_model *m, const fc_protocol *p, int friction, double (*vout)[FC_MAXV], int (*stuck)[FC_NJ]) {
  double v[FC_MAXV] = {0};
  memcpy(v, p->load.q_ref, sizeof p->load.q_ref);
  fc_drive da, db;
  fc_drive_at(m, p->in[0], 0, &da);
  for (int s = 0; s < p->nsteps; s++) {
    fc_drive_at(m, p->in[s], 1, &db);
    fc_info inf = {0};
    fc_seq_result sr = {{0}, {0}, 0};
    int r = friction ? fc_solve_path_friction(m, &p->load, &da, &db, v, &inf, &sr)
                     : fc_solve_path(m, &p->load, &da, &db, NULL, v, &inf);
    if (r != FC_CONVERGED) return -1 - s;
    memcpy(vout[s], v, sizeof v);
    if (stuck) for (int j = 0; j < FC_NJ; j++) stuck[s][j] = friction ? sr.stuck[j] : 0;
    da = db;
  }
  return 0;
}

int fc_sequence_postures_partial(const fc_model *m, const fc_protocol *p, int friction, double q[][FC_NJ]) {
  double (*v)[FC_MAXV] = malloc(sizeof(double[FC_MAXV]) * (size_t)(p->nsteps > 0 ? p->nsteps : 1));
  if (!v) return 1;
  int r = fc_sequence_states(m, p, friction, v, NULL);
  int ok = r == 0 ? p->nsteps : -1 - r; /* steps that converged */
  for (int s = 0; s < ok; s++) memcpy(q[s], v[s], sizeof(double) * FC_NJ);
  free(v);
  return r == 0 ? 0 : ok + 1;
}

int fc_sequence_postures(const fc_model *m, const fc_protocol *p, int friction, double q[][FC_NJ]) {
  double (*v)[FC_MAXV] = malloc(sizeof(double[FC_MAXV]) * (size_t)(p->nsteps > 0 ? p->nsteps : 1));
  if (!v) return -1;
  int r = fc_sequence_states(m, p, friction, v, NULL);
  if (r == 0) for (int s = 0; s < p->nsteps; s++) memcpy(q[s], v[s], sizeof(double) * FC_NJ);
  free(v);
  return r;
}

int fc_sequence_run(const fc_model *m, const fc_protocol *p, int friction, FILE *out, char *err, size_t errsz) {
  double v[FC_MAXV] = {0};
  memcpy(v, p->load.q_ref, sizeof p->load.q_ref);
  fc_drive da, db;
  fc_drive_at(m, p->in[0], 0, &da);
  fc_prov_write(out, "# ");
  fprintf(out, "# sequence %s: quasi-static equilibria, friction %s; sequence %s\n", m->name, friction ? "on (stick-slip)" : "off", p->path);
  fprintf(out, "step");
  for (int t = 0; t < m->nt; t++) fprintf(out, ",%s", m->tname[t]);
  for (int j = 0; j < FC_NJ; j++) fprintf(out, ",%s_deg", fc_joint_name[j]);
  for (int k = 0; k < m->ne; k++) fprintf(out, ",T_%s_N", m->el[k].name);
  for (int j = 0; j < FC_NJ; j++) fprintf(out, ",stuck_%s", fc_joint_name[j]);
  fprintf(out, ",residual_Nmm\n");
  for (int s = 0; s < p->nsteps; s++) {
    fc_drive_at(m, p->in[s], 1, &db);
    fc_info inf = {0};
    fc_seq_result sr = {{0}, {0}, 0};
    int r = friction ? fc_solve_path_friction(m, &p->load, &da, &db, v, &inf, &sr)
                     : fc_solve_path(m, &p->load, &da, &db, NULL, v, &inf);
    if (r != FC_CONVERGED) { snprintf(err, errsz, "step %d: %s", s + 1, fc_status_str(r)); return -1; }
    fc_netout o;
    fc_net_energy(m, &p->load, &db, v, NULL, NULL, &o);
    fprintf(out, "%d", s + 1);
    for (int t = 0; t < m->nt; t++) { char b[32]; fc_input_format(&p->in[s][t], b, sizeof b); fprintf(out, ",%s", b); }
    for (int j = 0; j < FC_NJ; j++) fprintf(out, ",%.6f", v[j] / DEG);
    for (int k = 0; k < m->ne; k++) fprintf(out, ",%.6f", o.T[k]);
    for (int j = 0; j < FC_NJ; j++) fprintf(out, ",%d", friction ? sr.stuck[j] : 0);
    fprintf(out, ",%.3g\n", inf.residual_joint);
    fc_progress("sequence", s + 1, p->nsteps);
    da = db;
  }
  return 0;
}
