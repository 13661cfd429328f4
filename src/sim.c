/* sim.c — the simulation object: grains, walls, settings (the channels'
 * parameters from their rows), accessors. Stepping is in sim_run.c. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sim_channel.h"
#include "util_grow.h"

sand_sim *sand_sim_alloc(const sand_material *m)
{
    if (!m) { sand_error(SAND_EINVAL, "sand_sim_alloc: no material"); return NULL; }
    if (sand_material_check(m)) return NULL;
    sand_sim *s = calloc(1, sizeof *s);
    if (!s) { sand_error(SAND_ENOMEM, "out of memory (simulation)"); return NULL; }
    s->mat = *m;
    s->lanes = sand_root_lanes_best();
    s->channels = SAND_CH_NORMAL | SAND_CH_TANGENTIAL;
    for (int k = 0; k < SAND_NCHANNELS; k++) {
        const sand_channel_info *ch = sand_channel(k);
        for (int j = 0; j < ch->nparams; j++) s->par[k][j] = ch->params[j].def;
    }
    s->integ = SAND_INT_VERLET;
    s->steps_per_period = SAND_STEPS_PER_PERIOD_DEFAULT;
    s->energy_tol = 0.1;
    s->check_every = 1000;
    sand_sim_set_threads(s, 0);
    return s;
}

void sand_sim_free(sand_sim *s)
{
    if (!s) return;
    free(s->g); free(s->id); free(s->slot); free(s->load); free(s->w);
    free(s->sort_key); free(s->sort_g); free(s->rot);
    free(s->pgg); free(s->pgw);
    free(s->c); free(s->ce); free(s->cf); free(s->dl); free(s->dl_chunk); free(s->chunk_ev); free(s->pre); free(s->scan); free(s->gc_start); free(s->gc_k); free(s->wc_k);
    free(s->nb_start); free(s->nb_j); free(s->nb_c); free(s->open);
    free(s->wnb_start); free(s->wnb_i); free(s->wnb_c);
    free(s->x_built); free(s->xw_built);
    free(s->cell_head); free(s->cell_next); free(s->cell_of); free(s->big);
    free(s->fix); free(s->ev); free(s->obs);
    free(s);
}

static int not_prepared(const sand_sim *s, const char *what)
{
    if (s->prepared)
        return sand_error(SAND_EINVAL, "%s: the scene is frozen once stepping has begun", what);
    return SAND_OK;
}

static int finite3(const double *x)
{
    return !x || (isfinite(x[0]) && isfinite(x[1]) && isfinite(x[2]));
}

long sand_sim_add_grain(sand_sim *s, const double x[3], const double v[3],
                        const double w[3], double r)
{
    if (not_prepared(s, "sand_sim_add_grain")) return -SAND_EINVAL;
    if (!x || !finite3(x) || !finite3(v) || !finite3(w))
        return -sand_error(SAND_EINVAL, "grain %zu: position, velocity and spin must be finite", s->n);
    if (!(r > 0 && isfinite(r)))
        return -sand_error(SAND_EINVAL, "grain %zu: radius must be > 0 cm and finite (got %g)", s->n, r);
    int type = -1;
    for (int k = 0; k < s->ntypes; k++)
        if (s->type_r[k] == r) { type = k; break; }
    if (type < 0 && s->ntypes == SAND_MAX_TYPES)
        return -sand_error(SAND_EINVAL, "grain %zu: more than %d distinct radii", s->n, SAND_MAX_TYPES);
    /* The grains, their index maps and loads share one capacity: it grows
     * only when all of them have. */
    void **const arrays[4] = {(void **)&s->g, (void **)&s->id, (void **)&s->slot,
                              s->load ? (void **)&s->load : NULL};
    const size_t sizes[4] = {sizeof *s->g, sizeof *s->id, sizeof *s->slot, sizeof *s->load};
    if (sand_grow_arrays(&s->cap, s->n + 1, 4, arrays, sizes)) return -SAND_ENOMEM;
    if (type < 0) {
        type = s->ntypes++;
        s->type_r[type] = r;
    }
    /* Until the first neighbour build sorts them, internal = user order. */
    s->id[s->n] = s->n;
    s->slot[s->n] = s->n;
    sand_grain *g = &s->g[s->n];
    memset(g, 0, sizeof *g);
    for (int k = 0; k < 3; k++) {
        g->x[k] = x[k];
        g->v[k] = v ? v[k] : 0.0;
        g->w[k] = w ? w[k] : 0.0;
    }
    g->r = r;
    g->m = 4.0 / 3.0 * M_PI * r * r * r * s->mat.rho;
    g->I = 0.4 * g->m * r * r;       /* solid sphere */
    g->type = type;
    if (s->load) memset(s->load[s->n], 0, sizeof s->load[s->n]);
    return (long)s->n++;
}

long sand_sim_add_wall(sand_sim *s, const double x[3], const double v[3], double r)
{
    if (not_prepared(s, "sand_sim_add_wall")) return -SAND_EINVAL;
    if (!x || !finite3(x) || !finite3(v))
        return -sand_error(SAND_EINVAL, "wall %zu: position and velocity must be finite", s->nw);
    if (!(r > 0 && isfinite(r)))
        return -sand_error(SAND_EINVAL, "wall %zu: radius must be > 0 cm and finite (got %g)", s->nw, r);
    if (sand_grow((void **)&s->w, &s->capw, s->nw + 1, sizeof *s->w)) return -SAND_ENOMEM;
    sand_wall *wl = &s->w[s->nw];
    memset(wl, 0, sizeof *wl);
    for (int k = 0; k < 3; k++) {
        wl->x[k] = x[k];
        wl->v[k] = v ? v[k] : 0.0;
    }
    wl->r = r;
    return (long)s->nw++;
}

long sand_sim_add_plane(sand_sim *s, const double x[3], const double n[3], const double v[3])
{
    if (not_prepared(s, "sand_sim_add_plane")) return -SAND_EINVAL;
    if (!x || !n || !finite3(x) || !finite3(n) || !finite3(v))
        return -sand_error(SAND_EINVAL, "plane %zu: point, normal and velocity must be finite", s->nw);
    double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(nn > 0))
        return -sand_error(SAND_EINVAL, "plane %zu: the normal must not be zero", s->nw);
    if (sand_grow((void **)&s->w, &s->capw, s->nw + 1, sizeof *s->w)) return -SAND_ENOMEM;
    sand_wall *wl = &s->w[s->nw];
    memset(wl, 0, sizeof *wl);
    for (int k = 0; k < 3; k++) {
        wl->x[k] = x[k];
        wl->v[k] = v ? v[k] : 0.0;
        wl->normal[k] = n[k] / nn;
    }
    wl->r = SAND_FLAT;
    wl->is_plane = 1;
    return (long)s->nw++;
}

int sand_sim_set_wall_velocity(sand_sim *s, size_t k, const double v[3])
{
    if (k >= s->nw) return sand_error(SAND_EINVAL, "wall %zu does not exist (%zu walls)", k, s->nw);
    if (!v || !finite3(v)) return sand_error(SAND_EINVAL, "wall %zu: velocity must be finite", k);
    sand_wall *wl = &s->w[k];
    memcpy(wl->v, v, sizeof wl->v);
    if (wl->mass > 0) {
        /* a driven wall keeps only its velocity along its axis */
        double va = v[0] * wl->axis[0] + v[1] * wl->axis[1] + v[2] * wl->axis[2];
        for (int d = 0; d < 3; d++) wl->v[d] = va * wl->axis[d];
    }
    return SAND_OK;
}

int sand_sim_set_wall_mass(sand_sim *s, size_t k, double mass, const double axis[3], double force)
{
    int rc = not_prepared(s, "sand_sim_set_wall_mass");
    if (rc) return rc;
    if (k >= s->nw) return sand_error(SAND_EINVAL, "wall %zu does not exist (%zu walls)", k, s->nw);
    if (!(mass > 0 && isfinite(mass)))
        return sand_error(SAND_EINVAL, "wall %zu: mass must be > 0 g and finite (got %g)", k, mass);
    if (!isfinite(force))
        return sand_error(SAND_EINVAL, "wall %zu: the applied force must be finite (got %g dyn)", k, force);
    double nn = axis && finite3(axis) ? sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]) : 0.0;
    if (!(nn > 0))
        return sand_error(SAND_EINVAL, "wall %zu: the axis must be a finite non-zero vector", k);
    sand_wall *wl = &s->w[k];
    wl->mass = mass;
    wl->force = force;
    for (int d = 0; d < 3; d++) wl->axis[d] = axis[d] / nn;
    /* a piston: only the velocity along its axis */
    double va = wl->v[0] * wl->axis[0] + wl->v[1] * wl->axis[1] + wl->v[2] * wl->axis[2];
    for (int d = 0; d < 3; d++) wl->v[d] = va * wl->axis[d];
    return SAND_OK;
}

int sand_sim_set_wall_force(sand_sim *s, size_t k, double force)
{
    if (k >= s->nw) return sand_error(SAND_EINVAL, "wall %zu does not exist (%zu walls)", k, s->nw);
    if (!(s->w[k].mass > 0)) return sand_error(SAND_EINVAL, "wall %zu is kinematic: only a driven wall takes a force", k);
    if (!isfinite(force))
        return sand_error(SAND_EINVAL, "wall %zu: the applied force must be finite (got %g dyn)", k, force);
    s->w[k].force = force;
    return SAND_OK;
}

int sand_sim_set_channels(sand_sim *s, unsigned ch)
{
    int rc = not_prepared(s, "sand_sim_set_channels");
    if (rc) return rc;
    if (ch & ~(unsigned)SAND_CH_ALL)
        return sand_error(SAND_EINVAL, "channels: unknown bits 0x%x", ch & ~(unsigned)SAND_CH_ALL);
    s->channels = ch;
    return SAND_OK;
}

unsigned sand_sim_channels(const sand_sim *s) { return s->channels; }

/* The parameter of that name of channel k, or NULL (with *j its index). */
static const sand_channel_param *param_of(int k, const char *name, int *j)
{
    const sand_channel_info *ch = sand_channel(k);
    for (int i = 0; ch && name && i < ch->nparams; i++)
        if (!strcmp(ch->params[i].name, name)) { *j = i; return &ch->params[i]; }
    return NULL;
}

/* Check v against parameter j of channel k; the message names it. */
static int param_check(int k, const char *name, double v, int *j)
{
    const sand_channel_param *p = param_of(k, name, j);
    if (!p)
        return sand_error(SAND_EINVAL, "channels.%s: no parameter '%s'",
                          sand_channel(k) ? sand_channel(k)->name : "?", name ? name : "(null)");
    if (!isfinite(v) || (p->min_incl ? v < p->min : v <= p->min) ||
        (p->max_incl ? v > p->max : v >= p->max))
        return sand_error(SAND_EINVAL, "channels.%s.%s must lie in %c%g, %g%c%s%s (%s; got %g)",
                          sand_channel(k)->name, p->name, p->min_incl ? '[' : '(', p->min, p->max,
                          p->max_incl ? ']' : ')', *p->unit ? " " : "", p->unit, p->doc, v);
    return SAND_OK;
}

int sand_sim_set_channel_param(sand_sim *s, int k, const char *name, double v)
{
    int rc = not_prepared(s, "sand_sim_set_channel_param"), j;
    if (rc || (rc = param_check(k, name, v, &j))) return rc;
    s->par[k][j] = v;
    return SAND_OK;
}

double sand_sim_channel_param(const sand_sim *s, int k, const char *name)
{
    int j;
    return param_of(k, name, &j) ? s->par[k][j] : NAN;
}

/* Set two parameters of channel k, or neither. */
static int set_params2(sand_sim *s, int k, const char *a, double va, const char *b, double vb)
{
    int rc = not_prepared(s, "sand_sim_set_channel_param"), j;
    if (rc || (rc = param_check(k, a, va, &j)) || (rc = param_check(k, b, vb, &j))) return rc;
    sand_sim_set_channel_param(s, k, a, va);
    return sand_sim_set_channel_param(s, k, b, vb);
}

int sand_sim_set_asperity(sand_sim *s, double h_asp, double yield)
{
    return set_params2(s, SAND_CHANNEL_ASPERITY, "h", h_asp, "yield", yield);
}

int sand_sim_set_damping(sand_sim *s, double c)
{
    return sand_sim_set_channel_param(s, SAND_CHANNEL_DAMPING, "c", c);
}

int sand_sim_set_damping_rule(sand_sim *s, double removed, double n_periods)
{
    return set_params2(s, SAND_CHANNEL_DAMPING, "removed", removed, "periods", n_periods);
}

int sand_sim_set_integrator(sand_sim *s, sand_integrator integ)
{
    int rc = not_prepared(s, "sand_sim_set_integrator");
    if (rc) return rc;
    if (integ != SAND_INT_VERLET && integ != SAND_INT_EULER)
        return sand_error(SAND_EINVAL, "integrator: unknown value %d", (int)integ);
    s->integ = integ;
    return SAND_OK;
}

int sand_sim_set_steps_per_period(sand_sim *s, double spp)
{
    int rc = not_prepared(s, "sand_sim_set_steps_per_period");
    if (rc) return rc;
    if (!(spp >= 1 && isfinite(spp)))
        return sand_error(SAND_EINVAL, "steps_per_period must be >= 1 (got %g)", spp);
    s->steps_per_period = spp;
    return SAND_OK;
}

int sand_sim_set_dt(sand_sim *s, double dt)
{
    int rc = not_prepared(s, "sand_sim_set_dt");
    if (rc) return rc;
    if (!(dt >= 0 && isfinite(dt)))
        return sand_error(SAND_EINVAL, "dt must be >= 0 s (got %g)", dt);
    s->dt_set = dt;
    return SAND_OK;
}

int sand_sim_set_allow_coarse(sand_sim *s, int allow)
{
    int rc = not_prepared(s, "sand_sim_set_allow_coarse");
    if (rc) return rc;
    s->allow_coarse = allow != 0;
    return SAND_OK;
}

int sand_sim_set_energy_check(sand_sim *s, double tol, uint64_t every)
{
    if (!(tol > 0)) return sand_error(SAND_EINVAL, "energy check tolerance must be > 0 (got %g)", tol);
    if (every == 0) return sand_error(SAND_EINVAL, "energy check interval must be >= 1 step");
    s->energy_tol = tol;
    s->check_every = every;
    return SAND_OK;
}

int sand_sim_set_threads(sand_sim *s, int threads)
{
    if (threads < 0) return sand_error(SAND_EINVAL, "threads must be >= 0 (0: OMP_NUM_THREADS; got %d)", threads);
    s->threads = threads;
    s->nthreads = 1;
#ifdef _OPENMP
    const char *env = getenv("OMP_NUM_THREADS");
    s->nthreads = threads > 0 ? threads : env && *env ? omp_get_max_threads() : 1;
#endif
    return SAND_OK;
}

int sand_sim_set_periodic(sand_sim *s, unsigned axes, const double length[3], const double origin[3])
{
    int rc;
    if ((rc = not_prepared(s, "periodic box"))) return rc;
    if (axes > 7) return sand_error(SAND_EINVAL, "periodic box: axes must be bits of x, y, z (0-7; got %u)", axes);
    static const char name[] = "xyz";
    for (int k = 0; k < 3; k++) {
        if (!(axes >> k & 1)) continue;
        if (!length || !(length[k] > 0 && isfinite(length[k])))
            return sand_error(SAND_EINVAL, "periodic box: the %c length must be > 0 and finite (got %g)", name[k],
                              length ? length[k] : NAN);
        if (!origin || !isfinite(origin[k]))
            return sand_error(SAND_EINVAL, "periodic box: the %c origin must be finite (got %g)", name[k],
                              origin ? origin[k] : NAN);
    }
    s->periodic = axes;
    for (int k = 0; k < 3; k++) {
        s->box_L[k] = axes >> k & 1 ? length[k] : 0;
        s->box_lo[k] = axes >> k & 1 ? origin[k] : 0;
    }
    return SAND_OK;
}

int sand_sim_set_strain_rate(sand_sim *s, double rate)
{
    int rc;
    if ((rc = not_prepared(s, "strain rate"))) return rc;
    if (!(rate >= 0 && isfinite(rate)))
        return sand_error(SAND_EINVAL, "strain rate: expected >= 0 and finite 1/s (got %g)", rate);
    s->box_rate = rate;
    return SAND_OK;
}

int sand_sim_box(const sand_sim *s, sand_box_state *b)
{
    if (!s->prepared) return sand_error(SAND_EINVAL, "box: the simulation is not prepared");
    if (s->periodic != 7) return sand_error(SAND_EINVAL, "box: the pressure needs all three axes periodic (got %u)",
                                            s->periodic);
    double V = s->box_L[0] * s->box_L[1] * s->box_L[2], mv2 = 0, vg = 0;
    for (size_t i = 0; i < s->n; i++) {   /* in the grains' order: the same sum whatever the threads */
        const sand_grain *g = &s->g[i];
        mv2 += g->m * (g->v[0] * g->v[0] + g->v[1] * g->v[1] + g->v[2] * g->v[2]);
        vg += g->r * g->r * g->r;
    }
    b->volume = V;
    b->pressure_kin = mv2 / (3.0 * V);
    b->pressure = (mv2 + s->virial[0] + s->virial[1] + s->virial[2]) / (3.0 * V);
    b->filling = 4.0 / 3.0 * M_PI * vg / V;
    memcpy(b->length, s->box_L, sizeof b->length);
    return SAND_OK;
}

unsigned sand_sim_periodic(const sand_sim *s, double length[3], double origin[3])
{
    if (length) memcpy(length, s->box_L, sizeof s->box_L);
    if (origin) memcpy(origin, s->box_lo, sizeof s->box_lo);
    return s->periodic;
}

int sand_sim_add_observer(sand_sim *s, unsigned mask, sand_observer_fn fn, void *ctx)
{
    if (!fn) return sand_error(SAND_EINVAL, "observer: no function");
    if (sand_grow((void **)&s->obs, &s->capobs, s->nobs + 1, sizeof *s->obs)) return SAND_ENOMEM;
    s->obs[s->nobs++] = (sim_observer){mask & SAND_EV_MASK_ALL & ~(1u << SAND_EV_SAMPLE),
                                       fn, ctx, 0.0, 0.0};
    s->ev_mask |= mask & ~(1u << SAND_EV_SAMPLE);
    return SAND_OK;
}

int sand_sim_add_sampler(sand_sim *s, double interval, sand_observer_fn fn, void *ctx)
{
    if (!fn) return sand_error(SAND_EINVAL, "sampler: no function");
    if (!(interval >= 0 && isfinite(interval)))
        return sand_error(SAND_EINVAL, "sampler interval must be >= 0 s (got %g)", interval);
    if (sand_grow((void **)&s->obs, &s->capobs, s->nobs + 1, sizeof *s->obs)) return SAND_ENOMEM;
    /* interval 0: every step */
    s->obs[s->nobs++] = (sim_observer){1u << SAND_EV_SAMPLE, fn, ctx,
                                       interval > 0 ? interval : -1.0, s->t};
    return SAND_OK;
}

int sand_sim_stopped(const sand_sim *s) { return s->stopped; }
double sand_sim_time(const sand_sim *s) { return s->t; }
double sand_sim_dt(const sand_sim *s) { return s->dt; }
double sand_sim_min_period(const sand_sim *s) { return s->min_period; }
sand_mode sand_sim_dt_mode(const sand_sim *s) { return s->dt_mode; }
double sand_sim_steps_per_period(const sand_sim *s) { return s->steps_per_period; }
sand_integrator sand_sim_integrator(const sand_sim *s) { return s->integ; }
const sand_material *sand_sim_material(const sand_sim *s) { return &s->mat; }
size_t sand_sim_grain_count(const sand_sim *s) { return s->n; }
const sand_grain *sand_sim_grain(const sand_sim *s, size_t i) { return i < s->n ? &s->g[s->slot[i]] : NULL; }
void sand_sim_grain_positions(const sand_sim *s, double (*x)[3])
{
    for (size_t k = 0; k < s->n; k++) memcpy(x[s->id[k]], s->g[k].x, sizeof *x);
}
size_t sand_sim_wall_count(const sand_sim *s) { return s->nw; }
const sand_wall *sand_sim_wall(const sand_sim *s, size_t k) { return k < s->nw ? &s->w[k] : NULL; }
size_t sand_sim_contact_count(const sand_sim *s) { return s->nc; }
const sand_contact *sand_sim_contact(const sand_sim *s, size_t k) { return k < s->nc ? &s->c[k].pub : NULL; }
void sand_sim_counts(const sand_sim *s, sand_counts *c)
{
    *c = s->counts;
    c->steps = s->step;
}

int sand_sim_set_grain_velocity(sand_sim *s, size_t i, const double v[3], const double w[3])
{
    if (i >= s->n) return sand_error(SAND_EINVAL, "grain %zu does not exist (%zu grains)", i, s->n);
    if (!finite3(v) || !finite3(w)) return sand_error(SAND_EINVAL, "grain %zu: velocity must be finite", i);
    sand_grain *g = &s->g[s->slot[i]];
    if (v) memcpy(g->v, v, sizeof g->v);
    if (w) memcpy(g->w, w, sizeof g->w);
    /* The kinetic energy changed from outside: restart the balance. */
    if (s->have_E0) {
        sand_energy e;
        sand_sim_energy(s, &e);
        s->E0 = e.total;
    }
    return SAND_OK;
}

int sand_sim_set_grain_load(sand_sim *s, size_t i, const double f[3], const double t[3])
{
    if (i >= s->n) return sand_error(SAND_EINVAL, "grain %zu does not exist (%zu grains)", i, s->n);
    if (!finite3(f) || !finite3(t)) return sand_error(SAND_EINVAL, "grain %zu: load must be finite", i);
    if (!s->load) {
        s->load = calloc(s->cap ? s->cap : 1, sizeof *s->load);
        if (!s->load) return sand_error(SAND_ENOMEM, "out of memory (loads)");
    }
    double *L = s->load[s->slot[i]];
    for (int k = 0; k < 3; k++) {
        L[k] = f ? f[k] : 0.0;
        L[3 + k] = t ? t[k] : 0.0;
    }
    return SAND_OK;
}

static const sim_pairc *pairc_of(const sand_sim *s, size_t i, size_t j, int wall)
{
    if (!s->prepared || i >= s->n || (wall ? j >= s->nw : j >= s->n)) return NULL;
    int ti = s->g[s->slot[i]].type;
    return wall ? &s->pgw[j * (size_t)s->ntypes + ti]
                : &s->pgg[(size_t)ti * s->ntypes + s->g[s->slot[j]].type];
}

const sand_pair *sand_sim_pair(const sand_sim *s, size_t i, size_t j, int wall)
{
    const sim_pairc *pc = pairc_of(s, i, j, wall);
    return pc ? &pc->p : NULL;
}

double sand_sim_pair_damping(const sand_sim *s, size_t i, size_t j, int wall)
{
    const sim_pairc *pc = pairc_of(s, i, j, wall);
    return pc ? pc->c_damp : 0.0;
}
