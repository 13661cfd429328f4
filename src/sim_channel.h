/* sim_channel.h — a contact channel: one row of the channel table
 * (sim_channels.c), its public description and the functions that are its
 * physics. Every function is optional (NULL: the channel does not take
 * part in that stage); what a row fills says what the channel is, and so
 * what the contact's life (sim_contact.c) does with it:
 *   a force along the normal, conservative: normal, pot, pot_break, exact.
 *       Forming, breaking and the steps it asks for are made exact: the
 *       potential's difference replaces the integrator's work; on break
 *       pot_break is what breaking dissipates.
 *   a force along the normal, dissipative: normal alone. The work the
 *       integrator does against it is its loss (also over the forming and
 *       breaking steps, with no force before touch or after break).
 *   a spring with a limit: slip, spring, force, pot (sim_springs.c). A slip
 *       loses what the integrator's work put in beyond the spring's energy;
 *       on break its energy, less its work over the last drift, is lost.
 *   a loss at first contact: touch_loss, taken from the relative normal
 *       motion after the step (asperity).
 * The energy sums, series columns, event names and parameters
 * (sim_energy.c, sim_channels.c, sim.c) are read from the rows. Not
 * installed. */
#ifndef SAND_SIM_CHANNEL_H
#define SAND_SIM_CHANNEL_H

#include "sim_internal.h"

/* State the integrator evolves for a channel during the drift. */
enum {
    SIM_STATE_POINTERS = 1u << 0, /* n1, n2 turn with their grains (W07) */
    SIM_STATE_TWIST = 1u << 1     /* phi integrates the relative spin about n */
};

/* Whether a spring's displacement s is beyond its limit lim (R: the
 * pair's reduced radius). A test of |s| <= lim alone failed on round-off
 * after a walk-back to the limit and ran its cap of four steps in 2/3 of
 * the slips (21 % of the paper-size cake's run): within SLIP_TOL R of the
 * limit counts as at it, 3e-12 of silica's xi_crit (8 A, R = 0.3 um); the
 * walk-back's second step lands there. */
#define SLIP_TOL 1e-14
static inline int sand_slip_beyond(const double s[3], double lim, double R)
{
    double l = lim + SLIP_TOL * R;
    return s[0] * s[0] + s[1] * s[1] + s[2] * s[2] > l * l;
}

/* Whether the step from delta_prev to delta is near touch: its change
 * exceeds the smaller overlap (sim_normal.c). The smaller by a comparison,
 * not fmin (a libm call per contact here): the same answer for every
 * input, NaN included (a NaN change compares false either way). */
static inline int sand_near_touch(double delta_prev, double delta)
{
    double lo = delta < delta_prev ? delta : delta_prev;
    return lo < fabs(delta - delta_prev);
}

/* The tangential state of one contact at one evaluation (sim_springs.c). */
typedef struct sim_tangent {
    double ri, rj, L;    /* radii, distance of the centres */
    const sand_wall *plane; /* the plane of a grain-plane contact, or NULL */
    double xi[3];        /* rolling displacement R (n1 + n2) (W07) */
    double zeta[3];      /* sliding displacement (W07) */
    double dn;           /* normal part of r_i n1 - r_j n2 (before projection) */
    double phi;          /* twisting angle */
} sim_tangent;

typedef struct sim_channel {
    sand_channel_info info;  /* the public part (sand.h); at most SIM_MAX_PARAMS parameters */
    unsigned state;          /* SIM_STATE_* it needs */
    /* The pair constants it needs, into pc (at prepare). */
    void (*pair)(const sand_sim *sim, sim_pairc *pc);
    /* Its force along the normal [dyn] (> 0 repulsive) at overlap delta;
     * keeps what it needs in c (and touches nothing else: contacts are
     * evaluated in parallel). */
    double (*normal)(const sand_sim *sim, sim_contact *c, double delta);
    /* Potential energy held in c at its last evaluation [erg], measured
     * from the contact's formation. */
    double (*pot)(const sim_contact *c);
    /* Conservative normal force: the potential at the breaking overlap,
     * and whether the step from delta_prev to delta is to be made exact
     * (the integrator's work replaced by the potential's difference). */
    double (*pot_break)(const sim_contact *c);
    int (*exact)(double delta_prev, double delta);
    /* Spring with a limit: bring it back to its limit (returns 1 if it
     * slipped; t follows); its stiffness, returned, and displacement s
     * in state t (t NULL: at the last evaluation); its force (on j: f;
     * on i: -f) and torques on i and j at state t. */
    int (*slip)(const sand_sim *sim, sim_contact *c, sim_tangent *t);
    double (*spring)(const sim_contact *c, const sim_tangent *t, double s[3]);
    void (*force)(const sim_contact *restrict c, const sim_tangent *restrict t,
                  double *restrict f, double *restrict ti, double *restrict tj);
    /* Loss at touch [erg] for the kinetic energy E_kin of the relative
     * normal motion (capped by E_kin by the caller). */
    double (*touch_loss)(const sand_sim *sim, const sim_contact *c, double E_kin);
} sim_channel;

/* The rows, indexed by sand_channel_id (sim_channels.c). */
SAND_INTERNAL extern const sim_channel *const sand_channel_rows[SAND_NCHANNELS];

/* The rows themselves, each in the file of its physics. */
SAND_INTERNAL extern const sim_channel sand_channel_normal;   /* sim_normal.c */
SAND_INTERNAL extern const sim_channel sand_channel_roll;     /* sim_springs.c */
SAND_INTERNAL extern const sim_channel sand_channel_slide;    /* sim_springs.c */
SAND_INTERNAL extern const sim_channel sand_channel_twist;    /* sim_springs.c */
SAND_INTERNAL extern const sim_channel sand_channel_asperity; /* sim_asperity.c */
SAND_INTERNAL extern const sim_channel sand_channel_damping;  /* sim_damping.c */

/* The channels switched on, grouped by what they do (at prepare). */
SAND_INTERNAL void sand_channels_prepare(sand_sim *sim);

/* The JKR roots of contacts k .. k + m - 1 (m <= SAND_ROOT_LANES;
 * sim_normal.c) at the overlaps of sim->pre, into sim->pre[].y: bit for
 * bit the root the normal channel finds from each contact's last one, or
 * 0 where that search falls back (no last root, near pull-off, beyond the
 * break). In the lanes sim->lanes names. */
SAND_INTERNAL void sand_jkr_roots(const sand_sim *sim, sim_pre *pre, size_t k, size_t m);
/* The same in the given lanes (SAND_LANES_*): 0 if this build or
 * processor has none such (tests/test-jkr-roots.c holds each to the
 * scalar ones); and the fastest this processor has. */
SAND_INTERNAL int sand_jkr_roots_lanes(const sand_sim *sim, sim_pre *pre, size_t k, size_t m, int lanes);
SAND_INTERNAL int sand_root_lanes_best(void);

/* The springs of contact c (sim_springs.c; at least one spring channel
 * on): slips (the bits of the channels that slipped, into *slipped, and
 * each one's loss into loss[channel]; the caller takes them and their
 * events), and the forces and torques added to f (on j), ti, tj. L: the
 * distance of the centres. Touches c alone: contacts are evaluated in
 * parallel. */
SAND_INTERNAL void sand_springs_update(const sand_sim *sim, sim_contact *c, double L, double f[3],
                                       double ti[3], double tj[3], double loss[SAND_NCHANNELS],
                                       unsigned *slipped);
/* sand_springs_update in parts, for contacts taken side by side: begin
 * (the state the drift left, into t and its copy pre), the rolling slips
 * of up to four contacts (slipped[l]: SAND_CH_ROLL or 0; only when the
 * rolling channel is the first spring on), and finish (the other slips,
 * the losses, the forces; taken: the channels whose slips were taken
 * already, their bits in *slipped). */
SAND_INTERNAL void sand_springs_begin(const sand_sim *sim, sim_contact *c, double L, sim_tangent *t,
                                      sim_tangent *pre);
SAND_INTERNAL void sand_springs_roll4(const sand_sim *sim, sim_contact *const c[4], sim_tangent *const t[4], size_t m,
                                      unsigned slipped[4]);
SAND_INTERNAL void sand_springs_finish(const sand_sim *sim, sim_contact *c, sim_tangent *t, const sim_tangent *pre,
                                       unsigned taken, double f[3], double ti[3], double tj[3],
                                       double loss[SAND_NCHANNELS], unsigned *slipped);
/* The energy the springs of contact c leave when it breaks after a drift
 * to the normal n: their energy at the last evaluation less the work
 * they did over the drift by the integrator's rule (only the old forces
 * acted). */
SAND_INTERNAL double sand_springs_break(const sand_sim *sim, sim_contact *c, const double n[3]);

#endif
