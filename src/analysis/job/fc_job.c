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

/* the analysis's types as the table's scopes */
#define T_(t) (1u << (t))
#define FO T_(FC_JOB_FORCES)
#define RE T_(FC_JOB_REACH)
#define CO T_(FC_JOB_COUPLING)
#define EX T_(FC_JOB_EXPERIMENT)
#define MA T_(FC_JOB_MAP)
#define FI T_(FC_JOB_FIT)
#define PO T_(FC_JOB_POPULATION)
#define ANY (FO | RE | CO | EX | MA | FI | PO)

static const char *const TYPE_NAMES = "forces|reach|coupling|experiment|map|fit|population";

static int p_type(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  const fc_key k = {.key = "type", .type = FC_KEY_CHOICE, .choices = TYPE_NAMES};
  int t;
  char w[200];
  if (fc_keys_apply(&k, &t, v, w, sizeof w)) return -1;
  j->type = (fc_job_type)t;
  return 0;
}
static int p_model(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  if (strlen(v) >= sizeof j->model) return -1;
  snprintf(j->model, sizeof j->model, "%s", v);
  j->model_given = 1;
  return 0;
}
static int p_without(void *o, const char *v, char *why, size_t n) {
  return fc_job_without(v, ((fc_job *)o)->without, why, n);
}
static int p_bounds(void *o, const char *v, char *why, size_t n) { return fc_job_bounds(v, (fc_job *)o, why, n); }
static int p_contact(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  if (!strcmp(v, "pin")) j->contact = FC_CONTACT_PIN;
  else if (!strcmp(v, "weld")) j->contact = FC_CONTACT_WELD;
  else return -1;
  j->contact_given = 1;
  return 0;
}
static int p_compare(void *o, const char *v, char *why, size_t n) {
  return fc_job_sets_opt((fc_job *)o, "compare", v, why, n);
}
static int p_posterior(void *o, const char *v, char *why, size_t n) {
  return fc_job_sets_opt((fc_job *)o, "posterior", v, why, n);
}
static int p_ab(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  fc_forces_opts fo;
  memset(&fo, 0, sizeof fo);
  if (fc_forces_ab_parse(v, &fo)) return -1;
  j->ab_mode = fo.ab_mode;
  j->ab_deg = fo.ab_deg;
  return 0;
}
/* FX, FY, FZ (commas, blanks allowed) */
static int p_target(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  double t[3];
  const char *s = v;
  for (int c = 0; c < 3; c++) {
    char *e;
    t[c] = fc_ini_strtod(s, &e);
    if (e == s || !(fabs(t[c]) <= 1e4)) return -1;
    while (isspace((unsigned char)*e)) e++;
    if (c < 2 && *e++ != ',') return -1;
    s = e;
  }
  if (*s) return -1;
  memcpy(j->target, t, sizeof t);
  j->have_target = 1;
  return 0;
}
static int p_experiment(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  int k = fc_experiment_index(v);
  if (k < 0) return -1;
  ((fc_job *)o)->experiment = k;
  return 0;
}
static int p_models(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  char buf[512];
  if (strlen(v) >= sizeof buf) return -1;
  snprintf(buf, sizeof buf, "%s", v);
  int k = 0;
  for (char *tok = strtok(buf, ", "); tok; tok = strtok(NULL, ", ")) k++;
  if (k < 1 || k > 4) return -1;
  snprintf(j->models, sizeof j->models, "%s", v);
  return 0;
}
static int p_mcp(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  return fc_job_parse_range(v, &j->mcp_lo, &j->mcp_hi);
}
static int p_pip(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  return fc_job_parse_range(v, &j->pip_lo, &j->pip_hi);
}
/* ratio R or fixed DEG, a blank or a colon between */
static int p_dip(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  double r;
  char tail;
  const int fixed = !strncmp(v, "fixed", 5);
  if (!fixed && strncmp(v, "ratio", 5)) return -1;
  const char *s = v + 5;
  if (*s != ' ' && *s != ':') return -1;
  if (fc_ini_nondecimal(s + 1) || sscanf(s + 1, "%lf %c", &r, &tail) != 1 || !isfinite(r)) return -1;
  if (fixed) {
    j->dip_fixed = 1;
    j->dip_deg = r;
    return 0;
  }
  if (!(r >= 0 && r <= 2)) return -1;
  j->dip_fixed = 0;
  j->dip_ratio = r;
  return 0;
}
static int p_population(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  return fc_ini_path_beside(j->population, sizeof j->population, j->src, v);
}

static int p_fit(void *o, const char *v, char *why, size_t n) {
  (void)why;
  (void)n;
  fc_job *j = o;
  return fc_ini_path_beside(j->fit, sizeof j->fit, j->src, v);
}

#define J_(f) offsetof(fc_job, f)
#define NUM_(k, o, f, lo, hi, def, ex, help, sc)                                                                       \
  { k, o, FC_KEY_NUM, J_(f), 0, lo, hi, NULL, NULL, def, ex, help, sc, 0 }
#define INT_(k, o, f, lo, hi, def, ex, help, sc)                                                                       \
  { k, o, FC_KEY_INT, J_(f), 0, lo, hi, NULL, NULL, def, ex, help, sc, 0 }
#define CALL_(k, o, fn, def, ex, help, sc, line)                                                                       \
  { k, o, FC_KEY_CALL, 0, 0, 0, 0, NULL, fn, def, ex, help, sc, line }
#define FLAG_(o, f, help, sc)                                                                                          \
  { NULL, o, FC_KEY_ONOFF, J_(f), 0, 0, 0, NULL, NULL, NULL, NULL, help, sc, 0 }
/* an analysis file's [analysis] keys and the analysis commands' options: one row a setting (a
   setting with a default per type has a row per type, the first of them read) */
const fc_key fc_job_keys[] = {
    CALL_("type", NULL, p_type, NULL, "forces, reach, coupling, experiment, map, fit or population",
          "what the analysis computes", ANY, 0),
    {"name", NULL, FC_KEY_NAME, J_(name), sizeof(((fc_job *)0)->name), 0, 0, NULL, NULL, NULL, NULL,
     "the output folder's name (default: the type)", ANY, 0},
    {"description", NULL, FC_KEY_IGNORE, 0, 0, 0, 0, NULL, NULL, NULL, "text",
     "what the analysis is for, for its reader (not used)", ANY, 0},
    CALL_("model", "--model", p_model, "human", "a parameter set's name or file", "the parameter set", ANY, 0),
    {"out", "--out", FC_KEY_STR, J_(out), sizeof(((fc_job *)0)->out), 0, 0, NULL, NULL, NULL, "a folder",
     "the output folder (default outputs/NAME)", ANY, 0},
    {"posture", "--posture", FC_KEY_STR, J_(posture), sizeof(((fc_job *)0)->posture), 0, 0, NULL, NULL, "flexed",
     "a posture's name or file", "the posture the forces are taken at", FO | EX, J_(line_posture)},
    INT_("samples", "--samples", samples, 1, 1e8, "1000", "a whole number of samples, 1..1e8",
         "tension samples of the full model's force set", FO),
    INT_("samples", "--samples", samples, 3, 1e8, "20000", "a whole number of samples, 3..1e8",
         "Sobol samples of the tension (or excursion) box", RE),
    INT_("samples", "--samples", samples, 0, 1e8, "0", "a whole number of samples, 0..1e8",
         "the nominal finger's reach samples (0: none)", CO | EX | MA | FI | PO),
    {"seed", "--seed", FC_KEY_LONG, J_(seed), 0, 0, 2147483647.0, NULL, NULL, "1", "a whole number >= 0",
     "the random seed (samples, fingers)", ANY, 0},
    INT_("threads", "--threads", threads, 1, 256, "1", "1..256 threads",
         "OpenMP threads (results do not depend on them)", FO | RE | CO | EX | FI | PO),
    INT_("threads", "--threads", threads, 1, 256, "2", "1..256 threads",
         "OpenMP threads (results do not depend on them)", MA),
    CALL_("without", "--without", p_without, NULL, "tendon names separated by commas (FDP FDS ED LUM DI PI EDC EIP)",
          "tendons taken out (their tension 0)", FO | RE | MA, 0),
    CALL_(NULL, "--bounds", p_bounds, NULL, "a bounds file ([bounds] TENDON_min_N, TENDON_max_N)",
          "the tension bounds from a file", FO | RE | MA, 0),
    CALL_("contact", "--contact", p_contact, NULL, "pin or weld", "the fingertip contact (default pin)", FO | MA,
          J_(line_contact)),
    NUM_("kenv_N_per_mm", "--kenv", k_env, 1e-6, 1e9, NULL, "a stiffness of 1e-6..1e9 N/mm",
         "the contact's stiffness (default the model's)", FO),
    CALL_("compare", "--compare", p_compare, NULL, "set names separated by commas (or none)",
          "the other parameter sets of the answer's spread (default human, human-fit)", FO | MA | CO, 0),
    CALL_("posterior", "--posterior", p_posterior, NULL, "a fit's output folder",
          "a fit whose posterior draws join the spread", FO | MA | CO, 0),
    CALL_("ab", "--ab", p_ab, NULL,
          "free (the tendons balance ab-ad), held (a brace takes it) or tol:DEG (the ab-ad joint may give up to DEG, 0 "
          "< DEG <= 40)",
          "the static set's ab-ad balance", FO, 0),
    {"passive", "--passive", FC_KEY_ONOFF, J_(passive), 0, 0, 0, NULL, NULL, "off", NULL,
     "the passive force set as well", FO, 0},
    CALL_("target_N", "--target", p_target, NULL, "FX, FY, FZ in N (base frame), each within +-10000",
          "a fingertip force: its least-effort tensions", FO, 0),
    {"space", "--space", FC_KEY_CHOICE, J_(space_excursion), 0, 0, 0, "tension|excursion", NULL, "tension", NULL,
     "the sampled space", RE, 0},
    {"table", "--table", FC_KEY_CHOICE, J_(table_hdf5), 0, 0, 0, "csv|hdf5", NULL, "csv", NULL,
     "the samples' table: samples.csv, or samples.h5 (HDF5: the same columns as 1-D datasets in /samples, the "
     "provenance as attributes; for large runs)",
     RE, 0},
    NUM_("excursion_max_mm", "--excursion-max", exc_max, 1e-6, 50, "10", "0 < mm <= 50", "the excursion box's side",
         RE),
    INT_("fingers", "--fingers", fingers, 1, 1e6, "100", "a whole number of fingers, 1..1e6",
         "perturbed fingers of the population", CO),
    INT_("fingers", NULL, fingers, 1, 1e6, "200", "a whole number of fingers, 1..1e6",
         "perturbed fingers of the population", EX),
    NUM_("moment_arm_pm_mm", "--arm-pm", pert.arm_pm, 0, 10, "0", "0..10 mm",
         "each moment arm plus U(-pm, pm) (0: relative, moment_arm_sd_log)", CO | EX),
    NUM_("stiffness_pm_Nmm_per_rad", "--stiff-pm", pert.stiff_pm, 0, 1e4, "0", "0..1e4 N mm/rad",
         "each joint stiffness plus U(-pm, pm) (0: relative)", CO | EX),
    NUM_("moment_arm_sd_log", "--arm-sd", pert.arm_sd, 0, 2, "0.2",
         "0..2 (the SD of the log of each arm's scale factor)", "each moment arm times exp(sd z)", CO | EX),
    NUM_("stiffness_sd_log", "--stiff-sd", pert.stiff_sd, 0, 2, "0.14",
         "0..2 (the SD of the log of each stiffness's scale factor)", "each joint stiffness times exp(sd z)", CO | EX),
    NUM_("fdp_pull_mm", "--fdp-pull", pull_fdp, 1e-6, 50, "12", "0 < mm <= 50", "the protocol's FDP pull (flexion)",
         CO | EX),
    NUM_("ed_pull_mm", "--ed-pull", pull_ed, 1e-6, 50, "6", "0 < mm <= 50", "the protocol's ED pull (extension)",
         CO | EX),
    INT_("steps", "--steps", steps, 2, 10000, "60", "2..10000 steps", "steady states per branch of the protocol",
         CO | EX),
    CALL_("experiment", NULL, p_experiment, NULL, "extensor, coupling, excursion, multi, tipforce, schemes or pinch",
          "the validation experiment", EX, 0),
    CALL_("models", NULL, p_models, "human, brook", "1 to 4 parameter sets, comma-separated",
          "the sets the experiment runs with", EX, 0),
    {"quick", NULL, FC_KEY_ONOFF, J_(quick), 0, 0, 0, NULL, NULL, "off", NULL, "a reduced size (the test suite)",
     EX | FI, 0},
    CALL_("mcp_deg", "--mcp", p_mcp, "-30..90", "a range LO..HI in degrees with LO < HI", "the grid's MCP flexion", MA,
          J_(line_grid)),
    CALL_("pip_deg", "--pip", p_pip, "0..110", "a range LO..HI in degrees with LO < HI", "the grid's PIP flexion", MA,
          J_(line_grid)),
    NUM_("step_deg", "--step", step_deg, 0.5, 60, "5", "a grid step of 0.5..60 degrees", "the grid's step", MA),
    CALL_("dip", "--dip", p_dip, NULL,
          "'ratio R' (DIP = R x PIP, 0..2) or 'fixed DEG' (a colon for the blank on the command line)",
          "the DIP angle at each grid posture (default ratio 2/3)", MA, J_(line_dip)),
    {"set", "--set", FC_KEY_CHOICE, J_(map_static), 0, 0, 0, "compliant|static", NULL, "static", NULL,
     "the force set mapped", MA, 0},
    CALL_("fit", NULL, p_fit, NULL, "a fit file (beside the analysis file when relative)", "the fit file", FI, 0),
    {"topologies", NULL, FC_KEY_STR, J_(topologies), sizeof(((fc_job *)0)->topologies), 0, 0, NULL, NULL, NULL,
     "topology files separated by commas", "topologies fitted and ranked", FI, 0},
    INT_("propose", NULL, propose, 0, 64, "0", "0..64 loadings", "the next experiment's loadings to list", FI),
    CALL_("population", NULL, p_population, NULL, "a population file (beside the analysis file when relative)",
          "the population file", PO, 0),
    FLAG_("--force", force, "replace an output folder fingercap wrote before", ANY),
    FLAG_("--json", json, "the summary as JSON on standard output", ANY),
    {NULL, NULL, FC_KEY_NUM, 0, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, 0, 0},
};
#undef NUM_
#undef INT_
#undef CALL_
#undef FLAG_

unsigned fc_job_scope(fc_job_type t) { return T_(t); }

const fc_key *fc_job_arg_row(const char *arg, fc_job_type t) {
  char opt[72];
  if (strlen(arg) > 60) return NULL;
  snprintf(opt, sizeof opt, "--%s", arg);
  for (char *p = opt + 2; *p; p++)
    if (*p == '_') *p = '-';
  return fc_keys_find(fc_job_keys, opt, 1, T_(t));
}

static const char *type_name(fc_job_type t) {
  static const char *const n[] = {"forces", "reach", "coupling", "experiment", "map", "fit", "population"};
  return n[t];
}

void fc_job_default(fc_job *j, fc_job_type type) {
  memset(j, 0, sizeof *j);
  j->type = type;
  for (int t = 0; t < FC_NT; t++) {
    j->tlo[t] = NAN;
    j->thi[t] = NAN;
  }
  j->contact = FC_CONTACT_PIN;
  j->dip_ratio = 2.0 / 3.0;
  j->dip_deg = 10;
  fc_keys_defaults(fc_job_keys, j, T_(type)); /* the rows of the type, each with its own default */
  j->model_given = 0;
  snprintf(j->name, sizeof j->name, "%s", type_name(type));
}

#define MAXROWS 64
_Static_assert(sizeof fc_job_keys / sizeof *fc_job_keys <= MAXROWS, "the reader's marks hold every row");
typedef struct {
  fc_ini ini; /* first: the handler's user pointer is this struct */
  fc_job *j;
  int bounds_only;   /* a bounds file (--bounds) */
  int seen[MAXROWS]; /* the [analysis] keys given (their line), by the first row of each */
} jl;

static int jerr(jl *L, const char *sec, const char *name, const char *val, const char *what) {
  return fc_ini_fail(&L->ini, sec, name, val, what);
}

int fc_job_parse_range(const char *s, double *lo, double *hi) {
  const char *dd = strstr(s, "..");
  if (!dd) return -1;
  char a[64];
  size_t n = (size_t)(dd - s);
  if (n >= sizeof a) return -1;
  memcpy(a, s, n);
  a[n] = 0;
  if (fc_ini_number(a, lo) || fc_ini_number(dd + 2, hi) || !(*hi > *lo)) return -1;
  return 0;
}

/* a [bounds] section (in an analysis file or a bounds file of its own): each known tendon's least and
   greatest tension (fc_known_tendon's names: the model is opened later) */
#define BND_(t, name)                                                                                                  \
  {name "_min_N",                                                                                                      \
   NULL,                                                                                                               \
   FC_KEY_NUM,                                                                                                         \
   J_(tlo[t]),                                                                                                         \
   0,                                                                                                                  \
   0,                                                                                                                  \
   1e4,                                                                                                                \
   NULL,                                                                                                               \
   NULL,                                                                                                               \
   NULL,                                                                                                               \
   "a tension of 0..10000 N",                                                                                          \
   "the least tension of " name " (default the model's)",                                                              \
   ANY,                                                                                                                \
   J_(line_tlo[t])},                                                                                                   \
  {                                                                                                                    \
    name "_max_N", NULL, FC_KEY_NUM, J_(thi[t]), 0, 0, 1e4, NULL, NULL, NULL, "a tension of 0..10000 N",               \
        "the greatest tension of " name " (default the model's)", ANY, J_(line_thi[t])                                 \
  }
const fc_key fc_job_bounds_keys[] = {
    BND_(0, "FDP"), BND_(1, "FDS"), BND_(2, "ED"),
    BND_(3, "LUM"), BND_(4, "DI"),  BND_(5, "PI"),
    BND_(6, "EDC"), BND_(7, "EIP"), {NULL, NULL, FC_KEY_NUM, 0, 0, 0, 0, NULL, NULL, NULL, NULL, NULL, 0, 0},
};
#undef BND_
_Static_assert(FC_NT == 8, "a [bounds] row pair for each known tendon");

/* a [bounds] key: 1 read, 0 refused (the error recorded) */
static int bound_key(jl *L, const char *sec, const char *name, const char *val) {
  const int r = fc_keys_read(fc_job_bounds_keys, 0, L->j, &L->ini, sec, name, val);
  return r >= 0 ? r : jerr(L, sec, name, val, "unknown key (expected TENDON_min_N or TENDON_max_N)");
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
  if (L->ini.err[0]) return 0;
  if (!name) return 1;
  if (L->bounds_only) { /* a bounds file */
    if (strcmp(sec, "bounds")) return jerr(L, sec, name, val, "unknown section (expected [bounds])");
    return bound_key(L, sec, name, val);
  }
  if (!strcmp(sec, "analysis")) {
    const fc_key *k = fc_keys_find(fc_job_keys, name, 0, 0);
    if (!k) return jerr(L, sec, name, val, "unknown key");
    const int first = k->line_off ? *(int *)((char *)j + k->line_off) : 0; /* mcp and pip: the grid's first line */
    if (!fc_keys_read(fc_job_keys, 0, j, &L->ini, sec, name, val)) return 0;
    if (first) *(int *)((char *)j + k->line_off) = first;
    L->seen[k - fc_job_keys] = L->ini.line;
    return 1;
  }
  if (!strcmp(sec, "bounds")) { return bound_key(L, sec, name, val); }
  return jerr(L, sec, name, val, "unknown section (expected [analysis] or [bounds])");
}

static int parse(const char *path, jl *L, char *err, size_t errsz) {
  return fc_ini_parse(path, &L->ini, handler, err, errsz);
}

int fc_job_load(const char *path, fc_job *j, char *err, size_t errsz) {
  jl L;
  memset(&L, 0, sizeof L);
  fc_job_default(j, FC_JOB_FORCES);
  L.j = j;
  snprintf(j->src, sizeof j->src, "%s", path);
  snprintf(j->bsrc, sizeof j->bsrc, "%s", path);
  if (parse(path, &L, err, errsz)) return -1;
  const fc_key *kt = fc_keys_find(fc_job_keys, "type", 0, 0);
  if (!L.seen[kt - fc_job_keys]) {
    snprintf(err, errsz, "%s: [analysis] type is missing (forces, reach, coupling, experiment, map, fit or population)",
             path);
    return -1;
  }
  /* the keys the file does not give take the defaults of its type (rows of one key share its mark) */
  char why[400];
  for (const fc_key *k = fc_job_keys; k->key || k->opt; k++) {
    if (!k->key) continue;
    /* a key the type does not read: said, not ignored */
    if (L.seen[k - fc_job_keys] && !fc_keys_find(fc_job_keys, k->key, 0, T_(j->type))) {
      char who[200] = "";
      for (int t = 0; t <= FC_JOB_POPULATION; t++)
        if (fc_keys_find(fc_job_keys, k->key, 0, T_(t)))
          snprintf(who + strlen(who), sizeof who - strlen(who), "%s%s", who[0] ? ", " : "", type_name((fc_job_type)t));
      snprintf(err, errsz, "%s:%d: [analysis] %s: not a setting of type = %s (it is one of %s)", path,
               L.seen[k - fc_job_keys], k->key, type_name(j->type), who);
      return -1;
    }
    if (!k->def || !(k->scope & T_(j->type)) || k->scope == ANY) continue; /* ANY: the same default as at the start */
    const fc_key *first = fc_keys_find(fc_job_keys, k->key, 0, 0);
    if (!L.seen[first - fc_job_keys]) fc_keys_apply(k, j, k->def, why, sizeof why);
  }
  const fc_key *kn = fc_keys_find(fc_job_keys, "name", 0, 0);
  if (!L.seen[kn - fc_job_keys]) snprintf(j->name, sizeof j->name, "%s", type_name(j->type));
  if ((j->type == FC_JOB_POPULATION) != (j->population[0] != 0)) {
    snprintf(err, errsz, "%s: [analysis] %s", path,
             j->population[0] ? "population = FILE belongs to type = population"
                              : "type = population needs population = POP.ini");
    return -1;
  }
  if (j->type == FC_JOB_FIT && !j->fit[0]) {
    snprintf(err, errsz, "%s: [analysis] type = fit needs fit = FIT.ini", path);
    return -1;
  }
  if (j->type != FC_JOB_FIT && (j->fit[0] || j->topologies[0])) {
    snprintf(err, errsz, "%s: [analysis] fit and topologies belong to type = fit", path);
    return -1;
  }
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
  if (strlen(list) >= sizeof buf) {
    snprintf(err, errsz, "a list of at most %d characters", (int)sizeof buf - 1);
    return -1;
  }
  snprintf(buf, sizeof buf, "%s", list);
  /* no empty item: nothing at all, a comma first or last, or two commas with only blanks between */
  int last = 0, any = 0; /* last: 1 after a comma, 2 after a name */
  for (const char *c = buf; *c; c++) {
    if (*c == ' ' || *c == '\t') continue;
    if (*c == ',') {
      if (last != 2) break;
      last = 1;
    } else last = 2, any = 1;
  }
  if (!any || last != 2) {
    snprintf(err, errsz, "expected tendon names separated by commas, none empty");
    return -1;
  }
  int seen[FC_NT] = {0};
  for (char *tok = strtok(buf, ", \t"); tok; tok = strtok(NULL, ", \t")) {
    int t = fc_known_tendon_index(tok);
    if (t < 0) {
      snprintf(err, errsz, "unknown tendon '%s' (expected FDP FDS ED LUM DI PI, or EDC, EIP)", tok);
      return -1;
    }
    if (seen[t]++) {
      snprintf(err, errsz, "%s is named twice", tok);
      return -1;
    }
    without[t] = 1;
  }
  return 0;
}
