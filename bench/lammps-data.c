#include "config.h"
/* lammps-data.c — write a ballistic aggregate (sand_build_pca) as a LAMMPS
 * data file (atom_style sphere, cgs units), with the same small random
 * velocities bench-sand gives it, so both codes run the same scene.
 *
 *   lammps-data N SEED FILE [KIND]    prints the pair constants the input
 *                              script needs as key=value lines on stdout
 *                              (KIND: pca or sc, bench_scene.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_scene.h"
#include "sand.h"

int main(int argc, char **argv)
{
    if (argc != 4 && argc != 5) {
        fprintf(stderr, "usage: lammps-data N SEED FILE [KIND]\n");
        return 2;
    }
    bench_scene sc;
    if (bench_scene_parse(argv[1], argv[2], argc > 4 ? argv[4] : NULL, &sc))
        return 2;
    if (bench_scene_build(&sc)) {
        fprintf(stderr, "lammps-data: %s\n", sand_errmsg());
        return 1;
    }
    /* write under a temporary name, rename when complete */
    size_t len = strlen(argv[3]) + 8;
    char *tmp = malloc(len);
    if (!tmp)
        return 1;
    snprintf(tmp, len, "%s.tmp", argv[3]);
    FILE *f = fopen(tmp, "w");
    if (!f) {
        fprintf(stderr, "lammps-data: %s: %s\n", tmp, strerror(errno));
        free(tmp);
        return 1;
    }
    const sand_grains *g = &sc.grains;
    double lo[3], hi[3];
    for (int k = 0; k < 3; k++) {
        lo[k] = hi[k] = g->x[0][k];
        for (size_t i = 1; i < g->n; i++) {
            if (g->x[i][k] < lo[k]) lo[k] = g->x[i][k];
            if (g->x[i][k] > hi[k]) hi[k] = g->x[i][k];
        }
        lo[k] -= 20 * sc.r; /* room for the grains to move in a short run */
        hi[k] += 20 * sc.r;
    }
    fprintf(f, "sand %s aggregate: %zu grains of %g cm %s, seed %llu (cgs)\n\n", sc.kind,
            g->n, sc.r, sc.mat.name, (unsigned long long)sc.seed);
    fprintf(f, "%zu atoms\n1 atom types\n\n", g->n);
    fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n",
            lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
    fprintf(f, "Atoms # sphere\n\n");
    for (size_t i = 0; i < g->n; i++)
        fprintf(f, "%zu 1 %.17g %.17g %.17g %.17g %.17g\n", i + 1, 2 * g->r[i], sc.mat.rho,
                g->x[i][0], g->x[i][1], g->x[i][2]);
    fprintf(f, "\nVelocities\n\n");
    for (size_t i = 0; i < g->n; i++)
        fprintf(f, "%zu %.17g %.17g %.17g 0 0 0\n", i + 1, sc.v[i][0], sc.v[i][1], sc.v[i][2]);
    int bad = ferror(f);
    if (fclose(f) || bad || rename(tmp, argv[3])) {
        fprintf(stderr, "lammps-data: cannot write %s\n", argv[3]);
        remove(tmp);
        free(tmp);
        return 1;
    }
    free(tmp);
    const sand_pair *p = &sc.pair;
    printf("n=%zu\nradius=%.17g\nE=%.17g\nnu=%.17g\ngamma=%.17g\nrho=%.17g\n", g->n, sc.r,
           sc.mat.E, sc.mat.nu, sc.mat.gamma, sc.mat.rho);
    printf("dt=%.17g\nk_roll=%.17g\nperiod=%.17g\nskin=%.17g\n", sc.dt, p->k_roll, p->period,
           0.2 * sc.r);
    bench_scene_free(&sc);
    return 0;
}
