/* test-ref-energy.c — energy conservation of the reference solver without
 * damping or asperities, at rtol 1e-10, and its tolerance proportionality.
 *
 * Tolerance: CVODE's error test keeps the RMS of the weighted local error
 * over the 3 components below 1, so each component errs by up to sqrt(3)
 * (rtol |y_i| + atol_i) per step; the energy amplifies a relative error of
 * v by 2 (kinetic) and one of delta by F delta / V <= 5/2 (Hertz-like
 * branch). The errors of successive steps add: the drift is bounded by
 * about sqrt(3) x 2 x 5/2 ~ 10 rtol per step, n_steps x 10 rtol, with
 * n_steps reported by the run. */
#include "config.h"
#include <math.h>
#include "sandref.h"
#include "tap.h"
#include "test-ref-indep.h"

int main(void)
{
    tap_plan(12);
    sand_pair p = pair_of(0.6e-4, 0.6e-4);
    sandref_config c;
    sandref_config_init(&c, &p);
    c.rtol = 1e-10;
    double f[] = {0.5, 0.999, 2.0, 100.0};
    for (int i = 0; i < 4; i++) {
        sandref_result r;
        int rc = sandref_collide(&c, f[i] * p.v_crit, &r);
        double drift = fabs(r.E_err) / r.E_in, bound = 10.0 * r.n_steps * c.rtol;
        tap_ok(rc == 0 && drift <= bound,
               "collision at %g v_crit (%s): energy drift %.3g <= %.3g (%ld steps x 10 rtol)",
               f[i], r.outcome == SANDREF_BOUNCE ? "bounce" : "stick", drift, bound, r.n_steps);
    }
    /* Grain on a flat. */
    sand_pair pf = pair_of(0.6e-4, SAND_FLAT);
    sandref_config cf;
    sandref_config_init(&cf, &pf);
    sandref_result rf;
    int rc = sandref_collide(&cf, 3.0 * pf.v_crit, &rf);
    tap_ok(rc == 0 && fabs(rf.E_err) / rf.E_in <= 10.0 * rf.n_steps * cf.rtol,
           "grain on a flat at 3 v_crit: drift %.3g (%ld steps)", fabs(rf.E_err) / rf.E_in, rf.n_steps);

    /* Tolerance proportionality: 100x tighter -> at least 10x smaller drift. */
    sandref_result r10, r12;
    c.rtol = 1e-10;
    sandref_collide(&c, 2.0 * p.v_crit, &r10);
    c.rtol = 1e-12;
    sandref_collide(&c, 2.0 * p.v_crit, &r12);
    double d10 = fabs(r10.E_err) / r10.E_in, d12 = fabs(r12.E_err) / r12.E_in;
    tap_ok(d12 <= 0.1 * d10 || d12 <= 1e-13,
           "drift at rtol 1e-12 (%.3g) <= drift at 1e-10 (%.3g) / 10", d12, d10);
    tap_diag("measured energy drift per collision at 2 v_crit: %.3g (rtol 1e-10), %.3g (rtol 1e-12)", d10, d12);

    /* Undamped vibration, 100 periods at 1e-2 delta0. */
    c.rtol = 1e-10;
    sandref_vibration v;
    rc = sandref_vibrate(&c, 1e-2 * p.delta0, 100, 0, NULL, NULL, &v);
    double dv = fabs(v.E_err) / v.E0;
    tap_ok(rc == 0 && !v.broken && v.n_periods == 100, "100 undamped periods integrated");
    tap_ok(dv <= 10.0 * v.n_steps * c.rtol, "vibration energy drift over 100 periods %.3g <= %.3g (%ld steps x 10 rtol)",
           dv, 10.0 * v.n_steps * c.rtol, v.n_steps);
    tap_ok(fabs(v.fraction_left - 1.0) <= 10.0 * v.n_steps * c.rtol,
           "undamped: fraction left %.12g = 1", v.fraction_left);
    tap_diag("measured vibration drift at rtol 1e-10: %.3g over 100 periods (%.3g per period)", dv, dv / 100);

    /* Bookkeeping closes per channel: a bounce leaves E_hyst in the contact. */
    c.rtol = 1e-10;
    sandref_result rb;
    sandref_collide(&c, 2.0 * p.v_crit, &rb);
    tap_close(rb.E_break, p.E_hyst, 1e-9, "energy lost at pull-off = E_hyst (libsand quadrature)");
    tap_ok(rb.E_asp == 0 && rb.E_damp == 0 && rb.E_el == 0, "no asperity, damping or elastic energy left");
    sandref_result rs;
    sandref_collide(&c, 0.5 * p.v_crit, &rs);
    tap_ok(rs.outcome == SANDREF_STICK && fabs(rs.E_kin + rs.E_el - rs.E_in) <= 1e-7 * rs.E_in,
           "stuck at 0.5 v_crit: kinetic + elastic at the turning point = E_in (%.3g)",
           (rs.E_kin + rs.E_el) / rs.E_in - 1);
    return tap_done();
}
