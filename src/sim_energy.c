/* sim_energy.c — the energy balance: the kinetic energy, each channel's
 * potential (from its row), the dissipated energies and works booked as
 * they happen; the terms as series columns; and the check that stops a
 * run whose total drifts from its start. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include "sim_channel.h"

static void kinetic(const sand_sim *s, double *kt, double *kr)
{
    double a = 0, b = 0;
    for (size_t i = 0; i < s->n; i++) {
        const sand_grain *g = &s->g[i];
        a += g->m * (g->v[0] * g->v[0] + g->v[1] * g->v[1] + g->v[2] * g->v[2]);
        b += g->I * (g->w[0] * g->w[0] + g->w[1] * g->w[1] + g->w[2] * g->w[2]);
    }
    *kt = 0.5 * a;
    *kr = 0.5 * b;
}

void sand_sim_energy(const sand_sim *s, sand_energy *e)
{
    *e = s->e;
    kinetic(s, &e->kin_trans, &e->kin_rot);
    /* potentials of the live contacts at their last evaluation */
    for (int k = 0; k < SAND_NCHANNELS; k++) e->pot[k] = 0.0;
    for (size_t c = 0; c < s->nc; c++)
        for (int m = 0; m < s->n_pot; m++) {
            int k = s->on_pot[m];
            e->pot[k] += s->rows[k]->pot(&s->c[c]);
        }
    e->kinetic = e->kin_trans + e->kin_rot;
    e->potential = 0.0;
    e->dissipated = e->diss_break;
    e->scale = fabs(e->kinetic);
    for (int k = 0; k < SAND_NCHANNELS; k++) {
        e->potential += e->pot[k];
        e->dissipated += e->diss[k];
        e->scale += fabs(e->pot[k]);
    }
    e->total = e->kinetic + e->potential + e->dissipated - e->work_walls - e->work_external - e->work_box;
    e->scale += fabs(e->dissipated);
    e->scale += fabs(e->work_walls);
    e->scale += fabs(e->work_external);
    e->scale += fabs(e->work_box);
}

int sand_energy_terms(const sand_energy *e, sand_energy_term *t)
{
    int n = 0;
#define TERM(v, ...) (snprintf(t[n].name, sizeof t[n].name, __VA_ARGS__), t[n++].value = (v))
    TERM(e->kin_trans, "E_kin_trans_erg");
    TERM(e->kin_rot, "E_kin_rot_erg");
    for (int k = 0; k < SAND_NCHANNELS; k++)
        if (sand_channel(k)->has_pot) TERM(e->pot[k], "E_pot_%s_erg", sand_channel(k)->name);
    TERM(e->diss_break, "E_diss_break_erg");
    for (int k = 0; k < SAND_NCHANNELS; k++)
        if (sand_channel(k)->has_diss) TERM(e->diss[k], "E_diss_%s_erg", sand_channel(k)->name);
    TERM(e->work_walls, "W_walls_erg");
    TERM(e->work_external, "W_external_erg");
    TERM(e->work_box, "W_box_erg");
    TERM(e->total, "E_total_erg");
#undef TERM
    return n;
}

/* The total must stay within tol * scale of its start: every source
 * (walls, loads) and every sink (each channel's losses, breaking) is
 * booked, so a drift either way is the integrator's error, a time step
 * too coarse for the state the run reached. (An event correction that
 * asks a pair for more energy than it has, counts.energy_clamps, leaves
 * the remainder as a rise.) */
int sand_energy_check(sand_sim *s)
{
    sand_energy e;
    sand_sim_energy(s, &e);
    double drift = e.total - s->E0;
    char fix[96];
    sand_step_advice(s, fix, sizeof fix);
    if (!isfinite(e.total))
        return sand_error(SAND_EUNSTABLE, "the energy is not finite at step %llu (t = %g s): %s",
                          (unsigned long long)s->step, s->t, fix);
    if (fabs(drift) > s->energy_tol * e.scale)
        return sand_error(SAND_EUNSTABLE,
                          "energy %s by %.3g of its scale in %llu steps (t = %g s) without "
                          "a %s: %s",
                          drift > 0 ? "grew" : "fell", fabs(drift) / e.scale,
                          (unsigned long long)s->step, s->t, drift > 0 ? "source" : "sink", fix);
    return SAND_OK;
}
