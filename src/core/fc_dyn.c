/* fc_dyn.c: the dynamic model's right-hand side and Jacobian (built from the same energy
 * gradient and Hessian as the steady-state solver), RK4 and GSL odeiv2 msbdf integration, joint
 * stops, and the simulation of a protocol (its rows streamed as they are integrated). */
#include "fc_dyn.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "fc_io.h"

static const double DEG = M_PI / 180.0;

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
  if (s->p) {
    fc_protocol_drive(s->m, s->p, t, d);
    return;
  }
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
      if (J)
        for (int i = 0; i < FC_NJ; i++) J[j * n + i] -= dF * A[k][j] * A[k][i];
    }
  }
}

/* sum of the tensions of the elements crossing joint j (docs/model.md 6) */
double fc_crossing_tension(const fc_model *m, const fc_netout *o, int j) {
  double s = 0;
  for (int k = 0; k < m->ne; k++)
    if (m->el[k].cross[j].form != FC_FORM_NONE) s += o->T[k];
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
      double Ft = fc_crossing_tension(m, &o, j);
      double ts = m->fric_c[j] + m->fric_mus[j] * Ft, tk = m->fric_c[j] + m->fric_muk[j] * Ft;
      const double weps = 1e-7;
      if (fabs(w[j]) < weps) {
        if (fabs(net) <= ts) {
          a = -m->bj[j] * w[j];
          f[j] = 0;
        } /* stuck: static friction balances the net torque */
        else
          a = net - (net > 0 ? tk : -tk) - m->bj[j] * w[j];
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
    if (i < FC_NJ)
      for (int k = 0; k < FC_NJ; k++) J[(nv + i) * n + k] += Hs[i * FC_NJ + k] * inv;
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
  for (int j = 0; j < FC_NJ; j++) {
    double M, dM;
    el += fc_joint_passive(m, j, y[j], s->ld->q_rest[j], &M, &dM);
  }
  for (int j = 0; j < FC_NJ; j++) {
    kin += 0.5 * m->Ij[j] * w[j] * w[j];
    D += m->bj[j] * w[j] * w[j];
  }
  for (int i = 0; i < m->nn; i++) {
    kin += 0.5 * m->node_mass * w[FC_NJ + i] * w[FC_NJ + i];
    D += m->node_damping * w[FC_NJ + i] * w[FC_NJ + i];
  }
  /* input power: flow inputs T X'; effort inputs F times the rate of their path length */
  double ht = 1e-7;
  sys_drive(s, t + ht, &d2);
  for (int tn = 0; tn < m->nt; tn++) {
    int k = m->input_el[tn];
    if (!d.effort[tn]) {
      P += o.T[k] * (d2.X[tn] - d.X[tn]) / ht;
      continue;
    }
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
    if (fc_joint_nonlinear(m, j)) { /* the double exponential's steepest slope over the range */
      double M, dM1, dM2;
      fc_joint_passive(m, j, m->qmin[j], m->q0[j], &M, &dM1);
      fc_joint_passive(m, j, m->qmax[j], m->q0[j], &M, &dM2);
      K = fmax(dM1, dM2);
    }
    for (int k = 0; k < m->ne; k++) {
      double r = fabs(m->el[k].cross[j].p[0]) + fabs(m->el[k].cross[j].p[1]) * 2;
      if (m->el[k].cross[j].form == FC_FORM_TABLE) {
        r = 0;
        for (int i = 0; i < m->el[k].cross[j].ntab; i++)
          if (fabs(m->el[k].cross[j].tab_r[i]) > r) r = fabs(m->el[k].cross[j].tab_r[i]);
      }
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
static int gsl_jac(double t, const double y[], double *dfdy, double dfdt[], void *p) {
  return fc_sys_jac(t, y, dfdy, dfdt, p);
}

typedef struct {
  gsl_odeiv2_system sys;
  gsl_odeiv2_driver *drv; /* msbdf needs its driver for the control of its internal iteration */
  double h;
} bdf;

static int bdf_init(bdf *b, fc_sys *s, double atol, double rtol) {
  size_t n = (size_t)fc_sys_dim(s->m);
  b->sys.function = gsl_rhs;
  b->sys.jacobian = gsl_jac;
  b->sys.dimension = n;
  b->sys.params = s;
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
  s.m = m;
  s.ld = ld;
  s.ramp_s = ramp_s;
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
  if (integ == FC_BDF && bdf_init(&b, &s, 1e-9, 1e-7)) {
    bdf_free(&b);
    return -2;
  }
  while (t < t_max) {
    if (integ == FC_RK4) {
      fc_rk4_step(&s, t, dt, y);
      t += dt;
    } else if (bdf_advance(&b, &t, t_max, y)) break;
    if (t > t_min) {
      int steady = 1;
      for (int j = 0; j < FC_NJ; j++)
        if (fabs(y[nv + j]) >= wtol) {
          steady = 0;
          break;
        }
      if (steady) {
        ret = 0;
        break;
      }
    }
  }
  if (integ == FC_BDF) bdf_free(&b);
  memcpy(v, y, sizeof(double) * (size_t)nv);
  if (t_stop) *t_stop = t;
  if (nrhs) *nrhs = s.nrhs;
  return ret;
}

void fc_series_free(fc_series *s) {
  free(s->v);
  memset(s, 0, sizeof *s);
}

/* one sample appended: t, the angles (deg), the element tensions, the node displacements */
static int series_add(fc_series *s, const fc_sys *sys, double t, const double *y) {
  const fc_model *m = sys->m;
  if (s->n == s->cap) {
    long cap = s->cap ? 2 * s->cap : 256;
    double *v = realloc(s->v, sizeof(double) * (size_t)cap * (size_t)s->ncol);
    if (!v) return -1;
    s->v = v;
    s->cap = cap;
  }
  fc_drive d;
  sys_drive(sys, t, &d);
  fc_netout no;
  fc_net_energy(m, sys->ld, &d, y, NULL, NULL, &no);
  double *r = s->v + (size_t)s->n * (size_t)s->ncol;
  r[0] = t;
  for (int j = 0; j < FC_NJ; j++) r[1 + j] = y[j] / DEG;
  for (int k = 0; k < m->ne; k++) r[1 + FC_NJ + k] = no.T[k];
  for (int n = 0; n < m->nn; n++) r[1 + FC_NJ + m->ne + n] = y[FC_NJ + n];
  s->n++;
  return 0;
}

int fc_simulate_series(const fc_model *m, const fc_protocol *p, const fc_sim_opts *o, fc_series *out, char *err,
                       size_t errsz) {
  memset(out, 0, sizeof *out);
  out->ncol = 1 + FC_NJ + m->ne + m->nn;
  fc_sys s;
  memset(&s, 0, sizeof s);
  s.m = m;
  s.ld = &p->load;
  s.p = p;
  s.friction = o->friction;
  if (o->friction && o->integrator == FC_BDF) {
    snprintf(err, errsz, "friction is integrated with --integrator rk4 (the stick-slip switch is not smooth)");
    return -1;
  }
  const int nv = fc_nvars(m);
  double y[2 * FC_MAXV];
  init_state(m, &p->load, y);
  double dt = o->dt > 0 ? o->dt : fc_rk4_dt(m);
  double t_end = o->t_end > 0 ? o->t_end : p->t_end;
  bdf b;
  memset(&b, 0, sizeof b);
  if (o->integrator == FC_BDF && bdf_init(&b, &s, o->atol, o->rtol)) {
    bdf_free(&b);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  double t = 0, t_next = 0;
  long ntot = (long)(t_end / o->t_sample) + 1;
  int ret = 0;
  while (1) {
    if (t >= t_next - 1e-15) {
      if (series_add(out, &s, t, y)) {
        snprintf(err, errsz, "out of memory");
        ret = -1;
        goto done;
      }
      t_next += o->t_sample;
      fc_progress("simulate", out->n, ntot);
    }
    if (t >= t_end - 1e-15) {
      /* the end state is the series' last row, whether or not the end falls on the sampling grid */
      if (!out->n || fabs(out->v[(size_t)(out->n - 1) * (size_t)out->ncol] - t) > 1e-12)
        if (series_add(out, &s, t, y)) {
          snprintf(err, errsz, "out of memory");
          ret = -1;
          goto done;
        }
      break;
    }
    double t1 = t_next < t_end ? t_next : t_end;
    /* the drive has kinks where a step starts and where its ramp ends: integrate up to each
       exactly and restart the multistep history there */
    int at_break = 0;
    for (int k = 0; k < p->nsteps; k++) {
      double bk[2] = {p->t[k], p->t[k] + p->ramp_s};
      for (int e = 0; e < 2; e++)
        if (bk[e] > t + 1e-15 && bk[e] <= t1) {
          t1 = bk[e];
          at_break = 1;
        }
    }
    if (o->integrator == FC_RK4) {
      while (t < t1 - 1e-15) {
        double h = dt < t1 - t ? dt : t1 - t;
        fc_rk4_step(&s, t, h, y);
        t += h;
      }
    } else {
      while (t < t1 - 1e-15) {
        int r = bdf_advance(&b, &t, t1, y);
        if (r) {
          snprintf(err, errsz, "BDF integration failed at t = %g s (GSL: %s, step %.3g s)", t, gsl_strerror(r), b.h);
          ret = -1;
          goto done;
        }
      }
      if (at_break) {
        gsl_odeiv2_driver_reset(b.drv);
        b.h = 1e-9;
      }
    }
    for (int i = 0; i < 2 * nv; i++)
      if (!isfinite(y[i])) {
        snprintf(err, errsz, "the state became non-finite at t = %g s (time step too large?)", t);
        ret = -1;
        goto done;
      }
  }
done:
  if (o->integrator == FC_BDF) bdf_free(&b);
  return ret;
}
