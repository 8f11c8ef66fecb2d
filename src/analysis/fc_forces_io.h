/* fc_forces_io.h: writing a force-polytope analysis (tables, mesh, plots, JSON, report). */
#ifndef FC_FORCES_IO_H
#define FC_FORCES_IO_H

#include <stdio.h>

#include "fc_forces.h"
#include "fc_io.h"
#include "fc_json.h"

/* the headline numbers on the terminal: the exact static strict maxima (or why none), each beside the
   compliant tangent's and its corner deviation, marked where that exceeds 10 % of the value */
void fc_forces_headline(FILE *f, const fc_model *m, const fc_forces *r);
void fc_forces_json(FILE *f, const fc_model *m, const fc_forces *r);
/* the same fields into an object the writer j has open */
void fc_forces_json_fields(fc_json *j, const fc_model *m, const fc_forces *r);
/* everything into dir (which must exist): compliant/, static/, summary.json, report.md */
int fc_forces_write(const fc_model *m, const fc_forces *r, const fc_prov *pv, const char *dir, const char *name, char *err, size_t errsz);

#endif
