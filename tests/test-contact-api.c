/* test-contact-api.c — the contact law alone (contact_api.c) against the
 * engine: a pair stepped by a caller's own velocity Verlet through
 * sand_law_* follows sand_sim's trajectory to round-off, with every
 * channel on (an oblique, spinning impact that forms the contact, loses
 * its asperity energy, slips in rolling, sliding and twisting), for two
 * grains and for a grain on a wall sphere; and its dissipation, channel by
 * channel, is the engine's. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sand.h"
#include "tap.h"
#include "must.h"

typedef struct {
    const char *what;
    const char *sets[8];
    int nsets;
} case_t;

static double rel(double a, double b, double scale) { return fabs(a - b) / scale; }

static void run_case(const case_t *cs)
{
    sand_scene sc;
    MUST(sand_scene_open(&sc, "pair-equal", cs->sets, cs->nsets));
    sand_sim *sim = NULL;
    MUST(sand_scene_build(&sc, &sim));
    int wall = sand_sim_wall_count(sim) > 0;
    /* a spin about the line of centres and across it: twisting and rolling */
    MUST(sand_sim_set_grain_velocity(sim, 0, sand_sim_grain(sim, 0)->v, (double[3]){3e6, 0, 3e6}));
    MUST(sand_sim_prepare(sim));

    double radius[2] = {sand_sim_grain(sim, 0)->r, wall ? sand_sim_wall(sim, 0)->r : sand_sim_grain(sim, 1)->r};
    int is_wall[2] = {0, wall};
    /* Two grains: the law's own dt (its types' pairs are the scene's);
     * a grain on a wall: the scene's (the law counts a grain-grain pair
     * type the scene of one grain does not have). */
    sand_law *law = sand_law_new(&sc, 2, radius, is_wall, wall ? sand_sim_dt(sim) : 0.0);
    if (!law) tap_bail("sand_law_new: %s", sand_errmsg());
    double dt = sand_law_dt(law);
    tap_ok(dt == sand_sim_dt(sim), "%s: the law's time step is the engine's (%.6g s)", cs->what, dt);

    /* the caller's bodies, from the engine's at t = 0 */
    sand_law_body b[2];
    for (int k = 0; k < 2; k++) {
        const double *x = k && wall ? sand_sim_wall(sim, 0)->x : sand_sim_grain(sim, k)->x;
        const double *v = k && wall ? sand_sim_wall(sim, 0)->v : sand_sim_grain(sim, k)->v;
        memcpy(b[k].x, x, sizeof b[k].x);
        memcpy(b[k].v, v, sizeof b[k].v);
        memcpy(b[k].w, k && wall ? (double[3]){0, 0, 0} : sand_sim_grain(sim, k)->w, sizeof b[k].w);
        b[k].type = k;
    }
    int ng = wall ? 1 : 2;
    double inv_m[2], inv_I[2];
    for (int k = 0; k < ng; k++) {
        inv_m[k] = 1.0 / sand_law_mass(law, k);
        inv_I[k] = 1.0 / sand_law_inertia(law, k);
    }
    sand_law_state c;
    memset(&c, 0, sizeof c);
    int live = 0, nk = 0;
    double f[2][3], t[2][3];
    sand_law_kick kick;
    sand_law_tally acc;
    memset(&acc, 0, sizeof acc);
    MUST(sand_law_pair(law, &b[0], &b[1], 1, &c, &live, f[0], t[0], f[1], t[1], &kick, &nk, &acc));

    double err_x = 0, err_v = 0, err_w = 0;
    double sx = radius[0], sv = fabs(b[0].v[0]) + 1e-30, sw = 3e6;
    int steps = 3000, max_live = 0;
    for (int n = 0; n < steps; n++) {
        for (int k = 0; k < ng; k++)
            for (int d = 0; d < 3; d++) {
                b[k].v[d] += 0.5 * dt * inv_m[k] * f[k][d];
                b[k].w[d] += 0.5 * dt * inv_I[k] * t[k][d];
            }
        for (int k = 0; k < 2; k++)
            for (int d = 0; d < 3; d++) b[k].x[d] += dt * b[k].v[d];
        if (live) sand_law_drift(law, &c, b[0].w, wall ? NULL : b[1].w);
        MUST(sand_law_pair(law, &b[0], &b[1], 0, &c, &live, f[0], t[0], f[1], t[1], &kick, &nk, &acc));
        for (int k = 0; k < ng; k++)
            for (int d = 0; d < 3; d++) {
                b[k].v[d] += 0.5 * dt * inv_m[k] * f[k][d];
                b[k].w[d] += 0.5 * dt * inv_I[k] * t[k][d];
            }
        if (nk) MUST(sand_law_kick_apply(law, &kick, &b[0], &b[1], &acc));
        max_live |= live;

        MUST(sand_sim_step(sim));
        for (int k = 0; k < ng; k++) {
            const sand_grain *g = sand_sim_grain(sim, k);
            for (int d = 0; d < 3; d++) {
                err_x = fmax(err_x, rel(b[k].x[d], g->x[d], sx));
                err_v = fmax(err_v, rel(b[k].v[d], g->v[d], sv));
                err_w = fmax(err_w, rel(b[k].w[d], g->w[d], sw));
            }
        }
    }
    tap_ok(max_live && sand_sim_contact_count(sim) == (size_t)live,
           "%s: the contact formed and is %s in both", cs->what, live ? "live" : "broken");
    /* Round-off: the same operations in the same order, so the same bits
     * up to the last digit the sums of a step leave (1e-14 of the scale). */
    tap_ok(err_x <= 1e-14 && err_v <= 1e-12 && err_w <= 1e-12,
           "%s: %d steps through the law follow the engine (max rel. diff x %.2g, v %.2g, w %.2g)",
           cs->what, steps, err_x, err_v, err_w);
    sand_energy e;
    sand_sim_energy(sim, &e);
    for (int k = 0; k < SAND_NCHANNELS; k++) {
        const sand_channel_info *ch = sand_channel(k);
        if (!ch->has_diss) continue;
        tap_ok(fabs(acc.diss[k] - e.diss[k]) <= 1e-12 * (fabs(e.diss[k]) + 1e-30) && (e.diss[k] > 0),
               "%s: %s dissipated %.6g erg through the law, %.6g in the engine (%g events)", cs->what,
               ch->name, acc.diss[k], e.diss[k], acc.events[k]);
    }
    sand_law_free(law);
    sand_sim_free(sim);
}

int main(void)
{
    /* oblique at 40 cm/s (sticks with the asperity loss), every channel */
    static const case_t cases[] = {
        {"two grains", {"geometry.speed=40", "geometry.impact=0.3e-4", "channels.asperity.on=true",
                        "channels.asperity.h=3.3e-7"}, 4},
        {"grain on a wall sphere", {"geometry.speed=40", "geometry.impact=0.3e-4", "geometry.wall=true",
                                    "geometry.r2=1e-2", "channels.asperity.on=true",
                                    "channels.asperity.h=3.3e-7"}, 6},
    };
    for (size_t k = 0; k < sizeof cases / sizeof *cases; k++) run_case(&cases[k]);

    /* a time step coarser than the integrator's floor is refused, as by sand run */
    sand_scene sc;
    MUST(sand_scene_open(&sc, "pair-equal", NULL, 0));
    double r = 0.6e-4;
    int w = 0;
    sand_law *law = sand_law_new(&sc, 1, &r, &w, 1e-8);
    tap_ok(!law && strstr(sand_errmsg(), "floor"), "a coarse dt is refused: %s", sand_errmsg());
    sand_law_free(law);
    return tap_done();
}
