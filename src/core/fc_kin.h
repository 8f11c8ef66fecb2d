/* fc_kin.h: forward kinematics of the index finger (docs/model.md section 7). Base frame on the
 * metacarpal, origin at the MCP centre: x distal, y palmar, z = x cross y (radial, right hand).
 * MCP ab-ad (about -y: abduction moves the tip radially) then flexion about the local z; PIP and
 * DIP flex about the same local z. Lengths mm, angles rad. */
#ifndef FC_KIN_H
#define FC_KIN_H

#include "fc_model.h"

typedef struct {
  double tip[3];       /* fingertip, base frame, mm */
  double o[FC_NJ][3];  /* joint centres */
  double z[FC_NJ][3];  /* joint axes (unit), base frame */
  double R[9];         /* distal-phalanx frame, row-major; columns x_d, y_d, z_d */
  double J[3][FC_NJ];  /* d tip / d q, mm/rad */
  double Jw[3][FC_NJ]; /* angular velocity Jacobian (the axes), 1/rad */
} fc_kin;

void fc_kin_eval(const fc_model *m, const double q[FC_NJ], fc_kin *k);
/* second derivatives of the tip: H[i][j][c] = d^2 tip_c / dq_i dq_j */
void fc_kin_hess(const fc_kin *k, double H[FC_NJ][FC_NJ][3]);
/* base-frame vector into the distal-phalanx frame */
void fc_kin_to_distal(const fc_kin *k, const double vb[3], double vd[3]);
/* strict direction k (palmar, dorsal, radial, ulnar, distal, proximal: the distal frame's axes
   with their signs) as a base-frame vector, for the distal frame R; fc_kin_strict_name its name */
extern const char *const fc_kin_strict_name[6];
void fc_kin_strict_direction(const double R[9], int k, double d[3]);

#endif
