/* fc_job_run.c: the job runner behind `fingercap run`, `forces`, `reach` and `coupling`. */
#include "fc_job.h"

#include "fc_sets.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fc_experiment.h"
#include "fc_fit.h"
#include "fc_forces.h"
#include "fc_h5.h"
#include "fc_io.h"
#include "fc_json.h"
#include "fc_map.h"
#include "fc_population.h"
#include "fc_posture.h"
#include "fc_coupling.h"
#include "fc_reach.h"

fc_rc fc_job_tensions(const fc_job *j, const fc_model *m, double lo[FC_NT], double hi[FC_NT], int without[FC_NT],
                      char *err, size_t errsz) {
  /* the job's settings are by known tendon name: each must name one of the model's tendons */
  for (int k = 0; k < FC_NT; k++) {
    if (isnan(j->tlo[k]) && isnan(j->thi[k]) && !j->without[k]) continue;
    if (fc_tendon_index(m, fc_known_tendon[k]) < 0) {
      char names[160];
      fc_tendon_list(m, names, sizeof names);
      snprintf(err, errsz, "tendon %s (in the bounds or without) is not a tendon of model %s (%s)", fc_known_tendon[k],
               m->name, names);
      return FC_RC_BADINPUT;
    }
  }
  for (int t = 0; t < FC_NT; t++) {
    lo[t] = hi[t] = 0;
    without[t] = 0;
  }
  for (int t = 0; t < m->nt; t++) {
    int k = fc_known_tendon_index(m->tname[t]);
    double jlo = k >= 0 ? j->tlo[k] : NAN, jhi = k >= 0 ? j->thi[k] : NAN;
    without[t] = k >= 0 && j->without[k];
    lo[t] = isnan(jlo) ? m->fmin : (jlo < m->fmin ? m->fmin : jlo);
    hi[t] = isnan(jhi) ? m->fmax[t] : jhi;
    if (!(hi[t] >= lo[t])) {
      char at[600];
      fc_job_where(j->bsrc, k >= 0 ? (j->line_tlo[k] > j->line_thi[k] ? j->line_tlo[k] : j->line_thi[k]) : 0, at,
                   sizeof at);
      snprintf(err, errsz, "%sbounds of %s: %g..%g N is empty or reversed (the floor is %g N)", at, m->tname[t], lo[t],
               hi[t], m->fmin);
      return FC_RC_BADINPUT;
    }
    if (without[t]) lo[t] = hi[t] = m->fmin;
  }
  return FC_RC_OK;
}

fc_rc fc_job_run(const fc_job *j, const fc_prov *prov, FILE *out, char *err, size_t errsz) {
  fc_prov pv[1] = {fc_prov_of(prov)}; /* the command line's, with the job's model and seed */
  if (j->type == FC_JOB_FIT)          /* the fit file names its base model; model = replaces it */
    return fc_fit_job(j->fit, j->model_given ? j->model : NULL, j->topologies[0] ? j->topologies : NULL,
                      j->out[0] ? j->out : NULL, j->force, j->threads, j->quick, j->propose, 0, pv, out, err, errsz);
  if (j->type == FC_JOB_POPULATION) {
    fc_popjob_opts o = {0};
    o.out = j->out[0] ? j->out : NULL;
    o.force = j->force;
    o.prov = pv;
    o.log = out;
    char shown[800];
    fc_rc rc = fc_population_job(j->population, &o, shown, sizeof shown, err, errsz);
    if (!rc && out) fprintf(out, "results in %s/\n", shown);
    return rc;
  }
  fc_model m;
  fc_outdir od; /* the output folder, staged until complete */
  memset(&od, 0, sizeof od);
  if (fc_model_open(&m, j->model, err, errsz)) return FC_RC_BADINPUT;
  fc_prov_model(pv, m.name, m.checksum, j->seed);
  fc_rc rc = FC_RC_BADINPUT;
  /* the other parameter sets the headline is also given on (its spread over the model) */
  fc_sets os;
  memset(&os, 0, sizeof os);
  if ((j->type == FC_JOB_FORCES || j->type == FC_JOB_MAP || j->type == FC_JOB_COUPLING) &&
      fc_sets_open(&os, &m, j->compare, j->posterior, err, errsz)) {
    fc_model_free(&m);
    return FC_RC_BADINPUT;
  }
  double q[FC_NJ];
  char msg[1024];
  double lo[FC_NT] = {0}, hi[FC_NT] = {0};
  int without[FC_NT] = {0};
  if (fc_job_tensions(j, &m, lo, hi, without, err, errsz)) goto out;
  if (j->type == FC_JOB_FORCES && fc_posture_parse(&m, j->posture, q, msg, sizeof msg)) {
    char at[600];
    fc_job_where(j->src, j->line_posture, at, sizeof at);
    snprintf(err, errsz, "%s%s%s", at, at[0] ? "[analysis] posture: " : "", msg);
    goto out;
  }
  if (j->type == FC_JOB_REACH && j->samples < 3) {
    snprintf(err, errsz, "samples = %d: a reachable set needs at least 3", j->samples);
    goto out;
  }
  if (j->type == FC_JOB_FORCES && j->samples < 1) {
    snprintf(err, errsz, "samples = %d: the nonlinear force set needs at least 1 sample", j->samples);
    goto out;
  }
  if (j->type == FC_JOB_COUPLING && j->fingers < 1) {
    snprintf(err, errsz, "fingers = %d: need at least 1", j->fingers);
    goto out;
  }
  char dir[600];
  if (j->out[0]) snprintf(dir, sizeof dir, "%s", j->out);
  else snprintf(dir, sizeof dir, "outputs/%s", j->name);
  if (j->type == FC_JOB_EXPERIMENT) { /* checks its inputs itself, before writing */
    rc = fc_experiment_validate(j, 1, pv, dir, j->force, err, errsz);
    if (rc == 0 && out) fprintf(out, "results in %s/\n", dir);
    goto out;
  }
  if (j->type == FC_JOB_MAP && j->map_static && j->contact_given) {
    /* a static map holds each posture: a contact there would be silently left out */
    char at[600];
    fc_job_where(j->src, j->line_contact, at, sizeof at);
    snprintf(err, errsz,
             "%scontact %s: a static map holds each posture (J^T f = tau(t)) and has no contact; the contact is the "
             "compliant set's (set compliant)",
             at, j->contact == FC_CONTACT_WELD ? "weld" : "pin");
    goto out;
  }
  if (j->type == FC_JOB_MAP) { /* the grid is checked, then computed, and only then the folder made */
    fc_forces_opts o;
    fc_forces_opts_default(&m, &o);
    memcpy(o.tlo, lo, sizeof lo);
    memcpy(o.thi, hi, sizeof hi);
    o.contact = j->contact;
    if (j->k_env > 0) o.k_env = j->k_env;
    o.passive = j->passive;
    fc_map mp;
    const fc_map_grid g = {j->mcp_lo,    j->mcp_hi,    j->pip_lo,  j->pip_hi,     j->step_deg,
                           j->dip_fixed, j->dip_ratio, j->dip_deg, j->map_static, j->threads};
    fc_rc r = fc_map_run(&m, &o, &g, &mp, err, errsz);
    if (r == FC_RC_BADINPUT && (j->line_grid || j->line_dip)) { /* the grid or the DIP rule: where it was given */
      char at[600], m2[1024];
      fc_job_where(j->src, strncmp(err, "dip", 3) ? j->line_grid : j->line_dip, at, sizeof at);
      snprintf(m2, sizeof m2, "%s%s", at, err);
      snprintf(err, errsz, "%s", m2);
    }
    if (r) {
      fc_map_free(&mp);
      rc = r;
      goto out;
    }
    if (fc_outdir_begin(&od, dir, j->force, err, errsz)) {
      fc_map_free(&mp);
      goto out;
    }
    fc_progress_note("map: writing the grid and the heat maps");
    rc = FC_RC_IO;
    if (fc_map_write(&m, &mp, &os, pv, od.stage, j->name, err, errsz) || fc_outdir_commit(&od, pv, err, errsz)) {
      fc_map_free(&mp);
      goto out;
    }
    if (j->json && out) {
      fc_json js;
      fc_json_begin(&js, out, 0);
      fc_json_obj(&js, NULL);
      fc_json_int(&js, "postures", mp.nm * mp.np);
      fc_json_int(&js, "failed", mp.nfail);
      fc_json_end(&js);
    }
    if (out && !j->json) fc_map_headline(out, &m, &mp);
    fc_map_free(&mp);
    if (out) fprintf(out, "results in %s/\n", dir);
    rc = FC_RC_OK;
    goto out;
  }
  int write_files = !(j->json && !j->out[0]);
  /* the folder is staged: it appears, complete, only at the end (an interrupted run leaves none) */
  if (write_files && fc_outdir_begin(&od, dir, j->force, err, errsz)) goto out;
  const char *sd = od.stage;
  rc = FC_RC_NOCONV;
  if (j->type == FC_JOB_FORCES) {
    fc_forces_opts o;
    fc_forces_opts_default(&m, &o);
    memcpy(o.q, q, sizeof q);
    memcpy(o.tlo, lo, sizeof lo);
    memcpy(o.thi, hi, sizeof hi);
    o.contact = j->contact;
    if (j->k_env > 0) o.k_env = j->k_env;
    o.passive = j->passive;
    o.ab_mode = j->ab_mode;
    o.ab_deg = j->ab_deg;
    o.nsamples = j->samples;
    o.seed = j->seed;
    o.threads = j->threads;
    o.have_target = j->have_target;
    memcpy(o.target, j->target, sizeof o.target);
    fc_forces r;
    if (fc_forces_run(&m, &o, &r, err, errsz)) {
      fc_forces_free(&r);
      goto out;
    }
    /* the headline on the other sets too (the shipped ones, a fit's posterior draws): its spread */
    if (!r.stat_undefined) {
      r.nsets = 1;
      snprintf(r.set_name[0], sizeof r.set_name[0], "%s", m.name);
      for (int k = 0; k < 6; k++) {
        r.set_ok[0][k] = r.exact_ok[k];
        r.set_val[0][k] = r.exact_ok[k] ? r.exact[k] : 0;
      }
      for (int c = 0; c < os.n; c++) {
        const fc_model *cm = &os.m[c];
        if (cm->nt != m.nt) continue;
        const int s = r.nsets++;
        snprintf(r.set_name[s], sizeof r.set_name[s], "%s", cm->name);
        r.set_ndraw += c >= os.n - os.ndraw;
        fc_forces_opts oc = o;
        for (int t = 0; t < m.nt;
             t++) /* the same scenario: a removed tendon stays removed, the others up to this set's maxima */
          if (oc.thi[t] > oc.tlo[t] && oc.thi[t] == m.fmax[t]) oc.thi[t] = cm->fmax[t];
        for (int k = 0; k < 6; k++) {
          double v = 0;
          const int st = fc_forces_exact_strict(cm, &oc, k, &v);
          r.set_ok[s][k] = st == 0;
          r.set_val[s][k] = st == 0 ? v : 0;
        }
      }
      snprintf(r.set_posterior, sizeof r.set_posterior, "%s", os.posterior);
    }
    if (j->json && out) fc_forces_json(out, &m, &r);
    if (write_files) rc = FC_RC_IO;
    if (write_files && fc_forces_write(&m, &r, pv, sd, j->name, err, errsz)) {
      fc_forces_free(&r);
      goto out;
    }
    if (write_files && !j->json && out) fc_forces_headline(out, &m, &r);
    fc_forces_free(&r);
  } else if (j->type == FC_JOB_REACH) {
    char why[400];
    if (write_files && j->table_hdf5 && !fc_h5_available(why, sizeof why)) { /* known before the solves */
      snprintf(err, errsz, "--table hdf5: %s", why);
      goto out;
    }
    fc_reach r;
    double elo[FC_NT], ehi[FC_NT];
    for (int t = 0; t < FC_NT; t++) {
      elo[t] = 0;
      ehi[t] = t < m.nt && !without[t] ? j->exc_max : 0;
    }
    if (fc_reach_run(&m, j->samples, j->space_excursion, j->space_excursion ? elo : lo, j->space_excursion ? ehi : hi,
                     j->seed, j->threads, &r, err, errsz)) {
      fc_reach_free(&r);
      goto out;
    }
    if (write_files) rc = FC_RC_IO;
    if (write_files) fc_progress_note("reach: writing the tables and figures");
    if (write_files && fc_reach_write(&m, &r, pv, sd, j->name, j->table_hdf5, err, errsz)) {
      fc_reach_free(&r);
      goto out;
    }
    if (j->json && out) {
      fc_json js;
      fc_json_begin(&js, out, 0);
      fc_json_obj(&js, NULL);
      fc_json_int(&js, "samples", r.n);
      fc_json_int(&js, "failed", r.nfail);
      const char *const key[7] = {"hull_mcp_pip_dip_deg3", "occupancy_mcp_pip_dip_deg3", "area_pip_dip_deg2",
                                  "area_mcp_pip_deg2",     "area_ab_mcp_deg2",           "tip_volume_mm3",
                                  "tip_sagittal_mm2"};
      const double val[7] = {r.vol_mpd_deg3, r.occ_mpd_deg3, r.area_pd_deg2, r.area_mp_deg2,
                             r.area_am_deg2, r.vol_tip_mm3,  r.area_sag_mm2};
      for (int q = 0; q < 7; q++) fc_json_numf(&js, key[q], "%.6g", val[q]);
      fc_json_end(&js);
    }
    if (write_files && !j->json && out) fc_reach_headline(out, &m, &r);
    fc_reach_free(&r);
  } else {
    fc_coupling c;
    int rs = j->samples > 0 ? j->samples : 2000;
    if (fc_coupling_run(&m,
                        &(fc_coupling_opts){.fingers = j->fingers,
                                            .pert = j->pert,
                                            .pull_fdp = j->pull_fdp,
                                            .pull_ed = j->pull_ed,
                                            .steps = j->steps,
                                            .seed = j->seed,
                                            .threads = j->threads,
                                            .reach_samples = rs},
                        &c, err, errsz)) {
      fc_coupling_free(&c);
      goto out;
    }
    /* the nominal finger of each other set through the same protocol */
    for (int s = 0; s < os.n && s < FC_SETS_MAX; s++) {
      const fc_perturb none = {0, 0, 0, 0};
      fc_coupling cs;
      char e2[600];
      const int ok = fc_coupling_run(&os.m[s],
                                     &(fc_coupling_opts){.fingers = 1,
                                                         .pert = none,
                                                         .pull_fdp = j->pull_fdp,
                                                         .pull_ed = j->pull_ed,
                                                         .steps = j->steps,
                                                         .seed = j->seed,
                                                         .threads = 1,
                                                         .reach_samples = 0},
                                     &cs, e2, sizeof e2) == 0 &&
                     cs.ok[0] == 1;
      snprintf(c.set_name[c.set_n], sizeof c.set_name[0], "%s", os.m[s].name);
      c.set_slope[c.set_n++] = ok ? cs.slope_nominal : NAN;
      c.set_ndraw += s >= os.n - os.ndraw;
      fc_coupling_free(&cs);
    }
    snprintf(c.set_posterior, sizeof c.set_posterior, "%s", os.posterior);
    if (write_files) rc = FC_RC_IO;
    if (write_files && fc_coupling_write(&m, &c, pv, sd, j->name, err, errsz)) {
      fc_coupling_free(&c);
      goto out;
    }
    if (j->json && out) {
      fc_json js;
      fc_json_begin(&js, out, 0);
      fc_json_obj(&js, NULL);
      fc_json_int(&js, "fingers", c.nf);
      fc_json_numf(&js, "slope_nominal", "%.6g", c.slope_nominal);
      fc_json_numf(&js, "slope_p5", "%.6g", c.slope_p5);
      fc_json_numf(&js, "slope_median", "%.6g", c.slope_med);
      fc_json_numf(&js, "slope_p95", "%.6g", c.slope_p95);
      fc_json_int(&js, "fingers_arm_sign_turned", c.nflip_fingers);
      fc_json_int(&js, "fingers_stiffness_floored", c.nclip_fingers);
      fc_json_end(&js);
    }
    if (write_files && !j->json && out) fc_coupling_headline(out, &m, &c);
    fc_coupling_free(&c);
  }
  rc = FC_RC_IO;
  if (write_files && fc_outdir_commit(&od, pv, err, errsz)) goto out;
  if (write_files && !j->json && out) fprintf(out, "results in %s/\n", dir);
  rc = FC_RC_OK;
out:
  if (rc) fc_outdir_abort(&od);
  fc_sets_free(&os);
  fc_model_free(&m);
  return rc;
}
