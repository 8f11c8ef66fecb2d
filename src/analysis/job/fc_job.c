/* fc_job.c: analysis files (INI through inih) and their checks. */
#include "fc_job.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_experiment.h"
#include "fc_forces.h"
#include "fc_ini.h"

void fc_job_default(fc_job *j, fc_job_type type) {
  memset(j, 0, sizeof *j);
  j->type = type;
  snprintf(j->model, sizeof j->model, "human");
  snprintf(j->posture, sizeof j->posture, "flexed");
  for (int t = 0; t < FC_NT; t++) { j->tlo[t] = NAN; j->thi[t] = NAN; }
  j->contact = FC_CONTACT_PIN;
  j->samples = type == FC_JOB_FORCES ? 1000 : type == FC_JOB_REACH ? 20000 : 0;
  j->threads = 1;
  j->seed = 1;
  j->exc_max = 10;
  j->fingers = 100;
  fc_coupling_perturb_default(&j->pert);
  j->pull_fdp = 12;
  j->pull_ed = 6;
  j->steps = 60;
  snprintf(j->name, sizeof j->name, "%s", type == FC_JOB_FORCES ? "forces" : type == FC_JOB_REACH ? "reach" : type == FC_JOB_COUPLING ? "coupling" : type == FC_JOB_MAP ? "map" : type == FC_JOB_FIT ? "fit" : type == FC_JOB_POPULATION ? "population" : "experiment");
  if (type == FC_JOB_EXPERIMENT) j->fingers = 200;
  snprintf(j->models, sizeof j->models, "human, brook");
  j->mcp_lo = -30; j->mcp_hi = 90; j->pip_lo = 0; j->pip_hi = 110; j->step_deg = 5;
  j->dip_ratio = 2.0 / 3.0; j->dip_deg = 10;
  if (type == FC_JOB_MAP) j->threads = 2;
  /* the exact static set leads: the compliant zonotope's corner deviation is as large as its
     answers at many postures (docs/model.md section 7) */
  if (type == FC_JOB_MAP) j->map_static = 1;
}

typedef struct {
  fc_ini ini; /* first: the handler's user pointer is this struct */
  fc_job *j;
  int seen_type;
  int bounds_only; /* a bounds file (--bounds) */
} jl;

static int jerr(jl *L, const char *sec, const char *name, const char *val, const char *what) {
  return fc_ini_fail(&L->ini, sec, name, val, what);
}

static int num(const char *v, double *x) { return fc_parse_number(v, x) != 0; }

int fc_job_parse_range(const char *s, double *lo, double *hi) {
  const char *dd = strstr(s, "..");
  if (!dd) return -1;
  char a[64];
  size_t n = (size_t)(dd - s);
  if (n >= sizeof a) return -1;
  memcpy(a, s, n);
  a[n] = 0;
  if (fc_parse_number(a, lo) || fc_parse_number(dd + 2, hi) || !(*hi > *lo)) return -1;
  return 0;
}

/* "FDP_min_N" / "FDP_max_N" */
static int bound_key(jl *L, const char *sec, const char *name, const char *val) {
  /* by the known tendon names (fc_known_tendon): the model is opened later */
  for (int t = 0; t < FC_NT; t++) {
    size_t n = strlen(fc_known_tendon[t]);
    if (strncmp(name, fc_known_tendon[t], n) || name[n] != '_') continue;
    double x;
    if (num(val, &x) || x < 0 || x > 1e4) return jerr(L, sec, name, val, "expected a tension of 0..10000 N") - 1;
    if (!strcmp(name + n, "_min_N")) { L->j->tlo[t] = x; L->j->line_tlo[t] = L->ini.line; return 1; }
    if (!strcmp(name + n, "_max_N")) { L->j->thi[t] = x; L->j->line_thi[t] = L->ini.line; return 1; }
  }
  return 0;
}

void fc_job_where(const char *file, int line, char *buf, size_t n) {
  if (file && file[0] && line > 0) snprintf(buf, n, "%s:%d: ", file, line);
  else if (n) buf[0] = 0;
}

int fc_job_sets_opt(fc_job *j, const char *key, const char *val, char *err, size_t errsz) {
  const int cmp = !strcmp(key, "compare");
  char *dst = cmp ? j->compare : j->posterior;
  const size_t n = cmp ? sizeof j->compare : sizeof j->posterior;
  if (strlen(val) >= n) {
    snprintf(err, errsz, cmp ? "expected set names separated by commas (or none)" : "expected a fit's output folder");
    return -1;
  }
  snprintf(dst, n, "%s", val);
  return 0;
}

static int handler(void *u, const char *sec, const char *name, const char *val) {
  jl *L = u;
  fc_job *j = L->j;
  double x;
  if (L->ini.err[0]) return 0;
  if (!name) return 1;
  if (L->bounds_only) { /* a bounds file */
    if (strcmp(sec, "bounds")) return jerr(L, sec, name, val, "unknown section (expected [bounds])");
    int r = bound_key(L, sec, name, val);
    if (r == 0) return jerr(L, sec, name, val, "unknown key (expected TENDON_min_N or TENDON_max_N)");
    return r > 0;
  }
  if (!strcmp(sec, "analysis")) {
    if (!strcmp(name, "type")) {
      if (!strcmp(val, "forces")) j->type = FC_JOB_FORCES;
      else if (!strcmp(val, "reach")) j->type = FC_JOB_REACH;
      else if (!strcmp(val, "coupling")) j->type = FC_JOB_COUPLING;
      else if (!strcmp(val, "experiment")) j->type = FC_JOB_EXPERIMENT;
      else if (!strcmp(val, "map")) j->type = FC_JOB_MAP;
      else if (!strcmp(val, "fit")) j->type = FC_JOB_FIT;
      else if (!strcmp(val, "population")) j->type = FC_JOB_POPULATION;
      else return jerr(L, sec, name, val, "expected forces, reach, coupling, experiment, map, fit or population");
      fc_job tmp;
      fc_job_default(&tmp, j->type);
      j->samples = tmp.samples;
      j->fingers = tmp.fingers;
      j->threads = tmp.threads;
      snprintf(j->name, sizeof j->name, "%s", tmp.name);
      L->seen_type = 1;
    } else if (!strcmp(name, "name")) {
      for (const char *p = val; *p; p++) if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-') return jerr(L, sec, name, val, "expected letters, digits, _ or -");
      snprintf(j->name, sizeof j->name, "%s", val);
    } else if (!strcmp(name, "model")) { snprintf(j->model, sizeof j->model, "%s", val); j->model_given = 1; }
    else if (!strcmp(name, "fit")) {
      if (strlen(val) >= sizeof j->fit) return jerr(L, sec, name, val, "path too long");
      snprintf(j->fit, sizeof j->fit, "%s", val);
    }
    else if (!strcmp(name, "population")) {
      if (fc_path_beside(j->population, sizeof j->population, j->src, val)) return jerr(L, sec, name, val, "path too long");
    }
    else if (!strcmp(name, "propose")) { if (num(val, &x) || x < 0 || x > 64 || x != floor(x)) return jerr(L, sec, name, val, "expected 0..64 loadings"); j->propose = (int)x; }
    else if (!strcmp(name, "topologies")) {
      if (strlen(val) >= sizeof j->topologies) return jerr(L, sec, name, val, "list too long");
      snprintf(j->topologies, sizeof j->topologies, "%s", val);
    }
    else if (!strcmp(name, "out")) snprintf(j->out, sizeof j->out, "%s", val);
    else if (!strcmp(name, "posture")) { snprintf(j->posture, sizeof j->posture, "%s", val); j->line_posture = L->ini.line; }
    else if (!strcmp(name, "samples")) { if (num(val, &x) || x < 1 || x > 1e8 || x != floor(x)) return jerr(L, sec, name, val, "expected a whole number of samples, 1..1e8"); j->samples = (int)x; }
    else if (!strcmp(name, "seed")) { if (num(val, &x) || x < 0 || x != floor(x)) return jerr(L, sec, name, val, "expected a whole number >= 0"); j->seed = (long)x; }
    else if (!strcmp(name, "threads")) { if (num(val, &x) || x < 1 || x > 256 || x != floor(x)) return jerr(L, sec, name, val, "expected 1..256 threads"); j->threads = (int)x; }
    else if (!strcmp(name, "without")) { char m[200]; if (fc_job_without(val, j->without, m, sizeof m)) return jerr(L, sec, name, val, m); }
    else if (!strcmp(name, "contact")) {
      if (!strcmp(val, "pin")) j->contact = FC_CONTACT_PIN; else if (!strcmp(val, "weld")) j->contact = FC_CONTACT_WELD;
      else return jerr(L, sec, name, val, "expected pin or weld");
      j->contact_given = 1;
      j->line_contact = L->ini.line;
    } else if (!strcmp(name, "kenv_N_per_mm")) {
      if (num(val, &x) || !(x >= 1e-6 && x <= 1e9))
        return jerr(L, sec, name, val, "expected a stiffness of 1e-6..1e9 N/mm");
      j->k_env = x;
    } else if (!strcmp(name, "compare") || !strcmp(name, "posterior")) {
      char why[200];
      if (fc_job_sets_opt(j, name, val, why, sizeof why)) return jerr(L, sec, name, val, why);
    } else if (!strcmp(name, "ab")) {
      fc_forces_opts fo;
      memset(&fo, 0, sizeof fo);
      if (fc_forces_ab_parse(val, &fo))
        return jerr(L, sec, name, val,
                    "expected free (the tendons balance ab-ad), held (a brace takes it) or tol:DEG (the ab-ad joint "
                    "may give up to DEG, 0 < DEG <= 40)");
      j->ab_mode = fo.ab_mode;
      j->ab_deg = fo.ab_deg;
    } else if (!strcmp(name, "passive")) {
      if (strcmp(val, "on") && strcmp(val, "off")) return jerr(L, sec, name, val, "expected on or off");
      j->passive = !strcmp(val, "on");
    } else if (!strcmp(name, "space")) {
      if (strcmp(val, "tension") && strcmp(val, "excursion"))
        return jerr(L, sec, name, val, "expected tension or excursion");
      j->space_excursion = !strcmp(val, "excursion");
    } else if (!strcmp(name, "excursion_max_mm")) {
      if (num(val, &x) || x <= 0 || x > 50) return jerr(L, sec, name, val, "expected 0 < mm <= 50");
      j->exc_max = x;
    } else if (!strcmp(name, "fingers")) {
      if (num(val, &x) || x < 1 || x > 1e6 || x != floor(x))
        return jerr(L, sec, name, val, "expected a whole number of fingers, 1..1e6");
      j->fingers = (int)x;
    } else if (!strcmp(name, "moment_arm_pm_mm")) {
      if (num(val, &x) || x < 0 || x > 10) return jerr(L, sec, name, val, "expected 0..10 mm");
      j->pert.arm_pm = x;
    } else if (!strcmp(name, "stiffness_pm_Nmm_per_rad")) {
      if (num(val, &x) || x < 0 || x > 1e4) return jerr(L, sec, name, val, "expected 0..1e4 N mm/rad");
      j->pert.stiff_pm = x;
    } else if (!strcmp(name, "moment_arm_sd_log")) {
      if (num(val, &x) || x < 0 || x > 2)
        return jerr(L, sec, name, val, "expected 0..2 (the SD of the log of each arm's scale factor)");
      j->pert.arm_sd = x;
    } else if (!strcmp(name, "stiffness_sd_log")) {
      if (num(val, &x) || x < 0 || x > 2)
        return jerr(L, sec, name, val, "expected 0..2 (the SD of the log of each stiffness's scale factor)");
      j->pert.stiff_sd = x;
    } else if (!strcmp(name, "fdp_pull_mm")) {
      if (num(val, &x) || x <= 0 || x > 50) return jerr(L, sec, name, val, "expected 0 < mm <= 50");
      j->pull_fdp = x;
    } else if (!strcmp(name, "ed_pull_mm")) {
      if (num(val, &x) || x <= 0 || x > 50) return jerr(L, sec, name, val, "expected 0 < mm <= 50");
      j->pull_ed = x;
    } else if (!strcmp(name, "steps")) {
      if (num(val, &x) || x < 2 || x > 10000 || x != floor(x))
        return jerr(L, sec, name, val, "expected 2..10000 steps");
      j->steps = (int)x;
    } else if (!strcmp(name, "target_N")) {
      if (sscanf(val, "%lf , %lf , %lf", &j->target[0], &j->target[1], &j->target[2]) != 3 || !(fabs(j->target[0]) <= 1e4 && fabs(j->target[1]) <= 1e4 && fabs(j->target[2]) <= 1e4))
        return jerr(L, sec, name, val, "expected FX, FY, FZ in N (base frame), each within +-10000");
      j->have_target = 1;
    } else if (!strcmp(name, "experiment")) {
      int k = fc_experiment_index(val);
      if (k < 0) return jerr(L, sec, name, val, "expected extensor, coupling, excursion, multi, tipforce, schemes or pinch");
      j->experiment = k;
    } else if (!strcmp(name, "models")) {
      char buf[512];
      snprintf(buf, sizeof buf, "%s", val);
      int n = 0;
      for (char *tok = strtok(buf, ", "); tok; tok = strtok(NULL, ", ")) n++;
      if (n < 1 || n > 4) return jerr(L, sec, name, val, "expected 1 to 4 parameter sets, comma-separated");
      snprintf(j->models, sizeof j->models, "%s", val);
    } else if (!strcmp(name, "quick")) {
      if (strcmp(val, "on") && strcmp(val, "off")) return jerr(L, sec, name, val, "expected on or off");
      j->quick = !strcmp(val, "on");
    } else if (!strcmp(name, "mcp_deg") || !strcmp(name, "pip_deg")) {
      double a, b;
      if (fc_job_parse_range(val, &a, &b)) return jerr(L, sec, name, val, "expected a range LO..HI in degrees with LO < HI");
      if (name[0] == 'm') { j->mcp_lo = a; j->mcp_hi = b; } else { j->pip_lo = a; j->pip_hi = b; }
      if (!j->line_grid) j->line_grid = L->ini.line;
    } else if (!strcmp(name, "step_deg")) {
      if (num(val, &x) || !(x >= 0.5 && x <= 60))
        return jerr(L, sec, name, val, "expected a grid step of 0.5..60 degrees");
      j->step_deg = x;
    } else if (!strcmp(name, "dip")) {
      double r;
      char tail;
      if (sscanf(val, "ratio %lf %c", &r, &tail) == 1 && r >= 0 && r <= 2) { j->dip_fixed = 0; j->dip_ratio = r; }
      else if (sscanf(val, "fixed %lf %c", &r, &tail) == 1 && isfinite(r)) { j->dip_fixed = 1; j->dip_deg = r; j->line_dip = L->ini.line; }
      else return jerr(L, sec, name, val, "expected 'ratio R' (DIP = R x PIP, 0..2) or 'fixed DEG'");
    } else if (!strcmp(name, "set")) {
      if (strcmp(val, "compliant") && strcmp(val, "static"))
        return jerr(L, sec, name, val, "expected compliant or static");
      j->map_static = !strcmp(val, "static");
    } else if (!strcmp(name, "description")) return 1;
    else return jerr(L, sec, name, val, "unknown key");
    return 1;
  }
  if (!strcmp(sec, "bounds")) {
    int r = bound_key(L, sec, name, val);
    if (r == 0) return jerr(L, sec, name, val, "unknown key (expected TENDON_min_N or TENDON_max_N)");
    return r > 0;
  }
  return jerr(L, sec, name, val, "unknown section (expected [analysis] or [bounds])");
}

static int parse(const char *path, jl *L, char *err, size_t errsz) { return fc_ini_parse(path, &L->ini, handler, err, errsz); }

int fc_job_load(const char *path, fc_job *j, char *err, size_t errsz) {
  jl L;
  memset(&L, 0, sizeof L);
  fc_job_default(j, FC_JOB_FORCES);
  L.j = j;
  snprintf(j->src, sizeof j->src, "%s", path);
  snprintf(j->bsrc, sizeof j->bsrc, "%s", path);
  if (parse(path, &L, err, errsz)) return -1;
  if (!L.seen_type) { snprintf(err, errsz, "%s: [analysis] type is missing (forces, reach, coupling, experiment, map, fit or population)", path); return -1; }
  if ((j->type == FC_JOB_POPULATION) != (j->population[0] != 0)) {
    snprintf(err, errsz, "%s: [analysis] %s", path, j->population[0] ? "population = FILE belongs to type = population" : "type = population needs population = POP.ini");
    return -1;
  }
  if (j->type == FC_JOB_FIT && !j->fit[0]) { snprintf(err, errsz, "%s: [analysis] type = fit needs fit = FIT.ini", path); return -1; }
  if (j->type != FC_JOB_FIT && (j->fit[0] || j->topologies[0])) { snprintf(err, errsz, "%s: [analysis] fit and topologies belong to type = fit", path); return -1; }
  return 0;
}

int fc_job_bounds(const char *path, fc_job *j, char *err, size_t errsz) {
  jl L;
  memset(&L, 0, sizeof L);
  L.j = j;
  L.bounds_only = 1;
  snprintf(j->bsrc, sizeof j->bsrc, "%s", path);
  return parse(path, &L, err, errsz);
}

int fc_job_without(const char *list, int without[FC_NT], char *err, size_t errsz) {
  char buf[256];
  snprintf(buf, sizeof buf, "%s", list);
  for (char *tok = strtok(buf, ", "); tok; tok = strtok(NULL, ", ")) {
    int t = fc_known_tendon_index(tok);
    if (t < 0) { snprintf(err, errsz, "unknown tendon '%s' (expected FDP FDS ED LUM DI PI, or EDC, EIP)", tok); return -1; }
    without[t] = 1;
  }
  return 0;
}
