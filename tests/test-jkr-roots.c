/* test-jkr-roots.c — the JKR roots found SAND_ROOT_LANES contacts at a
 * time before the contacts are evaluated (sand_jkr_roots, issue 12) are,
 * bit for bit, those the normal channel finds for one contact alone from
 * the same warm start; where that search would fall back (no last root,
 * near pull-off, beyond the break) the batch leaves the contact to it.
 * Cases: roots warm-started from an overlap one step, many steps and far
 * away, over the stable branch from the break to R/4, in batches of 1 to
 * SAND_ROOT_LANES; and the SSE2 and AVX2 lanes (where the build and the
 * processor have them) against the scalar ones, the code of a build
 * without either. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sand.h"
#include "sim_channel.h"
#include "tap.h"
#include "must.h"

/* A uniform deviate in [0, 1) (xorshift64*: the same cases every run). */
static double uniform(unsigned long long *s)
{
    *s ^= *s >> 12; *s ^= *s << 25; *s ^= *s >> 27;
    return (double)((*s * 2685821657736338717ULL) >> 11) * 0x1.0p-53;
}

/* y = sqrt(a/a0) on the stable branch at delta (the foundation's root). */
static double root(const sand_pair *p, double delta)
{
    double a;
    if (sand_jkr_radius(p, delta, &a)) return 0.0;
    return sqrt(a / p->a0);
}

int main(void)
{
    tap_plan(6);
    sand_material si;
    MUST(sand_material_preset("silica", &si));
    sim_pairc pc;
    memset(&pc, 0, sizeof pc);
    MUST(sand_pair_init(&pc.p, &si, 0.6e-4, 0.6e-4));
    const sand_pair *p = &pc.p;
    enum { NL = SAND_ROOT_LANES };
    sim_contact c[NL];
    sim_pre pre[NL];
    sand_sim sim;
    memset(&sim, 0, sizeof sim);
    memset(c, 0, sizeof c);
    sim.c = c;
    sim.nc = NL;
    sim.lanes = sand_root_lanes_best();
    for (int l = 0; l < NL; l++) c[l].pc = &pc;
    /* the lanes this build and processor have, each against the scalar ones */
    static const char *const lane_name[] = {"scalar", "SSE2", "AVX2"};
    int has[3] = {0};
    for (int v = 0; v < 3; v++) {
        memset(pre, 0, sizeof pre);
        has[v] = sand_jkr_roots_lanes(&sim, pre, 0, 1, v);
    }
    long lanes_other[3] = {0}, lanes_other_same[3] = {0};

    unsigned long long s = 0x9e3779b97f4a7c15ULL;
    double lo = -p->delta_c, hi = 0.25 * p->R, d0 = p->delta0;
    long lanes_same = 0, cases = 0, common = 0, common_batched = 0, batched = 0, same = 0, fell_back_ok = 0, fell_back = 0, force_same = 0;
    for (int trial = 0; trial < 50000; trial++) {
        size_t m = 1 + (size_t)(NL * uniform(&s));
        double y_warm[NL], delta[NL];
        int near[NL];
        for (size_t l = 0; l < m; l++) {
            /* overlaps over the branch, a few just past the break */
            delta[l] = lo + (hi - lo) * pow(uniform(&s), 3) - 0.01 * d0 * (uniform(&s) < 0.02);
            double u = uniform(&s), from;
            near[l] = u < 0.5;
            if (u < 0.5) from = delta[l] + 1e-4 * d0 * (uniform(&s) - 0.5);   /* a step's change */
            else if (u < 0.8) from = delta[l] + 0.1 * d0 * (uniform(&s) - 0.5);
            else if (u < 0.95) from = lo + (hi - lo) * uniform(&s);           /* anywhere */
            else from = NAN;                                                   /* no last root */
            y_warm[l] = isnan(from) ? 0.0 : root(p, fmax(from, lo));
            c[l].y = y_warm[l];
            pre[l].delta = delta[l];
        }
        sand_jkr_roots(&sim, pre, 0, m);
        /* each kind of lanes from the same start, against the scalar ones
         * (the code of a build without SSE2) */
        sim_pre pre_s[NL], pre_v[NL];
        memcpy(pre_s, pre, sizeof pre);
        sand_jkr_roots_lanes(&sim, pre_s, 0, m, SAND_LANES_SCALAR);
        for (size_t l = 0; l < m; l++) lanes_same += memcmp(&pre_s[l].y, &pre[l].y, sizeof pre[l].y) == 0;
        for (int v = 1; v < 3; v++) {
            if (!has[v]) continue;
            memcpy(pre_v, pre, sizeof pre);
            sand_jkr_roots_lanes(&sim, pre_v, 0, m, v);
            for (size_t l = 0; l < m; l++) {
                lanes_other[v]++;
                lanes_other_same[v] += memcmp(&pre_s[l].y, &pre_v[l].y, sizeof pre_v[l].y) == 0;
            }
        }
        for (size_t l = 0; l < m; l++) {
            /* alone: the normal channel with nothing found beforehand */
            sim.npre = 0;
            c[l].y = y_warm[l];
            double F_alone = sand_channel_normal.normal(&sim, &c[l], delta[l]);
            double y_alone = c[l].y;
            cases++;
            if (pre[l].y > 0) {
                batched++;
                same += memcmp(&pre[l].y, &y_alone, sizeof y_alone) == 0;
                /* and the force from the root found beforehand */
                sim.pre = pre;
                sim.npre = NL;
                c[l].y = y_warm[l];
                double F = sand_channel_normal.normal(&sim, &c[l], delta[l]);
                force_same += memcmp(&F, &F_alone, sizeof F) == 0 && memcmp(&c[l].y, &y_alone, sizeof y_alone) == 0;
                sim.npre = 0;
            } else {
                /* left to the search alone, which falls back there to the
                 * foundation's root */
                double y_found = root(p, delta[l]);
                if (!(delta[l] < lo)) {   /* past the break the engine asks no force */
                    fell_back++;
                    fell_back_ok += memcmp(&y_found, &y_alone, sizeof y_alone) == 0;
                }
            }
            /* a step's change from a root away from pull-off (g' >= 0.6):
             * the common case, which must be found side by side */
            if (near[l] && !(delta[l] < lo) && 4 * y_alone * y_alone * y_alone - 2.0 / 3.0 >= 0.6) {
                common++;
                common_batched += pre[l].y > 0;
            }
        }
    }
    tap_ok(lanes_same == cases, "%ld of %ld roots in the scalar lanes are bit for bit those of the engine's, the %s "
           "lanes", lanes_same, cases, lane_name[sim.lanes]);
    int ok = has[SAND_LANES_SCALAR];
    char got[160] = "";
    for (int v = 1; v < 3; v++) {
        if (!has[v]) {
            snprintf(got + strlen(got), sizeof got - strlen(got), "; no %s lanes here", lane_name[v]);
            continue;
        }
        ok &= lanes_other[v] == cases && lanes_other_same[v] == cases;
        snprintf(got + strlen(got), sizeof got - strlen(got), "; %s: %ld of %ld", lane_name[v], lanes_other_same[v],
                 lanes_other[v]);
    }
    tap_ok(ok, "the SSE2 and AVX2 lanes, where this build and processor have them, bit for bit the scalar ones%s", got);
    tap_ok(same == batched, "%ld of %ld roots found side by side are bit for bit those found alone", same, batched);
    tap_ok(force_same == batched, "%ld of %ld forces from a root found beforehand are those found alone", force_same,
           batched);
    tap_ok(common == common_batched && common > 10000,
           "%ld of %ld roots a step's change from the last, away from pull-off, found side by side (%ld of %ld cases in all)",
           common_batched, common, batched, cases);
    tap_ok(fell_back_ok == fell_back && fell_back > 1000,
           "%ld of %ld left to the search alone are the foundation's root there: where it falls back (no warm start, "
           "pull-off, a far start)", fell_back_ok, fell_back);
    return tap_done();
}
