/* test-plastic.c — the asperity model of PD08 sect. 2.2 (eqs. 4-10). */
#include "config.h"
#include <math.h>
#include "sand.h"
#include "tap.h"

int main(void)
{
    sand_material si;
    sand_material_preset("silica", &si);
    sand_pair p;
    double r = 0.6e-4;
    sand_pair_init(&p, &si, r, SAND_FLAT);   /* PD08's case: a grain on a flat */

    /* PD08: F = d(mv)/dt with dt ~ 1e-9 s at v = 1 m/s. */
    double m = 4.0 / 3.0 * M_PI * r * r * r * si.rho, F = m * 100.0 / 1e-9;
    double a = sand_jkr_radius_load(&p, F);
    double c = 6 * M_PI * 25.0 * r;
    tap_close(a, cbrt(3 * r / (4 * p.Estar) * (F + c + sqrt(c * c + 12 * M_PI * 25.0 * r * F))), 1e-13,
              "contact radius under load (PD08 eq. 6) written out");
    double x = a / p.a0, p0 = p.Fc / (M_PI * p.a0 * p.a0);
    double pc = sand_jkr_pressure(&p, a, 0.0);
    tap_close(pc, 6 * p0 * x - 2 * p0 / sqrt(x), 1e-13, "central pressure (PD08 eq. 4 at r = 0)");
    /* PD08: "of the order of 1 GPa" (1e10 dyn/cm^2): within a factor 2. */
    tap_ok(pc > 0.5e10 && pc < 2e10, "central pressure at 1 m/s is ~1 GPa: %.3f GPa", pc / 1e10);
    /* Where the pressure falls to the yield strength: PD08 quotes r/a < 0.914. */
    double lo = 0, hi = a * (1 - 1e-12);
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        if (sand_jkr_pressure(&p, a, mid) > si.yield) lo = mid; else hi = mid;
    }
    /* PD08 quotes 0.914: three digits, truncated. */
    tap_ok(lo / a >= 0.914 && lo / a < 0.915, "yield reached at r/a = 0.914 (PD08): %.5f", lo / a);
    tap_close((lo / a) * (lo / a), 0.83, 0.01, "83 %% of the contact area above the yield strength (PD08)");

    /* Eqs. 9, 8, 7, 10 written out. */
    double E = 0.5 * p.mu * 100.0 * 100.0;
    double Feq = pow(2.5, 0.6) * pow(E, 0.6) * pow(r, 0.2) * pow(p.Estar, 0.4);
    tap_close(sand_asperity_force(&p, E), Feq, 1e-13, "equivalent impact force (PD08 eq. 9)");
    double amax = cbrt(3 * r / (4 * p.Estar) * (Feq + c + sqrt(c * c + 12 * M_PI * 25.0 * r * Feq)));
    tap_close(sand_asperity_radius(&p, E), amax, 1e-13, "maximum contact radius (PD08 eq. 8)");
    double h = 1e-9;
    tap_close(sand_asperity_energy(&p, h, si.yield, E), si.yield * h * M_PI * amax * amax, 1e-13,
              "E_asp = Y h pi a_max^2 (PD08 eqs. 7, 10)");
    tap_close(sand_asperity_area_fraction(2.0 / 3.0 * 1e-7 * 0.02, 1e-7), 0.02, 1e-14,
              "1 nm hemispheres over 2 %% of the area: h = (2/3) r f");

    /* The critical velocity with asperities satisfies the energy balance. */
    double v;
    sand_pair_vcrit_asperity(&p, 0.0, si.yield, &v);
    tap_close(v, p.v_crit, 1e-10, "no asperities: v_crit is the pure JKR value");
    sand_pair_vcrit_asperity(&p, h, si.yield, &v);
    double Ev = 0.5 * p.mu * v * v, Fv = pow(2.5, 0.6) * pow(Ev, 0.6) * pow(r, 0.2) * pow(p.Estar, 0.4);
    double av = cbrt(3 * r / (4 * p.Estar) * (Fv + c + sqrt(c * c + 12 * M_PI * 25.0 * r * Fv)));
    tap_close(Ev - si.yield * h * M_PI * av * av, p.E_hyst, 1e-9,
              "at v_crit(h) the energy left after the asperities is E_hyst");
    tap_diag("h_asp = 1e-9 cm: v_crit = %.3f m/s on a flat (0.6 um silica)", v / 100);
    return tap_done();
}
