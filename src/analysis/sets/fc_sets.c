/* fc_sets.c: the parameter sets an answer's spread is taken over (fc_sets.h). */
#include "fc_sets.h"

#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int add(fc_sets *s, const fc_model *self, fc_model *m) {
  for (int k = 0; k < s->n; k++)
    if (s->m[k].checksum == m->checksum) return 0;
  if (self && self->checksum == m->checksum) return 0;
  s->m[s->n++] = *m;
  return 1;
}

int fc_sets_open(fc_sets *s, const fc_model *self, const char *compare, const char *posterior, char *err,
                 size_t errsz) {
  memset(s, 0, sizeof *s);
  s->m = calloc(FC_SETS_MAX, sizeof *s->m);
  if (!s->m) {
    snprintf(err, errsz, "out of memory");
    return -1;
  }
  char list[600];
  snprintf(list, sizeof list, "%s", compare && compare[0] ? compare : FC_SETS_DEFAULT);
  if (strcmp(list, "none")) {
    for (char *nm = list, *next; nm && *nm && s->n < FC_SETS_MAX; nm = next) {
      char *comma = strchr(nm, ',');
      next = comma ? comma + 1 : NULL;
      if (comma) *comma = 0;
      while (*nm == ' ') nm++;
      if (!*nm) continue;
      fc_model m;
      char e2[800];
      if (fc_model_open(&m, nm, e2, sizeof e2)) {
        snprintf(err, errsz, "compare: %.100s: %.600s", nm, e2);
        fc_sets_free(s);
        return -1;
      }
      if (!add(s, self, &m)) fc_model_free(&m);
    }
  }
  if (posterior && posterior[0]) {
    char pat[700];
    snprintf(pat, sizeof pat, "%s/posterior/draw_*.ini", posterior);
    glob_t gl;
    if (glob(pat, 0, NULL, &gl) || gl.gl_pathc == 0) {
      globfree(&gl);
      snprintf(err, errsz, "posterior %.400s: no posterior/draw_*.ini there (a folder `fingercap fit` wrote)",
               posterior);
      fc_sets_free(s);
      return -1;
    }
    snprintf(s->posterior, sizeof s->posterior, "%s", posterior);
    for (size_t g = 0; g < gl.gl_pathc && s->n < FC_SETS_MAX; g++) {
      fc_model m;
      char e2[800];
      if (fc_model_load(&m, gl.gl_pathv[g], e2, sizeof e2)) {
        snprintf(err, errsz, "posterior: %.700s", e2);
        globfree(&gl);
        fc_sets_free(s);
        return -1;
      }
      s->m[s->n++] = m; /* a draw is kept even where its parameters equal another's */
      s->ndraw++;
    }
    globfree(&gl);
  }
  return 0;
}

void fc_sets_free(fc_sets *s) {
  if (s->m)
    for (int k = 0; k < s->n; k++) fc_model_free(&s->m[k]);
  free(s->m);
  memset(s, 0, sizeof *s);
}

static int cmp_dbl(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

double fc_sets_quantile(double *v, int n, double p) {
  if (n < 1) return NAN;
  qsort(v, (size_t)n, sizeof *v, cmp_dbl);
  const double h = p * (n - 1);
  const int i = (int)floor(h);
  return i + 1 < n ? v[i] + (h - i) * (v[i + 1] - v[i]) : v[n - 1];
}
