/* solve.c: libfingercap from C. Build against an installed fingercap:
 *
 *   cc solve.c $(pkg-config --cflags --libs fingercap) -o solve && ./solve
 *
 * It solves the free finger with FDP as a 10 N weight from the flexed posture (what
 * `fingercap solve --from flexed FDP=weight:10 --json` prints), then the force sets at that
 * posture, and prints a few fields of each JSON answer; then the same solve through the typed
 * call (fingercap_solve: numbers in a struct, no JSON to read). */
#include <stdio.h>
#include <string.h>

#include <fingercap.h>

/* the number after "key": in a JSON text (enough for an example; use a JSON parser in real code) */
static double field(const char *json, const char *key) {
  char k[64];
  snprintf(k, sizeof k, "\"%s\": ", key);
  const char *p = strstr(json, k);
  double x = 0;
  if (p) sscanf(p + strlen(k), "%lf", &x);
  return x;
}

int main(void) {
  char err[512];
  fingercap_ctx *c = fingercap_open("human", NULL, err, sizeof err);
  if (!c) {
    fprintf(stderr, "fingercap_open: %s\n", err);
    return 1;
  }
  const char *keys[] = {"from", "FDP"}, *vals[] = {"flexed", "weight:10"};
  char *json = NULL;
  int rc = fingercap_call(c, "solve", 2, keys, vals, &json);
  if (rc != FINGERCAP_OK) {
    fprintf(stderr, "solve: %s: %s\n", fingercap_strerror(rc), json ? json : "");
    fingercap_free(json);
    fingercap_close(c);
    return 1;
  }
  printf("fingercap %s: mcp %.4f pip %.4f dip %.4f deg\n", fingercap_version(), field(json, "mcp"), field(json, "pip"),
         field(json, "dip"));
  fingercap_free(json);
  const char *fk[] = {"posture", "contact"}, *fv[] = {"flexed", "pin"};
  rc = fingercap_call(c, "forces", 2, fk, fv, &json);
  if (rc != FINGERCAP_OK) {
    fprintf(stderr, "forces: %s\n", fingercap_strerror(rc));
    fingercap_free(json);
    fingercap_close(c);
    return 1;
  }
  printf("compliant force set at flexed: %.6g N^3\n", field(json, "volume_N3"));
  fingercap_free(json);
  fingercap_state st;
  rc = fingercap_solve(c, 2, keys, vals, &st, err, sizeof err);
  if (rc != FINGERCAP_OK) {
    fprintf(stderr, "fingercap_solve: %s: %s\n", fingercap_strerror(rc), err);
    fingercap_close(c);
    return 1;
  }
  printf("typed: mcp %.4f deg, %s after %d iterations; FDP's excursion %.4f mm\n", st.q_deg[1], st.status,
         st.iterations, st.excursion_mm[0]);
  fingercap_close(c);
  return 0;
}
