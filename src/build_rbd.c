#include "config.h"
/* build_rbd.c — random ballistic deposition (RBD, the laboratory cakes of
 * Blum & Schraepler 2004), hit-and-stick as the PCA (build_pca.c). A grain
 * falls along -z and sticks, without restructuring, where its centre first
 * comes within the JKR equilibrium distance D = r_i + r - delta0 of a grain
 * already there. Since every other grain is still at least D away at that
 * moment, no pair ever overlaps by more than delta0. */
#include <math.h>
#include <stdlib.h>

#include "build_internal.h"
#include "cancel.h"
#include "sand.h"

/* Give up on a drop after this many consecutive misses (only reachable
 * with a pathological geometry). */
#define SAND_BUILD_MAX_MISSES 100000000UL

/* RBD: columns of a 2-D bin grid over the square, each listing the grains
 * whose centres fall in it, so a drop looks at the 3x3 bins around it. */
typedef struct bin {
    size_t n, cap;
    size_t *idx;
} bin;

static int bin_push(bin *b, size_t i)
{
    if (b->n == b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 8;
        size_t *p = realloc(b->idx, cap * sizeof *p);
        if (!p)
            return sand_error(SAND_ENOMEM, "rbd: out of memory");
        b->idx = p;
        b->cap = cap;
    }
    b->idx[b->n++] = i;
    return SAND_OK;
}

int sand_build_rbd_periodic(sand_grains *g, const sand_material *m, double r, size_t n, double side,
                            int substrate, unsigned periodic, uint64_t seed)
{
    sand_grains_free(g);
    if (n < 1)
        return sand_error(SAND_EINVAL, "rbd: n must be >= 1");
    if (!(side > 0.0) || !isfinite(side))
        return sand_error(SAND_EINVAL, "rbd: side must be > 0, got %g", side);
    double delta0, delta0_wall = 0.0;
    int rc = sand_build_delta0(m, r, r, &delta0);
    if (!rc && substrate)
        rc = sand_build_delta0(m, r, SAND_FLAT, &delta0_wall);
    if (rc)
        return rc;
    const double D = 2.0 * r - delta0;       /* grain-grain equilibrium distance */
    const double D2 = D * D;
    const double z_floor = r - delta0_wall;  /* grain-flat equilibrium height */
    size_t nb = (size_t)floor(side / D);
    if (nb < 1)
        nb = 1;
    if (nb > 4096)
        nb = 4096;
    const double bw = side / (double)nb; /* bin width >= D (or capped count) */
    const int px = periodic & 1, py = periodic >> 1 & 1;
    bin *bins = calloc(nb * nb, sizeof *bins);
    if (!bins)
        return sand_error(SAND_ENOMEM, "rbd: out of memory for %zu bins", nb * nb);
    sand_rng rng;
    sand_rng_seed(&rng, seed);
    unsigned long misses = 0;
    /* reach in bins: D may exceed bw only when nb was capped */
    long span = (long)ceil(D / bw);
    while (!rc && g->n < n) {
        if ((rc = sand_cancel_check("building the RBD cake (%zu of %zu grains)", g->n, n))) break;
        double x = side * sand_rng_uniform(&rng);
        double y = side * sand_rng_uniform(&rng);
        double z;
        if (g->n == 0 && !substrate) {
            /* the seed grain of a free cake */
            x = 0.5 * side;
            y = 0.5 * side;
            z = r;
        } else {
            long bx = (long)(x / bw), by = (long)(y / bw);
            double z_hit = -INFINITY;
            for (long i0 = bx - span; i0 <= bx + span; i0++)
                for (long j0 = by - span; j0 <= by + span; j0++) {
                    /* a periodic axis wraps the bins (a bin seen twice
                     * when nb is small changes no maximum) */
                    long i = px ? (i0 % (long)nb + (long)nb) % (long)nb : i0;
                    long j = py ? (j0 % (long)nb + (long)nb) % (long)nb : j0;
                    if (i < 0 || j < 0 || i >= (long)nb || j >= (long)nb)
                        continue;
                    const bin *b = &bins[(size_t)i * nb + (size_t)j];
                    for (size_t k = 0; k < b->n; k++) {
                        const double *q = g->x[b->idx[k]];
                        double dx = q[0] - x, dy = q[1] - y;
                        if (px) dx -= side * nearbyint(dx / side);   /* the nearest image */
                        if (py) dy -= side * nearbyint(dy / side);
                        double h2 = dx * dx + dy * dy;
                        if (h2 < D2) {
                            double zc = q[2] + sqrt(D2 - h2); /* first reach of D from above */
                            if (zc > z_hit)
                                z_hit = zc;
                        }
                    }
                }
            if (substrate)
                z = fmax(z_hit, z_floor);
            else if (isfinite(z_hit))
                z = z_hit;
            else {
                if (++misses > SAND_BUILD_MAX_MISSES)
                    rc = sand_error(SAND_ENOCONV, "rbd: %lu misses in a row", misses);
                continue;
            }
        }
        misses = 0;
        rc = sand_grains_add(g, (double[3]){x, y, z}, r);
        if (!rc) {
            long bx = (long)(x / bw), by = (long)(y / bw);
            if (bx >= (long)nb)
                bx = (long)nb - 1;
            if (by >= (long)nb)
                by = (long)nb - 1;
            rc = bin_push(&bins[(size_t)bx * nb + (size_t)by], g->n - 1);
        }
    }
    for (size_t i = 0; i < nb * nb; i++)
        free(bins[i].idx);
    free(bins);
    if (rc) {
        sand_grains_free(g);
        return rc;
    }
    g->seed = seed;
    return SAND_OK;
}

int sand_build_rbd(sand_grains *g, const sand_material *m, double r,
                   size_t n, double side, int substrate, uint64_t seed)
{
    return sand_build_rbd_periodic(g, m, r, n, side, substrate, 0, seed);
}
