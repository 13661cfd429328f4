/* sim_internal.h — the simulation's private state, shared by the engine's
 * files (sim*.c). Not installed.
 *
 * The engine's layers, each calling only those below it:
 *   sim_state.c    the state between steps, to and from a checkpoint
 *   sim.c          the API: grains, walls, settings, accessors
 *   sim_run.c      prepare (pair table, time step), step, run, events
 *   sim_energy.c   energy sums, series terms, the balance check
 *   sim_integrate.c  the integrators (a table), force evaluation
 *   sim_cells.c    neighbour search (cell list, Verlet lists)
 *   sim_contact.c  one contact's life: form, forces, break, fixes
 *   sim_impact.c   fast impacts the time step cannot resolve
 *   sim_channels.c the channel table; its rows: sim_normal.c,
 *                  sim_damping.c, sim_asperity.c, sim_springs.c
 *   sim_events.c   the step's event queue
 * below them the foundation (material.c, jkr.c, plastic.c, error.c) and
 * the utilities (util_grow.c, util_vec3.h). */
#ifndef SAND_SIM_INTERNAL_H
#define SAND_SIM_INTERNAL_H

#include <math.h>
#include "internal.h"
#include "sand.h"

#define SAND_MAX_TYPES 64  /* distinct grain radii in one simulation */
#define SIM_MAX_PARAMS 4   /* parameters of one channel */

/* Constants of one pair type (two grain radii, or a grain radius and a
 * wall), as the inner loop wants them. The channels' own constants are
 * set by their rows' `pair` functions. */
typedef struct sim_pairc {
    sand_pair p;       /* the foundation's constants (mu replaced for walls) */
    double mu;         /* reduced mass actually used (grain mass for a wall) */
    double U_touch;    /* normal: JKR potential at touch, U(a_touch) */
    double E_hyst;     /* normal: contact energy at break, V(a_break) */
    double c_damp;     /* damping: constant [g/s] (0: damping off) */
    double u2_fast;    /* squared relative normal speed at touch above which
                          the impact is not resolved (sim_impact.c; INFINITY: off) */
} sim_pairc;

/* One contact: the public view plus what the channels need. */
typedef struct sim_contact {
    sand_contact pub;    /* pub.i, pub.j: the user's indices */
    size_t i, j;         /* internal grain indices (j: wall index for walls) */
    const sim_pairc *pc;
    long nb;          /* index of its neighbour-list entry */
    double delta_prev;/* overlap at the previous evaluation */
    double fn[SAND_NCHANNELS]; /* each channel's normal force at the last evaluation [dyn] */
    double y;         /* normal: sqrt(a/a0) at the last evaluation (0: none yet) */
    double phi_prev;  /* twist: angle at the last evaluation (after any slip) */
    double sw[3];     /* roll, slide on a plane: its contact point fixed in the
                         plane, from its point x (the limit of r_j n2 of a sphere) */
} sim_contact;

/* What one contact's evaluation leaves for the step's serial pass
 * (sim_contact.c): the contacts are evaluated in parallel, each into its
 * own record, and their forces, losses and events are then taken in the
 * contacts' order, so that every sum is the same for any thread count. */
typedef struct sim_ceval {
    double f[3], ti[3], tj[3];   /* force on j (-f on i), torques on i, j */
    double n[3], delta;          /* a break: the normal and overlap it broke at */
    double loss[SAND_NCHANNELS]; /* this step's loss: the dissipative normal
                                    channels', the slipped springs' */
    double dE;                   /* exact step: the energy its fix adds ... */
    double sign;                 /* ... and the fix's direction */
} sim_ceval;

/* What the serial pass needs of a contact's evaluation (on two threads it
 * reads it only in chunks with a break, slip or exact step, and the
 * record, sim_ceval, only for such a contact); the damping loss goes to
 * sim->dl where the contact was evaluated. Kept apart: on two threads,
 * each cache line the pass reads of what the other core wrote costs that
 * core a transfer when it writes the line again (~200 ns core to core on
 * issue 12's machine); the pass reading the records took the speed-up at
 * 20,000 grains to none. */
typedef struct sim_cflag {
    double dloss;                /* the first dissipative normal channel's loss */
    unsigned slipped;            /* springs (bits) that slipped */
    unsigned char broken, exact;
    unsigned char fused;         /* evaluated by the fused evaluation (sim_contact.c) */
} sim_cflag;

/* The contacts' evaluation built twice, for the baseline and for AVX2,
 * the one the processor has chosen when the library loads (an ifunc):
 * the same operations, and no FMA (not enabled: a fused multiply-add
 * rounds once), so the same bits; on issue 12's machine 4-5 % of a step
 * faster (the three-operand forms copy fewer registers). */
#if defined(__x86_64__) && defined(__GNUC__) && defined(__gnu_linux__) && defined(__ELF__)
#define SIM_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SIM_CLONES
#endif
/* A kernel the clones take in whole (inlined into each: called from two,
 * the compiler no longer did so by itself, and the AVX2 clone then ran
 * the baseline's code for most of its work). */
#if defined(__GNUC__)
#define SIM_INLINE static inline __attribute__((always_inline))
#else
#define SIM_INLINE static inline
#endif

/* The roots are found SAND_ROOT_LANES contacts at a time (sim_normal.c),
 * in the scalar lanes (any build), SSE2's or, chosen at run time, AVX2's. */
#define SAND_ROOT_LANES 8
enum { SAND_LANES_SCALAR, SAND_LANES_SSE2, SAND_LANES_AVX2 };

/* A contact's geometry at this step's evaluation, and the JKR root y of
 * PD08 eq. 15 there (0: left to the normal channel). Found for each block
 * of SAND_ROOT_LANES contacts before the block is evaluated
 * (sim_contact.c): the Newton steps of several contacts side by side
 * overlap their divisions, for which one contact's chain of steps waits
 * (23 % of the paper-size cake). */
typedef struct sim_pre {
    double n[3], delta, L;   /* pair_geometry's unit normal, overlap, distance */
    double y;                /* sqrt(a/a0) at delta, as the normal channel finds it */
} sim_pre;

/* A velocity change to apply after the step (event energy corrections). */
typedef struct sim_fix {
    size_t i, j;
    int j_is_wall;
    double n[3];
    double mu;
    double dE;        /* kinetic energy of relative normal motion to add */
    double sign;      /* +1 separating, -1 approaching (direction of u) */
    unsigned lossy;   /* channels (bits) with a loss to remove first ... */
    double loss[SAND_NCHANNELS]; /* ... of this energy each (asperity) */
} sim_fix;

typedef struct sim_observer {
    unsigned mask;
    sand_observer_fn fn;
    void *ctx;
    double interval;  /* samplers: > 0 */
    double next;      /* next sample time */
} sim_observer;

/* An integrator (a row of sim_integrate.c's table): what the other layers
 * know of it. */
typedef struct sim_spp_error { double spp, err; } sim_spp_error;
typedef struct sim_integrator_rule {
    const char *name;        /* "velocity Verlet" */
    double w_old, w_new;     /* weights of the old and the new force in the
                                work it does over one drift */
    int exact_steps;         /* a step's kinetic change is that weighted work,
                                so the exact work may replace it for one step */
    double spp_min;          /* SAND_STEPS_PER_PERIOD_MIN_* */
    double impact_steps_min; /* SAND_IMPACT_STEPS_MIN_* */
    const sim_spp_error *err;     /* measured error per steps per period of the normal
                                     mode (the stick/bounce threshold) ... */
    const sim_spp_error *err_slip;/* ... and of a tangential mode (one slip's loss) */
    int (*step)(sand_sim *sim);
} sim_integrator_rule;

struct sand_sim {
    sand_material mat;
    /* grains: g, id, slot and load share the capacity cap */
    sand_grain *g;       /* internal order: spatial (Morton), sim_cells.c */
    size_t n, cap;
    size_t *id;          /* user index of internal grain k */
    size_t *slot;        /* internal index of user grain i */
    double (*load)[6];   /* external force + torque per grain, or NULL */
    /* walls */
    sand_wall *w;
    size_t nw, capw;
    /* radii types */
    double type_r[SAND_MAX_TYPES];
    double type_inv_m[SAND_MAX_TYPES], type_inv_I[SAND_MAX_TYPES]; /* set by prepare */
    int ntypes;
    sim_pairc *pgg;      /* [ntypes * ntypes] */
    sim_pairc *pgw;      /* [nw * ntypes] */
    /* settings */
    unsigned channels;
    double par[SAND_NCHANNELS][SIM_MAX_PARAMS]; /* the channels' parameters */
    sand_integrator integ;
    const sim_integrator_rule *rule; /* the integrator's rule (set by prepare) */
    double steps_per_period;
    double dt_set;
    int allow_coarse;    /* accept steps coarser than the integrator's floor */
    double energy_tol;
    uint64_t check_every;
    /* periodic box (sand_sim_set_periodic): the axes (bits 0-2), each
     * one's length and lower end; 0: none */
    unsigned periodic;
    double box_L[3], box_lo[3];
    /* the shrinking box (sand_sim_set_strain_rate): the rate [1/s], the
     * lengths at the last neighbour build, this step's strain L'/L - 1 per
     * axis, and the contact virial sum_c f_k d_k of the last evaluation */
    double box_rate, box_L_built[3], box_strain[3], virial[3];
    /* the channel table (sim_channels.c), and the enabled channels by what
     * they do (set by prepare) */
    const struct sim_channel *rows[SAND_NCHANNELS];
    int on_normal[SAND_NCHANNELS], n_normal;   /* a force along the normal ... */
    int on_cons[SAND_NCHANNELS], n_cons;       /* ... conservative (with a potential) */
    int on_dnorm[SAND_NCHANNELS], n_dnorm;     /* ... dissipative (without) */
    int on_spring[SAND_NCHANNELS], n_spring;   /* a spring with a limit */
    int on_pot[SAND_NCHANNELS], n_pot;         /* holding potential energy */
    unsigned state;      /* SIM_STATE_* the enabled channels need evolved */
    /* state */
    int prepared, stopped;
    double t, dt;
    double min_period;   /* period of the fastest enabled mode (sets dt) */
    sand_mode dt_mode;   /* ... and which mode it is */
    uint64_t step;
    sand_counts counts;
    /* contacts */
    sim_contact *c;
    size_t nc, capc;
    sim_ceval *ce;       /* [capce >= nc] each contact's last evaluation (scratch) */
    size_t capce;
    sim_cflag *cf;       /* [capcf >= nc] ... and what the serial pass reads of it */
    size_t capcf;
    /* The damping loss of the step, summed apart from the serial pass
     * (sim_contact.c): each contact's by its index when the evaluation
     * began (0 if it broke), summed in chunks of SIM_CHUNK contacts, the
     * chunks' sums in order; and whether a chunk has anything for the
     * serial pass. The same sums for any thread count. Scratch. */
    double *dl, *dl_chunk;
    unsigned char *chunk_ev;
    size_t capdl, capchunk, capchunk_ev;
    sim_pre *pre;        /* [npre]: each contact's geometry and root, while it is evaluated */
    size_t cappre, npre; /* npre: 0 outside the contacts' evaluation */
    unsigned char *scan; /* [n] grains with an open list entry now overlapping (scratch) */
    size_t capscan;
    /* Each grain's contacts in the contacts' order (CSR over grains: 2 k,
     * or 2 k + 1 where the grain is the contact's j), and the contacts
     * with a wall: the forces are gathered per grain in parallel, each
     * summed in the contacts' order. Rebuilt when the contacts changed
     * (gc_valid = 0: a contact made, broken or moved). Scratch. */
    size_t *gc_start, *gc_k, *wc_k;
    size_t gc_start_cap, gc_k_cap, wc_k_cap, nwc;
    int gc_valid;
    int kicked;          /* the last evaluation's gather took the grains' kick (sand_contacts_update) */
    int turn_pending;    /* the contacts' turn over the last drift is yet to be done
                            (sand_contacts_turn; sim->rot holds the grains' turns) */
    int lanes;           /* the JKR roots' lanes (SAND_LANES_*, sand_root_lanes_best) */
    int fused;           /* the common contacts by the fused evaluation (sim_contact.c) ... */
    uint64_t fused_evals;/* ... how many it took on the one-thread path (its test) */
    int threads;         /* threads asked for (sand_sim_set_threads; 0: OMP_NUM_THREADS, else 1) ... */
    int nthreads;        /* ... and used */
    /* neighbour list: CSR over grains, j > i; contact index or -1 */
    size_t *nb_start;    /* [n + 1] */
    size_t *nb_j;
    long *nb_c;
    size_t nb_n, nb_cap;
    /* the grain-pair entries open (no contact) at the build, and those
     * opened by breaks since, as (grain, entry): what the scan must test
     * (sim_contact.c); open_valid 0: test every grain's list */
    size_t (*open)[2];
    size_t nopen, open_cap;
    int open_valid;
    int scan_all;            /* test every list whatever (tests/test-scan-open.c) ... */
    uint64_t open_scans;     /* ... and the scans the open entries alone served */
    /* wall neighbour list: per wall, sorted grain indices */
    size_t *wnb_start;   /* [nw + 1] */
    size_t *wnb_i;
    long *wnb_c;
    size_t wnb_n, wnb_cap;
    double (*x_built)[3];   /* positions at the last build */
    /* spatial reordering scratch (sim_cells.c) */
    uint64_t *sort_key;     /* [2 n]: Morton key, old index */
    void *sort_g;           /* [n] grains, loads, indices or contacts */
    double (*rot)[9];       /* [n] each grain's turn over a drift (sim_integrate.c) */
    size_t sort_cap;
    double (*xw_built)[3];
    double skin;
    /* cells scratch: a hash table of the occupied cells (sim_cells.c) */
    size_t *cell_head, *cell_next;
    uint64_t *cell_of;      /* [n] each grain's cell (its Morton key) */
    size_t *big;            /* the few grains too big for the cells, searched apart */
    size_t ncell_cap, cell_next_cap, cell_of_cap, big_cap, nbig;
    size_t ncell;           /* buckets of the last build */
    uint64_t cell_tests;    /* pair distances tested by the last build */
    /* energy bookkeeping */
    sand_energy e;       /* dissipated, works accumulated; rest computed */
    double E0;           /* total at the start */
    int have_E0;
    /* fixes and events of the current step */
    sim_fix *fix;
    size_t nfix, capfix;
    sand_event *ev;
    size_t nev, capev;
    unsigned ev_mask;    /* union of observer masks */
    sim_observer *obs;
    size_t nobs, capobs;
};

/* The threads of the engine's loops over grains and contacts (OpenMP):
 * sand_sim_set_threads, else OMP_NUM_THREADS, else one (sim->nthreads,
 * resolved by sim.c: threads on a machine busy with other work wait for
 * each other at every loop's end, and ran 5 to 17 times slower than one
 * on the shared 2-core machine of issue 12, so more than one is asked
 * for). Each iteration writes only its own grain or contact, and every
 * sum over grains or contacts is taken afterwards in their order, so that
 * the results are bit for bit those of one thread. Loops shorter than
 * SIM_PARALLEL_MIN run on one (starting the threads costs more).
 *
 * SIM_FOR(sim, count, i, body) runs body for i = 0 .. count-1, in a
 * parallel region only when it will have more than one thread: a region
 * on one thread (an OpenMP if clause that is false, or num_threads(1))
 * still ends in libgomp's team barrier, whose futex wake is a system
 * call; at ~10 loops a step that was 26 % of the paper's 330-grain cake
 * under a virtualised kernel (issue 12's machine). SIM_FOR_SCHEDULE names the
 * OpenMP schedule (SIM_FOR: static); none changes a result, since each
 * iteration writes only its own grain or contact. SIM_FOR_WORK decides
 * by `work` items, for loops over blocks of them. */
#define SIM_PARALLEL_MIN 512
#ifdef _OPENMP
#include <omp.h>
static inline int sim_threads(const sand_sim *sim) { return sim->nthreads; }
static inline int sim_parallel(const sand_sim *sim, size_t count)
{
    return sim->nthreads > 1 && count >= SIM_PARALLEL_MIN;
}
#define SIM_PRAGMA(x) _Pragma(#x)
#define SIM_FOR_SCHEDULE(sim, count, i, sched, ...) SIM_FOR_WORK(sim, count, count, i, sched, __VA_ARGS__)
#define SIM_FOR_WORK(sim, work, count, i, sched, ...)                                 \
    do {                                                                              \
        size_t sim_for_n_ = (count);                                                  \
        if (sim_parallel((sim), (work))) {                                            \
            SIM_PRAGMA(omp parallel for schedule(sched) num_threads(sim_threads(sim))) \
            for (size_t i = 0; i < sim_for_n_; i++) __VA_ARGS__                       \
        } else {                                                                      \
            for (size_t i = 0; i < sim_for_n_; i++) __VA_ARGS__                       \
        }                                                                             \
    } while (0)
#define SIM_FOR(sim, count, i, ...) SIM_FOR_SCHEDULE(sim, count, i, static, __VA_ARGS__)
#else
static inline int sim_threads(const sand_sim *sim) { (void)sim; return 1; }
static inline int sim_parallel(const sand_sim *sim, size_t count) { (void)sim; (void)count; return 0; }
#define SIM_FOR(sim, count, i, ...) \
    do {                            \
        size_t sim_for_n_ = (count); \
        for (size_t i = 0; i < sim_for_n_; i++) __VA_ARGS__ \
    } while (0)
#define SIM_FOR_SCHEDULE(sim, count, i, sched, ...) SIM_FOR(sim, count, i, __VA_ARGS__)
#define SIM_FOR_WORK(sim, work, count, i, sched, ...) SIM_FOR(sim, count, i, __VA_ARGS__)
#endif

/* The kick of a grain by h: 1/m and 1/I of each grain type times h
 * (grains of one type share them), then v += a f, w += b t. */
static inline void sim_kick_factors(const sand_sim *sim, double h, double a_t[SAND_MAX_TYPES],
                                    double b_t[SAND_MAX_TYPES])
{
    for (int t = 0; t < sim->ntypes; t++) {
        a_t[t] = h * sim->type_inv_m[t];
        b_t[t] = h * sim->type_inv_I[t];
    }
}

static inline void sim_kick_grain(sand_grain *g, const double *a_t, const double *b_t)
{
    double a = a_t[g->type], b = b_t[g->type];
    for (int k = 0; k < 3; k++) {
        g->v[k] += a * g->f[k];
        g->w[k] += b * g->t[k];
    }
}

/* The minimum image of a separation d along axis k: on a periodic axis
 * the nearest of d + m L (the box is at least twice the longest cutoff,
 * so a pair in reach has one image in reach), m = nearbyint(d / L). For
 * |d / L| < 2^51 m is rounded by adding and taking away 1.5 2^52 (the same
 * integer, ties to even: nearbyint is a libm call per axis per contact
 * without SSE4.1), and where m is 0 the image is d + 0 (what d - L m
 * gives, -0 included): the same bits as with nearbyint for every d. */
static inline double sim_image(const sand_sim *sim, int k, double d)
{
    if (!(sim->periodic >> k & 1)) return d;
    double L = sim->box_L[k], q = d / L;
    if (!(fabs(q) < 0x1p51)) return d - L * nearbyint(q);
    double m = (q + 0x1.8p52) - 0x1.8p52;
    return m == 0 ? d + 0.0 : d - L * m;
}

/* The two bodies of a contact: j is a wall when `wall`. */
static inline const double *sim_vel_j(const sand_sim *sim, size_t j, int wall)
{
    return wall ? sim->w[j].v : sim->g[j].v;
}

static inline const double *sim_pos_j(const sand_sim *sim, size_t j, int wall)
{
    return wall ? sim->w[j].x : sim->g[j].x;
}

/* Relative normal velocity u = (v_j - v_i).n (> 0 separating). */
static inline double sim_rel_normal_velocity(const sand_sim *sim, size_t i, size_t j,
                                             int wall, const double n[3])
{
    const double *vi = sim->g[i].v, *vj = sim_vel_j(sim, j, wall);
    return (vj[0] - vi[0]) * n[0] + (vj[1] - vi[1]) * n[1] + (vj[2] - vi[2]) * n[2];
}

/* The plane of a contact, or NULL (a grain or a wall sphere). */
static inline const sand_wall *sim_plane_of(const sand_sim *sim, const sim_contact *c)
{
    return c->pub.j_is_wall && sim->w[c->j].is_plane ? &sim->w[c->j] : NULL;
}

/* The energy a force along the normal takes from the grains over the
 * last drift by the integrator's rule: (w_old F_old + w_new F_new) times
 * the overlap change (F > 0 repulsive; F_old = 0 at touch, F_new = 0 at
 * break). */
static inline double sim_work_against(const sand_sim *sim, double F_old, double F_new,
                                      double d_delta)
{
    return (sim->rule->w_old * F_old + sim->rule->w_new * F_new) * d_delta;
}

/* sim_events.c: queue an event of this step (if an observer wants it),
 * naming the grains by the user's indices; deliver the queue and the
 * samples that are due. */
SAND_INTERNAL int sand_event_push(sand_sim *sim, sand_event_kind kind, size_t i, size_t j,
                                  int j_is_wall, double energy);
SAND_INTERNAL int sand_events_dispatch(sand_sim *sim);

/* sim_impact.c */
/* "raise steps_per_period (now N)", or "lower dt (now T s)" when dt is set. */
SAND_INTERNAL const char *sand_step_advice(const sand_sim *sim, char *buf, size_t len);
SAND_INTERNAL void sand_impact_limits(sand_sim *sim);   /* u2_fast of every pair type (after dt) */
/* Stop the run: contact c formed at relative normal speed u with the
 * kinetic energy E_kin (after the asperity loss) beyond u2_fast. */
SAND_INTERNAL int sand_impact_stop(const sand_sim *sim, const sim_contact *c, double u, double E_kin);
/* A contact present at t = 0 (internal grains i, j; j a wall index when
 * wall) at overlap delta >= 0: refused beyond R/4 (the JKR model's end),
 * or where its local period is not resolved (unless allow_coarse). */
SAND_INTERNAL int sand_impact_initial(const sand_sim *sim, const sim_pairc *pc, size_t i, size_t j, int wall,
                                      double delta);

/* sim_contact.c */
/* The forces of all contacts; kick > 0: where the forces are gathered per
 * grain (two threads), each grain is then kicked by it in the same pass
 * (sim->kicked says whether). */
SAND_INTERNAL int sand_contacts_update(sand_sim *sim, double kick);
SAND_INTERNAL int sand_contacts_initial(sand_sim *sim);  /* contacts at t = 0 */
SAND_INTERNAL int sand_fixes_apply(sand_sim *sim);       /* event energy corrections */
/* The drift's turn of the contacts' pointers and twisting angles, if it
 * is yet to be done (the evaluation does it as it reads each contact;
 * before the neighbour build reorders the grains, all at once). */
SAND_INTERNAL void sand_contacts_turn(sand_sim *sim);
/* The grain lists' open entries (no contact), which the scan tests until
 * the next build (at a build, and once the contacts at t = 0 are made);
 * entry e of grain i's list opened by a break. Out of memory: the scan
 * tests every list. */
SAND_INTERNAL void sand_open_collect(sand_sim *sim);
SAND_INTERNAL void sand_open_push(sand_sim *sim, size_t i, size_t e);

/* sim_cells.c */
SAND_INTERNAL int sand_cells_build(sand_sim *sim);       /* neighbour lists, now */
/* Rebuild if grains moved far: worst2 the largest squared displacement of
 * a grain since the build (the drift's), or < 0 to find it here. */
SAND_INTERNAL int sand_cells_update(sand_sim *sim, double worst2);

/* sim_integrate.c */
SAND_INTERNAL int sand_integrate_prepare(sand_sim *sim); /* the rule; refuse a coarse dt */
SAND_INTERNAL int sand_integrate_forces(sand_sim *sim);  /* clear + contacts + loads */
SAND_INTERNAL int sand_integrate_step(sand_sim *sim);

/* sim_energy.c */
SAND_INTERNAL int sand_energy_check(sand_sim *sim);

#endif
