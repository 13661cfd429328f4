/* box.h — what the periodic-box tests share (test-periodic.c,
 * test-box-shrink.c): a reproducible uniform draw, the periodic fcc
 * crystal, and a scene refused with the field named. */
#ifndef SAND_TEST_BOX_H
#define SAND_TEST_BOX_H

#include <math.h>
#include <stdint.h>
#include <string.h>
#include "sand.h"
#include "tap.h"
#include "must.h"

/* xorshift64: the same draws on every machine */
static uint64_t box_rng = 88172645463325252ULL;
static inline double urand(void)
{
    box_rng ^= box_rng << 13;
    box_rng ^= box_rng >> 7;
    box_rng ^= box_rng << 17;
    return (double)(box_rng >> 11) * 0x1p-53;
}

/* A 6 x 6 x 4 cell fcc block of grains of radius r at the JKR rest
 * overlap filling a periodic box in x, y and z (12 contacts a grain), the
 * box shifted by a/4 so that no grain lies on its face; velocities drawn
 * in [-vmax/2, vmax/2) per component; not yet prepared (box_crystal
 * prepares it). */
static inline sand_sim *box_crystal_unprepared(const sand_material *m, double r, double vmax, int threads,
                                               double rate)
{
    sand_pair p;
    MUST(sand_pair_init(&p, m, r, r));
    sand_grains g;
    sand_grains_init(&g);
    MUST(sand_build_ccp(&g, m, r, 6, 6, 4, 0));
    double a = sqrt(2.0) * (2 * r - p.delta0), L[3] = {6 * a, 6 * a, 4 * a}, lo[3] = {-a / 4, -a / 4, -a / 4};
    sand_sim *s = MUST_PTR(sand_sim_alloc(m));
    MUST(sand_sim_set_periodic(s, 7, L, lo));
    MUST(sand_sim_set_threads(s, threads));
    if (rate > 0) MUST(sand_sim_set_strain_rate(s, rate));
    box_rng = 12345;
    for (size_t i = 0; i < g.n; i++) {
        double v[3] = {vmax * (urand() - 0.5), vmax * (urand() - 0.5), vmax * (urand() - 0.5)};
        MUST_INDEX(sand_sim_add_grain(s, g.x[i], v, NULL, g.r[i]));
    }
    sand_grains_free(&g);
    return s;
}

static inline sand_sim *box_crystal(const sand_material *m, double r, double vmax, int threads, double rate)
{
    sand_sim *s = box_crystal_unprepared(m, r, vmax, threads, rate);
    MUST(sand_sim_prepare(s));
    return s;
}

/* The built-in scene with n --set overrides is refused (SAND_EINVAL) with
 * a one-line message that holds `field`. */
static inline void box_scene_refused(const char *scene, const char *const *sets, int n, const char *field)
{
    sand_scene sc;
    sand_sim *s = NULL;
    int rc = sand_scene_open(&sc, scene, sets, n);
    if (!rc) rc = sand_scene_build(&sc, &s);
    const char *msg = rc ? sand_errmsg() : "";
    tap_ok(rc == SAND_EINVAL && strstr(msg, field) && !strchr(msg, '\n'), "%s --set %s: %s", scene, sets[n - 1],
           rc ? msg : "accepted");
    sand_sim_free(s);
}

#endif
