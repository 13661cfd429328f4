/* sim_springs.c — the rolling, sliding and twisting channels: springs on
 * the contact pointers n1, n2 fixed in the two bodies (W07), each with a
 * limit past which it slips (DT97, W07), and the bookkeeping they share:
 * the loss of a slip by the integrator's own work, and the energy they
 * leave when the contact breaks. */
#include "config.h"
#include <math.h>
#include <string.h>
#include "sim_channel.h"
#include "util_vec3.h"

/* The tangential state of contact c (t->ri, rj, plane set).
 *
 * A plane is the limit r_j -> inf of a wall sphere (not turning, centre
 * x_j). Rolling: R -> r_i and n2 stays the sphere's fixed pointer, -n1 at
 * formation = the plane's normal: xi = r_i (n1 + n2) as for a sphere.
 * Sliding: with P = 1 - n n, zeta = P (r_i n1 - r_j n2), and since
 * x_j - x_i = L n, r_i n1 - r_j n2 = (x_i + r_i n1) - (x_j + r_j n2) + L n,
 * so zeta = P ((x_i + r_i n1) - (x_j + r_j n2)): the grain's contact point
 * relative to the wall's material contact point. For the plane, x_j + r_j
 * n2 -> x_w + sw, sw fixed in the plane at formation (P (x_i - x_w)), and
 * n = -normal is fixed: d = x_i - x_w + r_i n1 - sw, zeta = P d. */
static void springs_state(const sand_sim *sim, const sim_contact *c, sim_tangent *t)
{
    const sand_pair *p = &c->pc->p;
    const sand_contact *q = &c->pub;
    const sand_wall *pl = t->plane;
    double d[3];
    for (int k = 0; k < 3; k++) {
        t->xi[k] = p->R * (q->n1[k] + q->n2[k]);   /* W07: xi = R (n1 + n2) */
        d[k] = pl ? sim->g[c->i].x[k] - pl->x[k] + t->ri * q->n1[k] - c->sw[k]
                  : t->ri * q->n1[k] - t->rj * q->n2[k];
    }
    t->dn = sand_dot3(d, q->n);
    for (int k = 0; k < 3; k++) t->zeta[k] = d[k] - t->dn * q->n[k]; /* W07: sliding displacement */
    t->phi = q->phi;
}

/* Energy dissipated by a slip of a spring k from s_old (the last step,
 * after its slip) through s_pre (this step, before the slip) back to
 * s_new: the work the integrator did on the spring, by its rule (velocity
 * Verlet: the trapezoid k (s_old + s_new)/2 . (s_pre - s_old); symplectic
 * Euler: the left point), minus the rise of its energy. In steady slip
 * this is k s_crit per unit slip (DT97), with no excess from the step's
 * overshoot, for both rules; for an elastic step it is zero for Verlet
 * and Euler's own energy error -k |s_pre - s_old|^2/2 (which the balance
 * then carries, as it does for every elastic step). */
static double slip_loss(const sand_sim *sim, double k, const double s_old[3],
                        const double s_pre[3], const double s_new[3])
{
    double w0 = sim->rule->w_old, w1 = sim->rule->w_new, w = 0, du = 0;
    for (int d = 0; d < 3; d++) {
        w += (w0 * s_old[d] + w1 * s_new[d]) * (s_pre[d] - s_old[d]);
        du += 0.5 * (s_new[d] * s_new[d] - s_old[d] * s_old[d]);
    }
    return k * (w - du);
}

/* ---- rolling ---- */

/* Move both pointers back so that |xi| <= lim, with r_i e_i = r_j e_j so
 * that zeta is unchanged (to first order; repeated for the
 * normalisation). A plane (r_j -> inf): n2 stays, its contact point r_j
 * n2 moves by the limit of -back xi, sw -= back xi. */
static inline void roll_step(const sand_sim *sim, sim_contact *c, sim_tangent *t, double lim)
{
    sand_contact *q = &c->pub;
    double back = 1.0 - lim / sqrt(sand_dot3(t->xi, t->xi));
    for (int k = 0; k < 3; k++) {
        q->n1[k] -= back * t->xi[k] / t->ri;
        if (t->plane) c->sw[k] -= back * t->xi[k];
        else q->n2[k] -= back * t->xi[k] / t->rj;
    }
    sand_normalize3(q->n1);
    if (!t->plane) sand_normalize3(q->n2);
    springs_state(sim, c, t);
}

#define WALK_MAX 4   /* steps of a walk-back at most */

static void roll_back(const sand_sim *sim, sim_contact *c, sim_tangent *t, double lim)
{
    for (int it = 0; it < WALK_MAX && sand_slip_beyond(t->xi, lim, c->pc->p.R); it++) roll_step(sim, c, t, lim);
}

/* The rolling limit (DT97, W07): one lane of sand_springs_roll4. */
static int roll_slip(const sand_sim *sim, sim_contact *c, sim_tangent *t)
{
    sim_contact *cs[4] = {c};
    sim_tangent *ts[4] = {t};
    unsigned slipped[4];
    sand_springs_roll4(sim, cs, ts, 1, slipped);
    return slipped[0] != 0;
}

static double roll_spring(const sim_contact *c, const sim_tangent *t, double s[3])
{
    memcpy(s, t ? t->xi : c->pub.xi, 3 * sizeof *s);
    return c->pc->p.k_roll;
}

static double roll_pot(const sim_contact *c)
{
    return 0.5 * c->pc->p.k_roll * sand_dot3(c->pub.xi, c->pub.xi);
}

/* Torques -dU/dtheta of U = k_r |xi|^2 / 2 (W07): -k_r R n_i x xi; with
 * xi = R (n1 + n2): n1 x xi = R n1 x n2 = -n2 x xi. */
static void roll_force(const sim_contact *restrict c, const sim_tangent *restrict t,
                       double *restrict f, double *restrict ti, double *restrict tj)
{
    (void)t; (void)f;
    const sand_pair *p = &c->pc->p;
    double s = p->k_roll * p->R * p->R, tmp[3];
    sand_cross3(c->pub.n1, c->pub.n2, tmp);
    for (int k = 0; k < 3; k++) {
        ti[k] -= s * tmp[k];
        tj[k] += s * tmp[k];
    }
}

/* ---- sliding ---- */

static int slide_slip(const sand_sim *sim, sim_contact *c, sim_tangent *t)
{
    const sand_pair *p = &c->pc->p;
    sand_contact *q = &c->pub;
    if (!sand_slip_beyond(t->zeta, p->xi_slide, p->R)) return 0;
    /* Sliding limit (W07): move the pointers so that |zeta| = xi_slide,
     * with e_i = -e_j so that xi is unchanged. */
    for (int it = 0; it < 4 && sand_slip_beyond(t->zeta, p->xi_slide, p->R); it++) {
        double f_back = 1.0 - p->xi_slide / sqrt(sand_dot3(t->zeta, t->zeta));
        if (t->plane) {
            /* r_j -> inf: n1's share r_i/(r_i + r_j) -> 0, the plane's
             * contact point takes the whole move: sw += back zeta. */
            for (int k = 0; k < 3; k++) c->sw[k] += f_back * t->zeta[k];
        } else {
            double back = f_back / (t->ri + t->rj);
            for (int k = 0; k < 3; k++) {
                q->n1[k] -= back * t->zeta[k];
                q->n2[k] += back * t->zeta[k];
            }
            sand_normalize3(q->n1);
            sand_normalize3(q->n2);
        }
        springs_state(sim, c, t);
    }
    return 1;
}

static double slide_spring(const sim_contact *c, const sim_tangent *t, double s[3])
{
    memcpy(s, t ? t->zeta : c->pub.zeta, 3 * sizeof *s);
    return c->pc->p.k_slide;
}

static double slide_pot(const sim_contact *c)
{
    return 0.5 * c->pc->p.k_slide * sand_dot3(c->pub.zeta, c->pub.zeta);
}

/* Gradients of U = k_s |P d|^2 / 2, d = r_i n1 - r_j n2, P = 1 - n n:
 * F_j = k_s (d.n)/L zeta = -F_i; T_i = -k_s r_i n1 x zeta,
 * T_j = k_s r_j n2 x zeta (W07 form, exact derivative). A plane: n fixed,
 * d depends on x_i directly: F_i = -k_s zeta (the limit dn/L -> 1); the
 * force on the plane acts at the contact point (its torque about x_w is
 * added when the force is applied, sim_contact.c). */
static void slide_force(const sim_contact *restrict c, const sim_tangent *restrict t,
                        double *restrict f, double *restrict ti, double *restrict tj)
{
    const sand_pair *p = &c->pc->p;
    double s = t->plane ? p->k_slide : p->k_slide * t->dn / t->L, si = p->k_slide * t->ri, tmp[3];
    for (int k = 0; k < 3; k++) f[k] += s * t->zeta[k];
    sand_cross3(c->pub.n1, t->zeta, tmp);
    for (int k = 0; k < 3; k++) ti[k] -= si * tmp[k];
    if (!t->plane) {
        double sj = p->k_slide * t->rj;
        sand_cross3(c->pub.n2, t->zeta, tmp);
        for (int k = 0; k < 3; k++) tj[k] += sj * tmp[k];
    }
}

/* ---- twisting ---- */

static int twist_slip(const sand_sim *sim, sim_contact *c, sim_tangent *t)
{
    (void)sim;
    const sand_pair *p = &c->pc->p;
    if (!(fabs(c->pub.phi) > p->phi_twist)) return 0;
    /* Twisting limit (W07): the angle slips back to phi_crit. */
    c->pub.phi = copysign(p->phi_twist, c->pub.phi);
    t->phi = c->pub.phi;
    return 1;
}

static double twist_spring(const sim_contact *c, const sim_tangent *t, double s[3])
{
    s[0] = t ? t->phi : c->phi_prev;
    s[1] = s[2] = 0.0;
    return c->pc->p.k_twist;
}

static double twist_pot(const sim_contact *c)
{
    return 0.5 * c->pc->p.k_twist * c->phi_prev * c->phi_prev;
}

/* U = k_t phi^2 / 2 with d phi/dt = (w_i - w_j).n: T_i = -k_t phi n. */
static void twist_force(const sim_contact *restrict c, const sim_tangent *restrict t,
                        double *restrict f, double *restrict ti, double *restrict tj)
{
    (void)t; (void)f;
    double s = c->pc->p.k_twist * c->pub.phi;
    for (int k = 0; k < 3; k++) {
        ti[k] -= s * c->pub.n[k];
        tj[k] += s * c->pub.n[k];
    }
}

/* ---- what the three share ---- */

static sim_tangent tangent_of(const sand_sim *sim, const sim_contact *c, double L)
{
    sim_tangent t = {0};
    t.ri = sim->g[c->i].r;
    t.rj = c->pub.j_is_wall ? sim->w[c->j].r : sim->g[c->j].r;
    t.L = L;
    t.plane = sim_plane_of(sim, c);
    return t;
}

void sand_springs_begin(const sand_sim *sim, sim_contact *c, double L, sim_tangent *t, sim_tangent *pre)
{
    *t = tangent_of(sim, c, L);
    springs_state(sim, c, t);
    /* Rolling off is free rolling: nothing holds the pointers at the
     * material points where the contact formed, so they follow the
     * contact (the rolling limit at xi_crit = 0; zeta unchanged). Left
     * to turn with the grains they would tilt by the angle turned, and
     * the sliding spring's lever arm would shrink as r cos(angle): steady
     * sliding lost 0.7 % too little per unit path after 0.17 rad. */
    if ((sim->state & SIM_STATE_POINTERS) && !(sim->channels & SAND_CH_ROLL)) roll_back(sim, c, t, 0.0);
    /* The springs as the drift left them, before any slip. */
    *pre = *t;
}

/* The rolling slips of up to four contacts side by side (each as
 * roll_back to xi_roll, their walk-back steps interleaved): one walk-back is a chain of
 * square roots and divisions each step waits for (a third of the
 * paper-size cake's time late in its compression). */
void sand_springs_roll4(const sand_sim *sim, sim_contact *const c[4], sim_tangent *const t[4], size_t m,
                        unsigned slipped[4])
{
    int walk[4] = {0};
    for (size_t l = 0; l < m; l++) {
        const sand_pair *p = &c[l]->pc->p;
        walk[l] = sand_slip_beyond(t[l]->xi, p->xi_roll, p->R);
        slipped[l] = walk[l] ? SAND_CH_ROLL : 0;
    }
    for (int it = 0; it < WALK_MAX; it++) {
        int any = 0;
        for (size_t l = 0; l < m; l++) {
            if (!walk[l]) continue;
            const sand_pair *p = &c[l]->pc->p;
            roll_step(sim, c[l], t[l], p->xi_roll);
            walk[l] = it + 1 < WALK_MAX && sand_slip_beyond(t[l]->xi, p->xi_roll, p->R);
            any |= walk[l];
        }
        if (!any) break;
    }
}

void sand_springs_finish(const sand_sim *sim, sim_contact *c, sim_tangent *t, const sim_tangent *pre,
                         unsigned taken, double f[3], double ti[3], double tj[3], double loss[SAND_NCHANNELS],
                         unsigned *slipped_out)
{
    sand_contact *q = &c->pub;
    unsigned slipped = *slipped_out & taken;
    for (int m = 0; m < sim->n_spring; m++) {
        int k = sim->on_spring[m];
        if (taken & 1u << k) continue;   /* taken already (sand_springs_roll4) */
        if (sim->rows[k]->slip(sim, c, t)) slipped |= 1u << k;
    }
    if (slipped) {
        /* Each spring's loss by the integrator's own work (slip_loss), from
         * the drift's state to the state after all slips: a slip of one
         * spring moves the pointers of the others too (second order in
         * the slip), and that change is lost as well. A spring that did
         * not slip gives its change to the first one that did. (Nothing
         * is subtracted for Euler's own error of an elastic step, -k
         * |s_pre - s_old|^2/2: in steady slip s_old and s_new sit at the
         * limit and the loss is then k s_crit per unit slip exactly, as
         * DT97 has it; subtracting it over-counted every slipping step by
         * k |slip|^2/2, tests/test-steady-slip.c.) The losses and their
         * events are taken by the caller, in the contacts' order. */
        double D[SAND_NCHANNELS] = {0};
        int first = -1;
        for (int m = 0; m < sim->n_spring; m++) {
            int k = sim->on_spring[m];
            const sim_channel *ch = sim->rows[k];
            double s_old[3], s_pre[3], s_new[3];
            double kk = ch->spring(c, NULL, s_old);
            ch->spring(c, pre, s_pre);
            ch->spring(c, t, s_new);
            D[k] = slip_loss(sim, kk, s_old, s_pre, s_new);
            if (first < 0 && (slipped & 1u << k)) first = k;
        }
        for (int m = 0; m < sim->n_spring; m++) {
            int k = sim->on_spring[m];
            if (!(slipped & 1u << k) && k != first) { D[first] += D[k]; D[k] = 0; }
        }
        for (int m = 0; m < sim->n_spring; m++) {
            int k = sim->on_spring[m];
            if (slipped & 1u << k) loss[k] = D[k];
        }
    }
    *slipped_out = slipped;
    /* The state of this evaluation, the next one's old state; a spring
     * that is off keeps none. */
    c->phi_prev = q->phi;
    static const double zero[3] = {0, 0, 0};
    memcpy(q->xi, (sim->channels & SAND_CH_ROLL) ? t->xi : zero, sizeof q->xi);
    memcpy(q->zeta, (sim->channels & SAND_CH_SLIDE) ? t->zeta : zero, sizeof q->zeta);
    for (int m = 0; m < sim->n_spring; m++)
        sim->rows[sim->on_spring[m]]->force(c, t, f, ti, tj);
}

void sand_springs_update(const sand_sim *sim, sim_contact *c, double L, double f[3], double ti[3],
                         double tj[3], double loss[SAND_NCHANNELS], unsigned *slipped_out)
{
    sim_tangent t, pre;
    sand_springs_begin(sim, c, L, &t, &pre);
    *slipped_out = 0;
    sand_springs_finish(sim, c, &t, &pre, 0, f, ti, tj, loss, slipped_out);
}

/* Over the breaking drift only the old forces acted (weight w_old), over
 * the springs' displacement from the last evaluation to the state the
 * drift left them in (pointers turned, current normal n):
 * W = -w_old k s_old . (s_pre - s_old), as in slip_loss. */
double sand_springs_break(const sand_sim *sim, sim_contact *c, const double n[3])
{
    sand_contact *q = &c->pub;
    sim_tangent t = tangent_of(sim, c, 0.0);
    double n_old[3];
    memcpy(n_old, q->n, sizeof n_old);
    memcpy(q->n, n, sizeof q->n);
    springs_state(sim, c, &t);
    memcpy(q->n, n_old, sizeof q->n);
    double lost = 0.0;
    for (int m = 0; m < sim->n_spring; m++) {
        const sim_channel *ch = sim->rows[sim->on_spring[m]];
        double s_old[3], s_pre[3], W = 0.0;
        double k = ch->spring(c, NULL, s_old);
        ch->spring(c, &t, s_pre);
        for (int d = 0; d < 3; d++) W -= k * s_old[d] * (s_pre[d] - s_old[d]);
        lost += ch->pot(c) - sim->rule->w_old * W;
    }
    return lost;
}

const sim_channel sand_channel_roll = {
    .info = {.name = "roll", .bit = SAND_CH_ROLL,
             .doc = "rolling spring k_r |xi|^2/2, xi = R (n1 + n2), slipping beyond xi_crit (W07, DT97)",
             .has_pot = 1, .has_diss = 1, .event = SAND_EV_ROLL, .event_slips = 1},
    .state = SIM_STATE_POINTERS,
    .slip = roll_slip,
    .spring = roll_spring,
    .force = roll_force,
    .pot = roll_pot,
};

const sim_channel sand_channel_slide = {
    .info = {.name = "slide", .bit = SAND_CH_SLIDE,
             .doc = "sliding spring k_s |zeta|^2/2, slipping beyond xi_slide (W07)",
             .has_pot = 1, .has_diss = 1, .event = SAND_EV_SLIDE, .event_slips = 1},
    .state = SIM_STATE_POINTERS,
    .slip = slide_slip,
    .spring = slide_spring,
    .force = slide_force,
    .pot = slide_pot,
};

const sim_channel sand_channel_twist = {
    .info = {.name = "twist", .bit = SAND_CH_TWIST,
             .doc = "twisting spring k_t phi^2/2, slipping beyond phi_crit (W07)",
             .has_pot = 1, .has_diss = 1, .event = SAND_EV_TWIST, .event_slips = 1},
    .state = SIM_STATE_TWIST,
    .slip = twist_slip,
    .spring = twist_spring,
    .force = twist_force,
    .pot = twist_pot,
};
