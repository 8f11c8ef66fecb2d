/* fc_solve_io.c: a solve as the command line and the explorer describe it; its state as JSON. */
#include "fc_solve_io.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fc_io.h"
#include "fc_posture.h"

static const double DEG = M_PI / 180.0;

static int tendon_arg(const fc_model *m, const char *arg, fc_input in[FC_NT], int seen[FC_NT], char *err, size_t n) {
  char names[160];
  fc_tendon_list(m, names, sizeof names);
  const char *eq = strchr(arg, '=');
  if (!eq) { snprintf(err, n, "'%s': expected TENDON=SPEC (TENDON one of %s)", arg, names); return -1; }
  char name[16];
  size_t k = (size_t)(eq - arg);
  if (k >= sizeof name) k = sizeof name - 1;
  memcpy(name, arg, k); name[k] = 0;
  int t = fc_tendon_index(m, name);
  if (t < 0) { snprintf(err, n, "'%s': unknown tendon '%s' (expected %s)", arg, name, names); return -1; }
  if (seen[t]) { snprintf(err, n, "'%s': tendon %s given twice", arg, name); return -1; }
  seen[t] = 1;
  char msg[200];
  if (fc_input_parse(eq + 1, &in[t], msg, sizeof msg)) { snprintf(err, n, "%s: %s", name, msg); return -1; }
  return 0;
}

int fc_contact_parse(const char *s, fc_load *ld, char *err, size_t n) {
  if (!strcmp(s, "pin")) ld->contact = FC_CONTACT_PIN;
  else if (!strcmp(s, "weld")) ld->contact = FC_CONTACT_WELD;
  else if (!strncmp(s, "plane:", 6)) {
    double v[3];
    const char *p = s + 6;
    for (int i = 0; i < 3; i++) {
      char *e;
      errno = 0;
      v[i] = strtod(p, &e);
      if (e == p || errno || !isfinite(v[i]) || (i < 2 && *e != ',') || (i == 2 && *e)) {
        snprintf(err, n, "contact %s: expected plane:NX,NY,NZ (the surface's outward normal, base frame)", s);
        return -1;
      }
      p = e + 1;
    }
    double norm = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(norm > 1e-12)) { snprintf(err, n, "contact %s: the normal must not be zero", s); return -1; }
    for (int i = 0; i < 3; i++) ld->n[i] = v[i] / norm;
    ld->contact = FC_CONTACT_PLANE;
  } else {
    snprintf(err, n, "contact %s: expected weld, pin or plane:NX,NY,NZ", s);
    return -1;
  }
  return 0;
}

int fc_solve_req_load(const fc_model *m, const fc_solve_req *r, fc_load *ld, char *err, size_t errsz) {
  int seen[FC_NT] = {0};
  fc_load_init(m, ld);
  for (int t = 0; t < r->nspec; t++)
    if (tendon_arg(m, r->specs[t], ld->in, seen, err, errsz)) return -1;
  if (r->lock && (r->from || r->contact)) { snprintf(err, errsz, "solve: lock holds the posture; it does not combine with %s", r->from ? "from" : "contact"); return -1; }
  const char *post = r->lock ? r->lock : r->from;
  if (post && fc_posture_parse(m, post, ld->q_ref, err, errsz)) return -1;
  if (r->contact) {
    if (fc_contact_parse(r->contact, ld, err, errsz)) return -1;
    if (!r->rest || !strcmp(r->rest, "contact")) memcpy(ld->q_rest, ld->q_ref, sizeof ld->q_rest);
  }
  if (r->kenv > 0) ld->k_env = r->kenv;
  if (r->krot > 0) ld->k_rot = r->krot;
  fc_load_prepare(m, ld);
  return 0;
}

static void json_vec(FILE *f, const double *v) { fprintf(f, "[%.10g, %.10g, %.10g]", v[0], v[1], v[2]); }

/* the sensitivities of --sens: d(angle)/dp in deg per unit, d(tip force)/dp, d(tension)/dp */
static void print_sens_json(FILE *f, const fc_model *m, const fc_load *ld, const fc_fitpar *par, const fc_sens *sv) {
  fprintf(f, ",\n \"sensitivities\": {\"method\": \"implicit function theorem (exact Hessian, active limits); partial derivatives of the equilibrium equations by central differences at the fixed state\"");
  for (int k = 0; k < sv->np; k++) {
    fprintf(f, ",\n  \"%s\": {\"d_q_deg\": {", par[k].name);
    for (int j = 0; j < FC_NJ; j++) fprintf(f, "%s\"%s\": %.10g", j ? ", " : "", fc_joint_name[j], sv->dv[k][j] / DEG);
    fprintf(f, "}, \"d_tension_N\": {");
    for (int e = 0; e < m->ne; e++) fprintf(f, "%s\"%s\": %.10g", e ? ", " : "", m->el[e].name, sv->dT[k][e]);
    fprintf(f, "}, \"d_excursion_mm\": {");
    for (int t = 0; t < m->nt; t++) fprintf(f, "%s\"%s\": %.10g", t ? ", " : "", m->tname[t], sv->dxin[k][t]);
    fprintf(f, "}");
    if (ld->contact) { fprintf(f, ", \"d_tip_force_measured_N\": "); json_vec(f, sv->dtip[k]); }
    fprintf(f, "}");
  }
  fprintf(f, "}");
}

void fc_state_json(FILE *f, const fc_model *m, const fc_load *ld, const fc_state *st, const char *command, const fc_fitpar *par,
                   const fc_sens *sv) {
  const fc_netout *o = &st->net;
  fprintf(f, "{\"fingercap\": \"%s\", \"model\": \"%s\", \"params_checksum\": \"fnv1a64:%016llx\",\n", FC_VERSION, m->name, (unsigned long long)m->checksum);
  fprintf(f, " \"command\": \"");
  for (const char *p = command ? command : ""; *p; p++) { if (*p == '"' || *p == '\\') fputc('\\', f); fputc(*p, f); }
  fprintf(f, "\",\n \"q_deg\": {");
  for (int j = 0; j < FC_NJ; j++) fprintf(f, "%s\"%s\": %.10g", j ? ", " : "", fc_joint_name[j], st->v[j] / DEG);
  fprintf(f, "},\n \"tension_N\": {");
  for (int k = 0; k < m->ne; k++) fprintf(f, "%s\"%s\": %.10g", k ? ", " : "", m->el[k].name, o->T[k]);
  double ps, ts;
  fc_net_slips(m, o, &ps, &ts);
  fprintf(f, "},\n \"proximal_slip_N\": %.10g, \"terminal_slip_N\": %.10g,\n \"slack_mm\": {", ps, ts);
  for (int k = 0; k < m->ne; k++) fprintf(f, "%s\"%s\": %.10g", k ? ", " : "", m->el[k].name, o->delta[k] < 0 ? -o->delta[k] : 0.0);
  fprintf(f, "},\n \"moment_arm_mm\": {");
  for (int k = 0; k < m->ne; k++) {
    fprintf(f, "%s\"%s\": {", k ? ", " : "", m->el[k].name);
    int first = 1;
    for (int j = 0; j < FC_NJ; j++)
      if (m->el[k].cross[j].form != FC_FORM_NONE) { fprintf(f, "%s\"%s\": %.10g", first ? "" : ", ", fc_joint_name[j], o->r[k][j]); first = 0; }
    fprintf(f, "}");
  }
  fprintf(f, "},\n \"excursion_mm\": {");
  for (int t = 0; t < m->nt; t++) fprintf(f, "%s\"%s\": %.10g", t ? ", " : "", m->tname[t], o->xin[t]);
  fprintf(f, "},\n \"tip_mm\": ");
  json_vec(f, o->kin.tip);
  if (ld->contact) {
    fprintf(f, ",\n \"contact\": \"%s\", \"k_env_N_per_mm\": %g, \"k_rot_Nmm_per_rad\": %g", fc_contact_name[ld->contact], ld->k_env, ld->k_rot);
    fprintf(f, ",\n \"tip_force_N\": {\"base\": "); json_vec(f, st->ft_base);
    fprintf(f, ", \"distal\": "); json_vec(f, st->ft_dist);
    fprintf(f, "},\n \"tip_force_measured_N\": {\"base\": "); json_vec(f, st->f_base);
    fprintf(f, ", \"distal\": "); json_vec(f, st->f_dist);
    fprintf(f, "}");
    if (ld->contact == FC_CONTACT_WELD) {
      fprintf(f, ",\n \"tip_moment_Nmm\": {\"base\": "); json_vec(f, st->mt_base);
      fprintf(f, ", \"distal\": "); json_vec(f, st->mt_dist);
      fprintf(f, "}");
    }
  } else {
    fprintf(f, ",\n \"tip_force_N\": null");
  }
  fprintf(f, ",\n \"reaction_Nmm\": {");
  for (int j = 0; j < FC_NJ; j++) fprintf(f, "%s\"%s\": %.10g", j ? ", " : "", fc_joint_name[j], st->reaction[j]);
  fprintf(f, "},\n \"on_limit\": {");
  for (int j = 0; j < FC_NJ; j++) fprintf(f, "%s\"%s\": \"%s\"", j ? ", " : "", fc_joint_name[j],
                                          st->info.on_limit[j] == 0 ? "none" : st->info.on_limit[j] == 2 ? "ab_coupling" : st->info.on_limit[j] < 0 ? "lower" : "upper");
  fprintf(f, "},\n \"converged\": %s, \"status\": \"%s\", \"iterations\": %d, \"continuation_steps\": %d,\n",
          st->info.status == FC_CONVERGED ? "true" : "false", fc_status_str(st->info.status), st->info.iterations, st->info.steps);
  fprintf(f, " \"residual\": %.6g, \"residual_joint_Nmm\": %.6g, \"residual_node_N\": %.6g, \"snap_through\": %s",
          st->info.residual_joint > st->info.residual_node ? st->info.residual_joint : st->info.residual_node,
          st->info.residual_joint, st->info.residual_node, st->info.snap ? "true" : "false");
  if (sv && sv->np > 0) print_sens_json(f, m, ld, par, sv);
  fprintf(f, "}\n");
}

