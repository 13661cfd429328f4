/* bench-ref.c — collisions per second of the reference solver for the
 * 0.6 um silica pair (equal grains, impact at 2 v_crit: a bounce through
 * touch, maximum compression and pull-off), at rtol 1e-8 and 1e-12; the
 * median of several repeats. */
#include "config.h"
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "sandref.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    sand_material m;
    sand_material_preset("silica", &m);
    sand_pair p;
    if (sand_pair_init(&p, &m, 0.6e-4, 0.6e-4)) return 1;
    sandref_config c;
    sandref_config_init(&c, &p);
    const double rtols[2] = {1e-8, 1e-12};
    enum { REPEATS = 7, PER = 200 };
    printf("# reference solver: 0.6 um silica pair, impact at 2 v_crit = %.4g cm/s; median of %d x %d collisions\n",
           2 * p.v_crit, REPEATS, PER);
    printf("%-8s %14s %10s %12s\n", "rtol", "collisions/s", "steps", "energy err");
    for (int k = 0; k < 2; k++) {
        c.rtol = rtols[k];
        double rate[REPEATS];
        sandref_result r;
        for (int rep = 0; rep < REPEATS; rep++) {
            double t0 = now();
            for (int i = 0; i < PER; i++)
                if (sandref_collide(&c, 2 * p.v_crit, &r)) {
                    fprintf(stderr, "bench-ref: %s\n", sand_errmsg());
                    return 1;
                }
            rate[rep] = PER / (now() - t0);
        }
        qsort(rate, REPEATS, sizeof rate[0], cmp);
        printf("%-8.0e %14.0f %10ld %12.2e\n", rtols[k], rate[REPEATS / 2], r.n_steps, r.E_err / r.E_in);
    }
    return 0;
}
