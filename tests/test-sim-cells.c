/* test-sim-cells.c — the neighbour search's cell grid: safe for any finite
 * position (grains at +-1e300 cm, and at +-DBL_MAX, where the box's
 * extent overflows; issue 13: UBSan caught the cell index converted from
 * 1.6e304), never more than 2n + 64 cells however large the box or the
 * largest grain, its work O(n) there too (issue 12: a block of grains
 * beside a 100 um grain, or in a box of a metre, tests a few dozen pairs
 * per grain, not all n), and the contacts it finds are those of a direct
 * search over all pairs. */
#include "config.h"
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sand.h"
#include "sim_internal.h"
#include "tap.h"
#include "must.h"

static sand_material silica;
static const double r = 0.6e-4;

/* Pairs of grains that overlap, counted over all pairs. */
static size_t overlaps(const sand_sim *s)
{
    size_t n = sand_sim_grain_count(s), m = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++) {
            const sand_grain *a = sand_sim_grain(s, i), *b = sand_sim_grain(s, j);
            double d0 = b->x[0] - a->x[0], d1 = b->x[1] - a->x[1], d2 = b->x[2] - a->x[2];
            if (sqrt(d0 * d0 + d1 * d1 + d2 * d2) <= a->r + b->r) m++;
        }
    return m;
}

/* A touching pair at the origin, a chain of grains near it, and two grains
 * at -far and +far along x; 20 steps. */
static void far_grains(double far, const char *what)
{
    sand_pair p;
    MUST(sand_pair_init(&p, &silica, r, r));
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_channels(s, SAND_CH_NORMAL));
    double d = 2 * r - p.delta0;
    for (int i = 0; i < 6; i++) {
        double x[3] = {d * i, 0, 0};
        MUST_INDEX(sand_sim_add_grain(s, x, NULL, NULL, r));
    }
    double xa[3] = {-far, 0, 0}, xb[3] = {far, far, -far};
    MUST_INDEX(sand_sim_add_grain(s, xa, NULL, NULL, r));
    MUST_INDEX(sand_sim_add_grain(s, xb, NULL, NULL, r));
    int rc = sand_sim_prepare(s);
    for (int k = 0; k < 20 && !rc; k++) rc = sand_sim_step(s);
    size_t n = sand_sim_grain_count(s);
    tap_ok(rc == 0 && sand_sim_contact_count(s) == 5 && overlaps(s) == 5,
           "%s: the run goes on, the chain's 5 contacts found (%zu; rc %d %s)", what,
           sand_sim_contact_count(s), rc, rc ? sand_errmsg() : "");
    tap_ok(s->ncell_cap <= 2 * (2 * n + 64), "%s: the grid stays small (%zu cells allocated for %zu grains)",
           what, s->ncell_cap, n);
    sand_sim_free(s);
}

int main(void)
{
    MUST(sand_material_preset("silica", &silica));
    far_grains(1e300, "grains at +-1e300 cm");
    far_grains(DBL_MAX, "grains at +-DBL_MAX (the box's extent overflows)");

    /* A 100 um grain beside a block of 0.6 um grains in a box of 1 cm:
     * the cells are as wide as the big grain's cutoff, still at most
     * 2n + 64, and the search finds every overlap. */
    sand_pair p;
    MUST(sand_pair_init(&p, &silica, r, r));
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_channels(s, SAND_CH_NORMAL));
    double d = 2 * r - p.delta0;
    for (int i = 0; i < 10; i++)
        for (int j = 0; j < 10; j++) {
            double x[3] = {d * i, d * j, 0};
            MUST_INDEX(sand_sim_add_grain(s, x, NULL, NULL, r));
        }
    double R = 100e-4, xb[3] = {-R - r + 0.5 * p.delta0, 0, 0}, xf[3] = {1.0, 1.0, 1.0};
    MUST_INDEX(sand_sim_add_grain(s, xb, NULL, NULL, R));
    MUST_INDEX(sand_sim_add_grain(s, xf, NULL, NULL, r));
    int rc = sand_sim_prepare(s);
    size_t n = sand_sim_grain_count(s), want = overlaps(s);
    tap_ok(rc == 0 && sand_sim_contact_count(s) == want && want == 2 * 10 * 9 + 1,
           "a 100 um grain beside 0.6 um grains: every overlap found (%zu of %zu)", sand_sim_contact_count(s),
           want);
    tap_ok(s->ncell_cap <= 2 * (2 * n + 64), "... and the grid stays small (%zu cells allocated for %zu grains)",
           s->ncell_cap, n);
    sand_sim_free(s);

    /* A block of 12^3 touching grains (the densest cells: about one grain
     * each, 27 cells around each grain) beside a 100 um grain, then in a
     * box of a metre (two grains 50 cm away). A direct search tests
     * n^2/2 = 864 pairs per grain; the cells, at most 27 cells of about one
     * grain and the big grains: 64 per grain is the bound. */
    for (int box = 0; box < 2; box++) {
        s = MUST_PTR(sand_sim_alloc(&silica));
        MUST(sand_sim_set_channels(s, SAND_CH_NORMAL));
        for (int i = 0; i < 12; i++)
            for (int j = 0; j < 12; j++)
                for (int k = 0; k < 12; k++) {
                    double x[3] = {d * i, d * j, d * k};
                    MUST_INDEX(sand_sim_add_grain(s, x, NULL, NULL, r));
                }
        if (box) {
            double xa[3] = {-50.0, 0, 0}, xz[3] = {50.0, 50.0, 50.0};
            MUST_INDEX(sand_sim_add_grain(s, xa, NULL, NULL, r));
            MUST_INDEX(sand_sim_add_grain(s, xz, NULL, NULL, r));
        } else {
            double xg[3] = {-R - r + 0.5 * p.delta0, 0, 0};
            MUST_INDEX(sand_sim_add_grain(s, xg, NULL, NULL, R));
        }
        rc = sand_sim_prepare(s);
        n = sand_sim_grain_count(s);
        size_t nc = sand_sim_contact_count(s);
        want = 3 * 12 * 12 * 11 + (box ? 0 : 1);
        tap_ok(rc == 0 && nc == want, "%s: every contact found (%zu of %zu; rc %d)",
               box ? "a block in a box of a metre" : "a block beside a 100 um grain", nc, want, rc);
        tap_ok(s->cell_tests <= 64 * (uint64_t)n && s->ncell <= 4 * n + 64,
               "... the search tests %.1f pairs per grain (a direct search: %.0f) in %zu buckets for %zu grains",
               (double)s->cell_tests / (double)n, 0.5 * (double)(n - 1), s->ncell, n);
        if (!box) {
            /* The positions by index in one pass: each grain where it was
             * added, though the search has sorted them in memory. */
            double (*x)[3] = malloc(n * sizeof *x);
            if (!x) tap_bail("out of memory");
            sand_sim_grain_positions(s, x);
            size_t moved = 0, wrong = 0;
            for (size_t q = 0; q < n; q++) moved += s->id[q] != q;
            for (int i = 0; i < 12; i++)
                for (int j = 0; j < 12; j++)
                    for (int k = 0; k < 12; k++) {
                        const double *y = x[(i * 12 + j) * 12 + k];
                        wrong += y[0] != d * i || y[1] != d * j || y[2] != d * k;
                    }
            for (size_t q = 0; q < n; q++) wrong += memcmp(x[q], sand_sim_grain(s, q)->x, sizeof *x) != 0;
            tap_ok(moved > n / 2 && wrong == 0, "sand_sim_grain_positions: every grain by its index (%zu wrong), "
                   "%zu of %zu grains sorted away from their index", wrong, moved, n);
            free(x);
        }
        sand_sim_free(s);
    }
    return tap_done();
}
