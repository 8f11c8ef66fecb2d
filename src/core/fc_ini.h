/* fc_ini.h: reading INI files through inih with the line of every key known, the first error
 * recorded as "[section] key = value: what expected", and reported as "file:line: ...". Every
 * file reader of fingercap (parameters, postures, protocols, analysis and bounds files) uses it. */
#ifndef FC_INI_H
#define FC_INI_H

#include <stddef.h>
#include <stdio.h>

#include <ini.h>

typedef struct fc_ini_seen fc_ini_seen;
typedef struct {
  FILE *f;
  int line;      /* the line being read, for the handler */
  int err_line;  /* where the first error was */
  char err[512]; /* the first error, without file and line */
  /* what the reader itself checks before the handler sees a key: no section twice, no key twice
     in a section, no line continued by indentation, only printable text */
  ini_handler h;
  fc_ini_seen *seen;
  int nseen, capseen;
  char cur[128];
  int indented; /* the line being read starts with a blank */
  int sec_line; /* the line of the latest [section] header */
  /* the physical line (up to FC_INI_MAX_LINE characters; inih's own buffer is shorter) and the
     value of a line too long for inih, handed to the handler in place of its stand-in */
  char *lbuf, *longval;
  size_t lcap;
} fc_ini;

/* the longest line a file may have (its newline aside) */
#define FC_INI_MAX_LINE 1000

/* parse path with handler h, whose user pointer is the caller's struct beginning with an fc_ini.
   0, or -1 with "path: cannot open", "path:line: message" or "path:line: not INI syntax".
   Lines of up to FC_INI_MAX_LINE characters are read whole (a longer one is refused with its
   line, never split). Refused before the handler sees them: a section that appears twice, a key given twice in a
   section (the last value would silently win), an indented line (inih would take it as the
   previous value's continuation), a control character or a byte that is not UTF-8 text (shown
   escaped, never echoed raw). */
int fc_ini_parse(const char *path, fc_ini *ctx, ini_handler h, char *err, size_t errsz);
/* record the first error at the current line; returns 0 (what a handler returns to stop) */
int fc_ini_fail(fc_ini *ctx, const char *section, const char *name, const char *value, const char *what);
/* copy a value into a field of n bytes: 0, or -1 with the error recorded when it does not fit
   (a value is never cut short silently) */
int fc_ini_copy(fc_ini *ctx, char *dst, size_t n, const char *section, const char *name, const char *value);
/* the same, at the line of the current section's header ("[section]: what") */
int fc_ini_fail_section(fc_ini *ctx, const char *section, const char *what);
/* s with every control character and every byte that is not part of well-formed UTF-8 written
   as \xHH (line ends dropped), cut to fit out (n bytes) */
void fc_ini_escape(const char *s, char *out, size_t n);
/* a finite number, surrounding blanks allowed: 0, or -1 */
int fc_ini_number(const char *s, double *x);
/* the text holds a hexadecimal float, inf or nan (what sscanf's %lf would read): 1, else 0 */
int fc_ini_nondecimal(const char *s);
/* strtod of a decimal number only: at a hexadecimal float, inf or nan it reads nothing (*end = s) */
double fc_ini_strtod(const char *s, char **end);
/* a file a file names: rel itself when absolute, else rel in the folder of `file`; -1 when too long */
int fc_ini_path_beside(char *out, size_t n, const char *file, const char *rel);

#endif
