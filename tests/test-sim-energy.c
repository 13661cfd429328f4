/* test-sim-energy.c — many-grain runs: a normal-only scene does no
 * tangential work, an undamped aggregate closes its energy balance, the
 * instability check fires with a useful message, bad input is refused,
 * and the speed per grain-step of a ~1000-grain aggregate is measured. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "sand.h"
#include "tap.h"
#include "must.h"

static sand_material silica;
static const double r = 0.6e-4;

/* A small deterministic generator (splitmix64) so the test is reproducible. */
static uint64_t rng = 12345;
static double uniform(void)
{
    uint64_t z = (rng += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (double)((z ^ (z >> 31)) >> 11) / 9007199254740992.0;
}

/* A branchy aggregate built by hand: each grain is put at the JKR
 * equilibrium distance 2 r - delta0 of a random earlier grain, in a random
 * direction, and kept if it overlaps no other grain. */
static size_t aggregate(double (*x)[3], size_t n, double d_eq)
{
    size_t m = 1;
    x[0][0] = x[0][1] = x[0][2] = 0;
    while (m < n) {
        size_t k = (size_t)(uniform() * m);
        double z = 2 * uniform() - 1, ph = 2 * M_PI * uniform(), s = sqrt(1 - z * z);
        double y[3] = {x[k][0] + d_eq * s * cos(ph), x[k][1] + d_eq * s * sin(ph), x[k][2] + d_eq * z};
        int ok = 1;
        for (size_t j = 0; j < m && ok; j++) {
            if (j == k) continue;
            double a = y[0] - x[j][0], b = y[1] - x[j][1], c = y[2] - x[j][2];
            if (a * a + b * b + c * c < 4 * r * r * 1.0001) ok = 0;
        }
        if (ok) { memcpy(x[m], y, sizeof y); m++; }
    }
    return m;
}

static sand_sim *aggregate_sim(size_t n, unsigned ch, double vscale, double spp)
{
    sand_pair p;
    MUST(sand_pair_init(&p, &silica, r, r));
    double (*x)[3] = malloc(n * sizeof *x);
    rng = 12345;
    aggregate(x, n, 2 * r - p.delta0);
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_channels(s, ch));
    if (spp > 0) sand_sim_set_steps_per_period(s, spp);
    for (size_t i = 0; i < n; i++) {
        double v[3], w[3];
        for (int k = 0; k < 3; k++) {
            v[k] = vscale * (2 * uniform() - 1);
            w[k] = vscale / r * (2 * uniform() - 1);
        }
        MUST_INDEX(sand_sim_add_grain(s, x[i], v, w, r));
    }
    free(x);
    return s;
}

int main(void)
{
    tap_plan(18);
    MUST(sand_material_preset("silica", &silica));
    sand_pair p;
    MUST(sand_pair_init(&p, &silica, r, r));
    sand_counts cn;
    sand_energy e;

    /* 1-2: only the normal channel: no tangential spring is ever evaluated. */
    sand_sim *s = aggregate_sim(100, SAND_CH_NORMAL, 0.1 * p.v_crit, 0);
    int rc = sand_sim_run(s, 20 * p.period);
    sand_sim_counts(s, &cn);
    tap_ok(rc == 0 && cn.evals[SAND_CHANNEL_NORMAL] > 0, "normal-only aggregate ran (%llu normal evaluations)",
           (unsigned long long)cn.evals[SAND_CHANNEL_NORMAL]);
    uint64_t tangential_evals = cn.evals[SAND_CHANNEL_ROLL] + cn.evals[SAND_CHANNEL_SLIDE] +
                                cn.evals[SAND_CHANNEL_TWIST];
    tap_ok(tangential_evals == 0 && cn.events[SAND_CHANNEL_ROLL] + cn.events[SAND_CHANNEL_SLIDE] + cn.events[SAND_CHANNEL_TWIST] == 0,
           "normal-only scene: %llu tangential evaluations", (unsigned long long)tangential_evals);
    sand_sim_free(s);

    /* 3-5: undamped aggregate, every conservative channel on, grains set
     * moving at 0.3 v_crit (contacts vibrate, roll and slip; at this speed
     * none breaks: the 2 v_crit run below tests breaks). The bookkeeping
     * is exact for slips; what is left is Verlet's O(dt^2) energy
     * fluctuation, ~ (omega dt)^2/8 of the vibration energy (measured
     * here: 3.8e-6, 9.5e-7, 2.4e-7 of the scale at 1000, 2000, 4000 steps
     * per period: second order; 1.3e-3 at the default 50).
     * Tolerance 1e-6 of the energy scale at 4000 steps per period. */
    s = aggregate_sim(40, SAND_CH_NORMAL | SAND_CH_TANGENTIAL, 0.3 * p.v_crit, 4000);
    MUST(sand_sim_prepare(s));
    sand_sim_energy(s, &e);
    double E0 = e.total, worst = 0;
    for (int k = 0; k < 40 && rc == 0; k++) {
        rc = sand_sim_run(s, (k + 1) * 0.5 * p.period);
        sand_sim_energy(s, &e);
        double d = fabs(e.total - E0) / e.scale;
        if (d > worst) worst = d;
    }
    sand_sim_counts(s, &cn);
    tap_diag("aggregate of 40: %llu steps, %llu made, %llu broken, %llu roll / %llu slide / %llu twist slips, "
             "dissipated %.3g of the scale", (unsigned long long)cn.steps, (unsigned long long)cn.made,
             (unsigned long long)cn.broken, (unsigned long long)cn.events[SAND_CHANNEL_ROLL],
             (unsigned long long)cn.events[SAND_CHANNEL_SLIDE], (unsigned long long)cn.events[SAND_CHANNEL_TWIST],
             e.dissipated / e.scale);
    tap_ok(rc == 0, "undamped aggregate ran");
    tap_ok(cn.events[SAND_CHANNEL_ROLL] + cn.events[SAND_CHANNEL_SLIDE] + cn.events[SAND_CHANNEL_TWIST] > 0, "the aggregate slipped (the inelastic bookkeeping is exercised)");
    tap_ok(worst < 1e-6, "energy balance closes to %.2g of the scale (tolerance 1e-6)", worst);
    sand_sim_free(s);

    /* 6-8: the same aggregate at 2 v_crit, where contacts
     * break and form and all three springs slip. Each break must account
     * the tangential springs' work over the breaking drift, and each slip
     * the change it makes to the other springs; then the error is Verlet's
     * own, second order (measured: 1.5e-5 of the scale at 1000 steps per
     * period, 1.1e-6 at 4000; without those two corrections 3.7e-4 and
     * 9.5e-5, first order). Tolerances: 3e-6 at 4000 (the measurement
     * with a factor 3 for other platforms' rounding of a chaotic run),
     * and the ratio between 1000 and 4000 above 8 (second order gives 16,
     * first order 4). */
    {
        double err[2];
        for (int k = 0; k < 2; k++) {
            s = aggregate_sim(40, SAND_CH_NORMAL | SAND_CH_TANGENTIAL, 2.0 * p.v_crit, k ? 4000 : 1000);
            MUST(sand_sim_prepare(s));
            sand_sim_energy(s, &e);
            E0 = e.total;
            err[k] = 0;
            for (int q = 0; q < 200 && rc == 0; q++) {   /* sampled every 0.1 period */
                rc = sand_sim_run(s, (q + 1) * 0.1 * p.period);
                sand_sim_energy(s, &e);
                err[k] = fmax(err[k], fabs(e.total - E0) / e.scale);
            }
            sand_sim_counts(s, &cn);
            sand_sim_free(s);
        }
        tap_diag("aggregate of 40 at 2 v_crit: %llu made, %llu broken, %llu roll / %llu slide / %llu twist slips; "
                 "energy balance %.3g (1000 steps per period), %.3g (4000) of the scale",
                 (unsigned long long)cn.made, (unsigned long long)cn.broken, (unsigned long long)cn.events[SAND_CHANNEL_ROLL],
                 (unsigned long long)cn.events[SAND_CHANNEL_SLIDE], (unsigned long long)cn.events[SAND_CHANNEL_TWIST], err[0], err[1]);
        tap_ok(rc == 0 && cn.made > 0 && cn.broken > 0 && cn.events[SAND_CHANNEL_ROLL] > 0 && cn.events[SAND_CHANNEL_SLIDE] > 0 &&
                   cn.events[SAND_CHANNEL_TWIST] > 0,
               "2 v_crit: contacts break and form, every spring slips");
        tap_ok(err[1] < 3e-6, "2 v_crit: energy balance closes to %.2g of the scale at 4000 steps per period "
               "(tolerance 3e-6)", err[1]);
        tap_ok(err[0] / err[1] > 8, "2 v_crit: the balance converges at second order (error ratio %.3g "
               "from 1000 to 4000 steps per period, > 8)", err[0] / err[1]);
    }

    /* 9: the same at 0.3 v_crit and the default step: Verlet's fluctuation only, < 1e-2. */
    s = aggregate_sim(40, SAND_CH_NORMAL | SAND_CH_TANGENTIAL, 0.3 * p.v_crit, 0);
    MUST(sand_sim_prepare(s));
    sand_sim_energy(s, &e);
    E0 = e.total;
    rc = sand_sim_run(s, 20 * p.period);
    sand_sim_energy(s, &e);
    tap_ok(rc == 0 && fabs(e.total - E0) / e.scale < 1e-2,
           "default step: energy balance %.2g of the scale (Verlet, (omega dt)^2/8 = 2e-3)",
           fabs(e.total - E0) / e.scale);
    sand_sim_free(s);

    /* 10-11: a time step beyond Verlet's stability (omega dt > 2), the
     * resolution floor waived (test-sim-dt checks the refusal): the run
     * stops with SAND_EUNSTABLE and says what to change. */
    s = aggregate_sim(40, SAND_CH_NORMAL, 0.3 * p.v_crit, 1.5);
    MUST(sand_sim_set_allow_coarse(s, 1));
    rc = sand_sim_run(s, 200 * p.period);
    tap_ok(rc == SAND_EUNSTABLE, "too large a step is caught (rc %d)", rc);
    tap_ok(strstr(sand_errmsg(), "steps_per_period") != NULL, "the message says what to change: %s",
           sand_errmsg());
    sand_sim_free(s);

    /* 12-14: energy lost without a sink is caught as a rise is (issue
     * 13): a grain set into a plane by a fifth of its radius (within the
     * JKR model's R/4; the check of initial overlaps waived), the normal
     * channel alone, springs out faster than 25 steps per period resolve
     * and the balance falls (no channel dissipates); the fall converges
     * away at second order with the step, so the message's advice works. */
    for (int k = 0; k < 2; k++) {
        s = MUST_PTR(sand_sim_alloc(&silica));
        MUST(sand_sim_set_channels(s, SAND_CH_NORMAL));
        MUST(sand_sim_set_allow_coarse(s, 1));
        MUST(sand_sim_set_steps_per_period(s, k ? 500 : 25));
        double xg[3] = {0, 0, 0.80 * r}, xp[3] = {0, 0, 0}, np[3] = {0, 0, 1};
        MUST_INDEX(sand_sim_add_grain(s, xg, NULL, NULL, r));
        MUST_INDEX(sand_sim_add_plane(s, xp, np, NULL));
        MUST(sand_sim_prepare(s));
        sand_sim_energy(s, &e);
        E0 = e.total;
        rc = sand_sim_run(s, 1e-8);
        sand_sim_energy(s, &e);
        if (k == 0) {
            tap_ok(rc == SAND_EUNSTABLE && strstr(sand_errmsg(), "fell") && e.total < E0,
                   "energy loss without a sink is caught (rc %d, balance %.3g of the scale): %s", rc,
                   (e.total - E0) / e.scale, rc ? sand_errmsg() : "no message");
            tap_ok(rc && strstr(sand_errmsg(), "raise steps_per_period") != NULL,
                   "the message says what to change");
        } else
            tap_ok(rc == 0 && fabs(e.total - E0) / e.scale < 1e-3,
                   "at 500 steps per period the same run closes its balance to %.2g (< 1e-3)",
                   fabs(e.total - E0) / e.scale);
        sand_sim_free(s);
    }

    /* 15-16: bad input. */
    s = MUST_PTR(sand_sim_alloc(&silica));
    double x0[3] = {0, 0, 0};
    long id = sand_sim_add_grain(s, x0, NULL, NULL, -1.0);
    tap_ok(id < 0 && strstr(sand_errmsg(), "radius"), "negative radius refused: %s", sand_errmsg());
    MUST_INDEX(sand_sim_add_grain(s, x0, NULL, NULL, r));
    sand_sim_step(s);
    rc = sand_sim_set_steps_per_period(s, 100);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "frozen"), "settings after the first step refused: %s",
           sand_errmsg());
    sand_sim_free(s);

    /* 17-18: speed, every channel on, ~1000 grains, one thread (the CPU
     * time of threads waiting at a barrier on a busy machine is no cost of
     * the engine's). */
    s = aggregate_sim(1000, SAND_CH_ALL & ~SAND_CH_ASPERITY, 0.1 * p.v_crit, 0);
    MUST(sand_sim_set_threads(s, 1));
    MUST(sand_sim_prepare(s));
    size_t nc0 = sand_sim_contact_count(s);
    clock_t c0 = clock();
    int steps = 2000;
    rc = 0;
    for (int k = 0; k < steps && rc == 0; k++) rc = sand_sim_step(s);
    double sec = (double)(clock() - c0) / CLOCKS_PER_SEC;
    sand_sim_counts(s, &cn);
    tap_ok(rc == 0 && nc0 >= 999, "1000-grain aggregate: %zu contacts at t = 0, %llu neighbour builds",
           nc0, (unsigned long long)cn.neighbor_builds);
    double ns = 1e9 * sec / (1000.0 * steps);
    tap_diag("speed: %.1f ns per grain-step (1000 grains, %zu contacts, all channels, %d steps, %.2f s CPU)",
             ns, sand_sim_contact_count(s), steps, sec);
    tap_ok(ns < 5000, "speed measured: %.1f ns per grain-step", ns);
    sand_sim_free(s);
    return tap_done();
}
