/* test-fused.c — the fused evaluation of the common contact (sim_contact.c,
 * issue 12) gives, bit for bit, what the channel table's rows give: the
 * same run with it and without (sim->fused = 0, as SAND_FUSED=0 sets it)
 * leaves every grain, every contact's state, the energies and the counts
 * the same to the last bit, on scenes where the fused evaluation takes
 * most contacts (and hands the slipping ones' springs to the rows) and
 * the rows the rest (breaks, near-touch steps, new contacts, walls). */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sim_internal.h"
#include "box.h"
#include "same_state.h"

/* A CCP block of 0.6 um silica (4 x 4 x 4 cells, every channel on, the
 * asperity's too) with velocities of up to vmax/2 per component, beside
 * a wall sphere moving into it at 1 m/s; fused on or off. */
static sand_sim *block(const sand_material *m, double vmax, unsigned channels, int fused)
{
    double r = 0.6e-4;
    sand_grains g;
    sand_grains_init(&g);
    MUST(sand_build_ccp(&g, m, r, 4, 4, 4, 0));
    sand_sim *s = MUST_PTR(sand_sim_alloc(m));
    MUST(sand_sim_set_channels(s, channels));
    MUST(sand_sim_set_asperity(s, 2e-8, m->yield));
    MUST(sand_sim_set_threads(s, 1));
    box_rng = 4242;
    double zmax = -INFINITY;
    for (size_t i = 0; i < g.n; i++) {
        double v[3] = {vmax * (urand() - 0.5), vmax * (urand() - 0.5), vmax * (urand() - 0.5)};
        MUST_INDEX(sand_sim_add_grain(s, g.x[i], v, NULL, g.r[i]));
        zmax = fmax(zmax, g.x[i][2]);
    }
    sand_grains_free(&g);
    double R = 20 * r, xw[3] = {4 * r, 4 * r, zmax + r + R + 0.02 * r}, vw[3] = {0, 0, -100.0};
    MUST_INDEX(sand_sim_add_wall(s, xw, vw, R));
    MUST(sand_sim_prepare(s));
    s->fused = fused;
    return s;
}

/* box.h's periodic fcc block (12 contacts a grain), shrinking at 2e5 /s,
 * with every channel on but the asperity's; fused on or off. */
static sand_sim *periodic(const sand_material *m, int fused)
{
    sand_sim *s = box_crystal_unprepared(m, 0.6e-4, 2e2, 1, 2e5);
    MUST(sand_sim_set_channels(s, SAND_CH_ALL & ~SAND_CH_ASPERITY));
    MUST(sand_sim_prepare(s));
    s->fused = fused;
    return s;
}

static void compare(sand_sim *a, sand_sim *b, uint64_t steps, const char *what)
{
    char why[128];
    int same = steps_same(a, b, steps, 50, why, sizeof why);
    const sand_counts *c = &a->counts;
    tap_ok(same, "%s: fused and the rows the same to the bit (%s)", what, why);
    tap_ok(a->fused_evals > 0 && b->fused_evals == 0 && a->fused_evals < c->evals[SAND_CHANNEL_NORMAL],
           "%s: the fused evaluation took %llu of %llu evaluations, the rows the rest", what,
           (unsigned long long)a->fused_evals, (unsigned long long)c->evals[SAND_CHANNEL_NORMAL]);
    tap_ok(c->made > 0 && c->broken > 0 && c->events[SAND_CHANNEL_ROLL] + c->events[SAND_CHANNEL_SLIDE] > 0,
           "%s: between them %llu made, %llu broken, %llu rolling and %llu sliding slips", what,
           (unsigned long long)c->made, (unsigned long long)c->broken,
           (unsigned long long)c->events[SAND_CHANNEL_ROLL], (unsigned long long)c->events[SAND_CHANNEL_SLIDE]);
}

int main(void)
{
    tap_plan(7);
    sand_material si;
    MUST(sand_material_preset("silica", &si));

    /* grains at up to 0.5 m/s, a wall sphere at 1 m/s: contacts held,
     * slipping, broken and made, and wall contacts (the rows') */
    sand_sim *a = block(&si, 1e2, SAND_CH_ALL, 1), *b = block(&si, 1e2, SAND_CH_ALL, 0);
    compare(a, b, 3000, "CCP block hit by a wall sphere");
    sand_sim_free(a);
    sand_sim_free(b);

    /* a periodic fcc box, shrinking (the minimum image, the virial) */
    a = periodic(&si, 1);
    b = periodic(&si, 0);
    compare(a, b, 2000, "periodic fcc box, shrinking");
    sand_sim_free(a);
    sand_sim_free(b);

    /* a channel off: the rows take every contact */
    a = block(&si, 1e2, SAND_CH_ALL & ~SAND_CH_TWIST, 1);
    for (int k = 0; k < 20; k++) MUST(sand_sim_step(a));
    tap_ok(a->fused_evals == 0 && a->nc > 0, "twisting off: the fused evaluation takes none of %zu contacts (%llu)",
           a->nc, (unsigned long long)a->fused_evals);
    sand_sim_free(a);
    return tap_done();
}
