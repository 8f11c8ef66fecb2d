/* fc_dl.c: fc_dl.h on the dynamic loader. */
#include "fc_dl.h"

#include <dlfcn.h>
#include <stdio.h>

int fc_dl_open(const char *soname, const char *fallback, int global, const char *what, const char *package,
               const fc_dl_sym *syms, int n, char *err, size_t errsz) {
  const int mode = RTLD_NOW | (global ? RTLD_GLOBAL : RTLD_LOCAL);
  void *h = dlopen(soname, mode);
  if (!h && fallback) h = dlopen(fallback, mode);
  if (!h) {
    snprintf(err, errsz, "cannot load %s (%s): install %s", what, dlerror(), package);
    return -1;
  }
  for (int i = 0; i < n; i++)
    if (!(*syms[i].at = dlsym(h, syms[i].name))) {
      snprintf(err, errsz, "%s has no %s", what, syms[i].name);
      for (int k = 0; k < n; k++) *syms[k].at = NULL;
      return -1;
    }
  return 0;
}
