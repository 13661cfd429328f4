/* export_lammps.c — a scene as a LAMMPS run of sand's contact law
 * (`sand export-lammps SCENE DIR`, lammps/): DIR/scene.cfg (the resolved
 * scene: pair_style sand reads its material, channels and time
 * settings), DIR/data.sand (grains and wall spheres as atoms, in sand's
 * order: grain i is atom i + 1, wall k atom n + k + 1; one atom type per
 * grain radius and per wall radius) and DIR/in.sand (the input deck:
 * sand's masses, time step and neighbour skin, walls moving at their
 * speed, the scene's duration and thermo rows of sand's energy terms).
 * Planes have no atom: such scenes are refused. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sand.h"

#define EXPORT_MAX_TYPES 64

typedef struct export_types {
    int n;
    double r[EXPORT_MAX_TYPES];
    int wall[EXPORT_MAX_TYPES];
} export_types;

/* The atom type (1-based) of a body of radius r. */
static int type_of(export_types *t, double r, int wall)
{
    for (int k = 0; k < t->n; k++)
        if (t->r[k] == r && t->wall[k] == wall) return k + 1;
    if (t->n == EXPORT_MAX_TYPES) return -1;
    t->r[t->n] = r;
    t->wall[t->n] = wall;
    return ++t->n;
}

static int write_data(FILE *fp, const sand_scene *s, const sand_sim *sim, export_types *ty, const int *gtype,
                      const int *wtype, double travel)
{
    size_t n = sand_sim_grain_count(sim), nw = sand_sim_wall_count(sim);
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < n + nw; i++) {
        const double *x = i < n ? sand_sim_grain(sim, i)->x : sand_sim_wall(sim, i - n)->x;
        for (int d = 0; d < 3; d++) { lo[d] = fmin(lo[d], x[d]); hi[d] = fmax(hi[d], x[d]); }
    }
    /* The box: every centre, with room for the walls' travel (LAMMPS
     * shrink-wraps it as the run goes, never below it: boundary m m m). */
    double pad = travel;
    for (int k = 0; k < ty->n; k++) pad = fmax(pad, ty->wall[k] ? 0.0 : 4.0 * ty->r[k]);
    fprintf(fp, "LAMMPS data file: sand scene %s (sand %s export-lammps), cgs\n\n", s->name, sand_version());
    fprintf(fp, "%zu atoms\n%d atom types\n\n", n + nw, ty->n);
    const char *ax[3] = {"x", "y", "z"};
    for (int d = 0; d < 3; d++)
        fprintf(fp, "%.17g %.17g %slo %shi\n", lo[d] - pad, hi[d] + pad, ax[d], ax[d]);
    /* atom_style sphere: id type diameter density x y z (the deck sets
     * sand's masses exactly: `set type T mass`) */
    fprintf(fp, "\nAtoms # sphere\n\n");
    for (size_t i = 0; i < n + nw; i++) {
        const double *x = i < n ? sand_sim_grain(sim, i)->x : sand_sim_wall(sim, i - n)->x;
        double r = i < n ? sand_sim_grain(sim, i)->r : sand_sim_wall(sim, i - n)->r;
        int t = i < n ? gtype[i] : wtype[i - n];
        if (fprintf(fp, "%zu %d %.17g %.17g %.17g %.17g %.17g\n", i + 1, t, 2.0 * r, s->mat.rho, x[0], x[1], x[2]) < 0)
            return SAND_EIO;
    }
    fprintf(fp, "\nVelocities\n\n");
    for (size_t i = 0; i < n + nw; i++) {
        const double *v = i < n ? sand_sim_grain(sim, i)->v : sand_sim_wall(sim, i - n)->v;
        static const double zero[3] = {0, 0, 0};
        const double *w = i < n ? sand_sim_grain(sim, i)->w : zero;
        if (fprintf(fp, "%zu %.17g %.17g %.17g %.17g %.17g %.17g\n", i + 1, v[0], v[1], v[2], w[0], w[1], w[2]) < 0)
            return SAND_EIO;
    }
    return SAND_OK;
}

static int write_deck(FILE *fp, const sand_scene *s, const sand_sim *sim, const export_types *ty, const char *dir)
{
    size_t n = sand_sim_grain_count(sim), nw = sand_sim_wall_count(sim);
    double dt = sand_sim_dt(sim);
    /* sand's neighbour skin (sim_run.c): a tenth of the smallest radius,
     * and beyond four breaking distances */
    double rmin = INFINITY, dcmax = 0;
    for (int k = 0; k < ty->n; k++)
        if (!ty->wall[k]) rmin = fmin(rmin, ty->r[k]);
    for (int a = 0; a < ty->n; a++)
        for (int b = 0; b < ty->n; b++) {
            if (ty->wall[a]) continue;
            sand_pair p;
            if (sand_pair_init(&p, &s->mat, ty->r[a], ty->r[b]) == SAND_OK) dcmax = fmax(dcmax, p.delta_c);
        }
    double skin = fmax(0.1 * rmin, 4.0 * dcmax);
    long steps = (long)ceil(s->time.duration / dt - 1e-6);
    long every = s->output.csv_interval > 0 ? (long)fmax(1.0, floor(s->output.csv_interval / dt + 0.5)) : 1;
    sand_energy e;
    memset(&e, 0, sizeof e);
    sand_energy_term t[SAND_ENERGY_TERMS_MAX];
    int nt = sand_energy_terms(&e, t);

    fprintf(fp, "# in.sand — sand scene %s as a LAMMPS run of sand's contact law (sand %s export-lammps).\n",
            s->name, sand_version());
    fprintf(fp, "# Run: [mpirun -np N] sand-lammps -in %s/in.sand (paths: -var dir DIR).\n", dir);
    fprintf(fp, "# %zu grains (atoms 1-%zu, in sand's order)", n, n);
    if (nw) fprintf(fp, ", %zu wall spheres (atoms %zu-%zu)", nw, n + 1, n + nw);
    fprintf(fp, ".\n");
    fprintf(fp, "variable        dir index %s\n", dir);
    fprintf(fp, "units           cgs\natom_style      sphere\natom_modify     map array\n");
    fprintf(fp, "boundary        m m m\n");
    fprintf(fp, "newton          off        # each processor evaluates its own atoms' contacts\n");
    fprintf(fp, "comm_modify     vel yes    # the ghosts' spins turn the contact pointers\n");
    fprintf(fp, "read_data       ${dir}/data.sand\n");
    for (int k = 0; k < ty->n; k++) {
        if (ty->wall[k]) continue;
        double m = 4.0 / 3.0 * M_PI * ty->r[k] * ty->r[k] * ty->r[k] * s->mat.rho;   /* as sand_sim_add_grain */
        fprintf(fp, "set             type %d mass %.17g   # sand's grain mass\n", k + 1, m);
    }
    fprintf(fp, "group           grains type");
    for (int k = 0; k < ty->n; k++) if (!ty->wall[k]) fprintf(fp, " %d", k + 1);
    fprintf(fp, "\n");
    for (size_t k = 0; k < nw; k++) fprintf(fp, "group           wall%zu id %zu\n", k, n + k + 1);
    /* No `balance`: with it (before pair_style, so with no ghost cutoff
     * yet) a 2-rank run of cake-compress formed a wall's contact at t = 0
     * one step late; without it the ranks cut the box (wall centres
     * included) evenly, which splits a cake between two facing walls fairly. */
    fprintf(fp, "pair_style      sand ${dir}/scene.cfg\n");
    for (int k = 0; k < ty->n; k++)
        fprintf(fp, "pair_coeff      %d %d %s %.17g\n", k + 1, k + 1, ty->wall[k] ? "wall" : "grain", ty->r[k]);
    for (int a = 0; a < ty->n; a++)
        for (int b = a; b < ty->n; b++)
            if (ty->wall[a] && ty->wall[b]) fprintf(fp, "neigh_modify    exclude type %d %d\n", a + 1, b + 1);
    fprintf(fp, "neighbor        %.17g bin  # sand's skin\n", skin);
    fprintf(fp, "neigh_modify    delay 0 every 1 check yes\n");
    /* a compression scene: the moving wall's push, per window as sand's
     * observer takes it (sand-lammps-phi gives the filling factor of the
     * frames) */
    sand_compress_opts co;
    int compress = (s->observers & SAND_OBS_COMPRESSION) && nw == 2 &&
                   sand_scene_compress_opts(s, sim, &co) == SAND_OK && co.area0 > 0;
    double push = 0;
    if (compress) {
        push = sand_sim_wall(sim, co.fixed)->x[co.axis] > sand_sim_wall(sim, co.moving)->x[co.axis] ? -1.0 : 1.0;
        fprintf(fp, "fix             sandc all sand/contacts compress %zu %c %g %.17g %zu ${dir}/compression-lammps.csv\n",
                n + co.moving + 1, "xyz"[co.axis], push, co.area0, co.window);
    } else
        fprintf(fp, "fix             sandc all sand/contacts\n");
    fprintf(fp, "fix             move grains nve/sphere\n");
    if (nw) {
        fprintf(fp, "group           walls union");
        for (size_t k = 0; k < nw; k++) fprintf(fp, " wall%zu", k);
        fprintf(fp, "\nfix             wallmove walls nve/noforce   # kinematic: x += v dt\n");
    }
    fprintf(fp, "timestep        %.17g   # sand's dt (%s mode)\n", dt, sand_mode_name(sand_sim_dt_mode(sim)));
    /* thermo: sand's energy terms (series.csv's columns), contacts, and
     * each wall's position and force along its axis */
    fprintf(fp, "# thermo columns: step time");
    for (int k = 0; k < nt; k++) fprintf(fp, " %s", t[k].name);
    fprintf(fp, " contacts made broken");
    for (size_t k = 0; k < nw; k++) {
        int a = s->walls[k].axis;
        fprintf(fp, " wall%zu_%c_cm wall%zu_F%c_dyn", k, "xyz"[a], k, "xyz"[a]);
    }
    fprintf(fp, "\n");
    for (size_t k = 0; k < nw; k++) {
        int a = s->walls[k].axis;
        fprintf(fp, "variable        w%zux equal %c[%zu]\n", k, "xyz"[a], n + k + 1);
        fprintf(fp, "variable        w%zuf equal fcm(wall%zu,%c)\n", k, k, "xyz"[a]);
    }
    fprintf(fp, "thermo_style    custom step time");
    for (int k = 0; k < nt + 3; k++) fprintf(fp, " f_sandc[%d]", k + 1);
    for (size_t k = 0; k < nw; k++) fprintf(fp, " v_w%zux v_w%zuf", k, k);
    fprintf(fp, "\nthermo_modify   format float %%.17g\n");
    fprintf(fp, "thermo          %ld\n", every);
    if (compress && s->output.compression_stop > 0) {
        /* sand run stops at this pressure on the moving wall (0.1 Pa per dyn/cm^2) */
        fprintf(fp, "variable        P equal %g*v_w%zuf/%.17g*0.1   # Pa on the moving wall\n", push, co.moving,
                co.area0);
        fprintf(fp, "fix             stop all halt %ld v_P > %.17g error continue\n", every,
                s->output.compression_stop);
    }
    if (s->output.xyz_interval > 0) {
        long fe = (long)fmax(1.0, floor(s->output.xyz_interval / dt + 0.5));
        fprintf(fp, "dump            frames all custom %ld ${dir}/frames.lammpstrj id type radius x y z vx vy vz\n", fe);
        fprintf(fp, "dump_modify     frames sort id format float %%.17g\n");
    }
    if (fprintf(fp, "run             %ld\n", steps) < 0) return SAND_EIO;
    return SAND_OK;
}

int sand_scene_export_lammps(const sand_scene *s, const char *dir)
{
    sand_error_clear();
    sand_sim *sim = NULL;
    int rc = sand_scene_build(s, &sim);
    if (!rc) rc = sand_sim_prepare(sim);   /* dt, and the scene's own refusals */
    size_t n = sim ? sand_sim_grain_count(sim) : 0, nw = sim ? sand_sim_wall_count(sim) : 0;
    int *gtype = NULL, wtype[64];
    export_types ty = {0};
    double travel = 0;
    if (!rc && s->box.periodic)   /* the deck's boundary is m m m: it would drop the images */
        rc = sand_error(SAND_EINVAL, "export-lammps: %s: field 'box.periodic': a periodic box is not exported "
                        "(the deck's boundary is shrink-wrapped, m m m): expected no periodic axis", s->source);
    if (!rc && nw > 64) rc = sand_error(SAND_EINVAL, "export-lammps: %zu walls, at most 64", nw);
    for (size_t k = 0; !rc && k < nw; k++) {
        const sand_wall *w = sand_sim_wall(sim, k);
        if (w->is_plane)
            rc = sand_error(SAND_EINVAL, "export-lammps: wall %zu is a plane (radius \"flat\"), which has no LAMMPS atom: give it a "
                            "radius (a wall sphere, PD08's 100 um)", k);
        else if ((wtype[k] = type_of(&ty, w->r, 1)) < 0)
            rc = sand_error(SAND_EINVAL, "export-lammps: more than %d radii", EXPORT_MAX_TYPES);
        travel = fmax(travel, sqrt(w->v[0] * w->v[0] + w->v[1] * w->v[1] + w->v[2] * w->v[2]) * s->time.duration);
    }
    if (!rc && !(gtype = calloc(n + 1, sizeof *gtype))) rc = sand_error(SAND_ENOMEM, "out of memory (export)");
    for (size_t i = 0; !rc && i < n; i++)
        if ((gtype[i] = type_of(&ty, sand_sim_grain(sim, i)->r, 0)) < 0)
            rc = sand_error(SAND_EINVAL, "export-lammps: more than %d radii", EXPORT_MAX_TYPES);
    if (!rc) rc = sand_dir_make(dir);
    sand_file fc, fd, fi;
    int open = 0;
    if (!rc && !(rc = sand_file_open(&fc, dir, "scene.cfg"))) open |= 1;
    if (!rc && !(rc = sand_file_open(&fd, dir, "data.sand"))) open |= 2;
    if (!rc && !(rc = sand_file_open(&fi, dir, "in.sand"))) open |= 4;
    if (!rc) {
        if (sand_scene_print(s, fc.fp) || write_data(fd.fp, s, sim, &ty, gtype, wtype, travel) ||
            write_deck(fi.fp, s, sim, &ty, dir))
            rc = sand_error(SAND_EIO, "export-lammps: cannot write into %s", dir);
    }
    /* all three or, failing, none of this export's (abort after a commit
     * does nothing) */
    if (!rc) rc = sand_file_commit(&fd);
    if (!rc) rc = sand_file_commit(&fi);
    if (!rc) rc = sand_file_commit(&fc);
    if (open & 1) sand_file_abort(&fc);
    if (open & 2) sand_file_abort(&fd);
    if (open & 4) sand_file_abort(&fi);
    free(gtype);
    sand_sim_free(sim);
    return rc;
}
