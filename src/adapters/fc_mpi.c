/* fc_mpi.c: fc_mpi.h. The MPI calls are in a module of their own (fc_mpi_module.c, built as
 * fingercap-mpi.so beside the program, installed in PREFIX/lib/fingercap/), opened with dlopen
 * only when a launcher started the process: Open MPI's libraries cost every command's start-up. */
#include "fc_mpi.h"

#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int fc_mpi_launched(void) {
  /* Open MPI's mpirun, then PMIx and Slurm's launchers */
  static const char *vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE", "SLURM_NTASKS"};
  for (int i = 0; i < 4; i++) {
    const char *v = getenv(vars[i]);
    if (v && atoi(v) > 0) {
      /* SLURM_NTASKS is set in a whole batch job, not only in srun's tasks */
      if (i == 3 && !getenv("SLURM_STEP_ID")) continue;
      return atoi(v);
    }
  }
  return 1;
}

/* the module's path: beside the program (the build tree), or PREFIX/lib/fingercap/ (installed);
   NULL when there is none (built without MPI) */
static const char *module_path(void) {
  static char path[PATH_MAX + 64];
  char exe[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return NULL;
  exe[n] = 0;
  char *slash = strrchr(exe, '/');
  if (!slash) return NULL;
  *slash = 0;
  static const char *const rel[] = {"fingercap-mpi.so", "../lib/fingercap/fingercap-mpi.so"};
  for (int i = 0; i < 2; i++) {
    snprintf(path, sizeof path, "%s/%s", exe, rel[i]);
    if (access(path, R_OK) == 0) return path;
  }
  return NULL;
}

int fc_mpi_built(void) { return module_path() != NULL; }

static void (*module_stop)(void);

const fc_comm *fc_mpi_start(int *argc, char ***argv) {
  if (fc_mpi_launched() <= 1 && !getenv("OMPI_COMM_WORLD_SIZE")) return NULL;
  const char *p = module_path();
  if (!p) return NULL;
  /* global: Open MPI opens its own components, which look for libmpi's symbols */
  void *h = dlopen(p, RTLD_NOW | RTLD_GLOBAL);
  if (!h) {
    fprintf(stderr, "fingercap: cannot load %s: %s\n", p, dlerror());
    return NULL;
  }
  const fc_comm *(*start)(int *, char ***) = (const fc_comm *(*)(int *, char ***))dlsym(h, "fc_mpi_module_start");
  module_stop = (void (*)(void))dlsym(h, "fc_mpi_module_stop");
  if (!start || !module_stop) {
    fprintf(stderr, "fingercap: %s is not fingercap's MPI module\n", p);
    module_stop = NULL;
    return NULL;
  }
  return start(argc, argv);
}

void fc_mpi_stop(void) {
  if (module_stop) module_stop();
}
