/* fc_map.c: force-capability maps over a grid of postures, computed (fc_map.h; written by fc_map_io.c). */
#include "fc_map.h"

#include "fc_sets.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>

#include "fc_io.h"
#include "fc_plot.h"
#include "fc_render.h"

static const double DEG = M_PI / 180.0;
const char *const fc_map_qname[FC_MAP_NQ] = {"volume_N3", "palmar_N",       "distal_N",   "dorsal_N",
                                             "condition", "full_volume_N3", "deviation_N"};
static double condition(const double F[3][FC_NT]) {
  gsl_matrix *A = gsl_matrix_alloc(FC_NT, 3), *V = gsl_matrix_alloc(3, 3);
  gsl_vector *S = gsl_vector_alloc(3), *w = gsl_vector_alloc(3);
  for (int i = 0; i < FC_NT; i++)
    for (int c = 0; c < 3; c++) gsl_matrix_set(A, i, c, F[c][i]); /* zero past the model's tendons */
  gsl_linalg_SV_decomp(A, V, S, w);
  double s0 = gsl_vector_get(S, 0), s2 = gsl_vector_get(S, 2);
  gsl_matrix_free(A);
  gsl_matrix_free(V);
  gsl_vector_free(S);
  gsl_vector_free(w);
  return s2 > 1e-12 * s0 ? s0 / s2 : INFINITY;
}

fc_rc fc_map_run(const fc_model *m, const fc_forces_opts *base, const fc_map_grid *g, fc_map *r, char *err,
                 size_t errsz) {
  const double mcp_lo = g->mcp_lo, mcp_hi = g->mcp_hi, pip_lo = g->pip_lo, pip_hi = g->pip_hi, step = g->step_deg;
  const double dip_ratio = g->dip_ratio, dip_deg = g->dip_deg;
  const int dip_fixed = g->dip_fixed, use_static = g->use_static, threads = g->threads;
  (void)threads; /* used by the OpenMP pragmas only */
  memset(r, 0, sizeof *r);
  r->nm = (int)floor((mcp_hi - mcp_lo) / step + 1e-9) + 1;
  r->np = (int)floor((pip_hi - pip_lo) / step + 1e-9) + 1;
  r->mcp0 = mcp_lo;
  r->pip0 = pip_lo;
  r->step = step;
  r->dip_fixed = dip_fixed;
  r->dip_ratio = dip_ratio;
  r->dip_deg = dip_deg;
  r->use_static = use_static;
  r->opt = *base;
  /* the grid must lie in the range of motion: checked before any work */
  double chk[4][2] = {{mcp_lo, pip_lo}, {mcp_hi, pip_hi}, {mcp_lo, pip_hi}, {mcp_hi, pip_lo}};
  for (int c = 0; c < 4; c++) {
    double q[2] = {chk[c][0] * DEG, chk[c][1] * DEG};
    if (q[0] < m->qmin[FC_MCP] - 1e-9 || q[0] > m->qmax[FC_MCP] + 1e-9 || q[1] < m->qmin[FC_PIP] - 1e-9 ||
        q[1] > m->qmax[FC_PIP] + 1e-9) {
      snprintf(err, errsz, "the grid MCP %g..%g, PIP %g..%g deg leaves the range of motion (MCP %g..%g, PIP %g..%g)",
               mcp_lo, mcp_hi, pip_lo, pip_hi, m->qmin[FC_MCP] / DEG, m->qmax[FC_MCP] / DEG, m->qmin[FC_PIP] / DEG,
               m->qmax[FC_PIP] / DEG);
      return FC_RC_BADINPUT;
    }
  }
  if (dip_fixed && (dip_deg * DEG < m->qmin[FC_DIP] - 1e-9 || dip_deg * DEG > m->qmax[FC_DIP] + 1e-9)) {
    snprintf(err, errsz, "dip = fixed %g: outside the DIP range %g..%g deg", dip_deg, m->qmin[FC_DIP] / DEG,
             m->qmax[FC_DIP] / DEG);
    return FC_RC_BADINPUT;
  }
  int n = r->nm * r->np;
  r->val = malloc(sizeof(double) * FC_MAP_NQ * (size_t)n);
  r->dip = malloc(sizeof(double) * (size_t)n);
  r->ok = calloc((size_t)n, sizeof(int));
  char(*msg)[256] = calloc((size_t)n, sizeof *msg), *undef = calloc((size_t)n, 1);
  if (!r->val || !r->dip || !r->ok || !msg || !undef) {
    free(msg);
    free(undef);
    snprintf(err, errsz, "out of memory");
    return FC_RC_NOMEM;
  }
  long done = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : 1)
  for (int k = 0; k < n; k++) {
    int a = k / r->np, b = k % r->np;
    double mcp = mcp_lo + a * step, pip = pip_lo + b * step;
    double dip = dip_fixed ? dip_deg : dip_ratio * pip;
    if (dip * DEG > m->qmax[FC_DIP]) dip = m->qmax[FC_DIP] / DEG;
    if (dip * DEG < m->qmin[FC_DIP]) dip = m->qmin[FC_DIP] / DEG;
    r->dip[k] = dip;
    fc_forces_opts o = *base;
    o.q[FC_AB] = 0;
    o.q[FC_MCP] = mcp * DEG;
    o.q[FC_PIP] = pip * DEG;
    o.q[FC_DIP] = dip * DEG;
    o.nsamples = 0;
    o.linear_only = 1;
    o.compliant_only = !use_static;
    o.exact_static = use_static; /* the static set's volume exact over the slack patterns */
    o.threads = 1;
    o.have_target = 0;
    fc_forces f;
    double *v = r->val + (size_t)FC_MAP_NQ * (size_t)k;
    for (int q = 0; q < FC_MAP_NQ; q++) v[q] = NAN;
    const int rc = fc_forces_run(m, &o, &f, msg[k], sizeof msg[k]);
    if (rc == 0 && use_static && f.stat_undefined) {
      /* no static set here (J^T f = tau has no solution for a general tau): every value left
         empty, not the empty set's zero volume */
      r->ok[k] = 1;
      undef[k] = 1;
    } else if (rc == 0) {
      const fc_fset *s = use_static ? &f.stat : &f.compliant;
      v[FC_MAP_VOLUME] = use_static ? fc_forces_static_shown(&f)->hull.volume : s->hull.volume;
      v[FC_MAP_PALMAR] = s->sum.strict_ok[0] ? s->sum.strict[0] : NAN;
      v[FC_MAP_DORSAL] = s->sum.strict_ok[1] ? s->sum.strict[1] : NAN;
      v[FC_MAP_DISTAL] = s->sum.strict_ok[4] ? s->sum.strict[4] : NAN;
      if (use_static) { /* the static maxima exact over the network's slack patterns */
        v[FC_MAP_PALMAR] = f.exact_ok[0] ? f.exact[0] : NAN;
        v[FC_MAP_DORSAL] = f.exact_ok[1] ? f.exact[1] : NAN;
        v[FC_MAP_DISTAL] = f.exact_ok[4] ? f.exact[4] : NAN;
      }
      v[FC_MAP_COND] = condition(s->map.F);
      if (use_static) v[FC_MAP_DEV] = fc_forces_static_shown(&f)->check_dev;
      else {
        /* the full model at the box corners (the zonotope's preimages), against the map */
        double fc[3 * 256], dev = 0; /* the box's 2^nt corners */
        int nc = 0, bad = 0;
        for (int c = 0; c < s->nverts && c < 256; c++) {
          fc_state st;
          if (fc_forces_contact_state(m, &o, s->vtens + FC_NT * c, &st)) {
            bad++;
            continue;
          }
          double d2 = 0;
          for (int a3 = 0; a3 < 3; a3++) {
            fc[3 * nc + a3] = st.ft_base[a3];
            d2 += (st.ft_base[a3] - s->verts[3 * c + a3]) * (st.ft_base[a3] - s->verts[3 * c + a3]);
          }
          if (sqrt(d2) > dev) dev = sqrt(d2);
          nc++;
        }
        fc_hull h;
        char e2[128];
        if (nc >= 4 && fc_hull3(fc, nc, &h, e2, sizeof e2) == 0) {
          v[FC_MAP_FULLVOL] = h.volume;
          fc_hull_free(&h);
        }
        v[FC_MAP_DEV] = nc ? dev : NAN;
#pragma omp atomic
        r->ncorner_fail += bad;
      }
      r->ok[k] = 1;
    }
    fc_forces_free(&f);
#pragma omp atomic
    done++;
    fc_progress("map", done, n);
  }
  for (int k = 0; k < n; k++) {
    if (!r->ok[k]) {
      if (!r->nfail)
        snprintf(r->first_fail, sizeof r->first_fail, "MCP %g, PIP %g: %.200s", mcp_lo + (k / r->np) * step,
                 pip_lo + (k % r->np) * step, msg[k]);
      r->nfail++;
    }
    if (undef[k] && !r->nundef++)
      snprintf(r->first_undef, sizeof r->first_undef, "MCP %g, PIP %g, DIP %.4g", mcp_lo + (k / r->np) * step,
               pip_lo + (k % r->np) * step, r->dip[k]);
  }
  free(msg);
  free(undef);
  return FC_RC_OK;
}

void fc_map_free(fc_map *r) {
  free(r->val);
  free(r->dip);
  free(r->ok);
  r->val = NULL;
  r->dip = NULL;
  r->ok = NULL;
}

/* quantity q has values in this map: the full model at the box corners is the compliant maps' only */
