/* bench_scene.h — the benchmark's scene, shared by both sides: N grains
 * of 0.6 um silica, each with a small random velocity (uniform in +-V0
 * per component, from the same seed), dt = period / 50; either a PCA
 * (KIND "pca": a tree, about one contact per grain) or a dense aggregate
 * (KIND "sc": the simple cubic block of the cube of N rounded down,
 * touching at the equilibrium overlap delta0: 6 (1 - 1/m) contacts per
 * grain, 5.5 to 5.8, where the per-contact cost dominates). */
#ifndef SAND_BENCH_SCENE_H
#define SAND_BENCH_SCENE_H

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sand.h"

#define BENCH_RADIUS 0.6e-4      /* [cm] PD08's grains */
#define BENCH_V0 1.0             /* [cm/s] well below the pair's v_crit, 13.3 cm/s (sand_pair.v_crit): the aggregate holds */
#define BENCH_STEPS_PER_PERIOD 50.0 /* as SAND_STEPS_PER_PERIOD_DEFAULT */

typedef struct bench_scene {
    const char *kind;            /* "pca" or "sc" */
    size_t n;
    uint64_t seed;
    double r, dt;
    sand_material mat;
    sand_pair pair;
    sand_grains grains;
    double (*v)[3];
} bench_scene;

static inline int bench_parse_size(const char *s, const char *what, unsigned long long *out)
{
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 10);
    if (errno || end == s || *end || s[0] == '-') {
        fprintf(stderr, "bench: %s must be a non-negative integer, got '%s'\n", what, s);
        return 2;
    }
    *out = v;
    return 0;
}

static inline int bench_scene_parse(const char *n, const char *seed, const char *kind, bench_scene *sc)
{
    sc->kind = kind ? kind : "pca";
    if (strcmp(sc->kind, "pca") && strcmp(sc->kind, "sc")) {
        fprintf(stderr, "bench: KIND must be pca or sc, got '%s'\n", sc->kind);
        return 2;
    }
    unsigned long long nn, ss;
    if (bench_parse_size(n, "N", &nn) || bench_parse_size(seed, "SEED", &ss))
        return 2;
    if (nn < 2) {
        fprintf(stderr, "bench: N must be >= 2\n");
        return 2;
    }
    sc->n = (size_t)nn;
    sc->seed = ss;
    return 0;
}

static inline int bench_scene_build(bench_scene *sc)
{
    sc->r = BENCH_RADIUS;
    sc->v = NULL;
    sand_grains_init(&sc->grains);
    int rc = sand_material_preset("silica", &sc->mat);
    if (!rc)
        rc = sand_pair_init(&sc->pair, &sc->mat, sc->r, sc->r);
    if (!rc && !strcmp(sc->kind, "pca"))
        rc = sand_build_pca(&sc->grains, &sc->mat, sc->r, sc->n, sc->seed);
    if (!rc && !strcmp(sc->kind, "sc")) {
        size_t m = 1;
        while ((m + 1) * (m + 1) * (m + 1) <= sc->n) m++;
        double d = 2 * sc->r - sc->pair.delta0;   /* at rest: the equilibrium overlap */
        for (size_t i = 0; i < m && !rc; i++)
            for (size_t j = 0; j < m && !rc; j++)
                for (size_t k = 0; k < m && !rc; k++) {
                    double x[3] = {d * (double)i, d * (double)j, d * (double)k};
                    rc = sand_grains_add(&sc->grains, x, sc->r);
                }
        sc->n = sc->grains.n;
    }
    if (rc)
        return rc;
    sc->dt = sc->pair.period / BENCH_STEPS_PER_PERIOD;
    sc->v = malloc(sc->n * sizeof *sc->v);
    if (!sc->v)
        return sand_error(SAND_ENOMEM, "bench: out of memory");
    sand_rng rng;
    sand_rng_seed(&rng, sc->seed ^ 0x5eedULL);
    for (size_t i = 0; i < sc->n; i++)
        for (int k = 0; k < 3; k++)
            sc->v[i][k] = BENCH_V0 * (2 * sand_rng_uniform(&rng) - 1);
    return SAND_OK;
}

static inline void bench_scene_free(bench_scene *sc)
{
    sand_grains_free(&sc->grains);
    free(sc->v);
    sc->v = NULL;
}

#endif
