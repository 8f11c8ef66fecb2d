/* fc_num.c: fc_num.h. */
#include "fc_num.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef unsigned __int128 u128;

static const uint64_t P10[20] = {1ULL,
                                 10ULL,
                                 100ULL,
                                 1000ULL,
                                 10000ULL,
                                 100000ULL,
                                 1000000ULL,
                                 10000000ULL,
                                 100000000ULL,
                                 1000000000ULL,
                                 10000000000ULL,
                                 100000000000ULL,
                                 1000000000000ULL,
                                 10000000000000ULL,
                                 100000000000000ULL,
                                 1000000000000000ULL,
                                 10000000000000000ULL,
                                 100000000000000000ULL,
                                 1000000000000000000ULL,
                                 10000000000000000000ULL};

static u128 pow10_128(int s) { return s <= 19 ? (u128)P10[s] : (u128)P10[19] * P10[s - 19]; }

/* a = m 2^e (m < 2^53, e < 0) times 10^s, rounded to an integer, ties to even */
static uint64_t scaled(uint64_t m, int e, int s) {
  u128 q, rem, half2, den;
  if (s >= 0) {
    const u128 num = (u128)m * pow10_128(s);
    q = num >> -e;
    rem = num & (((u128)1 << -e) - 1);
    den = (u128)1 << -e;
  } else {
    den = ((u128)1 << -e) * P10[-s];
    q = (u128)m / den;
    rem = (u128)m % den;
  }
  half2 = rem * 2;
  if (half2 > den || (half2 == den && (q & 1))) q++;
  return (uint64_t)q;
}

int fc_num_g(char *buf, size_t n, double v, int prec) {
  const int P = prec < 1 ? 1 : prec;
  if (n < 32 || P > 12 || !isfinite(v)) return snprintf(buf, n, "%.*g", P, v);
  const int neg = signbit(v) != 0;
  double a = fabs(v);
  if (a == 0) return snprintf(buf, n, neg ? "-0" : "0");
  if (a < 1e-10 || a >= 1e15) return snprintf(buf, n, "%.*g", P, v);
  /* a = m 2^e exactly, m of 53 bits (a normal double: a >= 1e-10), read off its bits */
  uint64_t bits;
  memcpy(&bits, &a, sizeof bits);
  const int be = (int)(bits >> 52);
  const uint64_t m = (bits & ((1ULL << 52) - 1)) | (1ULL << 52);
  const int e = be - 1075;
  /* the first digit's exponent: a in [2^(be-1023), 2^(be-1022)), so floor(log10 a) is this or one
     more (corrected below) */
  int k = (int)floor((double)(be - 1023) * 0.30102999566398120);
  uint64_t q = 0;
  for (int tries = 0; tries < 3; tries++) {
    q = scaled(m, e, P - 1 - k);
    if (q >= P10[P]) {
      if (q == P10[P] && tries > 0) break; /* rounded up to the next power: handled below */
      k++;
      continue;
    }
    if (q < P10[P - 1]) {
      k--;
      continue;
    }
    break;
  }
  if (q >= P10[P]) { /* 9.99...95 rounded up to 10^P */
    q /= 10;
    k++;
  }
  if (q < P10[P - 1] || q >= P10[P]) return snprintf(buf, n, "%.*g", P, v);
  char d[16];
  int nd = P;
  for (int i = P - 1; i >= 0; i--) {
    d[i] = (char)('0' + q % 10);
    q /= 10;
  }
  while (nd > 1 && d[nd - 1] == '0') nd--;
  char *o = buf;
  if (neg) *o++ = '-';
  if (k < -4 || k >= P) { /* d.ddde+XX */
    *o++ = d[0];
    if (nd > 1) {
      *o++ = '.';
      memcpy(o, d + 1, (size_t)(nd - 1));
      o += nd - 1;
    }
    *o++ = 'e';
    *o++ = k < 0 ? '-' : '+';
    int x = k < 0 ? -k : k;
    if (x >= 100) *o++ = (char)('0' + x / 100);
    *o++ = (char)('0' + x / 10 % 10);
    *o++ = (char)('0' + x % 10);
  } else if (k < 0) { /* 0.000ddd */
    *o++ = '0';
    *o++ = '.';
    for (int i = 0; i < -k - 1; i++) *o++ = '0';
    memcpy(o, d, (size_t)nd);
    o += nd;
  } else { /* ddd.ddd */
    for (int i = 0; i <= k; i++) *o++ = i < nd ? d[i] : '0';
    if (nd > k + 1) {
      *o++ = '.';
      memcpy(o, d + k + 1, (size_t)(nd - k - 1));
      o += nd - k - 1;
    }
  }
  *o = 0;
  return (int)(o - buf);
}

int fc_num_f(char *buf, size_t n, double v, int prec) {
  /* v 10^prec must fit 64 bits (below 1e18) */
  if (n < 40 || prec < 0 || prec > 9 || !isfinite(v) || fabs(v) >= 1e15 || fabs(v) * (double)P10[prec] >= 1e18)
    return snprintf(buf, n, "%.*f", prec, v);
  const int neg = signbit(v) != 0;
  const double a = fabs(v);
  char *o = buf;
  if (neg) *o++ = '-';
  uint64_t q = 0; /* v 10^prec, rounded (ties to even); a value below 1e-10 rounds to 0 */
  if (a >= 1e-10) {
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    q = scaled((bits & ((1ULL << 52) - 1)) | (1ULL << 52), (int)(bits >> 52) - 1075, prec);
  }
  const uint64_t ip = q / P10[prec], fp = q % P10[prec];
  char d[24];
  int nd = 0;
  uint64_t x = ip;
  do {
    d[nd++] = (char)('0' + x % 10);
    x /= 10;
  } while (x);
  while (nd) *o++ = d[--nd];
  if (prec) {
    *o++ = '.';
    x = fp;
    for (int i = prec - 1; i >= 0; i--) {
      o[i] = (char)('0' + x % 10);
      x /= 10;
    }
    o += prec;
  }
  *o = 0;
  return (int)(o - buf);
}

void fc_num_put(FILE *f, const char *fmt, double v) {
  char b[64];
  int p = fc_num_g_format(fmt);
  if (p >= 0) {
    fwrite(b, 1, (size_t)fc_num_g(b, sizeof b, v, p), f);
    return;
  }
  if (fmt[0] == '%' && fmt[1] == '.' && fmt[2] >= '0' && fmt[2] <= '9' && fmt[3] == 'f' && !fmt[4]) {
    fwrite(b, 1, (size_t)fc_num_f(b, sizeof b, v, fmt[2] - '0'), f);
    return;
  }
  fprintf(f, fmt, v);
}

int fc_num_g_format(const char *fmt) {
  if (!strcmp(fmt, "%g")) return 6;
  if (fmt[0] != '%' || fmt[1] != '.') return -1;
  int p = 0, i = 2;
  if (fmt[i] < '0' || fmt[i] > '9') return -1;
  while (fmt[i] >= '0' && fmt[i] <= '9') p = p * 10 + (fmt[i++] - '0');
  return fmt[i] == 'g' && fmt[i + 1] == 0 && p <= 40 ? p : -1;
}
