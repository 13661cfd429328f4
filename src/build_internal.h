/* build_internal.h — shared by the builder files only (not public). */
#ifndef SAND_BUILD_INTERNAL_H
#define SAND_BUILD_INTERNAL_H

#include "sand.h"

/* The JKR equilibrium overlap of grains r1, r2 (r2 = SAND_FLAT: a wall)
 * of material m, checking the arguments. */
int sand_build_delta0(const sand_material *m, double r1, double r2,
                      double *delta0);

#endif
