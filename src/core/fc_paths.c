/* fc_paths.c: fc_paths.h, by dladdr on this very function. */
#define _GNU_SOURCE
#include "fc_paths.h"

#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static char dirs[3][PATH_MAX + 64];
static pthread_once_t once = PTHREAD_ONCE_INIT;

static int is_dir(const char *p) {
  struct stat st;
  return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static void find(void) {
  static const char *const src[3] = {"postures", "analysis/models", "web"};
  static const char *const inst[3] = {"postures", "models", "web"};
  const char *data = getenv("FINGERCAP_DATA");
  if (data && *data) {
    for (int i = 0; i < 3; i++) snprintf(dirs[i], sizeof dirs[i], "%s/%s", data, inst[i]);
    return;
  }
  char self[PATH_MAX] = "";
  Dl_info di;
  if (dladdr((void *)find, &di) && di.dli_fname && realpath(di.dli_fname, self)) {
    char *sl = strrchr(self, '/');
    if (sl) *sl = 0; /* the folder of the program or library */
  } else if (!realpath("/proc/self/exe", self)) self[0] = 0;
  else {
    char *sl = strrchr(self, '/');
    if (sl) *sl = 0;
  }
  /* a source tree: the folder up to three levels up with postures/ and analysis/models/ */
  char up[PATH_MAX + 16];
  snprintf(up, sizeof up, "%s", self);
  for (int lev = 0; lev <= 3 && up[0]; lev++) {
    char a[PATH_MAX + 64], b[PATH_MAX + 64];
    snprintf(a, sizeof a, "%s/postures", up);
    snprintf(b, sizeof b, "%s/analysis/models", up);
    if (is_dir(a) && is_dir(b)) {
      for (int i = 0; i < 3; i++) snprintf(dirs[i], sizeof dirs[i], "%s/%s", up, src[i]);
      return;
    }
    char *sl = strrchr(up, '/');
    if (!sl) break;
    *sl = 0;
  }
  /* an install: PREFIX/bin or PREFIX/lib (or lib/ARCH) */
  for (int lev = 1; lev <= 2; lev++) {
    snprintf(up, sizeof up, "%s", self);
    for (int k = 0; k < lev; k++) {
      char *sl = strrchr(up, '/');
      if (sl) *sl = 0;
    }
    char a[PATH_MAX + 64];
    snprintf(a, sizeof a, "%s/share/fingercap/postures", up);
    if (is_dir(a)) {
      for (int i = 0; i < 3; i++) snprintf(dirs[i], sizeof dirs[i], "%s/share/fingercap/%s", up, inst[i]);
      return;
    }
  }
  for (int i = 0; i < 3; i++) snprintf(dirs[i], sizeof dirs[i], "%s", src[i]); /* the working folder */
}

const char *fc_paths_data_dir(const char *what) {
  pthread_once(&once, find);
  int i = !strcmp(what, "models") ? 1 : !strcmp(what, "web") ? 2 : 0;
  return dirs[i];
}
