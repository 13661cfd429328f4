/* test-periodic.c — periodic boundaries (issue 14, item 1): the minimum
 * image in the neighbour search and the contacts, grains put back into
 * the box at each rebuild of the lists (sand_sim_set_periodic).
 *
 * Every comparison is of a periodic run with the same run unwrapped (a
 * non-periodic twin, or the same grains translated inside the box): the
 * physics is the same, only the positions differ, by a translation of a
 * box length, so the two agree to the round-off of that translation
 * (1e-16 of the box, 1e-19 cm for 0.6 um grains, against overlaps of
 * 1e-7 cm), grown over the run; each tolerance says how far. */
#include "config.h"
#include <float.h>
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

/* The minimum image of d on a periodic axis of length L. */
static double image(double d, double L) { return d - L * nearbyint(d / L); }

/* x put into [lo, lo + L). */
static double wrap(double x, double lo, double L) { return x - L * floor((x - lo) / L); }

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(a), fabs(b)); }

/* ------------------------------------------------------------------ */
/* A chain across the boundary carries the same pulse as inside the box. */

#define NCHAIN 30

/* A chain of NCHAIN grains along x at the JKR equilibrium spacing, grain
 * 0 pushed in by delta0 / 2 (PD08 sect. 3.2.2), starting at x = shift
 * (mod the box), in the box L at the origin (periodic: axes; 0: none).
 * Fills the response times at the middle threshold, and the final x. */
static void chain_run(unsigned axes, const double L[3], double shift, double t_resp[NCHAIN], double xf[NCHAIN],
                      size_t *across)
{
    sand_pair p;
    MUST(sand_pair_init(&p, &silica, r, r));
    double d = 2 * r - p.delta0, D = 0.5 * p.delta0, o[3] = {0, 0, 0};
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_channels(s, SAND_CH_NORMAL));
    if (axes) MUST(sand_sim_set_periodic(s, axes, L, o));
    for (int i = 0; i < NCHAIN; i++) {
        double x[3] = {shift + i * d + (i == 0 ? D : 0.0), 0.5 * L[1], 0.5 * L[2]};
        if (axes & 1) x[0] = wrap(x[0], 0, L[0]);
        MUST_INDEX(sand_sim_add_grain(s, x, NULL, NULL, r));
    }
    MUST(sand_sim_prepare(s));
    *across = 0;   /* contacts whose grains lie on the two sides of the boundary */
    for (size_t k = 0; k < sand_sim_contact_count(s); k++) {
        const sand_contact *q = sand_sim_contact(s, k);
        if (fabs(sand_sim_grain(s, q->j)->x[0] - sand_sim_grain(s, q->i)->x[0]) > 0.5 * L[0]) (*across)++;
    }
    tap_ok(sand_sim_contact_count(s) == NCHAIN - 1, "chain at %.3g um%s: %d contacts at t = 0 (%zu across)",
           shift * 1e4, axes ? "" : ", not periodic", NCHAIN - 1, *across);
    sand_response_opts ro = {.threshold = 0.1 * D, .skip = 5, .far_fraction = 0.2, .stop_when_all = 1};
    sand_response *resp;
    MUST(sand_response_attach(s, &ro, &resp));
    double c_inf = sand_chain_sound_speed(&p, INFINITY);
    MUST(sand_sim_run(s, 1.5 * NCHAIN * d / c_inf));
    for (int i = 0; i < NCHAIN; i++) {
        t_resp[i] = sand_response_time(resp, 1, (size_t)i);
        xf[i] = sand_sim_grain(s, (size_t)i)->x[0];
    }
    sand_response_free(resp);
    sand_sim_free(s);
}

static void chain_test(void)
{
    sand_pair p;
    MUST(sand_pair_init(&p, &silica, r, r));
    double d = 2 * r - p.delta0;
    /* the chain and a gap of 10 r between its ends through the boundary;
     * y, z periodic too, 10 r across (the images do not touch) */
    double L[3] = {NCHAIN * d + 10 * r, 10 * r, 10 * r};
    double tin[NCHAIN], tacross[NCHAIN], tfree[NCHAIN], xin[NCHAIN], xacross[NCHAIN], xfree[NCHAIN];
    double s_in = 5 * r, s_across = L[0] - 10.5 * d;   /* 10 grains before the boundary, 20 after */
    size_t n_in, n_across, n_free;
    chain_run(0, L, s_in, tfree, xfree, &n_free);
    chain_run(7, L, s_in, tin, xin, &n_in);
    chain_run(7, L, s_across, tacross, xacross, &n_across);
    tap_ok(n_in == 0 && n_across == 1, "the chain inside has no contact across the boundary, the shifted one one");
    double worst_t = 0, worst_tf = 0, worst_x = 0;
    int all = 1;
    for (int i = 0; i < NCHAIN; i++) {
        all = all && !isnan(tin[i]) && !isnan(tacross[i]) && !isnan(tfree[i]);
        if (i == 0) continue;   /* grain 0 starts beyond the threshold: 0 */
        worst_t = fmax(worst_t, rel(tacross[i], tin[i]));
        worst_tf = fmax(worst_tf, rel(tin[i], tfree[i]));
        worst_x = fmax(worst_x, fabs(image(xacross[i] - (s_across - s_in) - xin[i], L[0])));
    }
    tap_ok(all, "every grain of the three chains responded");
    double ulp = L[0] * DBL_EPSILON;   /* the round-off of a position in the box */
    tap_diag("arrival times: across vs inside %.2g, inside vs not periodic %.2g (relative); "
             "final x across - shift vs inside (mod L) %.2g ulps of the box", worst_t, worst_tf, worst_x / ulp);
    /* The translated positions differ by a few ulps of the box (4e-19
     * cm); seen through the threshold crossing (0.05 delta0) that moves
     * an arrival by ~1e-10 of itself. 1e-8 is a hundred times that and a
     * millionth of a step (1e-2 of an arrival). */
    tap_ok(worst_t < 1e-8, "the pulse arrives at each grain at the same time across the boundary (%.2g)", worst_t);
    tap_ok(worst_tf < 1e-8, "... as in the same chain without periodic axes (%.2g)", worst_tf);
    /* positions: 64 ulps, the translation's round-off over a crossing */
    tap_ok(worst_x < 64 * ulp, "the grains end where the chain inside ends, modulo the box (%.2g ulps)",
           worst_x / ulp);
}

/* ------------------------------------------------------------------ */
/* Two aggregates colliding across the boundary: momentum and energy.   */

typedef struct run_out {
    double P[3], P0[3], Pscale; /* momentum at the end, at the start, sum of m |v| at the start */
    double E_err;               /* |E_total - E0| / scale at the end */
    sand_counts counts;
    double x[64][3];            /* final positions (user order) */
    size_t n;
} run_out;

static void momentum(const sand_sim *s, double P[3], double *scale)
{
    P[0] = P[1] = P[2] = 0;
    double sc = 0;
    for (size_t i = 0; i < sand_sim_grain_count(s); i++) {
        const sand_grain *g = sand_sim_grain(s, i);
        for (int k = 0; k < 3; k++) P[k] += g->m * g->v[k], sc += g->m * fabs(g->v[k]);
    }
    if (scale) *scale = sc;
}

/* Two PCA aggregates of n grains each, B at offset from A, moving at +v
 * and -v along x (and both at vy along y); periodic on x, y (box L, lower
 * corner lo) or not. */
static sand_sim *collide_sim(int periodic, const double L[3], const double lo[3])
{
    enum { NA = 24 };
    sand_grains a, b;
    sand_grains_init(&a);
    sand_grains_init(&b);
    MUST(sand_build_pca(&a, &silica, r, NA, 3));
    MUST(sand_build_pca(&b, &silica, r, NA, 4));
    double ca[3], cb[3], ea = 0, eb = 0;
    sand_grains_centroid(&a, ca);
    sand_grains_centroid(&b, cb);
    for (size_t i = 0; i < NA; i++) {
        ea = fmax(ea, a.x[i][0] - ca[0]);
        eb = fmax(eb, cb[0] - b.x[i][0]);
    }
    /* A's front 0.2 r from B's back, through the x boundary: A's centroid
     * just below lo + L, B's just above lo, on the y boundary */
    double v = 20.0, vy = 10.0;
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    if (periodic) MUST(sand_sim_set_periodic(s, 3, L, lo));
    double xa = lo[0] + L[0] - ea - r, xb = xa + ea + eb + 2 * r + 0.2 * r;
    for (size_t i = 0; i < 2 * NA; i++) {
        const sand_grains *g = i < NA ? &a : &b;
        const double *c = i < NA ? ca : cb;
        size_t q = i % NA;
        double x[3] = {g->x[q][0] - c[0] + (i < NA ? xa : xb), g->x[q][1] - c[1] + lo[1], g->x[q][2] - c[2]};
        if (periodic) x[0] = wrap(x[0], lo[0], L[0]), x[1] = wrap(x[1], lo[1], L[1]);
        double u[3] = {i < NA ? v : -v, vy, 0};
        MUST_INDEX(sand_sim_add_grain(s, x, u, NULL, r));
    }
    sand_grains_free(&a);
    sand_grains_free(&b);
    MUST(sand_sim_prepare(s));
    return s;
}

static void collide_run(int periodic, const double L[3], const double lo[3], run_out *out)
{
    sand_sim *s = collide_sim(periodic, L, lo);
    momentum(s, out->P0, &out->Pscale);
    MUST(sand_sim_run(s, 3e-6));
    momentum(s, out->P, NULL);
    sand_energy e;
    sand_sim_energy(s, &e);
    out->E_err = fabs(e.total - s->E0) / e.scale;
    sand_sim_counts(s, &out->counts);
    out->n = sand_sim_grain_count(s);
    for (size_t i = 0; i < out->n; i++) memcpy(out->x[i], sand_sim_grain(s, i)->x, sizeof out->x[i]);
    sand_sim_free(s);
}

/* wide enough that an aggregate (24 grains span ~15 r) never meets
 * its own image */
static const double collide_L[3] = {60 * 0.6e-4, 30 * 0.6e-4, 0}, collide_lo[3] = {-3 * 0.6e-4, 2 * 0.6e-4, 0};

static void collide_test(void)
{
    const double *L = collide_L, *lo = collide_lo;
    run_out per, free_;
    collide_run(0, L, lo, &free_);
    collide_run(1, L, lo, &per);
    /* the same collision: the contacts made and broken, and the grains'
     * positions modulo the box */
    double worst_x = 0;
    for (size_t i = 0; i < per.n; i++)
        for (int k = 0; k < 2; k++) worst_x = fmax(worst_x, fabs(image(per.x[i][k] - free_.x[i][k], L[k])));
    int crossed = 0;
    for (size_t i = 0; i < per.n; i++) crossed += fabs(per.x[i][0] - free_.x[i][0]) > 0.5 * L[0];
    tap_ok(per.counts.made > 0 && per.counts.made == free_.counts.made && per.counts.broken == free_.counts.broken,
           "two aggregates collide across the boundary: %llu contacts made, %llu broken, as without it",
           (unsigned long long)per.counts.made, (unsigned long long)per.counts.broken);
    tap_diag("%d grains of %zu lie one box away from the unwrapped run's; positions differ by %.2g r (mod L)",
             crossed, per.n, worst_x / r);
    /* a collision that restructures amplifies round-off; 1e-6 r is still
     * a thousandth of the skin */
    tap_ok(crossed > 0 && worst_x < 1e-6 * r, "... the grains end where they end without it (%.2g r)", worst_x / r);
    double dP = 0, dPf = 0;
    for (int k = 0; k < 3; k++) {
        dP = fmax(dP, fabs(per.P[k] - per.P0[k]) / per.Pscale);
        dPf = fmax(dPf, fabs(free_.P[k] - free_.P0[k]) / free_.Pscale);
    }
    tap_diag("momentum change / sum m|v|: %.2g periodic, %.2g not; energy balance error %.2g, %.2g", dP, dPf,
             per.E_err, free_.E_err);
    /* every contact force acts on both grains with opposite signs: the
     * sum moves only by round-off, 1e-16 per force per step, ~1e4 steps */
    tap_ok(dP < 1e-11, "momentum conserved to round-off across the boundary (%.2g)", dP);
    /* the same balance as the unwrapped run, within a factor 2 and 1e-9
     * (the trajectories agree to 1e-6 r, the steps' errors to that) */
    tap_ok(per.E_err <= 2 * free_.E_err + 1e-9, "energy balance as without the boundary (%.2g vs %.2g)", per.E_err,
           free_.E_err);
}

/* ------------------------------------------------------------------ */
/* A grain leaving one side re-enters on the other.                     */

typedef struct outside_ctx { double worst; } outside_ctx;

static int outside_step(const sand_sim *s, const sand_event *ev, void *ctx)
{
    (void)ev;
    outside_ctx *o = ctx;
    double L[3], lo[3];
    sand_sim_periodic(s, L, lo);
    for (size_t i = 0; i < sand_sim_grain_count(s); i++)
        for (int k = 0; k < 3; k++) {
            double x = sand_sim_grain(s, i)->x[k];
            o->worst = fmax(o->worst, fmax(lo[k] - x, x - (lo[k] + L[k])));
        }
    return 0;
}

static void reenter_test(void)
{
    double L[3] = {10 * r, 12 * r, 14 * r}, lo[3] = {-3 * r, 1 * r, 0};
    double x0[3] = {2 * r, 7 * r, 7 * r}, v[3] = {3000, -2000, 1500};
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_periodic(s, 7, L, lo));
    MUST_INDEX(sand_sim_add_grain(s, x0, v, NULL, r));
    outside_ctx o = {-INFINITY};
    MUST(sand_sim_add_sampler(s, 0.0, outside_step, &o));
    double T = 3 * L[0] / v[0];   /* three boxes along x, two along y, one along z */
    MUST(sand_sim_run(s, T));
    double t = sand_sim_time(s), worst = 0;
    const sand_grain *g = sand_sim_grain(s, 0);
    int inside = 1;
    for (int k = 0; k < 3; k++) {
        double want = wrap(x0[k] + v[k] * t, lo[k], L[k]);
        worst = fmax(worst, fabs(image(g->x[k] - want, L[k])));
        inside = inside && fabs(g->x[k] - want) < 0.5 * L[k];
    }
    tap_diag("after %.3g s (%llu steps): %.2g r from x0 + v t wrapped; at most %.3g skin outside the box",
             t, (unsigned long long)s->step, worst / r, o.worst / s->skin);
    /* the drift adds dt v each step: round-off 1e-16 of the box per step */
    tap_ok(worst < 1e-9 * r && inside, "a grain leaving the box re-enters on the other side, at x0 + v t wrapped");
    tap_ok(o.worst <= 0.5 * s->skin, "between rebuilds a grain lies at most skin/2 outside the box (%.3g skin)",
           o.worst / s->skin);
    sand_sim_free(s);
}

/* ------------------------------------------------------------------ */
/* A contact crossing the boundary keeps its springs.                   */

/* Two touching grains turning and sliding on each other, carried along x
 * (and y) at V; or a grain rolling on a plane z = 0 (plane). Periodic on
 * x, y or not. Fills the contact and grain state after T. */
typedef struct pair_out {
    sand_contact c;
    sand_grain g[2];
    double sw[3];
    sand_counts counts;
    size_t nc;
} pair_out;

static void spring_run(int periodic, int plane, pair_out *out)
{
    sand_pair p;
    MUST(sand_pair_init(&p, &silica, r, plane ? SAND_FLAT : r));
    double L[3] = {12 * r, 10 * r, 0}, lo[3] = {0, 0, 0};
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    if (periodic) MUST(sand_sim_set_periodic(s, 3, L, lo));
    /* spins and a slide that load the roll, slide and twist springs past
     * their limits now and then (slips are part of the state to carry) */
    double V[3] = {250, 90, 0};
    if (plane) {
        double x[3] = {10 * r, 8 * r, r - p.delta0}, w[3] = {3e5, -2e6, 4e5}, n[3] = {0, 0, 1};
        MUST_INDEX(sand_sim_add_grain(s, x, V, w, r));
        MUST_INDEX(sand_sim_add_plane(s, (double[3]){0, 0, 0}, n, NULL));
    } else {
        double d = 2 * r - p.delta0;
        double xa[3] = {11 * r - d, 8 * r, 0}, xb[3] = {11 * r, 8 * r, 0};
        double wa[3] = {4e5, 1e5, -2e5}, wb[3] = {-1e5, 3e5, 6e5}, vb[3] = {V[0], V[1] + 2.0, V[2] - 1.0};
        if (periodic) xb[0] = wrap(xb[0], lo[0], L[0]);
        MUST_INDEX(sand_sim_add_grain(s, xa, V, wa, r));
        MUST_INDEX(sand_sim_add_grain(s, xb, vb, wb, r));
    }
    MUST(sand_sim_prepare(s));
    MUST(sand_sim_run(s, 2 * L[0] / V[0]));   /* twice across x, once across y */
    out->nc = sand_sim_contact_count(s);
    if (out->nc) out->c = *sand_sim_contact(s, 0);
    if (out->nc) memcpy(out->sw, s->c[0].sw, sizeof out->sw);
    for (size_t i = 0; i < sand_sim_grain_count(s); i++) out->g[i] = *sand_sim_grain(s, i);
    sand_sim_counts(s, &out->counts);
    sand_sim_free(s);
}

static double vdiff(const double a[3], const double b[3])
{
    return fmax(fabs(a[0] - b[0]), fmax(fabs(a[1] - b[1]), fabs(a[2] - b[2])));
}

static unsigned long long slips_of(const sand_counts *c)
{
    unsigned long long n = 0;
    for (int k = 0; k < SAND_NCHANNELS; k++) n += c->events[k];
    return n;
}

static void spring_test(int plane)
{
    pair_out per, free_;
    spring_run(1, plane, &per);
    spring_run(0, plane, &free_);
    const char *what = plane ? "a grain rolling on a plane" : "a contact";
    unsigned long long slips = slips_of(&per.counts);
    tap_ok(per.nc == 1 && free_.nc == 1 && per.counts.made == 0 && per.counts.broken == 0 &&
           per.counts.neighbor_builds > 2,
           "%s carried across the boundary stays the one contact (%llu rebuilds, %llu slips)", what,
           (unsigned long long)per.counts.neighbor_builds, slips);
    /* the springs' state: pointers (unit vectors), twist angle, sliding
     * and rolling displacements; the grains' velocities and spins */
    double dn = fmax(vdiff(per.c.n1, free_.c.n1), vdiff(per.c.n2, free_.c.n2));
    double dxi = vdiff(per.c.xi, free_.c.xi) / r, dz = vdiff(per.c.zeta, free_.c.zeta) / r;
    double dphi = fabs(per.c.phi - free_.c.phi), ddelta = fabs(per.c.delta - free_.c.delta) / r;
    double dv = 0, dw = 0;
    for (int i = 0; i < (plane ? 1 : 2); i++) {
        dv = fmax(dv, vdiff(per.g[i].v, free_.g[i].v) / 250.0);
        dw = fmax(dw, vdiff(per.g[i].w, free_.g[i].w) / 2e6);
    }
    double dsw = plane ? fmax(fabs(image(per.sw[0] - free_.sw[0], 12 * r)), fabs(image(per.sw[1] - free_.sw[1], 10 * r))) / r : 0;
    tap_diag("%s: n1, n2 %.2g; xi %.2g r, zeta %.2g r, phi %.2g, delta %.2g r; v %.2g, w %.2g (relative); "
             "plane point %.2g r; slips %llu vs %llu", what, dn, dxi, dz, dphi, ddelta, dv, dw, dsw, slips,
             (unsigned long long)slips_of(&free_.counts));
    /* 1e-9: the round-off of the translation (1e-16 of the box) grown over
     * the run's ~1e4 steps through the slips, far below any spring's
     * limit (the rolling limit xi_crit is 1e-3 r) */
    double worst = fmax(fmax(fmax(dn, dxi), fmax(dz, dphi)), fmax(fmax(ddelta, dv), fmax(dw, dsw)));
    tap_ok(worst < 1e-9, "%s: its springs and the grains' motion continue as without the boundary (%.2g)", what,
           worst);
}

/* ------------------------------------------------------------------ */
/* The neighbour search finds the pairs a direct minimum-image search
 * finds.                                                               */


/* Pairs (user indices, i < j) within r_i + r_j + skin by the minimum
 * image, over all pairs; and those of the engine's lists. */
static int pair_cmp(const void *a, const void *b)
{
    const size_t *x = a, *y = b;
    if (x[0] != y[0]) return x[0] < y[0] ? -1 : 1;
    return (x[1] > y[1]) - (x[1] < y[1]);
}

static int search_matches(const sand_sim *s, size_t *n_pairs, size_t *n_across)
{
    size_t n = s->n, m = 0, cap = 16;
    size_t (*direct)[2] = malloc(cap * sizeof *direct);
    *n_across = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++) {
            const sand_grain *a = &s->g[i], *b = &s->g[j];
            double dd = 0, raw = 0;
            for (int k = 0; k < 3; k++) {
                double d = b->x[k] - a->x[k], e = s->periodic >> k & 1 ? image(d, s->box_L[k]) : d;
                dd += e * e;
                raw += d * d;
            }
            double cut = a->r + b->r + s->skin;
            if (dd > cut * cut) continue;
            if (raw > cut * cut) (*n_across)++;
            if (m == cap) direct = realloc(direct, (cap *= 2) * sizeof *direct);
            size_t u = s->id[i], w = s->id[j];
            direct[m][0] = u < w ? u : w;
            direct[m][1] = u < w ? w : u;
            m++;
        }
    size_t (*listed)[2] = malloc((s->nb_n + 1) * sizeof *listed);
    for (size_t i = 0; i < n; i++)
        for (size_t e = s->nb_start[i]; e < s->nb_start[i + 1]; e++) {
            size_t u = s->id[i], w = s->id[s->nb_j[e]];
            listed[e][0] = u < w ? u : w;
            listed[e][1] = u < w ? w : u;
        }
    qsort(direct, m, sizeof *direct, pair_cmp);
    qsort(listed, s->nb_n, sizeof *listed, pair_cmp);
    int same = m == s->nb_n && (m == 0 || memcmp(direct, listed, m * sizeof *direct) == 0);
    *n_pairs = m;
    free(direct);
    free(listed);
    return same;
}

static void search_test(unsigned axes, int big)
{
    /* a random packing grown grain by grain: each new grain at a surface
     * gap uniform in [0, skin) from a random earlier one (many pairs in
     * reach, some across every boundary), none overlapping; a few grains
     * 3 r (searched apart from the cells) when big */
    double L[3] = {26 * r, 22 * r, 30 * r}, lo[3] = {-5 * r, 3 * r, -11 * r};
    enum { N = 700 };
    static double x[N][3], rad[N];
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    MUST(sand_sim_set_periodic(s, axes, L, lo));
    double skin = 0.1 * r;   /* at least the engine's skin (a tenth of the radius, or 4 delta_c) */
    size_t n = 0;
    for (int tries = 0; n < N && tries < 100 * N; tries++) {
        double ri = big && n % 150 == 7 ? 3 * r : r, xi[3];
        if (n == 0 || urand() < 0.1) {
            for (int k = 0; k < 3; k++) xi[k] = lo[k] + urand() * L[k];
        } else {
            size_t q = (size_t)(urand() * (double)n);
            double u[3], uu;
            do {
                for (int k = 0; k < 3; k++) u[k] = 2 * urand() - 1;
                uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
            } while (uu > 1 || uu < 1e-6);
            double dist = rad[q] + ri + urand() * skin;
            for (int k = 0; k < 3; k++) xi[k] = wrap(x[q][k] + dist * u[k] / sqrt(uu), lo[k], L[k]);
        }
        int ok = 1;
        for (size_t j = 0; j < n && ok; j++) {
            double dd = 0;
            for (int k = 0; k < 3; k++) {
                double d = image(xi[k] - x[j][k], L[k]);   /* images on every axis: none overlap in any mask */
                dd += d * d;
            }
            ok = dd > (ri + rad[j] + 1e-3 * r) * (ri + rad[j] + 1e-3 * r);
        }
        if (!ok) continue;
        memcpy(x[n], xi, sizeof xi);
        rad[n++] = ri;
    }
    for (size_t i = 0; i < n; i++) {
        /* up to 1 m/s: past the skin in ~100 steps, slow impacts */
        double v[3] = {200 * (urand() - 0.5), 200 * (urand() - 0.5), 200 * (urand() - 0.5)};
        MUST_INDEX(sand_sim_add_grain(s, x[i], v, NULL, rad[i]));
    }
    MUST(sand_sim_set_channels(s, SAND_CH_NORMAL));
    MUST(sand_sim_prepare(s));
    size_t np, nx;
    int same = search_matches(s, &np, &nx);
    char what[64];
    snprintf(what, sizeof what, "axes %s%s%s%s", axes & 1 ? "x" : "", axes & 2 ? "y" : "", axes & 4 ? "z" : "",
             big ? ", big grains" : "");
    tap_ok(same && nx > 0, "%s: %zu grains, the lists hold the %zu pairs in reach (%zu across a boundary) "
           "of a direct minimum-image search", what, n, np, nx);
    /* on, through rebuilds that put grains back into the box */
    uint64_t b0 = s->counts.neighbor_builds;
    int rc = 0;
    for (int k = 0; k < 4000 && !rc && s->counts.neighbor_builds < b0 + 3; k++) rc = sand_sim_step(s);
    uint64_t b1 = s->counts.neighbor_builds;
    while (!rc && s->counts.neighbor_builds == b1) rc = sand_sim_step(s);
    same = !rc && search_matches(s, &np, &nx);
    tap_ok(same, "%s: after %llu rebuilds, still the direct search's %zu pairs (%s)", what,
           (unsigned long long)(s->counts.neighbor_builds - b0), np, rc ? sand_errmsg() : "ok");
    sand_sim_free(s);
}

/* ------------------------------------------------------------------ */
/* A periodic crystal: threads, momentum, checkpoint-free bit identity. */

static void crystal_run(int threads, double (*x)[3], size_t *n, double *dP)
{
    sand_sim *s = box_crystal(&silica, r, 200, threads, 0);
    size_t nc0 = sand_sim_contact_count(s);
    double P0[3], P[3], sc;
    momentum(s, P0, &sc);
    for (int k = 0; k < 300; k++) MUST(sand_sim_step(s));
    momentum(s, P, NULL);
    *dP = fmax(fabs(P[0] - P0[0]), fmax(fabs(P[1] - P0[1]), fabs(P[2] - P0[2]))) / sc;
    *n = sand_sim_grain_count(s);
    for (size_t i = 0; i < *n; i++) memcpy(x[i], sand_sim_grain(s, i)->x, sizeof x[i]);
    if (threads == 1)
        tap_ok(nc0 == 6 * *n, "a periodic fcc crystal of %zu grains: 12 contacts per grain, %zu in all", *n, nc0);
    sand_sim_free(s);
}

static void crystal_test(void)
{
    static double x1[576][3], x2[576][3];
    size_t n;
    double dP1, dP2;
    crystal_run(1, x1, &n, &dP1);
    crystal_run(2, x2, &n, &dP2);
    tap_ok(memcmp(x1, x2, n * sizeof *x1) == 0, "the crystal's positions are bit for bit the same on 1 and 2 threads");
    tap_ok(dP1 < 1e-12, "... its momentum conserved to round-off (%.2g of sum m|v|)", dP1);
}

/* ------------------------------------------------------------------ */
/* A checkpoint mid-collision, grains wrapping before and after it.     */

static void checkpoint_test(void)
{
    const char *tmp = "test-periodic.ckpt.tmp", *path = "test-periodic.ckpt";
    sand_sim *a = collide_sim(1, collide_L, collide_lo);
    MUST(sand_sim_run(a, 1.5e-6));
    sand_ckpt k;
    MUST(sand_ckpt_create(&k, tmp, "periodic"));
    int rc = sand_sim_state_io(a, &k);
    if (rc) sand_ckpt_close(&k);
    else rc = sand_ckpt_finish(&k, path);
    MUST(rc);
    uint64_t builds = a->counts.neighbor_builds;
    MUST(sand_sim_run(a, 3e-6));
    sand_sim *b = collide_sim(1, collide_L, collide_lo);
    MUST(sand_ckpt_load(&k, path, "periodic"));
    rc = sand_sim_state_io(b, &k);
    sand_ckpt_close(&k);
    MUST(rc);
    MUST(sand_sim_run(b, 3e-6));
    int same = a->n == b->n && a->nc == b->nc && a->t == b->t && memcmp(a->g, b->g, a->n * sizeof *a->g) == 0;
    for (size_t q = 0; same && q < a->nc; q++)   /* the contacts but their pair constants' pointer */
        same = memcmp(&a->c[q].pub, &b->c[q].pub, sizeof a->c[q].pub) == 0 &&
               memcmp(a->c[q].sw, b->c[q].sw, sizeof a->c[q].sw) == 0 && a->c[q].phi_prev == b->c[q].phi_prev;
    tap_ok(same,
           "restored from a checkpoint mid-collision (%llu rebuilds after it), the run goes on bit for bit",
           (unsigned long long)(a->counts.neighbor_builds - builds));
    /* another box: refused by name (its origin: the lengths are state,
     * a shrinking box's, sand_sim_set_strain_rate) */
    double lo2[3] = {collide_lo[0] - 0.1 * r, collide_lo[1], 0};
    sand_sim *c = collide_sim(1, collide_L, lo2);
    MUST(sand_ckpt_load(&k, path, "periodic"));
    rc = sand_sim_state_io(c, &k);
    sand_ckpt_close(&k);
    tap_ok(rc && strstr(sand_errmsg(), "periodic box's origin"), "a checkpoint of another box is refused (%s)",
           rc ? sand_errmsg() : "accepted");
    sand_sim_free(a);
    sand_sim_free(b);
    sand_sim_free(c);
    remove(path);
}

/* ------------------------------------------------------------------ */
/* Refusals: one line naming what is wrong.                             */

static void refuse(const char *what, const char *needle, unsigned axes, const double L[3], int wall)
{
    double lo[3] = {0, 0, 0};
    sand_sim *s = MUST_PTR(sand_sim_alloc(&silica));
    int rc = sand_sim_set_periodic(s, axes, L, lo);
    if (!rc) {
        MUST_INDEX(sand_sim_add_grain(s, (double[3]){5 * r, 5 * r, 5 * r}, NULL, NULL, r));
        if (wall == 1) MUST_INDEX(sand_sim_add_plane(s, (double[3]){0, 0, 0}, (double[3]){1, 0, 0}, NULL));
        if (wall == 2) MUST_INDEX(sand_sim_add_wall(s, (double[3]){5 * r, 5 * r, 9 * r}, NULL, r));
        if (wall == 3) MUST_INDEX(sand_sim_add_plane(s, (double[3]){0, 0, 0}, (double[3]){0, 0, 1}, NULL));
        rc = sand_sim_prepare(s);
    }
    const char *msg = rc ? sand_errmsg() : "";
    tap_ok((wall == 3) == (rc == 0) && strstr(msg, needle) && !strchr(msg, '\n'), "%s: %s", what,
           rc ? msg : "accepted");
    sand_sim_free(s);
}

/* ------------------------------------------------------------------ */
/* The scene fields: the box reaches the engine; bad boxes are refused
 * naming the field.                                                    */

static void scene_test(void)
{
    const char *box[] = {"box.periodic=[\"x\", \"z\"]", "box.length_x=8e-3", "box.length_z=1e-3",
                         "box.origin_x=-1e-4", "box.origin_z=-5e-4"};
    sand_scene sc;
    sand_sim *s = NULL;
    double L[3], lo[3];
    int rc = sand_scene_open(&sc, "chain50", box, 5);
    if (!rc) rc = sand_scene_build(&sc, &s);
    unsigned axes = s ? sand_sim_periodic(s, L, lo) : 0;
    tap_ok(!rc && axes == 5 && L[0] == 8e-3 && L[1] == 0 && L[2] == 1e-3 && lo[0] == -1e-4 && lo[2] == -5e-4,
           "chain50 with box.periodic = [\"x\", \"z\"]: the engine's box is the scene's (%s)",
           rc ? sand_errmsg() : "ok");
    sand_sim_free(s);
    static const struct { const char *scene, *sets[3], *field; } bad[] = {
        {"chain50", {"box.periodic=[\"x\"]"}, "field 'box.periodic': x is periodic: expected box.length_x"},
        {"chain50", {"box.length_y=1e-3"}, "field 'box.length_y': expected it only on a periodic axis"},
        {"chain50", {"box.periodic=[\"x\"]", "box.length_x=1e-3"}, "field 'box.origin_x': grain 9 at x"},
        {"cake-compress", {"box.periodic=[\"y\"]", "box.length_y=1e-3"}, "field 'walls[0].radius'"},
        {"cake-compress-plane", {"box.periodic=[\"z\"]", "box.length_z=1e-3"}, "field 'walls[0].at'"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++)
        box_scene_refused(bad[k].scene, bad[k].sets, bad[k].sets[1] ? 2 : 1, bad[k].field);
}

int main(void)
{
    tap_plan(41);
    MUST(sand_material_preset("silica", &silica));
    chain_test();
    collide_test();
    reenter_test();
    spring_test(0);
    spring_test(1);
    search_test(7, 0);
    search_test(5, 1);
    search_test(2, 0);
    crystal_test();
    checkpoint_test();
    scene_test();
    double L10[3] = {10 * r, 10 * r, 10 * r}, Lshort[3] = {10 * r, 3 * r, 10 * r}, L4[3] = {4.9 * r, 10 * r, 10 * r};
    refuse("a box shorter than twice the cutoff", "y length", 7, Lshort, 0);
    refuse("a grain outside the box", "outside the box on x", 1, L4, 0);
    refuse("a plane facing along a periodic axis", "faces along the periodic axis x", 1, L10, 1);
    refuse("a wall sphere in a periodic box", "is a sphere", 4, L10, 2);
    refuse("a plane along the periodic axes (a floor)", "", 3, L10, 3);
    refuse("axes beyond x, y, z", "axes must be bits", 8, L10, 0);
    return tap_done();
}
