/* fc_num.h: numbers as text, as printf("%.*g") writes them, without printf's machinery.
 *
 * glibc formats every double through multi-precision arithmetic (its printf_fp), which dominated
 * the JSON writer's time. Here a double in 1e-10 <= |v| < 1e15 with a precision of 1..12 is
 * rounded exactly with 128-bit integers (v = m 2^e, so v 10^s is an integer ratio), ties to even
 * as glibc rounds them, and laid out by %g's (or %f's) rules; anything else goes to snprintf. The result is
 * byte for byte snprintf's (test_num_matches_printf compares them on millions of values). */
#ifndef FC_NUM_H
#define FC_NUM_H

#include <stddef.h>
#include <stdio.h>

/* v as "%.*g" with precision prec (0 counts as 1) into buf (n bytes, at least 32): the length */
int fc_num_g(char *buf, size_t n, double v, int prec);
/* v as "%.*f" with prec 0..9 decimals into buf (n bytes, at least 40): the length (|v| 10^prec
   >= 1e18, and more decimals, through snprintf) */
int fc_num_f(char *buf, size_t n, double v, int prec);
/* the precision of a format that is exactly "%g" (6) or "%.Ng", or -1 for any other */
int fc_num_g_format(const char *fmt);
/* v written to f as fmt would write it: "%g", "%.Ng" and "%.Nf" without printf, any other
   format through fprintf */
void fc_num_put(FILE *f, const char *fmt, double v);

#endif
