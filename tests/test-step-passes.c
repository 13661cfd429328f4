/* test-step-passes.c — a step's passes over the grains (sim_integrate.c,
 * issue 12): the first half-kick, the drift, the forces' clearing and
 * the neighbour test in one pass do what a kick then a drift do, to the
 * bit; the second half-kick, taken in the forces' gather on two threads,
 * is the kick loop's to the bit (and left to that loop where loads are
 * still to be added); symplectic Euler, which has no second kick, too.
 * Each run slips (the slips' losses and counts compared too). */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sim_internal.h"
#include "box.h"
#include "same_state.h"

/* A CCP block of 0.6 um silica, 6 x 6 x 6 cells (864 grains: above
 * SIM_PARALLEL_MIN), every channel on, random velocities of up to vmax/2
 * per component; loads on every seventh grain if asked. */
static sand_sim *block(const sand_material *m, int threads, sand_integrator integ, int loads)
{
    double r = 0.6e-4, vmax = 1e2;
    sand_grains g;
    sand_grains_init(&g);
    MUST(sand_build_ccp(&g, m, r, 6, 6, 6, 0));
    sand_sim *s = MUST_PTR(sand_sim_alloc(m));
    MUST(sand_sim_set_channels(s, SAND_CH_ALL));
    MUST(sand_sim_set_integrator(s, integ));
    if (integ == SAND_INT_EULER) MUST(sand_sim_set_steps_per_period(s, SAND_STEPS_PER_PERIOD_MIN_EULER));
    MUST(sand_sim_set_threads(s, threads));
    box_rng = 777;
    for (size_t i = 0; i < g.n; i++) {
        double v[3] = {vmax * (urand() - 0.5), vmax * (urand() - 0.5), vmax * (urand() - 0.5)};
        MUST_INDEX(sand_sim_add_grain(s, g.x[i], v, NULL, g.r[i]));
    }
    for (size_t i = 0; loads && i < g.n; i += 7) {
        double f[3] = {1e-3 * (urand() - 0.5), 0, -1e-3}, t[3] = {0, 1e-8, 0};
        MUST(sand_sim_set_grain_load(s, i, f, t));
    }
    sand_grains_free(&g);
    MUST(sand_sim_prepare(s));
    return s;
}

/* One thread against two over `steps` steps; *kicked: whether the
 * two-thread run's gather took the grains' kick at its last step. */
static void threads_compare(const sand_material *m, sand_integrator integ, int loads, uint64_t steps,
                            const char *what, int *kicked)
{
    sand_sim *a = block(m, 1, integ, loads), *b = block(m, 2, integ, loads);
    char why[128];
    int same = steps_same(a, b, steps, 25, why, sizeof why);
    *kicked = b->kicked;
    const sand_counts *c = &a->counts;
    tap_ok(same && !a->kicked && c->events[SAND_CHANNEL_ROLL] + c->events[SAND_CHANNEL_SLIDE] > 0,
           "%s: 2 threads every grain, contact, energy and count of 1 to the bit (%s; %llu made, %llu broken, "
           "%llu rolling and %llu sliding slips)", what, why, (unsigned long long)c->made,
           (unsigned long long)c->broken, (unsigned long long)c->events[SAND_CHANNEL_ROLL],
           (unsigned long long)c->events[SAND_CHANNEL_SLIDE]);
    sand_sim_free(a);
    sand_sim_free(b);
}

int main(void)
{
    tap_plan(7);
    sand_material si;
    MUST(sand_material_preset("silica", &si));

    /* One step from the prepared state, against its definition: the
     * half-kick by the forces at t = 0, then the drift by the new v. */
    sand_sim *s = block(&si, 1, SAND_INT_VERLET, 0);
    size_t n = s->n;
    double (*x1)[3] = MUST_PTR(calloc(n, sizeof *x1));
    double h = 0.5 * s->dt;
    for (size_t i = 0; i < n; i++) {
        const sand_grain *g = &s->g[i];
        double a = h * s->type_inv_m[g->type];
        for (int k = 0; k < 3; k++) {
            double v = g->v[k] + a * g->f[k];
            x1[i][k] = g->x[k] + s->dt * v;
        }
    }
    MUST(sand_sim_step(s));
    size_t off = 0;
    for (size_t i = 0; i < n; i++) off += memcmp(s->g[i].x, x1[i], sizeof x1[i]) != 0;
    tap_ok(off == 0, "one step: each of %zu grains at x + dt (v + dt/2 f/m), to the bit (%zu off)", n, off);
    sand_sim_free(s);
    free(x1);

#ifdef _OPENMP
    int kicked;
    threads_compare(&si, SAND_INT_VERLET, 0, 400, "velocity Verlet", &kicked);
    tap_ok(kicked, "velocity Verlet on 2 threads: the gather took the second half-kick");
    threads_compare(&si, SAND_INT_VERLET, 1, 400, "velocity Verlet, loads on every 7th grain", &kicked);
    tap_ok(!kicked, "with loads: the gather left the kick to the kick loop (the loads are added after it)");
    threads_compare(&si, SAND_INT_EULER, 0, 400, "symplectic Euler", &kicked);
    tap_ok(!kicked, "symplectic Euler: no kick in the gather");
#else
    for (int k = 0; k < 6; k++) tap_ok(1, "# SKIP built without OpenMP: 2 threads");
#endif
    return tap_done();
}
