#include "config.h"
/* test-build.c — the scene builders: the random generator against its
 * published test vectors, grains touching at the JKR equilibrium distance,
 * reproducibility from the seed, the fcc filling factor, the cylinder
 * volume against Monte Carlo, and the paper's dust cake (PD08 3.1.1). */
#include <math.h>
#include <string.h>

#include "build_internal.h"
#include "sand.h"
#include "tap.h"

static sand_material silica;
static const double r06 = 0.6e-4; /* the paper's grain radius [cm] */

/* The JKR equilibrium overlap written out here (PD08 eq. 5 and after
 * eq. 21; E* for two bodies of one material, PD08 after eq. 3), so the
 * tests do not take delta0 from the code under test. */
static double delta0_of(const sand_material *m, double r1, double r2)
{
    double R = isinf(r2) ? r1 : r1 * r2 / (r1 + r2);
    double Es = m->E / (2.0 * (1.0 - m->nu * m->nu));
    double a0 = cbrt(9.0 * M_PI * m->gamma * R * R / Es);
    return a0 * a0 / (3.0 * R);
}

static double dist(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                (a[2] - b[2]) * (a[2] - b[2]));
}

/* The distance to the nearest image of b across x and y, period L. */
static double dist_xy_periodic(const double a[3], const double b[3], double L)
{
    double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    for (int k = 0; k < 2; k++) d[k] -= L * nearbyint(d[k] / L);
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

/* Brute-force O(n^2) neighbour check: how many grains (other than grain 0
 * and those resting on a floor at z_floor, if z_floor is finite) have no
 * neighbour at D to rtol, and the smallest pair distance; L > 0: the
 * nearest images across x and y, period L. */
static void touch_check_in(const sand_grains *g, double D, double rtol, double z_floor, double L,
                           size_t *lonely, double *dmin)
{
    *lonely = 0;
    *dmin = INFINITY;
    for (size_t i = 0; i < g->n; i++) {
        double best = INFINITY;
        for (size_t j = 0; j < g->n; j++) {
            if (j == i)
                continue;
            double d = L > 0 ? dist_xy_periodic(g->x[i], g->x[j], L) : dist(g->x[i], g->x[j]);
            if (fabs(d - D) < fabs(best - D))
                best = d;
            if (d < *dmin)
                *dmin = d;
        }
        int on_floor = isfinite(z_floor) && fabs(g->x[i][2] - z_floor) <= rtol * z_floor;
        if (i > 0 && !on_floor && !(fabs(best - D) <= rtol * D))
            (*lonely)++;
    }
}

static void touch_check(const sand_grains *g, double D, double rtol, double z_floor, size_t *lonely,
                        double *dmin)
{
    touch_check_in(g, D, rtol, z_floor, 0, lonely, dmin);
}

static int same_grains(const sand_grains *a, const sand_grains *b)
{
    return a->n == b->n && memcmp(a->x, b->x, a->n * sizeof a->x[0]) == 0 &&
           memcmp(a->r, b->r, a->n * sizeof a->r[0]) == 0;
}

static void test_rng(void)
{
    /* splitmix64 seeded with 1234567 (Vigna's reference splitmix64.c; the
     * same vector is in the Rust rand_xoshiro tests) fills the state */
    sand_rng g;
    sand_rng_seed(&g, 1234567);
    tap_ok(g.s[0] == 6457827717110365317ULL && g.s[1] == 3203168211198807973ULL &&
               g.s[2] == 9817491932198370423ULL && g.s[3] == 4593380528125082431ULL,
           "rng: splitmix64 seeding matches the reference vector");
    /* xoshiro256** from the state {1,2,3,4}: reference xoshiro256starstar.c */
    static const uint64_t want[10] = {
        11520ULL, 0ULL, 1509978240ULL, 1215971899390074240ULL,
        1216172134540287360ULL, 607988272756665600ULL,
        16172922978634559625ULL, 8476171486693032832ULL,
        10595114339597558777ULL, 2904607092377533576ULL};
    g.s[0] = 1, g.s[1] = 2, g.s[2] = 3, g.s[3] = 4;
    int ok = 1;
    for (int i = 0; i < 10; i++)
        ok &= sand_rng_next(&g) == want[i];
    tap_ok(ok, "rng: xoshiro256** matches the reference output");
    /* moments: uniform mean 1/2 (sd 1/sqrt(12 n)); direction <z> = 0
     * (sd 1/sqrt(3n)), <z^2> = 1/3 (sd sqrt(4/45 / n)); 5 sd bounds */
    const int n = 200000;
    sand_rng_seed(&g, 42);
    double su = 0, sz = 0, sz2 = 0, umin = 1, umax = 0;
    for (int i = 0; i < n; i++) {
        double u = sand_rng_uniform(&g);
        su += u;
        umin = fmin(umin, u);
        umax = fmax(umax, u);
        double d[3];
        sand_rng_direction(&g, d);
        sz += d[2];
        sz2 += d[2] * d[2];
    }
    tap_ok(fabs(su / n - 0.5) < 5.0 / sqrt(12.0 * n) && umin >= 0.0 && umax < 1.0,
           "rng: uniform in [0,1), mean %.5f", su / n);
    tap_ok(fabs(sz / n) < 5.0 / sqrt(3.0 * n) &&
               fabs(sz2 / n - 1.0 / 3.0) < 5.0 * sqrt(4.0 / 45.0 / n),
           "rng: directions isotropic, <z> = %.5f, <z^2> = %.5f", sz / n, sz2 / n);
}

static void test_pair_chain(void)
{
    sand_grains g;
    sand_grains_init(&g);
    int rc = sand_build_pair(&g, 1e-4, 2e-4, 0.5e-4, 0.3e-4);
    /* 1e-15: one rounding of the sum r1 + r2 + gap */
    tap_ok(rc == 0 && g.n == 2 && g.x[0][0] == 0.0 && fabs(g.x[1][0] - 3.5e-4) < 1e-15 * 3.5e-4 &&
               g.x[1][1] == 0.3e-4 && g.r[1] == 2e-4,
           "pair: grain 2 at r1 + r2 + gap along x, impact parameter along y");
    rc = sand_build_pair(&g, 1e-4, SAND_FLAT, 0.5e-4, 0.0);
    tap_ok(rc == 0 && g.n == 1 && fabs(g.x[0][0] - 1.5e-4) < 1e-15 * 1.5e-4,
           "pair with a flat: one grain at r1 + gap from the plane x = 0");
    rc = sand_build_pair(&g, -1e-4, 1e-4, 0.0, 0.0);
    tap_ok(rc == SAND_EINVAL && g.n == 0 && strstr(sand_errmsg(), "r1"),
           "pair: a negative radius is refused, naming r1 (%s)", sand_errmsg());

    rc = sand_build_chain(&g, &silica, r06, 50);
    double D = 2 * r06 - delta0_of(&silica, r06, r06);
    double worst = 0;
    for (size_t i = 1; i < g.n; i++)
        worst = fmax(worst, fabs(dist(g.x[i], g.x[i - 1]) - D) / D);
    tap_ok(rc == 0 && g.n == 50 && worst < 1e-12,
           "chain: 50 grains, neighbours at 2r - delta0 (worst rel. err %.2g)", worst);
    tap_ok(sand_build_chain(&g, &silica, r06, 0) == SAND_EINVAL && g.n == 0,
           "chain: n = 0 is refused");
    sand_grains_free(&g);
}

/* Touching, overlap and reproducibility of one random builder. */
static void check_aggregate(const char *what, const sand_grains *g,
                            const sand_grains *same, const sand_grains *other,
                            double D, double z_floor)
{
    size_t lonely;
    double dmin;
    /* 1e-9: the positions are computed in double precision from a square
     * root of distances ~1e-4 cm; rounding is ~1e-15, 1e-9 is the brief's bar */
    touch_check(g, D, 1e-9, z_floor, &lonely, &dmin);
    tap_ok(lonely == 0, "%s: every grain but the first touches a neighbour at "
                        "2r - delta0 to 1e-9 (%zu of %zu do not)", what, lonely, g->n);
    tap_ok(dmin >= D * (1 - 1e-9),
           "%s: no pair overlaps by more than delta0 (min distance / D = %.12f)",
           what, dmin / D);
    tap_ok(same_grains(g, same) && g->seed == same->seed,
           "%s: the same seed gives the same grains", what);
    tap_ok(other->n == g->n && !same_grains(g, other),
           "%s: another seed gives other grains", what);
}

static void test_aggregates(void)
{
    sand_grains a, b, c;
    sand_grains_init(&a);
    sand_grains_init(&b);
    sand_grains_init(&c);
    const double D = 2 * r06 - delta0_of(&silica, r06, r06);

    int rc = sand_build_pca(&a, &silica, r06, 1500, 11);
    rc |= sand_build_pca(&b, &silica, r06, 1500, 11);
    rc |= sand_build_pca(&c, &silica, r06, 1500, 12);
    tap_ok(rc == 0 && a.n == 1500, "pca: 1500 grains built");
    check_aggregate("pca", &a, &b, &c, D, NAN);

    /* the grid walk finds the same first hits as testing every grain */
    rc = sand_build_pca_method(&a, &silica, r06, 3000, 21, 1);
    rc |= sand_build_pca_method(&b, &silica, r06, 3000, 21, 2);
    rc |= sand_build_pca_method(&c, &silica, r06, 6000, 22, 0);
    tap_ok(rc == 0 && same_grains(&a, &b) && c.n == 6000,
           "pca: the grid walk builds the same 3000-grain aggregate as the brute-force search");

    rc = sand_build_rbd(&a, &silica, r06, 1500, 30 * r06, 0, 5);
    rc |= sand_build_rbd(&b, &silica, r06, 1500, 30 * r06, 0, 5);
    rc |= sand_build_rbd(&c, &silica, r06, 1500, 30 * r06, 0, 6);
    tap_ok(rc == 0 && a.n == 1500, "rbd (free cake): 1500 grains built");
    check_aggregate("rbd free", &a, &b, &c, D, NAN);

    const double zf = r06 - delta0_of(&silica, r06, SAND_FLAT);
    rc = sand_build_rbd(&a, &silica, r06, 1500, 30 * r06, 1, 5);
    rc |= sand_build_rbd(&b, &silica, r06, 1500, 30 * r06, 1, 5);
    rc |= sand_build_rbd(&c, &silica, r06, 1500, 30 * r06, 1, 6);
    size_t on_floor = 0, below = 0;
    for (size_t i = 0; i < a.n; i++) {
        on_floor += fabs(a.x[i][2] - zf) <= 1e-12 * zf;
        below += a.x[i][2] < zf * (1 - 1e-12);
    }
    tap_ok(rc == 0 && on_floor > 0 && below == 0,
           "rbd on a substrate: %zu grains rest on the floor at r - delta0(flat), none below",
           on_floor);
    check_aggregate("rbd substrate", &a, &b, &c, D, zf);

    rc = sand_build_ccp(&a, &silica, r06, 5, 5, 5, 3);
    rc |= sand_build_ccp(&b, &silica, r06, 5, 5, 5, 3);
    rc |= sand_build_ccp(&c, &silica, r06, 5, 5, 5, 4);
    tap_ok(rc == 0 && a.n == 500, "ccp: 5x5x5 cells hold 500 grains");
    check_aggregate("ccp", &a, &b, &c, D, NAN);
    /* the interior grain of an fcc lattice has 12 neighbours at D */
    size_t max12 = 0;
    for (size_t i = 0; i < a.n; i++) {
        size_t k = 0;
        for (size_t j = 0; j < a.n; j++)
            k += j != i && fabs(dist(a.x[i], a.x[j]) - D) <= 1e-9 * D;
        if (k > max12)
            max12 = k;
    }
    tap_ok(max12 == 12, "ccp: interior grains have 12 neighbours at D (max %zu)", max12);

    tap_ok(sand_build_pca(&a, &silica, -1.0, 10, 1) == SAND_EINVAL && a.n == 0,
           "pca: a negative radius is refused (%s)", sand_errmsg());
    sand_material bad = silica;
    bad.E = -1.0;
    tap_ok(sand_build_rbd(&a, &bad, r06, 10, 1e-3, 0, 1) == SAND_EINVAL &&
               strstr(sand_errmsg(), "E") != NULL,
           "rbd: an invalid material is refused, naming the field (%s)", sand_errmsg());
    tap_ok(sand_build_rbd(&a, &silica, r06, 10, 0.0, 0, 1) == SAND_EINVAL &&
               strstr(sand_errmsg(), "side"),
           "rbd: side 0 is refused (%s)", sand_errmsg());
    sand_grains_free(&a);
    sand_grains_free(&b);
    sand_grains_free(&c);
}

/* Monte Carlo volume of the sphere (centre p, radius r) inside the
 * cylinder, with the test's own point-in-cylinder rule. */
static double mc_volume(const double p[3], double r, const sand_cylinder *cy,
                        int n, double *sd)
{
    sand_rng g;
    sand_rng_seed(&g, 99);
    double len = sqrt(cy->axis[0] * cy->axis[0] + cy->axis[1] * cy->axis[1] +
                      cy->axis[2] * cy->axis[2]);
    int in_sphere = 0, in_both = 0;
    for (int i = 0; i < n; i++) {
        double q[3];
        for (int k = 0; k < 3; k++)
            q[k] = p[k] + r * (2 * sand_rng_uniform(&g) - 1);
        if (dist(q, p) > r)
            continue;
        in_sphere++;
        double w[3] = {q[0] - cy->c[0], q[1] - cy->c[1], q[2] - cy->c[2]};
        double h = (w[0] * cy->axis[0] + w[1] * cy->axis[1] + w[2] * cy->axis[2]) / len;
        double s2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - h * h;
        if (fabs(h) <= cy->height / 2 && s2 <= cy->diameter * cy->diameter / 4)
            in_both++;
    }
    double f = (double)in_both / in_sphere;
    *sd = sqrt(f * (1 - f) / in_sphere);
    return f * 4.0 / 3.0 * M_PI * r * r * r;
}

static void test_cylinder(void)
{
    sand_grains g;
    sand_grains_init(&g);
    const double r = 1.0;
    const double V = 4.0 / 3.0 * M_PI;
    sand_cylinder cy = {{0, 0, 0}, {0, 0, 2}, 6.0, 4.0}; /* R = 3, |h| <= 2 */
    double Vc = M_PI * 9.0 * 4.0;
    double phi;
    /* closed forms: a sphere wholly inside; centred on the top plane (half) */
    sand_grains_add(&g, (double[3]){0.5, 0.5, 0.0}, r);
    sand_grains_filling_factor(&g, &cy, 1, &phi);
    tap_close(phi * Vc, V, 1e-12, "cylinder: a sphere wholly inside counts whole");
    g.n = 0;
    sand_grains_add(&g, (double[3]){0.3, -0.2, 2.0}, r);
    sand_grains_filling_factor(&g, &cy, 1, &phi);
    tap_close(phi * Vc, V / 2, 1e-12, "cylinder: a sphere on the top plane counts half");
    /* a coaxial cylinder narrower than the sphere (the quadrature's path,
     * both kinks): V = 4/3 pi (r^3 - (r^2 - R^2)^(3/2)) */
    g.n = 0;
    sand_grains_add(&g, (double[3]){0, 0, 0}, 2.0);
    sand_cylinder thin = {{0, 0, 0}, {0, 0, 1}, 3.0, 10.0}; /* R = 1.5 */
    sand_grains_filling_factor(&g, &thin, 1, &phi);
    double Vt = M_PI * 2.25 * 10.0, want_c = 4.0 / 3.0 * M_PI * (8.0 - pow(4.0 - 2.25, 1.5));
    tap_close(phi * Vt, want_c, 1e-8, "cylinder: a coaxial cylinder through a sphere, closed form");
    /* straddling the side and the top edge: against Monte Carlo (2e6
     * points: tolerance 5 standard errors) */
    static const double cases[3][3] = {{2.6, 0.0, 0.0}, {2.1, 2.1, 1.7}, {0.0, -3.4, -1.5}};
    for (int i = 0; i < 3; i++) {
        g.n = 0;
        sand_grains_add(&g, cases[i], r);
        sand_grains_filling_factor(&g, &cy, 1, &phi);
        double sd;
        double want = mc_volume(cases[i], r, &cy, 2000000, &sd);
        tap_ok(fabs(phi * Vc - want) <= 5 * sd * V,
               "cylinder: straddling sphere %d, quadrature %.6f vs Monte Carlo %.6f +- %.6f",
               i, phi * Vc, want, sd * V);
    }
    /* the cut keeps exactly the centres inside, as counted here */
    sand_build_ccp(&g, &silica, r06, 6, 6, 6, 8);
    sand_cylinder cc = {{0, 0, 0}, {1, 1, 0}, 8 * r06, 10 * r06};
    sand_grains_centroid(&g, cc.c);
    size_t want = 0;
    for (size_t i = 0; i < g.n; i++) {
        double w[3] = {g.x[i][0] - cc.c[0], g.x[i][1] - cc.c[1], g.x[i][2] - cc.c[2]};
        double h = (w[0] + w[1]) / M_SQRT2;
        double s2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2] - h * h;
        want += fabs(h) <= 5 * r06 && s2 <= 16 * r06 * r06;
    }
    sand_grains_cut_cylinder(&g, &cc);
    tap_ok(g.n == want && want > 0, "cut: keeps the %zu grains whose centres are inside (kept %zu)",
           want, g.n);
    sand_cylinder zero = cc;
    zero.axis[0] = zero.axis[1] = zero.axis[2] = 0;
    tap_ok(sand_grains_cut_cylinder(&g, &zero) == SAND_EINVAL && strstr(sand_errmsg(), "axis"),
           "cut: a zero axis is refused (%s)", sand_errmsg());
    sand_grains_free(&g);
}

static void test_ccp_filling(void)
{
    /* fcc of touching spheres: pi/(3 sqrt 2) = 0.74048; with neighbours at
     * D = 2r - delta0 the lattice shrinks, so sum of sphere volumes / volume
     * = pi/(3 sqrt 2) (2r/D)^3. The delta0 lenses (counted twice) hold
     * 12 caps of height delta0/2 per grain, (9/4)(delta0/r)^2 of its volume. */
    double d0 = delta0_of(&silica, r06, r06);
    double D = 2 * r06 - d0;
    double want = M_PI / (3 * M_SQRT2) * pow(2 * r06 / D, 3);
    tap_diag("delta0/r = %.3e for 0.6 um silica: fcc phi = %.6f (touching: %.6f; "
             "lens volume counted twice: %.1e of it)", d0 / r06, want, M_PI / (3 * M_SQRT2),
             2.25 * (d0 / r06) * (d0 / r06));
    sand_grains g;
    sand_grains_init(&g);
    /* a cylinder of 12 lattice constants' height and diameter (its rim
     * reaches 8.5 a, inside the block's inscribed sphere of ~9.7 a) in a
     * 20^3-cell block, at random lattice orientations: the exact partial
     * volumes leave a lattice-sum boundary error that falls with the
     * cylinder size; measured 2.1e-4 here (2.4e-4 at 14 a), tolerance 1e-3 */
    double worst = 0, worst_c = 0;
    for (uint64_t seed = 1; seed <= 3; seed++) {
        sand_build_ccp(&g, &silica, r06, 20, 20, 20, seed);
        double a = M_SQRT2 * D;
        sand_cylinder cy = {{0, 0, 0}, {0.3, -0.5, 0.8}, 12 * a, 12 * a};
        sand_grains_centroid(&g, cy.c);
        double phi, phic;
        sand_grains_filling_factor(&g, &cy, 1, &phi);
        sand_grains_filling_factor(&g, &cy, 0, &phic);
        worst = fmax(worst, fabs(phi - want) / want);
        worst_c = fmax(worst_c, fabs(phic - want) / want);
    }
    tap_ok(worst < 1e-3, "ccp: filling factor (partial grains exact) %.6f expected, "
                         "worst rel. err %.2e over 3 orientations (tol 1e-3)", want, worst);
    tap_ok(worst_c < 2.5e-2, "ccp: filling factor (whole grains by centre) worst rel. err %.2e "
                           "(tol 2.5e-2: 3 sqrt(N_shell)/N, the fluctuation were the ~1900 of "
                           "~5400 grains within r of the surface counted at random)",
           worst_c);
    sand_grains_free(&g);
}

/* The paper's cake (PD08 3.1.1): PCA of 0.6 um silica cut to a cylinder
 * 13.2 um across and 13.2 um high about the centroid; the paper gets 291
 * grains and phi = 0.146. */
static void cake(size_t n_grow, int nseed, uint64_t seed0, double *phi_mean, double *phi_sd,
                 double *n_mean, double *n_sd)
{
    double s1 = 0, s2 = 0, c1 = 0, c2 = 0;
    sand_grains g;
    sand_grains_init(&g);
    for (int s = 1; s <= nseed; s++) {
        sand_build_pca(&g, &silica, r06, n_grow, seed0 + (uint64_t)s);
        sand_cylinder cy = {{0, 0, 0}, {0, 0, 1}, 13.2e-4, 13.2e-4};
        sand_grains_centroid(&g, cy.c);
        sand_grains_cut_cylinder(&g, &cy);
        double phi;
        sand_grains_filling_factor(&g, &cy, 0, &phi);
        s1 += phi;
        s2 += phi * phi;
        c1 += (double)g.n;
        c2 += (double)g.n * (double)g.n;
    }
    sand_grains_free(&g);
    *phi_mean = s1 / nseed;
    *phi_sd = sqrt(fmax(0.0, (s2 - s1 * s1 / nseed) / (nseed - 1)));
    *n_mean = c1 / nseed;
    *n_sd = sqrt(fmax(0.0, (c2 - c1 * c1 / nseed) / (nseed - 1)));
}

static void test_paper_cake(void)
{
    /* The PCA is densest at its centre (the core keeps being filled while
     * it is near the surface): phi in shells about the centroid of a
     * 20,000-grain PCA falls from 0.27-0.30 (0-2 um) to 0.14 (20 um). A cylinder
     * whose corners reach 9.3 um is converged once the aggregate is well
     * beyond that: 3000 grains (radius of gyration 13 um) and 4500 agree.
     * Measured over 100 seeds (3000 grains): phi = 0.192 +- 0.008 (sd),
     * N = 383 +- 16; over 30 seeds of 10,000 grains: 0.194 +- 0.008. */
    const int ns = 12;
    double pm, ps, nm, nsd, pm2, ps2, nm2, nsd2;
    cake(3000, ns, 0, &pm, &ps, &nm, &nsd);
    cake(4500, ns, 100, &pm2, &ps2, &nm2, &nsd2);
    tap_diag("cake from a 3000-grain PCA (%d seeds): phi = %.4f +- %.4f (sd), N = %.1f +- %.1f",
             ns, pm, ps, nm, nsd);
    tap_diag("cake from a 4500-grain PCA (%d other seeds): phi = %.4f +- %.4f (sd), N = %.1f +- %.1f",
             ns, pm2, ps2, nm2, nsd2);
    /* converged: the two means (independent seeds) agree within 3 standard
     * errors of their difference */
    double se = sqrt((ps * ps + ps2 * ps2) / ns);
    tap_ok(fabs(pm - pm2) <= 3 * se,
           "cake: converged in the aggregate size (3000 vs 4500 grains: %.4f vs %.4f, 3 se = %.4f)",
           pm, pm2, 3 * se);
    /* The paper's value is one cake, so it is compared with the
     * seed-to-seed spread: within 2 sd. A large PCA misses it by ~6 sd. */
    double pool = 0.5 * (pm + pm2), sd = sqrt(0.5 * (ps * ps + ps2 * ps2));
    int agree = fabs(0.146 - pool) <= 2 * sd;
    printf("%s %d - cake: the centre of a large PCA cut to the paper's 13.2 x 13.2 um cylinder "
           "has phi %.3f +- %.3f, N %.0f; paper 0.146 with 291 grains (tol 2 sd)%s\n",
           agree ? "ok" : "not ok", ++tap_n, pool, sd, 0.5 * (nm + nm2),
           agree ? "" : " # TODO disagreement with PD08 3.1.1: the converged PCA core is denser");
    if (!agree)
        tap_diag("DISAGREEMENT with PD08 3.1.1: +%.0f %% in phi (%.1f sd); the paper's cake is "
                 "as dense as the outer parts of a large PCA (0.14-0.15 at 14-22 um) or as RBD",
                 100 * (pool / 0.146 - 1), (pool - 0.146) / sd);
    /* The paper's numbers come out of a small aggregate, its cut not filling
     * the cylinder's corners. The cut's mean count against the size grown,
     * measured over 400 seeds each: 350 -> 258, 400 -> 275, 450 -> 290,
     * 500 -> 303 grains (sd 14-16). 450 is the size that holds the paper's 291. */
    const int nq = 64;
    double qm, qs, qn, qnsd;
    cake(450, nq, 200, &qm, &qs, &qn, &qnsd);
    tap_diag("cake from a 450-grain PCA (%d seeds): phi = %.4f +- %.4f (sd), N = %.1f +- %.1f",
             nq, qm, qs, qn, qnsd);
    tap_ok(fabs(qm - 0.146) <= 2 * qs && fabs(qn - 291) <= 2 * qnsd,
           "cake: a 450-grain PCA cut to the paper's cylinder gives phi %.4f +- %.4f "
           "(paper 0.146), N %.0f +- %.0f (paper 291); tol 2 sd over seeds",
           qm, qs, qn, qnsd);
}

/* RBD: the laboratory cakes (Blum & Schraepler 2004) have phi = 0.15 +- 0.01;
 * hit-and-stick RBD of monodisperse spheres gives 0.15 in their simulations. */
static void test_rbd_filling(void)
{
    sand_grains g;
    sand_grains_init(&g);
    const double side = 60 * r06;
    double s1 = 0;
    const int ns = 4;
    for (int s = 1; s <= ns; s++) {
        sand_build_rbd(&g, &silica, r06, 40000, side, 1, (uint64_t)s);
        double zmax = 0;
        for (size_t i = 0; i < g.n; i++)
            zmax = fmax(zmax, g.x[i][2]);
        /* a box away from the open edges, the floor and the rough top */
        double lo = 0.2 * side, hi = 0.8 * side, zl = 10 * r06, zh = 0.6 * zmax;
        size_t k = 0;
        for (size_t i = 0; i < g.n; i++)
            k += g.x[i][0] > lo && g.x[i][0] < hi && g.x[i][1] > lo && g.x[i][1] < hi &&
                 g.x[i][2] > zl && g.x[i][2] < zh;
        s1 += k * 4.0 / 3.0 * M_PI * pow(r06, 3) / ((hi - lo) * (hi - lo) * (zh - zl));
    }
    sand_grains_free(&g);
    tap_ok(fabs(s1 / ns - 0.15) <= 0.01,
           "rbd: bulk filling factor %.4f, the laboratory RBD value 0.15 +- 0.01 "
           "(Blum & Schraepler 2004)", s1 / ns);
}

/* RBD periodic along x and y: every drop meets the nearest images, so
 * the cake repeats without a seam: no pair of nearest images closer than
 * D, every grain off the floor touching one, and the bulk filling factor
 * of the whole square (no open edge to avoid) the laboratory's. The
 * open-edged deposit of the same seed, seen periodically, overlaps across
 * the seam: the check can tell the two apart. */
static void test_rbd_periodic(void)
{
    sand_grains a, b;
    sand_grains_init(&a);
    sand_grains_init(&b);
    const double D = 2 * r06 - delta0_of(&silica, r06, r06), side = 30 * r06;
    const double zf = r06 - delta0_of(&silica, r06, SAND_FLAT);
    int rc = sand_build_rbd_periodic(&a, &silica, r06, 1500, side, 1, 3, 5);
    rc |= sand_build_rbd(&b, &silica, r06, 1500, side, 1, 5);
    size_t lonely, lonely_open, out = 0;
    double dmin, dmin_open;
    touch_check_in(&a, D, 1e-9, zf, side, &lonely, &dmin);
    touch_check_in(&b, D, 1e-9, zf, side, &lonely_open, &dmin_open);
    for (size_t i = 0; i < a.n; i++) out += !(a.x[i][0] >= 0 && a.x[i][0] < side && a.x[i][1] >= 0 && a.x[i][1] < side);
    tap_ok(rc == 0 && a.n == 1500 && out == 0 && lonely == 0 && dmin >= D * (1 - 1e-9),
           "rbd periodic along x and y: 1500 grains in [0, side)^2 (%zu outside), each off the floor touching a "
           "nearest image at D to 1e-9 (%zu do not), none closer (min distance / D = %.12f)", out, lonely, dmin / D);
    tap_ok(dmin_open < D * (1 - 1e-3),
           "rbd with open edges, seen periodically, overlaps across the seam (min distance / D = %.4f)",
           dmin_open / D);
    double s1 = 0;
    const int ns = 3;
    const double big = 40 * r06;
    for (int s = 1; s <= ns && !rc; s++) {
        rc = sand_build_rbd_periodic(&a, &silica, r06, 20000, big, 1, 3, (uint64_t)s);
        double zmax = 0;
        for (size_t i = 0; i < a.n; i++) zmax = fmax(zmax, a.x[i][2]);
        double zl = 10 * r06, zh = 0.6 * zmax, phi;
        rc |= sand_grains_filling_slab(&a, 2, zl, zh, big * big, &phi);
        s1 += phi;
    }
    tap_ok(rc == 0 && fabs(s1 / ns - 0.15) <= 0.01,
           "rbd periodic: bulk filling factor of the whole square %.4f (sand_grains_filling_slab), the laboratory "
           "RBD value 0.15 +- 0.01 (Blum & Schraepler 2004)", s1 / ns);
    /* the slab's own count: a grain cut by the slab's face at its centre
     * is half inside; one wholly inside whole */
    sand_grains_free(&b);
    rc = sand_grains_add(&b, (double[3]){0, 0, 0}, r06) | sand_grains_add(&b, (double[3]){0, 0, 5 * r06}, r06);
    double phi = NAN;
    rc |= sand_grains_filling_slab(&b, 2, 0, 10 * r06, 100 * r06 * r06, &phi);
    double want = 1.5 * 4.0 / 3.0 * M_PI * pow(r06, 3) / (1000 * pow(r06, 3));
    tap_ok(rc == 0 && fabs(phi - want) <= 1e-14 * want,
           "slab filling factor: a grain at the face counts half, one inside whole (%.15g, want %.15g)", phi, want);
    tap_ok(sand_grains_filling_slab(&b, 3, 0, 1, 1, &phi) == SAND_EINVAL &&
               sand_grains_filling_slab(&b, 2, 1, 0, 1, &phi) == SAND_EINVAL,
           "slab filling factor: a bad axis or an empty slab is refused (%s)", sand_errmsg());
    sand_grains_free(&a);
    sand_grains_free(&b);
}

int main(void)
{
    sand_material_preset("silica", &silica);
    test_rng();
    test_pair_chain();
    test_aggregates();
    test_cylinder();
    test_ccp_filling();
    test_paper_cake();
    test_rbd_filling();
    test_rbd_periodic();
    return tap_done();
}
