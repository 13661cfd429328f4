/* hull2d.h — the convex hull of points in a plane, for the compression
 * observer's cross-section (obs_compress.c). Internal to libsand. */
#ifndef SAND_HULL2D_H
#define SAND_HULL2D_H

#include <stddef.h>
#include "internal.h"

/* Points sorted by x, then y (sand_hull2d_cmp). */
SAND_INTERNAL int sand_hull2d_cmp(const double a[2], const double b[2]);

/* Drop, keeping the order, the points that cannot be vertices of the
 * hull of p[0 .. m): the new count. */
SAND_INTERNAL size_t sand_hull2d_candidates(double (*p)[2], size_t m);

/* The area and perimeter of the convex hull of the m sorted points p (its
 * vertices into h, room for 2m). */
SAND_INTERNAL void sand_hull2d(const double (*p)[2], size_t m, double (*h)[2], double *area, double *perim);

#endif
