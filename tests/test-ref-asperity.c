/* test-ref-asperity.c — the asperity loss at touch in the reference solver
 * (the one definition shared with the simulator: E_loss = min(E_asp(E_kin),
 * E_kin) at the first contact, PD08 eqs. 7-10) and its consequences. */
#include "config.h"
#include <math.h>
#include "sandref.h"
#include "tap.h"
#include "test-ref-indep.h"

int main(void)
{
    tap_plan(9);
    sand_material m;
    sand_material_preset("silica", &m);
    sand_pair p;
    sand_pair_init(&p, &m, 0.6e-4, SAND_FLAT);
    indep q;
    indep_init(&q, &p);
    double Eh = indep_E_hyst(&q);
    sandref_config c;
    sandref_config_init(&c, &p);
    c.rtol = 1e-10;
    c.yield = m.yield;
    c.h_asp = 2e-9;                        /* a few nm^3 per nm^2: partial loss */
    double v = 200.0;
    sandref_result r;
    int rc = sandref_collide(&c, v, &r);
    double E_kin = 0.5 * p.mu * v * v;     /* at touch: the flight is force-free */
    double E_asp = sand_asperity_energy(&p, c.h_asp, c.yield, E_kin);
    tap_ok(rc == 0 && E_asp < E_kin, "partial loss: E_asp(E_kin) = %.4g < E_kin = %.4g erg", E_asp, E_kin);
    tap_close(r.E_asp, E_asp, 1e-14, "energy dissipated at touch = E_asp(E_kin) (libsand, PD08 eqs. 7-10)");
    tap_close(r.events[0].v, v * sqrt(1.0 - E_asp / E_kin), 1e-14, "speed after touch scaled by sqrt(1 - E_loss/E_kin)");
    /* Rebound from the energy left: v_out^2 = 2 (E_kin - E_asp - E_hyst) / mu. */
    /* Tolerance: the energy drift bound (10 rtol per step, test-ref-energy)
     * on the energy left, dv/v = dE / (2 E_out). */
    double E_out = E_kin - E_asp - Eh;
    tap_close(r.v_out, sqrt(2.0 * E_out / p.mu), 5.0 * r.n_steps * c.rtol * E_kin / E_out,
              "rebound speed from the energy balance");
    tap_ok(fabs(r.E_err) <= 10.0 * r.n_steps * c.rtol * r.E_in, "balance with asperities closes within n_steps x 10 rtol (test-ref-energy) (%.3g)", r.E_err / r.E_in);

    /* All kinetic energy lost at touch: the grain sticks (it starts the
     * contact at rest at delta = 0, where F = -8/9 Fc pulls it in). */
    c.h_asp = 1e-5;
    rc = sandref_collide(&c, v, &r);
    tap_ok(rc == 0 && sand_asperity_energy(&p, c.h_asp, c.yield, E_kin) > E_kin,
           "large h_asp: E_asp(E_kin) > E_kin");
    tap_ok(r.outcome == SANDREF_STICK && r.E_asp == E_kin && r.events[0].v == 0,
           "a grain that loses all its kinetic energy sticks (E_asp = E_kin, v = 0 after touch)");
    tap_ok(r.delta_max > 0 && fabs(r.delta_turn) <= 1e-6 * p.delta_c,
           "it oscillates between delta = 0 and delta_max = %.4g cm (turn at %.3g cm)", r.delta_max, r.delta_turn);

    /* v_crit with asperities vs the energy balance E - min(E_asp(E), E) = E_hyst
     * (the test's own bisection). */
    c.h_asp = 2e-9;
    double lo = sqrt(2 * Eh / p.mu), hi = lo;
    for (;;) {
        double E = 0.5 * p.mu * hi * hi;
        if (E - fmin(E, sand_asperity_energy(&p, c.h_asp, c.yield, E)) > Eh) break;
        lo = hi;
        hi *= 2;
    }
    for (int i = 0; i < 100; i++) {
        double mid = 0.5 * (lo + hi), E = 0.5 * p.mu * mid * mid;
        if (E - fmin(E, sand_asperity_energy(&p, c.h_asp, c.yield, E)) > Eh) hi = mid; else lo = mid;
    }
    sandref_vcrit_result vr;
    rc = sandref_vcrit(&c, 1e-8, &vr);
    tap_close(vr.v_crit, 0.5 * (lo + hi), 1e-6, "v_crit with asperities vs the energy balance");
    return tap_done();
}
