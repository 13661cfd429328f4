/* test-sim-wall-drive.c — a driven wall (sand_sim_set_wall_mass): a
 * plane of mass M pushed by a constant force F along its axis,
 * integrated with the grains.
 *
 * Closed forms: a free wall moves as F t^2 / (2 M) (velocity Verlet
 * integrates a constant force exactly; symplectic Euler's kick-drift
 * gives F dt^2 n (n + 1) / (2 M), larger by dt / t); a wall pushing (or
 * pulling off) one grain changes the total momentum along its axis by
 * exactly F t (the contact forces are equal and opposite, the break's
 * energy fix an impulse pair), and the applied force's work F u equals
 * the kinetic energy of both bodies plus the contact's potential energy
 * change plus what breaking dissipated, to Verlet's second-order error
 * (halving dt divides it by about 4). */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include "sand.h"
#include "tap.h"
#include "must.h"

static sand_material silica;
static const double r = 0.6e-4;

/* A plane pushed by F against a grain at rest at the origin (its surface
 * at x = r - overlap, facing -x); or, far (1 cm), touching nothing. */
static sand_sim *setup(double M, double F, double overlap, int far, sand_integrator integ, double spp)
{
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_channels(s, SAND_CH_NORMAL));
    MUST(sand_sim_set_integrator(s, integ));
    MUST(sand_sim_set_steps_per_period(s, spp));
    MUST(sand_sim_set_allow_coarse(s, 1));
    MUST_INDEX(sand_sim_add_grain(s, (double[3]){0, 0, 0}, NULL, NULL, r));
    double xs = far ? 1.0 : r - overlap;
    long w = MUST_INDEX(sand_sim_add_plane(s, (double[3]){xs, 0, 0}, (double[3]){-1, 0, 0}, NULL));
    MUST(sand_sim_set_wall_mass(s, (size_t)w, M, (double[3]){-1, 0, 0}, F));
    MUST(sand_sim_prepare(s));
    return s;
}

/* Momentum along the axis (-x) and the closed-form energy residual
 * F u - (KE_wall + KE_grain + U - U0 + dissipated), over F u. */
typedef struct { double P, Pwant, eres, travel; int contacts; } push_out;
static push_out push(double M, double F, double T, double spp)
{
    sand_pair p;
    MUST(sand_pair_init(&p, &silica, r, SAND_FLAT));
    sand_sim *s = setup(M, F, p.delta0, 0, SAND_INT_VERLET, spp);
    sand_energy e;
    sand_sim_energy(s, &e);
    double U0 = e.potential;
    MUST(sand_sim_run(s, T));
    const sand_wall *w = sand_sim_wall(s, 0);
    const sand_grain *g = sand_sim_grain(s, 0);
    sand_sim_energy(s, &e);
    push_out o;
    o.P = M * -w->v[0] + g->m * -g->v[0];
    o.Pwant = F * sand_sim_time(s);
    double KEw = 0.5 * M * w->v[0] * w->v[0];
    o.eres = (F * w->travel - (KEw + e.kinetic + e.potential - U0 + e.dissipated)) / fabs(F * w->travel);
    o.travel = w->travel;
    o.contacts = (int)sand_sim_contact_count(s);
    sand_sim_free(s);
    return o;
}

int main(void)
{
    tap_plan(14);
    MUST(sand_material_preset("silica", &silica));
    double m = 4.0 / 3.0 * M_PI * r * r * r * silica.rho;

    /* A free wall: x = F t^2 / (2 M), v = F t / M. */
    {
        double M = 10 * m, F = 5e-3;
        sand_sim *s = setup(M, F, 0, 1, SAND_INT_VERLET, 50);
        double dt = sand_sim_dt(s);
        MUST(sand_sim_run(s, 1000 * dt));
        double t = sand_sim_time(s);
        const sand_wall *w = sand_sim_wall(s, 0);
        tap_close(w->travel, F * t * t / (2 * M), 1e-12, "free wall (Verlet): travel = F t^2 / 2M");
        tap_close(1.0 - w->x[0], F * t * t / (2 * M), 1e-9, "free wall (Verlet): its position moved by the travel");
        tap_close(-w->v[0], F * t / M, 1e-12, "free wall (Verlet): v = F t / M");
        tap_ok(w->v[1] == 0 && w->v[2] == 0, "free wall: it moves along its axis only");
        sand_sim_free(s);
        s = setup(M, F, 0, 1, SAND_INT_EULER, 300);
        dt = sand_sim_dt(s);
        MUST(sand_sim_run(s, 1000 * dt));
        t = sand_sim_time(s);
        /* kick then drift: x_n = F dt^2 n (n + 1) / (2 M) */
        tap_close(sand_sim_wall(s, 0)->travel, F * t * (t + dt) / (2 * M), 1e-12,
                  "free wall (Euler): travel = F t (t + dt) / 2M");
        sand_sim_free(s);
    }

    /* A wall pushing a grain resting on it at the JKR rest overlap:
     * momentum F t, energy F u, for a wall heavier and lighter than the
     * grain; F a third of the pull-off force (small amplitude). */
    double T = 2e-8;
    double Ms[2] = {10 * m, 0.5 * m};
    for (int q = 0; q < 2; q++) {
        push_out a = push(Ms[q], 5e-3, T, 50), b = push(Ms[q], 5e-3, T, 100);
        tap_close(a.P, a.Pwant, 1e-10, "push: total momentum along the axis = F t");
        tap_ok(fabs(a.eres) < 1e-3, "push (M = %g m): F u = KE + dU to %.2g (< 1e-3 at 50 steps per period)",
               Ms[q] / m, a.eres);
        tap_ok(fabs(b.eres) < 0.35 * fabs(a.eres) || fabs(b.eres) < 1e-9,
               "push: the energy residual is second order in dt (%.3g at 50, %.3g at 100 steps per period)", a.eres,
               b.eres);
    }

    /* Pulled off: a wall of the grain's mass pulled by F = -5 F_c would
     * drag the grain with 2.5 F_c, beyond the pull-off force: the contact
     * breaks, and the break's energy fix is an impulse pair on the grain
     * and the wall. */
    {
        sand_pair p;
        MUST(sand_pair_init(&p, &silica, r, SAND_FLAT));
        push_out a = push(m, -5 * p.Fc, 4e-8, 50);
        tap_ok(a.contacts == 0, "pull-off: the contact broke");
        tap_close(a.P, a.Pwant, 1e-10, "pull-off: total momentum = F t through the break");
        tap_ok(fabs(a.eres) < 2e-3, "pull-off: F u = KE + dU + dissipated to %.2g", a.eres);
    }
    return tap_done();
}
