/* sim_integrate.c — the integrators, one row each: velocity Verlet
 * (kick-drift-kick, second order) and symplectic Euler (kick-drift, first
 * order), for translation, rotation, the contact pointers and the
 * twisting angles; the force evaluation they call; the rule each sets for
 * the work it does (which the channels' energy bookkeeping uses) and the
 * coarsest time step it is trusted with. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "sim_channel.h"
#include "util_vec3.h"

/* A driven wall: the applied force and the grains' push on it, along
 * its axis (a piston), by the same rule as the grains. */
static void kick_walls(sand_sim *sim, double h)
{
    for (size_t w = 0; w < sim->nw; w++) {
        sand_wall *wl = &sim->w[w];
        if (!(wl->mass > 0)) continue;
        double F = wl->force + wl->f[0] * wl->axis[0] + wl->f[1] * wl->axis[1] + wl->f[2] * wl->axis[2];
        for (int k = 0; k < 3; k++) wl->v[k] += h * F / wl->mass * wl->axis[k];
    }
}

static void kick(sand_sim *sim, double h)
{
    double a_t[SAND_MAX_TYPES], b_t[SAND_MAX_TYPES];
    sim_kick_factors(sim, h, a_t, b_t);
    size_t n = sim->n;
    SIM_FOR(sim, n, i, { sim_kick_grain(&sim->g[i], a_t, b_t); });
    kick_walls(sim, h);
}

/* The shrinking box over one drift: each periodic axis L' = L exp(-rate dt)
 * (a constant true strain rate, the same distance from quasi-static at
 * every filling factor, where a linear L(t) would strain ever faster as
 * the box closes), each grain remapped affinely about the origin,
 * x' = lo + (x - lo) L'/L (LAMMPS fix deform remap x), so a minimum-image
 * separation d becomes d L'/L across the boundary too. Velocities stay
 * peculiar (not remapped): the remap carries the mean flow, v is each
 * grain's velocity relative to it (the pressure's kinetic term), and a
 * grain crossing the boundary keeps its velocity (a streaming velocity
 * would jump by rate L there). */
static void box_remap(sand_sim *sim, double dt)
{
    double shrink = exp(-sim->box_rate * dt), f[3] = {1, 1, 1};
    for (int k = 0; k < 3; k++) {
        sim->box_strain[k] = 0.0;
        if (!(sim->periodic >> k & 1)) continue;
        double L = sim->box_L[k] * shrink;
        f[k] = L / sim->box_L[k];
        sim->box_strain[k] = f[k] - 1.0;
        sim->box_L[k] = L;
    }
    size_t n = sim->n;
    SIM_FOR(sim, n, i, {
        for (int k = 0; k < 3; k++) sim->g[i].x[k] = sim->box_lo[k] + (sim->g[i].x[k] - sim->box_lo[k]) * f[k];
    });
}

/* Grain i kicked by h (a_t, b_t), then drifted by dt: moved, its turn
 * over the drift as a matrix (A: contact pointers turn with their grain,
 * W07), its force and torque cleared for the evaluation that follows;
 * returns the square of its displacement since the neighbour build. */
static inline double kick_drift_grain(sand_sim *sim, size_t i, const double *a_t, const double *b_t,
                                      double dt, double (*A)[9])
{
    sand_grain *g = &sim->g[i];
    sim_kick_grain(g, a_t, b_t);
    for (int k = 0; k < 3; k++) g->x[k] += dt * g->v[k];
    if (A) sand_rotation(A[i], g->w, dt);
    memset(g->f, 0, sizeof g->f);
    memset(g->t, 0, sizeof g->t);
    const double *b = sim->x_built[i];
    double d0 = g->x[0] - b[0], d1 = g->x[1] - b[1], d2 = g->x[2] - b[2];
    return d0 * d0 + d1 * d1 + d2 * d2;
}

/* The kick of h and the drift of dt: the same operations as a kick, then
 * a drift, on the same values, and the forces cleared for the evaluation
 * that follows (forces_and_wall_work), in one pass over the grains (each pass is
 * the whole grain array through the cache; at 20,000 grains on two
 * threads the four passes, these two, the forces' clearing and the
 * neighbour test, were 14 % of a step). Returns the largest squared
 * displacement of a grain since the neighbour build (sand_cells_update),
 * or -1 where the box's remap moves them after. */
static double kick_drift(sand_sim *sim, double h, double dt)
{
    double a_t[SAND_MAX_TYPES], b_t[SAND_MAX_TYPES];
    sim_kick_factors(sim, h, a_t, b_t);
    size_t n = sim->n;
    double (*A)[9] = (sim->state & SIM_STATE_POINTERS) ? sim->rot : NULL;
    double worst = 0;
    if (sim_parallel(sim, n)) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(sim_threads(sim)) reduction(max : worst)
#endif
        for (size_t i = 0; i < n; i++) {
            double d = kick_drift_grain(sim, i, a_t, b_t, dt, A);
            if (d > worst) worst = d;   /* not fmax: a libm call here (NaN: sand_cells_update) */
        }
    } else {
        for (size_t i = 0; i < n; i++) {
            double d = kick_drift_grain(sim, i, a_t, b_t, dt, A);
            if (d > worst) worst = d;
        }
    }
    kick_walls(sim, h);
    if (sim->load) {
        /* Work of constant external loads: F.dx + T.dtheta (one sum, in
         * the grains' order). */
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
        if (wl->mass > 0) wl->travel += dt * (wl->v[0] * wl->axis[0] + wl->v[1] * wl->axis[1] + wl->v[2] * wl->axis[2]);
    }
    if (sim->box_rate > 0) {
        box_remap(sim, dt);
        worst = -1;
    }
    /* The contacts' pointers and twisting angles turn when the contacts
     * are next read, in the loop that evaluates them (sand_contacts_turn):
     * one pass over the contacts fewer a step. */
    sim->turn_pending = A != NULL || (sim->state & SIM_STATE_TWIST);
    return worst;
}

/* The forces at the current positions (the grains' cleared first unless
 * `cleared`: by the drift); then the grains kicked by h (> 0) if no load
 * is to be added, where the forces are gathered per grain (two threads),
 * in the gather's pass (s->kicked says so). */
static int forces(sand_sim *s, double h, int cleared)
{
    size_t n = s->n;
    if (!cleared) {
        SIM_FOR(s, n, i, {
            sand_grain *g = &s->g[i];
            memset(g->f, 0, sizeof g->f);
            memset(g->t, 0, sizeof g->t);
        });
    }
    for (size_t w = 0; w < s->nw; w++) {
        memset(s->w[w].f, 0, sizeof s->w[w].f);
        memset(s->w[w].t, 0, sizeof s->w[w].t);
    }
    int rc = sand_contacts_update(s, s->load ? 0.0 : h);
    if (rc) return rc;
    if (s->load) {
        SIM_FOR(s, n, i, {
            for (int k = 0; k < 3; k++) {
                s->g[i].f[k] += s->load[i][k];
                s->g[i].t[k] += s->load[i][3 + k];
            }
        });
    }
    return SAND_OK;
}

int sand_integrate_forces(sand_sim *s) { return forces(s, 0.0, 0); }

/* Forces at the new positions (after kick_drift, which cleared them),
 * with the walls' work over the drift by the integrator's rule (w_old for
 * the old force, w_new for the new); h > 0: the kick that follows, where
 * the gather can take it (forces). */
static int forces_and_wall_work(sand_sim *sim, double h)
{
    double w0 = sim->rule->w_old, w1 = sim->rule->w_new;
    /* Work of the box's remap, by the same rule: each pair's separation
     * moves by (L'/L - 1) d, so the work done on the contacts is
     * -sum_k strain_k sum_c f_k d_k (the virial; grain pairs only, no walls). */
    if (sim->box_rate > 0)
        for (int k = 0; k < 3; k++) sim->e.work_box -= w0 * sim->box_strain[k] * sim->virial[k];
    /* Work of wall w: -(w0 f_old + w1 f_new) . v_w dt, f = force on the wall. */
    for (size_t w = 0; w < sim->nw; w++) {
        const sand_wall *wl = &sim->w[w];
        sim->e.work_walls -= w0 * sim->dt *
            (wl->f[0] * wl->v[0] + wl->f[1] * wl->v[1] + wl->f[2] * wl->v[2]);
    }
    int rc = forces(sim, h, 1);
    if (rc) return rc;
    if (sim->box_rate > 0)
        for (int k = 0; k < 3; k++) sim->e.work_box -= w1 * sim->box_strain[k] * sim->virial[k];
    for (size_t w = 0; w < sim->nw; w++) {
        const sand_wall *wl = &sim->w[w];
        sim->e.work_walls -= w1 * sim->dt *
            (wl->f[0] * wl->v[0] + wl->f[1] * wl->v[1] + wl->f[2] * wl->v[2]);
    }
    return SAND_OK;
}

static int euler_step(sand_sim *sim)
{
    int rc;
    double moved2 = kick_drift(sim, sim->dt, sim->dt);
    sim->t += sim->dt;
    sim->step++;
    if ((rc = sand_cells_update(sim, moved2)) || (rc = forces_and_wall_work(sim, 0.0))) return rc;
    return sand_fixes_apply(sim);
}

static int verlet_step(sand_sim *sim)
{
    int rc;
    double moved2 = kick_drift(sim, 0.5 * sim->dt, sim->dt);
    sim->t += sim->dt;
    sim->step++;
    if ((rc = sand_cells_update(sim, moved2)) || (rc = forces_and_wall_work(sim, 0.5 * sim->dt))) return rc;
    if (sim->kicked) kick_walls(sim, 0.5 * sim->dt);   /* the grains' in the gather */
    else kick(sim, 0.5 * sim->dt);
    return sand_fixes_apply(sim);
}

int sand_integrate_step(sand_sim *sim) { return sim->rule->step(sim); }

/* Measured error of the stick/bounce threshold of two 0.6 um silica
 * grains (normal channel, touch at 0.37 delta_c into the gap) against the
 * energy balance sqrt(2 E_hyst/mu), by bisection to 1e-5, per steps per
 * period; a grain on a wall gives the same numbers (the error depends on
 * the resolution only). NAN: no speed sticks (the integrator breaks the
 * contact). Verlet is second order, Euler first; the floors
 * SAND_STEPS_PER_PERIOD_MIN_* (sand.h) are the coarsest resolutions
 * within 1 % (issue 4's pair tolerance). */
static const sim_spp_error err_verlet[] = {
    {3, NAN}, {4, NAN}, {5, -0.230}, {6, -0.151}, {8, -0.0709}, {10, -0.0416},
    {12, -0.0259}, {15, -0.0158}, {20, -0.00813}, {30, -0.00396}, {50, -0.00137},
    {100, -0.00032}, {0, 0}};
static const sim_spp_error err_euler[] = {
    {10, -0.219}, {20, -0.105}, {50, -0.0412}, {100, -0.0206}, {150, -0.0137},
    {200, -0.0103}, {250, -0.00822}, {300, -0.00684}, {400, -0.00513}, {0, 0}};
/* Measured error of one slip of a tangential mode when it sets dt: the
 * sliding mode of a free pair of 0.6 um silica grains kicked to an
 * elastic amplitude K xi_slide (K = 2.5 ... 6, eight values), its loss
 * against (K^2 - 1) k_s xi_slide^2 / 2, the worst over K per steps per
 * period of the mode (where in a step the slip starts and stops scatters
 * it). The rolling, twisting and coupled rolling+sliding modes give the
 * same to three digits (each is one spring with a limit). Within 1 % at
 * the same floors: Verlet 0.32 % at 20, Euler 0.050 % at 250. */
static const sim_spp_error slip_verlet[] = {
    {5, 0.0726}, {6, 0.0496}, {8, 0.0268}, {10, 0.0181}, {12, 0.0131}, {15, 0.00816},
    {20, 0.00323}, {30, 0.00203}, {50, 0.000439}, {100, 0.000188}, {200, 4.69e-5},
    {500, 7.3e-6}, {0, 0}};
static const sim_spp_error slip_euler[] = {
    {5, -0.644}, {10, -0.363}, {15, -0.192}, {20, -0.104}, {30, -0.0435}, {50, -0.0155},
    {100, -0.00383}, {150, -0.00175}, {200, -0.00094}, {250, -0.000496}, {300, -0.000438},
    {400, -0.000221}, {500, -0.000137}, {0, 0}};

/* The rules, indexed by sand_integrator. Work over one drift: velocity
 * Verlet is the trapezoid rule, symplectic Euler the left point (the kick
 * before the drift). */
static const sim_integrator_rule rules[] = {
    [SAND_INT_VERLET] = {"velocity Verlet", 0.5, 0.5, 1, SAND_STEPS_PER_PERIOD_MIN_VERLET,
                         SAND_IMPACT_STEPS_MIN_VERLET, err_verlet, slip_verlet, verlet_step},
    [SAND_INT_EULER] = {"symplectic Euler", 1.0, 0.0, 0, SAND_STEPS_PER_PERIOD_MIN_EULER,
                        SAND_IMPACT_STEPS_MIN_EULER, err_euler, slip_euler, euler_step},
};

/* The measured |error| at spp, log-log interpolated between the table's
 * rows; NAN where no pair sticks, or beyond the table's coarse end. */
static double spp_measured_error(const sim_spp_error *t, double spp)
{
    if (spp < t[0].spp) return NAN;
    for (size_t k = 0; t[k].spp > 0; k++) {
        if (spp == t[k].spp) return fabs(t[k].err);
        if (t[k + 1].spp > spp) {
            if (isnan(t[k].err) || isnan(t[k + 1].err)) return NAN;
            double f = log(spp / t[k].spp) / log(t[k + 1].spp / t[k].spp);
            return exp((1 - f) * log(fabs(t[k].err)) + f * log(fabs(t[k + 1].err)));
        }
    }
    return NAN;
}

/* Refuse a time step coarser than the integrator's floor on the mode that
 * sets dt, unless the caller allowed it (sand_sim_set_allow_coarse). The
 * message names the mode and quotes that mode's measured error. */
static int resolution_check(const sand_sim *s)
{
    const sim_integrator_rule *r = s->rule;
    double floor_spp = r->spp_min;
    double spp = s->steps_per_period;
    if (s->allow_coarse || spp >= floor_spp * (1 - 1e-12)) return SAND_OK;
    int normal = s->dt_mode == SAND_MODE_NORMAL;
    const sim_spp_error *t = normal ? r->err : r->err_slip;
    const char *measured = normal ? "a pair's stick/bounce threshold" : "one slip's dissipation";
    double err = spp_measured_error(t, spp), err_floor = spp_measured_error(t, floor_spp);
    char at[160];
    if (isnan(err)) {
        /* coarser than the finest row that still sticks */
        size_t k = 0;
        while (t[k + 1].spp > 0 && isnan(t[k].err)) k++;
        char none[48] = "";
        if (k > 0) snprintf(none, sizeof none, "; no pair sticks at all at %g", t[k - 1].spp);
        snprintf(at, sizeof at, "off by more than %.2g %% below %g steps per period%s",
                 100 * fabs(t[k].err), t[k].spp, none);
    } else
        snprintf(at, sizeof at, "off by %.3g %% at %.4g steps per period", 100 * err, spp);
    char what[128], fix[96];
    if (s->dt_set > 0) {
        snprintf(what, sizeof what, "dt = %.4g s (%.4g steps per period)", s->dt, spp);
        snprintf(fix, sizeof fix, "lower dt to <= %.4g s (or set dt = 0: automatic)",
                 s->min_period / floor_spp);
    } else {
        snprintf(what, sizeof what, "steps_per_period = %.4g", spp);
        snprintf(fix, sizeof fix, "raise steps_per_period to >= %g", floor_spp);
    }
    return sand_error(SAND_EINVAL,
                      "%s is below the %s floor of %g steps_per_period of the fastest enabled mode "
                      "(%s, %.4g s): %s is %s (measured; %.3g %% at %g); %s, or, for a "
                      "work-precision study, allow it (sand_sim_set_allow_coarse; scene: time.allow_coarse)",
                      what, r->name, floor_spp, sand_mode_name(s->dt_mode), s->min_period, measured, at,
                      100 * err_floor, floor_spp, fix);
}

int sand_integrate_prepare(sand_sim *s)
{
    s->rule = &rules[s->integ];
    return resolution_check(s);
}
