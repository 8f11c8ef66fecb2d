/* fc_population_job.c: a population job (fc_population.h). */
#include "fc_population.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_design.h"
#include "fc_io.h"

/* the design's outputs in place of the file's: the peak assist at each joint and whether the
   tendons alone serve it */
static int design_outputs(fc_population *p, const fc_model *m, const char *design, char *err, size_t errsz) {
  fc_design_in *d = calloc(1, sizeof *d);
  if (!d) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  char msg[1200];
  if (fc_design_load(design, m, d, msg, sizeof msg)) {
    free(d);
    snprintf(err, errsz, "%s", msg);
    return -1;
  }
  fc_population_free_designs(p); /* the file's own */
  static const char *const jn[3] = {"mcp", "pip", "dip"};
  p->nout = 4;
  for (int k = 0; k < 4; k++) {
    fc_pop_out *o = &p->out[k];
    memset(o, 0, sizeof *o);
    snprintf(o->design, sizeof o->design, "%s", design);
    if (k < 3) {
      snprintf(o->name, sizeof o->name, "assist_%s", jn[k]);
      o->kind = FC_OUT_ASSIST;
      o->joint = k;
    } else {
      snprintf(o->name, sizeof o->name, "alone");
      o->kind = FC_OUT_ALONE;
      o->has_req = 1;
      o->req = 1;
    }
    o->des = d; /* one design for the four (freed once: fc_population_free_designs) */
  }
  return 0;
}

fc_rc fc_population_job(const char *file, const fc_popjob_opts *o, char *shown, size_t shownsz, char *err,
                        size_t errsz) {
  fc_population *pop = calloc(1, sizeof *pop); /* large: not on the stack */
  if (!pop) {
    snprintf(err, errsz, "out of memory");
    return FC_RC_NOMEM;
  }
  fc_prov pv[1] = {fc_prov_of(o->prov)}; /* the command line's, with the model and the seed */
  fc_model m;
  const fc_comm *comm = o->comm && o->comm->size > 1 ? o->comm : NULL;
  const int rank = comm ? comm->rank : 0;
  int loaded = (o->design ? fc_population_load_fingers : fc_population_load)(file, pop, &m, err, errsz) == 0,
      ok = loaded, staged = 0;
  fc_rc rc = FC_RC_BADINPUT;
  if (ok && o->design && design_outputs(pop, &m, o->design, err, errsz)) ok = 0;
  fc_pop_run_opts ro = {o->threads, o->shard, o->nshards > 1 ? o->nshards : 1, NULL, o->resume, o->every, comm,
                        pv,         o->log};
  char dir[700], ck[800];
  fc_outdir od;
  if (ok && rank == 0) {
    fc_prov_model(pv, m.name, m.checksum, pop->seed);
    if (o->out) snprintf(dir, sizeof dir, "%s", o->out);
    else if (ro.nshards > 1)
      snprintf(dir, sizeof dir, "outputs/population/%s.shard%dof%d", pop->name, o->shard, ro.nshards);
    else snprintf(dir, sizeof dir, "outputs/population/%s%s", pop->name, o->design ? "_design" : "");
    size_t n = strlen(dir);
    while (n > 1 && dir[n - 1] == '/') dir[--n] = 0;
    snprintf(ck, sizeof ck, "%s.checkpoint", dir);
    ro.checkpoint = ck;
    /* a checkpoint left by an interrupted run is continued with --resume, discarded with --force,
       and otherwise kept: a forgotten flag must not cost a long run */
    long done = 0, total = 0;
    char msg[1200];
    int have = fc_population_checkpoint_info(&m, pop, &ro, &done, &total, msg, sizeof msg);
    if (have != 0 && !o->force && !(o->resume && have > 0)) {
      if (have > 0)
        snprintf(err, errsz,
                 "%s: an interrupted run's checkpoint (row %ld of %ld): pass --resume to continue it, or --force to "
                 "start again",
                 ck, done, total);
      else snprintf(err, errsz, "%s; pass --force to discard it", msg);
      ok = 0;
    } else {
      if (have != 0 && !(o->resume && have > 0)) fc_remove_tree(ck);
      ok = staged = fc_outdir_begin(&od, dir, o->force, err, errsz) == 0;
    }
  }
  /* every rank goes on only when every rank could read the file and rank 0 could stage its folder */
  if (comm && !comm->all_ok(ok)) {
    if (ok)
      snprintf(err, errsz, "%s: another rank could not read it (or stage the output folder): see its message", file);
    if (staged) fc_outdir_abort(&od);
    goto done;
  }
  if (!ok) goto done;
  if (rank != 0) {
    rc = fc_population_run(&m, pop, NULL, &ro, err, errsz) ? FC_RC_NOCONV : FC_RC_OK;
    goto done;
  }
  int run = fc_population_run(&m, pop, od.stage, &ro, err, errsz);
  if (run == -4) { /* a full disk: the checkpoint's parts go too, or they would keep it full */
    fc_outdir_abort(&od);
    fc_remove_tree(ck);
    size_t n = strlen(err);
    snprintf(err + n, errsz - n, "; nothing written (the checkpoint removed, so as not to keep the disk full)");
    rc = FC_RC_IO;
    goto done;
  }
  if (run || fc_outdir_commit(&od, pv, err, errsz)) {
    fc_outdir_abort(&od);
    rc = run ? FC_RC_NOCONV : FC_RC_IO;
    goto done;
  }
  fc_remove_tree(ck);
  snprintf(shown, shownsz, "%s", dir);
  rc = FC_RC_OK;
done:
  if (loaded) {
    fc_population_free(pop);
    fc_model_free(&m);
  }
  free(pop);
  return rc;
}

fc_rc fc_population_merge_job(const char *file, const char *const *shards, int nshards, const char *out, int force,
                              const fc_prov *prov, char *shown, size_t shownsz, char *err, size_t errsz) {
  fc_population *pop = calloc(1, sizeof *pop); /* large: not on the stack */
  if (!pop) {
    snprintf(err, errsz, "out of memory");
    return FC_RC_NOMEM;
  }
  fc_prov pv[1] = {fc_prov_of(prov)}; /* with the model and the seed */
  fc_model m;
  if (fc_population_load(file, pop, &m, err, errsz)) {
    free(pop);
    return FC_RC_BADINPUT;
  }
  fc_prov_model(pv, m.name, m.checksum, pop->seed);
  char dir[700];
  if (out) snprintf(dir, sizeof dir, "%s", out);
  else snprintf(dir, sizeof dir, "outputs/population/%s", pop->name);
  fc_outdir od;
  fc_rc rc = FC_RC_BADINPUT;
  if (fc_outdir_begin(&od, dir, force, err, errsz)) goto done;
  if (fc_population_merge(&m, pop, pv, shards, nshards, od.stage, err, errsz) ||
      fc_outdir_commit(&od, pv, err, errsz)) {
    fc_outdir_abort(&od);
    goto done;
  }
  snprintf(shown, shownsz, "%s", dir);
  rc = FC_RC_OK;
done:
  fc_population_free(pop);
  fc_model_free(&m);
  free(pop);
  return rc;
}
