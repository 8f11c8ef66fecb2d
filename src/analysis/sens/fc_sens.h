/* fc_sens.h: derivatives of a steady state with respect to named model parameters (the names of
 * fc_fitpar: ELEMENT.K, ELEMENT.JOINT[.2|.scale], joint.J.K|rest_deg, segment.S, contact.k_env|
 * k_rot, TENDON.fmax, group.NAME). A scale or a group is differentiated per unit of its relative
 * change (the model's current values times 1 + d): divide by the current multiplier for the
 * derivative per unit of the multiplier. The state's derivative dv/dp comes from the
 * implicit function theorem on the equilibrium (fc_solve_state_sens: the exact Hessian and the active
 * range-of-motion constraints); the partial derivative of the equilibrium equations with respect
 * to the parameter, at the fixed state, is a central difference of the exact energy gradient (one
 * gradient evaluation per side, no solve). Derived quantities (tensions, tip force, excursions)
 * get their total derivative as a central difference along the tangent (dv/dp, 1) of the
 * solution path, again without a solve. The load follows the model where it took the model's
 * value: the joint-spring rest angles, the reference posture where it is the rest posture (a run
 * from rest starts from the new rest), the contact stiffnesses, and the excursions and contact
 * anchor at the reference posture. */
#ifndef FC_SENS_H
#define FC_SENS_H

#include "fc_fit.h"
#include "fc_solve.h"

typedef struct {
  int np, nv;
  double dv[FC_FIT_MAXP][FC_MAXV]; /* dv/dp: rad (joints) or mm (nodes) per unit of the parameter */
  double dT[FC_FIT_MAXP][FC_MAXE]; /* element tensions, N per unit */
  double dxin[FC_FIT_MAXP][FC_NT]; /* input excursions, mm per unit */
  double dtip[FC_FIT_MAXP][3];     /* measured fingertip force on the environment (base frame), N per unit */
  double step[FC_FIT_MAXP];        /* the difference step used for the partial derivatives */
} fc_sens;                         /* rows 0 .. np - 1 filled; the rows past them are left as they were */

/* a mutable copy of the model, reused across calls (it is perturbed and restored in place) */
fc_sens_ws *fc_sens_alloc(const fc_model *m);
void fc_sens_free(fc_sens_ws *ws);

/* sensitivities of the converged state st of fc_solve(m, ld, locked, ...) (m the model the
   workspace copies). 0, or -1 with a message (a group name, a singular equilibrium). */
int fc_sens_state(fc_sens_ws *ws, const fc_load *ld, int locked, const fc_state *st, const fc_fitpar *par, int np,
                  fc_sens *out, char *err, size_t errsz);

#endif
