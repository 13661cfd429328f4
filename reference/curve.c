/* curve.c — the reference solver's own JKR curve, in y = sqrt(a/a0), with
 * the overlap -> contact-radius inversion by a safeguarded Newton (see curve.h
 * for the exact reformulation about the pull-off point). */
#include "config.h"
#include <float.h>
#include <math.h>
#include "curve.h"
#include "sandref.h"

int sandref_internal_curve_init(ref_curve *c, const sand_pair *p)
{
    c->a0 = p->a0;
    c->R = p->R;
    c->Fc = p->Fc;
    c->L = p->a0 * p->a0 / p->R;
    c->yc = cbrt(1.0 / 6.0);                    /* x^(3/2) = 1/6: d delta/da = 0 */
    c->delta_c = 3.0 * pow(c->yc, 4) * c->L;   /* -delta(y_c) from PD08 eq. 15 */
    c->y_touch = cbrt(2.0 / 3.0);              /* delta = 0: y^3 = 2/3 (eq. 15) */
    c->U_touch = 0.0;
    c->U_touch = sandref_internal_curve_energy_y(c, c->y_touch);
    return SAND_OK;
}

double sandref_internal_curve_y(ref_curve *c, double delta)
{
    const double yc = c->yc;
    double d = (delta + c->delta_c) / c->L;    /* = h(s)^2 with sign */
    if (d == 0.0) return yc;
    double w = copysign(sqrt(fabs(d)), d);
    /* Brackets from bounds on q = s^2 + 4 yc s + 6 yc^2:
     *   s >= 0:  6 yc^2 <= q <= (s + sqrt6 yc)^2  and  q >= s^2;
     *   s <= 0 (s > -yc):  2 yc^2 <= q <= 6 yc^2. */
    double lo, hi, r6 = sqrt(6.0) * yc;
    if (w > 0) {
        lo = 2.0 * w / (r6 + sqrt(r6 * r6 + 4.0 * w));
        hi = fmin(w / r6, sqrt(w));
    } else {
        lo = w / (sqrt(2.0) * yc);
        hi = w / r6;
    }
    /* Widen by a few ulps so that rounding cannot lose the sign change. */
    lo -= 8.0 * DBL_EPSILON * fabs(lo);
    hi += 8.0 * DBL_EPSILON * fabs(hi);
    /* Newton from the upper bound, kept inside the bracket (bisection
     * otherwise). h' = (2s^2 + 6 yc s + 6 yc^2) / sqrt(q) > 0, and h is convex
     * for s > -1.5 yc (h'' q^(3/2) = 2 (s^3 + 6 yc s^2 + 15 yc^2 s + 12 yc^3)),
     * which holds on the whole curve (y = yc + s >= 0 means s >= -yc), so the
     * iterates fall monotonically onto the root: 2-6 iterations to round-off
     * for w in [-0.3, 1e4]. Against GSL's Brent (~5 iterations through
     * function pointers, and the set-up) 270 instead of 1,510 instructions a
     * call (callgrind, bench-ref), where it was 17 % of the time. */
    double s = hi;
    for (int it = 0; it < 200; it++) {
        double q = s * s + 4.0 * yc * s + 6.0 * yc * yc, rq = sqrt(q);
        double f = s * rq - w;
        if (f == 0.0) break;
        if (f > 0.0) hi = s; else lo = s;
        double ds = f * rq / (2.0 * s * s + 6.0 * yc * s + 6.0 * yc * yc);
        /* s keeps the sign of w, so a relative test is meaningful even at
         * pull-off, where s -> 0; the error after this step is O(ds^2). */
        if (fabs(ds) <= 4.0 * DBL_EPSILON * fabs(s)) { s -= ds; break; }
        double sn = s - ds;
        s = sn > lo && sn < hi ? sn : 0.5 * (lo + hi);
        if (hi - lo <= 4.0 * DBL_EPSILON * fabs(s)) break;
    }
    return yc + s;
}

double sandref_internal_curve_force_y(const ref_curve *c, double y)
{
    double y3 = y * y * y;
    return 4.0 * c->Fc * (y3 * y3 - y3);                      /* PD08 eq. 13 */
}

double sandref_internal_curve_energy_y(const ref_curve *c, double y)
{
    double y2 = y * y, y4 = y2 * y2;
    /* PD08 eq. 16: U = 4 Fc a0^2/R (2/5 x^5 - 2/3 x^(7/2) + x^2/6). */
    double U = 4.0 * c->Fc * c->L * (0.4 * y4 * y4 * y2 - 2.0 / 3.0 * y4 * y2 * y + y4 / 6.0);
    return U - c->U_touch;
}

double sandref_internal_curve_stiffness_y(const ref_curve *c, double y)
{
    double dF_dy = 12.0 * c->Fc * y * y * (2.0 * y * y * y - 1.0);  /* d/dy of eq. 13 */
    double ddelta_dy = c->L * (4.0 * y * y * y - 2.0 / 3.0);        /* d/dy of eq. 15 */
    return dF_dy / ddelta_dy;                                     /* PD08 eq. 22 */
}

/* The public one-shot forms. */
double sandref_curve_radius(const sand_pair *p, double delta)
{
    ref_curve c;
    if (sandref_internal_curve_init(&c, p)) return NAN;
    double y = delta >= -c.delta_c ? sandref_internal_curve_y(&c, delta) : NAN;
    return p->a0 * y * y;
}

double sandref_curve_force(const sand_pair *p, double delta)
{
    ref_curve c;
    if (sandref_internal_curve_init(&c, p)) return NAN;
    double F = delta >= -c.delta_c
        ? sandref_internal_curve_force_y(&c, sandref_internal_curve_y(&c, delta)) : NAN;
    return F;
}

double sandref_curve_energy(const sand_pair *p, double delta)
{
    ref_curve c;
    if (sandref_internal_curve_init(&c, p)) return NAN;
    double V = delta >= -c.delta_c
        ? sandref_internal_curve_energy_y(&c, sandref_internal_curve_y(&c, delta)) : NAN;
    return V;
}
