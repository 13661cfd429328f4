/* cases_sim.c — many-grain cases of the simulator: the pulse along a
 * linear chain (PD08 sect. 3.2.2) for silica and ice. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "val.h"
#include "val_closed.h"
#include "val_chain.h"

/* Arrival at grain i: the first time its displacement from equilibrium
 * exceeds VAL_ARRIVAL of the first grain's initial displacement. The
 * sound speed is the least-squares slope of equilibrium position against
 * arrival time over grains 5..n-1 (away from the launch). The front of a
 * discrete chain spreads (~t^(1/3)), so the speed depends on the
 * threshold: the case reports it at 1 %, 10 % and 30 %. */
#define VAL_ARRIVAL 0.1

int val_chain_run(const char *mat, double r, size_t n, double disp,
                  double spp, sand_integrator integ, FILE *pulse, val_chainres *out)
{
    return val_chain_run_thr(mat, r, n, disp, spp, integ, VAL_ARRIVAL, pulse, out);
}

int val_chain_run_thr(const char *mat, double r, size_t n, double disp,
                      double spp, sand_integrator integ, double thr, FILE *pulse,
                      val_chainres *out)
{
    memset(out, 0, sizeof *out);
    double t0 = val_cpu_now();
    sand_material m;
    sand_material_preset(mat, &m);
    sand_grains g;
    sand_grains_init(&g);
    int rc = sand_build_chain(&g, &m, r, n);
    sand_sim *s = rc ? NULL : sand_sim_alloc(&m);
    double *x0 = calloc(n, sizeof *x0), *ta = calloc(n, sizeof *ta), *up = calloc(n, sizeof *up);
    if (!s || !x0 || !ta || !up) { rc = rc ? rc : SAND_ENOMEM; goto done; }
    sand_pair p;
    sand_pair_init(&p, &m, r, r);
    double D = disp * p.delta0;
    for (size_t i = 0; i < n && !rc; i++) {
        double x[3] = {g.x[i][0], g.x[i][1], g.x[i][2]};
        if (i == 0) x[0] += D;                    /* pushed into the chain */
        x0[i] = g.x[i][0];
        ta[i] = NAN;
        long k = sand_sim_add_grain(s, x, NULL, NULL, r);
        if (k < 0) rc = (int)-k;
    }
    if (!rc) rc = sand_sim_set_channels(s, SAND_CH_NORMAL);
    if (!rc && spp > 0) rc = sand_sim_set_steps_per_period(s, spp);
    /* An explicit spp comes from the work-precision study (cases_wp.c),
     * which measures the error itself: the resolution floor is waived. */
    if (!rc && spp > 0) rc = sand_sim_set_allow_coarse(s, 1);
    if (!rc) rc = sand_sim_set_integrator(s, integ);
    if (!rc) rc = sand_sim_prepare(s);
    if (rc) goto done;
    double c_inf = sand_chain_sound_speed(&p, INFINITY);
    double t_end = 1.5 * (x0[n - 1] - x0[0]) / c_inf, dt = sand_sim_dt(s);
    double next = 0, every = t_end / 120;
    size_t arrived = 1;
    ta[0] = 0;
    while (sand_sim_time(s) < t_end && arrived < n) {
        if ((rc = sand_sim_step(s))) goto done;
        double t = sand_sim_time(s);
        for (size_t i = arrived; i < n; i++) {
            double u = fabs(sand_sim_grain(s, i)->x[0] - x0[i]);
            if (u > thr * D && isnan(ta[i])) {
                /* the crossing, interpolated linearly within the step */
                ta[i] = t - dt * (u - thr * D) / (u - up[i]);
                if (i == arrived) while (arrived < n && !isnan(ta[arrived])) arrived++;
            }
            up[i] = u;
        }
        if (pulse && t >= next) {
            for (size_t i = 0; i < n; i++)
                fprintf(pulse, "%.6g,%zu,%.6g\n", t, i, (sand_sim_grain(s, i)->x[0] - x0[i]) / p.delta0);
            next += every;
        }
    }
    if (arrived < n) { rc = sand_error(SAND_EINVAL, "the pulse did not reach the last grain"); goto done; }
    /* least-squares slope x0(i) = c t_i + b over i = 5..n-1 */
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    size_t k = 0;
    for (size_t i = 5; i < n; i++, k++) {
        sx += ta[i]; sy += x0[i]; sxx += ta[i] * ta[i]; sxy += ta[i] * x0[i];
    }
    out->speed = (k * sxy - sx * sy) / (k * sxx - sx * sx);
    out->speed_end = (x0[n - 1] - x0[0]) / ta[n - 1];
    out->t_last = ta[n - 1];
    sand_counts cnt;
    sand_sim_counts(s, &cnt);
    out->steps = cnt.steps;
    out->dt = dt;
done:
    if (rc) snprintf(out->msg, sizeof out->msg, "%s", sand_errmsg());
    free(x0);
    free(up);
    free(ta);
    sand_sim_free(s);
    sand_grains_free(&g);
    out->cpu = val_cpu_now() - t0;
    return out->rc = rc;
}

static int chain_case(val_ctx *c, val_row *r, const char *id, const char *mat,
                      double r0, size_t n, double paper, const char *paper_src,
                      const char *pulse_file)
{
    val_row_init(r, id, "", "m/s");
    snprintf(r->quantity, sizeof r->quantity,
             "simulated front speed, chain of %zu x %.3g um %s, first grain pushed in by 0.5 delta0", n, r0 * 1e4, mat);
    sand_material m;
    sand_material_preset(mat, &m);
    double estar = closed_estar(m.E, m.nu);
    double d0 = closed_delta0(m.gamma, r0 / 2, estar), k = closed_kn(m.gamma, r0 / 2, estar);
    /* The front of a long chain moves at d sqrt(k/m0): PD08 eq. 28, n -> inf. */
    r->analytic = closed_chain_speed(INFINITY, r0, d0, k, m.rho) / 100;
    double c_n = closed_chain_speed((double)n, r0, d0, k, m.rho) / 100;
    snprintf(r->formula, sizeof r->formula, "(2 r0 - delta0) sqrt(k_n / m0) (PD08 eq. 28, n -> inf: the front speed)");
    val_file f;
    int have = pulse_file && !c->quick && val_file_open(&f, c->outdir, pulse_file) == SAND_OK;
    if (have) fprintf(f.f, "t_s,grain,displacement_delta0\n");
    val_chainres res, r1, r30;
    int rc = val_chain_run(mat, r0, n, 0.5, 0, SAND_INT_VERLET, have ? f.f : NULL, &res);
    if (have) val_file_close(&f, rc == 0);
    if (rc) {
        r->status = VAL_FAIL;
        val_note(r, "simulator: %s", res.msg);
        return 0;
    }
    val_chain_run_thr(mat, r0, n, 0.5, 0, SAND_INT_VERLET, 0.01, NULL, &r1);
    val_chain_run_thr(mat, r0, n, 0.5, 0, SAND_INT_VERLET, 0.3, NULL, &r30);
    r->simulated = res.speed / 100;
    r->tol = 0.03;
    snprintf(r->tol_source, sizeof r->tol_source,
             "3 %% (issue 4; PD08's own simulation-vs-theory spread); arrival = first displacement > 10 %% "
             "of the launch displacement, slope over grains 5..n-1");
    val_check(r, "simulated front speed vs the long-chain speed", r->simulated, r->analytic, r->tol);
    val_note(r, "PD08 eq. 28 with n = %zu: %.4g m/s (sim %+.1f %%); the threshold matters: 1 %% -> %.4g, 10 %% -> %.4g, "
             "30 %% -> %.4g m/s; end-to-end (10 %%) %.4g m/s; %llu steps",
             n, c_n, 100 * (r->simulated / c_n - 1), r1.speed / 100, res.speed / 100, r30.speed / 100,
             res.speed_end / 100, (unsigned long long)res.steps);
    if (isfinite(paper)) {
        r->paper = paper;
        r->paper_tol = 0.03 * paper;
        snprintf(r->paper_tol_source, sizeof r->paper_tol_source, "%s", paper_src);
        val_check_paper(r, "simulated speed", r->simulated);
    }
    return 0;
}

static int case_chain50(val_ctx *c, val_row *r)
{
    return chain_case(c, r, "cs-chain50-sim", "silica", 0.6e-4, 50, 512,
                      "PD08 sect. 3.2.2 simulated 512 m/s; +-3 % (its own spread of launch amplitudes)", "chain_pulse.csv");
}

static int case_ice100(val_ctx *c, val_row *r)
{
    return chain_case(c, r, "cs-ice100-sim", "ice", 0.1e-4, 100, 885,
                      "PD08 sect. 3.2.3 quotes 885 m/s (from eq. 28); +-3 % as for silica", NULL);
}

const val_case val_cases_sim[] = {
    {"cs-chain50-sim", 1, case_chain50},
    {"cs-ice100-sim", 0, case_ice100},
    {NULL, 0, NULL},
};
