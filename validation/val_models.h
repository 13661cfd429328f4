/* val_models.h — the two models the cases compare: the CVODE reference
 * solver (cases_ref.c) and the simulator (sim_pair.c), for two bodies. */
#ifndef SAND_VAL_MODELS_H
#define SAND_VAL_MODELS_H

#include "sand.h"
#include "sandref.h"

/* Reference: v_crit (bisection to 1e-7), restitution at speed v. NAN and
 * sand_errmsg() on failure. damp_c in g/s (0: off). */
int val_ref_config(sandref_config *cfg, const sand_pair *p, double h_asp,
                   double yield, double damp_c);
double val_vcrit_ref(const sand_pair *p, double h_asp, double yield, double damp_c);
double val_restitution_ref(const sand_pair *p, double h_asp, double yield,
                           double damp_c, double v);

/* Simulator settings for a two-body run. */
typedef struct val_simopt {
    double h_asp, yield;   /* asperities (h_asp 0: off) */
    int damping;           /* the default rule, 95 % in 100 periods */
    double spp;            /* steps per period; 0: the default */
    double dt;             /* explicit time step [s]; 0: from spp */
    int allow_coarse;      /* waive the integrator's resolution floor
                              (work-precision studies only) */
    sand_integrator integ;
} val_simopt;
void val_simopt_init(val_simopt *o);

typedef struct val_simcoll {
    int stuck;
    double v_out, e;       /* rebound speed [cm/s], restitution */
    double cpu;            /* seconds */
    uint64_t steps;
    int rc;                /* SAND_OK, or the run's error (message kept) */
    char msg[512];
} val_simcoll;

/* Head-on collision of grain r1 with r2 (SAND_FLAT: a fixed flat wall) at
 * relative speed v [cm/s], starting at a gap of delta0 / 10. */
int val_sim_collide(const sand_pair *p, const val_simopt *o, double v, val_simcoll *out);
/* Bisection on the outcome: v_crit to relative vtol, from a guess. */
double val_sim_vcrit(const sand_pair *p, const val_simopt *o, double guess,
                     double vtol, double *cpu);
/* Vibration of a pair (two grains, or a grain on a fixed flat) released
 * at rest from delta0 + A; mean period over n periods and the fraction
 * of the vibration energy left after them. fn: sampled every step. */
typedef void (*val_sim_sample_fn)(void *ctx, double t, double E_kin, double E_pot);
typedef struct val_simvib {
    double period, fraction_left, cpu;
    int n_periods, rc;
    char msg[512];
} val_simvib;
int val_sim_vibrate(const sand_pair *p, const val_simopt *o, double A,
                    int n_periods, val_sim_sample_fn fn, void *ctx,
                    double sample_dt, val_simvib *out);

#endif
