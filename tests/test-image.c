/* test-image.c — the minimum image (sim_image, sim_internal.h) rounds
 * d / L by adding and taking away 1.5 2^52 instead of calling nearbyint
 * (issue 12): the same bits as d - L nearbyint(d / L) for separations
 * within and beyond the box, exact ties (to even), tiny, huge, signed
 * zeros, infinities and NaN, on periodic axes; an axis that is not
 * periodic leaves d as it is. */
#include "config.h"
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include "sim_internal.h"
#include "tap.h"

static double reference(double L, double d) { return d - L * nearbyint(d / L); }

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0 || (isnan(a) && isnan(b)); }

int main(void)
{
    tap_plan(3);
    sand_sim sim;
    memset(&sim, 0, sizeof sim);
    sim.periodic = 1 | 2;   /* x and y periodic, z not */
    static const double lengths[] = {1e-3, 6.1e-4, 1.0, 3.3e-5, 0.25};
    uint64_t s = 88172645463325252ULL;
    long cases = 0, equal = 0, ties = 0, ties_equal = 0;
    for (size_t li = 0; li < sizeof lengths / sizeof *lengths; li++) {
        sim.box_L[0] = lengths[li];
        sim.box_L[1] = 2 * lengths[li];
        for (long t = 0; t < 400000; t++) {
            s ^= s << 13; s ^= s >> 7; s ^= s << 17;
            double u = (double)(s >> 11) * 0x1p-53, L = sim.box_L[t & 1], d;
            switch (t % 6) {
            case 0: d = (u - 0.5) * 3 * L; break;                /* within and beyond the box */
            case 1: d = (u - 0.5) * L; break;
            case 2: d = (floor(u * 8) - 4 + 0.5) * L; break;     /* halfway (exact where L is a power of 2) */
            case 3: d = -0.0 * u; break;
            case 4: d = (u - 0.5) * 1e-30; break;
            default: d = (u - 0.5) * 1e20 * L; break;            /* far beyond 2^51 boxes */
            }
            double got = sim_image(&sim, (int)(t & 1), d), want = reference(L, d);
            cases++;
            equal += same(got, want);
            if (t % 6 == 2 && L == 0.25) {
                ties++;
                ties_equal += same(got, want);
            }
        }
    }
    static const double special[] = {0.0, -0.0, INFINITY, -INFINITY, NAN, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 0x1p51, -0x1p52};
    long sp_equal = 0, nsp = (long)(sizeof special / sizeof *special);
    sim.box_L[0] = 1.0;
    for (long i = 0; i < nsp; i++) sp_equal += same(sim_image(&sim, 0, special[i]), reference(1.0, special[i]));
    tap_ok(equal == cases && ties > 1000 && ties_equal == ties,
           "%ld of %ld images the same bits as with nearbyint (%ld of %ld exact ties)", equal, cases, ties_equal, ties);
    tap_ok(sp_equal == nsp, "%ld of %ld special separations (+-0, +-inf, NaN, halves, 2^51, 2^52) the same", sp_equal,
           nsp);
    double d = 0.7e-3;
    tap_ok(same(sim_image(&sim, 2, d), d) && same(sim_image(&sim, 2, -0.0), -0.0),
           "an axis not periodic leaves the separation as it is");
    return tap_done();
}
