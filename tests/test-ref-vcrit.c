/* test-ref-vcrit.c — the critical sticking velocity of the reference solver
 * (bisection on the outcome) against the energy balance mu v^2/2 = E_hyst
 * with E_hyst from an independent quadrature of the JKR curve
 * (test-ref-indep.h); its R^(-5/6) scaling; the effect of the damping. */
#include "config.h"
#include <math.h>
#include "sandref.h"
#include "tap.h"
#include "test-ref-indep.h"

static double ref_vcrit(const sand_pair *p, double damp_c, double h_asp)
{
    sandref_config c;
    sandref_config_init(&c, p);
    c.rtol = 1e-10;
    c.damp_c = damp_c;
    c.h_asp = h_asp;
    c.yield = p->mat.yield;
    sandref_vcrit_result r;
    if (sandref_vcrit(&c, 1e-8, &r)) return NAN;
    return r.v_crit;
}

int main(void)
{
    tap_plan(11);
    const double radii[2] = {0.6e-4, 0.25e-4};
    double v_eq[2];
    for (int i = 0; i < 2; i++)
        for (int flat = 0; flat < 2; flat++) {
            sand_pair p = pair_of(radii[i], flat ? SAND_FLAT : radii[i]);
            indep q;
            indep_init(&q, &p);
            double v_bal = sqrt(2.0 * indep_E_hyst(&q) / p.mu);   /* mu v^2 / 2 = E_hyst */
            double v = ref_vcrit(&p, 0, 0);
            /* 1e-6: the tolerance; bisection to 1e-8 at rtol 1e-10. */
            tap_close(v, v_bal, 1e-6, flat ? "v_crit grain on flat vs energy balance"
                                           : "v_crit equal grains vs energy balance");
            tap_diag("r = %.2f um %s: v_crit = %.9g cm/s = %.4g m/s; PD08 eq. 3 as printed %.4g m/s "
                     "(ratio %.4f); the paper quotes 0.18 m/s for 0.6 um on a flat",
                     radii[i] * 1e4, flat ? "on flat" : "equal", v, v / 100, p.v_crit_eq3 / 100,
                     v / p.v_crit_eq3);
            if (!flat) v_eq[i] = v;
        }
    /* v_crit ~ R^(-5/6) at fixed material (exact for the pure JKR balance:
     * E_hyst ~ F_c delta_c ~ gamma^(5/3) R^(4/3) / E*^(2/3), mu ~ R^3). */
    double R6 = 0.3e-4, R25 = 0.125e-4;
    tap_close(v_eq[1] / v_eq[0], pow(R25 / R6, -5.0 / 6.0), 1e-6, "v_crit(0.25)/v_crit(0.6) = (R ratio)^(-5/6)");
    sand_pair p3 = pair_of(3e-4, 3e-4);
    tap_close(ref_vcrit(&p3, 0, 0) / v_eq[0], pow(1.5e-4 / R6, -5.0 / 6.0), 1e-6, "v_crit(3)/v_crit(0.6) = (R ratio)^(-5/6)");

    /* Damping "95 % in 100 periods" (PD08 sect. 2.3). To first order in c
     * the damping removes I = c int v^2 dt along the undamped critical path
     * (touch -> max -> pull-off), so v_d^2 = v_c^2 + 2 I / mu; the next order
     * is (I/E_hyst)^2 relative in energy, half of that in speed. */
    sand_pair p = pair_of(0.6e-4, 0.6e-4);
    double c = sand_pair_damping(&p, 0.95, 100);
    indep q;
    indep_init(&q, &p);
    double Eh = indep_E_hyst(&q);
    indep_x_max(&q, Eh);
    double I = c * (indep_path(&q, q.x_touch, 1) + indep_path(&q, q.x_break, 1));
    double v_pred = sqrt(v_eq[0] * v_eq[0] + 2.0 * I / p.mu);
    double v_d = ref_vcrit(&p, c, 0);
    double tol = 0.5 * (I / Eh) * (I / Eh);
    tap_close(v_d, v_pred, tol, "damped v_crit vs first-order perturbation (tol (I/E)^2/2)");
    double change = v_d / v_eq[0] - 1;
    tap_diag("pure JKR, 0.6 um equal grains: damping (95%% in 100 periods) raises v_crit by %.3f %% "
             "(I/E_hyst = %.4f): MORE than the 1 %% PD08 sect. 2.3 implies", 100 * change, I / Eh);
    tap_ok(change > 0, "damping raises v_crit (it removes energy before pull-off)");

    /* With the asperities calibrated to v_crit = 1.2 m/s for 0.6 um on a flat
     * (Poppe et al. 2000; E_asp is linear in h_asp, so h_asp follows in
     * closed form from E_in - E_asp(E_in) = E_hyst), the damping changes
     * v_crit by less than 1 % (PD08 sect. 2.3). */
    sand_pair pf = pair_of(0.6e-4, SAND_FLAT);
    indep qf;
    indep_init(&qf, &pf);
    double E_in = 0.5 * pf.mu * 120.0 * 120.0;
    double h = (E_in - indep_E_hyst(&qf)) / sand_asperity_energy(&pf, 1.0, pf.mat.yield, E_in);
    double va = ref_vcrit(&pf, 0, h);
    double vad = ref_vcrit(&pf, sand_pair_damping(&pf, 0.95, 100), h);
    tap_close(va, 120.0, 1e-6, "calibrated asperities: v_crit = 1.2 m/s on a flat");
    tap_ok(fabs(vad / va - 1) < 0.01, "with asperities the damping changes v_crit by %.3g %% < 1 %%",
           100 * (vad / va - 1));
    tap_diag("calibrated h_asp = %.4g cm (%.3g %% area for 1 nm hemispheres)", h,
             100 * sand_asperity_area_fraction(h, 1e-7));
    /* The same first-order check for the grain on a flat (pure JKR). */
    double cf = sand_pair_damping(&pf, 0.95, 100);
    double Ehf = indep_E_hyst(&qf), vcf = sqrt(2.0 * Ehf / pf.mu);
    indep_x_max(&qf, Ehf);
    double If = cf * (indep_path(&qf, qf.x_touch, 1) + indep_path(&qf, qf.x_break, 1));
    double vfd = ref_vcrit(&pf, cf, 0);
    tap_close(vfd, sqrt(vcf * vcf + 2.0 * If / pf.mu), 0.5 * (If / Ehf) * (If / Ehf),
              "flat: damped v_crit vs first-order perturbation (tol (I/E)^2/2)");
    tap_diag("pure JKR, 0.6 um on a flat: damping raises v_crit by %.3f %%", 100 * (vfd / vcf - 1));
    return tap_done();
}
