/* contact_api.c — the contact law alone, one pair at a time (sand.h,
 * "contact law"), for an engine that keeps its own grains and contact
 * history (lammps/pair_sand.cpp). Nothing of the physics is here: each
 * call loads the pair into a scratch simulation of two bodies and runs
 * the engine's own contact life (sim_contact.c: sand_contacts_update,
 * sand_fixes_apply) on it, with the pair table, channel rows, integrator
 * rule and time step of a simulation prepared once for the caller's
 * body types. */
#include "config.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "sim_channel.h"
#include "util_grow.h"
#include "util_vec3.h"

struct sand_law {
    sand_sim *base;        /* prepared: two grains per grain type, one wall per wall type */
    sand_sim s;            /* the scratch: base's tables, two bodies */
    int ntypes;
    int *is_wall, *idx;    /* per caller type: wall, and its base type / wall index */
    double *r, *m, *I;     /* per caller type */
    sand_grain g[2];
    sand_wall w[1];
    size_t id[2], slot[2];
    size_t nb_start[3], nb_j[1], wnb_start[2], wnb_i[1];
    long nb_c[1], wnb_c[1];
};

void sand_law_free(sand_law *law)
{
    if (!law) return;
    free(law->s.c);
    free(law->s.fix);
    free(law->s.ev);
    sand_sim_free(law->base);
    free(law->is_wall); free(law->idx); free(law->r); free(law->m); free(law->I);
    free(law);
}

sand_law *sand_law_new(const struct sand_scene *sc, int ntypes, const double *radius,
                       const int *is_wall, double dt)
{
    sand_error_clear();
    if (!sc || ntypes < 1 || !radius || !is_wall || !(dt >= 0 && isfinite(dt))) {
        sand_error(SAND_EINVAL, "sand_law_new: a scene, at least one body type and dt >= 0 s are needed");
        return NULL;
    }
    sand_law *law = calloc(1, sizeof *law);
    if (!law) { sand_error(SAND_ENOMEM, "out of memory (contact law)"); return NULL; }
    law->ntypes = ntypes;
    law->is_wall = calloc((size_t)ntypes, sizeof *law->is_wall);
    law->idx = calloc((size_t)ntypes, sizeof *law->idx);
    law->r = calloc((size_t)ntypes, sizeof *law->r);
    law->m = calloc((size_t)ntypes, sizeof *law->m);
    law->I = calloc((size_t)ntypes, sizeof *law->I);
    law->base = sand_sim_alloc(&sc->mat);
    if (!law->is_wall || !law->idx || !law->r || !law->m || !law->I || !law->base) {
        if (law->base) sand_error(SAND_ENOMEM, "out of memory (contact law)");
        sand_law_free(law);
        return NULL;
    }
    sand_sim *b = law->base;
    int rc = sand_scene_apply_settings(sc, b);
    if (!rc && dt > 0) rc = sand_sim_set_dt(b, dt);
    /* Two grains of each grain type (so that its own pair type sets dt, as
     * in a scene with several), one wall of each wall type, far apart. */
    double far = 0;
    for (int k = 0; k < ntypes; k++) far = fmax(far, 4.0 * radius[k]);
    for (int k = 0; !rc && k < ntypes; k++) {
        double x[3] = {far * 2 * k, 0, 0}, y[3] = {far * 2 * k, far, 0};
        law->is_wall[k] = is_wall[k] != 0;
        law->r[k] = radius[k];
        long q = is_wall[k] ? sand_sim_add_wall(b, x, NULL, radius[k]) : sand_sim_add_grain(b, x, NULL, NULL, radius[k]);
        if (q >= 0 && !is_wall[k]) q = sand_sim_add_grain(b, y, NULL, NULL, radius[k]);
        if (q < 0) rc = (int)-q;
        else if (is_wall[k]) law->idx[k] = (int)q;
    }
    if (!rc) rc = sand_sim_prepare(b);
    if (rc) {
        sand_law_free(law);
        return NULL;
    }
    for (int k = 0; k < ntypes; k++) {
        if (law->is_wall[k]) continue;
        for (int t = 0; t < b->ntypes; t++)
            if (b->type_r[t] == radius[k]) law->idx[k] = t;
        for (size_t i = 0; i < b->n; i++)   /* mass and inertia as the engine gives a grain */
            if (b->g[i].type == law->idx[k]) { law->m[k] = b->g[i].m; law->I[k] = b->g[i].I; break; }
    }
    /* The scratch shares base's settings and tables; its bodies, contact,
     * neighbour lists, fixes and books are its own. */
    sand_sim *s = &law->s;
    *s = *b;
    s->g = law->g; s->w = law->w; s->id = law->id; s->slot = law->slot; s->load = NULL;
    s->c = NULL; s->nc = s->capc = 0;
    s->fix = NULL; s->nfix = s->capfix = 0;
    s->ev = NULL; s->nev = s->capev = 0; s->ev_mask = 0;
    s->obs = NULL; s->nobs = s->capobs = 0;
    s->nb_start = law->nb_start; s->nb_j = law->nb_j; s->nb_c = law->nb_c;
    s->open = NULL; s->nopen = s->open_cap = 0; s->open_valid = 0;   /* the scan tests its pair */
    s->wnb_start = law->wnb_start; s->wnb_i = law->wnb_i; s->wnb_c = law->wnb_c;
    s->x_built = NULL; s->xw_built = NULL; s->rot = NULL; s->sort_key = NULL; s->sort_g = NULL;
    s->cell_head = s->cell_next = s->cell_of = NULL;
    law->id[0] = law->slot[0] = 0;
    law->id[1] = law->slot[1] = 1;
    return law;
}

double sand_law_dt(const sand_law *law) { return law->base->dt; }
double sand_law_mass(const sand_law *law, int k) { return law->m[k]; }
double sand_law_inertia(const sand_law *law, int k) { return law->I[k]; }

static const sim_pairc *law_pair(const sand_law *law, int a, int b)
{
    const sand_sim *s = law->base;
    if (law->is_wall[b]) return &s->pgw[(size_t)law->idx[b] * s->ntypes + law->idx[a]];
    return &s->pgg[(size_t)law->idx[a] * s->ntypes + law->idx[b]];
}

double sand_law_reach(const sand_law *law, int a, int b)
{
    if (law->is_wall[a] && law->is_wall[b]) return 0.0;
    if (law->is_wall[a]) { int t = a; a = b; b = t; }
    return law->r[a] + law->r[b] + law_pair(law, a, b)->p.delta_c;
}

void sand_law_drift(const sand_law *law, sand_law_state *c, const double wi[3], const double wj[3])
{
    const sand_sim *s = law->base;
    double dt = s->dt;
    if (s->state & SIM_STATE_POINTERS) {
        double A[9];
        sand_rotation(A, wi, dt);
        sand_rotate_by(c->n1, A);
        if (wj) {
            sand_rotation(A, wj, dt);
            sand_rotate_by(c->n2, A);
        }
    }
    if (s->state & SIM_STATE_TWIST) {
        static const double zero[3] = {0, 0, 0};
        if (!wj) wj = zero;
        c->phi += dt * ((wi[0] - wj[0]) * c->n[0] + (wi[1] - wj[1]) * c->n[1] +
                        (wi[2] - wj[2]) * c->n[2]);
    }
}

/* The state to and from the engine's contact. */
static void state_load(sim_contact *c, const sand_law_state *q)
{
    memcpy(c->pub.n, q->n, sizeof q->n);
    memcpy(c->pub.n1, q->n1, sizeof q->n1);
    memcpy(c->pub.n2, q->n2, sizeof q->n2);
    memcpy(c->pub.xi, q->xi, sizeof q->xi);
    memcpy(c->pub.zeta, q->zeta, sizeof q->zeta);
    memcpy(c->sw, q->sw, sizeof q->sw);
    memcpy(c->fn, q->fn, sizeof q->fn);
    c->pub.delta = q->delta;
    c->delta_prev = q->delta_prev;
    c->pub.a = q->a;
    c->pub.F_n = q->F_n;
    c->y = q->y;
    c->pub.phi = q->phi;
    c->phi_prev = q->phi_prev;
    c->pub.t_made = q->t_made;
}

static void state_save(sand_law_state *q, const sim_contact *c)
{
    memcpy(q->n, c->pub.n, sizeof q->n);
    memcpy(q->n1, c->pub.n1, sizeof q->n1);
    memcpy(q->n2, c->pub.n2, sizeof q->n2);
    memcpy(q->xi, c->pub.xi, sizeof q->xi);
    memcpy(q->zeta, c->pub.zeta, sizeof q->zeta);
    memcpy(q->sw, c->sw, sizeof q->sw);
    memcpy(q->fn, c->fn, sizeof q->fn);
    q->delta = c->pub.delta;
    q->delta_prev = c->delta_prev;
    q->a = c->pub.a;
    q->F_n = c->pub.F_n;
    q->y = c->y;
    q->phi = c->pub.phi;
    q->phi_prev = c->phi_prev;
    q->t_made = c->pub.t_made;
}

/* A body as a grain of the scratch. */
static void load_grain(const sand_law *law, sand_grain *g, const sand_law_body *b)
{
    memcpy(g->x, b->x, sizeof g->x);
    memcpy(g->v, b->v, sizeof g->v);
    memcpy(g->w, b->w, sizeof g->w);
    g->r = law->r[b->type];
    g->m = law->m[b->type];
    g->I = law->I[b->type];
    g->type = law->idx[b->type];
}

/* Load bodies i (grain 0) and j (grain 1, or wall 0) into the scratch. */
static int load_pair(sand_law *law, const sand_law_body *i, const sand_law_body *j)
{
    sand_sim *s = &law->s;
    int wall = law->is_wall[j->type];
    memset(law->g, 0, sizeof law->g);
    load_grain(law, &law->g[0], i);
    s->wnb_start[0] = 0;
    s->nb_start[0] = 0;
    if (wall) {
        sand_wall *w = &law->w[0];
        *w = law->base->w[law->idx[j->type]];
        memcpy(w->x, j->x, sizeof w->x);
        memcpy(w->v, j->v, sizeof w->v);
        memset(w->f, 0, sizeof w->f);
        memset(w->t, 0, sizeof w->t);
        /* wall 0 of the scratch is this type's wall of base's table */
        s->pgw = law->base->pgw + (size_t)law->idx[j->type] * law->base->ntypes;
        s->n = 1; s->nw = 1;
        s->nb_start[1] = 0;
        s->wnb_start[1] = 1;
        s->wnb_i[0] = 0;
        s->wnb_c[0] = -1;
    } else {
        load_grain(law, &law->g[1], j);
        s->n = 2; s->nw = 0;
        s->nb_start[1] = 1;
        s->nb_start[2] = 1;
        s->nb_j[0] = 1;
        s->nb_c[0] = -1;
    }
    return wall;
}

static void tally_add(sand_law_tally *acc, const sand_sim *s, double made, double broken)
{
    if (!acc) return;
    for (int k = 0; k < SAND_NCHANNELS; k++) {
        acc->diss[k] += s->e.diss[k];
        acc->events[k] += (double)s->counts.events[k];
    }
    acc->diss_break += s->e.diss_break;
    acc->work_walls += s->e.work_walls;
    acc->made += made;
    acc->broken += broken;
}

static void books_clear(sand_sim *s)
{
    memset(&s->e, 0, sizeof s->e);
    memset(&s->counts, 0, sizeof s->counts);
    s->nfix = 0;
}

int sand_law_pair(sand_law *law, const sand_law_body *i, const sand_law_body *j, int initial,
                  sand_law_state *c, int *live, double fi[3], double ti[3], double fj[3],
                  double tj[3], sand_law_kick *kick, int *nkick, sand_law_tally *acc)
{
    sand_sim *s = &law->s;
    int wall = load_pair(law, i, j);
    books_clear(s);
    s->nc = 0;
    if (*live) {
        if (sand_grow((void **)&s->c, &s->capc, 1, sizeof *s->c)) return SAND_ENOMEM;
        sim_contact *q = &s->c[0];
        memset(q, 0, sizeof *q);
        q->i = 0; q->j = wall ? 0 : 1;
        q->pub.i = 0; q->pub.j = wall ? 0 : 1; q->pub.j_is_wall = wall;
        q->pc = wall ? &s->pgw[law->idx[i->type]] : &s->pgg[(size_t)law->idx[i->type] * s->ntypes + law->idx[j->type]];
        q->nb = 0;
        state_load(q, c);
        if (wall) s->wnb_c[0] = 0; else s->nb_c[0] = 0;
        s->nc = 1;
    }
    s->gc_valid = 0;   /* the engine's per-grain gather lists: this call's contact */
    int rc = SAND_OK;
    if (initial && !*live) rc = sand_contacts_initial(s);
    if (!rc) rc = sand_contacts_update(s, 0.0);
    if (rc) return rc;
    if (initial) s->nfix = 0;   /* as sand_sim_prepare: the contacts at t = 0 form silently */
    int was = *live;
    *live = s->nc > 0;
    if (*live) state_save(c, &s->c[0]);
    const sand_grain *gi = &law->g[0];
    const double *Fj = wall ? law->w[0].f : law->g[1].f, *Tj = wall ? law->w[0].t : law->g[1].t;
    for (int k = 0; k < 3; k++) {
        fi[k] = gi->f[k]; ti[k] = gi->t[k];
        fj[k] = Fj[k]; tj[k] = Tj[k];
    }
    *nkick = 0;
    if (s->nfix > 1) return sand_error(SAND_EINVAL, "sand_law_pair: %zu kicks for one pair", s->nfix);
    if (s->nfix == 1) {
        const sim_fix *f = &s->fix[0];
        memcpy(kick->n, f->n, sizeof kick->n);
        kick->mu = f->mu;
        kick->dE = f->dE;
        kick->sign = f->sign;
        memcpy(kick->loss, f->loss, sizeof kick->loss);
        kick->lossy = f->lossy;
        kick->j_is_wall = f->j_is_wall;
        *nkick = 1;
    }
    tally_add(acc, s, !initial && !was && *live, was && !*live);
    return SAND_OK;
}

int sand_law_kick_apply(sand_law *law, const sand_law_kick *k, sand_law_body *i,
                        sand_law_body *j, sand_law_tally *acc)
{
    sand_sim *s = &law->s;
    int wall = load_pair(law, i, j);
    books_clear(s);
    if (sand_grow((void **)&s->fix, &s->capfix, 1, sizeof *s->fix)) return SAND_ENOMEM;
    sim_fix *f = &s->fix[0];
    memset(f, 0, sizeof *f);
    f->i = 0; f->j = wall ? 0 : 1; f->j_is_wall = wall;
    memcpy(f->n, k->n, sizeof f->n);
    f->mu = k->mu;
    f->dE = k->dE;
    f->sign = k->sign;
    memcpy(f->loss, k->loss, sizeof f->loss);
    f->lossy = k->lossy;
    s->nfix = 1;
    sand_fixes_apply(s);   /* events are not asked for: it cannot fail */
    memcpy(i->v, law->g[0].v, sizeof i->v);
    if (!wall) memcpy(j->v, law->g[1].v, sizeof j->v);
    tally_add(acc, s, 0, 0);
    return SAND_OK;
}

double sand_law_pot(const sand_law *law, int a, int b, const sand_law_state *c,
                    double pot[SAND_NCHANNELS])
{
    const sand_sim *s = law->base;
    sim_contact q;
    memset(&q, 0, sizeof q);
    q.pc = law_pair(law, a, b);
    state_load(&q, c);
    double V = 0.0;
    for (int k = 0; k < SAND_NCHANNELS; k++) pot[k] = 0.0;
    for (int m = 0; m < s->n_pot; m++) {
        int k = s->on_pot[m];
        pot[k] = s->rows[k]->pot(&q);
        V += pot[k];
    }
    return V;
}
