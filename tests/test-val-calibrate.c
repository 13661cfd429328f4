/* test-val-calibrate.c — the asperity calibration (validation/calib.c) in a
 * closed loop: measurements synthesised from a known h_asp with an energy
 * balance written out here (JKR 1971 closed forms, PD08 eqs. 7-10), then
 * fitted back. Nothing here calls src/ to produce an expectation. */
#include "config.h"
#include <math.h>
#include <stdint.h>
#include <string.h>
#include "calib.h"
#include "tap.h"

/* Silica, PD08 table 1 (the preset the CSV names). */
static const double E_Y = 5.4e11, NU = 0.17, GAMMA = 25.0, RHO = 2.65;
static const double YIELD = 1.04e9;      /* 104 MPa in dyn/cm^2 (PD08 sect. 2.2) */

struct model { double R, mu, Es, a0, delta0, Fc, E_hyst; };

static struct model model_of(double r, int flat)
{
    struct model q;
    double m = 4.0 / 3.0 * M_PI * r * r * r * RHO;
    q.R = flat ? r : r / 2;                        /* 1/R = 1/r1 + 1/r2 */
    q.mu = flat ? m : m / 2;                       /* flat: infinite mass */
    q.Es = E_Y / (2 * (1 - NU * NU));              /* PD08 after eq. 3, same material */
    q.a0 = cbrt(9 * M_PI * GAMMA * q.R * q.R / q.Es); /* PD08 eq. 5 */
    q.delta0 = q.a0 * q.a0 / (3 * q.R);            /* DT97: delta(a0) */
    q.Fc = 3 * M_PI * GAMMA * q.R;                 /* JKR pull-off force */
    /* With x = a/a0 (JKR 1971 in DT97's units): delta = delta0 (3x^2 - 2x^1/2),
     * F = Fc (4x^3 - 4x^3/2). Touch (delta = 0): x^3/2 = 2/3; break
     * (d delta/dx = 0, delta = -delta_c): x^3/2 = 1/6. The work the grains
     * lose from touch to break, -int F d delta = Fc delta0 int (28 x^5/2 -
     * 4x - 24 x^4) dx, antiderivative G = 8 x^7/2 - 2 x^2 - 24/5 x^5. */
    double xt = pow(2.0 / 3.0, 2.0 / 3.0), xb = pow(1.0 / 6.0, 2.0 / 3.0);
#define G(x) (8 * pow(x, 3.5) - 2 * (x) * (x) - 4.8 * pow(x, 5))
    q.E_hyst = q.Fc * q.delta0 * (G(xt) - G(xb));
#undef G
    return q;
}

/* PD08 eqs. 7-10: E_asp = Y h pi a_max^2, a_max from eq. 8 at F_eq (eq. 9). */
static double e_asp(const struct model *q, double h, double E)
{
    double F = pow(2.5, 0.6) * pow(E, 0.6) * pow(q->R, 0.2) * pow(q->Es, 0.4); /* eq. 9 */
    double g = 6 * M_PI * GAMMA * q->R;
    double a = cbrt(3 * q->R / (4 * q->Es) * (F + g + sqrt(g * g + 2 * g * F))); /* eq. 8 */
    return YIELD * h * M_PI * a * a;               /* eqs. 7, 10 */
}

/* Energy balance (common rules): sticks while E - min(E_asp, E) <= E_hyst.
 * Plain bisection on v, to the last bits. */
static double vcrit_indep(double r, int flat, double h)
{
    struct model q = model_of(r, flat);
#define EXCESS(v) (0.5 * q.mu * (v) * (v) - fmin(e_asp(&q, h, 0.5 * q.mu * (v) * (v)), \
                   0.5 * q.mu * (v) * (v)) - q.E_hyst)
    double lo = 0, hi = 1.0;
    while (EXCESS(hi) <= 0) { lo = hi; hi *= 2; }
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; i++) {
        double mid = 0.5 * (lo + hi);
        if (EXCESS(mid) <= 0) lo = mid; else hi = mid;
    }
#undef EXCESS
    return 0.5 * (lo + hi);
}

static calib_point point(double r_um, int flat, double v, double sigma)
{
    calib_point p;
    memset(&p, 0, sizeof p);
    p.r = r_um * 1e-4;
    p.flat = flat;
    p.v = v;
    p.sigma = sigma;
    strcpy(p.material, "silica");
    strcpy(p.source, "synthetic");
    return p;
}

/* xorshift64* and Box-Muller: reproducible Gaussian noise. */
static uint64_t rng = 0x9e3779b97f4a7c15ULL;
static double uniform(void)
{
    rng ^= rng >> 12; rng ^= rng << 25; rng ^= rng >> 27;
    return ((rng * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}
static double gauss(void)
{
    double u = uniform(), v = uniform();
    return sqrt(-2 * log(u > 0 ? u : 1e-300)) * cos(2 * M_PI * v);
}

#define NP 5
static const double R_UM[NP] = {0.25, 0.4, 0.6, 1.0, 0.6};
static const int FLAT[NP] = {1, 1, 1, 1, 0};
static const double REL_SIGMA = 0.02;        /* 2 % error bars */

int main(void)
{
    const double h_true = 3.3e-7;            /* near the Poppe et al. fit [cm] */
    calib_point pts[NP];
    double v_true[NP], g[NP], sum_g2 = 0;
    for (int i = 0; i < NP; i++) {
        v_true[i] = vcrit_indep(R_UM[i] * 1e-4, FLAT[i], h_true);
        pts[i] = point(R_UM[i], FLAT[i], v_true[i], REL_SIGMA * v_true[i]);
        /* dv/dh / sigma by central differences of the independent model
         * (step 1e-4 h: truncation ~1e-8 relative) */
        double e = 1e-4;
        g[i] = (vcrit_indep(pts[i].r, FLAT[i], h_true * (1 + e)) -
                vcrit_indep(pts[i].r, FLAT[i], h_true * (1 - e))) / (2 * e * h_true) / pts[i].sigma;
        sum_g2 += g[i] * g[i];
    }

    /* 1. The model itself against the energy balance written out here; the
     * library's E_hyst is a GK21 quadrature to 1e-13 and its root finds go
     * to 1e-14: 1e-10 relative leaves room for both. */
    double worst = 0;
    for (int i = 0; i < NP; i++) {
        double v;
        if (calib_vcrit(&pts[i], YIELD, h_true, &v)) { worst = INFINITY; break; }
        worst = fmax(worst, fabs(v / v_true[i] - 1));
    }
    tap_ok(worst < 1e-10, "calib_vcrit = independent energy balance at h = %g cm, %d points "
           "(worst rel. err %.2g, tol 1e-10)", h_true, NP, worst);
    double v0, v0_indep = vcrit_indep(0.6e-4, 1, 0);
    calib_point p06 = point(0.6, 1, 1, 1);
    calib_vcrit(&p06, YIELD, 0, &v0);
    tap_close(v0, v0_indep, 1e-10, "pure-JKR v_crit, 0.6 um on a flat (sqrt(2 E_hyst/mu))");

    /* 2. Single-target root find: the h that reproduces each v. Tolerance:
     * the root find stops at 1e-14 in ln h; the model's own 1e-10 (above)
     * divided by d ln v / d ln h (>= 0.5 here) gives 2e-10 in h. */
    worst = 0;
    double worst_v = 0;
    for (int i = 0; i < NP; i++) {
        double h, v;
        if (calib_root(&pts[i], YIELD, &h)) { worst = INFINITY; tap_diag("%s", sand_errmsg()); break; }
        worst = fmax(worst, fabs(h / h_true - 1));
        calib_vcrit(&pts[i], YIELD, h, &v);
        worst_v = fmax(worst_v, fabs(v / pts[i].v - 1));
    }
    tap_ok(worst < 1e-9, "calib_root recovers h_true for each exact point (worst rel. err %.2g, tol 1e-9)", worst);
    tap_ok(worst_v < 1e-12, "the root's h reproduces the target v_crit (worst rel. err %.2g, tol 1e-12: "
           "the root find's 1e-14 in ln h)", worst_v);
    {
        calib_point low = point(0.6, 1, 0.5 * v0_indep, 1);
        double h;
        tap_ok(calib_root(&low, YIELD, &h) == SAND_EINVAL && strstr(sand_errmsg(), "below the pure-JKR"),
               "a target below the pure-JKR v_crit is refused: %s", sand_errmsg());
    }

    /* 3. Exact data: the fit returns h_true, chi^2 ~ 0, and sigma_h equals
     * 1/sqrt(sum g_i^2) of the linearised problem (g_i = dv_i/dh / sigma_i).
     * Fit tolerances 1e-12 (xtol, gtol); chi^2 then ~ (1e-10/0.02)^2 from the
     * model noise: 1e-12 is generous. sigma_h: GSL's forward-difference
     * Jacobian (step 1.5e-8 in ln h) against the central differences above,
     * each good to ~1e-6: tol 1e-4. */
    calib_fit fit;
    int rc = calib_fit_lsq(pts, NP, YIELD, &fit);
    tap_ok(rc == SAND_OK, "fit of exact data converges (%d iterations) %s", fit.iterations, rc ? sand_errmsg() : "");
    tap_close(fit.h, h_true, 1e-9, "fitted h on exact data");
    tap_ok(fit.chi2 < 1e-12 && fit.dof == NP - 1, "chi^2 of exact data %.3g < 1e-12, dof %d = %d",
           fit.chi2, fit.dof, NP - 1);
    double sigma_lin = 1 / sqrt(sum_g2);
    tap_close(fit.sigma_h, sigma_lin, 1e-4, "sigma_h = 1/sqrt(sum (dv/dh/sigma)^2)");
    tap_ok(fabs(fit.h - h_true) < fit.sigma_h, "exact data: |h - h_true| = %.3g < sigma_h = %.3g",
           fabs(fit.h - h_true), fit.sigma_h);

    /* 3b. One point: the fit is the root, sigma_h = sigma / |dv/dh| (same
     * tolerances as above). The fit starts at that root, where no step
     * lowers chi^2: it once failed here ("exceeded max number of iterations")
     * or gave sigma_h = 0. */
    rc = calib_fit_lsq(&pts[2], 1, YIELD, &fit);
    tap_ok(rc == SAND_OK && fit.dof == 0, "one-point fit converges, dof %d %s", fit.dof, rc ? sand_errmsg() : "");
    tap_close(fit.h, h_true, 1e-9, "one-point fit: h = the root");
    tap_close(fit.sigma_h, 1 / fabs(g[2]), 1e-4, "one-point fit: sigma_h = sigma / |dv/dh|");

    /* 4. Data moved by k_i sigma_i: linear least squares predicts
     * h - h_true = sum g k / sum g^2 and chi^2 = sum k^2 - (sum g k)^2 / sum g^2.
     * The fit must satisfy its own normal equation exactly, and the chi^2
     * reported must be the sum of squares of the residuals at that h
     * (independent model, 1e-8); the linear prediction holds to the
     * model's curvature, O(|h - h_true| / h): tolerance 3 |dh|/h. */
    static const double k[NP] = {1.0, -0.5, 0.7, -1.2, 0.4};
    calib_point pp[NP];
    double sgk = 0, sk2 = 0;
    for (int i = 0; i < NP; i++) {
        pp[i] = pts[i];
        pp[i].v += k[i] * pts[i].sigma;
        sgk += g[i] * k[i];
        sk2 += k[i] * k[i];
    }
    double dh_lin = sgk / sum_g2 * 1.0, chi2_lin = sk2 - sgk * sgk / sum_g2;
    rc = calib_fit_lsq(pp, NP, YIELD, &fit);
    double chi2_here = 0, grad = 0, e = 1e-4;
    for (int i = 0; i < NP; i++) {
        double v = vcrit_indep(pp[i].r, FLAT[i], fit.h);
        double ri = (v - pp[i].v) / pp[i].sigma;
        double gi = (vcrit_indep(pp[i].r, FLAT[i], fit.h * (1 + e)) -
                     vcrit_indep(pp[i].r, FLAT[i], fit.h * (1 - e))) / (2 * e * fit.h) / pp[i].sigma;
        chi2_here += ri * ri;
        grad += ri * gi;
    }
    double rel = fabs(dh_lin) / h_true;
    tap_ok(rc == SAND_OK, "fit of perturbed data converges");
    tap_close(fit.chi2, chi2_here, 1e-8, "reported chi^2 = sum of squared residuals at the fitted h");
    tap_ok(fabs(grad) * fit.sigma_h < 1e-6, "normal equation at the fitted h: sum r g = %.3g "
           "(x sigma_h: %.2g < 1e-6)", grad, fabs(grad) * fit.sigma_h);
    tap_close(fit.h - h_true, dh_lin, 3 * rel, "h shift vs linear least squares");
    tap_close(fit.chi2, chi2_lin, 3 * rel, "chi^2 vs linear least squares");

    /* 5. Gaussian noise, M fits: <chi^2> = dof, the pulls (h - h_true)/sigma_h
     * have mean 0 and variance 1. Tolerances: 4 standard errors of the
     * estimates (sqrt(2 dof / M), 1/sqrt(M), sqrt(2/M)). */
    enum { M = 200 };
    double s_chi2 = 0, s_pull = 0, s_pull2 = 0;
    int fails = 0;
    for (int m = 0; m < M; m++) {
        for (int i = 0; i < NP; i++) {
            pp[i] = pts[i];
            pp[i].v += gauss() * pts[i].sigma;
        }
        if (calib_fit_lsq(pp, NP, YIELD, &fit)) { fails++; continue; }
        double pull = (fit.h - h_true) / fit.sigma_h;
        s_chi2 += fit.chi2;
        s_pull += pull;
        s_pull2 += pull * pull;
    }
    int Mok = M - fails;
    double mchi2 = s_chi2 / Mok, mpull = s_pull / Mok, vpull = s_pull2 / Mok - mpull * mpull;
    tap_ok(fails == 0, "%d noisy fits, %d failed", M, fails);
    tap_ok(fabs(mchi2 - (NP - 1)) < 4 * sqrt(2.0 * (NP - 1) / M), "mean chi^2 %.3f = dof %d within %.3f",
           mchi2, NP - 1, 4 * sqrt(2.0 * (NP - 1) / M));
    tap_ok(fabs(mpull) < 4 / sqrt(M), "mean pull %.3f = 0 within %.3f", mpull, 4 / sqrt(M));
    tap_ok(fabs(vpull - 1) < 4 * sqrt(2.0 / M), "pull variance %.3f = 1 within %.3f (sigma_h is honest)",
           vpull, 4 * sqrt(2.0 / M));

    /* 6. PD08 eq. 10 with hemispheres: h = (2/3) pi r^3 N, f = pi r^2 N. */
    tap_close(calib_area_fraction(2e-9, 1e-7), 1.5 * 2e-9 / 1e-7, 1e-15, "area fraction f = 3h/(2 r_asp)");
    return tap_done();
}
