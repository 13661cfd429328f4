#include "config.h"
/* bench-sand.c — the benchmark aggregate in sand: every channel on, the
 * time step of the scene (period / 50), STEPS steps after the scene is
 * prepared; prints the wall time per grain-step of the stepping loop (as
 * LAMMPS's "Loop time", which also excludes the setup), and the peak
 * resident memory of the process (the build included).
 *
 *   bench-sand N SEED STEPS [KIND [THREADS]]    prints key=value lines
 *   (KIND: pca (default) or sc, bench_scene.h; THREADS: sand_sim_set_threads,
 *   default 0: OMP_NUM_THREADS). */
#include <stdio.h>
#include <sys/resource.h>
#include <time.h>

#include "bench_scene.h"
#include "sand.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 4 || argc > 6) {
        fprintf(stderr, "usage: bench-sand N SEED STEPS [KIND [THREADS]]\n");
        return 2;
    }
    bench_scene sc;
    unsigned long long steps, threads = 0;
    if (bench_scene_parse(argv[1], argv[2], argc > 4 ? argv[4] : NULL, &sc) ||
        bench_parse_size(argv[3], "STEPS", &steps) || (argc > 5 && bench_parse_size(argv[5], "THREADS", &threads)))
        return 2;
    if (bench_scene_build(&sc)) {
        fprintf(stderr, "bench-sand: %s\n", sand_errmsg());
        return 1;
    }
    sand_sim *s = sand_sim_alloc(&sc.mat);
    if (!s) {
        fprintf(stderr, "bench-sand: %s\n", sand_errmsg());
        return 1;
    }
    int rc = SAND_OK;
    for (size_t i = 0; i < sc.grains.n && rc == SAND_OK; i++)
        if (sand_sim_add_grain(s, sc.grains.x[i], sc.v[i], NULL, sc.grains.r[i]) < 0)
            rc = SAND_EINVAL;
    if (!rc)
        rc = sand_sim_set_channels(s, SAND_CH_ALL);
    if (!rc)
        rc = sand_sim_set_dt(s, sc.dt);
    if (!rc)
        rc = sand_sim_set_threads(s, (int)threads);
    if (!rc)
        rc = sand_sim_prepare(s);
    sand_energy e0;
    if (!rc)
        sand_sim_energy(s, &e0);
    double t0 = now();
    for (unsigned long long k = 0; k < steps && !rc; k++)
        rc = sand_sim_step(s);
    double wall = now() - t0;
    if (rc) {
        fprintf(stderr, "bench-sand: %s\n", sand_errmsg());
        sand_sim_free(s);
        bench_scene_free(&sc);
        return 1;
    }
    sand_energy e;
    sand_sim_energy(s, &e);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    printf("kind=%s\nn=%zu\nsteps=%llu\nthreads=%llu\ndt=%.6g\ncontacts=%zu\nwall_s=%.6f\nns_per_grain_step=%.3f\n"
           "energy_rel_drift=%.3g\npeak_rss_kb=%ld\n",
           sc.kind, sc.grains.n, steps, threads, sand_sim_dt(s), sand_sim_contact_count(s), wall,
           1e9 * wall / ((double)steps * (double)sc.grains.n),
           e.scale > 0 ? (e.total - e0.total) / e.scale : 0.0, ru.ru_maxrss);
    sand_sim_free(s);
    bench_scene_free(&sc);
    return 0;
}
