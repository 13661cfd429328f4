/* cases_sound.c — the sound speed in porous dust (PD08 sect. 3.2.3, fig.
 * soundspeed): the scenes sound-rbd-weak and sound-rbd-strong (an RBD
 * cake pushed from below by a plane driven by 5e-3 and 0.5 dyn) over
 * SOUND_SEEDS cakes, sound-ccp and sound-ccp-wallgrain (a CCP block),
 * each measured by the scene's response observer as `sand run` measures
 * it: a grain responds when its displacement first exceeds the scene's
 * threshold; its speed is its distance from the plane's initial surface
 * over that time; the cake's speed is PD08's "average sound speed ... at
 * the far end": the mean over the farthest 20 % of the grains by
 * distance (soundspeed.csv's far_mean), then the mean and sample sd over
 * the seeds.
 *
 * Nothing in the model is a porous cake's closed form, so the code checks
 * are what the driven wall must keep exactly: the total momentum of a
 * free cake and its plane is F t (the contact forces are pairs), and the
 * applied force's work F u is the plane's kinetic energy plus the work it
 * did on the grains (velocity Verlet: second order in dt; 1e-3 is the
 * level the engine keeps a free aggregate's energy to, README). The
 * comparisons with PD08, its rolling estimate and the laboratory are
 * paper checks: a disagreement is a finding. The per-grain speeds go to
 * results/sound_<scene>.csv for the report's figure. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "val.h"
#include "val_closed.h"
#include "val_data.h"
#include "val_scene.h"

#define SOUND_SEEDS 10  /* cakes per RBD row: ~0.5 s of CPU each */

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* One run: the summaries at the three thresholds and the driven wall's
 * bookkeeping. */
typedef struct sound_one {
    sand_response_summary sum[SAND_RESPONSE_NTHR];
    double p_res;   /* (P - F t) / (F t), P along the wall's axis */
    double e_res;   /* (F u - KE_wall - W_walls) / (F u) */
    int rc;
} sound_one;

/* The scene over seeds 1..nseed (nseed 0: the scene's own seed), the
 * per-grain speeds at the nominal threshold appended to fp. */
typedef struct sound_set {
    const char *scene;
    const char *sets[3];      /* overrides (NULL: none) */
    int nseed;
    sound_one one[SOUND_SEEDS];
    double mean[SAND_RESPONSE_NTHR], sd[SAND_RESPONSE_NTHR]; /* far_mean over seeds [m/s] */
    double slope, median;      /* means over seeds, nominal threshold [m/s] */
    double p_worst, e_worst;   /* the worst residuals */
    double threshold_delta0, far_fraction, force;
    size_t grains_min, grains_max;
    int done, rc;
    double cpu;
    char msg[1400], cmd[768];
} sound_set;

static int sound_one_run(sound_set *S, int seed, FILE *fp, sound_one *o)
{
    val_scene vs;
    val_scene_init(&vs, S->scene);
    if (seed > 0) val_scene_set(&vs, "seed=%d", seed);
    for (int k = 0; k < 3 && S->sets[k]; k++) val_scene_set(&vs, "%s", S->sets[k]);
    if (seed <= 1) val_scene_cmd(&vs, S->cmd, sizeof S->cmd);
    sand_scene sc;
    sand_sim *s = NULL;
    sand_response *R = NULL;
    sand_response_opts ro;
    int rc = val_scene_build(&vs, &sc, &s);
    if (!rc) rc = sand_sim_prepare(s);
    if (!rc) rc = sand_scene_response_opts(&sc, s, &ro);
    if (!rc) rc = sand_response_attach(s, &ro, &R);
    if (!rc) rc = sand_sim_run(s, sc.time.duration);
    for (int k = 0; !rc && k < SAND_RESPONSE_NTHR; k++) rc = sand_response_summarize(R, k, &o->sum[k]);
    if (!rc && (sc.n_walls < 1 || !(sc.walls[0].mass > 0)))
        rc = sand_error(SAND_EINVAL, "%s: wall 0 is not driven", S->scene);
    if (!rc) {
        S->threshold_delta0 = sc.output.response_threshold;
        S->far_fraction = sc.output.response_far;
        S->force = sc.walls[0].force;
        const sand_wall *w = sand_sim_wall(s, 0);
        double P = w->mass * dot3(w->v, w->axis), t = sand_sim_time(s);
        size_t n = sand_sim_grain_count(s);
        for (size_t i = 0; i < n; i++) P += sand_sim_grain(s, i)->m * dot3(sand_sim_grain(s, i)->v, w->axis);
        /* a second, fixed wall takes momentum: only a lone driven wall's is F t */
        o->p_res = sc.n_walls == 1 ? (P - w->force * t) / (w->force * t) : NAN;
        sand_energy e;
        sand_sim_energy(s, &e);
        double va = dot3(w->v, w->axis), Fu = w->force * w->travel;
        o->e_res = (Fu - 0.5 * w->mass * va * va - e.work_walls) / Fu;
        if (n < S->grains_min || S->grains_min == 0) S->grains_min = n;
        if (n > S->grains_max) S->grains_max = n;
        for (size_t i = 0; fp && i < n; i++) {
            double d = sand_response_distance(R, i), tr = sand_response_time(R, 1, i);
            fprintf(fp, "%d,%.9g,%.9g,%.9g\n", seed, d, tr, tr > 0 ? d / tr : NAN);
        }
    }
    if (rc) snprintf(S->msg, sizeof S->msg, "%s: %s", S->cmd, sand_errmsg());
    sand_response_free(R);
    sand_sim_free(s);
    return o->rc = rc;
}

/* Run the set once; rows share it. */
static int sound_set_run(val_ctx *c, sound_set *S)
{
    if (S->done) return S->rc;
    S->done = 1;
    double t0 = val_cpu_now();
    char name[128];
    snprintf(name, sizeof name, "sound_%s.csv", S->scene);
    sand_file f;
    int have = sand_file_open(&f, c->outdir, name) == SAND_OK;
    if (have)
        fprintf(f.fp, "# sand-validate: first-response speeds of every grain of scene %s, seeds 1..%d, at the "
                      "scene's threshold; distance from the driven wall's initial surface\n"
                      "seed,distance_cm,t_response_s,speed_cm_s\n", S->scene, S->nseed > 0 ? S->nseed : 1);
    int ns = S->nseed > 0 ? S->nseed : 1, rc = 0;
    for (int q = 0; q < ns && !rc; q++) rc = sound_one_run(S, S->nseed > 0 ? q + 1 : 0, have ? f.fp : NULL, &S->one[q]);
    if (have && !rc) sand_file_commit(&f);
    else if (have) sand_file_abort(&f);
    if (!rc) {
        for (int k = 0; k < SAND_RESPONSE_NTHR; k++) {
            double a = 0, b = 0;
            for (int q = 0; q < ns; q++) {
                double v = S->one[q].sum[k].far_mean / 100;
                a += v;
                b += v * v;
            }
            S->mean[k] = a / ns;
            S->sd[k] = ns > 1 ? sqrt(fmax(0.0, (b - a * a / ns) / (ns - 1))) : NAN;
        }
        S->slope = S->median = 0;
        for (int q = 0; q < ns; q++) {
            S->slope += S->one[q].sum[1].slope / 100 / ns;
            S->median += S->one[q].sum[1].median / 100 / ns;
            if (!(fabs(S->one[q].p_res) <= S->p_worst)) S->p_worst = fabs(S->one[q].p_res);
            if (!(fabs(S->one[q].e_res) <= S->e_worst)) S->e_worst = fabs(S->one[q].e_res);
        }
    }
    S->cpu = val_cpu_now() - t0;
    return S->rc = rc;
}

static sound_set weak = {.scene = "sound-rbd-weak", .nseed = SOUND_SEEDS};
static sound_set strong = {.scene = "sound-rbd-strong", .nseed = SOUND_SEEDS};
static sound_set ccp = {.scene = "sound-ccp"};
static sound_set ccpw = {.scene = "sound-ccp-wallgrain"};
/* the block with the normal force alone: what the tangential springs add */
static sound_set ccpn = {.scene = "sound-ccp", .sets = {"channels.roll=false", "channels.slide=false", "channels.twist=false"}};

/* The row: the set's seed mean at the nominal threshold, the driven
 * wall's code checks, and the threshold sensitivity in the note. */
static int sound_row(val_ctx *c, val_row *r, sound_set *S, const char *id, const char *what)
{
    val_row_init(r, id, what, "m/s");
    double t0 = val_cpu_now();
    int was = S->done;
    if (sound_set_run(c, S)) {
        r->status = VAL_FAIL;
        val_note(r, "the run failed: %s", S->msg);
        return 0;
    }
    r->cpu = was ? 0 : val_cpu_now() - t0;   /* the set's cost on its first row */
    r->simulated = S->mean[1];
    snprintf(r->formula, sizeof r->formula, "none: a porous cake has no closed form (code checks: momentum F t, "
             "work F u, of the driven wall)");
    r->tol = 1e-3;
    snprintf(r->tol_source, sizeof r->tol_source,
             "momentum F t to 1e-9 (exact but for rounding: the forces are pairs); F u = KE_wall + W_walls to 1e-3 "
             "(the engine keeps a free aggregate's energy to ~1e-3, README; second order in dt)");
    if (isfinite(S->p_worst)) val_check(r, "total momentum / (F t)", 1 + S->p_worst, 1, 1e-9);
    val_check(r, "(KE_wall + W_walls) / (F u)", 1 + S->e_worst, 1, r->tol);
    return 1;
}

static void sound_note(val_row *r, const sound_set *S)
{
    int ns = S->nseed > 0 ? S->nseed : 1;
    char seeds[64];
    if (ns > 1) snprintf(seeds, sizeof seeds, "%d cakes, %zu-%zu grains", ns, S->grains_min, S->grains_max);
    else snprintf(seeds, sizeof seeds, "%zu grains", S->grains_min);
    val_note(r, "far end (farthest %g by distance, mean d/t), %s: %.4g +- %.2g m/s (sd) at %g delta0; x0.1 %.4g, "
             "x3 %.4g; median %.3g, slope %.3g m/s; residuals P %.1e, W %.1e; %s",
             S->far_fraction, seeds, S->mean[1], ns > 1 ? S->sd[1] : 0.0, S->threshold_delta0, S->mean[0], S->mean[2],
             S->median, S->slope, S->p_worst, S->e_worst, S->cmd);
}

/* The paper's tolerance: its own value's precision widened by two
 * standard errors of the seed mean. */
static void paper_tol(val_row *r, const sound_set *S, double paper, double own, const char *src)
{
    int ns = S->nseed > 0 ? S->nseed : 1;
    double se = ns > 1 ? S->sd[1] / sqrt(ns) : 0.0;
    r->paper = paper;
    r->paper_tol = sqrt(own * own + 4 * se * se);
    snprintf(r->paper_tol_source, sizeof r->paper_tol_source, "%s, and 2 standard errors of the mean over the "
             "seeds (%.2g m/s)", src, 2 * se);
}

static int case_rbd_weak(val_ctx *c, val_row *r)
{
    if (!sound_row(c, r, &weak, "cs-rbd-weak",
                   "far-end sound speed, RBD cake (~290 x 0.6 um silica, phi ~0.16) pushed by 5e-3 dyn"))
        return 0;
    paper_tol(r, &weak, 20, 5, "PD08 sect. 3.2.3: ~20 m/s, one figure (+-5)");
    val_check_paper(r, "the far-end speed", r->simulated);
    sound_note(r, &weak);
    return 0;
}

static int case_rbd_weak_roll(val_ctx *c, val_row *r)
{
    if (!sound_row(c, r, &weak, "cs-rbd-weak-roll",
                   "far-end sound speed, RBD cake pushed by 5e-3 dyn, vs the rolling-spring chain (PD08 eq. 33)"))
        return 0;
    sand_material m;
    sand_material_preset("silica", &m);
    double r0 = 0.6e-4, estar = closed_estar(m.E, m.nu), d0 = closed_delta0(m.gamma, r0 / 2, estar);
    double c_paper = closed_chain_speed(50, r0, d0, 6 * M_PI * m.gamma, m.rho) / 100;
    double c_w07 = closed_chain_speed(50, r0, d0, closed_kroll(m.gamma, r0 / 2), m.rho) / 100;
    paper_tol(r, &weak, c_paper, 0.5 * c_paper,
              "PD08 eq. 33 (k = 6 pi gamma, 50 x 0.6 um) as the comparison; +-50 %: PD08 finds the far end ~1.5 "
              "times it");
    val_check_paper(r, "the far-end speed vs the rolling estimate", r->simulated);
    sound_note(r, &weak);
    val_note(r, "%.4g m/s with W07's k_r (sand's spring); cake / eq. 33: %.2f, / W07: %.2f (PD08: ~1.5)",
             c_w07, r->simulated / c_paper, r->simulated / c_w07);
    return 0;
}

static int case_rbd_weak_lab(val_ctx *c, val_row *r)
{
    if (!sound_row(c, r, &weak, "cs-rbd-weak-lab",
                   "far-end sound speed, RBD cake pushed by 5e-3 dyn, vs the laboratory RBD cake (Teiser 2007)"))
        return 0;
    char path[1024];
    val_table t;
    double lab = NAN, sig = NAN;
    if (val_table_read(&t, val_data_file("soundspeed_lab.csv", path, sizeof path)) == SAND_OK) {
        int cc = val_table_col(&t, "c_s_m_s"), cs = val_table_col(&t, "sigma_m_s");
        if (cc >= 0 && cs >= 0 && t.nrow > 0) {
            lab = val_table_at(&t, 0, cc);
            sig = val_table_at(&t, 0, cs);
        }
        val_table_free(&t);
    }
    if (!isfinite(lab)) {
        r->status = VAL_FAIL;
        val_note(r, "cannot read %s: %s", path, sand_errmsg());
        return 0;
    }
    paper_tol(r, &weak, lab, sig, "Teiser 2007 via PD08: 30 +- 4 m/s (validation/data/soundspeed_lab.csv)");
    val_check_paper(r, "the far-end speed vs the laboratory", r->simulated);
    sound_note(r, &weak);
    val_note(r, "the lab's grains: r 0.75 um (rolling speed r^-1/2: x0.89)");
    return 0;
}

static int case_rbd_strong(val_ctx *c, val_row *r)
{
    if (!sound_row(c, r, &strong, "cs-rbd-strong",
                   "far-end sound speed, RBD cake (~290 x 0.6 um silica, phi ~0.16) pushed by 0.5 dyn"))
        return 0;
    paper_tol(r, &strong, 60, 10, "PD08 sect. 3.2.3: ~60 m/s, one figure (+-10)");
    val_check_paper(r, "the far-end speed", r->simulated);
    sound_note(r, &strong);
    if (sound_set_run(c, &weak) == 0)
        val_note(r, "strong / weak = %.2f (PD08: 3)", strong.mean[1] / weak.mean[1]);
    return 0;
}

static int ccp_row(val_ctx *c, val_row *r, sound_set *S, const char *id, const char *what, int vs_chain)
{
    if (!sound_row(c, r, S, id, what)) return 0;
    if (vs_chain) {
        sand_material m;
        sand_material_preset("silica", &m);
        double r0 = 0.6e-4, estar = closed_estar(m.E, m.nu);
        double cinf = closed_chain_speed(INFINITY, r0, closed_delta0(m.gamma, r0 / 2, estar),
                                         closed_kn(m.gamma, r0 / 2, estar), m.rho) / 100;
        paper_tol(r, S, cinf, 0.03 * cinf,
                  "PD08 eq. 29, n -> inf (the dashed line of fig. soundspeed): +-3 % as the chain's own case");
    } else
        paper_tol(r, S, 600, 100, "PD08 sect. 3.2.3: ~600 m/s (+-100)");
    val_check_paper(r, "the far-end speed", r->simulated);
    if (vs_chain && sound_set_run(c, &ccpn) == 0)
        val_note(r, "normal force alone: %.4g m/s far end, slope %.4g (fcc of central springs: the chain's speed "
                 "along [001], free sides less); the tangential springs stiffen the block",
                 ccpn.mean[1], ccpn.slope);
    sound_note(r, S);
    return 0;
}

static int case_ccp(val_ctx *c, val_row *r)
{
    return ccp_row(c, r, &ccp, "cs-ccp", "far-end sound speed, CCP block (512 x 0.6 um silica) between planes, 5e-3 dyn", 0);
}

static int case_ccp_chain(val_ctx *c, val_row *r)
{
    return ccp_row(c, r, &ccp, "cs-ccp-chain",
                   "far-end sound speed, CCP block between planes, vs the chain's normal-force speed (PD08 eq. 29)", 1);
}

static int case_ccp_wallgrain(val_ctx *c, val_row *r)
{
    return ccp_row(c, r, &ccpw, "cs-ccp-wallgrain",
                   "far-end sound speed, CCP block between 100 um wall grains (PD08's), 5e-3 dyn", 0);
}

const val_case val_cases_sound[] = {
    {"cs-rbd-weak", 0, case_rbd_weak},
    {"cs-rbd-weak-roll", 0, case_rbd_weak_roll},
    {"cs-rbd-weak-lab", 0, case_rbd_weak_lab},
    {"cs-rbd-strong", 0, case_rbd_strong},
    {"cs-ccp", 0, case_ccp},
    {"cs-ccp-chain", 0, case_ccp_chain},
    {"cs-ccp-wallgrain", 0, case_ccp_wallgrain},
    {NULL, 0, NULL},
};
