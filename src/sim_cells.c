/* sim_cells.c — neighbour search: cells as wide as the grains' cutoff,
 * kept in a hash table of the occupied ones (memory and work O(n) however
 * large and empty the box), build a Verlet neighbour list (pairs within
 * r_i + r_j + skin), rebuilt only when some grain or wall has moved more
 * than skin/2 since. The few grains much larger than the rest (a 100 um
 * wall grain beside 0.6 um ones) would make every cell as wide as them:
 * they are left out of the cells and tested against every grain. Walls
 * are huge: each keeps its own list of nearby grains, by a direct scan. */
#include "config.h"
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "sim_internal.h"
#include "util_grow.h"

/* A neighbour list's two parallel arrays (partner index, contact index)
 * share one capacity. */
static int list_grow(size_t **idx, long **con, size_t *cap, size_t need)
{
    void **const p[2] = {(void **)idx, (void **)con};
    const size_t size[2] = {sizeof **idx, sizeof **con};
    return sand_grow_arrays(cap, need, 2, p, size);
}

/* Spread the low 21 bits of x to every third bit (Morton interleave). */
static inline uint64_t spread3(uint64_t x)
{
    x &= 0x1fffffULL;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
}

/* The cells: a cube of width h, numbered from lo along each axis up to
 * CELL_MAX (a point farther away shares the last cell: correct, only
 * slower, beyond 2^21 cells, 2.7 m for 0.6 um grains; and any finite
 * position is safe: the quotient is converted only below CELL_MAX). A
 * cell's key is its Morton code, which also orders the grains. */
#define CELL_MAX ((uint64_t)0x1fffff)
static inline uint64_t cell_coord(double x, double lo, double h, uint64_t top)
{
    double u = (x - lo) / h;
    return u < (double)top ? (uint64_t)u : top;
}

/* The grid: each axis' lower end, cell width and last cell. A periodic
 * axis has a whole number of cells across the box, the last one `top`
 * (a point at the box's upper end by round-off shares it). */
typedef struct cell_grid { double lo[3], h[3]; uint64_t top[3]; } cell_grid;

static inline uint64_t cell_key(const uint64_t c3[3])
{
    return spread3(c3[0]) | spread3(c3[1]) << 1 | spread3(c3[2]) << 2;
}

static inline void cell_of_point(const double x[3], const cell_grid *cg, uint64_t c3[3])
{
    for (int k = 0; k < 3; k++) c3[k] = cell_coord(x[k], cg->lo[k], cg->h[k], cg->top[k]);
}

/* The bucket of a cell in a table of 2^bits (Fibonacci hashing). */
static inline size_t cell_bucket(uint64_t key, int bits)
{
    return (size_t)((key * 0x9e3779b97f4a7c15ULL) >> (64 - bits));
}

/* (key, index) pairs, sorted by key then index: a deterministic order. */
static int key_cmp(const void *a, const void *b)
{
    const uint64_t *x = a, *y = b;
    if (x[0] != y[0]) return x[0] < y[0] ? -1 : 1;
    return (x[1] > y[1]) - (x[1] < y[1]);
}

/* Spatial order: sort the grains along the Morton (Z-order) curve of the
 * cells of width h, and the contacts by their first grain, so that the
 * force loop walks memory almost in sequence (25-30 % at 20,000 grains).
 * Only internal arrays move: the user's indices stay (sim->id, slot), and
 * contacts keep their orientation. Called before the lists are built. */
static int grains_reorder(sand_sim *sim, const cell_grid *cg)
{
    size_t n = sim->n, nc = sim->nc;
    size_t need = n > nc ? n : nc;
    if (need > sim->sort_cap) {
        size_t cap = 64;
        while (cap < need) cap *= 2;
        uint64_t *k = realloc(sim->sort_key, 2 * cap * sizeof *k);
        if (k) sim->sort_key = k;
        size_t bytes = cap * (sizeof(sand_grain) > sizeof(sim_contact) ? sizeof(sand_grain) : sizeof(sim_contact));
        void *g = k ? realloc(sim->sort_g, bytes) : NULL;
        if (g) sim->sort_g = g;
        if (!k || !g) return sand_error(SAND_ENOMEM, "out of memory (spatial sort)");
        sim->sort_cap = cap;
    }
    uint64_t *key = sim->sort_key;
    int sorted = 1;
    for (size_t i = 0; i < n; i++) {
        uint64_t c3[3];
        cell_of_point(sim->g[i].x, cg, c3);
        key[2 * i] = cell_key(c3);
        key[2 * i + 1] = i;
        if (i > 0 && key[2 * i] < key[2 * i - 2]) sorted = 0;
    }
    if (!sorted) {
        qsort(key, n, 2 * sizeof *key, key_cmp);
        /* key[2k + 1]: the old index of new grain k. Move the grains, their
         * loads and user indices; key[2 old] becomes the new index. */
        sand_grain *tg = sim->sort_g;
        for (size_t k = 0; k < n; k++) tg[k] = sim->g[key[2 * k + 1]];
        memcpy(sim->g, tg, n * sizeof *tg);
        if (sim->load) {
            double (*tl)[6] = sim->sort_g;
            for (size_t k = 0; k < n; k++) memcpy(tl[k], sim->load[key[2 * k + 1]], sizeof tl[k]);
            memcpy(sim->load, tl, n * sizeof *tl);
        }
        size_t *tid = sim->sort_g;
        for (size_t k = 0; k < n; k++) tid[k] = sim->id[key[2 * k + 1]];
        memcpy(sim->id, tid, n * sizeof *tid);
        for (size_t k = 0; k < n; k++) sim->slot[sim->id[k]] = k;
        for (size_t k = 0; k < sim->nc; k++) {
            sim_contact *c = &sim->c[k];
            c->i = sim->slot[c->pub.i];
            if (!c->pub.j_is_wall) c->j = sim->slot[c->pub.j];
        }
    }
    /* Contacts in the order of their first grain (walls after grains). */
    int csorted = 1;
    for (size_t k = 0; k < nc; k++) {
        const sim_contact *c = &sim->c[k];
        size_t a = c->i, b = c->j;
        if (!c->pub.j_is_wall && b < a) { a = c->j; b = c->i; }
        key[2 * k] = c->pub.j_is_wall ? ((uint64_t)1 << 63) | a : ((uint64_t)a << 24) | (b & 0xffffff);
        key[2 * k + 1] = k;
        if (k > 0 && key[2 * k] < key[2 * k - 2]) csorted = 0;
    }
    if (!csorted) {
        qsort(key, nc, 2 * sizeof *key, key_cmp);
        sim_contact *tc = sim->sort_g;
        for (size_t k = 0; k < nc; k++) tc[k] = sim->c[key[2 * k + 1]];
        memcpy(sim->c, tc, nc * sizeof *tc);
    }
    sim->gc_valid = 0;   /* the contacts' grains, or order, changed */
    return SAND_OK;
}

/* Re-attach each live contact to its entry in the new lists. */
static void contacts_reattach(sand_sim *sim)
{
    for (size_t k = 0; k < sim->nc; k++) {
        sim_contact *c = &sim->c[k];
        size_t i = c->i, j = c->j;
        if (!c->pub.j_is_wall && j < i) { j = c->i; i = c->j; }  /* listed under the lower */
        c->nb = -1;
        if (c->pub.j_is_wall) {
            /* wnb_i is sorted within a wall: bisect. */
            size_t lo = sim->wnb_start[j], hi = sim->wnb_start[j + 1];
            while (lo < hi) {
                size_t mid = lo + (hi - lo) / 2;
                if (sim->wnb_i[mid] < i) lo = mid + 1; else hi = mid;
            }
            if (lo < sim->wnb_start[j + 1] && sim->wnb_i[lo] == i) {
                c->nb = (long)lo;
                sim->wnb_c[lo] = (long)k;
            }
        } else {
            for (size_t e = sim->nb_start[i]; e < sim->nb_start[i + 1]; e++)
                if (sim->nb_j[e] == j) {
                    c->nb = (long)e;
                    sim->nb_c[e] = (long)k;
                    break;
                }
        }
    }
}

/* At the first build (prepare), grains that overlap are checked as they
 * are found: coincident grains are refused at the first pair, before a
 * list of all pairs could fill the memory. */
static int initial_overlap(const sand_sim *sim, size_t i, size_t j, int wall, double delta)
{
    if (!(delta >= 0)) return SAND_OK;
    int ti = sim->g[i].type;
    const sim_pairc *pc = wall ? &sim->pgw[j * (size_t)sim->ntypes + ti]
                               : &sim->pgg[(size_t)ti * sim->ntypes + sim->g[j].type];
    return sand_impact_initial(sim, pc, i, j, wall, delta);
}

/* Periodic axes: each grain back into the box [lo, lo + L) at every
 * build (as LAMMPS remaps atoms only when it rebuilds its lists): between
 * builds a grain lies at most skin/2 outside, the displacement since the
 * build, which decides the next one, never jumps by a box length, and the
 * contacts, on the minimum image, do not see the jump. A contact with a
 * plane (lying along the periodic axes) moves its point sw fixed in the
 * plane with its grain. */
static void periodic_wrap(sand_sim *sim)
{
    for (int k = 0; k < 3; k++) {
        if (!(sim->periodic >> k & 1)) continue;
        double lo = sim->box_lo[k], L = sim->box_L[k];
        for (size_t q = 0; q < sim->nc; q++) {
            sim_contact *c = &sim->c[q];
            double x = sim->g[c->i].x[k];
            if (sim_plane_of(sim, c) && !(x >= lo && x < lo + L)) c->sw[k] -= L * floor((x - lo) / L);
        }
        for (size_t i = 0; i < sim->n; i++) {
            double *x = &sim->g[i].x[k];
            if (!(*x >= lo && *x < lo + L)) *x -= L * floor((*x - lo) / L);
        }
    }
}

int sand_cells_build(sand_sim *sim)
{
    sand_contacts_turn(sim);   /* the drift's, by the grains' present order */
    size_t n = sim->n;
    int rc;
    sim->counts.neighbor_builds++;
    if (sim->periodic) periodic_wrap(sim);
    double rmax = 0, lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (size_t i = 0; i < n; i++) {
        const sand_grain *g = &sim->g[i];
        if (g->r > rmax) rmax = g->r;
        for (int k = 0; k < 3; k++) {
            if (g->x[k] < lo[k]) lo[k] = g->x[k];
            if (g->x[k] > hi[k]) hi[k] = g->x[k];
        }
    }
    for (int k = 0; k < 3; k++)
        if (!isfinite(lo[k]) || !isfinite(hi[k])) {
            if (n == 0) { lo[k] = hi[k] = 0; continue; }
            char fix[96];
            return sand_error(SAND_EUNSTABLE,
                              "a grain position is not finite at step %llu (t = %g s): %s or lower the impact speed",
                              (unsigned long long)sim->step, sim->t, sand_step_advice(sim, fix, sizeof fix));
        }
    /* The grains too big for the cells: of the largest radii, those more
     * than twice the smallest, as long as they are at most BIG_MAX grains
     * (each is tested against every grain: BIG_MAX n tests at most). The
     * cells are as wide as the largest cutoff of the others. */
    enum { BIG_MAX = 64 };
    size_t count[SAND_MAX_TYPES] = {0};
    double rmin = INFINITY;
    for (size_t i = 0; i < n; i++) count[sim->g[i].type]++;
    for (int t = 0; t < sim->ntypes; t++)
        if (count[t]) rmin = fmin(rmin, sim->type_r[t]);
    double r_cells = rmax;   /* the largest radius in the cells */
    for (size_t nbig = 0;;) {
        int tmax = -1;       /* the largest radius still in the cells */
        for (int t = 0; t < sim->ntypes; t++)
            if (count[t] && sim->type_r[t] <= r_cells && (tmax < 0 || sim->type_r[t] > sim->type_r[tmax])) tmax = t;
        if (tmax < 0 || !(sim->type_r[tmax] > 2.0 * rmin) || nbig + count[tmax] > BIG_MAX) break;
        nbig += count[tmax];
        double next = 0;     /* the next radius below */
        for (int t = 0; t < sim->ntypes; t++)
            if (count[t] && sim->type_r[t] < sim->type_r[tmax]) next = fmax(next, sim->type_r[t]);
        r_cells = next;
    }
    if (sim->box_rate > 0)   /* the shrinking box: still twice the longest cutoff (as prepare checked) */
        for (int k = 0; k < 3; k++)
            if (sim->periodic >> k & 1 && !(sim->box_L[k] >= 2.0 * (2.0 * rmax + sim->skin)))
                return sand_error(SAND_EINVAL, "shrinking box: at t = %g s the %c length %g cm is below twice the "
                                  "longest cutoff, 2 (2 r_max + skin) = %g cm: end the run earlier (t_end), or "
                                  "start from a larger box with more grains", sim->t, "xyz"[k], sim->box_L[k],
                                  2.0 * (2.0 * rmax + sim->skin));
    memcpy(sim->box_L_built, sim->box_L, sizeof sim->box_L);
    double h = 2.0 * r_cells + sim->skin;
    cell_grid cg;
    for (int k = 0; k < 3; k++) {
        cg.lo[k] = lo[k];
        cg.h[k] = h;
        cg.top[k] = CELL_MAX;
        if (sim->periodic >> k & 1) {
            /* at least 2 cells: the box is at least twice the cutoff (prepare) */
            double m = fmin(floor(sim->box_L[k] / h), (double)CELL_MAX + 1);
            cg.lo[k] = sim->box_lo[k];
            cg.h[k] = sim->box_L[k] / m;
            cg.top[k] = (uint64_t)m - 1;
        }
    }
    if ((rc = grains_reorder(sim, &cg))) return rc;
    /* The occupied cells in a table of at least 2n buckets. */
    int bits = 6;
    while (bits < 62 && ((size_t)1 << bits) < 2 * n) bits++;
    size_t ncell = (size_t)1 << bits;
    sim->ncell = ncell;
    if ((rc = sand_grow((void **)&sim->cell_head, &sim->ncell_cap, ncell, sizeof(size_t)))) return rc;
    if ((rc = sand_grow((void **)&sim->cell_next, &sim->cell_next_cap, n + 1, sizeof(size_t)))) return rc;
    if ((rc = sand_grow((void **)&sim->cell_of, &sim->cell_of_cap, n + 1, sizeof(uint64_t)))) return rc;
    if ((rc = sand_grow((void **)&sim->big, &sim->big_cap, BIG_MAX + 1, sizeof(size_t)))) return rc;
    uint64_t *cell_of = sim->cell_of;
    const size_t NONE = (size_t)-1;
    for (size_t c = 0; c < ncell; c++) sim->cell_head[c] = NONE;
    sim->nbig = 0;
    for (size_t i = 0; i < n; i++)
        if (sim->g[i].r > r_cells) sim->big[sim->nbig++] = i;   /* in index order */
    for (size_t i = n; i-- > 0;) {
        if (sim->g[i].r > r_cells) continue;
        uint64_t c3[3];
        cell_of_point(sim->g[i].x, &cg, c3);
        cell_of[i] = cell_key(c3);
        size_t c = cell_bucket(cell_of[i], bits);
        sim->cell_next[i] = sim->cell_head[c];
        sim->cell_head[c] = i;
    }
    /* Pairs j > i within r_i + r_j + skin, grouped by i: from the cells
     * around i (a grain in the cells), then the big grains; a big grain
     * tests every grain after it. */
    size_t m = 0;
    uint64_t tests = 0;
#define PAIR_TEST(J)                                                                                     \
    do {                                                                                                 \
        const sand_grain *gj = &sim->g[J];                                                               \
        double d0 = gj->x[0] - gi->x[0], d1 = gj->x[1] - gi->x[1], d2 = gj->x[2] - gi->x[2];             \
        if (sim->periodic) {                                                                             \
            d0 = sim_image(sim, 0, d0); d1 = sim_image(sim, 1, d1); d2 = sim_image(sim, 2, d2);           \
        }                                                                                                \
        double cut = gi->r + gj->r + sim->skin, d2s = d0 * d0 + d1 * d1 + d2 * d2;                       \
        tests++;                                                                                         \
        if (d2s > cut * cut) break;                                                                      \
        if (!sim->prepared && (rc = initial_overlap(sim, i, J, 0, gi->r + gj->r - sqrt(d2s)))) return rc; \
        if ((rc = list_grow(&sim->nb_j, &sim->nb_c, &sim->nb_cap, m + 1))) return rc;                    \
        sim->nb_j[m] = J;                                                                                \
        sim->nb_c[m] = -1;                                                                               \
        m++;                                                                                             \
    } while (0)
    for (size_t i = 0; i < n; i++) {
        sim->nb_start[i] = m;
        const sand_grain *gi = &sim->g[i];
        if (gi->r > r_cells) {
            for (size_t j = i + 1; j < n; j++) PAIR_TEST(j);
            continue;
        }
        uint64_t c0[3];
        cell_of_point(gi->x, &cg, c0);
        /* The cells around along each axis, in the order -1, 0, +1: off
         * the grid left out; a periodic axis wraps, each cell once (two
         * cells across: -1 and +1 are the same one). */
        uint64_t around[3][3];
        int na[3];
        for (int k = 0; k < 3; k++) {
            na[k] = 0;
            for (int d = -1; d <= 1; d++) {
                uint64_t c = c0[k] + (uint64_t)(int64_t)d;
                if (sim->periodic >> k & 1) {
                    c = d < 0 && c0[k] == 0 ? cg.top[k] : c > cg.top[k] ? 0 : c;
                    if (d > 0 && na[k] == 2 && c == around[k][0]) continue;
                } else if (c > CELL_MAX)
                    continue;   /* off the grid */
                around[k][na[k]++] = c;
            }
        }
        for (int az = 0; az < na[2]; az++)
            for (int ay = 0; ay < na[1]; ay++)
                for (int ax = 0; ax < na[0]; ax++) {
                    uint64_t c3[3] = {around[0][ax], around[1][ay], around[2][az]};
                    uint64_t key = cell_key(c3);
                    for (size_t j = sim->cell_head[cell_bucket(key, bits)]; j != NONE; j = sim->cell_next[j]) {
                        if (j <= i || cell_of[j] != key) continue;   /* another cell in the bucket */
                        PAIR_TEST(j);
                    }
                }
        for (size_t b = 0; b < sim->nbig; b++)
            if (sim->big[b] > i) PAIR_TEST(sim->big[b]);
    }
#undef PAIR_TEST
    sim->cell_tests = tests;
    sim->nb_start[n] = m;
    sim->nb_n = m;
    /* Wall lists: grains within r_i + R_wall + skin (a plane: whose
     * centre lies within r_i + skin of it), in index order. Walls are
     * few: every grain is tested against each. */
    size_t mw = 0;
    for (size_t w = 0; w < sim->nw; w++) {
        sim->wnb_start[w] = mw;
        const sand_wall *wl = &sim->w[w];
        for (size_t i = 0; i < n; i++) {
            const sand_grain *gi = &sim->g[i];
            double d0 = wl->x[0] - gi->x[0], d1 = wl->x[1] - gi->x[1], d2 = wl->x[2] - gi->x[2];
            double delta;
            if (wl->is_plane) {
                double hp = -(d0 * wl->normal[0] + d1 * wl->normal[1] + d2 * wl->normal[2]);
                if (hp > gi->r + sim->skin) continue;
                delta = gi->r - hp;
            } else {
                double cut = gi->r + wl->r + sim->skin, d2s = d0 * d0 + d1 * d1 + d2 * d2;
                if (d2s > cut * cut) continue;
                delta = gi->r + wl->r - sqrt(d2s);
            }
            if (!sim->prepared && (rc = initial_overlap(sim, i, w, 1, delta))) return rc;
            if ((rc = list_grow(&sim->wnb_i, &sim->wnb_c, &sim->wnb_cap, mw + 1))) return rc;
            sim->wnb_i[mw] = i;
            sim->wnb_c[mw] = -1;
            mw++;
        }
    }
    sim->wnb_start[sim->nw] = mw;
    sim->wnb_n = mw;
    for (size_t i = 0; i < n; i++) memcpy(sim->x_built[i], sim->g[i].x, sizeof sim->x_built[i]);
    for (size_t w = 0; w < sim->nw; w++) memcpy(sim->xw_built[w], sim->w[w].x, sizeof sim->xw_built[w]);
    contacts_reattach(sim);
    char fix[96];
    for (size_t k = 0; k < sim->nc; k++)
        if (sim->c[k].nb < 0)
            return sand_error(SAND_EUNSTABLE, "contact %zu-%zu moved out of the neighbour list in one step "
                              "(t = %g s): %s", sim->c[k].pub.i, sim->c[k].pub.j, sim->t,
                              sand_step_advice(sim, fix, sizeof fix));
    if (sim->prepared) sand_open_collect(sim);   /* at prepare: once the contacts at t = 0 are made */
    return SAND_OK;
}

/* The square of grain i's displacement since the last build. */
static inline double moved2(const sand_sim *sim, size_t i)
{
    const double *x = sim->g[i].x, *b = sim->x_built[i];
    double d0 = x[0] - b[0], d1 = x[1] - b[1], d2 = x[2] - b[2];
    return d0 * d0 + d1 * d1 + d2 * d2;
}

int sand_cells_update(sand_sim *sim, double worst)
{
    /* Rebuild when the largest displacement since the build exceeds skin/2;
     * in a shrinking box, the displacement plus the box's change, since a
     * pair's image moves by the change (|m| <= 1 box lengths apart). */
    double lim = 0.25 * sim->skin * sim->skin;
    if (sim->box_rate > 0) {
        double dL = 0;
        for (int k = 0; k < 3; k++) dL = fmax(dL, fabs(sim->box_L_built[k] - sim->box_L[k]));
        if (!(dL < 0.5 * sim->skin)) return sand_cells_build(sim);
        lim = (0.5 * sim->skin - dL) * (0.5 * sim->skin - dL);
    }
    size_t n = sim->n;
    if (worst < 0) {
        /* SIM_FOR has no reduction: the same loop twice, a region only
         * when it has two threads (sim_internal.h) */
        worst = 0;
        if (sim_parallel(sim, n)) {
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(sim_threads(sim)) reduction(max : worst)
#endif
            for (size_t i = 0; i < n; i++) {
                double d = moved2(sim, i);
                if (d > worst) worst = d;   /* not fmax: a libm call here */
            }
        } else {
            for (size_t i = 0; i < n; i++) {
                double d = moved2(sim, i);
                if (d > worst) worst = d;
            }
        }
    }
    for (size_t w = 0; w < sim->nw; w++) {
        const double *x = sim->w[w].x, *b = sim->xw_built[w];
        double d0 = x[0] - b[0], d1 = x[1] - b[1], d2 = x[2] - b[2];
        double d = d0 * d0 + d1 * d1 + d2 * d2;
        if (d > worst) worst = d;
    }
    if (worst > lim || !(worst == worst)) return sand_cells_build(sim);
    return SAND_OK;
}
