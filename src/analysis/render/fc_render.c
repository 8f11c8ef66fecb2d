/* fc_render.c: side and top views of the finger with its tendons (see fc_render.h). */
#include "fc_render.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const double DEG = M_PI / 180.0;
static const double META_MM = 30.0; /* metacarpal drawn this far proximal of the MCP */

/* position along the chain: s < 0 on the metacarpal, [0,1) proximal, [1,2) middle, [2,3] distal */
typedef struct {
  double o[4][3]; /* MCP, PIP, DIP centres, tip */
  double n[3][3]; /* palmar normal of each phalanx */
  double w[3][3]; /* radial axis of each phalanx */
} chain;

static void cross3(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
static void unit3(double a[3]) {
  double l = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (l > 0)
    for (int i = 0; i < 3; i++) a[i] /= l;
}

static void chain_make(const fc_kin *k, chain *c) {
  memcpy(c->o[0], k->o[FC_MCP], sizeof c->o[0]);
  memcpy(c->o[1], k->o[FC_PIP], sizeof c->o[1]);
  memcpy(c->o[2], k->o[FC_DIP], sizeof c->o[2]);
  memcpy(c->o[3], k->tip, sizeof c->o[3]);
  for (int i = 0; i < 3; i++) {
    double u[3] = {c->o[i + 1][0] - c->o[i][0], c->o[i + 1][1] - c->o[i][1], c->o[i + 1][2] - c->o[i][2]};
    unit3(u);
    cross3(k->z[FC_MCP + i], u, c->n[i]); /* flexion axis x bone = palmar */
    unit3(c->n[i]);
    cross3(u, c->n[i], c->w[i]);
  }
}

/* the point at station s, offset d (palmar +) and w (radial +), mm */
static void chain_point(const chain *c, double s, double d, double w, double p[3]) {
  static const double X[3] = {1, 0, 0}, Y[3] = {0, 1, 0}, Z[3] = {0, 0, 1};
  const double *base, *n, *r;
  double nb[3], wb[3], b[3];
  if (s < 0) {
    for (int i = 0; i < 3; i++) b[i] = c->o[0][i] + s * META_MM * X[i];
    base = b;
    if (s > -0.05) { /* at the MCP: between the metacarpal's and the phalanx's normals */
      for (int i = 0; i < 3; i++) {
        nb[i] = Y[i] + c->n[0][i];
        wb[i] = Z[i] + c->w[0][i];
      }
      unit3(nb);
      unit3(wb);
      n = nb;
      r = wb;
    } else {
      n = Y;
      r = Z;
    }
  } else {
    int i = s >= 3 ? 2 : (int)floor(s);
    double f = s - i;
    for (int a = 0; a < 3; a++) b[a] = c->o[i][a] + f * (c->o[i + 1][a] - c->o[i][a]);
    base = b;
    int at_joint = f < 0.05 && s > 0.01;
    if (s < 0.05) {
      for (int a = 0; a < 3; a++) {
        nb[a] = Y[a] + c->n[0][a];
        wb[a] = Z[a] + c->w[0][a];
      }
      unit3(nb);
      unit3(wb);
      n = nb;
      r = wb;
    } else if (at_joint) {
      for (int a = 0; a < 3; a++) {
        nb[a] = c->n[i - 1][a] + c->n[i][a];
        wb[a] = c->w[i - 1][a] + c->w[i][a];
      }
      unit3(nb);
      unit3(wb);
      n = nb;
      r = wb;
    } else {
      n = c->n[i];
      r = c->w[i];
    }
  }
  for (int a = 0; a < 3; a++) p[a] = base[a] + d * n[a] + w * r[a];
}

/* the layout of the network: a station, a palmar and a radial offset for every node */
typedef struct {
  double ns[FC_MAXN], nd[FC_MAXN], nw[FC_MAXN];
} layout;

static int first_cross(const fc_element *e) {
  for (int j = FC_MCP; j <= FC_DIP; j++)
    if (e->cross[j].form != FC_FORM_NONE) return j;
  return -1;
}
static int last_cross(const fc_element *e) {
  for (int j = FC_DIP; j >= FC_MCP; j--)
    if (e->cross[j].form != FC_FORM_NONE) return j;
  return -1;
}
static double jstation(int j) { return (double)(j - FC_MCP); }

static void layout_make(const fc_model *m, const fc_netout *o, layout *L) {
  for (int n = 0; n < m->nn; n++) {
    L->ns[n] = 0.5;
    L->nd[n] = -3;
    L->nw[n] = 0;
  }
  for (int pass = 0; pass < 8; pass++) {
    for (int n = 0; n < m->nn; n++) {
      double cand = -1e9, ub = 1e9, dsum = 0, wsum = 0;
      int dn = 0, wn = 0;
      for (int k = 0; k < m->ne; k++) {
        const fc_element *e = &m->el[k];
        if (e->to.kind == FC_END_NODE && e->to.idx == n) {
          int lc = last_cross(e);
          double c = lc >= 0 ? jstation(lc) + 0.45 : (e->from.kind == FC_END_NODE ? L->ns[e->from.idx] + 0.25 : 0.45);
          if (c > cand) cand = c;
          if (lc >= 0) {
            dsum += o->r[k][lc];
            dn++;
          }
          if (e->cross[FC_AB].form != FC_FORM_NONE) {
            wsum += 0.5 * o->r[k][FC_AB];
            wn++;
          } else if (e->from.kind == FC_END_NODE) {
            wsum += 0.5 * L->nw[e->from.idx];
            wn++;
          }
        }
        if (e->from.kind == FC_END_NODE && e->from.idx == n) {
          int fc = first_cross(e);
          if (fc >= 0) {
            double u = jstation(fc) - 0.2;
            if (u < ub) ub = u;
            dsum += o->r[k][fc];
            dn++;
          }
        }
      }
      double s = cand > -1e8 ? cand : 0.5;
      if (s > ub) s = ub;
      L->ns[n] = s;
      if (dn) L->nd[n] = dsum / dn;
      if (wn) L->nw[n] = wsum / wn;
    }
  }
}

typedef struct {
  double s, d, w;
} knot;

static void end_knot(const fc_model *m, const fc_netout *o, const layout *L, int k, int proximal, knot *kn) {
  const fc_element *e = &m->el[k];
  const fc_end *end = proximal ? &e->from : &e->to;
  int c = proximal ? first_cross(e) : last_cross(e);
  double dnear = c >= 0 ? o->r[k][c] : -3;
  double wab = e->cross[FC_AB].form != FC_FORM_NONE ? o->r[k][FC_AB] : 0;
  if (end->kind == FC_END_NODE) {
    kn->s = L->ns[end->idx];
    kn->d = L->nd[end->idx];
    kn->w = L->nw[end->idx];
  } else if (end->kind == FC_END_INPUT) {
    kn->s = -1.0;
    kn->d = dnear;
    kn->w = wab;
  } else {
    kn->s = end->idx + 0.3;
    kn->d = 0.6 * dnear;
    kn->w = 0;
  }
}

static int path_with(const fc_model *m, const fc_netout *o, const chain *c, const layout *L, int k, double pts[][3]) {
  const fc_element *e = &m->el[k];
  knot kn[8];
  int nk = 0;
  end_knot(m, o, L, k, 1, &kn[nk++]);
  for (int j = FC_MCP; j <= FC_DIP; j++)
    if (e->cross[j].form != FC_FORM_NONE) {
      kn[nk].s = jstation(j);
      kn[nk].d = o->r[k][j];
      kn[nk].w = (j == FC_MCP && e->cross[FC_AB].form != FC_FORM_NONE) ? o->r[k][FC_AB] : NAN;
      nk++;
    }
  end_knot(m, o, L, k, 0, &kn[nk++]);
  /* radial offsets not set at a crossing: interpolated between the ends */
  for (int i = 1; i < nk - 1; i++)
    if (isnan(kn[i].w)) {
      double span = kn[nk - 1].s - kn[0].s, f = span != 0 ? (kn[i].s - kn[0].s) / span : 0.5;
      kn[i].w = kn[0].w + f * (kn[nk - 1].w - kn[0].w);
    }
  int np = 0;
  for (int i = 0; i + 1 < nk; i++) {
    int sub = 3;
    for (int t = 0; t < sub && np < 23; t++) {
      double f = (double)t / sub;
      chain_point(c, kn[i].s + f * (kn[i + 1].s - kn[i].s), kn[i].d + f * (kn[i + 1].d - kn[i].d),
                  kn[i].w + f * (kn[i + 1].w - kn[i].w), pts[np++]);
    }
  }
  chain_point(c, kn[nk - 1].s, kn[nk - 1].d, kn[nk - 1].w, pts[np++]);
  return np;
}

int fc_render_path(const fc_model *m, const fc_netout *o, int k, double pts[][3]) {
  chain c;
  layout L;
  chain_make(&o->kin, &c);
  layout_make(m, o, &L);
  return path_with(m, o, &c, &L, k, pts);
}

void fc_render_paths(const fc_model *m, const fc_netout *o, double (*pts)[24][3], int *np) {
  chain c;
  layout L;
  chain_make(&o->kin, &c);
  layout_make(m, o, &L);
  for (int k = 0; k < m->ne; k++) np[k] = path_with(m, o, &c, &L, k, pts[k]);
}

void fc_render_bare(const fc_model *m, const double q[FC_NJ], fc_netout *o) {
  fc_load ld;
  fc_load_init(m, &ld);
  memcpy(ld.q_ref, q, sizeof ld.q_ref);
  fc_load_prepare(m, &ld);
  fc_drive d;
  fc_drive_at(m, ld.in, 0, &d);
  double v[FC_MAXV] = {0};
  memcpy(v, q, sizeof(double) * FC_NJ);
  fc_net_energy(m, &ld, &d, v, NULL, NULL, o);
}

/* one view: axis a horizontal, axis b vertical with sign sb */
static void view(fc_plot *p, const fc_model *m, const fc_netout *o, const chain *c, const layout *L,
                 const fc_render_opts *ro, int b, double sb, int colorbar, const char *title, double tmax) {
  double P[FC_MAXE][24][3];
  int np[FC_MAXE];
  double xs[FC_MAXE * 24 + 16], ys[FC_MAXE * 24 + 16];
  int n = 0;
  for (int k = 0; k < m->ne; k++) {
    np[k] = path_with(m, o, c, L, k, P[k]);
    for (int i = 0; i < np[k]; i++) {
      xs[n] = P[k][i][0];
      ys[n] = sb * P[k][i][b];
      n++;
    }
  }
  xs[n] = -META_MM;
  ys[n++] = 0;
  for (int i = 0; i < 4; i++) {
    xs[n] = c->o[i][0];
    ys[n] = sb * c->o[i][b];
    n++;
  }
  double alen = 25.0, fnorm = 0;
  if (ro->force) fnorm = sqrt(ro->force[0] * ro->force[0] + ro->force[1] * ro->force[1] + ro->force[2] * ro->force[2]);
  if (fnorm > 1e-9) {
    xs[n] = c->o[3][0] + alen * ro->force[0] / fnorm;
    ys[n] = sb * (c->o[3][b] + alen * ro->force[b] / fnorm);
    n++;
  }
  double x0, x1, y0, y1;
  fc_plot_limits(xs, n, 1, &x0, &x1);
  fc_plot_limits(ys, n, 1, &y0, &y1);
  if (y1 - y0 < 30) {
    double mid = 0.5 * (y0 + y1);
    y0 = mid - 15;
    y1 = mid + 15;
  }
  if (colorbar)
    fc_plot_panel_cbar(p, x0, x1, y0, y1, 1, "x, distal (mm)", b == 1 ? "-y, dorsal (mm)" : "z, radial (mm)", title);
  else fc_plot_panel(p, x0, x1, y0, y1, 1, "x, distal (mm)", b == 1 ? "-y, dorsal (mm)" : "z, radial (mm)", title);
  /* bones and joints */
  double bx[5] = {-META_MM, c->o[0][0], c->o[1][0], c->o[2][0], c->o[3][0]};
  double by[5] = {0, sb * c->o[0][b], sb * c->o[1][b], sb * c->o[2][b], sb * c->o[3][b]};
  fc_plot_line_rgb(p, 5, bx, by, 215, 215, 215, 14, 0);
  fc_plot_points(p, 3, bx + 1, by + 1, FC_C_BLACK, 1.4);
  /* slack elements first (dashed), then the taut ones over them, coloured by tension */
  for (int pass = 0; pass < 2; pass++)
    for (int k = 0; k < m->ne; k++) {
      int slack = !(o->T[k] > 0);
      if (slack != (pass == 0)) continue;
      double lx[24], ly[24];
      for (int i = 0; i < np[k]; i++) {
        lx[i] = P[k][i][0];
        ly[i] = sb * P[k][i][b];
      }
      if (slack) fc_plot_line(p, np[k], lx, ly, FC_C_GRAY, 1.5, 1);
      else {
        int rgb[3];
        fc_plot_ramp(o->T[k] / tmax, rgb);
        fc_plot_line_rgb(p, np[k], lx, ly, rgb[0], rgb[1], rgb[2], 3.5, 0);
      }
    }
  /* each tendon named at its proximal end in the top view, where their paths lie apart */
  if (b == 2)
    for (int t = 0; t < m->nt; t++) {
      const int k = m->input_el[t];
      if (k < 0 || k >= m->ne || np[k] < 1) continue;
      fc_plot_text(p, P[k][0][0] + 0.01 * (x1 - x0), sb * P[k][0][b] + 0.012 * (y1 - y0), 0, m->tname[t]);
    }
  if (fnorm > 1e-9) {
    double ax = c->o[3][0] + alen * ro->force[0] / fnorm, ay = sb * (c->o[3][b] + alen * ro->force[b] / fnorm);
    fc_plot_arrow(p, c->o[3][0], sb * c->o[3][b], ax, ay, FC_C_RED, 2.5);
    char buf[64];
    snprintf(buf, sizeof buf, "%.2f N", fnorm);
    fc_plot_text(p, ax, ay + 0.03 * (y1 - y0), 0.5, buf);
  }
  if (colorbar) fc_plot_colorbar_right(p, 0, tmax, "tension (N)");
}

void fc_render_panels(fc_plot *p, const fc_model *m, const fc_netout *o, const double q[FC_NJ],
                      const fc_render_opts *ro) {
  chain c;
  layout L;
  chain_make(&o->kin, &c);
  layout_make(m, o, &L);
  double tmax = ro->tmax;
  if (!(tmax > 0)) {
    tmax = 0;
    for (int k = 0; k < m->ne; k++)
      if (o->T[k] > tmax) tmax = o->T[k];
    if (tmax < 1e-3) tmax = 1;
  }
  char t1[640], t2[256], ov[400] = "";
  unsigned over = fc_net_over_fmax(m, o->T);
  if (over) {
    char list[360];
    fc_net_over_fmax_text(m, o->T, over, list, sizeof list);
    snprintf(ov, sizeof ov, "; ABOVE MAXIMAL FORCE: %s", list);
  }
  snprintf(t1, sizeof t1, "%s%sside view%s", ro->title ? ro->title : "", ro->title && ro->title[0] ? ": " : "", ov);
  snprintf(t2, sizeof t2, "top view; ab %.1f, MCP %.1f, PIP %.1f, DIP %.1f deg; dashed: slack", q[0] / DEG, q[1] / DEG,
           q[2] / DEG, q[3] / DEG);
  view(p, m, o, &c, &L, ro, 1, -1, 1, t1, tmax);
  view(p, m, o, &c, &L, ro, 2, 1, 0, t2, tmax);
}

int fc_render_png(const fc_model *m, const fc_netout *o, const double q[FC_NJ], const fc_render_opts *ro,
                  const fc_prov *pv, const char *path, char *err, size_t errsz) {
  fc_plot p;
  if (fc_plot_begin(&p, pv, 900, 1100, 1, 2)) {
    snprintf(err, errsz, "%s: out of memory", path);
    return -1;
  }
  fc_render_panels(&p, m, o, q, ro);
  return fc_plot_end(&p, path, err, errsz);
}
