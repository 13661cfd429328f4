/* test-scan-open.c — the scan for new contacts that tests only the open
 * neighbour-list entries (those without a contact at the last build, and
 * those a break opened since; sim_contact.c, issue 12) finds what testing
 * every grain's list finds: the same run both ways (sim->scan_all) leaves
 * every grain, every contact's state, the energies and the counts the
 * same to the last bit, on scenes where contacts break and form again
 * between two builds (an entry a break opens left out of the list fails
 * it). */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sim_internal.h"
#include "box.h"
#include "same_state.h"

/* A PCA aggregate of n grains of 0.6 um silica (every channel on) with
 * velocities of up to vmax/2 per component: branches that hit, break
 * and touch again; every list tested or the open entries alone. */
static sand_sim *aggregate(const sand_material *m, size_t n, double vmax, int all)
{
    double r = 0.6e-4;
    sand_grains g;
    sand_grains_init(&g);
    MUST(sand_build_pca(&g, m, r, n, 7));
    sand_sim *s = MUST_PTR(sand_sim_alloc(m));
    MUST(sand_sim_set_channels(s, SAND_CH_ALL));
    MUST(sand_sim_set_threads(s, 1));
    box_rng = 99;
    for (size_t i = 0; i < g.n; i++) {
        double v[3] = {vmax * (urand() - 0.5), vmax * (urand() - 0.5), vmax * (urand() - 0.5)};
        MUST_INDEX(sand_sim_add_grain(s, g.x[i], v, NULL, g.r[i]));
    }
    sand_grains_free(&g);
    s->scan_all = all;
    MUST(sand_sim_prepare(s));
    return s;
}

static void compare(sand_sim *a, sand_sim *b, uint64_t steps, const char *what)
{
    char why[128];
    uint64_t builds0 = a->counts.neighbor_builds;
    int same = steps_same(a, b, steps, 50, why, sizeof why);
    const sand_counts *c = &a->counts;
    tap_ok(same, "%s: the open entries alone and every list the same to the bit (%s)", what, why);
    tap_ok(a->open_scans >= 50 && b->open_scans == 0,
           "%s: the open entries alone served %llu of %llu scans (every list: %llu)", what,
           (unsigned long long)a->open_scans, (unsigned long long)steps, (unsigned long long)b->open_scans);
    tap_ok(c->made > 0 && c->broken > 0 && c->neighbor_builds > builds0,
           "%s: %llu contacts made, %llu broken, %llu neighbour builds", what, (unsigned long long)c->made,
           (unsigned long long)c->broken, (unsigned long long)(c->neighbor_builds - builds0));
}

int main(void)
{
    tap_plan(6);
    sand_material si;
    MUST(sand_material_preset("silica", &si));

    /* 2 m/s: the tree breaks up, its pieces hit again */
    sand_sim *a = aggregate(&si, 400, 4e2, 0), *b = aggregate(&si, 400, 4e2, 1);
    compare(a, b, 4000, "PCA aggregate at up to 2 m/s");
    sand_sim_free(a);
    sand_sim_free(b);

    /* 0.2 m/s: contacts held and rolling, a few broken and made */
    a = aggregate(&si, 400, 4e1, 0);
    b = aggregate(&si, 400, 4e1, 1);
    compare(a, b, 4000, "PCA aggregate at up to 0.2 m/s");
    sand_sim_free(a);
    sand_sim_free(b);
    return tap_done();
}
