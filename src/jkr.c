/* jkr.c — the JKR normal law in terms of the contact radius a (x = a/a0). */
#include "config.h"
#include <math.h>
#include "sand.h"

double sand_jkr_delta(const sand_pair *p, double a)
{
    double x = a / p->a0;
    return p->a0 * p->a0 / p->R * (x * x - 2.0 / 3.0 * sqrt(x)); /* PD08 eq. 15 */
}

double sand_jkr_force(const sand_pair *p, double a)
{
    double x = a / p->a0, x15 = x * sqrt(x);
    return 4.0 * p->Fc * (x15 * x15 - x15);      /* PD08 eq. 13; > 0 repulsive */
}

double sand_jkr_potential(const sand_pair *p, double a)
{
    double x = a / p->a0, x2 = x * x, sx = sqrt(x);
    /* PD08 eq. 16: U = int F d delta from a = 0. */
    return 4.0 * p->Fc * p->a0 * p->a0 / p->R
         * (0.4 * x2 * x2 * x - 2.0 / 3.0 * x2 * x * sx + x2 / 6.0);
}

double sand_jkr_ddelta_da(const sand_pair *p, double a)
{
    double x = a / p->a0;
    return p->a0 / p->R * (2.0 * x - 1.0 / (3.0 * sqrt(x))); /* d/da of eq. 15 */
}

double sand_jkr_stiffness(const sand_pair *p, double a)
{
    double x = a / p->a0;
    double dF_da = 4.0 * p->Fc / p->a0 * (3.0 * x * x - 1.5 * sqrt(x)); /* d/da of eq. 13 */
    return dF_da / sand_jkr_ddelta_da(p, a);     /* PD08 eq. 22 */
}

/* With y = sqrt(x), eq. 15 reads y^4 - 2y/3 = delta R/a0^2. Around the
 * pull-off point y_c = 6^(-1/3), where d delta/da = 0, put y = y_c + s:
 *   s^2 (s^2 + 4 y_c s + 6 y_c^2) = (delta + delta_c) R / a0^2  (exact).
 * h(s) = s sqrt(s^2 + 4 y_c s + 6 y_c^2) = w is increasing and convex with
 * h'(0) = sqrt(6) y_c > 0, so Newton from an upper bound converges
 * monotonically, and stays well conditioned at pull-off. */
int sand_jkr_radius(const sand_pair *p, double delta, double *a)
{
    const double yc = 1.0 / cbrt(6.0);
    double w2 = (delta + p->delta_c) * p->R / (p->a0 * p->a0);
    if (!(w2 >= 0.0) || !isfinite(w2))
        return sand_error(SAND_EINVAL, "overlap %g cm is beyond the pull-off point -%g cm",
                          delta, p->delta_c);
    double w = sqrt(w2);
    /* Upper bounds: h(s) >= sqrt(6) y_c s and h(s) >= s^2. */
    double s = fmin(w / (sqrt(6.0) * yc), sqrt(w));
    for (int it = 0; it < 100; it++) {
        double q = s * s + 4.0 * yc * s + 6.0 * yc * yc, sq = sqrt(q);
        double h = s * sq - w;
        double dh = sq + s * (s + 2.0 * yc) / sq;
        double step = h / dh;
        s -= step;
        if (s < 0) s = 0;
        if (fabs(step) <= 4e-16 * (yc + s)) break;
    }
    double y = yc + s;
    *a = p->a0 * y * y;
    return SAND_OK;
}

double sand_jkr_radius_touch(const sand_pair *p)
{
    return p->a0 * pow(2.0 / 3.0, 2.0 / 3.0);    /* delta = 0: x^(3/2) = 2/3 */
}

double sand_jkr_radius_break(const sand_pair *p)
{
    return p->a0 * pow(6.0, -2.0 / 3.0);         /* d delta/da = 0: x^(3/2) = 1/6 */
}

double sand_jkr_contact_energy(const sand_pair *p, double a)
{
    return sand_jkr_potential(p, a) - sand_jkr_potential(p, sand_jkr_radius_touch(p));
}

double sand_jkr_pressure(const sand_pair *p, double a, double r)
{
    double x = a / p->a0, u = sqrt(1.0 - (r / a) * (r / a));
    double p0 = p->Fc / (M_PI * p->a0 * p->a0);
    return 6.0 * p0 * x * u - 2.0 * p0 / (sqrt(x) * u); /* PD08 eq. 4 */
}

double sand_jkr_radius_load(const sand_pair *p, double F)
{
    double c = 6.0 * M_PI * p->mat.gamma * p->R;
    /* PD08 eq. 6 (JKR 1971 with work of adhesion 2 gamma). */
    return cbrt(3.0 * p->R / (4.0 * p->Estar) * (F + c + sqrt(c * c + 2.0 * c * F)));
}
