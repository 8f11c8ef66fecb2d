/* fc_keys.h: the settings of a file type declared once, as a table. Each row is one setting: its
 * key in the file, its command-line option, its type, where it goes in the struct the file fills,
 * its range, its default and its help. The same row is read by the INI reader (fc_keys_set from a
 * handler), by the command line's options and by the explorer's arguments (the option's name
 * without its dashes, - as _), printed by --help and the manual (fc_keys_expect, help), and
 * applies the defaults (fc_keys_defaults): so a setting has one spelling, one range and one
 * default everywhere.
 *
 * A setting whose default depends on what the file describes (an analysis's type) has one row per
 * case, the rows differing only in scope and default; reading takes the first row of the key. */
#ifndef FC_KEYS_H
#define FC_KEYS_H

#include <stddef.h>

#include "fc_ini.h"

typedef enum {
  FC_KEY_NUM = 0, /* double: a finite number in lo..hi */
  FC_KEY_INT,     /* int: a whole number in lo..hi */
  FC_KEY_LONG,    /* long: a whole number in lo..hi */
  FC_KEY_ONOFF,   /* int: on or off (1, 0) */
  FC_KEY_CHOICE,  /* int: lo plus the index of the value among choices ("pin|weld": lo, lo + 1) */
  FC_KEY_STR,     /* char[size]: the value, refused when it does not fit */
  FC_KEY_NAME,    /* char[size]: a name of letters, digits, _ and - (an output folder's) */
  FC_KEY_CALL,    /* its own syntax: parse(obj, value, why, n) */
  FC_KEY_IGNORE   /* a text for the file's reader (a description): taken, not used */
} fc_key_type;

typedef struct fc_key {
  const char *key; /* in the file ("samples"); NULL: the command line only */
  const char *opt; /* on the command line ("--samples"); NULL: files only (both NULL: the table's end) */
  fc_key_type type;
  size_t off;                                                  /* offsetof the field in the struct */
  size_t size;                                                 /* FC_KEY_STR: the field's size */
  double lo, hi;                                               /* FC_KEY_NUM, _INT, _LONG: the range */
  const char *choices;                                         /* FC_KEY_CHOICE: the words, |-separated */
  int (*parse)(void *obj, const char *v, char *why, size_t n); /* FC_KEY_CALL: 0, or -1 with why */
  const char *def;    /* the default, as the file would spell it (NULL: none, or set by code) */
  const char *expect; /* what the value must be, for messages and help */
  const char *help;   /* what the setting does, one line */
  unsigned scope;     /* who takes it: a mask the table's owner defines (for an analysis, its types) */
  size_t line_off;    /* offsetof an int that records the line it was read from (0: none) */
} fc_key;

/* the first row of key (or, opt not 0, of the command-line option key), within scope (0: any) */
const fc_key *fc_keys_find(const fc_key *tab, const char *key, int opt, unsigned scope);
/* value into the row's field of obj: 0, or -1 with why ("expected ...") */
int fc_keys_apply(const fc_key *k, void *obj, const char *val, char *why, size_t n);
/* key = val into obj through the table: 1 set, 0 refused (why filled), -1 not a key of the table */
int fc_keys_set(const fc_key *tab, void *obj, const char *key, const char *val, char *why, size_t n);
/* every row within scope that has a default: its default applied (rows later in the table win) */
void fc_keys_defaults(const fc_key *tab, void *obj, unsigned scope);
/* the table's file keys within scope (0: any), comma-separated, each once ("start, contact, rest") */
void fc_keys_list(const fc_key *tab, unsigned scope, char *buf, size_t n);
/* an INI handler's key = val through the rows within scope into obj: 1 read (its line recorded where
   the row has a line field), 0 refused (the error recorded in ini), -1 not a key of those rows */
int fc_keys_read(const fc_key *tab, unsigned scope, void *obj, fc_ini *ini, const char *sec, const char *name,
                 const char *val);
/* the error "unknown key (EXTRA and the keys within scope)" recorded in ini; returns 0 */
int fc_keys_unknown(const fc_key *tab, unsigned scope, const char *extra, fc_ini *ini, const char *sec,
                    const char *name, const char *val);
/* what a row's value must be, in words ("a whole number 1..1e8", "pin or weld") */
void fc_keys_expect(const fc_key *k, char *buf, size_t n);

#endif
