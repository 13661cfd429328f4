/* sim_internal.h — the simulation's private state, shared by sim.c,
 * contact.c, integrate.c and cells.c. Not installed. */
#ifndef SAND_SIM_INTERNAL_H
#define SAND_SIM_INTERNAL_H

#include "sand.h"

#define SAND_MAX_TYPES 64  /* distinct grain radii in one simulation */

/* Constants of one pair type (two grain radii, or a grain radius and a
 * wall), as the inner loop wants them. */
typedef struct sim_pairc {
    sand_pair p;       /* the foundation's constants (mu replaced for walls) */
    double mu;         /* reduced mass actually used (grain mass for a wall) */
    double U_touch;    /* JKR potential at touch, U(a_touch) */
    double c_damp;     /* damping constant [g/s] (0: damping off) */
    double E_hyst;     /* contact energy at break, V(a_break) */
    double u2_fast;    /* squared relative normal speed at touch above which
                          the impact is not resolved (impact.c; INFINITY: off) */
} sim_pairc;

/* One contact: the public view plus what the loop needs. */
typedef struct sim_contact {
    sand_contact pub;    /* pub.i, pub.j: the user's indices */
    size_t i, j;         /* internal grain indices (j: wall index for walls) */
    const sim_pairc *pc;
    long nb;          /* index of its neighbour-list entry */
    double y;         /* sqrt(a/a0) at the last evaluation (0: none yet) */
    double Fn_prev;   /* JKR normal force at the last evaluation [dyn] */
    double Fd;        /* damping force at the last evaluation [dyn] */
    double delta_prev;/* overlap at the previous step */
    double Ut;        /* tangential spring energy (roll + slide + twist) */
    double Ur, Us, Ut_w; /* per channel */
    double phi_prev;  /* twisting angle at the last evaluation (after any slip) */
    double sw[3];     /* a plane's contact point fixed in the plane, from its
                         point x (the limit of r_j n2 of a wall sphere) */
} sim_contact;

/* A velocity change to apply after the step (event energy corrections). */
typedef struct sim_fix {
    size_t i, j;
    int j_is_wall;
    double n[3];
    double mu;
    double dE;        /* kinetic energy of relative normal motion to add */
    double sign;      /* +1 separating, -1 approaching (direction of u) */
    double E_asp;     /* asperity: fraction to remove first (energy), 0 if none */
    int asperity;
    double h_asp;
    const sim_pairc *pc;
} sim_fix;

typedef struct sim_observer {
    unsigned mask;
    sand_observer_fn fn;
    void *ctx;
    double interval;  /* samplers: > 0 */
    double next;      /* next sample time */
} sim_observer;

struct sand_sim {
    sand_material mat;
    /* grains */
    sand_grain *g;       /* internal order: spatial (Morton), cells.c */
    size_t n, cap;
    size_t *id;          /* [cap] user index of internal grain k */
    size_t *slot;        /* [cap] internal index of user grain i */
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
    double h_asp, yield;
    double damp_c;       /* < 0: per pair rule */
    double damp_removed, damp_periods;
    sand_integrator integ;
    double steps_per_period;
    double dt_set;
    int allow_coarse;    /* accept steps coarser than the integrator's floor */
    double energy_tol;
    uint64_t check_every;
    /* state */
    int prepared, stopped;
    double t, dt, min_period;
    uint64_t step;
    sand_counts counts;
    /* contacts */
    sim_contact *c;
    size_t nc, capc;
    /* neighbour list: CSR over grains, j > i; contact index or -1 */
    size_t *nb_start;    /* [n + 1] */
    size_t *nb_j;
    long *nb_c;
    size_t nb_n, nb_cap;
    /* wall neighbour list: per wall, sorted grain indices */
    size_t *wnb_start;   /* [nw + 1] */
    size_t *wnb_i;
    long *wnb_c;
    size_t wnb_n, wnb_cap;
    double (*x_built)[3];   /* positions at the last build */
    /* spatial reordering scratch (cells.c) */
    uint64_t *sort_key;     /* [2 n]: Morton key, old index */
    void *sort_g;           /* [n] grains, loads, indices or contacts */
    double (*rot)[9];       /* [n] each grain's turn over a drift (integrate.c) */
    size_t sort_cap;
    double (*xw_built)[3];
    double skin;
    /* cells scratch */
    size_t *cell_head, *cell_next, *cell_of;
    size_t ncell_cap, cell_next_cap, cell_of_cap;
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
    size_t nobs;
    char errbuf[256];
};

/* Normal contact energy V(a) = U(a) - U(a_touch) at the contact radius of
 * the last evaluation (sand_jkr_contact_energy; 0 with the normal channel
 * off, where a stays 0 and is not used). */
static inline double sim_contact_energy(const sim_contact *c)
{
    return c->pub.a > 0 ? sand_jkr_potential(&c->pc->p, c->pub.a) - c->pc->U_touch : 0.0;
}

/* contact.c */
int sim_contacts_update(sand_sim *sim);            /* forces of all contacts */
int sim_contacts_initial(sand_sim *sim);           /* contacts at t = 0 */
int sim_fixes_apply(sand_sim *sim);                /* event energy corrections */
int sim_event_push(sand_sim *sim, sand_event_kind kind, size_t i, size_t j,
                   int j_is_wall, double energy);
void sim_rotate(double n[3], const double w[3], double dt);
void sim_rotation(double A[9], const double w[3], double dt);  /* sim_rotate as n += A n */
static inline void sim_rotate_by(double n[3], const double A[9])
{
    double x = n[0], y = n[1], z = n[2];
    n[0] = x + (A[0] * x + A[1] * y + A[2] * z);
    n[1] = y + (A[3] * x + A[4] * y + A[5] * z);
    n[2] = z + (A[6] * x + A[7] * y + A[8] * z);
}

/* cells.c */
int sim_neighbors_build(sand_sim *sim);
int sim_neighbors_maybe_build(sand_sim *sim);

/* integrate.c */
int sim_integrate_step(sand_sim *sim);

/* impact.c */
void sim_impact_limits(sand_sim *sim);   /* u2_fast of every pair type (after dt) */
/* Stop the run: contact c formed at relative normal speed u with the
 * kinetic energy E_kin (after the asperity loss) beyond u2_fast. */
int sim_impact_stop(const sand_sim *sim, const sim_contact *c, double u, double E_kin);

/* sim.c */
int sim_grow(void **p, size_t *cap, size_t need, size_t size);  /* amortised append */
int sim_forces(sand_sim *sim);   /* clear + contacts + loads */
void sim_kinetic(const sand_sim *sim, double *kt, double *kr);

#endif
