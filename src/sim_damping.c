/* sim_damping.c — the damping channel: F = -c v_n along the normal while
 * in contact (PD08 eq. 11), c chosen to remove a fraction of a pair's
 * vibration energy in a number of small-amplitude periods (PD08 sect.
 * 2.3; sand_pair_damping), or given. A dissipative force: the work the
 * integrator does against it is its loss (sim_contact.c). */
#include "config.h"
#include <math.h>
#include "sim_channel.h"

enum { DAMP_REMOVED, DAMP_PERIODS, DAMP_C };

static const sand_channel_param damping_params[] = {
    [DAMP_REMOVED] = {"removed", "", 0.95, 0, 1, 0, 0,
                      "fraction of a pair's vibration energy removed (PD08 sect. 2.3: 95 %) ..."},
    [DAMP_PERIODS] = {"periods", "", 100, 0, 1e9, 0, 1,
                      "... in this many small-amplitude periods (PD08 sect. 2.3: about 100)"},
    [DAMP_C] = {"c", "g/s", 0, 0, INFINITY, 1, 0,
                "damping constant for every pair; 0: from removed and periods, per pair type"},
};

static void damping_pair(const sand_sim *sim, sim_pairc *pc)
{
    const double *par = sim->par[SAND_CHANNEL_DAMPING];
    pc->c_damp = par[DAMP_C] > 0 ? par[DAMP_C]
                                 : sand_pair_damping(&pc->p, par[DAMP_REMOVED], par[DAMP_PERIODS]);
}

/* PD08 eq. 11: F = -c v_z along the normal: resists d delta/dt = -u. */
static double damping_force(const sand_sim *sim, sim_contact *c, double delta)
{
    (void)delta;
    double u = sim_rel_normal_velocity(sim, c->i, c->j, c->pub.j_is_wall, c->pub.n);
    return -c->pc->c_damp * u;
}

const sim_channel sand_channel_damping = {
    .info = {.name = "damping", .bit = SAND_CH_DAMPING,
             .doc = "viscous force -c v_n along the normal while in contact (PD08 eq. 11)",
             .has_diss = 1, .event = SAND_EV_NONE,
             .nparams = 3, .params = damping_params},
    .pair = damping_pair,
    .normal = damping_force,
};
