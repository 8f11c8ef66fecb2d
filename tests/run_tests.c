/* run_tests.c: every test group, then one summary line "N passed, N failed". */
#include "fc_test.h"

int main(void) {
  int (*groups[])(int *) = {test_forms_group, test_energy_group, test_params_group, test_solver_group, test_cli_group, test_analysis_group, test_dyn_group};
  int total = 0, failed = 0;
  for (int g = 0; g < FC_N(groups); g++) {
    int n = 0;
    failed += groups[g](&n);
    total += n;
  }
  printf("\nall groups: %d passed, %d failed\n", total - failed, failed);
  return failed ? 1 : 0;
}
