/* fc_opts.h: the command line's options as tables: each command lists its options (name, kind,
 * where the value goes, its limits and what is expected, its default and what it does), and one
 * parser reads argv against the table, with one set of messages: an unknown option, a missing value,
 * a value out of its range, each naming what was given and what was expected. The same table prints
 * the command's --help and its section of the manual (fc_opts_help): an option is declared once. */
#ifndef FC_OPTS_H
#define FC_OPTS_H

#include <stdio.h>

#include "fc_keys.h"

typedef enum {
  FC_OPT_FLAG = 0, /* int *: set to 1 */
  FC_OPT_UNFLAG,   /* int *: set to 0 (--no-friction) */
  FC_OPT_STR,      /* const char **: the value */
  FC_OPT_WHOLE,    /* long *: a whole number in lo..hi */
  FC_OPT_NUM,      /* double *: a finite number in lo..hi */
  FC_OPT_CHOICE,   /* const char **: one of the |-separated words of what */
  FC_OPT_CALL,     /* a callback (the option's own syntax): call(ctx, value, err, errsz), 0 or -1 with err */
  FC_OPT_KEY       /* a row of a file type's key table (fc_keys.h) into ctx, the struct the table fills (an on/off
                      row is a flag: it takes no value) */
} fc_opt_kind;

typedef struct {
  const char *name; /* "--out"; "" leaves the entry out (an option a variant of the command lacks) */
  fc_opt_kind kind;
  void *dst;
  double lo, hi;
  const char *what; /* what the value must be, for the message (CHOICE: "contact|anatomical") */
  int (*call)(void *ctx, const char *v, char *err, unsigned long errsz);
  const fc_key *key; /* FC_OPT_KEY: the row gives what follows */
  const char *arg;   /* the value's name in the help ("DIR"; NULL: the option's name in capitals) */
  const char *def;   /* the default as the command line spells it (NULL: none, or said by help) */
  const char *help;  /* what the option does */
} fc_opt;

/* a command: what --help and the manual say around its options */
typedef struct {
  const char *name;       /* "forces" (also the messages' prefix) */
  const char *args;       /* the synopsis after the name ("--posture P [OPTION]...") */
  const char *summary;    /* what it computes, one line */
  const char *positional; /* what the words that are not options are (NULL: none) */
  const char *example;    /* command lines that run as written, one a line */
} fc_cmd;

/* the table's entries */
#define FC_OPT_F(n, d, help)                                                                                           \
  { (n), FC_OPT_FLAG, (d), 0, 0, NULL, NULL, NULL, NULL, NULL, (help) }
#define FC_OPT_UF(n, d, help)                                                                                          \
  { (n), FC_OPT_UNFLAG, (d), 0, 0, NULL, NULL, NULL, NULL, NULL, (help) }
#define FC_OPT_S(n, d, arg, def, help)                                                                                 \
  { (n), FC_OPT_STR, (d), 0, 0, NULL, NULL, NULL, (arg), (def), (help) }
#define FC_OPT_W(n, d, lo, hi, what, def, help)                                                                        \
  { (n), FC_OPT_WHOLE, (d), (lo), (hi), (what), NULL, NULL, "N", (def), (help) }
#define FC_OPT_N(n, d, lo, hi, what, def, help)                                                                        \
  { (n), FC_OPT_NUM, (d), (lo), (hi), (what), NULL, NULL, "X", (def), (help) }
#define FC_OPT_C(n, d, what, def, help)                                                                                \
  { (n), FC_OPT_CHOICE, (d), 0, 0, (what), NULL, NULL, (what), (def), (help) }
#define FC_OPT_CB(n, fn, arg, what, help)                                                                              \
  { (n), FC_OPT_CALL, NULL, 0, 0, (what), (fn), NULL, (arg), NULL, (help) }
#define FC_OPT_END                                                                                                     \
  { NULL, FC_OPT_FLAG, NULL, 0, 0, NULL, NULL, NULL, NULL, NULL, NULL }

/* the options of a key table's rows within scope into opts (room for cap entries, the end entry
   included); returns their count, or -1 when they do not fit */
int fc_opts_from_keys(const fc_key *tab, unsigned scope, fc_opt *opts, int cap);

/* argv[a0..argc) against opts (ended by a NULL name): options set, the other words into pos (at
   most maxpos, more refused). --help prints the command's help (fc_opts_help). Returns 0, 1 (help
   shown), or what report returns after reporting the error (the command line's bad(): its message,
   exit status 2). */
int fc_opts_parse(const fc_cmd *cmd, int argc, char **argv, int a0, const fc_opt *opts, const char **pos, int maxpos,
                  int *npos, void *ctx, int (*report)(const char *fmt, const char *a, const char *b));

/* the command's help: its summary, synopsis, arguments, every option with its value, what it does,
   what it takes and its default, and its example; as text, or (roff) as a subsection of the manual */
void fc_opts_help(FILE *f, const fc_cmd *cmd, const fc_opt *opts, int roff);
/* where --help writes from now on: stdout as text (f NULL, the start), or f as the manual's roff */
void fc_opts_help_to(FILE *f);
/* text wrapped at 100 columns, each line indented by ind */
void fc_opts_wrap(FILE *f, const char *s, int ind);
/* s as roff text: backslashes and hyphens escaped, a leading dot or quote guarded */
void fc_opts_roff(FILE *f, const char *s);

#endif
