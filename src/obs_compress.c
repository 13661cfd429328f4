/* obs_compress.c — the compression of a dust cake between two walls as
 * PD08 sect. 3.1 measured it: per window of N steps the highest force on
 * the moving wall over the cake's initial cross-section, the filling
 * factor in an inner cylinder whose height shrinks with the gap, and the
 * cake's cross-section against its initial one. A cake in a box periodic
 * across the walls' axis has no edge: S the box's cross-section, phi the
 * whole slab's between the walls. */
#include "config.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "checkpoint.h"
#include "hull2d.h"

struct sand_compress {
    sand_compress_opts o;
    int a, u, v;            /* the axis and the two across it */
    double n_push[3];       /* the moving wall's normal towards the grains */
    double x_moving0;       /* its initial coordinate along the axis */
    double centre[2];       /* the inner cylinder's axis (across coordinates) */
    double area0;           /* S [cm^2]: the pressure's cross-section */
    int periodic;           /* the box repeats across the axis: a laterally infinite cake */
    double hull0[3];        /* initial hull areas at offsets 0, r, 2r */
    double r_grain;         /* the grains' radius (grain 0) */
    size_t steps;           /* in the current window */
    double f_max, f_sum, f_fixed_sum;
    int on_curve, stop;
    double t_attach;
    sand_grains g;          /* the grains by index: positions of this window, radii */
    struct proj { double p[2]; size_t i; } *pj;   /* grain i's projected centre, */
    int sorted;             /* sorted (sand_hull2d_cmp) at the last window */
    double (*pt)[2];        /* scratch: the touching grains' centres */
    double (*h)[2];         /* scratch: their hull */
    unsigned char *touch;   /* scratch: grain touches something */
};

/* Force of the grains pushing wall k away from them (> 0: compression). */
static double push_force(const sand_sim *s, size_t k, const double n[3])
{
    const double *f = sand_sim_wall(s, k)->f;
    return -(f[0] * n[0] + f[1] * n[1] + f[2] * n[2]);
}

/* The normal of wall k towards the other wall j, along the axis. */
static void facing(const sand_sim *s, int a, size_t k, size_t j, double n[3])
{
    n[0] = n[1] = n[2] = 0;
    n[a] = sand_sim_wall(s, j)->x[a] > sand_sim_wall(s, k)->x[a] ? 1.0 : -1.0;
}

/* The surface of wall k facing the grains, along the axis (a sphere:
 * its apex on the axis through its centre, PD08's D - 2R). */
static double surface(const sand_sim *s, int a, size_t k, size_t j)
{
    const sand_wall *w = sand_sim_wall(s, k);
    double n[3];
    facing(s, a, k, j, n);
    return w->x[a] + (w->is_plane ? 0.0 : n[a] * w->r);
}

static int cmp_proj(const void *p, const void *q)
{
    return sand_hull2d_cmp(((const struct proj *)p)->p, ((const struct proj *)q)->p);
}

/* The grains' projected centres sorted (sand_hull2d_cmp; c->pj). Between windows
 * the grains move little: an insertion sort from the last window's order
 * does O(n) work, and gives the same points in the same order as a sort
 * from scratch (points that compare equal are equal). */
static void sort_points(sand_compress *c, size_t n)
{
    for (size_t k = 0; k < n; k++) {
        if (!c->sorted) c->pj[k].i = k;
        const double *x = c->g.x[c->pj[k].i];
        c->pj[k].p[0] = x[c->u];
        c->pj[k].p[1] = x[c->v];
    }
    if (!c->sorted) {
        qsort(c->pj, n, sizeof *c->pj, cmp_proj);
        c->sorted = 1;
        return;
    }
    for (size_t k = 1; k < n; k++) {
        struct proj q = c->pj[k];
        size_t j = k;
        for (; j > 0 && sand_hull2d_cmp(c->pj[j - 1].p, q.p) > 0; j--) c->pj[j] = c->pj[j - 1];
        c->pj[j] = q;
    }
}

/* The grains' positions now (c->g) and which of them touch something
 * (c->touch), in one pass over each: the count of the moving wall's
 * contacts. */
static size_t grains_take(sand_compress *c, const sand_sim *s)
{
    size_t nc = sand_sim_contact_count(s), on_wall = 0;
    sand_sim_grain_positions(s, c->g.x);
    memset(c->touch, 0, c->g.n);
    for (size_t k = 0; k < nc; k++) {
        const sand_contact *q = sand_sim_contact(s, k);
        c->touch[q->i] = 1;
        if (!q->j_is_wall) c->touch[q->j] = 1;
        else on_wall += q->j == c->o.moving;
    }
    return on_wall;
}

/* The cake's cross-section (grains_take first): the convex hull of the
 * projected centres of the grains that touch something (a grain flung
 * off the cake is not the cake), grown by `off`: A(off) = A_hull + P_hull
 * off + pi off^2 (the area of the hull's Minkowski sum with a disc). */
static void cross_section(sand_compress *c, double A[3])
{
    size_t n = c->g.n, m = 0;
    sort_points(c, n);
    for (size_t k = 0; k < n; k++)
        if (c->touch[c->pj[k].i]) memcpy(c->pt[m++], c->pj[k].p, sizeof *c->pt);
    double ah, ph;
    m = sand_hull2d_candidates(c->pt, m);
    sand_hull2d((const double (*)[2])c->pt, m, c->h, &ah, &ph);
    double r = c->r_grain;
    for (int k = 0; k < 3; k++) A[k] = ah + ph * (k * r) + M_PI * (k * r) * (k * r);
}

/* The filling factor in the inner cylinder of radius R between the
 * walls' surfaces (volume of each grain of c->g inside it, partial
 * grains in part). */
static int inner_phi(sand_compress *c, double lo, double hi, double R, double *phi)
{
    sand_cylinder cyl = {{0, 0, 0}, {0, 0, 0}, 2 * R, hi - lo};
    cyl.axis[c->a] = 1;
    cyl.c[c->a] = 0.5 * (lo + hi);
    cyl.c[c->u] = c->centre[0];
    cyl.c[c->v] = c->centre[1];
    return sand_grains_filling_factor(&c->g, &cyl, 1, phi);
}

static int window_close(sand_compress *c, const sand_compress_row *row);

static int window_end(sand_compress *c, const sand_sim *s)
{
    const sand_compress_opts *o = &c->o;
    sand_compress_row row;
    memset(&row, 0, sizeof row);
    row.t = sand_sim_time(s);
    double xm = sand_sim_wall(s, o->moving)->x[c->a];
    row.travel = fabs(xm - c->x_moving0);
    double s1 = surface(s, c->a, o->moving, o->fixed), s2 = surface(s, c->a, o->fixed, o->moving);
    double lo = fmin(s1, s2), hi = fmax(s1, s2);
    row.height = hi - lo;
    row.force_max = c->f_max;
    row.force_mean = c->f_sum / (double)c->steps;
    row.force_fixed_mean = c->f_fixed_sum / (double)c->steps;
    row.pressure = 0.1 * c->f_max / c->area0;   /* dyn/cm^2 -> Pa */
    row.wall_contacts = grains_take(c, s);
    if (row.wall_contacts >= o->start_contacts) c->on_curve = 1;
    row.on_curve = c->on_curve;
    int rc;
    double phi_in = NAN;
    if (c->periodic) {
        /* no lateral edge: phi over the box's whole slab between the
         * walls, its error the difference from the slab a grain radius
         * in from each wall (the rough faces' voids: PD08's error, the
         * cylinder a radius narrower, turned to the edge this cake has);
         * the cross-section the box's */
        double r = c->r_grain;
        if (!(row.height > 2 * r)) row.phi = phi_in = NAN;
        else if ((rc = sand_grains_filling_slab(&c->g, c->a, lo, hi, c->area0, &row.phi)) ||
                 (rc = sand_grains_filling_slab(&c->g, c->a, lo + r, hi - r, c->area0, &phi_in)))
            return rc;
        row.phi_err = fabs(row.phi - phi_in);
        row.area_ratio = 1;
        row.area_ratio_err = 0;
        return window_close(c, &row);
    }
    if (row.height > 0) {
        if ((rc = inner_phi(c, lo, hi, o->inner_radius, &row.phi)) ||
            (rc = inner_phi(c, lo, hi, o->inner_radius - c->r_grain, &phi_in)))
            return rc;
    } else
        row.phi = NAN;
    row.phi_err = fabs(row.phi - phi_in);
    double A[3];
    cross_section(c, A);
    /* A/A0 with the grains' outline (offset r); its uncertainty the
     * spread of the same ratio between the bare hull and offset 2r. */
    row.area_ratio = A[1] / c->hull0[1];
    row.area_ratio_err = 0.5 * fabs(A[2] / c->hull0[2] - A[0] / c->hull0[0]);
    return window_close(c, &row);
}

/* The window's row out, and the next window begun. */
static int window_close(sand_compress *c, const sand_compress_row *row)
{
    const sand_compress_opts *o = &c->o;
    int rc;
    c->steps = 0;
    c->f_max = -INFINITY;
    c->f_sum = c->f_fixed_sum = 0;
    if (o->row && (rc = o->row(o->ctx, row))) return rc;
    c->stop = o->stop_pressure > 0 && row->on_curve && row->pressure >= o->stop_pressure;
    return SAND_OK;
}

static int compress_step(const sand_sim *s, const sand_event *ev, void *ctx)
{
    (void)ev;
    sand_compress *c = ctx;
    if (sand_sim_time(s) <= c->t_attach) return 0;   /* the call before the first step */
    double f = push_force(s, c->o.moving, c->n_push);
    double nf[3];
    facing(s, c->a, c->o.fixed, c->o.moving, nf);
    c->f_fixed_sum += push_force(s, c->o.fixed, nf);
    c->f_max = fmax(c->f_max, f);
    c->f_sum += f;
    if (++c->steps < c->o.window) return 0;
    int rc = window_end(c, s);
    return rc ? -rc : c->stop;
}

int sand_compress_attach(sand_sim *sim, const sand_compress_opts *o, sand_compress **out)
{
    sand_error_clear();
    *out = NULL;
    size_t nw = sand_sim_wall_count(sim), n = sand_sim_grain_count(sim);
    if (o->moving >= nw || o->fixed >= nw || o->moving == o->fixed)
        return sand_error(SAND_EINVAL, "compression: needs two walls (moving %zu, fixed %zu of %zu)", o->moving,
                          o->fixed, nw);
    if (o->axis < 0 || o->axis > 2) return sand_error(SAND_EINVAL, "compression: axis %d is not 0, 1 or 2", o->axis);
    if (o->window < 1) return sand_error(SAND_EINVAL, "compression: a window of at least 1 step");
    if (n == 0) return sand_error(SAND_EINVAL, "compression: no grains");
    if (!(o->inner_radius > 0) || !isfinite(o->inner_radius))
        return sand_error(SAND_EINVAL, "compression: inner cylinder radius must be > 0 cm (got %g)", o->inner_radius);
    sand_compress *c = calloc(1, sizeof *c);
    if (!c) return sand_error(SAND_ENOMEM, "out of memory (compression)");
    c->o = *o;
    c->a = o->axis;
    c->u = (o->axis + 1) % 3;
    c->v = (o->axis + 2) % 3;
    c->r_grain = sand_sim_grain(sim, 0)->r;
    if (!(c->r_grain < o->inner_radius)) {
        double r = c->r_grain;
        free(c);
        return sand_error(SAND_EINVAL, "compression: the inner cylinder (radius %g cm) must be wider than a grain "
                          "(%g cm): its error is the cylinder one grain radius smaller", o->inner_radius, r);
    }
    facing(sim, c->a, o->moving, o->fixed, c->n_push);
    c->x_moving0 = sand_sim_wall(sim, o->moving)->x[c->a];
    sand_grains_init(&c->g);
    for (size_t i = 0; i < n; i++) {
        const sand_grain *q = sand_sim_grain(sim, i);
        int rc = sand_grains_add(&c->g, q->x, q->r);
        if (rc) {
            sand_compress_free(c);
            return rc;
        }
    }
    c->pj = malloc(n * sizeof *c->pj);
    c->pt = malloc(n * sizeof *c->pt);
    c->h = malloc(2 * n * sizeof *c->h);
    c->touch = malloc(n);
    if (!c->pj || !c->pt || !c->h || !c->touch) {
        sand_compress_free(c);
        return sand_error(SAND_ENOMEM, "out of memory (compression, %zu grains)", n);
    }
    /* The inner cylinder on the grains' centroid across the axis. */
    for (size_t i = 0; i < n; i++) {
        const double *x = c->g.x[i];
        c->centre[0] += x[c->u] / (double)n;
        c->centre[1] += x[c->v] / (double)n;
    }
    double L[3], O[3];
    unsigned per = sand_sim_periodic(sim, L, O);
    c->periodic = (per >> c->u & 1) && (per >> c->v & 1);
    grains_take(c, sim);
    int rc = SAND_OK;
    if (c->periodic) {
        /* the hull of a cake that repeats is the box's cross-section */
        for (int k = 0; k < 3; k++) c->hull0[k] = L[c->u] * L[c->v];
    } else {
        cross_section(c, c->hull0);
        if (!(c->hull0[0] > 0))
            rc = sand_error(SAND_EINVAL, "compression: the cake has no cross-section (its grains touch nothing, or "
                            "lie on a line)");
    }
    c->area0 = o->area0 > 0 ? o->area0 : c->hull0[1];
    c->f_max = -INFINITY;
    c->t_attach = sand_sim_time(sim);
    if (!rc) rc = sand_sim_add_sampler(sim, 0.0, compress_step, c);
    if (rc) {
        sand_compress_free(c);
        return rc;
    }
    *out = c;
    return SAND_OK;
}

/* Its state for a checkpoint (checkpoint.h): the options but their
 * callback, which is the caller's of this run. */
int sand_compress_state_io(sand_compress *c, sand_ckpt *k)
{
    sand_compress_opts o = c->o;
    int rc;
    if ((rc = SAND_CK(k, o)) || (rc = SAND_CK(k, c->a)) || (rc = SAND_CK(k, c->u)) || (rc = SAND_CK(k, c->v)) ||
        (rc = SAND_CK(k, c->n_push)) || (rc = SAND_CK(k, c->x_moving0)) || (rc = SAND_CK(k, c->centre)) ||
        (rc = SAND_CK(k, c->area0)) || (rc = SAND_CK(k, c->hull0)) || (rc = SAND_CK(k, c->r_grain)) ||
        (rc = SAND_CK(k, c->steps)) || (rc = SAND_CK(k, c->f_max)) || (rc = SAND_CK(k, c->f_sum)) ||
        (rc = SAND_CK(k, c->f_fixed_sum)) || (rc = SAND_CK(k, c->on_curve)) || (rc = SAND_CK(k, c->stop)) ||
        (rc = SAND_CK(k, c->t_attach)))
        return rc;
    o.row = c->o.row;
    o.ctx = c->o.ctx;
    c->o = o;
    return SAND_OK;
}

double sand_compress_area0(const sand_compress *c) { return c->area0; }
int sand_compress_periodic(const sand_compress *c) { return c->periodic; }

void sand_compress_free(sand_compress *c)
{
    if (!c) return;
    sand_grains_free(&c->g);
    free(c->pj);
    free(c->pt);
    free(c->h);
    free(c->touch);
    free(c);
}
