/* test-box-shrink.c — the shrinking periodic box and its virial pressure
 * (issue 14, item 2; sand_sim_set_strain_rate, sand_sim_box).
 *
 * An ideal gas gives the kinetic pressure N m <v^2> / (3V) exactly; a
 * pair in contact across the boundary gives f . d / (3V) with d the
 * minimum image; a compressed fcc crystal closes the energy balance only
 * with the remap's work; threads and a checkpoint change no bit. */
#include "config.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "sand.h"
#include "sim_internal.h"
#include "checkpoint.h"
#include "tap.h"
#include "must.h"
#include "box.h"

static sand_material silica;
static const double r = 0.6e-4;

/* got within rtol of want (relative), the message formatted */
#define CLOSE(got, want, rtol, ...)                                                                            \
    do {                                                                                                       \
        double g_ = (got), w_ = (want);                                                                        \
        char m_[256];                                                                                          \
        snprintf(m_, sizeof m_, __VA_ARGS__);                                                                  \
        tap_close(g_, w_, (rtol), m_);                                                                         \
    } while (0)


/* ------------------------------------------------------------------ */
/* An ideal gas: 27 grains on a coarse lattice, far apart, each with a
 * random velocity small enough that none touches in the run. */
static void gas_test(void)
{
    double L0 = 30 * r, lo[3] = {-L0 / 2, -L0 / 2, -L0 / 2}, L[3] = {L0, L0, L0};
    double rate = 2e4;   /* 1/s: over the run the box shrinks by exp(-rate t), 2 % */
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_periodic(s, 7, L, lo));
    MUST(sand_sim_set_strain_rate(s, rate));
    box_rng = 7;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 3; c++) {
                double x[3] = {lo[0] + (a + 0.5) * L0 / 3, lo[1] + (b + 0.5) * L0 / 3, lo[2] + (c + 0.5) * L0 / 3};
                double v[3] = {10 * (urand() - 0.5), 10 * (urand() - 0.5), 10 * (urand() - 0.5)};
                MUST_INDEX(sand_sim_add_grain(s, x, v, NULL, r));
            }
    MUST(sand_sim_prepare(s));
    double t_end = 1e-6;   /* a grain moves < 5e-6 cm, far below the 1e-3 cm gaps */
    MUST(sand_sim_run(s, t_end));
    sand_box_state b;
    MUST(sand_sim_box(s, &b));
    double mv2 = 0, m = sand_sim_grain(s, 0)->m;
    int inside = 1;
    for (size_t i = 0; i < 27; i++) {
        const sand_grain *g = sand_sim_grain(s, i);
        mv2 += g->m * (g->v[0] * g->v[0] + g->v[1] * g->v[1] + g->v[2] * g->v[2]);
        for (int k = 0; k < 3; k++) inside &= g->x[k] >= lo[k] - 0.5 * s->skin && g->x[k] < lo[k] + b.length[k];
    }
    double V = b.length[0] * b.length[1] * b.length[2], P = mv2 / (3 * V);
    /* round-off: the same sum in another order, 1e-15 */
    CLOSE(b.pressure, P, 1e-13, "ideal gas: P = N m <v^2> / (3V) = %.4g dyn/cm^2 (no contacts: %zu)", P,
              sand_sim_contact_count(s));
    tap_ok(b.pressure == b.pressure_kin, "... all of it the kinetic term");
    /* L = L0 exp(-rate t), one factor exp(-rate dt) a step: round-off of
     * the step count's products, 1e-13 */
    double Lx = L0 * exp(-rate * s->t);
    CLOSE(b.length[0], Lx, 1e-12, "the box shrinks as L0 exp(-rate t): %.6g cm at t = %g s", b.length[0], s->t);
    CLOSE(b.filling, 27 * 4.0 / 3.0 * M_PI * r * r * r / V, 1e-14, "filling factor %.4g = N 4/3 pi r^3 / V",
              b.filling);
    tap_ok(inside, "every grain inside the shrunk box (within skin/2 between rebuilds)");
    (void)m;
    sand_sim_free(s);
}

/* ------------------------------------------------------------------ */
/* Two grains in static contact across the x boundary, overlap beyond
 * the equilibrium one so the contact pushes: P - P_kin = f . d / (3V). */
static void pair_test(void)
{
    sand_pair p;
    MUST(sand_pair_init(&p, &silica, r, r));
    double L0 = 6 * r, lo[3] = {0, 0, 0}, L[3] = {L0, L0, L0};
    double dist = 2 * r - 2 * p.delta0;   /* the pair's centre distance */
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_channels(s, SAND_CH_NORMAL));
    MUST(sand_sim_set_periodic(s, 7, L, lo));
    MUST_INDEX(sand_sim_add_grain(s, (double[3]){L0 - 0.5 * dist, 0.5 * L0, 0.5 * L0}, NULL, NULL, r));
    MUST_INDEX(sand_sim_add_grain(s, (double[3]){0.5 * dist, 0.5 * L0, 0.5 * L0}, NULL, NULL, r));
    MUST(sand_sim_prepare(s));
    sand_box_state b;
    MUST(sand_sim_box(s, &b));
    /* by hand: the force on the grain at x ~ 0 (j of the pair, whichever
     * index it has), d from the other to it across the boundary, +dist */
    const sand_grain *g0 = sand_sim_grain(s, 0), *g1 = sand_sim_grain(s, 1);
    const sand_grain *gj = g0->x[0] < g1->x[0] ? g0 : g1;
    double fd = gj->f[0] * dist, V = L0 * L0 * L0;
    tap_ok(sand_sim_contact_count(s) == 1 && gj->f[0] > 0, "a pushing pair across the boundary: one contact, "
           "force %.4g dyn", gj->f[0]);
    /* the same products, d from the minimum image: round-off, 1e-12 */
    CLOSE(b.pressure, fd / (3 * V), 1e-12, "P = f . d / (3V) = %.4g dyn/cm^2 (d the minimum image, %.4g um)",
              fd / (3 * V), dist * 1e4);
    tap_ok(b.pressure_kin == 0, "... no kinetic term at rest");
    sand_sim_free(s);
}

/* ------------------------------------------------------------------ */
/* A periodic fcc crystal (576 grains, 3456 contacts: the threaded paths)
 * compressed at a constant strain rate. */

#define NCRYS 576

static double crystal_rate(void)
{
    /* 0.3 % of strain over the 300 steps: each contact pressed by
     * 0.003 * 1.2 um = 3.6 nm, several equilibrium overlaps */
    return 0.003 / (300 * 5.5e-11);
}

static sand_sim *crystal_sim(int threads, double rate)
{
    return box_crystal(&silica, r, 20, threads, rate);
}

static void crystal_test(void)
{
    sand_sim *s = crystal_sim(1, crystal_rate());
    tap_ok(s->n == NCRYS && sand_sim_contact_count(s) == 6 * NCRYS, "fcc crystal: %zu grains, %zu contacts", s->n,
           sand_sim_contact_count(s));
    sand_energy e0, e;
    sand_sim_energy(s, &e0);
    sand_box_state b0, b;
    MUST(sand_sim_box(s, &b0));
    /* the work -integral P_contacts dV, step by step from the public
     * pressure (trapezoid): the remap's work by another route */
    int rc = SAND_OK;
    double W_pdv = 0;
    b = b0;
    for (int k = 0; k < 300 && !rc; k++) {
        sand_box_state prev = b;
        rc = sand_sim_step(s);
        MUST(sand_sim_box(s, &b));
        W_pdv += 0.5 * (prev.pressure - prev.pressure_kin + b.pressure - b.pressure_kin) * (prev.volume - b.volume);
    }
    tap_ok(rc == SAND_OK, "compressed 300 steps: %s", rc ? sand_errmsg() : "the engine's energy check passed");
    sand_sim_energy(s, &e);
    double drift = fabs(e.total - e0.total) / e.scale;
    /* the integrator's error over 300 steps at this resolution: the
     * engine's own check (1e-3 of the scale) bounds it */
    tap_ok(drift < 1e-3, "energy balance closes with the remap's work: drift %.2g of the scale", drift);
    tap_ok(e.work_box > 100 * fabs(e.total - e0.total),
           "... and the work (%.4g erg) is more than 100 times the drift (%.2g erg): without it, no balance",
           e.work_box, fabs(e.total - e0.total));
    tap_ok(b.pressure > b0.pressure && b.pressure > 10 * b.pressure_kin,
           "pressure rises under compression: %.4g -> %.4g dyn/cm^2 (kinetic %.2g), phi %.4f -> %.4f", b0.pressure,
           b.pressure, b.pressure_kin, b0.filling, b.filling);
    /* the two differ at second order in a step's strain (dV = 3V strain
     * to first order), 1e-5 a step: 1e-3 */
    CLOSE(e.work_box, W_pdv, 1e-3, "W_box = -sum P_contacts dV over the steps: %.6g vs %.6g erg", e.work_box, W_pdv);

    /* threads: the same bits */
    sand_sim *t = crystal_sim(2, crystal_rate());
    for (int k = 0; k < 300; k++) MUST(sand_sim_step(t));
    sand_box_state bt;
    MUST(sand_sim_box(t, &bt));
    tap_ok(memcmp(s->g, t->g, NCRYS * sizeof *s->g) == 0 && memcmp(&b, &bt, sizeof b) == 0 &&
               memcmp(&s->e, &t->e, sizeof s->e) == 0,
           "1 and 2 threads: the grains, box, pressure and energies bit for bit");
    sand_sim_free(t);
    sand_sim_free(s);
}

/* A checkpoint mid-shrink resumes bit for bit. */
static void checkpoint_test(void)
{
    const char *tmp = "test-box-shrink.ckpt.tmp", *path = "test-box-shrink.ckpt";
    sand_sim *a = crystal_sim(1, crystal_rate());
    for (int k = 0; k < 150; k++) MUST(sand_sim_step(a));
    sand_ckpt k;
    MUST(sand_ckpt_create(&k, tmp, "box"));
    int rc = sand_sim_state_io(a, &k);
    if (rc) sand_ckpt_close(&k);
    else rc = sand_ckpt_finish(&k, path);
    MUST(rc);
    uint64_t builds = a->counts.neighbor_builds;
    for (int q = 0; q < 150; q++) MUST(sand_sim_step(a));
    sand_sim *b = crystal_sim(1, crystal_rate());
    MUST(sand_ckpt_load(&k, path, "box"));
    rc = sand_sim_state_io(b, &k);
    sand_ckpt_close(&k);
    MUST(rc);
    for (int q = 0; q < 150; q++) MUST(sand_sim_step(b));
    sand_box_state ba, bb;
    MUST(sand_sim_box(a, &ba));
    MUST(sand_sim_box(b, &bb));
    tap_ok(a->t == b->t && memcmp(a->g, b->g, a->n * sizeof *a->g) == 0 && memcmp(&ba, &bb, sizeof ba) == 0 &&
               memcmp(&a->e, &b->e, sizeof a->e) == 0,
           "restored mid-shrink (%llu rebuilds after it), the run goes on bit for bit: L %.6g cm, P %.4g dyn/cm^2",
           (unsigned long long)(a->counts.neighbor_builds - builds), ba.length[0], ba.pressure);
    sand_sim *c = crystal_sim(1, 0.5 * crystal_rate());
    MUST(sand_ckpt_load(&k, path, "box"));
    rc = sand_sim_state_io(c, &k);
    sand_ckpt_close(&k);
    tap_ok(rc && strstr(sand_errmsg(), "strain rate"), "a checkpoint of another strain rate is refused (%s)",
           rc ? sand_errmsg() : "accepted");
    sand_sim_free(a);
    sand_sim_free(b);
    sand_sim_free(c);
    remove(path);
}

/* ------------------------------------------------------------------ */
/* The box stops the run when it is too small for the search; refusals. */
static void limits_test(void)
{
    double L0 = 5.2 * r, lo[3] = {0, 0, 0}, L[3] = {L0, L0, L0};
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_periodic(s, 7, L, lo));
    MUST(sand_sim_set_strain_rate(s, 1e5));
    MUST_INDEX(sand_sim_add_grain(s, (double[3]){L0 / 2, L0 / 2, L0 / 2}, (double[3]){1, 0, 0}, NULL, r));
    MUST(sand_sim_prepare(s));
    int rc = sand_sim_run(s, 1e-5);   /* exp(-1): far below 2 (2 r + skin) = 5.04 r */
    const char *msg = rc ? sand_errmsg() : "";
    tap_ok(rc == SAND_EINVAL && strstr(msg, "below twice the longest cutoff") && !strchr(msg, '\n'),
           "a box shrunk below twice the cutoff stops the run: %s", rc ? msg : "ran on");
    sand_sim_free(s);

    s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_strain_rate(s, 1e3));
    MUST_INDEX(sand_sim_add_grain(s, (double[3]){0, 0, 0}, NULL, NULL, r));
    rc = sand_sim_prepare(s);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "needs a periodic axis"), "a strain rate without a box: %s",
           rc ? sand_errmsg() : "accepted");
    sand_sim_free(s);

    s = MUST_PTR(sand_sim_alloc(&silica));
    double L10[3] = {10 * r, 10 * r, 0};
    MUST(sand_sim_set_periodic(s, 3, L10, lo));
    MUST(sand_sim_set_strain_rate(s, 1e3));
    MUST_INDEX(sand_sim_add_grain(s, (double[3]){5 * r, 5 * r, 5 * r}, NULL, NULL, r));
    MUST_INDEX(sand_sim_add_plane(s, (double[3]){0, 0, 0}, (double[3]){0, 0, 1}, NULL));
    rc = sand_sim_prepare(s);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), "with walls"), "a strain rate with a wall: %s",
           rc ? sand_errmsg() : "accepted");
    sand_sim_free(s);
    s = MUST_PTR(sand_sim_alloc(&silica));
    rc = sand_sim_set_strain_rate(s, -1);
    tap_ok(rc == SAND_EINVAL && strstr(sand_errmsg(), ">= 0"), "a negative strain rate: %s",
           rc ? sand_errmsg() : "accepted");
    sand_sim_free(s);
}

/* ------------------------------------------------------------------ */
/* The scene: box.strain_rate reaches the engine; the built-in
 * box-compress builds; bad combinations name their field. */
static void scene_test(void)
{
    sand_scene sc;
    sand_sim *s = NULL;
    int rc = sand_scene_open(&sc, "box-compress", NULL, 0);
    if (!rc) rc = sand_scene_build(&sc, &s);
    if (!rc) rc = sand_sim_prepare(s);
    sand_box_state b = {0};
    if (!rc) rc = sand_sim_box(s, &b);
    tap_ok(!rc && s->box_rate == sc.box.strain_rate && sc.box.strain_rate > 0 && sand_sim_contact_count(s) > 0,
           "box-compress: the scene's strain rate in the engine, phi %.4f, %zu contacts (%s)", b.filling,
           s ? sand_sim_contact_count(s) : 0, rc ? sand_errmsg() : "ok");
    sand_sim_free(s);
    static const struct { const char *scene, *sets[3], *field; } bad[] = {
        {"chain50", {"box.strain_rate=1e3"}, "field 'box.strain_rate': a shrinking box needs periodic axes"},
        {"cake-compress-plane", {"box.periodic=[\"x\"]", "box.length_x=1", "box.strain_rate=1e3"},
         "field 'box.strain_rate': a shrinking box takes no walls"},
        {"chain50", {"observers=[\"box\"]"}, "field 'observers': \"box\" (the pressure of a volume) needs x, y and z"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++)
        box_scene_refused(bad[k].scene, bad[k].sets, bad[k].sets[2] ? 3 : bad[k].sets[1] ? 2 : 1, bad[k].field);
}

int main(void)
{
    tap_plan(25);
    MUST(sand_material_preset("silica", &silica));
    gas_test();
    pair_test();
    crystal_test();
    checkpoint_test();
    limits_test();
    scene_test();
    return tap_done();
}
