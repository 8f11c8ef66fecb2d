/* fc_dl.h: a library opened when it is first needed (dlopen by its soname), its functions and
 * objects found by name: how the adapters keep a command from loading what it does not call
 * (PLplot, libmicrohttpd, wslay, libhdf5). */
#ifndef FC_DL_H
#define FC_DL_H

#include <stddef.h>

typedef struct {
  void **at; /* where the address goes */
  const char *name;
} fc_dl_sym;

/* soname opened (fallback, the unversioned name, when it is not found; global: its symbols
   visible to the libraries it loads in turn) and each of the n symbols resolved into its place:
   0, or -1 with why in err ("cannot load WHAT (...): install PACKAGE", or "WHAT has no NAME") */
int fc_dl_open(const char *soname, const char *fallback, int global, const char *what, const char *package,
               const fc_dl_sym *syms, int n, char *err, size_t errsz);

#endif
