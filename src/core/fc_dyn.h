/* fc_dyn.h: the dynamic model (docs/model.md section 2: joint inertias, node masses, damping, joint
 * friction of section 6, range-of-motion stops) integrated by fixed-step RK4 (the dissertation's)
 * or GSL's multistep BDF with the analytic Jacobian, driven by a protocol (fc_protocol.h); the
 * quasi-static sequences are fc_sequence.h's. States are positions (joint angles, node
 * displacements) and their rates; elongations follow from them exactly, so slack is exact (the
 * elongation-state form of the appendix is this system's time derivative). */
#ifndef FC_DYN_H
#define FC_DYN_H

#include <stdio.h>

#include "fc_io.h"
#include "fc_protocol.h" /* what drives the dynamics */
#include "fc_sequence.h" /* the quasi-static counterpart, for the units that use both */
#include "fc_solve.h"

typedef enum { FC_RK4 = 0, FC_BDF } fc_integrator;
typedef struct {
  fc_integrator integrator;
  double dt;       /* RK4 step (s); 0 = from the model's fastest rate */
  double t_end;    /* s; 0 = the protocol's */
  double t_sample; /* output interval (s) */
  int friction;
  double atol, rtol; /* BDF tolerances */
} fc_sim_opts;
void fc_sim_opts_default(fc_sim_opts *o);

/* the state vector y = [q (4), x (nn), w (4), xdot (nn)] */
typedef struct {
  const fc_model *m;
  const fc_load *ld;
  const fc_protocol *p; /* time-varying drive, or NULL for the constant drive below */
  fc_drive drive;
  fc_drive drive0; /* with p == NULL: ramp from drive0 to drive over ramp_s */
  double ramp_s;
  int friction;
  long nrhs;
} fc_sys;

int fc_sys_dim(const fc_model *m);
/* dy/dt; returns 0 */
int fc_sys_rhs(double t, const double *y, double *dydt, void *sys);
/* analytic Jacobian df/dy (row-major n x n) and df/dt */
int fc_sys_jac(double t, const double *y, double *dfdy, double *dfdt, void *sys);
/* total mechanical energy (elastic + kinetic, N mm) and the power put in by the inputs (N mm/s) */
void fc_sys_energy(const fc_sys *s, double t, const double *y, double *E, double *Pin, double *Pdiss);
/* network-built tension rates dF_k/dt = K_k d(delta_k)/dt of the taut elements, walking the
 * table (elongation rate = rate of the proximal end - rate of the distal end - sum_j r_kj w_j),
 * with Xdot the flow inputs' excursion rates (mm/s); slack elements get 0 */
void fc_sys_tension_rates(const fc_sys *s, double t, const double *y, const double Xdot[FC_NT], double *dFdt);
/* largest stable RK4 step for this model */
double fc_rk4_dt(const fc_model *m);

/* one RK4 step */
void fc_rk4_step(fc_sys *s, double t, double dt, double *y);

/* integrate from the unloaded state at ld->q_ref to steady state under the drive of ld->in,
 * ramped over ramp_s, stopping when every |dq/dt| < wtol (rad/s) after the ramp, or at t_max.
 * v gets q and x. Returns 0, or -1 when t_max was reached first. */
int fc_sim_steady(const fc_model *m, const fc_load *ld, fc_integrator integ, double dt, double ramp_s, double wtol,
                  double t_max, double *v, double *t_stop, long *nrhs);

/* a protocol's time series, sampled every o->t_sample s: per sample t (s), the angles (deg), the
   element tensions (N) and the node displacements (mm) */
typedef struct {
  int ncol;    /* 1 + FC_NJ + ne + nn */
  long n, cap; /* samples, and room for them */
  double *v;   /* n x ncol, row-major */
} fc_series;
/* integrate (computes only): 0, or -1 with a message (the samples up to the failure kept) */
int fc_simulate_series(const fc_model *m, const fc_protocol *p, const fc_sim_opts *o, fc_series *out, char *err,
                       size_t errsz);
void fc_series_free(fc_series *s);
/* the series as CSV, with the provenance and the run's settings in comment lines */
void fc_series_write(const fc_model *m, const fc_protocol *p, const fc_sim_opts *o, const fc_series *s,
                     const fc_prov *pv, FILE *out);
/* both: run a protocol and write its CSV time series */
int fc_simulate(const fc_model *m, const fc_protocol *p, const fc_sim_opts *o, const fc_prov *pv, FILE *out, char *err,
                size_t errsz);

/* the tension an element pulls with across joint j (for the friction's normal load) */
double fc_crossing_tension(const fc_model *m, const fc_netout *o, int j);

#endif
