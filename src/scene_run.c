/* scene_run.c — a resolved scene turned into a simulation (builders,
 * walls, channels), run, and written out (series, events, frames). */
#include "config.h"
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "cancel.h"
#include "checkpoint.h"
#include "output_internal.h"

/* ------------------------------------------------------------------ */
/* Building.                                                           */

/* The grains of the scene (positions; velocities for pairs and files). */
static int scene_grains(const sand_scene *s, sand_grains *g, double (**vel)[3], double (**omega)[3])
{
    const __typeof__(s->geometry) *G = &s->geometry;
    int rc = SAND_OK;
    *vel = NULL;
    *omega = NULL;
    switch (G->kind) {
    case SAND_GEOM_PAIR:
        rc = sand_build_pair(g, G->r1, G->r2, G->gap, G->impact);
        break;
    case SAND_GEOM_CHAIN: {
        sand_pair p;
        if ((rc = sand_build_chain(g, &s->mat, G->radius, (size_t)G->n))) break;
        if ((rc = sand_pair_init(&p, &s->mat, G->radius, G->radius))) break;
        /* PD08 sect. 3.2.2: the first grain displaced into the chain. */
        g->x[0][0] += G->displacement * p.delta0;
        break;
    }
    case SAND_GEOM_PCA:
        rc = sand_build_pca(g, &s->mat, G->radius, (size_t)G->n, s->seed);
        break;
    case SAND_GEOM_RBD:
        /* periodic along the box's lateral axes: the deposit repeats with it */
        rc = sand_build_rbd_periodic(g, &s->mat, G->radius, (size_t)G->n, G->side, G->substrate,
                                     s->box.fit ? 0 : s->box.periodic & 3, s->seed);
        break;
    case SAND_GEOM_CCP:
        rc = sand_build_ccp(g, &s->mat, G->radius, (size_t)G->nx, (size_t)G->ny, (size_t)G->nz,
                            G->rotate ? s->seed : 0);
        break;
    case SAND_GEOM_FILE: {
        size_t n;
        sand_xyz_grain *q;
        if ((rc = sand_xyz_read(G->path, G->radius, &n, &q))) break;
        *vel = malloc(n * sizeof **vel);
        *omega = malloc(n * sizeof **omega);
        if (!*vel || !*omega) rc = sand_error(SAND_ENOMEM, "out of memory");
        for (size_t k = 0; k < n && !rc; k++) {
            rc = sand_grains_add(g, q[k].pos, q[k].radius);
            memcpy((*vel)[k], q[k].vel, sizeof q[k].vel);
            memcpy((*omega)[k], q[k].omega, sizeof q[k].omega);
        }
        free(q);
        break;
    }
    }
    if (!rc && G->kind >= SAND_GEOM_PCA && G->cut_height > 0) {
        /* PD08 sect. 3.1.1: keep the grains inside an upright cylinder
         * about the centroid. Velocities from a file follow the cut. A
         * slab (cut_diameter 0, x and y periodic: resolve_box): the
         * cylinder wider than the box's diagonal seen from the centroid. */
        double d = G->cut_diameter;
        if (!(d > 0)) d = 4 * hypot(s->box.length[0], s->box.length[1]);
        sand_cylinder cyl = {{0, 0, 0}, {0, 0, 1}, d, G->cut_height};
        sand_grains_centroid(g, cyl.c);
        size_t *kept = malloc((g->n ? g->n : 1) * sizeof *kept);
        if (!kept) rc = sand_error(SAND_ENOMEM, "out of memory");
        if (!rc) rc = sand_grains_cut_cylinder_kept(g, &cyl, kept);
        for (size_t k = 0; !rc && *vel && k < g->n; k++) {
            memmove((*vel)[k], (*vel)[kept[k]], sizeof **vel);
            memmove((*omega)[k], (*omega)[kept[k]], sizeof **omega);
        }
        free(kept);
        if (!rc && g->n == 0)
            rc = sand_error(SAND_EINVAL, "geometry: the cut cylinder %g x %g cm holds no grain",
                            cyl.diameter, cyl.height);
    }
    if (rc) {
        free(*vel);
        free(*omega);
        *vel = NULL;
        *omega = NULL;
    }
    return rc;
}

/* Place a wall against the grains: on the line through their centroid
 * along its axis, at the distance where its surface first comes within
 * `gap` of a grain surface. */
static void scene_wall_place(const sand_scene_wall *W, const sand_grains *g, double x[3])
{
    double c[3];
    sand_grains_centroid(g, c);
    int a = W->axis;
    double best = W->side > 0 ? -INFINITY : INFINITY;
    for (size_t k = 0; k < g->n; k++) {
        double rho2 = 0;
        for (int d = 0; d < 3; d++)
            if (d != a) rho2 += (g->x[k][d] - c[d]) * (g->x[k][d] - c[d]);
        double reach = W->radius + g->r[k] + W->gap, t, h;
        if (isinf(W->radius)) {
            /* a plane: its surface `gap` from the outermost grain surface */
            h = g->r[k] + W->gap;
        } else {
            if (rho2 >= reach * reach) continue; /* this grain lies beside the wall */
            h = sqrt(reach * reach - rho2);
        }
        t = W->side > 0 ? g->x[k][a] + h : g->x[k][a] - h;
        best = W->side > 0 ? fmax(best, t) : fmin(best, t);
    }
    memcpy(x, c, sizeof c);
    x[a] = best;
}

int sand_scene_apply_settings(const sand_scene *s, sand_sim *sim)
{
    int rc;
    if ((rc = sand_sim_set_channels(sim, sand_scene_channels(s))) || (rc = sand_scene_channel_params(s, sim)))
        return rc;
    if ((rc = sand_sim_set_integrator(sim, s->time.integrator)) ||
        (rc = sand_sim_set_steps_per_period(sim, s->time.steps_per_period)) ||
        (rc = sand_sim_set_allow_coarse(sim, s->time.allow_coarse)) ||
        (rc = sand_sim_set_threads(sim, (int)s->time.threads)) ||
        (s->time.dt > 0 && (rc = sand_sim_set_dt(sim, s->time.dt))) ||
        (s->box.periodic && !s->box.fit &&
         (rc = sand_sim_set_periodic(sim, s->box.periodic, s->box.length, s->box.origin))) ||
        (s->box.strain_rate > 0 && (rc = sand_sim_set_strain_rate(sim, s->box.strain_rate))))
        return rc;
    return SAND_OK;
}

/* A fitted box (box.fit): on the periodic axes a cube whose side is the
 * largest span of the centres plus 4 r_max, centred on them, so that the
 * nearest images' surfaces start 2 r_max apart: no contact crosses the
 * boundary at t = 0 and the grains meet their images only once the box
 * has shrunk (Kataoka et al. 2013's start: one aggregate in a box that
 * holds it). */
static void scene_box_fit(const sand_scene *s, const sand_grains *g, double len[3], double org[3])
{
    double lo[3], hi[3], rmax = 0, side = 0;
    for (int k = 0; k < 3; k++) lo[k] = INFINITY, hi[k] = -INFINITY;
    for (size_t i = 0; i < g->n; i++) {
        rmax = fmax(rmax, g->r[i]);
        for (int k = 0; k < 3; k++) lo[k] = fmin(lo[k], g->x[i][k]), hi[k] = fmax(hi[k], g->x[i][k]);
    }
    for (int k = 0; k < 3; k++)
        if (s->box.periodic >> k & 1) side = fmax(side, hi[k] - lo[k] + 4 * rmax);
    for (int k = 0; k < 3; k++) {
        len[k] = s->box.periodic >> k & 1 ? side : 0;
        org[k] = s->box.periodic >> k & 1 ? 0.5 * (lo[k] + hi[k]) - 0.5 * side : 0;
    }
}

/* The grains start inside the periodic box (the engine refuses them
 * too, without the scene's field names). */
static int scene_box_check(const sand_scene *s, const sand_grains *g, const double len[3], const double org[3])
{
    for (int k = 0; k < 3; k++) {
        if (!(s->box.periodic >> k & 1)) continue;
        double lo = org[k], hi = lo + len[k];
        for (size_t i = 0; i < g->n; i++)
            if (!(g->x[i][k] >= lo && g->x[i][k] < hi))
                return sand_error(SAND_EINVAL, "%s: field 'box.origin_%c': grain %zu at %c = %g cm lies outside "
                                  "the box [%g, %g) cm: expected box.origin_%c and box.length_%c around every grain",
                                  s->source, "xyz"[k], i, "xyz"[k], g->x[i][k], lo, hi, "xyz"[k], "xyz"[k]);
    }
    return SAND_OK;
}

int sand_scene_build(const sand_scene *s, sand_sim **out)
{
    *out = NULL;
    sand_grains g;
    sand_grains_init(&g);
    double (*vel)[3], (*omega)[3];
    int rc = scene_grains(s, &g, &vel, &omega);
    if (rc) return rc;
    sand_sim *sim = NULL;
    double box_len[3], box_org[3];
    memcpy(box_len, s->box.length, sizeof box_len);
    memcpy(box_org, s->box.origin, sizeof box_org);
    if (s->box.fit && g.n) scene_box_fit(s, &g, box_len, box_org);
    if ((rc = scene_box_check(s, &g, box_len, box_org))) goto out;
    sim = sand_sim_alloc(&s->mat);
    if (!sim) {
        rc = SAND_ENOMEM;
        goto out;
    }
    const __typeof__(s->geometry) *G = &s->geometry;
    if (G->kind == SAND_GEOM_PAIR) {
        sand_pair p;
        if ((rc = sand_pair_init(&p, &s->mat, G->r1, G->r2))) goto out;
        /* Relative approach speed shared in the centre-of-mass frame. */
        double v1 = G->r2_wall ? G->speed : G->speed * p.m2 / (p.m1 + p.m2);
        double v2 = G->r2_wall ? 0.0 : -G->speed * p.m1 / (p.m1 + p.m2);
        if (isinf(G->r2)) {
            /* A flat: sand_build_pair put grain 1 at (r1 + gap, b, 0) in
             * front of the plane x = 0; it moves along -x. */
            long k = sand_sim_add_grain(sim, g.x[0], (double[3]){-G->speed, 0, 0}, NULL, g.r[0]);
            if (k < 0) { rc = (int)-k; goto out; }
            k = sand_sim_add_plane(sim, (double[3]){0, 0, 0}, (double[3]){1, 0, 0}, NULL);
            if (k < 0) { rc = (int)-k; goto out; }
        } else {
            long k = sand_sim_add_grain(sim, g.x[0], (double[3]){v1, 0, 0}, NULL, g.r[0]);
            if (k < 0) { rc = (int)-k; goto out; }
            if (G->r2_wall)
                k = sand_sim_add_wall(sim, g.x[1], NULL, g.r[1]);
            else
                k = sand_sim_add_grain(sim, g.x[1], (double[3]){v2, 0, 0}, NULL, g.r[1]);
            if (k < 0) { rc = (int)-k; goto out; }
        }
    } else {
        for (size_t k = 0; k < g.n; k++) {
            long q = sand_sim_add_grain(sim, g.x[k], vel ? vel[k] : NULL, omega ? omega[k] : NULL, g.r[k]);
            if (q < 0) { rc = (int)-q; goto out; }
        }
        for (int k = 0; k < s->n_walls; k++) {
            const sand_scene_wall *W = &s->walls[k];
            double x[3], v[3] = {0, 0, 0};
            scene_wall_place(W, &g, x);
            if (!isfinite(x[W->axis])) {
                rc = sand_error(SAND_EINVAL, "walls[%d]: no grain lies in front of the wall", k);
                goto out;
            }
            v[W->axis] = -W->side * W->speed; /* towards the grains */
            long q;
            if (isinf(W->radius)) {
                /* a plane perpendicular to its axis, facing the grains */
                double n[3] = {0, 0, 0};
                n[W->axis] = -W->side;
                q = sand_sim_add_plane(sim, x, n, v);
            } else
                q = sand_sim_add_wall(sim, x, v, W->radius);
            if (q < 0) { rc = (int)-q; goto out; }
            if (W->mass > 0) {
                /* driven along its axis, the force towards the grains */
                double ax[3] = {0, 0, 0};
                ax[W->axis] = -W->side;
                if ((rc = sand_sim_set_wall_mass(sim, (size_t)q, W->mass, ax, W->force))) goto out;
            }
        }
    }
    rc = sand_scene_apply_settings(s, sim);
    if (!rc && s->box.fit) rc = sand_sim_set_periodic(sim, s->box.periodic, box_len, box_org);
out:
    free(vel);
    free(omega);
    sand_grains_free(&g);
    if (rc) {
        sand_sim_free(sim);
        return rc;
    }
    *out = sim;
    return SAND_OK;
}

/* ------------------------------------------------------------------ */
/* The scene's observers, as `sand run` and the validation attach them.  */

int sand_scene_response_opts(const sand_scene *s, const sand_sim *sim, sand_response_opts *o)
{
    sand_error_clear();
    memset(o, 0, sizeof *o);
    if (sand_sim_grain_count(sim) == 0) return sand_error(SAND_EINVAL, "response: the scene has no grains");
    /* The threshold in units of delta0 of two grains like grain 0. */
    sand_pair p;
    double r0 = sand_sim_grain(sim, 0)->r;
    int rc = sand_pair_init(&p, &s->mat, r0, r0);
    if (rc) return rc;
    o->threshold = s->output.response_threshold * p.delta0;
    o->skip = (size_t)s->output.response_skip;
    o->far_fraction = s->output.response_far;
    if (s->n_walls > 0) {
        /* Distance from wall 0's initial surface facing the grains. */
        const sand_wall *w = sand_sim_wall(sim, 0);
        const sand_scene_wall *W = &s->walls[0];
        o->plane = 1;
        memcpy(o->origin, w->x, sizeof o->origin);
        if (!w->is_plane) o->origin[W->axis] -= W->side * w->r;
        o->normal[W->axis] = -W->side;
    } else {
        /* From grain 0's initial centre (a chain: the launched grain). */
        memcpy(o->origin, sand_sim_grain(sim, 0)->x, sizeof o->origin);
    }
    return SAND_OK;
}

int sand_scene_compress_opts(const sand_scene *s, const sand_sim *sim, sand_compress_opts *o)
{
    sand_error_clear();
    memset(o, 0, sizeof *o);
    if (s->n_walls != 2 || sand_sim_wall_count(sim) != 2)
        return sand_error(SAND_EINVAL, "compression: the scene needs two walls");
    /* The moving wall: the first with a speed (PD08: one fixed, one moving). */
    o->moving = s->walls[0].speed != 0 && s->walls[1].speed == 0 ? 0 : 1;
    o->fixed = 1 - o->moving;
    o->axis = s->walls[o->moving].axis;
    o->window = (size_t)s->output.compression_window;
    o->inner_radius = s->output.compression_radius;
    o->start_contacts = (size_t)s->output.compression_start;
    o->stop_pressure = s->output.compression_stop;
    if (s->geometry.cut_diameter > 0)
        o->area0 = 0.25 * M_PI * s->geometry.cut_diameter * s->geometry.cut_diameter;
    return SAND_OK;
}

/* ------------------------------------------------------------------ */
/* Running and writing.                                                */

/* The files of a run, in the order they are opened (a resumed run opens
 * the same ones in the same order). */
enum { RUN_SCENE, RUN_SERIES, RUN_EVENTS, RUN_FRAMES, RUN_RESPONSE, RUN_SOUND, RUN_COMPRESS, RUN_PVD, RUN_NFILES };
static const char *const run_file_names[RUN_NFILES] = {"scene.cfg",    "series.csv",     "events.csv",
                                                       "frames.xyz",   "response.csv",   "soundspeed.csv",
                                                       "compression.csv", "frames.pvd"};
/* The ParaView frames (output.vtp), written whole one by one: frame k. */
#define RUN_VTP_NAME "frames-%06ld.vtp"

typedef struct scene_run {
    const sand_scene *s;
    const sand_run_opts *opt;
    const char *dir;
    sand_output_info info;
    char run[20];           /* the run id: a hash of the resolved scene */
    char source[SAND_SCENE_PATH_MAX]; /* the scene's source, as the headers name it */
    sand_outset set;
    FILE *fp[RUN_NFILES];   /* NULL: not written */
    sand_event_log *events; /* the events.csv writer (joins slip episodes) */
    sand_response *resp;    /* first-response times (observer "response") */
    sand_compress *comp;    /* the compression curve (observer "compression") */
    sand_boxcomp *boxcomp;  /* the same in a shrinking periodic box */
    int ncol;
    double *row;
    double t_last_row;      /* time of the last series row */
    double steps;           /* the run's steps, duration / dt */
    double t_wall0;         /* wall-clock start */
    double last_print;
    uint64_t progress_calls, between_calls;
    uint64_t step0;         /* the step the run (or its resumption) started at */
    int estimated;          /* the time estimate printed */
    int resumed;            /* the checkpoint's state restored */
    double ck_t_next;       /* next checkpoint by simulated time */
    double ck_wall_last;    /* last checkpoint by wall clock */
    double ck_t;            /* time of the latest checkpoint; < 0: none */
    long vtp_frames;        /* ParaView frames written */
    double pressure;        /* the last compression row's, for the progress line */
} scene_run;

static double wall_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint64_t run_step_of(const sand_sim *sim)
{
    sand_counts c;
    sand_sim_counts(sim, &c);
    return c.steps;
}

/* A span of seconds as people read it. */
static void fmt_span(char *buf, size_t len, double sec)
{
    if (sec < 120) snprintf(buf, len, "%.0f s", sec);
    else if (sec < 7200) snprintf(buf, len, "%.0f min", sec / 60);
    else if (sec < 2 * 86400) snprintf(buf, len, "%.1f h", sec / 3600);
    else if (sec < 2 * 3.156e7) snprintf(buf, len, "%.0f days", sec / 86400);
    else snprintf(buf, len, "%.3g years", sec / 3.156e7);
}

/* Whether fp's last write failed: the message names the file. */
static int run_write_error(const scene_run *r, int k)
{
    return sand_error(SAND_EIO, "%s: %s", sand_outset_path(&r->set, r->fp[k]), sand_errmsg());
}

/* The filling factor inside the cut cylinder between the first two walls. */
static double run_filling(const scene_run *r, const sand_sim *sim)
{
    const sand_scene *s = r->s;
    if (s->n_walls < 2 || !(s->geometry.cut_diameter > 0)) return NAN;
    const sand_wall *w0 = sand_sim_wall(sim, 0), *w1 = sand_sim_wall(sim, 1);
    int a = s->walls[0].axis;
    if (s->walls[1].axis != a) return NAN;
    /* Surfaces on the axis through the wall centres (the cake's axis). */
    double r0 = w0->is_plane ? 0.0 : w0->r, r1 = w1->is_plane ? 0.0 : w1->r;  /* a plane: x is on it */
    double lo = w0->x[a] < w1->x[a] ? w0->x[a] + r0 : w1->x[a] + r1;
    double hi = w0->x[a] < w1->x[a] ? w1->x[a] - r1 : w0->x[a] - r0;
    if (!(hi > lo)) return NAN;
    sand_cylinder cyl = {{w0->x[0], w0->x[1], w0->x[2]}, {0, 0, 0}, s->geometry.cut_diameter, hi - lo};
    cyl.axis[a] = 1;
    cyl.c[a] = 0.5 * (lo + hi);
    sand_grains g;
    sand_grains_init(&g);
    double phi = NAN;
    size_t n = sand_sim_grain_count(sim);
    for (size_t k = 0; k < n; k++) {
        const sand_grain *q = sand_sim_grain(sim, k);
        if (sand_grains_add(&g, q->x, q->r)) goto out;
    }
    if (sand_grains_filling_factor(&g, &cyl, 0, &phi)) phi = NAN;
out:
    sand_grains_free(&g);
    return phi;
}

static int run_sample(const sand_sim *sim, const sand_event *ev, void *ctx)
{
    (void)ev;
    scene_run *r = ctx;
    const sand_scene *s = r->s;
    int c = 0;
    r->row[c++] = sand_sim_time(sim);
    if (s->observers & SAND_OBS_ENERGIES) {
        sand_energy e;
        sand_sim_energy(sim, &e);
        sand_energy_term t[SAND_ENERGY_TERMS_MAX];
        int nt = sand_energy_terms(&e, t);
        for (int k = 0; k < nt; k++) r->row[c++] = t[k].value;
    }
    if (s->observers & SAND_OBS_WALL_FORCE)
        for (int k = 0; k < s->n_walls; k++) {
            /* Positive when the grains push the wall away from them. */
            const sand_wall *w = sand_sim_wall(sim, (size_t)k);
            r->row[c++] = s->walls[k].side * w->f[s->walls[k].axis];
        }
    for (int k = 0; k < s->n_walls; k++)
        if (s->walls[k].mass > 0) r->row[c++] = sand_sim_wall(sim, (size_t)k)->travel;
    if (s->observers & SAND_OBS_CONTACTS) r->row[c++] = (double)sand_sim_contact_count(sim);
    if (s->observers & SAND_OBS_FILLING) r->row[c++] = run_filling(r, sim);
    if (s->observers & SAND_OBS_BOX) {   /* dyn/cm^2 to Pa: 0.1 */
        sand_box_state b;
        int rc = sand_sim_box(sim, &b);
        if (rc) return -rc;
        for (int k = 0; k < 3; k++) r->row[c++] = b.length[k];
        r->row[c++] = 0.1 * b.pressure;
        r->row[c++] = 0.1 * b.pressure_kin;
        r->row[c++] = b.filling;
    }
    if (sand_csv_row(r->fp[RUN_SERIES], r->ncol, r->row)) return -run_write_error(r, RUN_SERIES);
    r->t_last_row = r->row[0];
    return 0;
}

static int run_frame(const sand_sim *sim, const sand_event *ev, void *ctx)
{
    (void)ev;
    scene_run *r = ctx;
    size_t n = sand_sim_grain_count(sim);
    sand_xyz_grain *g = malloc((n ? n : 1) * sizeof *g);
    if (!g) return -sand_error(SAND_ENOMEM, "out of memory");
    for (size_t k = 0; k < n; k++) {
        const sand_grain *q = sand_sim_grain(sim, k);
        g[k].id = (long)k;
        g[k].radius = q->r;
        memcpy(g[k].pos, q->x, sizeof q->x);
        memcpy(g[k].vel, q->v, sizeof q->v);
        memcpy(g[k].omega, q->w, sizeof q->w);
    }
    double L[3], O[3];
    unsigned per = sand_sim_periodic(sim, L, O);
    int rc = sand_xyz_write_box(r->fp[RUN_FRAMES], &r->info, sand_sim_time(sim), n, g, per, L, O);
    free(g);
    return rc ? -run_write_error(r, RUN_FRAMES) : 0;
}

/* A ParaView frame, whole in its own file, and its line in frames.pvd. */
static int run_vtp(const sand_sim *sim, const sand_event *ev, void *ctx)
{
    (void)ev;
    scene_run *r = ctx;
    char name[64], path[SAND_SCENE_PATH_MAX + 128];
    snprintf(name, sizeof name, RUN_VTP_NAME, r->vtp_frames);
    FILE *fp = sand_outset_open_whole(&r->set, name);
    if (!fp) return -SAND_EIO;
    int rc = sand_vtp_write(fp, &r->info, sim);
    if (rc) {
        snprintf(path, sizeof path, "%s/%s", r->set.stage, name);
        rc = sand_error(rc, "%s: %s", path, sand_errmsg());
        fclose(fp);
        return -rc;
    }
    if ((rc = sand_outset_close_whole(&r->set, fp, name))) return -rc;
    r->vtp_frames++;
    if (sand_pvd_add(r->fp[RUN_PVD], sand_sim_time(sim), name)) return -run_write_error(r, RUN_PVD);
    return 0;
}

static int run_event(const sand_sim *sim, const sand_event *ev, void *ctx)
{
    (void)sim;
    scene_run *r = ctx;
    long j = ev->j_is_wall ? -1 - (long)ev->j : (long)ev->j;
    /* A slipping contact slips every step: one row per episode. */
    int slip = ev->kind == SAND_EV_ROLL || ev->kind == SAND_EV_SLIDE || ev->kind == SAND_EV_TWIST;
    if (sand_event_log_add(r->events, ev->step, ev->t, sand_event_kind_name(ev->kind), (long)ev->i, j, ev->energy, slip))
        return -run_write_error(r, RUN_EVENTS);
    return 0;
}

static const char *const compress_cols[] = {
    "time_s", "travel_cm", "height_cm", "force_dyn", "force_mean_dyn", "force_fixed_mean_dyn", "pressure_Pa",
    "filling_factor", "filling_factor_err", "wall_contacts", "on_curve", "area_ratio", "area_ratio_err"};
#define N_COMPRESS_COLS ((int)(sizeof compress_cols / sizeof *compress_cols))

static int run_compress_row(void *ctx, const sand_compress_row *q)
{
    scene_run *r = ctx;
    double v[N_COMPRESS_COLS] = {q->t, q->travel, q->height, q->force_max, q->force_mean, q->force_fixed_mean,
                                 q->pressure, q->phi, q->phi_err, (double)q->wall_contacts, q->on_curve,
                                 q->area_ratio, q->area_ratio_err};
    r->pressure = q->pressure;
    return sand_csv_row(r->fp[RUN_COMPRESS], N_COMPRESS_COLS, v) ? run_write_error(r, RUN_COMPRESS) : SAND_OK;
}

static int run_compress_header(scene_run *r, const sand_compress_opts *o)
{
    char what[1024];
    if (sand_compress_periodic(r->comp))
        snprintf(what, sizeof what,
                 "compression (PD08 sect. 3.1) of a cake that repeats with the periodic box across the walls' axis, "
                 "one row per window of %zu steps: force = the highest force of the grains pushing wall %zu "
                 "(moving) outwards in the window, force_mean its mean, force_fixed_mean the mean on wall %zu "
                 "(fixed); pressure = force / S, S = %.6g cm^2 (the box's cross-section); height = the gap between "
                 "the planes; filling_factor = the grains' volume between them (partial grains in part) over S "
                 "height, its error the difference from the slab a grain radius in from each plane; on_curve = 1 "
                 "from the window in which wall %zu first had %zu contacts; area_ratio = 1 (the box's "
                 "cross-section does not change)",
                 o->window, o->moving, o->fixed, sand_compress_area0(r->comp), o->moving, o->start_contacts);
    else
        snprintf(what, sizeof what,
                 "compression (PD08 sect. 3.1), one row per window of %zu steps: force = the highest force of the grains "
                 "pushing wall %zu (moving) outwards in the window, force_mean its mean, force_fixed_mean the mean on "
                 "wall %zu (fixed); pressure = force / S, S = %.6g cm^2 (%s); height = the gap between the walls' "
                 "surfaces (spheres: their apexes, D - 2R); filling_factor in the cylinder of radius %.4g cm on the "
                 "cake's axis spanning the gap (partial grains in part), its error the difference from the cylinder "
                 "one grain radius narrower; on_curve = 1 from the window in which wall %zu first had %zu contacts; "
                 "area_ratio = A/A0, A the convex hull of the projected centres of the grains in contact grown by a "
                 "grain radius, its error half the spread between the bare hull and two radii",
                 o->window, o->moving, o->fixed, sand_compress_area0(r->comp),
                 o->area0 > 0 ? "the cut cylinder's cross-section" : "the initial A", o->inner_radius, o->moving,
                 o->start_contacts);
    if (sand_csv_header(r->fp[RUN_COMPRESS], &r->info, what, N_COMPRESS_COLS, compress_cols))
        return run_write_error(r, RUN_COMPRESS);
    return SAND_OK;
}

static const char *const boxcomp_cols[] = {
    "time_s", "box_length_x_cm", "box_length_y_cm", "box_length_z_cm", "filling_factor", "pressure_Pa",
    "pressure_sd_Pa", "pressure_kin_Pa", "contacts", "coordination", "steps"};
#define N_BOXCOMP_COLS ((int)(sizeof boxcomp_cols / sizeof *boxcomp_cols))

static int run_boxcomp_row(void *ctx, const sand_boxcomp_row *q)
{
    scene_run *r = ctx;
    double v[N_BOXCOMP_COLS] = {q->t, q->length[0], q->length[1], q->length[2], q->phi, q->pressure,
                                q->pressure_sd, q->pressure_kin, (double)q->contacts, q->coordination,
                                (double)q->steps};
    r->pressure = q->pressure;
    return sand_csv_row(r->fp[RUN_COMPRESS], N_BOXCOMP_COLS, v) ? run_write_error(r, RUN_COMPRESS) : SAND_OK;
}

static int run_boxcomp_header(scene_run *r, const sand_boxcomp_opts *o)
{
    char what[768];
    snprintf(what, sizeof what,
             "compression in a periodic box shrinking at %g 1/s (Kataoka et al. 2013, Tatsuuma et al. 2023), one "
             "row each time ln(filling_factor) has grown by %g: filling_factor = grain volume / box volume and "
             "pressure = (sum m v^2 + sum_contacts f . d) / (3V) (the virial, d the minimum image), each the "
             "mean over the window's steps, pressure_sd the sd of the steps' pressures, pressure_kin the mean "
             "kinetic part; box lengths, contacts (grain-grain) and coordination (2 contacts / grains) at the "
             "window's end",
             r->s->box.strain_rate, o->dlnphi);
    if (sand_csv_header(r->fp[RUN_COMPRESS], &r->info, what, N_BOXCOMP_COLS, boxcomp_cols))
        return run_write_error(r, RUN_COMPRESS);
    return SAND_OK;
}

/* The progress line (a terminal only): the wall clock read every 64
 * steps, the line at most twice a second. */
static int run_progress(const sand_sim *sim, const sand_event *ev, void *ctx)
{
    (void)ev;
    scene_run *r = ctx;
    if (!r->opt->progress || r->progress_calls++ % 64) return 0;
    double now = wall_clock();
    if (now - r->last_print < 0.5) return 0;
    r->last_print = now;
    double t = sand_sim_time(sim), T = r->s->time.duration;
    double frac = t / T, el = now - r->t_wall0;
    /* A compression that stops at a pressure ends sooner than T, by how
     * much the pressure so far does not say: the times are upper bounds. */
    double P_stop = (r->comp || r->boxcomp) ? r->s->output.compression_stop : 0;
    char eta[32], elapsed[32], stop[80] = "";
    if (P_stop > 0) snprintf(stop, sizeof stop, " at most, P = %.3g Pa (stops at %.3g)", r->pressure, P_stop);
    if (!r->estimated && frac > 0) {
        /* The estimate, once, from the first half second of steps. */
        uint64_t steps = run_step_of(sim) - r->step0;
        fmt_span(eta, sizeof eta, el * (r->steps - (double)r->step0) / (double)(steps ? steps : 1));
        char until[80] = "";
        if (P_stop > 0) snprintf(until, sizeof until, " at most: it stops when P reaches %.3g Pa", P_stop);
        fprintf(stderr, "\r%s: about %s for the run%s (%.3g steps/s over the first %llu steps)\n", r->s->name, eta,
                until, (double)steps / el, (unsigned long long)steps);
        r->estimated = 1;
    }
    /* The rate over this process's steps: a resumed run did the steps
     * before its checkpoint in another. */
    uint64_t step = run_step_of(sim), done = step - r->step0;
    fmt_span(eta, sizeof eta, done ? el * ((double)r->steps - (double)step) / (double)done : 0);
    fmt_span(elapsed, sizeof elapsed, el);
    fprintf(stderr, "\r%s: t = %.3e s of %.3e s (%5.1f %%), %s elapsed, %s to go%s   ", r->s->name, t, T,
            100 * frac, elapsed, eta, stop);
    fflush(stderr);
    return 0;
}

static int run_state_io(scene_run *r, sand_sim *sim, sand_ckpt *k, long long *len);

/* A checkpoint of the run as it stands between two steps: the outputs
 * flushed to disk and their lengths noted, then every module's state,
 * written aside and renamed over the last checkpoint. */
static int run_checkpoint(scene_run *r, const sand_sim *sim)
{
    long long len[SAND_OUTSET_MAX] = {0};
    char tmp[SAND_SCENE_PATH_MAX + 64], final[SAND_SCENE_PATH_MAX + 64];
    snprintf(tmp, sizeof tmp, "%s/.%s.tmp", r->set.stage, SAND_CHECKPOINT_NAME);
    snprintf(final, sizeof final, "%s/%s", r->set.stage, SAND_CHECKPOINT_NAME);
    sand_ckpt k;
    int rc = sand_outset_sync(&r->set, len);
    if (!rc) rc = sand_ckpt_create(&k, tmp, r->run);
    if (rc) return rc;
    /* Writing reads the simulation only. */
    if ((rc = run_state_io(r, (sand_sim *)sim, &k, len))) {
        sand_ckpt_close(&k);
        return rc;
    }
    if ((rc = sand_ckpt_finish(&k, final))) return rc;
    r->ck_t = sand_sim_time(sim);
    return SAND_OK;
}

/* Between two steps (the last observer of each step): the caller's
 * cancel question, and the checkpoints that are due. A run stopped by a
 * signal writes a checkpoint where it stands if it writes any. */
static int run_between(const sand_sim *sim, const sand_event *ev, void *ctx)
{
    (void)ev;
    scene_run *r = ctx;
    const sand_scene *s = r->s;
    if (sand_sim_stopped(sim)) return 0;   /* an observer ended the run in this step */
    int ck = s->output.checkpoint_interval > 0 || s->output.checkpoint_wall > 0, rc;
    double t = sand_sim_time(sim);
    if (r->opt->cancel && r->opt->cancel(r->opt->cancel_ctx)) {
        if (ck && t > 0 && (rc = run_checkpoint(r, sim))) return -rc;
        if (r->ck_t >= 0)
            return -sand_error(SAND_ECANCELED, "cancelled at t = %g s; %s as it was, the checkpoint at t = %g s "
                               "kept: continue with 'sand run --resume %s'", t, r->dir, r->ck_t, r->dir);
        return -sand_error(SAND_ECANCELED, "cancelled at t = %g s; no output written", t);
    }
    if (!ck || t <= 0 || t + 1e-6 * sand_sim_dt(sim) >= s->time.duration) return 0;
    int due = s->output.checkpoint_interval > 0 && t >= r->ck_t_next;
    if (s->output.checkpoint_wall > 0 && !due && r->between_calls++ % 64 == 0)
        due = wall_clock() - r->ck_wall_last >= s->output.checkpoint_wall;
    if (!due) return 0;
    if ((rc = run_checkpoint(r, sim))) return -rc;
    while (s->output.checkpoint_interval > 0 && r->ck_t_next <= t) r->ck_t_next += s->output.checkpoint_interval;
    r->ck_wall_last = wall_clock();
    return 0;
}

/* response.csv: each grain's initial position, distance and response
 * time at each threshold; soundspeed.csv: the summary per threshold. */
static int run_write_response(scene_run *r, const sand_sim *sim)
{
    const sand_response *R = r->resp;
    const char *from = r->s->n_walls > 0 ? "from wall 0's initial surface to the grain's near surface"
                                         : "from grain 0's initial centre to the grain's centre";
    char what[768];
    /* the thresholds in the order k = 1 (nominal), 0, 2 */
    static const int order[SAND_RESPONSE_NTHR] = {1, 0, 2};
    static const char *const cols[6 + SAND_RESPONSE_NTHR + 1] = {
        "id", "x0_cm", "y0_cm", "z0_cm", "radius_cm", "distance_cm",
        "t_response_s", "t_response_x0.1_s", "t_response_x3_s", "speed_cm_s"};
    snprintf(what, sizeof what,
             "first-response time of each grain: its displacement from t = 0 first exceeds %.6g cm (%g delta0; "
             "x0.1 and x3: %.6g and %.6g cm), the crossing interpolated within the step; nan: none; distance "
             "%s; speed = distance / t_response",
             sand_response_threshold(R, 1), r->s->output.response_threshold, sand_response_threshold(R, 0),
             sand_response_threshold(R, 2), from);
    FILE *fp = r->fp[RUN_RESPONSE];
    int nc = 6 + SAND_RESPONSE_NTHR + 1;
    if (sand_csv_header(fp, &r->info, what, nc, cols)) return run_write_error(r, RUN_RESPONSE);
    size_t n = sand_response_count(R);
    for (size_t i = 0; i < n; i++) {
        double v[6 + SAND_RESPONSE_NTHR + 1];
        const double *x0 = sand_response_x0(R, i);
        v[0] = (double)i;
        memcpy(v + 1, x0, 3 * sizeof *v);
        v[4] = sand_sim_grain(sim, i)->r;
        v[5] = sand_response_distance(R, i);
        for (int k = 0; k < SAND_RESPONSE_NTHR; k++) v[6 + k] = sand_response_time(R, order[k], i);
        double t = v[6];
        v[6 + SAND_RESPONSE_NTHR] = t > 0 ? v[5] / t : NAN;
        if (sand_csv_row(fp, nc, v)) return run_write_error(r, RUN_RESPONSE);
    }
    static const char *const scol[] = {"threshold_cm", "threshold_delta0", "grains", "responded", "slope_cm_s",
                                       "front_cm_s", "far_mean_cm_s", "far_sd_cm_s", "far_responded", "far_grains",
                                       "end_speed_cm_s", "t_last_s", "far_from_cm", "median_cm_s"};
    snprintf(what, sizeof what,
             "sound speed from the first-response times (response.csv), one row per threshold: slope = least "
             "squares of distance against time over the responders past the %ld nearest grains, front = the "
             "inverse slope of time against distance over the same; far = "
             "distance / time over the responders among the farthest %g of the grains by distance, from "
             "far_from on (mean, sample sd); median = of distance / time over the responders past the skip; "
             "end = the farthest responder's distance / time; the rows' spread is the speed's sensitivity to "
             "the threshold",
             r->s->output.response_skip, r->s->output.response_far);
    fp = r->fp[RUN_SOUND];
    if (sand_csv_header(fp, &r->info, what, 14, scol)) return run_write_error(r, RUN_SOUND);
    for (int k = 0; k < SAND_RESPONSE_NTHR; k++) {
        sand_response_summary q;
        int rc = sand_response_summarize(R, k, &q);
        if (rc) return rc;
        double v[14] = {q.threshold, r->s->output.response_threshold * sand_response_factors[k], (double)q.n,
                        (double)q.responded, q.slope, q.front, q.far_mean, q.far_sd, (double)q.far_n,
                        (double)q.far_total, q.end_speed, q.t_last, q.far_from, q.median};
        if (sand_csv_row(fp, 14, v)) return run_write_error(r, RUN_SOUND);
    }
    return SAND_OK;
}

/* The run id: FNV-1a of the version, the resolved scene and, for grains
 * from a file, its bytes (the same path may hold other grains later). */
static void run_id(const sand_scene *s, const char *text, size_t len, char id[20])
{
    uint64_t h = 0xcbf29ce484222325ULL;
    const char *v = sand_version();
    for (size_t i = 0; v[i]; i++) h = (h ^ (unsigned char)v[i]) * 0x100000001b3ULL;
    for (size_t i = 0; i < len; i++) h = (h ^ (unsigned char)text[i]) * 0x100000001b3ULL;
    FILE *fp = s->geometry.kind == SAND_GEOM_FILE ? fopen(s->geometry.path, "rb") : NULL;
    if (fp) {
        int c;
        while ((c = getc(fp)) != EOF) h = (h ^ (unsigned char)c) * 0x100000001b3ULL;
        fclose(fp);
    }
    snprintf(id, 20, "%016llx", (unsigned long long)h);
}

/* Where dt comes from, for messages. */
static void run_dt_origin(const sand_scene *s, const sand_sim *sim, char *buf, size_t len)
{
    if (s->time.dt > 0) snprintf(buf, len, "time.dt");
    else
        snprintf(buf, len, "the %s mode's period %.4g s, the fastest enabled, / time.steps_per_period %g",
                 sand_mode_name(sand_sim_dt_mode(sim)), sand_sim_min_period(sim), sand_sim_steps_per_period(sim));
}

/* A run must cover its duration in whole steps, and not in so many that
 * it could not end (time.max_steps). */
static int run_steps_check(scene_run *r, const sand_sim *sim)
{
    const sand_scene *s = r->s;
    double dt = sand_sim_dt(sim), T = s->time.duration;
    char why[160];
    run_dt_origin(s, sim, why, sizeof why);
    if (T < dt * (1 - 1e-9))
        return sand_error(SAND_EINVAL,
                          "time.duration = %g s is shorter than one time step, dt = %.4g s (%s): nothing would be "
                          "simulated; set time.duration >= %.4g s%s", T, dt, why, dt,
                          s->time.dt > 0 ? ", or lower time.dt"
                                         : " (the contact period follows from material.rho, E, gamma and the "
                                           "radii)");
    r->steps = ceil(T / dt - 1e-6);   /* as sand_sim_run steps */
    char n[32];
    snprintf(n, sizeof n, r->steps < 1e10 ? "%.0f" : "%.4g", r->steps);
    if (r->steps > s->time.max_steps)
        return sand_error(SAND_EINVAL,
                          "time.duration = %g s at dt = %.4g s (%s) is %s steps, beyond time.max_steps = %g: "
                          "shorten time.duration%s, or raise time.max_steps to run it", T, dt, why, n,
                          s->time.max_steps, s->time.dt > 0 ? " or raise time.dt" : "");
    return SAND_OK;
}

/* The run's own state in a checkpoint: the scene's source (the headers
 * name it), the output files and their lengths, the time of the last
 * series row; then the simulation and the observers. On reading the
 * files are opened again at those lengths before the observers' state. */
static int run_files_io(scene_run *r, sand_ckpt *k, long long *len)
{
    int rc, n = r->set.n;
    if ((rc = SAND_CK(k, r->source)) || (rc = SAND_CK(k, r->t_last_row)) || (rc = SAND_CK(k, n))) return rc;
    if (n < 0 || n > SAND_OUTSET_MAX) return sand_error(SAND_EINVAL, "%s: %d output files: not a checkpoint", k->path, n);
    for (int i = 0; i < n; i++) {
        char name[64] = {0};
        if (!k->reading) snprintf(name, sizeof name, "%s", r->set.f[i].name);
        if ((rc = SAND_CK(k, name)) || (rc = sand_ckpt_io(k, "length", &len[i], sizeof len[i], 1))) return rc;
        if (!k->reading) continue;
        int f = 0;
        while (f < RUN_NFILES && strncmp(name, run_file_names[f], sizeof name)) f++;
        if (f == RUN_NFILES || r->fp[f])
            return sand_error(SAND_EINVAL, "%s: an output '%.63s' this run does not write", k->path, name);
        if (!(r->fp[f] = sand_outset_reopen(&r->set, run_file_names[f], len[i]))) return SAND_EIO;
    }
    /* The ParaView frames completed before the checkpoint are the run's. */
    if (r->s->output.vtp) {
        if ((rc = SAND_CK(k, r->vtp_frames))) return rc;
        for (long i = 0; k->reading && i < r->vtp_frames; i++) {
            char name[64];
            snprintf(name, sizeof name, RUN_VTP_NAME, i);
            if ((rc = sand_outset_adopt_whole(&r->set, name))) return rc;
        }
    }
    return SAND_OK;
}

static int run_state_io(scene_run *r, sand_sim *sim, sand_ckpt *k, long long *len)
{
    int rc;
    if (!k->reading && (rc = run_files_io(r, k, len))) return rc;
    if ((rc = sand_sim_state_io(sim, k))) return rc;
    if (r->resp && (rc = sand_response_state_io(r->resp, k))) return rc;
    if (r->comp && (rc = sand_compress_state_io(r->comp, k))) return rc;
    if (r->boxcomp && (rc = sand_boxcomp_state_io(r->boxcomp, k))) return rc;
    if (r->events && (rc = sand_event_log_state_io(r->events, k))) return rc;
    return SAND_OK;
}

/* The scene's text (its resolved form, scene.cfg) in memory. */
static int run_scene_text(const sand_scene *s, char **text, size_t *len)
{
    FILE *m = open_memstream(text, len);
    if (!m) return sand_error(SAND_ENOMEM, "out of memory (scene text)");
    int rc = sand_scene_print(s, m);
    if (fclose(m) != 0 && !rc) rc = sand_error(SAND_ENOMEM, "out of memory (scene text)");
    return rc;
}

/* Open file k of the run (fresh), or find it reopened (resumed). */
static FILE *run_open(scene_run *r, int k, int resume)
{
    if (resume) {
        if (!r->fp[k])
            sand_error(SAND_EINVAL, "%s/%s: missing from the unfinished run's checkpoint", r->set.stage,
                       run_file_names[k]);
        return r->fp[k];
    }
    return r->fp[k] = sand_outset_open(&r->set, run_file_names[k]);
}

static int run_main(scene_run *r, sand_sim *sim, int resume)
{
    const sand_scene *s = r->s;
    const sand_run_opts *opt = r->opt;
    int rc;
    char *text = NULL;
    size_t len = 0;
    sand_ckpt k = {0};
    long long flen[SAND_OUTSET_MAX] = {0};
    if ((rc = run_scene_text(s, &text, &len))) goto out;
    run_id(s, text, len, r->run);
    r->info.run = r->run;
    if ((rc = sand_sim_prepare(sim)) || (rc = run_steps_check(r, sim))) goto out;
    if ((rc = sand_outset_begin(&r->set, r->dir, r->run, resume))) goto out;
    if (resume) {
        char path[SAND_SCENE_PATH_MAX + 64];
        snprintf(path, sizeof path, "%s/%s", r->set.stage, SAND_CHECKPOINT_NAME);
        if ((rc = sand_ckpt_load(&k, path, r->run)) || (rc = run_files_io(r, &k, flen))) goto out;
        r->info.source = r->source;
    }

    /* The resolved scene, for the record. */
    if (!run_open(r, RUN_SCENE, resume)) { rc = SAND_EIO; goto out; }
    if (!resume && fwrite(text, 1, len, r->fp[RUN_SCENE]) != len) {
        rc = sand_error(SAND_EIO, "%s: write failed: %s", r->set.f[0].path, strerror(errno));
        goto out;
    }

    /* Time series. */
    const char *cols[64];
    int c = 0;
    cols[c++] = "time_s";
    sand_energy e0 = {0};
    sand_energy_term energy_terms[SAND_ENERGY_TERMS_MAX];
    int n_energy = sand_energy_terms(&e0, energy_terms);
    if (s->observers & SAND_OBS_ENERGIES)
        for (int q = 0; q < n_energy; q++) cols[c++] = energy_terms[q].name;
    static const char *const wall_cols[SAND_SCENE_MAX_WALLS] = {"F_wall0_dyn", "F_wall1_dyn", "F_wall2_dyn",
                                                                "F_wall3_dyn"};
    if (s->observers & SAND_OBS_WALL_FORCE)
        for (int q = 0; q < s->n_walls; q++) cols[c++] = wall_cols[q];
    static const char *const travel_cols[SAND_SCENE_MAX_WALLS] = {"u_wall0_cm", "u_wall1_cm", "u_wall2_cm",
                                                                  "u_wall3_cm"};
    int driven = 0;
    for (int q = 0; q < s->n_walls; q++)
        if (s->walls[q].mass > 0) { cols[c++] = travel_cols[q]; driven = 1; }
    if (s->observers & SAND_OBS_CONTACTS) cols[c++] = "contacts";
    if (s->observers & SAND_OBS_FILLING) cols[c++] = "filling_factor";
    if (s->observers & SAND_OBS_BOX) {
        static const char *const box_cols[] = {"box_length_x_cm", "box_length_y_cm", "box_length_z_cm",
                                               "pressure_Pa", "pressure_kin_Pa", "box_filling_factor"};
        for (int q = 0; q < 6; q++) cols[c++] = box_cols[q];
    }
    r->ncol = c;
    r->row = calloc((size_t)c, sizeof *r->row);
    if (!r->row) { rc = sand_error(SAND_ENOMEM, "out of memory"); goto out; }
    char what[1024];
    snprintf(what, sizeof what, "time series (dt %.6g s, %.6g steps per period of the %s mode, %.6g s, the fastest "
                                "enabled; F_wall: force of the grains pushing wall k outwards%s%s)", sand_sim_dt(sim),
             sand_sim_steps_per_period(sim), sand_mode_name(sand_sim_dt_mode(sim)), sand_sim_min_period(sim),
             driven ? "; u_wall: a driven wall's travel towards the grains since t = 0, its applied force's work "
                      "= force x u_wall" : "",
             s->observers & SAND_OBS_BOX ? "; pressure = (sum m v^2 + sum_contacts f . d) / (3V), the virial of "
                                           "the grain pairs (d the minimum image) and the kinetic term of the "
                                           "peculiar velocities, pressure_kin; box_filling_factor = grain volume / "
                                           "V, V the box's" : "");
    if (!run_open(r, RUN_SERIES, resume)) { rc = SAND_EIO; goto out; }
    if (!resume && sand_csv_header(r->fp[RUN_SERIES], &r->info, what, c, cols)) {
        rc = run_write_error(r, RUN_SERIES);
        goto out;
    }
    double interval = s->output.csv_interval > 0 ? s->output.csv_interval : sand_sim_dt(sim);
    if ((rc = sand_sim_add_sampler(sim, interval, run_sample, r))) goto out;

    if (s->output.events) {
        if (!run_open(r, RUN_EVENTS, resume)) { rc = SAND_EIO; goto out; }
        rc = resume ? sand_event_log_new(&r->events, r->fp[RUN_EVENTS], sand_sim_dt(sim))
                    : sand_event_log_open(&r->events, r->fp[RUN_EVENTS], &r->info, sand_sim_dt(sim));
        if (rc == SAND_EIO) rc = run_write_error(r, RUN_EVENTS);
        if (rc || (rc = sand_sim_add_observer(sim, s->output.event_kinds & ~(1u << SAND_EV_SAMPLE), run_event, r)))
            goto out;
    }
    if (s->output.xyz_interval > 0) {
        if (!run_open(r, RUN_FRAMES, resume)) { rc = SAND_EIO; goto out; }
        if ((rc = sand_sim_add_sampler(sim, s->output.xyz_interval, run_frame, r))) goto out;
    }
    if (s->output.vtp) {
        if (!run_open(r, RUN_PVD, resume)) { rc = SAND_EIO; goto out; }
        if (!resume && sand_pvd_begin(r->fp[RUN_PVD], &r->info)) {
            rc = run_write_error(r, RUN_PVD);
            goto out;
        }
        if ((rc = sand_sim_add_sampler(sim, s->output.xyz_interval, run_vtp, r))) goto out;
    }
    if (s->observers & SAND_OBS_RESPONSE) {
        sand_response_opts ro;
        if ((rc = sand_scene_response_opts(s, sim, &ro)) || (rc = sand_response_attach(sim, &ro, &r->resp))) goto out;
        if (!run_open(r, RUN_RESPONSE, resume) || !run_open(r, RUN_SOUND, resume)) { rc = SAND_EIO; goto out; }
    }
    if ((s->observers & SAND_OBS_COMPRESSION) && s->n_walls == 0) {   /* a shrinking box (scene.c) */
        sand_boxcomp_opts bo = {s->output.compression_dlnphi, s->output.compression_stop, run_boxcomp_row, r};
        if (!run_open(r, RUN_COMPRESS, resume)) { rc = SAND_EIO; goto out; }
        if ((rc = sand_boxcomp_attach(sim, &bo, &r->boxcomp)) || (!resume && (rc = run_boxcomp_header(r, &bo))))
            goto out;
    } else if (s->observers & SAND_OBS_COMPRESSION) {
        sand_compress_opts co;
        if ((rc = sand_scene_compress_opts(s, sim, &co))) goto out;
        co.row = run_compress_row;
        co.ctx = r;
        if (!run_open(r, RUN_COMPRESS, resume)) { rc = SAND_EIO; goto out; }
        if ((rc = sand_compress_attach(sim, &co, &r->comp)) || (!resume && (rc = run_compress_header(r, &co))))
            goto out;
    }
    /* Always the same observers in the same order: a checkpoint restores
     * them by their place. */
    r->t_wall0 = r->last_print = r->ck_wall_last = wall_clock();
    r->ck_t = -1;
    r->ck_t_next = s->output.checkpoint_interval;
    if ((rc = sand_sim_add_sampler(sim, 0, run_progress, r)) || (rc = sand_sim_add_sampler(sim, 0, run_between, r)))
        goto out;
    if (resume) {
        if ((rc = run_state_io(r, sim, &k, flen))) goto out;
        r->resumed = 1;
        r->ck_t = sand_sim_time(sim);
        double ci = s->output.checkpoint_interval;
        while (ci > 0 && r->ck_t_next <= r->ck_t) r->ck_t_next += ci;
        sand_ckpt_close(&k);
    }
    r->step0 = run_step_of(sim);
    if (opt->progress)
        fprintf(stderr, "%s: %.0f steps of dt = %.4g s to t = %g s, %zu grain%s%s\n", s->name, r->steps,
                sand_sim_dt(sim), s->time.duration, sand_sim_grain_count(sim),
                sand_sim_grain_count(sim) == 1 ? "" : "s", resume ? "; resumed" : "");

    rc = sand_sim_run(sim, s->time.duration);
    if (opt->progress) fprintf(stderr, "\r%*s\r", 100, "");
    if (rc) goto out;
    /* The series always ends with the final state. */
    if (sand_sim_time(sim) > r->t_last_row && run_sample(sim, NULL, r)) {
        rc = SAND_EIO;
        goto out;
    }
    if (r->resp && (rc = run_write_response(r, sim))) goto out;
    rc = sand_event_log_close(r->events);
    r->events = NULL;
    if (rc == SAND_EIO) rc = run_write_error(r, RUN_EVENTS);
    if (!rc && r->fp[RUN_PVD] && sand_pvd_end(r->fp[RUN_PVD])) rc = run_write_error(r, RUN_PVD);
    if (!rc) rc = sand_outset_commit(&r->set, s->name);
out:
    sand_ckpt_close(&k);
    free(text);
    return rc;
}

static int run_scene(const sand_scene *s, const char *dir, const sand_run_opts *opt, int resume, const char *source)
{
    sand_error_clear();
    static const sand_run_opts none = {0, NULL, NULL, 0};
    if (!opt) opt = &none;
    scene_run r;
    memset(&r, 0, sizeof r);
    r.s = s;
    r.opt = opt;
    r.dir = dir;
    snprintf(r.source, sizeof r.source, "%s", source ? source : s->source);
    r.info = (sand_output_info){s->name, s->seed, r.source, NULL};
    r.t_last_row = -1;
    r.set.dir_fd = -1;
    /* The caller's cancel question for the builders and readers too. */
    int (*old_fn)(void *);
    void *old_ctx;
    sand_cancel_set(opt->cancel, opt->cancel_ctx, &old_fn, &old_ctx);
    sand_sim *sim;
    int rc = sand_scene_build(s, &sim);
    if (!rc) {
        rc = run_main(&r, sim, resume);
        /* A run stopped from outside keeps its checkpoint to resume from;
         * so does one that could not resume (the wrong scene, a damaged
         * file): only a run that failed removes its partial files. */
        sand_event_log_free(r.events);
        sand_outset_abort(&r.set, (rc == SAND_ECANCELED && r.ck_t >= 0) || (resume && !r.resumed));
        free(r.row);
        sand_response_free(r.resp);
        sand_compress_free(r.comp);
        sand_boxcomp_free(r.boxcomp);
        sand_sim_free(sim);
    }
    sand_cancel_set(old_fn, old_ctx, NULL, NULL);
    return rc;
}

int sand_scene_run(const sand_scene *s, const char *dir, const sand_run_opts *opt)
{
    return run_scene(s, dir, opt, opt && opt->resume, NULL);
}

int sand_scene_done(const sand_scene *s, const char *dir)
{
    char *text = NULL, id[20];
    size_t len = 0;
    if (run_scene_text(s, &text, &len)) { free(text); return 0; }
    run_id(s, text, len, id);
    free(text);
    return sand_outset_done(dir, id);
}

int sand_scene_open_unfinished(sand_scene *s, const char *dir)
{
    char path[SAND_SCENE_PATH_MAX + 64];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s/%s", dir, SAND_OUTSET_STAGE, SAND_CHECKPOINT_NAME);
    if (stat(path, &st) != 0)
        return sand_error(SAND_EINVAL, "%s: no unfinished run to resume (no %s)", dir, path);
    snprintf(path, sizeof path, "%s/%s/scene.cfg", dir, SAND_OUTSET_STAGE);
    return sand_scene_load(s, path, NULL, 0);
}
