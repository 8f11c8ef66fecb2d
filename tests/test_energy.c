/* test_energy.c: the energy's gradient and Hessian equal finite differences of the energy and
 * gradient (every set, every contact, slack and taut elements, effort and flow inputs); the tip
 * Jacobian and its second derivatives equal finite differences of the kinematics. */
#include "fc_test.h"

/* a reproducible state away from kinks: posture near q_ref plus offsets, nodes spread */
static void some_state(const fc_model *m, const fc_load *ld, int seed, double *v) {
  unsigned s = 12345u + 7919u * (unsigned)seed;
  for (int i = 0; i < fc_nvars(m); i++) {
    s = s * 1103515245u + 12345u;
    double u = ((s >> 8) & 0xffff) / 65535.0 - 0.5;
    v[i] = i < FC_NJ ? ld->q_ref[i] + 0.3 * u : 2.0 * u;
  }
}

static int check_derivatives(const fc_model *m, const fc_load *ld, const fc_drive *d, const double *v0) {
  const int nv = fc_nvars(m);
  double v[FC_MAXV], g[FC_MAXV], H[FC_MAXV * FC_MAXV], gp[FC_MAXV], gm[FC_MAXV];
  memcpy(v, v0, sizeof(double) * (size_t)nv);
  fc_netout o;
  fc_net_energy(m, ld, d, v, g, H, &o);
  /* skip states within the step of a kink (an element exactly at delta = 0) */
  for (int k = 0; k < m->ne; k++)
    if (fabs(o.delta[k]) < 1e-4) return 0;
  for (int i = 0; i < nv; i++) {
    double h = 1e-6;
    v[i] = v0[i] + h;
    double Up = fc_net_energy(m, ld, d, v, gp, NULL, NULL);
    v[i] = v0[i] - h;
    double Um = fc_net_energy(m, ld, d, v, gm, NULL, NULL);
    v[i] = v0[i];
    double fd = (Up - Um) / (2 * h);
    if (fabs(fd - g[i]) > 1e-5 * (1 + fabs(g[i])))
      fail_msg("%s contact %d: dU/dv%d %g vs fd %g", m->name, ld->contact, i, g[i], fd);
    for (int k = 0; k < nv; k++) {
      double fdh = (gp[k] - gm[k]) / (2 * h);
      if (fabs(fdh - H[k * nv + i]) > 1e-5 * (1 + fabs(H[k * nv + i])))
        fail_msg("%s contact %d: H[%d][%d] %g vs fd %g", m->name, ld->contact, k, i, H[k * nv + i], fdh);
    }
  }
  /* symmetric */
  for (int i = 0; i < nv; i++)
    for (int k = 0; k < i; k++) assert_float_equal(H[i * nv + k], H[k * nv + i], 1e-9 * (1 + fabs(H[i * nv + k])));
  return 1;
}

/* every contact, three loadings, six states each: the states checked (away from kinks) */
static int check_model(const fc_model *m) {
  const char *inputs[] = {"FDP=pull:3 ED=pull:1 DI=hard", "FDP=weight:10 ED=weight:5 LUM=free PI=weight:2",
                          "FDS=pull:2 LUM=pull:1 PI=soft DI=weight:4"};
  int checked = 0;
  for (int c = 0; c < 4; c++)
    for (int ii = 0; ii < FC_N(inputs); ii++) {
      fc_load ld;
      fc_load_init(m, &ld);
      ld.q_ref[FC_MCP] = 40 * DEG;
      ld.q_ref[FC_PIP] = 50 * DEG;
      ld.contact = (fc_contact_kind)c;
      ld.n[0] = 0;
      ld.n[1] = -1;
      ld.n[2] = 0; /* a surface below the palm side of the tip */
      set_inputs(&ld, inputs[ii]);
      fc_load_prepare(m, &ld);
      fc_drive d;
      fc_drive_at(m, ld.in, 0.7, &d);
      for (int s = 0; s < 6; s++) {
        double v[FC_MAXV];
        some_state(m, &ld, s + 10 * ii, v);
        if (c == FC_CONTACT_PLANE) v[FC_MCP] += 0.1; /* press into the plane */
        checked += check_derivatives(m, &ld, &d, v);
      }
    }
  return checked;
}

static void test_gradient_hessian_fd(void **st) {
  (void)st;
  /* the built-in sets and the shipped topology variants with a moving muscle origin and with
     bands from a bone */
  const char *sets[] = {"human", "brook", "vc1998", "lum_from_fdp", "orl"};
  int checked = 0;
  for (int si = 0; si < FC_N(sets); si++) {
    fc_model m;
    char err[300];
    assert_int_equal(fc_model_open(&m, sets[si], err, sizeof err), 0);
    checked += check_model(&m);
    fc_model_free(&m);
  }
  assert_true(checked >= 160); /* most states are away from kinks */
  /* the double-exponential passive moments: the energy's gradient and Hessian are still its
     derivatives (the joints' terms are its integral and its slope), on every contact */
  fc_model m;
  load_builtin(&m, "human");
  with_passive(&m);
  assert_int_equal(m.convex, 0); /* its curvature moves with q: the general Newton */
  assert_true(check_model(&m) >= 30);
  fc_model_free(&m);
}

/* the passive moment itself: zero at the rest angle, the linear spring's where the exponentials
   are flat, rising steeply toward both ends and unequal in flexion and extension; its energy's
   derivative is the moment (central differences); with A = C = 0 it is the linear spring's, bit
   for bit; a parameter file carries it (printed, read back, same checksum) and refuses bad ones */
static void test_passive_moment(void **st) {
  (void)st;
  fc_model lin, m;
  load_builtin(&lin, "human");
  load_builtin(&m, "human");
  with_passive(&m);
  const int j = FC_PIP;
  const double qr = m.q0[j];
  double M, dM, Ml, dMl;
  fc_joint_passive(&m, j, qr, qr, &M, &dM);
  assert_float_equal(M, 0, 1e-12);
  for (double q = m.qmin[j]; q <= m.qmax[j] + 1e-9; q += 5 * DEG) {
    const double U = fc_joint_passive(&m, j, q, qr, &M, &dM), h = 1e-6;
    double Mp, Mm, dd;
    const double Up = fc_joint_passive(&m, j, q + h, qr, &Mp, &dd), Um = fc_joint_passive(&m, j, q - h, qr, &Mm, &dd);
    if (fabs((Up - Um) / (2 * h) - M) > 1e-6 * (1 + fabs(M)))
      fail_msg("q %g: dU/dq %g, M %g", q / DEG, (Up - Um) / (2 * h), M);
    if (fabs((Mp - Mm) / (2 * h) - dM) > 1e-5 * (1 + fabs(dM)))
      fail_msg("q %g: dM/dq %g, slope %g", q / DEG, (Mp - Mm) / (2 * h), dM);
    assert_true(dM > 0); /* convex energy */
    (void)U;
  }
  /* stiffer toward the ends than at rest, and flexion and extension differ */
  double s0, s1, s2;
  fc_joint_passive(&m, j, qr, qr, &M, &s0);
  fc_joint_passive(&m, j, m.qmax[j], qr, &M, &s1);
  fc_joint_passive(&m, j, m.qmin[j], qr, &Ml, &s2);
  assert_true(s1 > 3 * s0 && s2 > 1.1 * s0);
  assert_true(fabs(M - fabs(Ml)) > 0.2 * M);
  /* the linear set: the spring alone, the same bits */
  for (double q = -0.3; q < 2; q += 0.37) {
    const double U = fc_joint_passive(&lin, j, q, qr, &Ml, &dMl), d = q - qr;
    assert_true(U == 0.5 * lin.kj[j] * d * d && Ml == lin.kj[j] * d && dMl == lin.kj[j]);
  }
  /* in a parameter file: printed, read back the same */
  char *t = fc_model_print(&m);
  assert_non_null(strstr(t, "passive_double_exp = 30 5 80 10 6 10"));
  char *tl = fc_model_print(&lin);
  assert_null(strstr(tl, "passive_double_exp"));
  free(tl);
  const char *path = fc_tmp("passive.ini");
  char *q = strstr(t, "name = human");
  assert_non_null(q);
  memcpy(q, "name = hpass", 12);
  fc_write_file(path, t);
  fc_model c;
  char err[400];
  assert_int_equal(fc_model_load(&c, path, err, sizeof err), 0);
  for (int k = 0; k < 6; k++) assert_float_equal(c.pas[j][k], m.pas[j][k], 1e-12);
  fc_model_free(&c);
  char *b = strstr(t, "passive_double_exp = 30 5 80 10 6 10");
  memcpy(b, "passive_double_exp = 30 0 80 10 6 10", 36);
  fc_write_file(path, t);
  assert_int_equal(fc_model_load(&c, path, err, sizeof err), -1);
  assert_non_null(strstr(err, "passive_double_exp"));
  assert_non_null(strstr(err, "B and D within 0 < x <= 100 per rad"));
  free(t);
  fc_model_free(&m);
  fc_model_free(&lin);
}

/* at the zero-strain posture, the nodes at rest and no input pulled, every element's elongation
   is exactly zero (each crossing's excursion is measured from its value there, term by term, so
   no rounding is left), whatever the reference posture and the crossing forms */
static void test_unstrained_is_exact(void **st) {
  (void)st;
  const char *sets[] = {"human", "brook", "vc1998", "act"};
  const double qrefs[3][FC_NJ] = {{0, 0, 0, 0}, {0.05, 0.7, 0.9, 0.3}, {-0.1, 1.2, 0.35, 1.1}};
  for (int s = 0; s < FC_N(sets); s++) {
    fc_model m;
    load_builtin(&m, sets[s]);
    for (int r = 0; r < 3; r++) {
      fc_load ld;
      fc_load_init(&m, &ld);
      for (int j = 0; j < FC_NJ; j++)
        ld.q_ref[j] = qrefs[r][j] < m.qmin[j] ? m.qmin[j] : qrefs[r][j] > m.qmax[j] ? m.qmax[j] : qrefs[r][j];
      fc_load_prepare(&m, &ld);
      fc_drive d;
      fc_drive_at(&m, ld.in, 1, &d);
      double v[FC_MAXV] = {0};
      memcpy(v, ld.q_ref, sizeof ld.q_ref);
      fc_netout o;
      fc_net_energy(&m, &ld, &d, v, NULL, NULL, &o);
      for (int k = 0; k < m.ne; k++)
        if (o.delta[k] != 0)
          fail_msg("%s, q_ref %d: %s elongation %.3g mm, not 0", sets[s], r, m.el[k].name, o.delta[k]);
    }
    fc_model_free(&m);
  }
}

static void test_kinematics_fd(void **st) {
  (void)st;
  fc_model m;
  load_builtin(&m, "human");
  double q[4] = {0.1, 0.6, 0.8, 0.3};
  fc_kin k, kp, km;
  fc_kin_eval(&m, q, &k);
  double Hq[FC_NJ][FC_NJ][3];
  fc_kin_hess(&k, Hq);
  for (int j = 0; j < FC_NJ; j++) {
    double h = 1e-6, qq[4];
    memcpy(qq, q, sizeof qq);
    qq[j] += h;
    fc_kin_eval(&m, qq, &kp);
    memcpy(qq, q, sizeof qq);
    qq[j] -= h;
    fc_kin_eval(&m, qq, &km);
    for (int c = 0; c < 3; c++) {
      assert_float_equal(k.J[c][j], (kp.tip[c] - km.tip[c]) / (2 * h), 1e-6);
      for (int i = 0; i < FC_NJ; i++) assert_float_equal(Hq[i][j][c], (kp.J[c][i] - km.J[c][i]) / (2 * h), 1e-5);
    }
  }
  /* frames: straight finger points along x, length 97 mm; flexion moves the tip palmar (+y),
     abduction radial (+z) */
  double z[4] = {0, 0, 0, 0};
  fc_kin_eval(&m, z, &k);
  assert_float_equal(k.tip[0], 97, 1e-12);
  assert_float_equal(k.tip[1], 0, 1e-12);
  double fl[4] = {0, 0.2, 0, 0}, ab[4] = {0.2, 0, 0, 0};
  fc_kin_eval(&m, fl, &k);
  assert_true(k.tip[1] > 10);
  fc_kin_eval(&m, ab, &k);
  assert_true(k.tip[2] > 10);
  /* distal frame at the straight posture is the base frame */
  fc_kin_eval(&m, z, &k);
  double vb[3] = {0, 1, 0}, vd[3];
  fc_kin_to_distal(&k, vb, vd);
  assert_float_equal(vd[1], 1, 1e-15);
  fc_model_free(&m);
}

int test_energy_group(int *n) {
  const struct CMUnitTest t[] = {
      cmocka_unit_test(test_gradient_hessian_fd),
      cmocka_unit_test(test_passive_moment),
      cmocka_unit_test(test_unstrained_is_exact),
      cmocka_unit_test(test_kinematics_fd),
  };
  *n = FC_N(t);
  return cmocka_run_group_tests_name("energy and kinematics", t, NULL, NULL);
}
