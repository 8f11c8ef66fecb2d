/* fc_posture.c: reading postures (angles, names from postures/, or files), checked against the
 * range of motion. */
#include "fc_posture.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_paths.h"

#include <unistd.h>

#include "fc_ini.h"

static const double DEG = M_PI / 180.0;

const char *fc_posture_dir(void) {
  const char *e = getenv("FINGERCAP_POSTURES");
  return e && *e ? e : fc_paths_data_dir("postures");
}

typedef struct {
  fc_ini ini; /* first: the handler's user pointer is this struct */
  int seen[FC_NJ], line_of[FC_NJ];
  double q[FC_NJ];
} pl;

static int ph(void *u, const char *sec, const char *name, const char *value) {
  pl *p = u;
  if (p->ini.err[0]) return 0;
  if (!name) return 1;
  if (strcmp(sec, "posture")) return fc_ini_fail(&p->ini, sec, name, value, "unknown section (expected [posture])");
  if (!strcmp(name, "name") || !strcmp(name, "description")) return 1;
  for (int j = 0; j < FC_NJ; j++) {
    char key[16];
    snprintf(key, sizeof key, "%s_deg", fc_joint_name[j]);
    if (!strcmp(name, key)) {
      double x;
      if (fc_ini_number(value, &x)) return fc_ini_fail(&p->ini, sec, name, value, "expected an angle in degrees");
      p->q[j] = x * DEG;
      p->seen[j] = 1;
      p->line_of[j] = p->ini.line;
      return 1;
    }
  }
  return fc_ini_fail(&p->ini, sec, name, value,
                     "unknown key (expected ab_deg, mcp_deg, pip_deg, dip_deg, name, description)");
}

static int check_rom(const fc_model *m, const double q[FC_NJ], const char *where, const int *lines, char *err,
                     size_t errsz) {
  if (!m) return 0;
  for (int j = 0; j < FC_NJ; j++)
    if (q[j] < m->qmin[j] - 1e-9 || q[j] > m->qmax[j] + 1e-9) {
      if (lines)
        snprintf(err, errsz, "%s:%d: %s_deg = %g: outside %g..%g deg", where, lines[j], fc_joint_name[j], q[j] / DEG,
                 m->qmin[j] / DEG, m->qmax[j] / DEG);
      else
        snprintf(err, errsz, "%s: %s = %g deg: outside %g..%g deg", where, fc_joint_name[j], q[j] / DEG,
                 m->qmin[j] / DEG, m->qmax[j] / DEG);
      return -1;
    }
  double lim = fc_ab_limit(m, q[FC_MCP]);
  if (fabs(q[FC_AB]) > lim + 1e-9) {
    snprintf(err, errsz, "%s: ab = %g deg: outside +-%g deg allowed at MCP %g deg (flexion-dependent ab-ad range)",
             where, q[FC_AB] / DEG, lim / DEG, q[FC_MCP] / DEG);
    return -1;
  }
  return 0;
}

int fc_posture_parse(const fc_model *m, const char *spec, double q[FC_NJ], char *err, size_t errsz) {
  /* four angles */
  if (strchr(spec, ',') && !strchr(spec, '/')) {
    const char *s = spec;
    for (int j = 0; j < FC_NJ; j++) {
      char *e;
      errno = 0;
      double x = fc_ini_strtod(s, &e);
      if (e == s || errno || !isfinite(x) || (j < 3 && *e != ',') || (j == 3 && *e)) {
        snprintf(err, errsz, "posture '%s': expected four angles in degrees ab,mcp,pip,dip, a name from %s/, or a file",
                 spec, fc_posture_dir());
        return -1;
      }
      q[j] = x * DEG;
      s = e + 1;
    }
    return check_rom(m, q, spec, NULL, err, errsz);
  }
  char path[1024];
  if (strchr(spec, '/') || strstr(spec, ".ini")) snprintf(path, sizeof path, "%s", spec);
  else snprintf(path, sizeof path, "%s/%s.ini", fc_posture_dir(), spec);
  pl p;
  memset(&p, 0, sizeof p);
  if (access(path, R_OK) != 0) {
    snprintf(err, errsz,
             "posture '%s': cannot open %s: %s (expected ab,mcp,pip,dip in degrees, a name from %s/, or a file)", spec,
             path, strerror(errno), fc_posture_dir());
    return -1;
  }
  if (fc_ini_parse(path, &p.ini, ph, err, errsz)) return -1;
  for (int j = 0; j < FC_NJ; j++)
    if (!p.seen[j]) {
      snprintf(err, errsz, "%s: [posture] missing %s_deg", path, fc_joint_name[j]);
      return -1;
    }
  memcpy(q, p.q, sizeof p.q);
  return check_rom(m, q, path, p.line_of, err, errsz);
}
