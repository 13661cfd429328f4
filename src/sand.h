/* sand.h — the one public header of libsand.
 *
 * Soft Aggregate Numerical Dynamics: micron-sized dust grains held together
 * by JKR adhesion (Paszun & Dominik 2008, A&A 484, 859; "PD08" below, with its
 * display equations numbered in order as in ../shared/paper; Dominik & Tielens 1997, ApJ 480, 647, "DT97";
 * Wada et al. 2007, ApJ 661, 320, "W07").
 *
 * Units are cgs throughout: cm, g, s, dyn, erg.
 */
#ifndef SAND_H
#define SAND_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ */
/* Errors (GSL style: every fallible call returns one of these).      */

enum {
    SAND_OK = 0,
    SAND_EINVAL = 1,   /* an argument or input field is out of range */
    SAND_ENOMEM = 2,
    SAND_EIO = 3,      /* a file could not be read or written */
    SAND_ENOCONV = 4,  /* an iteration did not converge */
    SAND_EUNSTABLE = 5, /* a run went unstable (NaN, energy blow-up) */
    SAND_ECANCELED = 6  /* a run was stopped from outside (sand_run_opts.cancel) */
};

/* The message of the last error in this thread: one line naming the file,
 * line and field where there is one. Read it only after a call failed:
 * entry points clear it, and a success leaves it unspecified. */
const char *sand_errmsg(void);
/* Set the message (printf style) and return code. An argument may be
 * sand_errmsg() itself (the text is formatted aside first). */
int sand_error(int code, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* Empty the message (entry points call it). */
void sand_error_clear(void);
/* A short name for a return code: "invalid input", "out of memory", ... */
const char *sand_strerror(int code);

/* ------------------------------------------------------------------ */
/* Materials (material.c).                                             */

typedef struct sand_material {
    char name[32];
    double E;       /* Young's modulus [dyn/cm^2] */
    double nu;      /* Poisson's ratio, in (-1, 0.5) */
    double gamma;   /* surface energy per surface [erg/cm^2] */
    double rho;     /* density [g/cm^3] */
    double xi_crit; /* critical rolling displacement [cm] */
    double yield;   /* yield strength for the asperity model [dyn/cm^2] */
} sand_material;

/* Fill *m with a preset: "silica" (PD08 table 1) or "ice" (DT97). */
int sand_material_preset(const char *name, sand_material *m);
/* Check every field; on failure the message names the field. */
int sand_material_check(const sand_material *m);
/* The preset names, NULL-terminated. */
extern const char *const sand_material_presets[];

/* Radius of a flat wall (PD08: the limit R2 -> inf, m2 -> inf). */
#define SAND_FLAT INFINITY

/* Rolling-spring conventions (see material.c):
 *   SAND_ROLL_WADA   k_r = 4 F_c / R  with xi = R (n1 + n2)  (W07 eq. 25),
 *                    which for equal grains is 12 pi gamma and gives
 *                    PD08 eq. 2, e_roll = 6 pi gamma xi_crit^2 = k_r xi^2/2;
 *   SAND_ROLL_PAPER  k   = 6 pi gamma  (PD08 eqs. 31-32, DT95), the spring
 *                    PD08 uses for the rolling sound speed. */
typedef enum { SAND_ROLL_WADA = 0, SAND_ROLL_PAPER = 1 } sand_roll_convention;

/* Twisting-stiffness conventions: both k_t = 16/3 G a0^3 (Johnson 1985,
 * torsion of a bonded circular contact), differing in the shear modulus:
 *   SAND_TWIST_WADA     G = G* with 1/G* = (2-nu1)/G1 + (2-nu2)/G2 (W07),
 *   SAND_TWIST_JOHNSON  G = (1/G1 + 1/G2)^-1, larger by a factor (2 - nu). */
typedef enum { SAND_TWIST_WADA = 0, SAND_TWIST_JOHNSON = 1 } sand_twist_convention;

/* Constants derived for one pair of grains of one material, or a grain and
 * a flat wall (r2 = SAND_FLAT). */
typedef struct sand_pair {
    sand_material mat;
    double r1, r2;     /* radii [cm] */
    double m1, m2;     /* masses [g] (m2 = inf for a flat) */
    double R;          /* reduced radius [cm] */
    double mu;         /* reduced mass [g] */
    double Estar;      /* reduced Young's modulus [dyn/cm^2] (PD08 eq. 3) */
    double Gstar;      /* reduced shear modulus, W07 (2 - nu) form */
    double Fc;         /* pull-off force 3 pi gamma R [dyn] (PD08 eq. 1) */
    double a0;         /* equilibrium contact radius [cm] (PD08 eq. 5) */
    double delta0;     /* equilibrium overlap a0^2/(3R) [cm] */
    double delta_c;    /* breaking overlap (the contact breaks at -delta_c) */
    double k_n;        /* normal spring constant [dyn/cm] (PD08 eq. 25) */
    double period;     /* small-amplitude period 2 pi sqrt(mu/k_n) [s] */
    double k_roll;     /* rolling spring, W07 convention [dyn/cm] */
    double k_roll_paper; /* rolling spring, PD08 convention 6 pi gamma */
    double xi_roll;    /* critical rolling displacement [cm] */
    double k_slide;    /* sliding spring 8 a0 G* [dyn/cm] (W07) */
    double xi_slide;   /* critical sliding displacement [cm] (W07) */
    double k_twist;    /* twisting spring [dyn cm/rad] */
    double phi_twist;  /* critical twisting angle [rad] (W07) */
    double E_roll;     /* 6 pi^2 gamma R xi_crit (as DT97 and W07 print it) =
                          the critical rolling torque 4 F_c xi_crit times pi/2:
                          what the W07 spring dissipates in steady rolling while
                          the two grains turn by pi/2 relative to each other
                          (k_r xi_crit per unit rolling path R dtheta). A grain
                          rolled by pi/2 on a flat costs E_roll; one rolled a
                          quarter round an equal grain turns by pi relative to
                          it: 2 E_roll (tests/test-rolling.c) */
    double E_break;    /* energy to break from equilibrium (a0 -> -delta_c) */
    double E_hyst;     /* energy lost in one make/break cycle (-delta_c..0) */
    double v_crit_eq3;   /* PD08 eq. 3 as printed [cm/s] */
    double v_crit;       /* energy balance sqrt(2 E_hyst / mu) [cm/s] */
    double I1, I2;       /* moments of inertia 2/5 m r^2 [g cm^2] (I2 = inf: flat) */
    int wall;            /* body 2 is kinematic: a flat, or sand_pair_set_wall */
    /* Small-amplitude periods [s] of the tangential springs (W07) about the
     * equilibrium overlap, as contact.c implements them (material.c):
     * each spring alone, with the normal force, or rolling and sliding
     * together (they couple through the rotations unless the grains are
     * equal and free). Twisting decouples. */
    double c_slide;      /* zeta's share of the relative tangential shift:
                            (r1 + r2)/(r1 + r2 - delta0), 1 on a flat */
    double period_roll;  /* 2 pi / sqrt(k_roll R^2 (1/I1 + 1/I2)) */
    double period_slide; /* 2 pi / sqrt(k_slide (c_slide^2/mu + r1^2/I1 + r2^2/I2));
                            free grains: k_slide (c^2 + 5/2)/mu ~ 7 k_slide/(2 mu) */
    double period_twist; /* 2 pi / sqrt(k_twist (1/I1 + 1/I2)) */
    double period_roll_slide; /* the faster of the two coupled modes */
} sand_pair;

/* Small-amplitude modes of a contact (the mode that sets the time step). */
typedef enum {
    SAND_MODE_NORMAL = 0, /* JKR normal oscillation, period */
    SAND_MODE_ROLL,       /* rolling alone, period_roll */
    SAND_MODE_SLIDE,      /* sliding alone, period_slide */
    SAND_MODE_TWIST,      /* twisting, period_twist */
    SAND_MODE_ROLL_SLIDE  /* rolling and sliding coupled, period_roll_slide */
} sand_mode;

/* Derive every constant; r2 = SAND_FLAT for a flat wall. */
int sand_pair_init(sand_pair *p, const sand_material *m, double r1, double r2);
int sand_pair_init_twist(sand_pair *p, const sand_material *m, double r1,
                         double r2, sand_twist_convention twist);

/* Make body 2 a kinematic wall sphere (infinite mass and inertia, never
 * turning, as the simulation treats walls): mu = m1, and period, v_crit
 * and the tangential periods recomputed. */
void sand_pair_set_wall(sand_pair *p);
/* The shortest small-amplitude period over the modes that the enabled
 * channels (SAND_CH_* bits) have: normal; rolling, sliding, or both
 * coupled; twisting. *mode (may be NULL) says which. With none of these
 * channels: the normal period. */
double sand_pair_period_min(const sand_pair *p, unsigned channels, sand_mode *mode);
/* "normal", "roll", "slide", "twist", "roll+slide". */
const char *sand_mode_name(sand_mode m);

/* Sound speed of a chain of n equal grains (PD08 eq. 29; n = INFINITY for
 * an infinite chain) with the normal spring k_n, or the rolling spring in
 * the given convention (PD08 eq. 33 uses SAND_ROLL_PAPER: 16.5 m/s for 50 x
 * 0.6 um silica; SAND_ROLL_WADA, the spring of the dynamics, gives 23.3). Grain 1 of p. */
double sand_chain_sound_speed(const sand_pair *p, double n);
double sand_chain_sound_speed_roll(const sand_pair *p, double n,
                                   sand_roll_convention conv);

/* Linear damping constant c [g/s] for F = -c v_z (PD08 eq. 11) that
 * removes the fraction `removed` of the vibration energy in n_periods
 * small-amplitude periods: E(t) = E0 exp(-c t / mu). */
double sand_pair_damping(const sand_pair *p, double removed, double n_periods);

/* ------------------------------------------------------------------ */
/* The JKR normal law (jkr.c). x = a/a0 throughout; delta > 0 is        */
/* compression.                                                         */

double sand_jkr_delta(const sand_pair *p, double a);      /* PD08 eq. 15 */
double sand_jkr_force(const sand_pair *p, double a);      /* PD08 eq. 13 */
double sand_jkr_potential(const sand_pair *p, double a);  /* PD08 eq. 16, U(0)=0 */
/* d delta / d a, and dF / d delta along the curve. */
double sand_jkr_ddelta_da(const sand_pair *p, double a);
double sand_jkr_stiffness(const sand_pair *p, double a);
/* The contact radius on the stable branch for delta >= -delta_c
 * (returns SAND_EINVAL for delta < -delta_c). */
int sand_jkr_radius(const sand_pair *p, double delta, double *a);
/* Contact radius on the stable branch at touch (delta = 0) and at break. */
double sand_jkr_radius_touch(const sand_pair *p);
double sand_jkr_radius_break(const sand_pair *p);
/* Elastic energy of a contact relative to the moment it formed at
 * delta = 0: V(a) = U(a) - U(a_touch). Continuous through contact. */
double sand_jkr_contact_energy(const sand_pair *p, double a);
/* Pressure at radius r in a contact of radius a (PD08 eq. 4, DT96). */
double sand_jkr_pressure(const sand_pair *p, double a, double r);
/* Contact radius under a load F (PD08 eq. 6, JKR 1971). */
double sand_jkr_radius_load(const sand_pair *p, double F);

/* ------------------------------------------------------------------ */
/* Asperity dissipation at first contact (plastic.c; PD08 eqs. 7-10).  */
/* h_asp: deformed volume per unit area [cm] — the one calibrated        */
/* parameter; yield: the material's yield strength [dyn/cm^2].           */

/* Equivalent impact force (PD08 eq. 9, Tsai et al. 1990). */
double sand_asperity_force(const sand_pair *p, double E_kin);
/* Maximum contact radius for that force (PD08 eq. 8). */
double sand_asperity_radius(const sand_pair *p, double E_kin);
/* Energy dissipated: Y h_asp pi a_max^2 (PD08 eqs. 7, 10); not capped. */
double sand_asperity_energy(const sand_pair *p, double h_asp, double yield,
                            double E_kin);
/* Area fraction covered by hemispherical asperities of radius r_asp for
 * a given h_asp: h = (2/3) r_asp * fraction (PD08 eq. 10). */
double sand_asperity_area_fraction(double h_asp, double r_asp);
/* Critical sticking velocity from the energy balance with the asperity
 * loss: the largest v with E_kin - min(E_asp, E_kin) <= E_hyst. */
int sand_pair_vcrit_asperity(const sand_pair *p, double h_asp, double yield,
                             double *v);

/* ================================================================== */
/* Simulation: grains, contacts, walls, channels, integrator, events   */
/* (sim*.c; the layers are listed in sim_internal.h).                  */
/*
 * One sand_sim owns all state (REBOUND style). Usage:
 *   sand_sim *s = sand_sim_alloc(&mat);
 *   sand_sim_add_grain(s, x, v, w, r); ...  sand_sim_add_wall(s, x, v, R);
 *   settings through the sand_sim_set_* calls (before the first step);
 *   sand_sim_run(s, t_end);   sand_sim_energy(s, &e);   sand_sim_free(s);
 * Settings may be changed until the first step; the first step (or
 * sand_sim_prepare) freezes the scene: pair constants, time step,
 * contacts present at t = 0 (formed silently: no asperity loss, no event,
 * tangential springs unstretched).
 *
 * Walls are spheres of any radius (PD08 uses 100 um "wall" grains), or
 * planes (sand_sim_add_plane: the limit of a sphere as its radius grows), moving
 * at a constant prescribed velocity: kinematic, never integrated, never
 * rotating; the force and torque the grains exert on each are recorded
 * every step, and the work the walls do enters the energy balance. */

typedef struct sand_sim sand_sim;

/* Contact channels: the rows of one table (sim_channels.c), indexed by
 * these values; what each one is, its energies, events and parameters:
 * sand_channel(k). A channel that is off costs nothing. */
typedef enum {
    SAND_CHANNEL_NORMAL = 0,
    SAND_CHANNEL_ROLL,
    SAND_CHANNEL_SLIDE,
    SAND_CHANNEL_TWIST,
    SAND_CHANNEL_ASPERITY,
    SAND_CHANNEL_DAMPING,
    SAND_NCHANNELS
} sand_channel_id;

/* Channel bits for sand_sim_set_channels: 1u << the channel's index. */
enum {
    SAND_CH_NORMAL   = 1u << SAND_CHANNEL_NORMAL,
    SAND_CH_ROLL     = 1u << SAND_CHANNEL_ROLL,
    SAND_CH_SLIDE    = 1u << SAND_CHANNEL_SLIDE,
    SAND_CH_TWIST    = 1u << SAND_CHANNEL_TWIST,
    SAND_CH_ASPERITY = 1u << SAND_CHANNEL_ASPERITY,
    SAND_CH_DAMPING  = 1u << SAND_CHANNEL_DAMPING,
    SAND_CH_TANGENTIAL = SAND_CH_ROLL | SAND_CH_SLIDE | SAND_CH_TWIST,
    SAND_CH_ALL = (1u << SAND_NCHANNELS) - 1u
};

/* Integrators, chosen per simulation by a field. */
typedef enum {
    SAND_INT_VERLET = 0, /* velocity Verlet (kick-drift-kick), 2nd order */
    SAND_INT_EULER = 1   /* symplectic Euler (kick then drift), 1st order */
} sand_integrator;

/* Default steps per period of the fastest enabled contact mode (normal,
 * rolling, sliding, twisting: sand_pair_period_min), chosen from
 * convergence measurements: the pair stick/bounce threshold (normal,
 * -0.14 %) and one sliding slip's dissipation (+0.044 %) at 50. */
#define SAND_STEPS_PER_PERIOD_DEFAULT 50.0

/* A grain (read-only view; index = value returned by sand_sim_add_grain). */
typedef struct sand_grain {
    double x[3], v[3], w[3]; /* position [cm], velocity [cm/s], angular velocity [rad/s] */
    double f[3], t[3];       /* force [dyn], torque [dyn cm] at the current positions */
    double r, m, I;          /* radius [cm], mass [g], moment of inertia 2/5 m r^2 [g cm^2] */
    int type;                /* index of the grain's radius in the pair table */
} sand_grain;

/* A wall: kinematic sphere, or a plane (is_plane: r = SAND_FLAT, x a
 * point on it, normal the unit normal towards the grains). f, t: force and
 * torque the grains exert on it at the current step (a sphere's torque
 * about its centre, a plane's about its point x); work: work done by the
 * wall on the grains so far. */
typedef struct sand_wall {
    double x[3], v[3];
    double r;
    double normal[3];
    int is_plane;
    double f[3], t[3];
    double work;  /* [erg] */
    size_t n_contacts;
    /* A driven wall (sand_sim_set_wall_mass; mass 0: kinematic): it moves
     * along the unit vector axis only, pushed by the applied force (along
     * axis) and the grains' reaction; travel = its displacement along axis
     * since the first step [cm] (the applied force's work is force x travel). */
    double mass;  /* [g] */
    double axis[3];
    double force; /* [dyn] */
    double travel;
} sand_wall;

/* One contact (read-only view). j is a grain index, or a wall index when
 * j_is_wall. n: unit normal from grain i to j. The displacement (xi,
 * zeta, phi) of a spring channel that is off stays zero. */
typedef struct sand_contact {
    size_t i, j;
    int j_is_wall;
    double n[3];
    double delta;      /* overlap [cm], > 0 compression */
    double a;          /* contact radius [cm] */
    double F_n;        /* normal JKR force [dyn], > 0 repulsive */
    double n1[3], n2[3]; /* contact pointers fixed in the bodies of i and j (W07) */
    double xi[3];      /* rolling displacement R (n1 + n2) [cm] (W07) */
    double zeta[3];    /* sliding displacement [cm] (W07) */
    double phi;        /* twisting angle [rad] */
    double t_made;     /* time the contact formed [s] */
} sand_contact;

/* Event kinds; observers get those whose bit (1u << kind) is in their
 * mask. A channel's events (sand_channel(k)->event) carry its name. */
typedef enum {
    SAND_EV_NONE = -1,    /* (a channel without events) */
    SAND_EV_MADE = 0,     /* contact formed at delta >= 0 (energy: 0) */
    SAND_EV_BROKEN,       /* contact broke at delta < -delta_c (energy: elastic
                             energy left in the contact, dissipated by breaking,
                             incl. the tangential springs) */
    SAND_EV_ROLL,         /* rolling limit passed (energy removed from the spring) */
    SAND_EV_SLIDE,        /* sliding limit passed */
    SAND_EV_TWIST,        /* twisting limit passed */
    SAND_EV_ASPERITY,     /* asperity energy dissipated at first contact */
    SAND_EV_SAMPLE,       /* periodic sample (sand_sim_add_sampler) */
    SAND_EV_NKINDS
} sand_event_kind;
#define SAND_EV_MASK_ALL ((1u << SAND_EV_NKINDS) - 1u)
/* The kind's name in event logs and scene files: "made", "broken", the
 * channel's name for a channel's events, "sample"; NULL if none. */
const char *sand_event_kind_name(sand_event_kind kind);
/* The kind of that name, or SAND_EV_NONE. */
sand_event_kind sand_event_kind_find(const char *name);

/* A parameter of a channel (scene files: channels.<channel>.<name>).
 * Accepted: finite, min < v < max, with an end included where
 * min_incl / max_incl. */
typedef struct sand_channel_param {
    const char *name;
    const char *unit;
    double def;        /* default; NAN: from the material (see doc) */
    double min, max;
    int min_incl, max_incl;
    const char *doc;   /* one line */
} sand_channel_param;

/* One row of the channel table, read-only. */
typedef struct sand_channel_info {
    const char *name;      /* as in scene files: "roll" */
    unsigned bit;          /* SAND_CH_*: 1u << index */
    const char *doc;       /* one line, with its source */
    int has_pot;           /* holds potential energy: sand_energy.pot[index] */
    int has_diss;          /* dissipates: sand_energy.diss[index] */
    sand_event_kind event; /* the events it emits, or SAND_EV_NONE */
    int event_slips;       /* its events are limit slips, one every step of
                              a slip episode (event logs join them) */
    int nparams;
    const sand_channel_param *params;
} sand_channel_info;

/* The channel of index k (0 <= k < SAND_NCHANNELS), else NULL. */
const sand_channel_info *sand_channel(int k);
/* The index of the channel of that name, or -1. */
int sand_channel_find(const char *name);

typedef struct sand_event {
    sand_event_kind kind;
    double t;          /* time [s] */
    uint64_t step;     /* step number */
    size_t i, j;       /* grains (j a wall index when j_is_wall); unused for samples */
    int j_is_wall;
    double energy;     /* [erg], see the kinds */
} sand_event;

/* Observer: return 0 to continue, > 0 to stop the run cleanly after this
 * step (sand_sim_run returns SAND_OK and sand_sim_stopped() is true), or
 * minus an error code to abort it: sand_sim_run returns that code with the
 * observer's message (return -sand_error(SAND_EIO, "...")); an observer
 * that sets none gets "an observer aborted the run". */
typedef int (*sand_observer_fn)(const sand_sim *sim, const sand_event *ev, void *ctx);

/* Energy bookkeeping [erg]. Potentials are measured from the moment each
 * contact formed (sand_jkr_contact_energy; springs unstretched), so the
 * conserved quantity is total = kinetic + potential + dissipated - work.
 * pot and diss are indexed by channel (zero for a channel that holds or
 * dissipates none: sand_channel(k)->has_pot, has_diss). */
typedef struct sand_energy {
    double kin_trans, kin_rot;
    double pot[SAND_NCHANNELS];  /* held by the live contacts */
    double diss[SAND_NCHANNELS]; /* dissipated so far: limit slips, asperity loss, damping */
    double diss_break;    /* left in contacts when they broke, dissipated by breaking */
    double work_walls;    /* work done by the moving walls on the grains */
    double work_external; /* work done by external loads (sand_sim_set_grain_load) */
    double work_box;      /* work done by the shrinking box's remap (sand_sim_set_strain_rate) */
    double kinetic, potential, dissipated; /* sums of the above */
    double total;       /* kinetic + potential + dissipated - work_walls - work_external - work_box */
    double scale;       /* |kinetic| + |potential| + |dissipated| + |works|: for relative errors */
} sand_energy;

/* The energy terms in the order of a time series' columns, named with
 * their unit: E_kin_trans_erg, E_kin_rot_erg, E_pot_<channel>_erg for each
 * channel with has_pot, E_diss_break_erg, E_diss_<channel>_erg for each
 * with has_diss, W_walls_erg, W_external_erg, W_box_erg, E_total_erg. Fills t (room
 * for SAND_ENERGY_TERMS_MAX) and returns the count. */
#define SAND_ENERGY_TERMS_MAX (2 * SAND_NCHANNELS + 7)
typedef struct sand_energy_term {
    char name[48];
    double value;
} sand_energy_term;
int sand_energy_terms(const sand_energy *e, sand_energy_term *t);

/* Counters (monotone over the run). */
typedef struct sand_counts {
    uint64_t steps;
    uint64_t evals[SAND_NCHANNELS];  /* force evaluations of each channel (one per contact and step) */
    uint64_t events[SAND_NCHANNELS]; /* each channel's events: limit slips, asperity losses */
    uint64_t made, broken;
    uint64_t neighbor_builds;   /* cell-list rebuilds of the neighbour list */
    uint64_t energy_clamps;     /* event corrections that asked for more energy
                                   than the pair had (left in the balance) */
} sand_counts;

sand_sim *sand_sim_alloc(const sand_material *m);   /* NULL + sand_errmsg on failure */
void sand_sim_free(sand_sim *sim);

/* Add a grain; returns its index (>= 0) or -SAND_EINVAL / -SAND_ENOMEM.
 * w may be NULL (no spin); v may be NULL (at rest). At most 64 distinct radii. */
long sand_sim_add_grain(sand_sim *sim, const double x[3], const double v[3],
                        const double w[3], double r);
/* Add a wall sphere of radius r at x moving at the constant velocity v
 * (NULL: fixed); returns its index or a negative error code. */
long sand_sim_add_wall(sand_sim *sim, const double x[3], const double v[3], double r);
/* Add a plane through x with unit normal n (towards the grains; normalised
 * on use) moving at the constant velocity v (NULL: fixed); a wall in the
 * same index space as the spheres. A grain i touches it with the pair
 * constants of sand_pair_init(m, r_i, SAND_FLAT) (R = r_i, mu = m_i). */
long sand_sim_add_plane(sand_sim *sim, const double x[3], const double n[3], const double v[3]);
/* Change a wall's prescribed velocity (allowed at any time). */
int sand_sim_set_wall_velocity(sand_sim *sim, size_t k, const double v[3]);
/* Give wall k a mass [g] > 0 (before the first step): it is then
 * integrated with the grains (the same integrator and time step), moving
 * along the unit vector axis (normalised) only, a piston, driven by the
 * constant applied force `force` [dyn] along axis and by the grains'
 * reaction; its velocity keeps only its component along axis. A grain
 * touching it has the reduced mass m M / (m + M) (time step, damping). */
int sand_sim_set_wall_mass(sand_sim *sim, size_t k, double mass, const double axis[3], double force);
/* Change a driven wall's applied force [dyn] (allowed at any time: a
 * force switched on after the grains have settled). */
int sand_sim_set_wall_force(sand_sim *sim, size_t k, double force);

/* Settings (before the first step; otherwise SAND_EINVAL). */
/* Default channels: SAND_CH_NORMAL | SAND_CH_TANGENTIAL. */
int sand_sim_set_channels(sand_sim *sim, unsigned channels);
unsigned sand_sim_channels(const sand_sim *sim);
/* A channel's parameter by name (sand_channel(channel)->params); the
 * value must lie in its range. Defaults: each parameter's def. */
int sand_sim_set_channel_param(sand_sim *sim, int channel, const char *name, double value);
/* Its value (NAN for an unknown channel or name). */
double sand_sim_channel_param(const sand_sim *sim, int channel, const char *name);
/* Asperity model: deformed volume per unit area h_asp [cm] and yield
 * strength [dyn/cm^2] (default: the material's); channels.asperity h, yield. */
int sand_sim_set_asperity(sand_sim *sim, double h_asp, double yield);
/* Damping constant c [g/s] >= 0 for all pairs; c = 0 (default) means per
 * pair type sand_pair_damping(pair, removed, periods) with that pair's
 * reduced mass (the grain mass for a grain-wall pair); channels.damping c. */
int sand_sim_set_damping(sand_sim *sim, double c);
/* Fraction removed in n periods for the default damping rule (defaults:
 * the damping channel's parameters removed, periods). */
int sand_sim_set_damping_rule(sand_sim *sim, double removed, double n_periods);
int sand_sim_set_integrator(sand_sim *sim, sand_integrator integ);
/* dt = (min over pair types present of sand_pair_period_min(pair, enabled
 * channels)) / steps_per_period: the fastest enabled mode sets it
 * (sand_sim_dt_mode). With sliding on that is the sliding mode, about 2.3
 * times faster than the normal one for free grains; normal channel only:
 * 2 pi sqrt(mu/k_n). */
int sand_sim_set_steps_per_period(sand_sim *sim, double steps_per_period);
/* An explicit time step [s] (> 0) overrides steps_per_period; 0 = automatic. */
int sand_sim_set_dt(sand_sim *sim, double dt);
/* Resolution floors: sand_sim_prepare refuses (SAND_EINVAL) a time step
 * coarser than (period of the mode that sets dt) / floor, whether it
 * comes from steps_per_period or from an explicit dt. Chosen from the
 * measured error of the pair stick/bounce threshold (0.6 um silica; table
 * in sim_integrate.c): velocity Verlet is within 1 % (issue 4's pair
 * tolerance) from 20 steps per period (0.81 %), symplectic Euler (first
 * order) from 250 (0.82 %; 1.03 % at 200). On the tangential modes one
 * slip's dissipation is within 1 % at the same floors (tables in
 * sim_integrate.c). */
#define SAND_STEPS_PER_PERIOD_MIN_VERLET 20.0
#define SAND_STEPS_PER_PERIOD_MIN_EULER 250.0
/* Fast impacts (sim_impact.c): a contact forming at relative normal speed u
 * compresses to V(a_max) = mu u^2/2 (pure JKR), where the local period
 * 2 pi sqrt(mu / k(a_max)) is shorter than the small-amplitude one
 * (0.25 of it at 100 m/s for 0.6 um silica on a flat). A contact whose
 * local period gets fewer steps than below stops the run (SAND_EUNSTABLE)
 * with a message naming the speed, the local period, its steps and the
 * steps_per_period (or dt) that would resolve it. Chosen from the worst
 * restitution error over 8 touch phases, 0.6 um silica on a flat, vs the
 * reference solver (rtol 1e-10), against N = local period / dt:
 *   Verlet  N  38     25     20.0   16.1   14.5   12.6   10.2   (spp 50)
 *        |de| 2.4e-4 4.3e-4 1.2e-3 1.3e-3 1.7e-3 2.6e-3 4.3e-3
 *   Euler   N  50.8   40.1   32.2   25.3   23.3   20.3          (spp 100)
 *        |de| 2.2e-3 3.9e-3 7.1e-3 9.6e-3 1.04e-2 1.6e-2
 * (Verlet with the exact work near touch, sim_contact.c; Euler N 50.8-55 at
 * spp 250: |de| <= 2.2e-3). The limits keep the worst |de| measured below
 * 1.5e-3 (Verlet) and 4e-3 (Euler): well inside issue 4's 1 % rebound
 * tolerance. The sign of de depends on the touch phase, so a fast impact
 * (1 - e = 1.1e-6 at 100 m/s) may come out at e > 1 by up to ~1e-3. The
 * pair floors above are the threshold's; at the Verlet floor (20) an
 * impact faster than ~1.3 v_crit is stopped. */
#define SAND_IMPACT_STEPS_MIN_VERLET 16.0
#define SAND_IMPACT_STEPS_MIN_EULER 40.0
/* Where the JKR model ends, as in the reference solver (sandref.h): it
 * treats the surfaces as paraboloids and the bodies as half-spaces, a
 * contact radius small beside R; a compression delta <= R/4 keeps the
 * Hertz radius sqrt(delta R) <= R/2. sand_sim_prepare refuses
 * (SAND_EINVAL) a pair whose equilibrium overlap delta0 passes it and
 * grains that overlap beyond it at t = 0; an impact that would compress
 * a contact beyond it stops the run (SAND_EUNSTABLE) with the speed that
 * stays within. Initial overlaps within it must also be resolved: the
 * local period at the overlap must get the fast-impact steps above
 * (unless allow_coarse), or prepare refuses them. */
#define SAND_COMPRESSION_MAX 0.25
/* allow = 1: accept any resolution >= 1 step per period (work-precision
 * studies, which measure the error themselves); 0 (default): the floors
 * and the fast-impact limit. */
int sand_sim_set_allow_coarse(sand_sim *sim, int allow);
/* Instability: the run stops with SAND_EUNSTABLE when the total energy
 * grows, or falls, by more than tol * scale from its start (default 0.1:
 * Verlet's own error at 10 steps per period is ~8e-2 after a collision);
 * every loss a channel causes is booked, so a fall is as wrong as a rise.
 * Checked every check_every steps (default 1000) and at the end of each
 * sand_sim_run. */
int sand_sim_set_energy_check(sand_sim *sim, double tol, uint64_t check_every);
/* Threads of the force and integration loops (OpenMP; 0, the default:
 * OMP_NUM_THREADS, else one: threads on a machine busy with other work
 * wait for each other at every loop's end; a build without OpenMP runs
 * one).
 * The results are bit for bit the same for any count: each contact is
 * evaluated on its own and every sum is taken in the contacts' order. */
int sand_sim_set_threads(sand_sim *sim, int threads);
/* Periodic boundaries on the axes of `axes` (bit 0: x, 1: y, 2: z; 0:
 * none, the default): on each, the box [origin, origin + length) repeats
 * with period length (other axes' entries are ignored). Pairs and
 * contacts take the minimum image; a grain leaving one side re-enters on
 * the other (its position is put back into the box at each rebuild of
 * the neighbour lists, so between rebuilds it lies at most half the
 * neighbour skin outside). Refused at prepare: a length below twice the
 * longest cutoff (2 (2 r_max + skin)), a grain outside the box, a plane
 * whose normal has a part along a periodic axis, a wall sphere. Before
 * the first step. */
int sand_sim_set_periodic(sand_sim *sim, unsigned axes, const double length[3], const double origin[3]);
/* The periodic axes (bits), and each axis' length and lower end (when
 * length, origin are not NULL; 0 on the other axes). */
unsigned sand_sim_periodic(const sand_sim *sim, double length[3], double origin[3]);
/* A shrinking periodic box: every periodic axis shrinks as
 * L(t) = L(0) exp(-rate t) (rate >= 0 [1/s]; 0: a fixed box), the grains'
 * positions remapped affinely about the box origin each step, their
 * velocities left peculiar; the remap's work is booked as work_box. No
 * walls; the run stops when a length falls below 2 (2 r_max + skin).
 * Before prepare. */
int sand_sim_set_strain_rate(sand_sim *sim, double rate);
/* The box now: pressure [dyn/cm^2 = 0.1 Pa] from the virial,
 * P = (sum_i m v_i^2 + sum_c f_c . d_c) / (3 V), its kinetic part, the
 * filling factor (grain volume / V) and the volume V [cm^3]. Grain pairs
 * only (f on j, d = x_j - x_i the minimum image); needs all three axes
 * periodic and a prepared simulation. */
typedef struct sand_box_state {
    double pressure, pressure_kin, filling, volume, length[3];
} sand_box_state;
int sand_sim_box(const sand_sim *sim, sand_box_state *b);

/* Observers of events; mask of (1u << kind) bits. */
int sand_sim_add_observer(sand_sim *sim, unsigned mask, sand_observer_fn fn, void *ctx);
/* A sampler called with a SAND_EV_SAMPLE event at t = 0 (on the first
 * step) and then every `interval` seconds of simulated time (at the first
 * step at or after each multiple). */
int sand_sim_add_sampler(sand_sim *sim, double interval, sand_observer_fn fn, void *ctx);

/* Freeze the scene (pair table, dt, initial contacts). Called by the
 * first step if not called before. */
int sand_sim_prepare(sand_sim *sim);
/* One step of the integrator. */
int sand_sim_step(sand_sim *sim);
/* Step until t >= t_end, an observer stops it, or an error. */
int sand_sim_run(sand_sim *sim, double t_end);
int sand_sim_stopped(const sand_sim *sim);

/* Accessors. */
double sand_sim_time(const sand_sim *sim);
double sand_sim_dt(const sand_sim *sim);              /* valid after prepare */
/* The period of the fastest enabled mode, which sets dt, and that mode
 * (sand_mode_name names it); valid after prepare. */
double sand_sim_min_period(const sand_sim *sim);
sand_mode sand_sim_dt_mode(const sand_sim *sim);
double sand_sim_steps_per_period(const sand_sim *sim);
sand_integrator sand_sim_integrator(const sand_sim *sim);
const sand_material *sand_sim_material(const sand_sim *sim);
size_t sand_sim_grain_count(const sand_sim *sim);
const sand_grain *sand_sim_grain(const sand_sim *sim, size_t i);
/* Every grain's position by its index, x[i] = sand_sim_grain(sim, i)->x,
 * read in one pass as the grains lie in memory: the way to read them all
 * (the neighbour search sorts them in space, so a loop of sand_sim_grain
 * over the indices jumps through memory: a cache miss a grain). */
void sand_sim_grain_positions(const sand_sim *sim, double (*x)[3]);
/* Set a grain's velocity / angular velocity / position (e.g. between
 * runs; positions only before the first step). */
int sand_sim_set_grain_velocity(sand_sim *sim, size_t i, const double v[3], const double w[3]);
/* Apply a constant external force and torque to a grain (added every
 * step, NULL = zero; their work is accounted in work_external). */
int sand_sim_set_grain_load(sand_sim *sim, size_t i, const double f[3], const double t[3]);
size_t sand_sim_wall_count(const sand_sim *sim);
const sand_wall *sand_sim_wall(const sand_sim *sim, size_t k);
size_t sand_sim_contact_count(const sand_sim *sim);
const sand_contact *sand_sim_contact(const sand_sim *sim, size_t k);
/* The pair constants of grains i and j (j_is_wall: wall j), as used. */
const sand_pair *sand_sim_pair(const sand_sim *sim, size_t i, size_t j, int j_is_wall);
/* The damping constant used for that pair [g/s] (0 if damping is off). */
double sand_sim_pair_damping(const sand_sim *sim, size_t i, size_t j, int j_is_wall);
void sand_sim_energy(const sand_sim *sim, sand_energy *e);
void sand_sim_counts(const sand_sim *sim, sand_counts *c);
/* == end simulation == */

/* ================================================================== */
/* The contact law alone (contact_api.c): one pair at a time, for an    */
/* engine that keeps its own grains, neighbours and contact history    */
/* (the LAMMPS pair style, lammps/). The calls run the engine's own    */
/* channel functions on a scratch copy of the pair: the physics is     */
/* the engine's, written once. One step of a pair, as the engine's     */
/* velocity Verlet does it: half kick (the caller), drift (the caller  */
/* moves the grains; sand_law_drift turns the contact's pointers and   */
/* twist), sand_law_pair (forces, forming, breaking, slips), half kick */
/* (the caller), then sand_law_kick_apply for each kick it returned.   */

typedef struct sand_law sand_law;
struct sand_scene;   /* (below: scenes) */

/* One contact's state between steps (the engine's, as plain doubles, so
 * a caller can store and move it as SAND_LAW_STATE_DOUBLES doubles). */
typedef struct sand_law_state {
    double n[3], n1[3], n2[3], xi[3], zeta[3], sw[3];
    double delta, delta_prev, a, F_n, y, phi, phi_prev, t_made;
    double fn[SAND_NCHANNELS];
} sand_law_state;
#define SAND_LAW_STATE_DOUBLES (sizeof(sand_law_state) / sizeof(double))

/* A body of a pair: a grain, or a kinematic wall sphere (j only). type:
 * the law's type index (the order of the radii given to sand_law_new). */
typedef struct sand_law_body {
    double x[3], v[3], w[3];
    int type;
} sand_law_body;

/* A velocity correction of a pair after the step (the engine's event
 * energy corrections: exact forming, breaking and near-touch steps, the
 * asperity loss), applied by sand_law_kick_apply. */
typedef struct sand_law_kick {
    double n[3], mu, dE, sign;
    double loss[SAND_NCHANNELS];
    unsigned lossy;
    int j_is_wall;
} sand_law_kick;

/* What the calls dissipated and the walls did, added up by the caller
 * (each pair counted once). */
typedef struct sand_law_tally {
    double diss[SAND_NCHANNELS], diss_break, work_walls;
    double made, broken, events[SAND_NCHANNELS];
} sand_law_tally;

/* The law of scene s (material, channels and their parameters,
 * integrator) for the body types radius[k] (is_wall[k]: a wall sphere of
 * that radius), at the time step dt (> 0; 0: the step sand would take
 * for these types). NULL + sand_errmsg on failure (a dt coarser than the
 * integrator's floor is refused as by sand run). */
sand_law *sand_law_new(const struct sand_scene *s, int ntypes, const double *radius, const int *is_wall,
                       double dt);
void sand_law_free(sand_law *law);
double sand_law_dt(const sand_law *law);
/* Mass [g] and moment of inertia [g cm^2] of a grain of type k. */
double sand_law_mass(const sand_law *law, int k);
double sand_law_inertia(const sand_law *law, int k);
/* The distance of centres beyond which a pair of types a, b holds no
 * contact: r_a + r_b + delta_c [cm]. */
double sand_law_reach(const sand_law *law, int a, int b);
/* The drift of a live contact: its pointers turn with the spins wi, wj
 * (wj NULL: a wall) over dt, its twist angle integrates their difference
 * about n (as the engine's drift, sim_integrate.c). */
void sand_law_drift(const sand_law *law, sand_law_state *c, const double wi[3], const double wj[3]);
/* Evaluate pair (i, j) (i the grain of lower index; j a wall when its
 * type is one): *live says whether c holds a contact, on entry and on
 * return. The forces and torques on i and j are returned (not added),
 * the kick (at most one) in *kick with *nkick; the energies go to acc
 * (NULL: not counted). initial: the contacts present at t = 0, formed
 * silently (no losses, no kick). Returns SAND_OK or a code (an impact
 * too fast for dt: SAND_EUNSTABLE, the message says what to change). */
int sand_law_pair(sand_law *law, const sand_law_body *i, const sand_law_body *j, int initial,
                  sand_law_state *c, int *live, double fi[3], double ti[3], double fj[3],
                  double tj[3], sand_law_kick *kick, int *nkick, sand_law_tally *acc);
/* Apply a kick to the velocities of i and j (j a wall: only i moves, and
 * the wall's work goes to acc). SAND_OK or SAND_ENOMEM. */
int sand_law_kick_apply(sand_law *law, const sand_law_kick *k, sand_law_body *i,
                        sand_law_body *j, sand_law_tally *acc);
/* The potential energy a live contact of types a, b holds, per channel
 * (pot, SAND_NCHANNELS) and in total (returned) [erg]. */
double sand_law_pot(const sand_law *law, int a, int b, const sand_law_state *c,
                    double pot[SAND_NCHANNELS]);
/* == end contact law == */

/* ================================================================== */
/* Observers (obs_*.c): measurements attached to a simulation, the same */
/* for `sand run`, the validation and the tests.                       */

/* First-response times and the sound speed (obs_response.c; PD08 sects.
 * 3.2.2-3.2.3). A grain responds when its displacement from its position
 * at attach first exceeds a threshold; the crossing is interpolated
 * linearly within the step. Its distance is measured from an origin: a
 * point (a chain: grain 0's initial centre; to the grain's centre) or a
 * plane (a pushing wall's initial surface; to the grain's near surface).
 * Three thresholds are tracked at once, threshold x sand_response_factors
 * (0.1, 1, 3): the front of a discrete chain spreads, so the speed depends
 * on the threshold, and every summary says by how much. */
#define SAND_RESPONSE_NTHR 3
extern const double sand_response_factors[SAND_RESPONSE_NTHR];

typedef struct sand_response_opts {
    double threshold;     /* the middle threshold, a displacement [cm] */
    int plane;            /* 1: distance from the plane (origin, normal); 0: from the point origin */
    double origin[3];     /* [cm] */
    double normal[3];     /* the plane's normal, towards the grains */
    size_t skip;          /* nearest grains left out of the slope (the launch) */
    double far_fraction;  /* the far end: this fraction of the grains, farthest first */
    int stop_when_all;    /* stop the run once every grain responded at every threshold */
    /* NULL: displacement from the grain's position at attach. Else a twin
     * of the simulation (the same grains, unpushed), stepped before it at
     * every step by the caller: displacement from the twin's grain now,
     * so that a cake that moves by itself (a compressed cake relaxing)
     * responds only to the push. Not saved in a checkpoint. */
    const sand_sim *baseline;
} sand_response_opts;

/* The summary at one threshold, over the responders past the `skip`
 * nearest grains: the least-squares slope of distance against response
 * time, and the front speed, the inverse slope of time against distance
 * (the times carry the scatter: where they scatter, as in a porous cake,
 * the first is diluted towards 0 and the second is not; on a chain they
 * agree); then the mean and sample scatter of distance / time over the
 * responders among the farthest far_fraction of all grains (from the
 * distance far_from on), the median distance / time over the responders
 * past skip, and the farthest responder's distance / time. Speeds
 * [cm/s]; NAN: undefined. */
typedef struct sand_response_summary {
    double threshold;        /* [cm] */
    size_t n, responded;
    double slope, front;
    double far_mean, far_sd;
    size_t far_n, far_total; /* responders among the far end, its size */
    double far_from;         /* the far end's nearest distance [cm] */
    double median;           /* median distance / time over the responders past skip */
    double end_speed;
    double t_last;           /* the latest response time [s] */
} sand_response_summary;

typedef struct sand_response sand_response;
/* Record the grains' positions now and observe every step from here on;
 * *r is the caller's to free after the simulation is done with it. */
int sand_response_attach(sand_sim *sim, const sand_response_opts *o, sand_response **r);
void sand_response_free(sand_response *r);
size_t sand_response_count(const sand_response *r);
double sand_response_threshold(const sand_response *r, int k);   /* [cm], k < NTHR */
double sand_response_distance(const sand_response *r, size_t grain);
const double *sand_response_x0(const sand_response *r, size_t grain);
double sand_response_time(const sand_response *r, int k, size_t grain); /* since attach [s]; NAN: none */
int sand_response_summarize(const sand_response *r, int k, sand_response_summary *s);

/* Compression of a cake between two walls (obs_compress.c; PD08 sect.
 * 3.1). Every window of `window` steps: the highest and the mean force of
 * the grains pushing the moving wall outwards, the pressure P = highest
 * force / S (S: the cake's initial cross-section), the gap between the
 * walls' surfaces along the axis (spheres: their apexes, PD08's D - 2R),
 * the filling factor in a cylinder of inner_radius on the cake's axis
 * (the grains' centroid at attach) spanning the gap, partial grains
 * counted in part, and its error: the difference from the cylinder one
 * grain radius narrower (PD08). The cross-section ratio A/A0: A the
 * convex hull of the projected centres of the grains that touch anything,
 * grown by a grain radius; its error half the spread of the same ratio
 * between the bare hull and the hull grown by two radii. Attach after
 * sand_sim_prepare (the initial hull needs the contacts). */
typedef struct sand_compress_row {
    double t;             /* [s] */
    double travel;        /* the moving wall's travel [cm] */
    double height;        /* the gap between the walls' surfaces [cm] */
    double force_max, force_mean;   /* on the moving wall [dyn], > 0 compression */
    double force_fixed_mean;        /* on the fixed wall [dyn] */
    double pressure;      /* force_max / S [Pa] */
    double phi, phi_err;  /* inner cylinder */
    double area_ratio, area_ratio_err;
    size_t wall_contacts; /* of the moving wall, at the window's end */
    int on_curve;         /* the moving wall has had start_contacts contacts */
} sand_compress_row;

typedef struct sand_compress_opts {
    size_t moving, fixed;  /* wall indices */
    int axis;              /* 0, 1, 2 */
    size_t window;         /* steps per window (PD08: 10) */
    double area0;          /* S [cm^2]; 0: the initial A (hull grown by a radius; periodic across: the box's) */
    double inner_radius;   /* [cm] (PD08: 6 um) */
    size_t start_contacts; /* the curve starts at this many wall contacts (PD08: 5) */
    double stop_pressure;  /* [Pa] stop the run once on the curve P reaches it; 0: never */
    int (*row)(void *ctx, const sand_compress_row *row); /* each window; non-zero: abort with it */
    void *ctx;
} sand_compress_opts;

typedef struct sand_compress sand_compress;
int sand_compress_attach(sand_sim *sim, const sand_compress_opts *o, sand_compress **c);
double sand_compress_area0(const sand_compress *c);   /* S [cm^2] */
/* 1: the box repeats across the axis (a laterally infinite cake): S is
 * the box's cross-section, the filling factor the whole slab's between
 * the walls (its error: the difference from the slab a grain radius in
 * from each wall), A/A0 = 1. */
int sand_compress_periodic(const sand_compress *c);
void sand_compress_free(sand_compress *c);

/* The compression curve in a shrinking periodic box (obs_box.c; x, y, z
 * periodic): one row each time ln(phi) has grown by dlnphi, with the
 * window's means of the virial pressure (sand_sim_box) and of phi. */
typedef struct sand_boxcomp_row {
    double t;             /* the window's end [s] */
    double length[3];     /* the box at its end [cm] */
    double phi;           /* mean grain volume / box volume */
    double pressure, pressure_sd;   /* mean and sd over the window's steps [Pa] */
    double pressure_kin;  /* mean kinetic part [Pa] */
    size_t contacts;      /* grain-grain contacts at its end */
    double coordination;  /* 2 contacts / grains */
    size_t steps;         /* in the window */
} sand_boxcomp_row;

typedef struct sand_boxcomp_opts {
    double dlnphi;         /* a row each time ln(phi) has grown by this */
    double stop_pressure;  /* [Pa] stop once a row's pressure reaches it; 0: never */
    int (*row)(void *ctx, const sand_boxcomp_row *row); /* non-zero: abort with it */
    void *ctx;
} sand_boxcomp_opts;

typedef struct sand_boxcomp sand_boxcomp;
int sand_boxcomp_attach(sand_sim *sim, const sand_boxcomp_opts *o, sand_boxcomp **c);
void sand_boxcomp_free(sand_boxcomp *c);
/* == end observers == */

/* ================================================================== */
/* Scene builders (build.c): geometry only, as arrays of positions.    */
/* No velocities, no contacts: the simulation takes the positions.      */

/* Pseudo-random numbers for every builder (build_rng.c), independent
 * of libc: xoshiro256** 1.0 (Blackman & Vigna 2018), its state filled
 * from the 64-bit seed by splitmix64 (Steele, Lea & Flood 2014). */
typedef struct sand_rng {
    uint64_t s[4];
} sand_rng;
void sand_rng_seed(sand_rng *g, uint64_t seed);
uint64_t sand_rng_next(sand_rng *g);
/* Uniform in [0, 1) with 53 random bits. */
double sand_rng_uniform(sand_rng *g);
/* A unit vector uniform on the sphere. */
void sand_rng_direction(sand_rng *g, double u[3]);

/* A growable set of spheres: centres x[i] [cm] and radii r[i] [cm], and
 * the seed they were built from (0 for deterministic builders). */
typedef struct sand_grains {
    size_t n, cap;
    double (*x)[3];
    double *r;
    uint64_t seed;
} sand_grains;

void sand_grains_init(sand_grains *g);   /* empty set */
void sand_grains_free(sand_grains *g);   /* frees and empties */
int sand_grains_add(sand_grains *g, const double x[3], double r);
/* Mean of the centres (equal weights) into c. */
void sand_grains_centroid(const sand_grains *g, double c[3]);

/* Every builder below empties *g first, and on error leaves it empty.
 * "Equilibrium distance" is r_i + r_j - delta0 (JKR equilibrium of the
 * pair, sand_pair_init) for the material m. */

/* Grain 1 (r1) at the origin, grain 2 (r2) at (r1 + r2 + gap, b, 0):
 * surface gap `gap` along x and impact parameter b along y, for grain 2
 * moving along -x. r2 = SAND_FLAT: only grain 1 is stored, at
 * (r1 + gap, b, 0), the flat wall being the plane x = 0. */
int sand_build_pair(sand_grains *g, double r1, double r2, double gap,
                    double b);
/* n grains of radius r along +x from the origin, neighbours at the
 * equilibrium distance 2r - delta0. */
int sand_build_chain(sand_grains *g, const sand_material *m, double r,
                     size_t n);
/* Ballistic particle-cluster aggregate of n grains of radius r (PD08
 * sect. 3.1.1): grains arrive one by one on straight lines of uniformly
 * random direction (= a randomly oriented target) at an impact parameter
 * uniform over the disc that covers the aggregate, and stick where they
 * first reach the equilibrium distance of a grain (no restructuring).
 * The first grain sits at the origin. BPCA is the same aggregate.
 * Its density falls with the distance from the centroid (measured, 0.6 um
 * grains, 20,000-grain PCA: phi ~0.28 in the inner 2 um, ~0.19 averaged
 * over the inner 9 um, 0.14 in the shell at 20 um). */
int sand_build_pca(sand_grains *g, const sand_material *m, double r,
                   size_t n, uint64_t seed);
/* Random ballistic deposition: n grains dropped along -z from (x, y)
 * uniform in the square [0, side)^2 (NOT periodic: the square has open
 * edges), each sticking at the equilibrium distance of the first grain
 * it reaches. substrate = 0: the first grain sits at (side/2, side/2, r)
 * and a drop that misses the cake is drawn again (one connected cake).
 * substrate = 1: a drop that misses sticks to the flat floor z = 0 at
 * its equilibrium height r - delta0(grain, flat). */
int sand_build_rbd(sand_grains *g, const sand_material *m, double r,
                   size_t n, double side, int substrate, uint64_t seed);
/* The same, periodic along x (bit 0 of periodic) and/or y (bit 1) with
 * period side: a drop meets the nearest image of every grain, so the
 * cake repeats without seams (a box periodic on those axes, length side,
 * origin 0, holds it: the laterally infinite cake of a laboratory). */
int sand_build_rbd_periodic(sand_grains *g, const sand_material *m, double r, size_t n, double side,
                            int substrate, unsigned periodic, uint64_t seed);
/* Cubic close packing (fcc) of nx*ny*nz cubic cells, 4 grains each,
 * nearest neighbours at 2r - delta0 (lattice constant sqrt(2)(2r-delta0)),
 * cell corner at the origin. seed != 0 turns the block by a uniformly
 * random rotation about its centre; seed = 0 keeps it axis-aligned. */
int sand_build_ccp(sand_grains *g, const sand_material *m, double r,
                   size_t nx, size_t ny, size_t nz, uint64_t seed);

/* A cylinder: centre c (mid-height), axis (any length, normalised on
 * use), diameter and height [cm]. */
typedef struct sand_cylinder {
    double c[3];
    double axis[3];
    double diameter, height;
} sand_cylinder;
/* Keep the grains whose centres lie inside the cylinder (PD08 3.1.1:
 * "removing all grains outside of the desired contour"). */
int sand_grains_cut_cylinder(sand_grains *g, const sand_cylinder *cyl);
/* The same, and kept[k] = the index before the cut of grain k after it
 * (kept: room for g->n entries), so that per-grain data can follow. */
int sand_grains_cut_cylinder_kept(sand_grains *g, const sand_cylinder *cyl, size_t *kept);
/* Filling factor: grain volume inside / cylinder volume.
 * exact = 0: whole grains whose centres lie inside (the paper's count:
 *   291 grains of 0.6 um in its cake give 0.146);
 * exact = 1: the volume of each sphere that lies inside the cylinder,
 *   by quadrature over slices (partial grains counted in part).
 * In both the small lenses where grains overlap by delta0 count twice. */
int sand_grains_filling_factor(const sand_grains *g,
                               const sand_cylinder *cyl, int exact,
                               double *phi);
/* Filling factor of a slab: the grains' volume between lo and hi along
 * axis (0, 1, 2; partial grains in part, exactly) over area (hi - lo),
 * area the slab's cross-section [cm^2] (a box periodic across the axis:
 * its lengths' product). */
int sand_grains_filling_slab(const sand_grains *g, int axis, double lo, double hi, double area, double *phi);
/* == end builders == */

/* ================================================================== */
/* Scenes and outputs (scene.c, output.c).                             */

/* What a scene builds. */
typedef enum {
    SAND_GEOM_PAIR = 0, /* two grains (or a grain and a wall) approaching */
    SAND_GEOM_CHAIN,    /* a straight chain at JKR equilibrium, first displaced */
    SAND_GEOM_PCA,      /* ballistic particle-cluster aggregate (PD08 sect. 3.1) */
    SAND_GEOM_RBD,      /* random ballistic deposition cake */
    SAND_GEOM_CCP,      /* cubic close packed block */
    SAND_GEOM_FILE      /* grains read from an extended XYZ file */
} sand_geometry_kind;

/* Observables written to the time series beside the energies. */
enum {
    SAND_OBS_ENERGIES = 1u << 0,   /* kinetic, potential, dissipated per channel */
    SAND_OBS_WALL_FORCE = 1u << 1, /* force on each wall along its axis [dyn] */
    SAND_OBS_CONTACTS = 1u << 2,   /* number of contacts */
    SAND_OBS_FILLING = 1u << 3,    /* filling factor of the grains between the walls */
    SAND_OBS_RESPONSE = 1u << 4,   /* first-response time of each grain (response.csv) */
    SAND_OBS_COMPRESSION = 1u << 5, /* PD08's compression curve (compression.csv) */
    SAND_OBS_BOX = 1u << 6          /* the periodic box: lengths, virial pressure, filling factor */
};

#define SAND_SCENE_MAX_WALLS 4
#define SAND_SCENE_PATH_MAX 1024

/* A wall: a grain (PD08 uses 100 um ones) or a plane (radius =
 * SAND_FLAT), placed against the grains along a coordinate axis; moved
 * at a prescribed speed (kinematic), or, with a mass, driven by a
 * constant force along the axis against the grains' reaction. The force
 * of the grains on it is recorded. */
typedef struct sand_scene_wall {
    double radius; /* [cm], or SAND_FLAT */
    int axis;      /* 0, 1, 2 = x, y, z */
    int side;      /* -1: below the grains, +1: above them */
    double gap;    /* gap between its surface and the outermost grain [cm] */
    double speed;  /* prescribed speed towards the grains [cm/s] */
    double mass;   /* [g]; > 0: driven (sand_sim_set_wall_mass), speed its initial one */
    double force;  /* applied force towards the grains [dyn] (a driven wall) */
} sand_scene_wall;

/* A fully resolved scene: every field has its value (defaults filled). */
typedef struct sand_scene {
    char name[64];
    char description[256];
    char source[SAND_SCENE_PATH_MAX]; /* the file, or "builtin:NAME" */
    uint64_t seed;
    char material_preset[32]; /* "" when given field by field */
    sand_material mat;
    struct {
        sand_geometry_kind kind;
        double radius;        /* grain radius [cm] (chain, pca, rbd, ccp, file default) */
        /* pair */
        double r1, r2;        /* [cm]; r2 = SAND_FLAT: a flat wall */
        int r2_wall;          /* grain 2 is a fixed wall, not a free grain */
        double speed;         /* relative approach speed [cm/s] */
        double impact;        /* impact parameter [cm] */
        double gap;           /* initial surface gap [cm]; < 0: overlap (in contact) */
        /* chain, pca, rbd */
        long n;               /* number of grains */
        double displacement;  /* chain: first grain pushed in, units of delta0 */
        /* rbd */
        double side;          /* drops fall into the square [0, side)^2 [cm] */
        int substrate;        /* a drop that misses sticks to the floor z = 0 */
        /* ccp */
        long nx, ny, nz;
        int rotate;           /* turn the block by a random rotation (seed) */
        /* pca, rbd, ccp, file: cut to an upright cylinder (0 = no cut) */
        double cut_diameter, cut_height; /* [cm] */
        /* file */
        char path[SAND_SCENE_PATH_MAX];  /* resolved against the scene's dir */
        int path_line;                   /* scene-file line of 'path' */
    } geometry;
    int n_walls;
    sand_scene_wall walls[SAND_SCENE_MAX_WALLS];
    struct {
        unsigned periodic;     /* axes that repeat: bits 0, 1, 2 for x, y, z */
        double length[3];      /* [cm] on each periodic axis (0: not given) */
        double origin[3];      /* [cm] the box's lower corner */
        double strain_rate;    /* [1/s] L(t) = L(0) exp(-rate t) on the periodic axes (0: fixed) */
        int fit;               /* lengths and origin from the grains (scene_run.c: scene_box_fit) */
    } box;
    struct {
        int normal, roll, slide, twist, asperity, damping;
        double h_asp;          /* asperity: deformed volume per area [cm] */
        double yield;          /* asperity: yield strength [dyn/cm^2] */
        double damp_removed;   /* damping: fraction removed ... */
        double damp_periods;   /* ... in this many periods (PD08 sect. 2.3) */
        double damp_c;         /* damping constant [g/s]; > 0 overrides the rule */
    } channels;
    struct {
        double steps_per_period; /* dt = shortest period / this */
        double dt;               /* [s]; > 0 overrides steps_per_period */
        double duration;         /* [s] */
        sand_integrator integrator;
        int allow_coarse;        /* accept a step below the integrator's floor
                                    (sand_sim_set_allow_coarse) */
        double max_steps;        /* refuse a run of more steps than this */
        long threads;            /* sand_sim_set_threads; 0: OMP_NUM_THREADS */
    } time;
    unsigned observers;          /* SAND_OBS_* */
    struct {
        double csv_interval;     /* [s] between time-series rows; 0: every step */
        double xyz_interval;     /* [s] between XYZ frames; 0: no frames */
        int vtp;                 /* ParaView frames too (.vtp, .pvd), at xyz_interval */
        int events;              /* write the event log */
        unsigned event_kinds;    /* which: bits 1u << SAND_EV_* (slips can come
                                    every step from every slipping contact) */
        double response_threshold; /* observer "response": a grain responds when its
                                      displacement first exceeds this [delta0] */
        long response_skip;        /* nearest grains left out of the speed's slope */
        double response_far;       /* the far end: this fraction of the grains */
        long compression_window;   /* observer "compression": steps per window */
        double compression_radius; /* the inner cylinder's radius [cm] */
        long compression_start;    /* wall contacts that start the curve */
        double compression_stop;   /* stop at this pressure [Pa] (0: never) */
        double compression_dlnphi; /* a periodic box: a row per this growth of ln(phi) */
        double checkpoint_interval; /* [s] simulated time between checkpoints (0: none) */
        double checkpoint_wall;    /* [s] wall-clock time between checkpoints (0: none) */
    } output;
} sand_scene;

/* The built-in scenes, named after the paper's experiments: the files
 * scenes/NAME.cfg, compiled in (src/scene_builtin.awk). */
typedef struct sand_scene_builtin {
    const char *name;
    const char *description; /* one line: the scene's description field */
    const char *text;        /* scenes/NAME.cfg, compiled in */
} sand_scene_builtin;
extern const sand_scene_builtin sand_scene_builtins[]; /* ends with name NULL */
const sand_scene_builtin *sand_scene_builtin_find(const char *name);

/* Parse a scene file (libconfig syntax), or the text of a scene whose
 * messages name `source`, then apply overrides "dotted.key=value" (each
 * validated exactly like the file). On error: SAND_EINVAL / SAND_EIO and
 * sand_errmsg() is one line "FILE:LINE: field 'x.y': what was expected". */
int sand_scene_load(sand_scene *s, const char *path, const char *const *sets,
                    int n_sets);
int sand_scene_parse(sand_scene *s, const char *text, const char *source,
                     const char *const *sets, int n_sets);
/* A builtin name, or else a file path. */
int sand_scene_open(sand_scene *s, const char *name_or_path,
                    const char *const *sets, int n_sets);
/* Print the resolved scene, with units, in scene-file syntax. */
int sand_scene_print(const sand_scene *s, FILE *fp);
/* Names of the enum values, as written in scene files and outputs. */
const char *sand_geometry_kind_name(sand_geometry_kind k);
const char *sand_event_kind_name(sand_event_kind k);
/* The channels the scene switches on (SAND_CH_* bits), from the table
 * of scene fields. */
unsigned sand_scene_channels(const sand_scene *s);
/* Set the parameters of the scene's enabled channels on sim (the scene
 * rows bound to the engine's channel table: asperity h and yield, damping
 * removed, periods and c, ...). */
int sand_scene_channel_params(const sand_scene *s, sand_sim *sim);
/* The reference of every scene field, in Markdown (`sand fields`,
 * doc/scene-fields.md). */
int sand_scene_fields_print(FILE *fp);

/* Build the scene (scene_run.c): grains from the builders, walls placed
 * against them, channels, time step; *sim is the caller's to free.
 * Pair: grain 1 at the origin, grain 2 along +x, velocities along x in
 * the centre-of-mass frame (grain 1 alone moves when grain 2 is a wall). */
int sand_scene_build(const sand_scene *s, sand_sim **sim);
/* The scene's channels, their parameters and its time settings
 * (integrator, steps per period, dt) on sim, as sand_scene_build sets them. */
int sand_scene_apply_settings(const sand_scene *s, sand_sim *sim);
/* The scene as a LAMMPS run of sand's contact law (export_lammps.c,
 * `sand export-lammps`; lammps/): dir/scene.cfg, dir/data.sand (grains
 * and wall spheres as atoms, in sand's order) and dir/in.sand (the deck
 * for sand-lammps: sand's masses, dt and skin, walls moving as in the
 * scene, thermo of sand's energy terms and the walls' forces). Planes
 * are refused (no atom stands for them). All three files or none. */
int sand_scene_export_lammps(const sand_scene *s, const char *dir);
/* Build and run a scene, writing into dir (created if missing):
 * scene.cfg (the resolved scene), series.csv, events.csv (output.events),
 * frames.xyz (output.xyz_interval > 0), frames-NNNNNN.vtp and frames.pvd
 * (output.vtp: ParaView), response.csv and soundspeed.csv
 * (observer "response"), compression.csv (observer "compression"), and
 * manifest.txt naming them and the run (a hash of the resolved scene,
 * named in every file's header too). The set is all or nothing: the
 * files are written in dir/.sand-partial/ and moved into dir together
 * once complete, replacing an earlier run's (what its manifest named and
 * this run does not write is removed); on any error none of this run's
 * files appear and dir stays as it was. One run at a time writes into a
 * dir (a lock). The run is refused (SAND_EINVAL) if its duration holds
 * less than one time step, or more than time.max_steps. With
 * output.checkpoint_interval or output.checkpoint_wall, a checkpoint of
 * the whole state is kept in dir/.sand-partial/ (and written when the run
 * is cancelled); resume = 1 continues the unfinished run in dir from it,
 * its outputs the bytes an uninterrupted run writes. */
typedef struct sand_run_opts {
    int progress;                 /* the step count, then a line with an ETA, on stderr */
    int (*cancel)(void *ctx);     /* asked every step, and by the builders and
                                     readers: non-zero stops the run
                                     (SAND_ECANCELED; e.g. a signal arrived) */
    void *cancel_ctx;
    int resume;                   /* continue the unfinished run in dir */
} sand_run_opts;
int sand_scene_run(const sand_scene *s, const char *dir, const sand_run_opts *opt);
/* Whether dir holds a finished run of this very scene: its manifest
 * names the run id s would get (a hash of the resolved scene and the
 * version) and every file it lists is there. sand run --reuse and the
 * studies measure such a run instead of repeating it. */
int sand_scene_done(const sand_scene *s, const char *dir);
/* The scene of the unfinished run in dir (its checkpoint's), to resume. */
int sand_scene_open_unfinished(sand_scene *s, const char *dir);
/* The response observer as the scene defines it (observer "response"):
 * threshold output.response_threshold delta0 of grain 0's pair, distance
 * from wall 0's initial surface, or without walls from grain 0. */
int sand_scene_response_opts(const sand_scene *s, const sand_sim *sim, sand_response_opts *o);
/* The compression observer as the scene defines it (observer
 * "compression"): wall 1 moving (the first with a speed), wall 0 fixed;
 * S the cut cylinder's cross-section, or the cake's initial hull. */
int sand_scene_compress_opts(const sand_scene *s, const sand_sim *sim, sand_compress_opts *o);

/* Output files, written under a temporary name in their directory and
 * renamed into place by sand_file_commit (output.c). A symbolic link is
 * followed (its target replaced); a target that is not a regular file (a
 * device, a FIFO) is written in place, never replaced; a directory is
 * refused. */
typedef struct sand_file {
    FILE *fp;
    char path[SAND_SCENE_PATH_MAX];
    char tmp[SAND_SCENE_PATH_MAX + 32];
    int direct;      /* writing in place: path is not a regular file */
} sand_file;
int sand_file_open(sand_file *f, const char *dir, const char *name);
int sand_file_commit(sand_file *f);   /* close, check, rename */
void sand_file_abort(sand_file *f);   /* close, remove the temporary */
/* Create a directory and its parents (mkdir -p). */
int sand_dir_make(const char *dir);

/* What every output header names. run: the run's id (sand run: a hash
 * of its resolved scene), the same in every file of one run; NULL: none. */
typedef struct sand_output_info {
    const char *scene;
    uint64_t seed;
    const char *source;
    const char *run;
} sand_output_info;

/* CSV: leading "# " lines (sand version, scene, seed, units), then one
 * header row of column names (with units), then rows. pandas:
 * read_csv(f, comment='#'); numpy (whose names=True would take the first
 * comment line for the names): genfromtxt((l for l in open(f) if
 * l[0] != '#'), delimiter=',', names=True). */
int sand_csv_header(FILE *fp, const sand_output_info *info, const char *what,
                    int ncol, const char *const *columns);
int sand_csv_row(FILE *fp, int ncol, const double *values);
/* The event log: time_s,kind,i,j,energy_erg,duration_s,steps. */
int sand_events_header(FILE *fp, const sand_output_info *info);
/* i: a grain; j >= 0: a grain, j < 0: the wall number -1 - j. */
int sand_events_row(FILE *fp, double t, const char *kind, long i, long j,
                    double energy, double duration, uint64_t steps);
/* The event log writer (output.c): writes the header, then one row per
 * event, except that a slip (coalesce = 1) the same contact (i, j) makes
 * on consecutive steps is one row, written when the episode ends: time of
 * its first step, energy summed, duration steps x dt [s]. Events come in
 * step order. close writes the open episodes and frees the log (fp stays
 * open); free drops them. */
typedef struct sand_event_log sand_event_log;
int sand_event_log_open(sand_event_log **log, FILE *fp, const sand_output_info *info, double dt);
int sand_event_log_add(sand_event_log *log, uint64_t step, double t, const char *kind, long i, long j,
                       double energy, int coalesce);
int sand_event_log_close(sand_event_log *log);
void sand_event_log_free(sand_event_log *log);

/* Extended XYZ (xyz.c): one frame with
 * Properties=id:I:1:radius:R:1:pos:R:3:velo:R:3:omega:R:3 and Time=. */
typedef struct sand_xyz_grain {
    long id;
    double radius, pos[3], vel[3], omega[3];
} sand_xyz_grain;
int sand_xyz_write(FILE *fp, const sand_output_info *info, double t, size_t n,
                   const sand_xyz_grain *g);
/* The same in a periodic box (periodic: its axes' bits, length and origin
 * on them): Lattice, Origin and pbc say so (OVITO, ASE); an open axis gets
 * the grains' span and 2 r_max either side. periodic = 0: as above. */
int sand_xyz_write_box(FILE *fp, const sand_output_info *info, double t, size_t n, const sand_xyz_grain *g,
                       unsigned periodic, const double length[3], const double origin[3]);
/* Read the first frame of an extended XYZ file: pos is required; id,
 * radius (else default_radius), velo, omega optional. *g is malloc'd. */
int sand_xyz_read(const char *path, double default_radius, size_t *n,
                  sand_xyz_grain **g);
/* Read the next frame of an XYZ file open in fp (e.g. the frames.xyz of a
 * run): *lineno is the number of its first line (1 at the file's start),
 * advanced past the frame; *t its Time= (NAN if absent). At the end of
 * the file *n = 0 and SAND_OK. Errors name path and line. */
int sand_xyz_read_frame(FILE *fp, const char *path, long *lineno, double default_radius,
                        size_t *n, sand_xyz_grain **g, double *t);
/* == end scenes == */

/* The package version string. */
const char *sand_version(void);

#ifdef __cplusplus
}
#endif
#endif /* SAND_H */
