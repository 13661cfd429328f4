/* test-ref-events.c — event times and energies of a collision against an
 * independent quadrature along the undamped path (test-ref-indep.h):
 *   contact time  t_c = int |v|^-1 d delta  (touch -> max -> pull-off),
 *   max compression: V(delta_max) = E_in,
 *   rebound: v_out^2 = v^2 - 2 E_hyst / mu.
 * This measures that integrating in delta through the square-root
 * singularity of a(delta) at pull-off keeps the event time and energy
 * accurate (ode.h). */
#include "config.h"
#include <float.h>
#include <math.h>
#include "sandref.h"
#include "tap.h"
#include "test-ref-indep.h"

static void check_pair(double r2, double vfac, int *ntests)
{
    (void)ntests;
    sand_material m;
    sand_material_preset("silica", &m);
    sand_pair p;
    sand_pair_init(&p, &m, 0.6e-4, r2);
    const char *geo = isinf(r2) ? "flat" : "equal";
    indep q;
    indep_init(&q, &p);
    double Eh = indep_E_hyst(&q);
    double vc = sqrt(2.0 * Eh / p.mu);
    double v = vfac * vc;
    sandref_config c;
    sandref_config_init(&c, &p);
    c.rtol = 1e-10;
    sandref_result r;
    int rc = sandref_collide(&c, v, &r);
    tap_ok(rc == 0 && r.outcome == SANDREF_BOUNCE && r.n_events == 4 &&
           r.events[0].kind == SANDREF_EV_TOUCH && r.events[1].kind == SANDREF_EV_MAXCOMP &&
           r.events[2].kind == SANDREF_EV_PULLOFF && r.events[3].kind == SANDREF_EV_END,
           "%s, %g v_crit: events touch, max-compression, pull-off, end", geo, vfac);
    double E_in = 0.5 * p.mu * v * v;
    double xm = indep_x_max(&q, E_in);
    double t_c = indep_path(&q, q.x_touch, -1) + indep_path(&q, q.x_break, -1);
    double t_up = indep_path(&q, q.x_touch, -1);
    /* Tolerances: global error ~ n_steps x rtol ~ 1e-8 (test-ref-energy);
     * the quadrature is good to 1e-12. */
    tap_close(r.t_touch, p.delta0 / v, 1e-12, "touch time = gap / v (free flight)");
    tap_close(r.events[1].t - r.t_touch, t_up, 1e-8, "time to maximum compression vs quadrature");
    tap_close(r.t_contact, t_c, 1e-8, "contact time (touch to pull-off) vs quadrature");
    tap_close(r.delta_max, indep_delta(&q, xm), 1e-9, "maximum compression: V(delta_max) = E_in");
    /* CVODE places a root within ttol = 100 uround (|t| + |h|) in time
     * (cvode.c, cvRcheck3), |h| <= t: in the overlap the rebound speed
     * times that, above 1e-12 of delta_c from ~30 v_crit. */
    double ttol = 100.0 * DBL_EPSILON * 2.0 * r.events[2].t;
    double tol_pull = fmax(1e-12, fabs(r.v_out) * ttol / p.delta_c);
    tap_close(r.events[2].delta, -p.delta_c, tol_pull, "pull-off at delta = -delta_c (tol: the root's place)");
    /* The rebound carries the energy error (<= 10 rtol per step,
     * test-ref-energy) on a smaller energy: dv/v = dE / (2 E_out). */
    double E_out = 0.5 * p.mu * (v * v - vc * vc);
    tap_close(r.v_out, sqrt(v * v - vc * vc), 5.0 * r.n_steps * c.rtol * E_in / E_out,
              "rebound speed sqrt(v^2 - 2 E_hyst/mu), tol from the energy drift bound");
    tap_close(r.E_break, Eh, 1e-9, "energy left at pull-off = E_hyst (quadrature)");
    tap_diag("%s %g v_crit: t_contact %.12g s, quadrature %.12g s; %ld steps", geo, vfac, r.t_contact, t_c, r.n_steps);
}

int main(void)
{
    int n = 0;
    tap_plan(4 * 8);
    check_pair(0.6e-4, 1.01, &n);      /* close to threshold: slow at pull-off */
    check_pair(0.6e-4, 2.0, &n);
    check_pair(0.6e-4, 30.0, &n);
    check_pair(SAND_FLAT, 1.5, &n);
    return tap_done();
}
