/* bench_mujoco.c: MuJoCo beside fingercap's direct solve, as an anchor of what "fast" is for a
 * steady state (make bench, where Debian's libmujoco-dev is installed).
 *
 * The MuJoCo finger is a simpler one than fingercap's: four hinges (MCP ab-ad, MCP flexion, PIP,
 * DIP) on capsule segments of the model's lengths, the model's joint springs (kj about its rest
 * angles), limits and a damping, and six fixed tendons whose constant moment arms are fingercap's
 * locked-network torque map at rest (fc_forces_torque_map: the extensor network linearised, so
 * tau = M t). Each of 200 loads (Sobol tensions in the model's box, as reach samples them) is
 * simulated from rest until every joint speed is below 1e-4 rad/s (at most 20 s of simulated time,
 * 1 ms steps, implicit damping), and fingercap solves the same tensions as hanging weights. Both are
 * timed per load; the median ratio is printed with the angles each reaches (they need not agree:
 * the network is linearised in MuJoCo's finger, and MuJoCo's rest is its speed threshold). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <mujoco/mujoco.h>

#include "fc_forces.h"
#include "fc_model.h"
#include "fc_net.h"
#include "fc_posture.h"
#include "fc_sample.h"
#include "fc_solve.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
static int cmpd(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

int main(void) {
  fc_model m;
  char err[1000];
  if (fc_model_builtin(&m, "human")) return 1;
  fc_tmap tm;
  if (fc_forces_torque_map(&m, m.q0, 10, 0, &tm, err, sizeof err)) {
    fprintf(stderr, "bench_mujoco: %s\n", err);
    return 1;
  }
  static const char *jn[FC_NJ] = {"ab", "mcp", "pip", "dip"};
  /* the MJCF: the chain along x, MCP ab-ad about z, flexion about y */
  char xml[16000];
  size_t o = 0;
  o += (size_t)snprintf(xml + o, sizeof xml - o,
                        "<mujoco model=\"finger\"><compiler angle=\"radian\"/>"
                        "<option timestep=\"0.001\" gravity=\"0 0 0\" integrator=\"implicit\"/>"
                        "<default><geom type=\"capsule\" size=\"0.008\" density=\"1100\"/></default><worldbody>");
  const double L[3] = {m.seg[0] / 1000, m.seg[1] / 1000, m.seg[2] / 1000};
  for (int j = 0; j < FC_NJ; j++) {
    const int s = j < 2 ? 0 : j - 1; /* the segment the joint moves */
    const double damp = 0.002;       /* N m s/rad: near critical for these springs and segments */
    if (j != 1)
      o += (size_t)snprintf(xml + o, sizeof xml - o, "<body name=\"b%d\" pos=\"%g 0 0\">", j, j == 0 ? 0 : L[s - 1]);
    o += (size_t)snprintf(xml + o, sizeof xml - o,
                          "<joint name=\"%s\" type=\"hinge\" axis=\"%s\" stiffness=\"%g\" springref=\"%g\" "
                          "damping=\"%g\" limited=\"true\" range=\"%g %g\"/>",
                          jn[j], j == 0 ? "0 0 1" : "0 -1 0", m.kj[j] / 1000, m.q0[j], damp, m.qmin[j], m.qmax[j]);
    if (j >= 1) o += (size_t)snprintf(xml + o, sizeof xml - o, "<geom fromto=\"0 0 0 %g 0 0\"/>", L[s]);
  }
  o += (size_t)snprintf(xml + o, sizeof xml - o, "</body></body></body></worldbody><tendon>");
  for (int t = 0; t < m.nt; t++) {
    o += (size_t)snprintf(xml + o, sizeof xml - o, "<fixed name=\"%s\">", m.tname[t]);
    for (int j = 0; j < FC_NJ; j++)
      if (tm.M[j][t] != 0)
        o += (size_t)snprintf(xml + o, sizeof xml - o, "<joint joint=\"%s\" coef=\"%.9g\"/>", jn[j], tm.M[j][t] / 1000);
    o += (size_t)snprintf(xml + o, sizeof xml - o, "</fixed>");
  }
  o += (size_t)snprintf(xml + o, sizeof xml - o, "</tendon><actuator>");
  for (int t = 0; t < m.nt; t++)
    o += (size_t)snprintf(xml + o, sizeof xml - o, "<motor tendon=\"%s\" ctrllimited=\"false\"/>", m.tname[t]);
  o += (size_t)snprintf(xml + o, sizeof xml - o, "</actuator></mujoco>");
  char path[] = "/tmp/fc_mujoco_XXXXXX.xml";
  int fd = mkstemps(path, 4);
  if (fd < 0 || write(fd, xml, o) != (ssize_t)o) return 1;
  close(fd);
  mjModel *mm = mj_loadXML(path, NULL, err, sizeof err);
  unlink(path);
  if (!mm) {
    fprintf(stderr, "bench_mujoco: MuJoCo refused the model: %s\n", err);
    return 1;
  }
  mjData *d = mj_makeData(mm);
  enum { N = 200 };
  static double pts[N * FC_NT], tf[N], tmj[N], steps[N], dq[N];
  fc_sample_sobol_points(N, FC_NT, 1, pts);
  int unrested = 0, nconv = 0;
  for (int i = 0; i < N; i++) {
    double tens[FC_NT];
    for (int t = 0; t < m.nt; t++) tens[t] = m.fmin + pts[FC_NT * i + t] * (m.fmax[t] - m.fmin);
    /* fingercap: the steady state directly */
    fc_load ld;
    fc_load_init(&m, &ld);
    for (int t = 0; t < m.nt; t++) ld.in[t] = (fc_input){FC_IN_WEIGHT, tens[t]};
    fc_state st;
    double t0 = now();
    const int s = fc_solve(&m, &ld, 0, &st);
    tf[i] = now() - t0;
    nconv += s == FC_CONVERGED;
    /* MuJoCo: from rest to rest */
    mj_resetData(mm, d);
    for (int j = 0; j < FC_NJ; j++) d->qpos[j] = m.q0[j];
    for (int t = 0; t < m.nt; t++) d->ctrl[t] = tens[t];
    t0 = now();
    int k = 0, rested = 0;
    for (; k < 20000 && !rested; k++) {
      mj_step(mm, d);
      double v = 0;
      for (int j = 0; j < FC_NJ; j++) v = fmax(v, fabs(d->qvel[j]));
      rested = k > 10 && v < 1e-4;
    }
    tmj[i] = now() - t0;
    steps[i] = k;
    unrested += !rested;
    dq[i] = 0;
    for (int j = 1; j < FC_NJ && s == FC_CONVERGED; j++) dq[i] = fmax(dq[i], fabs(d->qpos[j] - st.v[j]) * 180 / M_PI);
  }
  double ratio[N];
  for (int i = 0; i < N; i++) ratio[i] = tmj[i] / tf[i];
  qsort(tf, N, sizeof(double), cmpd);
  qsort(tmj, N, sizeof(double), cmpd);
  qsort(ratio, N, sizeof(double), cmpd);
  qsort(steps, N, sizeof(double), cmpd);
  qsort(dq, N, sizeof(double), cmpd);
  printf(
      "mujoco %s: a 4-hinge, %d-fixed-tendon finger (fingercap's torque map at rest as constant moment arms) "
      "simulated to rest (joint speeds < 1e-4 rad/s; median %.0f steps of 1 ms, %d of %d loads not at rest in 20 s); "
      "fingercap's direct solve of the same tensions (%d of %d converged); a load's largest flexion-angle difference "
      "between "
      "the two: median %.1f deg, p95 %.1f deg (MuJoCo's finger has the network linearised at rest and soft joint "
      "limits: it is a cost anchor, not the same model)\n",
      mj_versionString(), m.nt, steps[N / 2], unrested, N, nconv, N, dq[N / 2], dq[N - N / 20]);
  printf("bench: mujoco_rest_us %.1f us (median of %d loads; fingercap's solve %.2f us: per-load ratio median %.0f, "
         "p5 %.0f, p95 %.0f)\n",
         1e6 * tmj[N / 2], N, 1e6 * tf[N / 2], ratio[N / 2], ratio[N / 20], ratio[N - N / 20]);
  mj_deleteData(d);
  mj_deleteModel(mm);
  fc_model_free(&m);
  return 0;
}
