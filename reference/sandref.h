/* sandref.h — the reference solver: the head-on collision of two spheres,
 * or of a sphere and a flat wall, along the line of centres, integrated
 * with SUNDIALS CVODE with root functions for the contact events.
 *
 * It shares only the material constants with libsand (struct sand_pair:
 * R, mu, E*, F_c, a0, delta0, delta_c, k_n; and the constant formulas
 * sand_asperity_energy and sand_pair_damping). Its JKR curve and its
 * overlap -> contact-radius inversion are its own (curve.c), so that the
 * simulator and the reference can disagree.
 *
 * Conventions as in sand.h: cgs units; delta > 0 is compression; v is the
 * relative normal speed d delta/dt (> 0 approaching). The contact forms at
 * delta = 0 and breaks at delta = -delta_c.
 */
#ifndef SANDREF_H
#define SANDREF_H

#include "sand.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One run's settings. Fill with sandref_config_init, then change fields. */
typedef struct sandref_config {
    sand_pair pair;   /* material constants of the pair (sand_pair_init) */
    double h_asp;     /* asperity deformed volume per unit area [cm]; 0 = off */
    double yield;     /* yield strength for the asperities [dyn/cm^2] */
    double damp_c;    /* linear normal damping F = -c v in contact [g/s]; 0 = off */
    double rtol;      /* CVODE relative tolerance, in [1e-14, 1e-3] */
    double atol;      /* absolute tolerance in units of the run's natural
                         scales (overlap: delta_c or the amplitude; speed:
                         the impact speed or amplitude * omega; energy: the
                         initial energy); 0 = equal to rtol */
    double t_max;     /* time limit [s]; 0 = automatic: 3 gap/v + 1000 periods
                         for a collision, 10 (N + 1) periods for a vibration */
    double gap;       /* initial gap before touch [cm]; 0 = automatic (delta0) */
} sandref_config;

/* Defaults: no asperities, no damping, rtol 1e-10, automatic atol, t_max, gap. */
int sandref_config_init(sandref_config *cfg, const sand_pair *pair);
/* Check every field; on failure the message (sand_errmsg) names it. */
int sandref_config_check(const sandref_config *cfg);

/* Where the model holds. JKR, like Hertz, treats each surface as the
 * paraboloid z = r^2 / 2R and the bodies as half-spaces, i.e. a contact
 * radius a << R. At a compression delta the Hertz radius is sqrt(delta R);
 * delta <= R/4 keeps it <= R/2, where the paraboloid is within
 * a^2 / 4R^2 = 6 % of the sphere at the contact's edge (less for the larger
 * body of an unequal pair). A run whose compression passes it stops with
 * SAND_EINVAL: at 1e7 cm/s on a flat the compression reached 27 R. */
#define SANDREF_COMPRESSION_MAX 0.25
/* The impact speed whose compression reaches SANDREF_COMPRESSION_MAX R
 * without dissipation, sqrt(2 V(R/4) / mu) on the reference's own curve
 * [cm/s]; asperities and damping only lower the compression, so every
 * slower impact stays within. NAN if the pair itself is beyond it. */
double sandref_speed_max(const sand_pair *p);
/* The critical damping constant 2 sqrt(mu k_n) [g/s]: the largest damp_c
 * accepted (PD08's damping, 95 % in 100 periods, is 2.4e-3 of it). Beyond
 * it the contact no longer oscillates (a vibration has no periods), and
 * the overdamped motion is stiff, which the Adams method (ode.h) is not
 * made for: measured for the 0.6 um silica pair, a collision takes 200
 * CVODE steps at 1, 1400 at 10, 8700 at 100 times critical, reaches the
 * automatic time limit at 1000, and at 1e300 g/s the corrector failed. */
double sandref_damp_max(const sand_pair *p);

/* ------------------------------------------------------------------ */
/* Events of one run.                                                  */

typedef enum {
    SANDREF_EV_TOUCH = 0,    /* contact formed at delta = 0 (asperity loss applied) */
    SANDREF_EV_MAXCOMP = 1,  /* maximum compression, v = 0 while compressing */
    SANDREF_EV_TURN = 2,     /* turning point on the tension side, v = 0 */
    SANDREF_EV_PULLOFF = 3,  /* contact broken at delta = -delta_c */
    SANDREF_EV_END = 4       /* end of the run */
} sandref_event_kind;

typedef struct sandref_event {
    sandref_event_kind kind;
    double t;       /* [s] from the start of the run */
    double delta;   /* overlap [cm] */
    double v;       /* relative normal speed d delta/dt [cm/s] (after the
                       asperity loss for a touch) */
} sandref_event;

#define SANDREF_MAX_EVENTS 16
const char *sandref_event_name(sandref_event_kind kind);

typedef enum { SANDREF_STICK = 0, SANDREF_BOUNCE = 1 } sandref_outcome;

typedef struct sandref_result {
    sandref_outcome outcome;
    double v_in;       /* impact speed [cm/s] */
    double v_out;      /* rebound speed after pull-off [cm/s]; 0 when stuck */
    double e;          /* coefficient of restitution v_out / v_in */
    double t_touch;    /* time of touch [s] */
    double t_contact;  /* touch to pull-off [s]; touch to the first tension
                          turning point when stuck */
    double delta_max;  /* maximum compression [cm] */
    double delta_turn; /* overlap at the tension turning point [cm] (stuck) */
    /* Energy bookkeeping [erg]: E_in = E_kin + E_el + E_asp + E_damp + E_break + E_err */
    double E_scale;    /* E_in + |V(delta0)|, the largest kinetic energy the run can
                          reach: the scale of the integration error (a slow
                          sticking impact has E_in << the contact's energies) */
    double E_in;       /* kinetic energy at the start, mu v_in^2 / 2 */
    double E_kin;      /* kinetic energy at the end */
    double E_el;       /* contact elastic energy at the end (zero at touch) */
    double E_asp;      /* dissipated by the asperities at touch */
    double E_damp;     /* dissipated by the damping, integral of c v^2 dt */
    double E_break;    /* elastic energy left in the contact at pull-off */
    double E_err;      /* the residual of the balance above */
    int n_events;
    sandref_event events[SANDREF_MAX_EVENTS];
    long n_steps;      /* CVODE steps taken */
    long n_rhs;        /* right-hand-side evaluations */
} sandref_result;

/* One collision at impact speed v > 0 [cm/s], from a gap (cfg->gap) to the
 * outcome: bounce (contact broken, then free flight for as long as the
 * approach took) or stick (the first turning point on the tension side,
 * which without a source of energy the contact can never pass again). */
int sandref_collide(const sandref_config *cfg, double v, sandref_result *res);

/* ------------------------------------------------------------------ */
/* Critical sticking velocity: bisection on the outcome.               */

typedef struct sandref_vcrit_result {
    double v_crit;     /* midpoint of the final bracket [cm/s] */
    double v_stick;    /* largest speed found to stick */
    double v_bounce;   /* smallest speed found to bounce */
    int n_collisions;
} sandref_vcrit_result;

/* Bisect until (v_bounce - v_stick) <= vtol * v_bounce (vtol in [1e-12, 0.1];
 * the CLI's default 1e-6); v_crit, the midpoint, is then within vtol/2 of
 * the threshold, plus the integration error (energy drift ~ 10 rtol per
 * step, ~1e-8 relative per collision at rtol 1e-10, i.e. ~5e-9 in v). */
int sandref_vcrit(const sandref_config *cfg, double vtol, sandref_vcrit_result *res);

/* ------------------------------------------------------------------ */
/* Vibration of a pair released at rest from delta0 + amplitude.       */

typedef struct sandref_sample {
    double t;        /* [s] */
    double delta;    /* [cm] */
    double v;        /* [cm/s] */
    double E_kin;    /* [erg] */
    double E_pot;    /* contact energy above the equilibrium, V(delta) - V(delta0) */
    double E_damp;   /* dissipated so far */
} sandref_sample;

typedef void (*sandref_sample_fn)(void *ctx, const sandref_sample *s);

typedef struct sandref_vibration {
    double period;        /* mean interval between successive maximum compressions [s] */
    double period_first;  /* the first such interval [s] */
    double period_small;  /* 2 pi sqrt(mu / k_n) of the pair, for comparison [s] */
    int n_periods;        /* periods completed (turning points / 2) */
    double E0;            /* vibration energy at release, V(delta0 + A) - V(delta0) */
    double E_end;         /* vibration energy after n_periods (at a turning point) */
    double t_end;         /* time of that turning point [s] */
    double fraction_left; /* E_end / E0 */
    double E_damp;        /* dissipated by the damping up to t_end */
    double E_err;         /* E0 - E_end - E_damp: the balance residual */
    int broken;           /* 1 if the contact broke (amplitude too large) */
    long n_steps, n_rhs;
} sandref_vibration;

/* Release at rest from delta0 + amplitude [cm] (delta0 + amplitude >
 * -delta_c, amplitude != 0) and integrate n_periods periods, a period being
 * two successive turning points of the same kind. If fn is not NULL it is
 * called samples_per_period times per small-amplitude period and at the end. */
int sandref_vibrate(const sandref_config *cfg, double amplitude, int n_periods,
                    int samples_per_period, sandref_sample_fn fn, void *ctx,
                    sandref_vibration *res);

/* ------------------------------------------------------------------ */
/* The reference's own JKR curve (curve.c), in terms of the overlap.   */

/* Contact radius on the stable branch for delta >= -delta_c [cm], by a
 * safeguarded Newton iteration in y = sqrt(a/a0) (curve.h). */
double sandref_curve_radius(const sand_pair *p, double delta);
/* Normal force F(delta) [dyn], > 0 repulsive (PD08 eq. 13). */
double sandref_curve_force(const sand_pair *p, double delta);
/* Contact energy V(delta) = int_0^delta F d delta' [erg] (PD08 eq. 16). */
double sandref_curve_energy(const sand_pair *p, double delta);

#ifdef __cplusplus
}
#endif
#endif /* SANDREF_H */
