/* vibrate.c — a pair released at rest from delta0 + A: the period from
 * successive maximum compressions and the decay of the vibration energy. */
#include "config.h"
#include <math.h>
#include <string.h>
#include "ode.h"

typedef struct vib_state {
    double V_eq;        /* V(delta0), the equilibrium contact energy */
    int n_turn;         /* turning points after the release */
    int n_max;          /* maximum compressions seen (the release counts if A > 0) */
    double t_max_first, t_max_last, t_max_second;
} vib_state;

static void emit(ref_ode *o, const vib_state *s, double t, const double y[REF_NEQ],
                 sandref_sample_fn fn, void *ctx)
{
    sandref_sample smp = {t, y[REF_DELTA], y[REF_V], 0.5 * o->mu * y[REF_V] * y[REF_V],
                          sandref_internal_ode_energy(o, y[REF_DELTA]) - s->V_eq, y[REF_D]};
    fn(ctx, &smp);
}

static void saw_max(vib_state *s, double t)
{
    if (s->n_max == 0) s->t_max_first = t;
    if (s->n_max == 1) s->t_max_second = t;
    s->t_max_last = t;
    s->n_max++;
}

int sandref_vibrate(const sandref_config *cfg, double A, int n_periods,
                    int samples_per_period, sandref_sample_fn fn, void *ctx,
                    sandref_vibration *res)
{
    memset(res, 0, sizeof *res);
    int rc = sandref_config_check(cfg);
    if (rc) return rc;
    const sand_pair *p = &cfg->pair;
    if (!(A != 0 && isfinite(A) && p->delta0 + A > -p->delta_c))
        return sand_error(SAND_EINVAL, "amplitude must be nonzero with delta0 + amplitude > -delta_c = %g cm (got %g)",
                          -p->delta_c, A);
    if (p->delta0 + A > SANDREF_COMPRESSION_MAX * p->R)
        return sand_error(SAND_EINVAL, "amplitude must keep delta0 + amplitude <= R/4 = %g cm, where the JKR "
                          "model holds (got %g cm)", SANDREF_COMPRESSION_MAX * p->R, p->delta0 + A);
    if (!(n_periods >= 1 && n_periods <= 10000000))
        return sand_error(SAND_EINVAL, "periods must lie in [1, 1e7] (got %d)", n_periods);
    if (fn && !(samples_per_period >= 1 && samples_per_period <= 100000))
        return sand_error(SAND_EINVAL, "samples per period must lie in [1, 1e5] (got %d)", samples_per_period);
    double T0 = 2.0 * M_PI * sqrt(p->mu / p->k_n);           /* small-amplitude period */
    res->period_small = T0;
    /* Automatic limit: ten times the small-amplitude time (large amplitudes
     * soften the contact and lengthen the period). */
    double t_max = cfg->t_max > 0 ? cfg->t_max : 10.0 * (n_periods + 1) * T0;
    ref_ode o;
    double y[REF_NEQ] = {p->delta0 + A, 0.0, 0.0};
    vib_state s = {0};
    {
        ref_curve c;
        if ((rc = sandref_internal_curve_init(&c, p))) return rc;
        s.V_eq = sandref_internal_curve_energy_y(&c, sandref_internal_curve_y(&c, p->delta0));
        double y_rel = sandref_internal_curve_y(&c, y[REF_DELTA]);
        res->E0 = sandref_internal_curve_energy_y(&c, y_rel) - s.V_eq;
    }
    /* Tolerance scales: the amplitude, its speed A omega, the energy E0;
     * the overlap is integrated about delta0, so that rtol refers to the
     * excursion, not to delta0. */
    double scale[REF_NEQ] = {fabs(A), fabs(A) * 2.0 * M_PI / T0, fabs(res->E0)};
    rc = sandref_internal_ode_init(&o, cfg, p->delta0, 0.0, y, scale, t_max);
    if (!rc) rc = sandref_internal_ode_restart(&o, 0.0, y, 1, REF_ROOTS_CONTACT, t_max);
    if (rc) goto done;
    if (A > 0) saw_max(&s, 0.0);                           /* released at a maximum */
    double t = 0.0, dt = fn ? T0 / samples_per_period : 0.0;
    long k = 0;
    if (fn) emit(&o, &s, 0.0, y, fn, ctx);
    for (;;) {
        double tout = fn ? (double)(k + 1) * dt : t_max;
        int root, dir;
        if (tout > t_max) tout = t_max;
        if ((rc = sandref_internal_ode_advance(&o, tout, &t, y, &root, &dir))) goto done;
        if (root == 2) {                                   /* the JKR limit */
            rc = sand_error(SAND_EINVAL, "amplitude %g cm: on the compression side the vibration passes "
                            "R/4 = %g cm, where the JKR model ends", A, o.delta_lim);
            goto done;
        }
        if (root == 1) {                                   /* pull-off */
            res->broken = 1;
            break;
        }
        if (root == 0) {
            s.n_turn++;
            if (dir < 0) saw_max(&s, t);
            if (s.n_turn == 2 * n_periods) break;
            continue;
        }
        if (t >= t_max) {
            rc = sand_error(SAND_ENOCONV, "reference: time limit %g s reached after %d of %d periods (raise --t-max)",
                            t_max, s.n_turn / 2, n_periods);
            goto done;
        }
        k++;
        if (fn) emit(&o, &s, t, y, fn, ctx);
    }
    if (fn) emit(&o, &s, t, y, fn, ctx);
    res->n_periods = s.n_turn / 2;
    res->t_end = t;
    res->E_end = 0.5 * o.mu * y[REF_V] * y[REF_V] + sandref_internal_ode_energy(&o, y[REF_DELTA]) - s.V_eq;
    res->E_damp = y[REF_D];
    res->fraction_left = res->E_end / res->E0;
    res->E_err = res->E0 - res->E_end - res->E_damp;
    if (s.n_max >= 2) {
        res->period = (s.t_max_last - s.t_max_first) / (s.n_max - 1);
        res->period_first = s.t_max_second - s.t_max_first;
    }
done:
    sandref_internal_ode_stats(&o, &res->n_steps, &res->n_rhs);
    sandref_internal_ode_free(&o);
    return rc;
}
