/* fc_map.h: force capability across postures. A grid of postures (MCP by PIP,
 * DIP from a coupling rule or fixed, ab 0); at each, the feasible force set of fc_forces (the
 * compliant zonotope by default, or the static set): its volume, the largest strictly palmar,
 * distal and dorsal forces, and the condition number of its linear map; and how far the linear
 * map is from the full model there (compliant: the full steady states at the 64 box corners, their
 * hull's volume and the largest corner deviation; static: the network re-solved at the set's
 * vertices). OpenMP over postures,
 * one result slot per posture, so the grid is the same whatever the thread count. */
#ifndef FC_MAP_H
#define FC_MAP_H

#include <stddef.h>

#include "fc_rc.h"
#include "fc_forces.h"
#include "fc_io.h"

enum {
  FC_MAP_VOLUME = 0,
  FC_MAP_PALMAR,
  FC_MAP_DISTAL,
  FC_MAP_DORSAL,
  FC_MAP_COND,
  FC_MAP_FULLVOL,
  FC_MAP_DEV,
  FC_MAP_NQ
};
extern const char *const fc_map_qname[FC_MAP_NQ];

typedef struct {
  int nm, np;              /* MCP and PIP grid sizes */
  double mcp0, pip0, step; /* deg */
  int dip_fixed;
  double dip_ratio, dip_deg;
  int use_static;
  double *val; /* (nm * np) x FC_MAP_NQ; NAN where infeasible (strict) or failed */
  double *dip; /* DIP used at each posture, deg */
  int *ok;     /* the posture's analysis succeeded */
  int nfail;
  char first_fail[256];
  int ncorner_fail; /* full-model corner solves that did not converge (left out) */
  int nundef;       /* static maps: postures with no static set (a straight finger:
                                     the fingertip Jacobian of rank 2); their values NAN, ok 1 */
  char first_undef[64];
  fc_forces_opts opt; /* the analysis's options (tension box) at every posture */
} fc_map;

/* the grid of postures and what is mapped on it */
typedef struct {
  double mcp_lo, mcp_hi, pip_lo, pip_hi, step_deg; /* MCP and PIP from lo to hi (deg, inclusive) by step */
  int dip_fixed;                                   /* 0: DIP = dip_ratio x PIP; 1: DIP = dip_deg */
  double dip_ratio, dip_deg;
  int use_static; /* 0: the compliant zonotope; 1: the exact static set */
  int threads;
} fc_map_grid;

/* the map over the grid g: FC_RC_OK, FC_RC_BADINPUT (a grid outside the range of motion, found
   before any work) or another failure, with err */
fc_rc fc_map_run(const fc_model *m, const fc_forces_opts *base, const fc_map_grid *g, fc_map *r, char *err,
                 size_t errsz);
void fc_map_free(fc_map *r);
/* grid.csv, one heat map per quantity (contours, the maximum marked), report.md */
/* sets (NULL or none): the other parameter sets on which a static map's headline postures are
   asked again (fc_sets.h), for the report's spread and uncertainty.csv */
struct fc_sets_s;
/* the headline numbers for the terminal: the largest palmar, dorsal and distal forces and where */
void fc_map_headline(FILE *f, const fc_model *m, const fc_map *r);
int fc_map_write(const fc_model *m, const fc_map *r, const struct fc_sets_s *sets, const fc_prov *pv, const char *dir,
                 const char *name, char *err, size_t errsz);

#endif
