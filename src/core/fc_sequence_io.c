/* fc_sequence_io.c: a sequence's steps traced (fc_sequence_states, fc_sequence.c), then written as
 * its table: the step's inputs, posture, tensions, stuck joints, residual and over-maximal tendons. */
#include "fc_sequence.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fc_io.h"

static const double DEG = M_PI / 180.0;

int fc_sequence_run(const fc_model *m, const fc_protocol *p, int friction, const fc_prov *pv, FILE *out, char *err,
                    size_t errsz) {
  /* the steps traced first (fc_sequence_states), then their table */
  const int n = p->nsteps > 0 ? p->nsteps : 1;
  double(*v)[FC_MAXV] = malloc(sizeof(double[FC_MAXV]) * (size_t)n), *resid = malloc(sizeof(double) * (size_t)n);
  int(*stuck)[FC_NJ] = malloc(sizeof(int[FC_NJ]) * (size_t)n);
  if (!v || !resid || !stuck) {
    free(v);
    free(resid);
    free(stuck);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  int r = fc_sequence_states(m, p, friction, v, stuck, resid);
  if (r) {
    snprintf(err, errsz, "step %d: the quasi-static equilibrium did not converge", -r);
    free(v);
    free(resid);
    free(stuck);
    return -1;
  }
  fc_prov_write(out, pv, "# ");
  fprintf(out, "# sequence %s: quasi-static equilibria, friction %s; sequence %s\n", m->name,
          friction ? "on (stick-slip)" : "off", p->path);
  fprintf(out, "step");
  for (int t = 0; t < m->nt; t++) fprintf(out, ",%s", m->tname[t]);
  for (int j = 0; j < FC_NJ; j++) fprintf(out, ",%s_deg", fc_joint_name[j]);
  for (int k = 0; k < m->ne; k++) fprintf(out, ",T_%s_N", m->el[k].name);
  for (int j = 0; j < FC_NJ; j++) fprintf(out, ",stuck_%s", fc_joint_name[j]);
  fprintf(out, ",residual_Nmm,over_fmax\n");
  for (int s = 0; s < p->nsteps; s++) {
    fc_drive db;
    fc_drive_at(m, p->in[s], 1, &db);
    fc_netout o;
    fc_net_energy(m, &p->load, &db, v[s], NULL, NULL, &o);
    fprintf(out, "%d", s + 1);
    for (int t = 0; t < m->nt; t++) {
      char b[32];
      fc_input_format(&p->in[s][t], b, sizeof b);
      fprintf(out, ",%s", b);
    }
    for (int j = 0; j < FC_NJ; j++) fprintf(out, ",%.6f", v[s][j] / DEG);
    for (int k = 0; k < m->ne; k++) fprintf(out, ",%.6f", o.T[k]);
    for (int j = 0; j < FC_NJ; j++) fprintf(out, ",%d", stuck[s][j]);
    fprintf(out, ",%.3g,", resid[s]);
    /* the tendons driven above their maximal force at this step ('+'-joined), or none */
    unsigned over = fc_net_over_fmax(m, o.T);
    if (!over) fprintf(out, "none");
    for (int t = 0, first = 1; t < m->nt; t++)
      if (over >> t & 1u) {
        fprintf(out, "%s%s", first ? "" : "+", m->tname[t]);
        first = 0;
      }
    fputc('\n', out);
  }
  free(v);
  free(resid);
  free(stuck);
  return 0;
}
