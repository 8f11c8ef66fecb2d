/* fingercap.h: the public C interface of libfingercap (link with `pkg-config --cflags --libs
 * fingercap`).
 *
 * The interface is the calls of `fingercap explore`'s JSON API, made in-process: a call names what
 * to compute and gives its arguments as key/value strings (the query of the HTTP API), and gets
 * back the same JSON document the server sends. Every result a user of the command line knows is
 * there, with the same field names as `fingercap solve --json` and `fingercap forces --json`:
 *
 *   "solve"    model, from, lock, contact, friction, kenv, TENDON=SPEC...  the steady state
 *   "forces"   model, posture, contact, set, exact, without, kenv, threads  the force sets (compliant,
 *                                                                           exact maxima, torque_map;
 *                                                                           threads 2 by default)
 *   "reach"    model, samples                                               the (PIP, DIP) region
 *   "coupling" model, fingers, seed, arm_pm, stiff_pm, steps                PIP:DIP slopes, envelope
 *   "models"                                                                the parameter sets
 *   "model"    model                                                        one set (a name or a path)
 *   "postures"                                                              the named postures
 *
 * and the calls that write an output folder, as the command of the same name does (the answer: the
 * folder, its files and what the command would print; the tables are the command's CSV files):
 *
 *   "map"        out, model, mcp, pip, step, dip, set, without, contact, ...  (fingercap map's options)
 *   "design"     file, out, model, compare, posterior, force
 *   "fit"        file, out, model, topologies, threads, quick, propose, force
 *   "population" file, out, threads, force
 *
 * A model may be a parameter file's path wherever a model is named (the params.ini a fit writes).
 *
 * (docs/model.md describes the model; docs/commands/explore.md every argument.)
 *
 * Ownership: a context is made by fingercap_open and freed by fingercap_close; a result string is
 * the caller's, freed with fingercap_free. Thread safety: one context may serve calls from several
 * threads at once (each call works on its own state; parameter sets are read once, under a lock,
 * and shared read-only). The library installs no signal handler, prints nothing and never exits.
 */
#ifndef FINGERCAP_H
#define FINGERCAP_H

#ifdef __cplusplus
extern "C" {
#endif

#define FINGERCAP_VERSION_MAJOR 0
#define FINGERCAP_VERSION_MINOR 1
#define FINGERCAP_VERSION_PATCH 0

/* return codes */
enum {
  FINGERCAP_OK = 0,
  FINGERCAP_EBADINPUT = 2, /* an argument the model cannot use; the JSON says which and why */
  FINGERCAP_ENOCONV = 3,   /* the computation did not converge (a solve's JSON has "converged": false) */
  FINGERCAP_ENOTFOUND = 4, /* no such call */
  FINGERCAP_ENOMEM = 5,
  FINGERCAP_EINVAL = 6 /* a NULL where a value is needed */
};

/* "0.1.0" */
const char *fingercap_version(void);
/* a sentence for a return code */
const char *fingercap_strerror(int code);

typedef struct fingercap_ctx fingercap_ctx;

/* a context whose default model is default_model ("human" when NULL) and whose parameter files
   come from models_dir (NULL: the shipped ones, found beside the library); NULL on failure, with
   the reason in err (errsz bytes) when err is not NULL. It turns GSL's abort-on-error handler off
   for the process (gsl_set_error_handler_off): fingercap checks the status of every GSL call, and
   a GSL error must come back as an error code, not end the program */
fingercap_ctx *fingercap_open(const char *default_model, const char *models_dir, char *err, unsigned long errsz);
void fingercap_close(fingercap_ctx *c);

/* one call: nargs key/value pairs; *json_out receives the answer (always JSON, {"error": ...}
   when the code is not FINGERCAP_OK), to be freed with fingercap_free */
int fingercap_call(fingercap_ctx *c, const char *call, int nargs, const char *const *keys, const char *const *values,
                   char **json_out);
void fingercap_free(void *p);

/* the steady state as numbers: the typed form of the "solve" call, for C and C++ programs that
   would rather not parse JSON (the same arguments; the same values as the JSON's fields of the
   same names) */
#define FINGERCAP_MAX_TENDONS 8
#define FINGERCAP_MAX_ELEMENTS 40
typedef struct {
  int converged;   /* 1; 0: the fields hold the last iterate (and the status says why) */
  char status[32]; /* "converged", "line search failed", ... */
  int iterations;
  double residual;  /* the largest equation residual (N mm at a joint, or N at a node) */
  double q_deg[4];  /* ab, mcp, pip, dip */
  double tip_mm[3]; /* the fingertip, base frame */
  int contact;      /* 1: tip_force_N is the tared force on the environment (base frame) */
  double tip_force_N[3];
  int ntendons;
  char tendon[FINGERCAP_MAX_TENDONS][16];
  double excursion_mm[FINGERCAP_MAX_TENDONS];
  int nelements;
  char element[FINGERCAP_MAX_ELEMENTS][16];
  double tension_N[FINGERCAP_MAX_ELEMENTS];
  double slack_mm[FINGERCAP_MAX_ELEMENTS];
} fingercap_state;

/* one solve into *out: FINGERCAP_OK, FINGERCAP_ENOCONV (out holds the last iterate), or
   FINGERCAP_EBADINPUT with the reason in err (errsz bytes) */
int fingercap_solve(fingercap_ctx *c, int nargs, const char *const *keys, const char *const *values,
                    fingercap_state *out, char *err, unsigned long errsz);

/* n steady states in one call, on threads (the kernel's speed from a language that would pay a
   call's overhead per solve): row i hangs weights_N[i * nt + t] newtons on tendon t (nt the
   model's tendons, in its order; NAN leaves the tendon soft), the finger free, starting from
   `from` (a posture's name or "ab,mcp,pip,dip" in degrees; NULL: the model's rest posture).
   Outputs, each NULL to leave out: q_deg[n][4] (ab, mcp, pip, dip), tip_mm[n][3] (base frame),
   converged[n]. Every row's numbers are those of fingercap_solve with the same load, whatever
   the number of threads. FINGERCAP_OK when every row converged, FINGERCAP_ENOCONV when one did
   not (its row holds the last iterate), FINGERCAP_EBADINPUT with the reason in err. */
int fingercap_solve_many(fingercap_ctx *c, const char *model, const char *from, int n, int nt, const double *weights_N,
                         int threads, double *q_deg, double *tip_mm, int *converged, char *err, unsigned long errsz);

#ifdef __cplusplus
}
#endif

#endif
