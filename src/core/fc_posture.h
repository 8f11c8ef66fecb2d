/* fc_posture.h: postures as a user gives them: four angles "ab,mcp,pip,dip" in degrees, a name
 * from postures/ (rest, flexed, hook, ...), or a posture file path (INI, [posture] *_deg keys). */
#ifndef FC_POSTURE_H
#define FC_POSTURE_H

#include <stddef.h>

#include "fc_model.h"

/* q in rad. Returns 0, or -1 with a message naming the file, line and field. The angles are
 * checked against the model's range of motion when m is not NULL. */
int fc_posture_parse(const fc_model *m, const char *spec, double q[FC_NJ], char *err, size_t errsz);
/* the folder searched for posture names: $FINGERCAP_POSTURES, else the source tree's postures/ */
const char *fc_posture_dir(void);

#endif
