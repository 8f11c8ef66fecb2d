/* fc_state.c: a solve as the command line and the explorer describe it; its state as JSON. */
#include "fc_ini.h"
#include "fc_state.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fc_io.h"
#include "fc_json.h"
#include "fc_posture.h"

static const double DEG = M_PI / 180.0;

static int tendon_arg(const fc_model *m, const char *arg, fc_input in[FC_NT], int seen[FC_NT], char *err, size_t n) {
  char names[160]; /* the model's tendons, listed only for a message (a solve's cost otherwise) */
  const char *eq = strchr(arg, '=');
  if (!eq) {
    fc_tendon_list(m, names, sizeof names);
    snprintf(err, n, "'%s': expected TENDON=SPEC (TENDON one of %s)", arg, names);
    return -1;
  }
  char name[16];
  size_t k = (size_t)(eq - arg);
  if (k >= sizeof name) k = sizeof name - 1;
  memcpy(name, arg, k);
  name[k] = 0;
  int t = fc_tendon_index(m, name);
  if (t < 0) {
    fc_tendon_list(m, names, sizeof names);
    snprintf(err, n, "'%s': unknown tendon '%s' (expected %s)", arg, name, names);
    return -1;
  }
  if (seen[t]) {
    snprintf(err, n, "'%s': tendon %s given twice", arg, name);
    return -1;
  }
  seen[t] = 1;
  char msg[200];
  if (fc_input_parse(eq + 1, &in[t], msg, sizeof msg)) {
    snprintf(err, n, "%s: %s", name, msg);
    return -1;
  }
  return 0;
}

int fc_state_contact_parse(const char *s, fc_load *ld, char *err, size_t n) {
  if (!strcmp(s, "pin")) ld->contact = FC_CONTACT_PIN;
  else if (!strcmp(s, "weld")) ld->contact = FC_CONTACT_WELD;
  else if (!strncmp(s, "plane:", 6)) {
    double v[3];
    const char *p = s + 6;
    for (int i = 0; i < 3; i++) {
      char *e;
      errno = 0;
      v[i] = fc_ini_strtod(p, &e);
      if (e == p || errno || !isfinite(v[i]) || (i < 2 && *e != ',') || (i == 2 && *e)) {
        snprintf(err, n, "contact %s: expected plane:NX,NY,NZ (the surface's outward normal, base frame)", s);
        return -1;
      }
      p = e + 1;
    }
    double norm = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(norm > 1e-12)) {
      snprintf(err, n, "contact %s: the normal must not be zero", s);
      return -1;
    }
    for (int i = 0; i < 3; i++) ld->n[i] = v[i] / norm;
    ld->contact = FC_CONTACT_PLANE;
  } else {
    snprintf(err, n, "contact %s: expected weld, pin or plane:NX,NY,NZ", s);
    return -1;
  }
  return 0;
}

int fc_state_req_load(const fc_model *m, const fc_solve_req *r, fc_load *ld, char *err, size_t errsz) {
  int seen[FC_NT] = {0};
  fc_load_init(m, ld);
  for (int t = 0; t < r->nspec; t++)
    if (tendon_arg(m, r->specs[t], ld->in, seen, err, errsz)) return -1;
  if (r->lock && (r->from || r->contact)) {
    snprintf(err, errsz, "solve: lock holds the posture; it does not combine with %s", r->from ? "from" : "contact");
    return -1;
  }
  const char *post = r->lock ? r->lock : r->from;
  if (post && r->q) memcpy(ld->q_ref, r->q, sizeof ld->q_ref);
  else if (post && fc_posture_parse(m, post, ld->q_ref, err, errsz)) return -1;
  if (r->contact) {
    if (fc_state_contact_parse(r->contact, ld, err, errsz)) return -1;
    if (!r->rest || !strcmp(r->rest, "contact")) memcpy(ld->q_rest, ld->q_ref, sizeof ld->q_rest);
  }
  if (r->kenv > 0) ld->k_env = r->kenv;
  if (r->krot > 0) ld->k_rot = r->krot;
  fc_load_prepare(m, ld);
  return 0;
}

/* the sensitivities of --sens: d(angle)/dp in deg per unit, d(tip force)/dp, d(tension)/dp */
static void sens_json(fc_json *j, const fc_model *m, const fc_load *ld, const fc_fitpar *par, const fc_sens *sv) {
  fc_json_obj(j, "sensitivities");
  fc_json_str(j, "method",
              "implicit function theorem (exact Hessian, active limits); partial derivatives of the equilibrium "
              "equations by central differences at the fixed state");
  for (int k = 0; k < sv->np; k++) {
    fc_json_obj(j, par[k].name);
    fc_json_obj(j, "d_q_deg");
    for (int q = 0; q < FC_NJ; q++) fc_json_num(j, fc_joint_name[q], sv->dv[k][q] / DEG);
    fc_json_end(j);
    fc_json_obj(j, "d_tension_N");
    for (int e = 0; e < m->ne; e++) fc_json_num(j, m->el[e].name, sv->dT[k][e]);
    fc_json_end(j);
    fc_json_obj(j, "d_excursion_mm");
    for (int t = 0; t < m->nt; t++) fc_json_num(j, m->tname[t], sv->dxin[k][t]);
    fc_json_end(j);
    if (ld->contact) fc_json_vec(j, "d_tip_force_measured_N", sv->dtip[k], 3);
    fc_json_end(j);
  }
  fc_json_end(j);
}

/* a base-frame and a distal-frame vector */
static void frames(fc_json *j, const char *key, const double *base, const double *dist) {
  fc_json_obj(j, key);
  fc_json_vec(j, "base", base, 3);
  fc_json_vec(j, "distal", dist, 3);
  fc_json_end(j);
}

void fc_state_json(FILE *f, const fc_model *m, const fc_load *ld, const fc_state *st, const char *command,
                   const fc_fitpar *par, const fc_sens *sv) {
  fc_json js;
  fc_json_begin(&js, f, 1);
  fc_json_obj(&js, NULL);
  fc_state_json_fields(&js, m, ld, st, command, par, sv);
  fc_json_end(&js);
}

void fc_state_json_fields(fc_json *j, const fc_model *m, const fc_load *ld, const fc_state *st, const char *command,
                          const fc_fitpar *par, const fc_sens *sv) {
  const fc_netout *o = &st->net;
  char sum[40];
  snprintf(sum, sizeof sum, "fnv1a64:%016llx", (unsigned long long)m->checksum);
  fc_json_str(j, "fingercap", FC_VERSION);
  fc_json_str(j, "model", m->name);
  fc_json_str(j, "params_checksum", sum);
  fc_json_str(j, "command", command ? command : "");
  fc_json_obj(j, "q_deg");
  for (int q = 0; q < FC_NJ; q++) fc_json_num(j, fc_joint_name[q], st->v[q] / DEG);
  fc_json_end(j);
  fc_json_obj(j, "tension_N");
  for (int k = 0; k < m->ne; k++) fc_json_num(j, m->el[k].name, o->T[k]);
  fc_json_end(j);
  /* every input tendon's maximal force beside its tension, and those the load drives above it */
  fc_json_obj(j, "fmax_N");
  for (int t = 0; t < m->nt; t++) fc_json_num(j, m->tname[t], m->fmax[t]);
  fc_json_end(j);
  unsigned over = fc_net_over_fmax(m, o->T);
  fc_json_arr(j, "over_fmax");
  for (int t = 0; t < m->nt; t++)
    if (over >> t & 1u) fc_json_str(j, NULL, m->tname[t]);
  fc_json_end(j);
  double ps, ts;
  fc_net_slips(m, o, &ps, &ts);
  fc_json_num(j, "proximal_slip_N", ps);
  fc_json_num(j, "terminal_slip_N", ts);
  fc_json_obj(j, "slack_mm");
  for (int k = 0; k < m->ne; k++) fc_json_num(j, m->el[k].name, o->delta[k] < 0 ? -o->delta[k] : 0.0);
  fc_json_end(j);
  fc_json_obj(j, "moment_arm_mm");
  for (int k = 0; k < m->ne; k++) {
    fc_json_obj(j, m->el[k].name);
    for (int q = 0; q < FC_NJ; q++)
      if (m->el[k].cross[q].form != FC_FORM_NONE) fc_json_num(j, fc_joint_name[q], o->r[k][q]);
    fc_json_end(j);
  }
  fc_json_end(j);
  fc_json_obj(j, "excursion_mm");
  for (int t = 0; t < m->nt; t++) fc_json_num(j, m->tname[t], o->xin[t]);
  fc_json_end(j);
  fc_json_vec(j, "tip_mm", o->kin.tip, 3);
  if (ld->contact) {
    fc_json_str(j, "contact", fc_contact_name[ld->contact]);
    fc_json_numf(j, "k_env_N_per_mm", "%g", ld->k_env);
    fc_json_numf(j, "k_rot_Nmm_per_rad", "%g", ld->k_rot);
    frames(j, "tip_force_N", st->ft_base, st->ft_dist);
    frames(j, "tip_force_measured_N", st->f_base, st->f_dist);
    if (ld->contact == FC_CONTACT_WELD) frames(j, "tip_moment_Nmm", st->mt_base, st->mt_dist);
  } else fc_json_null(j, "tip_force_N");
  fc_json_obj(j, "reaction_Nmm");
  for (int q = 0; q < FC_NJ; q++) fc_json_num(j, fc_joint_name[q], st->reaction[q]);
  fc_json_end(j);
  fc_json_obj(j, "on_limit");
  for (int q = 0; q < FC_NJ; q++)
    fc_json_str(j, fc_joint_name[q],
                st->info.on_limit[q] == 0   ? "none"
                : st->info.on_limit[q] == 2 ? "ab_coupling"
                : st->info.on_limit[q] < 0  ? "lower"
                                            : "upper");
  fc_json_end(j);
  fc_json_bool(j, "converged", st->info.status == FC_CONVERGED);
  fc_json_str(j, "status", fc_solve_status_str(st->info.status));
  fc_json_int(j, "iterations", st->info.iterations);
  fc_json_int(j, "continuation_steps", st->info.steps);
  fc_json_numf(j, "residual", "%.6g",
               st->info.residual_joint > st->info.residual_node ? st->info.residual_joint : st->info.residual_node);
  fc_json_numf(j, "residual_joint_Nmm", "%.6g", st->info.residual_joint);
  fc_json_numf(j, "residual_node_N", "%.6g", st->info.residual_node);
  fc_json_bool(j, "snap_through", st->info.snap);
  if (sv && sv->np > 0) sens_json(j, m, ld, par, sv);
}
