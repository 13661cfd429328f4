/* cases_box.c — omnidirectional compression in a shrinking periodic box
 * (issue 14): `sand run box-compress` read back from its compression.csv
 * (the window means of the virial pressure and the filling factor) and
 * series.csv, against the energy bookkeeping, the formulas of Kataoka et
 * al. 2013 and Tatsuuma et al. 2023 (validation/data/compression_models.csv)
 * and the laboratory's omnidirectional fit (compression_lab.csv). The
 * cases run seed 1 at the quick rate; the studies (make studies) seeds at
 * the scene's rate and at half of it. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "val.h"
#include "val_compress.h"
#include "val_data.h"

/* The filling factors P is read at (issue 14's note) */
#define BOX_NPHI 4
static const double box_phi[BOX_NPHI] = {0.15, 0.2, 0.3, 0.4};
/* P at phi: the mean of the rows within this of ln(phi) (5 rows of the
 * scene's 0.01: the curve is straight in lg P over +- 2.5 % in phi) */
#define BOX_HALF_LN 0.025
#define BOX_ROWS_MIN 3
/* A model or the laboratory agrees within this factor in P: Tatsuuma's
 * E_roll may hold the grain radius where sand's (W07, DT97) holds the
 * reduced radius r0/2, which was not confirmed (compression_models.csv):
 * a factor 2 in P. */
#define BOX_FACTOR 2.0

/* The laws of compression_models.csv: law,exponent,phi_max,phi_hi,... */
typedef struct box_law {
    double exponent, phi_max, phi_hi;
    char status[128];
} box_law;
typedef struct box_law_pair {
    box_law power, packing;
} box_law_pair;

typedef struct val_box {
    size_t grains;
    double phi0, phi_end, L0;    /* the first row's phi, the last's, the initial box [cm] */
    double P[BOX_NPHI];          /* mean P at box_phi [Pa], NAN: not reached */
    size_t nrow[BOX_NPHI];
    double r0, scale;            /* grain radius [cm], E_roll / r0^3 [Pa] */
    double model[BOX_NPHI];      /* Tatsuuma's P there [Pa] */
    double lab[BOX_NPHI];        /* the laboratory's omnidirectional fit [Pa], NAN outside its range */
    box_law_pair laws;           /* Kataoka's and Tatsuuma's, as loaded */
    val_lab lab_fit;
    double energy, work;
    double cpu;
    int rc, reused;              /* reused: the finished run found in dir was read */
    char msg[512], cmd[1400];
} val_box;

static int law_load(const char *name, box_law *l)
{
    char rest[1024];
    memset(l, 0, sizeof *l);
    int rc = val_data_row("compression_models.csv", name, rest, sizeof rest);
    if (!rc && sscanf(rest, "%lf,%lf,%lf,%127[^,]", &l->exponent, &l->phi_max, &l->phi_hi, l->status) != 4)
        rc = sand_error(SAND_EINVAL, "compression_models.csv: the %s row is not exponent,phi_max,phi_hi,status", name);
    return rc;
}

/* (E_roll / r0^3) (1/phi - 1/phi_max)^exponent up to the law's phi_hi
 * (NAN beyond); phi_max 0: 1/phi_max = 0 */
static double law_p(const box_law *l, double scale, double phi)
{
    double x = 1 / phi - (l->phi_max > 0 ? 1 / l->phi_max : 0);
    return x > 0 && phi <= l->phi_hi * (1 + 1e-12) ? scale * pow(x, l->exponent) : NAN;   /* the grid's 10^-1 */
}

/* The laboratory fit inverted (Geretshauser et al. 2010), inside (phi1, phi2). */
static double lab_p(const val_lab *lab, double phi)
{
    if (!(phi > lab->phi1 && phi < lab->phi2)) return NAN;
    return lab->p_m * pow((lab->phi2 - lab->phi1) / (lab->phi2 - phi) - 1, lab->delta * log(10));
}

static int box_measure(const val_table *c, val_box *m)
{
    int cf = val_table_col(c, "filling_factor"), cp = val_table_col(c, "pressure_Pa"),
        cl = val_table_col(c, "box_length_x_cm");
    if (cf < 0 || cp < 0 || cl < 0) return sand_error(SAND_EINVAL, "compression.csv: a column is missing");
    if (c->nrow == 0) return sand_error(SAND_EINVAL, "compression.csv: no rows");
    m->phi0 = val_table_at(c, 0, cf);
    m->phi_end = val_table_at(c, c->nrow - 1, cf);
    for (int k = 0; k < BOX_NPHI; k++) {
        double s = 0;
        size_t n = 0;
        for (size_t i = 0; i < c->nrow; i++)
            if (fabs(log(val_table_at(c, i, cf) / box_phi[k])) <= BOX_HALF_LN) s += val_table_at(c, i, cp), n++;
        m->nrow[k] = n;
        m->P[k] = n >= BOX_ROWS_MIN ? s / (double)n : NAN;
    }
    return SAND_OK;
}

/* `sand run` the scene into dir and measure it. */
static int val_box_run(const val_scene *vs, const char *dir, int reuse, val_box *m)
{
    memset(m, 0, sizeof *m);
    double t0 = val_cpu_now();
    val_scene_cmd(vs, m->cmd, sizeof m->cmd);
    sand_scene sc;
    sand_sim *s = NULL;
    const box_law *law = &m->laws.packing;
    const val_lab *lab = &m->lab_fit;
    sand_pair p;
    int rc = law_load("packing", &m->laws.packing);
    if (!rc) rc = law_load("power", &m->laws.power);
    if (!rc) rc = val_lab_load("omnidirectional", &m->lab_fit);
    if (!rc) rc = val_scene_build(vs, &sc, &s);
    if (!rc) {
        m->grains = sand_sim_grain_count(s);
        double L[3];
        sand_sim_periodic(s, L, NULL);
        m->L0 = L[0];
        rc = sand_pair_init(&p, &sc.mat, sc.geometry.radius, sc.geometry.radius);
    }
    sand_sim_free(s);
    if (!rc) {
        double r0 = m->r0 = sc.geometry.radius;
        m->scale = 0.1 * p.E_roll / (r0 * r0 * r0);   /* dyn/cm^2 -> Pa */
        for (int k = 0; k < BOX_NPHI; k++) {
            m->model[k] = law_p(law, m->scale, box_phi[k]);
            m->lab[k] = lab_p(lab, box_phi[k]);
        }
    }
    val_table c = {0}, t = {0};
    if (!rc) rc = val_compress_tables(vs, dir, &c, &t, reuse, &m->reused);
    if (!rc) rc = box_measure(&c, m);
    if (!rc) val_series_energy(&t, "W_box_erg", &m->energy, &m->work);
    val_table_free(&c);
    val_table_free(&t);
    if (rc) snprintf(m->msg, sizeof m->msg, "%s", sand_errmsg());
    m->cpu = val_cpu_now() - t0;
    return m->rc = rc;
}

/* ------------------------------------------------------------------ */
/* The cases: box-compress as it ships (seed 1).                        */

/* The quick variant: box-compress at 4 times its rate, 1e4 1/s (2.5 min
 * of CPU, not 10): quasi-static to phi 0.3 (make studies, seeds 1-3:
 * halving 1e4 moves P by -67 +- 300 Pa at 0.3, the seed sd 200 Pa), not
 * at 0.4 (+1,790 Pa), so its rows stop at 0.3; phi 0.4 is the studies'
 * (the scene's rate and half of it). */
#define BOX_QUICK_RATE 1e4

/* box_models.csv: the formulas and the laboratory fit on a grid of phi,
 * for the report's figure (which only reads). */
static int models_write(val_ctx *c, val_box *m)
{
    sand_file f;
    int rc = sand_file_open(&f, c->outdir, "box_models.csv");
    if (rc) {
        snprintf(m->msg, sizeof m->msg, "%s", sand_errmsg());
        return rc;
    }
    fprintf(f.fp, "# P(phi) [Pa] for %.3g um grains, E_roll/r0^3 = %.6g Pa (E_roll = 6 pi^2 gamma R xi_crit, R = "
            "r0/2): Tatsuuma et al. 2023 with phi_max %.5g (%s), the same with E_roll at R = r0 (twice), Kataoka "
            "et al. 2013 (%s), the laboratory's omnidirectional fit (%s) inside (phi1, phi2)\n",
            m->r0 * 1e4, m->scale, m->laws.packing.phi_max, m->laws.packing.status, m->laws.power.status,
            m->lab_fit.status);
    fprintf(f.fp, "phi,tatsuuma_Pa,tatsuuma_r0_Pa,kataoka_Pa,lab_omni_Pa\n");
    for (double lp = -2; lp <= log10(0.7) + 1e-9; lp += 0.01) {
        double phi = pow(10, lp), T = law_p(&m->laws.packing, m->scale, phi);
        double v[4] = {T, 2 * T, law_p(&m->laws.power, m->scale, phi), lab_p(&m->lab_fit, phi)};
        fprintf(f.fp, "%.6g", phi);
        for (int k = 0; k < 4; k++) fputc(',', f.fp), val_csv_num(f.fp, v[k]);
        fputc('\n', f.fp);
    }
    return sand_file_commit(&f);
}

static struct {
    int done, rc;
    val_box m;
} run;

static int row_start(val_ctx *c, val_row *r, const char *id, const char *quantity, const char *unit)
{
    val_row_init(r, id, quantity, unit);
    if (!run.done) {
        run.done = 1;
        val_scene vs;
        val_scene_init(&vs, "box-compress");
        val_scene_set(&vs, "box.strain_rate=%g", BOX_QUICK_RATE);
        val_scene_set(&vs, "time.duration=1.5e-4");
        val_scene_set(&vs, "output.csv_interval=2e-7");
        val_scene_set(&vs, "output.xyz_interval=8e-6");
        char dir[1100];
        snprintf(dir, sizeof dir, "%s/box-compress", c->outdir);
        run.rc = val_box_run(&vs, dir, 0, &run.m);
        if (!run.rc) run.rc = models_write(c, &run.m);
    }
    if (run.rc) {
        r->status = VAL_FAIL;
        val_note(r, "the run (%s) failed: %s", run.m.cmd, run.m.msg);
        return -1;
    }
    return 0;
}

static int case_energy(val_ctx *c, val_row *r)
{
    if (row_start(c, r, "box-energy", "energy bookkeeping of the shrinking box: |E_total(end) - E_total(0)| / the "
                  "energies' scale", "1"))
        return 0;
    snprintf(r->formula, sizeof r->formula, "E_kin + E_pot + E_dissipated - W_box is conserved (sand_energy)");
    r->simulated = run.m.energy;
    r->tol = 1e-2;
    snprintf(r->tol_source, sizeof r->tol_source, "1e-2 of the scale, as the cake's compression (compress-energy): "
             "thousands of slips and breaks");
    if (!(r->simulated <= r->tol)) {
        r->status = VAL_FAIL;
        val_note(r, "energy off by %.3g of its scale", r->simulated);
    }
    val_note(r, "the remap did %.4g erg of work; %zu grains, box %.4g um at phi %.4f, %s (cpu %.0f s)", run.m.work,
             run.m.grains, run.m.L0 * 1e4, run.m.phi0, run.m.cmd, run.m.cpu);
    return 0;
}

static int case_range(val_ctx *c, val_row *r)
{
    if (row_start(c, r, "box-phi-range", "filling factor the box compression reaches (issue 14: >= 0.4)", "1"))
        return 0;
    r->simulated = run.m.phi_end;
    r->analytic = 0.4;
    snprintf(r->formula, sizeof r->formula, "the scene's duration: phi0 exp(3 rate t)");
    if (!(run.m.phi_end >= 0.4)) {
        r->status = VAL_FAIL;
        val_note(r, "the curve ends at phi %.4g", run.m.phi_end);
    }
    val_note(r, "from phi %.4f", run.m.phi0);
    return 0;
}

/* P against Tatsuuma's formula and the laboratory, at box_phi[k]. */
static int p_at(val_ctx *c, val_row *r, int k)
{
    char id[48], q[128];
    snprintf(id, sizeof id, "box-P-phi%.2g", box_phi[k]);
    snprintf(q, sizeof q, "pressure at phi %.2g / Tatsuuma et al. 2023's formula (mean of the rows within 2.5 %% "
             "in phi; 1e4 1/s)", box_phi[k]);
    if (row_start(c, r, id, q, "1")) return 0;
    double P = run.m.P[k], T = run.m.model[k];
    if (!isfinite(P)) {
        r->status = VAL_FAIL;
        val_note(r, "the run has %zu rows there (needs %d)", run.m.nrow[k], BOX_ROWS_MIN);
        return 0;
    }
    r->simulated = P / T;
    r->paper = 1;
    r->paper_tol = BOX_FACTOR - 1;
    snprintf(r->formula, sizeof r->formula, "(E_roll / r0^3) (1/phi - 1/phi_max)^-3 = %.4g Pa, E_roll/r0^3 = %.4g Pa, "
             "E_roll = 6 pi^2 gamma R xi_crit, R = r0/2", T, run.m.scale);
    snprintf(r->paper_tol_source, sizeof r->paper_tol_source, "a factor %g either way: E_roll's radius in the "
             "formula (r0 or r0/2) is not confirmed (validation/data/compression_models.csv)", BOX_FACTOR);
    if (!(r->simulated <= BOX_FACTOR && r->simulated >= 1 / BOX_FACTOR)) {
        r->status = VAL_FINDING;
        val_note(r, "FINDING: P = %.4g Pa is %.3g times the formula's %.4g Pa (outside a factor %g)", P, P / T, T,
                 BOX_FACTOR);
    } else
        val_note(r, "P = %.4g Pa", P);
    return 0;
}

/* P against the laboratory's omnidirectional fit at box_phi[k]. */
static int lab_at(val_ctx *c, val_row *r, int k)
{
    char id[48], q[128];
    snprintf(id, sizeof id, "box-lab-phi%.2g", box_phi[k]);
    snprintf(q, sizeof q, "pressure at phi %.2g / the laboratory's omnidirectional compression", box_phi[k]);
    if (row_start(c, r, id, q, "1")) return 0;
    double P = run.m.P[k], L = run.m.lab[k];
    if (!isfinite(P) || !isfinite(L)) {
        r->status = VAL_FAIL;
        val_note(r, "no pressure there (%zu rows) or outside the fit's range", run.m.nrow[k]);
        return 0;
    }
    const val_lab *lab = &run.m.lab_fit;
    r->simulated = P / L;
    r->paper = 1;
    r->paper_tol = BOX_FACTOR - 1;
    snprintf(r->formula, sizeof r->formula, "p_m ((phi2 - phi1)/(phi2 - phi) - 1)^(Delta ln 10) = %.4g Pa: %.2g, %.2g, "
             "%.2g, %.3g Pa (%.24s)", L, lab->phi1, lab->phi2, lab->delta, lab->p_m, lab->status);
    snprintf(r->paper_tol_source, sizeof r->paper_tol_source, "a factor %g either way, as for the formula: the fit "
             "(Guttler et al. 2009) comes with no uncertainty here (validation/data/compression_lab.csv)", BOX_FACTOR);
    if (!(r->simulated <= BOX_FACTOR && r->simulated >= 1 / BOX_FACTOR)) {
        r->status = VAL_FINDING;
        val_note(r, "FINDING: P = %.4g Pa is %.3g times the laboratory's %.4g Pa", P, P / L, L);
    } else
        val_note(r, "P = %.4g Pa", P);
    return 0;
}

static int case_p15(val_ctx *c, val_row *r) { return p_at(c, r, 0); }
static int case_p20(val_ctx *c, val_row *r) { return p_at(c, r, 1); }
static int case_p30(val_ctx *c, val_row *r) { return p_at(c, r, 2); }
static int case_l20(val_ctx *c, val_row *r) { return lab_at(c, r, 1); }
static int case_l30(val_ctx *c, val_row *r) { return lab_at(c, r, 2); }

const val_case val_cases_box[] = {
    {"box-energy", 0, case_energy}, {"box-phi-range", 0, case_range}, {"box-P-phi0.15", 0, case_p15},
    {"box-P-phi0.2", 0, case_p20},  {"box-P-phi0.3", 0, case_p30},    {"box-lab-phi0.2", 0, case_l20},
    {"box-lab-phi0.3", 0, case_l30},
    {NULL, 0, NULL},
};

/* ------------------------------------------------------------------ */
/* The studies (make studies): seeds, and halving the strain rate.       */

#define BOX_NSEED 5
static struct {
    int open;
    sand_file runs;
    double ratio[BOX_NPHI][BOX_NSEED];   /* P / Tatsuuma at the scene's rate, per seed */
    double P[BOX_NPHI][BOX_NSEED];
    int have;
} st;

/* One run, kept whole in studies/box-<variant>-<seed>/ (its compression.csv
 * for the report; ~200 kB, no frames or events): a later make studies, or
 * the same run made by hand beforehand (sand run --out there), is read,
 * not repeated. */
static int study_run(val_ctx *c, long seed, double rate, val_box *m)
{
    char variant[32];
    snprintf(variant, sizeof variant, "rate%g", rate);
    int rc = SAND_OK;
    if (!st.open) {
        if ((rc = sand_file_open(&st.runs, c->outdir, "box_runs.csv"))) return rc;
        fprintf(st.runs.fp, "variant,seed,strain_rate,grains,box_cm,phi0,phi_end");
        for (int k = 0; k < BOX_NPHI; k++) fprintf(st.runs.fp, ",P_phi%.2g_Pa", box_phi[k]);
        for (int k = 0; k < BOX_NPHI; k++) fprintf(st.runs.fp, ",ratio_tatsuuma_phi%.2g", box_phi[k]);
        fprintf(st.runs.fp, ",energy_error,cpu_s,command\n");
        st.open = 1;
    }
    val_scene vs;
    val_scene_init(&vs, "box-compress");
    val_scene_set(&vs, "seed=%ld", seed);
    val_scene_set(&vs, "box.strain_rate=%g", rate);
    /* the scene's bound at another rate: t scales as 1 / rate (the run
     * stops at the scene's 1e4 Pa) */
    val_scene_set(&vs, "time.duration=%g", 1.5e-4 * 1e4 / rate);
    val_scene_set(&vs, "output.csv_interval=%g", 2e-7 * 1e4 / rate);
    val_scene_set(&vs, "output.xyz_interval=0");
    val_scene_set(&vs, "output.events=false");
    char dir[1200];
    snprintf(dir, sizeof dir, "%s/box-%s-%ld", c->outdir, variant, seed);
    char cmd[sizeof m->cmd];   /* first, to make the run by hand beforehand */
    val_scene_cmd(&vs, cmd, sizeof cmd);
    fprintf(stderr, "# box %s seed %ld: %s --out %s\n", variant, seed, cmd, dir);
    rc = val_box_run(&vs, dir, 1, m);
    fprintf(stderr, "# box %s seed %ld: %s (%.0f s cpu)\n", variant, seed,
            rc ? m->msg : m->reused ? "done before, read (--reuse)" : "done", m->cpu);
    if (rc) return rc;
    FILE *f = st.runs.fp;
    fprintf(f, "%s,%ld,%g,%zu,%.6g,%.6g,%.6g", variant, seed, rate, m->grains, m->L0, m->phi0, m->phi_end);
    for (int k = 0; k < BOX_NPHI; k++) fprintf(f, ",%.6g", m->P[k]);
    for (int k = 0; k < BOX_NPHI; k++) fprintf(f, ",%.6g", m->P[k] / m->model[k]);
    fprintf(f, ",%.3g,%.0f,", m->energy, m->cpu);
    val_csv_str(f, m->cmd);
    fputc('\n', f);
    return SAND_OK;
}

int val_studies_box_close(void);
int val_studies_box_close(void)
{
    if (!st.open) return SAND_OK;
    st.open = 0;
    return sand_file_commit(&st.runs);
}

/* The scene's strain rate: the studies run it and half of it. */
static double scene_rate(void)
{
    sand_scene sc;
    return sand_scene_open(&sc, "box-compress", NULL, 0) == SAND_OK ? sc.box.strain_rate : NAN;
}

static int st_seeds(val_ctx *c, val_row *r)
{
    val_row_init(r, "study-box-seeds", "box-compress over 5 seeds: P / Tatsuuma's formula at phi 0.3, mean +- sd", "1");
    val_box m;
    double rate = scene_rate();
    for (int s = 0; s < BOX_NSEED; s++) {
        if (study_run(c, s + 1, rate, &m)) {
            r->status = VAL_FAIL;
            val_note(r, "seed %d: %s", s + 1, m.msg);
            return 0;
        }
        for (int k = 0; k < BOX_NPHI; k++) st.ratio[k][s] = m.P[k] / m.model[k], st.P[k][s] = m.P[k];
    }
    st.have = 1;
    for (int k = 0; k < BOX_NPHI; k++) {
        double mean, sd, pm, psd;
        val_mean_sd(st.ratio[k], BOX_NSEED, &mean, &sd);
        val_mean_sd(st.P[k], BOX_NSEED, &pm, &psd);
        val_note(r, "phi %.2g: P %.4g +- %.2g Pa, %.3g +- %.2g of Tatsuuma's %.4g Pa", box_phi[k], pm, psd, mean, sd,
                 m.model[k]);
        if (k == 2) {
            r->simulated = mean;
            r->tol = sd;
        }
    }
    snprintf(r->tol_source, sizeof r->tol_source, "the tolerance column holds the seed-to-seed sd (not a check)");
    r->paper = 1;
    r->paper_tol = BOX_FACTOR - 1;
    snprintf(r->paper_tol_source, sizeof r->paper_tol_source, "a factor %g: E_roll's radius not confirmed", BOX_FACTOR);
    if (!(r->simulated <= BOX_FACTOR && r->simulated >= 1 / BOX_FACTOR)) r->status = VAL_FINDING;
    return 0;
}

/* Quasi-static (Kataoka et al. 2013's check): halving the strain rate
 * changes P(phi) by less than the seed-to-seed scatter. Halved twice
 * (seeds 1-3): the second step says whether the shift shrinks with the
 * rate; the check is the first's, the scene's own rate. */
static int st_rate(val_ctx *c, val_row *r)
{
    val_row_init(r, "study-box-rate", "the scene's strain rate halved (seeds 1-3): the largest mean change of P at phi "
                 "0.2-0.4 over the seed-to-seed sd; then halved again", "1");
    if (!st.have) {
        r->status = VAL_FAIL;
        val_note(r, "needs study-box-seeds first (its scatter)");
        return 0;
    }
    enum { NS = 3, NH = 2 };
    double prev[BOX_NPHI][NS], worst = 0, rate = scene_rate();
    char fails[64] = "";
    for (int k = 0; k < BOX_NPHI; k++)
        for (int s = 0; s < NS; s++) prev[k][s] = st.P[k][s];
    for (int h = 1; h <= NH; h++) {
        double d[BOX_NPHI][NS], now = rate / (1 << h);
        val_box m;
        for (int s = 0; s < NS; s++) {
            if (study_run(c, s + 1, now, &m)) {
                r->status = VAL_FAIL;
                val_note(r, "%g 1/s, seed %d: %s", now, s + 1, m.msg);
                return 0;
            }
            for (int k = 0; k < BOX_NPHI; k++) d[k][s] = m.P[k] - prev[k][s], prev[k][s] = m.P[k];
        }
        char line[300];
        int at = snprintf(line, sizeof line, "%g -> %g 1/s:", 2 * now, now);
        for (int k = 1; k < BOX_NPHI; k++) {
            double mean, sd, pm, psd;
            val_mean_sd(d[k], NS, &mean, &sd);
            val_mean_sd(st.P[k], BOX_NSEED, &pm, &psd);
            if (at < (int)sizeof line)
                at += snprintf(line + at, sizeof line - at, " phi %.2g %+.3g +- %.2g Pa (%+.0f %%, seed sd %.2g)%s",
                               box_phi[k], mean, sd, 100 * mean / pm, psd, k + 1 < BOX_NPHI ? "," : "");
            if (h > 1) continue;
            worst = fmax(worst, fabs(mean) / psd);
            if (!(fabs(mean) < psd)) snprintf(fails + strlen(fails), sizeof fails - strlen(fails), " %.2g", box_phi[k]);
        }
        val_note(r, "%s", line);
    }
    r->simulated = worst;
    r->analytic = 0;
    r->tol = 1;
    snprintf(r->tol_source, sizeof r->tol_source, "issue 14: halving the rate changes P(phi) by less than the seed "
             "scatter (study-box-seeds)");
    if (!(worst < 1)) {
        r->status = VAL_FAIL;
        val_note(r, "not quasi-static at %g 1/s at phi%s", rate, fails);
    }
    return 0;
}

const val_case val_studies_box[] = {
    {"study-box-seeds", 0, st_seeds},
    {"study-box-rate", 0, st_rate},
    {NULL, 0, NULL},
};
