/* fc_forces_io.c: what a force-polytope run writes: per mode (compliant/, static/) the vertices,
 * facets, OBJ mesh, the maximal force along every direction with its tensions, the strict
 * maxima; the three orthogonal projections with the hull outlines and a shaded 3-D view as PNG;
 * the JSON summary; report.md with the key figures and the images. */
#include "fc_forces.h"

#include "fc_sets.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_io.h"
#include "fc_json.h"
#include "fc_render.h"
#include "fc_plot.h"

/* ------------------------------------------------------------------ tables */

static int write_mode_tables(const fc_model *m, const fc_forces *r, int mode, const fc_prov *pv, const char *dir,
                             char *err, size_t errsz) {
  const fc_fset *fs = mode ? fc_forces_static_shown(r) : &r->compliant;
  const fc_hull *h = &fs->hull;
  char p[1100];
  fc_out o;
  fc_kin k;
  fc_kin_eval(m, r->opt.q, &k);
  // vertices
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "vertices.csv"))) goto bad;
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# %s feasible force set: hull vertices (force the finger exerts on the environment, tared)\n",
          !mode               ? "compliant"
          : r->have_exact_set ? "static (exact over the slack patterns: the hull of the maxima along every direction)"
                              : "static (torque map)");
  fprintf(o.f, "fx_base_N,fy_base_N,fz_base_N,fx_distal_N,fy_distal_N,fz_distal_N\n");
  for (int i = 0; i < h->nv; i++) {
    double vd[3];
    fc_kin_to_distal(&k, h->v + 3 * i, vd);
    fprintf(o.f, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", h->v[3 * i], h->v[3 * i + 1], h->v[3 * i + 2], vd[0], vd[1], vd[2]);
  }
  if (fc_out_commit(&o)) goto bad;
  // facets (triangles of the hull, indices into vertices.csv from 0)
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "facets.csv"))) goto bad;
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# triangulated hull facets, outward, vertex indices into vertices.csv (first row 0)\nv0,v1,v2\n");
  for (int i = 0; i < h->nf; i++) fprintf(o.f, "%d,%d,%d\n", h->f[3 * i], h->f[3 * i + 1], h->f[3 * i + 2]);
  if (fc_out_commit(&o)) goto bad;
  // OBJ mesh
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "polytope.obj"))) goto bad;
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# %s feasible force set, N, base frame\n", mode ? "static" : "compliant");
  for (int i = 0; i < h->nv; i++) fprintf(o.f, "v %.9g %.9g %.9g\n", h->v[3 * i], h->v[3 * i + 1], h->v[3 * i + 2]);
  for (int i = 0; i < h->nf; i++)
    fprintf(o.f, "f %d %d %d\n", h->f[3 * i] + 1, h->f[3 * i + 1] + 1, h->f[3 * i + 2] + 1);
  if (fc_out_commit(&o)) goto bad;
  // every direction's maximal force and its tensions
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "directions.csv"))) goto bad;
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f,
          "# maximal force along each direction (GLPK over the tension box%s); 'strict' rows: all orthogonal "
          "components zero\n",
          mode && r->have_exact_set ? ", the best LP over the slack patterns" : "");
  fprintf(o.f, "set,name,dx_base,dy_base,dz_base,max_force_N,hull_support_N");
  for (int t = 0; t < m->nt; t++) fprintf(o.f, ",%s_N", m->tname[t]);
  if (mode && r->have_exact_set) fprintf(o.f, ",slack_elements");
  fputc('\n', o.f);
  {
    double dirs[26 + 200][3];
    int nd = fc_forces_directions(dirs, 200);
    for (int i = 0; i < nd + 12; i++) {
      double d[3];
      const char *set, *name = "";
      char nm[32];
      if (i < nd) {
        memcpy(d, dirs[i], sizeof d);
        set = i < 26 ? "axes_diagonals" : "fibonacci";
        snprintf(nm, sizeof nm, "%d", i);
        name = nm;
      } else if (i < nd + 6) {
        int a = i - nd;
        d[0] = d[1] = d[2] = 0;
        d[a / 2] = a % 2 ? -1 : 1;
        set = "base_axes";
        name = (const char *[]){"+x", "-x", "+y", "-y", "+z", "-z"}[a];
      } else {
        int a = i - nd - 6;
        fc_kin_strict_direction(r->R, a, d);
        set = "distal_axes";
        name = fc_kin_strict_name[a];
      }
      double v, t[FC_NT];
      long pat = -1;
      int s = mode ? fc_forces_static_support(m, r, d, &v, t, &pat) : fc_forces_fmap_support(&fs->map, d, &v, t);
      fprintf(o.f, "%s,%s,%.6f,%.6f,%.6f,", set, name, d[0], d[1], d[2]);
      if (s) fprintf(o.f, "infeasible,");
      else fprintf(o.f, "%.9g,", v);
      fprintf(o.f, "%.9g", h->nv ? fc_hull_support(h, d) : NAN);
      for (int tt = 0; tt < m->nt; tt++) fprintf(o.f, ",%.6g", s ? NAN : t[tt]);
      if (mode && r->have_exact_set) {
        char sl[200] = "";
        if (!s && pat >= 0) fc_static_pattern_text(m, &r->ss, (unsigned)pat, sl, sizeof sl);
        fprintf(o.f, ",%s", sl);
      }
      fputc('\n', o.f);
    }
    const fc_forces_summary *sm = &fs->sum;
    for (int a = 0; a < 6; a++) {
      double d[3];
      fc_kin_strict_direction(r->R, a, d);
      fprintf(o.f, "strict,%s,%.6f,%.6f,%.6f,", fc_kin_strict_name[a], d[0], d[1], d[2]);
      if (sm->strict_ok[a]) fprintf(o.f, "%.9g,", sm->strict[a]);
      else fprintf(o.f, "infeasible,");
      fprintf(o.f, ",");
      for (int tt = 0; tt < m->nt; tt++) {
        if (sm->strict_ok[a]) fprintf(o.f, "%.6g", sm->strict_t[a][tt]);
        if (tt < m->nt - 1) fputc(',', o.f);
      }
      fputc('\n', o.f);
    }
  }
  if (fc_out_commit(&o)) goto bad;
  return 0;
bad:
  fc_out_abort(&o);
  snprintf(err, errsz, "%s: cannot write", p);
  return -1;
}

/* ------------------------------------------------------------------ plots */

static int plot_projections(const fc_forces *r, int mode, const fc_prov *pv, const char *path, char *err,
                            size_t errsz) {
  const fc_fset *fs = mode ? fc_forces_static_shown(r) : &r->compliant;
  const fc_hull *h = &fs->hull;
  static const char *ax[3] = {"f#dx#u (N, distal +)", "f#dy#u (N, palmar +)", "f#dz#u (N, radial +)"};
  static const int pr[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  fc_plot pl;
  if (fc_plot_begin(&pl, pv, 1200, 1150, 2, 2)) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  int npts = h->nv + (mode ? 0 : r->n_nonlinear);
  double *xy = malloc(sizeof(double) * 2 * (size_t)(npts + 1)), *poly = malloc(sizeof(double) * 2 * (size_t)(npts + 2));
  double *px = malloc(sizeof(double) * (size_t)(npts + 2)), *py = malloc(sizeof(double) * (size_t)(npts + 2));
  /* limits of each panel */
  double plo[3], phi[3];
  for (int p = 0; p < 3; p++) {
    double lo = 1e300, hi = -1e300;
    for (int i = 0; i < h->nv; i++)
      for (int c = 0; c < 2; c++) {
        lo = fmin(lo, h->v[3 * i + pr[p][c]]);
        hi = fmax(hi, h->v[3 * i + pr[p][c]]);
      }
    if (!mode)
      for (int i = 0; i < r->n_nonlinear; i++)
        for (int c = 0; c < 2; c++) {
          lo = fmin(lo, r->nl_forces[3 * i + pr[p][c]]);
          hi = fmax(hi, r->nl_forces[3 * i + pr[p][c]]);
        }
    if (!(hi > lo)) {
      lo = -1;
      hi = 1;
    }
    double mg = 0.08 * (hi - lo);
    plo[p] = lo - mg;
    phi[p] = hi + mg;
  }
  for (int p = 0; p < 3; p++) {
    int a = pr[p][0], b = pr[p][1];
    double lo = plo[p], hi = phi[p];
    char title[128];
    snprintf(title, sizeof title, "%s: %c-%c (base frame)", mode ? "static" : "compliant", "xyz"[a], "xyz"[b]);
    fc_plot_panel(&pl, lo, hi, lo, hi, 1, ax[a], ax[b], title);
    if (!mode && r->n_nonlinear > 2) {
      for (int i = 0; i < r->n_nonlinear; i++) {
        px[i] = r->nl_forces[3 * i + a];
        py[i] = r->nl_forces[3 * i + b];
      }
      fc_plot_points(&pl, r->n_nonlinear, px, py, FC_C_GRAY, 0.35);
      for (int i = 0; i < r->n_nonlinear; i++) {
        xy[2 * i] = px[i];
        xy[2 * i + 1] = py[i];
      }
      double ar;
      int np = fc_hull2(xy, r->n_nonlinear, poly, &ar);
      for (int i = 0; i <= np; i++) {
        px[i] = poly[2 * (i % np)];
        py[i] = poly[2 * (i % np) + 1];
      }
      fc_plot_line(&pl, np + 1, px, py, FC_C_ORANGE, 2, 1);
    }
    for (int i = 0; i < h->nv; i++) {
      xy[2 * i] = h->v[3 * i + a];
      xy[2 * i + 1] = h->v[3 * i + b];
    }
    double ar;
    int np = h->nv > 2 ? fc_hull2(xy, h->nv, poly, &ar) : 0;
    for (int i = 0; i < h->nv; i++) {
      px[i] = xy[2 * i];
      py[i] = xy[2 * i + 1];
    }
    fc_plot_points(&pl, h->nv, px, py, FC_C_BLUE, 0.6);
    if (np > 1) {
      for (int i = 0; i <= np; i++) {
        px[i] = poly[2 * (i % np)];
        py[i] = poly[2 * (i % np) + 1];
      }
      fc_plot_line(&pl, np + 1, px, py, FC_C_BLUE, 2, 0);
    }
    double ox[1] = {0}, oy[1] = {0};
    fc_plot_points(&pl, 1, ox, oy, FC_C_BLACK, 1.0);
  }
  /* the fourth panel: the legend and the set's figures */
  fc_plot_blank_panel(&pl, mode ? "static set: J#uT#d f = #gt(t), posture held"
                                : "compliant set: fingertip in contact, joints free");
  if (!mode) {
    const char *lt[3] = {"linear map: zonotope", "full model: hull", "full model: steady states"};
    const int lc[3] = {FC_C_BLUE, FC_C_ORANGE, FC_C_GRAY}, lk[3] = {0, 0, 1};
    fc_plot_legend(&pl, 3, lt, lc, lk, 2);
  } else {
    const char *lt[1] = {"static set: vertices and hull"};
    const int lc[1] = {FC_C_BLUE}, lk[1] = {0};
    fc_plot_legend(&pl, 1, lt, lc, lk, 2);
  }
  char line[160];
  snprintf(line, sizeof line, "dimension %d, %d vertices", h->dim, h->nv);
  fc_plot_text(&pl, 0.04, 0.58, 0, line);
  snprintf(line, sizeof line, "volume %.4g N#u3#d, %s %.4g N#u2#d", h->volume, h->dim == 3 ? "surface area" : "area",
           h->area);
  fc_plot_text(&pl, 0.04, 0.51, 0, line);
  if (!mode) {
    snprintf(line, sizeof line, "full model: %d steady states", r->n_nonlinear);
    fc_plot_text(&pl, 0.04, 0.42, 0, line);
    snprintf(line, sizeof line, "their hull: %.4g N#u3#d", r->nonlinear.volume);
    fc_plot_text(&pl, 0.04, 0.35, 0, line);
    snprintf(line, sizeof line, "largest corner deviation: %.3g N", fs->check_dev);
    fc_plot_text(&pl, 0.04, 0.28, 0, line);
  }
  fc_plot_text(&pl, 0.04, 0.17, 0, "forces on the environment, tared");
  fc_plot_text(&pl, 0.04, 0.10, 0, "black dot: zero force");
  free(xy);
  free(poly);
  free(px);
  free(py);
  return fc_plot_end(&pl, path, err, errsz);
}

static int plot_view3d(const fc_forces *r, int mode, const fc_prov *pv, const char *path, char *err, size_t errsz) {
  const fc_hull *h = mode ? &fc_forces_static_shown(r)->hull : &r->compliant.hull;
  fc_plot pl;
  if (fc_plot_begin(&pl, pv, 800, 700, 1, 1)) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  /* view: azimuth 35 deg about z, elevation 25 deg; screen u right, w up, depth toward the eye; a flat
     set (a polygon in space) is seen face-on, along its plane's normal, not edge-on */
  double az = 35 * M_PI / 180, el = 25 * M_PI / 180;
  int faceon = 0;
  if (h->dim == 2 && h->nv >= 3) {
    const double *a = h->v, *b = NULL;
    double best = 0, n[3] = {0, 0, 0};
    for (int i = 1; i < h->nv; i++) { /* the farthest vertex from the first, then the largest triangle */
      const double *v = h->v + 3 * i, d = hypot(hypot(v[0] - a[0], v[1] - a[1]), v[2] - a[2]);
      if (d > best) best = d, b = v;
    }
    best = 0;
    for (int i = 1; b && i < h->nv; i++) {
      const double *v = h->v + 3 * i;
      const double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {v[0] - a[0], v[1] - a[1], v[2] - a[2]};
      const double c[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
      const double l = hypot(hypot(c[0], c[1]), c[2]);
      if (l > best) {
        best = l;
        for (int k = 0; k < 3; k++) n[k] = c[k] / l;
      }
    }
    if (best > 0) {
      const double E0[3] = {cos(el) * cos(az), cos(el) * sin(az), sin(el)};
      if (n[0] * E0[0] + n[1] * E0[1] + n[2] * E0[2] < 0)
        for (int k = 0; k < 3; k++) n[k] = -n[k];
      el = asin(fmax(-1, fmin(1, n[2])));
      if (fabs(n[2]) < 1 - 1e-9) az = atan2(n[1], n[0]);
      faceon = 1;
    }
  }
  double U[3] = {-sin(az), cos(az), 0};
  double E[3] = {cos(el) * cos(az), cos(el) * sin(az), sin(el)};
  double W[3] = {E[1] * U[2] - E[2] * U[1], E[2] * U[0] - E[0] * U[2], E[0] * U[1] - E[1] * U[0]};
  double lo = 1e300, hi = -1e300;
  double *su = malloc(sizeof(double) * (size_t)(h->nv + 1)), *sw = malloc(sizeof(double) * (size_t)(h->nv + 1)),
         *sd = malloc(sizeof(double) * (size_t)(h->nv + 1));
  for (int i = 0; i < h->nv; i++) {
    const double *v = h->v + 3 * i;
    su[i] = U[0] * v[0] + U[1] * v[1] + U[2] * v[2];
    sw[i] = W[0] * v[0] + W[1] * v[1] + W[2] * v[2];
    sd[i] = E[0] * v[0] + E[1] * v[1] + E[2] * v[2];
    lo = fmin(lo, fmin(su[i], sw[i]));
    hi = fmax(hi, fmax(su[i], sw[i]));
  }
  if (!(hi > lo)) {
    lo = -1;
    hi = 1;
  }
  double mg = 0.1 * (hi - lo);
  char title[160];
  snprintf(title, sizeof title, "%s force set (N)%s, view azimuth %.0f#uo#d, elevation %.0f#uo#d",
           mode ? "static" : "compliant",
           h->dim == 2   ? (faceon ? ", flat, face-on" : ", flat")
           : h->dim == 1 ? ", a segment"
                         : "",
           az * 180 / M_PI, el * 180 / M_PI);
  fc_plot_panel(&pl, lo - mg, hi + mg, lo - mg, hi + mg, 1, "screen horizontal (N)", "screen vertical (N)", title);
  /* painter's algorithm: far facets first, shaded by the light from the eye's upper left */
  int *ord = malloc(sizeof(int) * (size_t)(h->nf + 1));
  double *depth = malloc(sizeof(double) * (size_t)(h->nf + 1));
  for (int f = 0; f < h->nf; f++) {
    ord[f] = f;
    depth[f] = sd[h->f[3 * f]] + sd[h->f[3 * f + 1]] + sd[h->f[3 * f + 2]];
  }
  for (int i = 1; i < h->nf; i++) {
    int o = ord[i], j = i;
    while (j > 0 && depth[ord[j - 1]] > depth[o]) {
      ord[j] = ord[j - 1];
      j--;
    }
    ord[j] = o;
  }
  double L[3] = {E[0] + 0.4 * W[0] - 0.3 * U[0], E[1] + 0.4 * W[1] - 0.3 * U[1], E[2] + 0.4 * W[2] - 0.3 * U[2]};
  double ln = sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
  for (int c = 0; c < 3; c++) L[c] /= ln;
  for (int i = 0; i < h->nf; i++) {
    const int *t = h->f + 3 * ord[i];
    const double *a = h->v + 3 * t[0], *b = h->v + 3 * t[1], *c = h->v + 3 * t[2];
    double e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    double nrm[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    double nn = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    if (nn <= 0) continue;
    double facing = (nrm[0] * E[0] + nrm[1] * E[1] + nrm[2] * E[2]) / nn;
    double sh = 0.25 + 0.75 * fmax(0, (nrm[0] * L[0] + nrm[1] * L[1] + nrm[2] * L[2]) / nn);
    if (facing < 0) sh *= 0.5;
    double x[4] = {su[t[0]], su[t[1]], su[t[2]], su[t[0]]}, y[4] = {sw[t[0]], sw[t[1]], sw[t[2]], sw[t[0]]};
    fc_plot_fill(&pl, 3, x, y, (int)(70 * sh + 30), (int)(130 * sh + 40), (int)(220 * sh + 30));
    fc_plot_line(&pl, 4, x, y, FC_C_BLACK, 0.5, 0);
  }
  /* a flat set has no facets: its polygon (the hull's vertices are in order in their plane) or
     segment is drawn instead */
  if (h->dim < 3 && h->nv >= 2) {
    double *x = malloc(sizeof(double) * (size_t)(h->nv + 1)), *y = malloc(sizeof(double) * (size_t)(h->nv + 1));
    for (int i = 0; i <= h->nv; i++) {
      x[i] = su[i % h->nv];
      y[i] = sw[i % h->nv];
    }
    if (h->nv >= 3) fc_plot_fill(&pl, h->nv, x, y, 110, 160, 230);
    fc_plot_line(&pl, h->nv >= 3 ? h->nv + 1 : 2, x, y, FC_C_BLACK, 1.5, 0);
    free(x);
    free(y);
  }
  /* the base axes from the origin, 25% of the extent */
  double len = 0.25 * (hi - lo);
  const char *an[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; a++) {
    double x[2] = {0, len * U[a]}, y[2] = {0, len * W[a]};
    fc_plot_line(&pl, 2, x, y, FC_C_RED, 2, 0);
    fc_plot_text(&pl, x[1] * 1.1, y[1] * 1.1, 0.5, an[a]);
  }
  free(ord);
  free(depth);
  free(su);
  free(sw);
  free(sd);
  return fc_plot_end(&pl, path, err, errsz);
}

/* ------------------------------------------------------------------ JSON and report */

/* tensions by tendon name */
static void tensions(fc_json *j, const char *key, const fc_model *m, const double *t) {
  fc_json_obj(j, key);
  for (int k = 0; k < m->nt; k++) fc_json_numf(j, m->tname[k], "%.9g", t[k]);
  fc_json_end(j);
}

static void posture_deg(fc_json *j, const char *key, const double *q) {
  fc_json_obj(j, key);
  for (int k = 0; k < FC_NJ; k++) fc_json_numf(j, fc_joint_name[k], "%.6f", q[k] * 180 / M_PI);
  fc_json_end(j);
}

/* the polytope fields of one set: which 0 the compliant zonotope, 1 the exact static set, 2 the torque
   map's tangent static set */
static void json_polytope(fc_json *j, const fc_model *m, const fc_forces *r, int which) {
  const fc_fset *fs = which == 0 ? &r->compliant : which == 1 ? &r->stat_exact : &r->stat;
  const fc_forces_summary s = fs->sum;
  fc_json_numf(j, "volume_N3", "%.9g", fs->hull.volume);
  fc_json_numf(j, "area_N2", "%.9g", fs->hull.area);
  fc_json_numf(j, "length_N", "%.9g", fs->hull.length);
  fc_json_int(j, "dimension", fs->hull.dim);
  fc_json_arr(j, "vertices_N");
  for (int i = 0; i < fs->hull.nv; i++) {
    fc_json_arr(j, NULL);
    for (int c = 0; c < 3; c++) fc_json_numf(j, NULL, "%.9g", fs->hull.v[3 * i + c]);
    fc_json_end(j);
  }
  fc_json_end(j);
  if (which != 1) { /* the exact set's maxima are the slack patterns' (below) */
    fc_json_obj(j, "max_strict_N");
    for (int k = 0; k < 6; k++) {
      if (!s.strict_ok[k]) {
        fc_json_null(j, fc_kin_strict_name[k]);
        continue;
      }
      fc_json_obj(j, fc_kin_strict_name[k]);
      fc_json_numf(j, "force", "%.9g", s.strict[k]);
      tensions(j, "tensions_N", m, s.strict_t[k]);
      fc_json_end(j);
    }
    fc_json_end(j);
  }
  static const char *sn[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  fc_json_obj(j, "support_N");
  for (int k = 0; k < 6; k++) {
    if (s.support_ok[k]) fc_json_numf(j, sn[k], "%.9g", s.support[k]);
    else fc_json_null(j, sn[k]);
  }
  fc_json_end(j);
  fc_json_numf(j, "map_check_N", "%.6g", fs->check_dev);
  if (r->opt.have_target) {
    static const char *obj[2] = {"min_sum", "min_max"};
    fc_json_obj(j, "min_effort");
    fc_json_arr(j, "target_N");
    for (int c = 0; c < 3; c++) fc_json_numf(j, NULL, "%.6g", r->opt.target[c]);
    fc_json_end(j);
    for (int w = 0; w < 2; w++) {
      double v, t[FC_NT];
      int st = which == 1 ? fc_forces_static_min_effort(m, r, r->opt.target, w, &v, t)
                          : fc_forces_fmap_min_effort(&fs->map, r->opt.target, m->fmax, w, &v, t);
      if (st) {
        fc_json_null(j, obj[w]);
        continue;
      }
      fc_json_obj(j, obj[w]);
      fc_json_numf(j, "objective", "%.9g", v);
      tensions(j, "tensions_N", m, t);
      fc_json_end(j);
    }
    fc_json_end(j);
  }
  if (which == 0) {
    fc_json_obj(j, "map");
    fc_json_arr(j, "G");
    for (int c = 0; c < 3; c++) {
      fc_json_arr(j, NULL);
      for (int t = 0; t < m->nt; t++) fc_json_numf(j, NULL, "%.9g", fs->map.F[c][t]);
      fc_json_end(j);
    }
    fc_json_end(j);
    fc_json_arr(j, "f0");
    for (int c = 0; c < 3; c++) fc_json_numf(j, NULL, "%.9g", fs->map.f0[c]);
    fc_json_end(j);
    fc_json_end(j);
    posture_deg(j, "q_reached_deg", r->q_reached);
    fc_json_obj(j, "nonlinear");
    fc_json_int(j, "samples", r->n_nonlinear);
    fc_json_numf(j, "volume_N3", "%.9g", r->nonlinear.volume);
    fc_json_numf(j, "ratio_to_zonotope", "%.6g", fs->hull.volume > 0 ? r->nonlinear.volume / fs->hull.volume : NAN);
    fc_json_numf(j, "largest_corner_deviation_N", "%.6g", fs->check_dev);
    fc_json_end(j);
  }
}

/* the exact static set: its strict maxima over the network's slack patterns (always), and the whole
   polytope where it was computed (fingercap forces; not the explorer's or a compliant map's tangent
   answers) */
static void json_exact(fc_json *j, const fc_model *m, const fc_forces *r) {
  fc_json_int(j, "patterns", r->exact_npat);
  fc_json_str(j, "ab", r->opt.ab_mode == 1 ? "held" : r->opt.ab_mode == 2 ? "tol" : "free");
  if (r->opt.ab_mode == 2) fc_json_numf(j, "ab_tol_deg", "%g", r->opt.ab_deg);
  fc_json_numf(j, "ab_tol_Nmm", "%.6g", isfinite(fc_forces_ab_tol(m, &r->opt)) ? fc_forces_ab_tol(m, &r->opt) : -1);
  fc_json_obj(j, "why_none");
  for (int k = 0; k < 6; k++)
    if (!r->exact_ok[k]) fc_json_str(j, fc_kin_strict_name[k], r->exact_why[k]);
  fc_json_end(j);
  fc_json_obj(j, "max_strict_N");
  for (int k = 0; k < 6; k++) {
    if (!r->exact_ok[k]) {
      fc_json_null(j, fc_kin_strict_name[k]);
      continue;
    }
    fc_json_obj(j, fc_kin_strict_name[k]);
    fc_json_numf(j, "force", "%.9g", r->exact[k]);
    fc_json_str(j, "slack", r->exact_slack[k]);
    tensions(j, "tensions_N", m, r->exact_t[k]);
    fc_json_end(j);
  }
  fc_json_end(j);
  fc_json_bool(j, "polytope", r->have_exact_set);
  if (r->have_exact_set) {
    fc_json_int(j, "directions", r->exact_ndir);
    json_polytope(j, m, r, 1);
  } else
    fc_json_str(j, "polytope_why",
                "only the strict maxima were computed here (a tangent answer: the explorer's, a design's); fingercap "
                "forces gives the whole exact set");
}

/* direction k's values over the named sets (min, max) and the posterior draws (p05, p50, p95; NAN
   without draws) */
static void set_spread(const fc_forces *r, int k, double *lo, double *hi, double q[3]) {
  const int ns = r->nsets - r->set_ndraw;
  double w[FC_SETS_MAX + 1];
  *lo = INFINITY;
  *hi = -INFINITY;
  for (int s = 0; s < ns; s++) {
    *lo = fmin(*lo, r->set_val[s][k]);
    *hi = fmax(*hi, r->set_val[s][k]);
  }
  for (int s = ns; s < r->nsets; s++) w[s - ns] = r->set_val[s][k];
  static const double at[3] = {0.05, 0.5, 0.95};
  for (int i = 0; i < 3; i++) q[i] = r->set_ndraw ? fc_sets_quantile(w, r->set_ndraw, at[i]) : NAN;
}

/* why the static set is flat (dimension 0..2), into buf; "" where it is not */
static void flat_why(const fc_model *m, const fc_forces *r, char *buf, size_t n) {
  const fc_fset *ss = fc_forces_static_shown(r);
  buf[0] = 0;
  if (r->stat_undefined || ss->hull.dim < 0 || ss->hull.dim >= 3) return;
  int nf = 0;
  for (int t = 0; t < m->nt; t++) nf += r->opt.thi[t] > r->opt.tlo[t];
  if (nf - 1 < 3)
    snprintf(buf, n,
             "the static set is %d-dimensional: %d tendon%s can vary, and their torques must meet one balance equation "
             "(the four joint "
             "moments must be those of a 3-D fingertip force, J^T f = tau), so the tensions span at most %d "
             "dimension%s; a force off that "
             "%s needs another tendon, or a brace that takes the balance (`--ab held`)",
             ss->hull.dim, nf, nf == 1 ? "" : "s", nf - 1, nf - 1 == 1 ? "" : "s",
             ss->hull.dim == 2   ? "plane"
             : ss->hull.dim == 1 ? "line"
                                 : "point");
  else
    snprintf(buf, n,
             "the static set is %d-dimensional: the %d tendons that can vary move the joint torques in fewer "
             "independent ways than the "
             "balance leaves room for (their moment arms are dependent at this posture)",
             ss->hull.dim, nf);
}

void fc_forces_headline(FILE *f, const fc_model *m, const fc_forces *r) {
  (void)m;
  if (r->stat_undefined) {
    fprintf(f, "static set: undefined at this straight posture (fingertip Jacobian of rank 2); see the report for the "
               "compliant set\n");
    return;
  }
  fprintf(f, "strict maxima, static set exact over the network's %d slack patterns%s (N):\n", r->exact_npat,
          r->opt.ab_mode == 1   ? ", MCP ab-ad held"
          : r->opt.ab_mode == 2 ? ", MCP ab-ad within tolerance"
                                : "");
  for (int k = 0; k < 6; k++) {
    if (r->exact_ok[k]) fprintf(f, "  %-8s %9.4g", fc_kin_strict_name[k], r->exact[k]);
    else fprintf(f, "  %-8s      none (%s)", fc_kin_strict_name[k], r->exact_why[k]);
    if (r->compliant.sum.strict_ok[k])
      fprintf(f, "   [compliant tangent %.4g, corner deviation %.3g%s]", r->compliant.sum.strict[k],
              r->compliant.check_dev,
              r->compliant.check_dev > 0.1 * r->compliant.sum.strict[k] ? ": > 10 %, not reliable" : "");
    fputc('\n', f);
  }
  if (r->nsets > 1) {
    const int ns = r->nsets - r->set_ndraw;
    fprintf(f, "palmar on other parameter sets (N):");
    for (int s = 0; s < ns; s++) {
      if (r->set_ok[s][0]) fprintf(f, "%s %s %.4g", s ? ";" : "", r->set_name[s], r->set_val[s][0]);
      else fprintf(f, "%s %s none", s ? ";" : "", r->set_name[s]);
    }
    if (r->set_ndraw) {
      double lo, hi, q[3];
      set_spread(r, 0, &lo, &hi, q);
      fprintf(f, "; %d posterior draws p05 %.4g, p50 %.4g, p95 %.4g", r->set_ndraw, q[0], q[1], q[2]);
    }
    fprintf(f, " (every direction: report.md, uncertainty.csv)\n");
  }
}

void fc_forces_json(FILE *f, const fc_model *m, const fc_forces *r) {
  fc_json js;
  fc_json_begin(&js, f, 1);
  fc_json_obj(&js, NULL);
  fc_forces_json_fields(&js, m, r);
  fc_json_end(&js);
}

void fc_forces_json_fields(fc_json *j, const fc_model *m, const fc_forces *r) {
  char sum[40];
  snprintf(sum, sizeof sum, "fnv1a64:%016llx", (unsigned long long)m->checksum);
  fc_json_str(j, "fingercap", FC_VERSION);
  fc_json_str(j, "model", m->name);
  fc_json_str(j, "params_checksum", sum);
  posture_deg(j, "posture_deg", r->opt.q);
  fc_json_str(j, "contact", fc_contact_name[r->opt.contact]);
  fc_json_numf(j, "k_env_N_per_mm", "%g", r->opt.k_env);
  fc_json_numf(j, "k_rot_Nmm_per_rad", "%g", m->k_rot);
  /* the sets computed (a library call may ask for some only): the others have no key */
  if (!(r->opt.static_only && r->opt.linear_only)) {
    fc_json_obj(j, "compliant");
    json_polytope(j, m, r, 0);
    fc_json_end(j);
  }
  if (r->opt.compliant_only) return;
  if (r->stat_undefined) {
    fc_json_null(j, "exact");
    fc_json_null(j, "torque_map");
    fc_json_str(j, "static_undefined",
                "the fingertip Jacobian has rank 2 at this posture (J^T f = tau has no solution for a general tau)");
    return;
  }
  if (!r->opt.no_exact) {
    fc_json_obj(j, "exact");
    json_exact(j, m, r);
    fc_json_end(j);
  }
  fc_json_obj(j, "torque_map");
  json_polytope(j, m, r, 2);
  fc_json_end(j);
  char fw[600];
  flat_why(m, r, fw, sizeof fw);
  if (fw[0]) fc_json_str(j, "static_flat_why", fw);
}

int fc_forces_write(const fc_model *m, const fc_forces *r, const fc_prov *pv, const char *dir, const char *name,
                    char *err, size_t errsz) {
  char sub[1100], p[1200];
  for (int mode = 0; mode < 2 - r->stat_undefined; mode++) {
    snprintf(sub, sizeof sub, "%s/%s", dir, mode ? "static" : "compliant");
    if (fc_mkdirs(sub, err, errsz)) return -1;
    if (write_mode_tables(m, r, mode, pv, sub, err, errsz)) return -1;
    if (plot_projections(r, mode, pv, fc_path(p, sizeof p, sub, "projections.png"), err, errsz)) return -1;
    if (plot_view3d(r, mode, pv, fc_path(p, sizeof p, sub, "view3d.png"), err, errsz)) return -1;
  }
  fc_out o;
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "summary.json"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  fc_forces_json(o.f, m, r);
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  if (r->nsets > 1) { /* the headline per parameter set, and its spread */
    const int ns = r->nsets - r->set_ndraw;
    if (fc_out_open(&o, fc_path(p, sizeof p, dir, "uncertainty.csv"))) {
      snprintf(err, errsz, "%s: cannot write", p);
      return -1;
    }
    fc_prov_write(o.f, pv, "# ");
    fprintf(o.f, "# static strict maxima (exact over the slack patterns) per parameter set and posterior draw (0: "
                 "none), then min and max over the "
                 "named sets and p05, p50, p95 over the draws\noutput,model,value\n");
    for (int k = 0; k < 6; k++) {
      double lo, hi, q[3];
      set_spread(r, k, &lo, &hi, q);
      for (int s = 0; s < r->nsets; s++)
        fprintf(o.f, "max_strict_%s_N,%s,%.6g\n", fc_kin_strict_name[k], r->set_name[s], r->set_val[s][k]);
      if (ns > 1)
        fprintf(o.f, "max_strict_%s_N,min,%.6g\nmax_strict_%s_N,max,%.6g\n", fc_kin_strict_name[k], lo,
                fc_kin_strict_name[k], hi);
      if (r->set_ndraw)
        fprintf(o.f, "max_strict_%s_N,p05,%.6g\nmax_strict_%s_N,p50,%.6g\nmax_strict_%s_N,p95,%.6g\n",
                fc_kin_strict_name[k], q[0], fc_kin_strict_name[k], q[1], fc_kin_strict_name[k], q[2]);
    }
    if (fc_out_commit(&o)) {
      snprintf(err, errsz, "%s: cannot write", p);
      return -1;
    }
  }
  // the full model's forces (the nonlinear set)
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "nonlinear_forces.csv"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  fc_prov_write(o.f, pv, "# ");
  fprintf(o.f, "# full-model contact steady states at the box corners and at Sobol samples (tared, base "
               "frame)\nfx_N,fy_N,fz_N\n");
  for (int i = 0; i < r->n_nonlinear; i++)
    fprintf(o.f, "%.9g,%.9g,%.9g\n", r->nl_forces[3 * i], r->nl_forces[3 * i + 1], r->nl_forces[3 * i + 2]);
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  // the posture, drawn at the linearisation point (every tension at t_lin, tip in contact)
  {
    char title[96];
    snprintf(title, sizeof title, "%s, all %g N", name, r->opt.t_lin);
    fc_render_opts ro = {title, r->lin_state.f_base, 0};
    if (fc_render_png(m, &r->lin_state.net, r->lin_state.v, &ro, pv, fc_path(p, sizeof p, dir, "posture.png"), err,
                      errsz))
      return -1;
  }
  // report
  if (fc_out_open(&o, fc_path(p, sizeof p, dir, "report.md"))) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  FILE *f = o.f;
  fprintf(f, "# Feasible fingertip forces: %s\n\n", name);
  fc_prov_write(f, pv, "    ");
  fprintf(f, "\nPosture (deg): ab %.1f, MCP %.1f, PIP %.1f, DIP %.1f. Model `%s`. Tension bounds (N):",
          r->opt.q[0] * 180 / M_PI, r->opt.q[1] * 180 / M_PI, r->opt.q[2] * 180 / M_PI, r->opt.q[3] * 180 / M_PI,
          m->name);
  for (int t = 0; t < m->nt; t++)
    fprintf(f, " %s %.3g..%.4g%s", m->tname[t], r->opt.tlo[t], r->opt.thi[t],
            r->opt.tlo[t] == r->opt.thi[t] ? " (removed)" : "");
  fprintf(f, ". Forces are what the finger exerts on the environment, tared, in N.\n\n");
  fprintf(f, "| | compliant (%s, k_env %g N/mm%s) | static (J^T f = tau(t)%s) |\n|---|---|---|\n",
          fc_contact_name[r->opt.contact], r->opt.k_env,
          r->opt.contact == FC_CONTACT_WELD ? ", k_rot 5e4 N mm/rad" : "",
          r->opt.passive ? ", passive torques included" : "");
  const int U = r->stat_undefined;
  if (U)
    fprintf(f, "| the static set | (see the left) | **undefined here**: the fingertip Jacobian has rank 2 (the "
               "straight finger), so J^T f = tau has no solution for a general tau |\n");
  char b1[64];
#define SCOL(...) (U ? "-" : (snprintf(b1, sizeof b1, __VA_ARGS__), b1))
  const fc_fset *ss = fc_forces_static_shown(r);
  if (!U && r->have_exact_set)
    fprintf(f,
            "| the static column | | **exact over the extensor network's %d slack patterns**: the hull of the set's "
            "maxima along %d directions, each the best LP over the patterns (the torque map of uniform %g N, one "
            "pattern's, is compared below) |\n",
            r->exact_npat, r->exact_ndir, r->opt.t_lin);
  /* dimension -1: no force at all (no tension of the box meets the set's equality) */
  char fw[600];
  flat_why(m, r, fw, sizeof fw);
  fprintf(f, "| dimension | %d | %s%s%s |\n", r->compliant.hull.dim,
          ss->hull.dim < 0 && !U ? "empty (no tension of the box balances the torques)" : SCOL("%d", ss->hull.dim),
          fw[0] ? ": " : "", fw);
  fprintf(f, "| volume (N^3) | %.4g | %s |\n", r->compliant.hull.volume, SCOL("%.4g", ss->hull.volume));
  fprintf(f, "| surface area (N^2; the polygon's area when flat) | %.4g | %s |\n", r->compliant.hull.area,
          SCOL("%.4g", ss->hull.area));
  fprintf(f, "| hull vertices / facets | %d / %d | %s |\n", r->compliant.hull.nv, r->compliant.hull.nf,
          SCOL("%d / %d", ss->hull.nv, ss->hull.nf));
  if (!U && r->have_exact_set)
    fprintf(f, "| static volume by the torque map of %g N (N^3) | | %.4g |\n", r->opt.t_lin, r->stat.hull.volume);
  const fc_forces_summary s0 = r->compliant.sum, s1 = r->stat.sum, s1x = ss->sum;
  for (int k = 0; k < 6; k++) {
    fprintf(f, "| max strictly %s (distal frame) | ", fc_kin_strict_name[k]);
    if (s0.strict_ok[k])
      fprintf(f, "%.4g%s", s0.strict[k],
              r->compliant.check_dev > 0.1 * s0.strict[k] ? " **(tangent: corner deviation > 10 %)**" : "");
    else fprintf(f, "infeasible");
    fprintf(f, " | ");
    if (U) fprintf(f, "-");
    else if (s1x.strict_ok[k]) fprintf(f, "%.4g", s1x.strict[k]);
    else fprintf(f, "infeasible");
    fprintf(f, " |\n");
  }
  fprintf(
      f,
      "| largest deviation of the linear map from the full model at its vertices (N) | %.3g (box corners) | %s |\n\n",
      r->compliant.check_dev,
      SCOL(r->have_exact_set ? "%.3g (every support point's tensions, network re-solved)"
                             : "%.3g (network re-solved at each vertex)",
           ss->check_dev));
#undef SCOL
  if (!U) {
    if (r->opt.ab_mode == 1)
      fprintf(f, "**MCP ab-ad held** (`--ab held`): a brace or frame takes any ab-ad moment, so the strict maxima "
                 "below balance MCP "
                 "flexion, PIP and DIP only (the set's hull and volume above, and the torque map's column, are those "
                 "of the free ab-ad).\n\n");
    else if (r->opt.ab_mode == 2)
      fprintf(f,
              "**MCP ab-ad within %g deg** (`--ab tol:%g`): the strict maxima below let the tendons' ab-ad moment miss "
              "balance by up "
              "to %.4g N mm, what the ab-ad joint spring (%g N mm/rad) takes in %g deg (the set's hull above is that "
              "of the free ab-ad).\n\n",
              r->opt.ab_deg, r->opt.ab_deg, fc_forces_ab_tol(m, &r->opt), m->kj[FC_AB], r->opt.ab_deg);
    fprintf(f,
            "Static strict maxima **exact over the extensor network's slack patterns** (the union over the %d patterns "
            "the tension box "
            "reaches; each pattern's network is linear, so each maximum is the best of one LP per pattern), against "
            "the torque "
            "map of uniform %g N, which is one pattern's:\n\n"
            "| direction | exact (N) | torque map of %g N (N) | slack elements at the optimum | tensions at the "
            "optimum (N) |\n|---|---|---|---|---|\n",
            r->exact_npat, r->opt.t_lin, r->opt.t_lin);
    for (int k = 0; k < 6; k++) {
      fprintf(f, "| %s | ", fc_kin_strict_name[k]);
      if (r->exact_ok[k]) fprintf(f, "%.4g", r->exact[k]);
      else fprintf(f, "none: %s", r->exact_why[k]);
      fprintf(f, " | ");
      if (s1.strict_ok[k]) fprintf(f, "%.4g", s1.strict[k]);
      else fprintf(f, "infeasible");
      fprintf(f, " | %s |", r->exact_ok[k] ? r->exact_slack[k] : "");
      if (r->exact_ok[k])
        for (int t = 0; t < m->nt; t++) fprintf(f, " %s %.4g", m->tname[t], r->exact_t[k][t]);
      fprintf(f, " |\n");
    }
    fprintf(f, "\n");
  }
  if (r->opt.have_target) {
    fprintf(f,
            "Least-effort tensions for the fingertip force (%.4g, %.4g, %.4g) N (base frame), GLPK:\n\n| definition | "
            "objective | value |",
            r->opt.target[0], r->opt.target[1], r->opt.target[2]);
    for (int t = 0; t < m->nt; t++) fprintf(f, " %s (N) |", m->tname[t]);
    fprintf(f, "\n|---|---|---|");
    for (int t = 0; t < m->nt; t++) fprintf(f, "---|");
    fprintf(f, "\n");
    for (int mode = 0; mode < 2 - U; mode++)
      for (int w = 0; w < 2; w++) {
        double v, t[FC_NT];
        int st = mode ? fc_forces_static_min_effort(m, r, r->opt.target, w, &v, t)
                      : fc_forces_fmap_min_effort(&r->compliant.map, r->opt.target, m->fmax, w, &v, t);
        fprintf(f, "| %s | %s | ", mode ? "static" : "compliant", w ? "min max t/Fmax" : "min sum t/Fmax");
        if (st) {
          fprintf(f, "infeasible |");
          for (int k = 0; k < m->nt; k++) fprintf(f, " |");
          fprintf(f, "\n");
          continue;
        }
        fprintf(f, "%.4g |", v);
        for (int k = 0; k < m->nt; k++) fprintf(f, " %.4g |", t[k]);
        fprintf(f, "\n");
      }
    fprintf(f, "\nThe least largest ratio leaves the other tensions free below it: the min max rows give, of the "
               "tensions that reach it, those of least sum t/Fmax (a second LP).\n\n");
  }
  fprintf(f, "Compliant map (tangent of the tared force at uniform %g N tensions), f = G t + f0, N per N, columns",
          r->opt.t_lin);
  for (int t = 0; t < m->nt; t++) fprintf(f, " %s", m->tname[t]);
  fprintf(f, ":\n\n");
  for (int c = 0; c < 3; c++) {
    fprintf(f, "    f%c: ", "xyz"[c]);
    for (int t = 0; t < m->nt; t++) fprintf(f, "%9.5f ", r->compliant.map.F[c][t]);
    fprintf(f, "  f0 %.3g\n", r->compliant.map.f0[c]);
  }
  if (r->nsets > 1) {
    const int ns = r->nsets - r->set_ndraw;
    fprintf(f, "## The headline across parameter sets\n\nThe static strict maxima (exact over the slack patterns) of "
               "the same question on other "
               "parameter sets (by default `human`, the literature's, and `human-fit`, fitted to the shipped human "
               "data; the same tendons "
               "removed, the others up to each set's maximal forces), N (0: none)");
    if (r->set_ndraw)
      fprintf(f, ", and over the %d posterior draws of `%s` (sets drawn from that fit's covariance)", r->set_ndraw,
              r->set_posterior);
    fprintf(f, ". Every value: `uncertainty.csv`.\n\n| direction |");
    for (int s = 0; s < ns; s++) fprintf(f, " `%s` |", r->set_name[s]);
    fprintf(f, "%s%s\n|---|", ns > 1 ? " spread (max - min) |" : "", r->set_ndraw ? " draws p05 / p50 / p95 |" : "");
    for (int s = 0; s < ns + (ns > 1) + (r->set_ndraw > 0); s++) fprintf(f, "---|");
    fprintf(f, "\n");
    for (int k = 0; k < 6; k++) {
      double lo, hi, q[3];
      set_spread(r, k, &lo, &hi, q);
      fprintf(f, "| %s |", fc_kin_strict_name[k]);
      for (int s = 0; s < ns; s++) fprintf(f, " %.4g |", r->set_val[s][k]);
      if (ns > 1) fprintf(f, " %.4g |", hi - lo);
      if (r->set_ndraw) fprintf(f, " %.4g / %.4g / %.4g |", q[0], q[1], q[2]);
      fprintf(f, "\n");
    }
    fprintf(f, "\n");
  }
  fprintf(f, "\n![the finger at the linearisation point, every tendon at %g N, in contact](posture.png)\n",
          r->opt.t_lin);
  fprintf(f,
          "\nPosture reached under the pin at the linearisation point (deg): %.2f %.2f %.2f %.2f (a pinned four-joint "
          "finger drifts along its folding motion).\n",
          r->q_reached[0] * 180 / M_PI, r->q_reached[1] * 180 / M_PI, r->q_reached[2] * 180 / M_PI,
          r->q_reached[3] * 180 / M_PI);
  fprintf(f, "Finite-difference check of G (steps 0.01 and 0.1 N): largest difference %.2g N/N.\n\n",
          r->lin_step_check);
  fprintf(f,
          "Nonlinear set: %d full-model steady states (64 box corners and Sobol samples of the box): volume %.4g N^3, ",
          r->n_nonlinear, r->nonlinear.volume);
  if (r->compliant.hull.volume > 0)
    fprintf(f, "%.3g times the zonotope's.\n\n", r->nonlinear.volume / r->compliant.hull.volume);
  else if (r->nonlinear.volume > 0)
    fprintf(f, "where the zonotope is flat (dimension %d): the linear map misses what the full model reaches.\n\n",
            r->compliant.hull.dim);
  else {
    int free_t = 0;
    for (int t = 0; t < m->nt; t++) free_t += r->opt.thi[t] > r->opt.tlo[t];
    fprintf(f,
            "and the zonotope is flat too (dimension %d): neither set has a volume here (%d tendon%s of the box %s "
            "room to vary).\n\n",
            r->compliant.hull.dim, free_t, free_t == 1 ? "" : "s", free_t == 1 ? "has" : "have");
  }
  fprintf(f, "![compliant projections](compliant/projections.png)\n\n![compliant 3-D](compliant/view3d.png)\n\n");
  if (!r->stat_undefined)
    fprintf(f, "![static projections](static/projections.png)\n\n![static 3-D](static/view3d.png)\n\n");
  fprintf(f, "Tables: `compliant/` and `static/` each hold vertices.csv, facets.csv, polytope.obj, directions.csv; "
             "nonlinear_forces.csv; summary.json.\n");
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: cannot write", p);
    return -1;
  }
  return 0;
}
