/* fc_ini.c: inih driven line by line, so that every key's line is known. */
#include "fc_ini.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

struct fc_ini_seen {
  char sec[128], key[64]; /* key "" for the section itself */
  int line;
};

static int seen_find(const fc_ini *c, const char *sec, const char *key);
static int seen_add(fc_ini *c, const char *sec, const char *key);

/* a line longer than inih's buffer, given to inih as it would read it: a comment as an empty
   line, KEY = VALUE as KEY = (a stand-in), its value (after the delimiter, without an inline
   ';' comment, trimmed as inih trims) kept for the handler; 0, or -1 when it cannot be (a header
   or a key that long) */
#define LONG_STANDIN "\x01"
static int shorten(fc_ini *c, const char *l, char *s, int n) {
  const char *b = l;
  while (*b == ' ' || *b == '\t') b++;
  if (*b == ';' || *b == '#' || *b == '\n' || *b == '\r' || !*b) {
    snprintf(s, (size_t)n, "\n");
    return 0;
  }
  if (*b == '[' || b != l) return -1; /* a header, or an indented (continued) line: refused as too long */
  const char *d = b + strcspn(b, "=:");
  if (!*d || d - b > 128) return -1;
  const char *v = d + 1;
  while (*v == ' ' || *v == '\t') v++;
  size_t vl = strcspn(v, "\r\n");
  for (const char *q = v + 1; q < v + vl; q++) /* an inline comment: ';' after a blank */
    if (*q == ';' && (q[-1] == ' ' || q[-1] == '\t')) {
      vl = (size_t)(q - v);
      break;
    }
  while (vl && (v[vl - 1] == ' ' || v[vl - 1] == '\t')) vl--;
  free(c->longval);
  if (!(c->longval = malloc(vl + 1))) return -1;
  memcpy(c->longval, v, vl);
  c->longval[vl] = 0;
  snprintf(s, (size_t)n, "%.*s= " LONG_STANDIN "\n", (int)(d - b), b);
  return 0;
}

static char *reader(char *s, int n, void *u) {
  fc_ini *c = u;
  free(c->longval);
  c->longval = NULL;
  ssize_t got = getline(&c->lbuf, &c->lcap, c->f);
  if (got <= 0) return NULL;
  char *r = s;
  const char *l = c->lbuf;
  {
    c->line++;
    /* a line longer than the most fingercap takes: refused, never read in part (inih alone would
       split it and read its end as a line of its own: a comment's tail taken for a key) */
    const size_t len = (size_t)got - (c->lbuf[got - 1] == '\n') - (got > 1 && c->lbuf[got - 2] == '\r');
    if (len > FC_INI_MAX_LINE || strlen(l) != (size_t)got) {
      if (!c->err[0]) {
        c->err_line = c->line;
        if (strlen(l) != (size_t)got) snprintf(c->err, sizeof c->err, "not a text line (byte 0x00)");
        else
          snprintf(c->err, sizeof c->err,
                   "the line is %zu characters long, longer than the %d the reader takes: break it (a comment into "
                   "several # lines)",
                   len, FC_INI_MAX_LINE);
      }
      return NULL;
    }
    if ((size_t)got < (size_t)n - 1) memcpy(s, l, (size_t)got + 1);
    else if (shorten(c, l, s, n)) {
      if (!c->err[0]) {
        c->err_line = c->line;
        snprintf(c->err, sizeof c->err,
                 "the line is %zu characters long: a section header or a key's name that long is not read", len);
      }
      return NULL;
    }
    c->indented = (s[0] == ' ' || s[0] == '\t');
    const char *b = s;
    while (*b == ' ' || *b == '\t') b++;
    if (*b == '[') {
      c->sec_line = c->line;
      /* a section header: each section once, wherever it appears again (right after itself too,
         where inih would go on in the same section: its keys merged silently) */
      const char *e = strchr(b + 1, ']');
      if (e && (size_t)(e - b - 1) < sizeof c->seen[0].sec) {
        char name[sizeof c->seen[0].sec];
        memcpy(name, b + 1, (size_t)(e - b - 1));
        name[e - b - 1] = 0;
        const int first = seen_find(c, name, "");
        if (first && !c->err[0]) {
          char esc[160];
          fc_ini_escape(name, esc, sizeof esc);
          c->err_line = c->line;
          snprintf(c->err, sizeof c->err, "[%s]: appears a second time (first at line %d); each section once", esc,
                   first);
          return NULL;
        }
        if (!first && seen_add(c, name, "")) {
          if (!c->err[0]) {
            c->err_line = c->line;
            snprintf(c->err, sizeof c->err, "out of memory");
          }
          return NULL;
        }
      }
    }
    /* text only: a control character (other than tab and the line end) or a byte that is not
       part of UTF-8 stops the read here, reported with the bytes escaped */
    for (const unsigned char *p = (const unsigned char *)l; *p; p++) {
      if (*p == '\n' || *p == '\r' || *p == '\t') continue;
      if (*p < 0x20 || *p == 0x7f || *p == 0xc0 || *p == 0xc1 || *p >= 0xf5) {
        if (!c->err[0]) {
          char esc[160];
          fc_ini_escape(l, esc, sizeof esc);
          c->err_line = c->line;
          snprintf(c->err, sizeof c->err, "not a text line (byte 0x%02x): %s", *p, esc);
        }
        return NULL;
      }
    }
  }
  return r;
}

static int seen_find(const fc_ini *c, const char *sec, const char *key) {
  for (int i = 0; i < c->nseen; i++)
    if (!strcmp(c->seen[i].sec, sec) && !strcmp(c->seen[i].key, key)) return c->seen[i].line;
  return 0;
}

static int seen_add(fc_ini *c, const char *sec, const char *key) {
  if (c->nseen == c->capseen) {
    int cap = c->capseen ? 2 * c->capseen : 64;
    fc_ini_seen *t = realloc(c->seen, sizeof *t * (size_t)cap);
    if (!t) return -1;
    c->seen = t;
    c->capseen = cap;
  }
  fc_ini_seen *e = &c->seen[c->nseen++];
  snprintf(e->sec, sizeof e->sec, "%s", sec);
  snprintf(e->key, sizeof e->key, "%s", key);
  e->line = c->line;
  return 0;
}

/* between inih and the reader's handler: the checks every fingercap file gets */
static int checked(void *u, const char *sec, const char *name, const char *value) {
  fc_ini *c = u;
  if (c->err[0]) return 0;
  if (value && c->longval && !strcmp(value, LONG_STANDIN)) value = c->longval; /* a long line's value */
  if (name && c->indented) {
    char msg[200];
    snprintf(msg, sizeof msg,
             "an indented line (a continuation of %s for the INI reader); write every key on its own line, unindented",
             name);
    return fc_ini_fail(c, sec, name, value, msg);
  }
  if (strcmp(sec, c->cur)) snprintf(c->cur, sizeof c->cur, "%s", sec); /* each header once: the reader checks it */
  if (name) {
    int first = seen_find(c, sec, name);
    if (first) {
      char msg[160];
      snprintf(msg, sizeof msg, "%s is given a second time in [%s] (first at line %d); each key once", name, sec,
               first);
      return fc_ini_fail(c, sec, name, value, msg);
    }
    if (seen_add(c, sec, name)) return fc_ini_fail(c, sec, name, value, "out of memory");
  }
  return c->h(u, sec, name, value);
}

int fc_ini_parse(const char *path, fc_ini *c, ini_handler h, char *err, size_t errsz) {
  c->line = 0;
  c->err_line = 0;
  c->err[0] = 0;
  c->h = h;
  c->seen = NULL;
  c->nseen = c->capseen = 0;
  c->cur[0] = 0;
  c->indented = 0;
  c->sec_line = 0;
  c->lbuf = c->longval = NULL;
  c->lcap = 0;
  c->f = fopen(path, "r");
  if (!c->f) {
    snprintf(err, errsz, "%s: cannot open: %s", path, strerror(errno));
    return -1;
  }
  int rc = ini_parse_stream(reader, c, checked, c);
  fclose(c->f);
  c->f = NULL;
  free(c->lbuf);
  free(c->longval);
  c->lbuf = c->longval = NULL;
  free(c->seen);
  c->seen = NULL;
  c->nseen = c->capseen = 0;
  if (c->err[0]) {
    snprintf(err, errsz, "%s:%d: %s", path, c->err_line, c->err);
    return -1;
  }
  if (rc > 0) {
    snprintf(err, errsz, "%s:%d: not INI syntax (expected [section] or key = value)", path, rc);
    return -1;
  }
  if (rc < 0) {
    snprintf(err, errsz, "%s: cannot read", path);
    return -1;
  }
  return 0;
}

void fc_ini_escape(const char *s, char *out, size_t n) {
  size_t k = 0;
  const unsigned char *p = (const unsigned char *)s;
  while (*p && k + 5 < n) {
    if (*p == '\n' || *p == '\r') {
      p++;
      continue;
    }
    if (*p >= 0x20 && *p < 0x7f) {
      out[k++] = (char)*p++;
      continue;
    }
    /* a well-formed UTF-8 sequence is kept (a name with accents), anything else escaped */
    int len = *p >= 0xc2 && *p <= 0xdf ? 2 : *p >= 0xe0 && *p <= 0xef ? 3 : *p >= 0xf0 && *p <= 0xf4 ? 4 : 0;
    int ok = len > 0 && k + (size_t)len < n;
    for (int i = 1; ok && i < len; i++) ok = (p[i] & 0xc0) == 0x80;
    if (ok) {
      for (int i = 0; i < len; i++) out[k++] = (char)*p++;
      continue;
    }
    k += (size_t)snprintf(out + k, n - k, "\\x%02x", *p++);
  }
  if (n) out[k < n ? k : n - 1] = 0;
}

int fc_ini_fail(fc_ini *c, const char *section, const char *name, const char *value, const char *what) {
  if (!c->err[0]) {
    c->err_line = c->line;
    snprintf(c->err, sizeof c->err, "[%s] %s = %s: %s", section, name, value, what);
  }
  return 0;
}

int fc_ini_copy(fc_ini *c, char *dst, size_t n, const char *section, const char *name, const char *value) {
  size_t k = strlen(value);
  if (k >= n) {
    char msg[96];
    snprintf(msg, sizeof msg, "too long (at most %zu characters)", n - 1);
    fc_ini_fail(c, section, name, value, msg);
    return -1;
  }
  memcpy(dst, value, k + 1);
  return 0;
}

int fc_ini_fail_section(fc_ini *c, const char *section, const char *what) {
  if (!c->err[0]) {
    c->err_line = c->sec_line ? c->sec_line : c->line;
    snprintf(c->err, sizeof c->err, "[%s]: %s", section, what);
  }
  return 0;
}

int fc_ini_nondecimal(const char *s) {
  for (const char *c = s; *c;) {
    while (*c && !isalnum((unsigned char)*c)) c++;
    const char *t = c;
    while (*c && (isalnum((unsigned char)*c) || *c == '.')) c++;
    const size_t l = (size_t)(c - t);
    if (l >= 2 && t[0] == '0' && (t[1] == 'x' || t[1] == 'X')) return 1;
    if ((l == 3 && (!strncasecmp(t, "inf", 3) || !strncasecmp(t, "nan", 3))) ||
        (l == 8 && !strncasecmp(t, "infinity", 8)))
      return 1;
  }
  return 0;
}

double fc_ini_strtod(const char *s, char **end) {
  const char *c = s;
  while (isspace((unsigned char)*c)) c++;
  if (*c == '+' || *c == '-') c++;
  /* a decimal number only: hexadecimal floats (0x1p2), inf and nan are not read */
  if ((c[0] == '0' && (c[1] == 'x' || c[1] == 'X')) || isalpha((unsigned char)*c)) {
    if (end) *end = (char *)s;
    return 0;
  }
  return strtod(s, end);
}

int fc_ini_number(const char *s, double *x) {
  /* a decimal number only: strtod also reads hexadecimal floats (0x1p2), inf and nan, none of which a
     scientist's file means as a number here */
  for (const char *c = s; *c; c++)
    if (!isdigit((unsigned char)*c) && !strchr("+-.eE \t", *c)) return -1;
  char *e;
  errno = 0;
  *x = strtod(s, &e);
  while (*e && isspace((unsigned char)*e)) e++;
  return (e == s || *e || errno == ERANGE || !isfinite(*x)) ? -1 : 0;
}

int fc_ini_path_beside(char *out, size_t n, const char *file, const char *rel) {
  if (rel[0] == '/') return snprintf(out, n, "%s", rel) >= (int)n ? -1 : 0;
  const char *slash = strrchr(file, '/');
  if (!slash) return snprintf(out, n, "%s", rel) >= (int)n ? -1 : 0;
  return snprintf(out, n, "%.*s/%s", (int)(slash - file), file, rel) >= (int)n ? -1 : 0;
}
