/* fc_fit_par.c: the parameters a fit can free, by name, and how a vector of their values is put
 * into a model. Names: ELEMENT.K (stiffness), ELEMENT.JOINT and ELEMENT.JOINT.2 (a crossing's
 * first and second coefficient), ELEMENT.JOINT.scale (its moment arm scaled at every angle),
 * joint.JOINT.K, joint.JOINT.rest_deg, joint.JOINT.pA|pB|pqa|pC|pD|pqb (the passive double exponential's
 * coefficients: N mm, 1/rad, deg), TENDON.fmax, segment.proximal|middle|distal,
 * contact.k_env, contact.k_rot, ELEMENT.JOINT.per_JOINT2 (the ratio of the element's arms at two joints, at
 * their rest angles: FDP's P.dip.per_pip), and group.NAME (one multiplier of several of these).
 * A parameter is also named as the parameter file spells it, SECTION.ITEM.KEY: joint.pip.stiffness_Nmm_per_rad
 * is joint.pip.K, tendon.FDP.max_force_N is FDP.fmax, element.EP3.stiffness_N_per_mm is EP3.K, element.P.mcp
 * is P.mcp, model.contact_stiffness_N_per_mm is contact.k_env: the short names are declared in the file's
 * field table (fc_model_fields' par), beside the key they stand for. */
#include "fc_fit.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const double DEG = M_PI / 180.0;
static const char *const seg_name[3] = {"proximal", "middle", "distal"};

/* an element's moment arm at joint j's rest angle */
static double arm_at_rest(const fc_model *m, int el, int j) {
  double e, r, dr;
  fc_cross_eval(&m->el[el].cross[j], m->q0[j], &e, &r, &dr);
  return r;
}

double fc_fit_par_arm_ratio(const fc_model *m, int el, int j, int j2) {
  const double b = arm_at_rest(m, el, j2);
  return b != 0 ? arm_at_rest(m, el, j) / b : NAN;
}

static double value_of(const fc_model *m, fc_pkind k, int el, int j, int idx) {
  switch (k) {
  case FC_P_ARM_RATIO: return fc_fit_par_arm_ratio(m, el, j, idx);
  case FC_P_ELEM_K: return m->el[el].K;
  case FC_P_CROSS0: return m->el[el].cross[j].p[0];
  case FC_P_CROSS1: return m->el[el].cross[j].p[1];
  case FC_P_JOINT_K: return m->kj[j];
  case FC_P_JOINT_REST: return m->q0[j] / DEG;
  case FC_P_JOINT_PAS: return (idx == 2 || idx == 5) ? m->pas[j][idx] / DEG : m->pas[j][idx];
  case FC_P_FMAX: return m->fmax[idx];
  case FC_P_SEGMENT: return m->seg[idx];
  case FC_P_KENV: return m->k_env;
  case FC_P_KROT: return m->k_rot;
  default: return 1; /* multipliers */
  }
}

/* the short name of a key of the parameter file's field table in section sec (NULL: not one, or none) */
static const char *short_of(const char *sec, const char *key) {
  for (int k = 0; k < fc_model_nfields; k++)
    if (!strcmp(fc_model_fields[k].section, sec) && !strcmp(fc_model_fields[k].key, key)) return fc_model_fields[k].par;
  return NULL;
}

/* a name in the parameter file's spelling (SECTION.ITEM.KEY) rewritten to its short name; others copied */
static void from_file_spelling(const char *name, char *out, size_t n) {
  snprintf(out, n, "%s", name);
  const int elem = !strncmp(name, "element.", 8), tend = !strncmp(name, "tendon.", 7);
  const char *rest = elem ? name + 8 : tend ? name + 7 : name;
  const char *d1 = strchr(rest, '.');
  if (!d1) return;
  const char *par;
  if (!strncmp(name, "model.", 6)) {
    if ((par = short_of("model", name + 6))) snprintf(out, n, "%s", par);
    return;
  }
  if (!strncmp(name, "joint.", 6)) {
    const char *d2 = strchr(d1 + 1, '.');
    if (d2 && (par = short_of("joint", d2 + 1))) snprintf(out, n, "%.*s%s", (int)(d2 + 1 - name), name, par);
    return;
  }
  if ((par = short_of(tend ? "tendon" : "element", d1 + 1)) || (!elem && (par = short_of("tendon", d1 + 1))))
    snprintf(out, n, "%.*s%s", (int)(d1 + 1 - rest), rest, par);
  else if (elem || tend) snprintf(out, n, "%s", rest);
}

/* one plain (non-group) name */
static int resolve_plain(const fc_model *m, const char *given, fc_pkind *kind, int *el, int *jt, int *idx, char *err,
                         size_t errsz) {
  char name[128];
  from_file_spelling(given, name, sizeof name);
  char a[64] = "", b[64] = "", c[64] = "";
  *el = *jt = *idx = -1;
  const char *d1 = strchr(name, '.');
  if (!d1 || strlen(name) >= 64) goto bad;
  snprintf(a, sizeof a, "%.*s", (int)(d1 - name), name);
  const char *d2 = strchr(d1 + 1, '.');
  if (d2) {
    snprintf(b, sizeof b, "%.*s", (int)(d2 - d1 - 1), d1 + 1);
    snprintf(c, sizeof c, "%s", d2 + 1);
  } else snprintf(b, sizeof b, "%s", d1 + 1);
  if (strchr(c, '.')) goto bad;
  if (!strcmp(a, "joint")) {
    *jt = fc_joint_index(b);
    if (*jt < 0) {
      snprintf(err, errsz, "'%s': unknown joint '%s' (ab, mcp, pip, dip)", given, b);
      return -1;
    }
    if (!strcmp(c, "K")) *kind = FC_P_JOINT_K;
    else if (!strcmp(c, "rest_deg")) *kind = FC_P_JOINT_REST;
    else {
      static const char *const pn[6] = {"pA", "pB", "pqa", "pC", "pD", "pqb"};
      for (int i = 0; i < 6; i++)
        if (!strcmp(c, pn[i])) {
          *kind = FC_P_JOINT_PAS;
          *idx = i;
          return 0;
        }
      snprintf(err, errsz,
               "'%s': a joint parameter is joint.JOINT.K (stiffness_Nmm_per_rad), joint.JOINT.rest_deg or a passive "
               "coefficient joint.JOINT.pA|pB|pqa|pC|pD|pqb",
               given);
      return -1;
    }
    return 0;
  }
  if (!strcmp(a, "segment")) {
    for (int i = 0; i < 3; i++)
      if (!strcmp(b, seg_name[i]) && !c[0]) {
        *kind = FC_P_SEGMENT;
        *idx = i;
        return 0;
      }
    snprintf(err, errsz, "'%s': expected segment.proximal, segment.middle or segment.distal", given);
    return -1;
  }
  if (!strcmp(a, "contact")) {
    if (!strcmp(b, "k_env") && !c[0]) {
      *kind = FC_P_KENV;
      return 0;
    }
    if (!strcmp(b, "k_rot") && !c[0]) {
      *kind = FC_P_KROT;
      return 0;
    }
    snprintf(err, errsz, "'%s': expected contact.k_env or contact.k_rot", given);
    return -1;
  }
  int t = fc_tendon_index(m, a);
  if (t >= 0 && !strcmp(b, "fmax") && !c[0]) {
    *kind = FC_P_FMAX;
    *idx = t;
    return 0;
  }
  int e = fc_element_index(m, a);
  if (e < 0) {
    snprintf(err, errsz, "'%s': '%s' is no element of model %s, tendon (with .fmax), joint, segment, contact or group",
             given, a, m->name);
    return -1;
  }
  *el = e;
  if (!strcmp(b, "K") && !c[0]) {
    *kind = FC_P_ELEM_K;
    return 0;
  }
  int j = fc_joint_index(b);
  if (j < 0) {
    snprintf(err, errsz, "'%s': expected %s.K or %s.JOINT[.2|.scale] with JOINT ab, mcp, pip or dip", given, a, a);
    return -1;
  }
  *jt = j;
  const fc_cross *cr = &m->el[e].cross[j];
  if (cr->form == FC_FORM_NONE) {
    snprintf(err, errsz, "'%s': element %s does not cross joint %s in model %s", given, a, b, m->name);
    return -1;
  }
  if (!c[0]) {
    if (cr->form == FC_FORM_TABLE) {
      snprintf(err, errsz, "'%s': a table crossing has no coefficient; free %s.%s.scale", given, a, b);
      return -1;
    }
    *kind = FC_P_CROSS0;
    return 0;
  }
  if (!strcmp(c, "2")) {
    if (cr->form == FC_FORM_CONST || cr->form == FC_FORM_TABLE) {
      snprintf(err, errsz, "'%s': the crossing of %s at %s has one coefficient (use %s.%s or .scale)", given, a, b, a,
               b);
      return -1;
    }
    *kind = FC_P_CROSS1;
    return 0;
  }
  if (!strcmp(c, "scale")) {
    *kind = FC_P_CROSS_SCALE;
    return 0;
  }
  if (!strncmp(c, "per_", 4)) {
    const int j2 = fc_joint_index(c + 4);
    if (j2 < 0 || j2 == j || m->el[e].cross[j2].form == FC_FORM_NONE) {
      snprintf(err, errsz, "'%s': a ratio %s.%s.per_JOINT2 needs another joint %s crosses", given, a, b, a);
      return -1;
    }
    if (!(fabs(fc_fit_par_arm_ratio(m, e, j, j2)) > 0)) {
      snprintf(err, errsz, "'%s': %s's arm at the %s is 0 at its rest angle: no ratio", given, a, c + 4);
      return -1;
    }
    *kind = FC_P_ARM_RATIO;
    *idx = j2;
    return 0;
  }
bad:
  snprintf(err, errsz,
           "'%s': not a parameter name (ELEMENT.K, ELEMENT.JOINT[.2|.scale], joint.JOINT.K|rest_deg, TENDON.fmax, "
           "segment.S, contact.k_env|k_rot, group.NAME, or as the parameter file spells it: "
           "joint.JOINT.stiffness_Nmm_per_rad, tendon.T.max_force_N, element.E.stiffness_N_per_mm ...)",
           given);
  return -1;
}

int fc_fit_par_resolve(const fc_model *m, const char *name, fc_fitpar *p, char *err, size_t errsz) {
  snprintf(p->name, sizeof p->name, "%s", name);
  if (!strncmp(name, "group.", 6)) {
    if (p->nmem < 1) {
      snprintf(err, errsz, "'%s': no [group %s] section lists its members", name, name + 6);
      return -1;
    }
    p->kind = FC_P_GROUP;
    for (int i = 0; i < p->nmem; i++) {
      if (!strncmp(p->mem_name[i], "group.", 6)) {
        snprintf(err, errsz, "group %s: a member cannot be a group (%s)", name + 6, p->mem_name[i]);
        return -1;
      }
      if (resolve_plain(m, p->mem_name[i], &p->mem_kind[i], &p->mem_el[i], &p->mem_joint[i], &p->mem_idx[i], err,
                        errsz))
        return -1;
      if (p->mem_kind[i] == FC_P_JOINT_REST ||
          (p->mem_kind[i] == FC_P_JOINT_PAS && (p->mem_idx[i] == 2 || p->mem_idx[i] == 5))) {
        snprintf(err, errsz, "group %s: an angle cannot be scaled (%s)", name + 6, p->mem_name[i]);
        return -1;
      }
    }
    p->base = 1;
    return 0;
  }
  if (resolve_plain(m, name, &p->kind, &p->el, &p->joint, &p->idx, err, errsz)) return -1;
  p->base = value_of(m, p->kind, p->el, p->joint, p->idx);
  return 0;
}

static void put(fc_model *m, fc_pkind k, int el, int j, int idx, double v) {
  switch (k) {
  case FC_P_ELEM_K: m->el[el].K = v; break;
  case FC_P_CROSS0: m->el[el].cross[j].p[0] = v; break;
  case FC_P_CROSS1: m->el[el].cross[j].p[1] = v; break;
  case FC_P_JOINT_K: m->kj[j] = v; break;
  case FC_P_JOINT_REST: m->q0[j] = v * DEG; break;
  case FC_P_JOINT_PAS: m->pas[j][idx] = (idx == 2 || idx == 5) ? v * DEG : v; break;
  case FC_P_FMAX: m->fmax[idx] = v; break;
  case FC_P_SEGMENT: m->seg[idx] = v; break;
  case FC_P_KENV: m->k_env = v; break;
  case FC_P_KROT: m->k_rot = v; break;
  default: break;
  }
}

/* multiply one plain parameter by s */
static void scale(fc_model *m, fc_pkind k, int el, int j, int idx, double s) {
  if (k == FC_P_CROSS_SCALE) {
    fc_cross_scale(&m->el[el].cross[j], s);
    return;
  }
  if (k == FC_P_CROSS0 || k == FC_P_CROSS1) {
    fc_cross_scale(&m->el[el].cross[j], s);
    return;
  } /* the arm, both coefficients */
  put(m, k, el, j, idx, s * value_of(m, k, el, j, idx));
}

static int apply(const fc_model *base, const fc_fitpar *par, int np, const double *p, fc_model *dst, int member,
                 char *err, size_t errsz);
int fc_fit_par_apply(const fc_model *base, const fc_fitpar *par, int np, const double *p, fc_model *dst, char *err,
                     size_t errsz) {
  return apply(base, par, np, p, dst, 0, err, errsz);
}
int fc_fit_par_member(const fc_model *base, const fc_fitpar *par, int np, const double *p, fc_model *dst, char *err,
                      size_t errsz) {
  return apply(base, par, np, p, dst, 1, err, errsz);
}

static int apply(const fc_model *base, const fc_fitpar *par, int np, const double *p, fc_model *dst, int member,
                 char *err, size_t errsz) {
  memcpy(dst, base, sizeof *dst);
  for (int e = 0; e < dst->ne; e++)
    for (int j = 0; j < FC_NJ; j++) dst->el[e].cross[j].interp = NULL;
  // direct values first
  for (int k = 0; k < np; k++)
    if (par[k].kind != FC_P_GROUP && par[k].kind != FC_P_CROSS_SCALE)
      put(dst, par[k].kind, par[k].el, par[k].joint, par[k].idx, p[k]);
  // then the multipliers
  for (int k = 0; k < np; k++) {
    if (par[k].kind == FC_P_CROSS_SCALE) scale(dst, par[k].kind, par[k].el, par[k].joint, par[k].idx, p[k]);
    if (par[k].kind == FC_P_GROUP)
      for (int i = 0; i < par[k].nmem; i++)
        scale(dst, par[k].mem_kind[i], par[k].mem_el[i], par[k].mem_joint[i], par[k].mem_idx[i], p[k]);
  }
  // last the arm ratios: the joint's crossing scaled to the ratio of the arms the others left
  for (int k = 0; k < np; k++)
    if (par[k].kind == FC_P_ARM_RATIO) {
      const double cur = fc_fit_par_arm_ratio(dst, par[k].el, par[k].joint, par[k].idx);
      if (isfinite(cur) && cur != 0) fc_cross_scale(&dst->el[par[k].el].cross[par[k].joint], p[k] / cur);
    }
  if ((member ? fc_model_finish_member : fc_model_finish)(dst, err, errsz)) {
    fc_model_free(dst);
    return -1;
  }
  return 0;
}
