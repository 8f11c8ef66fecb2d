/* fc_json.h: the one JSON writer every JSON output uses (solve --json, forces --json and
 * summary.json, the analyses' --json lines, the explorer's API, the library's calls).
 *
 * It streams (nothing is built in memory: a force set's vertex list is written as it is read),
 * writes keys and strings escaped (quotes, backslashes, control bytes as \u00XX), numbers in
 * %.10g unless a format is given, and a number that is not finite (NaN, inf) as null, so that
 * every output parses. Separators and nesting are kept by the writer, at most 32 levels deep.
 * Inside an object every value takes a key; inside an array (or at the top) key is NULL. */
#ifndef FC_JSON_H
#define FC_JSON_H

#include <stdio.h>

typedef struct {
  FILE *f;
  int depth;
  int count[32]; /* values written at each level */
  char kind[32]; /* 0 object, 1 array */
  int lines;     /* top-level object: each key on its own line */
} fc_json;

/* lines != 0: the top-level object's members one a line (the readable form of the files) */
void fc_json_begin(fc_json *j, FILE *f, int lines);
void fc_json_obj(fc_json *j, const char *key);
void fc_json_arr(fc_json *j, const char *key);
void fc_json_end(fc_json *j);
void fc_json_num(fc_json *j, const char *key, double v);
/* a number with a printf format for one double ("%.6g", "%.4f") */
void fc_json_numf(fc_json *j, const char *key, const char *fmt, double v);
void fc_json_int(fc_json *j, const char *key, long v);
void fc_json_str(fc_json *j, const char *key, const char *s);
void fc_json_bool(fc_json *j, const char *key, int b);
void fc_json_null(fc_json *j, const char *key);
/* an array of n numbers */
void fc_json_vec(fc_json *j, const char *key, const double *v, int n);
/* a string escaped for JSON, without quotes, into f */
void fc_json_escape(FILE *f, const char *s);

#endif
