/* fc_rc.c: fc_rc.h. */
#include "fc_rc.h"

const char *fc_rc_str(fc_rc rc) {
  switch (rc) {
  case FC_RC_OK: return "ok";
  case FC_RC_BADINPUT: return "bad input";
  case FC_RC_NOCONV: return "not converged";
  case FC_RC_NOMEM: return "out of memory";
  case FC_RC_IO: return "input/output error";
  }
  return "unknown status";
}
