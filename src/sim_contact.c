/* sim_contact.c — the life of a contact: it forms when two grains (or a
 * grain and a wall) overlap, its channels give its force and torques each
 * step, it breaks beyond -delta_c; and the energy corrections that make
 * forming and breaking exact. What each channel does is in its row
 * (sim_channel.h); here the rows are called in table order. */
#include "config.h"
#include <math.h>
#include <string.h>
#include "sim_channel.h"
#include "util_grow.h"
#include "util_vec3.h"

/* A velocity correction of contact c's relative normal motion; sign: the
 * direction of motion (-1 approaching, +1 separating) if it is at rest. */
static sim_fix fix_of(const sim_contact *c, double sign)
{
    sim_fix f = {0};
    f.i = c->i; f.j = c->j; f.j_is_wall = c->pub.j_is_wall;
    memcpy(f.n, c->pub.n, sizeof f.n);
    f.mu = c->pc->mu;
    f.sign = sign;
    return f;
}

static int fix_push(sand_sim *sim, const sim_fix *f)
{
    int rc = sand_grow((void **)&sim->fix, &sim->capfix, sim->nfix + 1, sizeof *sim->fix);
    if (rc) return rc;
    sim->fix[sim->nfix++] = *f;
    return SAND_OK;
}

/* The conservative normal channels (a force along the normal with a
 * potential): their potential, and their force at an evaluation. */
static inline double normal_pot(const sand_sim *sim, const sim_contact *c)
{
    double V = 0.0;
    for (int m = 0; m < sim->n_cons; m++) V += sim->rows[sim->on_cons[m]]->pot(c);
    return V;
}

static inline double normal_force_of(const sand_sim *sim, const double fn[SAND_NCHANNELS])
{
    double F = 0.0;
    for (int m = 0; m < sim->n_cons; m++) F += fn[sim->on_cons[m]];
    return F;
}

/* The dissipative normal channels (without a potential): their loss over
 * the drift from force fn_old to fn_new (0 before touch and after break)
 * and overlap change dd. */
static inline void normal_losses(sand_sim *sim, const double fn_old[SAND_NCHANNELS],
                                 const double fn_new[SAND_NCHANNELS], double dd)
{
    for (int m = 0; m < sim->n_dnorm; m++) {
        int k = sim->on_dnorm[m];
        sim->e.diss[k] += sim_work_against(sim, fn_old[k], fn_new[k], dd);
    }
}

/* The force of contact c with a wall on the wall (f, and tj about its
 * centre). */
static void wall_apply(sand_sim *sim, const sim_contact *c, const sim_ceval *e)
{
    sand_wall *w = &sim->w[c->j];
    for (int k = 0; k < 3; k++) { w->f[k] += e->f[k]; w->t[k] += e->tj[k]; }
    if (w->is_plane) {
        /* a plane's torque about its point x: f acts at the contact
         * point x_i + (r_i - delta) n, on the plane */
        const sand_grain *gi = &sim->g[c->i];
        double arm[3], tmp[3];
        for (int k = 0; k < 3; k++) arm[k] = gi->x[k] + (gi->r - c->pub.delta) * c->pub.n[k] - w->x[k];
        sand_cross3(arm, e->f, tmp);
        for (int k = 0; k < 3; k++) w->t[k] += tmp[k];
    }
}

/* The virial of a grain pair in a periodic box: f_k d_k, f the full
 * force on j (tangential parts included), d = x_j - x_i the minimum image
 * (the pressure, sand_sim_box; the shrinking box's work). Summed in the
 * contacts' order on both paths, so the sum is that of one thread. */
static inline void virial_add(sand_sim *sim, const sim_contact *c, const sim_ceval *e)
{
    if (!sim->periodic || c->pub.j_is_wall) return;
    const double *xi = sim->g[c->i].x, *xj = sim->g[c->j].x;
    for (int k = 0; k < 3; k++) sim->virial[k] += e->f[k] * sim_image(sim, k, xj[k] - xi[k]);
}

/* The force of contact c on its bodies at once (the one-thread path):
 * f on j, -f on i, and the torques. */
static inline void apply(sand_sim *sim, const sim_contact *c, const sim_ceval *e)
{
    virial_add(sim, c, e);
    sand_grain *gi = &sim->g[c->i];
    for (int k = 0; k < 3; k++) { gi->f[k] -= e->f[k]; gi->t[k] += e->ti[k]; }
    if (c->pub.j_is_wall) {
        wall_apply(sim, c, e);
    } else {
        sand_grain *gj = &sim->g[c->j];
        for (int k = 0; k < 3; k++) { gj->f[k] += e->f[k]; gj->t[k] += e->tj[k]; }
    }
}

/* Each grain's contacts, in the contacts' order, and the wall contacts
 * (sim->gc_*: a counting sort over the contacts). */
static int gather_lists(sand_sim *sim)
{
    size_t n = sim->n, nc = sim->nc;
    if (sand_grow((void **)&sim->gc_start, &sim->gc_start_cap, n + 2, sizeof *sim->gc_start) ||
        sand_grow((void **)&sim->gc_k, &sim->gc_k_cap, 2 * nc + 1, sizeof *sim->gc_k) ||
        sand_grow((void **)&sim->wc_k, &sim->wc_k_cap, nc + 1, sizeof *sim->wc_k))
        return SAND_ENOMEM;
    size_t *start = sim->gc_start;   /* start[i + 1]: grain i's count, then where it fills */
    memset(start, 0, (n + 2) * sizeof *start);
    sim->nwc = 0;
    for (size_t k = 0; k < nc; k++) {
        start[sim->c[k].i + 1]++;
        if (sim->c[k].pub.j_is_wall) sim->wc_k[sim->nwc++] = k;
        else start[sim->c[k].j + 1]++;
    }
    for (size_t i = 0; i < n; i++) start[i + 1] += start[i];
    for (size_t k = 0; k < nc; k++) {
        const sim_contact *c = &sim->c[k];
        sim->gc_k[start[c->i]++] = 2 * k;
        if (!c->pub.j_is_wall) sim->gc_k[start[c->j]++] = 2 * k + 1;
    }
    for (size_t i = n; i > 0; i--) start[i] = start[i - 1];   /* back to the starts */
    start[0] = 0;
    sim->gc_valid = 1;
    return SAND_OK;
}

/* The contacts' forces on the bodies: f on j, -f on i, and the torques;
 * each grain's sum in the contacts' order (in parallel over grains), each
 * wall's in the order of its contacts; then each grain kicked by h if
 * h > 0 (one pass over the grains fewer). */
static int forces_gather(sand_sim *sim, double h)
{
    if (!sim->gc_valid && gather_lists(sim)) return SAND_ENOMEM;
    size_t n = sim->n;
    const sim_ceval *ce = sim->ce;
    const size_t *start = sim->gc_start, *gk = sim->gc_k;
    double a_t[SAND_MAX_TYPES], b_t[SAND_MAX_TYPES];
    int kick = h > 0;
    if (kick) sim_kick_factors(sim, h, a_t, b_t);
    SIM_FOR(sim, n, i, {
        sand_grain *g = &sim->g[i];
        for (size_t q = start[i]; q < start[i + 1]; q++) {
            const sim_ceval *e = &ce[gk[q] >> 1];
            if (gk[q] & 1) {
                for (int k = 0; k < 3; k++) { g->f[k] += e->f[k]; g->t[k] += e->tj[k]; }
            } else {
                for (int k = 0; k < 3; k++) { g->f[k] -= e->f[k]; g->t[k] += e->ti[k]; }
            }
        }
        if (kick) sim_kick_grain(g, a_t, b_t);
    });
    sim->kicked = kick;
    for (size_t q = 0; q < sim->nwc; q++) wall_apply(sim, &sim->c[sim->wc_k[q]], &ce[sim->wc_k[q]]);
    return SAND_OK;
}

/* Geometry of a pair: unit normal from i to j, distance, overlap. */
static inline double pair_geometry(const sand_sim *sim, size_t i, size_t j, int wall,
                                   double n[3], double *L)
{
    const double *xi = sim->g[i].x, *xj = sim_pos_j(sim, j, wall);
    if (wall && sim->w[j].is_plane) {
        /* A plane: n = -normal, L = the centre's height above it,
         * delta = r_i - L (the limit of r_i + r_j - |x_j - x_i|). */
        const double *np = sim->w[j].normal;
        double h = (xi[0] - xj[0]) * np[0] + (xi[1] - xj[1]) * np[1] + (xi[2] - xj[2]) * np[2];
        n[0] = -np[0]; n[1] = -np[1]; n[2] = -np[2];
        *L = h;
        return sim->g[i].r - h;
    }
    double rj = wall ? sim->w[j].r : sim->g[j].r;
    double d[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
    if (sim->periodic)   /* the minimum image (a wall sphere is refused then) */
        for (int k = 0; k < 3; k++) d[k] = sim_image(sim, k, d[k]);
    double l = sqrt(sand_dot3(d, d));
    *L = l;
    double s = l > 0 ? 1.0 / l : 0.0;
    n[0] = d[0] * s; n[1] = d[1] * s; n[2] = d[2] * s;
    return sim->g[i].r + rj - l;
}

/* The normal forces of contact c at overlap delta (normal n already in
 * c) into its record e, its torques zeroed; each channel keeps in c what
 * the next step needs. Touches c, e and fl alone (contacts are evaluated
 * in parallel); contact_take does the rest. */
static void contact_normal(const sand_sim *sim, sim_contact *c, sim_ceval *e, sim_cflag *fl, double delta)
{
    sand_contact *q = &c->pub;
    double Fn = 0.0;
    q->delta = delta;
    for (int m = 0; m < sim->n_normal; m++) {
        int k = sim->on_normal[m];
        c->fn[k] = sim->rows[k]->normal(sim, c, delta);
        Fn += c->fn[k];
    }
    for (int k = 0; k < 3; k++) {
        e->f[k] = Fn * q->n[k];
        e->ti[k] = e->tj[k] = 0.0;
    }
    fl->slipped = 0;
}

/* ... and the springs' (distance L): a new contact's forces and torques. */
static void contact_force(const sand_sim *sim, sim_contact *c, sim_ceval *e, sim_cflag *fl, double delta,
                          double L)
{
    contact_normal(sim, c, e, fl, delta);
    if (sim->n_spring) sand_springs_update(sim, c, L, e->f, e->ti, e->tj, e->loss, &fl->slipped);
    c->delta_prev = delta;
}

/* Evaluations of n contacts, counted per channel. */
static void evals_count(sand_sim *sim, uint64_t n)
{
    for (int m = 0; m < sim->n_normal; m++) sim->counts.evals[sim->on_normal[m]] += n;
    for (int m = 0; m < sim->n_spring; m++) sim->counts.evals[sim->on_spring[m]] += n;
}

/* The serial part of an evaluation, in the contacts' order: the slips'
 * losses and events. */
static int contact_take(sand_sim *sim, const sim_contact *c, const sim_ceval *e, unsigned slipped)
{
    for (int m = 0; slipped && m < sim->n_spring; m++) {
        int k = sim->on_spring[m];
        if (!(slipped & 1u << k)) continue;
        sim->e.diss[k] += e->loss[k];
        sim->counts.events[k]++;
        int rc = sand_event_push(sim, sim->rows[k]->info.event, c->i, c->j, c->pub.j_is_wall, e->loss[k]);
        if (rc) return rc;
    }
    return SAND_OK;
}

void sand_open_collect(sand_sim *sim)
{
    sim->nopen = 0;
    sim->open_valid = 1;
    for (size_t i = 0; i < sim->n; i++)
        for (size_t e = sim->nb_start[i]; e < sim->nb_start[i + 1]; e++)
            if (sim->nb_c[e] < 0) sand_open_push(sim, i, e);
}

void sand_open_push(sand_sim *sim, size_t i, size_t e)
{
    if (!sim->open_valid) return;
    if (sand_grow((void **)&sim->open, &sim->open_cap, sim->nopen + 1, sizeof *sim->open)) {
        sim->open_valid = 0;
        return;
    }
    sim->open[sim->nopen][0] = i;
    sim->open[sim->nopen][1] = e;
    sim->nopen++;
}

/* Remove contact k (swap with the last), fixing back-pointers. */
static void contact_remove(sand_sim *sim, size_t k)
{
    sim_contact *c = &sim->c[k];
    if (c->pub.j_is_wall) sim->wnb_c[c->nb] = -1;
    else {
        sim->nb_c[c->nb] = -1;
        sand_open_push(sim, c->i < c->j ? c->i : c->j, (size_t)c->nb);   /* listed under the lower */
    }
    size_t last = sim->nc - 1;
    if (sim->npre == sim->nc) {   /* during the evaluation: the last one's geometry moves too */
        sim->pre[k] = sim->pre[last];
        sim->npre--;
    }
    if (k != last) {
        sim->c[k] = sim->c[last];
        sim->ce[k] = sim->ce[last];
        sim->cf[k] = sim->cf[last];
        sim_contact *m = &sim->c[k];
        if (m->pub.j_is_wall) sim->wnb_c[m->nb] = (long)k;
        else sim->nb_c[m->nb] = (long)k;
    }
    sim->nc--;
    sim->gc_valid = 0;
}

static const sim_pairc *pair_of(const sand_sim *sim, size_t i, size_t j, int wall)
{
    int ti = sim->g[i].type;
    return wall ? &sim->pgw[j * (size_t)sim->ntypes + ti]
                : &sim->pgg[(size_t)ti * sim->ntypes + sim->g[j].type];
}

/* Create a contact between i and j (entry nb of the neighbour list). */
static sim_contact *contact_new(sand_sim *sim, size_t i, size_t j, int wall, long nb,
                                const double n[3], double delta)
{
    if (sand_grow((void **)&sim->c, &sim->capc, sim->nc + 1, sizeof *sim->c) ||
        sand_grow((void **)&sim->ce, &sim->capce, sim->nc + 1, sizeof *sim->ce) ||
        sand_grow((void **)&sim->cf, &sim->capcf, sim->nc + 1, sizeof *sim->cf))
        return NULL;
    size_t k = sim->nc++;
    sim_contact *c = &sim->c[k];
    memset(c, 0, sizeof *c);
    sim->gc_valid = 0;
    /* Orient the contact from the lower to the higher user index (the
     * internal order is spatial, sim_cells.c): the same i, j and normal as
     * without the reordering. */
    double s = 1.0;
    if (!wall && sim->id[i] > sim->id[j]) {
        size_t t = i; i = j; j = t;
        s = -1.0;
    }
    c->pc = pair_of(sim, i, j, wall);
    c->nb = nb;
    c->i = i;
    c->j = j;
    c->pub.i = sim->id[i];
    c->pub.j = wall ? j : sim->id[j];
    c->pub.j_is_wall = wall;
    c->pub.t_made = sim->t;
    c->pub.delta = delta;
    c->delta_prev = delta;
    for (int d = 0; d < 3; d++) {
        c->pub.n[d] = s * n[d];
        c->pub.n1[d] = s * n[d];     /* pointers unstretched: xi = zeta = 0 */
        c->pub.n2[d] = -s * n[d];
    }
    if (wall && sim->w[j].is_plane) {
        /* the plane's contact point under the grain: sw = P (x_i - x_w) */
        const double *np = sim->w[j].normal, *xw = sim->w[j].x, *xg = sim->g[i].x;
        double h = (xg[0] - xw[0]) * np[0] + (xg[1] - xw[1]) * np[1] + (xg[2] - xw[2]) * np[2];
        for (int d = 0; d < 3; d++) c->sw[d] = xg[d] - xw[d] - h * np[d];
    }
    if (wall) sim->wnb_c[nb] = (long)k;
    else sim->nb_c[nb] = (long)k;
    return c;
}

/* A new contact during the run: touch detected at delta >= 0 after a
 * drift from delta_prev < 0 with no force between the two. The exact
 * dynamics gained -V(delta) from the snap onto the JKR branch; the
 * integrator credited its own share of the new force. The difference,
 * and the losses at touch (asperity), are applied after the step. */
static int contact_form(sand_sim *sim, size_t i, size_t j, int wall, long nb,
                        const double n[3], double delta, double L)
{
    /* Overlap before the drift: positions minus the drift velocity. */
    double dt = sim->dt;
    const double *xi = sim->g[i].x, *xj = sim_pos_j(sim, j, wall);
    const double *vi = sim->g[i].v, *vj = sim_vel_j(sim, j, wall);
    double rj = wall ? sim->w[j].r : sim->g[j].r;
    double d0[3];
    for (int k = 0; k < 3; k++) d0[k] = (xj[k] - dt * vj[k]) - (xi[k] - dt * vi[k]);
    if (sim->periodic && !wall)   /* the minimum image, as in pair_geometry */
        for (int k = 0; k < 3; k++) d0[k] = sim_image(sim, k, d0[k]);
    double delta_prev = wall && sim->w[j].is_plane
        ? sim->g[i].r + sand_dot3(d0, sim->w[j].normal)   /* r_i - height before the drift */
        : sim->g[i].r + rj - sqrt(sand_dot3(d0, d0));
    double u_touch = sim_rel_normal_velocity(sim, i, j, wall, n);

    sim_contact *c = contact_new(sim, i, j, wall, nb, n, delta);
    if (!c) return SAND_ENOMEM;
    sim_cflag fl;
    contact_force(sim, c, &sim->ce[c - sim->c], &fl, delta, L);
    evals_count(sim, 1);
    int rc = contact_take(sim, c, &sim->ce[c - sim->c], fl.slipped);
    if (rc) return rc;
    sim->counts.made++;
    rc = sand_event_push(sim, SAND_EV_MADE, c->i, c->j, wall, 0.0);
    if (rc) return rc;

    /* The normal forces acted over the second part of the step only. */
    static const double none[SAND_NCHANNELS];
    double dd = delta - delta_prev;
    normal_losses(sim, none, c->fn, dd);
    sim_fix f = fix_of(c, -1.0);
    /* Exact work from touch to delta is -V(delta); the integrator's is
     * -w_new F (delta - delta_prev). */
    f.dE = -normal_pot(sim, c) + sim_work_against(sim, 0.0, normal_force_of(sim, c->fn), dd);
    double E_loss = 0.0;
    if (u_touch < 0) {
        /* Losses at first contact (asperity, PD08 eqs. 7-10), of E_kin of
         * the relative normal motion at touch, capped by it. */
        double E_kin = 0.5 * f.mu * u_touch * u_touch;
        for (int k = 0; k < SAND_NCHANNELS; k++) {
            const sim_channel *ch = sim->rows[k];
            if (!(sim->channels & ch->info.bit) || !ch->touch_loss) continue;
            double E = ch->touch_loss(sim, c, E_kin);
            f.loss[k] = E < E_kin ? E : E_kin;
            f.lossy |= ch->info.bit;
            E_loss += f.loss[k];
        }
    }
    if (u_touch * u_touch > c->pc->u2_fast && u_touch < 0) {
        /* Too fast for dt even after the losses? (sim_impact.c) */
        double E_kin = 0.5 * f.mu * u_touch * u_touch - E_loss;
        if (E_kin > 0.5 * f.mu * c->pc->u2_fast) return sand_impact_stop(sim, c, u_touch, E_kin);
    }
    if (f.dE != 0.0 || f.lossy) return fix_push(sim, &f);
    return SAND_OK;
}

/* A contact breaks at delta < -delta_c after a drift from delta_prev: the
 * exact work of the conservative normal force from delta_prev to -delta_c
 * is V(delta_prev) - V(-delta_c) (normal: V(a_break) = E_hyst); the
 * integrator's is -w_old F_prev (delta - delta_prev). The elastic energy
 * left, V(-delta_c) plus the springs' (sand_springs_break), is dissipated
 * by breaking; the dissipative forces lose w_old F_prev (delta -
 * delta_prev). */
static int contact_break(sand_sim *sim, size_t k, double delta, const double n[3])
{
    sim_contact *c = &sim->c[k];
    sand_contact *q = &c->pub;
    static const double none[SAND_NCHANNELS];
    double dd = delta - c->delta_prev;
    normal_losses(sim, c->fn, none, dd);
    double lost = 0.0, dV = 0.0;
    for (int m = 0; m < sim->n_cons; m++) {
        const sim_channel *ch = sim->rows[sim->on_cons[m]];
        double V_break = ch->pot_break(c);
        lost += V_break;
        dV += ch->pot(c) - V_break;   /* V at the last evaluation: its radius is still c's */
    }
    if (sim->n_spring) lost += sand_springs_break(sim, c, n);
    sim->e.diss_break += lost;
    sim->counts.broken++;
    int rc = sand_event_push(sim, SAND_EV_BROKEN, c->i, c->j, q->j_is_wall, lost);
    if (rc) return rc;
    if (sim->n_cons) {
        sim_fix f = fix_of(c, 1.0);
        /* The impulse along the current line of centres (the contact's n
         * is the last evaluation's): off it, the fix would exert a torque
         * about the pair's centre of mass and change angular momentum. */
        memcpy(f.n, n, sizeof f.n);
        f.dE = dV + sim_work_against(sim, normal_force_of(sim, c->fn), 0.0, dd);
        rc = fix_push(sim, &f);
        if (rc) return rc;
    }
    contact_remove(sim, k);
    return SAND_OK;
}

/* Whether grain i's entry e is open and now overlaps. */
static inline int entry_touches(const sand_sim *sim, size_t i, size_t e)
{
    if (sim->nb_c[e] >= 0) return 0;
    double L, n[3];
    return pair_geometry(sim, i, sim->nb_j[e], 0, n, &L) >= 0;
}

/* Whether grain i has an open neighbour-list entry that now overlaps. */
static int grain_touches(const sand_sim *sim, size_t i)
{
    for (size_t e = sim->nb_start[i]; e < sim->nb_start[i + 1]; e++)
        if (entry_touches(sim, i, e)) return 1;
    return 0;
}

/* Open neighbour-list entries that now overlap become contacts: during
 * the run by contact_form (event, energy fixes, fast-impact check), at
 * t = 0 (initial) silently. Grain pairs first, then grain-wall pairs.
 * The grains with an overlap are found in parallel, the contacts made in
 * the grains' order. */
static int contacts_scan(sand_sim *sim, int initial)
{
    size_t n = sim->n;
    if (sand_grow((void **)&sim->scan, &sim->capscan, n + 1, 1)) return SAND_ENOMEM;
    unsigned char *touch = sim->scan;
    if (!initial && sim->open_valid && !sim->scan_all && sim->nopen <= n / 4) {
        /* few open entries (a tree-like aggregate): those alone, not
         * every grain's list (a tenth of a PCA step at 10^5 grains) */
        sim->open_scans++;
        memset(touch, 0, n);
        for (size_t q = 0; q < sim->nopen; q++) {
            size_t i = sim->open[q][0];
            if (!touch[i]) touch[i] = (unsigned char)entry_touches(sim, i, sim->open[q][1]);
        }
    } else
        SIM_FOR(sim, n, i, { touch[i] = (unsigned char)grain_touches(sim, i); });
    for (size_t i = 0, w = 0; i < n || w < sim->nw;) {
        int wall = i >= n;
        if (!wall && !touch[i]) { i++; continue; }
        size_t e0 = wall ? sim->wnb_start[w] : sim->nb_start[i];
        size_t e1 = wall ? sim->wnb_start[w + 1] : sim->nb_start[i + 1];
        for (size_t e = e0; e < e1; e++) {
            if ((wall ? sim->wnb_c[e] : sim->nb_c[e]) >= 0) continue;
            size_t a = wall ? sim->wnb_i[e] : i, b = wall ? w : sim->nb_j[e];
            double L, n3[3];
            double delta = pair_geometry(sim, a, b, wall, n3, &L);
            if (delta < 0) continue;
            if (initial) {
                if (!contact_new(sim, a, b, wall, (long)e, n3, delta)) return SAND_ENOMEM;
            } else {
                int rc = contact_form(sim, a, b, wall, (long)e, n3, delta, L);
                if (rc) return rc;
            }
        }
        if (wall) w++; else i++;
    }
    return SAND_OK;
}

/* Whether the step from delta_prev to delta of contact c is made exact:
 * the integrator allows it and a conservative channel asks for it. */
static inline int exact_step(const sand_sim *sim, double delta_prev, double delta)
{
    if (!sim->rule->exact_steps) return 0;
    for (int m = 0; m < sim->n_cons; m++) {
        const sim_channel *ch = sim->rows[sim->on_cons[m]];
        if (ch->exact && ch->exact(delta_prev, delta)) return 1;
    }
    return 0;
}

/* What an existing contact's evaluation carries from its first part to
 * its last (contacts_eval). */
typedef struct eval_state {
    double delta, L, delta_prev, V_prev, fn_prev[SAND_NCHANNELS];
    int exact;
    sim_tangent t, pre;   /* the springs' state, and as the drift left it */
} eval_state;

/* The first part of an existing contact's evaluation (the contacts are
 * evaluated in parallel): whether it breaks (then nothing else: 0), else
 * its normal forces into its record e. */
static int eval_begin(const sand_sim *sim, sim_contact *c, const sim_pre *g, sim_ceval *e, sim_cflag *fl,
                      eval_state *s)
{
    sand_contact *q = &c->pub;
    s->delta = g->delta;
    s->L = g->L;
    fl->fused = 0;
    fl->broken = s->delta < -c->pc->p.delta_c;
    if (fl->broken) {
        e->delta = s->delta;
        memcpy(e->n, g->n, sizeof e->n);
        return 0;
    }
    memcpy(q->n, g->n, sizeof q->n);
    s->delta_prev = c->delta_prev;
    memcpy(s->fn_prev, c->fn, sizeof s->fn_prev);
    /* A step the integrator cannot do accurately (the normal channel's
     * near touch, sim_normal.c) gets the exact work V(delta_prev) -
     * V(delta) instead of its own (only where the integrator's kinetic
     * change is its weighted work: Verlet, not Euler). One comparison on
     * other steps. */
    s->exact = exact_step(sim, s->delta_prev, s->delta);
    s->V_prev = s->exact ? normal_pot(sim, c) : 0.0;
    contact_normal(sim, c, e, fl, s->delta);
    return 1;
}

/* Its last part, after the springs: its dissipative normal losses and the
 * energy of an exact step's fix. */
static void eval_end(const sand_sim *sim, sim_contact *c, sim_ceval *e, sim_cflag *fl, const eval_state *s)
{
    c->delta_prev = s->delta;
    double dd = s->delta - s->delta_prev;
    for (int m = 0; m < sim->n_dnorm; m++) {
        int k = sim->on_dnorm[m];
        e->loss[k] = sim_work_against(sim, s->fn_prev[k], c->fn[k], dd);
    }
    if (sim->n_dnorm) fl->dloss = e->loss[sim->on_dnorm[0]];
    fl->exact = (unsigned char)s->exact;
    if (s->exact) {
        e->sign = s->delta > s->delta_prev ? -1.0 : 1.0;
        e->dE = (s->V_prev - normal_pot(sim, c)) +
                sim_work_against(sim, normal_force_of(sim, s->fn_prev), normal_force_of(sim, c->fn), dd);
    }
}

/* Whether the fused evaluation may take the scene's contacts: every
 * channel on but perhaps the asperity's, and not switched off. */
static inline int fused_on(const sand_sim *sim)
{
    return sim->fused && (sim->channels | SAND_CH_ASPERITY) == SAND_CH_ALL;
}

/* The fused evaluation's last part, where no spring slipped: the springs'
 * state t kept, their forces (roll_force, slide_force, twist_force), and
 * the damping's loss over the drift from delta_prev (eval_end). */
static inline void fused_finish(const sand_sim *sim, sim_contact *restrict c, const sim_tangent *restrict t,
                                double delta_prev, double fd_prev, sim_ceval *restrict e, sim_cflag *restrict fl)
{
    const sand_pair *p = &c->pc->p;
    sand_contact *q = &c->pub;
    const double *n = q->n, *n1 = q->n1, *n2 = q->n2;
    double *f = e->f, *ti = e->ti, *tj = e->tj, tmp[3];
    c->phi_prev = q->phi;
    memcpy(q->xi, t->xi, sizeof q->xi);
    memcpy(q->zeta, t->zeta, sizeof q->zeta);
    double sr = p->k_roll * p->R * p->R;
    sand_cross3(n1, n2, tmp);
    for (int k = 0; k < 3; k++) {
        ti[k] -= sr * tmp[k];
        tj[k] += sr * tmp[k];
    }
    double ss = p->k_slide * t->dn / t->L, si = p->k_slide * t->ri, sj = p->k_slide * t->rj;
    for (int k = 0; k < 3; k++) f[k] += ss * t->zeta[k];
    sand_cross3(n1, t->zeta, tmp);
    for (int k = 0; k < 3; k++) ti[k] -= si * tmp[k];
    sand_cross3(n2, t->zeta, tmp);
    for (int k = 0; k < 3; k++) tj[k] += sj * tmp[k];
    double st = p->k_twist * q->phi;
    for (int k = 0; k < 3; k++) {
        ti[k] -= st * n[k];
        tj[k] += st * n[k];
    }
    c->delta_prev = q->delta;
    e->loss[SAND_CHANNEL_DAMPING] = sim_work_against(sim, fd_prev, c->fn[SAND_CHANNEL_DAMPING], q->delta - delta_prev);
    fl->dloss = e->loss[SAND_CHANNEL_DAMPING];
    fl->exact = 0;
}

/* The common case in one piece (issue 12): an existing contact of two
 * grains with every channel on but the asperity's (which acts at touch
 * only), at a step the rows take no differently: no break, no exact step,
 * its root found (sand_jkr_roots). The rows' calls through the table,
 * their copies of the state and their loops over the channels were most
 * of the kernel's instructions (bench/PROFILE.md). The same operations as
 * the rows' (eval_begin, normal_force, damping_force, sand_springs_begin,
 * roll_force, slide_force, twist_force), in their order, so the results
 * are the rows' to the bit (tests/test-fused.c).
 *
 * 0 (nothing written): the rows are to take the contact; 1: evaluated;
 * 2: a spring is beyond its limit, the normal forces are in e and the
 * springs' state as the drift left it in s (t and pre), for the rows'
 * slips, losses and forces. */
SIM_INLINE int eval_fused(const sand_sim *sim, sim_contact *restrict c, const sim_pre *restrict g,
                             sim_ceval *restrict e, sim_cflag *restrict fl, eval_state *restrict s)
{
    const sim_pairc *pc = c->pc;
    const sand_pair *p = &pc->p;
    sand_contact *q = &c->pub;
    double delta = g->delta, delta_prev = c->delta_prev, y = g->y;
    if (q->j_is_wall || !(y > 0) || delta < -p->delta_c) return 0;
    if (sim->rule->exact_steps && sand_near_touch(delta_prev, delta)) return 0;   /* normal_exact's */
    const sand_grain *gi = &sim->g[c->i], *gj = &sim->g[c->j];
    const double *n = g->n;

    /* the normal channels: JKR (PD08 eq. 13), damping (PD08 eq. 11) */
    memcpy(q->n, n, sizeof q->n);
    q->delta = delta;
    c->y = y;
    double y3 = y * y * y;
    q->a = p->a0 * y * y;
    q->F_n = 4.0 * p->Fc * y3 * (y3 - 1.0);
    double u = (gj->v[0] - gi->v[0]) * n[0] + (gj->v[1] - gi->v[1]) * n[1] + (gj->v[2] - gi->v[2]) * n[2];
    double fd_prev = c->fn[SAND_CHANNEL_DAMPING];
    c->fn[SAND_CHANNEL_NORMAL] = q->F_n;
    c->fn[SAND_CHANNEL_DAMPING] = -pc->c_damp * u;
    double Fn = 0.0;
    Fn += q->F_n;
    Fn += c->fn[SAND_CHANNEL_DAMPING];
    for (int k = 0; k < 3; k++) {
        e->f[k] = Fn * n[k];
        e->ti[k] = e->tj[k] = 0.0;
    }
    fl->broken = 0;
    fl->slipped = 0;
    fl->fused = 1;

    /* the springs' state (springs_state, W07) */
    sim_tangent t;
    const double *n1 = q->n1, *n2 = q->n2;
    double d[3];
    t.ri = gi->r;
    t.rj = gj->r;
    t.L = g->L;
    t.plane = NULL;
    for (int k = 0; k < 3; k++) {
        t.xi[k] = p->R * (n1[k] + n2[k]);
        d[k] = t.ri * n1[k] - t.rj * n2[k];
    }
    t.dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
    for (int k = 0; k < 3; k++) t.zeta[k] = d[k] - t.dn * n[k];
    t.phi = q->phi;
    if (sand_slip_beyond(t.xi, p->xi_roll, p->R) || sand_slip_beyond(t.zeta, p->xi_slide, p->R) ||
        fabs(q->phi) > p->phi_twist) {
        s->delta = delta;
        s->L = g->L;
        s->delta_prev = delta_prev;
        s->fn_prev[SAND_CHANNEL_DAMPING] = fd_prev;
        s->exact = 0;
        s->t = s->pre = t;
        return 2;
    }
    fused_finish(sim, c, &t, delta_prev, fd_prev, e, fl);
    return 1;
}

/* Existing contacts k .. k + m - 1 (m <= 4, their geometry in sim->pre)
 * evaluated into e[0 .. m), fl[0 .. m), each touching only itself and its
 * record; their rolling slips side by side (sand_springs_roll4). */
SIM_CLONES static void contacts_eval(const sand_sim *sim, size_t k, size_t m, sim_ceval *e, sim_cflag *fl)
{
    eval_state s[4];
    sim_contact *cs[4] = {0};
    sim_tangent *ts[4] = {0};
    size_t live[4], n = 0;
    int fused = fused_on(sim), kind[4];   /* kind: eval_fused's, or 0: the rows' */
    for (size_t l = 0; l < m; l++) {
        kind[l] = fused ? eval_fused(sim, &sim->c[k + l], &sim->pre[k + l], &e[l], &fl[l], &s[l]) : 0;
        if (kind[l] == 1) continue;
        if (kind[l] || eval_begin(sim, &sim->c[k + l], &sim->pre[k + l], &e[l], &fl[l], &s[l])) live[n++] = l;
    }
    if (!n) return;
    if (sim->n_spring) {
        unsigned taken = 0, rolled[4];
        size_t ns = 0, sl[4] = {0};   /* the lanes whose springs the rows take */
        for (size_t i = 0; i < n; i++) {
            size_t l = live[i];
            cs[ns] = &sim->c[k + l];
            ts[ns] = &s[l].t;
            if (!kind[l]) sand_springs_begin(sim, cs[ns], s[l].L, &s[l].t, &s[l].pre);
            sl[ns++] = l;
        }
        if (sim->channels & SAND_CH_ROLL) {   /* the first spring: its slips taken first */
            sand_springs_roll4(sim, cs, ts, ns, rolled);
            taken = SAND_CH_ROLL;
            for (size_t i = 0; i < ns; i++) fl[sl[i]].slipped = rolled[i];
        }
        for (size_t i = 0; i < ns; i++) {
            size_t l = sl[i];
            sand_springs_finish(sim, cs[i], &s[l].t, &s[l].pre, taken, e[l].f, e[l].ti, e[l].tj, e[l].loss,
                                &fl[l].slipped);
        }
    }
    for (size_t i = 0; i < n; i++) eval_end(sim, &sim->c[k + live[i]], &e[live[i]], &fl[live[i]], &s[live[i]]);
}

/* The serial part of contact k's evaluation e, in the contacts' order:
 * broken (then *broke = 1: the last contact is now k), or its slips,
 * losses and fix taken; most contacts have none of them (inline: a call
 * per contact was 4 % of a PCA step). */
static int contact_settle_rest(sand_sim *sim, size_t k, const sim_ceval *e, const sim_cflag *fl);
static inline int contact_settle(sand_sim *sim, size_t k, const sim_ceval *e, const sim_cflag *fl, int *broke)
{
    *broke = fl->broken;
    if (!(fl->broken | fl->exact) && !fl->slipped && sim->n_dnorm <= 1) return SAND_OK;
    return contact_settle_rest(sim, k, e, fl);
}

static int contact_settle_rest(sand_sim *sim, size_t k, const sim_ceval *e, const sim_cflag *fl)
{
    int rc;
    if (fl->broken) return contact_break(sim, k, e->delta, e->n);
    sim_contact *c = &sim->c[k];
    if (fl->slipped && (rc = contact_take(sim, c, e, fl->slipped))) return rc;
    /* the first dissipative normal channel's loss: losses_take */
    for (int m = 1; m < sim->n_dnorm; m++) sim->e.diss[sim->on_dnorm[m]] += e->loss[sim->on_dnorm[m]];
    if (fl->exact) {
        sim_fix f = fix_of(c, e->sign);
        f.dE = e->dE;
        if ((rc = fix_push(sim, &f))) return rc;
    }
    return SAND_OK;
}

/* The drift's turn of contacts k .. k + m - 1 (sand_contacts_turn):
 * their pointers turned by their grains' matrices (W07; walls do not
 * turn), and their twisting angles by the relative spin about the normal
 * of their last evaluation. */
SIM_INLINE void contacts_turn(const sand_sim *sim, size_t k, size_t m)
{
    const double (*A)[9] = (sim->state & SIM_STATE_POINTERS) ? (const double (*)[9])sim->rot : NULL;
    int twist = (sim->state & SIM_STATE_TWIST) != 0;
    static const double zero[3] = {0, 0, 0};
    for (size_t l = k; l < k + m; l++) {
        sim_contact *c = &sim->c[l];
        sand_contact *q = &c->pub;
        if (A) {
            sand_rotate_by(q->n1, A[c->i]);
            if (!q->j_is_wall) sand_rotate_by(q->n2, A[c->j]);
        }
        if (twist) {
            const double *wi = sim->g[c->i].w;
            const double *wj = q->j_is_wall ? zero : sim->g[c->j].w;
            q->phi += sim->dt * ((wi[0] - wj[0]) * q->n[0] + (wi[1] - wj[1]) * q->n[1] +
                                 (wi[2] - wj[2]) * q->n[2]);
        }
    }
}

void sand_contacts_turn(sand_sim *sim)
{
    if (!sim->turn_pending) return;
    size_t nc = sim->nc;
    SIM_FOR(sim, nc, k, { contacts_turn(sim, k, 1); });
    sim->turn_pending = 0;
}

/* The geometry now of contacts k .. k + m - 1 (m <= SAND_ROOT_LANES), and
 * their JKR roots (sim->pre), found side by side. */
SIM_CLONES static void contacts_geometry(const sand_sim *sim, size_t k, size_t m)
{
    if (sim->turn_pending) contacts_turn(sim, k, m);
    for (size_t l = 0; l < m; l++) {
        const sim_contact *c = &sim->c[k + l];
        sim_pre *g = &sim->pre[k + l];
        g->delta = pair_geometry(sim, c->i, c->j, c->pub.j_is_wall, g->n, &g->L);
    }
    if (sim->channels & SAND_CH_NORMAL) sand_jkr_roots(sim, sim->pre, k, m);
}

/* Contacts k .. k + m - 1 (m <= SAND_ROOT_LANES): their geometry and
 * roots side by side, then their evaluations four at a time, into e and
 * fl. */
static void contacts_block(const sand_sim *sim, size_t k, size_t m, sim_ceval *e, sim_cflag *fl)
{
    contacts_geometry(sim, k, m);
    for (size_t q = 0; q < m; q += 4) contacts_eval(sim, k + q, m - q < 4 ? m - q : 4, e + q, fl + q);
}

/* The damping losses apart from the serial pass. sim->dl[k]: the loss of
 * the contact at k when the evaluation began, 0 if it broke. */
#define SIM_CHUNK 64

static int losses_room(sand_sim *sim, size_t nc)
{
    size_t nq = nc / SIM_CHUNK + 1;
    if (sand_grow((void **)&sim->dl, &sim->capdl, nc + 1, sizeof *sim->dl) ||
        sand_grow((void **)&sim->dl_chunk, &sim->capchunk, nq, sizeof *sim->dl_chunk) ||
        sand_grow((void **)&sim->chunk_ev, &sim->capchunk_ev, nq, sizeof *sim->chunk_ev))
        return SAND_ENOMEM;
    return SAND_OK;
}

/* A contact's entry in sim->dl from its evaluation. */
static inline double loss_of(const sand_sim *sim, const sim_cflag *fl)
{
    return fl->broken || !sim->n_dnorm ? 0.0 : fl->dloss;
}

/* The loss of chunk q of nc contacts, in their order. */
static double chunk_loss(const sand_sim *sim, size_t q, size_t nc)
{
    size_t k1 = (q + 1) * SIM_CHUNK < nc ? (q + 1) * SIM_CHUNK : nc;
    double sum = 0.0;
    for (size_t k = q * SIM_CHUNK; k < k1; k++) sum += sim->dl[k];
    return sum;
}

/* The step's damping loss: the chunks' in their order. */
static void losses_take(sand_sim *sim, size_t nc)
{
    if (!sim->n_dnorm) return;
    double sum = 0.0;
    for (size_t q = 0; q * SIM_CHUNK < nc; q++) sum += sim->dl_chunk[q];
    sim->e.diss[sim->on_dnorm[0]] += sum;
}

/* One thread: each block of four contacts evaluated, then settled and
 * its forces applied in the contacts' order, in one pass (the records on
 * the stack), as the threads' passes do it over all contacts. */
static int contacts_update_serial(sand_sim *sim)
{
    int rc, broke;
    uint64_t taken = 0;
    size_t nc0 = sim->nc;
    for (size_t b = 0; b < sim->nc;) {
        /* a block evaluated, then settled and applied in order */
        size_t m = sim->nc - b < SAND_ROOT_LANES ? sim->nc - b : SAND_ROOT_LANES, orig[SAND_ROOT_LANES];
        sim_ceval e[SAND_ROOT_LANES];
        sim_cflag fl[SAND_ROOT_LANES];
        contacts_block(sim, b, m, e, fl);
        for (size_t i = 0; i < m; i++) orig[i] = b + i;
        for (size_t i = 0; i < m;) {
            size_t k = b + i;
            sim->dl[orig[i]] = loss_of(sim, &fl[i]);
            if ((rc = contact_settle(sim, k, &e[i], &fl[i], &broke))) return rc;
            if (broke) {
                /* the last contact is now k: evaluated if it was in this
                 * block (its record moves too, the block ends before its
                 * old place), else evaluated now */
                size_t last = sim->nc;
                orig[i] = last;
                if (last == k) m = i;
                else if (last < b + m) {
                    e[i] = e[last - b];
                    fl[i] = fl[last - b];
                    m = last - b;
                } else
                    contacts_block(sim, k, 1, &e[i], &fl[i]);
                continue;
            }
            apply(sim, &sim->c[k], &e[i]);
            sim->fused_evals += fl[i].fused;
            taken++;
            i++;
        }
        b += m;
    }
    for (size_t q = 0; q * SIM_CHUNK < nc0; q++) sim->dl_chunk[q] = chunk_loss(sim, q, nc0);
    losses_take(sim, nc0);
    evals_count(sim, taken);
    sim->npre = 0;
    sim->turn_pending = 0;   /* every contact turned; the new ones formed after the drift */
    size_t old = sim->nc;
    if ((rc = contacts_scan(sim, 0))) return rc;
    for (size_t k = old; k < sim->nc; k++) apply(sim, &sim->c[k], &sim->ce[k]);   /* the new contacts */
    return SAND_OK;
}

static int contacts_update(sand_sim *sim, double kick)
{
    int rc, broke;
    size_t nc = sim->nc;
    /* The records cost memory traffic that only threads repay. */
    if (!sim_parallel(sim, nc)) return contacts_update_serial(sim);
    /* Existing contacts: each evaluated on its own, in parallel (guided:
     * the contacts made late, appended at the end, are the ones that
     * slip and cost most; halves by index left one thread waiting 22 %
     * of the time on a 20,000-grain block) ... */
    int every = sim->n_dnorm > 1;   /* the serial pass takes the other dissipative normal channels */
    SIM_FOR_WORK(sim, nc, (nc + SIM_CHUNK - 1) / SIM_CHUNK, q, guided, {
        size_t k1 = (q + 1) * SIM_CHUNK < nc ? (q + 1) * SIM_CHUNK : nc;
        unsigned char ev = (unsigned char)every;
        for (size_t k = q * SIM_CHUNK; k < k1; k += SAND_ROOT_LANES) {
            size_t m = k1 - k < SAND_ROOT_LANES ? k1 - k : SAND_ROOT_LANES;
            contacts_block(sim, k, m, &sim->ce[k], &sim->cf[k]);
        }
        for (size_t k = q * SIM_CHUNK; k < k1; k++) {
            const sim_cflag *f = &sim->cf[k];
            sim->dl[k] = loss_of(sim, f);
            ev |= f->broken | f->exact | (f->slipped != 0);
        }
        sim->dl_chunk[q] = chunk_loss(sim, q, nc);
        sim->chunk_ev[q] = ev;
    });
    /* ... then, in their order, broken or settled: the losses, events and
     * fixes in the order of a serial loop, whatever the threads; a chunk
     * with none of them is passed over (its contacts not read: on two
     * threads each line read here was the other core's). */
    uint64_t taken = 0;
    for (size_t k = 0; k < sim->nc;) {
        if (k % SIM_CHUNK == 0 && !sim->chunk_ev[k / SIM_CHUNK]) {
            size_t k1 = k + SIM_CHUNK < sim->nc ? k + SIM_CHUNK : sim->nc;
            taken += k1 - k;
            k = k1;
            continue;
        }
        if ((rc = contact_settle(sim, k, &sim->ce[k], &sim->cf[k], &broke))) return rc;
        if (broke) continue;   /* the last contact, evaluated, is now k */
        taken++;
        k++;
    }
    losses_take(sim, nc);   /* after the breaks' own, as on one thread */
    evals_count(sim, taken);
    sim->npre = 0;
    sim->turn_pending = 0;   /* every contact turned; the new ones formed after the drift */
    if ((rc = contacts_scan(sim, 0))) return rc;
    if (sim->periodic)
        for (size_t k = 0; k < sim->nc; k++) virial_add(sim, &sim->c[k], &sim->ce[k]);
    return forces_gather(sim, kick);
}

int sand_contacts_update(sand_sim *sim, double kick)
{
    size_t nc = sim->nc;
    if (sand_grow((void **)&sim->ce, &sim->capce, nc + 1, sizeof *sim->ce) ||
        sand_grow((void **)&sim->cf, &sim->capcf, nc + 1, sizeof *sim->cf) ||
        sand_grow((void **)&sim->pre, &sim->cappre, nc + 1, sizeof *sim->pre) || losses_room(sim, nc))
        return SAND_ENOMEM;
    sim->virial[0] = sim->virial[1] = sim->virial[2] = 0.0;
    sim->npre = nc;
    sim->kicked = 0;
    int rc = contacts_update(sim, kick);
    sim->npre = 0;
    return rc;
}

int sand_contacts_initial(sand_sim *sim)
{
    /* Contacts present at t = 0 form silently: no loss, no event. */
    sim->nc = 0;
    return contacts_scan(sim, 1);
}

/* The reduced mass of a fix's relative normal motion: a driven wall
 * moves along its axis only, so its inverse mass counts by (n . axis)^2. */
static double fix_mu(const sand_sim *sim, const sim_fix *f)
{
    if (!f->j_is_wall || !(sim->w[f->j].mass > 0)) return f->mu;
    const sand_wall *wl = &sim->w[f->j];
    double c = sand_dot3(f->n, wl->axis);
    return 1.0 / (1.0 / sim->g[f->i].m + c * c / wl->mass);
}

/* Change the relative normal velocity of a pair so that the kinetic
 * energy of its relative normal motion changes by dE (momentum conserved;
 * a wall, being kinematic, takes no impulse and does work instead). */
static void pair_kick(sand_sim *sim, const sim_fix *f, double u_new)
{
    double u = sim_rel_normal_velocity(sim, f->i, f->j, f->j_is_wall, f->n);
    double du = u_new - u;
    sand_grain *gi = &sim->g[f->i];
    if (f->j_is_wall && sim->w[f->j].mass > 0) {
        /* A driven wall takes the impulse along its axis (fix_mu): the
         * energy it gains is taken from the grains' side as work. */
        sand_wall *wl = &sim->w[f->j];
        double c = sand_dot3(f->n, wl->axis), J = fix_mu(sim, f) * du;
        double va = sand_dot3(wl->v, wl->axis), va_new = va + J * c / wl->mass;
        for (int k = 0; k < 3; k++) {
            gi->v[k] -= J / gi->m * f->n[k];
            wl->v[k] = va_new * wl->axis[k];
        }
        sim->e.work_walls -= 0.5 * wl->mass * (va_new * va_new - va * va);
    } else if (f->j_is_wall) {
        /* dv_i = -du n; the wall's reaction does work -m du (n . v_wall). */
        const double *vw = sim->w[f->j].v;
        for (int k = 0; k < 3; k++) gi->v[k] -= du * f->n[k];
        sim->e.work_walls += -gi->m * du * sand_dot3(f->n, vw);
    } else {
        sand_grain *gj = &sim->g[f->j];
        double J = f->mu * du;      /* impulse on j along n */
        for (int k = 0; k < 3; k++) {
            gi->v[k] -= J / gi->m * f->n[k];
            gj->v[k] += J / gj->m * f->n[k];
        }
    }
}

int sand_fixes_apply(sand_sim *sim)
{
    for (size_t k = 0; k < sim->nfix; k++) {
        const sim_fix *f = &sim->fix[k];
        double u = sim_rel_normal_velocity(sim, f->i, f->j, f->j_is_wall, f->n);
        double dE = f->dE;
        for (int m = 0; f->lossy && m < SAND_NCHANNELS; m++) {
            if (!(f->lossy & 1u << m)) continue;
            dE -= f->loss[m];
            sim->e.diss[m] += f->loss[m];
            sim->counts.events[m]++;
            int rc = sand_event_push(sim, sim->rows[m]->info.event, f->i, f->j, f->j_is_wall,
                                     f->loss[m]);
            if (rc) return rc;
        }
        double u2 = u * u + 2.0 * dE / fix_mu(sim, f);
        if (u2 < 0) {
            /* The pair cannot give up that much: it stops. The remainder
             * stays visible as an error in the energy balance. */
            u2 = 0;
            sim->counts.energy_clamps++;
        }
        double dir = u != 0 ? copysign(1.0, u) : f->sign;
        pair_kick(sim, f, dir * sqrt(u2));
    }
    sim->nfix = 0;
    return SAND_OK;
}
