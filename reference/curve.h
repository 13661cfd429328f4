/* curve.h — the reference solver's own JKR curve (internal to reference/).
 *
 * Everything is written in y = sqrt(a/a0) (PD08 eqs. 13, 15, 16 with
 * x = a/a0 = y^2). The overlap -> y inversion uses the exact form about the
 * pull-off point y_c = 6^(-1/3), y = y_c + s:
 *     (delta + delta_c) R / a0^2 = s^2 (s^2 + 4 y_c s + 6 y_c^2) = h(s)^2,
 *     h(s) = s sqrt(s^2 + 4 y_c s + 6 y_c^2),
 * h is strictly increasing on the whole real line (h' > 0: its numerator
 * 2s^2 + 6 y_c s + 6 y_c^2 has no real root), so with the SIGNED variable
 * w = sign(delta + delta_c) sqrt(|delta + delta_c| R / a0^2) the equation
 * h(s) = w has one root for every w, found by Newton's method inside a
 * bracket (curve.c). For w >= 0 that is the stable branch; w < 0 (beyond
 * pull-off) continues it analytically onto the unstable branch, which the
 * integrator only ever evaluates inside the step that crosses pull-off. */
#ifndef SANDREF_CURVE_H
#define SANDREF_CURVE_H

#include "internal.h"
#include "sand.h"

typedef struct ref_curve {
    double a0, R, Fc;       /* from the pair */
    double yc;              /* 6^(-1/3): d delta / dy = 0 (pull-off) */
    double delta_c;         /* 3 yc^4 a0^2 / R: the pull-off overlap, own value */
    double L;               /* a0^2 / R: the overlap scale */
    double y_touch;         /* (2/3)^(1/3): delta = 0 */
    double U_touch;         /* U(y_touch), so that V(0) = 0 */
} ref_curve;

SANDREF_INTERNAL int sandref_internal_curve_init(ref_curve *c, const sand_pair *p);

/* y(delta) for any delta (see above); y < y_c beyond pull-off. */
SANDREF_INTERNAL double sandref_internal_curve_y(ref_curve *c, double delta);
/* Along the curve, as functions of y: the force (PD08 eq. 13) and the
 * contact energy (PD08 eq. 16, V(0) = 0). */
SANDREF_INTERNAL double sandref_internal_curve_force_y(const ref_curve *c, double y);
SANDREF_INTERNAL double sandref_internal_curve_energy_y(const ref_curve *c, double y);
/* dF/d delta (PD08 eq. 22 in y); diverges at pull-off. */
SANDREF_INTERNAL double sandref_internal_curve_stiffness_y(const ref_curve *c, double y);

#endif
