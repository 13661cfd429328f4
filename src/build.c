#include "config.h"
/* build.c — the grain set and the regular scenes: pair, chain, fcc block. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "build_internal.h"
#include "cancel.h"
#include "sand.h"

void sand_grains_init(sand_grains *g)
{
    memset(g, 0, sizeof *g);
}

void sand_grains_free(sand_grains *g)
{
    free(g->x);
    free(g->r);
    sand_grains_init(g);
}

int sand_grains_add(sand_grains *g, const double x[3], double r)
{
    if (!(r > 0.0) || !isfinite(r))
        return sand_error(SAND_EINVAL, "grain radius must be > 0 and finite, got %g", r);
    if (!isfinite(x[0]) || !isfinite(x[1]) || !isfinite(x[2]))
        return sand_error(SAND_EINVAL, "grain position must be finite");
    if (g->n == g->cap) {
        size_t cap = g->cap ? 2 * g->cap : 64;
        double (*nx)[3] = realloc(g->x, cap * sizeof *nx);
        if (!nx)
            return sand_error(SAND_ENOMEM, "out of memory for %zu grains", cap);
        g->x = nx;
        double *nr = realloc(g->r, cap * sizeof *nr);
        if (!nr)
            return sand_error(SAND_ENOMEM, "out of memory for %zu grains", cap);
        g->r = nr;
        g->cap = cap;
    }
    g->x[g->n][0] = x[0];
    g->x[g->n][1] = x[1];
    g->x[g->n][2] = x[2];
    g->r[g->n] = r;
    g->n++;
    return SAND_OK;
}

void sand_grains_centroid(const sand_grains *g, double c[3])
{
    c[0] = c[1] = c[2] = 0.0;
    for (size_t i = 0; i < g->n; i++)
        for (int k = 0; k < 3; k++)
            c[k] += g->x[i][k];
    if (g->n)
        for (int k = 0; k < 3; k++)
            c[k] /= (double)g->n;
}

int sand_build_delta0(const sand_material *m, double r1, double r2,
                      double *delta0)
{
    if (!m)
        return sand_error(SAND_EINVAL, "builder: material is NULL");
    if (!(r1 > 0.0) || !isfinite(r1))
        return sand_error(SAND_EINVAL, "builder: grain radius must be > 0, got %g", r1);
    sand_pair p;
    int rc = sand_pair_init(&p, m, r1, r2);
    if (rc)
        return rc;
    *delta0 = p.delta0;
    return SAND_OK;
}

int sand_build_pair(sand_grains *g, double r1, double r2, double gap,
                    double b)
{
    sand_grains_free(g);
    if (!(r1 > 0.0) || !isfinite(r1))
        return sand_error(SAND_EINVAL, "pair: r1 must be > 0, got %g", r1);
    if (!(r2 > 0.0))
        return sand_error(SAND_EINVAL, "pair: r2 must be > 0 (or SAND_FLAT), got %g", r2);
    if (!isfinite(gap) || !isfinite(b))
        return sand_error(SAND_EINVAL, "pair: gap and impact parameter must be finite");
    int rc;
    if (isinf(r2)) {
        if (gap <= -r1)
            return sand_error(SAND_EINVAL, "pair: gap %g puts the grain through the wall", gap);
        rc = sand_grains_add(g, (double[3]){r1 + gap, b, 0.0}, r1);
    } else {
        if (gap <= -(r1 + r2))
            return sand_error(SAND_EINVAL, "pair: gap %g puts one grain inside the other", gap);
        rc = sand_grains_add(g, (double[3]){0.0, 0.0, 0.0}, r1);
        if (!rc)
            rc = sand_grains_add(g, (double[3]){r1 + r2 + gap, b, 0.0}, r2);
    }
    if (rc)
        sand_grains_free(g);
    return rc;
}

int sand_build_chain(sand_grains *g, const sand_material *m, double r,
                     size_t n)
{
    sand_grains_free(g);
    if (n < 1)
        return sand_error(SAND_EINVAL, "chain: n must be >= 1");
    double delta0;
    int rc = sand_build_delta0(m, r, r, &delta0);
    if (rc)
        return rc;
    double d = 2.0 * r - delta0; /* JKR equilibrium distance (PD08 eq. 5, delta0 = a0^2/3R) */
    for (size_t i = 0; i < n && !rc; i++)
        if (!(rc = i % 4096 ? SAND_OK : sand_cancel_check("building the chain (%zu of %zu grains)", i, n)))
            rc = sand_grains_add(g, (double[3]){(double)i * d, 0.0, 0.0}, r);
    if (rc)
        sand_grains_free(g);
    return rc;
}

/* A rotation matrix uniform on SO(3) from a uniform unit quaternion
 * (Shoemake 1992, Graphics Gems III). */
static void random_rotation(sand_rng *rng, double M[3][3])
{
    double u1 = sand_rng_uniform(rng), u2 = sand_rng_uniform(rng),
           u3 = sand_rng_uniform(rng);
    double a = sqrt(1.0 - u1), b = sqrt(u1);
    double w = a * sin(2 * M_PI * u2), x = a * cos(2 * M_PI * u2);
    double y = b * sin(2 * M_PI * u3), z = b * cos(2 * M_PI * u3);
    M[0][0] = 1 - 2 * (y * y + z * z);
    M[0][1] = 2 * (x * y - z * w);
    M[0][2] = 2 * (x * z + y * w);
    M[1][0] = 2 * (x * y + z * w);
    M[1][1] = 1 - 2 * (x * x + z * z);
    M[1][2] = 2 * (y * z - x * w);
    M[2][0] = 2 * (x * z - y * w);
    M[2][1] = 2 * (y * z + x * w);
    M[2][2] = 1 - 2 * (x * x + y * y);
}

int sand_build_ccp(sand_grains *g, const sand_material *m, double r,
                   size_t nx, size_t ny, size_t nz, uint64_t seed)
{
    sand_grains_free(g);
    if (nx < 1 || ny < 1 || nz < 1)
        return sand_error(SAND_EINVAL, "ccp: cells per side must be >= 1");
    double delta0 = 0.0;   /* set by sand_build_delta0; initialised for -O3 (-Wmaybe-uninitialized) */
    int rc = sand_build_delta0(m, r, r, &delta0);
    if (rc)
        return rc;
    /* fcc: nearest neighbours at a/sqrt(2), here the JKR equilibrium distance */
    double a = M_SQRT2 * (2.0 * r - delta0);
    static const double basis[4][3] = {
        {0.0, 0.0, 0.0}, {0.0, 0.5, 0.5}, {0.5, 0.0, 0.5}, {0.5, 0.5, 0.0}};
    for (size_t i = 0; i < nx && !rc; i++)
        for (size_t j = 0; j < ny && !rc &&
                           !(rc = sand_cancel_check("building the CCP block (%zu of %zu grains)", g->n, 4 * nx * ny * nz));
             j++)
            for (size_t k = 0; k < nz && !rc; k++)
                for (int b = 0; b < 4 && !rc; b++) {
                    double p[3] = {a * ((double)i + basis[b][0]),
                                   a * ((double)j + basis[b][1]),
                                   a * ((double)k + basis[b][2])};
                    rc = sand_grains_add(g, p, r);
                }
    if (rc) {
        sand_grains_free(g);
        return rc;
    }
    g->seed = seed;
    if (seed) {
        sand_rng rng;
        sand_rng_seed(&rng, seed);
        double M[3][3], c[3];
        random_rotation(&rng, M);
        sand_grains_centroid(g, c);
        for (size_t i = 0; i < g->n; i++) {
            double w[3] = {g->x[i][0] - c[0], g->x[i][1] - c[1], g->x[i][2] - c[2]};
            for (int k = 0; k < 3; k++)
                g->x[i][k] = c[k] + M[k][0] * w[0] + M[k][1] * w[1] + M[k][2] * w[2];
        }
    }
    return SAND_OK;
}
