/* studies_compress.c — the studies that make the compression curve
 * trustworthy (issue 10; `make studies`, hours, not `make validate`):
 * seeds, wall speed (quasi-static), planes instead of wall grains, RBD
 * cakes like the laboratory's at growing size, and the model's parameters.
 * Each run is `sand run` with overrides, measured as the validation
 * measures the paper's cake (val_compress.c); one row per run in
 * studies/compression_runs.csv, the binned curve of each in
 * studies/compression_curves.csv, and one validation row per study. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "val.h"
#include "val_compress.h"

#define MAX_RUNS 16

static struct {
    int open;
    sand_file runs, curves, profiles;
} out;

static int out_open(val_ctx *c)
{
    if (out.open) return SAND_OK;
    int rc = sand_file_open(&out.runs, c->outdir, "compression_runs.csv");
    if (!rc) rc = sand_file_open(&out.curves, c->outdir, "compression_curves.csv");
    if (!rc) rc = sand_file_open(&out.profiles, c->outdir, "compression_profiles.csv");
    if (rc) return rc;
    fprintf(out.runs.fp, "study,variant,seed,grains,phi0_centre,phi0_inner,phi_start,onset_Pa,phi_300Pa,phi_1kPa,"
                         "phi_3kPa,phi_10kPa,phi_max,p_max_Pa,area_10kPa,force_balance,energy_error,cpu_s,command\n");
    fprintf(out.curves.fp, "study,variant,seed,pressure_Pa,filling_factor,filling_factor_err,area_ratio\n");
    fprintf(out.profiles.fp, "study,variant,seed," VAL_PROFILE_COLUMNS "\n");
    out.open = 1;
    return SAND_OK;
}

/* The studies' files are committed once, after the last study. */
int val_studies_close(void);
int val_studies_close(void)
{
    if (!out.open) return SAND_OK;
    out.open = 0;
    int rc = sand_file_commit(&out.runs);
    int rc2 = sand_file_commit(&out.curves);
    int rc3 = sand_file_commit(&out.profiles);
    return rc ? rc : rc2 ? rc2 : rc3;
}

/* A frame every FRAMES_DT of simulated time, for the profile (the same
 * strain between frames at every size: the studies share one strain rate). */
#define FRAMES_DT 2.5e-6

/* One run: measure it, write its rows, remove its bulky outputs. */
static int study_run(val_ctx *c, const char *study, const char *variant, long seed, const val_scene *vs,
                     val_compress *m, val_profile *pr)
{
    int rc = out_open(c);
    if (rc) return rc;
    char dir[1200];
    snprintf(dir, sizeof dir, "%s/run-%s-%s-%ld", c->outdir, study, variant, seed);
    val_scene v = *vs;
    val_scene_set(&v, "seed=%ld", seed);
    val_scene_set(&v, "output.xyz_interval=%g", pr ? FRAMES_DT : 0.0);
    val_scene_set(&v, "output.events=false");
    val_scene_set(&v, "output.compression_stop=1.5e4");   /* past the last pressure read, 10 kPa */
    char cmd[sizeof m->cmd];   /* first, to make the run by hand beforehand */
    val_scene_cmd(&v, cmd, sizeof cmd);
    fprintf(stderr, "# %s %s seed %ld: %s --out %s\n", study, variant, seed, cmd, dir);
    rc = val_compress_run(&v, dir, 1, m);
    fprintf(stderr, "# %s %s seed %ld: %s (%.0f s cpu)\n", study, variant, seed,
            rc ? m->msg : m->reused ? "done before, read" : "done", m->cpu);
    if (rc) return rc;
    FILE *f = out.runs.fp;
    fprintf(f, "%s,%s,%ld,%zu", study, variant, seed, m->grains);
    double v1[] = {m->phi0_centre, m->phi0_inner, m->phi_start, m->onset, m->phi[0], m->phi[1], m->phi[2], m->phi[3],
                   m->phi_max, m->p_max, m->area, m->balance, m->energy, m->cpu};
    for (size_t k = 0; k < sizeof v1 / sizeof *v1; k++) fprintf(f, ",%.6g", v1[k]);
    fputc(',', f);
    val_csv_str(f, m->cmd);
    fputc('\n', f);
    /* the binned curve, read back before the run's files go */
    char path[1300];
    snprintf(path, sizeof path, "%s/compression.csv", dir);
    val_table t;
    val_blocks b;
    if (val_table_read(&t, path) == SAND_OK && val_compress_blocks(&t, &b) == SAND_OK) {
        for (double lo = -1.0; lo < 7; lo += VAL_COMPRESS_BIN_DEX) {
            double e = NAN;
            double phi = val_blocks_bin(&b, b.phi, b.err, lo, lo + VAL_COMPRESS_BIN_DEX, &e, NULL);
            if (!isfinite(phi)) continue;
            double a = val_blocks_bin(&b, b.area, NULL, lo, lo + VAL_COMPRESS_BIN_DEX, NULL, NULL);
            fprintf(out.curves.fp, "%s,%s,%ld,%.6g,%.6g,%.6g,%.6g\n", study, variant, seed,
                    pow(10, lo + 0.5 * VAL_COMPRESS_BIN_DEX), phi, e, a);
        }
        val_blocks_free(&b);
        val_table_free(&t);
    }
    /* phi across the cake, from its frames */
    if (pr) {
        if ((rc = val_compress_profile(&v, dir, pr))) return rc;
        char prefix[300];
        snprintf(prefix, sizeof prefix, "%s,%s,%ld,", study, variant, seed);
        val_profile_rows(out.profiles.fp, prefix, pr);
    }
    /* a run found finished in dir (made by hand, in parallel) stays as found */
    static const char *const files[] = {"compression.csv", "series.csv", "scene.cfg", "events.csv", "frames.xyz",
                                        "manifest.txt"};
    for (size_t k = 0; !m->reused && k < sizeof files / sizeof *files; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[k]);
        remove(path);
    }
    if (!m->reused) remove(dir);
    return SAND_OK;
}

/* The seed scatter of phi at each pressure, kept for the other studies. */
static double seed_sd[VAL_COMPRESS_NP];
static int have_seed_sd;

static int study_seeds(val_ctx *c, val_row *r, const char *study, const char *scene, int nseed)
{
    char q[160];
    snprintf(q, sizeof q, "%s over %d seeds: filling factor at 1 kPa, mean +- sd", scene, nseed);
    val_row_init(r, study, q, "1");
    double phi[VAL_COMPRESS_NP][MAX_RUNS], onset[MAX_RUNS], pmax[MAX_RUNS], phi0[MAX_RUNS];
    val_scene vs;
    val_scene_init(&vs, scene);
    for (int s = 0; s < nseed; s++) {
        val_compress m;
        if (study_run(c, study, scene, s + 1, &vs, &m, NULL)) {
            r->status = VAL_FAIL;
            val_note(r, "seed %d: %s", s + 1, m.msg);
            return 0;
        }
        for (int k = 0; k < VAL_COMPRESS_NP; k++) phi[k][s] = m.phi[k];
        onset[s] = m.onset;
        pmax[s] = m.phi_max;
        phi0[s] = m.phi0_inner;
    }
    double mean, sd;
    for (int k = 0; k < VAL_COMPRESS_NP; k++) {
        val_mean_sd(phi[k], nseed, &mean, &sd);
        if (strcmp(scene, "cake-compress") == 0) { seed_sd[k] = sd; have_seed_sd = 1; }
        val_note(r, "%g kPa: %.4g +- %.2g", val_compress_p[k] / 1e3, mean, sd);
        if (k == 1) { r->simulated = mean; r->tol = sd; }
    }
    val_mean_sd(onset, nseed, &mean, &sd);
    val_note(r, "onset %.3g +- %.2g Pa", mean, sd);
    val_mean_sd(pmax, nseed, &mean, &sd);
    val_note(r, "maximum %.4g +- %.2g", mean, sd);
    val_mean_sd(phi0, nseed, &mean, &sd);
    val_note(r, "initial (inner cylinder) %.4g +- %.2g", mean, sd);
    snprintf(r->tol_source, sizeof r->tol_source, "the tolerance column holds the seed-to-seed sd (not a check)");
    val_lab lab;
    if (val_lab_load("unidirectional", &lab) == SAND_OK) {
        r->paper = val_lab_phi(&lab, 1e3);
        r->paper_tol = lab.err;
        snprintf(r->paper_tol_source, sizeof r->paper_tol_source, "laboratory fit at 1 kPa (%s), its cake's phi0 +- %.2g",
                 lab.status, lab.err);
        val_check_paper(r, "mean over seeds", r->simulated);
    }
    return 0;
}

static int st_seeds(val_ctx *c, val_row *r) { return study_seeds(c, r, "study-compress-seeds", "cake-compress", 5); }
static int st_plane(val_ctx *c, val_row *r) { return study_seeds(c, r, "study-compress-plane", "cake-compress-plane", 3); }

/* Quasi-static: halving the wall speed must change phi(P) by less than
 * the seed-to-seed scatter (issue 10). Seeds 1-3 at each speed, the
 * shift of their mean: at 10 kPa the paths of one cake at two speeds
 * have parted, and one seed's shift there is the difference of two
 * samples (seed 1: +0.019 then -0.016, 1.7 seed sd, once the slip
 * walk-back's tolerance moved its ulps), which one seed cannot tell from
 * a rate effect. */
#define SPEED_SEEDS 3
static int st_speed(val_ctx *c, val_row *r)
{
    val_row_init(r, "study-compress-speed", "wall speed 5, 2.5, 1.25 cm/s, seeds 1-3: the largest change of their mean "
                 "phi(P) at 0.3-10 kPa over the seed-to-seed sd", "1");
    static const double v[] = {5.0, 2.5, 1.25};
    double phi[3][VAL_COMPRESS_NP][SPEED_SEEDS];
    for (int k = 0; k < 3; k++) {
        val_scene vs;
        val_scene_init(&vs, "cake-compress");
        val_scene_set(&vs, "walls[1].speed=%g", v[k]);
        /* the same travel at a lower speed takes longer */
        val_scene_set(&vs, "time.duration=%g", 3e-4 * 5.0 / v[k]);
        char variant[32];
        snprintf(variant, sizeof variant, "v%g", v[k]);
        for (int s = 0; s < SPEED_SEEDS; s++) {
            val_compress m;
            if (study_run(c, "study-compress-speed", variant, s + 1, &vs, &m, NULL)) {
                r->status = VAL_FAIL;
                val_note(r, "%g cm/s, seed %d: %s", v[k], s + 1, m.msg);
                return 0;
            }
            for (int q = 0; q < VAL_COMPRESS_NP; q++) phi[k][q][s] = m.phi[q];
        }
    }
    double worst = 0;
    for (int k = 1; k < 3; k++)
        for (int q = 0; q < VAL_COMPRESS_NP; q++) {
            /* the seeds' paired differences: their mean and its standard error */
            double d[SPEED_SEEDS], mean, sd;
            for (int s = 0; s < SPEED_SEEDS; s++) d[s] = phi[k][q][s] - phi[k - 1][q][s];
            val_mean_sd(d, SPEED_SEEDS, &mean, &sd);
            double x = fabs(mean) / (have_seed_sd ? seed_sd[q] : NAN);
            if (x > worst || isnan(x)) worst = x;
            val_note(r, "%g -> %g cm/s at %g kPa: %+.3g +- %.2g", v[k - 1], v[k], val_compress_p[q] / 1e3, mean,
                     sd / sqrt((double)SPEED_SEEDS));
        }
    r->simulated = worst;
    r->analytic = 0;
    r->tol = 1;
    snprintf(r->tol_source, sizeof r->tol_source, "issue 10: halving the speed changes phi(P) by less than the seed "
             "scatter (study-compress-seeds)");
    if (!(worst < 1)) {
        r->status = VAL_FAIL;
        val_note(r, "not quasi-static at these speeds (or the seeds study did not run first)");
    }
    return 0;
}

/* The size study's cakes: phi by cylinder (0: the observer's 6 um, then
 * val_profile_frac of the cut's radius), per size and seed, for the row
 * that scales the cylinder with the cake. */
enum { SIZE_NS = 4, SIZE_MAXS = 3 };
/* n: the size's label (grown 2n, kept ~0.8n); the largest one seed (~40
 * min on two threads) */
static const struct { long n; int seeds; } size_runs[SIZE_NS] = {{300, 3}, {1000, 3}, {3000, 2}, {10000, 1}};
static struct {
    int done;
    size_t grains[SIZE_NS];
    double phi[SIZE_NS][VAL_PROFILE_NR + 1][VAL_COMPRESS_NP][SIZE_MAXS];
} size_st;

/* Mean over a size's seeds of phi in cylinder k at each pressure, and
 * the sd (into line); the convergence measure of a cylinder: the largest
 * change from the largest but one to the largest, over the smallest's seed
 * sd (1-10 kPa; 300 Pa is the onset's). */
static double size_worst(int k, char *line, size_t len)
{
    double mean[SIZE_NS][VAL_COMPRESS_NP], sd[SIZE_NS][VAL_COMPRESS_NP], worst = 0;
    int at = snprintf(line, len, "phi at 0.3, 1, 3, 10 kPa (sd over seeds):");
    for (int z = 0; z < SIZE_NS; z++) {
        int ns = size_runs[z].seeds;
        for (int q = 0; q < VAL_COMPRESS_NP; q++) val_mean_sd(size_st.phi[z][k][q], ns, &mean[z][q], &sd[z][q]);
        if (at < (int)len)
            at += snprintf(line + at, len - at, " ~%zu grains (%d) %.3f %.3f %.3f %.3f (%.2g %.2g %.2g %.2g)%s",
                           size_st.grains[z] / ns, ns, mean[z][0], mean[z][1], mean[z][2], mean[z][3], sd[z][0],
                           sd[z][1], sd[z][2], sd[z][3], z + 1 < SIZE_NS ? ";" : "");
    }
    for (int q = 1; q < VAL_COMPRESS_NP; q++)
        worst = fmax(worst, fabs(mean[SIZE_NS - 1][q] - mean[SIZE_NS - 2][q]) / sd[0][q]);
    return worst;
}

/* RBD cakes between planes, like the laboratory's, at growing size, all
 * at the paper-size cake's strain rate v/H (5 cm/s over 12.2 um): the
 * wall speed grows with the cake's height, so the grains see the same
 * rate of strain (the inertial number of granular rheology, rate x grain
 * size / sqrt(P / rho), is the same at the same P) and every size runs
 * the same simulated time. At a constant wall speed the larger cakes
 * would be compressed more slowly, and a size effect would mix with a
 * rate effect. */
static int st_size(val_ctx *c, val_row *r)
{
    val_row_init(r, "study-compress-rbd-size", "RBD cake between planes, ~300 to ~8000 grains at one strain rate: "
                 "the change of phi(1-10 kPa) from the largest but one to the largest, over the smallest's seed sd",
                 "1");
    const double side0 = 12.2e-4, v0 = 5.0;   /* the scene's: ~300 grains kept */
    for (int z = 0; z < SIZE_NS; z++) {
        double f = cbrt((double)size_runs[z].n / 300), side = side0 * f;
        val_scene vs;
        val_scene_init(&vs, "cake-compress-rbd");
        val_scene_set(&vs, "geometry.n=%ld", size_runs[z].n * 2);   /* grown twice as high: the cut keeps the bulk */
        val_scene_set(&vs, "geometry.side=%.6g", side);
        val_scene_set(&vs, "geometry.cut_diameter=%.6g", side);
        val_scene_set(&vs, "geometry.cut_height=%.6g", side);
        val_scene_set(&vs, "walls[1].speed=%.6g", v0 * f);
        val_scene_set(&vs, "time.duration=%.6g", 1.5 * 0.8 * side0 / v0);   /* the same for every size */
        char variant[32];
        snprintf(variant, sizeof variant, "n%ld", size_runs[z].n);
        for (int s = 0; s < size_runs[z].seeds; s++) {
            val_compress m;
            val_profile pr;
            if (study_run(c, "study-compress-rbd-size", variant, s + 1, &vs, &m, &pr)) {
                r->status = VAL_FAIL;
                val_note(r, "%ld grains, seed %d: %s", size_runs[z].n, s + 1, m.rc ? m.msg : sand_errmsg());
                return 0;
            }
            for (int q = 0; q < VAL_COMPRESS_NP; q++) {
                size_st.phi[z][0][q][s] = m.phi[q];   /* the observer's windows, binned */
                for (int k = 1; k <= VAL_PROFILE_NR; k++) size_st.phi[z][k][q][s] = pr.phi[q][k];
            }
            size_st.grains[z] += m.grains;
        }
    }
    size_st.done = 1;
    char line[480];
    double worst = size_worst(0, line, sizeof line);
    val_note(r, "%s", line);
    r->simulated = worst;
    r->analytic = 0;
    r->tol = 1;
    snprintf(r->tol_source, sizeof r->tol_source, "issue 10: converged in size where a step in size moves phi(P) "
             "by less than the seed scatter");
    if (!(worst < 1)) r->status = VAL_FINDING;
    return 0;
}

/* The same cakes, phi in cylinders that grow with the cake: PD08's 6 um
 * is nearly all of the smallest cake's cut (6.1 um) and the core of the
 * largest's (19.6 um), so a size effect and the cake's radial profile mix
 * in it. k: the cylinder (val_profile). */
static int size_scaled(val_row *r, const char *id, const char *what, int k)
{
    char q[200];
    snprintf(q, sizeof q, "the size study in a cylinder of %s: the change of phi(1-10 kPa) from the largest but one "
             "to the largest, over the smallest's seed sd", what);
    val_row_init(r, id, q, "1");
    if (!size_st.done) {
        r->status = VAL_FAIL;
        val_note(r, "needs study-compress-rbd-size first");
        return 0;
    }
    char line[480];
    r->simulated = size_worst(k, line, sizeof line);
    val_note(r, "%s", line);
    r->analytic = 0;
    r->tol = 1;
    snprintf(r->tol_source, sizeof r->tol_source, "issue 10: converged in size where a step in size moves phi(P) "
             "by less than the seed scatter");
    if (!(r->simulated < 1)) r->status = VAL_FINDING;
    return 0;
}

static int st_size_half(val_ctx *c, val_row *r)
{
    (void)c;
    return size_scaled(r, "study-compress-rbd-size-half", "half the cut's radius", 2);
}

static int st_size_cut(val_ctx *c, val_row *r)
{
    (void)c;
    return size_scaled(r, "study-compress-rbd-size-cut", "the cut's radius", VAL_PROFILE_NR);
}

/* The cake without an edge (cake-compress-periodic: RBD periodic along x
 * and y between planes): the cylinder-cut cakes spread sideways and their
 * phi(P) rises with size; this one cannot spread, and its two lengths are
 * varied apart: the lateral period L at the height H, then H at that L,
 * at the size study's strain rate (v = 5 cm/s H / 12.2 um). */
enum { PER_NS = 5, PER_MAXS = 3, PER_PAIRS = 5 };
static const struct { const char *name; double L, H; int seeds; } per_runs[PER_NS] = {
    {"L12-H12", 12.2e-4, 12.2e-4, 3}, {"L12-H24", 12.2e-4, 24.4e-4, 2}, {"L12-H48", 12.2e-4, 48.8e-4, 2},
    {"L24-H12", 24.4e-4, 12.2e-4, 2}, {"L24-H24", 24.4e-4, 24.4e-4, 1}};
/* the doublings compared: the period at each height, the height at each period */
static const int per_pairs[PER_PAIRS][2] = {{0, 3}, {1, 4}, {0, 1}, {1, 2}, {3, 4}};
#define PER_TALL 2   /* L12-H48: the tallest, the row's value (the height is what phi depends on) */

static int st_periodic(val_ctx *c, val_row *r)
{
    val_row_init(r, "study-compress-periodic", "periodic RBD cake (no edge), period 12.2 um, 48.8 um high (the "
                 "tallest): phi at 1 kPa, seed mean, vs the lab fit", "1");
    const double side0 = 12.2e-4, v0 = 5.0;
    double phi[PER_NS][VAL_COMPRESS_NP][PER_MAXS], mean[PER_NS][VAL_COMPRESS_NP], sd[PER_NS][VAL_COMPRESS_NP];
    double err[PER_NS][VAL_COMPRESS_NP][PER_MAXS], emean[PER_NS][VAL_COMPRESS_NP], esd;
    size_t grains[PER_NS] = {0};
    for (int z = 0; z < PER_NS; z++) {
        const double L = per_runs[z].L, H = per_runs[z].H;
        val_scene vs;
        val_scene_init(&vs, "cake-compress-periodic");
        /* grown twice as high as cut, as the scene's: n ~ L^2 H */
        val_scene_set(&vs, "geometry.n=%ld", lround(600 * (L / side0) * (L / side0) * (H / side0)));
        val_scene_set(&vs, "geometry.side=%.6g", L);
        val_scene_set(&vs, "box.length_x=%.6g", L);
        val_scene_set(&vs, "box.length_y=%.6g", L);
        val_scene_set(&vs, "geometry.cut_height=%.6g", H);
        val_scene_set(&vs, "walls[1].speed=%.6g", v0 * H / side0);
        val_scene_set(&vs, "time.duration=%.6g", 1.5 * 0.8 * side0 / v0);   /* the size study's */
        for (int s = 0; s < per_runs[z].seeds; s++) {
            val_compress m;
            if (study_run(c, "study-compress-periodic", per_runs[z].name, s + 1, &vs, &m, NULL)) {
                r->status = VAL_FAIL;
                val_note(r, "%s, seed %d: %s", per_runs[z].name, s + 1, m.rc ? m.msg : sand_errmsg());
                return 0;
            }
            for (int q = 0; q < VAL_COMPRESS_NP; q++) {
                phi[z][q][s] = m.phi[q];
                err[z][q][s] = m.err[q];
            }
            grains[z] += m.grains;
        }
        for (int q = 0; q < VAL_COMPRESS_NP; q++) {
            val_mean_sd(phi[z][q], per_runs[z].seeds, &mean[z][q], &sd[z][q]);
            val_mean_sd(err[z][q], per_runs[z].seeds, &emean[z][q], &esd);
        }
        if (z == 0) val_note(r, "phi at 0.3, 1, 3, 10 kPa by period L and height H in um (seed sd; the faces' error "
                             "at 1, 10 kPa)");
        val_note(r, "%s ~%zu grains x%d %.3f %.3f %.3f %.3f (%.1g %.1g %.1g %.1g; %.2f %.2f)", per_runs[z].name,
                 grains[z] / (size_t)per_runs[z].seeds, per_runs[z].seeds, mean[z][0], mean[z][1], mean[z][2],
                 mean[z][3], sd[z][0], sd[z][1], sd[z][2], sd[z][3], emean[z][1], emean[z][3]);
    }
    /* each doubling's largest change at 1-10 kPa over the smallest's seed sd */
    val_note(r, "each doubling's largest change at 1-10 kPa over L12-H12's seed sd");
    for (int k = 0; k < PER_PAIRS; k++) {
        int a = per_pairs[k][0], b = per_pairs[k][1];
        double worst = 0;
        for (int q = 1; q < VAL_COMPRESS_NP; q++) worst = fmax(worst, fabs(mean[b][q] - mean[a][q]) / sd[0][q]);
        val_note(r, "%s->%s %.2g", per_runs[a].name, per_runs[b].name, worst);
    }
    if (size_st.done) {
        int last = SIZE_NS - 1, ns = size_runs[last].seeds;
        double m1, s1, m10, s10;
        val_mean_sd(size_st.phi[last][0][1], ns, &m1, &s1);
        val_mean_sd(size_st.phi[last][0][3], ns, &m10, &s10);
        val_note(r, "the largest cylinder-cut cake (~%zu grains): %.3f, %.3f at 1, 10 kPa",
                 size_st.grains[last] / (size_t)ns, m1, m10);
    }
    r->simulated = mean[PER_TALL][1];
    r->tol = sd[PER_TALL][1];
    snprintf(r->tol_source, sizeof r->tol_source, "the tolerance column holds the seed-to-seed sd (not a check)");
    val_lab lab;
    if (val_lab_load("unidirectional", &lab) == SAND_OK) {
        r->paper = val_lab_phi(&lab, 1e3);
        r->paper_tol = lab.err;
        snprintf(r->paper_tol_source, sizeof r->paper_tol_source, "laboratory fit at 1 kPa (%s), its cake's phi0 +- "
                 "%.2g; the laboratory's sides were free (its cake spread x1.6), this cake's cannot", lab.status,
                 lab.err);
        val_check_paper(r, "mean over seeds", r->simulated);
        val_note(r, "the laboratory fit %.3f %.3f %.3f %.3f", val_lab_phi(&lab, 300),
                 val_lab_phi(&lab, 1e3), val_lab_phi(&lab, 3e3), val_lab_phi(&lab, 1e4));
    }
    return 0;
}

/* The model's parameters: how much phi(P) moves with each. */
static int st_model(val_ctx *c, val_row *r)
{
    val_row_init(r, "study-compress-model", "sensitivity of phi(1 kPa) to xi_crit, gamma, damping and asperities "
                 "(cake-compress, seed 1)", "1");
    static const char *const variants[][2] = {
        {"xi_crit-x0.5", "material.xi_crit=1e-7"}, {"xi_crit-x2", "material.xi_crit=4e-7"},
        {"gamma-x0.5", "material.gamma=12.5"},     {"gamma-x2", "material.gamma=50"},
        {"no-damping", "channels.damping.on=false"}, {"asperity", "channels.asperity.on=true"},
    };
    for (size_t k = 0; k < sizeof variants / sizeof *variants; k++) {
        val_scene vs;
        val_scene_init(&vs, "cake-compress");
        val_scene_set(&vs, "%s", variants[k][1]);
        if (strcmp(variants[k][0], "asperity") == 0) val_scene_set(&vs, "channels.asperity.h=3.3e-7");
        val_compress m;
        if (study_run(c, "study-compress-model", variants[k][0], 1, &vs, &m, NULL)) {
            r->status = VAL_FAIL;
            val_note(r, "%s: %s", variants[k][0], m.msg);
            return 0;
        }
        val_note(r, "%s: %.4g at 1 kPa, %.4g at 10 kPa, onset %.3g Pa", variants[k][0], m.phi[1], m.phi[3], m.onset);
    }
    return 0;
}

const val_case val_studies_compress[] = {
    {"study-compress-seeds", 0, st_seeds},
    {"study-compress-speed", 0, st_speed},
    {"study-compress-plane", 0, st_plane},
    {"study-compress-rbd-size", 0, st_size},
    {"study-compress-rbd-size-half", 0, st_size_half},
    {"study-compress-rbd-size-cut", 0, st_size_cut},
    {"study-compress-periodic", 0, st_periodic},
    {"study-compress-model", 0, st_model},
    {NULL, 0, NULL},
};
