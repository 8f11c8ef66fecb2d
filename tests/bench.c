/* bench.c: speed of the direct steady-state solver against integrating the dynamics to steady
 * state (the dissertation's method), all measured in this one run.
 *   (a) direct solve from rest, 1000 seeded random tension inputs (each tendon 0..its maximal force)
 *   (b) direct solve warm-started from the solution of the previous of the same inputs (a far
 *       start), (b2) along a path of small steps, and (b3) on a neighbouring finger (a population
 *       member) from the human finger's solution of the same input
 *   (c) RK4 to steady state (every |dq/dt| < 1e-3 rad/s) on the first 20
 *   (d) the stiff BDF integrator to the same criterion on the first 20
 * Prints a table and one "bench: NAME VALUE UNIT" line per figure. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fc_dyn.h"
#include "fc_fit.h"
#include "fc_forces.h"
#include "fc_kin.h"
#include "fc_posture.h"
#include "fc_static.h"
#include "fc_map.h"
#include "fc_reach.h"
#include "fc_sens.h"

#include "bench_loads.h"
#include "fingercap.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
static int cmpd(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(int argc, char **argv) {
  fc_gsl_errors_returned();
  int n = 1000, ndyn = argc > 1 ? atoi(argv[1]) : 20;
  unsigned long seed = 1;
  fc_model m;
  fc_model_builtin(&m, "human");
  static fc_load loads[1000];
  bench_loads(&m, seed, n, loads);
  static fc_state cold[1000];
  static double tcold[1000], twarm[1000];
  int fails = 0, iters = 0;
  int wfails = 0, witers = 0;
  double wdiff = 0, total_b = 0;
  static fc_load path[1000];
  static double tpath[1000];
  bench_path(&m, seed, n, loads, path);
  int pfails = 0, piters = 0;
  static double tnb[1000];
  int nbfails = 0, nbiters = 0;
  double nbdiff = 0;
  for (int i = 0; i < n; i++) tcold[i] = twarm[i] = tpath[i] = tnb[i] = 1e300;
  /* two seconds of the same solves first, not timed: a run's first second or so came out up to
     1.8 times slower than the rest (the shared machine's cores waking from idle) */
  for (double t0 = now(); now() - t0 < 2.0;)
    for (int i = 0; i < n; i++) fc_solve(&m, &loads[i], 0, &cold[i]);
  /* every figure below is a solve's best time over five repetitions in each of three rounds, the
     rounds one after another through (a) to (b3): a slow phase of the shared machine (the first
     figures of a run came out up to 1.8 times the others') then spoils one round, not every
     repetition; what is counted (failures, iterations, differences) is the first round's */
  for (int round = 0; round < 3; round++) {
    /* (a) */
    for (int rep = 0; rep < 5; rep++) /* the median of the best of five repetitions */
      for (int i = 0; i < n; i++) {
        double t0 = now();
        int s = fc_solve(&m, &loads[i], 0, &cold[i]);
        double dt = now() - t0;
        if (round == 0 && rep == 0) {
          fails += s != FC_CONVERGED;
          iters += cold[i].info.iterations;
        }
        if (dt < tcold[i]) tcold[i] = dt;
      }
    /* (b) */
    for (int rep = 0; rep < 5; rep++) { /* five passes, each from the same start: the same solves; each one's best */
      fc_state w = cold[0];
      double t0 = now();
      for (int i = 0; i < n; i++) {
        double t1 = now();
        int s = fc_solve_warm(&m, &loads[i], &w);
        double dt = now() - t1;
        if (round == 0 && rep == 0) {
          wfails += s != FC_CONVERGED;
          witers += w.info.iterations;
          for (int j = 0; j < FC_NJ; j++)
            if (fabs(w.v[j] - cold[i].v[j]) > wdiff) wdiff = fabs(w.v[j] - cold[i].v[j]);
        }
        if (dt < twarm[i]) twarm[i] = dt;
      }
      double tb = now() - t0;
      if ((round == 0 && rep == 0) || tb < total_b) total_b = tb;
    }
    /* (b2) warm along a path: each load a small step from the last (every weight moved by up to 1 %
       of its tendon's maximal force), as a slider, a continuation or a neighbouring finger gives */
    for (int rep = 0; rep < 5; rep++) { /* the best of five passes along the path */
      fc_state pw = cold[0];
      for (int i = 0; i < n; i++) {
        double t1 = now();
        int s = fc_solve_warm(&m, &path[i], &pw);
        double dt = now() - t1;
        if (dt < tpath[i]) tpath[i] = dt;
        if (round == 0 && rep == 0) {
          pfails += s != FC_CONVERGED;
          piters += pw.info.iterations;
        }
      }
    }
    /* (b3) warm from a neighbouring finger: the same loads on a population member (five parameters
       one or two tenths off the human set's: two moment arms, three joint stiffnesses), each solve
       started from the human finger's solution of it (a population's reach_area does this) */
    {
      fc_model nb;
      static fc_load nl[1000];
      if (bench_neighbour(&m, n, loads, &nb, nl)) return 1;
      for (int rep = 0; rep < 5; rep++)
        for (int i = 0; i < n; i++) {
          fc_state w = cold[i];
          double t1 = now();
          int s = fc_solve_warm(&nb, &nl[i], &w);
          double dt = now() - t1;
          if (dt < tnb[i]) tnb[i] = dt;
          if (round == 0 && rep == 0) {
            nbfails += s != FC_CONVERGED;
            nbiters += w.info.iterations;
            fc_state r;
            fc_solve(&nb, &nl[i], 0, &r);
            for (int j = 0; j < FC_NJ; j++)
              if (fabs(w.v[j] - r.v[j]) > nbdiff) nbdiff = fabs(w.v[j] - r.v[j]);
          }
        }
      fc_model_free(&nb);
    }
  }
  double total_a = 0;
  for (int i = 0; i < n; i++) total_a += tcold[i];
  qsort(tpath, (size_t)n, sizeof(double), cmpd);
  qsort(tnb, (size_t)n, sizeof(double), cmpd);
  double med_a[1000], med_b[1000];
  memcpy(med_a, tcold, sizeof med_a);
  memcpy(med_b, twarm, sizeof med_b);
  qsort(med_a, (size_t)n, sizeof(double), cmpd);
  qsort(med_b, (size_t)n, sizeof(double), cmpd);
  /* (c), (d) */
  double tc = 0, td = 0, diff_c = 0, diff_d = 0;
  long rhs_c = 0, rhs_d = 0;
  int nc_fail = 0, nd_fail = 0;
  for (int i = 0; i < ndyn; i++) {
    double v[FC_MAXV], ts;
    long nr;
    double t1 = now();
    nc_fail += fc_sim_steady(&m, &loads[i], FC_RK4, 0, 0, 1e-3, 5.0, v, &ts, &nr) != 0;
    tc += now() - t1;
    rhs_c += nr;
    for (int j = 0; j < FC_NJ; j++)
      if (fabs(v[j] - cold[i].v[j]) > diff_c) diff_c = fabs(v[j] - cold[i].v[j]);
    t1 = now();
    nd_fail += fc_sim_steady(&m, &loads[i], FC_BDF, 0, 0, 1e-3, 5.0, v, &ts, &nr) != 0;
    td += now() - t1;
    rhs_d += nr;
    for (int j = 0; j < FC_NJ; j++)
      if (fabs(v[j] - cold[i].v[j]) > diff_d) diff_d = fabs(v[j] - cold[i].v[j]);
    fprintf(stderr, "dynamics %d/%d: cumulative rhs evaluations rk4 %ld, bdf %ld\n", i + 1, ndyn, rhs_c, rhs_d);
  }
  fprintf(stderr, "\n");
  double rate_a = n / total_a, rate_b = n / total_b, rate_c = ndyn / tc, rate_d = ndyn / td;
  const double D = 180 / M_PI;
  printf(
      "fingercap %s benchmark: model %s, %d random tension inputs (seed %lu), every tendon a hanging weight 0..Fmax\n",
      FC_VERSION, m.name, n, seed);
  printf("%-44s %14s %12s %10s\n", "method", "solves/s", "median_us", "failures");
  printf("%-44s %14.0f %12.2f %10d\n", "(a) direct, from rest", rate_a, 1e6 * med_a[n / 2], fails);
  printf("%-44s %14.0f %12.2f %10d\n", "(b) direct, warm from the last random load", rate_b, 1e6 * med_b[n / 2],
         wfails);
  printf("%-44s %14s %12.2f %10d\n", "(b2) direct, warm along a path (1 % steps)", "", 1e6 * tpath[n / 2], pfails);
  printf("%-44s %14s %12.2f %10d\n", "(b3) direct, warm from a neighbouring finger", "", 1e6 * tnb[n / 2], nbfails);
  char lab[64];
  snprintf(lab, sizeof lab, "(c) RK4 to |dq/dt| < 1e-3 rad/s (first %d)", ndyn);
  printf("%-44s %14.3f %12.0f %10d\n", lab, rate_c, 1e6 * tc / ndyn, nc_fail);
  printf("%-44s %14.1f %12.0f %10d\n", "(d) BDF (GSL msbdf, analytic Jacobian)", rate_d, 1e6 * td / ndyn, nd_fail);
  printf("mean Newton iterations: %.2f from rest, %.2f warm from the last random load, %.2f along a path, %.2f from a "
         "neighbouring finger; RK4 step %.3g s, %.0f rhs per run; BDF %.0f rhs per run\n",
         (double)iters / n, (double)witers / n, (double)piters / n, (double)nbiters / n, fc_rk4_dt(&m),
         (double)rhs_c / ndyn, (double)rhs_d / ndyn);
  printf("largest angle difference: (b3) vs the neighbour's solve from rest %.2g deg\n", nbdiff * 180 / M_PI);
  printf("largest angle difference: (a) vs (c) %.2g deg, (a) vs (d) %.2g deg, (a) vs (b) %.2g deg\n", diff_c * D,
         diff_d * D, wdiff * D);
  printf("bench: direct_median_us %.2f us\n", 1e6 * med_a[n / 2]);
  printf("bench: direct_solves_per_s %.0f 1/s\n", rate_a);
  printf("bench: warm_median_us %.2f us\n", 1e6 * med_b[n / 2]);
  /* the same two figures under the names the population work tracks them by */
  printf("bench: solve_median_us %.2f us (target <= 5)\n", 1e6 * med_a[n / 2]);
  printf("bench: solve_warm_median_us %.2f us (target <= 2; warm from the last of independent random loads)\n",
         1e6 * med_b[n / 2]);
  printf("bench: solve_warm_path_median_us %.2f us (target <= 2; warm along a path of 1 %% steps)\n",
         1e6 * tpath[n / 2]);
  printf("bench: solve_warm_neighbour_median_us %.2f us (warm from a neighbouring finger's solution of the same load, "
         "as a population's reach_area starts)\n",
         1e6 * tnb[n / 2]);
  printf("bench: warm_solves_per_s %.0f 1/s\n", rate_b);
  printf("bench: rk4_solves_per_s %.4g 1/s\n", rate_c);
  printf("bench: bdf_solves_per_s %.4g 1/s\n", rate_d);
  printf("bench: ratio_rk4 %.0f x\n", rate_a / rate_c);
  printf("bench: ratio_bdf %.0f x\n", rate_a / rate_d);
  printf("bench: max_angle_diff_deg %.2g deg\n", diff_c * D);
  printf("bench: max_angle_diff_bdf_deg %.2g deg\n", diff_d * D);
  // one posture's zonotope hull and all its LPs; reachable-set throughput; nonlinear set
  {
    fc_forces_opts o;
    fc_forces_opts_default(&m, &o);
    o.nsamples = 0;
    fc_forces r;
    char err[256];
    if (fc_forces_run(&m, &o, &r, err, sizeof err)) {
      printf("forces failed: %s\n", err);
      return 1;
    }
    static double dirs[226][3];
    int nd = fc_forces_directions(dirs, 200);
    double best = 1e300;
    for (int rep = 0; rep < 5; rep++) {
      double t1 = now();
      double *fv, *tv, v, t[FC_NT];
      int nv = fc_forces_fmap_vertices(&r.compliant.map, &fv, &tv);
      fc_hull h;
      double g[FC_NT][3];
      for (int i = 0; i < r.compliant.map.nt; i++)
        for (int c = 0; c < 3; c++)
          g[i][c] = r.compliant.map.F[c][i] * (r.compliant.map.thi[i] - r.compliant.map.tlo[i]);
      fc_zonotope3(fv, r.compliant.map.nt, (const double(*)[3])g, &h, err, sizeof err);
      (void)nv;
      for (int k = 0; k < nd; k++) fc_forces_fmap_support(&r.compliant.map, dirs[k], &v, t);
      for (int k = 0; k < 12; k++) {
        double d[3] = {0, 0, 0};
        d[(k / 2) % 3] = k % 2 ? -1 : 1;
        fc_forces_fmap_support(&r.compliant.map, d, &v, t);
      }
      for (int k = 0; k < 6; k++) {
        double d[3] = {0, 0, 0};
        d[k / 2] = k % 2 ? -1 : 1;
        fc_forces_fmap_strict(&r.compliant.map, d, &v, t);
      }
      double target[3] = {0, 5, 0};
      fc_forces_fmap_min_effort(&r.compliant.map, target, m.fmax, 0, &v, t);
      fc_forces_fmap_min_effort(&r.compliant.map, target, m.fmax, 1, &v, t);
      double dt = now() - t1;
      if (dt < best) best = dt;
      fc_hull_free(&h);
      free(fv);
      free(tv);
    }
    /* the compliant zonotope from its generators against the general (CGAL) hull of its 64
       corners, the same polytope: best of 200 each, in this run */
    double tz = 1e300, tg = 1e300;
    {
      double *fv, *tv, g[FC_NT][3];
      int nv = fc_forces_fmap_vertices(&r.compliant.map, &fv, &tv);
      for (int i = 0; i < r.compliant.map.nt; i++)
        for (int c = 0; c < 3; c++)
          g[i][c] = r.compliant.map.F[c][i] * (r.compliant.map.thi[i] - r.compliant.map.tlo[i]);
      for (int rep = 0; rep < 200; rep++) {
        fc_hull h;
        double t0 = now();
        fc_zonotope3(fv, r.compliant.map.nt, (const double(*)[3])g, &h, err, sizeof err);
        double t1z = now();
        fc_hull_free(&h);
        fc_hull3(fv, nv, &h, err, sizeof err);
        double t2z = now();
        fc_hull_free(&h);
        if (t1z - t0 < tz) tz = t1z - t0;
        if (t2z - t1z < tg) tg = t2z - t1z;
      }
      free(fv);
      free(tv);
    }
    printf("\ncompliant zonotope at the flexed posture: from its generators %.1f us, general hull of its corners "
           "%.1f us (%.1f x)\n",
           tz * 1e6, tg * 1e6, tg / tz);
    printf("bench: zonotope_us %.1f us\n", tz * 1e6);
    printf("bench: zonotope_general_hull_us %.1f us\n", tg * 1e6);
    printf("bench: ratio_general_hull_to_zonotope %.1f x\n", tg / tz);
    /* the zonotope's map, box, time and hull vertices for bench_python.py, which times pycapacity's
       method (the hyperplane shift method, then the vertices from the half-spaces) on the same map
       where pycapacity can be imported, and checks that it gives the same polytope */
    const char *zfile = getenv("FC_BENCH_ZONOTOPE");
    if (zfile) {
      FILE *zf = fopen(zfile, "w");
      fc_hull h;
      double *fv, *tv, g[FC_NT][3];
      const fc_fmap *cm = &r.compliant.map;
      fc_forces_fmap_vertices(cm, &fv, &tv);
      for (int i = 0; i < cm->nt; i++)
        for (int c = 0; c < 3; c++) g[i][c] = cm->F[c][i] * (cm->thi[i] - cm->tlo[i]);
      if (zf && fc_zonotope3(fv, cm->nt, (const double(*)[3])g, &h, err, sizeof err) == 0) {
        fprintf(zf,
                "# fingercap bench: the compliant force map at the flexed posture (N per N), its box (N), the "
                "offset f0 (N), the zonotope's time (s) and its hull's vertices (N)\n%d\n",
                cm->nt);
        for (int c = 0; c < 3; c++)
          for (int i = 0; i < cm->nt; i++) fprintf(zf, "%.17g%c", cm->F[c][i], i + 1 < cm->nt ? ' ' : '\n');
        for (int i = 0; i < cm->nt; i++) fprintf(zf, "%.17g%c", cm->tlo[i], i + 1 < cm->nt ? ' ' : '\n');
        for (int i = 0; i < cm->nt; i++) fprintf(zf, "%.17g%c", cm->thi[i], i + 1 < cm->nt ? ' ' : '\n');
        fprintf(zf, "%.17g %.17g %.17g\n%.17g\n%d\n", cm->f0[0], cm->f0[1], cm->f0[2], tz, h.nv);
        for (int v = 0; v < h.nv; v++) fprintf(zf, "%.17g %.17g %.17g\n", h.v[3 * v], h.v[3 * v + 1], h.v[3 * v + 2]);
        fc_hull_free(&h);
      }
      if (zf) fclose(zf);
      free(fv);
      free(tv);
    }
    fc_forces_free(&r);
    double t1 = now();
    o.nsamples = 10000;
    o.threads = 2;
    if (fc_forces_run(&m, &o, &r, err, sizeof err)) {
      printf("forces failed: %s\n", err);
      return 1;
    }
    double tnl = now() - t1;
    fc_forces_free(&r);
    double lo[FC_NT], hi[FC_NT];
    for (int t = 0; t < m.nt; t++) {
      lo[t] = m.fmin;
      hi[t] = m.fmax[t];
    }
    fc_reach rr;
    t1 = now();
    fc_reach_run(&m, 20000, 0, lo, hi, 1, 1, &rr, err, sizeof err);
    double t1t = now() - t1;
    fc_reach_free(&rr);
    t1 = now();
    fc_reach_run(&m, 100000, 0, lo, hi, 1, 2, &rr, err, sizeof err);
    double t2t = now() - t1;
    int rfail = rr.nfail;
    fc_reach_free(&rr);
    printf("\nanalyses: zonotope hull + %d support LPs + 6 strict + 2 least-effort LPs %.3f ms; reach 20000 samples on "
           "1 thread %.2f s, 1e5 on 2 threads %.2f s (%d failed); nonlinear set 1e4 samples %.2f s\n",
           nd + 12, best * 1e3, t1t, t2t, rfail, tnl);
    printf("bench: polytope_ms %.3f ms\n", best * 1e3);
    printf("bench: reach_solves_per_s_1t %.0f 1/s\n", 20000 / t1t);
    printf("bench: reach_solves_per_s_2t %.0f 1/s\n", 100000 / t2t);
    printf("bench: reach_1e5_s %.2f s\n", t2t);
    printf("bench: nonlinear_1e4_s %.2f s\n", tnl);
    /* the force-capability map, default 25 x 23 grid, on 1 and 2 threads (< 1 min on 2) */
    fc_forces_opts mo;
    fc_forces_opts_default(&m, &mo);
    fc_map mp;
    double tm[2] = {1e300, 1e300};
    int nfail = 0;
    for (int rep = 0; rep < 4; rep++) { /* 1, 2, 1, 2 threads: the best of two each */
      int th = 1 + rep % 2;
      t1 = now();
      if (fc_map_run(&m, &mo, &(fc_map_grid){-30, 90, 0, 110, 5, 0, 2.0 / 3.0, 0, 0, th}, &mp, err, sizeof err)) {
        printf("map failed: %s\n", err);
        return 1;
      }
      double dt = now() - t1;
      if (dt < tm[th - 1]) tm[th - 1] = dt;
      nfail = mp.nfail;
      fc_map_free(&mp);
    }
    printf("\nmap: 25 x 23 postures, %d failed; best of two: %.2f s on 1 thread, %.2f s on 2 (speed-up %.2fx; target < "
           "60 s on 2)\n",
           nfail, tm[0], tm[1], tm[0] / tm[1]);
    printf("bench: map_25x23_1t_s %.2f s\n", tm[0]);
    printf("bench: map_25x23_2t_s %.2f s\n", tm[1]);
    /* the static strict maxima: the torque map of uniform 10 N (one slack pattern) against the
       exact set over every pattern the box reaches, at 45/45/10 */
    double q[FC_NJ] = {0, 45 * M_PI / 180, 45 * M_PI / 180, 10 * M_PI / 180}, tl = 1e300, te = 1e300;
    int npat = 0;
    for (int rep = 0; rep < 3; rep++) {
      t1 = now();
      fc_tmap tmp;
      fc_forces_torque_map(&m, q, 10, 0, &tmp, err, sizeof err);
      double dt = now() - t1;
      if (dt < tl) tl = dt;
      t1 = now();
      fc_static_set ss;
      fc_static_prepare(&m, q, lo, hi, &ss);
      npat = ss.npat;
      fc_kin kk;
      fc_kin_eval(&m, q, &kk);
      for (int k = 0; k < 6; k++) {
        double d[3], v;
        fc_kin_strict_direction(kk.R, k, d);
        fc_static_max(&m, &ss, d, 1, &v, NULL, NULL, NULL);
      }
      fc_static_free(&ss);
      dt = now() - t1;
      if (dt < te) te = dt;
    }
    printf("\nstatic set at 45/45/10: torque map %.3f ms; exact over %d slack patterns with its 6 strict maxima %.2f "
           "ms (%.0fx)\n",
           tl * 1e3, npat, te * 1e3, te / tl);
    printf("bench: static_exact_ms %.2f ms\n", te * 1e3);
    printf("bench: static_exact_ratio %.0f x\n", te / tl);
    /* the whole forces analysis at 45/45/10 (no samples): with the exact static set (its convex
       hull refined over every facet) against the same with the torque map only */
    {
      fc_forces_opts fo;
      fc_forces_opts_default(&m, &fo);
      memcpy(fo.q, q, sizeof fo.q);
      fo.nsamples = 0;
      double tx = 1e300, tt = 1e300;
      int nv = 0;
      for (int rep = 0; rep < 3; rep++) {
        fc_forces fr2;
        t1 = now();
        if (fc_forces_run(&m, &fo, &fr2, err, sizeof err)) {
          printf("forces failed: %s\n", err);
          return 1;
        }
        double dt = now() - t1;
        if (dt < tx) tx = dt;
        nv = fr2.stat_exact.hull.nv;
        fc_forces_free(&fr2);
        fo.linear_only = 1;
        t1 = now();
        if (fc_forces_run(&m, &fo, &fr2, err, sizeof err)) {
          printf("forces failed: %s\n", err);
          return 1;
        }
        dt = now() - t1;
        if (dt < tt) tt = dt;
        fc_forces_free(&fr2);
        fo.linear_only = 0;
      }
      printf("forces at 45/45/10 without samples: %.0f ms with the exact static set (%d hull vertices), %.1f ms "
             "without it (linear_only: no exact static set, no full-model corner solves)\n",
             tx * 1e3, nv, tt * 1e3);
      printf("bench: forces_exact_static_ms %.0f ms\n", tx * 1e3);
    }
    /* parameter sensitivities (implicit function theorem) of a steady state, six parameters,
       over the first 200 random loads: the total of solve + sensitivities against the solve */
    {
      fc_fitpar par[6];
      memset(par, 0, sizeof par);
      for (int k = 0; k < 6; k++)
        if (fc_fit_par_resolve(&m, bench_sens_params[k], &par[k], err, sizeof err)) {
          printf("sens: %s\n", err);
          return 1;
        }
      fc_sens_ws *ws = fc_sens_alloc(&m);
      static fc_sens sv;
      double ts = 0, tp = 0;
      int nsf = 0;
      for (int i = 0; i < 200; i++) {
        double bs = 1e300, bp = 1e300;
        for (int rep = 0; rep < 3; rep++) {
          fc_state st;
          t1 = now();
          fc_solve(&m, &loads[i], 0, &st);
          double t2 = now();
          int r = fc_sens_state(ws, &loads[i], 0, &st, par, 6, &sv, err, sizeof err);
          double t3 = now();
          if (rep == 0) nsf += r != 0;
          if (t2 - t1 < bs) bs = t2 - t1;
          if (t3 - t2 < bp) bp = t3 - t2;
        }
        ts += bs;
        tp += bp;
      }
      fc_sens_free(ws);
      printf("\nsensitivities: 6 parameters on 200 loads (%d singular): solve %.2f us, sensitivities %.2f us, ratio "
             "%.2f (target < 3)\n",
             nsf, 1e6 * ts / 200, 1e6 * tp / 200, (ts + tp) / ts);
      printf("bench: sensitivity_ratio %.2f x\n", (ts + tp) / ts);
    }
    /* the shipped ACT fit with its cross-validation, on two threads */
    fc_fitspec fs;
    fc_model fb;
    fc_fit_result fr;
    if (fc_fit_load_all("analysis/calibration/act-fit.ini", NULL, &fs, &fb, err, sizeof err)) {
      printf("fit failed: %s\n", err);
      return 1;
    }
    fs.threads = 2;
    t1 = now();
    if (fc_fit_run(&fb, &fs, &fr, err, sizeof err)) {
      printf("fit failed: %s\n", err);
      return 1;
    }
    double tf = now() - t1;
    printf("fit: act-fit, %d free parameters, %d values, %d folds: %.1f s (target < 60 s on two cores); CV RMS %.3f\n",
           fs.npar, fr.nv, fr.nfold, tf, fr.cv_rms);
    printf("bench: fit_act_s %.1f s\n", tf);
    fc_fit_result_free(&fr);
    fc_fit_spec_free(&fs);
    fc_model_free(&fb);
  }
  {
    /* the public API beside the internal solve, the same load (from flexed, FDP 10 N), medians of 2000:
       the typed solve and the JSON call */
    char err[1400];
    fingercap_ctx *c = fingercap_open("human", NULL, err, sizeof err);
    const char *k[3] = {"from", "FDP", "geometry"}, *v[3] = {"flexed", "weight:10", "0"};
    static double ti[2000], tt[2000], tj[2000], tg[2000];
    fc_load ld;
    fc_load_init(&m, &ld);
    fc_posture_parse(&m, "flexed", ld.q_ref, err, sizeof err);
    ld.in[FC_FDP] = (fc_input){FC_IN_WEIGHT, 10};
    fc_load_prepare(&m, &ld);
    fingercap_state fs;
    for (int i = 0; c && i < 2000; i++) {
      fc_state st;
      double t0 = now();
      fc_solve(&m, &ld, 0, &st);
      double t1 = now();
      fingercap_solve(c, 2, k, v, &fs, err, sizeof err);
      double t2 = now();
      char *json = NULL;
      fingercap_call(c, "solve", 3, k, v, &json); /* the state alone, as the typed call answers */
      double t3 = now();
      fingercap_free(json);
      json = NULL;
      fingercap_call(c, "solve", 2, k, v, &json); /* with the page's geometry */
      double t4 = now();
      fingercap_free(json);
      ti[i] = t1 - t0;
      tt[i] = t2 - t1;
      tj[i] = t3 - t2;
      tg[i] = t4 - t3;
    }
    qsort(ti, 2000, sizeof(double), cmpd);
    qsort(tt, 2000, sizeof(double), cmpd);
    qsort(tj, 2000, sizeof(double), cmpd);
    qsort(tg, 2000, sizeof(double), cmpd);
    printf("bench: api_typed_solve_us %.2f us (internal %.2f us: ratio %.2f; target 1.5)\n", 1e6 * tt[1000],
           1e6 * ti[1000], tt[1000] / ti[1000]);
    printf("bench: api_json_solve_us %.1f us (geometry=0, the state as the typed call has it: ratio to the typed "
           "%.1f; target 5)\n",
           1e6 * tj[1000], tj[1000] / tt[1000]);
    printf("bench: api_json_solve_geometry_us %.1f us (the page's answer, with every element's path: ratio to the "
           "typed %.1f)\n",
           1e6 * tg[1000], tg[1000] / tt[1000]);
    /* the batched solve: 10^4 loads (FDP 1..30 N, ED 2 N, from flexed) in one call against 10^4
       internal solves of the same loads, best of 3 each */
    {
      enum { NB = 10000 };
      double *w = malloc(sizeof(double) * NB * m.nt), *qo = malloc(sizeof(double) * NB * 4);
      double tm = 1e300, ts = 1e300;
      for (int i = 0; w && i < NB; i++)
        for (int t = 0; t < m.nt; t++) w[(size_t)i * m.nt + t] = t == FC_FDP ? 1 + 29.0 * i / NB : t == FC_ED ? 2 : NAN;
      for (int rep = 0; c && w && qo && rep < 3; rep++) {
        double t0 = now();
        fingercap_solve_many(c, NULL, "flexed", NB, m.nt, w, 1, qo, NULL, NULL, err, sizeof err);
        double t1 = now();
        for (int i = 0; i < NB; i++) {
          fc_load l2 = ld;
          l2.in[FC_FDP] = (fc_input){FC_IN_WEIGHT, w[(size_t)i * m.nt + FC_FDP]};
          l2.in[FC_ED] = (fc_input){FC_IN_WEIGHT, 2};
          fc_load_prepare(&m, &l2);
          fc_state st;
          fc_solve(&m, &l2, 0, &st);
        }
        double t2 = now();
        if (t1 - t0 < tm) tm = t1 - t0;
        if (t2 - t1 < ts) ts = t2 - t1;
      }
      printf("bench: api_solve_many_us %.2f us a row (10^4 rows, 1 thread; internal %.2f us: ratio %.2f; target 1.3)\n",
             1e6 * tm / NB, 1e6 * ts / NB, tm / ts);
      free(w);
      free(qo);
    }
    /* the library's forces call at the flexed posture (what Python's Model.forces makes), medians
       of 40, beside its kernel (fc_forces_run with the same options and threads, nothing
       rendered): the default (both tangent sets and the exact strict maxima, on two threads), the
       same on one thread, exact=0, set=compliant and set=torque_map */
    {
      static const char *const kv[5][2] = {
          {NULL, NULL}, {"threads", "1"}, {"exact", "0"}, {"set", "compliant"}, {"set", "torque_map"}};
      static const char *const what[5] = {"default", "1thread", "exact0", "compliant", "torque_map"};
      for (int w = 0; c && w < 5; w++) {
        const char *k2[2] = {"posture", kv[w][0]}, *v2[2] = {"flexed", kv[w][1]};
        const int na = kv[w][0] ? 2 : 1;
        enum { NF = 40 };
        double tc[NF], tk[NF];
        for (int i = 0; i < NF; i++) {
          double t0 = now();
          char *json = NULL;
          fingercap_call(c, "forces", na, k2, v2, &json);
          tc[i] = now() - t0;
          fingercap_free(json);
          fc_forces_opts fo;
          fc_forces_opts_default(&m, &fo);
          fc_posture_parse(&m, "flexed", fo.q, err, sizeof err);
          fo.linear_only = 1;
          fo.nsamples = 0;
          fo.threads = w == 1 ? 1 : 2;
          fo.compliant_only = w == 3;
          fo.static_only = w == 4;
          fo.no_exact = w == 2 || w == 3;
          fc_forces fr;
          t0 = now();
          fc_forces_run(&m, &fo, &fr, err, sizeof err);
          tk[i] = now() - t0;
          fc_forces_free(&fr);
        }
        qsort(tc, NF, sizeof(double), cmpd);
        qsort(tk, NF, sizeof(double), cmpd);
        printf("bench: api_forces_%s_ms %.3f ms (its kernel %.3f ms: ratio %.2f%s)\n", what[w], 1e3 * tc[NF / 2],
               1e3 * tk[NF / 2], tc[NF / 2] / tk[NF / 2],
               w == 0   ? "; target 1.3 ms, 6.7-7.1 ms when the target was set"
               : w == 1 ? "; the default's work on the calling thread alone"
                        : "; target ratio 2");
      }
    }
    fingercap_close(c);
  }
  fc_model_free(&m);
  return fails || wfails ? 1 : 0;
}
