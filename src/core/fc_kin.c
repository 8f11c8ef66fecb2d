/* fc_kin.c: forward kinematics, tip Jacobian (z_j x (p - o_j)) and its second derivatives
 * (z_i x (z_j x (p - o_j)) for i proximal to j), docs/model.md section 7. */
#include "fc_kin.h"

#include <math.h>
#include <string.h>

static void cross3(const double a[3], const double b[3], double c[3]) {
  double t0 = a[1] * b[2] - a[2] * b[1], t1 = a[2] * b[0] - a[0] * b[2], t2 = a[0] * b[1] - a[1] * b[0];
  c[0] = t0;
  c[1] = t1;
  c[2] = t2;
}

/* rotation matrices, row-major */
static void matmul(const double A[9], const double B[9], double C[9]) {
  double T[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) T[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
  memcpy(C, T, sizeof T);
}
static void rot_z(double a, double R[9]) {
  double c = cos(a), s = sin(a);
  double T[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
  memcpy(R, T, sizeof T);
}
static void rot_y(double a, double R[9]) {
  double c = cos(a), s = sin(a);
  double T[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
  memcpy(R, T, sizeof T);
}

void fc_kin_eval(const fc_model *m, const double q[FC_NJ], fc_kin *k) {
  double R[9], Rz[9];
  /* ab-ad about -y: positive abduction turns x toward +z (radial) */
  rot_y(-q[FC_AB], R);
  double zab[3] = {0, -1, 0};
  memcpy(k->z[FC_AB], zab, sizeof zab);
  memset(k->o[FC_AB], 0, sizeof k->o[FC_AB]);
  double p[3] = {0, 0, 0};
  for (int j = FC_MCP; j <= FC_DIP; j++) {
    /* flexion axis: the local z after the preceding rotations */
    k->z[j][0] = R[2];
    k->z[j][1] = R[5];
    k->z[j][2] = R[8];
    memcpy(k->o[j], p, sizeof p);
    rot_z(q[j], Rz);
    matmul(R, Rz, R);
    double L = m->seg[j - 1];
    for (int c = 0; c < 3; c++) p[c] += L * R[3 * c];
  }
  memcpy(k->tip, p, sizeof p);
  memcpy(k->R, R, sizeof R);
  for (int j = 0; j < FC_NJ; j++) {
    double d[3] = {p[0] - k->o[j][0], p[1] - k->o[j][1], p[2] - k->o[j][2]}, c[3];
    cross3(k->z[j], d, c);
    for (int r = 0; r < 3; r++) {
      k->J[r][j] = c[r];
      k->Jw[r][j] = k->z[j][r];
    }
  }
}

void fc_kin_hess(const fc_kin *k, double H[FC_NJ][FC_NJ][3]) {
  for (int i = 0; i < FC_NJ; i++)
    for (int j = i; j < FC_NJ; j++) {
      double d[3] = {k->tip[0] - k->o[j][0], k->tip[1] - k->o[j][1], k->tip[2] - k->o[j][2]}, a[3], b[3];
      cross3(k->z[j], d, a);
      cross3(k->z[i], a, b);
      for (int c = 0; c < 3; c++) H[i][j][c] = H[j][i][c] = b[c];
    }
}

void fc_kin_to_distal(const fc_kin *k, const double vb[3], double vd[3]) {
  for (int c = 0; c < 3; c++) vd[c] = k->R[c] * vb[0] + k->R[3 + c] * vb[1] + k->R[6 + c] * vb[2];
}

const char *const fc_kin_strict_name[6] = {"palmar", "dorsal", "radial", "ulnar", "distal", "proximal"};

void fc_kin_strict_direction(const double R[9], int k, double d[3]) {
  static const int axis[6] = {1, 1, 2, 2, 0, 0}, sign[6] = {1, -1, 1, -1, 1, -1};
  for (int c = 0; c < 3; c++) d[c] = sign[k] * R[3 * c + axis[k]];
}
