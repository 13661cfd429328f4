/* plastic.c — energy dissipated by flattening surface asperities at the
 * first contact (PD08 sect. 2.2, after Tsai et al. 1990). */
#include "config.h"
#include <math.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include "sand.h"

double sand_asperity_force(const sand_pair *p, double E_kin)
{
    /* PD08 eq. 9 */
    return pow(2.5, 0.6) * pow(E_kin, 0.6) * pow(p->R, 0.2) * pow(p->Estar, 0.4);
}

double sand_asperity_radius(const sand_pair *p, double E_kin)
{
    return sand_jkr_radius_load(p, sand_asperity_force(p, E_kin)); /* PD08 eq. 8 */
}

double sand_asperity_energy(const sand_pair *p, double h_asp, double yield,
                            double E_kin)
{
    double a = sand_asperity_radius(p, E_kin);
    return yield * h_asp * M_PI * a * a;         /* PD08 eqs. 7, 10 */
}

double sand_asperity_area_fraction(double h_asp, double r_asp)
{
    return 1.5 * h_asp / r_asp;                  /* h = (2/3) pi r^3 N, f = pi r^2 N */
}

struct vcrit_param { const sand_pair *p; double h, yield; };

/* Energy left for the rebound, minus what the JKR cycle takes. */
static double rebound_excess(double v, void *arg)
{
    const struct vcrit_param *q = arg;
    double E = 0.5 * q->p->mu * v * v;
    double loss = fmin(E, sand_asperity_energy(q->p, q->h, q->yield, E));
    return E - loss - q->p->E_hyst;
}

/* E - E_asp(E) is convex (E_asp ~ E^(2/5) at large E) and negative at
 * E = 0, so rebound_excess has one root in v > 0. */
int sand_pair_vcrit_asperity(const sand_pair *p, double h_asp, double yield,
                             double *v)
{
    if (!(h_asp >= 0 && isfinite(h_asp)))
        return sand_error(SAND_EINVAL, "asperity volume per area h_asp must be >= 0 cm (got %g)", h_asp);
    if (h_asp > 0 && !(yield > 0 && isfinite(yield)))
        return sand_error(SAND_EINVAL, "yield strength must be > 0 dyn/cm^2 (got %g)", yield);
    struct vcrit_param q = {p, h_asp, yield};
    gsl_function f = {rebound_excess, &q};
    double lo = 0.0, hi = p->v_crit;
    while (rebound_excess(hi, &q) <= 0.0) {
        lo = hi;
        hi *= 2.0;
        if (hi > 1e12)
            return sand_error(SAND_ENOCONV, "no bouncing below 1e12 cm/s: h_asp too large");
    }
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    if (!s) return sand_error(SAND_ENOMEM, "out of memory for the root finder");
    /* GSL's default handler aborts; errors come back as return codes. */
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int status = gsl_root_fsolver_set(s, &f, lo, hi);
    if (status == GSL_SUCCESS) status = GSL_CONTINUE;
    for (int it = 0; it < 200 && status == GSL_CONTINUE; it++) {
        if ((status = gsl_root_fsolver_iterate(s)) != GSL_SUCCESS) break;
        lo = gsl_root_fsolver_x_lower(s);
        hi = gsl_root_fsolver_x_upper(s);
        status = gsl_root_test_interval(lo, hi, 0, 1e-14);
    }
    *v = gsl_root_fsolver_root(s);
    gsl_root_fsolver_free(s);
    gsl_set_error_handler(old);
    return status == GSL_SUCCESS && isfinite(*v) ? SAND_OK
        : sand_error(SAND_ENOCONV, "critical velocity root find did not converge (%s)",
                     gsl_strerror(status));
}
