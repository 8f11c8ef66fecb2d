/* fc_opts.c: fc_opts.h. */
#include "fc_opts.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fc_ini.h"

static int choice_ok(const char *what, const char *v) {
  size_t n = strlen(v);
  for (const char *p = what; *p;) {
    const char *e = strchr(p, '|');
    size_t l = e ? (size_t)(e - p) : strlen(p);
    if (l == n && !strncmp(p, v, n)) return 1;
    if (!e) break;
    p = e + 1;
  }
  return 0;
}

static FILE *help_roff; /* the manual being written (fingercap --manual), else NULL */

void fc_opts_help_to(FILE *f) { help_roff = f; }

int fc_opts_parse(const fc_cmd *c, int argc, char **argv, int a0, const fc_opt *opts, const char **pos, int maxpos,
                  int *npos, void *ctx, int (*report)(const char *fmt, const char *a, const char *b)) {
  const char *cmd = c->name;
  *npos = 0;
  char msg[1200];
  for (int i = a0; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help")) {
      fc_opts_help(help_roff ? help_roff : stdout, c, opts, help_roff != NULL);
      return 1;
    }
    if (strncmp(a, "--", 2)) {
      if (*npos >= maxpos) {
        snprintf(msg, sizeof msg, "%s: %s", cmd, maxpos ? "too many arguments: " : "takes no argument but options: ");
        return report("%s%s", msg, a);
      }
      pos[(*npos)++] = a;
      continue;
    }
    const fc_opt *o = NULL;
    for (const fc_opt *p = opts; p->name; p++)
      if (p->name[0] && !strcmp(p->name, a)) {
        o = p;
        break;
      }
    if (!o) {
      snprintf(msg, sizeof msg, "%s: unknown option ", cmd);
      snprintf(msg + strlen(msg), sizeof msg - strlen(msg), "%s (fingercap %s --help lists the options)", a, cmd);
      return report("%s%s", msg, "");
    }
    if (o->kind == FC_OPT_FLAG || o->kind == FC_OPT_UNFLAG) {
      *(int *)o->dst = o->kind == FC_OPT_FLAG;
      continue;
    }
    if (o->kind == FC_OPT_KEY && o->key->type == FC_KEY_ONOFF) {
      *(int *)((char *)ctx + o->key->off) = 1;
      continue;
    }
    if (i + 1 >= argc) return report("%s: needs a value%s", a, "");
    const char *v = argv[++i];
    double x;
    switch (o->kind) {
    case FC_OPT_STR:
      if (strlen(v) > 511) { /* the buffers a path or a list goes into: refused, never cut */
        snprintf(msg, sizeof msg, "%s: ", a);
        return report("%s%s", msg, "longer than 511 characters");
      }
      *(const char **)o->dst = v;
      break;
    case FC_OPT_CHOICE:
      if (!choice_ok(o->what, v)) {
        /* "a|b|c" said as "a, b or c" */
        char words[400];
        size_t k = 0;
        int nbar = 0;
        for (const char *p = o->what; *p; p++) nbar += *p == '|';
        for (const char *p = o->what; *p && k + 8 < sizeof words; p++) {
          if (*p != '|') {
            words[k++] = *p;
            continue;
          }
          const char *sep = --nbar ? ", " : " or ";
          while (*sep) words[k++] = *sep++;
        }
        words[k] = 0;
        snprintf(msg, sizeof msg, "%s %s: expected ", a, v);
        return report("%s%s", msg, words);
      }
      *(const char **)o->dst = v;
      break;
    case FC_OPT_WHOLE:
    case FC_OPT_NUM:
      if (fc_ini_number(v, &x) || !(x >= o->lo && x <= o->hi) || (o->kind == FC_OPT_WHOLE && x != floor(x))) {
        snprintf(msg, sizeof msg, "%s %s: expected ", a, v);
        return report("%s%s", msg, o->what);
      }
      if (o->kind == FC_OPT_WHOLE) *(long *)o->dst = (long)x;
      else *(double *)o->dst = x;
      break;
    case FC_OPT_CALL: {
      char e[1000] = "";
      if (o->call(ctx, v, e, sizeof e)) {
        snprintf(msg, sizeof msg, "%s %s: ", a, v);
        return report("%s%s", msg, e);
      }
      break;
    }
    case FC_OPT_KEY: {
      char e[1000] = "";
      if (fc_keys_apply(o->key, ctx, v, e, sizeof e)) {
        snprintf(msg, sizeof msg, "%s %s: ", a, v);
        return report("%s%s", msg, e);
      }
      if (o->key->line_off) *(int *)((char *)ctx + o->key->line_off) = 0; /* given here, not at a file's line */
      break;
    }
    default: break;
    }
  }
  return 0;
}

int fc_opts_from_keys(const fc_key *tab, unsigned scope, fc_opt *opts, int cap) {
  int n = 0;
  for (const fc_key *k = tab; k->key || k->opt; k++) {
    if (!k->opt || !(k->scope & scope)) continue;
    int dup = 0; /* a setting with a row per type: its first row within scope */
    for (int i = 0; i < n; i++) dup |= !strcmp(opts[i].name, k->opt);
    if (dup) continue;
    if (n + 1 >= cap) return -1;
    opts[n++] = (fc_opt){k->opt, FC_OPT_KEY, NULL, 0, 0, NULL, NULL, k, NULL, NULL, NULL};
  }
  opts[n] = (fc_opt)FC_OPT_END;
  return n;
}

/* ------------------------------------------------------------------ help */

void fc_opts_roff(FILE *f, const char *s) {
  int bol = 1;
  for (const char *p = s; *p; p++) {
    if (bol && (*p == '.' || *p == '\'')) fputs("\\&", f);
    bol = *p == '\n';
    if (*p == '\\') fputs("\\e", f);
    else if (*p == '-') fputs("\\-", f);
    else fputc(*p, f);
  }
}

/* what an option's value is called, what it takes, its default and what it does */
static void describe(const fc_opt *o, char *arg, size_t na, char *expect, size_t ne, const char **def,
                     const char **help) {
  arg[0] = expect[0] = 0;
  *def = o->def;
  *help = o->help;
  int flag = o->kind == FC_OPT_FLAG || o->kind == FC_OPT_UNFLAG;
  if (o->kind == FC_OPT_KEY) {
    const fc_key *k = o->key;
    *help = k->help;
    *def = k->def;
    flag = k->type == FC_KEY_ONOFF;
    if (!flag) fc_keys_expect(k, expect, ne);
    if (k->type == FC_KEY_CHOICE) snprintf(arg, na, "%s", k->choices);
    if (flag) *def = NULL;
  } else if (o->what && o->kind != FC_OPT_CHOICE) snprintf(expect, ne, "%s", o->what);
  if (flag) return;
  if (!arg[0] && o->arg) snprintf(arg, na, "%s", o->arg);
  /* a key row's value named as the synopsis names it; else N (a whole number), X (a number) or the option's name in
     capitals (--excursion-max EXCURSION_MAX) */
  static const char *const named[][2] = {
      {"--model", "M"},
      {"--out", "DIR"},
      {"--posture", "P"},
      {"--compare", "M1,M2|none"},
      {"--posterior", "FIT_DIR"},
      {"--without", "T,..."},
      {"--bounds", "FILE"},
      {"--target", "FX,FY,FZ"},
      {"--ab", "free|held|tol:DEG"},
      {"--mcp", "LO..HI"},
      {"--pip", "LO..HI"},
      {"--dip", "ratio:R|fixed:DEG"},
      {"--contact", "pin|weld"},
  };
  for (size_t i = 0; !arg[0] && i < sizeof named / sizeof *named; i++)
    if (!strcmp(o->name, named[i][0])) snprintf(arg, na, "%s", named[i][1]);
  if (!arg[0] && o->kind == FC_OPT_KEY && (o->key->type == FC_KEY_INT || o->key->type == FC_KEY_LONG))
    snprintf(arg, na, "N");
  if (!arg[0] && o->kind == FC_OPT_KEY && o->key->type == FC_KEY_NUM) snprintf(arg, na, "X");
  if (!arg[0]) { /* the option's name in capitals */
    size_t k = 0;
    for (const char *p = o->name + 2; *p && k + 1 < na; p++) arg[k++] = *p == '-' ? '_' : (char)(*p & ~0x20);
    arg[k] = 0;
  }
}

void fc_opts_wrap(FILE *f, const char *s, int ind) {
  int col = 0;
  while (*s) {
    const char *e = s;
    while (*e && *e != ' ') e++;
    const int w = (int)(e - s);
    if (col && col + 1 + w > 100) {
      fputc('\n', f);
      col = 0;
    }
    if (!col) col = fprintf(f, "%*s", ind, "");
    else col += fprintf(f, " ");
    col += fprintf(f, "%.*s", w, s);
    s = *e ? e + 1 : e;
  }
  if (col) fputc('\n', f);
}

void fc_opts_help(FILE *f, const fc_cmd *c, const fc_opt *opts, int roff) {
  if (roff) {
    fprintf(f, ".SS %s\n", c->name);
    fc_opts_roff(f, c->summary);
    fprintf(f, "\n.PP\n.B fingercap %s\n", c->name);
    fc_opts_roff(f, c->args);
    fputc('\n', f);
    if (c->positional) {
      fprintf(f, ".PP\n");
      fc_opts_roff(f, c->positional);
      fputc('\n', f);
    }
  } else {
    fprintf(f, "fingercap %s: %s\n\nusage: fingercap %s %s\n", c->name, c->summary, c->name, c->args);
    if (c->positional) {
      fputc('\n', f);
      fc_opts_wrap(f, c->positional, 0);
    }
    fprintf(f, "\noptions:\n");
  }
  for (const fc_opt *o = opts; o->name; o++) {
    if (!o->name[0]) continue;
    char arg[200], expect[400], text[1400];
    const char *def, *help;
    describe(o, arg, sizeof arg, expect, sizeof expect, &def, &help);
    /* what it does; then what it takes and its default */
    char takes[900] = "";
    snprintf(takes, sizeof takes, "%s%s%s%s%s", expect[0] ? "takes " : "", expect, expect[0] && def ? "; " : "",
             def ? "default " : "", def ? def : "");
    if (roff) {
      fprintf(f, ".TP\n.B ");
      fc_opts_roff(f, o->name);
      if (arg[0]) {
        fprintf(f, " \\fI");
        fc_opts_roff(f, arg);
        fprintf(f, "\\fR");
      }
      fputc('\n', f);
      snprintf(text, sizeof text, "%s%s%s%s", help ? help : "", takes[0] ? " (" : "", takes, takes[0] ? ")" : "");
      fc_opts_roff(f, text);
      fputc('\n', f);
    } else {
      fprintf(f, "  %s%s%s\n", o->name, arg[0] ? " " : "", arg);
      fc_opts_wrap(f, help ? help : "", 6);
      if (takes[0]) fc_opts_wrap(f, takes, 8);
    }
  }
  fprintf(f, roff ? ".TP\n.B \\-\\-help\nthis help\n" : "  --help\n      this help\n");
  if (c->example) {
    if (roff) {
      fprintf(f, ".PP\nExample:\n.PP\n.nf\n.RS\n");
      fc_opts_roff(f, c->example);
      fprintf(f, "\n.RE\n.fi\n");
    } else {
      fprintf(f, "\nexample:\n");
      for (const char *p = c->example; *p;) {
        const char *e = strchr(p, '\n');
        int l = e ? (int)(e - p) : (int)strlen(p);
        fprintf(f, "  %.*s\n", l, p);
        p += l + (e != NULL);
      }
    }
  }
}
