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

int fc_opts_parse(const char *cmd, int argc, char **argv, int a0, const fc_opt *opts, const char **pos, int maxpos,
                  int *npos, void *ctx, const char *usage,
                  int (*report)(const char *fmt, const char *a, const char *b)) {
  *npos = 0;
  char msg[1200];
  for (int i = a0; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help")) {
      fputs(usage, stdout);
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
      return report("%s%s (see fingercap --help)", msg, a);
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
    case FC_OPT_STR: *(const char **)o->dst = v; break;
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
    opts[n++] = (fc_opt){k->opt, FC_OPT_KEY, NULL, 0, 0, NULL, NULL, k};
  }
  opts[n] = (fc_opt)FC_OPT_END;
  return n;
}
