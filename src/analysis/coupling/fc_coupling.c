/* fc_coupling.c: PIP:DIP coupling envelopes of a population of perturbed fingers. */
#include "fc_coupling.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_qrng.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "fc_io.h"
#include "fc_sets.h"
#include "fc_render.h"
#include "fc_plot.h"
#include "fc_reach.h"
#include "fc_sample.h"

static const double D = 180 / M_PI;

/* ------------------------------------------------------------------ coupling */

/* one finger's protocol: FDP pulled from 0 to pull_fdp (others soft), then FDP released while ED
   is pulled to pull_ed, as successive steady states; (PIP, DIP) at every step */
/* the protocol's three drives: rest (all soft), FDP pulled, ED pulled with FDP released */
static void protocol_drives(const fc_model *m, double pull_fdp, double pull_ed, fc_drive *da, fc_drive *db,
                            fc_drive *dc) {
  fc_input a[FC_NT], b[FC_NT], c[FC_NT];
  for (int t = 0; t < m->nt; t++) a[t] = b[t] = c[t] = (fc_input){FC_IN_SOFT, 0};
  /* by name: FDP, and the extensor (ED, or EDC and EIP together where the set has them apart) */
  int fdp = fc_tendon_index(m, "FDP"), ed = fc_tendon_index(m, "ED"), edc = fc_tendon_index(m, "EDC"),
      eip = fc_tendon_index(m, "EIP");
  if (fdp >= 0) b[fdp] = (fc_input){FC_IN_PULL, pull_fdp};
  if (ed >= 0) c[ed] = (fc_input){FC_IN_PULL, pull_ed};
  if (edc >= 0) c[edc] = (fc_input){FC_IN_PULL, pull_ed};
  if (eip >= 0) c[eip] = (fc_input){FC_IN_PULL, pull_ed};
  fc_drive_at(m, a, 1, da);
  fc_drive_at(m, b, 1, db);
  fc_drive_at(m, c, 1, dc);
}

/* the protocol's two branches in steps, each step a continuation from the last; vend[2] (when
   not NULL) gets the state at each branch's end */
static int trace(const fc_model *m, double pull_fdp, double pull_ed, int steps, double *pip, double *dip,
                 double (*vend)[FC_MAXV]) {
  fc_load ld;
  fc_load_init(m, &ld);
  fc_drive da, db, dc;
  protocol_drives(m, pull_fdp, pull_ed, &da, &db, &dc);
  double v[FC_MAXV] = {0};
  memcpy(v, ld.q_ref, sizeof ld.q_ref);
  for (int br = 0; br < 2; br++) {
    fc_drive prev = br ? db : da;
    for (int s = 0; s <= steps; s++) {
      fc_drive d;
      fc_drive_lerp(br ? &db : &da, br ? &dc : &db, (double)s / steps, &d);
      fc_info inf = {0};
      if (s > 0 && fc_solve_path(m, &ld, &prev, &d, NULL, v, &inf) != FC_CONVERGED) return -1;
      prev = d;
      pip[br * (steps + 1) + s] = v[FC_PIP];
      dip[br * (steps + 1) + s] = v[FC_DIP];
    }
    if (vend) memcpy(vend[br], v, sizeof vend[br]);
  }
  return 0;
}

/* a crossing's signed moment arms: const r, linear b (the arm at zero angle), a table's points;
   none for the pulley and Brook forms, whose first parameter is a distance. Their count, *a the first. */
int fc_coupling_signed_arms(const fc_cross *c, const double **a) {
  if (c->form == FC_FORM_TABLE) {
    *a = c->tab_r;
    return c->ntab;
  }
  if (c->form == FC_FORM_CONST || c->form == FC_FORM_LINEAR) {
    *a = c->p;
    return 1;
  }
  return 0;
}

/* every moment arm (the first parameter of each crossing: r, b, d) by U(-pm, pm), and every joint
   stiffness by U(-spm, spm), floored at 1 N mm/rad. Counted into flips (ne x FC_NJ): the
   crossings whose signed arm (r; b, the arm at zero angle; a table's points) the draw turned
   over. Returns 1 where it turned one over, plus 2 where the floor held a stiffness. */
void fc_coupling_perturb_default(fc_perturb *p) {
  p->arm_pm = 0;
  p->stiff_pm = 0;
  p->arm_sd = 0.2;    /* about +-20 % (1 SD) on every moment arm */
  p->stiff_sd = 0.14; /* about the dissertation's +-40 N mm/rad on the PIP's 290 */
}

void fc_coupling_perturb_text(const fc_perturb *p, char *buf, size_t n) {
  char a[160], s[160];
  if (p->arm_pm > 0)
    snprintf(a, sizeof a,
             "every moment arm perturbed by U(-%g, %g) mm (absolute: an arm smaller than that can turn over)",
             p->arm_pm, p->arm_pm);
  else
    snprintf(a, sizeof a, "every moment arm scaled by exp(%g z) (log-normal, z standard normal: no arm changes sign)",
             p->arm_sd);
  if (p->stiff_pm > 0)
    snprintf(s, sizeof s, "every joint stiffness perturbed by U(-%g, %g) N mm/rad", p->stiff_pm, p->stiff_pm);
  else snprintf(s, sizeof s, "every joint stiffness scaled by exp(%g z)", p->stiff_sd);
  snprintf(buf, n, "%s and %s", a, s);
}

int fc_coupling_perturb_apply(fc_model *f, void *rng_, const fc_perturb *pt, int *flips) {
  gsl_rng *rng = rng_;
  int what = 0;
  const double pm = pt->arm_pm, spm = pt->stiff_pm;
  for (int e = 0; e < f->ne; e++)
    for (int j = 0; j < FC_NJ; j++) {
      fc_cross *c = &f->el[e].cross[j];
      if (c->form == FC_FORM_NONE) continue;
      if (!(pm > 0)) { /* relative: the whole curve scaled, every sign kept */
        if (pt->arm_sd > 0) fc_cross_scale(c, exp(pt->arm_sd * gsl_ran_gaussian(rng, 1)));
        continue;
      }
      double d = pm * (2 * gsl_rng_uniform(rng) - 1);
      /* an arm and its perturbed value of opposite signs: the element now turns the joint the other way */
      const double *a;
      int fl = 0;
      for (int k = fc_coupling_signed_arms(c, &a) - 1; k >= 0; k--)
        fl |= (a[k] > 0 && a[k] + d < 0) || (a[k] < 0 && a[k] + d > 0);
      if (c->form == FC_FORM_TABLE)
        for (int k = 0; k < c->ntab; k++) c->tab_r[k] += d;
      else c->p[0] += d;
      if (fl) {
        flips[e * FC_NJ + j]++;
        what |= 1;
      }
    }
  for (int j = 0; j < FC_NJ; j++) {
    if (!(spm > 0)) {
      if (pt->stiff_sd > 0) f->kj[j] *= exp(pt->stiff_sd * gsl_ran_gaussian(rng, 1));
      continue;
    }
    f->kj[j] += spm * (2 * gsl_rng_uniform(rng) - 1);
    if (f->kj[j] < 1) {
      f->kj[j] = 1;
      what |= 2;
    }
  }
  return what;
}

/* the numbers fc_coupling_perturb_apply changes (every crossing's parameters and table arms, the
   joint stiffnesses, in m's order): copied from src into out (put 0), or from out into dst (put
   1); their count */
static size_t perturbed_numbers(const fc_model *src, fc_model *dst, double *out, int put) {
  size_t n = 0;
  for (int e = 0; e < src->ne; e++)
    for (int j = 0; j < FC_NJ; j++) {
      const fc_cross *c = &src->el[e].cross[j];
      if (c->form == FC_FORM_NONE) continue;
      fc_cross *d = dst ? &dst->el[e].cross[j] : NULL;
      for (int k = 0; k < 2 + c->ntab; k++, n++) {
        const double *from = k < 2 ? &c->p[k] : &c->tab_r[k - 2];
        if (!out) continue;
        if (put) *(k < 2 ? &d->p[k] : &d->tab_r[k - 2]) = out[n];
        else out[n] = *from;
      }
    }
  for (int j = 0; j < FC_NJ; j++, n++)
    if (out) {
      if (put) dst->kj[j] = out[n];
      else out[n] = src->kj[j];
    }
  return n;
}

fc_rc fc_coupling_run(const fc_model *m, const fc_coupling_opts *o, fc_coupling *c, char *err, size_t errsz) {
  const int nf = o->fingers, steps = o->steps, threads = o->threads, reach_samples = o->reach_samples;
  const fc_perturb *pert = &o->pert;
  const double pull_fdp = o->pull_fdp, pull_ed = o->pull_ed;
  const long seed = o->seed;
  memset(c, 0, sizeof *c);
  if (fc_tendon_index(m, "FDP") < 0 || (fc_tendon_index(m, "ED") < 0 && fc_tendon_index(m, "EDC") < 0)) {
    snprintf(err, errsz, "the coupling protocol pulls FDP, then the extensor (ED, or EDC and EIP): model %s lacks them",
             m->name);
    return FC_RC_BADINPUT;
  }
  c->nf = nf;
  c->steps = steps;
  c->bin_deg = 2;
  c->pull_fdp = pull_fdp;
  c->pull_ed = pull_ed;
  const int per = 2 * (steps + 1);
  c->pip = malloc(sizeof(double) * (size_t)(nf * per));
  c->dip = malloc(sizeof(double) * (size_t)(nf * per));
  c->ok = calloc((size_t)nf, sizeof(int));
  /* the population is drawn in order from one seeded generator (finger 0 is the nominal finger),
     and each finger kept as the numbers its perturbation changed, not as a model: a model is
     170 kB, a finger's numbers about a kilobyte. Each thread rebuilds a finger's model from them. */
  const size_t np = perturbed_numbers(m, NULL, NULL, 0);
  double *num = malloc(sizeof(double) * np * (size_t)nf);
  fc_model *scratch = malloc(sizeof *scratch);
  if (!c->pip || !c->dip || !c->ok || !num || !scratch) {
    free(num);
    free(scratch);
    snprintf(err, errsz, "out of memory");
    return FC_RC_NOMEM;
  }
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, (unsigned long)seed);
  c->pert = *pert;
  for (int i = 0; i < nf; i++) {
    memcpy(scratch, m, sizeof *scratch); /* numbers only: its interpolators are m's, and unused here */
    if (i > 0) {
      const int what = fc_coupling_perturb_apply(scratch, rng, pert, c->flips);
      c->nflip_fingers += what & 1;
      c->nclip_fingers += what >> 1 & 1;
    }
    perturbed_numbers(scratch, NULL, num + np * (size_t)i, 0);
  }
  gsl_rng_free(rng);
  free(scratch);
#pragma omp parallel num_threads(threads > 0 ? threads : 1)
  {
    fc_model *f = malloc(sizeof *f);
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < nf; i++) {
      char e2[256];
      c->ok[i] = 0;
      if (!f || fc_cancel_requested()) continue; /* the caller gone */
      if (fc_model_copy(f, m)) continue;
      if (i > 0) perturbed_numbers(m, f, num + np * (size_t)i, 1);
      if (i == 0 || fc_model_finish(f, e2, sizeof e2) == 0) /* a finger that failed is left out */
        c->ok[i] = trace(f, pull_fdp, pull_ed, steps, c->pip + (size_t)i * per, c->dip + (size_t)i * per,
                         i ? NULL : c->end_v) == 0;
      fc_model_free(f);
    }
    free(f);
  }
  free(num);
  if (fc_cancel_requested()) {
    snprintf(err, errsz, "cancelled: whoever asked for the coupling has gone");
    return FC_RC_IO;
  }
  if (!c->ok[0]) {
    snprintf(err, errsz, "the nominal finger's flexion-extension protocol did not converge");
    return FC_RC_NOCONV;
  }
  // envelope per PIP bin: every crossing of a bin centre by a finger's curve, linearly interpolated
  double pmax = 0;
  for (int i = 0; i < nf * per; i++)
    if (c->ok[i / per] && c->pip[i] * D > pmax) pmax = c->pip[i] * D;
  c->nbins = (int)(pmax / c->bin_deg) + 1;
  c->env = calloc((size_t)(2 * c->nbins * 6), sizeof(double));
  double *vals = malloc(sizeof(double) * (size_t)(nf * 4 + 4));
  for (int br = 0; br < 2; br++)
    for (int b = 0; b < c->nbins; b++) {
      double x = (b + 0.5) * c->bin_deg;
      int nv = 0;
      for (int i = 0; i < nf; i++) {
        if (!c->ok[i]) continue;
        const double *pp = c->pip + (size_t)i * per + br * (steps + 1),
                     *dd = c->dip + (size_t)i * per + br * (steps + 1);
        for (int s = 0; s < steps; s++) {
          double x0 = pp[s] * D, x1 = pp[s + 1] * D;
          if ((x0 - x) * (x1 - x) <= 0 && x0 != x1) {
            double w = (x - x0) / (x1 - x0);
            if (nv < nf * 4) vals[nv++] = (dd[s] + w * (dd[s + 1] - dd[s])) * D;
            break;
          }
        }
      }
      double *e = c->env + (size_t)(br * c->nbins + b) * 6;
      e[0] = nv;
      if (!nv) {
        for (int k = 1; k < 6; k++) e[k] = NAN;
        continue;
      }
      gsl_sort(vals, 1, (size_t)nv);
      e[1] = vals[0];
      e[2] = gsl_stats_quantile_from_sorted_data(vals, 1, (size_t)nv, 0.05);
      e[3] = gsl_stats_quantile_from_sorted_data(vals, 1, (size_t)nv, 0.5);
      e[4] = gsl_stats_quantile_from_sorted_data(vals, 1, (size_t)nv, 0.95);
      e[5] = vals[nv - 1];
    }
  // DIP:PIP slope of the flexion branch (least squares), nominal and across the population
  double *sl = malloc(sizeof(double) * (size_t)nf);
  int ns = 0;
  for (int i = 0; i < nf; i++) {
    if (!c->ok[i]) continue;
    const double *pp = c->pip + (size_t)i * per, *dd = c->dip + (size_t)i * per;
    double cov = 0, var = 0, mp = gsl_stats_mean(pp, 1, (size_t)(steps + 1)),
           md = gsl_stats_mean(dd, 1, (size_t)(steps + 1));
    for (int s = 0; s <= steps; s++) {
      cov += (pp[s] - mp) * (dd[s] - md);
      var += (pp[s] - mp) * (pp[s] - mp);
    }
    double slope = var > 0 ? cov / var : NAN;
    if (i == 0) c->slope_nominal = slope;
    if (isfinite(slope)) sl[ns++] = slope;
  }
  gsl_sort(sl, 1, (size_t)ns);
  c->slope_p5 = gsl_stats_quantile_from_sorted_data(sl, 1, (size_t)ns, 0.05);
  c->slope_med = gsl_stats_quantile_from_sorted_data(sl, 1, (size_t)ns, 0.5);
  c->slope_p95 = gsl_stats_quantile_from_sorted_data(sl, 1, (size_t)ns, 0.95);
  free(sl);
  free(vals);
  /* the nominal finger at the end of each branch: its trace's last states */
  {
    fc_load ld;
    fc_load_init(m, &ld);
    fc_drive da, db, dc;
    protocol_drives(m, c->pull_fdp, c->pull_ed, &da, &db, &dc);
    fc_net_energy(m, &ld, &db, c->end_v[0], NULL, NULL, &c->end_net[0]);
    fc_net_energy(m, &ld, &dc, c->end_v[1], NULL, NULL, &c->end_net[1]);
    c->end_ok[0] = c->end_ok[1] = 1; /* the nominal finger's trace converged (checked above) */
  }
  // the nominal finger's reachable (PIP, DIP) region from tension sampling
  if (reach_samples > 0) {
    fc_reach r;
    double lo[FC_NT], hi[FC_NT];
    for (int t = 0; t < m->nt; t++) {
      lo[t] = m->fmin;
      hi[t] = m->fmax[t];
    }
    fc_progress_hold("coupling: the nominal finger's reachable set");
    const int rr = fc_reach_run(m, reach_samples, 0, lo, hi, seed, threads, &r, err, errsz);
    fc_progress_release();
    if (rr == 0) {
      double *q = malloc(sizeof(double) * FC_NJ * (size_t)r.n);
      int k = 0;
      for (int i = 0; i < r.n; i++)
        if (r.status[i] == FC_CONVERGED) memcpy(q + FC_NJ * k++, r.q + FC_NJ * i, sizeof(double) * FC_NJ);
      fc_reach_hull2(q, k, FC_NJ, FC_PIP, FC_DIP, D, c->reach_poly, &c->reach_np);
      free(q);
    }
    fc_reach_free(&r);
  }
  return FC_RC_OK;
}

void fc_coupling_free(fc_coupling *c) {
  free(c->pip);
  free(c->dip);
  free(c->ok);
  free(c->env);
  memset(c, 0, sizeof *c);
}
