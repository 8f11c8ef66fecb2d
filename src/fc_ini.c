/* fc_ini.c: inih driven line by line, so that every key's line is known. */
#include "fc_ini.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static char *reader(char *s, int n, void *u) {
  fc_ini *c = u;
  char *r = fgets(s, n, c->f);
  if (r) c->line++;
  return r;
}

int fc_ini_parse(const char *path, fc_ini *c, ini_handler h, char *err, size_t errsz) {
  c->line = 0; c->err_line = 0; c->err[0] = 0;
  c->f = fopen(path, "r");
  if (!c->f) { snprintf(err, errsz, "%s: cannot open: %s", path, strerror(errno)); return -1; }
  int rc = ini_parse_stream(reader, c, h, c);
  fclose(c->f);
  c->f = NULL;
  if (c->err[0]) { snprintf(err, errsz, "%s:%d: %s", path, c->err_line, c->err); return -1; }
  if (rc > 0) { snprintf(err, errsz, "%s:%d: not INI syntax (expected [section] or key = value)", path, rc); return -1; }
  if (rc < 0) { snprintf(err, errsz, "%s: cannot read", path); return -1; }
  return 0;
}

int fc_ini_fail(fc_ini *c, const char *section, const char *name, const char *value, const char *what) {
  if (!c->err[0]) {
    c->err_line = c->line;
    snprintf(c->err, sizeof c->err, "[%s] %s = %s: %s", section, name, value, what);
  }
  return 0;
}

int fc_parse_number(const char *s, double *x) {
  char *e;
  errno = 0;
  *x = strtod(s, &e);
  while (*e && isspace((unsigned char)*e)) e++;
  return (e == s || *e || errno == ERANGE || !isfinite(*x)) ? -1 : 0;
}
