/* fc_design.c: the exoskeleton design report (see fc_design.h). */
#include "fc_design.h"

#include <ctype.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_ini.h"
#include "fc_keys.h"
#include "fc_sets.h"
#include "fc_io.h"
#include "fc_lp.h"
#include "fc_plot.h"
#include "fc_posture.h"
#include "fc_render.h"

static const double DEG = M_PI / 180.0;

/* ------------------------------------------------------------------ the design file */

typedef struct {
  fc_ini ini;
  fc_design_in *d;
  const fc_model *m;
  int seen[FC_DES_MAXP];
} dl;

static int parse_forces(dl *L, int k, const char *val, char *msg, size_t n) {
  fc_design_in *d = L->d;
  char buf[512];
  snprintf(buf, sizeof buf, "%s", val);
  fc_kin kin;
  fc_kin_eval(L->m, d->q[k], &kin);
  d->nf[k] = 0;
  if (!strcmp(val, "none")) return 0; /* only held on the way (the path check) */
  for (char *tok = strtok(buf, "|"); tok; tok = strtok(NULL, "|")) {
    while (*tok == ' ') tok++;
    size_t l = strlen(tok);
    while (l && tok[l - 1] == ' ') tok[--l] = 0;
    if (d->nf[k] >= FC_DES_MAXF) {
      snprintf(msg, n, "at most %d forces per posture", FC_DES_MAXF);
      return -1;
    }
    double *f = d->f[k][d->nf[k]];
    char name[32], tail;
    double mag;
    if (fc_ini_nondecimal(tok)) {
      snprintf(msg, n, "'%s': a force's numbers are decimal (no hexadecimal, inf or nan)", tok);
      return -1;
    }
    if (sscanf(tok, "%31[a-z]:%lf%c", name, &mag, &tail) == 2) {
      int dir = -1;
      for (int s = 0; s < 6; s++)
        if (!strcmp(name, fc_kin_strict_name[s])) dir = s;
      if (dir < 0 || !(mag >= 0 && mag <= 1e4)) {
        snprintf(msg, n,
                 "'%s': expected DIRECTION:N with DIRECTION one of palmar dorsal radial ulnar distal proximal (the "
                 "distal phalanx's frame) and N in 0..10000",
                 tok);
        return -1;
      }
      double u[3];
      fc_kin_strict_direction(kin.R, dir, u);
      for (int c = 0; c < 3; c++) f[c] = mag * u[c];
    } else if (sscanf(tok, "%lf , %lf , %lf %c", &f[0], &f[1], &f[2], &tail) == 3 && fabs(f[0]) <= 1e4 &&
               fabs(f[1]) <= 1e4 && fabs(f[2]) <= 1e4) {
    } else {
      snprintf(msg, n,
               "'%s': expected DIRECTION:N (e.g. palmar:10) or FX,FY,FZ in N (base frame, each within +-10000); "
               "several separated by |",
               tok);
      return -1;
    }
    snprintf(d->fdesc[k][d->nf[k]], sizeof d->fdesc[k][0], "%.63s", tok);
    d->nf[k]++;
  }
  if (!d->nf[k]) {
    snprintf(msg, n, "no force given (none: the posture is only held)");
    return -1;
  }
  return 0;
}

static int triple(const char *v, double x[3], int allow_inf) {
  char a[3][32], tail;
  if (sscanf(v, " %31[^,] , %31[^,] , %31s %c", a[0], a[1], a[2], &tail) != 3) return -1;
  for (int i = 0; i < 3; i++) {
    if (allow_inf && (!strcmp(a[i], "none") || !strcmp(a[i], "inf"))) {
      x[i] = INFINITY;
      continue;
    }
    if (fc_ini_number(a[i], &x[i]) || x[i] < 0 || x[i] > 1e6) return -1;
  }
  return 0;
}

static int p_weights(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  return triple(v, ((fc_design_in *)o)->w, 0);
}
static int p_limits(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  return triple(v, ((fc_design_in *)o)->lim, 1);
}

#define D_(f) offsetof(fc_design_in, f)
#define DS_(f) D_(f), sizeof(((fc_design_in *)0)->f)
/* a design file's [design] keys */
const fc_key fc_design_keys[] = {
    {"name", NULL, FC_KEY_NAME, DS_(name), 0, 0, NULL, NULL, "design", NULL, "the output folder's name", 1, 0},
    {"model", NULL, FC_KEY_STR, DS_(model), 0, 0, NULL, NULL, "human", "a parameter set's name or file",
     "the parameter set", 1, 0},
    {"out", NULL, FC_KEY_STR, DS_(out), 0, 0, NULL, NULL, NULL, "a folder",
     "the output folder (default outputs/design/NAME)", 1, 0},
    {"weights", NULL, FC_KEY_CALL, 0, 0, 0, 0, NULL, p_weights, "1, 1, 1", "three weights of 0..1e6 (MCP, PIP, DIP)",
     "the weights of the assist torques' magnitudes in the least-effort objective", 1, 0},
    {"limit_Nmm", NULL, FC_KEY_CALL, 0, 0, 0, 0, NULL, p_limits, "none, none, none",
     "three torque limits of 0..1e6 N mm or none (MCP, PIP, DIP)", "the assist torques' limits", 1, 0},
    {"passive", NULL, FC_KEY_ONOFF, D_(passive), 0, 0, 0, NULL, NULL, "off", NULL,
     "the passive joint torques in the force LPs", 1, 0},
    {"ab", NULL, FC_KEY_CHOICE, D_(ab_held), 0, 0, 0, "free|held", NULL, "free",
     "free (the tendons balance ab-ad) or held (the exoskeleton's frame does)", "who balances the ab-ad joint", 1, 0},
    {"between", NULL, FC_KEY_INT, D_(between), 0, 0, 6, NULL, NULL, "3", "0..6 postures between consecutive ones",
     "postures checked on the way between consecutive ones", 1, 0},
    {"description", NULL, FC_KEY_IGNORE, 0, 0, 0, 0, NULL, NULL, NULL, "text", "what the design is for (not used)", 1,
     0},
    {NULL, NULL, FC_KEY_NUM, 0, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, 0, 0},
};
#undef D_
#undef DS_

static int handler(void *u, const char *sec, const char *name, const char *val) {
  dl *L = u;
  if (!L->m) { /* the first reading: only the model's name */
    if (name && !strcmp(sec, "design") && !strcmp(name, "model")) snprintf(L->d->model, sizeof L->d->model, "%s", val);
    return 1;
  }
  fc_design_in *d = L->d;
  if (L->ini.err[0]) return 0;
  if (!name) return 1;
  char msg[400];
  double x;
  if (!strcmp(sec, "design")) {
    const int r = fc_keys_read(fc_design_keys, 0, d, &L->ini, sec, name, val);
    return r >= 0 ? r : fc_keys_unknown(fc_design_keys, 0, "", &L->ini, sec, name, val);
  }
  if (!strcmp(sec, "tendons")) {
    const fc_model *m = L->m;
    int t = fc_tendon_index(m, name);
    char names[160], msg[200];
    fc_tendon_list(m, names, sizeof names);
    snprintf(msg, sizeof msg, "unknown tendon (expected %s)", names);
    if (t < 0) return fc_ini_fail(&L->ini, sec, name, val, msg);
    if (fc_ini_number(val, &x) || x < 0 || x > 1)
      return fc_ini_fail(&L->ini, sec, name, val, "expected the fraction of the maximal force left, 0 (removed) .. 1");
    d->frac[t] = x;
    return 1;
  }
  int k;
  char tail;
  if (sscanf(sec, "posture %d%c", &k, &tail) == 1 && k >= 1 && k <= FC_DES_MAXP) {
    k--;
    if (!strcmp(name, "posture")) {
      if (fc_posture_parse(L->m, val, d->q[k], msg, sizeof msg)) return fc_ini_fail(&L->ini, sec, name, val, msg);
      snprintf(d->pname[k], sizeof d->pname[k], "%.127s", val);
      L->seen[k] |= 1;
    } else if (!strcmp(name, "force")) {
      if (!(L->seen[k] & 1))
        return fc_ini_fail(&L->ini, sec, name, val,
                           "give posture before force (the direction names use its distal frame)");
      if (parse_forces(L, k, val, msg, sizeof msg)) return fc_ini_fail(&L->ini, sec, name, val, msg);
      L->seen[k] |= 2;
    } else return fc_ini_fail(&L->ini, sec, name, val, "unknown key (expected posture or force)");
    if (k + 1 > d->np) d->np = k + 1;
    return 1;
  }
  return fc_ini_fail(&L->ini, sec, name, val,
                     "unknown section (expected [design], [tendons] or [posture N], N = 1..16)");
}

int fc_design_load(const char *path, const fc_model *m, fc_design_in *d, char *err, size_t errsz) {
  memset(d, 0, sizeof *d);
  fc_keys_defaults(fc_design_keys, d, 1);
  for (int t = 0; m && t < m->nt; t++) d->frac[t] = 1;
  dl L;
  memset(&L, 0, sizeof L);
  L.d = d;
  L.m = m;
  if (fc_ini_parse(path, &L.ini, handler, err, errsz)) return -1;
  if (!m) return 0; /* the model's name only (m NULL): read again with the model */
  if (d->np < 1) {
    snprintf(err, errsz, "%s: no [posture N] sections", path);
    return -1;
  }
  for (int k = 0; k < d->np; k++)
    if (L.seen[k] != 3) {
      snprintf(err, errsz, "%s: [posture %d] is missing or lacks %s", path, k + 1,
               (L.seen[k] & 1) ? "force" : "posture");
      return -1;
    }
  return 0;
}

/* ------------------------------------------------------------------ the LPs */

/* variables: t (6), a+ (3), a- (3); rows: M t + [0; a+ - a-] = J^T f - tau_off (4) */
int fc_design_assist_lp(const double M[FC_NJ][FC_NT], const double tau_off[FC_NJ], const double J[3][FC_NJ],
                        const double f[3], const double tlo[FC_NT], const double thi[FC_NT], const double fmax[FC_NT],
                        const double w[3], const double lim[3], double ab_tol, double assist[3], double t[FC_NT]) {
  enum { NV = FC_NT + 6 };
  double c[NV], A[FC_NJ * NV], rlo[FC_NJ], rhi[FC_NJ], xlo[NV], xhi[NV], x[NV], obj;
  memset(A, 0, sizeof A);
  /* least effort breaks ties; a slot past the model's tendons (fmax 0) is a variable fixed at 0 */
  for (int i = 0; i < FC_NT; i++) {
    c[i] = fmax[i] > 0 ? 1e-6 / fmax[i] : 0;
    xlo[i] = fmax[i] > 0 ? tlo[i] : 0;
    xhi[i] = fmax[i] > 0 ? thi[i] : 0;
  }
  for (int j = 0; j < 3; j++) {
    c[FC_NT + j] = c[FC_NT + 3 + j] = w[j] > 0 ? w[j] : 1e-9;
    xlo[FC_NT + j] = xlo[FC_NT + 3 + j] = 0;
    xhi[FC_NT + j] = xhi[FC_NT + 3 + j] = isfinite(lim[j]) ? lim[j] : 1e12;
  }
  for (int j = 0; j < FC_NJ; j++) {
    for (int i = 0; i < FC_NT; i++) A[j * NV + i] = M[j][i];
    if (j >= 1) {
      A[j * NV + FC_NT + j - 1] = 1;
      A[j * NV + FC_NT + 3 + j - 1] = -1;
    }
    double jt = 0;
    for (int k = 0; k < 3; k++) jt += J[k][j] * f[k];
    rlo[j] = rhi[j] = jt - tau_off[j];
  }
  double tol = isfinite(ab_tol) ? ab_tol : 1e12;
  rlo[FC_AB] -= tol;
  rhi[FC_AB] += tol;
  fc_lp lp = {NV, FC_NJ, c, A, rlo, rhi, xlo, xhi, 0};
  int s = fc_lp_solve(&lp, x, &obj);
  if (s != FC_LP_OPTIMAL) return s == FC_LP_INFEASIBLE ? 1 : -1;
  for (int j = 0; j < 3; j++) assist[j] = x[FC_NT + j] - x[FC_NT + 3 + j];
  memcpy(t, x, sizeof(double) * FC_NT);
  return 0;
}

/* the largest s >= 0 with s u deliverable by the tendons alone (ab-ad within ab_tol) */
static int capacity_lp(const fc_tmap *fs, const double u[3], double ab_tol, double *cap) {
  enum { NV = FC_NT + 1 };
  double c[NV] = {0}, A[FC_NJ * NV], rlo[FC_NJ], rhi[FC_NJ], xlo[NV], xhi[NV], x[NV], obj;
  for (int i = 0; i < FC_NT; i++) {
    xlo[i] = fs->tlo[i];
    xhi[i] = fs->thi[i];
  } /* zero past the model's tendons */
  xlo[FC_NT] = 0;
  xhi[FC_NT] = 1e5;
  c[FC_NT] = 1;
  for (int j = 0; j < FC_NJ; j++) {
    double ju = 0;
    for (int k = 0; k < 3; k++) ju += fs->J[k][j] * u[k];
    for (int i = 0; i < FC_NT; i++) A[j * NV + i] = -fs->M[j][i];
    A[j * NV + FC_NT] = ju;
    rlo[j] = rhi[j] = fs->tau_off[j];
  }
  double tol = isfinite(ab_tol) ? ab_tol : 1e12;
  rlo[FC_AB] -= tol;
  rhi[FC_AB] += tol;
  fc_lp lp = {NV, FC_NJ, c, A, rlo, rhi, xlo, xhi, 1};
  int s = fc_lp_solve(&lp, x, &obj);
  *cap = s == FC_LP_OPTIMAL ? x[FC_NT] : 0;
  return s == FC_LP_OPTIMAL ? 0 : 1;
}

/* support of the force set with assist bounded by amax: max d . f over f, t, a */
static int support_with_assist(const fc_tmap *fs, const double amax[3], double ab_tol, const double d[3],
                               double fout[3]) {
  enum { NV = 3 + FC_NT + 3 };
  double c[NV] = {0}, A[FC_NJ * NV], rlo[FC_NJ], rhi[FC_NJ], xlo[NV], xhi[NV], x[NV], obj;
  memset(A, 0, sizeof A);
  for (int k = 0; k < 3; k++) {
    c[k] = d[k];
    xlo[k] = -1e5;
    xhi[k] = 1e5;
  }
  for (int i = 0; i < FC_NT; i++) {
    xlo[3 + i] = fs->tlo[i];
    xhi[3 + i] = fs->thi[i];
  }
  for (int j = 0; j < 3; j++) {
    xlo[3 + FC_NT + j] = -amax[j];
    xhi[3 + FC_NT + j] = amax[j];
  }
  for (int j = 0; j < FC_NJ; j++) {
    for (int k = 0; k < 3; k++) A[j * NV + k] = fs->J[k][j];
    for (int i = 0; i < FC_NT; i++) A[j * NV + 3 + i] = -fs->M[j][i];
    if (j >= 1) A[j * NV + 3 + FC_NT + j - 1] = -1;
    rlo[j] = rhi[j] = fs->tau_off[j];
  }
  double tol = isfinite(ab_tol) ? ab_tol : 1e12;
  rlo[FC_AB] -= tol;
  rhi[FC_AB] += tol;
  fc_lp lp = {NV, FC_NJ, c, A, rlo, rhi, xlo, xhi, 1};
  if (fc_lp_solve(&lp, x, &obj) != FC_LP_OPTIMAL) return -1;
  memcpy(fout, x, sizeof(double) * 3);
  return 0;
}

double fc_design_ab_tol(const fc_model *m, const fc_tmap *fs) {
  double s = 0;
  for (int i = 0; i < m->nt; i++) s += m->fmin * fabs(fs->M[FC_AB][i]);
  return s;
}

/* hold q as a free-finger equilibrium: M t + tau_off + [0; a] = K (q - q0) */
static int hold_lp(const fc_model *m, const fc_tmap *fs, const double q[FC_NJ], const fc_design_in *d, double a[3],
                   double t[FC_NT]) {
  double tau_spring[FC_NJ], toff[FC_NJ], zero[3] = {0, 0, 0}, Jz[3][FC_NJ]; /* no tip force */
  memset(Jz, 0, sizeof Jz);
  for (int j = 0; j < FC_NJ; j++) {
    tau_spring[j] = -fc_joint_passive_torque(m, j, q[j]);
    /* tau_off without the passive torques (they are the springs here) */
    toff[j] = fs->tau_off[j] - (d->passive ? fc_joint_passive_torque(m, j, q[j]) : 0) - tau_spring[j];
  }
  return fc_design_assist_lp(fs->M, toff, Jz, zero, fs->tlo, fs->thi, m->fmax, d->w, d->lim,
                             d->ab_held ? INFINITY : fc_design_ab_tol(m, fs), a, t);
}

/* ---- the same LPs exact over the network's slack patterns (fc_static): the best over every
   pattern the box reaches (searched without the torque balance, which assist relaxes) */
static int exact_prepare(const fc_model *m, const fc_tmap *tm, const double tau_extra[FC_NJ], fc_static_set *ss) {
  int rc = fc_static_prepare_tau(m, tm->q, tm->tlo, tm->thi, tau_extra, 1, ss);
  if (rc) fc_static_free(ss);
  return rc;
}

/* the goal of the smallest weighted assist (lim all zero: the finger alone) for force f */
static void assist_goal(const double f[3], const double w[3], const double lim[3], double ab_tol, fc_static_goal *g) {
  memset(g, 0, sizeof *g);
  g->target = f;
  g->assist = lim[0] > 0 || lim[1] > 0 || lim[2] > 0;
  for (int j = 0; j < 3; j++) {
    g->w[j] = w[j];
    g->lim[j] = lim[j];
  }
  g->ab_tol = ab_tol;
  g->tie = 1e-6; /* least effort breaks ties */
}

/* smallest weighted assist for force f over the set ss; or, ss NULL, at posture tm (tension box
   and torques tau_extra) by the branch and bound of that goal alone (the same answer) */
static int exact_assist(const fc_model *m, const fc_static_set *ss, const fc_tmap *tm, const double tau_extra[FC_NJ],
                        const double f[3], const double w[3], const double lim[3], double ab_tol, double assist[3],
                        double t[FC_NT]) {
  fc_static_goal g;
  assist_goal(f, w, lim, ab_tol, &g);
  double v, a[3];
  int st = ss ? fc_static_solve(m, ss, &g, &v, t, a, NULL, NULL)
              : fc_static_best(m, tm->q, tm->tlo, tm->thi, tau_extra, &g, &v, t, a, NULL, NULL, NULL);
  if (st == 0)
    for (int j = 0; j < 3; j++) assist[j] = g.assist ? a[j] : 0;
  return st;
}

/* the largest force along u the tendons alone deliver */
static int exact_capacity(const fc_model *m, const fc_static_set *ss, const double u[3], double ab_tol, double *cap) {
  fc_static_goal g;
  memset(&g, 0, sizeof g);
  g.d = u;
  g.strict = 1;
  g.ab_tol = ab_tol;
  double v;
  int st = fc_static_solve(m, ss, &g, &v, NULL, NULL, NULL, NULL);
  *cap = st == 0 ? v : 0;
  return st;
}

/* support of the force set with assist bounded by amax */
static int exact_support(const fc_model *m, const fc_static_set *ss, const double amax[3], double ab_tol,
                         const double d[3], double fout[3]) {
  fc_static_goal g;
  memset(&g, 0, sizeof g);
  g.d = d;
  g.assist = amax[0] > 0 || amax[1] > 0 || amax[2] > 0;
  for (int j = 0; j < 3; j++) {
    g.w[j] = 1e-9;
    g.lim[j] = amax[j];
  }
  g.ab_tol = ab_tol;
  double v;
  return fc_static_solve(m, ss, &g, &v, NULL, NULL, fout, NULL) == 0 ? 0 : -1;
}

/* the ab-ad torque the network leaves for the frame: J^T f - tau(t) - tau_extra at the ab-ad axis,
   tau(t) the network locked at q with those tensions */
static double ab_residual(const fc_model *m, const double q[FC_NJ], const double J[3][FC_NJ], const double f[3],
                          const double t[FC_NT], double tau_extra_ab) {
  double tau[FC_NJ];
  if (fc_forces_locked_torque(m, q, t, tau)) return NAN;
  double res = -tau_extra_ab - tau[FC_AB];
  for (int c = 0; c < 3; c++) res += J[c][FC_AB] * f[c];
  return res;
}

/* the torque map at q with the scenario's tension box (a removed tendon held at the 1 mN floor) */
static int map_at(const fc_model *m, const fc_design_in *d, const double q[FC_NJ], fc_tmap *tm, char *err,
                  size_t errsz) {
  fc_forces_opts o;
  fc_forces_opts_default(m, &o);
  if (fc_forces_torque_map(m, q, o.t_lin, d->passive, tm, err, errsz)) return -1;
  for (int t = 0; t < m->nt; t++) {
    tm->tlo[t] = m->fmin;
    tm->thi[t] = d->frac[t] * m->fmax[t] > m->fmin ? d->frac[t] * m->fmax[t] : m->fmin;
  }
  return 0;
}

int fc_design_run(const fc_model *m, const fc_design_in *d, fc_design_out *r, char *err, size_t errsz) {
  memset(r, 0, sizeof *r);
  static const double zero[3] = {0, 0, 0};
  double best = -1;
  r->worst = 0;
  for (int k = 0; k < d->np; k++) {
    char e2[512];
    if (map_at(m, d, d->q[k], &r->at[k], e2, sizeof e2)) {
      snprintf(err, errsz, "posture %d (%s): %s", k + 1, d->pname[k], e2);
      return -1;
    }
    const fc_tmap *fs = &r->at[k];
    r->feasible[k] = 1;
    /* the exact set (the torque map's LPs where it cannot be built: a straight finger) */
    double tau_p[FC_NJ];
    for (int j = 0; j < FC_NJ; j++) tau_p[j] = d->passive ? fc_joint_passive_torque(m, j, d->q[k][j]) : 0;
    fc_static_set ss;
    r->exact[k] = exact_prepare(m, fs, tau_p, &ss) == 0;
    r->npat[k] = r->exact[k] ? ss.npat : 0;
    static const double inf3[3] = {INFINITY, INFINITY, INFINITY};
    for (int i = 0; i < d->nf[k]; i++) {
      fc_design_force *o = &r->fr[k][i];
      const double *f = d->f[k][i];
      double a[3], t[FC_NT];
      double abt = d->ab_held ? INFINITY : fc_design_ab_tol(m, fs);
      int s = r->exact[k]
                  ? exact_assist(m, &ss, NULL, NULL, f, d->w, zero, abt, a, t)
                  : fc_design_assist_lp(fs->M, fs->tau_off, fs->J, f, fs->tlo, fs->thi, m->fmax, d->w, zero, abt, a, t);
      if (s < 0) {
        if (r->exact[k]) fc_static_free(&ss);
        snprintf(err, errsz, "posture %d: the LP failed", k + 1);
        return -1;
      }
      o->alone_ok = s == 0;
      double mag = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]), cap = 0;
      if (mag > 0) {
        double u[3] = {f[0] / mag, f[1] / mag, f[2] / mag};
        if (r->exact[k]) exact_capacity(m, &ss, u, abt, &cap);
        else capacity_lp(fs, u, abt, &cap);
      }
      o->capacity = cap;
      o->margin = cap - mag;
      s = r->exact[k] ? exact_assist(m, &ss, NULL, NULL, f, d->w, d->lim, abt, o->assist, o->t)
                      : fc_design_assist_lp(fs->M, fs->tau_off, fs->J, f, fs->tlo, fs->thi, m->fmax, d->w, d->lim, abt,
                                            o->assist, o->t);
      if (s < 0) {
        if (r->exact[k]) fc_static_free(&ss);
        snprintf(err, errsz, "posture %d: the LP failed", k + 1);
        return -1;
      }
      o->assist_ok = s == 0;
      if (!o->assist_ok) {
        double a2[3], t2[FC_NT];
        o->ab_bound = (r->exact[k] ? exact_assist(m, &ss, NULL, NULL, f, d->w, inf3, abt, a2, t2)
                                   : fc_design_assist_lp(fs->M, fs->tau_off, fs->J, f, fs->tlo, fs->thi, m->fmax, d->w,
                                                         inf3, abt, a2, t2)) != 0;
        r->feasible[k] = 0;
        r->ninfeasible++;
        for (int j = 0; j < 3; j++) o->assist[j] = NAN;
        continue;
      }
      for (int j = 0; j < 3; j++)
        if (fabs(o->assist[j]) > r->need[k][j]) r->need[k][j] = fabs(o->assist[j]);
      if (r->exact[k]) o->ab_frame = ab_residual(m, d->q[k], fs->J, f, o->t, tau_p[FC_AB]);
      else {
        double res = 0;
        for (int c = 0; c < 3; c++) res += fs->J[c][FC_AB] * f[c];
        res -= fs->tau_off[FC_AB];
        for (int i = 0; i < m->nt; i++) res -= fs->M[FC_AB][i] * o->t[i];
        o->ab_frame = res;
      }
    }
    if (r->exact[k]) fc_static_free(&ss);
    double score = d->w[0] * r->need[k][0] + d->w[1] * r->need[k][1] + d->w[2] * r->need[k][2];
    if (score > best) {
      best = score;
      r->worst = k;
    }
    for (int j = 0; j < 3; j++)
      if (r->need[k][j] > r->peak[j]) r->peak[j] = r->need[k][j];
  }
  /* the path: each posture and `between` postures on the straight line to the next */
  r->npath = 0;
  r->path_ok = 1;
  for (int k = 0; k < d->np; k++) {
    int nb = k + 1 < d->np ? d->between + 1 : 1;
    for (int s = 0; s < nb; s++) {
      double *q = r->pq[r->npath], f = (double)s / (d->between + 1);
      for (int j = 0; j < FC_NJ; j++) q[j] = d->q[k][j] + (k + 1 < d->np ? f * (d->q[k + 1][j] - d->q[k][j]) : 0);
      fc_tmap fs;
      char e2[512];
      int i = r->npath++;
      r->pdev[i] = NAN;
      if (map_at(m, d, q, &fs, e2, sizeof e2)) {
        r->phold[i] = 0;
        r->path_ok = 0;
        continue;
      }
      double t[FC_NT];
      /* held against the joint springs by tendons and assist, exact over the slack patterns */
      double tau_s[FC_NJ];
      for (int j = 0; j < FC_NJ; j++) tau_s[j] = fc_joint_passive_torque(m, j, q[j]);
      /* one goal at this posture: its branch and bound, not the pattern list */
      static const double zf[3] = {0, 0, 0};
      int hs = exact_assist(m, NULL, &fs, tau_s, zf, d->w, d->lim, d->ab_held ? INFINITY : fc_design_ab_tol(m, &fs),
                            r->pa[i], t);
      if (hs >= 0) r->phold[i] = hs == 0;
      else r->phold[i] = hold_lp(m, &fs, q, d, r->pa[i], t) == 0;
      if (!r->phold[i]) {
        r->path_ok = 0;
        for (int j = 0; j < 3; j++) r->pa[i][j] = NAN;
        continue;
      }
      /* the full model: from rest, those tensions as hanging loads and the assist as joint torques */
      fc_load ld;
      fc_load_init(m, &ld);
      for (int u = 0; u < m->nt; u++) ld.in[u] = (fc_input){FC_IN_WEIGHT, t[u]};
      for (int j = 0; j < 3; j++) ld.tau_ext[j + 1] = r->pa[i][j];
      fc_load_prepare(m, &ld);
      fc_state st;
      if (fc_solve(m, &ld, 0, &st) == FC_CONVERGED) {
        double dev = 0;
        for (int j = 0; j < FC_NJ; j++)
          if (fabs(st.v[j] - q[j]) > dev) dev = fabs(st.v[j] - q[j]);
        r->pdev[i] = dev / DEG;
      }
    }
  }
  return 0;
}

/* ------------------------------------------------------------------ the report */

int fc_design_figures(const fc_model *m, const fc_design_in *d, const fc_design_out *r, fc_design_figs *g, char *err,
                      size_t errsz) {
  memset(g, 0, sizeof *g);
  /* the force sets with and without the peak assist at the worst posture: support points in ND
     directions of the x-y and x-z planes */
  const fc_tmap *fw = &r->at[r->worst];
  for (int pv = 0; pv < 2; pv++) {
    int b = pv ? 2 : 1;
    enum { ND = FC_DES_ND };
    static const double none[3] = {0, 0, 0};
    double abt = d->ab_held ? INFINITY : fc_design_ab_tol(m, fw);
    double tau_p[FC_NJ];
    for (int j = 0; j < FC_NJ; j++) tau_p[j] = d->passive ? fc_joint_passive_torque(m, j, fw->q[j]) : 0;
    fc_static_set ss;
    int ex = r->exact[r->worst] && exact_prepare(m, fw, tau_p, &ss) == 0;
    for (int s = 0; s < ND; s++) {
      double a = 2 * M_PI * s / ND, dd[3] = {0, 0, 0}, f[3];
      dd[0] = cos(a);
      dd[b] = sin(a);
      if ((ex ? exact_support(m, &ss, r->peak, abt, dd, f) : support_with_assist(fw, r->peak, abt, dd, f)) == 0) {
        g->with[pv][2 * g->nwith[pv]] = f[0];
        g->with[pv][2 * g->nwith[pv] + 1] = f[b];
        g->nwith[pv]++;
      }
      if ((ex ? exact_support(m, &ss, none, abt, dd, f) : support_with_assist(fw, none, abt, dd, f)) == 0) {
        g->without[pv][2 * g->nwithout[pv]] = f[0];
        g->without[pv][2 * g->nwithout[pv] + 1] = f[b];
        g->nwithout[pv]++;
      }
    }
    if (ex) fc_static_free(&ss);
  }
  /* every posture's network, with the tensions of its first force's assisted solution (solved
     locked), or bare when there is none */
  for (int k = 0; k < d->np; k++) {
    if (d->nf[k] > 0 && r->fr[k][0].assist_ok) {
      fc_load ld;
      fc_load_init(m, &ld);
      memcpy(ld.q_ref, d->q[k], sizeof ld.q_ref);
      for (int t = 0; t < m->nt; t++) ld.in[t] = (fc_input){FC_IN_WEIGHT, r->fr[k][0].t[t]};
      fc_load_prepare(m, &ld);
      fc_state st;
      if (fc_solve(m, &ld, 1, &st) == FC_CONVERGED) {
        g->net[k] = st.net;
        g->tensed[k] = 1;
      }
    }
    if (!g->tensed[k]) fc_render_bare(m, d->q[k], &g->net[k]);
  }
  (void)err;
  (void)errsz;
  return 0;
}
