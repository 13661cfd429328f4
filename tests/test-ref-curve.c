/* test-ref-curve.c — the reference solver's own JKR curve against the
 * closed forms of PD08 eqs. 13 and 15 written in x = a/a0, and a GSL
 * quadrature of the work (test-ref-indep.h). */
#include "config.h"
#include <math.h>
#include "sandref.h"
#include "tap.h"
#include "test-ref-indep.h"

int main(void)
{
    tap_plan(15);
    sand_material m;
    sand_material_preset("silica", &m);
    sand_pair p;
    sand_pair_init(&p, &m, 0.6e-4, 0.6e-4);
    indep q;
    indep_init(&q, &p);

    /* Round trip over the stable branch, x from just above pull-off to
     * 1e3 delta0-like compressions: a(delta(x)) = a0 x. The inversion is
     * conditioned by d delta/dx, which vanishes at pull-off: the tolerance
     * 1e-12 holds away from it; at x_break (1 + 1e-6) the sensitivity
     * |d ln a / d ln delta| ~ 1e3 sets 1e-12 x 1e3 = 1e-9 (see below). */
    double xs[] = {1.0001, 0.5, q.x_touch, 1.0, 1.5, 10.0, 100.0, 1e3};
    double worst = 0;
    for (size_t i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        double x = xs[i] < q.x_break ? q.x_break * xs[i] : xs[i];
        double a = sandref_curve_radius(&p, indep_delta(&q, x));
        worst = fmax(worst, fabs(a / (p.a0 * x) - 1));
    }
    tap_ok(worst <= 1e-12, "a(delta(x)) = a0 x over x in [%.3f, 1e3]: worst rel. err %.3g <= 1e-12",
           q.x_break * 1.0001, worst);
    double xb = q.x_break * (1 + 1e-6);
    double ab = sandref_curve_radius(&p, indep_delta(&q, xb));
    tap_close(ab, p.a0 * xb, 1e-9, "a at x_break (1 + 1e-6), near pull-off");
    double d_c = -indep_delta(&q, q.x_break);
    tap_close(d_c, p.delta_c, 1e-14, "the curve's pull-off overlap is the pair's delta_c");
    tap_close(sandref_curve_radius(&p, -p.delta_c), p.a0 * q.x_break, 1e-7,
              "a(-delta_c) = a_break (sqrt sensitivity: rounding of delta_c 1e-16 -> 1e-8)");
    tap_ok(isnan(sandref_curve_radius(&p, -1.0001 * p.delta_c)),
           "no radius beyond pull-off (delta < -delta_c)");

    /* Forces at the marked points (PD08 sect. 2; DT97). */
    tap_close(sandref_curve_force(&p, 0.0), -8.0 / 9.0 * p.Fc, 1e-13, "F at touch = -8/9 Fc");
    tap_close(sandref_curve_force(&p, -p.delta_c), -5.0 / 9.0 * p.Fc, 1e-7,
              "F at pull-off = -5/9 Fc (sqrt sensitivity as above)");
    tap_ok(fabs(sandref_curve_force(&p, p.delta0)) <= 1e-13 * p.Fc, "F(delta0) = 0 (equilibrium)");
    double xmin = pow(0.5, 2.0 / 3.0);        /* dF/dx = 0: x^(3/2) = 1/2 */
    tap_close(sandref_curve_force(&p, indep_delta(&q, xmin)), -p.Fc, 1e-13, "F minimum = -Fc");
    double x3 = 3.0;
    tap_close(sandref_curve_force(&p, indep_delta(&q, x3)), indep_force(&q, x3), 1e-13,
              "F(delta(x = 3)) against eq. 13");

    /* Energies against the quadrature of F d delta. */
    double Eh = indep_E_hyst(&q);
    tap_close(sandref_curve_energy(&p, -p.delta_c), Eh, 1e-9,
              "V(-delta_c) = E_hyst by quadrature (sqrt sensitivity of a at delta_c)");
    tap_close(sandref_curve_energy(&p, indep_delta(&q, q.x_break * 1.01)),
              indep_energy(&q, q.x_break * 1.01), 1e-12, "V near pull-off (x = 1.01 x_break)");
    tap_ok(fabs(sandref_curve_energy(&p, 0.0)) <= 1e-14 * Eh, "V(0) = 0: zero when the contact forms");
    tap_close(sandref_curve_energy(&p, p.delta0), indep_energy(&q, 1.0), 1e-12, "V(delta0) by quadrature");
    tap_close(sandref_curve_energy(&p, indep_delta(&q, 30.0)), indep_energy(&q, 30.0), 1e-12,
              "V at x = 30 by quadrature");
    tap_diag("E_hyst = %.12g erg by quadrature; libsand %.12g", Eh, p.E_hyst);
    return tap_done();
}
