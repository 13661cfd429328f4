/* sim_run.c — running a simulation: prepare freezes the scene (the pair
 * table, the time step, the neighbour lists, the contacts present at
 * t = 0), then step and run advance it, deliver its events and watch its
 * energy balance. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sim_channel.h"

/* A pair whose contact at rest already compresses it beyond R/4 is
 * outside the JKR model (SAND_COMPRESSION_MAX, sand.h). */
static int pair_in_model(const sand_sim *s, const sand_pair *p, const char *what)
{
    if (!(s->channels & SAND_CH_NORMAL) || p->delta0 <= SAND_COMPRESSION_MAX * p->R) return SAND_OK;
    char r2[32];
    if (isinf(p->r2)) snprintf(r2, sizeof r2, "flat");
    else snprintf(r2, sizeof r2, "%g cm", p->r2);
    return sand_error(SAND_EINVAL,
                      "%s %g cm and %s: their contact at rest compresses them by delta0 = %.4g cm, beyond R/4 = "
                      "%.4g cm where the JKR model (a contact small beside the radius) ends (a0 = %.3g R): lower "
                      "the material's gamma (%g erg/cm^2), or raise its E (%g dyn/cm^2) or the radii",
                      what, p->r1, r2, p->delta0, SAND_COMPRESSION_MAX * p->R, p->a0 / p->R, p->mat.gamma,
                      p->mat.E);
}

/* The shortest small-amplitude period of a pair type over the modes of
 * the enabled channels (material.c), and which mode it is: the time step
 * resolves the fastest mode the scene has, not only the normal one. */
static void period_take(double *T, sand_mode *mode, const sand_pair *p, unsigned channels)
{
    sand_mode m;
    double t = sand_pair_period_min(p, channels, &m);
    if (t < *T) { *T = t; *mode = m; }
}

/* The pair table and time step. */
static int pairs_prepare(sand_sim *s)
{
    int nt = s->ntypes, rc;
    size_t count[SAND_MAX_TYPES] = {0};
    for (size_t i = 0; i < s->n; i++) count[s->g[i].type]++;
    free(s->pgg); free(s->pgw);
    s->pgg = calloc((size_t)(nt ? nt * nt : 1), sizeof *s->pgg);
    s->pgw = calloc(s->nw * (size_t)(nt ? nt : 1) + 1, sizeof *s->pgw);
    if (!s->pgg || !s->pgw) return sand_error(SAND_ENOMEM, "out of memory (pair table)");
    double Tmin = INFINITY;
    sand_mode mode = SAND_MODE_NORMAL;
    for (int a = 0; a < nt; a++)
        for (int b = 0; b < nt; b++) {
            sim_pairc *pc = &s->pgg[a * nt + b];
            if ((rc = sand_pair_init(&pc->p, &s->mat, s->type_r[a], s->type_r[b]))) return rc;
            pc->mu = pc->p.mu;
            if (a != b || count[a] >= 2) {
                if ((rc = pair_in_model(s, &pc->p, "grains of radius"))) return rc;
                period_take(&Tmin, &mode, &pc->p, s->channels);
            }
        }
    for (size_t w = 0; w < s->nw; w++)
        for (int a = 0; a < nt; a++) {
            sim_pairc *pc = &s->pgw[w * (size_t)nt + a];
            if ((rc = sand_pair_init(&pc->p, &s->mat, s->type_r[a], s->w[w].r))) return rc;
            /* A wall is kinematic: infinite mass and inertia, never
             * turning; the reduced mass is the grain's. */
            sand_pair_set_wall(&pc->p);
            if (s->w[w].mass > 0) {
                /* A driven wall moves along its axis: on it, the pair's
                 * reduced mass m M / (m + M) sets the normal period (the
                 * wall never turns, nor moves sideways). */
                double m = pc->p.m1, M = s->w[w].mass;
                pc->p.mu = m * M / (m + M);
                pc->p.period = 2.0 * M_PI * sqrt(pc->p.mu / pc->p.k_n);
                pc->p.v_crit = sqrt(2.0 * pc->p.E_hyst / pc->p.mu);
            }
            pc->mu = pc->p.mu;
            if ((rc = pair_in_model(s, &pc->p, "a grain and a wall of radius"))) return rc;
            period_take(&Tmin, &mode, &pc->p, s->channels);
        }
    if (!isfinite(Tmin) && nt > 0)   /* a lone grain */
        Tmin = sand_pair_period_min(&s->pgg[0].p, s->channels, &mode);
    /* The channels' own pair constants. */
    for (size_t k = 0; k < (size_t)nt * nt + s->nw * (size_t)nt; k++) {
        sim_pairc *pc = k < (size_t)nt * nt ? &s->pgg[k] : &s->pgw[k - (size_t)nt * nt];
        for (int ch = 0; ch < SAND_NCHANNELS; ch++)
            if ((s->channels & s->rows[ch]->info.bit) && s->rows[ch]->pair)
                s->rows[ch]->pair(s, pc);
    }
    s->min_period = Tmin;   /* the period of the mode that sets dt */
    s->dt_mode = mode;
    s->dt = s->dt_set > 0 ? s->dt_set : Tmin / s->steps_per_period;
    if (nt == 0 && !(s->dt_set > 0)) return sand_error(SAND_EINVAL, "no time step: the scene has no grains");
    if (!(s->dt > 0 && isfinite(s->dt)))
        return sand_error(SAND_EINVAL, "no time step: the shortest contact period %g s over %g steps per period "
                          "is not a finite positive time step: set dt", Tmin, s->steps_per_period);
    if (s->dt_set > 0) s->steps_per_period = Tmin / s->dt;
    if ((rc = sand_integrate_prepare(s))) return rc;
    sand_impact_limits(s);
    return SAND_OK;
}

/* A periodic box the search and the contacts can keep (sand_sim_set_periodic):
 * each pair in reach has one image in reach when the box is at least twice
 * the longest cutoff; the grains start inside; walls do not repeat, so a
 * plane lies along the periodic axes and a wall sphere is refused. */
static int periodic_check(const sand_sim *s)
{
    if (s->box_rate > 0 && !s->periodic)
        return sand_error(SAND_EINVAL, "shrinking box: a strain rate needs a periodic axis (sand_sim_set_periodic)");
    if (s->box_rate > 0 && s->nw)   /* the remap moves grains along a plane, whose contacts it would shear */
        return sand_error(SAND_EINVAL, "shrinking box: a strain rate with walls is not supported (%zu walls): "
                          "remove the walls or the strain rate", s->nw);
    if (!s->periodic) return SAND_OK;
    static const char name[] = "xyz";
    double rmax = 0;
    for (size_t i = 0; i < s->n; i++) rmax = fmax(rmax, s->g[i].r);
    double cut = 2.0 * rmax + s->skin;
    for (int k = 0; k < 3; k++) {
        if (!(s->periodic >> k & 1)) continue;
        if (!(s->box_L[k] >= 2.0 * cut))
            return sand_error(SAND_EINVAL, "periodic box: the %c length %g cm is below twice the longest cutoff, "
                              "2 (2 r_max + skin) = %g cm", name[k], s->box_L[k], 2.0 * cut);
        for (size_t i = 0; i < s->n; i++) {
            double x = s->g[i].x[k], lo = s->box_lo[k];
            if (!(x >= lo && x < lo + s->box_L[k]))
                return sand_error(SAND_EINVAL, "periodic box: grain %zu lies outside the box on %c (%c = %g cm, "
                                  "box [%g, %g) cm)", s->id[i], name[k], name[k], x, lo, lo + s->box_L[k]);
        }
        for (size_t w = 0; w < s->nw; w++) {
            if (!s->w[w].is_plane)
                return sand_error(SAND_EINVAL, "periodic box: wall %zu is a sphere, which does not repeat "
                                  "with the box (use a plane, or no periodic axis)", w);
            if (s->w[w].normal[k] != 0)
                return sand_error(SAND_EINVAL, "periodic box: wall %zu faces along the periodic axis %c "
                                  "(a plane's normal must lie along non-periodic axes)", w, name[k]);
        }
    }
    return SAND_OK;
}

int sand_sim_prepare(sand_sim *s)
{
    if (s->prepared) return SAND_OK;
    sand_channels_prepare(s);
    /* SAND_FUSED=0: every contact through the channel table's rows (the
     * fused evaluation's check, tests/test-fused.c; the same results) */
    const char *fz = getenv("SAND_FUSED");
    s->fused = !(fz && !strcmp(fz, "0"));
    int rc = pairs_prepare(s);
    if (rc) return rc;
    double rmin = INFINITY, dcmax = 0;
    for (int a = 0; a < s->ntypes; a++) rmin = fmin(rmin, s->type_r[a]);
    for (size_t i = 0; i < s->n; i++) {
        s->type_inv_m[s->g[i].type] = 1.0 / s->g[i].m;   /* one mass per radius */
        s->type_inv_I[s->g[i].type] = 1.0 / s->g[i].I;
    }
    for (int k = 0; k < s->ntypes * s->ntypes; k++) dcmax = fmax(dcmax, s->pgg[k].p.delta_c);
    for (size_t k = 0; k < s->nw * (size_t)s->ntypes; k++) dcmax = fmax(dcmax, s->pgw[k].p.delta_c);
    /* Skin of the neighbour list: a tenth of the smallest radius, and
     * well beyond the breaking distance so live contacts stay listed. */
    s->skin = fmax(0.1 * (isfinite(rmin) ? rmin : 0.0), 4.0 * dcmax);
    if ((rc = periodic_check(s))) return rc;
    s->nb_start = calloc(s->n + 1, sizeof *s->nb_start);
    s->wnb_start = calloc(s->nw + 1, sizeof *s->wnb_start);
    s->x_built = calloc(s->n + 1, sizeof *s->x_built);
    s->xw_built = calloc(s->nw + 1, sizeof *s->xw_built);
    s->rot = calloc(s->n + 1, sizeof *s->rot);
    if (!s->nb_start || !s->wnb_start || !s->x_built || !s->xw_built || !s->rot)
        return sand_error(SAND_ENOMEM, "out of memory (neighbour lists)");
    if ((rc = sand_cells_build(s))) return rc;
    if ((rc = sand_contacts_initial(s))) return rc;
    sand_open_collect(s);   /* the entries the contacts at t = 0 took are not open */
    s->prepared = 1;
    if ((rc = sand_integrate_forces(s))) return rc;
    s->nfix = 0;
    s->nev = 0;
    sand_energy e;
    sand_sim_energy(s, &e);
    s->E0 = e.total;
    s->have_E0 = 1;
    return SAND_OK;
}

int sand_sim_step(sand_sim *s)
{
    int rc;
    sand_error_clear();   /* an observer's abort is told by its own message */
    if (!s->prepared && (rc = sand_sim_prepare(s))) return rc;
    if (s->step == 0 && s->nev == 0) {
        /* samples at t = 0 */
        if ((rc = sand_events_dispatch(s))) goto observer_error;
    }
    if ((rc = sand_integrate_step(s))) return rc;
    if ((rc = sand_events_dispatch(s))) goto observer_error;
    if (s->step % s->check_every == 0 && (rc = sand_energy_check(s))) return rc;
    return SAND_OK;
observer_error:
    if (!sand_errmsg() || !*sand_errmsg())
        sand_error(SAND_EINVAL, "an observer aborted the run at t = %g s", s->t);
    return rc;
}

int sand_sim_run(sand_sim *s, double t_end)
{
    int rc;
    if (!s->prepared && (rc = sand_sim_prepare(s))) return rc;
    s->stopped = 0;
    while (s->t + 1e-6 * s->dt < t_end && !s->stopped)
        if ((rc = sand_sim_step(s))) return rc;
    return sand_energy_check(s);
}
