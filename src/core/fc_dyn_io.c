/* fc_dyn_io.c: a simulation's series written as its table (fc_dyn.h); fc_simulate, the series
 * computed (fc_dyn.c) and then written. */
#include "fc_dyn.h"

#include <stdio.h>

#include "fc_io.h"

void fc_series_write(const fc_model *m, const fc_protocol *p, const fc_sim_opts *o, const fc_series *s,
                     const fc_prov *pv, FILE *out) {
  double dt = o->dt > 0 ? o->dt : fc_rk4_dt(m);
  fc_prov_write(out, pv, "# ");
  fprintf(out, "# simulate %s, integrator %s, %s, friction %s; protocol %s\n", m->name,
          o->integrator == FC_RK4 ? "rk4" : "bdf (gsl msbdf, analytic Jacobian)",
          o->integrator == FC_RK4 ? "fixed step" : "adaptive", o->friction ? "on" : "off", p->path);
  if (o->integrator == FC_RK4) fprintf(out, "# rk4 step %.4g s\n", dt);
  fprintf(out, "t_s");
  for (int j = 0; j < FC_NJ; j++) fprintf(out, ",%s_deg", fc_joint_name[j]);
  for (int k = 0; k < m->ne; k++) fprintf(out, ",T_%s_N", m->el[k].name);
  for (int n = 0; n < m->nn; n++) fprintf(out, ",x_%s_mm", m->node_name[n]);
  fputc('\n', out);
  for (long i = 0; i < s->n; i++) {
    const double *r = s->v + (size_t)i * (size_t)s->ncol;
    fprintf(out, "%.6f", r[0]);
    for (int c = 1; c < s->ncol; c++) fprintf(out, ",%.6f", r[c]);
    fputc('\n', out);
  }
}

int fc_simulate(const fc_model *m, const fc_protocol *p, const fc_sim_opts *o, const fc_prov *pv, FILE *out, char *err,
                size_t errsz) {
  fc_series s;
  int r = fc_simulate_series(m, p, o, &s, err, errsz);
  if (!r) fc_series_write(m, p, o, &s, pv, out);
  fc_series_free(&s);
  return r;
}
