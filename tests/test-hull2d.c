/* test-hull2d.c — the convex hull of the compression observer's
 * cross-section: dropping the points inside the eight extreme points'
 * polygon (sand_hull2d_candidates) leaves the hull's area and perimeter
 * bit for bit those of the chain over every point, on point sets like a
 * cake's (a disc of centres, in cm, off the origin) and on sets made to
 * be hard (grids full of collinear points and ties, points on a circle,
 * duplicates); and the hull is right where it is known. */
#include "config.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "hull2d.h"
#include "tap.h"

static unsigned long long rng = 88172645463325252ULL;
static double uniform(void)   /* xorshift64*: the same cases every run */
{
    rng ^= rng >> 12; rng ^= rng << 25; rng ^= rng >> 27;
    return (double)((rng * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

static int cmp(const void *a, const void *b) { return sand_hull2d_cmp(a, b); }

enum { DISC, SQUARE, GAUSS, GRID, CIRCLE, DUPS, NKIND };
static const char *const kind_name[NKIND] = {"disc", "square", "gauss", "grid", "circle+inside", "duplicates"};

static void points(int kind, double (*p)[2], size_t m, double x0, double y0, double L)
{
    size_t side = (size_t)ceil(sqrt((double)m));
    for (size_t i = 0; i < m; i++) {
        double u = uniform(), v = uniform(), x, y;
        switch (kind) {
        case DISC: { double r = L * sqrt(u), a = 2 * M_PI * v; x = r * cos(a); y = r * sin(a); } break;
        case SQUARE: x = L * (2 * u - 1); y = L * (2 * v - 1); break;
        case GAUSS: { double r = L * sqrt(-2 * log(1 - u)), a = 2 * M_PI * v; x = r * cos(a); y = r * sin(a); } break;
        case GRID: x = L * (double)(i % side) / (double)side; y = L * (double)(i / side) / (double)side; break;
        case CIRCLE: { double r = i % 2 ? L : L * u, a = 2 * M_PI * v; x = r * cos(a); y = r * sin(a); } break;
        default: { size_t j = i / 3; x = L * (double)(j % 7) / 7; y = L * (double)(j % 5) / 5; } break;
        }
        p[i][0] = x0 + x;
        p[i][1] = y0 + y;
    }
    qsort(p, m, sizeof *p, cmp);
}

int main(void)
{
    static const size_t sizes[] = {3, 15, 16, 40, 300, 3000, 30000};
    enum { NSIZE = sizeof sizes / sizeof *sizes, MAXM = 30000 };
    double (*p)[2] = malloc(MAXM * sizeof *p), (*q)[2] = malloc(MAXM * sizeof *q);
    double (*h)[2] = malloc(2 * MAXM * sizeof *h);
    if (!p || !q || !h) tap_bail("out of memory");
    tap_plan(NKIND + 3);

    /* the same sums, bit for bit, with and without the candidates */
    double kept_disc = 0;
    for (int kind = 0; kind < NKIND; kind++) {
        int same = 1, cases = 0;
        for (size_t s = 0; s < NSIZE; s++)
            for (int rep = 0; rep < 20; rep++) {
                size_t m = sizes[s];
                double L = rep % 2 ? 3e-3 : 1.0, x0 = rep % 4 < 2 ? 0.0 : 7.3 * L, y0 = rep % 3 ? 0.0 : -2.1 * L;
                points(kind, p, m, x0, y0, L);
                memcpy(q, p, m * sizeof *p);
                double a1, l1, a2, l2;
                sand_hull2d((const double (*)[2])p, m, h, &a1, &l1);
                size_t k = sand_hull2d_candidates(q, m);
                sand_hull2d((const double (*)[2])q, k, h, &a2, &l2);
                if (memcmp(&a1, &a2, sizeof a1) || memcmp(&l1, &l2, sizeof l1)) {
                    if (same) tap_diag("%s, %zu points: area %.17g vs %.17g, perimeter %.17g vs %.17g",
                                       kind_name[kind], m, a1, a2, l1, l2);
                    same = 0;
                }
                if (kind == DISC && m == 30000) kept_disc += (double)k / (double)m / 20;
                cases++;
            }
        tap_ok(same, "%s: the hull's area and perimeter bit for bit with and without the dropped points (%d sets)",
               kind_name[kind], cases);
    }

    /* the filter does its work: the octagon in a disc holds 2 sqrt(2)/pi
     * = 90 % of it, its points go */
    tap_ok(kept_disc > 0.05 && kept_disc < 0.2, "a disc of 30,000 points: %.1f %% kept as candidates (~10 %%)",
           100 * kept_disc);

    /* known hulls: a 100 x 100 grid of unit spacing (area 99^2, perimeter
     * 4 x 99 exactly, every edge full of collinear points); a regular
     * 1000-gon with points inside */
    size_t n = 0;
    for (int i = 0; i < 100; i++)
        for (int j = 0; j < 100; j++) { p[n][0] = i; p[n][1] = j; n++; }
    qsort(p, n, sizeof *p, cmp);
    double a, l;
    n = sand_hull2d_candidates(p, n);
    sand_hull2d((const double (*)[2])p, n, h, &a, &l);
    tap_ok(a == 99.0 * 99.0 && l == 4 * 99.0, "100 x 100 grid: area %.17g (9801), perimeter %.17g (396), %zu kept",
           a, l, n);
    n = 0;
    for (int i = 0; i < 1000; i++) {
        double t = 2 * M_PI * i / 1000;
        p[n][0] = cos(t); p[n][1] = sin(t); n++;
        p[n][0] = 0.99 * cos(t + 0.001); p[n][1] = 0.99 * sin(t + 0.001); n++;
    }
    qsort(p, n, sizeof *p, cmp);
    n = sand_hull2d_candidates(p, n);
    sand_hull2d((const double (*)[2])p, n, h, &a, &l);
    double a0 = 0.5 * 1000 * sin(2 * M_PI / 1000), l0 = 2000 * sin(M_PI / 1000);
    tap_ok(fabs(a - a0) < 1e-12 && fabs(l - l0) < 1e-12, "regular 1000-gon: area %.15g (%.15g), perimeter %.15g (%.15g)",
           a, a0, l, l0);
    free(p);
    free(q);
    free(h);
    return tap_done();
}
