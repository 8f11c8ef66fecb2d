/* fc_model_file.c: reading a parameter file (the INI text that fc_model_print writes) through inih.
 * The file holds a complete set, the network table included, so it can change the topology.
 * Errors name the file, the line and the field, and say what was expected. */
#include "fc_model.h"

#include <ctype.h>
#include <stddef.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_paths.h"

#include "fc_ini.h"

static const double DEG = M_PI / 180.0;

#define M_(f) offsetof(fc_model, f)
#define J_(f) offsetof(fc_model, f), sizeof(double)
const fc_pfield fc_model_fields[] = {
    {"model", "node_mass_mg", FC_PF_NUM, M_(node_mass), 0, 1e-9, 1e9, 1e-9, 1e9, "mg", NULL},
    {"model", "node_damping_Ns_per_mm", FC_PF_NUM, M_(node_damping), 0, 1, 0, 0, 1e6, "N s/mm", NULL},
    {"model", "soft_stiffness_N_per_mm", FC_PF_NUM, M_(K_soft), 0, 1, 0, 1e-9, 1e6, "N/mm", NULL},
    {"model", "min_tension_N", FC_PF_NUM, M_(fmin), 0, 1, 0, 1e-9, 10, "N", NULL},
    {"model", "ab_coupling", FC_PF_ONOFF, M_(ab_coupling), 0, 1, 0, 0, 1, "", NULL},
    {"model", "ab_full_below_mcp_deg", FC_PF_NUM, M_(ab_full_mcp), 0, M_PI / 180.0, 0, -180, 180, "deg", NULL},
    {"model", "ab_end_mcp_deg", FC_PF_NUM, M_(ab_end_mcp), 0, M_PI / 180.0, 0, -180, 180, "deg", NULL},
    {"model", "ab_end_limit_deg", FC_PF_NUM, M_(ab_end_lim), 0, M_PI / 180.0, 0, 0, 180, "deg", NULL},
    {"model", "friction", FC_PF_ONOFF, M_(friction), 0, 1, 0, 0, 1, "", NULL},
    {"model", "contact_stiffness_N_per_mm", FC_PF_NUM, M_(k_env), 0, 1, 0, 1e-6, 1e7, "N/mm", "contact.k_env"},
    {"model", "weld_rot_stiffness_Nmm_per_rad", FC_PF_NUM, M_(k_rot), 0, 1, 0, 1e-6, 1e10, "N mm/rad", "contact.k_rot"},
    {"model", "rom_stop_stiffness_Nmm_per_rad", FC_PF_NUM, M_(k_stop), 0, 1, 0, 1e-6, 1e12, "N mm/rad", NULL},
    {"solver", "tol_joint_Nmm", FC_PF_NUM, M_(tol_joint), 0, 1, 0, 1e-15, 1e3, "N mm", NULL},
    {"solver", "tol_node_N", FC_PF_NUM, M_(tol_node), 0, 1, 0, 1e-15, 1e3, "N", NULL},
    {"solver", "max_iter", FC_PF_INT, M_(max_iter), 0, 1, 0, 1, 1e6, "iterations", NULL},
    {"solver", "continuation_max_step_deg", FC_PF_NUM, M_(cont_dq_max), 0, M_PI / 180.0, 0, 1e-6, 180, "deg", NULL},
    {"solver", "continuation_min_step", FC_PF_NUM, M_(cont_h_min), 0, 1, 0, 1e-15, 0.5, "fraction of the load", NULL},
    {"joint", "rest_deg", FC_PF_NUM, J_(q0), M_PI / 180.0, 0, -180, 180, "deg", "rest_deg"},
    {"joint", "stiffness_Nmm_per_rad", FC_PF_NUM, J_(kj), 1, 0, 1e-9, 1e9, "N mm/rad", "K"},
    {"joint", "damping_Nmms_per_rad", FC_PF_NUM, J_(bj), 1, 0, 0, 1e9, "N mm s/rad", NULL},
    {"joint", "inertia_gmm2", FC_PF_NUM, J_(Ij), 1e-6, 1e6, 1e-9, 1e9, "g mm^2", NULL},
    {"joint", "min_deg", FC_PF_NUM, J_(qmin), M_PI / 180.0, 0, -180, 180, "deg", NULL},
    {"joint", "max_deg", FC_PF_NUM, J_(qmax), M_PI / 180.0, 0, -180, 180, "deg", NULL},
    {"joint", "friction_c_Nmm", FC_PF_NUM, J_(fric_c), 1, 0, 0, 1e6, "N mm", NULL},
    {"joint", "friction_mus_mm", FC_PF_NUM, J_(fric_mus), 1, 0, 0, 100, "mm", NULL},
    {"joint", "friction_muk_mm", FC_PF_NUM, J_(fric_muk), 1, 0, 0, 100, "mm", NULL},
    {"tendon", "max_force_N", FC_PF_NUM, J_(fmax), 1, 0, 1e-6, 1e5, "N", "fmax"},
    {"element", "stiffness_N_per_mm", FC_PF_NUM, offsetof(fc_model, el) + offsetof(fc_element, K), sizeof(fc_element),
     1, 0, 1e-9, 1e6, "N/mm", "K"},
};
const int fc_model_nfields = (int)(sizeof fc_model_fields / sizeof fc_model_fields[0]);
#undef M_
#undef J_

typedef struct {
  fc_ini ini; /* first: the handler's user pointer is this struct */
  fc_model *m;
  /* what was seen, for the "missing" check, and where */
  int seen_model, seen_nodes, seen_segments;
  int seen_joint[FC_NJ], joint_line[FC_NJ], rest_line[FC_NJ];
  int seen_tendon[FC_NT];
  int tendon_line[FC_NT];
  int el_line[FC_MAXE], el_has[FC_MAXE]; /* bit 0 from, 1 to, 2 stiffness */
  int cross_line[FC_MAXE][FC_NJ];
  char el_from[FC_MAXE][FC_NAMELEN], el_to[FC_MAXE][FC_NAMELEN], el_origin[FC_MAXE][FC_NAMELEN];
  int name_line;
} loader;

static int fail(loader *L, const char *section, const char *name, const char *value, const char *what) {
  return fc_ini_fail(&L->ini, section, name, value, what);
}

/* a number within lo..hi (in the unit named) */
static int num(loader *L, const char *sec, const char *name, const char *v, double *out, double lo, double hi,
               const char *unit) {
  double x;
  char what[128];
  if (fc_ini_number(v, &x)) {
    snprintf(what, sizeof what, "expected a finite number (%s)", unit);
    fail(L, sec, name, v, what);
    return -1;
  }
  if (x < lo || x > hi) {
    snprintf(what, sizeof what, "outside %g..%g %s", lo, hi, unit);
    fail(L, sec, name, v, what);
    return -1;
  }
  *out = x;
  return 0;
}

static int onoff(loader *L, const char *sec, const char *name, const char *v, int *out) {
  if (!strcmp(v, "on") || !strcmp(v, "yes") || !strcmp(v, "true") || !strcmp(v, "1")) {
    *out = 1;
    return 0;
  }
  if (!strcmp(v, "off") || !strcmp(v, "no") || !strcmp(v, "false") || !strcmp(v, "0")) {
    *out = 0;
    return 0;
  }
  return fail(L, sec, name, v, "expected on or off") - 1;
}

/* a name of the network (element, node): a letter, then letters, digits or _ (a name with a comma would
   break the tables' columns, one with = or . the parameter names P.mcp, FDP=weight:5) */
static int network_name(const char *s) {
  if (!isalpha((unsigned char)*s)) return 0;
  for (const char *c = s; *c; c++)
    if (!isalnum((unsigned char)*c) && *c != '_') return 0;
  return 1;
}

static int unknown(loader *L, const char *sec, const char *name, const char *v) {
  return fail(L, sec, name, v, "unknown key");
}

/* a key of the table in section kind ("model", "joint", ...) for item i: 1 read, 0 failed (the
   message set), -1 not a key of the table */
static int table_field(loader *L, const char *kind, int item, const char *sec, const char *name, const char *v) {
  for (int k = 0; k < fc_model_nfields; k++) {
    const fc_pfield *p = &fc_model_fields[k];
    if (strcmp(p->section, kind) || strcmp(p->key, name)) continue;
    char *base = (char *)L->m + p->off + (size_t)item * p->stride;
    if (p->type == FC_PF_ONOFF) return onoff(L, sec, name, v, (int *)base) ? 0 : 1;
    double x;
    if (num(L, sec, name, v, &x, p->lo, p->hi, p->unit)) return 0;
    if (p->type == FC_PF_INT) {
      if (x != floor(x)) return fail(L, sec, name, v, "expected a whole number");
      *(int *)base = (int)x;
    } else *(double *)base = x * p->scale;
    return 1;
  }
  return -1;
}

static int handler(void *user, const char *section, const char *name, const char *value) {
  loader *L = user;
  fc_model *m = L->m;
  if (L->ini.err[0]) return 0;
  if (!name) return 1; /* a section header alone (inih >= 53 with INI_CALL_HANDLER_ON_NEW_SECTION) */
  if (!strcmp(section, "model")) {
    L->seen_model = 1;
    int r = 0;
    if (!strcmp(name, "name")) {
      /* a set's name names folders and tables: letters, digits, _ or - (and a letter or digit first) */
      int ok = isalnum((unsigned char)value[0]) && strlen(value) < sizeof m->name;
      for (const char *p = value; ok && *p; p++) ok = isalnum((unsigned char)*p) || *p == '_' || *p == '-';
      if (!ok) {
        char why[120];
        snprintf(why, sizeof why, "expected a name of letters, digits, _ or - (a letter or digit first; at most %zu)",
                 sizeof m->name - 1);
        return fail(L, section, name, value, why);
      }
      snprintf(m->name, sizeof m->name, "%s", value);
      L->name_line = L->ini.line;
    } else if (!strcmp(name, "segments_mm")) {
      char *e;
      const char *s = value;
      for (int i = 0; i < 3; i++) {
        errno = 0;
        m->seg[i] = fc_ini_strtod(s, &e);
        if (e == s || !isfinite(m->seg[i]) || !(m->seg[i] >= 1 && m->seg[i] <= 1000))
          return fail(L, section, name, value, "expected three bone lengths of 1..1000 mm");
        s = e;
      }
      while (isspace((unsigned char)*s)) s++;
      if (*s) return fail(L, section, name, value, "expected three bone lengths of 1..1000 mm");
      L->seen_segments = 1;
    } else if (!strcmp(name, "nodes")) {
      m->nn = 0;
      char buf[512];
      snprintf(buf, sizeof buf, "%s", value);
      for (char *tok = strtok(buf, " \t,"); tok; tok = strtok(NULL, " \t,")) {
        if (m->nn >= FC_MAXN) return fail(L, section, name, value, "too many nodes");
        if (strlen(tok) >= FC_NAMELEN) return fail(L, section, name, value, "node name too long");
        if (!network_name(tok))
          return fail(L, section, name, value, "a node name is a letter, then letters, digits or _");
        if (fc_tendon_index(m, tok) >= 0 || !strcmp(tok, "proximal") || !strcmp(tok, "middle") ||
            !strcmp(tok, "distal") || fc_node_index(m, tok) >= 0)
          return fail(L, section, name, value, "node names must be unique and differ from tendon and bone names");
        snprintf(m->node_name[m->nn++], FC_NAMELEN, "%s", tok);
      }
      L->seen_nodes = 1;
    } else {
      int t = table_field(L, "model", 0, section, name, value);
      return t < 0 ? unknown(L, section, name, value) : t;
    }
    return r ? 0 : 1;
  }
  if (!strcmp(section, "solver")) {
    int t = table_field(L, "solver", 0, section, name, value);
    return t < 0 ? unknown(L, section, name, value) : t;
  }
  if (!strncmp(section, "joint ", 6)) {
    int j = fc_joint_index(section + 6);
    if (j < 0) return fail(L, section, name, value, "unknown joint (expected joint ab, mcp, pip or dip)");
    if (!L->seen_joint[j]) L->joint_line[j] = L->ini.line;
    L->seen_joint[j] = 1;
    if (!strcmp(name, "rest_deg")) L->rest_line[j] = L->ini.line;
    if (!strcmp(name, "passive_double_exp")) {
      char why[300];
      if (fc_passive_parse(value, m->pas[j], why, sizeof why)) return fail(L, section, name, value, why);
      return 1;
    }
    int t = table_field(L, "joint", j, section, name, value);
    return t < 0 ? unknown(L, section, name, value) : t;
  }
  if (!strncmp(section, "tendon ", 7)) {
    int t = fc_tendon_index(m, section + 7);
    if (t < 0) { /* a new tendon: the list is the [tendon] sections in their order */
      const char *tn = section + 7;
      if (m->nt >= FC_NT) return fail(L, section, name, value, "too many tendons (at most 8)");
      if (!*tn || strlen(tn) >= FC_NAMELEN)
        return fail(L, section, name, value, "a tendon name of 1 to 15 letters or digits");
      for (const char *q = tn; *q; q++)
        if (!isalnum((unsigned char)*q) || !isalpha((unsigned char)tn[0]))
          return fail(L, section, name, value, "a tendon name of letters or digits, a letter first");
      t = m->nt;
      snprintf(m->tname[m->nt++], FC_NAMELEN, "%s", tn);
      L->tendon_line[t] = L->ini.line;
    }
    if (!strcmp(name, "max_force_N")) L->seen_tendon[t] = 1;
    int r = table_field(L, "tendon", t, section, name, value);
    return r < 0 ? unknown(L, section, name, value) : r;
  }
  if (!strncmp(section, "element ", 8)) {
    const char *en = section + 8;
    int e = fc_element_index(m, en);
    if (e < 0) {
      if (m->ne >= FC_MAXE) return fail(L, section, name, value, "too many elements");
      if (strlen(en) >= FC_NAMELEN || !*en) return fail(L, section, name, value, "element name empty or too long");
      if (!network_name(en))
        return fail(L, section, name, value, "an element name is a letter, then letters, digits or _ (at most 15)");
      e = m->ne++;
      memset(&m->el[e], 0, sizeof m->el[e]);
      snprintf(m->el[e].name, FC_NAMELEN, "%s", en);
      L->el_line[e] = L->ini.line;
    }
    if (!strcmp(name, "from") || !strcmp(name, "to")) {
      if (strlen(value) >= FC_NAMELEN) return fail(L, section, name, value, "name too long");
      snprintf(!strcmp(name, "from") ? L->el_from[e] : L->el_to[e], FC_NAMELEN, "%s", value);
      L->el_has[e] |= !strcmp(name, "from") ? 1 : 2;
      return 1;
    }
    if (!strcmp(name, "origin")) {
      if (strlen(value) >= FC_NAMELEN || !*value) return fail(L, section, name, value, "expected a node name");
      if (L->el_origin[e][0]) return fail(L, section, name, value, "given twice");
      snprintf(L->el_origin[e], FC_NAMELEN, "%s", value);
      return 1;
    }
    if (!strcmp(name, "stiffness_N_per_mm")) {
      L->el_has[e] |= 4;
      return table_field(L, "element", e, section, name, value);
    }
    int j = fc_joint_index(name);
    if (j >= 0) {
      char msg[256];
      if (fc_cross_parse(&m->el[e].cross[j], value, msg, sizeof msg)) return fail(L, section, name, value, msg);
      L->cross_line[e][j] = L->ini.line;
      return 1;
    }
    return unknown(L, section, name, value);
  }
  return fail(L, section, name, value, "unknown section (expected model, solver, joint J, tendon T, element E)");
}

static int resolve_end(const fc_model *m, const char *s, fc_end *out) {
  int i;
  if ((i = fc_tendon_index(m, s)) >= 0) {
    out->kind = FC_END_INPUT;
    out->idx = i;
    return 0;
  }
  if ((i = fc_node_index(m, s)) >= 0) {
    out->kind = FC_END_NODE;
    out->idx = i;
    return 0;
  }
  for (i = 0; i < 3; i++)
    if (!strcmp(fc_bone_name[i], s)) {
      out->kind = FC_END_BONE;
      out->idx = i;
      return 0;
    }
  return -1;
}

int fc_model_load(fc_model *m, const char *path, char *err, size_t errsz) {
  loader *L = calloc(1, sizeof *L);
  if (!L) {
    snprintf(err, errsz, "%s: out of memory", path);
    return -1;
  }
  memset(m, 0, sizeof *m);
  /* solver options and the few model options a file may leave out take the built-in values */
  fc_model def;
  fc_model_builtin(&def, "human");
  m->tol_joint = def.tol_joint;
  m->tol_node = def.tol_node;
  m->max_iter = def.max_iter;
  m->cont_dq_max = def.cont_dq_max;
  m->cont_h_min = def.cont_h_min;
  m->ab_full_mcp = def.ab_full_mcp;
  m->ab_end_mcp = def.ab_end_mcp;
  m->ab_end_lim = def.ab_end_lim;
  m->node_damping = def.node_damping;
  m->k_rot = def.k_rot;
  m->k_env = def.k_env;
  m->k_stop = def.k_stop;
  m->K_soft = def.K_soft;
  m->fmin = def.fmin;
  m->node_mass = def.node_mass;
  fc_model_free(&def);
  snprintf(m->name, sizeof m->name, "file");
  L->m = m;
  int ret = -1;
  if (fc_ini_parse(path, &L->ini, handler, err, errsz)) goto out;
  if (!L->seen_model || !L->seen_segments || !L->seen_nodes) {
    snprintf(err, errsz, "%s: [model] needs segments_mm and nodes", path);
    goto out;
  }
  for (int j = 0; j < FC_NJ; j++)
    if (!L->seen_joint[j]) {
      snprintf(err, errsz, "%s: missing section [joint %s]", path, fc_joint_name[j]);
      goto out;
    }
  if (m->nt < 1) {
    snprintf(err, errsz, "%s: no [tendon NAME] section (the input tendons, each with max_force_N)", path);
    goto out;
  }
  for (int t = 0; t < m->nt; t++)
    if (!L->seen_tendon[t]) {
      snprintf(err, errsz, "%s: missing [tendon %s] max_force_N", path, m->tname[t]);
      goto out;
    }
  if (m->ne == 0) {
    snprintf(err, errsz, "%s: no [element] sections", path);
    goto out;
  }
  /* the rest posture inside the range of motion (where the joint springs are relaxed) */
  for (int j = 0; j < FC_NJ; j++)
    if (m->qmin[j] < m->qmax[j] && (m->q0[j] < m->qmin[j] - 1e-12 || m->q0[j] > m->qmax[j] + 1e-12)) {
      snprintf(err, errsz, "%s:%d: [joint %s] rest_deg = %g: outside the joint's range %g..%g deg", path,
               L->rest_line[j] ? L->rest_line[j] : L->joint_line[j], fc_joint_name[j], m->q0[j] / DEG, m->qmin[j] / DEG,
               m->qmax[j] / DEG);
      goto out;
    }
  /* every tendon feeds an element (a misspelt section name shows here, at its line) */
  for (int t = 0; t < m->nt; t++) {
    int fed = 0;
    for (int e = 0; e < m->ne; e++)
      if (!strcmp(L->el_from[e], m->tname[t])) fed = 1;
    if (!fed) {
      snprintf(err, errsz, "%s:%d: [tendon %s]: unknown tendon: no element starts at it (from = %s)", path,
               L->tendon_line[t], m->tname[t], m->tname[t]);
      goto out;
    }
  }
  for (int e = 0; e < m->ne; e++) {
    static const char *need[3] = {"from", "to", "stiffness_N_per_mm"};
    for (int k = 0; k < 3; k++)
      if (!(L->el_has[e] & (1 << k))) {
        snprintf(err, errsz, "%s:%d: [element %s]: missing %s", path, L->el_line[e], m->el[e].name, need[k]);
        goto out;
      }
    if (resolve_end(m, L->el_from[e], &m->el[e].from) || resolve_end(m, L->el_to[e], &m->el[e].to)) {
      char names[160];
      fc_tendon_list(m, names, sizeof names);
      int bad_from = resolve_end(m, L->el_from[e], &m->el[e].from) != 0;
      snprintf(err, errsz,
               "%s:%d: [element %s]: %s = %s: expected a tendon (the [tendon] sections: %s), a node of [model] nodes, "
               "or a bone (proximal middle distal)",
               path, L->el_line[e], m->el[e].name, bad_from ? "from" : "to", bad_from ? L->el_from[e] : L->el_to[e],
               names);
      goto out;
    }
    if (L->el_origin[e][0]) {
      int nd = fc_node_index(m, L->el_origin[e]);
      if (nd < 0 || m->el[e].from.kind != FC_END_INPUT) {
        snprintf(err, errsz, "%s:%d: [element %s]: origin = %s: %s", path, L->el_line[e], m->el[e].name,
                 L->el_origin[e],
                 nd < 0 ? "expected a node of [model] nodes"
                        : "only an element fed by a tendon (from = TENDON) has a moving origin");
        goto out;
      }
      /* the muscle cannot arise on the node it feeds (a loop: the element would pull its own origin) */
      if (m->el[e].to.kind == FC_END_NODE && m->el[e].to.idx == nd) {
        snprintf(err, errsz,
                 "%s:%d: [element %s]: origin = %s: the node this element feeds (to = %s); a muscle arises "
                 "proximal to what it pulls",
                 path, L->el_line[e], m->el[e].name, L->el_origin[e], L->el_to[e]);
        goto out;
      }
      m->el[e].origin = nd + 1;
    }
    /* an element's two ends are two places */
    if (m->el[e].from.kind == m->el[e].to.kind && m->el[e].from.idx == m->el[e].to.idx) {
      snprintf(err, errsz, "%s:%d: [element %s]: from = to = %s: an element joins two different places", path,
               L->el_line[e], m->el[e].name, L->el_to[e]);
      goto out;
    }
  }
  char msg[400];
  if (fc_model_finish(m, msg, sizeof msg)) {
    /* point at the element's line where the message names one */
    int line = 0;
    for (int e = 0; e < m->ne && !line; e++) {
      char key[64];
      snprintf(key, sizeof key, "element %s", m->el[e].name);
      if (!strncmp(msg, key, strlen(key)) && (msg[strlen(key)] == ':' || msg[strlen(key)] == ',')) {
        line = L->el_line[e];
        for (int j = 0; j < FC_NJ; j++) {
          char kj[80];
          snprintf(kj, sizeof kj, "%s, joint %s", key, fc_joint_name[j]);
          if (!strncmp(msg, kj, strlen(kj)) && L->cross_line[e][j]) line = L->cross_line[e][j];
        }
      }
    }
    for (int j = 0; j < FC_NJ && !line; j++) {
      char key[64];
      snprintf(key, sizeof key, "joint %s:", fc_joint_name[j]);
      if (!strncmp(msg, key, strlen(key))) line = L->joint_line[j];
    }
    if (line) snprintf(err, errsz, "%s:%d: %s", path, line, msg);
    else snprintf(err, errsz, "%s: %s", path, msg);
    goto out;
  }
  /* a built-in set's name on other values: every output would call them that set (the checksum
     beside the name the only sign), so a changed copy of a literature set needs a name of its own */
  {
    fc_model ref;
    if (fc_model_builtin(&ref, m->name) == 0) {
      int same = ref.checksum == m->checksum;
      uint64_t rc = ref.checksum;
      fc_model_free(&ref);
      if (!same) {
        snprintf(
            err, errsz,
            "%s:%d: [model] name = %s: the name of a built-in set, but these are not its parameters (fnv1a64:%016llx, "
            "the built-in's fnv1a64:%016llx), and every output would call them `%s`: give the set a name of its own",
            path, L->name_line, m->name, (unsigned long long)m->checksum, (unsigned long long)rc, m->name);
        goto out;
      }
    }
  }
  ret = 0;
out:
  if (ret) fc_model_free(m);
  free(L);
  return ret;
}

const char *fc_model_dir(void) {
  const char *e = getenv("FINGERCAP_MODELS");
  return e && *e ? e : fc_paths_data_dir("models");
}

int fc_model_open(fc_model *m, const char *name_or_path, char *err, size_t errsz) {
  if (fc_model_builtin(m, name_or_path) == 0) return 0;
  if (!strchr(name_or_path, '/') && !strchr(name_or_path, '.')) {
    // a shipped set: a calibrated one (NAME/params.ini) or a topology variant (NAME.ini)
    char p[1024];
    snprintf(p, sizeof p, "%s/%s/params.ini", fc_model_dir(), name_or_path);
    FILE *f = fopen(p, "r");
    if (!f) {
      snprintf(p, sizeof p, "%s/%s.ini", fc_model_dir(), name_or_path);
      f = fopen(p, "r");
    }
    if (f) {
      fclose(f);
      return fc_model_load(m, p, err, errsz);
    }
    snprintf(err, errsz,
             "--model %s: not a built-in set (human, brook, vc1998, act), a shipped set of %s, nor a file path",
             name_or_path, fc_model_dir());
    return -1;
  }
  return fc_model_load(m, name_or_path, err, errsz);
}
