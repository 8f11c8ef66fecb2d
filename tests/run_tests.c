/* run_tests.c: every test group (or only those named on the command line), then one summary
 * line "N passed, N failed". */
#include "fc_test.h"

int main(int argc, char **argv) {
  fc_gsl_errors_returned();
  struct {
    const char *name;
    int (*run)(int *);
  } groups[] = {{"forms", test_forms_group},
                {"energy", test_energy_group},
                {"params", test_params_group},
                {"solver", test_solver_group},
                {"cli", test_cli_group},
                {"forces", test_forces_group},
                {"reach", test_reach_group},
                {"coupling", test_coupling_group},
                {"experiments", test_experiment_group},
                {"map", test_map_group},
                {"design", test_design_group},
                {"render", test_render_group},
                {"dyn", test_dyn_group},
                {"fit", test_fit_group},
                {"sens", test_sens_group},
                {"protocol", test_protocol_group},
                {"io", test_io_group},
                {"population", test_population_group},
                {"http", test_http_group},
                {"job", test_job_group}};
  int total = 0, failed = 0;
  for (int g = 0; g < FC_N(groups); g++) {
    int want = argc < 2;
    for (int a = 1; a < argc; a++)
      if (!strcmp(argv[a], groups[g].name)) want = 1;
    if (!want) continue;
    int n = 0;
    failed += groups[g].run(&n);
    total += n;
  }
  char rm[100]; /* the message files of this process (fc_tmp) */
  snprintf(rm, sizeof rm, "rm -f /tmp/fc_%d_*", (int)getpid());
  if (system(rm) != 0) fprintf(stderr, "run_tests: %s failed\n", rm);
  printf("\nall groups: %d passed, %d failed\n", total - failed, failed);
  return failed ? 1 : 0;
}
