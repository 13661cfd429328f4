/* contact.c — one contact: normal JKR force, damping, the rolling, sliding
 * and twisting springs with their inelastic limits, contact formation and
 * breaking, and the energy corrections that make those two events exact. */
#include "config.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "sim_internal.h"

static inline double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static inline void normalize3(double a[3])
{
    double s = 1.0 / sqrt(dot3(a, a));
    a[0] *= s; a[1] *= s; a[2] *= s;
}

/* Turn n by the rotation w dt with the Cayley map (orthogonal, second
 * order): n' = n + 2/(1+|b|^2) (b x n + b x (b x n)), b = w dt / 2. */
void sim_rotate(double n[3], const double w[3], double dt)
{
    double b[3] = {0.5 * dt * w[0], 0.5 * dt * w[1], 0.5 * dt * w[2]};
    double bn[3], bbn[3];
    cross3(b, n, bn);
    cross3(b, bn, bbn);
    double s = 2.0 / (1.0 + dot3(b, b));
    for (int k = 0; k < 3; k++) n[k] += s * (bn[k] + bbn[k]);
}

/* The same map as a matrix: A = s ([b]x + b b^T - |b|^2 1), so that
 * n' = n + A n (A = R - 1 keeps the small turn's digits). */
void sim_rotation(double A[9], const double w[3], double dt)
{
    double b0 = 0.5 * dt * w[0], b1 = 0.5 * dt * w[1], b2 = 0.5 * dt * w[2];
    double bb = b0 * b0 + b1 * b1 + b2 * b2, s = 2.0 / (1.0 + bb);
    A[0] = s * (b0 * b0 - bb); A[1] = s * (b0 * b1 - b2); A[2] = s * (b0 * b2 + b1);
    A[3] = s * (b1 * b0 + b2); A[4] = s * (b1 * b1 - bb); A[5] = s * (b1 * b2 - b0);
    A[6] = s * (b2 * b0 - b1); A[7] = s * (b2 * b1 + b0); A[8] = s * (b2 * b2 - bb);
}

int sim_event_push(sand_sim *sim, sand_event_kind kind, size_t i, size_t j,
                   int j_is_wall, double energy)
{
    if (!(sim->ev_mask & (1u << kind))) return SAND_OK;
    int rc = sim_grow((void **)&sim->ev, &sim->capev, sim->nev + 1, sizeof *sim->ev);
    if (rc) return rc;
    /* events name the grains by the indices the user knows */
    sim->ev[sim->nev++] = (sand_event){kind, sim->t, sim->step, sim->id[i],
                                       j_is_wall ? j : sim->id[j], j_is_wall, energy};
    return SAND_OK;
}

/* A velocity correction of contact c's relative normal motion; sign: the
 * direction of motion (-1 approaching, +1 separating) if it is at rest. */
static sim_fix fix_of(const sim_contact *c, double sign)
{
    sim_fix f = {0};
    f.i = c->i; f.j = c->j; f.j_is_wall = c->pub.j_is_wall;
    memcpy(f.n, c->pub.n, sizeof f.n);
    f.mu = c->pc->mu;
    f.pc = c->pc;
    f.sign = sign;
    return f;
}

static int fix_push(sand_sim *sim, const sim_fix *f)
{
    int rc = sim_grow((void **)&sim->fix, &sim->capfix, sim->nfix + 1, sizeof *sim->fix);
    if (rc) return rc;
    sim->fix[sim->nfix++] = *f;
    return SAND_OK;
}

/* Velocities of the two bodies of a contact. */
static inline const double *vel_j(const sand_sim *sim, size_t j, int wall)
{
    return wall ? sim->w[j].v : sim->g[j].v;
}

static inline const double *pos_j(const sand_sim *sim, size_t j, int wall)
{
    return wall ? sim->w[j].x : sim->g[j].x;
}

/* Weights of the old and new force in the work the integrator does over
 * one drift: velocity Verlet is the trapezoid rule, symplectic Euler the
 * left point (the kick before the drift). */
static inline void work_weights(const sand_sim *sim, double *w0, double *w1)
{
    if (sim->integ == SAND_INT_EULER) { *w0 = 1.0; *w1 = 0.0; }
    else { *w0 = 0.5; *w1 = 0.5; }
}

/* The plane of a contact, or NULL (a grain or a wall sphere). */
static inline const sand_wall *plane_of(const sand_sim *sim, const sim_contact *c)
{
    return c->pub.j_is_wall && sim->w[c->j].is_plane ? &sim->w[c->j] : NULL;
}

/* Tangential spring energies of a contact (W07): rolling k_r |xi|^2 / 2,
 * sliding k_s |zeta|^2 / 2, twisting k_t phi^2 / 2.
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
static inline void tangential_state(const sand_sim *sim, const sim_contact *c, double ri, double rj,
                                    double *Ur, double *Us, double *Ut, double xi[3],
                                    double zeta[3], double *dn_out)
{
    const sand_pair *p = &c->pc->p;
    const sand_contact *q = &c->pub;
    const sand_wall *pl = plane_of(sim, c);
    double d[3];
    for (int k = 0; k < 3; k++) {
        xi[k] = p->R * (q->n1[k] + q->n2[k]);   /* W07: xi = R (n1 + n2) */
        d[k] = pl ? sim->g[c->i].x[k] - pl->x[k] + ri * q->n1[k] - c->sw[k]
                  : ri * q->n1[k] - rj * q->n2[k];
    }
    double dn = dot3(d, q->n);
    *dn_out = dn;
    for (int k = 0; k < 3; k++) zeta[k] = d[k] - dn * q->n[k]; /* W07: sliding displacement */
    *Ur = 0.5 * p->k_roll * dot3(xi, xi);
    *Us = 0.5 * p->k_slide * dot3(zeta, zeta);
    *Ut = 0.5 * p->k_twist * q->phi * q->phi;
}

/* Energy dissipated by a slip of a spring k from s_old (the last step,
 * after its slip) through s_pre (this step, before the slip) back to
 * s_new: the work the integrator did on the spring, by the trapezoid rule
 * k (s_old + s_new)/2 . (s_pre - s_old), minus the rise of its energy.
 * In steady slip this is k s_crit per unit slip (DT97), with no excess
 * from the step's overshoot; for an elastic step it would be zero. */
static double slip_loss(const sand_sim *sim, double k, const double s_old[3],
                        const double s_pre[3], const double s_new[3])
{
    double w0, w1, w = 0, du = 0;
    work_weights(sim, &w0, &w1);   /* symplectic Euler: the left point */
    for (int d = 0; d < 3; d++) {
        w += (w0 * s_old[d] + w1 * s_new[d]) * (s_pre[d] - s_old[d]);
        du += 0.5 * (s_new[d] * s_new[d] - s_old[d] * s_old[d]);
    }
    return k * (w - du);
}

/* Forces and torques of the contact at its current state; the pointers
 * have been turned with the grains. Returns the events it emits through
 * sim. fi, ti: force/torque on i; fj, tj: on j (a wall's are recorded). */
static int contact_tangential(sand_sim *sim, sim_contact *c, double ri, double rj,
                              double L, double f[3], double ti[3], double tj[3])
{
    const sand_pair *p = &c->pc->p;
    sand_contact *q = &c->pub;
    unsigned ch = sim->channels;
    double Ur, Us, Ut, xi[3], zeta[3], dn;
    const int plane = plane_of(sim, c) != NULL;
    sim->counts.tangential_evals++;
    tangential_state(sim, c, ri, rj, &Ur, &Us, &Ut, xi, zeta, &dn);
    int rc = SAND_OK;

    /* The springs as the drift left them, before any slip. */
    double xi_pre[3], zeta_pre[3], phi_pre = q->phi;
    memcpy(xi_pre, xi, sizeof xi_pre);
    memcpy(zeta_pre, zeta, sizeof zeta_pre);
    unsigned slipped = 0;
    if ((ch & SAND_CH_ROLL) && dot3(xi, xi) > p->xi_roll * p->xi_roll) {
        /* Rolling limit (DT97, W07): move both pointers back so that
         * |xi| = xi_crit, with r_i e_i = r_j e_j so that zeta is unchanged
         * (to first order; repeated for the normalisation). */
        for (int it = 0; it < 4 && dot3(xi, xi) > p->xi_roll * p->xi_roll; it++) {
            double back = 1.0 - p->xi_roll / sqrt(dot3(xi, xi));
            /* A plane (r_j -> inf): n2 stays, its contact point r_j n2
             * moves by the limit of -back xi, sw -= back xi. */
            for (int k = 0; k < 3; k++) {
                q->n1[k] -= back * xi[k] / ri;
                if (plane) c->sw[k] -= back * xi[k];
                else q->n2[k] -= back * xi[k] / rj;
            }
            normalize3(q->n1);
            if (!plane) normalize3(q->n2);
            tangential_state(sim, c, ri, rj, &Ur, &Us, &Ut, xi, zeta, &dn);
        }
        slipped |= SAND_CH_ROLL;
    }
    if ((ch & SAND_CH_SLIDE) && dot3(zeta, zeta) > p->xi_slide * p->xi_slide) {
        /* Sliding limit (W07): move the pointers so that |zeta| = xi_slide,
         * with e_i = -e_j so that xi is unchanged. */
        for (int it = 0; it < 4 && dot3(zeta, zeta) > p->xi_slide * p->xi_slide; it++) {
            double f_back = 1.0 - p->xi_slide / sqrt(dot3(zeta, zeta));
            if (plane) {
                /* r_j -> inf: n1's share r_i/(r_i + r_j) -> 0, the plane's
                 * contact point takes the whole move: sw += back zeta. */
                for (int k = 0; k < 3; k++) c->sw[k] += f_back * zeta[k];
            } else {
                double back = f_back / (ri + rj);
                for (int k = 0; k < 3; k++) {
                    q->n1[k] -= back * zeta[k];
                    q->n2[k] += back * zeta[k];
                }
                normalize3(q->n1);
                normalize3(q->n2);
            }
            tangential_state(sim, c, ri, rj, &Ur, &Us, &Ut, xi, zeta, &dn);
        }
        slipped |= SAND_CH_SLIDE;
    }
    if ((ch & SAND_CH_TWIST) && fabs(q->phi) > p->phi_twist) {
        /* Twisting limit (W07): the angle slips back to phi_crit. */
        q->phi = copysign(p->phi_twist, q->phi);
        Ut = 0.5 * p->k_twist * q->phi * q->phi;
        slipped |= SAND_CH_TWIST;
    }
    if (slipped) {
        /* Each spring's loss by the integrator's own work (slip_loss), from
         * the drift's state to the state after all slips: a slip of one
         * spring moves the pointers of the others too (second order in
         * the slip), and that change is lost as well. The part of
         * slip_loss an elastic step would have (Euler's own error; zero
         * for Verlet) is not a loss. A spring that did not slip gives its
         * change to the first one that did. */
        double o[3] = {c->phi_prev, 0, 0}, b[3] = {phi_pre, 0, 0}, a[3] = {q->phi, 0, 0};
        double D[3] = {0, 0, 0};
        if (ch & SAND_CH_ROLL)
            D[0] = slip_loss(sim, p->k_roll, q->xi, xi_pre, xi) - slip_loss(sim, p->k_roll, q->xi, xi_pre, xi_pre);
        if (ch & SAND_CH_SLIDE)
            D[1] = slip_loss(sim, p->k_slide, q->zeta, zeta_pre, zeta) -
                   slip_loss(sim, p->k_slide, q->zeta, zeta_pre, zeta_pre);
        if (ch & SAND_CH_TWIST)
            D[2] = slip_loss(sim, p->k_twist, o, b, a) - slip_loss(sim, p->k_twist, o, b, b);
        static const unsigned bit[3] = {SAND_CH_ROLL, SAND_CH_SLIDE, SAND_CH_TWIST};
        int first = (slipped & SAND_CH_ROLL) ? 0 : (slipped & SAND_CH_SLIDE) ? 1 : 2;
        for (int m = 0; m < 3; m++)
            if (!(slipped & bit[m]) && m != first) { D[first] += D[m]; D[m] = 0; }
        if (slipped & SAND_CH_ROLL) {
            sim->e.diss_roll += D[0];
            sim->counts.roll_slips++;
            if ((rc = sim_event_push(sim, SAND_EV_ROLL, c->i, c->j, q->j_is_wall, D[0]))) return rc;
        }
        if (slipped & SAND_CH_SLIDE) {
            sim->e.diss_slide += D[1];
            sim->counts.slide_slips++;
            if ((rc = sim_event_push(sim, SAND_EV_SLIDE, c->i, c->j, q->j_is_wall, D[1]))) return rc;
        }
        if (slipped & SAND_CH_TWIST) {
            sim->e.diss_twist += D[2];
            sim->counts.twist_slips++;
            if ((rc = sim_event_push(sim, SAND_EV_TWIST, c->i, c->j, q->j_is_wall, D[2]))) return rc;
        }
    }
    c->phi_prev = q->phi;
    memcpy(q->xi, xi, sizeof xi);
    memcpy(q->zeta, zeta, sizeof zeta);
    c->Ur = (ch & SAND_CH_ROLL) ? Ur : 0.0;
    c->Us = (ch & SAND_CH_SLIDE) ? Us : 0.0;
    c->Ut_w = (ch & SAND_CH_TWIST) ? Ut : 0.0;

    double tmp[3];
    if (ch & SAND_CH_ROLL) {
        /* Torques -dU/dtheta of U = k_r |xi|^2 / 2 (W07): -k_r R n_i x xi;
         * with xi = R (n1 + n2): n1 x xi = R n1 x n2 = -n2 x xi. */
        double s = p->k_roll * p->R * p->R;
        cross3(q->n1, q->n2, tmp);
        for (int k = 0; k < 3; k++) {
            ti[k] -= s * tmp[k];
            tj[k] += s * tmp[k];
        }
    }
    if (ch & SAND_CH_SLIDE) {
        /* Gradients of U = k_s |P d|^2 / 2, d = r_i n1 - r_j n2, P = 1 - n n:
         * F_j = k_s (d.n)/L zeta = -F_i; T_i = -k_s r_i n1 x zeta,
         * T_j = k_s r_j n2 x zeta (W07 form, exact derivative). */
        /* A plane: n fixed, d depends on x_i directly: F_i = -k_s zeta
         * (the limit dn/L -> 1); the force on the plane acts at the
         * contact point (its torque about x_w is added in apply). */
        double s = plane ? p->k_slide : p->k_slide * dn / L, si = p->k_slide * ri;
        for (int k = 0; k < 3; k++) f[k] += s * zeta[k];
        cross3(q->n1, zeta, tmp);
        for (int k = 0; k < 3; k++) ti[k] -= si * tmp[k];
        if (!plane) {
            double sj = p->k_slide * rj;
            cross3(q->n2, zeta, tmp);
            for (int k = 0; k < 3; k++) tj[k] += sj * tmp[k];
        }
    }
    if (ch & SAND_CH_TWIST) {
        /* U = k_t phi^2 / 2 with d phi/dt = (w_i - w_j).n: T_i = -k_t phi n. */
        double s = p->k_twist * q->phi;
        for (int k = 0; k < 3; k++) {
            ti[k] -= s * q->n[k];
            tj[k] += s * q->n[k];
        }
    }
    return SAND_OK;
}

/* Apply a force pair to the grains / wall: f on j, -f on i. */
static inline void apply(sand_sim *sim, const sim_contact *c, const double f[3],
                         const double ti[3], const double tj[3])
{
    const sand_contact *q = &c->pub;
    sand_grain *gi = &sim->g[c->i];
    for (int k = 0; k < 3; k++) { gi->f[k] -= f[k]; gi->t[k] += ti[k]; }
    if (q->j_is_wall) {
        sand_wall *w = &sim->w[c->j];
        for (int k = 0; k < 3; k++) { w->f[k] += f[k]; w->t[k] += tj[k]; }
        if (w->is_plane) {
            /* a plane's torque about its point x: f acts at the contact
             * point x_i + (r_i - delta) n, on the plane */
            double arm[3], tmp[3];
            for (int k = 0; k < 3; k++) arm[k] = gi->x[k] + (gi->r - q->delta) * q->n[k] - w->x[k];
            cross3(arm, f, tmp);
            for (int k = 0; k < 3; k++) w->t[k] += tmp[k];
        }
    } else {
        sand_grain *gj = &sim->g[c->j];
        for (int k = 0; k < 3; k++) { gj->f[k] += f[k]; gj->t[k] += tj[k]; }
    }
}

/* Geometry of a pair: unit normal from i to j, distance, overlap. */
static inline double pair_geometry(const sand_sim *sim, size_t i, size_t j, int wall,
                                   double n[3], double *L)
{
    const double *xi = sim->g[i].x, *xj = pos_j(sim, j, wall);
    if (wall && sim->w[j].is_plane) {
        /* A plane: n = -normal, L = the centre's height above it,
         * delta = r_i - L (the limit of r_i + r_j - |x_j - x_i|). */
        const double *np = sim->w[j].normal;
        double h = (xi[0] - xj[0]) * np[0] + (xi[1] - xj[1]) * np[1] + (xi[2] - xj[2]) * np[2];
        n[0] = -np[0]; n[1] = -np[1]; n[2] = -np[2];
        *L = h;
        return sim->g[i].r - h;
    }
    double rj = wall ? sim->w[j].r : sim->g[j].r;
    double d[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
    double l = sqrt(dot3(d, d));
    *L = l;
    double s = l > 0 ? 1.0 / l : 0.0;
    n[0] = d[0] * s; n[1] = d[1] * s; n[2] = d[2] * s;
    return sim->g[i].r + rj - l;
}

/* Relative normal velocity u = (v_j - v_i).n (> 0 separating). */
static inline double rel_normal_velocity(const sand_sim *sim, size_t i, size_t j,
                                         int wall, const double n[3])
{
    const double *vi = sim->g[i].v, *vj = vel_j(sim, j, wall);
    return (vj[0] - vi[0]) * n[0] + (vj[1] - vi[1]) * n[1] + (vj[2] - vi[2]) * n[2];
}

/* The contact radius on the stable JKR branch, warm-started from the
 * contact's previous y = sqrt(a/a0): Newton on PD08 eq. 15 written as
 * g(y) = y^4 - 2y/3 - delta R/a0^2 = 0, convex and increasing for
 * y > 6^(-1/3), converges in two or three steps from the last step's
 * root. Near pull-off (g' small) or from a cold start, the foundation's
 * sand_jkr_radius, which is built to be robust there. */
static double jkr_radius_warm(const sand_pair *p, double delta, double *y_io)
{
    double y = *y_io, w = delta * p->R / (p->a0 * p->a0);
    if (y > 0) {
        for (int it = 0; it < 8; it++) {
            double y3 = y * y * y, dg = 4.0 * y3 - 2.0 / 3.0;
            if (dg < 0.5) break;                  /* near pull-off: fall back */
            double step = (y3 * y - 2.0 / 3.0 * y - w) / dg;
            y -= step;
            if (fabs(step) <= 1e-15 * y) {
                *y_io = y;
                return p->a0 * y * y;
            }
        }
    }
    double a;
    if (sand_jkr_radius(p, delta, &a)) a = sand_jkr_radius_break(p);
    *y_io = sqrt(a / p->a0);
    return a;
}

/* Normal force, damping and tangential springs of contact c at overlap
 * delta (normal n, distance L); accumulates forces and energies. */
static int contact_force(sand_sim *sim, sim_contact *c, double delta, double L)
{
    sand_contact *q = &c->pub;
    const sim_pairc *pc = c->pc;
    unsigned ch = sim->channels;
    double ri = sim->g[c->i].r, rj = q->j_is_wall ? sim->w[c->j].r : sim->g[c->j].r;
    double f[3], ti[3] = {0, 0, 0}, tj[3] = {0, 0, 0};
    double F = 0.0, Fd = 0.0;
    q->delta = delta;
    if (ch & SAND_CH_NORMAL) {
        /* Stable JKR branch a(delta) (PD08 eq. 15 inverted), F(a) eq. 13:
         * F = 4 F_c ((a/a0)^3 - (a/a0)^(3/2)) = 4 F_c y^3 (y^3 - 1), y^2 = a/a0.
         * The potential V(a) is evaluated only when asked (contact_energy). */
        double a = jkr_radius_warm(&pc->p, delta, &c->y);
        double y3 = c->y * c->y * c->y;
        q->a = a;
        F = 4.0 * pc->p.Fc * y3 * (y3 - 1.0);
        sim->counts.normal_evals++;
    }
    if (ch & SAND_CH_DAMPING) {
        /* PD08 eq. 11: F = -c v_z along the normal: resists d delta/dt = -u. */
        double u = rel_normal_velocity(sim, c->i, c->j, q->j_is_wall, q->n);
        Fd = -pc->c_damp * u;
    }
    q->F_n = F;
    c->Fd = Fd;
    double Ft = F + Fd;
    for (int k = 0; k < 3; k++) f[k] = Ft * q->n[k];
    if (ch & SAND_CH_TANGENTIAL) {
        int rc = contact_tangential(sim, c, ri, rj, L, f, ti, tj);
        if (rc) return rc;
    }
    apply(sim, c, f, ti, tj);
    c->Fn_prev = F;
    c->delta_prev = delta;
    c->Ut = c->Ur + c->Us + c->Ut_w;
    return SAND_OK;
}

/* Remove contact k (swap with the last), fixing back-pointers. */
static void contact_remove(sand_sim *sim, size_t k)
{
    sim_contact *c = &sim->c[k];
    if (c->pub.j_is_wall) sim->wnb_c[c->nb] = -1;
    else sim->nb_c[c->nb] = -1;
    size_t last = sim->nc - 1;
    if (k != last) {
        sim->c[k] = sim->c[last];
        sim_contact *m = &sim->c[k];
        if (m->pub.j_is_wall) sim->wnb_c[m->nb] = (long)k;
        else sim->nb_c[m->nb] = (long)k;
    }
    sim->nc--;
}

static const sim_pairc *pair_of(const sand_sim *sim, size_t i, size_t j, int wall)
{
    int ti = sim->g[i].type;
    return wall ? &sim->pgw[j * (size_t)sim->ntypes + ti]
                : &sim->pgg[(size_t)ti * sim->ntypes + sim->g[j].type];
}

/* Create a contact between i and j (entry nb of the neighbour list). */
static sim_contact *contact_new(sand_sim *sim, size_t i, size_t j, int wall, long nb,
                                const double n[3], double delta)
{
    if (sim_grow((void **)&sim->c, &sim->capc, sim->nc + 1, sizeof *sim->c)) return NULL;
    size_t k = sim->nc++;
    sim_contact *c = &sim->c[k];
    memset(c, 0, sizeof *c);
    /* Orient the contact from the lower to the higher user index (the
     * internal order is spatial, cells.c): the same i, j and normal as
     * without the reordering. */
    double s = 1.0;
    if (!wall && sim->id[i] > sim->id[j]) {
        size_t t = i; i = j; j = t;
        s = -1.0;
    }
    c->pc = pair_of(sim, i, j, wall);
    c->nb = nb;
    c->i = i;
    c->j = j;
    c->pub.i = sim->id[i];
    c->pub.j = wall ? j : sim->id[j];
    c->pub.j_is_wall = wall;
    c->pub.t_made = sim->t;
    c->pub.delta = delta;
    c->delta_prev = delta;
    for (int d = 0; d < 3; d++) {
        c->pub.n[d] = s * n[d];
        c->pub.n1[d] = s * n[d];     /* pointers unstretched: xi = zeta = 0 */
        c->pub.n2[d] = -s * n[d];
    }
    if (wall && sim->w[j].is_plane) {
        /* the plane's contact point under the grain: sw = P (x_i - x_w) */
        const double *np = sim->w[j].normal, *xw = sim->w[j].x, *xg = sim->g[i].x;
        double h = (xg[0] - xw[0]) * np[0] + (xg[1] - xw[1]) * np[1] + (xg[2] - xw[2]) * np[2];
        for (int d = 0; d < 3; d++) c->sw[d] = xg[d] - xw[d] - h * np[d];
    }
    if (wall) sim->wnb_c[nb] = (long)k;
    else sim->nb_c[nb] = (long)k;
    return c;
}

/* A new contact during the run: touch detected at delta >= 0 after a
 * drift from delta_prev < 0 with no force between the two. The exact
 * dynamics gained -V(delta) from the snap onto the JKR branch; the
 * integrator credited its own share of the new force. The difference,
 * and the asperity loss at touch, are applied after the step. */
static int contact_form(sand_sim *sim, size_t i, size_t j, int wall, long nb,
                        const double n[3], double delta, double L)
{
    /* Overlap before the drift: positions minus the drift velocity. */
    double dt = sim->dt;
    const double *xi = sim->g[i].x, *xj = pos_j(sim, j, wall);
    const double *vi = sim->g[i].v, *vj = vel_j(sim, j, wall);
    double rj = wall ? sim->w[j].r : sim->g[j].r;
    double d0[3];
    for (int k = 0; k < 3; k++) d0[k] = (xj[k] - dt * vj[k]) - (xi[k] - dt * vi[k]);
    double delta_prev = wall && sim->w[j].is_plane
        ? sim->g[i].r + dot3(d0, sim->w[j].normal)   /* r_i - height before the drift */
        : sim->g[i].r + rj - sqrt(dot3(d0, d0));
    double u_touch = rel_normal_velocity(sim, i, j, wall, n);

    sim_contact *c = contact_new(sim, i, j, wall, nb, n, delta);
    if (!c) return SAND_ENOMEM;
    int rc = contact_force(sim, c, delta, L);
    if (rc) return rc;
    sim->counts.made++;
    rc = sim_event_push(sim, SAND_EV_MADE, c->i, c->j, wall, 0.0);
    if (rc) return rc;

    double w0, w1;
    work_weights(sim, &w0, &w1);
    /* The damping force acted over the second part of the step only. */
    sim->e.diss_damping += w1 * c->Fd * (delta - delta_prev);
    sim_fix f = fix_of(c, -1.0);
    /* Exact work from touch to delta is -V(delta); the integrator's is
     * -w1 F (delta - delta_prev). */
    f.dE = (sim->channels & SAND_CH_NORMAL)
        ? -sim_contact_energy(c) + w1 * c->Fn_prev * (delta - delta_prev) : 0.0;
    if ((sim->channels & SAND_CH_ASPERITY) && u_touch < 0) {
        /* Asperity loss at first contact (PD08 eqs. 7-10), shared model:
         * E_kin of the relative normal motion at touch, loss capped by it. */
        double E_kin = 0.5 * f.mu * u_touch * u_touch;
        double E = sand_asperity_energy(&c->pc->p, sim->h_asp, sim->yield, E_kin);
        f.E_asp = E < E_kin ? E : E_kin;
        f.asperity = 1;
    }
    if (u_touch * u_touch > c->pc->u2_fast && u_touch < 0) {
        /* Too fast for dt even after the asperity loss? (impact.c) */
        double E_kin = 0.5 * f.mu * u_touch * u_touch - f.E_asp;
        if (E_kin > 0.5 * f.mu * c->pc->u2_fast) return sim_impact_stop(sim, c, u_touch, E_kin);
    }
    if (f.dE != 0.0 || f.asperity) return fix_push(sim, &f);
    return SAND_OK;
}

/* A contact breaks at delta < -delta_c after a drift from delta_prev: the
 * exact work from delta_prev to -delta_c is V(delta_prev) - E_hyst; the
 * integrator's is -w0 F_prev (delta - delta_prev). The elastic energy left,
 * E_hyst plus the tangential springs', is dissipated by breaking. */
/* Work the tangential springs did on the grains over the breaking drift,
 * by the integrator's rule: only the old forces acted (weight w0), over
 * the springs' displacement from the last evaluation to the state the
 * drift left them in (pointers turned, current normal n):
 * W = -w0 sum k s_old . (s_pre - s_old), as in slip_loss. The springs'
 * energy at the last evaluation minus W is what breaking dissipates. */
static double tangential_break_work(const sand_sim *sim, sim_contact *c, const double n[3],
                                    double w0)
{
    const sand_pair *p = &c->pc->p;
    sand_contact *q = &c->pub;
    unsigned ch = sim->channels;
    double ri = sim->g[c->i].r, rj = q->j_is_wall ? sim->w[c->j].r : sim->g[c->j].r;
    double n_old[3], Ur, Us, Ut, xi[3], zeta[3], dn, W = 0.0;
    memcpy(n_old, q->n, sizeof n_old);
    memcpy(q->n, n, sizeof q->n);
    tangential_state(sim, c, ri, rj, &Ur, &Us, &Ut, xi, zeta, &dn);
    memcpy(q->n, n_old, sizeof q->n);
    for (int k = 0; k < 3; k++) {
        if (ch & SAND_CH_ROLL) W -= p->k_roll * q->xi[k] * (xi[k] - q->xi[k]);
        if (ch & SAND_CH_SLIDE) W -= p->k_slide * q->zeta[k] * (zeta[k] - q->zeta[k]);
    }
    if (ch & SAND_CH_TWIST) W -= p->k_twist * c->phi_prev * (q->phi - c->phi_prev);
    return w0 * W;
}

static int contact_break(sand_sim *sim, size_t k, double delta, const double n[3])
{
    sim_contact *c = &sim->c[k];
    sand_contact *q = &c->pub;
    double w0, w1;
    work_weights(sim, &w0, &w1);
    double lost = c->pc->E_hyst * ((sim->channels & SAND_CH_NORMAL) ? 1.0 : 0.0) + c->Ut;
    if (sim->channels & SAND_CH_TANGENTIAL) lost -= tangential_break_work(sim, c, n, w0);
    sim->e.diss_break += lost;
    sim->counts.broken++;
    int rc = sim_event_push(sim, SAND_EV_BROKEN, c->i, c->j, q->j_is_wall, lost);
    if (rc) return rc;
    if (sim->channels & SAND_CH_NORMAL) {
        sim_fix f = fix_of(c, 1.0);
        /* The impulse along the current line of centres (the contact's n
         * is the last evaluation's): off it, the fix would exert a torque
         * about the pair's centre of mass and change angular momentum. */
        memcpy(f.n, n, sizeof f.n);
        /* V at the last evaluation (the contact radius is still its) */
        f.dE = (sim_contact_energy(c) - c->pc->E_hyst) + w0 * c->Fn_prev * (delta - c->delta_prev);
        rc = fix_push(sim, &f);
        if (rc) return rc;
    }
    contact_remove(sim, k);
    return SAND_OK;
}

/* The damping work over the last drift, by the integrator's rule. */
static inline void damping_account(sand_sim *sim, sim_contact *c, double Fd_prev,
                                   double Fd, double delta_prev, double delta)
{
    double w0, w1;
    work_weights(sim, &w0, &w1);
    sim->e.diss_damping += (w0 * Fd_prev + w1 * Fd) * (delta - delta_prev);
    (void)c;
}

/* Open neighbour-list entries that now overlap become contacts: during
 * the run by contact_form (event, energy fixes, fast-impact check), at
 * t = 0 (initial) silently. Grain pairs first, then grain-wall pairs. */
static int contacts_scan(sand_sim *sim, int initial)
{
    for (size_t i = 0, w = 0; i < sim->n || w < sim->nw;) {
        int wall = i >= sim->n;
        size_t e0 = wall ? sim->wnb_start[w] : sim->nb_start[i];
        size_t e1 = wall ? sim->wnb_start[w + 1] : sim->nb_start[i + 1];
        for (size_t e = e0; e < e1; e++) {
            if ((wall ? sim->wnb_c[e] : sim->nb_c[e]) >= 0) continue;
            size_t a = wall ? sim->wnb_i[e] : i, b = wall ? w : sim->nb_j[e];
            double L, n[3];
            double delta = pair_geometry(sim, a, b, wall, n, &L);
            if (delta < 0) continue;
            if (initial) {
                if (!contact_new(sim, a, b, wall, (long)e, n, delta)) return SAND_ENOMEM;
            } else {
                int rc = contact_form(sim, a, b, wall, (long)e, n, delta, L);
                if (rc) return rc;
            }
        }
        if (wall) w++; else i++;
    }
    return SAND_OK;
}

int sim_contacts_update(sand_sim *sim)
{
    int rc;
    int damp = (sim->channels & SAND_CH_DAMPING) != 0;
    /* Existing contacts: break, or force. */
    for (size_t k = 0; k < sim->nc;) {
        sim_contact *c = &sim->c[k];
        sand_contact *q = &c->pub;
        double L, n[3];
        double delta = pair_geometry(sim, c->i, c->j, q->j_is_wall, n, &L);
        if (delta < -c->pc->p.delta_c) {
            if (damp) {
                /* The damping force acted over the first part of the step. */
                double w0, w1;
                work_weights(sim, &w0, &w1);
                sim->e.diss_damping += w0 * c->Fd * (delta - c->delta_prev);
            }
            rc = contact_break(sim, k, delta, n);
            if (rc) return rc;
            continue;
        }
        memcpy(q->n, n, sizeof n);
        double delta_prev = c->delta_prev, Fd_prev = c->Fd, Fn_prev = c->Fn_prev;
        /* Near touch (the step's overlap change exceeds the smaller
         * overlap), the JKR force curves over a step (Hertz-like F'' ~
         * delta^-1/2 for a fast impact): the trapezoid work Verlet does
         * there is off by ~0.1 F(h) h, h = |d delta|. The touch fix makes
         * the entering step exact; without the same on the way out a fast
         * impact gained up to 1 % (e = 1.009 at 100 m/s). So such a step
         * is made exact too: V(delta_prev) - V(delta) replaces the
         * trapezoid work (Verlet only: Euler's kinetic change is not its
         * left-point work). One comparison on other steps. */
        int near_touch = (sim->channels & SAND_CH_NORMAL) && sim->integ == SAND_INT_VERLET &&
                         fmin(delta, delta_prev) < fabs(delta - delta_prev);
        double V_prev = near_touch ? sim_contact_energy(c) : 0.0;
        rc = contact_force(sim, c, delta, L);
        if (rc) return rc;
        if (damp) damping_account(sim, c, Fd_prev, c->Fd, delta_prev, delta);
        if (near_touch) {
            double w0, w1;
            work_weights(sim, &w0, &w1);
            sim_fix f = fix_of(c, delta > delta_prev ? -1.0 : 1.0);
            f.dE = (V_prev - sim_contact_energy(c)) + (w0 * Fn_prev + w1 * c->Fn_prev) * (delta - delta_prev);
            if ((rc = fix_push(sim, &f))) return rc;
        }
        k++;
    }
    return contacts_scan(sim, 0);
}

int sim_contacts_initial(sand_sim *sim)
{
    /* Contacts present at t = 0 form silently: no loss, no event. */
    sim->nc = 0;
    return contacts_scan(sim, 1);
}

/* Change the relative normal velocity of a pair so that the kinetic
 * energy of its relative normal motion changes by dE (momentum conserved;
 * a wall, being kinematic, takes no impulse and does work instead). */
static void pair_kick(sand_sim *sim, const sim_fix *f, double u_new)
{
    double u = rel_normal_velocity(sim, f->i, f->j, f->j_is_wall, f->n);
    double du = u_new - u;
    sand_grain *gi = &sim->g[f->i];
    if (f->j_is_wall) {
        /* dv_i = -du n; the wall's reaction does work -m du (n . v_wall). */
        const double *vw = sim->w[f->j].v;
        for (int k = 0; k < 3; k++) gi->v[k] -= du * f->n[k];
        sim->e.work_walls += -gi->m * du * dot3(f->n, vw);
    } else {
        sand_grain *gj = &sim->g[f->j];
        double J = f->mu * du;      /* impulse on j along n */
        for (int k = 0; k < 3; k++) {
            gi->v[k] -= J / gi->m * f->n[k];
            gj->v[k] += J / gj->m * f->n[k];
        }
    }
}

int sim_fixes_apply(sand_sim *sim)
{
    for (size_t k = 0; k < sim->nfix; k++) {
        const sim_fix *f = &sim->fix[k];
        double u = rel_normal_velocity(sim, f->i, f->j, f->j_is_wall, f->n);
        double dE = f->dE;
        if (f->asperity) {
            dE -= f->E_asp;
            sim->e.diss_asperity += f->E_asp;
            sim->counts.asperity_hits++;
            int rc = sim_event_push(sim, SAND_EV_ASPERITY, f->i, f->j, f->j_is_wall, f->E_asp);
            if (rc) return rc;
        }
        double u2 = u * u + 2.0 * dE / f->mu;
        if (u2 < 0) {
            /* The pair cannot give up that much: it stops. The remainder
             * stays visible as an error in the energy balance. */
            u2 = 0;
            sim->counts.energy_clamps++;
        }
        double dir = u != 0 ? copysign(1.0, u) : f->sign;
        pair_kick(sim, f, dir * sqrt(u2));
    }
    sim->nfix = 0;
    return SAND_OK;
}
