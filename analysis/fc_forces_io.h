/* fc_forces_io.h: writing a force-polytope analysis (tables, mesh, plots, JSON, report). */
#ifndef FC_FORCES_IO_H
#define FC_FORCES_IO_H

#include <stdio.h>

#include "fc_forces.h"

typedef struct {
  int strict_ok[6];
  double strict[6], strict_t[6][FC_NT];   /* palmar dorsal radial ulnar distal proximal (distal frame) */
  int support_ok[6];
  double support[6], support_t[6][FC_NT]; /* +x -x +y -y +z -z (base frame) */
} fc_forces_summary;

void fc_forces_summarise(const fc_model *m, const fc_forces *r, int mode, fc_forces_summary *s);
void fc_forces_json(FILE *f, const fc_model *m, const fc_forces *r);
/* everything into dir (which must exist): compliant/, static/, summary.json, report.md */
int fc_forces_write(const fc_model *m, const fc_forces *r, const char *dir, const char *name, char *err, size_t errsz);

#endif
