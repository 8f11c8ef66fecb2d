/* test_protocol.c: protocol files (src/core/fc_protocol.c): steps numbered in order, a section or key
 * given twice, and bad values refused with file:line, exit 2, and no series written, by simulate and
 * sequence alike. */
#include "fc_test.h"

static char tmp[256];

static int setup(void **st) {
  (void)st;
  return fc_scratch_make(tmp, sizeof tmp, "protocol");
}
static int teardown(void **st) {
  (void)st;
  return fc_scratch_remove(tmp);
}

static void expect_bad(const char *args, const char *must, const char *not_made) {
  fc_expect_bad(fc_test_exe(), tmp, args, must, not_made);
}

static void test_protocol_steps(void **unused) {
  (void)unused;
  char p[600];
  static const struct {
    const char *body, *must;
  } cases[] = {
      {"[protocol]\n[step 0]\nFDP = pull:3\n", "prot.ini:2: [step 0]: a step numbered out of order (expected [step 1]"},
      {"[protocol]\n[step 1]\nFDP = pull:3\n[step 100]\nFDP = pull:4\n",
       "prot.ini:4: [step 100]: a step numbered out of order (expected [step 2]"},
      {"[protocol]\n[step -1]\nFDP = pull:3\n", "prot.ini:2: [step -1]"},
      {"[protocol]\n[step 1]\nFDP = pull:3\n[step 2]\nED = pull:1\n[step 1]\nFDS = pull:2\n",
       "prot.ini:6: [step 1]: appears a second time (first at line 2)"},
      {"[protocol]\n[step 1]\nFDP = pull:3\nFDP = pull:4\n", "FDP is given a second time in [step 1]"},
      /* a section right after itself (inih would go on in the same section), or after an empty one */
      {"[protocol]\n[step 1]\nFDP = pull:3\n[step 1]\nED = pull:2\n",
       "prot.ini:4: [step 1]: appears a second time (first at line 2)"},
      {"[protocol]\n[step 1]\nFDP = pull:3\n[step 2]\n[step 1]\nED = pull:2\n",
       "prot.ini:5: [step 1]: appears a second time (first at line 2)"},
      {"[protocol]\n[protocol]\n[step 1]\nFDP = pull:3\n",
       "prot.ini:2: [protocol]: appears a second time (first at line 1)"},
      {"[protocol]\ncontact = glue\n[step 1]\nFDP = pull:3\n", "prot.ini:2: [protocol] contact = glue"},
      {"[protocol]\nstart = 0,45,45,300\n[step 1]\nFDP = pull:3\n", "prot.ini:2: [protocol] start:"},
  };
  for (int i = 0; i < FC_N(cases); i++) {
    snprintf(p, sizeof p, "%s/prot.ini", tmp);
    fc_write_file(p, cases[i].body);
    expect_bad("simulate --out series.csv prot.ini", cases[i].must, "series.csv");
    expect_bad("sequence --out series.csv prot.ini", cases[i].must, "series.csv");
  }
}

int test_protocol_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_protocol_steps),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("protocol files", t, setup, teardown);
}
