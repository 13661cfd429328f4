/* test-jkr.c — the JKR law: characteristic points, energy consistency,
 * and the inverse a(delta) over the whole stable branch. */
#include "config.h"
#include <math.h>
#include "sand.h"
#include "tap.h"

/* The worst round-trip error |delta(a(delta)) - delta| / max(|delta|, delta_c)
 * over the stable branch from -delta_c to 1e3 delta0. The scale is delta_c
 * because near delta = 0 no relative accuracy in delta itself is possible. */
static double roundtrip_error(const sand_pair *p, double *worst_a)
{
    double worst = 0, wa = 0;
    *worst_a = INFINITY;
    for (int i = 0; i <= 4000; i++) {
        double d;
        if (i < 1000) /* approach pull-off geometrically: delta + delta_c = delta_c 10^-k */
            d = -p->delta_c + p->delta_c * pow(10.0, -15.0 + 15.0 * i / 1000.0);
        else          /* then up to 1e3 delta0 */
            d = -p->delta_c + (1e3 * p->delta0 + p->delta_c) * pow((i - 1000) / 3000.0, 3);
        double a;
        if (sand_jkr_radius(p, d, &a) != SAND_OK) return INFINITY;
        double e = fabs(sand_jkr_delta(p, a) - d) / fmax(fabs(d), p->delta_c);
        if (e > worst) worst = e;
        /* and the other way: a(delta(a)) for a on the stable branch */
        double a2;
        sand_jkr_radius(p, sand_jkr_delta(p, a), &a2);
        double ea = fabs(a2 - a) / a;
        if (ea > wa && d > -p->delta_c * (1 - 1e-6)) wa = ea;
    }
    *worst_a = wa;
    return worst;
}

int main(void)
{
    sand_material si, ice;
    sand_material_preset("silica", &si);
    sand_material_preset("ice", &ice);
    sand_pair p;
    sand_pair_init(&p, &si, 0.6e-4, 0.6e-4);
    double Fc = p.Fc;

    double at = sand_jkr_radius_touch(&p), ab = sand_jkr_radius_break(&p);
    tap_close(sand_jkr_force(&p, at), -8.0 / 9.0 * Fc, 1e-13, "force at touch is -8/9 F_c");
    tap_close(sand_jkr_force(&p, ab), -5.0 / 9.0 * Fc, 1e-13, "force at break is -5/9 F_c");
    /* The minimum of F(x) = 4 Fc (x^3 - x^1.5) is at x^1.5 = 1/2. */
    tap_close(sand_jkr_force(&p, p.a0 * pow(0.5, 2.0 / 3.0)), -Fc, 1e-13, "force minimum is -F_c (JKR pull-off)");
    tap_ok(fabs(sand_jkr_delta(&p, at)) < 1e-14 * p.delta0, "delta(a_touch) = 0");
    tap_close(sand_jkr_delta(&p, ab), -p.delta_c, 1e-13, "delta(a_break) = -delta_c");
    tap_close(sand_jkr_delta(&p, p.a0), p.delta0, 1e-13, "delta(a0) = delta0");
    tap_ok(fabs(sand_jkr_force(&p, p.a0)) < 1e-14 * Fc, "no force at equilibrium");
    tap_ok(fabs(sand_jkr_ddelta_da(&p, ab)) < 1e-13 * p.delta0 / p.a0, "d delta/da = 0 at break (the fold)");
    tap_close(sand_jkr_stiffness(&p, p.a0), p.k_n, 1e-13, "dF/d delta at a0 equals k_n");
    tap_close(sand_jkr_radius_load(&p, 0.0), p.a0, 1e-13, "zero load gives a0 (PD08 eq. 6 vs eq. 5)");
    tap_close(sand_jkr_force(&p, sand_jkr_radius_load(&p, 0.1)), 0.1, 1e-12, "load radius inverts F(a)");

    /* dU/da = F d delta/da by central differences (error ~ h^2). */
    {
        double worst = 0;
        for (double x = 0.35; x < 10; x *= 1.3) {
            double a = x * p.a0, h = 1e-5 * a;
            double dU = (sand_jkr_potential(&p, a + h) - sand_jkr_potential(&p, a - h)) / (2 * h);
            double want = sand_jkr_force(&p, a) * sand_jkr_ddelta_da(&p, a);
            double e = fabs(dU - want) / (Fc * p.delta0 / p.a0 * (1 + x * x * x * x));
            if (e > worst) worst = e;
        }
        tap_ok(worst < 1e-8, "dU/da = F d delta/da for a/a0 in [0.35, 10] (worst %.2g, tol 1e-8 from h^2)", worst);
    }
    tap_close(sand_jkr_contact_energy(&p, ab), p.E_hyst, 1e-10, "contact energy at break equals E_hyst");
    tap_ok(sand_jkr_contact_energy(&p, at) == 0.0, "contact energy is zero at touch");

    /* The inverse, for three grain sizes and two materials. */
    double ra[] = {0.01e-4, 0.6e-4, 100e-4};
    for (int k = 0; k < 3; k++) {
        sand_pair q;
        sand_pair_init(&q, k == 2 ? &ice : &si, ra[k], ra[k]);
        double ea, e = roundtrip_error(&q, &ea);
        tap_ok(e < 1e-12, "delta(a(delta)) round trip, r = %g um %s, -delta_c..1e3 delta0: worst %.2g (tol 1e-12)",
               ra[k] * 1e4, q.mat.name, e);
        tap_ok(ea < 1e-12, "a(delta(a)) round trip away from the fold, r = %g um: worst %.2g", ra[k] * 1e4, ea);
    }
    {
        double a;
        tap_ok(sand_jkr_radius(&p, -p.delta_c, &a) == SAND_OK && fabs(a - ab) < 1e-15 * p.a0,
               "a(-delta_c) is the break radius exactly");
        tap_ok(sand_jkr_radius(&p, -p.delta_c * (1 + 1e-12), &a) == SAND_EINVAL,
               "beyond pull-off is refused: %s", sand_errmsg());
        tap_ok(sand_jkr_radius(&p, NAN, &a) == SAND_EINVAL, "NaN overlap is refused");
        /* near the fold a - a_break ~ sqrt(delta + delta_c): check the slope */
        double e = 1e-10 * p.delta_c;
        sand_jkr_radius(&p, -p.delta_c + e, &a);
        /* delta + delta_c = (a0^2/R) s^2 6 y_c^2 to leading order, y = y_c + s,
         * x = y^2, so a - a_b = a0 2 y_c s. */
        double yc = pow(6.0, -1.0 / 3.0), s = sqrt(e * p.R / (p.a0 * p.a0) / (6 * yc * yc));
        /* next order: relative terms ~ s / y_c ~ 1e-5 */
        tap_close(a - ab, p.a0 * 2 * yc * s, 1e-4, "a - a_break ~ sqrt(delta + delta_c) at the fold");
    }
    return tap_done();
}
