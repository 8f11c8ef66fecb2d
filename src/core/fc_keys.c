/* fc_keys.c: fc_keys.h. */
#include "fc_keys.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fc_ini.h"

const fc_key *fc_keys_find(const fc_key *tab, const char *key, int opt, unsigned scope) {
  for (const fc_key *k = tab; k->key || k->opt; k++) {
    const char *name = opt ? k->opt : k->key;
    if (name && !strcmp(name, key) && (!scope || (k->scope & scope))) return k;
  }
  return NULL;
}

/* the index of v among the |-separated words, or -1 */
static int choice_index(const char *words, const char *v) {
  size_t n = strlen(v);
  int i = 0;
  for (const char *p = words; *p; i++) {
    const char *e = strchr(p, '|');
    size_t l = e ? (size_t)(e - p) : strlen(p);
    if (l == n && !strncmp(p, v, n)) return i;
    if (!e) break;
    p = e + 1;
  }
  return -1;
}

/* "a|b|c" as "a, b or c" */
static void choice_words(const char *w, char *buf, size_t n) {
  size_t k = 0;
  int nbar = 0;
  for (const char *p = w; *p; p++) nbar += *p == '|';
  for (const char *p = w; *p && k + 8 < n; p++) {
    if (*p != '|') {
      buf[k++] = *p;
      continue;
    }
    const char *sep = --nbar ? ", " : " or ";
    while (*sep) buf[k++] = *sep++;
  }
  if (n) buf[k < n ? k : n - 1] = 0;
}

void fc_keys_expect(const fc_key *k, char *buf, size_t n) {
  if (k->expect) {
    snprintf(buf, n, "%s", k->expect);
    return;
  }
  switch (k->type) {
  case FC_KEY_NUM: snprintf(buf, n, "a number %g..%g", k->lo, k->hi); break;
  case FC_KEY_INT:
  case FC_KEY_LONG: snprintf(buf, n, "a whole number %g..%g", k->lo, k->hi); break;
  case FC_KEY_ONOFF: snprintf(buf, n, "on or off"); break;
  case FC_KEY_CHOICE: choice_words(k->choices, buf, n); break;
  case FC_KEY_STR: snprintf(buf, n, "text of at most %zu characters", k->size - 1); break;
  case FC_KEY_IGNORE: snprintf(buf, n, "text"); break;
  case FC_KEY_NAME: snprintf(buf, n, "letters, digits, _ or - (at most %zu)", k->size - 1); break;
  default: snprintf(buf, n, "a value"); break;
  }
}

static int refuse(const fc_key *k, char *why, size_t n) {
  char e[400];
  fc_keys_expect(k, e, sizeof e);
  snprintf(why, n, "expected %s", e);
  return -1;
}

int fc_keys_apply(const fc_key *k, void *obj, const char *val, char *why, size_t n) {
  char *f = (char *)obj + k->off;
  double x;
  switch (k->type) {
  case FC_KEY_NUM:
  case FC_KEY_INT:
  case FC_KEY_LONG:
    if (fc_ini_number(val, &x) || !(x >= k->lo && x <= k->hi) || (k->type != FC_KEY_NUM && x != floor(x)))
      return refuse(k, why, n);
    if (k->type == FC_KEY_NUM) *(double *)f = x;
    else if (k->type == FC_KEY_INT) *(int *)f = (int)x;
    else *(long *)f = (long)x;
    return 0;
  case FC_KEY_ONOFF:
    if (!strcmp(val, "on")) *(int *)f = 1;
    else if (!strcmp(val, "off")) *(int *)f = 0;
    else return refuse(k, why, n);
    return 0;
  case FC_KEY_CHOICE: {
    int i = choice_index(k->choices, val);
    if (i < 0) return refuse(k, why, n);
    *(int *)f = i + (int)k->lo;
    return 0;
  }
  case FC_KEY_NAME:
    if (!*val) return refuse(k, why, n);
    for (const char *p = val; *p; p++)
      if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-') return refuse(k, why, n);
    /* fall through */
  case FC_KEY_STR:
    if (strlen(val) >= k->size) return refuse(k, why, n);
    memcpy(f, val, strlen(val) + 1);
    return 0;
  case FC_KEY_IGNORE: return 0;
  case FC_KEY_CALL:
    if (k->parse(obj, val, why, n)) {
      if (!why[0]) refuse(k, why, n);
      return -1;
    }
    return 0;
  }
  return refuse(k, why, n);
}

int fc_keys_set(const fc_key *tab, void *obj, const char *key, const char *val, char *why, size_t n) {
  const fc_key *k = fc_keys_find(tab, key, 0, 0);
  if (!k) return -1;
  if (n) why[0] = 0;
  return fc_keys_apply(k, obj, val, why, n) ? 0 : 1;
}

void fc_keys_defaults(const fc_key *tab, void *obj, unsigned scope) {
  char why[400];
  for (const fc_key *k = tab; k->key || k->opt; k++)
    if (k->def && (k->scope & scope)) fc_keys_apply(k, obj, k->def, why, sizeof why);
}

void fc_keys_list(const fc_key *tab, unsigned scope, char *buf, size_t n) {
  size_t k = 0;
  if (n) buf[0] = 0;
  for (const fc_key *r = tab; r->key || r->opt; r++) {
    if (!r->key || (scope && !(r->scope & scope)) || fc_keys_find(tab, r->key, 0, scope) != r) continue; /* once */
    int w = snprintf(buf + k, n > k ? n - k : 0, "%s%s", k ? ", " : "", r->key);
    if (w < 0 || (size_t)w >= n - k) break;
    k += (size_t)w;
  }
}

int fc_keys_read(const fc_key *tab, unsigned scope, void *obj, fc_ini *ini, const char *sec, const char *name,
                 const char *val) {
  const fc_key *k = fc_keys_find(tab, name, 0, scope);
  if (!k) return -1;
  char why[600] = "";
  if (fc_keys_apply(k, obj, val, why, sizeof why)) return fc_ini_fail(ini, sec, name, val, why);
  if (k->line_off) *(int *)((char *)obj + k->line_off) = ini->line;
  return 1;
}

int fc_keys_unknown(const fc_key *tab, unsigned scope, const char *extra, fc_ini *ini, const char *sec,
                    const char *name, const char *val) {
  char keys[400], why[500];
  fc_keys_list(tab, scope, keys, sizeof keys);
  snprintf(why, sizeof why, "unknown key (%s%s)", extra, keys);
  return fc_ini_fail(ini, sec, name, val, why);
}
