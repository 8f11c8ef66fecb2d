/* fc_json.c: fc_json.h. */
#include "fc_json.h"

#include <math.h>

#include "fc_num.h"

void fc_json_escape(FILE *f, const char *s) {
  /* runs of plain characters written at once (a name is written whole), escapes one by one */
  const unsigned char *p = (const unsigned char *)(s ? s : "");
  while (*p) {
    const unsigned char *q = p;
    while (*q && *q != '"' && *q != '\\' && *q >= 0x20 && *q != 0x7f) q++;
    if (q > p) fwrite(p, 1, (size_t)(q - p), f);
    if (!*q) break;
    if (*q == '"' || *q == '\\') {
      fputc('\\', f);
      fputc(*q, f);
    } else if (*q == '\n') fputs("\\n", f);
    else if (*q == '\t') fputs("\\t", f);
    else if (*q == '\r') fputs("\\r", f);
    else fprintf(f, "\\u%04x", *q);
    p = q + 1;
  }
}

/* the separator and key before a value */
static void lead(fc_json *j, const char *key) {
  int d = j->depth;
  if (d > 0 && j->count[d - 1]++) fputs(j->lines && d == 1 ? ",\n " : ", ", j->f);
  if (key) {
    fputc('"', j->f);
    fc_json_escape(j->f, key);
    fputs("\": ", j->f);
  }
}

void fc_json_begin(fc_json *j, FILE *f, int lines) {
  j->f = f;
  j->depth = 0;
  j->lines = lines;
  for (int i = 0; i < 32; i++) j->count[i] = 0;
}

static void open_(fc_json *j, const char *key, char c) {
  lead(j, key);
  fputc(c, j->f);
  if (j->depth < 32) {
    j->count[j->depth] = 0;
    j->kind[j->depth] = c == '[';
  }
  j->depth++;
}

void fc_json_obj(fc_json *j, const char *key) { open_(j, key, '{'); }
void fc_json_arr(fc_json *j, const char *key) { open_(j, key, '['); }

void fc_json_end(fc_json *j) {
  if (j->depth <= 0) return;
  j->depth--;
  fputc(j->kind[j->depth] ? ']' : '}', j->f);
  if (j->depth == 0) fputc('\n', j->f);
}

void fc_json_num(fc_json *j, const char *key, double v) { fc_json_numf(j, key, "%.10g", v); }

void fc_json_numf(fc_json *j, const char *key, const char *fmt, double v) {
  lead(j, key);
  if (!isfinite(v)) {
    fputs("null", j->f);
    return;
  }
  const int p = fc_num_g_format(fmt); /* %g and %.Ng without printf (the same bytes, fc_num.h) */
  if (p < 0) {
    fprintf(j->f, fmt, v);
    return;
  }
  char b[64];
  fwrite(b, 1, (size_t)fc_num_g(b, sizeof b, v, p), j->f);
}

void fc_json_int(fc_json *j, const char *key, long v) {
  lead(j, key);
  fprintf(j->f, "%ld", v);
}

void fc_json_str(fc_json *j, const char *key, const char *s) {
  lead(j, key);
  fputc('"', j->f);
  fc_json_escape(j->f, s);
  fputc('"', j->f);
}

void fc_json_bool(fc_json *j, const char *key, int b) {
  lead(j, key);
  fputs(b ? "true" : "false", j->f);
}
void fc_json_null(fc_json *j, const char *key) {
  lead(j, key);
  fputs("null", j->f);
}

void fc_json_vec(fc_json *j, const char *key, const double *v, int n) {
  fc_json_arr(j, key);
  for (int i = 0; i < n; i++) fc_json_num(j, NULL, v[i]);
  fc_json_end(j);
}
