/* ode.h — the two-body normal-contact ODE and its CVODE setup (internal).
 *
 * State y = (delta, v, D): overlap [cm], its rate v = d delta/dt [cm/s]
 * (> 0 approaching), and the energy D dissipated by the damping [erg].
 *   free flight:  delta' = v,  v' = 0,                    D' = 0
 *   in contact:   delta' = v,  v' = -(F(delta) + c v)/mu,  D' = c v^2
 * (F > 0 repulsive, PD08 eq. 13; damping PD08 eq. 11).
 *
 * Why the overlap, not the contact radius a, is the state: a(t) has a
 * square-root singularity at pull-off (d delta/da = 0 there, so
 * a - a_c ~ sqrt(delta + delta_c) and da/dt diverges), whereas delta(t) is
 * twice continuously differentiable through it (delta'' = -F/mu is
 * continuous; only delta''' ~ (t_c - t)^(-1/2) diverges). Integrating delta
 * keeps the state and the pull-off root function delta + delta_c regular;
 * CVODE's error control shortens the steps in the small region where the
 * higher derivatives grow, and F(delta) comes from the reference's own
 * inversion (curve.c), well conditioned in the signed variable w there.
 * Measured (tests/test-ref-events.c, rtol 1e-10): the contact time touch ->
 * pull-off agrees with a quadrature of d delta/|v| to ~1e-9 relative, also
 * at 1.01 v_crit where the pull-off speed is small; the energy left at
 * pull-off equals E_hyst to 1e-15 and the rebound speed carries only the
 * global energy drift (~5e-8 per collision at rtol 1e-10).
 *
 * Method: CVODE Adams-Moulton (variable order up to 12). The motion is a
 * non-stiff oscillation on one time scale, where Adams takes long steps at
 * high order and, unlike BDF, adds no numerical damping that would show up
 * as an energy drift. Newton iteration with a 3x3 direct solver (ode.c),
 * not functional iteration, whose convergence dF/d delta -> -infinity at
 * pull-off limits; measured (bench/PROFILE.md), a fixed-point corrector
 * takes 43-47 % more steps at rtol 1e-10 and 1e-12. */
#ifndef SANDREF_ODE_H
#define SANDREF_ODE_H

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>
#include "curve.h"
#include "sandref.h"

enum { REF_DELTA = 0, REF_V = 1, REF_D = 2, REF_NEQ = 3 };

typedef enum {
    REF_ROOTS_TOUCH,    /* free flight: g = delta, rising */
    REF_ROOTS_CONTACT,  /* contact: g0 = v (both ways), g1 = delta + delta_c, falling,
                           g2 = delta - delta_lim, rising (the JKR limit) */
    REF_ROOTS_NONE
} ref_roots;

typedef struct ref_ode {
    const sandref_config *cfg;
    ref_curve curve;
    double mu, c;
    double delta_lim;   /* SANDREF_COMPRESSION_MAX R: the model's limit */
    int in_contact;
    ref_roots roots;
    SUNContext sunctx;
    void *cvode;
    N_Vector y, atol;
    SUNMatrix A;
    SUNLinearSolver LS;
    double offset;      /* CVODE's first component is delta - offset */
    double t_stop;      /* the time limit */
    long nsteps_done, nrhs_done;  /* counts before the last restart */
    char cv_msg[256];   /* the last CVODE error message */
} ref_ode;

/* Create the integrator at (t0, y0) with the absolute tolerance scales
 * for delta, v and D, and the time limit. CVODE integrates delta - offset
 * (its relative tolerance then refers to the excursion about the offset:
 * delta0 for a vibration, 0 for a collision); every y[] passed in or out
 * here holds delta itself. */
SANDREF_INTERNAL int sandref_internal_ode_init(ref_ode *o, const sandref_config *cfg,
                                               double offset, double t0,
                                               const double y0[REF_NEQ],
                                               const double scale[REF_NEQ], double t_stop);
SANDREF_INTERNAL void sandref_internal_ode_free(ref_ode *o);
/* Restart at a discontinuity (touch, asperity loss, pull-off) from
 * (t, y) with the given phase, roots and time limit. */
SANDREF_INTERNAL int sandref_internal_ode_restart(ref_ode *o, double t, const double y[REF_NEQ],
                                                  int in_contact, ref_roots roots,
                                                  double t_stop);
/* Advance to tout, or to the first root before it. *root: -1 none, else
 * the index of the root found; *dir its direction (+1 rising, -1 falling). */
SANDREF_INTERNAL int sandref_internal_ode_advance(ref_ode *o, double tout, double *t,
                                                  double y[REF_NEQ], int *root, int *dir);
SANDREF_INTERNAL void sandref_internal_ode_stats(ref_ode *o, long *nsteps, long *nrhs);

/* Contact energy V(delta) relative to touch (curve.c). */
SANDREF_INTERNAL double sandref_internal_ode_energy(ref_ode *o, double delta);

#endif
