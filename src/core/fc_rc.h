/* fc_rc.h: what the library's analyses return: one status for every call that can fail, so that a
 * caller tells bad input from a computation that failed, from memory or a file that ran out. The
 * message that goes with it is the call's err. The command line maps it to exit statuses
 * (src/cli/main.c), the public API to its FINGERCAP_E* codes (src/api/fingercap.c); nothing else
 * turns it into a number. */
#ifndef FC_RC_H
#define FC_RC_H

typedef enum {
  FC_RC_OK = 0,
  FC_RC_BADINPUT, /* an input the call cannot use (a setting, a file, a posture): err names it */
  FC_RC_NOCONV,   /* a computation did not converge, or failed midway */
  FC_RC_NOMEM,    /* out of memory */
  FC_RC_IO        /* a file could not be read or written */
} fc_rc;

/* "ok", "bad input", "not converged", "out of memory", "input/output error" */
const char *fc_rc_str(fc_rc rc);

#endif
