/* fc_forces.c: the two feasible-force definitions at a posture as affine maps of the tension box,
 * their vertices and hulls, the full model at the box corners and at Sobol samples, and the LPs
 * (maximal force along a direction, strictly in a direction, least effort for a target). */
#include "fc_ini.h"
#include "fc_forces.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_lp.h"
#include "fc_reach.h"
#include "fc_sample.h"
#include "fc_static.h"
#ifdef _OPENMP
#include <omp.h>
#else
static int omp_get_thread_num(void) { return 0; }
#endif

void fc_forces_opts_default(const fc_model *m, fc_forces_opts *o) {
  memset(o, 0, sizeof *o);
  for (int t = 0; t < m->nt; t++) {
    o->tlo[t] = m->fmin;
    o->thi[t] = m->fmax[t];
  }
  o->q[FC_MCP] = 45 * M_PI / 180;
  o->q[FC_PIP] = 45 * M_PI / 180;
  o->q[FC_DIP] = 10 * M_PI / 180;
  o->contact = FC_CONTACT_PIN;
  o->k_env = m->k_env;
  o->t_lin = 10;
  o->nsamples = 1000;
  o->threads = 1;
}

/* ------------------------------------------------------------------ the full model */

/* tendon torques of the extensor network locked at q under tensions t (N mm) */
int fc_forces_locked_torque(const fc_model *m, const double q[FC_NJ], const double t[FC_NT], double tau[FC_NJ]) {
  fc_load ld;
  fc_load_init(m, &ld);
  memcpy(ld.q_ref, q, sizeof ld.q_ref);
  for (int i = 0; i < m->nt; i++) {
    ld.in[i].kind = FC_IN_WEIGHT;
    ld.in[i].value = t[i];
  }
  fc_load_prepare(m, &ld);
  fc_state st;
  if (fc_solve(m, &ld, 1, &st) != FC_CONVERGED) return -1;
  memcpy(tau, st.net.tau_tendon, sizeof(double) * FC_NJ);
  return 0;
}

/* the compliant definition's truth: the fingertip in contact at q, tensions t as hanging weights,
   joints free against their springs (resting at q): the tared force, base frame */
int fc_forces_contact_state(const fc_model *m, const fc_forces_opts *o, const double t[FC_NT], fc_state *st) {
  fc_load ld;
  fc_load_init(m, &ld);
  memcpy(ld.q_ref, o->q, sizeof ld.q_ref);
  memcpy(ld.q_rest, o->q, sizeof ld.q_rest);
  ld.contact = o->contact;
  ld.k_env = o->k_env;
  for (int i = 0; i < m->nt; i++) {
    ld.in[i].kind = FC_IN_WEIGHT;
    ld.in[i].value = t[i];
  }
  fc_load_prepare(m, &ld);
  return fc_solve(m, &ld, 0, st) == FC_CONVERGED ? 0 : -1;
}

static int contact_force(const fc_model *m, const fc_forces_opts *o, const double t[FC_NT], double f[3],
                         double q_out[FC_NJ]) {
  fc_state st;
  if (fc_forces_contact_state(m, o, t, &st)) return -1;
  memcpy(f, st.ft_base, sizeof(double) * 3);
  if (q_out) memcpy(q_out, st.v, sizeof(double) * FC_NJ);
  return 0;
}

/* ------------------------------------------------------------------ small linear algebra */

static double det3(const double A[3][3]) {
  return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
         A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
}

/* the null vector of the 3x4 Jacobian: signed 3x3 minors, normalised */
static void null_of_J(const double J[3][FC_NJ], double n[FC_NJ]) {
  double s = 0;
  for (int k = 0; k < FC_NJ; k++) {
    double A[3][3];
    for (int r = 0; r < 3; r++)
      for (int c = 0, cc = 0; c < FC_NJ; c++)
        if (c != k) A[r][cc++] = J[r][c];
    n[k] = (k % 2 ? -1 : 1) * det3(A);
    s += n[k] * n[k];
  }
  s = sqrt(s);
  for (int k = 0; k < FC_NJ; k++) n[k] /= s > 0 ? s : 1;
}

/* P = (J J^T)^-1 J: the force whose J^T f is a torque in the range of J^T */
static int pinv_J(const double J[3][FC_NJ], double P[3][FC_NJ]) {
  double A[3][3], B[3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double s = 0;
      for (int k = 0; k < FC_NJ; k++) s += J[a][k] * J[b][k];
      A[a][b] = s;
    }
  double d = det3(A), tr = A[0][0] + A[1][1] + A[2][2];
  /* singular relative to the Jacobian's own scale: det(J J^T) is the product of the squared
     singular values, tr^3 bounds it; below 1e-15 of that the straight finger's rank 2 shows */
  if (!(fabs(d) > 1e-15 * tr * tr * tr)) return -1;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      int a1 = (b + 1) % 3, a2 = (b + 2) % 3, b1 = (a + 1) % 3, b2 = (a + 2) % 3;
      B[a][b] = (A[a1][b1] * A[a2][b2] - A[a1][b2] * A[a2][b1]) / d;
    }
  for (int a = 0; a < 3; a++)
    for (int k = 0; k < FC_NJ; k++) {
      double s = 0;
      for (int b = 0; b < 3; b++) s += B[a][b] * J[b][k];
      P[a][k] = s;
    }
  return 0;
}

static void fmap_eval(const fc_fmap *fm, const double t[FC_NT], double f[3]) {
  for (int c = 0; c < 3; c++) {
    double s = fm->f0[c];
    for (int i = 0; i < fm->nt; i++) s += fm->F[c][i] * t[i];
    f[c] = s;
  }
}

/* ------------------------------------------------------------------ vertices */

int fc_forces_fmap_vertices(const fc_fmap *fm, double **forces, double **tensions) {
  const int nc = 1 << fm->nt;
  double *fv = malloc(sizeof(double) * 3 * (size_t)(FC_NT * nc));
  double *tv = malloc(sizeof(double) * FC_NT * (size_t)(FC_NT * nc));
  if (!fv || !tv) {
    free(fv);
    free(tv);
    return -1;
  }
  int n = 0;
  if (fm->nE == 0) {
    // a zonotope: the images of the box's corners
    for (int k = 0; k < nc; k++) {
      double t[FC_NT] = {0};
      for (int i = 0; i < fm->nt; i++) t[i] = (k >> i) & 1 ? fm->thi[i] : fm->tlo[i];
      fmap_eval(fm, t, fv + 3 * n);
      memcpy(tv + FC_NT * n, t, sizeof t);
      n++;
    }
  } else {
    // the box cut by the hyperplane E t = e: its vertices lie on the box's edges (and corners)
    for (int i = 0; i < fm->nt; i++) /* the free coordinate along the edge */
      for (int k = 0; k < nc; k++) {
        if ((k >> i) & 1) continue;
        double t[FC_NT], s = fm->e;
        for (int j = 0; j < fm->nt; j++)
          if (j != i) {
            t[j] = (k >> j) & 1 ? fm->thi[j] : fm->tlo[j];
            s -= fm->E[j] * t[j];
          }
        if (fm->thi[i] == fm->tlo[i]) {
          /* a fixed tendon: its "edge" is a point, on the plane only if the residual vanishes */
          t[i] = fm->tlo[i];
          if (fabs(s - fm->E[i] * t[i]) > 1e-9 * (1 + fabs(fm->e))) continue;
        } else {
          if (fabs(fm->E[i]) < 1e-300) continue;
          t[i] = s / fm->E[i];
          double tol = 1e-12 * (fm->thi[i] - fm->tlo[i]);
          if (t[i] < fm->tlo[i] - tol || t[i] > fm->thi[i] + tol) continue;
          if (t[i] < fm->tlo[i]) t[i] = fm->tlo[i];
          if (t[i] > fm->thi[i]) t[i] = fm->thi[i];
        }
        fmap_eval(fm, t, fv + 3 * n);
        memcpy(tv + FC_NT * n, t, sizeof t);
        n++;
      }
  }
  *forces = fv;
  *tensions = tv;
  return n;
}

/* ------------------------------------------------------------------ LPs */

/* variables t (6) and, when extra, one more; rows: the equality E, then caller rows on f */
static int lp_over_box(const fc_fmap *fm, const double c_t[FC_NT], int nrows, const double (*rows_f)[3],
                       const double *rhs_f, int maximize, double *obj, double t[FC_NT]) {
  double A[8 * FC_NT] = {0}, rlo[8], rhi[8]; /* columns past the model's tendons stay zero */
  int m = 0;
  if (fm->nE) {
    for (int i = 0; i < fm->nt; i++) A[m * FC_NT + i] = fm->E[i];
    rlo[m] = rhi[m] = fm->e;
    m++;
  }
  for (int r = 0; r < nrows; r++) {
    /* row . f = rhs  ->  (row F) t = rhs - row . f0 */
    double b = rhs_f[r];
    for (int c = 0; c < 3; c++) b -= rows_f[r][c] * fm->f0[c];
    for (int i = 0; i < fm->nt; i++) {
      double s = 0;
      for (int c = 0; c < 3; c++) s += rows_f[r][c] * fm->F[c][i];
      A[m * FC_NT + i] = s;
    }
    rlo[m] = rhi[m] = b;
    m++;
  }
  fc_lp lp = {FC_NT, m, c_t, A, rlo, rhi, fm->tlo, fm->thi, maximize};
  double x[FC_NT];
  int s = fc_lp_solve(&lp, x, obj);
  if (s == FC_LP_OPTIMAL) memcpy(t, x, sizeof x);
  return s == FC_LP_OPTIMAL ? 0 : s == FC_LP_INFEASIBLE ? 1 : -1;
}

int fc_forces_fmap_support(const fc_fmap *fm, const double d[3], double *val, double t[FC_NT]) {
  double c[FC_NT] = {0};
  for (int i = 0; i < fm->nt; i++) c[i] = d[0] * fm->F[0][i] + d[1] * fm->F[1][i] + d[2] * fm->F[2][i];
  double obj;
  int s = lp_over_box(fm, c, 0, NULL, NULL, 1, &obj, t);
  if (s == 0) *val = obj + d[0] * fm->f0[0] + d[1] * fm->f0[1] + d[2] * fm->f0[2];
  return s;
}

static void orthonormal_pair(const double d[3], double u1[3], double u2[3]) {
  double a[3] = {1, 0, 0};
  if (fabs(d[0]) > 0.6) {
    a[0] = 0;
    a[1] = 1;
  }
  double s = a[0] * d[0] + a[1] * d[1] + a[2] * d[2];
  for (int c = 0; c < 3; c++) u1[c] = a[c] - s * d[c];
  double n = sqrt(u1[0] * u1[0] + u1[1] * u1[1] + u1[2] * u1[2]);
  for (int c = 0; c < 3; c++) u1[c] /= n;
  u2[0] = d[1] * u1[2] - d[2] * u1[1];
  u2[1] = d[2] * u1[0] - d[0] * u1[2];
  u2[2] = d[0] * u1[1] - d[1] * u1[0];
}

int fc_forces_fmap_strict(const fc_fmap *fm, const double d[3], double *val, double t[FC_NT]) {
  double u[2][3], rhs[2] = {0, 0};
  orthonormal_pair(d, u[0], u[1]);
  double c[FC_NT] = {0};
  for (int i = 0; i < fm->nt; i++) c[i] = d[0] * fm->F[0][i] + d[1] * fm->F[1][i] + d[2] * fm->F[2][i];
  double obj;
  int s = lp_over_box(fm, c, 2, (const double(*)[3])u, rhs, 1, &obj, t);
  if (s != 0) return s;
  *val = obj + d[0] * fm->f0[0] + d[1] * fm->f0[1] + d[2] * fm->f0[2];
  /* the line meets the set only at or behind zero, or below the 1 mN floor tension's own forces:
     no force in that direction */
  if (*val <= 1e-3) return 1;
  return 0;
}

int fc_forces_fmap_min_effort(const fc_fmap *fm, const double target[3], const double fmax[FC_NT], int which,
                              double *val, double t[FC_NT]) {
  static const double I3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  if (which == 0) {
    double c[FC_NT] = {0};
    for (int i = 0; i < fm->nt; i++) c[i] = 1 / fmax[i];
    return lp_over_box(fm, c, 3, I3, target, 0, val, t);
  }
  /* minimise s with t_i / Fmax_i <= s: variables (t, s) */
  const int n = FC_NT + 1;
  double A[(FC_NT + 4) * (FC_NT + 1)], rlo[FC_NT + 4], rhi[FC_NT + 4], c[FC_NT + 1] = {0}, xlo[FC_NT + 1] = {0},
                                                                                 xhi[FC_NT + 1] = {0}, x[FC_NT + 1];
  int m = 0;
  for (int i = 0; i < fm->nt; i++) {
    xlo[i] = fm->tlo[i];
    xhi[i] = fm->thi[i];
  }
  xlo[FC_NT] = 0;
  xhi[FC_NT] = 1e6;
  c[FC_NT] = 1;
  memset(A, 0, sizeof A);
  if (fm->nE) {
    for (int i = 0; i < fm->nt; i++) A[m * n + i] = fm->E[i];
    rlo[m] = rhi[m] = fm->e;
    m++;
  }
  for (int r = 0; r < 3; r++) {
    for (int i = 0; i < fm->nt; i++) A[m * n + i] = fm->F[r][i];
    rlo[m] = rhi[m] = target[r] - fm->f0[r];
    m++;
  }
  for (int i = 0; i < fm->nt; i++) {
    A[m * n + i] = 1 / fmax[i];
    A[m * n + FC_NT] = -1;
    rlo[m] = -1e30;
    rhi[m] = 0;
    m++;
  }
  fc_lp lp = {n, m, c, A, rlo, rhi, xlo, xhi, 0};
  int s = fc_lp_solve(&lp, x, val);
  if (s == FC_LP_OPTIMAL) {
    memcpy(t, x, sizeof(double) * FC_NT);
    /* the minimum leaves the other tensions free below it: of those, the least sum t/Fmax (the
       largest ratio held within 1e-9 of its minimum) */
    double x2[FC_NT + 1], v2;
    xhi[FC_NT] = *val * (1 + 1e-9) + 1e-12;
    c[FC_NT] = 0;
    for (int i = 0; i < fm->nt; i++) c[i] = 1 / fmax[i];
    if (fc_lp_solve(&lp, x2, &v2) == FC_LP_OPTIMAL) memcpy(t, x2, sizeof(double) * FC_NT);
  }
  return s == FC_LP_OPTIMAL ? 0 : s == FC_LP_INFEASIBLE ? 1 : -1;
}

int fc_forces_directions(double (*d)[3], int n_fib) {
  int n = 0;
  for (int a = -1; a <= 1; a++)
    for (int b = -1; b <= 1; b++)
      for (int c = -1; c <= 1; c++) {
        if (!a && !b && !c) continue;
        double s = sqrt((double)(a * a + b * b + c * c));
        d[n][0] = a / s;
        d[n][1] = b / s;
        d[n][2] = c / s;
        n++;
      }
  const double ga = M_PI * (3 - sqrt(5.0));
  for (int i = 0; i < n_fib; i++) {
    double z = 1 - 2 * (i + 0.5) / n_fib, r = sqrt(1 - z * z);
    d[n][0] = r * cos(ga * i);
    d[n][1] = r * sin(ga * i);
    d[n][2] = z;
    n++;
  }
  return n;
}

/* ------------------------------------------------------------------ the analysis */

static int finish_set(fc_fset *s, const double R[9], char *err, size_t errsz) {
  fc_forces_summary *sm = &s->sum;
  for (int k = 0; k < 6; k++) {
    double d[3], e[3] = {0, 0, 0};
    fc_kin_strict_direction(R, k, d);
    /* 1: no force strictly along d (the line meets the set nowhere past 1 mN), a result; an LP
       that fails is an error, never reported as that */
    const int rc = fc_forces_fmap_strict(&s->map, d, &sm->strict[k], sm->strict_t[k]);
    if (rc < 0) {
      snprintf(err, errsz, "the LP of the %s strict maximum failed", fc_kin_strict_name[k]);
      return -1;
    }
    sm->strict_ok[k] = rc == 0;
    e[k / 2] = k % 2 ? -1 : 1;
    sm->support_ok[k] = fc_forces_fmap_support(&s->map, e, &sm->support[k], sm->support_t[k]) == 0;
  }
  s->nverts = fc_forces_fmap_vertices(&s->map, &s->verts, &s->vtens);
  if (s->nverts < 0) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  if (s->nverts == 0) {
    memset(&s->hull, 0, sizeof s->hull);
    s->hull.dim = -1;
    return 0;
  }                     /* empty: no tension satisfies the equality */
  if (s->map.nE == 0) { /* a zonotope (its vertices the box's corners in mask order): from its generators */
    double g[FC_NT][3];
    for (int i = 0; i < s->map.nt; i++)
      for (int c = 0; c < 3; c++) g[i][c] = s->map.F[c][i] * (s->map.thi[i] - s->map.tlo[i]);
    return fc_zonotope3(s->verts, s->map.nt, (const double(*)[3])g, &s->hull, err, errsz);
  }
  return fc_hull3(s->verts, s->nverts, &s->hull, err, errsz);
}

/* the whole static set exact: its maxima along the 26 axis and diagonal directions, a Fibonacci
   sphere of 100, the base axes and the strict directions, each the best over the slack patterns;
   then, until no facet of their hull has a support point beyond it, the maxima along every
   facet's outward normal (so the hull is the set's convex hull, not an inner approximation);
   every support point checked against the network re-solved with its tensions */
#define EXACT_MAXPTS 2000
/* directions and their maxima (fc_static_max_dirs' outputs), room for cap of them */
typedef struct {
  int cap;
  double (*dir)[3], *off, *v, (*t)[FC_NT], (*f)[3];
  unsigned *pat;
  int *st;
} dmax_t;
static void dmax_free(dmax_t *D) {
  free(D->dir);
  free(D->off);
  free(D->v);
  free(D->t);
  free(D->f);
  free(D->pat);
  free(D->st);
  memset(D, 0, sizeof *D);
}
static int dmax_resize(dmax_t *D, int cap) {
  void *p[7] = {realloc(D->dir, sizeof(double[3]) * (size_t)cap), NULL, NULL, NULL, NULL, NULL, NULL};
  if (p[0]) D->dir = p[0];
  if ((p[1] = realloc(D->off, sizeof(double) * (size_t)cap))) D->off = p[1];
  if ((p[2] = realloc(D->v, sizeof(double) * (size_t)cap))) D->v = p[2];
  if ((p[3] = realloc(D->t, sizeof(double[FC_NT]) * (size_t)cap))) D->t = p[3];
  if ((p[4] = realloc(D->f, sizeof(double[3]) * (size_t)cap))) D->f = p[4];
  if ((p[5] = realloc(D->pat, sizeof(unsigned) * (size_t)cap))) D->pat = p[5];
  if ((p[6] = realloc(D->st, sizeof(int) * (size_t)cap))) D->st = p[6];
  for (int i = 0; i < 7; i++)
    if (!p[i]) return -1;
  D->cap = cap;
  return 0;
}
static int dmax_alloc(dmax_t *D, int cap) {
  memset(D, 0, sizeof *D);
  return dmax_resize(D, cap);
}
static int dmax_grow(dmax_t *D) { return dmax_resize(D, 2 * D->cap); }
static int exact_set(const fc_model *m, const fc_forces_opts *o, fc_forces *r, char *err, size_t errsz) {
  static const int NFIB = 100;
  double(*dirs)[3] = malloc(sizeof(double[3]) * (26 + 100 + 12));
  fc_fset *es = &r->stat_exact;
  memset(es, 0, sizeof *es);
  int nd = dirs ? fc_forces_directions(dirs, NFIB) : 0;
  es->verts = malloc(sizeof(double) * 3 * EXACT_MAXPTS);
  es->vtens = malloc(sizeof(double) * FC_NT * EXACT_MAXPTS);
  r->exact_vpat = malloc(sizeof(unsigned) * EXACT_MAXPTS);
  if (!dirs || !es->verts || !es->vtens || !r->exact_vpat) {
    free(dirs);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  for (int a = 0; a < 6; a++) {
    memset(dirs[nd + a], 0, sizeof dirs[0]);
    dirs[nd + a][a / 2] = a % 2 ? -1 : 1;
  }
  for (int a = 0; a < 6; a++) fc_kin_strict_direction(r->R, a, dirs[nd + 6 + a]);
  const int ntot = nd + 12;
  r->exact_ndir = ntot;
  int n = 0;
  /* the maxima along every direction, each pattern's LP kept across them (fc_static_max_dirs) */
  dmax_t D;
  if (dmax_alloc(&D, EXACT_MAXPTS * 2)) {
    dmax_free(&D);
    free(dirs);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  if (fc_static_max_dirs(m, &r->ss, ntot, (const double(*)[3])dirs, D.v, D.t, D.pat, D.f, D.st)) {
    dmax_free(&D);
    free(dirs);
    snprintf(err, errsz, "an LP of the exact static set failed");
    return -1;
  }
  for (int k = 0; k < ntot; k++) {
    const int st = D.st[k];
    if (k >= nd && k < nd + 6) {
      es->sum.support_ok[k - nd] = st == 0;
      if (st == 0) {
        es->sum.support[k - nd] = D.v[k];
        memcpy(es->sum.support_t[k - nd], D.t[k], sizeof D.t[k]);
      }
    }
    if (st) continue;
    memcpy(es->verts + 3 * n, D.f[k], sizeof D.f[k]);
    memcpy(es->vtens + FC_NT * n, D.t[k], sizeof D.t[k]);
    r->exact_vpat[n] = D.pat[k];
    n++;
  }
  free(dirs);
  /* facet refinement: a facet whose outward normal has a support point beyond it by more than
     1e-7 of the set's size gains that point */
  double scale = 0;
  for (int i = 0; i < 3 * n; i++) scale = fmax(scale, fabs(es->verts[i]));
  /* facets that survive a round were checked already: their normals are remembered */
  double(*seen)[4] = malloc(sizeof(double[4]) * 4 * EXACT_MAXPTS);
  int nseen = 0;
  if (!seen) {
    dmax_free(&D);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  for (int round = 0; round < 30 && n >= 4; round++) {
    fc_hull h;
    if (fc_hull3(es->verts, n, &h, err, errsz)) {
      free(seen);
      dmax_free(&D);
      return -1;
    }
    if (h.dim < 3) {
      fc_hull_free(&h);
      break;
    }
    /* the round's new facet normals (a facet split into triangles once), then their maxima at once */
    int nc = 0;
    for (int fi = 0; fi < h.nf; fi++) {
      const double *a = h.v + 3 * h.f[3 * fi], *b = h.v + 3 * h.f[3 * fi + 1], *c = h.v + 3 * h.f[3 * fi + 2];
      double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      double nn[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      double len = sqrt(nn[0] * nn[0] + nn[1] * nn[1] + nn[2] * nn[2]);
      if (!(len > 0)) continue;
      for (int k = 0; k < 3; k++) nn[k] /= len;
      double off = nn[0] * a[0] + nn[1] * a[1] + nn[2] * a[2];
      int known = 0;
      for (int k = 0; k < nseen && !known; k++)
        known = fabs(seen[k][0] - nn[0]) < 1e-12 && fabs(seen[k][1] - nn[1]) < 1e-12 &&
                fabs(seen[k][2] - nn[2]) < 1e-12 && fabs(seen[k][3] - off) < 1e-9 * (1 + scale);
      if (known) continue;
      if (nseen < 4 * EXACT_MAXPTS) {
        memcpy(seen[nseen], nn, sizeof nn);
        seen[nseen++][3] = off;
      }
      if (nc == D.cap && dmax_grow(&D)) {
        free(seen);
        fc_hull_free(&h);
        dmax_free(&D);
        snprintf(err, errsz, "out of memory");
        return -1;
      }
      memcpy(D.dir[nc], nn, sizeof nn);
      D.off[nc++] = off;
    }
    fc_hull_free(&h);
    if (fc_static_max_dirs(m, &r->ss, nc, (const double(*)[3])D.dir, D.v, D.t, D.pat, D.f, D.st)) {
      free(seen);
      dmax_free(&D);
      snprintf(err, errsz, "an LP of the exact static set failed");
      return -1;
    }
    int added = 0;
    for (int k = 0; k < nc && n < EXACT_MAXPTS; k++) {
      if (D.st[k] || D.v[k] <= D.off[k] + 1e-7 * scale) continue;
      memcpy(es->verts + 3 * n, D.f[k], sizeof D.f[k]);
      memcpy(es->vtens + FC_NT * n, D.t[k], sizeof D.t[k]);
      r->exact_vpat[n] = D.pat[k];
      n++;
      added++;
      r->exact_ndir++;
    }
    if (!added) break;
  }
  free(seen);
  dmax_free(&D);
  for (int k = 0; k < 6; k++) {
    es->sum.strict_ok[k] = r->exact_ok[k];
    es->sum.strict[k] = r->exact[k];
    memcpy(es->sum.strict_t[k], r->exact_t[k], sizeof r->exact_t[k]);
  }
  es->nverts = n;
  es->map.nt = m->nt;
  memcpy(es->map.tlo, o->tlo, sizeof es->map.tlo);
  memcpy(es->map.thi, o->thi, sizeof es->map.thi);
  /* the network re-solved (locked) with each support point's tensions: J^T f must equal its
     torque plus the passive torques */
  double P[3][FC_NJ];
  pinv_J(r->J, P);
  for (int v = 0; v < n; v++) {
    double tau[FC_NJ];
    if (fc_forces_locked_torque(m, o->q, es->vtens + FC_NT * v, tau)) {
      es->check_dev = INFINITY;
      continue;
    }
    double fr[3] = {0, 0, 0}, dev = 0;
    for (int j = 0; j < FC_NJ; j++) tau[j] += r->ss.tau_extra[j];
    for (int c = 0; c < 3; c++)
      for (int j = 0; j < FC_NJ; j++) fr[c] += P[c][j] * tau[j];
    for (int c = 0; c < 3; c++) dev += (fr[c] - es->verts[3 * v + c]) * (fr[c] - es->verts[3 * v + c]);
    if (sqrt(dev) > es->check_dev) es->check_dev = sqrt(dev);
  }
  r->have_exact_set = 1;
  if (n == 0) {
    es->hull.dim = -1;
    return 0;
  }
  return fc_hull3(es->verts, n, &es->hull, err, errsz);
}

const fc_fset *fc_forces_static_shown(const fc_forces *r) { return r->have_exact_set ? &r->stat_exact : &r->stat; }

int fc_forces_static_exists(const fc_model *m, const double q[FC_NJ]) {
  fc_kin k;
  double P[3][FC_NJ];
  fc_kin_eval(m, q, &k);
  return pinv_J(k.J, P) == 0;
}

int fc_forces_static_support(const fc_model *m, const fc_forces *r, const double d[3], double *val, double t[FC_NT],
                             long *pattern) {
  if (pattern) *pattern = -1;
  if (!r->have_exact_set) return fc_forces_fmap_support(&r->stat.map, d, val, t);
  unsigned p = 0;
  int st = fc_static_max(m, &r->ss, d, 0, val, t, &p, NULL);
  if (st == 0 && pattern) *pattern = (long)p;
  return st;
}

int fc_forces_static_min_effort(const fc_model *m, const fc_forces *r, const double target[3], int which, double *val,
                                double t[FC_NT]) {
  if (!r->have_exact_set) return fc_forces_fmap_min_effort(&r->stat.map, target, m->fmax, which, val, t);
  return fc_static_min_effort(m, &r->ss, target, which, val, t, NULL);
}

int fc_forces_torque_map(const fc_model *m, const double q[FC_NJ], double t_lin, int passive, fc_tmap *tm, char *err,
                         size_t errsz) {
  memset(tm, 0, sizeof *tm); /* the columns past the model's tendons stay zero */
  memcpy(tm->q, q, sizeof tm->q);
  fc_kin k;
  fc_kin_eval(m, q, &k);
  memcpy(tm->J, k.J, sizeof tm->J);
  memcpy(tm->R, k.R, sizeof tm->R);
  double t0[FC_NT] = {0}, tau0[FC_NJ];
  for (int i = 0; i < m->nt; i++) {
    t0[i] = t_lin;
    tm->tlo[i] = m->fmin;
    tm->thi[i] = m->fmax[i];
  }
  if (fc_forces_locked_torque(m, q, t0, tau0)) {
    snprintf(err, errsz, "the locked network did not converge at the linearisation point");
    return -1;
  }
  for (int i = 0; i < m->nt; i++) {
    double t1[FC_NT], tau1[FC_NJ], h = 1e-3 * t_lin;
    memcpy(t1, t0, sizeof t1);
    t1[i] += h;
    /* a tendon whose tension cannot rise alone (a lumbrical that draws its force from the FDP
       tendon, at equal tensions) is differenced backward */
    if (fc_forces_locked_torque(m, q, t1, tau1)) {
      t1[i] = t0[i] - h;
      h = -h;
      if (fc_forces_locked_torque(m, q, t1, tau1)) {
        snprintf(err, errsz, "the locked network did not converge");
        return -1;
      }
    }
    for (int j = 0; j < FC_NJ; j++) tm->M[j][i] = (tau1[j] - tau0[j]) / h;
  }
  for (int j = 0; j < FC_NJ; j++) {
    double s = tau0[j];
    for (int i = 0; i < m->nt; i++) s -= tm->M[j][i] * t0[i];
    tm->tau_off[j] = s + (passive ? fc_joint_passive_torque(m, j, q[j]) : 0);
  }
  return 0;
}

/* the torque map into the analysis (computed even where the static set is undefined) */
static int torque_map(const fc_model *m, const fc_forces_opts *o, fc_forces *r, char *err, size_t errsz) {
  fc_tmap tm;
  if (fc_forces_torque_map(m, o->q, o->t_lin, o->passive, &tm, err, errsz)) return -1;
  memcpy(r->M, tm.M, sizeof r->M);
  memcpy(r->tau_off, tm.tau_off, sizeof r->tau_off);
  return 0;
}

/* the static set: J^T f = M t + tau_off, f = P tau on the range of J^T, one equality on t */
static int static_set(const fc_model *m, const fc_forces_opts *o, fc_forces *r, char *err, size_t errsz) {
  const double *tau_off = r->tau_off;
  double n[FC_NJ], P[3][FC_NJ];
  null_of_J(r->J, n);
  pinv_J(r->J, P);
  fc_fmap *sm = &r->stat.map;
  sm->nt = m->nt;
  memcpy(sm->tlo, o->tlo, sizeof sm->tlo);
  memcpy(sm->thi, o->thi, sizeof sm->thi);
  sm->nE = 1;
  sm->e = 0;
  for (int j = 0; j < FC_NJ; j++) sm->e -= n[j] * tau_off[j];
  for (int i = 0; i < m->nt; i++) {
    double s = 0;
    for (int j = 0; j < FC_NJ; j++) s += n[j] * r->M[j][i];
    sm->E[i] = s;
    for (int c = 0; c < 3; c++) {
      double u = 0;
      for (int j = 0; j < FC_NJ; j++) u += P[c][j] * r->M[j][i];
      sm->F[c][i] = u;
    }
  }
  for (int c = 0; c < 3; c++) {
    double u = 0;
    for (int j = 0; j < FC_NJ; j++) u += P[c][j] * tau_off[j];
    sm->f0[c] = u;
  }
  if (finish_set(&r->stat, r->R, err, errsz)) return -1;
  // the network at every static vertex against the linear map (slack changes the sharing)
  for (int v = 0; v < r->stat.nverts; v++) {
    double tau[FC_NJ];
    if (fc_forces_locked_torque(m, o->q, r->stat.vtens + FC_NT * v, tau)) continue;
    double dev = 0;
    for (int j = 0; j < FC_NJ; j++) {
      double lin = tau_off[j] - (o->passive ? fc_joint_passive_torque(m, j, o->q[j]) : 0);
      for (int i = 0; i < m->nt; i++) lin += r->M[j][i] * r->stat.vtens[FC_NT * v + i];
      dev += (tau[j] - lin) * (tau[j] - lin);
    }
    /* as a force: the torque error through the pseudo-inverse's scale (N per N mm) */
    double pn = 0;
    for (int c = 0; c < 3; c++)
      for (int j = 0; j < FC_NJ; j++) pn += P[c][j] * P[c][j];
    dev = sqrt(dev) * sqrt(pn);
    if (dev > r->stat.check_dev) r->stat.check_dev = dev;
  }

  return 0;
}

/* the passive joint torques at the posture when asked (else none) */
static void passive_tau(const fc_model *m, const fc_forces_opts *o, double tau_p[FC_NJ]) {
  for (int j = 0; j < FC_NJ; j++) tau_p[j] = o->passive ? fc_joint_passive_torque(m, j, o->q[j]) : 0;
}

double fc_forces_ab_tol(const fc_model *m, const fc_forces_opts *o) {
  if (o->ab_mode == 1) return INFINITY;
  if (o->ab_mode == 2) return m->kj[FC_AB] * o->ab_deg * M_PI / 180;
  return 0;
}

int fc_forces_ab_parse(const char *s, fc_forces_opts *o) {
  if (!strcmp(s, "free")) {
    o->ab_mode = 0;
    return 0;
  }
  if (!strcmp(s, "held")) {
    o->ab_mode = 1;
    return 0;
  }
  if (!strncmp(s, "tol:", 4)) {
    char *e;
    double d = fc_ini_strtod(s + 4, &e);
    if (e == s + 4 || *e || !(d > 0 && d <= 40)) return -1;
    o->ab_mode = 2;
    o->ab_deg = d;
    return 0;
  }
  return -1;
}

/* 1 where a force along d loads the MCP ab-ad joint alone (J^T d zero at the flexion joints: a
   radial or ulnar force at ab 0, the flexion axes being parallel to it) */
static int ab_only_line(const double J[3][FC_NJ], const double d[3]) {
  double need[FC_NJ];
  for (int j = 0; j < FC_NJ; j++) {
    need[j] = 0;
    for (int c = 0; c < 3; c++) need[j] += J[c][j] * d[c];
  }
  return fabs(need[FC_MCP]) + fabs(need[FC_PIP]) + fabs(need[FC_DIP]) < 1e-9 * (1 + fabs(need[FC_AB]));
}

/* why no force exists strictly along d (k a strict direction) at the posture: the joint whose
   moment balance no tension of the box can meet (the moment a force along d needs there has a
   sign no available tendon combination reaches), or the ab-ad balance alone (feasible with the
   ab-ad joint held). ss: the pattern search, made without the torque balance. */
static void strict_why(const fc_model *m, const fc_forces *r, const fc_static_set *ss, const double d[3], double ab_tol,
                       char *why, size_t n) {
  static const char *const jname[FC_NJ] = {"MCP ab-ad", "MCP flexion", "PIP", "DIP"};
  const fc_forces_opts *o = &r->opt;
  double need[FC_NJ];
  for (int j = 0; j < FC_NJ; j++) {
    need[j] = 0;
    for (int c = 0; c < 3; c++) need[j] += r->J[c][j] * d[c];
  }
  size_t k = 0;
  why[0] = 0;
  const int ab_only = ab_only_line(r->J, d);
  if (ab_only && ab_tol > 0 && !isfinite(ab_tol)) {
    snprintf(why, n,
             "unbounded: a force along this line loads the MCP ab-ad joint alone, which the brace holds, so the "
             "tendons do not limit it");
    return;
  }
  for (int j = 0; j < FC_NJ && k < n; j++) {
    if (j == FC_AB && ab_tol > 0) continue;
    if (fabs(need[j]) < 1e-9) continue;
    const double sg = need[j] > 0 ? 1 : -1;
    double cap = sg * r->tau_off[j];
    for (int i = 0; i < m->nt; i++) cap += fmax(sg * r->M[j][i] * o->tlo[i], sg * r->M[j][i] * o->thi[i]);
    if (cap <= 1e-6 * (1 + fabs(r->tau_off[j])))
      k +=
          (size_t)snprintf(why + k, n - k,
                           "%sno available tendon can make the %s %s moment a force this way needs (the most the box "
                           "gives that way is %.3g N mm)",
                           k ? "; " : "", jname[j],
                           j == FC_AB ? (sg > 0 ? "abduction" : "adduction") : (sg > 0 ? "flexion" : "extension"), cap);
  }
  if (k) return;
  if (ab_only) {
    snprintf(why, n,
             "a force along this line needs an MCP ab-ad moment from the tendons while their MCP flexion, PIP and DIP "
             "moments all vanish: no tension of the box does both");
    return;
  }
  if (!(ab_tol > 0) && isfinite(ab_tol)) {
    fc_static_goal g;
    memset(&g, 0, sizeof g);
    g.d = d;
    g.strict = 1;
    g.ab_tol = INFINITY;
    double v, t[FC_NT];
    if (fc_static_solve(m, ss, &g, &v, t, NULL, NULL, NULL) == 0) {
      double ab = r->tau_off[FC_AB];
      for (int i = 0; i < m->nt; i++) ab += r->M[FC_AB][i] * t[i];
      snprintf(why, n,
               "the MCP ab-ad balance fails: the tendons that push this way leave an %s moment (%.3g N mm at the best "
               "held answer) that no available tendon "
               "balances; with the ab-ad joint held (`--ab held`, a brace or the frame takes it) the finger pushes "
               "%.4g N this way",
               ab > 0 ? "abduction" : "adduction", fabs(ab), v);
      return;
    }
  }
  snprintf(why, n,
           "every joint's moment can be met alone, but no tension of the box meets all of them with the force along "
           "this line%s",
           ab_tol > 0 ? "" : " (nor with the ab-ad joint held)");
}

int fc_forces_exact_strict(const fc_model *m, const fc_forces_opts *o_in, int k, double *val) {
  fc_forces_opts oo = *o_in;
  for (int t = m->nt; t < FC_NT; t++) oo.tlo[t] = oo.thi[t] = 0;
  fc_kin kin;
  fc_kin_eval(m, oo.q, &kin);
  double P[3][FC_NJ], d[3], t[FC_NT];
  if (pinv_J(kin.J, P) != 0) return -2; /* no static set: a straight finger */
  /* one direction: the branch and bound, not the whole pattern search (the same maximum) */
  double tau_p[FC_NJ];
  passive_tau(m, &oo, tau_p);
  fc_kin_strict_direction(kin.R, k, d);
  fc_static_goal g;
  memset(&g, 0, sizeof g);
  g.d = d;
  g.strict = 1;
  g.ab_tol = fc_forces_ab_tol(m, &oo);
  return fc_static_best(m, oo.q, oo.tlo, oo.thi, tau_p, &g, val, t, NULL, NULL, NULL, NULL);
}

/* sr, every slack pattern the box reaches whatever the torque balance, searched the first time it
   is needed: 0, or -1 with both sets freed and the message */
static int sr_ready(const fc_model *m, const fc_forces_opts *o, const double tau_p[FC_NJ], fc_static_set *ss,
                    fc_static_set *sr, int *have, char *err, size_t errsz) {
  if (*have) return 0;
  if (fc_static_prepare_tau(m, o->q, o->tlo, o->thi, tau_p, 1, sr)) {
    fc_static_free(ss);
    fc_static_free(sr);
    snprintf(err, errsz, "the slack-pattern search of the static set failed");
    return -1;
  }
  *have = 1;
  return 0;
}

/* the compliant set: the tangent of the full contact steady state at t0 (uniform t_lin), through
   the tare */
static int compliant_set(const fc_model *m, const fc_forces_opts *o, fc_forces *r, const double t0[FC_NT], char *err,
                         size_t errsz) {
  double f0[3], fp[3], fm_[3];
  if (fc_forces_contact_state(m, o, t0, &r->lin_state)) {
    snprintf(err, errsz, "the contact steady state did not converge at the linearisation point");
    return -1;
  }
  memcpy(f0, r->lin_state.ft_base, sizeof f0);
  memcpy(r->q_reached, r->lin_state.v, sizeof r->q_reached);
  fc_fmap *cm = &r->compliant.map;
  cm->nt = m->nt;
  memcpy(cm->tlo, o->tlo, sizeof cm->tlo);
  memcpy(cm->thi, o->thi, sizeof cm->thi);
  cm->nE = 0;
  double G2[3][FC_NT];
  for (int pass = 0; pass < 2; pass++) {
    double h = (pass ? 1e-2 : 1e-3) * o->t_lin;
    for (int i = 0; i < m->nt; i++) {
      double t1[FC_NT];
      memcpy(t1, t0, sizeof t1);
      t1[i] = t0[i] + h;
      int bp = contact_force(m, o, t1, fp, NULL) != 0;
      t1[i] = t0[i] - h;
      int bm = contact_force(m, o, t1, fm_, NULL) != 0;
      /* one side only where the other has no steady state (a lumbrical drawing its force from
         FDP cannot exceed it): a one-sided difference */
      if (bp && bm) {
        snprintf(err, errsz, "the contact steady state did not converge");
        return -1;
      }
      double hs = 2 * h;
      if (bp) {
        memcpy(fp, f0, sizeof fp);
        hs = h;
      }
      if (bm) {
        memcpy(fm_, f0, sizeof fm_);
        hs = h;
      }
      for (int c = 0; c < 3; c++) (pass ? G2 : cm->F)[c][i] = (fp[c] - fm_[c]) / hs;
    }
  }
  for (int c = 0; c < 3; c++)
    for (int i = 0; i < m->nt; i++)
      if (fabs(G2[c][i] - cm->F[c][i]) > r->lin_step_check) r->lin_step_check = fabs(G2[c][i] - cm->F[c][i]);
  /* the tangent of the tared force: f(t) = f_tared(t0) + G (t - t0) */
  for (int c = 0; c < 3; c++) {
    double s = f0[c];
    for (int i = 0; i < m->nt; i++) s -= cm->F[c][i] * t0[i];
    cm->f0[c] = s;
  }
  return finish_set(&r->compliant, r->R, err, errsz);
}

int fc_forces_run(const fc_model *m, const fc_forces_opts *o_in, fc_forces *r, char *err, size_t errsz) {
  memset(r, 0, sizeof *r);
  fc_forces_opts oo = *o_in;
  for (int t = m->nt; t < FC_NT; t++) oo.tlo[t] = oo.thi[t] = 0; /* no tendon past the model's */
  const fc_forces_opts *o = &oo;
  r->opt = *o;
  fc_kin k;
  fc_kin_eval(m, o->q, &k);
  memcpy(r->J, k.J, sizeof r->J);
  memcpy(r->R, k.R, sizeof r->R);
  double t0[FC_NT] = {0};
  /* the linearisation point is uniform t_lin whatever the bounds: the maps are the finger's at
     this posture, the bounds only the box they are applied to (so a smaller box, a removed
     tendon, can never give a larger set) */
  for (int i = 0; i < m->nt; i++) t0[i] = o->t_lin;

  r->stat_undefined = !o->compliant_only && !fc_forces_static_exists(m, o->q);
  if (r->stat_undefined) r->stat.hull.dim = -1;
  const int want_exact = !o->compliant_only && !r->stat_undefined && !o->no_exact;
  const int want_compliant = !(o->static_only && o->linear_only);
  double tau_p[FC_NJ];
  passive_tau(m, o, tau_p);
  const double abt = want_exact ? fc_forces_ab_tol(m, o) : 0;
  /* independent parts: the torque map's static set, the compliant set, the slack-pattern search
     and, the search done, the six exact strict maxima in two parts. With threads > 1 they run on
     two threads (the linear sets beside the search, then one part each); each part is the same
     computation whatever the threads, so that the results are too. The messages are taken in the
     sequential order: the torque map's, the search's, then the compliant set's. */
  fc_static_set ss, sr; /* sr: every pattern the box reaches, whatever the torque balance */
  memset(&ss, 0, sizeof ss);
  memset(&sr, 0, sizeof sr);
  double sv[6], stt[6][FC_NT];
  unsigned spat[6];
  int sst[6], rc_lin = 0, rc_cmp = 0, rc_ss = 0, rc_h[2] = {0, 0}, lps_h[2] = {0, 0};
  char err_lin[512] = "", err_cmp[512] = "";
  const int nth = o->threads > 1 && !o->compliant_only + want_compliant + want_exact > 1 ? 2 : 1;
#pragma omp parallel num_threads(nth) if (nth > 1)
  {
#pragma omp single
    {
#pragma omp task
      if (!o->compliant_only) {
        rc_lin = torque_map(m, o, r, err_lin, sizeof err_lin);
        if (!rc_lin && !r->stat_undefined) rc_lin = static_set(m, o, r, err_lin, sizeof err_lin);
      }
#pragma omp task
      if (want_compliant) rc_cmp = compliant_set(m, o, r, t0, err_cmp, sizeof err_cmp);
      if (want_exact) {
        /* the ab-ad balance exact: the six maxima from the search's own patterns, each on its small
           LP (fc_static_strict_part); relaxed, over sr below */
        rc_ss = fc_static_prepare_tau(m, o->q, o->tlo, o->thi, tau_p, 0, &ss);
        if (!rc_ss && !(abt > 0)) {
#pragma omp task
          rc_h[1] = fc_static_strict_part(m, &ss, 1, sv, stt, spat, sst, &lps_h[1]);
          rc_h[0] = fc_static_strict_part(m, &ss, 0, sv, stt, spat, sst, &lps_h[0]);
        }
      }
#pragma omp taskwait
    }
    /* a thread of this team other than the caller's may end with it: its GLPK environment freed */
    if (nth > 1 && omp_get_thread_num() != 0) fc_lp_thread_release();
  }
  ss.lps_strict = lps_h[0] + lps_h[1];
  if (rc_lin) {
    fc_static_free(&ss);
    snprintf(err, errsz, "%s", err_lin);
    return -1;
  }
  if (want_exact) {
    if (rc_ss || rc_h[0] || rc_h[1]) {
      fc_static_free(&ss);
      snprintf(err, errsz,
               rc_ss ? "the slack-pattern search of the static set failed" : "an LP of the exact static set failed");
      return -1;
    }
    r->exact_npat = ss.npat;
    /* sr's search only where it is used: a relaxed ab-ad balance, or a direction to explain */
    int have_sr = 0;
    for (int k = 0; k < 6; k++) {
      if (abt > 0 && sr_ready(m, o, tau_p, &ss, &sr, &have_sr, err, errsz)) return -1;
      double d[3];
      unsigned pat = 0;
      fc_kin_strict_direction(r->R, k, d);
      fc_static_goal g;
      memset(&g, 0, sizeof g);
      g.d = d;
      g.strict = 1;
      g.ab_tol = abt;
      /* an ab-ad balance relaxed: over every pattern the box reaches */
      const fc_static_set *use = abt > 0 ? &sr : &ss;
      int st = abt > 0 ? fc_static_solve(m, use, &g, &r->exact[k], r->exact_t[k], NULL, NULL, &pat) : sst[k];
      if (!(abt > 0) && st == 0) {
        r->exact[k] = sv[k];
        memcpy(r->exact_t[k], stt[k], sizeof stt[k]);
        pat = spat[k];
      }
      if (st < 0) {
        fc_static_free(&ss);
        fc_static_free(&sr);
        snprintf(err, errsz, "an LP of the exact static set failed");
        return -1;
      }
      r->exact_ok[k] = st == 0;
      /* held: a line on the ab-ad joint alone is the brace's, not the finger's (the LP's bound is
         its cap) */
      if (st == 0 && !isfinite(abt) && ab_only_line(r->J, d)) {
        r->exact_ok[k] = 0;
        st = 1;
      }
      if (st == 0) fc_static_pattern_text(m, use, pat, r->exact_slack[k], sizeof r->exact_slack[k]);
      else {
        if (sr_ready(m, o, tau_p, &ss, &sr, &have_sr, err, errsz)) return -1;
        strict_why(m, r, &sr, d, abt, r->exact_why[k], sizeof r->exact_why[k]);
      }
    }
    fc_static_free(&sr);
    if (!o->linear_only || o->exact_static) {
      r->ss = ss;
      if (exact_set(m, o, r, err, errsz)) return -1;
    } else fc_static_free(&ss);
  }
  if (!want_compliant) {
    r->compliant.hull.dim = -1; /* not computed */
    return 0;
  }
  if (rc_cmp) {
    snprintf(err, errsz, "%s", err_cmp);
    return -1;
  }
  if (o->linear_only) return 0;
  const fc_fmap *cm = &r->compliant.map;
  // the full model at the corners and at Sobol samples of the box: the nonlinear set
  const int nc = r->compliant.nverts, ns = o->nsamples;
  double *tens = malloc(sizeof(double) * FC_NT * (size_t)(nc + ns));
  r->nl_forces = malloc(sizeof(double) * 3 * (size_t)(nc + ns));
  int *ok = calloc((size_t)(nc + ns), sizeof(int));
  if (!tens || !r->nl_forces || !ok) {
    free(tens);
    free(ok);
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  memcpy(tens, r->compliant.vtens, sizeof(double) * FC_NT * (size_t)nc);
  if (ns > 0) {
    double *u = malloc(sizeof(double) * FC_NT * (size_t)ns);
    if (!u) {
      free(tens);
      free(ok);
      snprintf(err, errsz, "out of memory");
      return -1;
    }
    fc_sample_sobol_points(ns, FC_NT, o->seed, u);
    for (int s = 0; s < ns; s++)
      for (int i = 0; i < m->nt; i++)
        tens[FC_NT * (nc + s) + i] = o->tlo[i] + u[FC_NT * s + i] * (o->thi[i] - o->tlo[i]);
    free(u);
  }
  const int ntot = nc + ns;
#pragma omp parallel for schedule(dynamic, 8) num_threads(o->threads > 0 ? o->threads : 1)
  for (int s = 0; s < ntot; s++) ok[s] = contact_force(m, o, tens + FC_NT * s, r->nl_forces + 3 * s, NULL) == 0;
  /* compact the converged ones; every sample must converge, or it is reported */
  int nok = 0, nbad = 0, first_bad = -1;
  for (int s = 0; s < ntot; s++) {
    if (!ok[s]) {
      if (first_bad < 0) first_bad = s;
      nbad++;
      continue;
    }
    if (s < nc) {
      double lin[3], dv = 0;
      fmap_eval(cm, tens + FC_NT * s, lin);
      for (int c = 0; c < 3; c++) dv += (lin[c] - r->nl_forces[3 * s + c]) * (lin[c] - r->nl_forces[3 * s + c]);
      if (sqrt(dv) > r->compliant.check_dev) r->compliant.check_dev = sqrt(dv);
    }
    memmove(r->nl_forces + 3 * nok, r->nl_forces + 3 * s, sizeof(double) * 3);
    nok++;
  }
  r->n_nonlinear = nok;
  if (nbad) {
    size_t k =
        (size_t)snprintf(err, errsz, "%d of %d full-model contact solves did not converge; the first at", nbad, ntot);
    for (int i = 0; i < m->nt && k < errsz; i++)
      k += (size_t)snprintf(err + k, errsz - k, " %s=weight:%g", m->tname[i], tens[FC_NT * first_bad + i]);
    for (int e = 0; e < m->ne && k < errsz; e++)
      if (m->el[e].origin) {
        const char *tn = m->tname[m->el[e].from.idx];
        k += (size_t)snprintf(
            err + k, errsz - k,
            " (%s's muscle originates on node %s of the network: a loading where it pulls harder than the tendon it "
            "arises from has no steady state; bound that tendon's minimum at least to %s's maximum with --bounds)",
            tn, m->node_name[m->el[e].origin - 1], tn);
        break;
      }
  }
  free(tens);
  free(ok);
  if (nbad) return -1;
  return fc_hull3(r->nl_forces, nok, &r->nonlinear, err, errsz);
}

void fc_forces_free(fc_forces *r) {
  fc_hull_free(&r->compliant.hull);
  fc_hull_free(&r->stat.hull);
  fc_hull_free(&r->stat_exact.hull);
  free(r->stat_exact.verts);
  free(r->stat_exact.vtens);
  free(r->exact_vpat);
  fc_static_free(&r->ss);
  fc_hull_free(&r->nonlinear);
  free(r->compliant.verts);
  free(r->compliant.vtens);
  free(r->stat.verts);
  free(r->stat.vtens);
  free(r->nl_forces);
  memset(r, 0, sizeof *r);
}
