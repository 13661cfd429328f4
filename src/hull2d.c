/* hull2d.c — the convex hull of points in a plane: Andrew's monotone
 * chain, after the points that cannot be its vertices are dropped. */
#include "config.h"
#include <math.h>
#include <string.h>
#include "hull2d.h"

int sand_hull2d_cmp(const double a[2], const double b[2])
{
    if (a[0] != b[0]) return a[0] < b[0] ? -1 : 1;
    return (a[1] > b[1]) - (a[1] < b[1]);
}

/* > 0 when o, a, b turn counter-clockwise. */
static inline double cross2(const double o[2], const double a[2], const double b[2])
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* Akl & Toussaint (1978): the extreme points in eight directions are
 * vertices of the hull in its counter-clockwise order, and a point
 * strictly inside their polygon is none. A point goes only when it lies
 * inside every edge by a margin a thousand times cross2's round-off, so the
 * chain meets the same vertices in the same order and sums the same
 * terms (tests/test-hull2d.c: bit for bit). A cake's cross-section is
 * near a disc: the octagon holds ~90 % of its points. */
size_t sand_hull2d_candidates(double (*p)[2], size_t m)
{
    if (m < 16) return m;
    double best[8];
    size_t ext[8] = {0};
    for (int d = 0; d < 8; d++) best[d] = -INFINITY;
    for (size_t i = 0; i < m; i++) {
        double x = p[i][0], y = p[i][1];
        const double s[8] = {x, x + y, y, y - x, -x, -x - y, -y, x - y};   /* 0, 45, ... 315 degrees */
        for (int d = 0; d < 8; d++)
            if (s[d] > best[d]) {
                best[d] = s[d];
                ext[d] = i;
            }
    }
    double v[9][2];
    int nv = 0;
    for (int d = 0; d < 8; d++) {
        const double *q = p[ext[d]];
        if (nv > 0 && v[nv - 1][0] == q[0] && v[nv - 1][1] == q[1]) continue;
        memcpy(v[nv++], q, sizeof *v);
    }
    while (nv > 1 && v[nv - 1][0] == v[0][0] && v[nv - 1][1] == v[0][1]) nv--;
    if (nv < 3) return m;
    memcpy(v[nv], v[0], sizeof *v);
    double span = fmax(best[0] + best[4], best[2] + best[6]);
    double tol = 1e-12 * span * span;
    size_t w = 0;
    for (size_t i = 0; i < m; i++) {
        int inside = 1;
        for (int k = 0; k < nv; k++) inside &= cross2(v[k], v[k + 1], p[i]) > tol;
        if (!inside) memmove(p[w++], p[i], sizeof *p);
    }
    return w;
}

void sand_hull2d(const double (*p)[2], size_t m, double (*h)[2], double *area, double *perim)
{
    *area = *perim = 0;
    if (m == 0) return;
    size_t k = 0;
    for (size_t i = 0; i < m; i++) {
        while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) k--;
        memcpy(h[k++], p[i], sizeof *h);
    }
    for (size_t i = m - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross2(h[k - 2], h[k - 1], p[i]) <= 0) k--;
        memcpy(h[k++], p[i], sizeof *h);
    }
    if (k > 1) k--;   /* the last point is the first */
    for (size_t i = 0; i < k; i++) {
        const double *x = h[i], *y = h[(i + 1) % k];
        *area += 0.5 * (x[0] * y[1] - y[0] * x[1]);
        *perim += hypot(y[0] - x[0], y[1] - x[1]);
    }
}
