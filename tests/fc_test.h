/* fc_test.h: what the test files share: cmocka, the library, and small helpers. */
#ifndef FC_TEST_H
#define FC_TEST_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fc_dyn.h"
#include "fc_model.h"
#include "fc_posture.h"
#include "fc_solve.h"

#define DEG (M_PI / 180.0)

/* each test file exports one group runner: returns failures, sets *ntests */
int test_forms_group(int *ntests);
int test_energy_group(int *ntests);
int test_solver_group(int *ntests);
int test_dyn_group(int *ntests);
int test_params_group(int *ntests);
int test_cli_group(int *ntests);
int test_analysis_group(int *ntests);
int test_reports_group(int *ntests);

#define FC_N(a) ((int)(sizeof(a) / sizeof((a)[0])))

static inline void load_builtin(fc_model *m, const char *name) { assert_int_equal(fc_model_builtin(m, name), 0); }

/* a load with the given specs ("FDP=pull:5 ED=soft ...") */
static inline void set_inputs(fc_load *ld, const char *specs) {
  char buf[512];
  snprintf(buf, sizeof buf, "%s", specs);
  for (char *tok = strtok(buf, " "); tok; tok = strtok(NULL, " ")) {
    char *eq = strchr(tok, '=');
    assert_non_null(eq);
    *eq = 0;
    int t = fc_tendon_index(tok);
    assert_true(t >= 0);
    char err[128];
    assert_int_equal(fc_input_parse(eq + 1, &ld->in[t], err, sizeof err), 0);
  }
}

#endif
