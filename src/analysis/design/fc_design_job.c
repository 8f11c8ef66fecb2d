/* fc_design_job.c: a design file run whole, as `fingercap design` and the library's design call run it:
 * read with its model, computed on that model and on the other parameter sets (the answer's spread),
 * and written, figures and report, into a folder that appears only when complete. */
#include "fc_design.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_io.h"
#include "fc_sets.h"

fc_rc fc_design_job(const char *file, const char *model, const char *compare, const char *posterior, const char *out,
                    int force, const fc_prov *pv_in, FILE *log, char *dir, size_t dirsz, char *err, size_t errsz) {
  fc_prov pv[1] = {fc_prov_of(pv_in)};
  fc_design_in *d = calloc(1, sizeof *d), *dd = calloc(1, sizeof *dd);
  fc_design_out *r = calloc(1, sizeof *r);
  fc_design_out *ro[FC_DES_MAXSETS] = {0};
  fc_design_figs *g = calloc(1, sizeof *g);
  fc_model m;
  int have_m = 0, have_sets = 0;
  fc_sets os;
  fc_outdir od;
  memset(&od, 0, sizeof od);
  int staged = 0;
  fc_rc rc = FC_RC_NOMEM;
  if (!d || !dd || !r || !g) {
    snprintf(err, errsz, "out of memory");
    goto done;
  }
  /* the file names its model, and its postures are read with it: read once for the name */
  rc = FC_RC_BADINPUT;
  if (fc_design_load(file, NULL, d, err, errsz)) goto done;
  if (model) snprintf(d->model, sizeof d->model, "%s", model);
  char keep[512];
  snprintf(keep, sizeof keep, "%s", d->model);
  if (fc_model_open(&m, keep, err, errsz)) goto done;
  have_m = 1;
  if (fc_design_load(file, &m, d, err, errsz)) goto done;
  snprintf(d->model, sizeof d->model, "%s", keep);
  fc_prov_model(pv, m.name, m.checksum, 0);
  rc = FC_RC_NOCONV;
  if (fc_design_run(&m, d, r, err, errsz)) goto done;
  /* the same file on the other parameter sets: by name (compare A,B; default the shipped human and
     human-fit; "none" for the model alone), then a fit's posterior draws: the answer's spread */
  fc_design_sets u;
  memset(&u, 0, sizeof u);
  u.n = 1;
  snprintf(u.name[0], sizeof u.name[0], "%s", m.name);
  u.checksum[0] = m.checksum;
  u.out[0] = r;
  rc = FC_RC_BADINPUT;
  if (fc_sets_open(&os, &m, compare, posterior, err, errsz)) goto done;
  have_sets = 1;
  snprintf(u.posterior, sizeof u.posterior, "%s", os.posterior);
  rc = FC_RC_NOCONV;
  for (int k = 0; k < os.n && u.n < FC_DES_MAXSETS; k++) {
    ro[u.n] = calloc(1, sizeof *ro[u.n]);
    char e2[1200];
    if (!ro[u.n] || fc_design_load(file, &os.m[k], dd, e2, sizeof e2) ||
        fc_design_run(&os.m[k], dd, ro[u.n], e2, sizeof e2)) {
      snprintf(err, errsz, "on set %s: %s", os.m[k].name, ro[u.n] ? e2 : "out of memory");
      goto done;
    }
    snprintf(u.name[u.n], sizeof u.name[0], "%s", os.m[k].name);
    u.checksum[u.n] = os.m[k].checksum;
    u.out[u.n] = ro[u.n];
    u.n++;
    u.ndraw += k >= os.n - os.ndraw;
  }
  if (out) snprintf(dir, dirsz, "%s", out);
  else snprintf(dir, dirsz, "outputs/design/%s", d->name);
  rc = FC_RC_BADINPUT;
  if (fc_outdir_begin(&od, dir, force, err, errsz)) goto done;
  staged = 1;
  rc = FC_RC_IO;
  if (fc_design_figures(&m, d, r, g, err, errsz) || fc_design_write(&m, d, r, g, &u, pv, od.stage, err, errsz) ||
      (u.n > 1 && fc_design_sets_write(d, &u, pv, od.stage, err, errsz)) || fc_outdir_commit(&od, pv, err, errsz))
    goto done;
  staged = 0;
  if (log) {
    if (u.n > 1) {
      char sent[4096];
      fc_design_sets_sentence(d, &u, sent, sizeof sent);
      fprintf(log, "%s\n", sent);
    }
    fprintf(log, "report in %s/report.md\n", dir);
  }
  rc = FC_RC_OK;
done:
  if (staged) fc_outdir_abort(&od);
  if (have_sets) fc_sets_free(&os);
  if (have_m) fc_model_free(&m);
  for (int k = 1; k < FC_DES_MAXSETS; k++) free(ro[k]);
  free(g);
  free(dd);
  free(d);
  free(r);
  return rc;
}
