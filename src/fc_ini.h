/* fc_ini.h: reading INI files through inih with the line of every key known, the first error
 * recorded as "[section] key = value: what expected", and reported as "file:line: ...". Every
 * file reader of fingercap (parameters, postures, protocols, analysis and bounds files) uses it. */
#ifndef FC_INI_H
#define FC_INI_H

#include <stddef.h>
#include <stdio.h>

#include <ini.h>

typedef struct {
  FILE *f;
  int line;      /* the line being read, for the handler */
  int err_line;  /* where the first error was */
  char err[512]; /* the first error, without file and line */
} fc_ini;

/* parse path with handler h, whose user pointer is the caller's struct beginning with an fc_ini.
   0, or -1 with "path: cannot open", "path:line: message" or "path:line: not INI syntax". */
int fc_ini_parse(const char *path, fc_ini *ctx, ini_handler h, char *err, size_t errsz);
/* record the first error at the current line; returns 0 (what a handler returns to stop) */
int fc_ini_fail(fc_ini *ctx, const char *section, const char *name, const char *value, const char *what);
/* a finite number, surrounding blanks allowed: 0, or -1 */
int fc_parse_number(const char *s, double *x);

#endif
