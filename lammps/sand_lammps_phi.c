/* sand_lammps_phi.c — sand-lammps-phi SCENE DUMP: the filling factor of a
 * compression run under sand-lammps, frame by frame, as sand's
 * compression observer measures it (obs_compress.c, PD08 sect. 3.1): the
 * grains' volume inside the inner cylinder (output.compression_radius) on
 * the grains' initial centroid across the axis, between the walls'
 * surfaces; its error the same with the cylinder one grain radius
 * narrower. SCENE is the exported scene (DIR/scene.cfg), DUMP its
 * frames (DIR/frames.lammpstrj: id type radius x y z ...; atoms 1..n the
 * grains in sand's order, n+1.. the walls). Prints CSV: step, travel_cm,
 * height_cm, filling_factor, filling_factor_err. The pressure is in the
 * run's thermo (the moving wall's force over S). */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sand.h"

static double phi_in(const sand_grains *all, const double *centre, int a, int u, int v, double lo, double hi, double R,
                     sand_grains *scratch)
{
    scratch->n = 0;
    for (size_t i = 0; i < all->n; i++)
        if (sand_grains_add(scratch, all->x[i], all->r[i])) return NAN;
    sand_cylinder cyl = {{0, 0, 0}, {0, 0, 0}, 2 * R, hi - lo};
    cyl.axis[a] = 1;
    cyl.c[a] = 0.5 * (lo + hi);
    cyl.c[u] = centre[0];
    cyl.c[v] = centre[1];
    double phi;
    return sand_grains_filling_factor(scratch, &cyl, 1, &phi) ? NAN : phi;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: sand-lammps-phi SCENE DUMP\n");
        return 2;
    }
    sand_scene sc;
    sand_sim *sim = NULL;
    sand_compress_opts o;
    if (sand_scene_open(&sc, argv[1], NULL, 0) || sand_scene_build(&sc, &sim) ||
        sand_scene_compress_opts(&sc, sim, &o)) {
        fprintf(stderr, "sand-lammps-phi: %s\n", sand_errmsg());
        return 2;
    }
    size_t n = sand_sim_grain_count(sim);
    int a = o.axis, u = (a + 1) % 3, v = (a + 2) % 3;
    double wr[2] = {sand_sim_wall(sim, 0)->r, sand_sim_wall(sim, 1)->r};
    FILE *f = fopen(argv[2], "r");
    if (!f) {
        fprintf(stderr, "sand-lammps-phi: %s: cannot open\n", argv[2]);
        return 2;
    }
    sand_grains g, scratch;
    sand_grains_init(&g);
    sand_grains_init(&scratch);
    double (*x)[3] = NULL, wx[2][3], centre[2] = {0, 0}, x_moving0 = NAN;
    char line[1024];
    long step = -1;
    size_t natoms = 0;
    printf("step,travel_cm,height_cm,filling_factor,filling_factor_err\n");
    while (fgets(line, sizeof line, f)) {
        if (!strncmp(line, "ITEM: TIMESTEP", 14)) {
            if (!fgets(line, sizeof line, f)) break;
            step = strtol(line, NULL, 10);
        } else if (!strncmp(line, "ITEM: NUMBER OF ATOMS", 21)) {
            if (!fgets(line, sizeof line, f)) break;
            natoms = strtoul(line, NULL, 10);
            if (natoms != n + 2) {
                fprintf(stderr, "sand-lammps-phi: %s: %zu atoms, the scene has %zu grains and 2 walls\n", argv[2],
                        natoms, n);
                return 2;
            }
            free(x);
            x = calloc(n, sizeof *x);
        } else if (!strncmp(line, "ITEM: ATOMS", 11) && x) {
            for (size_t k = 0; k < natoms && fgets(line, sizeof line, f); k++) {
                long id;
                int t;
                double r, p[3];
                if (sscanf(line, "%ld %d %lf %lf %lf %lf", &id, &t, &r, &p[0], &p[1], &p[2]) != 6) continue;
                if (id >= 1 && (size_t)id <= n) memcpy(x[id - 1], p, sizeof p);
                else if ((size_t)id == n + 1 || (size_t)id == n + 2) memcpy(wx[id - n - 1], p, sizeof p);
            }
            g.n = 0;
            for (size_t i = 0; i < n; i++) sand_grains_add(&g, x[i], sand_sim_grain(sim, i)->r);
            if (isnan(x_moving0)) {
                /* the first frame: the cylinder's axis on the centroid, as at attach */
                for (size_t i = 0; i < n; i++) {
                    centre[0] += x[i][u] / (double)n;
                    centre[1] += x[i][v] / (double)n;
                }
                x_moving0 = wx[o.moving][a];
            }
            /* the walls' surfaces facing each other (sphere apexes) */
            double s[2];
            for (int k = 0; k < 2; k++) {
                double dir = wx[1 - k][a] > wx[k][a] ? 1.0 : -1.0;
                s[k] = wx[k][a] + dir * wr[k];
            }
            double lo = fmin(s[0], s[1]), hi = fmax(s[0], s[1]);
            double phi = phi_in(&g, centre, a, u, v, lo, hi, o.inner_radius, &scratch);
            double phi2 = phi_in(&g, centre, a, u, v, lo, hi, o.inner_radius - sand_sim_grain(sim, 0)->r, &scratch);
            printf("%ld,%.10g,%.10g,%.6f,%.6f\n", step, fabs(wx[o.moving][a] - x_moving0), hi - lo, phi, fabs(phi - phi2));
        }
    }
    fclose(f);
    free(x);
    sand_grains_free(&g);
    sand_grains_free(&scratch);
    sand_sim_free(sim);
    return 0;
}
