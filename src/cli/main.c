/* main.c: the fingercap command line. Library code never exits; this file alone chooses exit
 * status: 0 success, 2 bad input (message names the place), 3 the solver did not converge. */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_dyn.h"
#include "fc_design.h"
#include "fc_sets.h"
#include "fc_experiment.h"
#include "fc_explore.h"
#include "fc_fit.h"
#include "fc_ini.h"
#include "fc_io.h"
#include "fc_model.h"
#include "fc_json.h"
#include "fc_opts.h"
#include "fc_mpi.h"
#include "fc_population.h"
#include "fc_posture.h"
#include "fc_solve.h"
#include "fc_state.h"
#include "fc_render.h"
#include "fc_job.h"
#include "fc_sens.h"

static const double DEG = M_PI / 180.0;
#define EXIT_BADINPUT 2
#define EXIT_NOCONV 3
#define EXIT_RESOURCE 4

/* the library's status as the program's exit status (docs/fingercap.1, EXIT STATUS): the one place
   that turns it into a number */
static int exit_of(fc_rc rc) {
  switch (rc) {
  case FC_RC_OK: return 0;
  case FC_RC_BADINPUT: return EXIT_BADINPUT;
  case FC_RC_NOCONV: return EXIT_NOCONV;
  case FC_RC_NOMEM:
  case FC_RC_IO: return EXIT_RESOURCE;
  }
  return EXIT_NOCONV;
}

static int bad(const char *fmt, const char *a, const char *b) {
  /* the message quotes what the user gave: shown escaped, never raw bytes on the terminal */
  char msg[4096], esc[8192];
  snprintf(msg, sizeof msg, fmt, a, b);
  fc_ini_escape(msg, esc, sizeof esc);
  fprintf(stderr, "fingercap: %s\n", esc);
  fc_out_cleanup_all();
  return EXIT_BADINPUT;
}

/* an output that cannot be opened: why, in words */
static int out_refused(const char *out) {
  struct stat st;
  if (stat(out, &st) == 0 && !S_ISREG(st.st_mode))
    return bad("--out %s: not a regular file (a device, folder or pipe is never replaced; --out - writes to "
               "standard output)%s",
               out, "");
  return bad("--out %s: cannot write (a folder that does not exist, or no permission)%s", out, "");
}

/* a result that could not be written whole (a full disk): the I/O status, as every command gives it
   (the temporary file is already removed) */
static int write_failed(const char *out) {
  fprintf(stderr, "fingercap: --out %s: write failed (a full disk?): nothing written\n", out);
  fc_out_cleanup_all();
  return EXIT_RESOURCE;
}

/* SIGINT, SIGTERM, SIGHUP: remove what is half-written (temporary files, staging folders), then die of
   the signal as the shell expects. No handler runs: the signals are blocked in every thread (set before any
   other thread starts, so OpenMP's and the server's inherit it) and one thread waits for them with
   sigwait, so the cleanup runs in an ordinary thread, where taking malloc's lock or removing a folder
   cannot deadlock (a handler that did either could, when the signal landed inside malloc). A signal
   ignored when fingercap started (nohup, a background job) stays ignored. While the explorer serves, the
   first signal asks it to stop (stop_on_signal), the next one ends the process. */
static sigset_t handled_signals;
static volatile sig_atomic_t *stop_on_signal;

static void *signal_thread(void *unused) {
  (void)unused;
  for (;;) {
    int sig;
    if (sigwait(&handled_signals, &sig)) continue;
    if (stop_on_signal && !*stop_on_signal) {
      *stop_on_signal = 1;
      continue;
    }
    fc_out_cleanup_final();
    signal(sig, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, sig);
    pthread_sigmask(SIG_UNBLOCK, &one, NULL);
    raise(sig); /* this thread, the signal unblocked and its default action: the process ends of it */
    _exit(128 + sig);
  }
  return NULL;
}

static void install_signal_handlers(void) {
  const int sigs[3] = {SIGINT, SIGTERM, SIGHUP};
  sigemptyset(&handled_signals);
  for (int i = 0; i < 3; i++) {
    struct sigaction old;
    if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaddset(&handled_signals, sigs[i]);
  }
  pthread_sigmask(SIG_BLOCK, &handled_signals, NULL);
  pthread_t t;
  if (pthread_create(&t, NULL, signal_thread, NULL) == 0) pthread_detach(t);
  else pthread_sigmask(SIG_UNBLOCK, &handled_signals, NULL); /* no thread: the default actions */
}

/* solve to standard output (no --out), --version, --help: a command that writes no file and starts no
   thread, so that an interrupt leaves nothing behind whatever it hits. The signals keep their default
   actions there, and no thread is started to wait for them (4.4 to 3.9 ms for the solve command, perf stat -r 100) */
static int writes_nothing(int argc, char **argv) {
  if (argc < 2 || !strcmp(argv[1], "--version") || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) return 1;
  if (strcmp(argv[1], "solve")) return 0;
  for (int i = 2; i < argc; i++)
    if (!strcmp(argv[i], "--out")) return 0;
  return 1;
}

/* what several options say */
#define MODEL_NAMES "human, brook, vc1998, act, a shipped set of analysis/models/, or a parameter file"
#define MODEL_HELP "the parameter set (" MODEL_NAMES ")"
#define POSTURE_HELP "ab,mcp,pip,dip in degrees, a name from postures/, or a posture file"

static FILE *manual; /* fingercap --manual: where the commands' help goes, as the manual's roff */

/* the commands: what their --help and the manual say around their options (each command's options are its
   option table, in its function below) */
static const fc_cmd CMD_SOLVE = {
    "solve", "[OPTION]... TENDON=SPEC...", "the finger's steady state under tendon inputs, and its fingertip force",
    "TENDON=SPEC sets a tendon's input (tendons not named are soft): pull:MM (a displacement of the tendon's end), "
    "soft, hard (held), weight:N (a force) or free. TENDON is a tendon of the model (FDP FDS ED LUM DI PI in the "
    "built-in sets).",
    "fingercap solve --from flexed FDP=weight:10\nfingercap solve --lock flexed --contact pin FDP=weight:10 --json"};
static const fc_cmd CMD_RENDER = {
    "render",
    "[the options and TENDON=SPEC of solve] --out FILE.png | --posture P --out FILE.png | --frames SEQ --out DIR",
    "a picture of the finger: a solved state, a bare posture, or every step of a sequence", "TENDON=SPEC as for solve.",
    "fingercap render --posture flexed --out flexed.png"};
static const fc_cmd CMD_SIMULATE = {"simulate", "[OPTION]... PROTOCOL.ini",
                                    "the finger's motion over time under a protocol's tendon inputs (a CSV table)",
                                    "PROTOCOL.ini: a protocol file ([protocol] and its [step N] sections).",
                                    "fingercap simulate --until 0.5 analysis/flex_extend.ini --out motion.csv"};
static const fc_cmd CMD_SEQUENCE = {"sequence", "[OPTION]... SEQUENCE.ini",
                                    "the steady states of a sequence of loads, one after another (a CSV table)",
                                    "SEQUENCE.ini: a protocol file whose steps are read as steady states.",
                                    "fingercap sequence analysis/flex_extend.ini --out steps.csv"};
static const fc_cmd CMD_PARAMS = {"params", "[OPTION]...",
                                  "a parameter set as a parameter file (every value, the network included)", NULL,
                                  "fingercap params --model brook --out brook.ini"};
static const fc_cmd CMD_RUN = {
    "run", "ANALYSIS.ini [OPTION]...", "the analysis a file describes",
    "ANALYSIS.ini: an analysis file ([analysis] type = forces, reach, coupling, experiment, map, fit or population; "
    "examples in analysis/). The options are those of the command of its type (fingercap TYPE --help), and override "
    "the file's settings.",
    "fingercap run analysis/forces_flexed.ini\nfingercap run analysis/reach_tension.ini --samples 5000"};
static const fc_cmd CMD_FORCES = {
    "forces", "--posture P [OPTION]...",
    "the feasible fingertip force sets at a posture (compliant, exact static, torque-map tangent), with the spread "
    "over the other parameter sets",
    "P is ab,mcp,pip,dip in degrees, a name from postures/ (flexed, hook, key_pinch, rest, straight, vc_45_45_10) or "
    "a posture file.",
    "fingercap forces --posture flexed\nfingercap forces --posture 0,45,45,10 --without LUM,DI,PI --contact weld"};
static const fc_cmd CMD_REACH = {"reach", "[OPTION]...",
                                 "the postures the tendons can reach: Sobol samples of tension (or excursion) space",
                                 NULL, "fingercap reach --samples 5000\nfingercap reach --without FDS --samples 5000"};
static const fc_cmd CMD_COUPLING = {
    "coupling", "[OPTION]...",
    "the PIP:DIP coupling envelope of a population of perturbed fingers under an FDP pull and an ED pull", NULL,
    "fingercap coupling --fingers 50 --arm-sd 0.2"};
static const fc_cmd CMD_MAP = {
    "map", "[OPTION]...", "the largest palmar, dorsal, lateral and distal fingertip forces over a grid of postures",
    NULL, "fingercap map --step 10 --without FDS"};
static const fc_cmd CMD_DESIGN = {
    "design", "DESIGN.ini [OPTION]...",
    "an exoskeleton design report: the assistance each posture of a task needs, over the parameter sets",
    "DESIGN.ini: a design file ([design] and its [posture N] sections with the required forces).",
    "fingercap design analysis/design_key_pinch.ini"};
static const fc_cmd CMD_EXPLORE = {"explore", "[OPTION]...",
                                   "a local web page to move the finger and see its force sets (Ctrl-C stops it)", NULL,
                                   "fingercap explore --port 8080 --open"};
static const fc_cmd CMD_POPULATION = {
    "population", "POP.ini [OPTION]...",
    "a population of fingers: percentiles, required-force shares, Sobol indices or Morris screening",
    "POP.ini: a population file ([population], [sobol] or [morris], with its distributions or specimens). Under "
    "mpirun -np N (built with Open MPI) the ranks share the run; the tables are the same whatever the ranks or "
    "threads.",
    "fingercap population analysis/population_default.ini --threads 2"};
static const fc_cmd CMD_MERGE = {"merge", "POP.ini SHARD_DIR... [OPTION]...",
                                 "the shards of a population run (--shard I/N) joined into the whole run's tables",
                                 "POP.ini: the population file the shards ran; SHARD_DIR: their output folders.",
                                 "fingercap merge analysis/population_default.ini s0 s1 --out whole"};
static const fc_cmd CMD_VALIDATE = {"validate", "[OPTION]... EXPERIMENT.ini...",
                                    "the validation experiments as a sensitivity study of the moment-arm model (no "
                                    "measurement: the fits' reports have those)",
                                    "EXPERIMENT.ini: analysis files of type experiment (analysis/validate_*.ini).",
                                    "fingercap validate --quick analysis/validate_1_extensor.ini"};
static const fc_cmd CMD_FIT = {
    "fit", "FIT.ini [OPTION]...",
    "a parameter set fitted to measurements, with its posterior and cross-validated error",
    "FIT.ini: a fit file (the free parameters, their bounds and priors, and the data files).",
    "fingercap fit analysis/calibration/human-fit.ini --out outputs/my-fit"};

static const fc_cmd *const COMMANDS[] = {
    &CMD_FORCES,   &CMD_REACH,    &CMD_COUPLING,   &CMD_MAP,   &CMD_DESIGN,   &CMD_RUN, &CMD_SOLVE,   &CMD_RENDER,
    &CMD_SIMULATE, &CMD_SEQUENCE, &CMD_POPULATION, &CMD_MERGE, &CMD_VALIDATE, &CMD_FIT, &CMD_EXPLORE, &CMD_PARAMS};
#define NCOMMANDS ((int)(sizeof COMMANDS / sizeof *COMMANDS))

/* fingercap --help: every command with what it does */
static void usage(FILE *f) {
  fprintf(f,
          "fingercap %s: workspace and fingertip force capability of a tendon model of the index finger\n\n"
          "usage:\n",
          FC_VERSION);
  for (int i = 0; i < NCOMMANDS; i++) {
    fprintf(f, "  fingercap %s %s\n", COMMANDS[i]->name, COMMANDS[i]->args);
    fc_opts_wrap(f, COMMANDS[i]->summary, 6);
  }
  fprintf(f,
          "  fingercap --help | --version | --manual (the manual page, roff)\n\n"
          "fingercap COMMAND --help lists the command's options, each with what it does, its range and its default.\n"
          "M (a parameter set): " MODEL_NAMES ".\nP (a posture): " POSTURE_HELP ".\n");
}

static int dispatch(fc_prov *pv, int argc, char **argv);

/* ------------------------------------------------------------------ file kinds */

/* what a file is, by its first section: "analysis", "design", "population" ([population], [sobol] or
   [morris]), "fit", "simulate" (a [protocol] with times: end_s or a step's t_s), "sequence" (a
   [protocol] without), "posture", "bounds", "parameters" ([model]); NULL when it cannot be read or has
   no section (the command's own reader then says what is wrong) */
static const char *file_kind(const char *path) {
  FILE *f = fopen(path, "r");
  if (!f) return NULL;
  char line[512], first[64] = "";
  int timed = 0;
  while (fgets(line, sizeof line, f)) {
    const char *p = line;
    while (*p == ' ' || *p == '\t') p++;
    if (!first[0] && *p == '[') {
      size_t k = 0;
      for (p++; *p && *p != ']' && *p != ' ' && k + 1 < sizeof first; p++) first[k++] = *p;
      first[k] = 0;
      if (strcmp(first, "protocol")) break;
    } else if (!strncmp(p, "end_s", 5) || !strncmp(p, "t_s", 3)) {
      const char *q = p + (p[1] == 'n' ? 5 : 3);
      while (*q == ' ' || *q == '\t') q++;
      timed |= *q == '=';
    }
  }
  fclose(f);
  static const char *const kinds[][2] = {
      {"analysis", "analysis"}, {"design", "design"},     {"population", "population"},
      {"sobol", "population"},  {"morris", "population"}, {"fit", "fit"},
      {"posture", "posture"},   {"bounds", "bounds"},     {"model", "parameters"}};
  if (!strcmp(first, "protocol")) return timed ? "simulate" : "sequence";
  for (size_t i = 0; i < sizeof kinds / sizeof *kinds; i++)
    if (!strcmp(first, kinds[i][0])) return kinds[i][1];
  return NULL;
}

/* the command that takes a file of that kind, as the user would type it */
static void command_for(const char *kind, const char *path, char *buf, size_t n) {
  if (!strcmp(kind, "analysis")) snprintf(buf, n, "fingercap run %s", path);
  else if (!strcmp(kind, "posture")) snprintf(buf, n, "fingercap forces --posture %s (or solve --from %s)", path, path);
  else if (!strcmp(kind, "bounds")) snprintf(buf, n, "fingercap forces --posture P --bounds %s", path);
  else if (!strcmp(kind, "parameters")) snprintf(buf, n, "fingercap forces --posture P --model %s", path);
  else snprintf(buf, n, "fingercap %s %s", kind, path);
}

/* cmd given a file of another kind than want (a |-separated list): refused, naming the command that
   takes it; 0 when it is of the kind (or unknown: the command's reader speaks) */
static int wrong_kind(const char *cmd, const char *path, const char *want) {
  const char *k = path ? file_kind(path) : NULL;
  if (!k) return 0;
  char words[64];
  snprintf(words, sizeof words, "|%s|", want);
  char key[40];
  snprintf(key, sizeof key, "|%s|", k);
  if (strstr(words, key)) return 0;
  char use[1200], msg[2000];
  command_for(k, path, use, sizeof use);
  const char *what = !strcmp(k, "simulate") ? "timed protocol" : k;
  if (strstr(want, "simulate")) want = "protocol";
  char wants[64];
  size_t n = 0;
  for (const char *p = want; *p && n + 5 < sizeof wants; p++)
    if (*p == '|') n += (size_t)snprintf(wants + n, sizeof wants - n, " or ");
    else wants[n++] = *p;
  wants[n] = 0;
  snprintf(msg, sizeof msg, "%s: %s is %s %s file, not %s %s file; run it with: %s", cmd, path,
           strchr("aeiou", what[0]) ? "an" : "a", what, strchr("aeiou", wants[0]) ? "an" : "a", wants, use);
  return bad("%s%s", msg, "");
}

/* ------------------------------------------------------------------ common options */

typedef struct {
  const char *model;
  fc_model m;
  int have_model;
} common;

static int load_model(common *c, char *err, size_t n) {
  if (c->have_model) return 0;
  if (fc_model_open(&c->m, c->model ? c->model : "human", err, n)) return -1;
  c->have_model = 1;
  return 0;
}

/* ------------------------------------------------------------------ solve */

static void print_state_text(FILE *f, const fc_prov *pv, const fc_model *m, const fc_load *ld, int locked,
                             const fc_state *st) {
  const fc_netout *o = &st->net;
  fc_prov_write(f, pv, "# ");
  fprintf(f,
          "status: %s; iterations %d in %d continuation steps; largest residual %.3g N mm (joints), %.3g N (nodes)\n",
          fc_solve_status_str(st->info.status), st->info.iterations, st->info.steps, st->info.residual_joint,
          st->info.residual_node);
  if (st->info.snap)
    fprintf(f, "snap-through: the posture jumped between branches at %.4g of the load\n", st->info.snap_lambda);
  fprintf(f, "inputs:");
  for (int t = 0; t < m->nt; t++) {
    char b[32];
    fc_input_format(&ld->in[t], b, sizeof b);
    fprintf(f, " %s=%s", m->tname[t], b);
  }
  fprintf(f, "\nposture (deg):");
  for (int j = 0; j < FC_NJ; j++) fprintf(f, " %s %.4f", fc_joint_name[j], st->v[j] / DEG);
  fprintf(f, "%s\n", locked ? "  (locked)" : "");
  for (int j = 0; j < FC_NJ; j++)
    if (st->info.on_limit[j])
      fprintf(f, "  %s rests on its %s limit\n", fc_joint_name[j],
              st->info.on_limit[j] == 2  ? "flexion-dependent ab-ad"
              : st->info.on_limit[j] < 0 ? "lower"
                                         : "upper");
  fprintf(f, "%-6s %12s %12s %12s", "elem", "tension_N", "elong_mm", "slack_mm");
  for (int j = 0; j < FC_NJ; j++) fprintf(f, "  r_%s_mm", fc_joint_name[j]);
  fputc('\n', f);
  for (int k = 0; k < m->ne; k++) {
    fprintf(f, "%-6s %12.6f %12.6f %12.6f", m->el[k].name, o->T[k], o->delta[k], o->delta[k] < 0 ? -o->delta[k] : 0.0);
    for (int j = 0; j < FC_NJ; j++) fprintf(f, " %9.4f", o->r[k][j]);
    fputc('\n', f);
  }
  double ps, ts;
  fc_net_slips(m, o, &ps, &ts);
  fprintf(f, "proximal slip %.6f N, terminal slip %.6f N\n", ps, ts);
  unsigned over = fc_net_over_fmax(m, o->T);
  if (over) {
    char ov[512];
    fc_net_over_fmax_text(m, o->T, over, ov, sizeof ov);
    fprintf(f,
            "ABOVE MAXIMAL FORCE: %s: the load asks more of these muscles than they can give (the elastic model's "
            "answer, not a force this finger can make)\n",
            ov);
  }
  fprintf(f, "input excursions (mm):");
  for (int t = 0; t < m->nt; t++) fprintf(f, " %s %.4f", m->tname[t], o->xin[t]);
  fprintf(f, "\nnode displacements (mm):");
  for (int n = 0; n < m->nn; n++) fprintf(f, " %s %.5f", m->node_name[n], st->v[FC_NJ + n]);
  fprintf(f, "\ntendon joint torques (N mm):");
  for (int j = 0; j < FC_NJ; j++) fprintf(f, " %s %.4f", fc_joint_name[j], o->tau_tendon[j]);
  fprintf(f, "\nfingertip (mm, base frame): %.4f %.4f %.4f\n", o->kin.tip[0], o->kin.tip[1], o->kin.tip[2]);
  if (ld->contact) {
    fprintf(f, "contact %s, k_env %g N/mm%s\n", fc_contact_name[ld->contact], ld->k_env,
            ld->contact == FC_CONTACT_WELD ? "" : "");
    if (ld->contact == FC_CONTACT_WELD) fprintf(f, "weld rotational stiffness %g N mm/rad\n", ld->k_rot);
    fprintf(f, "fingertip force on the environment (N), tared:    base %9.4f %9.4f %9.4f   distal %9.4f %9.4f %9.4f\n",
            st->ft_base[0], st->ft_base[1], st->ft_base[2], st->ft_dist[0], st->ft_dist[1], st->ft_dist[2]);
    fprintf(f, "fingertip force on the environment (N), measured: base %9.4f %9.4f %9.4f   distal %9.4f %9.4f %9.4f\n",
            st->f_base[0], st->f_base[1], st->f_base[2], st->f_dist[0], st->f_dist[1], st->f_dist[2]);
    if (ld->contact == FC_CONTACT_WELD)
      fprintf(f, "weld moment on the environment (N mm, about the tip), tared: base %9.4f %9.4f %9.4f\n",
              st->mt_base[0], st->mt_base[1], st->mt_base[2]);
  }
  if (locked || st->info.on_limit[0] || st->info.on_limit[1] || st->info.on_limit[2] || st->info.on_limit[3]) {
    fprintf(f, "reaction torques applied by the %s (N mm, + flexes/abducts):", locked ? "lock" : "limits");
    for (int j = 0; j < FC_NJ; j++) fprintf(f, " %s %.4f", fc_joint_name[j], st->reaction[j]);
    fputc('\n', f);
  }
}

static void print_sens_text(FILE *f, const fc_model *m, const fc_load *ld, const fc_fitpar *par, const fc_sens *sv) {
  (void)m;
  fprintf(f, "\nsensitivities (implicit function theorem), per unit of each parameter:\n");
  fprintf(f, "%-24s %12s %12s %12s %12s", "parameter", "d_ab_deg", "d_mcp_deg", "d_pip_deg", "d_dip_deg");
  if (ld->contact) fprintf(f, " %12s %12s %12s", "d_fx_N", "d_fy_N", "d_fz_N");
  fprintf(f, "\n");
  for (int k = 0; k < sv->np; k++) {
    fprintf(f, "%-24s", par[k].name);
    for (int j = 0; j < FC_NJ; j++) fprintf(f, " %12.6g", sv->dv[k][j] / DEG);
    if (ld->contact)
      for (int c = 0; c < 3; c++) fprintf(f, " %12.6g", sv->dtip[k][c]);
    fprintf(f, "\n");
  }
}

static int render_frames(const fc_prov *pv, const fc_model *m, const char *seqf, int friction, const char *dir,
                         int force);

/* --friction asked of a model without friction values: the run would be the frictionless one
   under a header saying friction on. 0, or the exit status of the refusal. */
static int friction_refused(const fc_model *m) {
  if (fc_model_has_friction(m)) return 0;
  return bad("--friction: model %s has no joint friction (friction_c_Nmm, friction_mus_mm and friction_muk_mm are 0 at "
             "every joint), so the run would be "
             "the frictionless one; use a set with friction (act) or a parameter file that gives the values%s",
             m->name, "");
}

/* solve, or (render != 0) solve and draw: `render` also takes --posture (a bare posture, nothing
   solved) and --frames SEQUENCE (every step of a sequence, into a folder) */
static int cmd_solve(fc_prov *pv, int argc, char **argv, int a0, int render) {
  common c = {0};
  const char *from = NULL, *lock = NULL, *contact = NULL, *rest = "contact", *out = render ? NULL : "-";
  const char *bare = NULL, *frames = NULL, *sens = NULL;
  double kenv = -1, krot = -1;
  int json = 0, friction = 0, force = 0;
  const char *targs[64];
  int nt = 0;
  char err[1024];
  const fc_opt opts[] = {
      FC_OPT_S("--model", &c.model, "M", "human", MODEL_HELP),
      FC_OPT_S("--from", &from, "P", "the model's rest posture",
               "the posture the solver starts from (" POSTURE_HELP ")"),
      FC_OPT_S("--lock", &lock, "P", NULL,
               "hold the joints at a posture: the reaction torques that hold it are reported (" POSTURE_HELP ")"),
      FC_OPT_S("--contact", &contact, "pin|weld|plane:NX,NY,NZ", NULL,
               "the fingertip held: pin (a point, free to rotate), weld (fixed) or plane:NX,NY,NZ (sliding on a plane "
               "of that normal)"),
      FC_OPT_N("--kenv", &kenv, 1e-6, 1e9, "a stiffness in N/mm, 1e-6..1e9", "the model's",
               "the contact's stiffness, N/mm"),
      FC_OPT_N("--krot", &krot, 1e-6, 1e12, "a stiffness in N mm/rad, 1e-6..1e12", "the model's",
               "the weld's rotational stiffness, N mm/rad"),
      FC_OPT_C("--rest", &rest, "contact|anatomical", "contact",
               "the contact's rest point: where the tip is at the start (contact) or at the anatomical rest posture"),
      FC_OPT_F("--friction", &friction, "joint friction (a set with friction values: act); solved as a sequence"),
      FC_OPT_F(render ? "" : "--json", &json, "the state as JSON"),
      FC_OPT_S(render ? "" : "--sens", &sens, "PARAM,...", NULL,
               "the state's sensitivities to parameters (fit names or the parameter file's, joint.pip.K or "
               "joint.pip.stiffness_Nmm_per_rad), by the implicit function theorem"),
      FC_OPT_S(render ? "--posture" : "", &bare, "P", NULL, "draw a bare posture, nothing solved (" POSTURE_HELP ")"),
      FC_OPT_S(render ? "--frames" : "", &frames, "SEQ", NULL,
               "draw every step of a sequence file, into the folder --out"),
      FC_OPT_S("--out", &out, render ? "FILE.png" : "FILE", render ? NULL : "- (standard output)",
               render ? "the picture (a folder with --frames)" : "the state's text or JSON"),
      FC_OPT_F(render ? "--force" : "", &force, "replace a frames folder fingercap wrote before"),
      FC_OPT_END,
  };
  int pr = fc_opts_parse(render ? &CMD_RENDER : &CMD_SOLVE, argc, argv, a0, opts, targs, 64, &nt, NULL, bad);
  if (pr) return pr == 1 ? 0 : pr;
  if (render && !out) return bad("render: --out FILE.png is needed (--out DIR with --frames)%s%s", "", "");
  if (load_model(&c, err, sizeof err)) return bad("%s%s", err, "");
  fc_model *m = &c.m;
  fc_prov_model(pv, m->name, m->checksum, 0);
  if (friction && friction_refused(m)) {
    fc_model_free(m);
    return EXIT_BADINPUT;
  }
  if (frames) {
    if (bare || lock || from || contact || nt) {
      fc_model_free(m);
      return bad("render --frames: the sequence file holds the posture and the loads; %s does not combine with it%s",
                 bare      ? "--posture"
                 : lock    ? "--lock"
                 : from    ? "--from"
                 : contact ? "--contact"
                           : "a tendon spec",
                 "");
    }
    int r = render_frames(pv, m, frames, friction || m->friction, out, force);
    fc_model_free(m);
    return r;
  }
  if (bare) {
    if (lock || from || contact || nt) {
      fc_model_free(m);
      return bad("render --posture draws a bare posture; it does not combine with %s%s",
                 lock      ? "--lock"
                 : from    ? "--from"
                 : contact ? "--contact"
                           : "tendon specs",
                 "");
    }
    double q[FC_NJ];
    if (fc_posture_parse(m, bare, q, err, sizeof err)) {
      fc_model_free(m);
      return bad("%s%s", err, "");
    }
    fc_netout o;
    fc_render_bare(m, q, &o);
    fc_render_opts ro = {bare, NULL, 0};
    int r = fc_render_png(m, &o, q, &ro, pv, out, err, sizeof err);
    fc_model_free(m);
    if (r) return bad("render: %s%s", err, "");
    return 0;
  }
  if (lock && (from || contact))
    return bad("solve: --lock holds the posture; it does not combine with %s%s", from ? "--from" : "--contact", "");
  fc_load ld;
  fc_solve_req rq = {from, lock, contact, rest, kenv, krot, targs, nt, NULL};
  if (fc_state_req_load(m, &rq, &ld, err, sizeof err)) return bad("%s%s", err, "");
  fc_state st;
  int s;
  if (friction || m->friction) {
    fc_seq_result sr;
    s = fc_sequence_solve_friction(m, &ld, lock != NULL, &st, &sr);
  } else {
    s = fc_solve(m, &ld, lock != NULL, &st);
  }
  if (s != FC_CONVERGED) {
    fprintf(stderr,
            "fingercap: solve: %s after %d iterations (largest residual %.3g N mm, %.3g N); no result is reported\n",
            fc_solve_status_str(s), st.info.iterations, st.info.residual_joint, st.info.residual_node);
    if (json) {
      fc_json j;
      fc_json_begin(&j, stdout, 0);
      fc_json_obj(&j, NULL);
      fc_json_bool(&j, "converged", 0);
      fc_json_str(&j, "status", fc_solve_status_str(s));
      fc_json_int(&j, "iterations", st.info.iterations);
      fc_json_numf(&j, "residual", "%.6g",
                   st.info.residual_joint > st.info.residual_node ? st.info.residual_joint : st.info.residual_node);
      fc_json_end(&j);
    }
    fc_model_free(m);
    return EXIT_NOCONV;
  }
  if (render) {
    char title[160];
    /* a plane pushes only: a finger that moved away from it is not in contact */
    const double fn = sqrt(st.f_base[0] * st.f_base[0] + st.f_base[1] * st.f_base[1] + st.f_base[2] * st.f_base[2]);
    snprintf(title, sizeof title, "%s%s", m->name,
             lock                                             ? " locked"
             : ld.contact == FC_CONTACT_PLANE && !(fn > 1e-9) ? " off the plane (no contact force)"
             : ld.contact                                     ? " in contact"
                                                              : "");
    fc_render_opts ro = {title, ld.contact ? st.f_base : NULL, 0};
    int r = fc_render_png(m, &st.net, st.v, &ro, pv, out, err, sizeof err);
    fc_model_free(m);
    if (r) return bad("render: %s%s", err, "");
    return 0;
  }
  static fc_fitpar spar[FC_FIT_MAXP];
  static fc_sens sv;
  int nsp = 0;
  if (sens) {
    if (friction || m->friction) {
      fc_model_free(m);
      return bad("--sens: sensitivities are of a frictionless steady state; drop --friction%s%s", "", "");
    }
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", sens);
    /* a list of names: no empty item, no name twice */
    const size_t sl = strlen(buf);
    if (!sl || buf[0] == ',' || buf[sl - 1] == ',' || strstr(buf, ",,")) {
      fc_model_free(m);
      return bad("--sens '%s': expected parameter names separated by commas, none empty%s", sens, "");
    }
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
      for (int i = 0; i < nsp; i++)
        if (!strcmp(spar[i].name, tok)) {
          fc_model_free(m);
          return bad("--sens: %s is named twice%s", tok, "");
        }
      if (nsp == FC_FIT_MAXP) {
        fc_model_free(m);
        return bad("--sens: at most 32 parameters%s%s", "", "");
      }
      memset(&spar[nsp], 0, sizeof spar[nsp]);
      if (!strncmp(tok, "group.", 6) || fc_fit_par_resolve(m, tok, &spar[nsp], err, sizeof err)) {
        if (!strncmp(tok, "group.", 6))
          snprintf(err, sizeof err, "'%s': --sens takes plain parameter names (a group is defined in a fit file)", tok);
        fc_model_free(m);
        return bad("--sens: %s%s", err, "");
      }
      /* a parameter the run does not have: refused, not given a zero derivative */
      const int k = spar[nsp].kind;
      if ((k == FC_P_KENV && !ld.contact) || (k == FC_P_KROT && ld.contact != FC_CONTACT_WELD)) {
        fc_model_free(m);
        return bad("--sens %s: %s", tok,
                   k == FC_P_KENV ? "the contact's stiffness acts only in contact (--contact)"
                                  : "the weld's rotational stiffness acts only with --contact weld");
      }
      nsp++;
    }
    fc_sens_ws *ws = fc_sens_alloc(m);
    int r = ws ? fc_sens_state(ws, &ld, lock != NULL, &st, spar, nsp, &sv, err, sizeof err) : -1;
    fc_sens_free(ws);
    if (r) {
      fc_model_free(m);
      fprintf(stderr, "fingercap: solve --sens: %s\n", ws ? err : "out of memory");
      return EXIT_NOCONV;
    }
  }
  fc_out fo;
  if (fc_out_open(&fo, out)) {
    fc_model_free(m);
    return out_refused(out);
  }
  if (json) fc_state_json(fo.f, m, &ld, &st, pv->command, spar, sens ? &sv : NULL);
  else {
    print_state_text(fo.f, pv, m, &ld, lock != NULL, &st);
    if (sens) print_sens_text(fo.f, m, &ld, spar, &sv);
  }
  fc_model_free(m);
  if (fc_out_commit(&fo)) return write_failed(out);
  return 0;
}

static int render_frames(const fc_prov *pv, const fc_model *m, const char *seqf, int friction, const char *dir,
                         int force) {
  char err[1024];
  fc_protocol p;
  if (fc_protocol_load(m, seqf, &p, err, sizeof err)) return bad("%s%s", err, "");
  fc_outdir od;
  if (fc_outdir_begin(&od, dir, force, err, sizeof err)) return bad("%s%s", err, "");
  double(*v)[FC_MAXV] = malloc(sizeof(double[FC_MAXV]) * (size_t)(p.nsteps + 1));
  memset(v[0], 0, sizeof v[0]);
  memcpy(v[0], p.load.q_ref, sizeof p.load.q_ref);
  int r = fc_sequence_states(m, &p, friction, v + 1, NULL, NULL);
  if (r) {
    free(v);
    fc_outdir_abort(&od);
    fprintf(stderr, "fingercap: render --frames: step %d of %s did not converge\n", -r, seqf);
    return EXIT_NOCONV;
  }
  /* one colour scale for the whole motion */
  double tmax = 0;
  fc_netout o[FC_MAXSTEPS + 1];
  for (int s = 0; s <= p.nsteps; s++) {
    fc_drive d;
    fc_drive_at(m, p.in[s > 0 ? s - 1 : 0], s > 0 ? 1 : 0, &d);
    fc_net_energy(m, &p.load, &d, v[s], NULL, NULL, &o[s]);
    for (int k = 0; k < m->ne; k++)
      if (o[s].T[k] > tmax) tmax = o[s].T[k];
  }
  for (int s = 0; s <= p.nsteps; s++) {
    char path[1200], title[160];
    snprintf(path, sizeof path, "%s/frame_%03d.png", od.stage, s);
    snprintf(title, sizeof title, "step %d of %d%s", s, p.nsteps, friction ? " (friction)" : "");
    fc_render_opts ro = {title, NULL, tmax};
    if (fc_render_png(m, &o[s], v[s], &ro, pv, path, err, sizeof err)) {
      free(v);
      fc_outdir_abort(&od);
      return bad("render: %s%s", err, "");
    }
    fc_progress("frames", s + 1, p.nsteps + 1);
  }
  free(v);
  if (fc_outdir_commit(&od, pv, err, sizeof err)) return bad("render: %s%s", err, "");
  printf("%d frames in %s/\n", p.nsteps + 1, dir);
  return 0;
}

/* ------------------------------------------------------------------ explore */

static volatile sig_atomic_t explore_stop;

static int cmd_explore(int argc, char **argv, int a0) {
  const char *model = "human", *listen = "127.0.0.1", *models_dir = fc_model_dir();
  long port = 8080;
  int open_page = 0, npos;
  const char *pos[1];
  const fc_opt opts[] = {
      FC_OPT_S("--model", &model, "M", "human", "the parameter set the page starts with (" MODEL_NAMES ")"),
      FC_OPT_W("--port", &port, 0, 65535, "a port 0..65535 (0: any free one)", "8080", "the port it listens on"),
      FC_OPT_S("--listen", &listen, "ADDR", "127.0.0.1",
               "the address it listens on (another than localhost exposes the page to the network)"),
      FC_OPT_S("--models-dir", &models_dir, "DIR", "the shipped sets' folder",
               "the folder of parameter sets the page offers"),
      FC_OPT_F("--open", &open_page, "open the page in the desktop's browser"),
      FC_OPT_END,
  };
  int pr = fc_opts_parse(&CMD_EXPLORE, argc, argv, a0, opts, pos, 0, &npos, NULL, bad);
  if (pr) return pr == 1 ? 0 : pr;
  static fc_explore x;
  char err[1600];
  if (fc_explore_init(&x, fc_explore_web_dir(), models_dir, model, err, sizeof err))
    return bad("explore: %s%s", err, "");
  fc_http *srv = fc_http_start(listen, (int)port, fc_explore_handle, &x, err, sizeof err);
  if (!srv) {
    fc_explore_free(&x);
    return bad("explore: %s%s", err, "");
  }
  /* Ctrl-C (or SIGTERM) stops the server: the requests in flight finish, then it shuts down (the signal
     thread sets the flag; a second signal ends the process) */
  stop_on_signal = &explore_stop;
  printf("fingercap explore: http://%s:%d/ (model %s; models from %s; Ctrl-C stops)\n", listen, fc_http_port(srv),
         model, models_dir);
  fflush(stdout);
  if (open_page) {
    char cmd[600];
    snprintf(cmd, sizeof cmd, "xdg-open http://%s:%d/ > /dev/null 2>&1 &", listen, fc_http_port(srv));
    if (system(cmd) != 0) fprintf(stderr, "fingercap explore: could not open a browser; open the address above\n");
  }
  /* the handler may run on any thread (a session's among them, whose recv it only interrupts):
     the flag is looked at ten times a second rather than waited for by pause() */
  while (!explore_stop) {
    struct timespec tick = {0, 100000000};
    nanosleep(&tick, NULL);
  }
  fc_http_stop(srv);
  fc_explore_free(&x);
  printf("fingercap explore: stopped\n");
  return 0;
}

/* ------------------------------------------------------------------ population */

/* population POP.ini [--out DIR] [--force] [--threads N] [--shard I/N] [--resume] [--checkpoint K];
   design DESIGN.ini --population POP.ini (design set); and merge POP.ini SHARD... (shards from
   --shard, joined into the whole run's tables). Under mpirun, every rank runs this: rank 0 reads,
   writes and hands out the work, the others evaluate. */
/* --shard I/N into ctx (long[2]) */
static int shard_arg(void *ctx, const char *v, char *err, unsigned long errsz) {
  long *sh = ctx, i, n;
  char tail;
  if (sscanf(v, "%ld/%ld%c", &i, &n, &tail) != 2 || n < 1 || n > 100000 || i < 0 || i >= n) {
    snprintf(err, errsz, "expected I/N with 0 <= I < N (the I-th of N slices)");
    return -1;
  }
  sh[0] = i;
  sh[1] = n;
  return 0;
}

static int cmd_population(fc_prov *pv, int argc, char **argv, int a0, int merge, int design) {
  const char *file = NULL, *pos[257];
  const char *const *shards = pos + 1;
  int npos = 0, force = 0, resume = 0;
  long threads = 0, shard = 0, nshards = 1, every = 0;
  long sh[2] = {0, 1};
  fc_popjob_opts o = {0};
  const fc_opt opts[] = {
      FC_OPT_S(design ? "--population" : "", &file, "POP.ini", NULL, "the design over a population file's fingers"),
      FC_OPT_W(merge ? "" : "--threads", &threads, 1, 256, "1..256", "the file's, else 1",
               "OpenMP threads (the tables do not depend on them)"),
      FC_OPT_CB(merge || design ? "" : "--shard", shard_arg, "I/N", "I/N with 0 <= I < N",
                "run only the I-th of N slices (join the shards with fingercap merge)"),
      FC_OPT_W(merge ? "" : "--checkpoint", &every, 1, 1e9, "the rows between checkpoints, 1..1e9", "the file's",
               "rows between checkpoints"),
      FC_OPT_F(merge ? "" : "--resume", &resume, "go on from the checkpoint a killed run left"),
      FC_OPT_S("--out", &o.out, "DIR", "outputs/NAME", "the output folder"),
      FC_OPT_F("--force", &force, "replace an output folder fingercap wrote before"),
      FC_OPT_END,
  };
  int pr = fc_opts_parse(merge    ? &CMD_MERGE
                         : design ? &CMD_DESIGN
                                  : &CMD_POPULATION,
                         argc, argv, a0, opts, pos,
                         design  ? 1
                         : merge ? 257
                                 : 1,
                         &npos, sh, bad);
  if (pr) return pr == 1 ? 0 : pr;
  shard = sh[0];
  nshards = sh[1];
  o.force = force;
  o.resume = resume;
  if (!design && npos) file = pos[0];
  int nsh = npos > 1 ? npos - 1 : 0;
  if (design && !npos) return bad("design: missing DESIGN.ini (see fingercap --help)%s%s", "", "");
  if (!file)
    return bad("%s: needs a population file (%s)",
               merge    ? "merge"
               : design ? "design"
                        : "population",
               design ? "--population POP.ini" : "POP.ini");
  int wk = wrong_kind(merge ? "merge" : design ? "design --population" : "population", file, "population");
  if (!wk && design) wk = wrong_kind("design", pos[0], "design");
  if (wk) return wk;
  char err[1600], shown[800];
  if (merge) {
    if (!nsh) return bad("merge: name the shards' folders after the population file%s%s", "", "");
    fc_rc rc = fc_population_merge_job(file, shards, nsh, o.out, o.force, pv, shown, sizeof shown, err, sizeof err);
    if (rc) {
      fprintf(stderr, "fingercap: merge: %s\n", err);
      return exit_of(rc);
    }
    printf("results in %s/\n", shown);
    return 0;
  }
  /* a distributed run: MPI started only under a launcher */
  int launched = fc_mpi_launched();
  const fc_comm *comm = fc_mpi_start(NULL, NULL);
  if (!comm && launched > 1)
    return bad("population: started by an MPI launcher as %s processes, but this fingercap was built without MPI (make "
               "deps, then make: Open MPI is found by pkg-config)%s",
               (snprintf(err, sizeof err, "%d", launched), err), "");
  const int rank = comm ? comm->rank : 0;
  o.threads = (int)threads;
  o.shard = (int)shard;
  o.nshards = (int)nshards;
  o.every = every;
  o.design = design ? pos[0] : NULL;
  o.comm = comm;
  if (comm && nshards > 1) {
    fc_mpi_stop();
    return bad("population: --shard is for separate processes; under mpirun the ranks share the run%s%s", "", "");
  }
  o.prov = pv;
  o.log = rank == 0 ? stdout : NULL;
  fc_rc rc = fc_population_job(file, &o, shown, sizeof shown, err, sizeof err);
  if (rc && rank == 0) fprintf(stderr, "fingercap: %s: %s\n", design ? "design" : "population", err);
  /* a run that failed midway: the other ranks may wait for work */
  if (rc && rc != FC_RC_BADINPUT && comm && comm->size > 1) comm->abort(exit_of(rc));
  fc_mpi_stop();
  if (rc) return exit_of(rc);
  if (rank == 0) printf("results in %s/\n", shown);
  return 0;
}

/* ------------------------------------------------------------------ params */

static int cmd_params(const fc_prov *pv, int argc, char **argv, int a0) {
  common c = {0};
  char err[1024];
  const char *out = "-", *pos[1];
  int npos;
  const fc_opt opts[] = {FC_OPT_S("--model", &c.model, "M", "human", MODEL_HELP),
                         FC_OPT_S("--out", &out, "FILE", "- (standard output)", "the parameter file written"),
                         FC_OPT_END};
  int pr = fc_opts_parse(&CMD_PARAMS, argc, argv, a0, opts, pos, 0, &npos, NULL, bad);
  if (pr) return pr == 1 ? 0 : pr;
  if (load_model(&c, err, sizeof err)) return bad("%s%s", err, "");
  fc_out fo;
  if (fc_out_open(&fo, out)) {
    fc_model_free(&c.m);
    return out_refused(out);
  }
  char *t = fc_model_print(&c.m);
  fputs(t, fo.f);
  fprintf(fo.f, "# checksum fnv1a64:%016llx\n# command: %s\n", (unsigned long long)c.m.checksum, pv->command);
  free(t);
  fc_model_free(&c.m);
  if (fc_out_commit(&fo)) return write_failed(out);
  return 0;
}

/* ------------------------------------------------------------------ simulate, sequence */

static int cmd_simulate(fc_prov *pv, int argc, char **argv, int a0) {
  common c = {0};
  fc_sim_opts o;
  fc_sim_opts_default(&o);
  const char *out = "-", *proto = NULL, *integ = NULL;
  char err[1024];
  int npos;
  const fc_opt opts[] = {
      FC_OPT_S("--model", &c.model, "M", "human", MODEL_HELP),
      FC_OPT_C("--integrator", &integ, "rk4|bdf", "rk4",
               "the time integrator: fixed-step Runge-Kutta, or GSL's implicit BDF for stiff sets"),
      FC_OPT_N("--dt", &o.dt, 1e-12, 1, "a time step in s, 1e-12..1", "the stable step of the set", "rk4's step, s"),
      FC_OPT_N("--until", &o.t_end, 1e-9, 1e4, "an end time in s, 1e-9..1e4", "the protocol's end", "the end time, s"),
      FC_OPT_N("--sample", &o.t_sample, 1e-9, 1e4, "an output interval in s, 1e-9..1e4", "0.001",
               "the interval between the table's rows, s"),
      FC_OPT_F("--friction", &o.friction, "joint friction (a set with friction values: act)"),
      FC_OPT_S("--out", &out, "FILE", "- (standard output)", "the CSV table"),
      FC_OPT_END,
  };
  int pr = fc_opts_parse(&CMD_SIMULATE, argc, argv, a0, opts, &proto, 1, &npos, NULL, bad);
  if (pr) return pr == 1 ? 0 : pr;
  if (integ) o.integrator = !strcmp(integ, "rk4") ? FC_RK4 : FC_BDF;
  if (!proto) return bad("simulate: missing PROTOCOL file (see fingercap simulate --help)%s%s", "", "");
  int wk = wrong_kind("simulate", proto, "simulate|sequence");
  if (wk) return wk;
  if (load_model(&c, err, sizeof err)) return bad("%s%s", err, "");
  if (o.friction && friction_refused(&c.m)) {
    fc_model_free(&c.m);
    return EXIT_BADINPUT;
  }
  if (c.m.friction) o.friction = 1;
  fc_protocol p;
  if (fc_protocol_load(&c.m, proto, &p, err, sizeof err)) {
    fc_model_free(&c.m);
    return bad("%s%s", err, "");
  }
  if (o.t_end <= 0) o.t_end = p.t_end;
  fc_prov_model(pv, c.m.name, c.m.checksum, 0);
  fc_out fo;
  if (fc_out_open(&fo, out)) {
    fc_model_free(&c.m);
    return out_refused(out);
  }
  int s = fc_simulate(&c.m, &p, &o, pv, fo.f, err, sizeof err);
  if (s) {
    fc_out_abort(&fo);
    fc_model_free(&c.m);
    fprintf(stderr, "fingercap: simulate: %s\n", err);
    return EXIT_NOCONV;
  }
  if (fc_out_commit(&fo)) {
    fc_model_free(&c.m);
    return write_failed(out);
  }
  fc_model_free(&c.m);
  return 0;
}

static int cmd_sequence(fc_prov *pv, int argc, char **argv, int a0) {
  common c = {0};
  int friction = -1, npos;
  const char *out = "-", *seqf = NULL;
  char err[1024];
  const fc_opt opts[] = {
      FC_OPT_S("--model", &c.model, "M", "human", MODEL_HELP),
      FC_OPT_F("--friction", &friction, "joint friction on (default: the set's own setting)"),
      FC_OPT_UF("--no-friction", &friction, "joint friction off"),
      FC_OPT_S("--out", &out, "FILE", "- (standard output)", "the CSV table"),
      FC_OPT_END,
  };
  int pr = fc_opts_parse(&CMD_SEQUENCE, argc, argv, a0, opts, &seqf, 1, &npos, NULL, bad);
  if (pr) return pr == 1 ? 0 : pr;
  if (!seqf) return bad("sequence: missing SEQUENCE file (see fingercap sequence --help)%s%s", "", "");
  int wk = wrong_kind("sequence", seqf, "sequence|simulate");
  if (wk) return wk;
  if (load_model(&c, err, sizeof err)) return bad("%s%s", err, "");
  if (friction == 1 && friction_refused(&c.m)) {
    fc_model_free(&c.m);
    return EXIT_BADINPUT;
  }
  if (friction < 0) friction = c.m.friction;
  fc_protocol p;
  if (fc_protocol_load(&c.m, seqf, &p, err, sizeof err)) {
    fc_model_free(&c.m);
    return bad("%s%s", err, "");
  }
  fc_prov_model(pv, c.m.name, c.m.checksum, 0);
  fc_out fo;
  if (fc_out_open(&fo, out)) {
    fc_model_free(&c.m);
    return out_refused(out);
  }
  int s = fc_sequence_run(&c.m, &p, friction, pv, fo.f, err, sizeof err);
  if (s) {
    fc_out_abort(&fo);
    fc_model_free(&c.m);
    fprintf(stderr, "fingercap: sequence: %s\n", err);
    return EXIT_NOCONV;
  }
  if (fc_out_commit(&fo)) {
    fc_model_free(&c.m);
    return write_failed(out);
  }
  fc_model_free(&c.m);
  return 0;
}

/* ------------------------------------------------------------------ analyses */

/* the analysis options with a syntax of their own; ctx is the job */
static int cmd_analysis(fc_prov *pv, int argc, char **argv, int a0, const char *cmd) {
  fc_job j;
  char err[1200];
  fc_job_type type = !strcmp(cmd, "forces")  ? FC_JOB_FORCES
                     : !strcmp(cmd, "reach") ? FC_JOB_REACH
                     : !strcmp(cmd, "map")   ? FC_JOB_MAP
                                             : FC_JOB_COUPLING;
  int from_file = !strcmp(cmd, "run");
  fc_job_default(&j, type);
  int i = a0;
  if (from_file) {
    if (i >= argc || !strncmp(argv[i], "--", 2)) {
      if (i < argc && !strcmp(argv[i], "--help")) {
        /* the options every type takes; the others are the type's command's */
        fc_opt opts[96];
        unsigned all = 0;
        for (int t = 0; t <= FC_JOB_POPULATION; t++) all |= fc_job_scope((fc_job_type)t);
        fc_opts_from_keys(fc_job_keys, all, opts, 96);
        int n = 0;
        for (int k = 0; opts[k].name; k++)
          if ((opts[k].key->scope & all) == all) opts[n++] = opts[k];
        opts[n] = (fc_opt)FC_OPT_END;
        fc_opts_help(manual ? manual : stdout, &CMD_RUN, opts, manual != NULL);
        return 0;
      }
      return bad("run: missing ANALYSIS.ini (see fingercap --help)%s%s", "", "");
    }
    /* a design, population, fit or protocol file: the command of its kind, with the options given */
    const char *kind = file_kind(argv[i]);
    static const char *const runs[] = {"design", "population", "fit", "simulate", "sequence"};
    for (int k = 0; kind && k < (int)(sizeof runs / sizeof *runs); k++)
      if (!strcmp(kind, runs[k])) {
        char **av = malloc(sizeof *av * (size_t)(argc + 1));
        if (!av) return bad("out of memory%s%s", "", "");
        av[0] = argv[0];
        av[1] = (char *)runs[k];
        for (int x = i; x < argc; x++) av[2 + x - i] = argv[x];
        av[2 + argc - i] = NULL;
        int r = dispatch(pv, 2 + argc - i, av);
        free(av);
        return r;
      }
    int w = wrong_kind("run", argv[i], "analysis");
    if (w) return w;
    if (fc_job_load(argv[i], &j, err, sizeof err)) return bad("%s%s", err, "");
    i++;
  }
  /* the options of the analysis's type: its rows of the key table (fc_job_keys) that have one; run
     takes those of its file's type, which override the file's settings */
  fc_opt opts[96];
  const char *pos[1];
  int npos;
  if (fc_opts_from_keys(fc_job_keys, fc_job_scope(j.type), opts, (int)(sizeof opts / sizeof *opts)) < 0)
    return bad("%s: too many options%s", cmd, "");
  const fc_cmd *c = from_file                ? &CMD_RUN
                    : !strcmp(cmd, "forces") ? &CMD_FORCES
                    : !strcmp(cmd, "reach")  ? &CMD_REACH
                    : !strcmp(cmd, "map")    ? &CMD_MAP
                                             : &CMD_COUPLING;
  int pr = fc_opts_parse(c, argc, argv, i, opts, pos, 0, &npos, &j, bad);
  if (pr) return pr == 1 ? 0 : pr;
  fc_rc rc = fc_job_run(&j, pv, stdout, err, sizeof err);
  if (rc == FC_RC_BADINPUT) return bad("%s%s", err, "");
  if (rc) {
    fprintf(stderr, "fingercap: %s: %s\n", cmd, err);
    fc_out_cleanup_all();
  }
  return exit_of(rc);
}

/* ------------------------------------------------------------------ validate */

static int cmd_validate(fc_prov *pv, int argc, char **argv, int a0) {
  const char *out = "outputs/moment_arm_study";
  int quick = 0, force = 0;
  long threads = 0;
  const char *files[64];
  int nf = 0;
  char err[1200];
  const fc_opt opts[] = {
      FC_OPT_F("--quick", &quick, "a reduced size of every experiment (the test suite's)"),
      FC_OPT_W("--threads", &threads, 1, 256, "1..256", "the files'", "OpenMP threads (results do not depend on them)"),
      FC_OPT_S("--out", &out, "DIR", "outputs/moment_arm_study", "the output folder"),
      FC_OPT_F("--force", &force, "replace an output folder fingercap wrote before"),
      FC_OPT_END,
  };
  int pr = fc_opts_parse(&CMD_VALIDATE, argc, argv, a0, opts, files, 64, &nf, NULL, bad);
  if (pr) return pr == 1 ? 0 : pr;
  if (!nf) return bad("validate: no experiment files (make validate runs analysis/validate_*.ini)%s%s", "", "");
  fc_job *jobs = calloc((size_t)nf, sizeof *jobs);
  for (int i = 0; i < nf; i++) {
    int wk = wrong_kind("validate", files[i], "analysis");
    if (wk) {
      free(jobs);
      return wk;
    }
    if (fc_job_load(files[i], &jobs[i], err, sizeof err)) {
      free(jobs);
      return bad("%s%s", err, "");
    }
    if (jobs[i].type != FC_JOB_EXPERIMENT) {
      free(jobs);
      return bad("%s: [analysis] type = experiment expected (validate runs experiments)%s", files[i], "");
    }
    if (quick) jobs[i].quick = 1;
    if (threads) jobs[i].threads = (int)threads;
  }
  fc_prov_model(pv, "validation", 0, jobs[0].seed);
  fc_rc rc = fc_experiment_validate(jobs, nf, pv, out, force, err, sizeof err);
  free(jobs);
  if (rc == FC_RC_BADINPUT) return bad("%s%s", err, "");
  if (rc) {
    fprintf(stderr, "fingercap: validate: %s\n", err);
    fc_out_cleanup_all();
    return exit_of(rc);
  }
  printf("report in %s/report.md\n", out);
  return 0;
}

/* ------------------------------------------------------------------ design */

static int cmd_design(fc_prov *pv, int argc, char **argv, int a0) {
  /* --population POP.ini: the design over a population's fingers */
  for (int i = a0; i < argc; i++)
    if (!strcmp(argv[i], "--population")) return cmd_population(pv, argc, argv, a0, 0, 1);
  const char *file = NULL, *out = NULL, *model = NULL, *sets = NULL, *post = NULL;
  int force = 0, npos;
  char err[1200];
  const char *pop = NULL; /* --population: handled above, listed here for the help */
  const fc_opt opts[] = {
      FC_OPT_S("--model", &model, "M", "the file's, else human", MODEL_HELP),
      FC_OPT_S("--compare", &sets, "M1,M2|none", "human, human-fit",
               "the other parameter sets of the answer's spread (none: the model alone)"),
      FC_OPT_S("--posterior", &post, "FIT_DIR", NULL, "a fit's output folder whose posterior draws join the spread"),
      FC_OPT_S(
          "--population", &pop, "POP.ini", NULL,
          "the design over a population's fingers (then --threads, --resume, --out and --force as for population)"),
      FC_OPT_S("--out", &out, "DIR", "outputs/design/NAME", "the output folder"),
      FC_OPT_F("--force", &force, "replace an output folder fingercap wrote before"),
      FC_OPT_END};
  int pr = fc_opts_parse(&CMD_DESIGN, argc, argv, a0, opts, &file, 1, &npos, NULL, bad);
  (void)pop;
  if (pr) return pr == 1 ? 0 : pr;
  if (!file) return bad("design: missing DESIGN.ini (see fingercap design --help)%s%s", "", "");
  int wk = wrong_kind("design", file, "design");
  if (wk) return wk;
  char dir[700];
  fc_rc rc = fc_design_job(file, model, sets, post, out, force, pv, stdout, dir, sizeof dir, err, sizeof err);
  if (rc == FC_RC_BADINPUT) return bad("%s%s", err, "");
  if (rc) {
    fprintf(stderr, "fingercap: design: %s\n", err);
    fc_out_cleanup_all();
  }
  return exit_of(rc);
}

/* ------------------------------------------------------------------ fit */

static int cmd_fit(fc_prov *pv, int argc, char **argv, int a0) {
  const char *file = NULL, *out = NULL, *model = NULL, *topos = NULL;
  int force = 0, quick = 0, single = 0;
  long threads = 1, nprop = 0;
  char err[1500];
  int npos;
  const fc_opt opts[] = {
      FC_OPT_S("--model", &model, "M", "the fit file's", "the set the fit starts from"),
      FC_OPT_S("--topologies", &topos, "M1,M2,...", NULL,
               "other network topologies fitted to the same data and ranked by cross-validated error"),
      FC_OPT_W("--propose", &nprop, 1, 64, "1..64 loadings", NULL,
               "list the next experiment's N most informative loadings"),
      FC_OPT_F("--single", &single,
               "with --propose: single-tendon loads at round weights only (1, 2, 5, 10, 20, 50, 100, 200 N)"),
      FC_OPT_W("--threads", &threads, 1, 256, "1..256", "1", "OpenMP threads (results do not depend on them)"),
      FC_OPT_F("--quick", &quick, "a reduced fit (the test suite's)"),
      FC_OPT_S("--out", &out, "DIR", "outputs/fit/NAME", "the output folder"),
      FC_OPT_F("--force", &force, "replace an output folder fingercap wrote before"),
      FC_OPT_END,
  };
  int pr = fc_opts_parse(&CMD_FIT, argc, argv, a0, opts, &file, 1, &npos, NULL, bad);
  if (pr) return pr == 1 ? 0 : pr;
  if (!file) return bad("fit: missing FIT.ini (see fingercap fit --help)%s%s", "", "");
  int wk = wrong_kind("fit", file, "fit");
  if (wk) return wk;
  fc_rc rc =
      fc_fit_job(file, model, topos, out, force, (int)threads, quick, (int)nprop, single, pv, stdout, err, sizeof err);
  if (rc) {
    fprintf(stderr, "fingercap: %s\n", err);
    fc_out_cleanup_all();
  }
  return exit_of(rc);
}

/* ------------------------------------------------------------------ the manual */

/* fingercap --manual: the manual page (roff), its COMMANDS section made of every command's --help in
   the manual's form, so the page says what the program's tables say */
static int write_manual(fc_prov *pv) {
  FILE *f = stdout;
  fprintf(f, ".TH FINGERCAP 1 \"2026\" \"fingercap %s\" \"User Commands\"\n", FC_VERSION);
  fputs(".SH NAME\nfingercap \\- workspace and fingertip force capability of a tendon model of the index finger\n"
        ".SH SYNOPSIS\n",
        f);
  for (int i = 0; i < NCOMMANDS; i++) {
    fprintf(f, "%s.B fingercap %s\n", i ? ".br\n" : "", COMMANDS[i]->name);
    fc_opts_roff(f, COMMANDS[i]->args);
    fputc('\n', f);
  }
  fputs(".SH DESCRIPTION\n"
        "fingercap implements a bond graph tendon model of the index finger (six tendons, the extensor mechanism as "
        "a network of elastic elements, slack, joint stiffness, range limits, friction, fingertip contact), finds its "
        "steady states directly, and computes reachable joint sets, PIP:DIP coupling envelopes and feasible fingertip "
        "force sets. It fits the model to a finger's own measurements and reports cross\\-validated error, and runs "
        "populations of fingers for percentiles, required\\-force shares, Sobol indices and Morris screening.\n"
        ".PP\n"
        "An answer that depends on uncertain parameters is given with its spread over the other parameter sets "
        "(\\fB\\-\\-compare\\fR) or a fit's posterior (\\fB\\-\\-posterior\\fR). Every output records the "
        "fingercap version, the parameter set's checksum, the command line and the seed. Output folders appear only "
        "when complete.\n"
        ".PP\n"
        "A parameter set \\fIM\\fR is " MODEL_NAMES ". A posture \\fIP\\fR is " POSTURE_HELP ".\n"
        ".SH COMMANDS\n",
        f);
  fflush(f);
  fc_opts_help_to(f);
  manual = f;
  for (int i = 0; i < NCOMMANDS; i++) {
    char *av[3] = {(char *)"fingercap", (char *)COMMANDS[i]->name, (char *)"--help"};
    if (dispatch(pv, 3, av)) return EXIT_BADINPUT;
  }
  fc_opts_help_to(NULL);
  manual = NULL;
  fputs(".SH EXIT STATUS\n"
        "0 success; 2 bad input (the message names the file, line and field, and nothing is written); 3 a "
        "computation did not converge (nothing is written); 4 out of memory, or a file could not be read or written "
        "(nothing is left half\\-written).\n"
        ".SH ENVIRONMENT\n.TP\n.B FINGERCAP_DATA\n"
        "the folder holding postures/, models/ and web/ (default: found beside the program, in a source tree or in "
        "PREFIX/share/fingercap).\n.TP\n.B FINGERCAP_POSTURES\\fR, \\fBFINGERCAP_MODELS\\fR, \\fBFINGERCAP_WEB\n"
        "each folder on its own.\n"
        ".SH FILES\n.I PREFIX/share/fingercap/\n"
        "the named postures, the shipped parameter sets (topology variants and calibrated sets with their fit "
        "reports) and the explorer's page.\n.br\n.I PREFIX/share/doc/fingercap/\n"
        "the model (model.md), populations (population.md) and the README.\n"
        ".SH SEE ALSO\n"
        "The model and its equations: PREFIX/share/doc/fingercap/model.md; populations: population.md; the C "
        "library: fingercap.h and pkg\\-config fingercap.\n",
        f);
  return 0;
}

int main(int argc, char **argv) {
  fc_prov pv; /* what every output records: the command line, then the model and seed */
  fc_prov_init(&pv, argc, argv);
  if (!writes_nothing(argc, argv)) install_signal_handlers();
  fc_gsl_errors_returned();
  fc_progress_enable(1); /* on stderr, when it is a terminal */
  if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
    usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? EXIT_BADINPUT : 0;
  }
  if (!strcmp(argv[1], "--version")) {
    printf("fingercap %s\nmpi %s\n", FC_VERSION, fc_mpi_built() ? "yes" : "no");
    return 0;
  }
  if (!strcmp(argv[1], "--manual")) return write_manual(&pv);
  return dispatch(&pv, argc, argv);
}

static int dispatch(fc_prov *pv, int argc, char **argv) {
  if (!strcmp(argv[1], "solve")) return cmd_solve(pv, argc, argv, 2, 0);
  if (!strcmp(argv[1], "render")) return cmd_solve(pv, argc, argv, 2, 1);
  if (!strcmp(argv[1], "params")) return cmd_params(pv, argc, argv, 2);
  if (!strcmp(argv[1], "simulate")) return cmd_simulate(pv, argc, argv, 2);
  if (!strcmp(argv[1], "sequence")) return cmd_sequence(pv, argc, argv, 2);
  if (!strcmp(argv[1], "validate")) return cmd_validate(pv, argc, argv, 2);
  if (!strcmp(argv[1], "design")) return cmd_design(pv, argc, argv, 2);
  if (!strcmp(argv[1], "fit")) return cmd_fit(pv, argc, argv, 2);
  if (!strcmp(argv[1], "explore")) return cmd_explore(argc, argv, 2);
  if (!strcmp(argv[1], "population")) return cmd_population(pv, argc, argv, 2, 0, 0);
  if (!strcmp(argv[1], "merge")) return cmd_population(pv, argc, argv, 2, 1, 0);
  if (!strcmp(argv[1], "run") || !strcmp(argv[1], "map") || !strcmp(argv[1], "forces") || !strcmp(argv[1], "reach") ||
      !strcmp(argv[1], "coupling"))
    return cmd_analysis(pv, argc, argv, 2, argv[1]);
  return bad("unknown command '%s' (expected solve, render, simulate, validate, map, design, fit, explore, population, "
             "merge, sequence, params, run, forces, reach, coupling; see fingercap --help)%s",
             argv[1], "");
}
