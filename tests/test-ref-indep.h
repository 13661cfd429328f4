/* test-ref-indep.h — an independent JKR curve and quadratures for the
 * reference-solver tests. Written in x = a/a0 (PD08 eqs. 13 and 15), with
 * energies by GSL quadrature of F d delta (PD08 eq. 12), never the
 * reference's polynomial (eq. 16 in y = sqrt(x)) or its inversion. */
#ifndef TEST_REF_INDEP_H
#define TEST_REF_INDEP_H

#include <math.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_roots.h>
#include "sand.h"

#define IND_UNUSED __attribute__((unused))

typedef struct indep {
    double a0, R, Fc, mu, L;   /* L = a0^2 / R */
    double x_touch, x_break;
    double E0;                 /* for the speed along the path */
    double x_max;
} indep;

/* The silica pair of radii r1, r2 (r2 = SAND_FLAT for a flat). */
IND_UNUSED static sand_pair pair_of(double r1, double r2)
{
    sand_material m;
    sand_material_preset("silica", &m);
    sand_pair p;
    sand_pair_init(&p, &m, r1, r2);
    return p;
}

IND_UNUSED static void indep_init(indep *q, const sand_pair *p)
{
    q->a0 = p->a0; q->R = p->R; q->Fc = p->Fc; q->mu = p->mu;
    q->L = p->a0 * p->a0 / p->R;
    q->x_touch = pow(2.0 / 3.0, 2.0 / 3.0);   /* delta = 0 in eq. 15: x^(3/2) = 2/3 */
    q->x_break = pow(6.0, -2.0 / 3.0);        /* d delta/dx = 0: x^(3/2) = 1/6 */
    q->E0 = 0; q->x_max = 0;
}

IND_UNUSED static double indep_delta(const indep *q, double x)
{ return q->L * (x * x - 2.0 / 3.0 * sqrt(x)); }                  /* PD08 eq. 15 */
IND_UNUSED static double indep_ddelta(const indep *q, double x)
{ return q->L * (2.0 * x - 1.0 / (3.0 * sqrt(x))); }              /* d/dx of eq. 15 */
IND_UNUSED static double indep_force(const indep *q, double x)
{ return 4.0 * q->Fc * (x * x * x - x * sqrt(x)); }               /* PD08 eq. 13 */

IND_UNUSED static double indep_work_f(double x, void *arg)
{ const indep *q = arg; return indep_force(q, x) * indep_ddelta(q, x); }

/* int_{x1}^{x2} F d delta by adaptive Gauss-Kronrod (PD08 eq. 12). */
IND_UNUSED static double indep_work(const indep *q, double x1, double x2)
{
    static gsl_integration_workspace *w;
    if (!w) w = gsl_integration_workspace_alloc(1000);
    gsl_function f = {indep_work_f, (void *)q};
    double r, err;
    gsl_set_error_handler_off();
    gsl_integration_qag(&f, x1, x2, 0, 1e-13, 1000, GSL_INTEG_GAUSS41, w, &r, &err);
    return r;
}

/* Contact energy relative to touch, V(x) = int_{x_touch}^x F d delta. */
IND_UNUSED static double indep_energy(const indep *q, double x) { return indep_work(q, q->x_touch, x); }
/* The JKR hysteresis: V at pull-off. */
IND_UNUSED static double indep_E_hyst(const indep *q) { return indep_energy(q, q->x_break); }

IND_UNUSED static double indep_vmax_f(double x, void *arg)
{ const indep *q = arg; return indep_energy(q, x) - q->E0; }

/* Maximum compression for the energy E0 at touch: V(x_max) = E0, x > 1. */
IND_UNUSED static double indep_x_max(indep *q, double E0)
{
    q->E0 = E0;
    double lo = 1.0, hi = 2.0;
    while (indep_vmax_f(hi, q) < 0) { lo = hi; hi *= 2; }
    gsl_root_fsolver *s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_function f = {indep_vmax_f, q};
    gsl_root_fsolver_set(s, &f, lo, hi);
    for (int i = 0; i < 200; i++) {
        gsl_root_fsolver_iterate(s);
        if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s),
                                   0, 1e-15) == GSL_SUCCESS) break;
    }
    q->x_max = gsl_root_fsolver_root(s);
    gsl_root_fsolver_free(s);
    return q->x_max;
}

/* With x = x_max - tau^2: d delta/|v| dx = 2 tau delta'(x) / |v| d tau and
 * E0 - V(x) = int_x^{x_max} F d delta (no cancellation near x_max). The
 * power p selects the integrand |v|^p d delta (p = -1: time, p = +1: the
 * integral of v^2 dt). */
typedef struct { indep *q; double p; } path_arg;

IND_UNUSED static double indep_path_f(double tau, void *arg)
{
    const path_arg *pa = arg;
    indep *q = pa->q;
    double x = q->x_max - tau * tau;
    static gsl_integration_workspace *w;
    if (!w) w = gsl_integration_workspace_alloc(1000);
    gsl_function f = {indep_work_f, q};
    double dE, err;
    gsl_integration_qag(&f, x, q->x_max, 0, 1e-13, 1000, GSL_INTEG_GAUSS41, w, &dE, &err);
    double v = sqrt(2.0 * dE / q->mu);
    return 2.0 * tau * indep_ddelta(q, x) * pow(v, pa->p);
}

/* int |v|^p d delta from x_from to x_max (x_max set by indep_x_max). */
IND_UNUSED static double indep_path(indep *q, double x_from, double p)
{
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
    path_arg pa = {q, p};
    gsl_function f = {indep_path_f, &pa};
    double r, err;
    gsl_integration_qag(&f, 0.0, sqrt(q->x_max - x_from), 0, 1e-12, 1000, GSL_INTEG_GAUSS41, w, &r, &err);
    gsl_integration_workspace_free(w);
    return r;
}

#endif
