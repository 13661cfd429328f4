/* integrate.c — the integrators: velocity Verlet (kick-drift-kick, second
 * order) and symplectic Euler (kick-drift, first order), for translation,
 * rotation, the contact pointers and the twisting angles. */
#include "config.h"
#include <math.h>
#include <string.h>
#include "sim_internal.h"

static void kick(sand_sim *sim, double h)
{
    /* grains of one type share mass and inertia: 1/m, 1/I per type */
    double a_t[SAND_MAX_TYPES], b_t[SAND_MAX_TYPES];
    for (int t = 0; t < sim->ntypes; t++) {
        a_t[t] = h * sim->type_inv_m[t];
        b_t[t] = h * sim->type_inv_I[t];
    }
    for (size_t i = 0; i < sim->n; i++) {
        sand_grain *g = &sim->g[i];
        double a = a_t[g->type], b = b_t[g->type];
        for (int k = 0; k < 3; k++) {
            g->v[k] += a * g->f[k];
            g->w[k] += b * g->t[k];
        }
    }
}

static void drift(sand_sim *sim, double dt)
{
    for (size_t i = 0; i < sim->n; i++) {
        sand_grain *g = &sim->g[i];
        for (int k = 0; k < 3; k++) g->x[k] += dt * g->v[k];
    }
    if (sim->load) {
        /* Work of constant external loads: F.dx + T.dtheta. */
        for (size_t i = 0; i < sim->n; i++) {
            const double *L = sim->load[i];
            const sand_grain *g = &sim->g[i];
            for (int k = 0; k < 3; k++)
                sim->e.work_external += dt * (L[k] * g->v[k] + L[3 + k] * g->w[k]);
        }
    }
    for (size_t w = 0; w < sim->nw; w++) {
        sand_wall *wl = &sim->w[w];
        for (int k = 0; k < 3; k++) wl->x[k] += dt * wl->v[k];
    }
    if (sim->channels & SAND_CH_TANGENTIAL) {
        /* Contact pointers turn with their grain (W07); walls do not turn.
         * The twisting angle integrates the relative spin about the normal.
         * Each grain's turn, the Cayley map of sim_rotate, as a matrix
         * once per grain: n' = n + A n. */
        static const double zero[3] = {0, 0, 0};
        double (*A)[9] = sim->rot;
        for (size_t i = 0; i < sim->n; i++) sim_rotation(A[i], sim->g[i].w, dt);
        for (size_t k = 0; k < sim->nc; k++) {
            sim_contact *c = &sim->c[k];
            sand_contact *q = &c->pub;
            const double *wi = sim->g[c->i].w;
            const double *wj = q->j_is_wall ? zero : sim->g[c->j].w;
            sim_rotate_by(q->n1, A[c->i]);
            if (!q->j_is_wall) sim_rotate_by(q->n2, A[c->j]);
            q->phi += dt * ((wi[0] - wj[0]) * q->n[0] + (wi[1] - wj[1]) * q->n[1] +
                            (wi[2] - wj[2]) * q->n[2]);
        }
    }
}

/* Forces at the new positions, with the walls' work over the drift by the
 * integrator's rule (w0 for the old force, w1 for the new). */
static int forces_and_wall_work(sand_sim *sim, double w0, double w1)
{
    /* Work of wall w: -(w0 f_old + w1 f_new) . v_w dt, f = force on the wall. */
    for (size_t w = 0; w < sim->nw; w++) {
        const sand_wall *wl = &sim->w[w];
        sim->e.work_walls -= w0 * sim->dt *
            (wl->f[0] * wl->v[0] + wl->f[1] * wl->v[1] + wl->f[2] * wl->v[2]);
    }
    int rc = sim_forces(sim);
    if (rc) return rc;
    for (size_t w = 0; w < sim->nw; w++) {
        const sand_wall *wl = &sim->w[w];
        sim->e.work_walls -= w1 * sim->dt *
            (wl->f[0] * wl->v[0] + wl->f[1] * wl->v[1] + wl->f[2] * wl->v[2]);
    }
    return SAND_OK;
}

int sim_integrate_step(sand_sim *sim)
{
    double dt = sim->dt;
    int rc;
    if (sim->integ == SAND_INT_EULER) {
        kick(sim, dt);
        drift(sim, dt);
        sim->t += dt;
        sim->step++;
        if ((rc = sim_neighbors_maybe_build(sim))) return rc;
        if ((rc = forces_and_wall_work(sim, 1.0, 0.0))) return rc;
    } else {
        kick(sim, 0.5 * dt);
        drift(sim, dt);
        sim->t += dt;
        sim->step++;
        if ((rc = sim_neighbors_maybe_build(sim))) return rc;
        if ((rc = forces_and_wall_work(sim, 0.5, 0.5))) return rc;
        kick(sim, 0.5 * dt);
    }
    return sim_fixes_apply(sim);
}
